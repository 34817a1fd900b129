"""Free decay of the nonlinear model against the linear system's eigenvalues."""

import dataclasses
import math

import numpy as np
import pytest
from reference import OTHER
from scipy.optimize import minimize_scalar

from bva_lib import PAPER
from bva_lib.dynamics.model import state_space
from bva_lib.loads import spectra as loads
from bva_lib.rolling.decay import free_decay


def _linear_decay(params, x0, t_end):
    """The linearised free decay from (x0, 0, 0, 0) by its complex eigenvalues and vectors,
    its carrier maxima and the small-angle energy there, written out here."""
    a, _ = state_space(params)  # y = (x, eta, x', eta')
    values, vectors = np.linalg.eig(a)
    weights = np.linalg.solve(vectors, [x0, 0.0, 0.0, 0.0])

    def state(t):
        return (vectors @ (weights[:, None] * np.exp(np.outer(values, np.atleast_1d(t))))).real

    t = np.linspace(0.0, t_end, 40001)
    x = state(t)[0]
    inner = np.flatnonzero((x[1:-1] > x[:-2]) & (x[1:-1] >= x[2:])) + 1
    times = [0.0] + [
        minimize_scalar(
            lambda s: -state(s)[0, 0],
            bounds=(t[i - 1], t[i + 1]),
            method="bounded",
            options={"xatol": 1e-12},
        ).x
        for i in inner
    ]
    x, eta, xd, etad = state(np.array(times))
    p = params
    e = (
        (1 + p.nu) / 2 * xd**2
        - p.nu * p.rbar * xd * etad
        + 0.7 * p.nu * p.rbar**2 * etad**2
        + p.omega0**2 * x**2 / 2
        + p.nu * p.g * p.rbar * eta**2 / 2
    )
    return np.array(times), x, np.log(e[:-1] / e[1:]) / 2


@pytest.mark.parametrize("params", [PAPER, OTHER], ids=["paper", "other"])
def test_small_free_decay_is_the_linear_one(params):
    cycles = 16
    decay = free_decay(params, 1e-4, cycles=cycles)
    assert decay.valid and len(decay.t_peaks) >= cycles - 2
    t_end = cycles * 2 * math.pi / params.omega0
    times, x, decrements = _linear_decay(params, 1e-4, t_end)
    n = min(len(times), len(decay.t_peaks)) - 1  # the last maximum may fall either side
    np.testing.assert_allclose(decay.t_peaks[:n], times[:n], rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(decay.amplitudes[:n], x[:n], rtol=1e-6)
    np.testing.assert_allclose(decay.log_decrements[: n - 1], decrements[: n - 1], rtol=1e-5)
    # the ball's beating: single cycles are damped very differently, none undamped
    assert np.all(decay.log_decrements > 0)
    assert np.ptp(decay.log_decrements) > 0.3 * np.mean(decay.log_decrements)


def test_a_carrier_alone_decays_with_its_own_decrement():
    bare = dataclasses.replace(PAPER, nu=0.0)
    decay = free_decay(bare, 0.5, cycles=8)
    carrier = min(loads.modal_damping(bare), key=lambda m: abs(m.frequency - bare.omega0))
    np.testing.assert_allclose(decay.log_decrements, carrier.log_decrement, rtol=1e-7)
    np.testing.assert_allclose(decay.damping_ratios, carrier.damping_ratio, rtol=1e-7)
    assert decay.mean_log_decrement == pytest.approx(carrier.log_decrement, rel=1e-7)
    assert decay.decay_rate == pytest.approx(bare.n_x, rel=1e-7)  # sigma = zeta omega0
    np.testing.assert_allclose(
        decay.cycle_amplitudes, np.sqrt(decay.amplitudes[:-1] * decay.amplitudes[1:])
    )


def test_the_ball_damps_the_carrier_and_its_damping_changes_with_the_swing():
    bare = min(
        loads.modal_damping(dataclasses.replace(PAPER, nu=0.0)),
        key=lambda m: abs(m.frequency - PAPER.omega0),
    )
    small, large = free_decay(PAPER, 0.01, cycles=20), free_decay(PAPER, 2.0, cycles=20)
    assert small.valid and large.valid and large.eta_max > 0.7
    assert small.mean_log_decrement > 2.5 * bare.log_decrement
    assert small.decay_rate > 2.5 * PAPER.n_x
    # the swing detunes the ball (its frequency falls): the decay's rate changes
    assert abs(large.decay_rate / small.decay_rate - 1) > 0.02
    # the energy falls through every cycle, and the cycles' amplitudes with it
    assert np.all(np.diff(small.cycle_amplitudes) < 0)


def test_a_decay_that_leaves_the_domain_says_so():
    decay = free_decay(dataclasses.replace(PAPER, n_eta=0.02), 6.0, cycles=10)
    assert not decay.valid and decay.status in ("equator", "detached")
    assert "left the model's domain" in decay.message


BAD = [({"x0": 0.0}, "x0"), ({"x0": math.nan}, "x0"), ({"x0": 0.1, "cycles": 1}, "cycles")]


@pytest.mark.parametrize(("arguments", "name"), BAD)
def test_bad_input_is_refused(arguments, name):
    with pytest.raises(ValueError, match=name):
        free_decay(PAPER, **arguments)
