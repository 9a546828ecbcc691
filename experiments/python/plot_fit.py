#!/usr/bin/python3
"""Figure of a `passivearm fit` result: held-out torque, residuals, estimates with ±2σ.

Usage: plot_fit.py FIT.h5 OUT.png

Top rows, per driven joint: the held-out measured torque (zero-phase filtered) against the
fitted model's and the starting model's prediction through the same filter, rows in recording
order (vertical lines: a new recording or gap-free piece), and the residual of the fit. Bottom:
each fitted entry with its ±2σ interval, relative to its own value (1 = the estimate), so that
entries of different units share an axis. Without held-out data only the bottom panel is drawn.
"""
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def main():
    path, out = sys.argv[1:3]
    with h5py.File(path, "r") as f:
        names = [text(n) for n in f.attrs["names"]]
        value = f["/estimates/value"][()]
        std = f["/estimates/std"][()]
        status = text(f.attrs["status"])
        series = None
        if "/validation/series" in f:
            g = f["/validation/series"]
            series = {k: g[k][()] for k in ("time", "joint", "piece", "measured", "predicted",
                                            "predicted_start")}
            nrms = f["/validation/nrms_fitted"][()]
            nrms_start = f["/validation/nrms_start"][()]
    joints = sorted(set(series["joint"].tolist())) if series is not None else []
    rows = 2 * len(joints) + 1
    fig = plt.figure(figsize=(11, 2.4 * rows + 1))
    grid = fig.add_gridspec(rows, 1, height_ratios=[3, 1.3] * len(joints) + [3])
    for k, j in enumerate(joints):
        sel = series["joint"] == j
        x = np.arange(sel.sum())
        measured, predicted = series["measured"][sel], series["predicted"][sel]
        ax = fig.add_subplot(grid[2 * k])
        ax.plot(x, measured, color="black", lw=0.8, label="measured (filtered)")
        ax.plot(x, series["predicted_start"][sel], color="tab:gray", lw=0.7, ls="--",
                label=f"starting model, NRMS {nrms_start[k]:.3f}")
        ax.plot(x, predicted, color="tab:blue", lw=0.8, label=f"fitted, NRMS {nrms[k]:.3f}")
        breaks = np.nonzero(np.diff(series["piece"][sel]))[0]
        for b in breaks:
            ax.axvline(b + 0.5, color="tab:red", lw=0.5, alpha=0.6)
        ax.set_ylabel(f"tau{j + 1} (N m)")
        ax.legend(loc="upper right", fontsize=8)
        if k == 0:
            ax.set_title(f"held-out torque ({path}, status {status})", fontsize=10)
        res = fig.add_subplot(grid[2 * k + 1], sharex=ax)
        res.plot(x, predicted - measured, color="tab:blue", lw=0.6)
        res.axhline(0, color="black", lw=0.5)
        res.set_ylabel("residual")
        res.set_xlabel("held-out row (recording order)")
    ax = fig.add_subplot(grid[-1])
    rel = np.where(value != 0, 2 * std / np.abs(np.where(value != 0, value, 1)), np.nan)
    idx = np.arange(len(names))
    ax.errorbar(idx, np.ones(len(names)), yerr=np.nan_to_num(rel, nan=0.0), fmt="o",
                color="tab:blue", capsize=3)
    for i, (v, s) in enumerate(zip(value, std)):
        ax.annotate(f"{v:.4g}\n±{2 * s:.2g}", (i, 1), textcoords="offset points", xytext=(0, 8),
                    ha="center", fontsize=7)
    ax.axhline(1, color="black", lw=0.5)
    ax.set_xticks(idx)
    ax.set_xticklabels(names, rotation=45, fontsize=8)
    ax.set_ylabel("estimate ± 2σ (relative)")
    ax.set_title("fitted entries (value and 2σ above each point)", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


main()
