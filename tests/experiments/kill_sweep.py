#!/usr/bin/python3
"""`passivearm sweep` killed with SIGKILL at random moments: no partial result under its final
name, and resuming gives what an uninterrupted sweep gives.

Usage: kill_sweep.py PASSIVEARM_CLI SWEEP.yaml WORK_DIR [TRIALS]

The sweep is made longer (samples: 25, so about a hundred 1 s runs) and run once uninterrupted
as the reference. Each trial removes a random share of the run files an earlier trial left (all
of them now and then), starts the sweep into that folder, kills it after a random delay, checks
that every .h5 there is complete,
resumes it (the same command, no kill) and checks: exit 0, the same run files as the reference
(dataset by dataset, attributes but the wall time), the same summary.csv (wall-time and skipped
columns aside: they say how long each run took and whether it was resumed) and no temporary left.
"""
import os
import random
import shutil
import signal
import subprocess
import sys
import time

import yaml

from h5_checks import readable
from sweep_determinism import digest, runs, summary


def main():
    cli, spec, work = sys.argv[1:4]
    trials = int(sys.argv[4]) if len(sys.argv) > 4 else 30
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    with open(spec) as f:
        doc = yaml.safe_load(f)
    doc["base"] = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(spec)),
                                                doc["base"]))
    doc["samples"] = 25
    longer = os.path.join(work, "sweep.yaml")
    with open(longer, "w") as f:
        yaml.safe_dump(doc, f, sort_keys=False)
    command = [cli, "sweep", longer, "-j", "2", "-o"]
    reference = os.path.join(work, "reference")
    start = time.monotonic()
    subprocess.run(command + [reference], check=True, capture_output=True)
    length = time.monotonic() - start
    expected = {n: digest(os.path.join(reference, n)) for n in runs(reference)}
    wall = "@wall_seconds"
    rng = random.Random(18)
    folder = os.path.join(work, "killed")
    problems, killed = [], 0
    for trial in range(trials):
        share = 1.0 if trial == 0 or rng.random() < 0.3 else rng.uniform(0.3, 1.0)
        if share == 1.0:
            shutil.rmtree(folder, ignore_errors=True)
        else:
            for name in runs(folder):
                if rng.random() < share:
                    os.remove(os.path.join(folder, name))
        p = subprocess.Popen(command + [folder], stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL)
        time.sleep(rng.uniform(0.0, 1.1 * share * length))
        if p.poll() is None:
            p.send_signal(signal.SIGKILL)
            killed += 1
        p.wait()
        if os.path.isdir(folder):
            for name in os.listdir(folder):
                path = os.path.join(folder, name)
                if name.endswith(".h5") and not readable(path):
                    problems.append(f"trial {trial}: an incomplete {name}")
        resumed = subprocess.run(command + [folder], capture_output=True, text=True)
        if resumed.returncode != 0:
            problems.append(f"trial {trial}: the resumed sweep gave {resumed.returncode}: "
                            f"{resumed.stderr.strip()[:200]}")
            continue
        if runs(folder) != sorted(expected):
            problems.append(f"trial {trial}: run files {runs(folder)} after the resume")
            continue
        for name, want in expected.items():
            got = digest(os.path.join(folder, name))
            diff = [k for k in set(want) | set(got) if k != wall and want.get(k) != got.get(k)]
            if diff:
                problems.append(f"trial {trial}: {name} differs from the reference in {diff[:3]}")
        if summary(folder) != summary(reference):
            problems.append(f"trial {trial}: summary.csv differs from the reference")
        left = [n for n in os.listdir(folder) if ".tmp." in n]
        if left:
            problems.append(f"trial {trial}: temporaries left after the resume: {left}")
    if killed < trials // 2:
        problems.append(f"only {killed} of {trials} sweeps were killed before they ended")
    if problems:
        sys.exit("\n".join(problems))
    print(f"{trials} trials, {killed} killed mid-sweep ({len(expected)} runs, {length:.1f} s): "
          "every resume equals the uninterrupted sweep")


if __name__ == "__main__":
    main()
