"""fit(): the files `passivearm fit` writes, dataset by dataset, and its estimates as objects."""
import os
import subprocess
import tempfile

import numpy as np
import pytest

import passivearm as pa
from h5_compare import differences


def test_fit_matches_the_cli(cli, configs, tmp_path):
    log_config = os.path.join(configs, "excite_ideal.yaml")
    subprocess.run([cli, "run", log_config, "-o", str(tmp_path)], check=True, capture_output=True)
    log = str(tmp_path / "excite_ideal.h5")
    args = ["--model", log_config, "--params", "m2,D1,JM", "--holdout", "0.3"]
    subprocess.run([cli, "fit", log, *args, "-o", str(tmp_path / "cli")], check=True,
                   capture_output=True)
    fit = pa.fit(log, model=log_config, params="m2,D1,JM", holdout=0.3,
                 output=str(tmp_path / "py"))
    assert differences(str(tmp_path / "cli.h5"), fit.path) == []
    with open(tmp_path / "cli.yaml") as a, open(tmp_path / "py.yaml") as b:
        assert a.read().replace("cli.yaml", "OUT.yaml") == b.read().replace("py.yaml", "OUT.yaml")
    assert fit.status == "ok"
    assert fit.names == ["m2", "D1", "JM1"] or set(fit.names) >= {"m2", "D1"}
    # Ideal sensors and the plant's own structure: the truth within a few standard deviations.
    assert fit["m2"] == pytest.approx(1.0, abs=max(1e-4, 5 * fit.std[fit.names.index("m2")]))
    assert fit.validation is not None and np.all(fit.validation["nrms_fitted"] < 0.05)


def test_a_fit_that_cannot_be_made_raises(configs, tmp_path, cli, monkeypatch):
    # Without an output the fit writes to a fresh temporary folder; a failed fit removes it.
    temporary = tmp_path / "temporary"
    temporary.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(temporary))
    with pytest.raises(ValueError):
        pa.fit(str(tmp_path / "missing.h5"), model=os.path.join(configs, "excite_ideal.yaml"))
    assert os.listdir(temporary) == []
