"""An independent minimax tuning of the ball absorber, to check the library's against.

Nothing here calls the library: the linear amplitude is solved from the linearised
equations of motion as printed in :mod:`bva_lib.linear.afc` (carrier x, ball angle
eta, forcing ``f0 sin(omega t)``),

    (omega0^2 - (1 + nu) omega^2 + 2 i n_x omega) X + nu rbar omega^2 E = f0
    omega^2 X + (g - 1.4 rbar omega^2 + 2 i n_eta rbar omega) E = 0,

its peak is found on a dense grid refined around every local maximum, and the peak is
minimised over (log rbar, log n_eta) by Nelder-Mead from Den Hartog's classical tuning of
a TMD of mass ratio nu (the ball as a pendulum of length 1.4 rbar).
"""

import math

import numpy as np
from scipy import optimize

G = 9.81


def amplitude(structure, rbar, n_eta, omega):
    """|X|, the carrier's linear amplitude, m, at the frequencies ``omega`` (rad/s)."""
    s = structure
    g = s.get("g", G)
    w = np.asarray(omega, dtype=float)
    a11 = s["omega0"] ** 2 - (1 + s["nu"]) * w**2 + 2j * s["n_x"] * w
    a12 = s["nu"] * rbar * w**2
    a21 = w**2
    a22 = g - 1.4 * rbar * w**2 + 2j * n_eta * rbar * w
    return np.abs(s["f0"] * a22 / (a11 * a22 - a12 * a21))


def peak(structure, rbar, n_eta):
    """The largest linear amplitude over 0.2 to 3 omega0, m (every local maximum refined)."""
    w = np.linspace(0.2, 3.0, 4001) * structure["omega0"]
    a = amplitude(structure, rbar, n_eta, w)
    interior = np.flatnonzero((a[1:-1] >= a[:-2]) & (a[1:-1] >= a[2:])) + 1
    best = float(a.max())
    for i in interior:
        found = optimize.minimize_scalar(
            lambda x: -float(amplitude(structure, rbar, n_eta, x)),
            bounds=(w[i - 1], w[i + 1]),
            method="bounded",
            options={"xatol": 1e-12},
        )
        best = max(best, -found.fun)
    return best


def minimax(structure):
    """(rbar, n_eta, peak) minimising the largest linear amplitude of ``structure``.

    ``structure`` holds ``omega0``, ``nu``, ``n_x`` and ``f0`` (and optionally ``g``).
    """
    nu, omega0, g = structure["nu"], structure["omega0"], structure.get("g", G)
    omega_a = omega0 / (1 + nu)  # Den Hartog: the absorber's frequency and damping ratio
    zeta = math.sqrt(3 * nu / (8 * (1 + nu)))
    start = np.log([g / (1.4 * omega_a**2), 1.4 * zeta * omega_a])

    def objective(v):
        return peak(structure, math.exp(v[0]), math.exp(v[1]))

    for _ in range(3):  # restarts, so that a collapsed simplex is opened again
        found = optimize.minimize(
            objective,
            start,
            method="Nelder-Mead",
            options={"xatol": 1e-8, "fatol": 1e-14, "maxiter": 4000},
        )
        start = found.x
    return math.exp(found.x[0]), math.exp(found.x[1]), float(found.fun)
