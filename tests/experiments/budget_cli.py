#!/usr/bin/python3
"""`passivearm budget` from the command line: exit 0, budget.csv / budget.md / budget.png
written, the Markdown's cells the CSV's means in mm, and the figure's error bars (read back from
the matplotlib objects by the JSON twin) spanning the CSV's mean ± std; a second call without
--overwrite exits 2 and leaves the files as they were.

Usage: budget_cli.py PASSIVEARM_CLI CONFIG_DIR WORK_DIR
"""
import csv
import json
import os
import shutil
import subprocess
import sys

cli, configs, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
out = os.path.join(work, "budget")
run = subprocess.run([cli, "budget", os.path.join(configs, "fig5a_realistic.yaml"), "--seeds", "1",
                      "-o", out], capture_output=True, text=True)
problems = []
if run.returncode != 0:
    sys.exit(f"budget exited {run.returncode}: {run.stderr}")
for f in ("budget.csv", "budget.md", "budget.png", "budget.png.json"):
    if not os.path.getsize(os.path.join(out, f)) > 0:
        problems.append(f"{f} missing or empty")
with open(os.path.join(out, "budget.csv"), newline="") as f:
    rows = list(csv.DictReader(f))
md = open(os.path.join(out, "budget.md")).read()
for r in rows:
    cell = f"{1e3 * float(r['mean']):.4g} +- "
    line = [ln for ln in md.splitlines() if ln.startswith(f"| {r['variant']} | {r['coordinate']} |")]
    if not line or cell not in line[0]:
        problems.append(f"md row {r['variant']}: expected {cell} in {line}")
twin = json.load(open(os.path.join(out, "budget.png.json")))
if twin.get("kind") != "budget":
    problems.append(f"figure kind {twin.get('kind')}")
spans = [ln["x"] for ln in twin["panels"][0]["lines"]]
for load in sorted({r["load_kg"] for r in rows}):
    hi = max(1e3 * (float(r["mean"]) + float(r["std"])) for r in rows if r["load_kg"] == load)
    if not any(abs(x[1] - hi) <= 1e-9 * max(1.0, hi) for x in spans):
        problems.append(f"no error bar reaches {hi} mm for load {load}: {spans}")
before = open(os.path.join(out, "budget.md")).read()
again = subprocess.run([cli, "budget", os.path.join(configs, "fig5a_realistic.yaml"), "-o", out],
                       capture_output=True, text=True)
if again.returncode != 2 or "--overwrite" not in again.stderr:
    problems.append(f"second call: exit {again.returncode}, {again.stderr!r}")
if open(os.path.join(out, "budget.md")).read() != before:
    problems.append("budget.md changed by the refused call")
if problems:
    sys.exit("\n".join(problems))
print(f"budget: {len(rows)} rows, files and figure agree")
