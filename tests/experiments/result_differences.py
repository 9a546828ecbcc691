#!/usr/bin/python3
"""How far two builds' results are apart: every shipped config run by both CLIs, dataset by dataset.

Usage: result_differences.py OLD_CLI NEW_CLI CONFIG_DIR WORK_DIR [--bound RAD]

For a change that is meant to alter results only by rounding (a new algorithm for the same
equations), before the stored digests are rewritten: prints, per config, the largest absolute
difference of the joint angles (`q` datasets) and of every other float dataset, and fails if a
joint angle differs by more than --bound (1e-9 rad by default) or a dataset's shape, a status
or a message differs.
"""
import glob
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np


def run_all(cli, config_dir, work):
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    for config in sorted(glob.glob(os.path.join(config_dir, "*.yaml"))):
        run = subprocess.run([cli, "run", config, "-o", work], stdout=subprocess.DEVNULL,
                             stderr=subprocess.PIPE, text=True)
        if run.returncode not in (0, 1):
            sys.exit(f"{cli} run {config}: exit {run.returncode}: {run.stderr}")


def datasets(path):
    out = {}
    with h5py.File(path, "r") as f:
        out["@status"] = str(f.attrs.get("status", ""))
        out["@message"] = str(f.attrs.get("message", ""))
        f.visititems(lambda name, obj: out.__setitem__(name, obj[()])
                     if isinstance(obj, h5py.Dataset) else None)
    return out


def main():
    args = sys.argv[1:]
    bound = 1e-9
    if "--bound" in args:
        k = args.index("--bound")
        bound = float(args[k + 1])
        del args[k:k + 2]
    old_cli, new_cli, config_dir, work = args
    run_all(old_cli, config_dir, os.path.join(work, "old"))
    run_all(new_cli, config_dir, os.path.join(work, "new"))
    failed = False
    for path in sorted(glob.glob(os.path.join(work, "old", "*.h5"))):
        name = os.path.basename(path)
        old, new = datasets(path), datasets(os.path.join(work, "new", name))
        worst_q, worst_other, other_name = 0.0, 0.0, ""
        for key, a in old.items():
            b = new.get(key)
            if key.startswith("@") or not isinstance(a, np.ndarray) or a.dtype.kind != "f":
                if not (isinstance(a, np.ndarray) and isinstance(b, np.ndarray)
                        and a.shape == b.shape and a.dtype.kind not in "f" and
                        np.array_equal(a, b)) and str(a) != str(b):
                    print(f"{name}: {key} differs: {a!r} vs {b!r}"[:300])
                    failed = True
                continue
            if b is None or a.shape != b.shape:
                print(f"{name}: {key} shape {a.shape} vs {None if b is None else b.shape}")
                failed = True
                continue
            finite = np.isfinite(a) & np.isfinite(b)
            if not np.array_equal(np.isfinite(a), np.isfinite(b)):
                print(f"{name}: {key}: non-finite entries differ")
                failed = True
            d = float(np.max(np.abs(a[finite] - b[finite]), initial=0.0))
            if key.split("/")[-1] == "q":
                worst_q = max(worst_q, d)
            elif d > worst_other:
                worst_other, other_name = d, key
        flag = "" if worst_q <= bound else "  <-- above the bound"
        failed = failed or worst_q > bound
        print(f"{name}: q {worst_q:.3g} rad; largest other {worst_other:.3g} ({other_name}){flag}")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
