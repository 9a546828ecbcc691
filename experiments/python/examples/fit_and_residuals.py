#!/usr/bin/python3
"""Fitting a log and looking at the residuals: simulate the excitation run (or pass your own
log), fit m2, D1 and J_M on the first 70% of it, and plot the measured against the predicted
torque on the held-out 30%.

    PYTHONPATH=<build>/experiments/python /usr/bin/python3 fit_and_residuals.py --out DIR
        [--log LOG.h5 --model CONFIG.yaml] [--configs DIR]
"""
import argparse
import os

import h5py

import passivearm as pa

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True)
    ap.add_argument("--log")
    ap.add_argument("--model")
    ap.add_argument("--configs", default=os.path.join(HERE, "..", "..", "configs"))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    model = a.model or os.path.join(a.configs, "excite_ideal.yaml")
    log = a.log
    if log is None:
        log = os.path.join(a.out, "excite_ideal.h5")
        pa.run(model).write(log, overwrite=True)
    fit = pa.fit(log, model=model, params="m2,D1,JM", holdout=0.3,
                 output=os.path.join(a.out, "fit"), overwrite=True)
    print(fit)
    for name, value, std, start in zip(fit.names, fit.value, fit.std, fit.start):
        print(f"  {name:6} {value:12.6g} ± {2 * std:.2g} (2σ), started at {start:.6g}")
    print("held-out NRMS per joint: fitted", fit.validation["nrms_fitted"],
          "start", fit.validation["nrms_start"])
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    with h5py.File(fit.path, "r") as f:
        s = {k: f["/validation/series"][k][()] for k in ("joint", "measured", "predicted")}
    joint0 = s["joint"] == s["joint"].min()
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    top.plot(s["measured"][joint0], "k", lw=0.8, label="measured (filtered)")
    top.plot(s["predicted"][joint0], lw=0.8, label="fitted model")
    top.set_ylabel("tau1 [N m]")
    top.legend()
    bottom.plot(s["predicted"][joint0] - s["measured"][joint0], lw=0.6)
    bottom.set_ylabel("residual [N m]")
    bottom.set_xlabel("held-out sample")
    fig.savefig(os.path.join(a.out, "residuals.png"), dpi=100)


if __name__ == "__main__":
    main()
