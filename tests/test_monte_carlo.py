"""Monte Carlo of stationary random loads: the spectral representation, reproducibility,
the linear limit against the spectral result within the stated error, and bad input.

Routes: the FFT of the spectral representation against its sum of cosines written out;
the linear model's Monte Carlo mean squares against their expectation over the phases
(a sum over the frequencies of the transfer function's square, no time integration);
that sum against the spectral integral of the loads module up to the cutoff; the
nonlinear Monte Carlo against the linear one for a weak load.
"""

import dataclasses
import math
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest
from reference import OTHER
from scipy.integrate import quad

from bva_lib import PAPER
from bva_lib.loads import monte_carlo as mc
from bva_lib.loads import spectra as loads
from bva_lib.rolling import records

WIND = loads.DavenportWind(mean_speed=25.0, drag_area=30.0, carrier_mass=2e5)
FIRM = loads.KanaiTajimi(s0=0.01, omega_g=15.6, zeta_g=0.6)
RMS_OF = {"x": "x_rms", "eta": "eta_rms", "absolute_acceleration": "acceleration_rms"}


def direct_sum(density, duration, seed, dt, cutoff):
    steps = int(round(duration / dt))
    d_omega = math.pi / (steps * dt)
    omega = (np.arange(max(1, int(cutoff / d_omega))) + 0.5) * d_omega
    amplitude = np.sqrt(2 * density(omega) * d_omega)
    phase = np.random.default_rng(seed).uniform(0, 2 * math.pi, omega.size)
    t = np.arange(steps) * dt
    return np.cos(t[:, None] * omega + phase) @ amplitude


@pytest.mark.parametrize(
    ("duration", "dt", "cutoff"),
    [
        (20.0, 0.01, None),
        (33.3, 0.02, 40.0),
        (10.0, 0.05, 1.0),
        (10.0, 0.3, None),
        (10.05, 0.1, 20.0),
    ],
)
def test_spectral_sample_is_its_sum_of_cosines(duration, dt, cutoff):
    def density(omega):
        return 1.0 / (1.0 + (omega - 3.0) ** 2)

    fast = records.spectral_sample(density, duration=duration, seed=3, dt=dt, cutoff=cutoff)
    slow = direct_sum(density, duration, 3, dt, math.pi / dt if cutoff is None else cutoff)
    assert fast.shape == slow.shape
    assert np.max(np.abs(fast - slow)) < 1e-12 * np.max(np.abs(slow))


def test_monte_carlo_is_reproducible_bit_for_bit_and_on_an_executor():
    kwargs = {"realisations": 3, "duration": 300.0, "seed": 12}
    first = mc.monte_carlo(PAPER, WIND, **kwargs)
    again = mc.monte_carlo(PAPER, WIND, **kwargs)
    with ProcessPoolExecutor(max_workers=2) as pool:
        farmed = mc.monte_carlo(PAPER, WIND, executor=pool, **kwargs)
    for other in (again, farmed):
        assert other.seeds == first.seeds
        for figure in mc.FIGURES:
            assert np.array_equal(other.values[figure], first.values[figure], equal_nan=True)
    assert len(set(first.seeds)) == 3
    other_seed = mc.monte_carlo(PAPER, WIND, **{**kwargs, "seed": 13})
    assert not np.array_equal(other_seed.values["x_rms"], first.values["x_rms"])


@pytest.mark.parametrize("params", [PAPER, OTHER])
@pytest.mark.parametrize("load", [WIND, FIRM])
def test_linear_monte_carlo_agrees_with_the_spectral_result(params, load):
    dt, duration = (0.05, 600.0) if load is WIND else (0.04, 300.0)
    run = mc.monte_carlo(
        params, load, realisations=16, duration=duration, seed=4, dt=dt, model="linear"
    )
    expected = mc.discrete_variances(params, load, duration=duration, dt=dt)
    for name, figure in RMS_OF.items():
        error = run.standard_error(figure)
        assert 0 < error < 0.05 * run.mean(figure), figure
        assert abs(run.mean(figure) - math.sqrt(expected[name])) < 4 * error, figure


@pytest.mark.parametrize("params", [PAPER, OTHER])
def test_discrete_variances_are_the_spectral_integral_to_the_cutoff(params):
    dt, duration = 0.05, 2000.0
    cutoff = math.pi / dt
    discrete = mc.discrete_variances(params, WIND, duration=duration, dt=dt)
    for name in RMS_OF:

        def integrand(w, name=name):
            h = loads.force_transfer(params, [w])[name][0]
            return abs(h) ** 2 * loads.wind_force_spectrum(WIND, [w])[0]

        modes = [m.frequency for m in loads.modal_damping(params)]
        points = sorted([0.0, *modes, cutoff])
        total = sum(
            quad(integrand, a, b, limit=400, epsrel=1e-10)[0]
            for a, b in zip(points[:-1], points[1:], strict=True)
        )
        assert discrete[name] == pytest.approx(total, rel=2e-3), name
    whole = loads.wind_variances(params, WIND)  # to infinity: the acceleration's tail is lost
    assert discrete["x"] == pytest.approx(whole["x"], rel=2e-3)
    assert discrete["absolute_acceleration"] < whole["absolute_acceleration"]


def test_weak_wind_nonlinear_is_the_linear_monte_carlo():
    weak = loads.DavenportWind(mean_speed=10.0, drag_area=30.0, carrier_mass=2e5)
    kwargs = {"realisations": 4, "duration": 400.0, "seed": 2}
    nonlinear = mc.monte_carlo(PAPER, weak, **kwargs)
    linear = mc.monte_carlo(PAPER, weak, model="linear", **kwargs)
    assert nonlinear.valid and nonlinear.seeds == linear.seeds
    for figure in ("x_rms", "acceleration_rms", "eta_rms", "x_peak", "eta_max"):
        assert nonlinear.mean(figure) == pytest.approx(linear.mean(figure), rel=1e-4), figure
    assert 0 < nonlinear.mean("mu_max") < 0.05 and math.isnan(linear.mean("mu_max"))


def test_standard_error_falls_with_the_number_of_realisations():
    few = mc.monte_carlo(PAPER, WIND, realisations=4, duration=300.0, seed=8, model="linear")
    many = mc.monte_carlo(PAPER, WIND, realisations=36, duration=300.0, seed=8, model="linear")
    assert many.seeds[:4] == few.seeds  # more realisations extend the same sequence
    assert np.array_equal(many.values["x_peak"][:4], few.values["x_peak"])
    ratios = [many.standard_error(f) / few.standard_error(f) for f in mc.FIGURES[:6]]
    assert max(ratios) < 1 and np.mean(ratios) < 0.6  # 1/3 expected for 9 times as many
    one = mc.monte_carlo(PAPER, WIND, realisations=1, duration=300.0, seed=8, model="linear")
    assert math.isnan(one.standard_error("x_rms")) and one.mean("x_rms") > 0


def test_a_realisation_outside_the_model_makes_the_figures_nan():
    storm = loads.DavenportWind(mean_speed=60.0, drag_area=300.0, carrier_mass=2e5)
    run = mc.monte_carlo(PAPER, storm, realisations=2, duration=300.0, seed=1)
    assert not run.valid and set(run.statuses) <= {"ok", "equator", "detached"}
    assert math.isnan(run.mean("x_rms")) and math.isnan(run.standard_error("x_peak"))


def test_undamped_systems_and_bad_densities_are_refused():
    undamped = dataclasses.replace(PAPER, n_x=0.0, n_eta=0.0)
    with pytest.raises(ValueError, match="undamped mode"):
        mc.warm_up_time(undamped)
    with pytest.raises(ValueError, match="density must give finite values"):
        records.spectral_sample(lambda w: -np.ones_like(w), duration=10.0, seed=1, dt=0.1)
    with pytest.raises(ValueError, match="density must give finite values"):
        records.spectral_sample(lambda w: np.full_like(w, np.nan), duration=10.0, seed=1, dt=0.1)
    with pytest.raises(ValueError, match="warm_up"):  # fewer than ten samples would be kept
        mc.monte_carlo(PAPER, WIND, realisations=1, duration=10.0, seed=1, dt=0.3, warm_up=9.5)
    with pytest.raises(ValueError, match="duration"):
        loads.peak_factor(0.2, 20.0)


def test_bad_input():
    with pytest.raises(ValueError, match="load must be a DavenportWind or a KanaiTajimi"):
        mc.monte_carlo(PAPER, 3.0, realisations=2, duration=100.0, seed=1)
    with pytest.raises(ValueError, match="realisations"):
        mc.monte_carlo(PAPER, WIND, realisations=0, duration=100.0, seed=1)
    with pytest.raises(ValueError, match="seed must be an integer"):
        mc.monte_carlo(PAPER, WIND, realisations=2, duration=100.0, seed=1.5)
    with pytest.raises(ValueError, match="warm_up"):
        mc.monte_carlo(PAPER, WIND, realisations=2, duration=100.0, seed=1, warm_up=100.0)
    with pytest.raises(ValueError, match="model must be one of"):
        mc.monte_carlo(PAPER, WIND, realisations=2, duration=100.0, seed=1, model="exact")
    with pytest.raises(ValueError, match="figure must be one of"):
        mc.monte_carlo(PAPER, WIND, realisations=1, duration=100.0, seed=1, warm_up=10.0).mean(
            "rms"
        )
    with pytest.raises(ValueError, match="mean_speed"):
        loads.DavenportWind(mean_speed=-5.0, drag_area=30.0, carrier_mass=2e5)
    with pytest.raises(ValueError, match="surface_drag"):
        loads.DavenportWind(mean_speed=5.0, drag_area=30.0, carrier_mass=2e5, surface_drag=0.1)


def test_davenports_peak_factor_against_the_monte_carlo_peaks():
    """The linear carrier's mean largest |x| over its RMS, from 48 realisations, against the
    peak factor with the up-crossing rate of its displacement (crossings of both signs)."""
    run = mc.monte_carlo(
        PAPER,
        WIND,
        realisations=48,
        duration=700.0,
        seed=21,
        warm_up=100.0,
        dt=0.1,
        model="linear",
    )
    expected = mc.discrete_variances(PAPER, WIND, duration=700.0, dt=0.1)
    omega = (np.arange(7000) + 0.5) * math.pi / 700.0
    weights = np.abs(loads.force_transfer(PAPER, omega)["x"]) ** 2 * loads.wind_force_spectrum(
        WIND, omega
    )
    rate = math.sqrt(np.sum(omega**2 * weights) / np.sum(weights)) / (2 * math.pi)
    factor = loads.peak_factor(rate, 600.0)
    ratio = run.mean("x_peak") / math.sqrt(expected["x"])
    assert ratio == pytest.approx(factor, rel=0.03)
    one_sign = loads.peak_factor(rate, 600.0, absolute=False)
    assert one_sign < factor and ratio != pytest.approx(one_sign, rel=0.03)
    with pytest.raises(ValueError, match="duration"):
        loads.peak_factor(0.2, 1.0)
