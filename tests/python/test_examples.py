"""The three example scripts run and make what they say (tables printed, files written)."""
import csv
import os
import subprocess
import sys

import h5py

EXAMPLES = os.path.join(os.environ["PASSIVEARM_SOURCE_DIR"], "experiments", "python", "examples")


def run(script, *args):
    p = subprocess.run([sys.executable, os.path.join(EXAMPLES, script), *args],
                       capture_output=True, text=True, env=os.environ.copy())
    assert p.returncode == 0, p.stderr
    return p.stdout


def test_fig5_step_gains(configs, tmp_path):
    out = run("fig5_step_gains.py", "--poles", "5,20", "--configs", configs, "--out", str(tmp_path))
    lines = [l for l in out.splitlines() if l.strip() and l.split()[0] in ("5", "20")]
    assert len(lines) == 2
    # A faster pole settles sooner: 20 rad/s before 5 rad/s.
    settle = {l.split()[0]: float(l.split()[3]) for l in lines}
    assert settle["20"] < settle["5"]
    for pole in ("5", "20"):
        with h5py.File(tmp_path / f"fig5a_pole_{pole}.h5", "r") as f:
            assert f.attrs["status"] == "ok"
    assert (tmp_path / "fig5_step_gains.png").stat().st_size > 10000


def test_fit_and_residuals(configs, tmp_path):
    out = run("fit_and_residuals.py", "--configs", configs, "--out", str(tmp_path))
    assert "FitResult(ok" in out
    assert (tmp_path / "fit.h5").exists() and (tmp_path / "residuals.png").stat().st_size > 10000


def test_monte_carlo_table(configs, tmp_path):
    table = tmp_path / "mc.csv"
    run("monte_carlo_table.py", "--samples", "2", "--configs", configs, "--csv", str(table))
    with open(table) as f:
        rows = list(csv.DictReader(f))
    assert [(r["tip_mass"], r["model"]) for r in rows] == [
        ("0.0", "nominal"), ("0.0", "adaptive"), ("0.5", "nominal"), ("0.5", "adaptive")]
    assert all(r["runs"] == "2" and float(r["mean_mm"]) > 0 for r in rows)
