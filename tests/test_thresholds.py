"""The thresholds of the time-domain chapters (bva_lib.rolling.thresholds), by other routes.

Windows from the system's decay time (``transient_window``) and the force above which the
ball leaves the model's domain (``domain_threshold``).
"""

import dataclasses
import math

import numpy as np
import pytest
from reference import OTHER

import bva_lib
from bva_lib import PAPER, steady_state
from bva_lib.rolling.thresholds import decay_time, domain_threshold, transient_window

OMEGA2 = bva_lib.fixed_point_frequencies(PAPER)[1]


# the 0.2 % corner of the book's family: a slow structure, a very light ball
LIGHT = bva_lib.structure_from(
    {"omega0": 0.3, "nu": 0.005, "n_x": 0.0006, "f0_g": 0.01, "tuning": "minimax"}
).params


def characteristic_rates(params):
    """Decay rates of the linear equations (as in bva_lib.linear.afc) by their polynomial.

    (1 + nu) x'' + 2 n_x x' + omega0^2 x - nu rbar eta'' = 0 and
    -x'' + 1.4 rbar eta'' + 2 n_eta rbar eta' + g eta = 0: det(s^2 M + s C + K) = 0.
    """
    p = params
    row_x = (np.poly1d([1 + p.nu, 2 * p.n_x, p.omega0**2]), np.poly1d([-p.nu * p.rbar, 0, 0]))
    row_eta = (np.poly1d([-1, 0, 0]), np.poly1d([1.4 * p.rbar, 2 * p.n_eta * p.rbar, p.g]))
    determinant = row_x[0] * row_eta[1] - row_x[1] * row_eta[0]
    return -np.roots(determinant.coeffs).real


@pytest.mark.parametrize("params", [PAPER, OTHER, LIGHT], ids=["paper", "other", "light"])
def test_decay_time_is_the_slowest_mode_of_the_linear_equations(params):
    assert decay_time(params) == pytest.approx(1 / characteristic_rates(params).min(), rel=1e-9)


def test_a_light_ball_decays_on_the_carrier_damping():
    light = dataclasses.replace(PAPER, nu=1e-6)
    assert decay_time(light) == pytest.approx(1 / PAPER.n_x, rel=1e-3)


def test_free_motion_decays_at_that_rate():
    """A small free swing, integrated by the nonlinear model, loses exp(-t/tau) of its energy."""
    params = dataclasses.replace(OTHER, f0=0.0)
    tau = decay_time(params)
    run = bva_lib.simulate(params, 1.0, 8 * tau, y0=(1e-4, 0.0, 1e-4, 0.0))
    envelope = np.sqrt(bva_lib.energy(params, run.y))
    late = run.t > 2 * tau  # once the faster mode has died out
    slope = np.polyfit(run.t[late], np.log(envelope[late]), 1)[0]
    assert -slope == pytest.approx(1 / tau, rel=0.05)


def test_the_paper_window_is_its_round_160_s():
    window = transient_window(PAPER, OMEGA2)
    assert window.t_end == 160.0 and window.limit is None
    assert window.decay_time == pytest.approx(decay_time(PAPER))
    assert window.periods == pytest.approx(160.0 * OMEGA2 / (2 * math.pi))
    assert window.decay_times == pytest.approx(160.0 / decay_time(PAPER))
    assert "160 s" in window.message and "nan" not in window.message


def test_the_window_is_bounded_in_periods():
    omega = bva_lib.fixed_point_frequencies(LIGHT)[1]
    period = 2 * math.pi / omega
    capped = transient_window(LIGHT, omega, decay_times=50, max_periods=100)
    assert capped.limit == "max_periods" and capped.t_end <= 100 * period
    assert capped.t_end >= 0.9 * 100 * period and "bounded at 100 periods" in capped.message
    short = transient_window(PAPER, OMEGA2, decay_times=0.5, min_periods=20)
    assert short.limit == "min_periods" and short.t_end >= 20 * 2 * math.pi / OMEGA2
    exact = transient_window(PAPER, OMEGA2, significant=None)
    assert exact.t_end == pytest.approx(12 * decay_time(PAPER))


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"decay_times": 0}, "decay_times"),
        ({"min_periods": 30, "max_periods": 20}, "max_periods"),
        ({"significant": 0}, "significant"),
    ],
)
def test_bad_window_bounds_are_refused(kwargs, name):
    with pytest.raises(ValueError, match=name):
        transient_window(PAPER, OMEGA2, **kwargs)


@pytest.mark.slow
def test_the_paper_threshold_separates_contact_from_detachment():
    threshold = domain_threshold(PAPER, OMEGA2, 0.1, tol=1e-5, max_periods=400)
    assert threshold.status == "found" and threshold.limit == "detached"
    assert 0.06 < threshold.force_g < 0.07 and threshold.unsettled == 0
    assert f"{threshold.force_g:.3g} g" in threshold.message
    # near the threshold the outcome from rest alternates over a band of about +-0.5 % of
    # the force (0.995 and 0.998 of it detach, 0.999 does not): 1 % either side is outside
    below = dataclasses.replace(PAPER, f0=threshold.force_g * (1 - 1e-2) * PAPER.g)
    above = dataclasses.replace(PAPER, f0=threshold.force_g * (1 + 1e-2) * PAPER.g)
    assert steady_state(below, OMEGA2).valid and steady_state(below, OMEGA2).converged
    assert steady_state(above, OMEGA2).detached
    # the same as the existing detachment bisection, to its tolerance
    assert threshold.force_g == pytest.approx(
        bva_lib.detachment_threshold(PAPER, OMEGA2, 0.1, xtol=1e-3), abs=1.1e-3
    )


def test_no_threshold_is_said_in_words():
    inside = domain_threshold(PAPER, 1.0, 0.031)
    assert inside.status == "not_reached" and math.isnan(inside.force_g)
    assert inside.limit is None and "no threshold" in inside.message
    strong = bva_lib.system_from({"f0_g": 0.1})
    already = domain_threshold(strong, OMEGA2, 0.2)
    assert already.status == "at_low" and already.limit == "detached"
    assert math.isnan(already.force_g) and already.trials == 1
    assert "already leaves" in already.message and "nan" not in already.message


def test_unsettled_trials_are_counted():
    bounded = domain_threshold(PAPER, OMEGA2, 0.1, relative_tol=0.05, max_periods=20)
    assert bounded.status == "found" and bounded.unsettled > 0
    assert f"{bounded.unsettled} of {bounded.trials} trials" in bounded.message


@pytest.mark.slow
def test_a_detuned_absorber_leaves_by_the_equator():
    detuned = bva_lib.system_from(
        {"omega0": 2.0, "nu": 0.05, "n_x": 0.02, "f0_g": 0.03, "rbar": 1.0, "n_eta": 0.05}
    )
    omega = bva_lib.fixed_point_frequencies(detuned)[1]
    threshold = domain_threshold(detuned, omega, 0.1, relative_tol=0.02, tol=1e-4, max_periods=100)
    assert threshold.status == "found" and threshold.limit == "equator"
    assert "equator" in threshold.message
    assert (
        bva_lib.simulate(
            dataclasses.replace(detuned, f0=1.05 * threshold.force_g * detuned.g), omega, 300.0
        ).status
        == "equator"
    )
