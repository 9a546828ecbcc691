#!/usr/bin/python3
"""A hardware profile for the paper's arm: error-source magnitudes found by a reproducible search
so that one set of values gives the paper's measured numbers at once (docs/hardware_profile.md).

    PYTHONPATH=build/experiments/python /usr/bin/python3 \\
        experiments/python/calibration/calibrate_hardware.py [--samples 120] [--write DIR]

Targets (Arai & Tachi 1991, §5): steady-state error of y 0.14 mm, and 0.24 mm with 0.5 kg at the
tip (Fig. 5a, nominal model); of x 0.08 and 0.18 mm (Fig. 5b); point-to-point positioning of the
passive joint with std 1.7e-4 rad and error below 1.3e-3 rad (Fig. 2). Free: the unmodelled
Coulomb friction of both joints, the passive joint's encoder counts and eccentricity, joint 1's
cogging (5000 periods per revolution: 50 per motor revolution through the 1:100 drive), and the
passive encoder's electrical noise. Fixed at the realistic configs' values: the motor encoder
and its noise (2e-6 rad), the velocity filter, the DAC, the drive noise (0.01 N m), the torque
limit (experiments/configs/README.md).

Procedure: a seeded random search in log space (--samples points), then Nelder-Mead from each
of the best --starts of them (--refine evaluations each), the best result kept; each evaluation runs the four steps over 5 seeds and the
point-to-point over 10 seeds (the loss: squared log ratios to the targets, plus the excess of
the point-to-point error over 1.3e-3 rad). Prints the values, the results and the sensitivity
(each value ±10%); --write DIR writes hardware_fig5a.yaml, hardware_fig5b.yaml and
hardware_fig2_ptp.yaml there.
"""
import argparse
import multiprocessing
import os
import sys

import numpy as np
import yaml

import passivearm as pa

HERE = os.path.dirname(os.path.abspath(__file__))
CONFIGS = os.path.join(HERE, "..", "..", "configs")
TARGETS = np.array([0.14, 0.24, 0.08, 0.18])  # mm: y, y loaded, x, x loaded
PTP_STD, PTP_MAX = 1.7e-4, 1.3e-3             # rad
NAMES = ["coulomb1", "coulomb2", "counts2", "eccentricity2", "ripple1", "noise2"]
LOW = np.array([0.05, 1e-3, 2000.0, 1e-5, 1e-3, 1e-6])
HIGH = np.array([1.5, 0.05, 20000.0, 1e-3, 0.1, 1e-3])
STEP_SEEDS, PTP_SEEDS = range(1, 6), range(1, 11)


def base(name):
    with open(os.path.join(CONFIGS, name + "_realistic.yaml")) as f:
        return yaml.safe_load(f)


def profile(c, p):
    """The realistic config `c` with the profile's values `p` (dict by NAMES)."""
    c = yaml.safe_load(yaml.safe_dump(c))
    c["plant"]["coulomb"] = [round(float(p["coulomb1"]), 4), round(float(p["coulomb2"]), 6)]
    s = c.setdefault("sensors", {})
    s["encoder_counts"] = [400000, int(round(float(p["counts2"])))]
    s["eccentricity"] = [0.0, float(f"{float(p['eccentricity2']):.3g}")]
    s["position_noise"] = [2.0e-6, float(f"{float(p['noise2']):.3g}")]
    s["velocity"], s["velocity_cutoff"] = "filtered_difference", 20
    a = c.setdefault("actuator", {})
    a["noise"] = [0.01]  # the point-to-point config's drive noise, on every run of the profile
    a["ripple"] = [round(float(p["ripple1"]), 5)]
    a["ripple_cycles"] = [5000]
    return c


def results(p):
    """(y, y loaded, x, x loaded) mean steady-state errors in mm, the point-to-point errors."""
    steps = []
    for name in ("fig5a", "fig5b"):
        for load in (0.0, 0.5):
            e = []
            for seed in STEP_SEEDS:
                c = profile(base(name), p)
                c["plant"]["tip_mass"] = load
                c["seed"] = seed
                c["controller"]["predict"] = False
                r = pa.run(c)
                e.append(1e3 * r.metrics["steady_state_error_true"][0] if r.status == "ok" else 1e3)
            steps.append(np.mean(e))
    goal = base("fig2_ptp")["controller"]["goal"][1]
    ptp = []
    for seed in PTP_SEEDS:
        c = profile(base("fig2_ptp"), p)
        c["seed"] = seed
        c["controller"]["predict"] = False
        ptp.append(pa.run(c).datasets["/state/q"][-1, 1] - goal)
    return np.array(steps), np.array(ptp)


def loss_of(steps, ptp):
    excess = max(0.0, np.abs(ptp).max() / PTP_MAX)
    return float(np.sum(np.log(np.maximum(steps, 1e-9) / TARGETS) ** 2) +
                 np.log(max(np.std(ptp, ddof=1), 1e-12) / PTP_STD) ** 2 +
                 (np.log(excess) ** 2 if excess > 1.0 else 0.0))


def loss(z):
    p = dict(zip(NAMES, np.exp(z)))
    return loss_of(*results(p))


def refine(start, evaluations):
    from scipy.optimize import minimize  # Debian's python3-scipy
    return minimize(loss, start, method="Nelder-Mead",
                    options={"maxfev": evaluations, "xatol": 1e-3, "fatol": 1e-4})


def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=120)
    ap.add_argument("--refine", type=int, default=80)
    ap.add_argument("--starts", type=int, default=4)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--write")
    args = ap.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    z = rng.uniform(np.log(LOW), np.log(HIGH), size=(args.samples, len(NAMES)))
    with multiprocessing.Pool(2) as pool:
        losses = pool.map(loss, list(z))
    starts = [z[i] for i in np.argsort(losses)[:args.starts]]
    with multiprocessing.Pool(2) as pool:
        refined = pool.starmap(refine, [(s0, args.refine) for s0 in starts])
    r = min(refined, key=lambda x: x.fun)
    p = dict(zip(NAMES, np.exp(r.x)))
    c = profile(base("fig5a"), p)  # the values as written (rounded)
    p = {"coulomb1": c["plant"]["coulomb"][0], "coulomb2": c["plant"]["coulomb"][1],
         "counts2": c["sensors"]["encoder_counts"][1],
         "eccentricity2": c["sensors"]["eccentricity"][1], "ripple1": c["actuator"]["ripple"][0],
         "noise2": c["sensors"]["position_noise"][1]}
    steps, ptp = results(p)
    print(f"search: {args.samples} samples (best loss {min(losses):.4f}), Nelder-Mead from the "
          f"best {args.starts} (losses {[round(x.fun, 4) for x in refined]}), loss as written "
          f"{loss_of(steps, ptp):.4f}")
    print("values: " + ", ".join(f"{k} = {v:.4g}" for k, v in p.items()))
    print("steps (mm): y %.3f -> %.3f, x %.3f -> %.3f (paper 0.14 -> 0.24, 0.08 -> 0.18)" %
          tuple(steps))
    print(f"point to point: mean {ptp.mean():.3g} rad, std {np.std(ptp, ddof=1):.3g} rad, "
          f"max |e| {np.abs(ptp).max():.3g} rad (paper: std 1.7e-4, below 1.3e-3)")
    for k in NAMES:
        for f in (0.9, 1.1):
            q = dict(p)
            q[k] = p[k] * f
            s, e = results(q)
            print(f"  {k} x{f}: steps {np.round(s, 3).tolist()} mm, ptp std "
                  f"{np.std(e, ddof=1):.2g}, max |e| {np.abs(e).max():.2g}")
    if args.write:
        os.makedirs(args.write, exist_ok=True)
        for name in ("fig5a", "fig5b", "fig2_ptp"):
            c = profile(base(name), p)
            c["name"] = "hardware_" + name
            c["description"] = (f"{name} on the calibrated hardware profile "
                                "(docs/hardware_profile.md)")
            with open(os.path.join(args.write, f"hardware_{name}.yaml"), "w") as f:
                f.write("# Written by experiments/python/calibration/calibrate_hardware.py "
                        f"--seed {args.seed} --samples {args.samples} --refine {args.refine} "
                        f"--starts {args.starts}\n"
                        "# (docs/hardware_profile.md): the realistic config with the "
                        "calibrated error sources.\n")
                yaml.safe_dump(c, f, sort_keys=False)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
