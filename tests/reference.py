"""Independent reference computations shared by the tests."""

import functools
import math

import numpy as np
from scipy.integrate import solve_ivp

from bva_lib import Params, system_from

OTHER = Params(omega0=2.2, nu=0.08, n_x=0.05, f0=0.05 * 9.81, rbar=1.6, n_eta=0.3)
"""A second system, unlike the paper's, for the checks by independent routes."""

DETUNED = system_from(
    {"omega0": 2.0, "nu": 0.05, "n_x": 0.02, "f0_g": 0.03, "rbar": 1.0, "n_eta": 0.05}
)
"""A detuned ball whose second resonance is small (the nonlinear peak's and tuning's tests)."""


def _accelerations(t, y, p, omega, sin, cos):
    """x'' and eta'' of the rolling model, written out here from its equations.

    (1 + nu) x'' - nu rbar cos(eta) eta'' = f0 sin(omega t) - 2 n_x x' - omega0^2 x
                                             - nu rbar sin(eta) eta'^2,
    -cos(eta) x'' + 1.4 rbar eta'' = -g sin(eta) - 2 n_eta rbar eta',

    solved by Cramer's rule (``sin``, ``cos``: ``math``'s for one state, NumPy's for many).
    """
    x, xd, eta, etad = y[0], y[1], y[2], y[3]
    s, c = sin(eta), cos(eta)
    f1 = p.f0 * sin(omega * t) - 2 * p.n_x * xd - p.omega0**2 * x - p.nu * p.rbar * s * etad**2
    f2 = -p.g * s - 2 * p.n_eta * p.rbar * etad
    det = (1 + p.nu) * 1.4 * p.rbar - p.nu * p.rbar * c**2
    return (f1 * 1.4 * p.rbar + p.nu * p.rbar * c * f2) / det, ((1 + p.nu) * f2 + c * f1) / det


@functools.cache
def brute_force(params, omega, periods, samples=4000, y0=(0, 0, 0, 0)):
    """One long solve_ivp run from ``y0``, the last period sampled densely.

    The equations are written out here (:func:`_accelerations`, checked against the
    library's ``rhs`` in ``test_reference_equations_are_the_library_s``), not taken from
    the library. The friction ratio is formed from Newton's law for the ball
    (tangential force 0.4 m rbar |eta''| from the spin, normal force from (6.4)), not
    from (6.7). Results are kept: a run another test already made is not repeated.

    Returns
    -------
    amplitude, mu_max, normal_min, final_state
    """

    def rhs(t, y):
        x_dd, eta_dd = _accelerations(t, y, params, omega, math.sin, math.cos)
        return (y[1], x_dd, y[3], eta_dd)

    period = 2 * math.pi / omega
    solution = solve_ivp(
        rhs,
        (0, periods * period),
        list(y0),
        method="DOP853",
        rtol=1e-11,
        atol=1e-13,
        dense_output=True,
    )
    t = (periods - 1) * period + np.linspace(0, period, samples)
    y = solution.sol(t)
    x_dd, eta_dd = _accelerations(t, y, params, omega, np.sin, np.cos)
    normal = np.cos(y[2]) + (x_dd * np.sin(y[2]) + params.rbar * y[3] ** 2) / params.g
    tangential = 0.4 * params.rbar * np.abs(eta_dd) / params.g
    return np.ptp(y[0]) / 2, np.max(tangential / normal), np.min(normal), tuple(solution.y[:, -1])
