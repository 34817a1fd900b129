"""Sweeps of the steady state over frequency, and the thresholds and windows read off it.

:func:`steady_state_sweep` runs :func:`bva_lib.rolling.steady.steady_state` over
frequencies; :func:`detachment_threshold` and :func:`domain_threshold` find the force at
which the ball leaves the model's domain; :func:`decay_time` and
:func:`transient_window` say how long a start from rest takes to settle.
"""

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..system import validation
from ..system.outcome import (
    DETACHED,
    DOMAIN_EXITS,
    EQUATOR,
    NOT_CONVERGED,
    SOLVER_FAILED,
    Outcome,
)
from .domain import positive
from .steady import steady_state

__all__ = [
    "SteadyStateSweep",
    "steady_state_sweep",
    "detachment_threshold",
    "decay_time",
    "TimeWindow",
    "transient_window",
    "ForceThreshold",
    "domain_threshold",
]


@dataclass(frozen=True)
class SteadyStateSweep(Outcome):
    """Steady states from rest over a set of frequencies, from :func:`steady_state_sweep`.

    Attributes
    ----------
    omega : ndarray
        Forcing frequencies, rad/s.
    x_amplitude, eta_amplitude, mu_max, normal_min : ndarray
        As in :class:`~bva_lib.rolling.steady.SteadyState` (m, rad, dimensionless, units of m g);
        NaN where the ball left the model's domain.
    valid : ndarray of bool
        The motion stayed inside the model's domain.
    status : ndarray of str
        ``status`` of :class:`~bva_lib.rolling.steady.SteadyState` at each frequency.
    messages : ndarray of str
        ``message`` of :class:`~bva_lib.rolling.steady.SteadyState` at each frequency.
    converged : ndarray of bool
        The steady state converged within the tolerance.
    periods : ndarray of int
        Periods integrated at each frequency.
    """

    omega: np.ndarray
    x_amplitude: np.ndarray
    eta_amplitude: np.ndarray
    mu_max: np.ndarray
    normal_min: np.ndarray
    valid: np.ndarray
    status: np.ndarray
    messages: np.ndarray
    converged: np.ndarray
    periods: np.ndarray


def steady_state_sweep(params, omega, *, progress=None, **options):
    """:func:`~bva_lib.rolling.steady.steady_state` at each frequency of ``omega`` (each from
    rest).

    Parameters
    ----------
    params : Params
    omega : array_like
        Forcing frequencies, rad/s.
    progress : callable, optional
        Wraps the loop's iterable in a progress bar, called as ``progress(iterable,
        desc=..., unit=...)``: :func:`bva_lib.book.progress.progress` in a notebook.
        None (the default) shows none.
    **options
        Passed to :func:`~bva_lib.rolling.steady.steady_state` (``tol``, ``rtol``, ...).

    Returns
    -------
    SteadyStateSweep
    """
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    frequencies = omega
    if progress is not None:
        frequencies = progress(omega, desc="steady states", unit="frequency")
    states = [steady_state(params, w, **options) for w in frequencies]

    def column(name, dtype=float):
        return np.array([getattr(state, name) for state in states], dtype=dtype)

    return SteadyStateSweep(
        omega=omega,
        x_amplitude=column("x_amplitude"),
        eta_amplitude=column("eta_amplitude"),
        mu_max=column("mu_max"),
        normal_min=column("normal_min"),
        valid=column("valid", bool),
        status=column("status", object),
        messages=column("message", object),
        converged=column("converged", bool),
        periods=column("periods", int),
    )


def detachment_threshold(params, omega, high_g, *, xtol=1e-4, **options):
    """The force level (in g) above which the ball detaches on the way from rest at ``omega``.

    Bisection on the force between the system's own ``f0 / g`` and ``high_g``, each trial
    a :func:`~bva_lib.rolling.steady.steady_state` from rest.

    Parameters
    ----------
    params : Params
    omega : float
        Forcing frequency, rad/s.
    high_g : float
        An upper force level, as a multiple of g, at which the ball should detach.
    xtol : float
        Bisection tolerance, in g.
    **options
        Passed to :func:`~bva_lib.rolling.steady.steady_state`.

    Returns
    -------
    float
        The threshold in g; NaN when the ball already detaches at the system's force,
        or still does not at ``high_g`` (no threshold in between).
    """
    from scipy.optimize import bisect

    low = params.f0 / params.g
    high_g = validation.real("high_g", high_g, low=low, low_open=True)

    def detaches(force_g):
        forced = dataclasses.replace(params, f0=force_g * params.g)
        return steady_state(forced, omega, **options).detached

    if detaches(low) or not detaches(high_g):
        return math.nan
    return float(bisect(lambda s: 0.5 - detaches(s), low, high_g, xtol=xtol))


def decay_time(params):
    """The slowest decay time of the linearised free motion about rest, s.

    The free motion of the linearised system (:func:`bva_lib.dynamics.model.linearisation`)
    is a sum of modes decaying like exp(-sigma_k t); the transient from rest dies out on
    the slowest of them, 1 / min(sigma_k). For a lightly damped system that is far longer
    than a forcing period, which sets how long a time history from rest must be.

    Parameters
    ----------
    params : Params

    Returns
    -------
    float
        1 / min(sigma_k), s; ``inf`` if some mode is undamped.
    """
    from ..dynamics.model import linearisation

    mass, damping, stiffness, _ = linearisation(params)
    state_matrix = np.block(
        [
            [np.zeros((2, 2)), np.eye(2)],
            [-np.linalg.solve(mass, stiffness), -np.linalg.solve(mass, damping)],
        ]
    )
    slowest = float(np.min(-np.linalg.eigvals(state_matrix).real))
    return math.inf if slowest <= 0 else 1.0 / slowest


@dataclass(frozen=True)
class TimeWindow:
    """A time window from rest sized by the system's periods and decay time.

    The result of :func:`transient_window`.

    Attributes
    ----------
    t_end : float
        Length of the window, s.
    period : float
        Forcing period 2 pi / omega, s.
    periods : float
        Forcing periods in the window.
    decay_time : float
        Slowest decay time of the linearised motion (:func:`decay_time`), s.
    decay_times : float
        Decay times the window covers, t_end / decay_time.
    limit : str or None
        ``"min_periods"`` or ``"max_periods"`` when that bound set the length, else None.
    message : str
        A sentence on how the window was chosen, for the book's text.
    """

    t_end: float
    period: float
    periods: float
    decay_time: float
    decay_times: float
    limit: str | None
    message: str


def transient_window(
    params, omega, *, decay_times=12.0, min_periods=20, max_periods=400, significant=2
):
    """A window from rest long enough for the transient to die out, within bounds.

    ``decay_times`` times the slowest decay time of the linearised motion
    (:func:`decay_time`), but at least ``min_periods`` and at most ``max_periods``
    forcing periods 2 pi / omega (the latter bounds the effort for a lightly damped
    system, whose transient lasts thousands of periods).

    Parameters
    ----------
    params : Params
    omega : float
        Forcing frequency, rad/s (> 0).
    decay_times : float
        Decay times the window should cover (> 0). After 12 of them a linear
        transient has fallen to exp(-12), about 6e-6, of its start.
    min_periods, max_periods : float
        Bounds on the window in forcing periods, 0 < min_periods <= max_periods.
    significant : int or None
        Round the window to this many significant digits (a round length for a figure's
        axis; down when ``max_periods`` set it, up when ``min_periods`` did), or None.

    Returns
    -------
    TimeWindow
    """
    omega = positive("omega", omega)
    decay_times = positive("decay_times", decay_times)
    min_periods = positive("min_periods", min_periods)
    max_periods = validation.real("max_periods", max_periods, low=min_periods)
    period = 2 * math.pi / omega
    tau = decay_time(params)
    wanted = decay_times * tau
    t_end, limit = wanted, None
    if not wanted >= min_periods * period:  # also an infinite decay time: capped below
        t_end, limit = min_periods * period, "min_periods"
    if not t_end <= max_periods * period:
        t_end, limit = max_periods * period, "max_periods"
    if significant is not None:
        significant = validation.count("significant", significant, 1)
        unit = 10.0 ** (math.floor(math.log10(t_end)) + 1 - significant)
        rounding = {"max_periods": math.floor, "min_periods": math.ceil}.get(limit, round)
        t_end = max(rounding(t_end / unit), 1) * unit
    periods, covered = t_end / period, t_end / tau
    text = (
        f"{periods:.0f} forcing periods ({_seconds(t_end)}), {covered:.3g} decay times of the "
        f"linearised motion ({_seconds(tau)} each)"
    )
    if limit == "max_periods":
        text += (
            f"; bounded at {max_periods:g} periods, short of the {decay_times:g} decay times "
            "the transient needs to die out"
        )
    elif limit == "min_periods":
        text += f"; at least {min_periods:g} periods are shown"
    return TimeWindow(
        t_end=t_end,
        period=period,
        periods=periods,
        decay_time=tau,
        decay_times=covered,
        limit=limit,
        message=text,
    )


def _seconds(t):
    """A duration for the book's text: 3 significant digits, no exponent."""
    return f"{t:.0f} s" if t >= 100 else f"{t:.3g} s"


@dataclass(frozen=True)
class ForceThreshold(Outcome):
    """The force above which the ball leaves the model's domain from rest, from
    :func:`domain_threshold`.

    Attributes
    ----------
    force_g : float
        The threshold as a multiple of g; NaN when there is none in ``[low_g, high_g]``.
    low_g, high_g : float
        The range searched, multiples of g (``low_g`` is the system's own force).
    status : str
        ``"found"``; ``"at_low"`` (the ball already leaves the domain at ``low_g``);
        ``"not_reached"`` (it stays inside up to ``high_g``); or ``"solver_failed"``
        (a trial failed numerically, so nothing can be said).
    limit : str or None
        How the ball leaves the domain just above the threshold (or at ``low_g`` for
        ``"at_low"``): ``"detached"`` (the normal reaction reaches zero, (6.8)) or
        ``"equator"`` (``|eta|`` reaches pi/2); None when it does not.
    message : str
        A sentence on the outcome, for the book's text.
    trials : int
        Steady states computed.
    unsettled : int
        Trials that stayed inside the domain but had not converged within the bound on
        periods; they count as staying inside (the search is then bounded in time too).
    """

    force_g: float
    low_g: float
    high_g: float
    status: str
    limit: str | None
    message: str
    trials: int
    unsettled: int


LIMIT_WORDS = {
    DETACHED: "the ball detaches (6.8)",
    EQUATOR: "the ball reaches the cavity's equator",
}


def domain_threshold(params, omega, high_g, *, relative_tol=1e-3, **options):
    """The force level above which the ball leaves the model's domain on the way from rest.

    Like :func:`detachment_threshold`, a bisection on the force between the system's own ``f0 / g``
    and ``high_g`` with a :func:`~bva_lib.rolling.steady.steady_state` from rest at each trial, but
    counting both ways out of the model (detachment and the cavity's equator) and saying which, why
    there is no threshold, and how many trials had not settled within the bound on periods
    (``max_periods`` in ``options``). The bracket is halved in the logarithm of the force (the
    range may span orders of magnitude); leaving the domain is taken to be monotonic in the force.
    It is not quite: close to the threshold the transient from rest may detach at one force and not
    at a slightly larger one (for the paper's system at omega2 the outcome alternates within about
    0.5 % of the value found, 0.995 and 0.998 of it detaching and 0.999 not), so the threshold
    holds to about that width, and the book prints it to three digits.

    Parameters
    ----------
    params : Params
    omega : float
        Forcing frequency, rad/s.
    high_g : float
        Upper force level of the search, a multiple of g, above ``f0 / g``.
    relative_tol : float
        Bisection tolerance relative to the threshold (> 0).
    **options
        Passed to :func:`~bva_lib.rolling.steady.steady_state` (``max_periods``, ``tol``, ...).

    Returns
    -------
    ForceThreshold
    """
    low = params.f0 / params.g
    high_g = validation.real("high_g", high_g, low=low, low_open=True)
    relative_tol = positive("relative_tol", relative_tol)
    counts = {"trials": 0, "unsettled": 0}

    def trial(force_g):
        counts["trials"] += 1
        state = steady_state(dataclasses.replace(params, f0=force_g * params.g), omega, **options)
        counts["unsettled"] += state.status == NOT_CONVERGED
        return state.status

    def result(force, status, limit, message):
        return ForceThreshold(force, low, high_g, status, limit, message, **counts)

    where = f"from rest at {omega:.6g} rad/s"
    first = trial(low)
    if first == SOLVER_FAILED:
        return result(
            math.nan,
            SOLVER_FAILED,
            None,
            f"{where} the integration failed at the "
            f"system's force {low:.3g} g: no threshold can be given",
        )
    if first in DOMAIN_EXITS:
        return result(
            math.nan,
            "at_low",
            first,
            f"{where} the ball already leaves the model's "
            f"domain at the system's force {low:.3g} g, where {LIMIT_WORDS[first]}: "
            "there is no threshold above it",
        )
    last = trial(high_g)
    if last == SOLVER_FAILED:
        return result(
            math.nan,
            SOLVER_FAILED,
            None,
            f"{where} the integration failed at {high_g:.3g} g: no threshold can be given",
        )
    if last not in DOMAIN_EXITS:
        return result(
            math.nan,
            "not_reached",
            None,
            f"{where} the ball stays inside the "
            f"model's domain (in contact, below the equator) from the system's "
            f"{low:.3g} g up to {high_g:.3g} g: no threshold in between",
        )
    lo, hi, limit = low, high_g, last
    while hi - lo > relative_tol * lo:
        mid = math.sqrt(lo * hi)
        status = trial(mid)
        if status == SOLVER_FAILED:
            return result(
                math.nan,
                SOLVER_FAILED,
                None,
                f"{where} the integration failed at {mid:.4g} g: no threshold can be given",
            )
        if status in DOMAIN_EXITS:
            hi, limit = mid, status
        else:
            lo = mid
    force = math.sqrt(lo * hi)
    message = (
        f"{where} the ball stays inside the model's domain up to {force:.3g} g; above it "
        f"{LIMIT_WORDS[limit]}"
    )
    if counts["unsettled"]:
        message += (
            f" ({counts['unsettled']} of {counts['trials']} trials had not settled within the "
            "bound on periods and count as staying inside)"
        )
    return result(force, "found", limit, message)
