"""The cavity's reactions on the ball (dynamics.contact) against hand-worked cases."""

import math

import numpy as np
import pytest
from reference import OTHER

from bva_lib import (
    PAPER,
    normal_reaction,
    required_friction,
    tangential_reaction,
)


def test_contact_functions_directly():
    p = PAPER
    # ball at rest at the bottom of a resting cavity: full weight, no friction needed
    assert normal_reaction(p, 0.0, 0.0, 0.0) == pytest.approx(1.0)
    assert required_friction(p, 0.0, 0.0, 0.0) == 0.0
    assert tangential_reaction(p, 0.0, 0.0, 0.0, 0.0) == 0.0
    # a state with a non-positive normal reaction has no friction number
    assert math.isnan(required_friction(p, 1.2, 0.0, -20.0))
    ratio = required_friction(p, np.array([0.1, 1.2]), np.array([0.2, 0.0]), np.array([0.5, -20]))
    assert np.isfinite(ratio[0]) and np.isnan(ratio[1])


def test_no_friction_number_outside_the_cavity():
    assert math.isnan(required_friction(PAPER, 2.0, 0.0, 0.1))
    assert math.isnan(required_friction(PAPER, -3.0, 0.1, 0.0))


@pytest.mark.parametrize("params", [PAPER, OTHER], ids=["paper", "other"])
def test_the_normal_reaction_is_the_balls_momentum_balance_across_the_cavity(params):
    # R_N / (m g) = cos(eta) + (x'' sin(eta) + rbar eta'^2) / g: weight, the carrier's push and
    # the centripetal force, written out here from the ball's momentum balance
    rng = np.random.default_rng(3)
    eta, eta_dot, x_ddot = rng.uniform(-1.2, 1.2, 50), rng.normal(size=50), rng.normal(size=50)
    want = np.cos(eta) + (x_ddot * np.sin(eta) + params.rbar * eta_dot**2) / params.g
    np.testing.assert_allclose(normal_reaction(params, eta, eta_dot, x_ddot), want, rtol=1e-13)


@pytest.mark.parametrize("eta", [0.0, 0.3, -0.7])
def test_a_ball_held_still_on_the_cavity_wall_feels_the_weights_components(eta):
    # nothing moves: the cavity carries the weight, cos(eta) across the wall, sin(eta) along it
    assert normal_reaction(PAPER, eta, 0.0, 0.0) == pytest.approx(math.cos(eta), rel=1e-14)
    assert tangential_reaction(PAPER, eta, 0.0, 0.0, 0.0) == pytest.approx(
        math.sin(eta), abs=1e-15
    )


def test_the_friction_pulls_a_ball_at_the_bottom_along_with_the_carrier():
    # at the bottom, the ball at rest in the accelerating cavity: friction alone gives it x''
    # (along tau = (-1, 0) at eta = 0: R_tau = -m x''); the normal reaction stays the weight
    for x_ddot in (0.5, -2.0):
        assert tangential_reaction(PAPER, 0.0, 0.0, 0.0, x_ddot) == pytest.approx(
            -x_ddot / PAPER.g, rel=1e-14
        )
        assert normal_reaction(PAPER, 0.0, 0.0, x_ddot) == pytest.approx(1.0, rel=1e-14)
