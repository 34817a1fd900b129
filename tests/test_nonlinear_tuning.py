"""The nonlinear optimum (bva_lib.design.nonlinear_tuning): its domain, failures and budgets."""

import dataclasses
import math

import numpy as np
import pytest
from reference import DETUNED

import bva_lib
from bva_lib import PAPER
from bva_lib.design import nonlinear_peak as nonlinear_peak_module
from bva_lib.design import nonlinear_tuning
from bva_lib.design.nonlinear_tuning import (
    nonlinear_optimum,
    nonlinear_peak,
    resonant_band,
)


@pytest.mark.slow
def test_an_optimum_that_finds_no_setting_inside_the_domain_says_so():
    storm = bva_lib.system_from({"f0_g": 0.15})
    result = nonlinear_optimum(storm, band=(1.2, 1.4), n_omega=5)
    assert result.status == "left_domain" and not result.found
    assert result.peak == math.inf and math.isnan(result.omega_peak)
    assert result.start_status == "left_domain" and result.outside == result.evaluations - 1
    assert "no setting inside the model's domain" in result.message
    assert (result.rbar, result.n_eta) == (storm.rbar, storm.n_eta)


def test_a_failing_solver_is_not_taken_for_leaving_the_domain(monkeypatch):
    def failing(params, band=None, n_omega=81, **_):
        return nonlinear_peak_module.NonlinearPeak(math.nan, math.nan, "solver_failed", "failed")

    monkeypatch.setattr(nonlinear_tuning, "nonlinear_peak", failing)
    result = nonlinear_optimum(PAPER, band=(1.2, 1.4), n_omega=5)
    assert result.status == "solver_failed" and math.isnan(result.peak)
    assert result.failed == result.evaluations - 1 and result.outside == 0
    assert "the solver failed" in result.message and "leaves" not in result.message


@pytest.mark.slow
def test_a_start_outside_the_domain_is_moved_inside_first():
    band = resonant_band(DETUNED, 0.55, 1.25, least_peak=0.5)
    result = nonlinear_optimum(DETUNED, band=band, n_omega=15, max_evaluations=6)
    assert result.start_status == "left_domain" and math.isinf(result.start_peak)
    assert result.found and math.isfinite(result.peak) and result.status == "budget"
    assert "budget of 6" in result.message
    check = nonlinear_tuning.nonlinear_peak(
        dataclasses.replace(DETUNED, rbar=result.rbar, n_eta=result.n_eta), band, 15
    )
    assert check.status == "ok" and check.peak == result.peak


def test_the_search_stops_at_its_time_budget():
    result = nonlinear_optimum(PAPER, band=(1.04, 1.62), n_omega=21, max_seconds=1e-6)
    assert result.status == "budget" and result.found and "the budget of 1e-06 s" in result.message
    assert result.peak == result.start_peak and result.evaluations <= 4
    with pytest.raises(ValueError, match="max_seconds"):
        nonlinear_optimum(PAPER, max_seconds=0.0)


@pytest.mark.slow
def test_the_papers_nonlinear_optimum_is_unchanged():
    # a regression guard on the search (its value at the time the peaks were refined
    # between grid frequencies by response_extreme); chapter 08 shows the same optimum
    result = nonlinear_optimum(PAPER, band=(1.04, 1.62))
    assert result.status == "ok" and result.evaluations == 149
    assert result.rbar == pytest.approx(4.300301456780693, rel=1e-9)
    assert result.n_eta == pytest.approx(0.2114472825461186, rel=1e-9)
    assert result.peak == pytest.approx(1.1113901935892634, rel=1e-9)


def test_the_search_stops_at_its_budget_of_work():
    start = nonlinear_peak(PAPER, (1.04, 1.62), 21)
    assert start.solves > 21  # the continuation's points and the band's frequencies
    result = nonlinear_optimum(PAPER, band=(1.04, 1.62), n_omega=21, max_solves=2 * start.solves)
    assert result.status == "budget" and result.found
    assert 2 * start.solves <= result.solves < 4 * start.solves
    assert f"harmonic-balance solves (the budget of {2 * start.solves})" in result.message
    assert result.peak <= result.start_peak == pytest.approx(start.peak, rel=1e-12)


@pytest.mark.slow
def test_the_nonlinear_tuning_can_keep_the_ball_planar():
    from bva_lib.design.nonlinear_tuning import nonlinear_optimum, nonlinear_peak

    at_paper = nonlinear_peak(PAPER, n_omega=41, planar=True)
    assert at_paper.status == "not_planar" and at_paper.peak == math.inf
    assert "leaves its plane at" in at_paper.message
    assert nonlinear_peak(PAPER, n_omega=41).status == "ok"  # planar only when asked
    kept = nonlinear_optimum(PAPER, n_omega=41, planar=True, max_solves=3000)
    assert kept.found and kept.start_status == "not_planar"
    setting = dataclasses.replace(PAPER, rbar=kept.rbar, n_eta=kept.n_eta)
    omega = np.linspace(1.0, 1.6, 41)
    response = bva_lib.frequency_response(setting, omega, check_from_rest=False)
    assert response.planar_stable.all()
    assert kept.peak < nonlinear_peak(PAPER, n_omega=41).peak


def test_a_planar_search_with_no_planar_setting_says_so(monkeypatch):
    from bva_lib.design import nonlinear_peak as nonlinear_peak_module
    from bva_lib.design import nonlinear_tuning

    def never_planar(params, band=None, n_omega=81, *, max_iter=30, planar=False):
        message = "the ball leaves its plane at 1.3 rad/s"
        return nonlinear_peak_module.NonlinearPeak(math.inf, math.nan, "not_planar", message, 1)

    monkeypatch.setattr(nonlinear_tuning, "nonlinear_peak", never_planar)
    found = nonlinear_tuning.nonlinear_optimum(PAPER, planar=True)
    assert found.status == "not_planar" and not found.found and found.peak == math.inf
    assert "with the ball in its plane" in found.message and "leaves its plane" in found.message
