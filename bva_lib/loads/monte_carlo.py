"""Stationary random loads by Monte Carlo: seeded realisations through the nonlinear model.

A stationary load, wind buffeting (:class:`~bva_lib.loads.spectra.DavenportWind`, a
force on the carrier) or a Kanai-Tajimi ground acceleration
(:class:`~bva_lib.loads.spectra.KanaiTajimi`), is sampled by the spectral representation
(:func:`~bva_lib.rolling.records.spectral_sample`), one seed per realisation, and each
realisation runs through the nonlinear rolling model (or the linear one) from rest. The
first ``warm_up`` seconds, while the start from rest dies out, are left out of the
statistics. Each figure is the mean over the realisations with its standard error,
which falls like one over the square root of their number.

What the linear model's mean square must be: with the frequencies ``omega_k`` and step
``d_omega`` of the spectral representation, ``sum abs(H(omega_k))^2 S(omega_k) d_omega``
(:func:`discrete_variances`, the expectation over the random phases of the steady
response to the sum of cosines), which is the midpoint rule of the spectral integral of
:mod:`bva_lib.loads.spectra` up to the cutoff. The simulated input is the sum sampled
and linear between samples, whose variance is smaller by a fraction of a per cent of
the highest frequencies' share (0.01 to 0.2 % in the tests' cases), far below the
statistical error.
"""

import math
from dataclasses import dataclass, field

import numpy as np

from ..rolling.records import (
    FORCE,
    GROUND,
    Record,
    check_seed,
    linear_response_to,
    representation_frequencies,
    response_to,
    spectral_sample,
)
from ..system import validation
from ..system.outcome import OK
from .spectra import (
    DavenportWind,
    KanaiTajimi,
    base_transfer,
    force_transfer,
    kanai_tajimi,
    modal_damping,
    wind_force_spectrum,
)

__all__ = [
    "FIGURES",
    "MonteCarlo",
    "random_record",
    "monte_carlo",
    "discrete_variances",
    "warm_up_time",
]

FIGURES = (
    "x_rms",
    "acceleration_rms",
    "eta_rms",
    "x_peak",
    "acceleration_peak",
    "eta_max",
    "mu_max",
    "normal_max",
    "normal_min",
)
"""The figures of each realisation after the warm-up. RMS and peak of the carrier's
displacement (m) and absolute acceleration (m/s^2), the ball's RMS and largest angle
(rad), the largest friction ratio pure rolling needs, and the largest and smallest normal
reaction per ball weight (the last three NaN for the linear model)."""

_MEAN_SQUARES = {"x_rms": "x", "acceleration_rms": "absolute_acceleration", "eta_rms": "eta"}


def _density(load):
    if isinstance(load, DavenportWind):
        return FORCE, lambda omega: wind_force_spectrum(load, omega)
    if isinstance(load, KanaiTajimi):
        return GROUND, lambda omega: kanai_tajimi(load, omega)
    raise ValueError(f"load must be a DavenportWind or a KanaiTajimi, got {load!r:.80}")


def random_record(load, *, duration, seed, dt, cutoff=None):
    """One stationary realisation of ``load`` (the fluctuating wind force per carrier mass,
    or the ground's acceleration), by :func:`~bva_lib.rolling.records.spectral_sample`.

    Returns
    -------
    Record
        Of kind ``"force"`` for wind, ``"ground"`` for a Kanai-Tajimi earthquake.
    """
    kind, density = _density(load)
    samples = spectral_sample(density, duration=duration, seed=seed, dt=dt, cutoff=cutoff)
    name = f"{type(load).__name__} realisation, seed {check_seed(seed)}"
    return Record(samples, dt, kind, name=name, source=f"spectral representation of {load}")


def discrete_variances(params, load, *, duration, dt, cutoff=None):
    """The linear model's mean squares over the random phases, for the spectral
    representation's frequencies: ``sum abs(H(omega_k))^2 S(omega_k) d_omega``.

    Returns
    -------
    dict of float
        ``"x"`` (m^2), ``"eta"`` (rad^2), ``"absolute_acceleration"`` ((m/s^2)^2).
    """
    kind, density = _density(load)
    _, omega, d_omega = representation_frequencies(duration, dt, cutoff)
    weights = np.asarray(density(omega)) * d_omega
    transfer = (base_transfer if kind == GROUND else force_transfer)(params, omega)
    return {name: float(np.sum(np.abs(h) ** 2 * weights)) for name, h in transfer.items()}


@dataclass(frozen=True)
class MonteCarlo:
    """Figures of the response to a stationary random load over seeded realisations.

    Attributes
    ----------
    values : dict of ndarray
        Per figure of :data:`FIGURES`, its value in each realisation.
    mean_squares : dict of ndarray
        Per realisation, the mean square of ``"x"``, ``"eta"`` and
        ``"absolute_acceleration"`` after the warm-up (m^2, rad^2, (m/s^2)^2).
    seeds : tuple of int
        The realisations' seeds, from ``numpy.random.SeedSequence`` of the seed (more
        realisations of the same seed extend the same sequence).
    statuses : tuple of str
        How each realisation ended (``"ok"`` inside the model's domain).
    model : str
        ``"nonlinear"`` or ``"linear"``.
    warm_up : float
        The time left out at the start, s.
    """

    values: dict = field(repr=False)
    mean_squares: dict = field(repr=False)
    seeds: tuple = field(repr=False)
    statuses: tuple
    model: str
    warm_up: float

    @property
    def realisations(self):
        """How many realisations there are."""
        return len(self.seeds)

    @property
    def ok(self):
        """The result protocol's flag (:mod:`bva_lib.system.outcome`): :attr:`valid`."""
        return self.valid

    @property
    def valid(self):
        """True when every realisation stayed inside the model's domain."""
        return all(status == OK for status in self.statuses)

    def mean(self, figure):
        """The mean of ``figure`` over the realisations (NaN if one left the model's
        domain). For an RMS figure: the square root of the mean mean square."""
        self._check(figure)
        if not self.valid:
            return math.nan
        if figure in _MEAN_SQUARES:
            return float(np.sqrt(np.mean(self.mean_squares[_MEAN_SQUARES[figure]])))
        return float(np.mean(self.values[figure]))

    def standard_error(self, figure):
        """The standard error of :meth:`mean`: the sample standard deviation over the
        square root of the number of realisations (for an RMS figure, that of the mean
        square divided by twice the RMS); NaN with fewer than two realisations."""
        self._check(figure)
        if not self.valid or self.realisations < 2:
            return math.nan
        if figure in _MEAN_SQUARES:
            squares = self.mean_squares[_MEAN_SQUARES[figure]]
            error = np.std(squares, ddof=1) / math.sqrt(len(squares))
            return float(error / (2 * self.mean(figure)))
        return float(np.std(self.values[figure], ddof=1) / math.sqrt(self.realisations))

    def _check(self, figure):
        validation.choice("figure", figure, FIGURES)


def warm_up_time(params):
    """Seven times the slowest decay time ``1 / (zeta omega)`` of the linearised system's
    modes, s: when the start from rest has fallen below 1e-3 of its size.

    Raises
    ------
    ValueError
        For a system with an undamped mode, which never forgets its start.
    """
    rates = [mode.damping_ratio * mode.frequency for mode in modal_damping(params)]
    slowest = min(rates) if rates else 0.0
    if not slowest > 1e-12:
        raise ValueError(
            "warm_up: the linearised system has an undamped mode, so a start from "
            "rest never dies out; give n_x > 0 and n_eta > 0"
        )
    return 7.0 / slowest


def _seeds(seed, count):
    return tuple(int(s) for s in np.random.SeedSequence(check_seed(seed)).generate_state(count))


def _realisation(task):
    """One realisation's figures (module level, so that process executors can send it)."""
    params, load, duration, seed, dt, cutoff, warm_up, model, rtol = task
    record = random_record(load, duration=duration, seed=seed, dt=dt, cutoff=cutoff)
    if model == "nonlinear":
        run = response_to(params, record, tail=0.0, rtol=rtol)
    else:
        run = linear_response_to(params, record, tail=0.0)
    keep = run.t >= warm_up
    figures = dict.fromkeys(FIGURES, math.nan)
    squares = dict.fromkeys(_MEAN_SQUARES.values(), math.nan)
    if run.valid:
        for name in squares:
            squares[name] = float(np.mean(getattr(run, name)[keep] ** 2))
        for figure, name in _MEAN_SQUARES.items():
            figures[figure] = math.sqrt(squares[name])
        figures["x_peak"] = float(np.max(np.abs(run.x[keep])))
        figures["acceleration_peak"] = float(np.max(np.abs(run.absolute_acceleration[keep])))
        figures["eta_max"] = float(np.max(np.abs(run.eta[keep])))
        if run.mu is not None:
            figures["mu_max"] = float(np.max(run.mu[keep]))
        if run.normal is not None:
            figures["normal_max"] = float(np.max(run.normal[keep]))
            figures["normal_min"] = float(np.min(run.normal[keep]))
    return figures, squares, run.status


def monte_carlo(
    params,
    load,
    *,
    realisations,
    duration,
    seed,
    dt=None,
    warm_up=None,
    cutoff=None,
    model="nonlinear",
    rtol=1e-8,
    executor=None,
):
    """The response to a stationary random load over seeded realisations.

    Parameters
    ----------
    params : Params
        The system (its harmonic force is left out).
    load : DavenportWind or KanaiTajimi
        Wind buffeting (the fluctuating force; the mean drag's static deflection is left
        out) or a stationary earthquake.
    realisations : int
        How many (>= 1).
    duration : float
        Each realisation's length, s (> ``warm_up``).
    seed : int
        The seed of the realisations' seeds (>= 0): the same seed, the same numbers, bit
        for bit.
    dt : float, optional
        The step of the records, s (default ``2 pi / omega0 / 40``, at most 0.05 s).
    warm_up : float, optional
        Left out at the start, s (default seven times the slowest mode's decay time
        ``1 / (zeta omega)`` of the linearised system, when the start from rest has
        fallen below 1e-3).
    cutoff : float, optional
        The highest frequency of the records, rad/s (default their Nyquist frequency).
    model : str
        ``"nonlinear"`` or ``"linear"``.
    rtol : float
        The nonlinear integration's relative tolerance (> 0; the default 1e-8 is far below
        the statistical error of any practical number of realisations).
    executor : concurrent.futures.Executor, optional
        Where the realisations run (as for :func:`bva_lib.design.design_map.design_map`);
        default one after the other in this process.

    Returns
    -------
    MonteCarlo
    """
    _density(load)
    realisations = validation.count("realisations", realisations, 1)
    model = validation.choice("model", model, ("nonlinear", "linear"))
    duration = validation.real("duration", duration, low=0.0, low_open=True, unit="s")
    if dt is None:
        dt = min(0.05, 2 * math.pi / params.omega0 / 40)
    if warm_up is None:
        warm_up = warm_up_time(params)
    dt = validation.real("dt", dt, low=0.0, high=duration / 20, low_open=True, unit="s")
    kept = round(duration / dt) * dt - 10 * dt  # at least ten samples after the warm-up
    warm_up = validation.real("warm_up", warm_up, low=0.0, high=kept, unit="s")
    rtol = validation.real("rtol", rtol, low=0.0, low_open=True)
    seeds = _seeds(seed, realisations)
    tasks = [(params, load, duration, s, dt, cutoff, warm_up, model, rtol) for s in seeds]
    if executor is None:
        results = [_realisation(task) for task in tasks]
    else:
        results = [
            future.result() for future in [executor.submit(_realisation, task) for task in tasks]
        ]
    values = {figure: np.array([r[0][figure] for r in results]) for figure in FIGURES}
    squares = {name: np.array([r[1][name] for r in results]) for name in results[0][1]}
    return MonteCarlo(
        values=values,
        mean_squares=squares,
        seeds=seeds,
        statuses=tuple(r[2] for r in results),
        model=model,
        warm_up=float(warm_up),
    )
