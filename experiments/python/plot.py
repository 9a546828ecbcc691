#!/usr/bin/python3
"""`passivearm plot`: figures chosen from what each file holds.

    /usr/bin/python3 plot.py -o DIR INPUT...
    /usr/bin/python3 plot.py --to FILE.png INPUT     (one input, one figure)

INPUT is any of
  a result or imported log (schema passivearm/1)  -> DIR/<stem>.png: joint angles, the controlled
      and the compensating coordinates with their references, the error (log scale), torque
      commanded and applied with its limit, the singularity measure with its thresholds, the
      adaptation estimates beside the truth; brake phases shaded, controller switches marked
  a fit (passivearm-fit/1)                       -> held-out torque measured vs predicted,
      residuals, every estimate with ±2σ beside its starting value
  a singularity map (passivearm-singularity/1)   -> one joint-space panel per choice of controlled
      coordinates, and the workspace (2-link arms), the map's rest pose marked
  a sweep folder or its summary.csv              -> one box plot per cell and metric, the paper's
      value beside
  a table written by `passivearm table --format csv` -> mean ± std per cell and metric
  an error budget (`passivearm budget`, budget.csv) -> one bar per variant and load, ± std
Every PNG has a JSON twin (<png>.json, figure_data.py) with the data drawn. Exit 2 names an
input that is none of these.
"""
import argparse
import csv
import math
import multiprocessing
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figure_data  # noqa: E402
import passivearm_results as pr  # noqa: E402


class BadInput(Exception):
    pass


def text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def scale_of(unit):
    """Display factor and unit: lengths in mm, the rest as stored."""
    unit = (unit or "").strip()
    return (1e3, "mm") if unit == "m" else (1.0, unit)


def column_units(r, key, n):
    u = [s.strip() for s in (r.units.get(key) or "").split(",")]
    return (u * n)[:n] if len(u) == 1 else (u + [""] * n)[:n]


def torque_limits(cfg, n):
    """The tightest of the controller's and the drive's limits per joint (inf where none)."""
    limits = np.full(n, np.inf)
    for section in ("controller", "actuator"):
        lim = (cfg.get(section) or {}).get("torque_limit") or []
        if lim:
            lim = np.broadcast_to(np.asarray(lim, dtype=float), (n,)) if len(lim) in (1, n) else []
            limits = np.minimum(limits, lim) if len(lim) else limits
    return limits


def phases(index_column):
    """[(start, end, coordinate index)] of the runs of equal values (end exclusive)."""
    change = np.nonzero(np.diff(index_column))[0] + 1
    starts = np.concatenate([[0], change])
    ends = np.concatenate([change, [len(index_column)]])
    return [(int(a), int(b), int(index_column[a])) for a, b in zip(starts, ends)]


def run_figure(r):
    cfg = r.config()
    t = r["time"]
    n = r["q"].shape[1]
    braked = r["brake"].max(axis=1) > 0
    active = pr.active_of(cfg) if cfg else np.abs(r["tau"]).max(axis=0) > 0
    has_op = "/operational/p" in r and "/reference/coordinate" in r
    panels = ["joints"]
    if has_op:
        panels += ["controlled", "compensating", "error"]
    panels.append("torque")
    if "/diagnostics/singularity" in r and np.isfinite(r["/diagnostics/singularity"]).any():
        panels.append("singularity")
    if "/adaptation/theta" in r:
        panels.append("adaptation")
    fig, axes = plt.subplots(len(panels), 1, figsize=(9, 2.1 * len(panels) + 0.8), sharex=True,
                             squeeze=False)
    ax = dict(zip(panels, axes[:, 0]))
    switches = []
    if has_op:
        coords = r.coordinates
        p = r["/operational/p"]
        pm = r["/measured/p"] if "/measured/p" in r else None
        units = column_units(r, "/operational/p", p.shape[1])
        index = r["/reference/coordinate"]
        ref = r["/reference/p"]
        controlled_any = np.zeros((len(t), p.shape[1]), dtype=bool)
        for j in range(index.shape[1]):
            for a, b, c in phases(index[:, j]):
                k, u = scale_of(units[c])
                controlled_any[a:b, c] = True
                seg = slice(a, b)
                ax["controlled"].plot(t[seg], p[seg, c] * k, lw=1.0,
                                      label=f"{coords[c]} ({u}), true")
                ax["controlled"].plot(t[seg], ref[seg, j] * k, "k--", lw=0.8,
                                      label=f"{coords[c]} reference")
                err = np.abs(ref[seg, j] - p[seg, c]) * k
                ax["error"].plot(t[seg], np.maximum(err, 1e-12), lw=0.9,
                                 label=f"|{coords[c]} error| true ({u})")
                if pm is not None:
                    errm = np.abs(ref[seg, j] - pm[seg, c]) * k
                    ax["error"].plot(t[seg], np.maximum(errm, 1e-12), lw=0.7, alpha=0.7,
                                     label=f"|{coords[c]} error| measured ({u})")
                if a > 0:
                    switches.append((t[a], coords[c]))
        for c in range(p.shape[1]):
            k, u = scale_of(units[c])
            comp = np.where(controlled_any[:, c], np.nan, p[:, c] * k)
            if np.isfinite(comp).any():
                ax["compensating"].plot(t, comp, lw=1.0, label=f"{coords[c]} ({u})")
        ax["controlled"].set_ylabel("controlled")
        ax["compensating"].set_ylabel("compensating")
        ax["error"].set_yscale("log")
        ax["error"].set_ylabel("|error|")
    q = r["/state/q"] if "/state/q" in r else r["q"]
    for j in range(n):
        ax["joints"].plot(t, q[:, j], lw=1.0,
                          label=f"q{j + 1} ({'active' if active[j] else 'passive'}) [rad]")
    ax["joints"].set_ylabel("joint angle")
    tau_ax = ax["torque"]
    limits = torque_limits(cfg, n) if cfg else np.full(n, np.inf)
    for j in np.nonzero(active)[0]:
        line, = tau_ax.plot(t, r["tau"][:, j], lw=0.9, label=f"tau{j + 1} commanded")
        if "/control/tau_applied" in r:
            tau_ax.plot(t, r["/control/tau_applied"][:, j], lw=0.7, ls="--", color=line.get_color(),
                        label=f"tau{j + 1} applied")
        if "/measured/tau" in r:
            tau_ax.plot(t, r["/measured/tau"][:, j], lw=0.7, ls=":", color=line.get_color(),
                        label=f"tau{j + 1} measured")
        if np.isfinite(limits[j]):
            for s in (1, -1):
                tau_ax.axhline(s * limits[j], color=line.get_color(), lw=0.6, ls="-.",
                               label=f"tau{j + 1} limit" if s > 0 else "_")
    tau_ax.set_ylabel("torque [N m]")
    if "singularity" in ax:
        s_ax = ax["singularity"]
        s_ax.plot(t, r["/diagnostics/singularity"], lw=0.9, label="normalised coupling measure")
        ctl = (cfg or {}).get("controller") or {}
        if "singularity_threshold" in ctl:
            s_ax.axhline(ctl["singularity_threshold"], color="tab:red", lw=0.7,
                         label=f"refuses below {ctl['singularity_threshold']:g}")
        if ctl.get("singularity_policy", "stop") != "stop" and "act_threshold" in ctl:
            s_ax.axhline(ctl["act_threshold"], color="tab:orange", lw=0.7, ls="--",
                         label=f"policy {ctl['singularity_policy']} acts below "
                               f"{ctl['act_threshold']:g}")
        s_ax.set_yscale("log")
        s_ax.set_ylabel("singularity")
    if "adaptation" in ax:
        a_ax = ax["adaptation"]
        theta = r["/adaptation/theta"]
        names = r.attribute("/adaptation", "names") or [f"theta{i}" for i in range(theta.shape[1])]
        truth = r["/adaptation/truth"] if "/adaptation/truth" in r else None
        units = column_units(r, "/adaptation/theta", theta.shape[1])
        for i, name in enumerate(names):
            line, = a_ax.plot(t, theta[:, i], lw=1.0, label=f"{name} estimate ({units[i]})")
            if truth is not None and np.isfinite(truth[i]):
                a_ax.axhline(truth[i], color=line.get_color(), ls="--", lw=0.8,
                             label=f"{name} truth {truth[i]:.4g}")
        a_ax.set_ylabel("adapted")
    for a in ax.values():
        figure_data.shade(a, t, braked, "brake engaged")
        for ts, name in switches:
            a.axvline(ts, color="tab:purple", lw=0.8, ls=":",
                      label=f"switch to {name} at {ts:.3f} s" if a is axes[0, 0] else "_")
        if a.lines:
            a.legend(fontsize=7, loc="best", ncol=2)
    axes[-1, 0].set_xlabel("t [s]")
    status = r.attrs.get("status", "")
    title = f"{name_of(r.path)}: {cfg.get('description', '') if cfg else 'imported log'}"
    fig.suptitle(f"{title}\nstatus {status}" + (f": {r.attrs['message']}" if r.attrs.get("message")
                                                  else ""), fontsize=9)
    # Fixed margins: tight_layout measures every tick label and took half of the time.
    height = fig.get_figheight()
    fig.subplots_adjust(left=0.09, right=0.98, bottom=0.5 / height, top=1 - 0.75 / height,
                        hspace=0.12)
    return fig, {"kind": "run", "switches": [[float(ts), name] for ts, name in switches]}


def fit_figure(path):
    with h5py.File(path, "r") as f:
        names = [text(n) for n in f.attrs["names"]]
        value = f["/estimates/value"][()]
        std = f["/estimates/std"][()]
        start = f["/estimates/start"][()] if "/estimates/start" in f else None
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
        for b in np.nonzero(np.diff(series["piece"][sel]))[0]:
            ax.axvline(b + 0.5, color="tab:red", lw=0.5, alpha=0.6)
        ax.set_ylabel(f"tau{j + 1} [N m]")
        ax.set_title(f"held-out torque, joint {j + 1}", fontsize=9)
        ax.legend(loc="upper right", fontsize=8)
        res = fig.add_subplot(grid[2 * k + 1], sharex=ax)
        res.plot(x, predicted - measured, color="tab:blue", lw=0.6, label="fitted - measured")
        res.axhline(0, color="black", lw=0.5)
        res.set_ylabel("residual [N m]")
        res.set_xlabel("held-out row (recording order; red: a new recording or piece)")
    ax = fig.add_subplot(grid[-1])
    # Relative to the estimate, so that entries of different units share an axis.
    scale = np.where(value != 0, np.abs(value), 1.0)
    idx = np.arange(len(names))
    ax.errorbar(idx, value / scale, yerr=2 * std / scale, fmt="o", color="tab:blue", capsize=3,
                label="estimate ± 2σ")
    if start is not None:
        ax.plot(idx + 0.15, start / scale, "s", color="tab:gray", label="start")
    for i, (v, s) in enumerate(zip(value, std)):
        ax.annotate(f"{v:.4g}\n±{2 * s:.2g}", (i, 1), textcoords="offset points", xytext=(0, 8),
                    ha="center", fontsize=7)
    ax.set_xticks(idx)
    ax.set_xticklabels(names, rotation=45, fontsize=8)
    ax.set_ylabel("relative to the estimate")
    ax.set_title(f"fitted entries ({status})", fontsize=9)
    ax.legend(fontsize=8)
    fig.suptitle(name_of(path), fontsize=10)
    fig.tight_layout()
    return fig, {"kind": "fit", "names": names}


def singularity_figure(path, poses=(), order=()):
    """Fig. 8: one joint-space panel per choice, (a), (b), ..., and the workspace; the choices
    named in `order` first."""
    with h5py.File(path, "r") as f:
        choices = [text(c) for c in f.attrs["choices"]]
        choices = [c for c in order if c in choices] + [c for c in choices if c not in order]
        a = f["/joint_space/axis_a"][()]
        b = f["/joint_space/axis_b"][()]
        js = f["/joint_space"]
        joints = [text(j) for j in js.attrs["joints"]] if "joints" in js.attrs else ["q1", "q2"]
        rest = js["rest"][()] if "rest" in js else None
        maps = {c: f[f"/joint_space/{c}/det_m2h1"][()] * f[f"/joint_space/{c}/det_j"][()]
                for c in choices}
        ws = None
        if "workspace" in f:
            ws = {"x": f["/workspace/axis_x"][()], "y": f["/workspace/axis_y"][()]}
            for e in ("elbow_positive", "elbow_negative"):
                for c in choices:
                    g = f[f"/workspace/{e}/{c}"]
                    ws[(e, c)] = g["det_m2h1"][()] * g["det_j"][()]
    two_link = rest is None or len(rest) == 2
    names = {joints[0]: "phi", joints[1]: "psi"} if two_link else {}
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    cols = len(choices) + (1 if ws else 0)
    fig, axes = plt.subplots(1, cols, figsize=(5.2 * cols, 5), squeeze=False)
    marks = list(poses)
    if not marks and rest is not None:
        marks = [("rest pose", rest[[int(joints[0][1:]) - 1, int(joints[1][1:]) - 1]])]
    for k, c in enumerate(choices):
        ax = axes[0, k]
        # det(M2 H1) det J: the zeros of det(M2 H1) without the sign flip through the pole.
        ax.contour(b, a, maps[c], levels=[0.0], colors=colours[k % len(colours)], linewidths=1.2)
        for other, m in maps.items():
            if other != c:
                ax.contour(b, a, m, levels=[0.0], colors="0.75", linewidths=0.8)
        for label, pose in marks:
            ax.scatter([pose[1]], [pose[0]], marker="o", s=30, zorder=3, label=label)
        ax.set_xlabel(f"{joints[1]}" + (f" ({names[joints[1]]})" if names else "") + " [rad]")
        ax.set_ylabel(f"{joints[0]}" + (f" ({names[joints[0]]})" if names else "") + " [rad]")
        ax.set_title(f"({chr(ord('a') + k)}) {c} controlled: det(M2 H1) = 0")
        handles = [Line2D([], [], color=colours[k % len(colours)], label=f"{c} controlled")]
        if len(maps) > 1:
            handles.append(Line2D([], [], color="0.75", label="the other choices"))
        ax.legend(handles=handles + ax.collections[-len(marks):] if marks else handles,
                  fontsize=7, loc="upper right")
    if ws:
        ax = axes[0, -1]
        handles = []
        for e, style in (("elbow_positive", "-"), ("elbow_negative", "--")):
            for k, c in enumerate(choices):
                ax.contour(ws["x"], ws["y"], ws[(e, c)].T, levels=[0.0],
                           colors=colours[k % len(colours)], linestyles=style, linewidths=1.0)
                handles.append(Line2D([], [], color=colours[k % len(colours)], linestyle=style,
                                      label=f"{c} controlled, {e.replace('_', ' ')}"))
        ax.add_patch(plt.Circle((0, 0), ws["x"][-1], fill=False, color="0.6"))
        ax.set_aspect("equal")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_title("the same over the workspace")
        ax.legend(handles=handles, fontsize=7, loc="lower left")
    fig.tight_layout()
    return fig, {"kind": "singularity", "choices": choices}


def read_summary(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows or "status" not in rows[0]:
        raise BadInput(f"{path}: expected a sweep summary.csv, got no rows or no status column")
    return rows


def number(s):
    try:
        return float(s)
    except (TypeError, ValueError):
        return math.nan


def sweep_figure(path):
    """Box plots: one panel per metric; a box per scenario x variant; the paper's value beside."""
    rows = read_summary(path)
    header = list(rows[0].keys())
    grid_axes = [h[5:] for h in header if h.startswith("axis:")]
    by, variants = grid_axes[:1], grid_axes[1:]
    metrics = [h for h in header if "[" in h or h.startswith("adaptation_")]
    metrics = [m for m in metrics if not m.startswith("paper:")]
    metrics = [m for m in metrics if any(math.isfinite(number(r[m])) for r in rows)]
    metrics = [m for m in metrics if np.ptp([number(r[m]) for r in rows
                                             if math.isfinite(number(r[m]))]) > 0 or
               any(number(r[m]) != 0 for r in rows)]
    if not metrics:
        raise BadInput(f"{path}: expected metric columns with values, got none")
    ok = [r for r in rows if r["status"] == "ok"]
    scen = sorted({tuple(r["axis:" + a] for a in by) for r in rows})
    var = sorted({tuple(r["axis:" + a] for a in variants) for r in rows})
    fig, axes = plt.subplots(len(metrics), 1, figsize=(max(6, 1.6 * len(scen) * len(var) + 2),
                                                      2.6 * len(metrics) + 0.6), squeeze=False)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, m in zip(axes[:, 0], metrics):
        base = m.split("[")[0]
        unit_scale = 1e3 if base in ("steady_state_error_measured", "steady_state_error_true",
                                     "rms_tracking_error") and "[q" not in m else 1.0
        ticks, labels = [], []
        for i, s in enumerate(scen):
            for k, v in enumerate(var):
                x = i * (len(var) + 1) + k
                cell = [number(r[m]) * unit_scale for r in ok
                        if tuple(r["axis:" + a] for a in by) == s and
                        tuple(r["axis:" + a] for a in variants) == v]
                cell = [c for c in cell if math.isfinite(c)]
                if cell:
                    figure_data.boxes(ax, [cell], [x], patch_artist=True,
                                      boxprops={"facecolor": colours[k % len(colours)],
                                                "alpha": 0.5})
                ticks.append(x)
                labels.append(" / ".join(s + v))
            paper = [number(r.get("paper:" + m)) for r in rows
                     if tuple(r["axis:" + a] for a in by) == s]
            paper = [p for p in paper if math.isfinite(p)]
            if paper:
                x = i * (len(var) + 1) + len(var) - 0.4
                ax.scatter([x], [paper[0] * unit_scale], marker="*", s=80, color="black",
                           zorder=3, label="paper" if i == 0 or not ax.collections[:-1] else "_")
        ax.set_xticks(ticks)
        ax.set_xticklabels(labels, fontsize=7, rotation=20)
        ax.set_ylabel(m + (" [mm]" if unit_scale == 1e3 else ""), fontsize=8)
        if ax.collections:
            ax.legend(fontsize=7)
    failed = len(rows) - len(ok)
    fig.suptitle(f"{path}: {len(rows)} runs, {failed} failed (not in the boxes)", fontsize=9)
    fig.tight_layout()
    return fig, {"kind": "sweep", "metrics": metrics, "runs": len(rows), "failed": failed}


def table_figure(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if len(rows) < 2 or rows[0][-1] != "runs":
        raise BadInput(f"{path}: expected a table from `passivearm table --format csv`, got "
                       f"columns {rows[0][:3] if rows else []}")
    head = rows[0]
    first = 2 if head[1] == "paper" else 1
    cells = [(i, h.split(": ", 1) if ": " in h else ("", h)) for i, h in enumerate(head)
             if i >= first and h != "runs"]
    metrics = sorted({m for _, (_, m) in cells}, key=[m for _, (_, m) in cells].index)
    variants = sorted({v for _, (v, _) in cells}, key=[v for _, (v, _) in cells].index)
    fig, axes = plt.subplots(len(metrics), 1, figsize=(8, 2.4 * len(metrics) + 0.6),
                             squeeze=False)
    for ax, m in zip(axes[:, 0], metrics):
        for k, v in enumerate(variants):
            col = [i for i, (vv, mm) in cells if vv == v and mm == m]
            if not col:
                continue
            mean, std = [], []
            for row in rows[1:]:
                parts = row[col[0]].split(" +- ")
                mean.append(number(parts[0]))
                std.append(number(parts[1]) if len(parts) > 1 else 0.0)
            x = np.arange(len(rows) - 1) + 0.15 * (k - (len(variants) - 1) / 2)
            ax.errorbar(x, mean, yerr=std, fmt="o", capsize=3, label=v or m)
        ax.set_xticks(np.arange(len(rows) - 1))
        ax.set_xticklabels([r[0] for r in rows[1:]], fontsize=8)
        ax.set_ylabel(m, fontsize=8)
        ax.legend(fontsize=7)
    fig.suptitle(f"{path}: mean ± std per cell ({head[0]} rows)", fontsize=9)
    fig.tight_layout()
    return fig, {"kind": "table", "metrics": metrics}


def budget_figure(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise BadInput(f"{path}: expected an error budget with rows, got none")
    coordinates = list(dict.fromkeys(r["coordinate"] for r in rows))
    variants = list(dict.fromkeys(r["variant"] for r in rows))
    loads = list(dict.fromkeys(r["load_kg"] for r in rows))
    metres = all(c in ("x", "y") for c in coordinates)
    scale, unit = (1e3, "mm") if metres else (1.0, "")
    fig, axes = plt.subplots(1, len(coordinates), figsize=(5.5 * len(coordinates),
                                                          0.32 * len(variants) * len(loads) + 1.4),
                             squeeze=False)
    drawn = {}
    for ax, c in zip(axes[0], coordinates):
        height = 0.8 / len(loads)
        for k, load in enumerate(loads):
            mean, std = [], []
            for v in variants:
                match = [r for r in rows if r["coordinate"] == c and r["variant"] == v and
                         r["load_kg"] == load]
                mean.append(scale * number(match[0]["mean"]) if match else np.nan)
                std.append(scale * number(match[0]["std"]) if match else 0.0)
            y = np.arange(len(variants)) + height * (k - (len(loads) - 1) / 2)
            label = "nominal" if number(load) == 0 else f"+{load} kg at the tip"
            ax.barh(y, mean, height=height, xerr=std, capsize=2, label=label)
            drawn[f"{c} {label}"] = mean
        ax.set_yticks(np.arange(len(variants)))
        ax.set_yticklabels(variants, fontsize=8)
        ax.invert_yaxis()
        ax.set_xlabel(f"steady-state error of {c} ({unit})" if unit else f"steady-state error of {c}",
                      fontsize=8)
        ax.legend(fontsize=7)
    fig.suptitle(f"{path}: error budget (mean ± std over seeds)", fontsize=9)
    fig.tight_layout()
    return fig, {"kind": "budget", "variants": variants, "bars": drawn}


def name_of(path):
    return os.path.splitext(os.path.basename(os.path.normpath(path)))[0]


def kind_of(path):
    if os.path.isdir(path):
        if os.path.exists(os.path.join(path, "summary.csv")):
            return "sweep", os.path.join(path, "summary.csv")
        raise BadInput(f"{path}: expected a sweep folder with summary.csv, got a folder without")
    if h5py.is_hdf5(path):
        with h5py.File(path, "r") as f:
            schema = text(f.attrs.get("schema", ""))
        kinds = {"passivearm/1": "run", "passivearm-fit/1": "fit",
                 "passivearm-singularity/1": "singularity"}
        if schema in kinds:
            return kinds[schema], path
        if schema == "passivearm-sweep/1":
            return "sweep", os.path.join(os.path.dirname(path), "summary.csv")
        raise BadInput(f"{path}: expected schema passivearm/1, passivearm-fit/1, "
                       f"passivearm-singularity/1 or passivearm-sweep/1, got {schema!r}")
    with open(path, newline="", errors="replace") as f:
        first = f.readline()
    if first.startswith("index,name,status"):
        return "sweep", path
    if first.startswith("variant,sources,load_kg"):
        return "budget", path
    if first.rstrip().endswith(",runs"):
        return "table", path
    raise BadInput(f"{path}: expected an HDF5 result, fit or map, a sweep summary.csv, a table "
                   f"or a budget CSV, got neither")


def figure_for(path):
    kind, source = kind_of(path)
    if kind == "run":
        return run_figure(pr.read(source))
    if kind == "fit":
        return fit_figure(source)
    if kind == "singularity":
        return singularity_figure(source)
    if kind == "sweep":
        return sweep_figure(source)
    if kind == "budget":
        return budget_figure(source)
    return table_figure(source)


def draw(target):
    path, out = target
    fig, extra = figure_for(path)
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    figure_data.save(fig, out, extra=dict(extra, source=path))
    plt.close(fig)
    return f"{path} -> {out}"


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("-o", "--output", help="folder for <stem>.png (and .png.json)")
    ap.add_argument("--to", help="one figure to this PNG (one input)")
    ap.add_argument("inputs", nargs="+")
    a = ap.parse_args(argv)
    if bool(a.output) == bool(a.to):
        print("passivearm plot: expected -o DIR or --to FILE.png, got " +
              ("both" if a.output else "neither"), file=sys.stderr)
        return 2
    if a.to and len(a.inputs) != 1:
        print(f"passivearm plot: --to expected one input, got {len(a.inputs)}", file=sys.stderr)
        return 2
    targets = []
    try:  # Every input is recognised before anything is drawn.
        for path in a.inputs:
            if not os.path.exists(path):
                raise BadInput(f"{path}: expected an existing file or folder, got none")
            kind_of(path)
            out = a.to or os.path.join(a.output, name_of(path) + ".png")
            targets.append((path, out))
        if len({out for _, out in targets}) != len(targets):
            raise BadInput("expected inputs with different names, got two that would both write "
                           "the same figure")
        jobs = min(len(targets), os.cpu_count() or 1)
        if jobs > 1:  # figures are independent: one process per core
            with multiprocessing.get_context("fork").Pool(jobs) as pool:
                for line in pool.imap(draw, targets):
                    print(line, flush=True)
        else:
            for target in targets:
                print(draw(target), flush=True)
    except (BadInput, pr.SchemaError, OSError, KeyError) as e:
        print(f"passivearm plot: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
