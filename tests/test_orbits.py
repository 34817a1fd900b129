"""Periodic orbits' helpers (rolling.orbits): the refined minimum of a sampled period."""

import math

import numpy as np
import pytest

from bva_lib.rolling.orbits import periodic_minimum


def test_the_minimum_of_a_sampled_parabola_is_exact():
    # a parabola through three samples is the parabola itself: the vertex, not the sample
    k = np.arange(8.0)
    values = 2.0 * (k - 3.3) ** 2 - 1.5
    assert values.min() > -1.5 + 0.1
    assert periodic_minimum(values) == pytest.approx(-1.5, abs=1e-12)


@pytest.mark.parametrize("shift", [0.0, 0.37, -0.5])
def test_the_minimum_of_a_sampled_cosine_is_minus_one(shift):
    n = 64
    h = 2 * math.pi / n
    tau = np.arange(n) * h
    values = np.cos(tau - math.pi - shift * h)  # the minimum between samples
    refined = periodic_minimum(values)
    # the parabola leaves out the cosine's quartic term: an error below h^4 / 24, where the
    # nearest sample is off by up to h^2 / 8
    assert refined == pytest.approx(-1.0, abs=h**4 / 24)
    assert refined <= values.min()


def test_the_refinement_is_of_fourth_order():
    def error(n):
        h = 2 * math.pi / n
        return periodic_minimum(np.cos(np.arange(n) * h - math.pi - 0.37 * h)) + 1.0

    assert 1 / 20 < error(128) / error(64) < 1 / 12  # halving the step: a sixteenth


def test_the_period_wraps_round():
    # the smallest sample is the first: its neighbours are the last and the second
    n = 40
    h = 2 * math.pi / n
    values = -np.cos(np.arange(n) * h + 0.3 * h)
    assert np.argmin(values) == 0 or np.argmin(values) == n - 1
    assert periodic_minimum(values) == pytest.approx(-1.0, abs=h**4 / 24)


def test_a_stack_gives_each_rows_minimum():
    rng = np.random.default_rng(4)
    n = 50
    tau = np.arange(n) * 2 * math.pi / n
    amplitudes, phases = rng.uniform(0.5, 2.0, 5), rng.uniform(0, 2 * math.pi, 5)
    stack = amplitudes[:, None] * np.cos(tau[None, :] - phases[:, None])
    rows = periodic_minimum(stack)
    assert rows.shape == (5,)
    np.testing.assert_array_equal(rows, [periodic_minimum(row) for row in stack])
    np.testing.assert_allclose(rows, -amplitudes, rtol=1e-5)


def test_a_flat_signal_keeps_its_sample():
    # no curvature: nothing to refine
    assert periodic_minimum(np.full(10, 0.25)) == 0.25
    assert isinstance(periodic_minimum(np.full(10, 0.25)), float)
