"""The constants of the model, each defined here once and imported wherever it is used.

The ball is a solid sphere of mass m and radius r rolling in a spherical cavity, so its
moment of inertia about its centre is J = (2/5) m r^2. Rolling without slip adds that
spin to the ball's swing: the swing's inertia is (1 + 2/5) m rbar^2 = (7/5) m rbar^2, and
of the ball's mass only the share 5/7 acts as the mass of an equivalent pendulum; the
spin's share 2/7 rides with the carrier. Gravity is the paper's 9.81 m/s^2 in the model;
records given in units of g are converted with the standard gravity of their definition.
"""

import math

__all__ = [
    "SPIN_INERTIA",
    "ROLLING_INERTIA",
    "SWING_SHARE",
    "SPIN_SHARE",
    "G",
    "STANDARD_GRAVITY",
    "EQUATOR_ANGLE",
]

SPIN_INERTIA = 0.4
"""The ball's moment of inertia about its centre per m r^2 (a solid sphere's 2/5)."""

ROLLING_INERTIA = 1.4
"""The rolling ball's swing inertia per m rbar^2, 1 + 2/5 = 7/5 = 1.4."""

SWING_SHARE = 5 / 7
"""The share of the ball's mass that acts as the equivalent pendulum's mass, 5/7."""

SPIN_SHARE = 2 / 7
"""The share of the ball's mass that its spin moves onto the carrier, 2/7."""

G = 9.81
"""Gravitational acceleration of the model (the paper's), m/s^2."""

STANDARD_GRAVITY = 9.80665
"""Standard gravity of ISO 80000-3 in m/s^2, the unit g of ground-motion records."""

EQUATOR_ANGLE = math.pi / 2
"""The cavity's equator, where ``|eta|`` reaches pi/2 rad, the edge of the model's domain."""
