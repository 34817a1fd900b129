"""The model's domain along a trajectory: its limits as integration events, the checks of
a starting state, and the quantities derived along the samples.

The planar model holds while the ball is below the cavity's equator (``|eta|`` < pi/2) and
pressed on the cavity (R_N > 0); :func:`domain_events` stops an integration where either
ends, with the message of ``MESSAGES``.
"""

import numpy as np

from ..dynamics.contact import required_friction
from ..dynamics.model import accelerations, contact_forces, scalar_rhs
from ..system import validation
from ..system.constants import EQUATOR_ANGLE
from ..system.outcome import DETACHED, EQUATOR

__all__ = [
    "MESSAGES",
    "domain_events",
    "check_start_state",
    "check_start_contact",
    "positive",
    "along_trajectory",
]


MESSAGES = {
    EQUATOR: "the ball reached the cavity's equator |eta| = pi/2 at t = {t:#.4g} s: "
    "outside the model",
    DETACHED: "the normal reaction fell to zero at t = {t:#.4g} s: the ball detaches (6.8), "
    "outside the model",
}


def domain_events(contact_of):
    """The model's domain limits as events for :func:`bva_lib.compiled.integrate.integrate`.

    Parameters
    ----------
    contact_of : callable
        ``contact_of(t, y)`` returns the normal force per ball mass at the state y.

    Returns
    -------
    dict
        ``{"equator": ..., "detached": ...}``: ``|eta|`` reaching pi/2 and the normal
        reaction reaching zero, with their messages.
    """

    def equator(t, y):
        return EQUATOR_ANGLE - abs(y[2])

    def detach(t, y):
        return contact_of(t, y)

    return {EQUATOR: (equator, MESSAGES[EQUATOR]), DETACHED: (detach, MESSAGES[DETACHED])}


def check_start_state(y0):
    """The initial state ``(x, x_dot, eta, eta_dot)`` checked: four finite numbers with the
    ball below the equator (``|eta|`` < pi/2). Raises ``ValueError`` otherwise."""
    y0 = validation.state("y0", y0, 4, "x, x_dot, eta, eta_dot")
    if abs(y0[2]) >= EQUATOR_ANGLE:
        raise ValueError(f"y0: eta must satisfy |eta| < pi/2 rad, got {y0[2]!r}")
    return y0


def check_start_contact(params, omega, y0):
    """The ball must press on the cavity at the start (R_N > 0), or the model does not apply."""
    normal = scalar_rhs(params, omega)(0.0, y0)[3] / params.g
    if normal <= 0:
        raise ValueError(
            f"y0: the normal reaction at the start is {float(normal):.3g} m g <= 0; "
            "the ball is not pressed on the cavity there"
        )


def positive(name, value):
    """``value`` as a float, checked to be a finite number above 0 (``ValueError`` naming
    ``name`` otherwise)."""
    return validation.real(name, value, low=0.0, low_open=True)


def along_trajectory(params, omega, t, y, ground=0.0, force=0.0):
    """Accelerations, friction needed, normal and tangential reactions along samples.

    With a moving ground (``ground``, m/s^2 at the samples) x'' is relative to it and the
    contact takes the absolute acceleration x'' + a_g; ``force`` is a force per carrier
    mass besides the harmonic one (:func:`bva_lib.dynamics.model.free_equations`).
    """
    x_ddot, eta_ddot = accelerations(params, t, y, omega, ground, force)
    q, qd, qdd = (y[0], y[2]), (y[1], y[3]), (x_ddot + ground, eta_ddot)
    normal, tangential = contact_forces(params, q, qd, qdd)
    mu = required_friction(params, y[2], y[3], eta_ddot)
    return x_ddot, eta_ddot, np.atleast_1d(mu), normal, tangential
