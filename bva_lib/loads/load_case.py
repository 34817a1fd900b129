"""A design load case: wind buffeting or an earthquake record, with and without the ball.

One function per load, each giving the figures an engineer checks against a criterion:
the structure's RMS (wind) or peak (earthquake) displacement and absolute acceleration
with the ball and without it, the ball's swing and the friction it needs, and whether
the ball stays in the model's domain. ``bva design`` reports the same
(:mod:`bva_lib.cli`).
"""

import dataclasses
import math
from dataclasses import dataclass

from ..system import validation
from ..system.outcome import OK
from .earthquake import intensity_ladder, recorded_motion
from .monte_carlo import monte_carlo, warm_up_time
from .spectra import DavenportWind, wind_variances

__all__ = ["LoadCase", "wind_case", "earthquake_case"]


@dataclass(frozen=True)
class LoadCase:
    """The structure under one design load, with the ball and without it.

    Attributes
    ----------
    load : str
        What the load is, in words.
    statistic : str
        ``"RMS"`` (a stationary load) or ``"peak"`` (a record).
    x, x_bare : float
        The carrier's displacement (relative to the ground) with and without the ball, m.
    acceleration, acceleration_bare : float
        The carrier's absolute acceleration with and without the ball, m/s^2.
    eta_max : float
        The ball's largest angle, rad (for wind, the mean over the Monte Carlo
        realisations of each one's largest).
    mu_max : float
        The largest friction ratio pure rolling needs (likewise).
    in_domain : bool
        The ball stays in the model's domain (below the equator, in contact).
    message : str
        How the computation ended, in a sentence.
    """

    load: str
    statistic: str
    x: float
    x_bare: float
    acceleration: float
    acceleration_bare: float
    eta_max: float
    mu_max: float
    in_domain: bool
    message: str

    @property
    def reduction(self):
        """The acceleration without the ball over that with it."""
        return self.acceleration_bare / self.acceleration


def wind_case(params, wind, *, realisations=8, duration=600.0, seed=1):
    """Along-wind buffeting: the RMS response by spectral integration (linear, with and
    without the ball) and the ball's swing and friction by Monte Carlo of the nonlinear
    model (:func:`bva_lib.loads.monte_carlo.monte_carlo`).

    Parameters
    ----------
    params : Params
    wind : DavenportWind
    realisations : int
        Monte Carlo realisations (>= 1).
    duration : float
        Seconds kept of each after its warm-up (> 0).
    seed : int
        The realisations' seed.

    Returns
    -------
    LoadCase
    """
    if not isinstance(wind, DavenportWind):
        raise ValueError(f"wind must be a DavenportWind, got {wind!r:.80}")
    duration = validation.real("duration", duration, low=0.0, low_open=True, unit="s")
    with_ball = wind_variances(params, wind)
    bare = wind_variances(dataclasses.replace(params, nu=0.0), wind)
    warm_up = warm_up_time(params)
    run = monte_carlo(
        params,
        wind,
        realisations=realisations,
        duration=warm_up + duration,
        seed=seed,
        warm_up=warm_up,
    )
    if run.valid:
        message = f"{run.realisations} realisations of {duration:g} s inside the model's domain"
    else:
        message = "a realisation left the model's domain: " + ", ".join(
            sorted(set(run.statuses) - {OK})
        )
    return LoadCase(
        load=f"Davenport wind at {wind.mean_speed:g} m/s, C_D A = {wind.drag_area:g} m^2, "
        f"M = {wind.carrier_mass:g} kg, admittance "
        + (
            f"{wind.admittance:g}"
            if isinstance(wind.admittance, float)
            else "the tower's joint acceptance"
        ),
        statistic="RMS",
        x=math.sqrt(with_ball["x"]),
        x_bare=math.sqrt(bare["x"]),
        acceleration=math.sqrt(with_ball["absolute_acceleration"]),
        acceleration_bare=math.sqrt(bare["absolute_acceleration"]),
        eta_max=run.mean("eta_max"),
        mu_max=run.mean("mu_max"),
        in_domain=run.valid,
        message=message,
    )


def earthquake_case(params, record="Imperial_Valley", pga=None):
    """A recorded earthquake (:func:`bva_lib.loads.earthquake.recorded_motion`), scaled to
    ``pga``: the peak response of the nonlinear model and of the carrier alone.

    Parameters
    ----------
    params : Params
    record : str
        One of :data:`bva_lib.loads.earthquake.RECORDS`.
    pga : float, optional
        The peak ground acceleration, m/s^2 (> 0); default the record's own.

    Returns
    -------
    LoadCase
    """
    motion = recorded_motion(record)
    if pga is not None:
        pga = validation.real("pga", pga, low=0.0, low_open=True, unit="m/s^2")
    (row,) = intensity_ladder(params, motion, [motion.peak if pga is None else pga])
    run, bare = row["nonlinear"], row["bare"]
    peaks = run.peaks
    return LoadCase(
        load=f"{motion.name}, PGA {row['pga']:.4g} m/s^2",
        statistic="peak",
        x=peaks.x_peak,
        x_bare=bare.x_peak,
        acceleration=peaks.acceleration_peak,
        acceleration_bare=bare.acceleration_peak,
        eta_max=peaks.eta_max,
        mu_max=peaks.mu_max,
        in_domain=run.valid,
        message=run.message,
    )
