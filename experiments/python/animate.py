#!/usr/bin/python3
"""`passivearm animate`: the arm of a result moving.

    /usr/bin/python3 animate.py RESULT.h5 -o FILE.gif|FILE.mp4 [--speed S] [--fps F]

Links as lines, joints as dots coloured by brake state (grey released, red braked; active joints
filled, passive ones hollow), the tip's path so far, and the reference point where the run
controls both tip coordinates or one (a line at the reference value). Time runs at S x real time
(default 1): the frames are F per second of video (default 25), each showing the sample nearest
its instant. GIF through Pillow, MP4 through ffmpeg (Debian packages python3-pil, ffmpeg). A
JSON twin FILE.json records the frame count, the frame times and the tip positions drawn.
"""
import argparse
import json
import os
import shutil
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.animation as animation  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import passivearm_results as pr  # noqa: E402


def frame_samples(t, speed, fps):
    """Sample index shown in each frame: the last sample at or before the frame's instant."""
    span = t[-1] - t[0]
    frames = max(1, int(np.floor(span / speed * fps + 1e-9)) + 1)
    instants = t[0] + np.arange(frames) * speed / fps
    return np.clip(np.searchsorted(t, instants + 1e-12, side="right") - 1, 0, len(t) - 1)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("result")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--speed", type=float, default=1.0)
    ap.add_argument("--fps", type=float, default=25.0)
    a = ap.parse_args(argv)

    def refuse(message):
        print(f"passivearm animate: error: {message}", file=sys.stderr)
        return 2

    ext = os.path.splitext(a.output)[1].lower()
    if ext not in (".gif", ".mp4"):
        return refuse(f"-o: expected a .gif or .mp4 file, got {a.output!r}")
    if not (a.speed > 0 and np.isfinite(a.speed)):
        return refuse(f"--speed: expected a number > 0, got {a.speed}")
    if not (0 < a.fps <= 100):
        return refuse(f"--fps: expected 0 < fps <= 100, got {a.fps}")
    if ext == ".mp4" and not shutil.which("ffmpeg"):
        return refuse("-o: expected ffmpeg on PATH for .mp4 (apt install ffmpeg), got none; "
                      "a .gif needs only Pillow")
    try:
        r = pr.read(a.result)
    except (pr.SchemaError, OSError) as e:
        return refuse(str(e))
    cfg = r.config()
    if not cfg:
        return refuse(f"{a.result}: expected a simulated result (its config holds the link "
                      "lengths), got an imported log without config")
    lengths, active = pr.lengths_of(cfg), pr.active_of(cfg)
    t = r["time"]
    q = r["/state/q"] if "/state/q" in r else r["q"]
    brake = r["brake"] > 0
    xs, ys = pr.link_points(q, lengths)
    idx = frame_samples(t, a.speed, a.fps)
    if len(idx) > 3000:
        return refuse(f"--speed: expected at most 3000 frames, got {len(idx)} "
                      f"({t[-1] - t[0]:.1f} s at {a.speed:g} x real time, {a.fps:g} frames/s)")

    ref = None
    if "/reference/p" in r and "/reference/coordinate" in r:
        names = r.coordinates
        ref = (r["/reference/p"], r["/reference/coordinate"], names)

    reach = lengths.sum()
    fig, ax = plt.subplots(figsize=(5.5, 5.5))
    ax.set_xlim(-1.1 * reach, 1.1 * reach)
    ax.set_ylim(-1.1 * reach, 1.1 * reach)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(os.path.splitext(os.path.basename(a.result))[0], fontsize=9)
    ax.plot(xs[:, -1], ys[:, -1], color="0.85", lw=0.8, zorder=0)
    path_line, = ax.plot([], [], color="tab:blue", lw=1.0, label="tip path")
    links, = ax.plot([], [], "-", color="black", lw=2.5, zorder=2)
    joints = ax.scatter(xs[0, :-1], ys[0, :-1], s=60, zorder=3, linewidths=1.5)
    ref_point, = ax.plot([], [], "x", color="tab:green", ms=9, mew=2, label="reference")
    ref_line = ax.axhline(np.nan, color="tab:green", lw=0.8, ls="--")
    ref_vline = ax.axvline(np.nan, color="tab:green", lw=0.8, ls="--")
    clock = ax.text(0.02, 0.96, "", transform=ax.transAxes, fontsize=9, va="top")
    ax.legend(loc="lower right", fontsize=7)

    def draw(frame):
        k = idx[frame]
        links.set_data(xs[k], ys[k])
        path_line.set_data(xs[: k + 1, -1], ys[: k + 1, -1])
        joints.set_offsets(np.c_[xs[k, :-1], ys[k, :-1]])
        edge = np.where(brake[k][:, None], [[0.85, 0.1, 0.1, 1]], [[0.35, 0.35, 0.35, 1]])
        face = np.where(active[:, None], edge, [[1, 1, 1, 1]])
        joints.set_edgecolors(edge)
        joints.set_facecolors(face)
        if ref is not None:
            p, coord, names = ref
            target = {names[int(coord[k, j])]: p[k, j] for j in range(coord.shape[1])}
            if "x" in target and "y" in target:
                ref_point.set_data([target["x"]], [target["y"]])
            ref_line.set_ydata([target.get("y", np.nan)] * 2)
            ref_vline.set_xdata([target.get("x", np.nan)] * 2)
        state = "braked " + ",".join(f"q{j + 1}" for j in np.nonzero(brake[k])[0]) \
            if brake[k].any() else "brakes released"
        clock.set_text(f"t = {t[k]:.2f} s  ({a.speed:g}x)  {state}")
        return links, path_line, joints, ref_point, clock

    anim = animation.FuncAnimation(fig, draw, frames=len(idx), blit=False)
    writer = animation.PillowWriter(fps=a.fps) if ext == ".gif" else \
        animation.FFMpegWriter(fps=a.fps, codec="libx264", extra_args=["-pix_fmt", "yuv420p"])
    out_dir = os.path.dirname(os.path.abspath(a.output))
    os.makedirs(out_dir, exist_ok=True)
    # Written beside the target and renamed, so that a failure never leaves a half file under its
    # name.
    tmp = os.path.join(out_dir, f".{os.path.basename(a.output)}.tmp.{os.getpid()}{ext}")
    try:
        anim.save(tmp, writer=writer, dpi=80)
        os.replace(tmp, a.output)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    record = {"frames": int(len(idx)), "fps": a.fps, "speed": a.speed,
              "times": [float(t[k]) for k in idx],
              "tip": [[float(xs[k, -1]), float(ys[k, -1])] for k in idx],
              "braked_frames": int(brake[idx].any(axis=1).sum())}
    with open(a.output + ".json", "w") as f:
        json.dump(record, f)
    print(f"{a.result} -> {a.output} ({len(idx)} frames, {t[-1] - t[0]:.2f} s at {a.speed:g}x)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
