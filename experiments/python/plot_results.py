#!/usr/bin/python3
"""Figures like the paper's from passivearm result files.

    /usr/bin/python3 plot_results.py --out DIR RESULT.h5...

Writes into DIR whatever the given results allow:
  fig5_steps.png          step responses of the controlled coordinate (Fig. 5), ideal and realistic
  fig6_tracking.png       reference and response of a tracking run (Fig. 6)
  fig7_stick.png          stick diagram of the arm during the tracking run (Fig. 7)
  torque_singularity.png  active-joint torque and the normalised singularity measure of every run
  stick_<name>.png        a stick diagram of every run with "ptp" in its name (Fig. 2)
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import passivearm_results as pr  # noqa: E402


def name_of(r):
    return os.path.splitext(os.path.basename(r.path))[0]


def controlled_name(r):
    idx = int(r["/reference/coordinate"][0, 0])
    return r.coordinates[idx], idx


def link_points(q, lengths):
    th = np.cumsum(q, axis=-1)
    xs = np.concatenate([np.zeros(q.shape[:-1] + (1,)), np.cumsum(lengths * np.cos(th), axis=-1)], axis=-1)
    ys = np.concatenate([np.zeros(q.shape[:-1] + (1,)), np.cumsum(lengths * np.sin(th), axis=-1)], axis=-1)
    return xs, ys


def lengths_of(r):
    import yaml  # Debian's python3-yaml comes with matplotlib's dependencies; fall back if absent
    cfg = yaml.safe_load(r.attrs["config"])
    return np.array([l["length"] for l in cfg["robot"]["links"]])


def safe_lengths(r):
    try:
        return lengths_of(r)
    except Exception:
        return np.full(r["q"].shape[1], 0.3)


def stick(ax, r, every=0.1, title=None):
    q = r["/state/q"] if "/state/q" in r else r["q"]
    t = r["time"]
    L = safe_lengths(r)
    step = max(1, int(round(every / (t[1] - t[0])))) if len(t) > 1 else 1
    xs, ys = link_points(q[::step], L)
    for k in range(xs.shape[0]):
        shade = 0.2 + 0.7 * k / max(1, xs.shape[0] - 1)
        ax.plot(xs[k], ys[k], "-o", color=(0.1, 0.2, shade), ms=2, lw=1)
    tip_x, tip_y = link_points(q, L)
    ax.plot(tip_x[:, -1], tip_y[:, -1], "r-", lw=0.8, label="tip")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title or name_of(r))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True)
    ap.add_argument("results", nargs="+")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    runs = {name_of(r): r for r in (pr.read(p) for p in a.results)}

    steps = [n for n in runs if n.startswith("fig5")]
    if steps:
        fig, axes = plt.subplots(1, 2, figsize=(10, 4))
        for ax, prefix in zip(axes, ("fig5a", "fig5b")):
            for n in sorted(steps):
                if not n.startswith(prefix):
                    continue
                r = runs[n]
                name, idx = controlled_name(r)
                ax.plot(r["time"], r["/operational/p"][:, idx] * 1e3, label=n)
            if ax.lines:
                ax.plot(r["time"], r["/reference/p"][:, 0] * 1e3, "k--", lw=0.8, label="reference")
                ax.set_title(f"Fig. 5{prefix[-1]}: {name} controlled")
                ax.set_xlabel("t [s]")
                ax.set_ylabel(f"{name} [mm]")
                ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(a.out, "fig5_steps.png"), dpi=120)
        plt.close(fig)

    tracking = [n for n in runs if n.startswith("fig6")]
    if tracking:
        fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
        shaded = False
        for n in sorted(tracking):
            r = runs[n]
            name, idx = controlled_name(r)
            axes[0].plot(r["time"], r["/operational/p"][:, idx] * 1e3, label=n)
            axes[1].plot(r["time"], (r["/reference/p"][:, 0] - r["/operational/p"][:, idx]) * 1e3, label=n)
            braked = r["brake"].max(axis=1) > 0
            if braked.any() and not shaded:
                axes[0].axvspan(r["time"][braked][0], r["time"][braked][-1], color="0.9", label="brake on")
                shaded = True
        axes[0].plot(r["time"], r["/reference/p"][:, 0] * 1e3, "k--", lw=0.8, label="reference")
        axes[0].set_ylabel(f"{name} [mm]")
        axes[0].set_title("Fig. 6: tracking a constant-velocity rise and fall")
        axes[0].legend(fontsize=7)
        axes[1].set_ylabel("error [mm]")
        axes[1].set_xlabel("t [s]")
        fig.tight_layout()
        fig.savefig(os.path.join(a.out, "fig6_tracking.png"), dpi=120)
        plt.close(fig)
        fig, ax = plt.subplots(figsize=(6, 5))
        stick(ax, runs[sorted(tracking)[0]], every=0.1, title="Fig. 7: motion of the arm (every 0.1 s)")
        fig.tight_layout()
        fig.savefig(os.path.join(a.out, "fig7_stick.png"), dpi=120)
        plt.close(fig)

    for n, r in runs.items():
        if "ptp" in n:
            fig, ax = plt.subplots(figsize=(6, 5))
            stick(ax, r, every=0.1, title=f"{n}: point-to-point (Fig. 2 style)")
            fig.tight_layout()
            fig.savefig(os.path.join(a.out, f"stick_{n}.png"), dpi=120)
            plt.close(fig)

    fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for n in sorted(runs):
        r = runs[n]
        axes[0].plot(r["time"], r["tau"][:, 0], lw=0.8, label=n)
        if "/diagnostics/singularity" in r:
            axes[1].plot(r["time"], r["/diagnostics/singularity"], lw=0.8, label=n)
    axes[0].set_ylabel("tau_1 [N m]")
    axes[1].set_ylabel("normalised measure")
    axes[1].set_xlabel("t [s]")
    axes[1].set_yscale("log")
    axes[0].legend(fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "torque_singularity.png"), dpi=120)
    plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main())
