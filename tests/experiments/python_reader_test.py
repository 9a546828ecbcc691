#!/usr/bin/python3
"""The Python reader returns the same arrays as the C++ writer stored.

Usage: python_reader_test.py PASSIVEARM_CLI CONFIG PYTHON_DIR WORK_DIR
Runs CONFIG with the CLI, reads the result with passivearm_results, and checks shapes, units,
attributes and a value known independently (the step's final reference).
"""
import os
import shutil
import subprocess
import sys

import numpy as np

cli, config, pydir, work = sys.argv[1:5]
sys.path.insert(0, pydir)
import passivearm_results as pr  # noqa: E402

shutil.rmtree(work, ignore_errors=True)
subprocess.run([cli, "run", config, "-o", work], check=True, stdout=subprocess.DEVNULL)
r = pr.read(os.path.join(work, "fig5a_ideal.h5"))
n_samples = round(3.0 / 0.002) + 1
assert r["time"].shape == (n_samples,), r["time"].shape
assert np.allclose(r["time"], np.arange(n_samples) * 0.002, atol=1e-12)
assert r["q"].shape == (n_samples, 2) and r["tau"].shape == (n_samples, 2)
assert r["brake"].dtype == np.uint8
assert r.attrs["schema"] == "passivearm/1" and r.attrs["status"] == "ok"
assert r.units["/state/q"] == "rad, rad", r.units["/state/q"]
assert r.coordinates == ["x", "y"], r.coordinates
assert np.all(r["/reference/p"][:, 0] == 0.05)
assert abs(r["/operational/p"][-1, 1] - 0.05) < 1e-6
assert np.all(r["tau"][:, 1] == 0.0)
assert "name: fig5a_ideal" in r.attrs["config"]
assert r.metrics["drift_velocity"].shape == (1,)
# A file without the required datasets is rejected.
import h5py  # noqa: E402
bad = os.path.join(work, "bad.h5")
with h5py.File(bad, "w") as f:
    f.attrs["schema"] = "passivearm/1"
    f["time"] = np.zeros(3)
try:
    pr.read(bad)
    raise SystemExit("a file without /measured/q was accepted")
except ValueError as e:
    assert "/measured/q" in str(e)
print("python reader: 1 passed, 0 failed")
