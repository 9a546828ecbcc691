"""The bound model against independent oracles: the regressor against inverse dynamics, forward
against inverse dynamics, the kinetic energy against M, the Jacobian against finite differences
of p, and bad shapes refused."""
import numpy as np
import pytest

import passivearm as pa

rng = np.random.default_rng(7)


def states(n, count=20):
    for _ in range(count):
        yield rng.uniform(-np.pi, np.pi, n), rng.normal(size=n), rng.normal(size=n)


def test_regressor_times_theta_is_inverse_dynamics():
    arm = pa.Model.paper_arm(tip_mass=0.3)
    for q, qd, qdd in states(2):
        tau = arm.inverse_dynamics(q, qd, qdd)
        assert np.allclose(arm.regressor(q, qd, qdd) @ arm.theta, tau, rtol=0, atol=1e-12)


def test_forward_dynamics_inverts_inverse_dynamics_and_brakes_hold():
    arm = pa.Model.paper_arm()
    for q, qd, qdd in states(2):
        tau = arm.inverse_dynamics(q, qd, qdd)
        assert np.allclose(arm.forward_dynamics(q, qd, tau), qdd, atol=1e-10)
        locked = arm.forward_dynamics(q, np.array([qd[0], 0.0]), tau, locked=[1])
        assert locked[1] == 0.0


def test_kinetic_energy_and_mass_matrix():
    arm = pa.Model.paper_arm()
    for q, qd, _ in states(2):
        M = arm.mass_matrix(q)
        assert np.allclose(M, M.T, atol=0)
        assert np.all(np.linalg.eigvalsh(M) > 0)
        assert arm.kinetic_energy(q, qd) == pytest.approx(0.5 * qd @ M @ qd, rel=1e-12)
        # M q'' + b = tau at q'' = 0 gives b.
        assert np.allclose(arm.inverse_dynamics(q, qd, np.zeros(2)), arm.bias(q, qd), atol=1e-12)


def test_jacobian_is_the_derivative_of_p():
    arm = pa.Model.paper_arm()
    coords = pa.OperationalCoordinates.cartesian(arm)
    assert coords.names == ["x", "y"]
    for q, qd, _ in states(2):
        J = coords.jacobian(q)
        h = 1e-6
        fd = np.column_stack([(coords.p(q + h * e) - coords.p(q - h * e)) / (2 * h)
                              for e in np.eye(2)])
        assert np.allclose(J, fd, atol=1e-8)
        # Jdot qd: the derivative of J qd along qd.
        fd = (coords.jacobian(q + h * qd) - coords.jacobian(q - h * qd)) @ qd / (2 * h)
        assert np.allclose(coords.jdot_qd(q, qd), fd, atol=1e-7)
    # The paper's arm at q = 0 stretched along x: p = (L1 + L2, 0).
    assert np.allclose(coords.p(np.zeros(2)), [arm.lengths.sum(), 0.0])


def test_wrong_sizes_are_value_errors_naming_the_argument():
    arm = pa.Model.paper_arm()
    with pytest.raises(ValueError, match="q: expected 2 values"):
        arm.mass_matrix(np.zeros(3))
    with pytest.raises(ValueError, match="locked: expected joint indices"):
        arm.forward_dynamics(np.zeros(2), np.zeros(2), np.zeros(2), locked=[5])
    with pytest.raises(ValueError):
        arm.with_theta(np.zeros(3))


def test_a_description_builds_the_presets_model():
    # Table 1 typed in by hand: the same theta as the preset.
    d = pa.ChainDescription(
        [pa.LinkDescription(2.0, 0.3), pa.LinkDescription(1.0, 0.3)],
        [pa.JointDescription(True, rotor_inertia=0.24, viscous=2.2), pa.JointDescription(False)])
    assert np.array_equal(pa.Model(d).theta, pa.Model.paper_arm().theta)
    assert np.array_equal(pa.Model(pa.paper_arm(0.5)).theta, pa.Model.paper_arm(0.5).theta)
    chain = pa.Model(pa.uniform_chain([True, False, True], mass=2.0, length=0.5))
    assert chain.passive_joints == [1] and list(chain.lengths) == [0.5] * 3
    # A uniform rod's inertia about its joint is m L^2 / 3 (theta entry I, 4th of 7).
    assert chain.theta[3] == pytest.approx(2.0 * 0.25 / 3)
    with pytest.raises(ValueError, match=r"links\[1\].mass"):
        pa.Model(pa.ChainDescription([pa.LinkDescription(), pa.LinkDescription(-1.0)],
                                     [pa.JointDescription(), pa.JointDescription(False)]))
    with pytest.raises(ValueError, match="links: expected between 2 and 8 links, got 1"):
        pa.Model(pa.ChainDescription([pa.LinkDescription()], [pa.JointDescription()]))


def test_rod_parameters_map_onto_theta():
    arm = pa.Model.paper_arm(tip_mass=0.4)
    rod = pa.Parametrization.rod(arm)
    assert rod.names == ["m1", "m2", "JM1", "JM2", "D1", "D2", "C1", "C2", "mt"]
    pi = rod.of_theta(arm.theta)
    assert pi[rod.names.index("m2")] == pytest.approx(1.0)
    assert pi[rod.names.index("mt")] == pytest.approx(0.4)
    assert pi[rod.names.index("JM1")] == pytest.approx(0.24)
    assert np.abs(rod.theta(pi) - arm.theta).max() < 1e-14
    std = pa.Parametrization.standard(2)
    assert std.size == 14 and np.array_equal(std.theta(arm.theta), arm.theta)


def test_base_parameters_leave_the_dynamics_unchanged():
    arm = pa.Model.paper_arm()
    base = pa.base_parameters(arm)
    # Horizontal: m1, mx1, my1 never act; JM1, I1 and m2 enter together (docs/equations.md).
    assert {"m1", "mx1", "my1"} <= set(base.no_effect)
    assert base.rank == len(base.combinations) == base.base_map.shape[0]
    assert any("JM1" in c and "I1" in c for c in base.combinations)
    # A null-space direction of theta changes no torque at any state.
    for q, qd, qdd in states(2, 5):
        Y = arm.regressor(q, qd, qdd)
        assert np.abs(Y @ base.null_space).max() < 1e-12
    rod = pa.base_parameters(arm, pa.Parametrization.rod(arm))
    assert rod.parametrization == "rod" and "JM1 + " in str(rod)


def test_coupling_measure_is_the_angle_between_m2_and_h1():
    # One passive joint: det M2H1 = M2 . H1 and the measure |cos| of their angle (eq. 13).
    arm = pa.Model.paper_arm()
    xy = pa.OperationalCoordinates.cartesian(arm)
    for q, qd, _ in states(2, 10):
        M2 = arm.mass_matrix(q)[1]
        H1 = np.linalg.inv(xy.jacobian(q))[:, 0]  # x compensates when y is controlled
        r = xy.coupling(q, qd, ["y"])
        assert r.det_coupling == pytest.approx(M2 @ H1, rel=1e-10)
        assert r.coupling_measure == pytest.approx(
            abs(M2 @ H1) / np.linalg.norm(M2) / np.linalg.norm(H1), rel=1e-10)
        J = xy.jacobian(q)
        assert r.jacobian_measure == pytest.approx(
            abs(np.linalg.det(J)) / np.prod(np.linalg.norm(J, axis=1)), rel=1e-10)
    with pytest.raises(ValueError, match="controlled"):
        xy.coupling(np.zeros(2), np.zeros(2), ["z"])


def test_a_joint_with_stiction_holds_on_the_plant():
    # The description's stiction reaches the model (validated: static below the sliding level
    # is refused), and the laws' dynamics stay the rigid model's.
    d = pa.paper_arm()
    joints = d.joints
    joints[1].coulomb = 0.01
    joints[1].stiction = pa.StictionDescription(0.02, stiffness=1000.0, damping=2.0)
    d.joints = joints
    arm = pa.Model(d)
    q, qd = np.array([0.3, 1.0]), np.array([0.2, -0.4])
    assert np.array_equal(arm.bias(q, qd), pa.Model(pa.paper_arm()).with_theta(arm.theta).bias(q, qd))
    joints[1].stiction = pa.StictionDescription(0.005)
    d.joints = joints
    with pytest.raises(ValueError, match=r"joints\[1\].stiction.static"):
        pa.Model(d)
    assert pa.StictionDescription(0.02, model="switching").model == "switching"
    with pytest.raises(ValueError, match="model"):
        pa.StictionDescription(0.02, model="bristles")
