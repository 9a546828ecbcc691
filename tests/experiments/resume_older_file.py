#!/usr/bin/python3
"""A sweep resumed over files written by an older passivearm: a run whose stored summary row
lacks a metric this version writes (here `overshoot`, removed from its `sweep_metrics`) is run
again, every other current file is skipped.

Usage: resume_older_file.py PASSIVEARM_CLI SWEEP_YAML WORK_DIR
"""
import csv
import glob
import os
import shutil
import subprocess
import sys

import h5py


def summary(folder):
    with open(os.path.join(folder, "summary.csv"), newline="") as f:
        return {r["name"]: r for r in csv.DictReader(f)}


def main():
    cli, sweep, work = (os.path.abspath(a) for a in sys.argv[1:4])
    shutil.rmtree(work, ignore_errors=True)
    subprocess.run([cli, "sweep", sweep, "-o", work, "-j", "2"], check=True, capture_output=True)
    files = sorted(glob.glob(os.path.join(work, "*.h5")))
    files = [f for f in files if not f.endswith("summary.h5")]
    older = files[0]
    with h5py.File(older, "r+") as f:
        text = f.attrs["sweep_metrics"]
        text = text.decode() if isinstance(text, bytes) else text
        f.attrs["sweep_metrics"] = "\n".join(
            l for l in text.split("\n") if not l.startswith("overshoot"))
    subprocess.run([cli, "sweep", sweep, "-o", work, "-j", "2"], check=True, capture_output=True)
    rows = summary(work)
    name = os.path.splitext(os.path.basename(older))[0]
    problems = []
    if rows[name]["skipped"] != "0":
        problems.append(f"{name}: expected to be run again, got skipped")
    if not any(k.startswith("overshoot[") and rows[name][k] for k in rows[name]):
        problems.append(f"{name}: expected its overshoot in the summary, got none")
    others = [r for n, r in rows.items() if n != name]
    if any(r["skipped"] != "1" for r in others):
        problems.append("expected every other run skipped")
    for p in problems:
        print("FAIL:", p)
    print(f"{len(rows)} runs, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
