"""The ball that may slide under a record: the stick-slip model with the ground moving.

Routes: with ample friction, the rolling response of its own integration (another
kernel, no stick-slip events); the friction the contact carries against Coulomb's law
(at most mu_s rolling, mu_k sliding); the energy's change over the run against the
integral of the power of the ground's inertia, the dampers and the friction, all
written out here; a frictionless lining in the linear limit against the exact
state-space solution of a carrier with a simple pendulum (the ball's centre on its
path, the spin free), whose matrices are derived here from the energies; and steps that
end on the record's grid when a segment starts between its samples.
"""

import dataclasses
import math

import numpy as np
import pytest
from reference import OTHER
from scipy.signal import lsim

from bva_lib import PAPER
from bva_lib.compiled import dop853, kernels
from bva_lib.loads import earthquake
from bva_lib.loads.spectra import KanaiTajimi
from bva_lib.rolling import records
from bva_lib.sliding.sliding import sliding_response_to

SYSTEMS = [PAPER, OTHER]
SOIL = KanaiTajimi.with_rms(1.0, 15.6, 0.6)


def quake(params, peak, *, duration=30.0, dt=0.01, seed=3):
    motion = earthquake.synthetic_motion(SOIL, duration=duration, seed=seed, dt=dt)
    return motion.scaled(peak)


def test_steps_keep_the_record_grid_from_a_start_between_samples():
    p = kernels.parameters(PAPER, 1.0, record=(kernels.GROUND, 0.0, 0.02, np.ones(400)))
    for start in (0.013, 0.04, 0.04 + 1e-13, 0.06 - 1e-13):
        run = dop853.run(
            kernels.ROLLING,
            p,
            2,
            (start, 6.5),
            np.zeros(4),
            rtol=1e-9,
            atol=1e-12,
            breaks=0.02,
            break_origin=0.0,
        )
        index = run.ts / 0.02
        on_grid = np.isclose(index, np.round(index), rtol=0, atol=1e-6)
        assert on_grid[1:].sum() >= (6.5 - start) / 0.02 - 1  # a step ends at every sample
        k = np.floor(index[:-1] + 1e-6)
        assert np.all(index[1:] <= k + 1 + 1e-6)  # and none crosses one
        assert np.all(np.diff(run.ts) > 1e-12)  # no sliver step at a start on the grid
    with pytest.raises(ValueError, match="break_origin"):
        dop853.run(
            kernels.ROLLING,
            p,
            2,
            (0.0, 1.0),
            np.zeros(4),
            rtol=1e-9,
            atol=1e-12,
            breaks=0.02,
            break_origin=math.inf,
        )


@pytest.mark.parametrize("params", SYSTEMS)
def test_with_ample_friction_it_is_the_rolling_response(params):
    record = quake(params, 3.0)
    rolling = records.response_to(params, record)
    sliding = sliding_response_to(params, record, 10.0, 8.0)
    assert rolling.valid and sliding.valid and sliding.transitions == []
    assert not sliding.slipping.any() and sliding.first_slip is None
    scale = np.max(np.abs(rolling.x))
    np.testing.assert_allclose(sliding.x, rolling.x, rtol=0, atol=1e-8 * scale)
    np.testing.assert_allclose(sliding.eta, rolling.eta, rtol=0, atol=1e-8)
    np.testing.assert_allclose(
        sliding.absolute_acceleration,
        rolling.absolute_acceleration,
        rtol=0,
        atol=1e-7 * record.peak,
    )
    np.testing.assert_allclose(sliding.mu, np.abs(rolling.mu), rtol=1e-7, atol=1e-12)
    np.testing.assert_allclose(sliding.spin, -params.rbar * sliding.y[3], rtol=0, atol=1e-15)


@pytest.mark.parametrize("params", SYSTEMS)
def test_the_contact_obeys_coulombs_law(params):
    rolling = records.response_to(params, quake(params, 3.0))
    mu_s = 0.4 * rolling.peaks.mu_max
    run = sliding_response_to(params, quake(params, 3.0), mu_s, 0.8 * mu_s)
    assert run.valid and run.slipping.any() and not run.slipping.all()
    assert run.first_slip == run.transitions[0][0] and run.transitions[0][1] == "slip"
    assert np.all(run.mu <= mu_s * (1 + 1e-7))
    np.testing.assert_allclose(run.mu[run.slipping], 0.8 * mu_s, rtol=1e-9)
    sliding = run.slipping & (np.abs(run.slip_velocity) > 0)
    assert sliding.sum() > 0.9 * run.slipping.sum()
    assert np.all(run.tangential[sliding] * run.slip_velocity[sliding] < 0)  # it opposes v
    assert 0 < run.slip_fraction < 1
    with pytest.raises(ValueError, match="first_slip"):
        run.slides_at(0.1)


def test_segments_keep_the_record_grid_and_rolling_keeps_its_constraint():
    from bva_lib.sliding import sliding

    params = PAPER
    record = quake(params, 3.0)
    need = records.response_to(params, record).peaks.mu_max
    mu_s = 0.5 * need
    options = {"rtol": 1e-10, "atol": 1e-12, "method": "DOP853"}
    run = sliding._hybrid(
        params,
        params.omega0,
        (0.0, 30.0),
        np.zeros(5),
        sliding.STICK,
        mu_s=mu_s,
        mu_k=0.8 * mu_s,
        options=options,
        max_transitions=1000,
        record=record.kernel_record(),
    )
    assert len(run.segments) > 4
    for start, end, solution, mode in run.segments[1:]:
        assert not np.isclose(start / record.dt, round(start / record.dt), rtol=0, atol=1e-6)
        index = solution.ts / record.dt
        assert np.all(index[1:] <= np.floor(index[:-1] + 1e-6) + 1 + 1e-6)  # none crosses one
        samples = np.arange(math.floor(index[0]) + 1, math.ceil(index[-1]))
        ends = np.round(index[np.isclose(index, np.round(index), rtol=0, atol=1e-6)])
        assert set(samples) <= set(ends)  # a step ends at every sample inside the segment
        if mode == sliding.STICK:  # the spin integrated, not imposed: u = -rbar eta'
            t = np.linspace(start, end, 50)
            y = solution(t)
            np.testing.assert_allclose(y[4], -params.rbar * y[3], rtol=0, atol=1e-9)


def energy(params, y):
    """Energy per carrier mass relative to the ground, spin a degree of freedom, J/kg."""
    x, xd, eta, etad, u = y
    p = params
    kinetic = (
        (1 + p.nu) * xd**2
        - 2 * p.nu * p.rbar * np.cos(eta) * xd * etad
        + p.nu * p.rbar**2 * etad**2
        + 0.4 * p.nu * u**2
    ) / 2  # ball: I = 0.4 m r^2
    return kinetic + p.omega0**2 * x**2 / 2 + p.nu * p.g * p.rbar * (1 - np.cos(eta))


@pytest.mark.parametrize("params", SYSTEMS)
def test_energy_change_is_the_work_of_the_ground_the_dampers_and_friction(params):
    rolling = records.response_to(params, quake(params, 3.0, duration=12.0, dt=0.002))
    mu_s = 0.4 * rolling.peaks.mu_max
    record = quake(params, 3.0, duration=12.0, dt=0.002)
    run = sliding_response_to(params, record, mu_s, 0.8 * mu_s, tail=0.0)
    assert run.valid and len(run.transitions) >= 2
    x, xd, eta, etad, u = run.y
    p = params
    ground = -record.at(run.t) * ((1 + p.nu) * xd - p.nu * p.rbar * np.cos(eta) * etad)
    dampers = 2 * p.n_x * xd**2 + 2 * p.n_eta * p.nu * p.rbar**2 * etad**2
    # friction R_tau = -mu_k R_N sign(v) while sliding: -nu R_tau v / m >= 0 lost per M
    friction = p.nu * p.g * run.mu * run.normal * np.abs(run.slip_velocity)
    rate = ground - dampers - friction
    work = np.sum((rate[1:] + rate[:-1]) / 2 * np.diff(run.t))
    change = energy(p, run.y[:, -1]) - energy(p, run.y[:, 0])
    lost = np.sum((dampers + friction)[1:] * np.diff(run.t))
    assert np.sum(friction[1:] * np.diff(run.t)) > 1e-3 * lost  # friction does matter
    assert abs(change - work) < 3e-5 * lost  # the trapezoid's error, 5e-6 here


def pendulum_carrier(params):
    """A carrier with the ball's centre as a simple pendulum (no spin), linearised:
    mass, damping and stiffness per carrier mass, and the ground's load column."""
    p = params
    mass = np.array([[1 + p.nu, -p.nu * p.rbar], [-p.nu * p.rbar, p.nu * p.rbar**2]])
    damping = np.diag([2 * p.n_x, 2 * p.n_eta * p.nu * p.rbar**2])
    stiffness = np.diag([p.omega0**2, p.nu * p.g * p.rbar])
    load = np.array([-(1 + p.nu), p.nu * p.rbar])
    inverse = np.linalg.inv(mass)
    a = np.block([[np.zeros((2, 2)), np.eye(2)], [-inverse @ stiffness, -inverse @ damping]])
    b = np.concatenate([np.zeros(2), inverse @ load])[:, None]
    return a, b


@pytest.mark.parametrize("params", SYSTEMS)
def test_a_frictionless_ball_is_a_pendulum_in_the_linear_limit(params):
    a, b = pendulum_carrier(params)
    departures = []
    for peak in (0.02, 0.04):
        record = quake(params, peak, duration=20.0, dt=0.01)
        run = sliding_response_to(params, record, 0.0, 0.0, tail=10.0)
        assert run.valid and run.slipping.all()
        np.testing.assert_allclose(run.spin, 0.0, atol=1e-15)  # nothing turns the ball
        _, _, y = lsim((a, b, np.eye(4), np.zeros((4, 1))), record.at(run.t), run.t)
        scale = np.max(np.abs(y[:, 0]))
        departures.append(np.max(np.abs(run.x - y[:, 0])) / scale)
        assert np.max(np.abs(run.eta - y[:, 1])) < 1e-5 * np.max(np.abs(y[:, 1]))
    assert departures[0] < 1e-4
    assert departures[1] / departures[0] == pytest.approx(4.0, rel=0.02)  # cubic terms


def test_bad_input_names_the_argument():
    record = quake(PAPER, 1.0, duration=5.0)
    with pytest.raises(ValueError, match="mu_k"):
        sliding_response_to(PAPER, record, 0.1, 0.2)
    with pytest.raises(ValueError, match="mu_s"):
        sliding_response_to(PAPER, record, -0.1, 0.0)
    with pytest.raises(ValueError, match="record must be a Record"):
        sliding_response_to(PAPER, record.acceleration, 0.1, 0.05)
    with pytest.raises(ValueError, match="y0"):
        sliding_response_to(PAPER, record, 0.1, 0.05, y0=(0.0, 0.0, 2.0, 0.0))
    with pytest.raises(ValueError, match="max_transitions"):
        sliding_response_to(PAPER, record, 0.1, 0.05, max_transitions=0)


def test_a_ball_past_the_equator_ends_the_run_there():
    params = dataclasses.replace(PAPER, n_eta=0.0)
    record = quake(params, 60.0, duration=20.0)
    run = sliding_response_to(params, record, 0.0, 0.0)
    assert run.status in ("equator", "detached") and not run.valid
    assert run.message.startswith(record.name) and "equator" in run.message
    full = records.linear_response_to(params, record)
    assert run.t[-1] < 9.0 < full.t[-1]  # the samples stop at the event (8.52 s)
    assert all(math.isnan(v) for v in dataclasses.astuple(run.peaks))
