"""One definition of the equations: every solver path reproduces the same accelerations.

The definition is bva_lib.dynamics.model (free_equations, normal_coefficients and the
rolling closure). Each solver reaches the equations its own way: the fast scalar
right-hand side of the time integration, the harmonic balance's residual and partial
derivatives, the Floquet variational generator, the linearisation, and the sliding
model's slip equations. At random states each must give the definition's
accelerations (or their exact derivatives, by complex steps) to 1e-12. A forced
solver failure must be reported as a solver failure, not as physics.
"""

import numpy as np
import pytest
from reference import OTHER

import bva_lib
import bva_lib.design.nonlinear_tuning
from bva_lib import PAPER
from bva_lib.dynamics import model
from bva_lib.dynamics.model import state_space
from bva_lib.numerics.newton import newton
from bva_lib.rolling.response import BallHarmonicBalance

SYSTEMS = [PAPER, OTHER]


def random_states(count, seed):
    rng = np.random.default_rng(seed)
    t = rng.uniform(0, 20, count)
    y = np.vstack(
        [
            rng.uniform(-2, 2, count),
            rng.uniform(-2, 2, count),
            rng.uniform(-1.4, 1.4, count),
            rng.uniform(-1.5, 1.5, count),
        ]
    )
    return t, y, rng.uniform(0.3, 3.0, count)


def definition(params, t, y, omega, friction=None):
    """Accelerations straight from free_equations with the friction law closed by hand."""
    q, qd = (y[0], y[2]), (y[1], y[3])
    mass, force, row = model.free_equations(params, t, q, qd, omega)
    if friction is None:  # rolling: T = -0.4 rbar eta'' moves to the left
        mass[..., :, 1] += model.SPIN_INERTIA * params.rbar * row
    else:  # slipping: T = -friction N, N = n0 + n1 . q''
        n0, n1 = model.normal_coefficients(params, q, qd)
        mass += friction * row[:, None] * n1[..., None, :]
        force -= friction * n0[..., None] * row
    qdd = np.linalg.solve(mass, force[..., None])[..., 0]
    return qdd[..., 0], qdd[..., 1]


@pytest.mark.parametrize("params", SYSTEMS)
def test_time_domain_path(params):
    t, y, omega = random_states(40, seed=1)
    expected = definition(params, t, y, omega)
    np.testing.assert_allclose(
        model.accelerations(params, t, y, omega), expected, rtol=1e-12, atol=1e-12
    )
    for k in range(len(t)):
        fast = model.scalar_rhs(params, omega[k])(t[k], y[:, k])
        np.testing.assert_allclose(
            fast[:2], [expected[0][k], expected[1][k]], rtol=1e-12, atol=1e-12
        )


@pytest.mark.parametrize("params", SYSTEMS)
def test_harmonic_balance_path(params):
    # the residual and partials the harmonic balance is given, solved for q'', at phases
    t, y, omega = random_states(40, seed=2)
    phase = omega * t  # the harmonic balance writes the force in the phase omega t
    hb = BallHarmonicBalance(params, harmonics=3)
    q, qd = np.array([y[0], y[2]]), np.array([y[1], y[3]])
    r0 = hb._residual(phase, q, qd, np.zeros_like(q))
    mass = hb._partials(phase, q, qd, np.zeros_like(q))[2]
    qdd = np.linalg.solve(mass, -r0[..., None])[..., 0]
    expected = definition(params, t, y, omega)
    np.testing.assert_allclose(qdd.T, expected, rtol=1e-12, atol=1e-12)


def complex_step_jacobian(params, t, y, omega):
    """d(x'', eta'')/d(x, eta, x', eta') of the definition by complex steps (exact to rounding)."""
    h = 1e-30
    columns = {}
    for j, name in enumerate(("x", "x_dot", "eta", "eta_dot")):
        yc = y.astype(complex)
        yc[j] += 1j * h
        columns[name] = np.array(definition(params, t, yc, omega)).imag / h
    # rows x'', eta''; columns in the generator's order (x, eta, x', eta')
    return np.stack([columns["x"], columns["eta"], columns["x_dot"], columns["eta_dot"]], -1)


@pytest.mark.parametrize("params", SYSTEMS)
def test_floquet_path(params):
    # the variational generator about an orbit: its acceleration rows are the exact
    # derivatives of the definition's accelerations along the orbit
    omega = 1.25 * params.omega0
    hb = BallHarmonicBalance(params)
    solved = hb.solve(omega, hb.linear_guess(omega))
    assert solved.ok, solved.message
    t = np.linspace(0, 2 * np.pi / omega, 17)
    a = hb.variational_generator(solved.x, omega)(t)
    (x, eta), (xd, etad), _ = hb.signals(solved.x, omega, omega * t)
    y = np.array([x, xd, eta, etad])
    jacobian = complex_step_jacobian(params, t, y, omega)
    np.testing.assert_allclose(a[:, 2:, :], jacobian.transpose(1, 0, 2), rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(a[:, :2, 2:], np.broadcast_to(np.eye(2), (len(t), 2, 2)))


@pytest.mark.parametrize("params", SYSTEMS)
def test_linearisation_path(params):
    # M, C, K about rest and the state space of the H2 tuning are the exact derivatives
    # of the definition's accelerations at rest; the load is d(accelerations)/d(f0)
    mass, damping, stiffness, load = model.linearisation(params)
    rest = np.zeros((4, 1))
    jacobian = complex_step_jacobian(params, np.zeros(1), rest, 1.0)[:, 0, :]
    inverse = np.linalg.inv(mass)
    np.testing.assert_allclose(-inverse @ stiffness, jacobian[:, :2], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(-inverse @ damping, jacobian[:, 2:], rtol=1e-12, atol=1e-12)
    unit = bva_lib.system_from({"f0": 1.0}, base=params)
    at_peak_force = np.array(definition(unit, np.array([np.pi / 2]), rest, 1.0))[:, 0]
    np.testing.assert_allclose(inverse @ load, at_peak_force, rtol=1e-12, atol=1e-12)
    a, b = state_space(params)
    np.testing.assert_allclose(a[2:], jacobian, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(b[2:, 0], at_peak_force, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("params", SYSTEMS)
@pytest.mark.parametrize("friction", [0.3, -0.3, 0.0])
def test_sliding_path(params, friction):
    # slipping: T = -s mu_k N closes the same free equations
    t, y, omega = random_states(30, seed=3)
    expected = definition(params, t, y, omega, friction=friction)
    for k in range(len(t)):
        x_dd, eta_dd, tangential, normal = model.scalar_rhs(params, omega[k], slip=friction)(
            t[k], y[:, k]
        )
        np.testing.assert_allclose(
            [x_dd, eta_dd], [expected[0][k], expected[1][k]], rtol=1e-12, atol=1e-12
        )
        n0, n1 = model.normal_coefficients(params, (y[0, k], y[2, k]), (y[1, k], y[3, k]))
        assert normal == pytest.approx(n0 + n1[0] * x_dd + n1[1] * eta_dd, rel=1e-12, abs=1e-12)
        assert tangential == pytest.approx(-friction * normal, rel=1e-12, abs=1e-12)


def test_rolling_contact_forces_are_the_definitions():
    # the scalar path's contact forces equal contact_forces(), and the spin law
    t, y, omega = random_states(20, seed=4)
    xdd, etadd = definition(OTHER, t, y, omega)
    normal, tangential = model.contact_forces(OTHER, (y[0], y[2]), (y[1], y[3]), (xdd, etadd))
    for k in range(len(t)):
        _, _, fast_t, fast_n = model.scalar_rhs(OTHER, omega[k])(t[k], y[:, k])
        assert fast_n / OTHER.g == pytest.approx(normal[k], rel=1e-12, abs=1e-12)
        assert fast_t / OTHER.g == pytest.approx(tangential[k], rel=1e-12, abs=1e-12)


def test_forced_newton_failure_is_reported_as_a_solver_failure():
    # one Newton iteration cannot converge from the linear guess near resonance
    hb = BallHarmonicBalance(PAPER)
    result = hb.solve(1.3, hb.linear_guess(1.3), max_iter=1)
    assert not result.ok and result.status == "max_iter"
    assert "did not converge in 1 iterations" in result.message
    singular = newton(
        lambda x, jac: (x * 0 + 1.0, np.zeros((1, 1))) if jac else x * 0 + 1.0, [0.0], tol=1e-12
    )
    assert singular.status == "singular"


def test_forced_failure_in_the_frequency_response_is_not_physics():
    omega = np.linspace(1.15, 1.4, 6)
    response = bva_lib.frequency_response(PAPER, omega, max_iter=1, check_from_rest=False)
    assert response.solver_failed.all()
    assert not response.left_domain.any()
    assert np.isnan(response.x_amplitude).all()
    assert all(
        "did not converge" in m or "corrector" in m or "no solution" in m
        for m in response.messages
    )
    assert "solver failed" in response.message
    peak = bva_lib.design.nonlinear_tuning.nonlinear_peak(
        PAPER, band=(1.15, 1.4), n_omega=6, max_iter=1
    )
    assert peak.status == "solver_failed" and np.isnan(peak.peak)
    assert "solver" in peak.message


def test_leaving_the_domain_is_physics_not_failure():
    strong = bva_lib.system_from({"f0_g": 0.08})
    omega = np.linspace(1.25, 1.35, 3)
    response = bva_lib.frequency_response(strong, omega)
    assert response.left_domain.any() and not response.solver_failed.any()
    for i in np.flatnonzero(response.left_domain):
        assert "outside the model" in response.messages[i] or "detach" in response.messages[i]
    peak = bva_lib.design.nonlinear_tuning.nonlinear_peak(strong, band=(1.25, 1.35), n_omega=3)
    assert peak.status == "left_domain" and peak.peak == np.inf
