"""Tuning methods beyond equal heights, each against an independent computation."""

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import minimize

from bva_lib import PAPER, Params, linear_amplitude, linear_response
from bva_lib.linear.optimal import (
    METHODS,
    equivalent_tmd,
    from_tmd,
    mean_square_response,
    tmd_amplitude,
    tune,
)

OTHERS = [
    Params(omega0=2.0, nu=0.02, n_x=0.02, f0=0.1, rbar=1.8, n_eta=0.15),
    Params(omega0=0.8, nu=0.1, n_x=0.01, f0=0.5, rbar=12.0, n_eta=0.1),
]


def dense_peak(params, span=(0.5, 1.6), n=200001):
    """Independent peak: the direct complex solve on a dense grid, no stationarity polynomial."""
    omega = params.omega0 * np.linspace(*span, n)
    return float(np.max(np.abs(linear_response(params, omega)[0])))


@pytest.mark.parametrize("params", [PAPER, *OTHERS])
def test_equivalent_tmd_has_the_same_afc(params):
    omega = np.linspace(0.05, 3, 3001) * params.omega0
    tmd = equivalent_tmd(params)
    np.testing.assert_allclose(
        tmd_amplitude(tmd, params.f0, omega), linear_amplitude(params, omega), rtol=1e-11
    )
    rbar, n_eta = from_tmd(params, tmd.frequency_ratio, tmd.absorber_damping)
    assert (rbar, n_eta) == pytest.approx((params.rbar, params.n_eta), rel=1e-12)


def test_minimax_beats_the_paper_and_has_equal_maxima():
    graphical, minimax = tune(PAPER, "graphical"), tune(PAPER, "minimax")
    assert graphical.peak == pytest.approx(1.030, abs=5e-4)
    assert minimax.peak < graphical.peak
    tuned = dataclasses.replace(PAPER, rbar=minimax.rbar, n_eta=minimax.n_eta)
    assert dense_peak(tuned) == pytest.approx(minimax.peak, rel=1e-8)
    # at the H-infinity optimum of a two-peak AFC the two maxima are equal
    from bva_lib import linear_peaks

    heights = [p.amplitude for p in linear_peaks(tuned)]
    assert len(heights) == 2 and heights[0] == pytest.approx(heights[1], rel=1e-5)


@pytest.mark.parametrize("params", [PAPER, *OTHERS])
def test_minimax_is_a_minimum_on_an_independent_grid(params):
    best = tune(params, "minimax")
    for dr in (-0.01, 0.0, 0.01):
        for dn in (-0.05, 0.0, 0.05):
            trial = dataclasses.replace(
                params, rbar=best.rbar * (1 + dr), n_eta=best.n_eta * (1 + dn)
            )
            assert dense_peak(trial, n=40001) >= best.peak * (1 - 1e-7)


def test_minimax_is_found_from_far_starts():
    from bva_lib.linear.optimal import nelder_mead_setting, peak_amplitude

    reference = tune(PAPER, "minimax")
    for start in [(2.0, 0.05), (9.0, 0.6), (4.0, 1.0)]:
        rbar, n_eta = nelder_mead_setting(PAPER, peak_amplitude, [start])
        assert (rbar, n_eta) == pytest.approx((reference.rbar, reference.n_eta), rel=1e-4)


@pytest.mark.parametrize("params", [PAPER, *OTHERS])
def test_mean_square_equals_the_integral_of_the_afc(params):
    def integrand(w):
        return abs(linear_response(params, w)[0] / params.f0) ** 2

    peaks = [params.omega0 * s for s in (0.8, 0.9, 1.0, 1.1, 1.2)]
    integral = quad(
        integrand, 0, 10 * params.omega0, points=peaks, limit=500, epsabs=0, epsrel=1e-11
    )[0]
    tail = quad(integrand, 10 * params.omega0, np.inf, epsabs=0, epsrel=1e-10)[0]
    assert mean_square_response(params) == pytest.approx((integral + tail) / math.pi, rel=1e-8)


def test_h2_optimum_is_stationary():
    best = tune(PAPER, "h2")
    value = best.mean_square
    for dr, dn in [(1e-3, 0), (-1e-3, 0), (0, 1e-3), (0, -1e-3)]:
        trial = dataclasses.replace(PAPER, rbar=best.rbar * (1 + dr), n_eta=best.n_eta * (1 + dn))
        assert mean_square_response(trial) >= value * (1 - 1e-12)
    assert best.mean_square < tune(PAPER, "graphical").mean_square


def numerical_h_infinity_tmd(mu):
    """Independent: the H-infinity optimum (f, zeta) of a TMD on an undamped primary."""
    omega = np.linspace(0.6, 1.5, 60001)

    def peak(v):
        tmd = dataclasses.replace(
            equivalent_tmd(PAPER),
            mass_ratio=mu,
            primary_frequency=1.0,
            primary_damping=0.0,
            frequency_ratio=v[0],
            absorber_damping=v[1],
            force_scale=1.0,
        )
        return float(np.max(tmd_amplitude(tmd, 1.0, omega)))

    start = [1 / (1 + mu), math.sqrt(3 * mu / (8 * (1 + mu)))]
    result = minimize(
        peak, start, method="Nelder-Mead", options={"xatol": 1e-9, "fatol": 1e-12, "maxiter": 4000}
    )
    return result.x, result.fun


@pytest.mark.parametrize("nu", [0.05, 0.2])
def test_nishihara_asami_is_the_exact_optimum_and_den_hartog_is_close(nu):
    undamped = dataclasses.replace(PAPER, nu=nu, n_x=0.0)
    mu = equivalent_tmd(undamped).mass_ratio
    (f_opt, zeta_opt), peak_opt = numerical_h_infinity_tmd(mu)
    exact = tune(undamped, "nishihara_asami")
    tmd = equivalent_tmd(dataclasses.replace(undamped, rbar=exact.rbar, n_eta=exact.n_eta))
    assert tmd.frequency_ratio == pytest.approx(f_opt, rel=1e-4)
    assert tmd.absorber_damping == pytest.approx(zeta_opt, rel=2e-3)
    classic = tune(undamped, "den_hartog")
    tmd = equivalent_tmd(dataclasses.replace(undamped, rbar=classic.rbar, n_eta=classic.n_eta))
    assert tmd.frequency_ratio == pytest.approx(1 / (1 + mu), rel=1e-12)
    assert classic.peak == pytest.approx(exact.peak, rel=1e-2)  # within 1 % of the optimum
    assert exact.peak <= classic.peak * (1 + 1e-6)


@pytest.mark.parametrize("params", [PAPER, *OTHERS])
def test_ioi_ikeda_is_near_the_damped_optimum(params):
    fit, best = tune(params, "ioi_ikeda"), tune(params, "minimax")
    assert fit.peak == pytest.approx(best.peak, rel=1e-2)
    assert fit.rbar == pytest.approx(best.rbar, rel=2e-2)


def test_every_method_and_bad_input():
    for method in METHODS:
        result = tune(PAPER, method)
        assert result.method == method and result.peak > 0 and result.rbar > 0
    with pytest.raises(ValueError, match="method must be one of"):
        tune(PAPER, "best")
    with pytest.raises(ValueError, match="nu must be > 0"):
        tune(dataclasses.replace(PAPER, nu=0.0), "minimax")


LIGHT_BALL = Params(omega0=0.3, nu=0.005, n_x=0.0006, f0=0.00981, rbar=78.5, n_eta=0.015)


def test_h2_of_a_light_ball_stops_at_a_stationary_point_without_running_to_the_limit():
    from bva_lib.linear.optimal import closed_form_setting, nelder_mead_setting

    calls = []

    def counted(params):
        calls.append(1)
        return mean_square_response(params)

    start = closed_form_setting(LIGHT_BALL, "den_hartog")
    rbar, n_eta = nelder_mead_setting(LIGHT_BALL, counted, [start])
    assert len(calls) < 1000  # the iteration limit alone is 4000 iterations
    value = mean_square_response(dataclasses.replace(LIGHT_BALL, rbar=rbar, n_eta=n_eta))
    for dr, dn in [(1e-3, 0), (-1e-3, 0), (0, 1e-3), (0, -1e-3)]:
        trial = dataclasses.replace(LIGHT_BALL, rbar=rbar * (1 + dr), n_eta=n_eta * (1 + dn))
        assert mean_square_response(trial) >= value * (1 - 1e-12)


def test_graphical_without_an_equal_height_crossing_says_so():
    # a light ball, a well damped carrier and a heavily damped absorber: A(omega1) > A(omega2)
    # for every rbar with this n_eta held
    no_crossing = Params(omega0=1.1, nu=0.008, n_x=0.05, f0=0.0981, rbar=2.8, n_eta=0.7)
    with pytest.raises(ValueError, match="no rbar with equal heights"):
        tune(no_crossing, "graphical")
    assert tune(no_crossing, "den_hartog").peak > 0  # the other methods still tune it
