"""bench/against_commit_summary.py on rounds whose medians are known: the ratios, their median
and range, time units, rows one build could not run, a row of one build against another of the
other, and a folder without rounds."""
import json
import os
import subprocess
import sys
import tempfile

summary = os.path.join(sys.argv[1], "against_commit_summary.py")


def write(path, rows):
    benchmarks = []
    for name, value in rows.items():
        if isinstance(value, str):  # an error, reported once per repetition
            benchmarks += [{"name": name, "run_name": name, "run_type": "iteration",
                            "error_occurred": True, "error_message": value}] * 2
        else:
            time, unit = value
            for aggregate, t in (("mean", 1e9), ("median", time), ("stddev", 0.0)):
                benchmarks.append({"name": f"{name}_{aggregate}", "run_name": name,
                                   "run_type": "aggregate", "aggregate_name": aggregate,
                                   "real_time": t, "time_unit": unit})
    with open(path, "w") as f:
        json.dump({"context": {}, "benchmarks": benchmarks}, f)


def run(folder, *pairs):
    return subprocess.run(["/usr/bin/python3", summary, folder, *pairs], capture_output=True,
                          text=True)


with tempfile.TemporaryDirectory() as d:
    # old / new per round: 30/20, 33/22, 40/20 ms -> 1.5, 1.5, 2.0; the old build's second
    # round in microseconds.
    rounds = [((30.0, "ms"), (20.0, "ms")), ((33000.0, "us"), (22.0, "ms")),
              ((40.0, "ms"), (20.0, "ms"))]
    for k, (old, new) in enumerate(rounds, 1):
        write(f"{d}/old_{k}.json", {"cvode_adams:1e-12": old,
                                     "cvode_adams:5e-13:carried": "restart: expected one of "
                                                                  "continued, cold"})
        write(f"{d}/new_{k}.json", {"cvode_adams:1e-12": new,
                                     "cvode_adams:5e-13:carried": (9.0, "ms")})
    r = run(d)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[0].startswith("3 rounds"), r.stdout
    assert "cvode_adams:1e-12: old 33 ms, new 20 ms, old / new 1.50 (1.50-2.00)" in lines, r.stdout
    assert ("cvode_adams:5e-13:carried: skipped, the older commit cannot run it: restart: "
            "expected one of continued, cold") in lines, r.stdout

    # A row of the old build against another of the new: 30/9, 33/9, 40/9.
    r = run(d, "cvode_adams:1e-12=cvode_adams:5e-13:carried")
    assert r.returncode == 0, r.stderr
    assert r.stdout.splitlines()[1:] == [
        "cvode_adams:1e-12 (old) against cvode_adams:5e-13:carried (new): old 33 ms, new 9 ms, "
        "old / new 3.67 (3.33-4.44)"], r.stdout

with tempfile.TemporaryDirectory() as d:
    r = run(d)
    assert r.returncode != 0 and "expected old_K.json and new_K.json files, got none" in r.stderr, r
print("ok")
