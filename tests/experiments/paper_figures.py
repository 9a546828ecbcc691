#!/usr/bin/python3
"""The paper's figures as `passivearm reproduce` writes them, checked on what they drew (their
JSON twins) against the configs and result files, not against the plotting code:

  Fig. 2  three periods whose bounds are the brake switches of the config's plan
  Fig. 5  (a) y and (b) x controlled, each with a zoom row whose range is a small fraction of the
          step (the 0.1 mm errors are visible) and a row of the compensating coordinate
  Fig. 6  the error panel below the response; the brake phase shaded where /control/brake is on
  Fig. 7  sticks only up to the end of the constant-velocity rise (the config's ramp), coloured by
          time (a colour bar), the braked ones exactly those while the brake is on
  Fig. 8  one joint-space panel per choice and the workspace, the experiments' start poses marked
          at the joint angles the result files start from
and report.md shows every figure.

Usage: paper_figures.py REPRODUCE_DIR CONFIG_DIR
"""
import json
import os
import sys

import h5py
import numpy as np
import yaml

problems = []


def check(condition, message):
    if not condition:
        problems.append(message)
    return condition


def record(out, name):
    path = os.path.join(out, name)
    if not check(os.path.exists(path) and os.path.getsize(path) > 20000,
                 f"{name}: expected a figure over 20 kB"):
        return None
    with open(path + ".json") as f:
        return json.load(f)


def main():
    out, configs = sys.argv[1:3]
    with open(os.path.join(out, "report.md")) as f:
        report = f.read()
    for fig in ("fig2_ptp.png", "fig5_steps.png", "fig6_tracking.png", "fig7_stick.png",
                "fig8_singularity.png"):
        check(f"]({fig})" in report, f"report.md: expected {fig} shown")

    # Fig. 2: the periods from the plan: (i) accelerate_time, (ii) passive_time, (iii) the rest.
    with open(os.path.join(configs, "fig2_ptp_ideal.yaml")) as f:
        c = yaml.safe_load(f)["controller"]
    rec = record(out, "fig2_ptp.png")
    if rec:
        t1, t2 = c["accelerate_time"], c["accelerate_time"] + c["passive_time"]
        got = rec["periods"]
        check(len(got) == 3 and abs(got[0][1] - t1) < 0.005 and abs(got[1][0] - t1) < 0.005 and
              abs(got[1][1] - t2) < 0.005 and abs(got[2][0] - t2) < 0.005,
              f"fig2: periods {got}, expected bounds at {t1} and {t2} s")
        legend = rec["panels"][0]["legend"]
        check([l.split(":")[0] for l in legend] == ["(i) brake on", "(ii) brake off",
                                                     "(iii) brake on"],
              f"fig2: expected the three periods in the legend, got {legend}")

    # Fig. 5: the zoom row shows the final error at a scale well below the step.
    rec = record(out, "fig5_steps.png")
    if rec:
        titles = [p["title"] for p in rec["panels"]]
        check(len(rec["panels"]) == 6, f"fig5: expected 6 panels, got {titles}")
        for letter, coordinate in (("a", "y"), ("b", "x")):
            check(f"Fig. 5({letter}): {coordinate} controlled, a step" in titles,
                  f"fig5: expected panel ({letter}) for {coordinate}, got {titles}")
        with h5py.File(os.path.join(out, "fig5a_ideal.h5"), "r") as f:
            c = f["/reference/coordinate"][0, 0]
            step = abs(f["/reference/p"][-1, 0] - f["/operational/p"][0, c]) * 1e3
        for p in rec["panels"]:
            if p["title"].startswith("final error"):
                span = p["ylim"][1] - p["ylim"][0]
                check(0 < span < 0.05 * step, f"fig5 zoom: y range {span:.3g} mm, expected "
                                              f"< 5% of the {step:.3g} mm step")
                check(all(l["x"][0] > 0.2 for l in p["lines"] if l["kind"] == "line"),
                      "fig5 zoom: expected the final part of the run only")
            if p["title"].startswith("compensating"):
                check(len([l for l in p["lines"] if l["kind"] == "line"]) == 3,
                      "fig5: expected the compensating coordinate of the three variants")

    # Figs. 6 and 7 on the fig6 runs.
    with h5py.File(os.path.join(out, "fig6_ideal.h5"), "r") as f:
        t = f["/time"][()]
        braked = f["/control/brake"][()].max(axis=1) > 0
    with open(os.path.join(configs, "fig6_ideal.yaml")) as f:
        points = yaml.safe_load(f)["reference"][0]["points"]
    rise_end = points[1][0]  # the ramp's corner: the constant-velocity rise ends here
    rec = record(out, "fig6_tracking.png")
    if rec:
        check(len(rec["panels"]) == 2 and rec["panels"][1]["ylabel"].startswith("error"),
              "fig6: expected the response and the error panel")
        spans = [s["x"] for s in rec["panels"][0]["spans"]]
        want = [t[braked][0], t[braked][-1]]
        check(len(spans) == 1 and np.allclose(spans[0], want),
              f"fig6: brake span {spans}, expected {want}")
    rec = record(out, "fig7_stick.png")
    if rec:
        sticks = np.array(rec["sticks"])
        check(abs(rec["rise"][1] - rise_end) < 0.01, f"fig7: rise ends at {rec['rise'][1]}, "
                                                     f"expected {rise_end}")
        check(sticks.max() <= rise_end + 1e-9, f"fig7: a stick after the rise ({sticks.max()})")
        shown = np.searchsorted(t, sticks - 1e-9)
        check(rec["braked_sticks"] == int(braked[shown].sum()) and rec["braked_sticks"] > 0,
              f"fig7: {rec['braked_sticks']} braked sticks, expected {braked[shown].sum()}")
        check(rec["colorbars"] == ["t [s]"], f"fig7: expected a time colour bar, got "
                                             f"{rec['colorbars']}")

    # Fig. 8: the poses marked are where the runs start.
    rec = record(out, "fig8_singularity.png")
    if rec:
        titles = [p["title"] for p in rec["panels"]]
        check(titles[0].startswith("(a)") and titles[1].startswith("(b)") and len(titles) == 3,
              f"fig8: expected (a), (b) and the workspace, got {titles}")
        check(titles[0].startswith("(a) y") and titles[1].startswith("(b) x"),
              f"fig8: expected (a) y and (b) x as in the paper, got {titles}")
        marked = []
        for label, q in rec["poses"]:
            for run in label.split(","):
                marked.append(run)
                with h5py.File(os.path.join(out, run + ".h5"), "r") as f:
                    q0 = f["/state/q"][0]
                check(np.allclose(q, q0[:2], atol=1e-9), f"fig8: {run} marked at {q}, the run "
                                                         f"starts at {q0[:2]}")
            pts = [p for p in rec["panels"][0]["points"] if p["label"] == label]
            check(pts and np.allclose(pts[0]["xy"][0], [q[1], q[0]]),
                  f"fig8: {label} not drawn at its pose")
        want = ["fig5a_ideal", "fig5b_ideal", "fig6_ideal", "fig2_ptp_ideal"]
        check(sorted(marked) == sorted(want), f"fig8: expected the poses of {want}, got {marked}")

    for p in problems:
        print("FAIL:", p)
    print(f"paper figures: {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
