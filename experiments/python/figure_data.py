"""Figures that can be checked: every PNG is saved with a JSON twin describing what was drawn.

    from figure_data import save
    save(fig, "out/run.png")  # writes out/run.png and out/run.png.json

The twin is read back from the matplotlib objects themselves (not from the data the script meant
to draw): per panel its title, axis labels and scales, and per line its label, number of points
and the ranges of its x and y data; shaded spans, vertical and horizontal marks, scatter points,
box plots and images are listed too. Tests assert properties of a figure on this record, which
is exact where pixels are not.
"""
import json

import numpy as np
from matplotlib.collections import PathCollection
from matplotlib.patches import Polygon, Rectangle


def _range(values):
    v = np.asarray(values, dtype=float).ravel()
    v = v[np.isfinite(v)]
    return [float(v.min()), float(v.max())] if v.size else [None, None]


def _line(line):
    x, y = line.get_xdata(), line.get_ydata()
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    entry = {"label": line.get_label(), "points": int(y.size), "x": _range(x), "y": _range(y)}
    if x.size == 2 and x[0] == x[1]:
        entry["kind"] = "vertical"
    elif y.size == 2 and y[0] == y[1]:
        entry["kind"] = "horizontal"
    else:
        entry["kind"] = "line"
    if y.size <= 4:
        entry["x_values"] = [float(v) for v in x]
        entry["y_values"] = [float(v) for v in y]
    return entry


def describe_axes(ax):
    panel = {
        "title": ax.get_title(),
        "xlabel": ax.get_xlabel(),
        "ylabel": ax.get_ylabel(),
        "xscale": ax.get_xscale(),
        "yscale": ax.get_yscale(),
        "xlim": [float(v) for v in ax.get_xlim()],
        "ylim": [float(v) for v in ax.get_ylim()],
        "lines": [_line(l) for l in ax.get_lines() if not (l.get_gid() or "").startswith("box")],
        "spans": [],
        "points": [],
        "texts": [t.get_text() for t in ax.texts],
        "images": len(ax.images),
        "boxes": [{"x": float(np.mean(l.get_xdata())), "median": float(l.get_ydata()[0])}
                  for l in ax.get_lines() if l.get_gid() == "box:median"],
    }
    for p in ax.patches:
        gid = p.get_gid() or ""
        if isinstance(p, (Polygon, Rectangle)) and gid.startswith("span:"):
            xy = np.asarray(p.get_path().transformed(p.get_patch_transform()).vertices
                            if isinstance(p, Rectangle) else p.get_xy())
            panel["spans"].append({"label": gid[5:], "x": _range(xy[:, 0])})
    for c in ax.collections:
        if isinstance(c, PathCollection):
            off = np.asarray(c.get_offsets(), dtype=float)
            if off.size:
                panel["points"].append({"label": c.get_label(), "count": int(off.shape[0]),
                                        "x": _range(off[:, 0]), "y": _range(off[:, 1]),
                                        "xy": off[:50].tolist()})
    leg = ax.get_legend()
    panel["legend"] = [t.get_text() for t in leg.get_texts()] if leg else []
    return panel


def describe(fig):
    return {"title": fig._suptitle.get_text() if fig._suptitle else "",
            "panels": [describe_axes(ax) for ax in fig.axes if ax.get_label() != "<colorbar>"],
            "colorbars": [ax.get_ylabel() or ax.get_xlabel() for ax in fig.axes
                          if ax.get_label() == "<colorbar>"]}


def shade(ax, t, mask, label):
    """Shade the intervals of t where mask holds (gid "span:<label>", the first one in the legend)."""
    mask = np.asarray(mask, dtype=bool)
    if not mask.any():
        return 0
    edges = np.diff(np.concatenate([[0], mask.astype(int), [0]]))
    starts, ends = np.nonzero(edges == 1)[0], np.nonzero(edges == -1)[0] - 1
    for k, (a, b) in enumerate(zip(starts, ends)):
        p = ax.axvspan(t[a], t[b], color="0.88", zorder=0, label=label if k == 0 else "_")
        p.set_gid(f"span:{label}")
    return len(starts)


def boxes(ax, groups, positions, **style):
    """A box plot whose boxes the record lists (x position and median of each)."""
    bp = ax.boxplot(groups, positions=positions, widths=0.6, manage_ticks=False, **style)
    for key, artists in bp.items():
        for a in artists:
            a.set_gid("box:median" if key == "medians" else "box")
    return bp


def save(fig, path, dpi=110, extra=None):
    record = describe(fig)
    if extra:
        record.update(extra)
    fig.savefig(path, dpi=dpi)
    with open(path + ".json", "w") as f:
        json.dump(record, f, indent=1)
    return record
