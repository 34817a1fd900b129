"""Convergence to a periodic steady state by integrating period after period (a Poincare map).

One helper for every model (rolling and sliding): the caller integrates ``chunk``
periods at a time and returns the state at each period boundary; :func:`settle`
estimates the distance to the periodic orbit from how fast successive changes
shrink and stops when it is below the tolerance.
"""

import math
from dataclasses import dataclass

import numpy as np

from ..system.outcome import NOT_CONVERGED, OK, Outcome

__all__ = ["Settling", "settle", "distance_to_orbit"]


def distance_to_orbit(changes, window=20):
    """Distance to the periodic orbit from the last changes d_k of the Poincare samples.

    The contraction rho per period comes from a least-squares fit of log d_k over
    the last ``window`` periods (two beats of a lightly damped mode average out
    better over a longer window); the remaining distance of a geometric series is
    d_k rho / (1 - rho). Infinite while the changes do not decay.
    """
    d = np.maximum(np.asarray(changes[-window:], dtype=float), 1e-300)
    if len(d) < window:
        return math.inf
    slope, intercept = np.polyfit(np.arange(len(d)), np.log(d), 1)
    rho = math.exp(slope)
    if rho >= 1:
        return math.inf
    latest = max(d[-1], math.exp(intercept + slope * (len(d) - 1)))  # measured or fitted
    return latest * rho / (1 - rho)


@dataclass(frozen=True)
class Settling(Outcome):
    """The outcome of :func:`settle`.

    Attributes
    ----------
    status : str
        ``"ok"``, ``"not_converged"`` (``max_periods`` reached), or the status
        of the step that stopped it (a domain event's name, or ``"failed"``).
    message : str
        A sentence on how it ended.
    state : object
        What the last step returned as the state to continue from.
    periods : int
        Periods integrated.
    distance : float
        Estimated relative distance to the periodic orbit.
    t_event : float or None
        When a domain event stopped it, s.
    """

    status: str
    message: str
    state: object
    periods: int
    distance: float
    t_event: float | None = None


def settle(advance, state, *, tol, max_periods, chunk):
    """Integrate chunk after chunk until the once-per-period samples stop changing.

    Parameters
    ----------
    advance : callable
        ``advance(state, first_period, n)`` integrates ``n`` periods from the period
        boundary ``first_period`` and returns ``(status, message, t_event, samples,
        scale, new_state)``: the step's status (``"ok"`` to go on), the state
        at the n + 1 period boundaries as an (n + 1, m) array, the range of each of
        the m components over the chunk (for relative changes) and the state to
        continue from.
    state : object
        The starting state (passed to ``advance``).
    tol : float
        Tolerance on the estimated relative distance to the periodic orbit.
    max_periods, chunk : int
        Most periods, and periods per step.

    Returns
    -------
    Settling
    """
    history, distance, periods = [], math.inf, 0
    while periods < max_periods:
        n = min(chunk, max_periods - periods)
        status, message, t_event, samples, scale, state = advance(state, periods, n)
        if status != "ok":
            return Settling(status, message, state, periods, math.nan, t_event)
        periods += n
        scale = np.where(scale > 0, scale, 1.0)
        history.extend(np.max(np.abs(np.diff(samples, axis=0)) / scale, axis=1))
        distance = distance_to_orbit(history)
        # converged on the estimate, or when a whole chunk changed by far less than tol
        # (changes at the integrator's noise floor make the fitted contraction meaningless)
        if distance < tol or max(history[-chunk:]) < 1e-2 * tol:
            return Settling(
                OK,
                f"steady state converged after {periods} periods (distance {distance:.1e})",
                state,
                periods,
                distance,
            )
    message = (
        f"steady state NOT converged after {periods} periods "
        f"(distance {distance:.1e} > tol {tol:.1e})"
    )
    return Settling(NOT_CONVERGED, message, state, periods, distance)
