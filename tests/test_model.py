"""The nonlinear right-hand side against independent routes."""

import numpy as np
import pytest
import sympy as sp

from bva_lib import PAPER, Params, accelerations, rhs
from bva_lib.dynamics.model import scalar_rhs

OTHER = Params(omega0=2.3, nu=0.17, n_x=0.07, f0=0.9, rbar=0.8, n_eta=0.4, g=9.80665)


def random_states(count, seed):
    rng = np.random.default_rng(seed)
    t = rng.uniform(0, 20, count)
    y = np.vstack(
        [
            rng.uniform(-2, 2, count),
            rng.uniform(-2, 2, count),
            rng.uniform(-1.5, 1.5, count),
            rng.uniform(-1.5, 1.5, count),
        ]
    )
    omega = rng.uniform(0.3, 3.0, count)
    return t, y, omega


def lagrange_accelerations():
    """Accelerations from Lagrange's equations in sympy, an independent derivation.

    Planar rolling is holonomic (phi = rbar eta / r), so the Lagrangian of carrier
    plus ball with Rayleigh dissipation gives the same equations as Appell's method.
    Everything is per carrier mass M: the ball has mass nu, its damper 2 n_eta nu.
    """
    t = sp.symbols("t")
    nu, n_x, n_eta, w0, f0, rbar, g, omega = sp.symbols("nu n_x n_eta omega0 f0 rbar g omega")
    x, eta = sp.Function("x")(t), sp.Function("eta")(t)
    ball_x, ball_z = x - rbar * sp.sin(eta), -rbar * sp.cos(eta)
    spin = rbar * eta.diff(t)  # r * phi_dot, the ball's angular velocity times its radius
    kinetic = (
        x.diff(t) ** 2 / 2
        + nu * (ball_x.diff(t) ** 2 + ball_z.diff(t) ** 2) / 2
        + sp.Rational(2, 5) * nu * spin**2 / 2
    )
    potential = w0**2 * x**2 / 2 + nu * g * ball_z
    dissipation = 2 * n_x * x.diff(t) ** 2 / 2 + 2 * n_eta * nu * (rbar * eta.diff(t)) ** 2 / 2
    lagrangian = kinetic - potential
    forces = {x: f0 * sp.sin(omega * t), eta: 0}
    equations = [
        lagrangian.diff(q.diff(t)).diff(t)
        - lagrangian.diff(q)
        + dissipation.diff(q.diff(t))
        - forces[q]
        for q in (x, eta)
    ]
    xdd, edd = sp.symbols("xdd edd")
    X, XD, E, ED = sp.symbols("X XD E ED")
    plain = {
        x.diff(t, 2): xdd,
        eta.diff(t, 2): edd,
        x.diff(t): XD,
        eta.diff(t): ED,
    }
    equations = [eq.subs(plain).subs({x: X, eta: E}) for eq in equations]
    solution = sp.solve(equations, [xdd, edd], dict=True)[0]
    arguments = (t, X, XD, E, ED, omega, nu, n_x, n_eta, w0, f0, rbar, g)
    return sp.lambdify(arguments, [solution[xdd], solution[edd]], "numpy")


@pytest.fixture(scope="module")
def lagrange():
    return lagrange_accelerations()


@pytest.mark.parametrize("params", [PAPER, OTHER])
def test_accelerations_match_lagrange(lagrange, params):
    t, y, omega = random_states(200, seed=11)
    p = params
    expected = lagrange(t, *y, omega, p.nu, p.n_x, p.n_eta, p.omega0, p.f0, p.rbar, p.g)
    got = accelerations(params, t, y, omega)
    for e, a in zip(expected, got, strict=True):
        np.testing.assert_allclose(a, e, rtol=1e-11, atol=1e-13)


def test_integrators_scalar_right_hand_side_is_the_model():
    # the fast scalar right-hand side used by simulate and steady_state
    t, y, omega = random_states(50, seed=2)
    for k in range(50):
        x_dd, eta_dd, _, _ = scalar_rhs(OTHER, omega[k])(t[k], y[:, k])
        fast = [y[1, k], x_dd, y[3, k], eta_dd]
        np.testing.assert_allclose(fast, rhs(t[k], y[:, k], OTHER, omega[k]), rtol=1e-13)


@pytest.mark.parametrize("params", [PAPER, OTHER], ids=["paper", "other"])
def test_reference_equations_are_the_library_s(params):
    """The brute-force reference's own equations (tests/reference.py) are the model's."""
    import math

    from reference import _accelerations

    t, y, omega = random_states(50, seed=5)
    for k in range(50):
        mine = _accelerations(t[k], y[:, k], params, omega[k], math.sin, math.cos)
        library = rhs(t[k], y[:, k], params, omega[k])[[1, 3]]
        np.testing.assert_allclose(mine, library, rtol=1e-12, atol=1e-12)
    many = _accelerations(t, y, params, omega, np.sin, np.cos)
    np.testing.assert_allclose(np.array(many), rhs(t, y, params, omega)[[1, 3]], rtol=1e-12)


def test_rhs_is_state_derivative_and_vectorised():
    t, y, omega = random_states(5, seed=4)
    derivative = rhs(t, y, PAPER, omega)
    assert derivative.shape == (4, 5)
    np.testing.assert_array_equal(derivative[0], y[1])
    np.testing.assert_array_equal(derivative[2], y[3])
    single = rhs(t[0], y[:, 0], PAPER, omega[0])
    np.testing.assert_allclose(single, derivative[:, 0], rtol=1e-15)


def test_ball_alone_is_a_pendulum_of_length_1_4_rbar():
    # carrier held by a huge mass ratio 0: the ball equation is 1.4 rbar eta'' = -g sin eta
    p = Params(omega0=1.0, nu=0.0, n_x=0.0, f0=0.0, rbar=2.0, n_eta=0.0)
    _, eta_dd = accelerations(p, 0.0, [0.0, 0.0, 0.3, 0.0], 1.0)
    assert eta_dd == pytest.approx(-9.81 * np.sin(0.3) / (1.4 * 2.0), rel=1e-14)


def test_small_motion_matches_linearised_equations():
    # at tiny amplitudes the nonlinear accelerations approach the linear ones
    p = PAPER
    y = np.array([1e-7, 2e-7, -3e-7, 1e-7])
    x_dd, eta_dd = accelerations(p, 0.4, y, 1.2)
    matrix = np.array([[1 + p.nu, -p.nu * p.rbar], [1.0, -1.4 * p.rbar]])
    b = [
        p.f0 * np.sin(1.2 * 0.4) - 2 * p.n_x * y[1] - p.omega0**2 * y[0],
        2 * p.n_eta * p.rbar * y[3] + p.g * y[2],
    ]
    np.testing.assert_allclose([x_dd, eta_dd], np.linalg.solve(matrix, b), rtol=1e-9)
