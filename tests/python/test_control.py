"""The bound operational law against what it is defined to do (eq. 13-15): the torque it returns,
put through the model's forward dynamics, gives the controlled coordinate exactly the
commanded acceleration ÿ = J q̈ + J̇ q̇; passive joints get no torque; the PID command is
ÿ_d + K_v ė + K_p e (+ K_i ∫e) with the gains of a triple pole."""
import numpy as np
import pytest

import passivearm as pa

rng = np.random.default_rng(3)


def test_the_torque_realises_the_commanded_acceleration():
    arm = pa.Model.paper_arm(tip_mass=0.2)
    xy = pa.OperationalCoordinates.cartesian(arm)
    law = pa.OperationalController(arm, controlled=["y"], pole=10)
    assert law.controlled == [1] and law.compensating == [0]
    checked = 0
    for _ in range(50):
        q = np.array([rng.uniform(-1, 1), rng.uniform(0.4, 2.6)])  # away from psi = 0
        qd = rng.normal(size=2)
        y = xy.p(q)[1]
        y_d, yd_d, ydd_d = y + 1e-3, 0.05, 0.3
        law.reset()
        out = law.compute(q, qd, [y_d], [yd_d], [ydd_d], 0.0)
        if not out.ok:  # near the dynamic singularity the law refuses: a status, not a torque
            continue
        assert out.tau[1] == 0.0
        qdd = arm.forward_dynamics(q, qd, out.tau)
        ydd = (xy.jacobian(q) @ qdd + xy.jdot_qd(q, qd))[1]
        assert ydd == pytest.approx(out.command[0], rel=1e-9, abs=1e-9)
        # Triple pole at -10: K_v = 30, K_p = 300; the integral is zero at dt = 0.
        e, ed = y_d - y, yd_d - (xy.jacobian(q) @ qd)[1]
        assert out.command[0] == pytest.approx(ydd_d + 30 * ed + 300 * e, rel=1e-12)
        checked += 1
    assert checked >= 40


def test_the_recursive_algorithm_gives_the_dense_torque():
    arm = pa.Model.paper_arm(tip_mass=0.2)
    dense = pa.OperationalController(arm, controlled=["y"], pole=10)
    recursive = pa.OperationalController(arm, controlled=["y"], pole=10, algorithm="recursive")
    checked = 0
    for _ in range(30):
        q = np.array([rng.uniform(-1, 1), rng.uniform(0.4, 2.6)])
        qd = rng.normal(size=2)
        dense.reset()
        recursive.reset()
        a = dense.compute(q, qd, [0.05], [0.0], [0.3], 0.0)
        b = recursive.compute(q, qd, [0.05], [0.0], [0.3], 0.0)
        if not (a.ok and b.ok):
            continue
        assert b.tau == pytest.approx(a.tau, rel=1e-10, abs=1e-12)
        checked += 1
    assert checked >= 20
    with pytest.raises(ValueError, match="algorithm"):
        pa.OperationalController(arm, algorithm="fast")


def test_options_are_the_config_keys():
    arm = pa.Model.paper_arm()
    law = pa.OperationalController(arm, controlled=["x"], kp=[100.0], kv=[20.0], ki=[0.0],
                                   torque_limit=[1.0], singularity_threshold=1e-4)
    out = law.compute([0.3, 1.2], [0.0, 0.0], [0.6], [0.0], [0.0], 0.002)
    assert abs(out.tau[0]) <= 1.0  # clipped at the limit
    with pytest.raises(ValueError, match="polee"):
        pa.OperationalController(arm, polee=10)
    with pytest.raises(ValueError, match="pole"):
        pa.OperationalController(arm, pole=-1)
    with pytest.raises(ValueError, match="y_d"):
        law.compute([0.3, 1.2], [0.0, 0.0], [0.6, 0.1], [0.0], [0.0], 0.002)


def test_joint_space_law_moves_the_passive_joint_as_commanded():
    # Eq. 5-7: psi = q2 (passive) follows psi_d through the coupling; tau_2 = 0.
    arm = pa.Model.paper_arm()
    law = pa.JointSpaceController(arm, pole=10)
    assert law.controlled == [1]
    checked = 0
    for _ in range(30):
        q, qd = np.array([rng.uniform(-1, 1), rng.uniform(0.4, 2.6)]), rng.normal(size=2)
        law.reset()
        out = law.compute(q, qd, [q[1] + 1e-3], [0.1], [0.5], 0.0)
        if not out.ok:
            continue
        assert out.tau[1] == 0.0
        qdd = arm.forward_dynamics(q, qd, out.tau)
        assert qdd[1] == pytest.approx(out.command[0], rel=1e-9, abs=1e-9)
        assert out.command[0] == pytest.approx(0.5 + 30 * (0.1 - qd[1]) + 300 * 1e-3, rel=1e-12)
        checked += 1
    assert checked >= 20


def test_brake_engaged_law_with_the_passive_joint_locked():
    # Joint 2 braked (qd2 = 0): the active joint angle q1 gets exactly its commanded acceleration.
    arm = pa.Model.paper_arm()
    law = pa.BrakeEngagedController(arm, pole=10)
    assert law.controlled == [0]
    for _ in range(20):
        q, qd = rng.uniform(-2, 2, 2), np.array([rng.normal(), 0.0])
        out = law.compute(q, qd, [q[0] + 1e-3], [0.2], [1.0], 0.0)
        assert out.ok
        qdd = arm.forward_dynamics(q, qd, out.tau, locked=[1])
        assert qdd[1] == 0.0
        assert qdd[0] == pytest.approx(out.command[0], rel=1e-9, abs=1e-9)
