"""sweep() and table(): the CLI's summary and table."""
import os
import subprocess

import pytest

import passivearm as pa


def test_sweep_and_table_match_the_cli(cli, source_dir, tmp_path):
    spec = os.path.join(source_dir, "tests", "experiments", "sweeps", "mpi_small.yaml")
    rows = pa.sweep(spec, output=str(tmp_path / "py"), jobs=2)
    assert len(rows) == 8 and all(r["status"] == "ok" for r in rows)
    assert all(isinstance(r["steady_state_error_measured[y]"], float) for r in rows)
    subprocess.run([cli, "sweep", spec, "-o", str(tmp_path / "cli")], check=True,
                   capture_output=True)
    for units in ("si", "mm"):
        ours = pa.table([str(tmp_path / "py")], by=["plant.tip_mass"], units=units)
        theirs = subprocess.run([cli, "table", str(tmp_path / "cli"), "--by", "plant.tip_mass",
                                 "--units", units], check=True, capture_output=True,
                                text=True).stdout
        assert ours == theirs
    with pytest.raises(ValueError, match="--by"):
        pa.table([str(tmp_path / "py")], by=["nope"])
