#!/usr/bin/python3
"""Summarises scripts/bench-against-commit.sh: DIR holds old_K.json and new_K.json, the
Google Benchmark JSON of round K from the older commit's build and this one's. For each pair of
rows (OLDROW=NEWROW, or ROW for the same row in both; by default every row with itself): the
median over the rounds of each build's median, and of the per-round ratio old / new (how many
times faster this checkout is), with its range. A row that errored in a build is named with the
build's message."""
import glob
import json
import os
import statistics
import sys


def medians(path):
    """{row: median real time in ms} and {row: error message} of one benchmark JSON file."""
    scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}
    with open(path) as f:
        runs = json.load(f)["benchmarks"]
    times, errors = {}, {}
    for b in runs:
        name = b.get("run_name", b["name"])
        if b.get("error_occurred"):
            errors[name] = b.get("error_message", "error")
        elif b.get("run_type") == "aggregate" and b.get("aggregate_name") == "median":
            times[name] = b["real_time"] * scale[b.get("time_unit", "ns")]
    return times, errors


def summarise(folder, pairs=()):
    """pairs: (old row, new row) to compare; by default every row with itself."""
    rounds = sorted(int(os.path.basename(p)[4:-5]) for p in glob.glob(f"{folder}/old_*.json"))
    if not rounds:
        raise SystemExit(f"{folder}: expected old_K.json and new_K.json files, got none")
    runs = [(medians(f"{folder}/old_{k}.json"), medians(f"{folder}/new_{k}.json")) for k in rounds]
    if not pairs:
        names = set()
        for (o, oe), (n, ne) in runs:
            names |= o.keys() | oe.keys() | n.keys() | ne.keys()
        pairs = [(name, name) for name in sorted(names)]
    lines = [f"{len(rounds)} rounds; per row the medians over the rounds (ms), and old / new per "
             "round: its median (min-max)"]
    for a, b in pairs:
        label = a if a == b else f"{a} (old) against {b} (new)"
        old, new, ratios, error = [], [], [], None
        for (o, oe), (n, ne) in runs:
            if a in oe or b in ne:
                error = (f"the older commit cannot run it: {oe[a]}" if a in oe else
                         f"this checkout cannot run it: {ne[b]}")
            elif a in o and b in n:
                old.append(o[a])
                new.append(n[b])
                ratios.append(o[a] / n[b])
        if error or not ratios:
            lines.append(f"{label}: skipped, {error or 'in no round'}")
            continue
        lines.append(f"{label}: old {statistics.median(old):.3g} ms, new "
                     f"{statistics.median(new):.3g} ms, old / new {statistics.median(ratios):.2f} "
                     f"({min(ratios):.2f}-{max(ratios):.2f})")
    return "\n".join(lines)


if __name__ == "__main__":
    if len(sys.argv) < 2:
        raise SystemExit("usage: against_commit_summary.py DIR [OLDROW=NEWROW | ROW]...")
    print(summarise(sys.argv[1], [tuple(p.split("=", 1)) if "=" in p else (p, p)
                                  for p in sys.argv[2:]]))
