"""Newton's method and continuation compiled for the ball's harmonic balance.

The steps of :func:`bva_lib.numerics.newton.newton_batch` and of
:func:`bva_lib.numerics.continuation.continuation`, each run in one loop that Numba
compiles together with the ball's projected residual and Jacobian
(:func:`bva_lib.compiled.kernels.rolling_balance`,
:func:`~bva_lib.compiled.kernels.rolling_arclength_residual`), instead of one Python call
per iteration. The two generic solvers are the second route the tests compare these
with: the same iterations, statuses and messages (they share
:func:`~bva_lib.numerics.newton.result`, :func:`~bva_lib.numerics.continuation.start` and
:func:`~bva_lib.numerics.continuation.stop_message`), the same values to rounding.

Numba notices a change of this file but not of the kernels compiled into its loops:
:func:`bva_lib.compiled.numba_cache.forget_stale` removes their cached code when the
kernels' source changed.
"""

import math

import numba
import numpy as np

from ..numerics.continuation import MAX_POINTS, MIN_STEP, Branch, start, stop_message
from ..numerics.newton import MAX_ITER, NOT_FINITE, SINGULAR, result
from ..system.outcome import OK
from . import kernels
from .numba_cache import forget_stale

__all__ = ["newton_batch", "continuation"]

_CODES = (OK, MAX_ITER, NOT_FINITE, SINGULAR)  # the statuses of the compiled Newton


@numba.njit(cache=True, error_model="numpy")
def _newton(p, tau, E, ED, EDD, P, omega, x, tol, max_iter, codes, iterations, residuals):
    # newton_batch's steps for each member; codes index _CODES
    n = x.shape[1]
    R, J, dR = np.empty((1, n)), np.empty((1, n, n)), np.empty((1, n))
    value, no_j, no_dr = np.empty((1, n)), np.empty((0, 0, 0)), np.empty((0, 0))
    for m in range(x.shape[0]):
        z, w = x[m : m + 1].copy(), omega[m : m + 1].copy()
        code, used, residual = 1, max_iter, math.inf
        small_step = False
        for iteration in range(max_iter + 1):
            # the residual alone where convergence is likely (after a small step), else
            # with the Jacobian, whose call gives the same residual
            with_jacobian = not small_step and iteration < max_iter
            if with_jacobian:
                kernels._rolling_balance(p, tau, E, ED, EDD, P, z, w, True, R, J, dR)
                value[0] = R[0]
            else:
                kernels._rolling_balance(p, tau, E, ED, EDD, P, z, w, False, value, no_j, no_dr)
            residual = np.max(np.abs(value[0])) if np.all(np.isfinite(value[0])) else math.inf
            if residual < tol:
                code, used = 0, iteration
                break
            if iteration == max_iter:
                break
            if not with_jacobian:
                kernels._rolling_balance(p, tau, E, ED, EDD, P, z, w, True, R, J, dR)
            if not (np.all(np.isfinite(J[0])) and np.all(np.isfinite(R[0]))):
                # NumPy's solve gives a step that is not finite from a NaN (Numba's
                # refuses): the iterate is not finite
                z[0] = math.nan
                code, used, residual = 2, iteration + 1, math.inf
                break
            try:
                step = np.linalg.solve(J[0], R[0])
            except Exception:  # singular
                code, used = 3, iteration
                break
            z[0] -= step
            if not np.all(np.isfinite(z[0])):
                code, used, residual = 2, iteration + 1, math.inf
                break
            small_step = np.max(np.abs(step)) < 1e-6 * max(1.0, np.max(np.abs(z[0])))
        x[m] = z[0]
        codes[m], iterations[m], residuals[m] = code, used, residual


def newton_batch(data, omega, x0, *, tol, max_iter=30):
    """:func:`bva_lib.numerics.newton.newton_batch` on the ball's harmonic balance, compiled.

    Parameters
    ----------
    data : tuple
        ``(p, tau, E, ED, EDD, P)``: the arguments of
        :func:`~bva_lib.compiled.kernels.rolling_balance` (the parameter array, the AFT
        phases, the three bases and the projection).
    omega : array_like, shape (b,)
        The frequencies, rad/s, one per member.
    x0 : array_like, shape (b, n)
        Starting points.
    tol, max_iter
        As for :func:`~bva_lib.numerics.newton.newton_batch`.

    Returns
    -------
    list of NewtonResult
    """
    x = np.array(x0, dtype=float, copy=True, order="C")
    if not len(x):
        return []
    x = x.reshape(len(x), -1)
    omega = np.ascontiguousarray(omega, dtype=float).reshape(-1)
    if omega.shape != (len(x),):
        raise ValueError(f"omega must give one frequency per start ({len(x)}), got {omega.size}")
    codes, iterations = np.empty(len(x), dtype=np.int64), np.empty(len(x), dtype=np.int64)
    residuals = np.empty(len(x))
    _newton(*data, omega, x, float(tol), int(max_iter), codes, iterations, residuals)
    return [
        result(x[m], _CODES[codes[m]], iterations[m], residuals[m], tol, max_iter)
        for m in range(len(x))
    ]


@numba.njit(cache=True, error_model="numpy")
def _tangent(jacobian, previous, bordered, rhs):
    # continuation._tangent
    bordered[:-1] = jacobian
    bordered[-1] = previous
    rhs[:] = 0.0
    rhs[-1] = 1.0
    v = np.linalg.solve(bordered, rhs)
    return v / np.linalg.norm(v)


@numba.njit(cache=True, error_model="numpy")
def _correct(data, predicted, tangent, tol, max_iter, R, J, A, b):
    # continuation._correct: (converged, u, iterations); J keeps the Jacobian of the last
    # iteration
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
def _follow(
    data, u, tangent, lam_stop, direction, step, max_step, min_step, max_points, tol, max_iter
):
    # the stepping loop of continuation: points, tangents and the status (0 completed,
    # 1 min_step, 2 max_points)
    n = u.size
    points, tangents = np.empty((max_points, n)), np.empty((max_points, n))
    points[0], tangents[0] = u, tangent
    count, h, code = 1, step, 2
    R, J = np.empty(n - 1), np.empty((n - 1, n))
    A, b, bordered, rhs = np.empty((n, n)), np.empty(n), np.empty((n, n)), np.empty(n)
    while count < max_points:
        converged, corrected, iterations = _correct(
            data, u + h * tangent, tangent, tol, max_iter, R, J, A, b
        )
        if not converged:
            h /= 2
            if h < min_step:
                code = 1
                break
            continue
        u, tangent = corrected, _tangent(J, tangent, bordered, rhs)
        points[count], tangents[count] = u, tangent
        count += 1
        h = min(max_step, h * (2.0 if iterations <= 2 else 1.3 if iterations <= 4 else 0.6))
        if direction * (u[-1] - lam_stop) > 0:
            code = 0
            break
    return points[:count].copy(), tangents[:count].copy(), code


def continuation(
    fun,
    data,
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
    """:func:`bva_lib.numerics.continuation.continuation` of the ball's harmonic balance,
    its stepping loop compiled.

    Parameters
    ----------
    fun : callable
        The residual in the form continuation takes (for the starting solve).
    data : tuple
        The same residual for the compiled loop: the ``data`` of
        :func:`bva_lib.compiled.kernels.rolling_arclength_residual`.
    z0, lam_start, lam_stop, step, max_step, min_step, max_points, tol, max_iter, start_tol
        As for :func:`~bva_lib.numerics.continuation.continuation`.

    Returns
    -------
    Branch
    """
    started = start(fun, z0, lam_start, lam_stop, start_tol, max_points)
    if isinstance(started, Branch):
        return started
    u, tangent, direction = started
    points, tangents, code = _follow(
        data,
        u,
        tangent,
        float(lam_stop),
        float(direction),
        float(step),
        float(max_step),
        float(min_step),
        int(max_points),
        float(tol),
        int(max_iter),
    )
    status = (OK, MIN_STEP, MAX_POINTS)[code]
    message = stop_message(status, len(points), points[-1, -1], lam_stop, min_step, max_points)
    return Branch(points, tangents, status, message)


CACHED = (_newton, _tangent, _correct, _follow)
"""The functions compiled into Numba's on-disk cache."""

forget_stale(CACHED)  # before Numba loads them
