"""The ball's setting and its equivalent tuned mass damper, mapped once.

Linearised, the rolling ball is exactly a tuned mass damper (chapter 03): with the scaled
relative displacement q = 1.4 rbar eta, the carrier carries M + 2m/7 (the spin's share of
the ball, :data:`~bva_lib.system.constants.SPIN_SHARE`) and the absorber has the mass
5m/7 (:data:`~bva_lib.system.constants.SWING_SHARE`), the frequency
omega_a = sqrt(g / (1.4 rbar)) and the damping ratio zeta_a = n_eta / (1.4 omega_a).
"""

import math

from .constants import ROLLING_INERTIA, SPIN_SHARE, SWING_SHARE

__all__ = [
    "ball_frequency",
    "ball_damping_ratio",
    "ball_setting",
    "carrier_share",
    "effective_mass_ratio",
]


def ball_frequency(rbar, g):
    """The ball's small-oscillation frequency in a fixed cavity, sqrt(g / (1.4 rbar)), rad/s.

    Parameters
    ----------
    rbar : float
        R - r, the radius of the ball centre's path, m.
    g : float
        Gravitational acceleration, m/s^2.
    """
    return math.sqrt(g / (ROLLING_INERTIA * rbar))


def ball_damping_ratio(n_eta, omega_a):
    """The ball's damping ratio zeta_a = n_eta / (1.4 omega_a), 1.

    Parameters
    ----------
    n_eta : float
        The ball's damping rate, 1/s.
    omega_a : float
        The ball's frequency, rad/s (:func:`ball_frequency`).
    """
    return n_eta / (ROLLING_INERTIA * omega_a)


def ball_setting(omega_a, zeta_a, g):
    """The setting (rbar, n_eta) that gives the ball the frequency ``omega_a`` (rad/s) and
    the damping ratio ``zeta_a``: (g / (1.4 omega_a^2) m, 1.4 zeta_a omega_a 1/s)."""
    return g / (ROLLING_INERTIA * omega_a**2), ROLLING_INERTIA * zeta_a * omega_a


def carrier_share(nu):
    """(M + 2m/7) / M = 1 + 2 nu / 7: the carrier's mass with the ball's spin on it, per M."""
    return 1 + SPIN_SHARE * nu


def effective_mass_ratio(nu):
    """The equivalent TMD's mass ratio (5 nu / 7) / (1 + 2 nu / 7) for the ball's ``nu`` = m/M."""
    return SWING_SHARE * nu / carrier_share(nu)
