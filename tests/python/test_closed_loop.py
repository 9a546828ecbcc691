"""A loop closed in Python: the bound controller of fig5a_ideal (10 s) stepping the bound plant
sample by sample reproduces the C++ run (ideal sensors and drive: measured = true state, applied =
command)."""
import os

import numpy as np

import passivearm as pa


def closed_loop(config):
    e = pa.experiment(config)
    plant, law = e.plant(), e.controller()
    T, N = e.sample_time, int(round(e.duration / e.sample_time)) + 1
    q = np.empty((N, plant_dof(e)))
    tau = np.empty_like(q)
    for k in range(N):
        t = k * T
        engaged = law.brakes_at(t)
        if engaged != plant.engaged:
            plant.set_brakes(engaged)
        q[k] = plant.q
        out = law.step(t, plant.q, plant.qd, plant.engaged)
        assert out.ok, out.refusal
        tau[k] = out.tau
        if k == N - 1:
            break
        plant.set_torque(out.tau)
        assert plant.advance((k + 1) * T), plant.error
    return q, tau


def plant_dof(e):
    return e.plant_model.dof


def test_python_loop_equals_the_cpp_run(configs):
    import yaml
    with open(os.path.join(configs, "fig5a_ideal.yaml")) as f:
        config = yaml.safe_load(f)
    config["duration"] = 10.0  # the 3 s step held for 10 s: 5001 samples
    q, tau = closed_loop(config)
    assert q.shape[0] == 5001
    reference = pa.run(config).datasets
    assert np.abs(q - reference["/state/q"]).max() <= 1e-12
    assert np.abs(tau - reference["/control/tau"]).max() <= 1e-12


def test_controller_refuses_wrong_shapes(configs):
    e = pa.experiment(os.path.join(configs, "fig5a_ideal.yaml"))
    law = e.controller()
    import pytest
    with pytest.raises(ValueError, match="q: expected 2 values"):
        law.step(0.0, np.zeros(3), np.zeros(2), [])
    with pytest.raises(ValueError, match="engaged"):
        law.step(0.0, np.zeros(2), np.zeros(2), [7])
