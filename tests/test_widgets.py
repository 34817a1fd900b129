"""The parameter explorer (bva_lib.book.widgets), driven from Python as a reader would."""

import dataclasses
import os
import re
import time

import numpy as np
import pytest
from reference import OTHER

import bva_lib
from bva_lib.book.widgets import SLIDERS, Explorer, _band, slider_range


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
    # the book's one value for the nonlinear peak, whatever the explorer's grid
    fine = bva_lib.frequency_response(bva_lib.PAPER, np.linspace(1.25, 1.4, 301))
    assert explorer.results["nonlinear_peak"] == pytest.approx(np.max(fine.x_amplitude), rel=1e-5)
    assert explorer.results["mu_max"] == pytest.approx(np.max(fine.mu_max), rel=1e-5)
    # and the one band where the ball leaves its plane (edges refined, as in chapter 12)
    assert explorer.results["off_plane"] == bva_lib.out_of_plane_band(bva_lib.PAPER, fine).text
    assert explorer.results["off_plane"] == "1.302–1.341"  # the paper's system, fixed in y
    assert explorer.linear_image.value[:8] == b"\x89PNG\r\n\x1a\n"
    assert explorer.nonlinear_image.value[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.slow
def test_a_kept_figure_draws_what_a_new_one_draws():
    # the views keep their figures from move to move: after a move that drew markers and
    # bands of its own, hid the linear maximum and set other limits, going back must draw
    # a new explorer's images
    fresh, moved = Explorer(), Explorer()
    force = moved.sliders["f0"]
    force.value = force.max  # the ball leaves the model's domain: markers, other limits
    moved.sliders["n_eta"].value = moved.sliders["n_eta"].value * 0.5
    assert not moved.results["nonlinear_valid"]  # the markers were drawn
    assert moved.nonlinear_image.value != fresh.nonlinear_image.value
    assert moved.linear_image.value != fresh.linear_image.value
    moved.sliders["f0"].value = 0.0  # no force: no maximum to mark (the hidden line)
    assert moved.results["peak"] == 0.0
    moved.reset()
    assert moved.linear_image.value == fresh.linear_image.value
    assert moved.nonlinear_image.value == fresh.nonlinear_image.value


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
    assert f"{explorer.results['peak']:#.4g} m" in explorer.summary.value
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
            # processor time of this process, where the view is computed and drawn: the
            # 0.3 s of a machine doing nothing else, whatever else the suite runs meanwhile
            started = time.process_time()
            explorer.sliders["nu"].value = value
            times.append(time.process_time() - started)
        # The target is 0.3 s on a machine doing nothing else (make bench measures it
        # there). The suite executes books on every core meanwhile, and processor time
        # still grows with that contention (shared caches and memory bandwidth): the bound
        # follows the load per core, never below the target.
        contention = max(1.0, os.getloadavg()[0] / (os.cpu_count() or 1))
        assert sorted(times)[2] < 0.3 * contention, (times, contention)  # the median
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
        ({"f0": 0.0}, "0 m", "0 m"),
        ({"n_x": 0.0}, "1.405 m", "unbounded"),
        ({"n_x": 0.0, "n_eta": 0.0}, "unbounded", "unbounded"),
        ({"nu": 0.0}, "3.774 m", "3.774 m"),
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
    import bva_lib.book.widgets as widgets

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


# --------------------------------------------------------------------------------------------
# Systems of the family: the sliders, the windows and the numbers follow the start system

FAMILY = {
    "light, slow, lightly damped": {"omega0": 0.3, "nu": 0.005, "n_x": 0.0006, "f0_g": 0.001},
    "stiff and light": {"omega0": 6.0, "nu": 0.005, "n_x": 0.012, "f0_g": 0.001},
    "slow and heavy": {"omega0": 0.3, "nu": 0.15, "n_x": 0.015, "f0_g": 0.08},
}


def _family(name):
    return bva_lib.structure_from(FAMILY[name] | {"tuning": "minimax"}).params


@pytest.mark.parametrize("name", FAMILY)
def test_the_sliders_follow_the_start_system(name):
    params = _family(name)
    classical = bva_lib.tune(params, "den_hartog")
    explorer = Explorer(params, auto_nonlinear=False)
    scale = {"n_x": 0.01 * params.omega0, "rbar": classical.rbar, "n_eta": classical.n_eta}
    for field, slider in explorer.sliders.items():
        start = getattr(params, field)
        assert slider.min <= start <= slider.max
        assert (start - slider.min) / slider.step >= 20 - 1e-9  # many steps below the start
        assert slider.max <= 5 * max(start, scale.get(field, 0.0))  # not absurdly wide
        shown = format(start, slider.readout_format)
        assert float(shown) == pytest.approx(start, rel=0.01), (field, shown)  # 2-3 digits
    assert explorer.sliders["rbar"].min < classical.rbar < explorer.sliders["rbar"].max
    assert explorer.sliders["n_eta"].max > classical.n_eta
    assert explorer.sliders["n_x"].max >= 4 * 0.01 * params.omega0  # up to 4 % damping


def test_the_papers_sliders_and_windows_are_kept():
    explorer = Explorer(auto_nonlinear=False)
    assert [explorer.sliders[n].readout_format for n in SLIDERS] == [
        s.fmt for s in SLIDERS.values()
    ]
    assert _band(bva_lib.PAPER, (0.8, 1.25), spreads=1.5) == _band(bva_lib.PAPER, (0.8, 1.25))
    assert _band(bva_lib.PAPER, spreads=3.0) == _band(bva_lib.PAPER)


@pytest.mark.parametrize("name", FAMILY)
def test_the_windows_frame_the_resonances(name):
    params = _family(name)
    omega1, omega2 = bva_lib.fixed_point_frequencies(params)
    peaks = [p.omega for p in bva_lib.linear_peaks(params)] + [bva_lib.bare_peak(params).omega]
    spread = omega2 - omega1
    for widen, spreads in (((0.8, 1.25), 1.5), ((0.6, 1.45), 3.0)):
        low, high = _band(params, widen, spreads=spreads)
        assert low < min(omega1, *peaks) and high > max(omega2, *peaks)
        assert high - low <= (max(omega2, *peaks) - min(omega1, *peaks)) + 2 * spreads * spread


def test_a_light_ball_fills_the_nonlinear_view():
    params = _family("light, slow, lightly damped")
    low, high = _band(params, (0.8, 1.25), spreads=1.5)
    old_low, old_high = _band(params, (0.8, 1.25))
    omega1, omega2 = bva_lib.fixed_point_frequencies(params)
    assert (omega2 - omega1) / (high - low) > 0.2 > (omega2 - omega1) / (old_high - old_low)


def test_the_linear_view_draws_a_sharp_peak_at_its_top():
    import bva_lib.book.widgets as widgets

    params = _family("light, slow, lightly damped")
    bare = dataclasses.replace(params, nu=0.0)
    grid = widgets._linear_grid(params, widgets._band(params, spreads=3.0), 600)
    top = bva_lib.bare_peak(params).amplitude
    assert np.max(bva_lib.linear_amplitude(bare, grid)) == pytest.approx(top, rel=1e-4)


def test_a_lightly_damped_detuned_ball_is_quick_and_says_what_it_skipped():
    detuned = bva_lib.system_from(
        {"omega0": 2.0, "nu": 0.05, "n_x": 0.02, "f0_g": 0.03, "rbar": 1.0, "n_eta": 0.05}
    )
    started = time.process_time()
    explorer = Explorer(detuned)
    assert time.process_time() - started < 20  # settling every doubtful frequency: ~60 s
    assert "not settled from rest" in explorer.status.value
    text = " ".join(value for _, value in explorer.summary_rows())
    assert "nan" not in text and "inf" not in text


def test_no_number_that_does_not_exist_is_shown():
    storm = bva_lib.system_from({"f0_g": 0.25})
    explorer = Explorer(storm)
    rows = dict(explorer.summary_rows())
    assert "leaves the model's domain" in explorer.status.value
    assert "domain" in rows["largest nonlinear amplitude"]  # part of the band only, or none
    assert not any(re.search(r"\bnan\b|\binf\b", v) for v in rows.values()), rows
    explorer.results.update(nonlinear_peak=float("nan"), mu_max=float("nan"))
    rows = dict(explorer.summary_rows())
    assert rows["largest nonlinear amplitude"].startswith("none")
    assert rows["largest μ needed"].startswith("none")


def test_a_failed_solver_is_not_reported_as_leaving_the_domain(monkeypatch):
    import bva_lib.book.widgets as widgets

    real = widgets.frequency_response

    def failing(params, omega, **options):
        return real(params, omega, **(options | {"max_iter": 1, "check_from_rest": False}))

    monkeypatch.setattr(widgets, "frequency_response", failing)
    explorer = Explorer()
    assert "the solver found no periodic solution" in explorer.status.value.lower()
    assert "leaves the model's domain" not in explorer.status.value
    assert explorer.results["nonlinear_valid"] is False


def test_the_explorer_shows_where_the_ball_leaves_its_plane(explorer):
    explorer.reset()
    explorer.carrier.value = "fixed"
    assert explorer.params.omega0_y is None
    rows = dict(explorer.summary_rows())
    assert rows["ball out of its plane"].startswith("unstable at 1.3")
    explorer.carrier.value = "axisymmetric"
    assert explorer.params.omega0_y == explorer.params.omega0
    assert explorer.params.n_y == explorer.params.n_x
    assert dict(explorer.summary_rows())["ball out of its plane"].startswith("never")
    explorer.carrier.value = "fixed"


def test_a_structure_with_its_own_y_motion_keeps_it_in_the_explorer():
    own = dataclasses.replace(bva_lib.PAPER, omega0_y=1.25, n_y=0.02)
    explorer = Explorer(own, auto_nonlinear=False)
    assert explorer.carrier.value == "own" and explorer.params == own


def test_a_slider_move_shows_the_orbits_and_the_button_settles_the_doubtful_ones():
    strong = bva_lib.system_from({"f0_g": 0.05})
    explorer = Explorer(strong)  # starts like a slider move: the orbits only
    assert "press “Compute nonlinear”" in explorer.status.value
    explorer.compute_button.click()  # settles the doubtful frequencies from rest
    assert "press “Compute nonlinear”" not in explorer.status.value
    assert "nonlinear_peak" in explorer.results
