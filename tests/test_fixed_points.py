import dataclasses

import numpy as np
import pytest
from reference import OTHER
from scipy.optimize import brentq

import bva_lib
from bva_lib import (
    PAPER,
    Params,
    equal_height_n_eta,
    equal_height_rbar,
    fixed_point_frequencies,
    linear_response,
)


def height_difference_direct(params):
    """|X(omega1)| - |X(omega2)| from the direct complex solve, not from (5.1)."""
    omega1, omega2 = fixed_point_frequencies(params)
    x, _ = linear_response(params, np.array([omega1, omega2]))
    return abs(x[0]) - abs(x[1])


def test_fixed_point_frequencies_paper():
    omega1, omega2 = fixed_point_frequencies(PAPER)
    assert omega1 == pytest.approx(1.16540, abs=1e-5)
    assert omega2 == pytest.approx(1.36414, abs=1e-5)


@pytest.mark.parametrize("nu", [0.0, 0.01, 0.05, 0.2, 1.0])
def test_fixed_points_solve_the_quadratic(nu):
    # ((1 + nu) gamma^2 - 1)^2 = nu / (2 + nu), solved as a polynomial in gamma^2
    p = dataclasses.replace(PAPER, nu=nu, omega0=2.0)
    roots = np.sort(np.roots([(1 + nu) ** 2, -2 * (1 + nu), 1 - nu / (2 + nu)]).real)
    np.testing.assert_allclose(np.array(fixed_point_frequencies(p)) ** 2, 4.0 * roots, rtol=1e-12)


def test_equal_height_rbar_paper():
    assert equal_height_rbar(PAPER, n_eta=0.18) == pytest.approx(4.5593, abs=5e-4)
    assert equal_height_rbar(PAPER) == equal_height_rbar(PAPER, n_eta=0.18)


def test_equal_height_n_eta_paper():
    roots = equal_height_n_eta(PAPER, rbar=4.559)
    np.testing.assert_allclose(roots, [0.0294, 0.1792], atol=5e-4)
    assert np.all(np.diff(roots) > 0)


SYSTEMS = [
    Params(omega0=2.0, nu=0.02, n_x=0.02, f0=0.1, rbar=1.8, n_eta=0.15),
    Params(omega0=0.8, nu=0.1, n_x=0.01, f0=0.5, rbar=12.0, n_eta=0.1),
    Params(omega0=4.0, nu=0.05, n_x=0.08, f0=1.0, rbar=0.4, n_eta=0.5),
]


@pytest.mark.parametrize("params", SYSTEMS)
def test_equal_height_rbar_other_systems(params):
    rbar = equal_height_rbar(params)
    tuned = dataclasses.replace(params, rbar=rbar)
    height = abs(linear_response(tuned, fixed_point_frequencies(tuned)[0])[0])
    assert abs(height_difference_direct(tuned)) < 1e-9 * height
    # it is a genuine crossing: the difference changes sign across it
    below = height_difference_direct(dataclasses.replace(params, rbar=rbar * 0.99))
    above = height_difference_direct(dataclasses.replace(params, rbar=rbar * 1.01))
    assert below * above < 0


@pytest.mark.parametrize("params", SYSTEMS)
@pytest.mark.slow
def test_equal_height_n_eta_other_systems(params):
    rbar = equal_height_rbar(params)
    roots = equal_height_n_eta(params, rbar=rbar)
    assert len(roots) >= 1
    for n_eta in roots:
        tuned = dataclasses.replace(params, rbar=rbar, n_eta=n_eta)
        height = abs(linear_response(tuned, fixed_point_frequencies(tuned)[0])[0])
        assert abs(height_difference_direct(tuned)) < 1e-9 * height
    # brute force: sign changes of the direct-solve difference on a fine independent grid
    grid = params.omega0 * np.geomspace(1e-4, 10, 20001)
    signs = np.sign(
        [height_difference_direct(dataclasses.replace(params, rbar=rbar, n_eta=n)) for n in grid]
    )
    assert np.count_nonzero(signs[1:] != signs[:-1]) == len(roots)


def test_tuning_needs_an_absorber():
    with pytest.raises(ValueError, match="nu must be > 0"):
        equal_height_rbar(dataclasses.replace(PAPER, nu=0.0))
    with pytest.raises(ValueError, match="nu must be > 0"):
        equal_height_n_eta(dataclasses.replace(PAPER, nu=0.0))


def test_equal_height_curve_rows_have_equal_heights():
    rbar = bva_lib.equal_height_rbar(PAPER, n_eta=0.18)
    curve = bva_lib.equal_height_curve(PAPER, [0.97 * rbar, rbar, 1.03 * rbar])
    assert curve.shape[1] == 3 and len(curve) >= 2
    for r, n_eta, height in curve:
        at = dataclasses.replace(PAPER, rbar=r, n_eta=n_eta)
        a1, a2 = bva_lib.linear_amplitude(at, np.array(bva_lib.fixed_point_frequencies(at)))
        assert a1 == pytest.approx(a2, rel=1e-9) and a1 == pytest.approx(height, rel=1e-12)
    # at the rbar found with n_eta = 0.18 held, the curve returns that n_eta
    row = curve[np.argmin(abs(curve[:, 0] - rbar))]
    assert row[1] == pytest.approx(0.18, rel=1e-6)
    assert bva_lib.equal_height_curve(PAPER, [1e-3]).shape == (0, 3)


def test_fixed_point_band_frames_the_fixed_points_and_what_is_included():
    from bva_lib.linear.fixed_points import fixed_point_band

    omega1, omega2 = fixed_point_frequencies(PAPER)
    spacing = omega2 - omega1
    low, high = fixed_point_band(PAPER, (1.8, 2.2))
    assert (low, high) == pytest.approx((omega1 - 1.8 * spacing, omega2 + 2.2 * spacing))
    low, high = fixed_point_band(PAPER, (1.0, 1.0), include=[0.9, 2.0])
    assert (low, high) == pytest.approx((0.9 - spacing, 2.0 + spacing))
    heavy = dataclasses.replace(PAPER, nu=0.3)  # a wide margin may not reach 0 rad/s
    assert fixed_point_band(heavy, (50.0, 0.0))[0] == pytest.approx(
        0.1 * fixed_point_frequencies(heavy)[0]
    )
    with pytest.raises(ValueError, match="margin"):
        fixed_point_band(PAPER, (-1.0, 1.0))
    with pytest.raises(ValueError, match="nu must be > 0"):
        fixed_point_band(dataclasses.replace(PAPER, nu=0.0))


@pytest.mark.parametrize("params", [PAPER, *SYSTEMS])
def test_second_step_at_the_first_steps_rbar_returns_the_held_n_eta(params):
    # both steps solve A(omega1) = A(omega2): at the rbar found with n_eta held, that n_eta
    # is a crossing of the second step
    rbar = equal_height_rbar(params)
    roots = equal_height_n_eta(params, rbar=rbar)
    assert np.min(np.abs(roots / params.n_eta - 1)) < 1e-9


def test_fixed_point_heights_of_no_values_is_an_empty_table():
    # what an empty list of crossings gives, so that column indexing still works
    heights = bva_lib.fixed_point_heights(PAPER, "n_eta", [])
    assert heights.shape == (0, 2)
    assert bva_lib.fixed_point_heights(PAPER, "n_eta", [0.18]).shape == (1, 2)


@pytest.mark.parametrize(
    "name", ["rbar", "n_eta", "n_x", "f0", "g", "nu", "omega0", "n_y", "omega0_y"]
)
def test_fixed_point_heights_of_many_values_are_those_of_each_system(name):
    # many values are evaluated at once (the closed form is elementwise): the same bits as
    # one Params per value, and a value out of range names the field
    values = np.geomspace(0.05, 6.0, 9)
    expected = [
        bva_lib.linear_amplitude(
            changed := dataclasses.replace(OTHER, **{name: v}),
            np.array(bva_lib.fixed_point_frequencies(changed)),
        )
        for v in values
    ]
    np.testing.assert_array_equal(bva_lib.fixed_point_heights(OTHER, name, values), expected)
    with pytest.raises(ValueError, match=f"Params.{name} = -1.0 is out of range"):
        bva_lib.fixed_point_heights(OTHER, name, [0.1, -1.0])


# ------------------------------------------------- the ball's own invariant points (erratum)


def _amplitude(params, omega, n_eta):
    """The carrier's amplitude by a direct solve of the linearised equations."""
    x_amp, _ = bva_lib.linear_response(dataclasses.replace(params, n_eta=n_eta), omega)
    return abs(x_amp)


@pytest.mark.parametrize(
    "params", [PAPER, *SYSTEMS], ids=["paper", "other-1", "other-2", "other-3"]
)
def test_the_invariant_points_are_where_the_locked_and_the_free_ball_give_one_height(params):
    """Second route: crossings of the free (n_eta -> 0) and locked (n_eta -> inf) curves."""
    from bva_lib.linear.fixed_points import invariant_frequencies

    undamped = dataclasses.replace(params, n_x=0.0)
    omega1, omega2 = invariant_frequencies(params)

    def gap(omega):
        return np.log(_amplitude(undamped, omega, 1e-9)) - np.log(_amplitude(undamped, omega, 1e9))

    # the free ball's resonances split the axis; a crossing lies between each pair
    grid = np.linspace(0.3, 2.5, 4001) * params.omega0
    values = np.array([gap(w) for w in grid])
    finite = np.isfinite(values)
    signs = np.sign(values[finite])
    where = grid[finite][:-1][signs[:-1] != signs[1:]]
    roots = []
    for w in where:
        k = int(np.searchsorted(grid, w))
        a, b = grid[k], grid[k + 1]
        if np.sign(gap(a)) != np.sign(gap(b)) and abs(gap(a)) < 5 and abs(gap(b)) < 5:
            roots.append(brentq(gap, a, b, xtol=1e-14))
    assert roots == pytest.approx([omega1, omega2], rel=1e-9)
    # and there the height is the same for every n_eta
    for omega in (omega1, omega2):
        heights = [_amplitude(undamped, omega, n) for n in (1e-3, 0.05, 0.3, 2.0, 50.0)]
        assert max(heights) == pytest.approx(min(heights), rel=1e-11)


def test_the_paper_s_frequencies_are_not_invariant_for_the_ball():
    from bva_lib.linear.fixed_points import invariant_frequencies

    omega1, omega2 = invariant_frequencies(PAPER)
    assert (round(omega1, 3), round(omega2, 3)) == (1.178, 1.346)
    gammas = np.array(bva_lib.fixed_point_frequencies(PAPER))
    heights = [
        bva_lib.linear_amplitude(dataclasses.replace(PAPER, n_eta=n), gammas)
        for n in (0.02, 0.18, 0.5)
    ]
    assert np.max(heights, axis=0) / np.min(heights, axis=0) == pytest.approx([1.9, 1.9], abs=0.4)


def test_the_invariant_point_tuning_is_the_equivalent_tuned_mass_damper_s():
    """Equal invariant heights and flat tops: Den Hartog's tuning of the equivalent TMD."""
    from bva_lib.linear.fixed_points import invariant_heights, invariant_point_tuning

    for params in (PAPER, *SYSTEMS):
        found = invariant_point_tuning(params)
        classical = bva_lib.tune(params, "den_hartog")
        assert found["rbar"] == pytest.approx(classical.rbar, rel=1e-12)
        assert found["n_eta"] == pytest.approx(classical.n_eta, rel=1e-8)
        low, high = invariant_heights(params, found["rbar"])
        assert low == pytest.approx(high, rel=1e-12) == found["height"]
        # equal heights at that rbar by a root search on the direct solve, for any n_eta
        undamped = dataclasses.replace(params, n_x=0.0, rbar=found["rbar"])
        for n in (0.3 * found["n_eta"], 3 * found["n_eta"]):
            pair = [_amplitude(undamped, w, n) for w in (found["omega1"], found["omega2"])]
            assert pair[0] == pytest.approx(pair[1], rel=1e-10)


def test_invariant_points_refuse_a_system_without_a_ball():
    from bva_lib.linear.fixed_points import invariant_frequencies

    with pytest.raises(ValueError, match="nu"):
        invariant_frequencies(dataclasses.replace(PAPER, nu=0.0))
    with pytest.raises(ValueError, match="rbar"):
        invariant_frequencies(PAPER, rbar=-1.0)
