#!/usr/bin/python3
"""The same sweep at -j 1, at -j 2 and resumed gives the same run files.

Usage: sweep_determinism.py PASSIVEARM_CLI SWEEP.yaml WORK_DIR

Every run file is compared dataset by dataset (dtype, shape, bytes) and by its root attributes;
summary.csv is compared without its wall-time column. A resumed sweep (the second -j 2 into the
same folder) must skip every run and leave every file byte for byte as it was.
"""
import csv
import hashlib
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np


def digest(path):
    out = {}
    with h5py.File(path, "r") as f:
        for key, value in f.attrs.items():
            out["@" + key] = value.decode() if isinstance(value, bytes) else str(value)

        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                data = np.ascontiguousarray(obj[()])
                h = hashlib.sha256(f"{data.dtype.str}{data.shape}".encode())
                h.update(data.tobytes())
                out["/" + name] = h.hexdigest()

        f.visititems(visit)
    return out


def runs(folder):
    return sorted(n for n in os.listdir(folder) if n.endswith(".h5") and n != "summary.h5")


def summary(folder):
    with open(os.path.join(folder, "summary.csv")) as f:
        rows = list(csv.reader(f))
    wall = rows[0].index("wall_seconds")
    skipped = rows[0].index("skipped")
    return [[c for k, c in enumerate(r) if k not in (wall, skipped)] for r in rows]


def sweep(cli, spec, folder, jobs):
    run = subprocess.run([cli, "sweep", spec, "-j", str(jobs), "-o", folder],
                         capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(f"sweep -j {jobs} into {folder}: exit {run.returncode}: {run.stderr}")
    return run.stdout


def main():
    cli, spec, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    one, two = os.path.join(work, "j1"), os.path.join(work, "j2")
    sweep(cli, spec, one, 1)
    sweep(cli, spec, two, 2)
    problems = []
    if runs(one) != runs(two) or not runs(one):
        problems.append(f"different run files: {runs(one)} vs {runs(two)}")
    for name in runs(one):
        a, b = digest(os.path.join(one, name)), digest(os.path.join(two, name))
        for key in sorted(set(a) | set(b)):
            if a.get(key) != b.get(key):
                problems.append(f"{name} {key}: -j 1 {a.get(key)!r:.60} vs -j 2 {b.get(key)!r:.60}")
    if summary(one) != summary(two):
        problems.append("summary.csv differs between -j 1 and -j 2 (wall times aside)")
    before = {n: open(os.path.join(two, n), "rb").read() for n in runs(two)}
    sweep(cli, spec, two, 2)  # resume: everything is current
    for name, data in before.items():
        if open(os.path.join(two, name), "rb").read() != data:
            problems.append(f"{name} changed on resume")
    with open(os.path.join(two, "summary.csv")) as f:
        rows = list(csv.reader(f))
    skipped = rows[0].index("skipped")
    if any(r[skipped] != "1" for r in rows[1:]):
        problems.append("the resumed sweep ran a run again")
    if problems:
        sys.exit("sweeps differ:\n  " + "\n  ".join(problems))
    print(f"{len(runs(one))} runs identical at -j 1, -j 2 and resumed")


if __name__ == "__main__":
    main()
