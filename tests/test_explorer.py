"""The parameter explorer (bva_lib.faces.widgets), driven from Python as a reader would."""

import dataclasses
import re
import time

import numpy as np
import pytest
from reference import OTHER

import bva_lib
from bva_lib.faces.widgets import SLIDERS, Explorer, _band, slider_range


@pytest.fixture(scope="module")
def explorer():
    return Explorer()


def _dense_peak(params):
    """The largest linear amplitude on a dense grid: a second route to the maxima."""
    omega = np.linspace(0.3, 3.0, 200_001) * params.omega0
    return float(np.max(bva_lib.linear_amplitude(params, omega)))


def test_starts_at_the_papers_system(explorer):
    assert explorer.params == bva_lib.PAPER
    assert set(explorer.sliders) == set(SLIDERS) == {"nu", "omega0", "n_x", "f0", "rbar", "n_eta"}
    assert explorer.results["peak"] == pytest.approx(1.02994, abs=1e-5)
    assert explorer.results["bare_peak"] == pytest.approx(3.774082, abs=1e-6)
    assert explorer.results["nonlinear_peak"] == pytest.approx(1.39, abs=0.01)
    assert explorer.linear_image.value[:8] == b"\x89PNG\r\n\x1a\n"
    assert explorer.nonlinear_image.value[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.slow
def test_moving_a_slider_updates_figure_and_numbers(explorer):
    explorer.reset()
    before = dict(explorer.results)
    linear_png, nonlinear_png = explorer.linear_image.value, explorer.nonlinear_image.value
    explorer.sliders["rbar"].value = 5.2
    changed = dataclasses.replace(bva_lib.PAPER, rbar=5.2)
    assert explorer.params == changed
    assert explorer.linear_image.value != linear_png
    assert explorer.nonlinear_image.value != nonlinear_png
    assert explorer.results["peak"] != before["peak"]
    assert explorer.results["peak"] == pytest.approx(_dense_peak(changed), rel=1e-7)
    assert explorer.results["omega_abs"] == pytest.approx(np.sqrt(9.81 / (1.4 * 5.2)))
    assert explorer.results["bare_peak"] == before["bare_peak"]  # the bare carrier is unchanged
    assert f"{explorer.results['peak']:.4f} m" in explorer.summary.value
    response = bva_lib.frequency_response(changed, np.linspace(*_band(changed, (0.8, 1.25)), 49))
    assert explorer.results["nonlinear_peak"] == pytest.approx(
        np.max(response.x_amplitude), rel=0.02
    )


@pytest.mark.slow
def test_the_linear_view_updates_within_0_3_s(explorer):
    explorer.auto_nonlinear.value = False
    try:
        times = []
        for value in (0.04, 0.06, 0.045, 0.055, 0.05):
            started = time.perf_counter()
            explorer.sliders["nu"].value = value
            times.append(time.perf_counter() - started)
        assert sorted(times)[2] < 0.3, times  # the median, robust to one slow moment
        assert "out of date" in explorer.status.value
        assert "nonlinear_peak" not in explorer.results
    finally:
        explorer.auto_nonlinear.value = True
        explorer.reset()


def test_the_nonlinear_views_say_they_are_computing(explorer):
    seen = []

    def record(change):
        seen.append(change["new"])

    explorer.status.observe(record, names="value")
    try:
        explorer.sliders["n_eta"].value = 0.25
    finally:
        explorer.status.unobserve(record, names="value")
    assert any("computing" in text for text in seen)
    assert "computed in" in explorer.status.value
    explorer.reset()


def test_switching_automatic_updates_back_on_computes_at_once(explorer):
    explorer.auto_nonlinear.value = False
    explorer.sliders["rbar"].value = 5.0
    assert "nonlinear_peak" not in explorer.results
    explorer.auto_nonlinear.value = True
    assert "nonlinear_peak" in explorer.results and "computed in" in explorer.status.value
    explorer.reset()


@pytest.mark.parametrize(
    "values, peak, bare_peak",
    [
        ({"f0": 0.0}, "0.0000 m", "0.0000 m"),
        ({"n_x": 0.0}, "1.4051 m", "unbounded"),
        ({"n_x": 0.0, "n_eta": 0.0}, "unbounded", "unbounded"),
        ({"nu": 0.0}, "3.7741 m", "3.7741 m"),
    ],
)
def test_the_ends_of_the_sliders_give_numbers_not_errors(values, peak, bare_peak):
    explorer = Explorer(auto_nonlinear=False)
    explorer.set_params(**values)
    rows = dict(re.findall(r"<tr><td>(.*?)</td><td><b>(.*?)</b>", explorer.summary.value))
    assert rows["largest linear amplitude"].startswith(peak), rows
    assert rows["without absorber"].startswith(bare_peak), rows
    assert explorer.linear_image.value[:4] == b"\x89PNG"


def test_a_failed_nonlinear_view_drops_its_old_numbers(explorer, monkeypatch):
    import bva_lib.faces.widgets as widgets

    def failing(*args, **kwargs):
        raise RuntimeError("no convergence")

    assert "nonlinear_peak" in explorer.results
    monkeypatch.setattr(widgets, "frequency_response", failing)
    explorer.sliders["rbar"].value = 5.0
    assert "nonlinear_peak" not in explorer.results and "mu_max" not in explorer.results
    assert "nonlinear response failed: no convergence" in explorer.status.value
    assert "largest nonlinear amplitude" not in explorer.summary.value
    monkeypatch.undo()
    explorer.reset()
    assert "nonlinear_peak" in explorer.results


def test_reset_returns_every_slider_to_the_start(explorer):
    explorer.set_params(nu=0.1, omega0=1.0, n_x=0.05, f0=0.1, rbar=3.0, n_eta=0.3)
    assert explorer.params != bva_lib.PAPER
    explorer.reset_button.click()
    assert explorer.params == bva_lib.PAPER
    assert explorer.results["peak"] == pytest.approx(1.02994, abs=1e-5)


@pytest.mark.parametrize("method", ["graphical", "minimax"])
@pytest.mark.slow
def test_tune_sets_the_chosen_optimum(explorer, method):
    explorer.set_params(rbar=3.5, n_eta=0.4)
    explorer.method.value = method
    explorer.tune_button.click()
    expected = bva_lib.tune(dataclasses.replace(bva_lib.PAPER, rbar=3.5, n_eta=0.4), method)
    assert explorer.params.rbar == pytest.approx(expected.rbar, rel=1e-9)
    assert explorer.params.n_eta == pytest.approx(expected.n_eta, rel=1e-9)
    assert explorer.results["peak"] == pytest.approx(expected.peak, rel=1e-6)
    explorer.reset()


@pytest.mark.slow
def test_leaving_the_domain_is_reported_not_drawn(explorer):
    explorer.set_params(f0=0.06 * 9.81)
    assert explorer.results["nonlinear_valid"] is False
    assert "leaves the model's domain" in explorer.status.value
    explorer.reset()


@pytest.mark.slow
def test_tuning_without_a_ball_says_why(explorer):
    explorer.set_params(nu=0.0)
    explorer.tune_button.click()
    assert "cannot tune" in explorer.status.value and "nu" in explorer.status.value
    explorer.reset()


def test_another_system_gets_sliders_around_its_values():
    other = Explorer(OTHER, auto_nonlinear=False)
    assert other.params == OTHER
    for name, slider in other.sliders.items():
        low, high, step = slider_range(name, getattr(OTHER, name))
        assert slider.min == low <= getattr(OTHER, name) <= slider.max == high
    assert other.results["peak"] == pytest.approx(_dense_peak(OTHER), rel=1e-7)


def test_bad_input_is_refused_with_the_parameter_named(explorer):
    with pytest.raises(ValueError, match="rbar"):
        explorer.set_params(rbar=1e6)
    with pytest.raises(ValueError, match="unknown parameter 'g'"):
        explorer.set_params(g=1.0)
    with pytest.raises(TypeError, match="params"):
        Explorer({"nu": 0.05})
    with pytest.raises(ValueError, match="nu must be a real number"):
        explorer.set_params(nu=True)
    with pytest.raises(ValueError, match="n_linear = 5 is out of range: need n_linear >= 10"):
        Explorer(n_linear=5)
    with pytest.raises(ValueError, match="n_nonlinear must be an integer >= 5"):
        Explorer(n_nonlinear=20.0)
