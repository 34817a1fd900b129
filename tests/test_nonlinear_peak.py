"""The nonlinear peak (design.nonlinear_peak): frequency windows, widths, notes, budgets."""

import dataclasses
import math

import numpy as np
import pytest
from reference import DETUNED
from scipy.integrate import solve_ivp

import bva_lib
from bva_lib import PAPER
from bva_lib.design.nonlinear_peak import (
    budgeted_response,
    doubtful_frequencies,
    peak_widths,
    response_notes,
    settling_periods,
    status_spans,
)
from bva_lib.design.nonlinear_tuning import (
    frequency_grid,
    resonant_band,
)
from bva_lib.dynamics.model import linearisation

# --------------------------------------------------------------------------------------------
# Frequency windows from the system, notes on a response and its budget

LIGHT = bva_lib.system_from({"omega0": 0.3, "nu": 0.005, "n_x": 0.0006, "f0_g": 0.001})


def test_the_papers_windows_come_from_its_resonances():
    assert resonant_band(PAPER, 0.75, 1.1) == (1.0, 1.6)  # chapter 7
    assert resonant_band(PAPER, 0.55, 1.25, least_peak=0.5) == (1.04, 1.62)  # chapter 8
    assert len(frequency_grid(PAPER, (1.0, 1.6), 241)) == 241


FAMILY = {
    "paper": PAPER,
    "light": bva_lib.structure_from(
        {"omega0": 0.3, "nu": 0.005, "n_x": 0.0006, "f0_g": 0.001, "tuning": "minimax"}
    ).params,
    "heavy": bva_lib.structure_from(
        {"omega0": 0.3, "nu": 0.15, "n_x": 0.015, "f0_g": 0.08, "tuning": "minimax"}
    ).params,
    "detuned": DETUNED,
}


@pytest.mark.parametrize("params", FAMILY.values(), ids=FAMILY.keys())
def test_the_band_holds_the_fixed_points_and_peaks_with_their_margins(params):
    omega1, omega2 = bva_lib.fixed_point_frequencies(params)
    spread = omega2 - omega1
    low, high = resonant_band(params, 0.75, 1.1)
    points = [omega1, omega2, *(p.omega for p in bva_lib.linear_peaks(params))]
    assert 0 < low <= min(points) - 0.75 * spread and high >= max(points) + 1.1 * spread
    assert high - low < 2.2 * (max(points) - min(points) + 1.85 * spread)  # rounding: small
    step = max(
        abs(math.remainder(end, 10.0 ** math.floor(math.log10((high - low) / 40))))
        for end in (low, high)
    )
    assert step < 1e-9  # the ends are round numbers


def test_a_small_resonance_of_a_detuned_ball_can_be_left_out():
    peaks = bva_lib.linear_peaks(DETUNED)
    assert len(peaks) == 2 and peaks[1].amplitude < 0.1 * peaks[0].amplitude
    assert resonant_band(DETUNED, 0.55, 1.25)[1] > peaks[1].omega
    assert resonant_band(DETUNED, 0.55, 1.25, least_peak=0.5)[1] < peaks[1].omega


def _dense_half_power_width(params, peak):
    omega = np.linspace(0.5 * peak.omega, 1.5 * peak.omega, 2_000_001)
    above = bva_lib.linear_amplitude(params, omega) >= peak.amplitude / np.sqrt(2)
    i = np.searchsorted(omega, peak.omega)
    left = i - np.argmin(above[i::-1])  # first sample below, going down
    right = i + np.argmin(above[i:])
    return omega[right] - omega[left]


def test_peak_widths_agree_with_a_dense_grid():
    widths = peak_widths(DETUNED)
    for (omega, width), peak in zip(widths, bva_lib.linear_peaks(DETUNED), strict=True):
        assert omega == peak.omega
        assert width == pytest.approx(_dense_half_power_width(DETUNED, peak), rel=1e-4)
    assert min(w for _, w in widths) < 2.5 * DETUNED.n_x  # the carrier's sharp peak


def test_the_grid_puts_enough_frequencies_across_the_narrowest_peak():
    band = resonant_band(DETUNED, 0.75, 1.1)
    omega = frequency_grid(DETUNED, band, 121, per_width=8)
    narrowest = min(w for _, w in peak_widths(DETUNED))
    assert omega[0] == band[0] and omega[-1] == band[1]
    assert np.diff(omega).max() <= narrowest / 8 * (1 + 1e-12)
    assert len(frequency_grid(DETUNED, band, 121, max_points=150)) == 150


def test_status_spans():
    omega = np.arange(8.0)
    mask = np.array([1, 1, 0, 1, 0, 0, 1, 1], dtype=bool)
    assert status_spans(omega, mask) == [(0.0, 1.0, 2), (3.0, 3.0, 1), (6.0, 7.0, 2)]
    assert status_spans(omega, np.zeros(8, dtype=bool)) == []
    with pytest.raises(ValueError, match="shape"):
        status_spans(omega, mask[:3])


def test_response_notes_tell_leaving_the_domain_from_a_failed_solver():
    failed = bva_lib.frequency_response(
        PAPER, np.linspace(1.15, 1.4, 6), max_iter=1, check_from_rest=False
    )
    (note,) = response_notes(failed)
    assert "the solver found no periodic solution at 6 of 6" in note and "1.15–1.4 rad/s" in note
    assert "domain" not in note
    strong = bva_lib.system_from({"f0_g": 0.08})
    left = bva_lib.frequency_response(strong, np.linspace(1.25, 1.35, 3))
    notes = response_notes(left)
    assert any("leaves the model's domain" in n for n in notes)
    assert not any("solver" in n for n in notes)
    assert response_notes(bva_lib.frequency_response(PAPER, [1.2, 1.3])) == []


def _decay_rate_by_simulation(params):
    """The slowest decay rate of the linearised free motion, from a long integration."""
    mass, damping, stiffness, _ = linearisation(params)
    inverse = np.linalg.inv(mass)

    def free(t, y):
        return np.concatenate([y[2:], -inverse @ (damping @ y[2:] + stiffness @ y[:2])])

    t = np.linspace(0, 600, 60001)
    y = solve_ivp(
        free, (0, 600), [1.0, 1.0, 0, 0], t_eval=t, method="DOP853", rtol=1e-11, atol=1e-20
    ).y
    size = np.log(np.sum(y**2, axis=0))  # ~ -2 sigma t once the slowest mode is alone
    windows = range(20000, 58000, 2000)  # the largest value in each 20 s from t = 200 s
    tops = np.array(
        [(t[i + np.argmax(size[i : i + 2000])], size[i : i + 2000].max()) for i in windows]
    )
    return -np.polyfit(tops[:, 0], tops[:, 1], 1)[0] / 2


def test_settling_periods_follow_the_slowest_decay():
    sigma = _decay_rate_by_simulation(PAPER)
    expected = math.log(1e7) * 1.3 / (2 * math.pi * sigma)
    assert settling_periods(PAPER, 1.3) == pytest.approx(expected, rel=0.005)
    assert settling_periods(PAPER, [1.3, 2.6])[1] == pytest.approx(
        2 * settling_periods(PAPER, 1.3)
    )
    undamped = dataclasses.replace(PAPER, n_x=0.0, n_eta=0.0)
    assert math.isinf(settling_periods(undamped, 1.3))


def test_doubtful_frequencies_are_the_ones_integrated_from_rest(monkeypatch):
    strong = bva_lib.system_from({"f0_g": 0.05})
    omega = np.linspace(1.28, 1.34, 4)
    orbits = bva_lib.frequency_response(strong, omega, check_from_rest=False)
    integrated = []
    from bva_lib.rolling import steady

    real = steady.steady_state

    def recording(params, w, **options):
        integrated.append(w)
        return real(params, w, **options)

    monkeypatch.setattr(steady, "steady_state", recording)
    bva_lib.frequency_response(strong, omega, max_periods=40)
    assert np.array_equal(omega[doubtful_frequencies(orbits)], integrated) and integrated


def test_a_response_is_checked_from_rest_only_within_its_budget():
    strong = bva_lib.system_from({"f0_g": 0.05})
    omega = np.linspace(1.28, 1.34, 4)
    skipped = budgeted_response(strong, omega, 0.0)
    assert not skipped.checked and skipped.doubtful > 0 and skipped.periods > 0
    direct = bva_lib.frequency_response(strong, omega, check_from_rest=False)
    np.testing.assert_array_equal(skipped.response.x_amplitude, direct.x_amplitude)
    quiet = budgeted_response(PAPER, [1.2, 1.3], 0.0)  # nothing doubtful: nothing to integrate
    assert quiet.checked and quiet.doubtful == 0 and quiet.periods == 0


@pytest.mark.slow
def test_a_response_within_its_budget_is_the_checked_one():
    strong = bva_lib.system_from({"f0_g": 0.05})
    omega = np.linspace(1.28, 1.34, 4)
    done = budgeted_response(strong, omega, 1e9, max_periods=400)
    direct = bva_lib.frequency_response(strong, omega, max_periods=400)
    assert done.checked
    np.testing.assert_array_equal(done.response.status, direct.status)
    np.testing.assert_array_equal(done.response.x_amplitude, direct.x_amplitude)
