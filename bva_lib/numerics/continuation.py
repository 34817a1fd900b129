"""Pseudo-arclength continuation of the solutions of R(z, lam) = 0 in one parameter lam.

It works on any residual: the caller gives ``fun(u, jacobian)`` with
u = (z, lam), returning R(u) and, with ``jacobian``, [dR/dz, dR/dlam]. Each step
predicts along the unit tangent of the solution curve and corrects by Newton's
method on the residual bordered by the arclength condition, so the curve is
followed through folds (turning points in lam). The shape of NLvib's
``solve_and_continue``: the residual and the path following are separate.
:mod:`bva_lib.compiled.ball_balance` runs the same steps compiled for the ball's harmonic
balance, with :func:`start` and :func:`stop_message` from here.
"""

from dataclasses import dataclass

import numpy as np

from ..system.outcome import OK, Outcome
from .newton import newton

__all__ = ["Branch", "continuation", "start", "stop_message"]

MIN_STEP, MAX_POINTS = "min_step", "max_points"
START_FAILED = "start_failed"


@dataclass(frozen=True)
class Branch(Outcome):
    """A solution curve, from :func:`continuation`.

    Attributes
    ----------
    u : ndarray, shape (k, n + 1)
        Points (z, lam) along the curve.
    tangents : ndarray, shape (k, n + 1)
        Unit tangents there.
    status : str
        ``"ok"`` (lam passed the stop value), ``"min_step"`` (the corrector
        failed with the step at its minimum: the curve ends there as a solver failure,
        not as a property of the equations), ``"max_points"`` or ``"start_failed"``
        (no solution at the start).
    message : str
        A sentence on how it ended.
    """

    u: np.ndarray
    tangents: np.ndarray
    status: str
    message: str

    @property
    def parameter(self):
        """The parameter lam along the curve (not monotonic where it folds)."""
        return self.u[:, -1]

    @property
    def z(self):
        """The unknowns z along the curve."""
        return self.u[:, :-1]

    @property
    def folds(self):
        """Values of lam at the fold (turning) points."""
        lam = self.parameter
        turning = np.flatnonzero(np.diff(np.sign(np.diff(lam))) != 0) + 1
        return lam[turning]


def continuation(
    fun,
    z0,
    lam_start,
    lam_stop,
    *,
    step=0.01,
    max_step=0.2,
    min_step=1e-5,
    max_points=5000,
    tol=1e-9,
    max_iter=10,
    start_tol=1e-12,
):
    """Follow the solutions of R(z, lam) = 0 from ``lam_start`` until lam passes ``lam_stop``.

    Parameters
    ----------
    fun : callable
        ``fun(u, jacobian)`` with u = (z, lam): R(u), or with ``jacobian=True`` the pair
        (R, [dR/dz, dR/dlam]) of shapes (n,) and (n, n + 1).
    z0 : array_like
        A guess of the solution at ``lam_start``, refined by Newton's method first.
    lam_start, lam_stop : float
        Start and stop values of the parameter.
    step, max_step, min_step : float
        Initial, largest and smallest arclength steps.
    max_points : int
        Most points on the curve (at least 1, the start).
    tol : float
        Corrector tolerance on the Newton step, relative to the size of u.
    max_iter : int
        Corrector iterations per step.
    start_tol : float
        Tolerance on the largest residual of the starting Newton solve.

    Returns
    -------
    Branch
    """
    started = start(fun, z0, lam_start, lam_stop, start_tol, max_points)
    if isinstance(started, Branch):
        return started
    u, tangent, direction = started
    points, tangents = [u], [tangent]
    h = step
    status = MAX_POINTS
    while len(points) < max_points:
        corrected, iterations, jacobian = _correct(fun, u + h * tangent, tangent, tol, max_iter)
        if corrected is None:
            h /= 2
            if h < min_step:
                status = MIN_STEP
                break
            continue
        u, tangent = corrected, _tangent(jacobian, tangent)
        points.append(u)
        tangents.append(tangent)
        h = min(max_step, h * (2.0 if iterations <= 2 else 1.3 if iterations <= 4 else 0.6))
        if direction * (u[-1] - lam_stop) > 0:
            status = OK
            break
    message = stop_message(status, len(points), u[-1], lam_stop, min_step, max_points)
    return Branch(np.array(points), np.array(tangents), status, message)


def start(fun, z0, lam_start, lam_stop, start_tol, max_points):
    """The first point of :func:`continuation` and its tangent, or the failed Branch.

    Returns
    -------
    (u, tangent, direction) or Branch
        The solution (z, lam) at ``lam_start``, the unit tangent there pointing towards
        ``lam_stop``, and the sign of ``lam_stop - lam_start``; a Branch with status
        ``"start_failed"`` when Newton's method found no solution there.
    """
    if int(max_points) < 1:
        raise ValueError(f"max_points must be an integer >= 1, got {max_points!r}")
    direction = 1.0 if lam_stop > lam_start else -1.0

    def fixed(z, jacobian):
        u = np.append(z, lam_start)
        if not jacobian:
            return fun(u, False)
        R, J = fun(u, True)
        return R, J[:, :-1]

    solved = newton(fixed, z0, tol=start_tol, max_iter=30)
    if not solved.ok:
        u = np.append(solved.x, lam_start)[None]
        return Branch(
            u,
            np.zeros_like(u),
            START_FAILED,
            f"no solution at the start {lam_start:.6g}: {solved.message}",
        )
    u = np.append(solved.x, lam_start)
    _, jacobian = fun(u, True)
    seed = np.zeros(len(u))
    seed[-1] = direction
    return u, _tangent(jacobian, seed), direction


def stop_message(status, points, lam, lam_stop, min_step, max_points):
    """The sentence on how a continuation with ``points`` points ended at ``lam``."""
    if status == OK:
        return f"completed: {points} points to {lam:.6g}"
    if status == MIN_STEP:
        return (
            f"the corrector did not converge with the step at its minimum {min_step:g} "
            f"at parameter {lam:.6g}: the curve could not be followed further"
        )
    return (
        f"stopped after {max_points} points at parameter {lam:.6g} before reaching {lam_stop:.6g}"
    )


def _tangent(jacobian, previous):
    """Unit tangent of the solution curve, oriented like ``previous``.

    Solves the bordered system [dR/dz dR/dlam; previous^T] v = (0, ..., 0, 1).
    """
    A = np.vstack([jacobian, previous[None, :]])
    rhs = np.zeros(len(previous))
    rhs[-1] = 1.0
    v = np.linalg.solve(A, rhs)
    return v / np.linalg.norm(v)


def _correct(fun, predicted, tangent, tol, max_iter):
    """Newton's method on R(u) = 0 and tangent . (u - predicted) = 0.

    Returns the solution (or None), the iterations and the Jacobian [dR/dz, dR/dlam]
    of the last iteration (reused for the next tangent).
    """
    u = predicted.copy()
    n = len(u)
    A, b = np.empty((n, n)), np.empty(n)  # the bordered system, filled in place
    A[-1] = tangent
    for iteration in range(1, max_iter + 1):
        R, jacobian = fun(u, True)
        A[:-1] = jacobian
        np.negative(R, out=b[:-1])
        b[-1] = -tangent @ (u - predicted)
        try:
            step = np.linalg.solve(A, b)
        except np.linalg.LinAlgError:
            return None, iteration, None
        if not np.all(np.isfinite(step)):
            return None, iteration, None
        u += step
        if np.max(np.abs(step)) < tol * max(1.0, np.max(np.abs(u))):
            return u, iteration, jacobian
    return None, max_iter, None
