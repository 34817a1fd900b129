"""The sliding model: rolling limit, frictionless limit, energy with friction, transitions."""

import dataclasses
import math

import numpy as np
import pytest
from reference import OTHER
from scipy.integrate import simpson

from bva_lib import PAPER, Params, steady_state
from bva_lib.sliding.sliding import (
    simulate_sliding,
    sliding_energy,
    sliding_power,
    steady_state_sliding,
)

OMEGA2 = 1.3641441


@pytest.mark.parametrize(("params", "omega"), [(PAPER, OMEGA2), (PAPER, 1.2), (OTHER, 2.1)])
def test_enough_friction_reproduces_the_rolling_steady_state(params, omega):
    rolling = steady_state(params, omega, tol=1e-9)
    mu_s = 1.5 * rolling.mu_max  # more than the rolling model needs anywhere
    sliding = steady_state_sliding(params, omega, mu_s, 0.8 * mu_s, tol=1e-9)
    assert sliding.slip_fraction == 0 and sliding.converged
    assert sliding.x_amplitude == pytest.approx(rolling.x_amplitude, rel=1e-6)
    assert sliding.eta_amplitude == pytest.approx(rolling.eta_amplitude, rel=1e-6)
    assert sliding.normal_min == pytest.approx(rolling.normal_min, rel=1e-6)


def test_too_little_friction_slips():
    rolling = steady_state(PAPER, OMEGA2)
    mu_s = 0.8 * rolling.mu_max
    sliding = steady_state_sliding(PAPER, OMEGA2, mu_s, 0.8 * mu_s)
    assert 0 < sliding.slip_fraction < 1 and sliding.converged
    run = simulate_sliding(PAPER, OMEGA2, 60.0, mu_s, 0.8 * mu_s, samples_per_period=400)
    kinds = {kind for _, kind in run.transitions}
    assert kinds == {"slip", "stick"}
    # while sticking the friction stays within mu_s R_N, while slipping it is mu_k R_N
    stick, slip = ~run.slipping, run.slipping
    assert np.all(np.abs(run.tangential[stick]) <= mu_s * run.normal[stick] + 1e-9)
    np.testing.assert_allclose(
        np.abs(run.tangential[slip]), 0.8 * mu_s * run.normal[slip], rtol=1e-9
    )
    np.testing.assert_allclose(run.slip_velocity[stick], 0, atol=1e-12)
    # friction opposes the slip
    assert np.all(run.tangential[slip] * run.slip_velocity[slip] <= 1e-12)


def test_without_friction_the_spin_is_constant_and_the_ball_a_frictionless_particle():
    # carrier at rest (no ball mass effect, no force), undamped ball, small swing
    p = Params(omega0=1.0, nu=0.0, n_x=0.0, f0=0.0, rbar=2.0, n_eta=0.0)
    run = simulate_sliding(
        p, 1.0, 60.0, 0.0, 0.0, y0=(0, 0, 0.01, 0), spin0=0.37, samples_per_period=4000
    )
    np.testing.assert_allclose(run.spin, 0.37, rtol=0, atol=1e-12)
    assert run.slipping.all() and not run.transitions
    # period from the downward zero crossings of eta, against sqrt(g / rbar)
    crossings = np.flatnonzero((run.eta[:-1] > 0) & (run.eta[1:] <= 0))
    times = [np.interp(0, run.eta[[i + 1, i]], run.t[[i + 1, i]]) for i in crossings]
    period = np.mean(np.diff(times))
    expected = 2 * math.pi / math.sqrt(p.g / p.rbar)  # not sqrt(g / (1.4 rbar)): no rolling
    assert period == pytest.approx(expected, rel=1e-4)  # small-angle correction ~ 6e-6


@pytest.mark.parametrize(("mu_s", "mu_k"), [(0.2, 0.16), (0.1, 0.1), (0.25, 0.05)])
def test_energy_balance_with_friction_along_stick_slip(mu_s, mu_k):
    run = simulate_sliding(PAPER, 1.3, 60.0, mu_s, mu_k, samples_per_period=50)
    assert len(run.transitions) >= 2
    # the power jumps at the transitions: integrate it densely, segment by segment
    balance = 0.0
    for t0, t1, _, _ in run.segments:
        piece = run.resample(np.linspace(t0, t1, 2001))
        p_in, p_damper, p_friction = sliding_power(piece)
        assert np.all(p_friction >= -1e-12)  # friction only dissipates
        balance += simpson(p_in - p_damper - p_friction, x=piece.t)
    e = sliding_energy(PAPER, run.y)
    assert e[-1] - e[0] == pytest.approx(balance, abs=1e-8 * np.max(np.abs(e)))


def test_sliding_energy_is_the_rolling_energy_when_rolling():
    from bva_lib import energy

    y = np.array([0.3, -0.2, 0.4, 0.1])
    rolling = np.append(y, -PAPER.rbar * y[3])
    assert sliding_energy(PAPER, rolling) == pytest.approx(energy(PAPER, y), rel=1e-14)


def test_detachment_and_bad_arguments():
    strong = dataclasses.replace(PAPER, f0=0.1 * 9.81)
    s = steady_state_sliding(strong, OMEGA2, 1.0, 0.8)
    assert s.detached and not s.valid and math.isnan(s.x_amplitude)
    with pytest.raises(ValueError, match="mu_k <= mu_s"):
        simulate_sliding(PAPER, 1.3, 10.0, 0.2, 0.3)
    with pytest.raises(ValueError, match="mu_s"):
        simulate_sliding(PAPER, 1.3, 10.0, -0.1, 0.0)
    with pytest.raises(ValueError, match="omega"):
        steady_state_sliding(PAPER, 0.0, 0.3, 0.2)
