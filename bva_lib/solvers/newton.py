"""Newton's method on a residual with its Jacobian, reporting how it ended.

The rolling ball's harmonic balance, whose residual Numba compiles
(:func:`bva_lib.system.kernels.rolling_balance`), is solved by the same steps in one
compiled loop (:func:`rolling_newton_batch`); :func:`newton_batch` is the second route a
test compares it with. Numba notices a change to this file but not to the kernels
compiled into the loop: :func:`bva_lib.solvers.dop853.forget_stale_compilations` removes
this module's cached code with the integrator's.
"""

import math
from dataclasses import dataclass

import numba
import numpy as np

from ..system import kernels
from .dop853 import forget_stale_compilations

__all__ = ["NewtonResult", "newton", "newton_batch", "rolling_newton_batch"]

forget_stale_compilations()  # before Numba loads this module's cached loop

CONVERGED, MAX_ITER, NOT_FINITE, SINGULAR = "converged", "max_iter", "not_finite", "singular"
_CODES = (CONVERGED, MAX_ITER, NOT_FINITE, SINGULAR)  # the statuses of the compiled loop


@dataclass(frozen=True)
class NewtonResult:
    """The end of a Newton iteration, from :func:`newton`.

    Attributes
    ----------
    x : ndarray
        The last iterate (the solution when ``success``).
    status : str
        ``"converged"``, ``"max_iter"`` (no convergence in ``max_iter`` steps),
        ``"not_finite"`` (an iterate overflowed) or ``"singular"`` (the Jacobian could
        not be solved).
    message : str
        A sentence on how it ended.
    iterations : int
        Jacobian evaluations used.
    residual : float
        Largest absolute residual at ``x``.
    """

    x: np.ndarray
    status: str
    message: str
    iterations: int
    residual: float

    @property
    def success(self):
        """True when the iteration converged."""
        return self.status == CONVERGED


def newton(fun, x0, *, tol, max_iter=30):
    """Solve fun(x) = 0 by Newton's method.

    Parameters
    ----------
    fun : callable
        ``fun(x, jacobian)`` returns the residual R(x) (1-D array), and with
        ``jacobian=True`` the pair ``(R, dR/dx)``.
    x0 : array_like
        Starting point.
    tol : float
        Converged when the largest absolute residual is below ``tol``.
    max_iter : int
        Most Newton steps.

    Returns
    -------
    NewtonResult
    """

    def batch(x, rows, jacobian):
        if not jacobian:
            return fun(x[0], False)[None]
        R, J = fun(x[0], True)
        return R[None], J[None]

    return newton_batch(batch, np.asarray(x0, dtype=float)[None], tol=tol, max_iter=max_iter)[0]


def newton_batch(fun, x0, *, tol, max_iter=30):
    """Solve many independent systems fun_b(x_b) = 0 together, each as :func:`newton` would.

    Every member takes exactly the steps :func:`newton` takes on it alone; the batch
    only shares the calls (one residual evaluation and one stacked linear solve per
    step for all members still iterating), which is what makes it fast.

    Parameters
    ----------
    fun : callable
        ``fun(x, rows, jacobian)`` with ``x`` (k, n) the iterates of the members
        ``rows`` (indices into the batch) returns their residuals (k, n), and with
        ``jacobian=True`` the pair ``(R, dR/dx)``, (k, n) and (k, n, n).
    x0 : array_like, shape (b, n)
        Starting points.
    tol : float
        A member has converged when its largest absolute residual is below ``tol``.
    max_iter : int
        Most Newton steps per member.

    Returns
    -------
    list of NewtonResult
        One per member, in order.
    """
    x = np.array(x0, dtype=float, copy=True)
    results = [None] * len(x)
    active = np.arange(len(x))
    for iteration in range(max_iter + 1):
        if not active.size:
            break
        value = fun(x[active], active, False)
        finite = np.all(np.isfinite(value), axis=1)
        residual = np.where(finite, np.max(np.abs(np.where(finite[:, None], value, 0)), axis=1),
                            np.inf)  # fmt: skip
        done = residual < tol
        for member, r in zip(active[done], residual[done], strict=True):
            results[member] = _result(x[member], CONVERGED, iteration, r, tol, max_iter)
        active, residual = active[~done], residual[~done]
        if iteration == max_iter or not active.size:
            break
        R, J = fun(x[active], active, True)
        steps, singular = _solve_each(J, R)
        for member, r in zip(active[singular], residual[singular], strict=True):
            results[member] = _result(x[member], SINGULAR, iteration, r, tol, max_iter)
        active, steps, residual = active[~singular], steps[~singular], residual[~singular]
        x[active] = x[active] - steps
        bad = ~np.all(np.isfinite(x[active]), axis=1)
        for member in active[bad]:
            results[member] = _result(x[member], NOT_FINITE, iteration + 1, np.inf, tol, max_iter)
        active, residual = active[~bad], residual[~bad]
    for member, r in zip(active, residual, strict=True):
        results[member] = _result(x[member], MAX_ITER, max_iter, r, tol, max_iter)
    return results


def _result(x, status, iterations, residual, tol, max_iter):
    """The :class:`NewtonResult` of a member that ended with ``status``."""
    messages = {
        CONVERGED: f"converged in {iterations} iterations",
        SINGULAR: "Newton's method: singular Jacobian",
        NOT_FINITE: "Newton's method: the iterate is not finite",
        MAX_ITER: (
            f"Newton's method did not converge in {max_iter} iterations "
            f"(residual {residual:.2e} > tolerance {tol:.2e})"
        ),  # fmt: skip
    }
    return NewtonResult(np.array(x, dtype=float), status, messages[status], int(iterations),
                        float(residual))  # fmt: skip


@numba.njit(cache=True, error_model="numpy")
def _rolling_newton(p, tau, E, ED, EDD, P, omega, x, tol, max_iter, codes, iterations,
                    residuals):  # fmt: skip
    # newton_batch's steps for each member, on the compiled balance; codes index _CODES
    n = x.shape[1]
    R, J, dR = np.empty((1, n)), np.empty((1, n, n)), np.empty((1, n))
    value, no_j, no_dr = np.empty((1, n)), np.empty((0, 0, 0)), np.empty((0, 0))
    for m in range(x.shape[0]):
        z, w = x[m : m + 1].copy(), omega[m : m + 1].copy()
        code, used, residual = 1, max_iter, math.inf
        for iteration in range(max_iter + 1):
            kernels._rolling_balance(p, tau, E, ED, EDD, P, z, w, False, value, no_j, no_dr)
            residual = np.max(np.abs(value[0])) if np.all(np.isfinite(value[0])) else math.inf
            if residual < tol:
                code, used = 0, iteration
                break
            if iteration == max_iter:
                break
            kernels._rolling_balance(p, tau, E, ED, EDD, P, z, w, True, R, J, dR)
            if not (np.all(np.isfinite(J[0])) and np.all(np.isfinite(R[0]))):
                # NumPy's solve returns a step that is not finite here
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
        x[m] = z[0]
        codes[m], iterations[m], residuals[m] = code, used, residual


def rolling_newton_batch(data, omega, x0, *, tol, max_iter=30):
    """:func:`newton_batch` on the rolling ball's compiled harmonic balance, compiled.

    Every member takes the steps :func:`newton_batch` takes on it, with the residual and
    Jacobian of :func:`bva_lib.system.kernels.rolling_balance`.

    Parameters
    ----------
    data : tuple
        ``(p, tau, E, ED, EDD, P)``: the arguments of
        :func:`~bva_lib.system.kernels.rolling_balance` (the parameter array, the AFT
        phases, the three bases and the projection).
    omega : array_like, shape (b,)
        The frequencies, rad/s.
    x0 : array_like, shape (b, n)
        Starting points.
    tol, max_iter
        As for :func:`newton_batch`.

    Returns
    -------
    list of NewtonResult
    """
    x = np.array(x0, dtype=float, copy=True, order="C").reshape(len(x0), -1)
    omega = np.ascontiguousarray(omega, dtype=float).reshape(-1)
    codes, iterations = np.empty(len(x), dtype=np.int64), np.empty(len(x), dtype=np.int64)
    residuals = np.empty(len(x))
    _rolling_newton(*data, omega, x, float(tol), int(max_iter), codes, iterations, residuals)
    return [_result(x[m], _CODES[codes[m]], iterations[m], residuals[m], tol, max_iter)
            for m in range(len(x))]  # fmt: skip


def _solve_each(J, R):
    """Solve the stacked systems J_k s_k = R_k; the singular ones are flagged, not solved."""
    singular = np.zeros(len(R), dtype=bool)
    try:
        return np.linalg.solve(J, R[..., None])[..., 0], singular
    except np.linalg.LinAlgError:
        steps = np.zeros_like(R)
        for k in range(len(R)):
            try:
                steps[k] = np.linalg.solve(J[k], R[k])
            except np.linalg.LinAlgError:
                singular[k] = True
        return steps, singular
