"""Newton's method on a residual with its Jacobian, reporting how it ended."""

from dataclasses import dataclass

import numpy as np

__all__ = ["NewtonResult", "newton"]

CONVERGED, MAX_ITER, NOT_FINITE, SINGULAR = "converged", "max_iter", "not_finite", "singular"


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
    x = np.array(x0, dtype=float)
    residual = np.inf
    for iteration in range(max_iter + 1):
        value = fun(x, False)
        residual = float(np.max(np.abs(value))) if np.all(np.isfinite(value)) else np.inf
        if residual < tol:
            return NewtonResult(x, CONVERGED, f"converged in {iteration} iterations", iteration,
                                residual)  # fmt: skip
        if iteration == max_iter:
            break
        R, J = fun(x, True)
        try:
            x = x - np.linalg.solve(J, R)
        except np.linalg.LinAlgError:
            return NewtonResult(x, SINGULAR, "Newton's method: singular Jacobian", iteration,
                                residual)  # fmt: skip
        if not np.all(np.isfinite(x)):
            return NewtonResult(x, NOT_FINITE, "Newton's method: the iterate is not finite",
                                iteration + 1, np.inf)  # fmt: skip
    return NewtonResult(
        x, MAX_ITER,
        f"Newton's method did not converge in {max_iter} iterations "
        f"(residual {residual:.2e} > tolerance {tol:.2e})",
        max_iter, residual,
    )  # fmt: skip
