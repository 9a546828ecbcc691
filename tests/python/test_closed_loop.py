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


def test_point_to_point_law_on_the_bound_plant_is_the_cpp_run(configs):
    # The Fig. 2 plan built from keyword options (the config's values) stepping the config's
    # plant: the same trajectory as `run`, and the passive joint at its goal.
    import yaml
    path = os.path.join(configs, "fig2_ptp_ideal.yaml")
    with open(path) as f:
        c = yaml.safe_load(f)
    ctl = c["controller"]
    e = pa.experiment(path)
    plant = e.plant()
    law = pa.PointToPointController(
        e.controller_model, np.array(c["initial"]["q"]), goal=ctl["goal"], pole=ctl["pole"],
        accelerate_time=ctl["accelerate_time"], start_velocity=ctl["start_velocity"],
        passive_time=ctl["passive_time"], active_time=ctl["active_time"])
    assert law.period_at(0.1) == 1 and law.period_at(0.5) == 2 and law.period_at(2.5) == 3
    T, N = e.sample_time, int(round(e.duration / e.sample_time)) + 1
    q = np.empty((N, 2))
    for k in range(N):
        t = k * T
        if law.brakes_at(t) != plant.engaged:
            plant.set_brakes(law.brakes_at(t))
        q[k] = plant.q
        out = law.step(t, plant.q, plant.qd, plant.engaged)
        assert out.ok, out.refusal
        if k == N - 1:
            break
        plant.set_torque(out.tau)
        assert plant.advance((k + 1) * T), plant.error
    reference = pa.run(path).datasets["/state/q"]
    assert np.abs(q - reference).max() <= 1e-12
    assert abs(q[-1, 1] - ctl["goal"][1]) < 1e-3
