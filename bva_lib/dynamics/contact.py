"""The contact force between ball and cavity, and the friction pure rolling needs.

Section VI of the paper, with the lost dots restored and the sign of the
damper term in (6.5) corrected (see the notebook ``01_model``). All forces are
per ball weight ``m g`` (dimensionless), which is how the book reports them.

Along the tangent tau = (-cos eta, 0, sin eta), the direction in which the ball
centre moves relative to the cavity when eta_dot > 0::

    R_N   / m = g cos(eta) + x'' sin(eta) + rbar eta'^2                       (6.4)
    R_tau / m = g sin(eta) - x'' cos(eta) + rbar eta'' + 2 n_eta rbar eta'    (6.5)

and, by the ball's equation of motion, R_tau = -0.4 m rbar eta''. Pure rolling
needs ``|R_tau|`` <= mu R_N with R_N > 0, so the least friction coefficient is (6.7)::

    mu = |0.4 eta'' cos eta| / (g/rbar + 1.4 eta'' sin eta + 2 n_eta eta' sin eta + eta'^2 cos eta)

The denominator is R_N cos(eta) / (m rbar): for ``|eta|`` < pi/2 it has the sign of
R_N, so a non-positive denominator means the ball has left the surface and no
friction coefficient exists (NaN).
"""

import numpy as np

from ..system.constants import EQUATOR_ANGLE, ROLLING_INERTIA, SPIN_INERTIA
from .model import contact_forces

__all__ = ["normal_reaction", "tangential_reaction", "required_friction"]


def normal_reaction(params, eta, eta_dot, x_ddot):
    """Normal reaction R_B^N of the cavity on the ball, (6.4), per ball weight.

    Parameters
    ----------
    params : Params
    eta, eta_dot : float or ndarray
        Ball angle (rad) and rate (rad/s).
    x_ddot : float or ndarray
        Carrier acceleration, m/s^2.

    Returns
    -------
    float or ndarray
        R_N / (m g), dimensionless; 1 for the ball at rest at the bottom, <= 0 means
        detachment (6.8).
    """
    eta = np.asarray(eta, dtype=float)
    zero = np.zeros_like(eta)
    normal, _ = contact_forces(params, (zero, eta), (zero, eta_dot), (x_ddot, zero))
    return normal


def tangential_reaction(params, eta, eta_dot, eta_ddot, x_ddot):
    """Tangential (friction) reaction R_B^tau along tau = (-cos eta, sin eta), (6.5) corrected.

    Parameters
    ----------
    params : Params
    eta, eta_dot, eta_ddot : float or ndarray
        Ball angle (rad), rate (rad/s) and angular acceleration (rad/s^2).
    x_ddot : float or ndarray
        Carrier acceleration, m/s^2.

    Returns
    -------
    float or ndarray
        R_tau / (m g), dimensionless. Along a solution of the equations of motion it
        equals -0.4 rbar eta_ddot / g.
    """
    eta = np.asarray(eta, dtype=float)
    p = params
    return (
        p.g * np.sin(eta)
        - x_ddot * np.cos(eta)
        + p.rbar * eta_ddot
        + 2 * p.n_eta * p.rbar * eta_dot
    ) / p.g


def required_friction(params, eta, eta_dot, eta_ddot):
    """Least dry-friction coefficient for rolling without sliding, (6.7) with the dots restored.

    Parameters
    ----------
    params : Params
    eta, eta_dot, eta_ddot : float or ndarray
        Ball angle (rad), rate (rad/s) and angular acceleration (rad/s^2) on a
        solution of the equations of motion, ``|eta|`` < pi/2.

    Returns
    -------
    float or ndarray
        ``|R_tau|`` / R_N, dimensionless; NaN where the normal reaction is not positive
        (the ball has left the surface: no friction coefficient keeps it rolling) and
        where ``|eta|`` >= pi/2 (outside the model).
    """
    eta = np.asarray(eta, dtype=float)
    p = params
    numerator = np.abs(SPIN_INERTIA * eta_ddot * np.cos(eta))
    denominator = (
        p.g / p.rbar
        + ROLLING_INERTIA * eta_ddot * np.sin(eta)
        + 2 * p.n_eta * eta_dot * np.sin(eta)
        + eta_dot**2 * np.cos(eta)
    )
    with np.errstate(divide="ignore", invalid="ignore"):
        inside = (denominator > 0) & (np.abs(eta) < EQUATOR_ANGLE)
        ratio = np.where(inside, numerator / denominator, np.nan)
    return ratio if ratio.ndim else float(ratio)
