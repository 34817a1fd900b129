"""Settling onto a periodic orbit (bva_lib.numerics.settle) on maps with a known fixed point.

A linear Poincare map x -> x* + rho (x - x*) contracts geometrically: its changes are
d_k = d_0 rho^k and the distance left after a change d is the series d rho / (1 - rho).
"""

import math

import numpy as np
import pytest

from bva_lib.numerics.settle import distance_to_orbit, settle


@pytest.mark.parametrize("rho", [0.3, 0.8, 0.97])
def test_the_distance_of_geometric_changes_is_the_rest_of_the_series(rho):
    changes = 0.5 * rho ** np.arange(40)
    assert distance_to_orbit(changes) == pytest.approx(changes[-1] * rho / (1 - rho), rel=1e-9)


def test_changes_that_do_not_decay_or_too_few_are_infinitely_far():
    assert distance_to_orbit(np.ones(30)) == math.inf
    assert distance_to_orbit(1.1 ** np.arange(30)) == math.inf
    assert distance_to_orbit(0.5 ** np.arange(19)) == math.inf  # under the window of 20


def linear_map(rho, fixed):
    def advance(state, first_period, n):
        samples = [state]
        for _ in range(n):
            samples.append(fixed + rho * (samples[-1] - fixed))
        samples = np.array(samples)
        return "ok", "", None, samples, np.ones(len(fixed)), samples[-1]

    return advance


@pytest.mark.parametrize("rho", [0.5, 0.9])
def test_a_contracting_map_settles_within_its_tolerance(rho):
    fixed = np.array([1.0, -2.0])
    run = settle(linear_map(rho, fixed), np.zeros(2), tol=1e-6, max_periods=2000, chunk=10)
    assert run.ok and run.status == "ok" and run.periods % 10 == 0
    assert np.max(np.abs(run.state - fixed)) < 1e-6  # the true distance, not the estimate
    assert run.distance < 1e-6


def test_a_map_that_does_not_contract_is_not_converged():
    # (rho = 1 is a map already at its fixed point: it settles at once)
    run = settle(linear_map(1.05, np.zeros(1)), np.ones(1), tol=1e-6, max_periods=60, chunk=20)
    assert run.status == "not_converged" and not run.ok and run.periods == 60
    # an undamped swing: -1, +1, -1, ... never settles
    flip = linear_map(-1.0, np.zeros(1))
    run = settle(flip, np.ones(1), tol=1e-6, max_periods=60, chunk=20)
    assert run.status == "not_converged" and run.distance == math.inf


def test_a_step_s_event_ends_the_settling_with_its_status():
    def advance(state, first_period, n):
        return "equator", "the ball reached the equator", 12.5, None, None, state

    run = settle(advance, np.zeros(2), tol=1e-6, max_periods=100, chunk=10)
    assert (run.status, run.t_event, run.periods) == ("equator", 12.5, 0)
    assert math.isnan(run.distance) and not run.ok
