import dataclasses

import mpmath
import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from bva_lib import PAPER, Params, linear_amplitude, linear_peaks, linear_response
from bva_lib.linear.afc import afc_terms


def other_systems(count=12, seed=7):
    """Random but physically sensible systems, different from the paper's."""
    rng = np.random.default_rng(seed)
    for _ in range(count):
        omega0 = rng.uniform(0.5, 8.0)
        yield Params(
            omega0=omega0,
            nu=rng.uniform(0.005, 0.3),
            n_x=rng.uniform(0.0, 0.05) * omega0,
            f0=rng.uniform(0.01, 2.0),
            rbar=9.81 / (1.4 * omega0**2) * rng.uniform(0.5, 2.0),
            n_eta=rng.uniform(0.01, 0.2) * omega0,
        )


def test_closed_form_matches_direct_solve_paper():
    omega = np.linspace(0.0, 5.0, 5001)
    x_amp, _ = linear_response(PAPER, omega)
    np.testing.assert_allclose(linear_amplitude(PAPER, omega), np.abs(x_amp), rtol=1e-12, atol=0)


@pytest.mark.parametrize("params", list(other_systems()))
def test_closed_form_matches_direct_solve_other_systems(params):
    omega = np.linspace(0.01, 3 * params.omega0, 3001)
    x_amp, _ = linear_response(params, omega)
    np.testing.assert_allclose(linear_amplitude(params, omega), np.abs(x_amp), rtol=1e-12, atol=0)


def test_direct_solve_satisfies_the_linear_equations():
    p = PAPER
    omega = np.array([0.3, 1.1, 1.3641, 2.7])
    x, e = linear_response(p, omega)
    carrier = (p.omega0**2 - (1 + p.nu) * omega**2 + 2j * p.n_x * omega) * x
    np.testing.assert_allclose(carrier + p.nu * p.rbar * omega**2 * e, p.f0, rtol=1e-12)
    ball = omega**2 * x + (p.g - 1.4 * p.rbar * omega**2 + 2j * p.n_eta * p.rbar * omega) * e
    np.testing.assert_allclose(ball, 0, atol=1e-12)


def test_static_limit_is_the_spring_deflection():
    assert linear_amplitude(PAPER, 0.0) == pytest.approx(PAPER.f0 / PAPER.omega0**2, rel=1e-14)


def test_scalar_in_float_out_and_shapes():
    assert isinstance(linear_amplitude(PAPER, 1.2), float)
    x, e = linear_response(PAPER, 1.2)
    assert isinstance(x, complex) and isinstance(e, complex)
    grid = np.ones((3, 4))
    assert linear_amplitude(PAPER, grid).shape == (3, 4)
    assert linear_response(PAPER, grid)[1].shape == (3, 4)


@pytest.mark.parametrize("bad", [-1.0, np.nan, np.inf])
def test_bad_frequency(bad):
    with pytest.raises(ValueError, match="omega"):
        linear_amplitude(PAPER, [1.0, bad])


def test_paper_peaks():
    peaks = linear_peaks(PAPER)
    assert len(peaks) == 2
    assert max(p.amplitude for p in peaks) == pytest.approx(1.0299, abs=5e-4)
    assert peaks[0].omega < PAPER.omega0 < peaks[1].omega


def test_no_absorber_peak_paper_and_closed_form():
    bare = dataclasses.replace(PAPER, nu=0.0)
    (peak,) = linear_peaks(bare)
    assert peak.amplitude == pytest.approx(3.7741, abs=5e-4)  # the paper's 3.774 m
    # single-degree-of-freedom closed form, written out here independently
    w0, n, f0 = bare.omega0, bare.n_x, bare.f0
    assert peak.amplitude == pytest.approx(f0 / (2 * n * np.sqrt(w0**2 - n**2)), rel=1e-12)
    assert peak.omega == pytest.approx(np.sqrt(w0**2 - 2 * n**2), rel=1e-12)


def _peaks_by_optimisation(params, omega_max):
    """Independent route: local maxima by bounded Brent minimisation on a bracket."""
    omega = np.linspace(1e-3, omega_max, 40001)
    a = linear_amplitude(params, omega)
    found = []
    for i in np.flatnonzero((a[1:-1] > a[:-2]) & (a[1:-1] >= a[2:])) + 1:
        result = minimize_scalar(
            lambda w: -linear_amplitude(params, w),
            bounds=(omega[i - 1], omega[i + 1]),
            method="bounded",
            options={"xatol": 1e-12},
        )
        found.append((result.x, -result.fun))
    return found


@pytest.mark.parametrize("params", [PAPER, *other_systems(8, seed=3)])
def test_peaks_agree_with_independent_optimisation(params):
    expected = _peaks_by_optimisation(params, 4 * params.omega0)
    peaks = linear_peaks(params)
    assert len(peaks) == len(expected)
    for peak, (omega, amplitude) in zip(peaks, expected, strict=True):
        assert peak.omega == pytest.approx(omega, abs=1e-7)  # Brent's own limit near a flat top
        assert peak.amplitude == pytest.approx(amplitude, rel=1e-12)


def _amplitude_squared_mp(params, omega):
    """|X|^2 from the 2x2 complex solve in 40-digit arithmetic (mpmath)."""
    p = params
    w = mpmath.mpf(omega)
    a11 = p.omega0**2 - (1 + p.nu) * w**2 + 2j * p.n_x * w
    a12 = p.nu * p.rbar * w**2
    a21 = w**2
    a22 = p.g - 1.4 * p.rbar * w**2 + 2j * p.n_eta * p.rbar * w
    x = p.f0 * a22 / (a11 * a22 - a12 * a21)
    return abs(x) ** 2


@pytest.mark.parametrize("params", [PAPER, *other_systems(8, seed=5)])
def test_peak_frequencies_are_stationary_to_1e_9(params):
    # in high precision, A^2 rises up to omega - 1e-9 and falls after omega + 1e-9
    h = mpmath.mpf("1e-9")
    with mpmath.workdps(40):
        for peak in linear_peaks(params):
            w = mpmath.mpf(peak.omega)
            left, mid, right = (_amplitude_squared_mp(params, w + d) for d in (-h, 0, h))
            assert left < mid > right


def test_undamped_mode_is_refused():
    with pytest.raises(ValueError, match="undamped"):
        linear_peaks(dataclasses.replace(PAPER, nu=0.0, n_x=0.0))
    with pytest.raises(ValueError, match="undamped"):
        linear_peaks(dataclasses.replace(PAPER, n_eta=0.0, n_x=0.0))


def test_zero_force_has_no_peaks():
    assert linear_peaks(dataclasses.replace(PAPER, f0=0.0)) == []


def test_afc_terms_are_the_printed_definitions():
    w = 1.2
    f = afc_terms(PAPER, w)
    assert f["F1"] == 2 * 0.03 * w
    assert f["F2"] == pytest.approx(9.81 - 1.4 * 4.559 * w**2, rel=1e-15)
    assert f["F10"] == pytest.approx((0.05 * 4.559 * w**4) ** 2, rel=1e-15)
