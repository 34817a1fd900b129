"""Newton's method on a residual with its Jacobian, reporting how it ended.

:mod:`bva_lib.compiled.ball_balance` runs the same steps compiled for the ball's harmonic
balance, and reports them through :func:`result`.
"""

from dataclasses import dataclass

import numpy as np

from ..system.outcome import OK, Outcome

__all__ = [
    "NewtonResult",
    "newton",
    "newton_batch",
    "result",
    "OK",
    "MAX_ITER",
    "NOT_FINITE",
    "SINGULAR",
]

MAX_ITER, NOT_FINITE, SINGULAR = "max_iter", "not_finite", "singular"


@dataclass(frozen=True)
class NewtonResult(Outcome):
    """The end of a Newton iteration, from :func:`newton`.

    Attributes
    ----------
    x : ndarray
        The last iterate (the solution when ``ok``).
    status : str
        ``"ok"``, ``"max_iter"`` (no convergence in ``max_iter`` steps),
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
    if not len(x):
        return []
    results = [None] * len(x)
    active = np.arange(len(x))
    for iteration in range(max_iter + 1):
        if not active.size:
            break
        value = fun(x[active], active, False)
        finite = np.all(np.isfinite(value), axis=1)
        residual = np.where(
            finite, np.max(np.abs(np.where(finite[:, None], value, 0)), axis=1), np.inf
        )
        done = residual < tol
        for member, r in zip(active[done], residual[done], strict=True):
            results[member] = result(x[member], OK, iteration, r, tol, max_iter)
        active, residual = active[~done], residual[~done]
        if iteration == max_iter or not active.size:
            break
        R, J = fun(x[active], active, True)
        steps, singular = _solve_each(J, R)
        for member, r in zip(active[singular], residual[singular], strict=True):
            results[member] = result(x[member], SINGULAR, iteration, r, tol, max_iter)
        active, steps, residual = active[~singular], steps[~singular], residual[~singular]
        x[active] = x[active] - steps
        bad = ~np.all(np.isfinite(x[active]), axis=1)
        for member in active[bad]:
            results[member] = result(x[member], NOT_FINITE, iteration + 1, np.inf, tol, max_iter)
        active, residual = active[~bad], residual[~bad]
    for member, r in zip(active, residual, strict=True):
        results[member] = result(x[member], MAX_ITER, max_iter, r, tol, max_iter)
    return results


def result(x, status, iterations, residual, tol, max_iter):
    """The :class:`NewtonResult` of a member that ended with ``status`` after ``iterations``
    Jacobian evaluations, its largest absolute residual ``residual`` (``tol`` and
    ``max_iter`` those of the iteration)."""
    if status == OK:
        message = f"converged in {iterations} iterations"
    elif status == MAX_ITER:
        message = (
            f"Newton's method did not converge in {max_iter} iterations "
            f"(residual {residual:.2e} > tolerance {tol:.2e})"
        )
    else:
        message = {
            SINGULAR: "Newton's method: singular Jacobian",
            NOT_FINITE: "Newton's method: the iterate is not finite",
        }[status]
    return NewtonResult(
        np.array(x, dtype=float), status, message, int(iterations), float(residual)
    )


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
