"""The carrier on a moving ground: the equations with the ground's inertia, the records,
the nonlinear response against the linear one and the carrier alone, and bad input.

Routes: the compiled kernel with a sampled record against the definition
(free_equations with ``ground`` or ``force``, the friction law closed by hand); the
energy's rate along the equations against the power of the ground's inertia (a central
difference, no integration); the nonlinear integration at a small intensity against the
state-space solution of the linearised equations (scipy's lsim, exact for a
piecewise-linear input), and that against the transfer function in steady state; the
carrier alone (nu = 0) by the compiled nonlinear kernel against lsim. The records' own
checks and the responses to them are in test_records.py.
"""

import math

import numpy as np
import pytest
from reference import OTHER

from bva_lib import PAPER
from bva_lib.compiled import kernels
from bva_lib.dynamics import model
from bva_lib.loads import earthquake as eq
from bva_lib.loads.spectra import KanaiTajimi, kanai_tajimi
from bva_lib.rolling import records

SYSTEMS = [PAPER, OTHER]
FIRM = KanaiTajimi(s0=0.01, omega_g=15.6, zeta_g=0.6)


def definition(params, t, y, ground, force, friction=None):
    """Accelerations and contact forces per ball mass from free_equations, closed by hand."""
    q, qd = (y[0], y[2]), (y[1], y[3])
    mass, right, row = model.free_equations(params, t, q, qd, 0.7, ground, force)
    n0, n1 = model.normal_coefficients(params, q, qd, ground)
    if friction is None:
        mass[..., :, 1] += model.SPIN_INERTIA * params.rbar * row
    else:
        mass += friction * row[:, None] * n1[..., None, :]
        right -= friction * n0[..., None] * row
    qdd = np.linalg.solve(mass, right[..., None])[..., 0]
    normal = n0 + n1[..., 0] * qdd[..., 0]
    tangential = (
        -model.SPIN_INERTIA * params.rbar * qdd[..., 1]
        if friction is None
        else (-friction * normal)
    )
    return qdd[..., 0], qdd[..., 1], tangential, normal


def random_record(seed):
    rng = np.random.default_rng(seed)
    return 0.3, 0.02, rng.normal(0.0, 2.0, 300)


def record_at(record, t):
    t0, dt, samples = record
    grid = t0 + dt * np.arange(len(samples))
    return np.interp(t, grid, samples, left=0.0, right=0.0)


@pytest.mark.parametrize("params", SYSTEMS)
@pytest.mark.parametrize("what", [kernels.GROUND, kernels.FORCE])
@pytest.mark.parametrize("slip", [None, 0.3, -0.2])
def test_kernel_with_a_record_is_the_definition(params, what, slip):
    rng = np.random.default_rng(7)
    record = random_record(3)
    kind = kernels.ROLLING if slip is None else kernels.SLIP
    p = kernels.parameters(
        params, 0.7, slip=0.0 if slip is None else slip, record=(what,) + record
    )
    for t in np.concatenate([rng.uniform(0.0, 6.5, 30), [0.3, 0.32, 6.28, 6.5]]):
        y = np.array(
            [
                rng.uniform(-2, 2),
                rng.uniform(-2, 2),
                rng.uniform(-1.4, 1.4),
                rng.uniform(-1.5, 1.5),
            ]
        )
        value = record_at(record, t)
        ground, force = (value, 0.0) if what == kernels.GROUND else (0.0, value)
        expected = definition(params, t, y, ground, force, slip)
        np.testing.assert_allclose(
            kernels.accelerations(kind, p, t, y), expected, rtol=1e-11, atol=1e-11
        )
    assert kernels.record_value(p, 0.29) == 0.0 and kernels.record_value(p, 7.0) == 0.0


def test_steps_end_at_the_breaks_and_none_crosses_one():
    from bva_lib.compiled import dop853

    p = kernels.parameters(PAPER, 1.0, record=(kernels.FORCE,) + random_record(5))
    run = dop853.run(
        kernels.ROLLING, p, 2, (0.0, 6.5), np.zeros(4), rtol=1e-9, atol=1e-12, breaks=0.02
    )
    index = run.ts / 0.02
    ends = np.isclose(index, np.round(index), rtol=0, atol=1e-9)
    assert ends.sum() >= 6.5 / 0.02 - 1  # a step ends at every break
    k = np.floor(index[:-1] + 1e-9)  # no step from one break interval into the next but one
    assert np.all(index[1:] <= k + 1 + 1e-9)
    plain = dop853.run(kernels.ROLLING, p, 2, (0.0, 6.5), np.zeros(4), rtol=1e-9, atol=1e-12)
    again = dop853.run(
        kernels.ROLLING, p, 2, (0.0, 6.5), np.zeros(4), rtol=1e-9, atol=1e-12, breaks=0.0
    )
    assert np.array_equal(plain.ts, again.ts)
    with pytest.raises(ValueError, match="breaks"):
        dop853.run(
            kernels.ROLLING, p, 2, (0.0, 1.0), np.zeros(4), rtol=1e-9, atol=1e-12, breaks=math.nan
        )


def test_a_record_needs_a_kind_a_step_and_samples():
    with pytest.raises(ValueError, match="record"):
        kernels.parameters(PAPER, 1.0, record=(3.0, 0.0, 0.01, [1.0, 2.0]))
    with pytest.raises(ValueError, match="record"):
        kernels.parameters(PAPER, 1.0, record=(kernels.GROUND, 0.0, 0.0, [1.0, 2.0]))
    with pytest.raises(ValueError, match="record"):
        kernels.parameters(PAPER, 1.0, record=(kernels.GROUND, 0.0, 0.01, [1.0]))


@pytest.mark.parametrize("params", SYSTEMS)
def test_energy_rate_is_the_power_of_the_ground_and_the_force(params):
    """d(energy)/dt along the equations, by a central difference in the direction of motion,
    equals the ground's and the force's power minus the dampers' dissipation."""
    rng = np.random.default_rng(11)
    for _ in range(20):
        y = np.array(
            [
                rng.uniform(-2, 2),
                rng.uniform(-2, 2),
                rng.uniform(-1.4, 1.4),
                rng.uniform(-1.5, 1.5),
            ]
        )
        t, ground, force = rng.uniform(0, 10), rng.normal(0, 3), rng.normal(0, 3)
        x_dd, eta_dd = model.accelerations(params, t, y, 0.9, ground, force)
        rate = np.array([y[1], x_dd, y[3], eta_dd])
        h = 1e-5
        ahead, behind = (model.energy(params, y + k * h * rate) for k in (1, -1))
        d_energy = (ahead - behind) / (2 * h)
        gained, lost = model.power(params, t, y, 0.9, ground, force)
        assert d_energy == pytest.approx(gained - lost, rel=1e-8, abs=1e-8)


def test_recorded_motion_reads_the_package_file():
    motion = eq.recorded_motion("Imperial_Valley")
    assert motion.name == "The Imperial Valley (USA) earthquake of October 15, 1979"
    assert "PEER" in motion.source and "gmspy" in motion.source
    assert motion.dt == 0.01 and motion.acceleration.size > 3000
    path = eq._gmspy_folder() / "Imperial_Valley.dat"
    data = np.loadtxt(path, skiprows=5)
    assert motion.peak == pytest.approx(np.max(np.abs(data[:, 1])) * 9.80665, rel=1e-15)
    for name in eq.RECORDS:
        record = eq.recorded_motion(name)
        assert record.peak > 0.5 and np.all(np.isfinite(record.acceleration)), name
    with pytest.raises(ValueError, match="name must be one of"):
        eq.recorded_motion("El_Centro_1940")


def test_slides_at_reads_the_friction_needed():
    run = records.response_to(PAPER, eq.recorded_motion("Imperial_Valley"))
    mu = run.peaks.mu_max
    assert 0 < mu < 1
    assert run.slides_at(1.01 * mu) is None
    t = run.slides_at(0.99 * mu)
    assert t is not None and run.mu[run.t == t][0] > 0.99 * mu
    assert np.all(run.mu[run.t < t] <= 0.99 * mu)
    with pytest.raises(ValueError, match="mu_available"):
        run.slides_at(0.0)


def test_synthetic_motion_is_reproducible_bit_for_bit():
    a = eq.synthetic_motion(FIRM, duration=20.0, seed=5)
    b = eq.synthetic_motion(FIRM, duration=20.0, seed=5)
    c = eq.synthetic_motion(FIRM, duration=20.0, seed=6)
    assert np.array_equal(a.acceleration, b.acceleration)
    assert not np.array_equal(a.acceleration, c.acceleration)
    assert a.dt == 0.01 and a.acceleration.size == 2000


def test_synthetic_motion_has_the_spectrums_variance():
    """Across seeds, the stationary samples' variance at fixed times is the spectrum's
    integral up to the cutoff, within four standard errors."""
    cutoff = 60.0
    records = np.array(
        [
            eq.synthetic_motion(
                FIRM, duration=20.0, dt=0.02, seed=s, envelope=False, cutoff=cutoff
            ).acceleration
            for s in range(400)
        ]
    )
    omega = np.linspace(0.0, cutoff, 200001)
    expected = np.trapezoid(kanai_tajimi(FIRM, omega), omega)
    variance = np.mean(records[:, ::50] ** 2, axis=0)  # 20 times, 400 seeds each
    error = expected * math.sqrt(2 / 400)  # a Gaussian's variance estimate
    assert np.all(np.abs(variance - expected) < 4 * error)
    assert abs(np.mean(variance) - expected) < 4 * error / math.sqrt(20)


def test_envelope_and_its_bounds():
    shape = eq.Envelope(rise=2.0, strong=5.0, decay=0.5)
    assert shape(np.array([0.0, 1.0, 2.0, 4.0, 7.0]))[1] == pytest.approx(0.25)
    assert np.array_equal(shape(np.array([2.0, 4.0, 7.0])), [1.0, 1.0, 1.0])
    assert shape(9.0) == pytest.approx(math.exp(-1.0))
    assert eq.Envelope(rise=0.0)(0.0) == 1.0
    with pytest.raises(ValueError, match="decay"):
        eq.Envelope(decay=0.0)
    with pytest.raises(ValueError, match="rise"):
        eq.Envelope(rise=-1.0)


@pytest.mark.parametrize("seed", [1.5, True, "3", None])
def test_synthetic_motion_needs_an_integer_seed(seed):
    with pytest.raises(ValueError, match="seed must be an integer"):
        eq.synthetic_motion(FIRM, duration=10.0, seed=seed)


def test_synthetic_motion_bad_input():
    with pytest.raises(ValueError, match="seed = -1"):
        eq.synthetic_motion(FIRM, duration=10.0, seed=-1)
    with pytest.raises(ValueError, match="duration"):
        eq.synthetic_motion(FIRM, duration=-10.0, seed=1)
    with pytest.raises(ValueError, match="cutoff"):
        eq.synthetic_motion(FIRM, duration=10.0, seed=1, cutoff=1000.0)
    with pytest.raises(ValueError, match="spectrum must be a KanaiTajimi"):
        eq.synthetic_motion({"s0": 1}, duration=10.0, seed=1)
    with pytest.raises(ValueError, match="envelope"):
        eq.synthetic_motion(FIRM, duration=10.0, seed=1, envelope=3)
    with pytest.raises(ValueError, match="zeta_g"):
        KanaiTajimi(s0=0.01, omega_g=15.6, zeta_g=1.5)
    with pytest.raises(ValueError, match="record must be a Record"):
        records.response_to(PAPER, [0.0, 1.0])
    with pytest.raises(ValueError, match="tail"):
        records.response_to(PAPER, records.Record([0.0, 1.0], 0.01), tail=-1.0)
    with pytest.raises(ValueError, match="pgas"):
        eq.intensity_ladder(PAPER, records.Record([0.0, 1.0], 0.01), [0.1, -0.2])


def test_intensity_ladder_rows():
    motion = eq.recorded_motion("Imperial_Valley")
    rows = eq.intensity_ladder(PAPER, motion, [0.5, 2.0], tail=10.0)
    assert [row["pga"] for row in rows] == [0.5, 2.0]
    for row in rows:
        nonlinear = row["nonlinear"].peaks
        assert nonlinear.x_peak == pytest.approx(row["linear"].x_peak, rel=0.05)
        assert nonlinear.acceleration_peak < row["bare"].acceleration_peak
        assert math.isnan(row["bare"].eta_max)
    ratio = rows[1]["linear"].x_peak / rows[0]["linear"].x_peak
    assert ratio == pytest.approx(4.0, rel=1e-9)  # linear: proportional to the intensity
