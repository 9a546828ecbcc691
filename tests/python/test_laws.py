"""The laws built on their own from keyword options and a bound Reference, stepping a config's
plant: the singularity guard and the adaptive wrapper reproduce the C++ runs of the shipped
configs (ideal sensors and drive), and bad input raises the documented exceptions."""
import os

import numpy as np
import pytest
import yaml

import passivearm as pa


def load(configs, name):
    path = os.path.join(configs, name)
    with open(path) as f:
        return path, yaml.safe_load(f)


def start_y(e):
    q0 = e.plant().q
    return pa.OperationalCoordinates.cartesian(e.controller_model).p(q0)[1]


def step_plant(path, law):
    """A fresh plant of the config stepped by `law` sample by sample; a requested brake is
    engaged."""
    e = pa.experiment(path)
    plant = e.plant()
    T, N = e.sample_time, int(round(e.duration / e.sample_time)) + 1
    q = np.empty((N, plant.q.size))
    tau = np.empty_like(q)
    for k in range(N):
        q[k] = plant.q
        out = law.step(k * T, plant.q, plant.qd, plant.engaged)
        assert out.ok, out.refusal
        tau[k] = out.tau
        if out.request_brakes and len(plant.engaged) < plant.q.size:
            plant.set_brakes(list(range(plant.q.size)))
        if k == N - 1:
            break
        plant.set_torque(out.tau)
        assert plant.advance((k + 1) * T), plant.error
    return q, tau


def test_guard_switching_coordinates_is_the_cpp_run(configs):
    path, c = load(configs, "singular_crossing_switch.yaml")
    e = pa.experiment(path)
    ctl, ref = c["controller"], c["reference"][0]
    reference = pa.Reference([pa.PolynomialProfile(start_y(e), ref["goal"], ref["time"],
                                                   ref["end_time"])])
    guard = pa.SingularityGuard(
        e.controller_model, reference, controlled=ctl["controlled"], pole=ctl["pole"],
        singularity_threshold=ctl["singularity_threshold"], singularity_policy="switch",
        act_threshold=ctl["act_threshold"], return_threshold=ctl["return_threshold"],
        replan_time=ctl["replan_time"])
    q, tau = step_plant(path, guard)
    run = pa.run(path).datasets
    assert np.abs(q - run["/state/q"]).max() <= 1e-12
    assert np.abs(tau - run["/control/tau"]).max() <= 1e-12
    # The arm reaches the y-singular curve (the config's point): the guard handed over to x.
    assert guard.switches >= 1
    assert guard.controlled == [1] and guard.compensating == [0]


def law_reference(e, ref):
    return pa.Reference([pa.SinusoidProfile(start_y(e), ref["amplitude"], ref["frequency"])])


def test_adaptive_wrapper_is_the_cpp_run(configs):
    path, c = load(configs, "adaptive_param_error.yaml")
    e = pa.experiment(path)
    ref = c["reference"][0]
    law = pa.OperationalController(e.controller_model, pole=c["controller"]["pole"],
                                   reference=law_reference(e, ref))
    # The config's controller model as a description: its rod values exactly as the run's.
    m = c["controller"]["model"]
    description = pa.ChainDescription(
        [pa.LinkDescription(l["mass"], l["length"]) for l in m["links"]],
        [pa.JointDescription(j["type"] == "active", j.get("rotor_inertia", 0.0),
                             j.get("viscous", 0.0)) for j in m["joints"]])
    adaptive = pa.AdaptiveController(law, c["controller"]["adaptation"]["parameters"],
                                     estimator="rls", sample_time=e.sample_time,
                                     description=description)
    assert adaptive.names == ["m2", "JM1", "D1"]
    start = adaptive.estimate.copy()
    q, tau = step_plant(path, adaptive)
    run = pa.run(path).datasets
    assert np.abs(q - run["/state/q"]).max() <= 1e-12
    assert np.abs(tau - run["/control/tau"]).max() <= 1e-12
    assert np.abs(adaptive.estimate - run["/adaptation/theta"][-1]).max() <= 1e-12
    # It learnt: m2 from 1.3 kg towards the arm's 1 kg (the config's truth).
    assert abs(adaptive.estimate[0] - 1.0) < abs(start[0] - 1.0)
    # Without the description the start is solved from theta: the same run up to rounding.
    solved = pa.AdaptiveController(
        pa.OperationalController(e.controller_model, pole=c["controller"]["pole"],
                                 reference=law_reference(e, ref)),
        adaptive.names, sample_time=e.sample_time)
    q_solved, _ = step_plant(path, solved)
    assert np.abs(q_solved - q).max() <= 1e-10
    # The law's model follows the estimate (theta = theta0 + T (pi - pi0)).
    rod = pa.Parametrization.rod(e.controller_model)
    pi = rod.of_theta(e.controller_model.theta)
    pi[[rod.names.index(n) for n in adaptive.names]] = adaptive.estimate
    assert np.abs(adaptive.theta - rod.theta(pi)).max() <= 1e-12


def test_a_fixed_model_run_through_the_wrapper_is_the_law_alone(configs):
    # estimator: off skips the update: the same torques as the bare law, bit for bit.
    path, c = load(configs, "fig5a_ideal.yaml")
    e = pa.experiment(path)
    y0 = start_y(e)
    goal, t = c["reference"][0]["final"], c["reference"][0]["time"]

    def law():
        return pa.OperationalController(e.controller_model, pole=c["controller"]["pole"],
                                        reference=pa.Reference([pa.StepProfile(y0, goal, t)]))
    bare = step_plant(path, law())
    off = step_plant(path, pa.AdaptiveController(law(), ["m2"], estimator="off"))
    assert np.array_equal(bare[1], off[1])
    run = pa.run(path).datasets
    assert np.abs(bare[0] - run["/state/q"]).max() <= 1e-12


def test_reference_profiles_are_their_closed_forms():
    quintic = pa.PolynomialProfile(0.0, 1.0, 0.0, 2.0)
    p, v, a = quintic.evaluate(1.0)
    assert p == pytest.approx(0.5) and v == pytest.approx(15 / 16) and a == pytest.approx(0.0)
    s = pa.SinusoidProfile(0.1, 0.2, 0.5)  # 0.1 + 0.1 (1 - cos pi t)
    assert s.evaluate(1.0)[0] == pytest.approx(0.3)
    ref = pa.Reference([pa.StepProfile(0.0, 2.0, 1.0), pa.PiecewiseLinearProfile([0, 1], [0, 4])])
    pos, vel, _ = ref.evaluate(0.5)
    assert list(pos) == [0.0, 2.0] and list(vel) == [0.0, 4.0]
    trap = pa.TrapezoidalProfile(0.0, 1.0, 0.0, 0.5, 1.0)
    assert trap.end_time == pytest.approx(2.5) and trap.evaluate(3.0)[0] == pytest.approx(1.0)


def test_bad_input_raises():
    arm = pa.Model.paper_arm()
    law = pa.OperationalController(arm)
    with pytest.raises(ValueError, match="reference: expected a Reference"):
        law.step(0.0, np.zeros(2), np.zeros(2))
    with pytest.raises(ValueError, match="reference: expected 1 profiles"):
        pa.OperationalController(arm, reference=pa.Reference([pa.StepProfile(0, 1, 0)] * 2))
    ref = pa.Reference([pa.StepProfile(0.0, 0.1, 0.0)])
    with pytest.raises(ValueError, match="singularity_policy"):
        pa.SingularityGuard(arm, ref, singularity_policy="pray")
    with pytest.raises(ValueError, match="act_threshold"):
        pa.SingularityGuard(arm, ref, act_threshold=-1.0)
    good = pa.OperationalController(arm, reference=ref)
    with pytest.raises(pa.ConfigError) as err:
        pa.AdaptiveController(good, ["m2"], forgeting=0.99)
    assert err.value.key == "forgeting"
    with pytest.raises(pa.ConfigError) as err:
        pa.AdaptiveController(good, ["m2"], forgetting=2.0)
    assert err.value.key == "forgetting"
    with pytest.raises(ValueError, match="params: expected one of"):
        pa.AdaptiveController(good, ["m9"])
    with pytest.raises(ValueError, match="law: expected a law built with a reference"):
        pa.AdaptiveController(pa.OperationalController(arm), ["m2"])
    ptp = pa.PointToPointController(arm, np.zeros(2), goal=[0.5, 0.5])
    with pytest.raises(ValueError, match="law: expected a law computed from a model"):
        pa.AdaptiveController(ptp, ["m2"])
    d = pa.paper_arm()
    links = d.links
    links[1].inertia_com = 0.02  # not a uniform rod: no rod-set parameters
    d.links = links
    odd = pa.OperationalController(pa.Model(d), reference=ref)
    with pytest.raises(ValueError, match="theta: expected parameters the rod set expresses"):
        pa.AdaptiveController(odd, ["m2"])
    pa.AdaptiveController(odd, ["m2"], set="standard")  # the standard set expresses any arm
    with pytest.raises(ValueError, match="description: expected the law's model"):
        pa.AdaptiveController(good, ["m2"], description=pa.paper_arm(tip_mass=0.5))
