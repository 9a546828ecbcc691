#!/usr/bin/python3
"""`passivearm run` killed with SIGKILL at random moments leaves nothing half-written.

Usage: kill_run.py PASSIVEARM_CLI CONFIG WORK_DIR [TRIALS]

Each trial starts a run (--overwrite), kills it after a random delay, and checks: the result
file is either absent or complete (it opens, has its status, every dataset reads); then a rerun
without --overwrite either refuses (exit 2, the file unchanged) or, if there was no file,
writes a complete one (exit 0); and after the rerun no temporary of a dead process is left.
"""
import os
import random
import signal
import subprocess
import sys
import time

from h5_checks import complete_result


def main():
    cli, config, work = sys.argv[1:4]
    trials = int(sys.argv[4]) if len(sys.argv) > 4 else 30
    os.makedirs(work, exist_ok=True)
    name = os.path.splitext(os.path.basename(config))[0]
    result = os.path.join(work, name + ".h5")
    # The shortest of three runs: kill delays drawn against a run slowed by other tests would
    # mostly fall after the end.
    lengths = []
    for _ in range(3):
        start = time.monotonic()
        subprocess.run([cli, "run", config, "-o", work, "--overwrite"], check=True,
                       stdout=subprocess.DEVNULL)
        lengths.append(time.monotonic() - start)
    length = min(lengths)
    rng = random.Random(18)
    problems, killed = [], 0
    for trial in range(trials):
        if rng.random() < 0.5 and os.path.exists(result):
            os.remove(result)  # half the trials start without a result
        p = subprocess.Popen([cli, "run", config, "-o", work, "--overwrite"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(rng.uniform(0.0, 1.1 * length))
        if p.poll() is None:
            p.send_signal(signal.SIGKILL)
            killed += 1
        p.wait()
        if os.path.exists(result) and not complete_result(result):
            problems.append(f"trial {trial}: an incomplete {result}")
            continue
        existed = os.path.exists(result)
        before = open(result, "rb").read() if existed else None
        rerun = subprocess.run([cli, "run", config, "-o", work], capture_output=True, text=True)
        if existed and (rerun.returncode != 2 or open(result, "rb").read() != before):
            problems.append(f"trial {trial}: the rerun over an existing result gave "
                            f"{rerun.returncode} or changed it")
        if not existed and (rerun.returncode != 0 or not complete_result(result)):
            problems.append(f"trial {trial}: the rerun gave {rerun.returncode}: {rerun.stderr}")
        left = [n for n in os.listdir(work) if ".tmp." in n]
        if left:
            problems.append(f"trial {trial}: temporaries left after the rerun: {left}")
    if killed < trials // 2:
        problems.append(f"only {killed} of {trials} runs were killed before they ended")
    if problems:
        sys.exit("\n".join(problems))
    print(f"{trials} trials, {killed} killed mid-run: no incomplete file, no temporary left")


if __name__ == "__main__":
    main()
