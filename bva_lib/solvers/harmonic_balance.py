"""Harmonic balance of a second-order system r(phase, q, q', q'') = 0, knowing nothing of the ball.

A periodic solution of period T = 2 pi / omega is written as truncated Fourier
series in the phase tau = omega t, for each coordinate j::

    q_j(tau) = c_j[0] + sum_k c_j[2k-1] cos(k tau) + c_j[2k] sin(k tau),   k = 1..H

The residual of the equations, evaluated at N equally spaced phases
(alternating frequency-time, AFT), is projected back onto the same harmonics
(Galerkin). :class:`HarmonicBalance` gives that projected residual R(z, omega),
its Jacobian dR/dz and its derivative dR/domega from the system's own partial
derivatives, and the generator of the variational equation for Floquet
stability. Newton's method (:mod:`~bva_lib.solvers.newton`) and continuation
(:mod:`~bva_lib.solvers.continuation`) then work on R; the NLvib toolbox
separates its residual from its path following the same way.
"""

import numpy as np

from .newton import newton

__all__ = ["HarmonicBalance"]


class HarmonicBalance:
    """Fourier-Galerkin discretisation of a periodically forced second-order system.

    Parameters
    ----------
    residual : callable
        ``residual(phase, q, qd, qdd)`` with ``phase`` (N,), ``q``, ``qd``, ``qdd``
        (n, N) (time derivatives, 1/s and 1/s^2) returns the residual (N, n); the
        forcing must be 2 pi-periodic in ``phase``.
    partials : callable
        ``partials(phase, q, qd, qdd)`` returns ``(dr/dq, dr/dqd, dr/dqdd)``, each
        (N, n, n).
    n_dof : int
        Number n of coordinates.
    harmonics : int
        Number H of harmonics kept (default 10).
    samples : int, optional
        Phases N of the AFT evaluation (default 4 H, at least 2 H + 1).
    scale : float
        The residual's scale: Newton stops when the largest projected residual is
        below ``tol * scale``.
    """

    def __init__(self, residual, partials, n_dof, harmonics=10, samples=None, scale=1.0):
        if int(harmonics) < 1:
            raise ValueError(f"harmonics must be an integer >= 1, got {harmonics!r}")
        self._residual, self._partials = residual, partials
        self.n_dof = int(n_dof)
        self.H = int(harmonics)
        self.nc = 2 * self.H + 1
        self.N = int(samples) if samples is not None else 4 * self.H
        if self.N < self.nc:
            raise ValueError(f"samples must be >= 2 harmonics + 1 = {self.nc}, got {self.N}")
        self.scale = float(scale)
        self.tau = 2 * np.pi * np.arange(self.N) / self.N
        self.E = self.basis(self.tau)
        self.P = np.linalg.pinv(self.E)  # Galerkin projection onto the harmonics
        k = np.arange(1, self.H + 1)
        d = np.zeros((self.nc, self.nc))
        d[2 * k, 2 * k - 1] = -k  # d/dtau cos(k tau) = -k sin(k tau)
        d[2 * k - 1, 2 * k] = k  # d/dtau sin(k tau) = k cos(k tau)
        self.D = d
        self._stack = np.stack([self.E, self.E @ d, self.E @ d @ d])

    @property
    def size(self):
        """Number of unknowns, n (2 H + 1)."""
        return self.n_dof * self.nc

    def basis(self, tau):
        """Values of 1, cos tau, sin tau, ..., cos H tau, sin H tau at phases ``tau``."""
        tau = np.asarray(tau, dtype=float)
        k = np.arange(1, self.H + 1)
        out = np.empty(tau.shape + (self.nc,))
        out[..., 0] = 1.0
        out[..., 1::2] = np.cos(np.multiply.outer(tau, k))
        out[..., 2::2] = np.sin(np.multiply.outer(tau, k))
        return out

    def coefficients(self, z):
        """The unknowns as an (n, 2 H + 1) array: one row of coefficients per coordinate."""
        return np.asarray(z, dtype=float).reshape(self.n_dof, self.nc)

    def signals(self, z, omega, tau=None):
        """q, q' and q'' (time derivatives) at phases ``tau`` (default the AFT phases).

        Returns
        -------
        q, qd, qdd : ndarray, shape (n, len(tau))
        """
        c = self.coefficients(z)
        if tau is None:
            E, ED, EDD = self._stack
        else:
            E = self.basis(tau)
            ED, EDD = E @ self.D, E @ self.D @ self.D
        return c @ E.T, omega * (c @ ED.T), omega**2 * (c @ EDD.T)

    def residual(self, z, omega, jacobian=False):
        """Projected residual R(z, omega); with ``jacobian``, also dR/dz and dR/domega.

        Returns
        -------
        R : ndarray, shape (n (2H+1),)
        J : ndarray, shape (n (2H+1), n (2H+1)), only with ``jacobian``
        dR : ndarray, shape (n (2H+1),), only with ``jacobian``
        """
        q, qd, qdd = self.signals(z, omega)
        r = self._residual(self.tau, q, qd, qdd)  # (N, n)
        R = (self.P @ r).T.reshape(-1)
        if not jacobian:
            return R
        dq, dqd, dqdd = self._partials(self.tau, q, qd, qdd)  # (N, n, n) each
        d = np.stack([dq, dqd, dqdd])  # (order, N, e, v)
        weights = d * np.array([1.0, omega, omega**2])[:, None, None, None]  # chain rule
        blocks = self.P @ np.einsum("knev,knc->evnc", weights, self._stack)
        J = blocks.transpose(0, 2, 1, 3).reshape(self.size, self.size)
        c = self.coefficients(z)
        first, second = c @ self._stack[1].T, c @ self._stack[2].T  # dq/dtau, d2q/dtau2
        rate = np.einsum("nev,vn->ne", dqd, first) + 2 * omega * np.einsum(
            "nev,vn->ne", dqdd, second
        )
        dR = (self.P @ rate).T.reshape(-1)
        return R, J, dR

    def solve(self, omega, z0, tol=1e-12, max_iter=30):
        """Newton's method on R(z, omega) = 0 at fixed ``omega`` from ``z0``.

        Converged when the largest projected residual is below ``tol * scale``.

        Returns
        -------
        NewtonResult
        """

        def fun(z, jacobian):
            if not jacobian:
                return self.residual(z, omega)
            R, J, _ = self.residual(z, omega, jacobian=True)
            return R, J

        return newton(fun, z0, tol=tol * self.scale, max_iter=max_iter)

    def continuation_residual(self, u, jacobian=False):
        """R and [dR/dz, dR/domega] at u = (z, omega), the form continuation takes."""
        if not jacobian:
            return self.residual(u[:-1], u[-1])
        R, J, dR = self.residual(u[:-1], u[-1], jacobian=True)
        return R, np.hstack([J, dR[:, None]])

    def variational_generator(self, z, omega):
        """The generator A(t) of the variational equation about the orbit ``z``.

        For y = (dq, dq'), dy/dt = A(t) y with
        A = [[0, I], [-M^-1 dr/dq, -M^-1 dr/dq']], M = dr/dq''.

        Returns
        -------
        callable
            ``generator(t)`` for times ``t`` (s), shape (k,), returns (k, 2n, 2n).
        """
        n = self.n_dof

        def generator(t):
            phase = omega * np.asarray(t, dtype=float)
            q, qd, qdd = self.signals(z, omega, phase)
            dq, dqd, dqdd = self._partials(phase, q, qd, qdd)
            blocks = -np.linalg.solve(dqdd, np.concatenate([dq, dqd], axis=-1))
            a = np.zeros((len(phase), 2 * n, 2 * n))
            a[:, :n, n:] = np.eye(n)
            a[:, n:, :] = blocks
            return a

        return generator
