"""Records and the responses to them (rolling.records): refusals, interpolation, linear limit.

Routes: the nonlinear integration at a small intensity against the state-space solution of
the linearised equations (scipy's lsim), and that against the transfer function in steady
state; the carrier alone (nu = 0) by the compiled nonlinear kernel against lsim.
"""

import dataclasses
import math

import numpy as np
import pytest
from reference import OTHER

from bva_lib import PAPER
from bva_lib.compiled import kernels
from bva_lib.loads import earthquake as eq
from bva_lib.loads.spectra import base_transfer
from bva_lib.rolling import records

SYSTEMS = [PAPER, OTHER]


def test_a_record_of_zeros_and_bad_breaks():
    zeros = records.Record(np.zeros(100), 0.01, name="quiet")
    with pytest.raises(ValueError, match="quiet: a record of zeros cannot be scaled"):
        zeros.scaled(1.0)
    run = records.response_to(PAPER, zeros)
    assert run.valid and np.all(run.x == 0.0)
    with pytest.raises(ValueError, match="record"):
        kernels.parameters(PAPER, 1.0, record=(kernels.GROUND, math.nan, 0.01, [1.0, 2.0]))
    with pytest.raises(ValueError, match="record"):
        kernels.parameters(PAPER, 1.0, record=(kernels.GROUND, 0.0, 0.01, [1.0, math.inf]))


def test_ground_motion_refuses_bad_samples():
    with pytest.raises(ValueError, match=r"acceleration: sample 2 \(t = 0.02 s\) is nan"):
        records.Record([0.0, 1.0, math.nan, 0.0], 0.01)
    with pytest.raises(ValueError, match="acceleration: sample 1"):
        records.Record([0.0, math.inf], 0.01)
    with pytest.raises(ValueError, match="at least two samples"):
        records.Record([0.5], 0.01)
    with pytest.raises(ValueError, match="acceleration must hold real numbers"):
        records.Record(["a", "b"], 0.01)
    with pytest.raises(ValueError, match="dt"):
        records.Record([0.0, 1.0], -0.01)
    with pytest.raises(ValueError, match="peak"):
        records.Record([0.0, 1.0], 0.01).scaled(-1.0)


def test_ground_motion_at_is_the_kernels_interpolation():
    motion = records.Record([0.5, -1.0, 2.0], 0.1)
    p = kernels.parameters(PAPER, 1.0, record=motion.kernel_record())
    t = np.linspace(-0.1, 0.5, 61)
    compiled = [kernels.record_value(p, s) for s in t]
    np.testing.assert_allclose(motion.at(t), compiled, rtol=1e-14, atol=1e-15)
    assert motion.at(0.25) == pytest.approx(1.0) and motion.at(0.31) == 0.0
    assert motion.duration == pytest.approx(0.3) and motion.peak == 2.0


@pytest.mark.parametrize("params", SYSTEMS)
def test_small_earthquake_is_the_linear_response(params):
    """The nonlinear run tends to the linear one as the record is scaled down, and its
    departure is of second order: doubling the record multiplies it by four."""
    departures = []
    for pga in (0.01, 0.02):
        motion = eq.recorded_motion("Imperial_Valley").scaled(pga)
        nonlinear = records.response_to(params, motion)
        linear = records.linear_response_to(params, motion)
        assert nonlinear.valid and np.array_equal(nonlinear.t, linear.t)
        for name in ("x", "eta", "absolute_acceleration"):
            a, b = getattr(nonlinear, name), getattr(linear, name)
            assert np.max(np.abs(a - b)) < 1e-6 * np.max(np.abs(b)), name
        departures.append(np.max(np.abs(nonlinear.x - linear.x)) / np.max(np.abs(linear.x)))
        assert nonlinear.peaks.mu_max < 1e-2 and nonlinear.peaks.normal_min > 0.99
    assert departures[1] / departures[0] == pytest.approx(4.0, rel=1e-4)


@pytest.mark.parametrize("params", SYSTEMS)
def test_linear_response_in_steady_state_is_the_transfer_function(params):
    omega, amplitude = 1.1 * params.omega0, 0.2
    dt = 2 * math.pi / omega / 200
    t = np.arange(int(60 * 2 * math.pi / omega / dt)) * dt
    motion = records.Record(amplitude * np.sin(omega * t), dt)
    run = records.linear_response_to(params, motion, tail=0.0)
    last = run.t > run.t[-1] - 2 * 2 * math.pi / omega  # two periods at the end of the shaking
    last &= run.t < motion.duration - dt
    transfer = base_transfer(params, [omega])
    decay = math.exp(-min(params.n_x, params.n_eta) * 40 * 2 * math.pi / omega)
    for name in ("x", "eta", "absolute_acceleration"):
        expected = np.abs(transfer[name][0]) * amplitude
        assert np.max(np.abs(getattr(run, name)[last])) == pytest.approx(
            expected, rel=2e-3 + 10 * decay
        ), name


@pytest.mark.parametrize("params", SYSTEMS)
def test_carrier_alone_by_the_compiled_kernel_and_by_lsim(params):
    bare = dataclasses.replace(params, nu=0.0)
    motion = eq.recorded_motion("Kobe").scaled(0.02)
    nonlinear = records.response_to(bare, motion)
    linear = records.linear_response_to(bare, motion)
    assert nonlinear.valid
    scale = np.max(np.abs(linear.x))
    assert np.max(np.abs(nonlinear.x - linear.x)) < 1e-10 * scale  # nu = 0: x is linear
    with_ball = records.linear_response_to(params, motion)
    assert with_ball.peaks.x_peak != pytest.approx(linear.peaks.x_peak, rel=1e-3)


def test_a_strong_shaking_leaves_the_model_and_says_so():
    omega = PAPER.omega0  # resonant shaking, ten times the paper's force per mass
    t = np.arange(6000) * 0.01
    motion = records.Record(3.0 * np.sin(omega * t), 0.01, name="resonant shaking")
    run = records.response_to(PAPER, motion)
    assert run.status in ("equator", "detached")
    assert "outside the model" in run.message and run.t[-1] < motion.duration
    assert math.isnan(run.peaks.x_peak) and math.isnan(run.peaks.eta_max)
