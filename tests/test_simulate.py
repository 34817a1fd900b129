"""Time integration, steady state, contact forces: checks by independent routes."""

import dataclasses
import math

import numpy as np
import pytest
from reference import OTHER, brute_force
from scipy.integrate import cumulative_simpson, solve_ivp

import bva_lib
from bva_lib import (
    PAPER,
    Params,
    energy,
    linear_amplitude,
    linear_response,
    power,
    rhs,
    simulate,
    steady_state,
    steady_state_sweep,
)

OMEGA2 = 1.3641441
STRONG = dataclasses.replace(PAPER, f0=0.1 * 9.81)  # the ball detaches (notebook 06)


@pytest.fixture(scope="module")
def paper_steady():
    return steady_state(PAPER, OMEGA2)


def test_paper_friction_at_omega2(paper_steady):
    s = paper_steady
    assert s.mu_max == pytest.approx(0.2960, abs=1e-3)  # the paper's 0.296, Fig. 6
    assert s.normal_min > 0 and not s.detached and s.converged and s.valid
    assert s.period == pytest.approx(2 * math.pi / OMEGA2)
    assert len(s.t) == len(s.mu) == len(s.normal) and s.t[-1] - s.t[0] == pytest.approx(s.period)
    assert s.mu_max >= np.max(s.mu) and s.normal_min <= np.min(s.normal)


@pytest.mark.parametrize(
    ("params", "omega"),
    # below, at and above the resonances (the brute-force runs of test_response.py, kept)
    [(PAPER, 1.1), (PAPER, OMEGA2), (OTHER, 2.5)],
)
@pytest.mark.slow
def test_steady_state_agrees_with_brute_force(params, omega):
    s = steady_state(params, omega)
    amplitude, mu_max, normal_min, _ = brute_force(params, omega, periods=400)
    assert s.converged
    assert s.x_amplitude == pytest.approx(amplitude, rel=1e-4)
    assert s.mu_max == pytest.approx(mu_max, rel=1e-4)
    assert s.normal_min == pytest.approx(normal_min, rel=1e-4)


@pytest.mark.slow
def test_sweep_is_the_steady_states_and_matches_brute_force():
    omega = np.array([1.8, 2.15, 2.5])  # those of test_response.py: its brute-force runs are kept
    sweep = steady_state_sweep(OTHER, omega)
    assert sweep.valid.all() and sweep.converged.all()
    for i, w in enumerate(omega):
        amplitude, mu_max, normal_min, _ = brute_force(OTHER, w, periods=400)
        assert sweep.x_amplitude[i] == pytest.approx(amplitude, rel=1e-4)
        assert sweep.mu_max[i] == pytest.approx(mu_max, rel=1e-4)
        assert sweep.normal_min[i] == pytest.approx(normal_min, rel=1e-4)


def test_sweep_marks_the_domain_exit():
    sweep = steady_state_sweep(STRONG, [1.0, OMEGA2])
    assert sweep.valid.tolist() == [True, False]
    assert np.isfinite(sweep.mu_max[0]) and np.isnan(sweep.mu_max[1])


@pytest.mark.parametrize("omega", [0.9, 1.16, 1.37])  # off resonance and at both peaks
@pytest.mark.slow
def test_small_force_matches_linear_afc(omega):
    # the check: at 0.001 g within 0.5 %
    weak = dataclasses.replace(PAPER, f0=0.001 * 9.81)
    s = steady_state(weak, omega)
    assert s.x_amplitude == pytest.approx(linear_amplitude(weak, omega), rel=5e-3)
    # and the limit itself: at 1e-5 g the nonlinear terms are below 1e-6 of the response
    tiny = dataclasses.replace(PAPER, f0=1e-5 * 9.81)
    s = steady_state(tiny, omega, tol=1e-9)
    x_amp, eta_amp = linear_response(tiny, omega)
    assert s.x_amplitude == pytest.approx(abs(x_amp), rel=1e-6)
    assert s.eta_amplitude == pytest.approx(abs(eta_amp), rel=1e-6)


def test_steady_state_does_not_depend_on_integrator_tolerance():
    loose = steady_state(PAPER, 1.25, rtol=1e-8, atol=1e-10)
    tight = steady_state(PAPER, 1.25, rtol=1e-11, atol=1e-13)
    for name in ("x_amplitude", "eta_amplitude", "mu_max", "normal_min"):
        assert getattr(loose, name) == pytest.approx(getattr(tight, name), rel=1e-6), name


@pytest.mark.parametrize("params", [PAPER, OTHER])
def test_energy_balance_along_a_trajectory(params):
    omega = 1.3 if params is PAPER else 2.0
    run = simulate(params, omega, 60.0, samples_per_period=400)
    e = energy(params, run.y)
    p_in, p_out = power(params, run.t, run.y, omega)
    work = cumulative_simpson(p_in - p_out, x=run.t, initial=0)
    assert np.max(np.abs(e - e[0] - work)) < 1e-7 * np.max(np.abs(e))


def test_energy_formula_by_finite_differences():
    # d(energy)/dt along the flow equals input minus dissipated power (no integration)
    rng = np.random.default_rng(3)
    for _ in range(20):
        y = rng.uniform([-1, -1, -1.2, -1], [1, 1, 1.2, 1])
        t, omega, h = rng.uniform(0, 10), 1.3, 1e-6
        flow = rhs(t, y, OTHER, omega)
        rate = (energy(OTHER, y + h * flow) - energy(OTHER, y - h * flow)) / (2 * h)
        p_in, p_out = power(OTHER, t, y, omega)
        assert rate == pytest.approx(p_in - p_out, abs=1e-7)


@pytest.mark.parametrize("params", [PAPER, OTHER])
def test_contact_force_from_newtons_law(params):
    """Reactions from the ball's momentum balance (6.1) against (6.4), (6.5) and (6.7)."""
    omega = 1.3 if params is PAPER else 2.0
    run = simulate(params, omega, 40.0, samples_per_period=2000)
    t, (_, xd, eta, etad) = run.t, run.y
    ball_velocity = np.vstack(
        [xd - params.rbar * np.cos(eta) * etad, params.rbar * np.sin(eta) * etad]
    )
    acceleration = np.gradient(
        ball_velocity, t, axis=1, edge_order=2
    )  # numerical, not (4.2)-(4.3)
    relative_velocity = ball_velocity - np.vstack([xd, np.zeros_like(xd)])
    # R_B / m = a + g k + (C_eta / m) (V_eta - V_M), C_eta / m = 2 n_eta
    reaction = acceleration + np.array([[0.0], [params.g]]) + 2 * params.n_eta * relative_velocity
    normal = (np.sin(eta) * reaction[0] + np.cos(eta) * reaction[1]) / params.g
    tangential = (-np.cos(eta) * reaction[0] + np.sin(eta) * reaction[1]) / params.g
    inner = slice(5, -5)
    np.testing.assert_allclose(normal[inner], run.normal[inner], atol=1e-5)
    np.testing.assert_allclose(tangential[inner], run.tangential[inner], atol=1e-5)
    np.testing.assert_allclose(
        run.tangential, -0.4 * params.rbar * run.eta_ddot / params.g, atol=1e-12
    )
    mu_newton = np.abs(tangential[inner]) / normal[inner]
    np.testing.assert_allclose(mu_newton, run.mu[inner], atol=1e-5)


def detachment_time_by_solve_ivp(params, omega):
    """Independent: solve_ivp with its own normal-reaction event, from rest."""

    def normal(t, y, *_):
        acc = rhs(t, y, params, omega)
        return math.cos(y[2]) + (acc[1] * math.sin(y[2]) + params.rbar * y[3] ** 2) / params.g

    normal.terminal, normal.direction = True, -1
    run = solve_ivp(
        rhs,
        (0, 200),
        [0, 0, 0, 0],
        args=(params, omega),
        method="DOP853",
        rtol=1e-11,
        atol=1e-13,
        events=normal,
    )
    return run.t_events[0][0]


def test_detachment_is_reported_not_a_friction_number():
    s = steady_state(STRONG, OMEGA2)
    assert s.detached and not s.valid and not s.converged
    assert math.isnan(s.mu_max) and math.isnan(s.x_amplitude)
    assert s.t_event == pytest.approx(detachment_time_by_solve_ivp(STRONG, OMEGA2), rel=1e-8)
    assert "detaches" in s.message
    run = simulate(STRONG, OMEGA2, 30.0)
    assert run.status == "detached" and not run.valid
    assert run.t[-1] == pytest.approx(run.t_event) and run.normal[-1] == pytest.approx(0, abs=1e-9)
    assert np.all(run.normal[:-1] > 0)


def test_equator_is_reported():
    fast = Params(omega0=6.0, nu=0.05, n_x=0.1, f0=9.81, rbar=9.81 / (1.4 * 36), n_eta=0.5)
    run = simulate(fast, 3.0, 30.0)
    assert run.status == "equator" and abs(run.eta[-1]) == pytest.approx(math.pi / 2)
    assert "equator" in run.message
    s = steady_state(fast, 3.0)
    assert s.equator and not s.valid and math.isnan(s.mu_max)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(omega=0.0), "omega"),
        (dict(omega=-1.0), "omega"),
        (dict(omega=math.nan), "omega"),
        (dict(omega=True), "omega"),
        (dict(omega="1.3"), "omega"),
        (dict(t_end=0.0), "t_end"),
        (dict(t_end=math.inf), "t_end"),
        (dict(y0=(0, 0, 0)), "y0"),
        (dict(y0=(0, 0, math.nan, 0)), "y0"),
        (dict(y0=(0, 0, 2.0, 0)), "eta"),
        (dict(y0=(20, 0, 1.2, 0)), "normal reaction"),  # the ball would not touch the cavity
        (dict(rtol=0.0), "rtol"),
    ],
)
def test_bad_arguments(kwargs, match):
    arguments = dict(omega=1.3, t_end=10.0) | kwargs
    with pytest.raises(ValueError, match=match):
        simulate(PAPER, **arguments)
    if "t_end" not in kwargs:
        arguments.pop("t_end")
        with pytest.raises(ValueError, match=match):
            steady_state(PAPER, **arguments)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(max_periods=0), "max_periods"),
        (dict(max_periods=30.5), "max_periods"),
        (dict(chunk=0), "chunk"),
        (dict(samples=2), "samples"),
        (dict(samples=100.5), "samples"),
        (dict(tol=1e-7, rtol=1e-4), "tol"),  # a tolerance below the integrator's accuracy
    ],
)
def test_bad_steady_state_options(kwargs, match):
    with pytest.raises(ValueError, match=match):
        steady_state(PAPER, 1.3, **kwargs)


@pytest.mark.parametrize("value", [1.5, "x", 1])
def test_bad_samples_per_period(value):
    with pytest.raises(ValueError, match="samples_per_period"):
        simulate(PAPER, 1.3, 10.0, samples_per_period=value)


@pytest.mark.slow
def test_detachment_threshold_separates_contact_from_detachment():
    omega = bva_lib.fixed_point_frequencies(PAPER)[1]
    threshold = bva_lib.detachment_threshold(PAPER, omega, 0.1, xtol=1e-3)
    assert 0.03 < threshold < 0.1
    below = dataclasses.replace(PAPER, f0=(threshold - 2e-3) * PAPER.g)
    above = dataclasses.replace(PAPER, f0=(threshold + 2e-3) * PAPER.g)
    assert not steady_state(below, omega).detached
    assert steady_state(above, omega).detached
    # no threshold below the system's own force when it already holds at the upper level
    assert math.isnan(bva_lib.detachment_threshold(PAPER, 1.0, 0.031))
