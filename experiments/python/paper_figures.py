#!/usr/bin/python3
"""The paper's figures from the runs `passivearm reproduce` makes, each run given by its role.

    /usr/bin/python3 paper_figures.py --out DIR [--fig5a RUN...] [--fig5b RUN...]
        [--fig6 RUN...] [--fig2 RUN...] [--map MAP.h5 [--pose LABEL=Q1,Q2]...]

Writes into DIR (each PNG with its JSON twin, figure_data.py):
  fig5_steps.png        Fig. 5: (a) y and (b) x controlled; rows: the step, the final error of the
                        controlled coordinate zoomed (mm), the compensating coordinate (mm)
  fig6_tracking.png     Fig. 6: reference and response, the error below; brake phase shaded
  fig7_stick.png        Fig. 7: the arm over the constant-velocity rise, coloured by time (colour
                        bar), the braked acceleration drawn dashed
  fig2_ptp.png          Fig. 2: the sticks of periods (i), (ii), (iii) and the joint angles with
                        the periods shaded
  fig8_singularity.png  Fig. 8: (a) y and (b) x controlled over joint space, the workspace, the
                        experiments' start poses marked (--pose A,B=Q1,Q2: runs A and B start
                        there)
A run's variant label is the last part of its file name (fig5a_realistic -> realistic).
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figure_data  # noqa: E402
import passivearm_results as pr  # noqa: E402
import plot  # noqa: E402

STYLES = {"ideal": ("tab:blue", "-"), "realistic": ("tab:orange", "--"),
          "tipload": ("tab:green", "-."), "identified": ("tab:red", ":")}


def variant(r):
    return plot.name_of(r.path).rsplit("_", 1)[-1]


def style(r):
    return STYLES.get(variant(r), ("tab:gray", "-"))


def controlled_index(r):
    return int(r["/reference/coordinate"][0, 0])


def fig5(out, runs_a, runs_b):
    columns = [c for c in (("a", runs_a), ("b", runs_b)) if c[1]]
    fig, axes = plt.subplots(3, len(columns), figsize=(5.5 * len(columns), 9), squeeze=False)
    for col, (letter, runs) in enumerate(columns):
        top, zoom, comp = axes[:, col]
        for r in runs:
            c = controlled_index(r)
            name = r.coordinates[c]
            other = [k for k in range(len(r.coordinates)) if k != c]
            colour, ls = style(r)
            t, p, ref = r["time"], r["/operational/p"], r["/reference/p"][:, 0]
            top.plot(t, p[:, c] * 1e3, color=colour, ls=ls, lw=1.0, label=variant(r))
            window = float(r.attribute("/metrics", "final_window") or 0.5)
            # From the end of the reference's motion (where the step has settled) to the end.
            moving = np.nonzero(np.abs(r["/reference/pd"][:, 0]) > 1e-9)[0]
            start = t[moving[-1]] if moving.size else t[0]
            sel = t >= max(start, t[-1] - 4 * window)
            zoom.plot(t[sel], (ref[sel] - p[sel, c]) * 1e3, color=colour, ls=ls, lw=1.0,
                      label=f"{variant(r)}: true")
            if "/measured/p" in r:
                zoom.plot(t[sel], (ref[sel] - r["/measured/p"][sel, c]) * 1e3, color=colour,
                          ls=":", lw=0.8, alpha=0.8, label=f"{variant(r)}: measured")
            for k in other:
                comp.plot(t, p[:, k] * 1e3, color=colour, ls=ls, lw=1.0,
                          label=f"{variant(r)}: {r.coordinates[k]}")
        top.plot(t, ref * 1e3, "k", lw=0.6, alpha=0.6, label="reference")
        top.set_title(f"Fig. 5({letter}): {name} controlled, a step")
        top.set_ylabel(f"{name} [mm]")
        zoom.axhline(0, color="black", lw=0.5)
        zoom.set_title(f"final error of {name} (reference - {name}), zoomed", fontsize=9)
        zoom.set_ylabel("error [mm]")
        comp.set_title("compensating coordinate (not controlled)", fontsize=9)
        comp.set_ylabel(f"{r.coordinates[other[0]]} [mm]" if other else "")
        for ax in (top, zoom, comp):
            ax.set_xlabel("t [s]")
            ax.legend(fontsize=7)
    fig.tight_layout()
    figure_data.save(fig, os.path.join(out, "fig5_steps.png"), extra={
        "runs": [r.path for r in runs_a + runs_b]})
    plt.close(fig)


def fig6(out, runs):
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for r in runs:
        c = controlled_index(r)
        colour, ls = style(r)
        t, p, ref = r["time"], r["/operational/p"][:, c], r["/reference/p"][:, 0]
        axes[0].plot(t, p * 1e3, color=colour, ls=ls, lw=1.0, label=variant(r))
        axes[1].plot(t, (ref - p) * 1e3, color=colour, ls=ls, lw=1.0, label=variant(r))
    r = runs[0]
    name = r.coordinates[controlled_index(r)]
    axes[0].plot(r["time"], r["/reference/p"][:, 0] * 1e3, "k", lw=0.6, alpha=0.6,
                 label="reference")
    for ax in axes:
        figure_data.shade(ax, r["time"], r["brake"].max(axis=1) > 0, "brake engaged")
        ax.legend(fontsize=7)
    axes[0].set_ylabel(f"{name} [mm]")
    axes[0].set_title(f"Fig. 6: {name} tracks a constant-velocity rise and fall")
    axes[1].axhline(0, color="black", lw=0.5)
    axes[1].set_ylabel(f"error (reference - {name}) [mm]")
    axes[1].set_xlabel("t [s]")
    fig.tight_layout()
    figure_data.save(fig, os.path.join(out, "fig6_tracking.png"), extra={
        "runs": [r.path for r in runs]})
    plt.close(fig)


def rise_interval(r):
    """The first interval where the reference moves at a constant positive velocity."""
    t, pd = r["time"], r["/reference/pd"][:, 0]
    top = pd.max()
    rising = np.abs(pd - top) <= 0.02 * abs(top)
    k = np.nonzero(rising)[0]
    first = k[0]
    gaps = np.nonzero(np.diff(k) > 1)[0]
    last = k[gaps[0]] if gaps.size else k[-1]
    return t[first], t[last]


def fig7(out, r, every=0.05):
    cfg = r.config()
    lengths = pr.lengths_of(cfg)
    t, q = r["time"], r["/state/q"]
    braked = r["brake"].max(axis=1) > 0
    t0, t1 = rise_interval(r)
    step = max(1, int(round(every / (t[1] - t[0]))))
    shown = np.arange(0, len(t), step)
    shown = shown[(t[shown] <= t1 + 1e-9)]
    xs, ys = pr.link_points(q[shown], lengths)
    cmap = plt.get_cmap("viridis")
    norm = plt.Normalize(t[shown][0], t[shown][-1])
    fig, ax = plt.subplots(figsize=(6.5, 5.5))
    for k, s in enumerate(shown):
        brake_on = braked[s]
        ax.plot(xs[k], ys[k], "--" if brake_on else "-", marker="o", ms=2.5,
                color=cmap(norm(t[s])), lw=1.0,
                label=("braked acceleration" if brake_on else "constant-velocity rise")
                if k == 0 or brake_on != braked[shown[k - 1]] else "_")
    tip_x, tip_y = pr.link_points(q[t <= t1 + 1e-9], lengths)
    ax.plot(tip_x[:, -1], tip_y[:, -1], color="tab:red", lw=0.8, label="tip path")
    sm = plt.cm.ScalarMappable(norm=norm, cmap=cmap)
    bar = fig.colorbar(sm, ax=ax)
    bar.set_label("t [s]")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"Fig. 7: the arm every {every * 1e3:.0f} ms until the rise ends at {t1:.2f} s",
                 fontsize=9)
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    figure_data.save(fig, os.path.join(out, "fig7_stick.png"), extra={
        "run": r.path, "rise": [float(t0), float(t1)], "sticks": [float(t[s]) for s in shown],
        "braked_sticks": int(braked[shown].sum())})
    plt.close(fig)


def periods(r):
    """Fig. 2's periods from the brakes: (i) braked, (ii) released, (iii) braked again."""
    braked = r["brake"].max(axis=1) > 0
    edges = np.nonzero(np.diff(braked.astype(int)))[0] + 1
    bounds = np.concatenate([[0], edges, [len(braked)]])
    return [(int(a), int(b)) for a, b in zip(bounds[:-1], bounds[1:])]


def fig2(out, runs, every=0.1):
    r = runs[0]
    cfg = r.config()
    lengths = pr.lengths_of(cfg)
    t, q = r["time"], r["/state/q"]
    parts = periods(r)
    names = ["(i) brake on", "(ii) brake off", "(iii) brake on"]
    colours = ["tab:red", "tab:blue", "tab:green"]
    fig, (ax, angles) = plt.subplots(1, 2, figsize=(11, 4.8))
    for k, (a, b) in enumerate(parts[:3]):
        step = max(1, int(round(every / (t[1] - t[0]))))
        idx = np.unique(np.r_[np.arange(a, b, step), b - 1])
        xs, ys = pr.link_points(q[idx], lengths)
        for m in range(len(idx)):
            ax.plot(xs[m], ys[m], "-o", ms=2, lw=0.9, color=colours[k],
                    label=f"{names[k]}: {t[a]:.2f}-{t[b - 1]:.2f} s" if m == 0 else "_")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"Fig. 2: point-to-point, sticks every {every:g} s", fontsize=9)
    ax.legend(fontsize=7)
    for rr in runs:
        colour, ls = style(rr)
        for j in range(rr["q"].shape[1]):
            angles.plot(rr["time"], rr["/state/q"][:, j], ls=ls, lw=1.0,
                        label=f"q{j + 1} ({variant(rr)})")
    for k, (a, b) in enumerate(parts[:3]):
        p = angles.axvspan(t[a], t[b - 1], color=colours[k], alpha=0.08, label=names[k])
        p.set_gid(f"span:{names[k]}")
    goal = (cfg.get("controller") or {}).get("goal")
    if goal:
        for j, g in enumerate(goal):
            angles.axhline(g, color="black", lw=0.5, ls=":", label="goals" if j == 0 else "_")
    angles.set_xlabel("t [s]")
    angles.set_ylabel("joint angle [rad]")
    angles.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    figure_data.save(fig, os.path.join(out, "fig2_ptp.png"), extra={
        "runs": [x.path for x in runs],
        "periods": [[float(t[a]), float(t[b - 1])] for a, b in parts]})
    plt.close(fig)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True)
    for role in ("fig5a", "fig5b", "fig6", "fig2"):
        ap.add_argument(f"--{role}", nargs="+", default=[])
    ap.add_argument("--map")
    ap.add_argument("--pose", action="append", default=[], help="LABEL=Q1,Q2 (rad)")
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    read = lambda paths: [pr.read(p) for p in paths]  # noqa: E731
    if a.fig5a or a.fig5b:
        fig5(a.out, read(a.fig5a), read(a.fig5b))
    if a.fig6:
        runs = read(a.fig6)
        fig6(a.out, runs)
        fig7(a.out, runs[0])
    if a.fig2:
        fig2(a.out, read(a.fig2))
    if a.map:
        poses = []
        for p in a.pose:
            label, values = p.split("=", 1)
            poses.append((label, np.array([float(v) for v in values.split(",")])))
        fig, extra = plot.singularity_figure(a.map, poses, order=("y", "x"))
        figure_data.save(fig, os.path.join(a.out, "fig8_singularity.png"),
                         extra=dict(extra, poses=[[l, list(map(float, q))] for l, q in poses]))
        plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
