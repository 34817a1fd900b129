"""The model's constants (bva_lib.system.constants) from their definitions.

The solid sphere's moment of inertia by integration over its volume, the rolling swing's
inertia and the two shares of the ball's mass from it, gravity's two values.
"""

import math

import pytest
from scipy.integrate import quad

from bva_lib.system import constants


def test_the_spin_inertia_is_the_solid_sphere_s_by_integration():
    # J / (m r^2) of a unit ball of uniform density: the integral of (x^2 + y^2) over the
    # volume, by shells of radius s (a shell's mean x^2 + y^2 is 2 s^2 / 3), per its volume
    integral, _ = quad(lambda s: 4 * math.pi * s**2 * (2 * s**2 / 3), 0.0, 1.0)
    assert constants.SPIN_INERTIA == pytest.approx(integral / (4 * math.pi / 3), rel=1e-12)


def test_the_swing_inertia_and_the_shares_follow_from_the_spin():
    assert constants.ROLLING_INERTIA == pytest.approx(1 + constants.SPIN_INERTIA, rel=1e-15)
    assert constants.SWING_SHARE == pytest.approx(1 / constants.ROLLING_INERTIA, rel=1e-15)
    assert constants.SPIN_SHARE == pytest.approx(
        constants.SPIN_INERTIA / constants.ROLLING_INERTIA, rel=1e-15
    )
    assert constants.SWING_SHARE + constants.SPIN_SHARE == pytest.approx(1.0, rel=1e-15)


def test_gravity_and_the_equator():
    assert constants.G == 9.81  # the paper's
    assert constants.STANDARD_GRAVITY == 9.80665  # ISO 80000-3
    assert math.sin(constants.EQUATOR_ANGLE) == 1.0 and math.cos(constants.EQUATOR_ANGLE) < 1e-15
