#!/usr/bin/python3
"""Fig. 8-style maps of the dynamic singularity from `passivearm singularity` output.

    /usr/bin/python3 plot_singularity.py MAP.h5 OUT.png

Left: the zero-level curves of det(M2 H1) over the two varied joints, one colour per choice of
controlled coordinates, on the same axes (the paper's Fig. 8 shows that the curves for y and for
x controlled alternate). Right (2-link arms): the same curves over the workspace, both elbows.
"""
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
import numpy as np  # noqa: E402


def main(path, out):
    with h5py.File(path, "r") as f:
        choices = [c.decode() if isinstance(c, bytes) else c for c in f.attrs["choices"]]
        a = f["/joint_space/axis_a"][()]
        b = f["/joint_space/axis_b"][()]
        has_ws = "workspace" in f
        fig, axes = plt.subplots(1, 2 if has_ws else 1, figsize=(12 if has_ws else 6, 5.5), squeeze=False)
        colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
        ax = axes[0, 0]
        handles = []
        for k, name in enumerate(choices):
            # det(M2 H1) det J: the same zeros without the sign flip through the pole at sin psi = 0.
            g = f[f"/joint_space/{name}"]
            smooth = g["det_m2h1"][()] * g["det_j"][()]
            ax.contour(b, a, smooth, levels=[0.0], colors=colours[k % len(colours)], linewidths=1.2)
            handles.append(Line2D([], [], color=colours[k % len(colours)], label=f"{name} controlled"))
        ax.set_xlabel("q2 (psi) [rad]")
        ax.set_ylabel("q1 (phi) [rad]")
        ax.set_title("det(M2 H1) = 0 over joint space")
        ax.legend(handles=handles, fontsize=8, loc="upper right")
        if has_ws:
            x = f["/workspace/axis_x"][()]
            y = f["/workspace/axis_y"][()]
            ax = axes[0, 1]
            handles = []
            for e, style in (("elbow_positive", "-"), ("elbow_negative", "--")):
                for k, name in enumerate(choices):
                    g = f[f"/workspace/{e}/{name}"]
                    smooth = g["det_m2h1"][()] * g["det_j"][()]
                    ax.contour(x, y, smooth.T, levels=[0.0], colors=colours[k % len(colours)],
                               linestyles=style, linewidths=1.0)
                    handles.append(Line2D([], [], color=colours[k % len(colours)], linestyle=style,
                                          label=f"{name} controlled, {e.replace('_', ' ')}"))
            reach = x[-1]
            ax.add_patch(plt.Circle((0, 0), reach, fill=False, color="0.6"))
            ax.set_aspect("equal")
            ax.set_xlabel("x [m]")
            ax.set_ylabel("y [m]")
            ax.set_title("det(M2 H1) = 0 over the workspace")
            ax.legend(handles=handles, fontsize=7, loc="lower left")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2]))
