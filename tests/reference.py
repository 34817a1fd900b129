"""Independent reference computations shared by the tests."""

import math

import numpy as np
from scipy.integrate import solve_ivp

from bva_lib import Params, rhs

OTHER = Params(omega0=2.2, nu=0.08, n_x=0.05, f0=0.05 * 9.81, rbar=1.6, n_eta=0.3)
"""A second system, unlike the paper's, for the checks by independent routes."""


def brute_force(params, omega, periods, samples=4000, y0=(0, 0, 0, 0)):
    """One long solve_ivp run from ``y0``, the last period sampled densely.

    The friction ratio is formed from Newton's law for the ball (tangential force
    0.4 m rbar |eta''| from the spin, normal force from (6.4)), not from (6.7).

    Returns
    -------
    amplitude, mu_max, normal_min, final_state
    """
    period = 2 * math.pi / omega
    solution = solve_ivp(
        rhs, (0, periods * period), list(y0), args=(params, omega), method="DOP853",
        rtol=1e-11, atol=1e-13, dense_output=True,
    )  # fmt: skip
    t = (periods - 1) * period + np.linspace(0, period, samples)
    y = solution.sol(t)
    acc = rhs(t, y, params, omega)
    normal = np.cos(y[2]) + (acc[1] * np.sin(y[2]) + params.rbar * y[3] ** 2) / params.g
    tangential = 0.4 * params.rbar * np.abs(acc[3]) / params.g
    return np.ptp(y[0]) / 2, np.max(tangential / normal), np.min(normal), solution.y[:, -1]
