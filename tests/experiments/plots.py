#!/usr/bin/python3
"""`passivearm plot` on every shipped config's result, a fit, a sweep, a table and a map, and
`passivearm animate` on one run: the files exist, are non-trivial, and what each figure drew
(its JSON twin, read back from the matplotlib objects) agrees with the data in the file, computed
here independently of the plotting code.

Usage: plots.py PASSIVEARM_CLI CONFIG_DIR SWEEP_YAML WORK_DIR
"""
import csv
import glob
import json
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np
import yaml
from PIL import Image

problems = []


def check(condition, message):
    if not condition:
        problems.append(message)
    return condition


def run(*args, expect=0):
    p = subprocess.run(list(args), capture_output=True, text=True)
    check(p.returncode == expect, f"{' '.join(args[:3])}...: expected exit {expect}, got "
                                  f"{p.returncode}: {p.stderr.strip()[-400:]}")
    return p


def figure(path):
    """The PNG's pixel size and its JSON twin, or None."""
    if not check(os.path.exists(path), f"{path}: expected a figure, got none"):
        return None, None
    check(os.path.getsize(path) > 20000, f"{path}: expected > 20 kB, got {os.path.getsize(path)}")
    with Image.open(path) as im:
        size = im.size
    check(size[0] >= 400 and size[1] >= 300, f"{path}: expected at least 400x300, got {size}")
    with open(path + ".json") as f:
        return size, json.load(f)


def panel(record, ylabel):
    found = [p for p in record["panels"] if p["ylabel"].startswith(ylabel)]
    return found[0] if found else None


def intervals(mask):
    edges = np.diff(np.concatenate([[0], mask.astype(int), [0]]))
    return list(zip(np.nonzero(edges == 1)[0], np.nonzero(edges == -1)[0] - 1))


def check_run(h5, record):
    name = os.path.basename(h5)
    with h5py.File(h5, "r") as f:
        t = f["/time"][()]
        brake = f["/control/brake"][()].max(axis=1) > 0
        cfg = yaml.safe_load(f.attrs["config"])
        n = f["/measured/q"].shape[1]
        index = f["/reference/coordinate"][()][:, 0] if "/reference/coordinate" in f else None
        has_sing = "/diagnostics/singularity" in f and \
            np.isfinite(f["/diagnostics/singularity"][()]).any()
        adapt = "/adaptation/theta" in f
        truth = f["/adaptation/truth"][()] if "/adaptation/truth" in f else None
    labels = [p["ylabel"] for p in record["panels"]]
    expected = ["joint angle"] + (["controlled", "compensating", "|error|"] if index is not None
                                  else []) + ["torque [N m]"] + \
        (["singularity"] if has_sing else []) + (["adapted"] if adapt else [])
    check(labels == expected, f"{name}: expected panels {expected}, got {labels}")
    joints = panel(record, "joint angle")
    if joints:
        check(sum(l["label"].startswith("q") for l in joints["lines"]) == n,
              f"{name}: expected {n} joint-angle lines")
        # Brake phases shaded where /control/brake says so, and nowhere else.
        want = [(t[a], t[b]) for a, b in intervals(brake)]
        got = [tuple(s["x"]) for s in joints["spans"] if s["label"] == "brake engaged"]
        check(np.allclose(sorted(got), sorted(want)) if want or got else True,
              f"{name}: brake spans {got}, expected {want}")
    if index is not None:
        changes = t[1:][np.diff(index) != 0]
        got = [s[0] for s in record["switches"]]
        check(np.allclose(got, changes), f"{name}: switch marks at {got}, expected {changes}")
        err = panel(record, "|error|")
        check(err and err["yscale"] == "log", f"{name}: expected the error on a log scale")
    torque = panel(record, "torque")
    limits = [l for l in (cfg["controller"].get("torque_limit") or []) +
              (cfg["actuator"].get("torque_limit") or [])]
    if torque and limits:
        marks = [l["y"][0] for l in torque["lines"] if l["kind"] == "horizontal"]
        check(min(abs(m) for m in marks) == min(limits),
              f"{name}: expected a limit line at ±{min(limits)}, got {marks}")
    if has_sing:
        s = panel(record, "singularity")
        marks = [l["y"][0] for l in s["lines"] if l["kind"] == "horizontal"]
        check(cfg["controller"]["singularity_threshold"] in marks,
              f"{name}: expected the threshold line, got {marks}")
    if adapt and truth is not None:
        a = panel(record, "adapted")
        marks = [l["y"][0] for l in a["lines"] if l["kind"] == "horizontal"]
        check(np.allclose(sorted(marks), sorted(truth)), f"{name}: truth lines {marks} vs {truth}")


def check_sweep(summary, record):
    with open(summary, newline="") as f:
        rows = list(csv.DictReader(f))
    metric = "rms_tracking_error[y]"
    p = panel(record, metric)
    if not check(p is not None, f"sweep: expected a panel for {metric}"):
        return
    grid = [h for h in rows[0] if h.startswith("axis:")]
    cells = {}
    for r in rows:
        if r["status"] == "ok":
            cells.setdefault(tuple(r[g] for g in grid), []).append(float(r[metric]) * 1e3)
    medians = sorted(np.median(v) for v in cells.values())
    got = sorted(b["median"] for b in p["boxes"])
    check(np.allclose(got, medians), f"sweep: box medians {got}, expected {medians}")


def main():
    cli, config_dir, sweep, work = (os.path.abspath(a) for a in sys.argv[1:5])
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    configs = sorted(glob.glob(os.path.join(config_dir, "*.yaml")))
    runs = os.path.join(work, "runs")
    # singular_crossing_stop stops on purpose (exit 1); its file is written and plotted too.
    run(cli, "run", *configs, "-o", runs, expect=1)
    results = sorted(glob.glob(os.path.join(runs, "*.h5")))
    check(len(results) == len(configs), f"expected {len(configs)} results, got {len(results)}")
    for h5 in results:
        with h5py.File(h5, "r") as f:
            status = f.attrs["status"]
        want = "dynamic singularity" if "singular_crossing_stop" in h5 else "ok"
        check(status == want, f"{h5}: status {status!r}, expected {want!r}")
    excite = os.path.join(runs, "excite_ideal.h5")
    fit = os.path.join(work, "fit")
    run(cli, "fit", excite, "--model", os.path.join(config_dir, "excite_ideal.yaml"),
        "--params", "m2,D1,JM", "--holdout", "0.3", "-o", fit)
    sweep_dir = os.path.join(work, "sweep")
    run(cli, "sweep", sweep, "-o", sweep_dir)
    table = os.path.join(work, "table.csv")
    run(cli, "table", sweep_dir, "--format", "csv", "-o", table)
    sing = os.path.join(work, "map.h5")
    run(cli, "singularity", "-o", sing, "--grid", "61", "--no-plot")
    plots = os.path.join(work, "plots")
    run(cli, "plot", *results, fit + ".h5", sweep_dir, table, sing, "-o", plots)

    for h5 in results:
        stem = os.path.splitext(os.path.basename(h5))[0]
        _, record = figure(os.path.join(plots, stem + ".png"))
        if record:
            check_run(h5, record)
    _, record = figure(os.path.join(plots, "fit.png"))
    if record:
        check(record["kind"] == "fit", "fit: expected a fit figure")
        with h5py.File(fit + ".h5", "r") as f:
            joints = sorted(set(f["/validation/series/joint"][()].tolist()))
        check(len(record["panels"]) == 2 * len(joints) + 1,
              f"fit: expected {2 * len(joints) + 1} panels, got {len(record['panels'])}")
    _, record = figure(os.path.join(plots, "sweep.png"))
    if record:
        check_sweep(os.path.join(sweep_dir, "summary.csv"), record)
    _, record = figure(os.path.join(plots, "table.png"))
    if record:
        check(record["kind"] == "table" and record["panels"], "table: expected panels")
    _, record = figure(os.path.join(plots, "map.png"))
    if record:
        titles = [p["title"] for p in record["panels"]]
        with h5py.File(sing, "r") as f:
            choices = [c.decode() if isinstance(c, bytes) else c for c in f.attrs["choices"]]
        want = [f"({chr(97 + k)}) {c} controlled: det(M2 H1) = 0" for k, c in enumerate(choices)]
        check(titles[:len(want)] == want and len(titles) == len(want) + 1,
              f"map: expected {want} and the workspace, got {titles}")

    # A 3-link map varies the passive joint (joint 3 of three_link_xy) against an active one and
    # names them; phi and psi belong to the paper's 2-link arm only.
    map3 = os.path.join(work, "map3.h5")
    run(cli, "singularity", os.path.join(config_dir, "three_link_xy.yaml"), "-o", map3,
        "--grid", "31", "--no-plot")
    run(cli, "plot", map3, "-o", plots)
    _, record = figure(os.path.join(plots, "map3.png"))
    if record:
        with h5py.File(map3, "r") as f:
            joints = [j.decode() if isinstance(j, bytes) else j
                      for j in f["/joint_space"].attrs["joints"]]
        p0 = record["panels"][0]
        check(joints == ["q1", "q3"], f"map3: expected joints q1 and q3 varied, got {joints}")
        check(p0["xlabel"] == "q3 [rad]" and p0["ylabel"] == "q1 [rad]",
              f"map3: expected axes q3 and q1, got {p0['xlabel']!r}, {p0['ylabel']!r}")

    # Bad input: a file that is none of the kinds is refused with its name, nothing written.
    bad = os.path.join(work, "notes.txt")
    with open(bad, "w") as f:
        f.write("not a result\n")
    p = run(cli, "plot", bad, "-o", os.path.join(work, "bad"), expect=2)
    check("notes.txt" in p.stderr, f"plot of a text file: expected its name, got {p.stderr!r}")
    check(not glob.glob(os.path.join(work, "bad", "*.png")), "plot of a text file wrote a figure")

    # animate: the GIF's frame count is the run's duration at 25 frames/s, plus the first.
    ptp = os.path.join(runs, "fig2_ptp_ideal.h5")
    gif = os.path.join(work, "ptp.gif")
    run(cli, "animate", ptp, "-o", gif, "--fps", "10")
    with h5py.File(ptp, "r") as f:
        t = f["/time"][()]
        braked = f["/control/brake"][()].max(axis=1) > 0
    frames = int(np.floor((t[-1] - t[0]) * 10 + 1e-9)) + 1
    if check(os.path.exists(gif), "animate: expected the GIF"):
        with Image.open(gif) as im:
            check(im.n_frames == frames, f"animate: expected {frames} frames, got {im.n_frames}")
        with open(gif + ".json") as f:
            rec = json.load(f)
        shown = np.searchsorted(t, np.array(rec["times"]))
        check(rec["braked_frames"] == int(braked[shown].sum()),
              f"animate: {rec['braked_frames']} braked frames, expected {braked[shown].sum()}")
    half = os.path.join(work, "ptp_fast.gif")
    run(cli, "animate", ptp, "-o", half, "--fps", "10", "--speed", "2")
    if os.path.exists(half):
        with Image.open(half) as im:
            fast = int(np.floor((t[-1] - t[0]) * 5 + 1e-9)) + 1
            check(im.n_frames == fast, f"animate --speed 2: expected {fast} frames, got "
                                       f"{im.n_frames}")
    if shutil.which("ffprobe"):
        mp4 = os.path.join(work, "ptp.mp4")
        run(cli, "animate", ptp, "-o", mp4, "--fps", "10")
        p = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0",
                            "-show_entries", "stream=nb_read_frames", "-of", "csv=p=0", mp4],
                           capture_output=True, text=True)
        check(p.stdout.strip() == str(frames), f"mp4: expected {frames} frames, got {p.stdout!r}")
    run(cli, "animate", ptp, "-o", gif, expect=2)  # exists, no --overwrite
    run(cli, "animate", ptp, "-o", os.path.join(work, "x.avi"), expect=2)

    for p in problems:
        print("FAIL:", p)
    print(f"{len(results)} runs, a fit, a sweep, a table and a map plotted; "
          f"{len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
