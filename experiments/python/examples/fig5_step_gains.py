#!/usr/bin/python3
"""The Fig. 5a step with your own gains: one run per pole of the PID (a triple pole at -pole
rad/s), and the step's overshoot, settling time and final error side by side.

    PYTHONPATH=<build>/experiments/python /usr/bin/python3 fig5_step_gains.py [--poles 5,10,20]
        [--configs DIR] [--out DIR]

With --out, each run's result file is written there (and a figure of the steps, matplotlib).
"""
import argparse
import os

import yaml

import passivearm as pa

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--poles", default="5,10,20")
    ap.add_argument("--configs", default=os.path.join(HERE, "..", "..", "configs"))
    ap.add_argument("--out")
    a = ap.parse_args()
    with open(os.path.join(a.configs, "fig5a_ideal.yaml")) as f:
        config = yaml.safe_load(f)
    runs = {}
    print(f"{'pole':>6} {'overshoot':>12} {'settling':>10} {'final error':>14}")
    for pole in (float(p) for p in a.poles.split(",")):
        config["controller"]["pole"] = pole
        config["name"] = f"fig5a_pole_{pole:g}"
        r = pa.run(config)
        m = r.metrics
        print(f"{pole:6g} {m['overshoot'][0] * 1e3:9.3f} mm {m['settling_time'][0]:8.3f} s "
              f"{m['steady_state_error_true'][0] * 1e3:11.3g} mm")
        runs[pole] = r
        if a.out:
            os.makedirs(a.out, exist_ok=True)
            r.write(os.path.join(a.out, config["name"] + ".h5"), overwrite=True)
    if a.out:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(7, 4))
        for pole, r in runs.items():
            d = r.datasets
            ax.plot(d["/time"], d["/operational/p"][:, 1] * 1e3, label=f"pole {pole:g} rad/s")
        ax.plot(d["/time"], d["/reference/p"][:, 0] * 1e3, "k--", lw=0.8, label="reference")
        ax.set_xlabel("t [s]")
        ax.set_ylabel("y [mm]")
        ax.legend()
        fig.savefig(os.path.join(a.out, "fig5_step_gains.png"), dpi=100)


if __name__ == "__main__":
    main()
