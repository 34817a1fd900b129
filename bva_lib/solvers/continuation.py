"""Pseudo-arclength continuation of the solutions of R(z, lam) = 0 in one parameter lam.

It works on any residual: the caller gives ``fun(u, jacobian)`` with
u = (z, lam), returning R(u) and, with ``jacobian``, [dR/dz, dR/dlam]. Each step
predicts along the unit tangent of the solution curve and corrects by Newton's
method on the residual bordered by the arclength condition, so the curve is
followed through folds (turning points in lam). The shape of NLvib's
``solve_and_continue``: the residual and the path following are separate.

The rolling ball's harmonic balance, whose residual Numba compiles
(:func:`bva_lib.system.kernels.rolling_arclength_residual`), is followed by the same steps
in one compiled loop (``kernel_data``); the loop in Python is the second route a test
compares it with. Numba notices a change to this file but not to the kernels compiled
into the loop: :func:`bva_lib.solvers.dop853.forget_stale_compilations` removes this
module's cached code with the integrator's.
"""

from dataclasses import dataclass

import numba
import numpy as np

from ..system import kernels
from .dop853 import forget_stale_compilations
from .newton import newton

__all__ = ["Branch", "continuation"]

forget_stale_compilations()  # before Numba loads this module's cached loop

COMPLETED, MIN_STEP, MAX_POINTS = "completed", "min_step", "max_points"
START_FAILED = "start_failed"


@dataclass(frozen=True)
class Branch:
    """A solution curve, from :func:`continuation`.

    Attributes
    ----------
    u : ndarray, shape (k, n + 1)
        Points (z, lam) along the curve.
    tangents : ndarray, shape (k, n + 1)
        Unit tangents there.
    status : str
        ``"completed"`` (lam passed the stop value), ``"min_step"`` (the corrector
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
    def success(self):
        """True when the curve reached the stop value."""
        return self.status == COMPLETED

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


def continuation(fun, z0, lam_start, lam_stop, *, step=0.01, max_step=0.2, min_step=1e-5,
                 max_points=5000, tol=1e-9, max_iter=10, start_tol=1e-12,
                 kernel_data=None):  # fmt: skip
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
        Most points on the curve.
    tol : float
        Corrector tolerance on the Newton step, relative to the size of u.
    max_iter : int
        Corrector iterations per step.
    start_tol : float
        Tolerance on the largest residual of the starting Newton solve.
    kernel_data : tuple, optional
        When ``fun`` is the rolling ball's harmonic balance: the ``data`` of its compiled
        residual (:func:`bva_lib.system.kernels.rolling_arclength_residual`). The curve is
        then followed (after the starting solve) by the same steps in one compiled loop.

    Returns
    -------
    Branch
    """
    direction = 1.0 if lam_stop > lam_start else -1.0

    def fixed(z, jacobian):
        u = np.append(z, lam_start)
        if not jacobian:
            return fun(u, False)
        R, J = fun(u, True)
        return R, J[:, :-1]

    start = newton(fixed, z0, tol=start_tol, max_iter=30)
    if not start.success:
        u = np.append(start.x, lam_start)[None]
        return Branch(u, np.zeros_like(u), START_FAILED,
                      f"no solution at the start {lam_start:.6g}: {start.message}")  # fmt: skip
    u = np.append(start.x, lam_start)
    _, jacobian = fun(u, True)
    seed = np.zeros(len(u))
    seed[-1] = direction
    tangent = _tangent(jacobian, seed)
    if kernel_data is not None:
        points, tangents, code, _ = _follow(kernel_data, u, tangent, float(lam_stop),
                                            direction, step, max_step, min_step,
                                            int(max_points), tol, int(max_iter))  # fmt: skip
        status, u = (COMPLETED, MIN_STEP, MAX_POINTS)[code], points[-1]
        if status == COMPLETED:
            message = f"completed: {len(points)} points to {u[-1]:.6g}"
        elif status == MIN_STEP:
            message = (
                f"the corrector did not converge with the step at its minimum {min_step:g} "
                f"at parameter {u[-1]:.6g}: the curve could not be followed further"
            )
        else:
            message = (
                f"stopped after {max_points} points at parameter {u[-1]:.6g} before reaching "
                f"{lam_stop:.6g}"
            )
        return Branch(points, tangents, status, message)
    points, tangents = [u], [tangent]
    h = step
    status = MAX_POINTS
    while len(points) < max_points:
        corrected, iterations, jacobian = _correct(fun, u + h * tangent, tangent, tol, max_iter)
        if corrected is None:
            h /= 2
            if h < min_step:
                status = MIN_STEP
                message = (
                    f"the corrector did not converge with the step at its minimum {min_step:g} "
                    f"at parameter {u[-1]:.6g}: the curve could not be followed further"
                )
                break
            continue
        u, tangent = corrected, _tangent(jacobian, tangent)
        points.append(u)
        tangents.append(tangent)
        h = min(max_step, h * (2.0 if iterations <= 2 else 1.3 if iterations <= 4 else 0.6))
        if direction * (u[-1] - lam_stop) > 0:
            status, message = COMPLETED, f"completed: {len(points)} points to {u[-1]:.6g}"
            break
    if status == MAX_POINTS:
        message = (
            f"stopped after {max_points} points at parameter {u[-1]:.6g} before reaching "
            f"{lam_stop:.6g}"
        )
    return Branch(np.array(points), np.array(tangents), status, message)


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


@numba.njit(cache=True, error_model="numpy")
def _compiled_tangent(jacobian, previous, bordered, rhs):
    bordered[:-1] = jacobian
    bordered[-1] = previous
    rhs[:] = 0.0
    rhs[-1] = 1.0
    v = np.linalg.solve(bordered, rhs)
    return v / np.linalg.norm(v)


@numba.njit(cache=True, error_model="numpy")
def _compiled_correct(data, predicted, tangent, tol, max_iter, R, J, A, b):
    # :func:`_correct`, compiled: (u or None as a flag, iterations); J keeps the Jacobian
    # of the last iteration
    u = predicted.copy()
    A[-1] = tangent
    for iteration in range(1, max_iter + 1):
        kernels.rolling_arclength_residual(data, u, R, J)
        A[:-1] = J
        b[:-1] = -R
        b[-1] = -(tangent @ (u - predicted))
        try:
            step = np.linalg.solve(A, b)
        except Exception:  # singular
            return False, u, iteration
        if not np.all(np.isfinite(step)):
            return False, u, iteration
        u += step
        if np.max(np.abs(step)) < tol * max(1.0, np.max(np.abs(u))):
            return True, u, iteration
    return False, u, max_iter


@numba.njit(cache=True, error_model="numpy")
def _follow(data, u, tangent, lam_stop, direction, step, max_step, min_step, max_points, tol,
            max_iter):  # fmt: skip
    """The stepping loop of :func:`continuation`, compiled; returns the points, the
    tangents, the status (0 completed, 1 min_step, 2 max_points) and the last step."""
    n = u.size
    points, tangents = np.empty((max_points, n)), np.empty((max_points, n))
    points[0], tangents[0] = u, tangent
    count, h, code = 1, step, 2
    R, J = np.empty(n - 1), np.empty((n - 1, n))
    A, b, bordered, rhs = np.empty((n, n)), np.empty(n), np.empty((n, n)), np.empty(n)
    while count < max_points:
        converged, corrected, iterations = _compiled_correct(
            data, u + h * tangent, tangent, tol, max_iter, R, J, A, b
        )
        if not converged:
            h /= 2
            if h < min_step:
                code = 1
                break
            continue
        u, tangent = corrected, _compiled_tangent(J, tangent, bordered, rhs)
        points[count], tangents[count] = u, tangent
        count += 1
        h = min(max_step, h * (2.0 if iterations <= 2 else 1.3 if iterations <= 4 else 0.6))
        if direction * (u[-1] - lam_stop) > 0:
            code = 0
            break
    return points[:count].copy(), tangents[:count].copy(), code, h
