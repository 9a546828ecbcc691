#!/usr/bin/python3
"""A Monte Carlo comparison without pandas: the Fig. 5a step with realistic sensors, the second
link's mass drawn within ±10%, with and without 0.5 kg at the tip, the nominal model against the
adaptive law (RLS on the tip mass); mean ± std of the measured final error per cell.

    PYTHONPATH=<build>/experiments/python /usr/bin/python3 monte_carlo_table.py [--samples 5]
        [--configs DIR] [--csv FILE]
"""
import argparse
import copy
import csv
import os
import statistics

import numpy as np
import yaml

import passivearm as pa

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--samples", type=int, default=5)
    ap.add_argument("--configs", default=os.path.join(HERE, "..", "..", "configs"))
    ap.add_argument("--csv")
    a = ap.parse_args()
    with open(os.path.join(a.configs, "fig5a_realistic.yaml")) as f:
        base = yaml.safe_load(f)
    rng = np.random.default_rng(1)
    draws = rng.uniform(0.9, 1.1, a.samples)
    rows = []
    for tip in (0.0, 0.5):
        for model in ("nominal", "adaptive"):
            errors = []
            for seed, scale in enumerate(draws, start=1):
                c = copy.deepcopy(base)
                c["seed"] = seed
                c.setdefault("plant", {})["tip_mass"] = tip
                c["plant"]["scale"] = {"mass2": float(scale)}
                if model == "adaptive":
                    c["controller"]["adaptation"] = {"estimator": "rls", "parameters": ["mt"]}
                r = pa.run(c)
                if r.status == "ok":
                    errors.append(r.metrics["steady_state_error_measured"][0] * 1e3)
            rows.append((tip, model, statistics.mean(errors),
                         statistics.stdev(errors) if len(errors) > 1 else 0.0, len(errors)))
    print(f"{'tip mass':>9} {'model':>9} {'final error (measured)':>26} {'runs':>5}")
    for tip, model, mean, std, n in rows:
        print(f"{tip:7.1f} kg {model:>9} {mean:15.4f} ± {std:.4f} mm {n:5d}")
    if a.csv:
        with open(a.csv, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["tip_mass", "model", "mean_mm", "std_mm", "runs"])
            w.writerows(rows)


if __name__ == "__main__":
    main()
