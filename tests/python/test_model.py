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
