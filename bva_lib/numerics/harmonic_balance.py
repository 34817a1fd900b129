"""Harmonic balance of a second-order system r(phase, q, q', q'') = 0, knowing nothing of the ball.

A periodic solution of period T = 2 pi / omega is written as truncated Fourier
series in the phase tau = omega t, for each coordinate j::

    q_j(tau) = c_j[0] + sum_k c_j[2k-1] cos(k tau) + c_j[2k] sin(k tau),   k = 1..H

The residual of the equations, evaluated at N equally spaced phases
(alternating frequency-time, AFT), is projected back onto the same harmonics
(Galerkin). :class:`HarmonicBalance` gives that projected residual R(z, omega),
its Jacobian dR/dz and its derivative dR/domega from the system's own partial
derivatives, and the generator of the variational equation for Floquet
stability. Newton's method (:mod:`~bva_lib.numerics.newton`) and continuation
(:mod:`~bva_lib.numerics.continuation`) then work on R; the NLvib toolbox
separates its residual from its path following the same way.

The signals at phases of their own for each orbit (the Floquet generators', the
descriptions') are summed by a compiled loop (:func:`fourier_signals`); the basis
matrices of :meth:`HarmonicBalance.basis` are the second route a test compares it with.
"""

import functools
import math

import numba
import numpy as np

from .newton import newton_batch

__all__ = ["HarmonicBalance", "fourier_basis", "fourier_signals"]


@numba.njit(cache=True, error_model="numpy")
def _fourier_signals(c, omega, phase, q, qd, qdd):
    # phase (b, k), or (1, k) for phases common to every orbit (their table made once)
    n_orbits, n_dof, nc = c.shape
    harmonics, n_phases = (nc - 1) // 2, phase.shape[1]
    rows = max(harmonics, 1) + 1  # row 1 holds cos tau and sin tau, even with no harmonic
    cos_j, sin_j = np.empty((rows, n_phases)), np.empty((rows, n_phases))
    for b in range(n_orbits):
        if b < phase.shape[0]:
            for k in range(n_phases):
                cos_j[1, k], sin_j[1, k] = math.cos(phase[b, k]), math.sin(phase[b, k])
            for j in range(2, harmonics + 1):  # cos j tau, sin j tau by angle addition
                for k in range(n_phases):
                    cos_j[j, k] = cos_j[j - 1, k] * cos_j[1, k] - sin_j[j - 1, k] * sin_j[1, k]
                    sin_j[j, k] = sin_j[j - 1, k] * cos_j[1, k] + cos_j[j - 1, k] * sin_j[1, k]
        w = omega[b]
        for v in range(n_dof):
            value, rate, acceleration = q[v, b], qd[v, b], qdd[v, b]
            value[:], rate[:], acceleration[:] = c[b, v, 0], 0.0, 0.0
            for j in range(1, harmonics + 1):  # the terms of each phase in ascending j
                a, s = c[b, v, 2 * j - 1], c[b, v, 2 * j]
                w_j, w_jj = w * j, w * w * j * j
                for k in range(n_phases):
                    value[k] += a * cos_j[j, k] + s * sin_j[j, k]
                    rate[k] += w_j * (s * cos_j[j, k] - a * sin_j[j, k])
                    acceleration[k] -= w_jj * (a * cos_j[j, k] + s * sin_j[j, k])


def fourier_signals(c, omega, phase):
    """Truncated Fourier series and their time derivatives at phases of each orbit, compiled.

    Parameters
    ----------
    c : ndarray, shape (b, n, 2 H + 1)
        Coefficients, ordered 1, cos tau, sin tau, ..., cos H tau, sin H tau.
    omega : ndarray, shape (b,)
        Frequencies, rad/s (d/dt = omega d/dtau).
    phase : ndarray, shape (b, k) or (k,)
        Phases tau of each orbit, or the same phases for every orbit, rad.

    Returns
    -------
    q, qd, qdd : ndarray, shape (n, b, k)
    """
    c = np.ascontiguousarray(c, dtype=float)
    omega = np.ascontiguousarray(np.broadcast_to(omega, (c.shape[0],)), dtype=float)
    if np.ndim(phase) == 1:  # common to every orbit
        phase = np.ascontiguousarray(phase, dtype=float)[None]
    else:
        phase = np.ascontiguousarray(
            np.broadcast_to(phase, (c.shape[0], np.shape(phase)[-1])), dtype=float
        )
    q, qd, qdd = (np.empty((c.shape[1], c.shape[0], phase.shape[1])) for _ in range(3))
    _fourier_signals(c, omega, phase, q, qd, qdd)
    return q, qd, qdd


def fourier_basis(tau, harmonics):
    """Values of 1, cos tau, sin tau, ..., cos H tau, sin H tau at phases ``tau``.

    Returns
    -------
    ndarray, shape ``tau.shape + (2 H + 1,)``
    """
    tau = np.asarray(tau, dtype=float)
    k = np.arange(1, harmonics + 1)
    out = np.empty(tau.shape + (2 * harmonics + 1,))
    out[..., 0] = 1.0
    out[..., 1::2] = np.cos(np.multiply.outer(tau, k))
    out[..., 2::2] = np.sin(np.multiply.outer(tau, k))
    return out


@functools.lru_cache(maxsize=16)
def _fourier_matrices(harmonics, samples):
    """The AFT phases, the basis E there, its Galerkin projection P, the phase derivative D
    of the coefficients and the stack (E, E D, E D D), for ``harmonics`` and ``samples``."""
    nc = 2 * harmonics + 1
    tau = 2 * np.pi * np.arange(samples) / samples
    k = np.arange(1, harmonics + 1)
    basis = fourier_basis(tau, harmonics)
    projection = np.linalg.pinv(basis)  # Galerkin projection onto the harmonics
    d = np.zeros((nc, nc))
    d[2 * k, 2 * k - 1] = -k  # d/dtau cos(k tau) = -k sin(k tau)
    d[2 * k - 1, 2 * k] = k  # d/dtau sin(k tau) = k cos(k tau)
    return tau, basis, projection, d, np.stack([basis, basis @ d, basis @ d @ d])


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
        # the same for every system with these harmonics and phases: computed once, copied
        matrices = _fourier_matrices(self.H, self.N)
        self.tau, self.E, self.P, self.D, self._stack = (m.copy() for m in matrices)

    @property
    def size(self):
        """Number of unknowns, n (2 H + 1)."""
        return self.n_dof * self.nc

    def basis(self, tau):
        """Values of 1, cos tau, sin tau, ..., cos H tau, sin H tau at phases ``tau``."""
        return fourier_basis(tau, self.H)

    def coefficients(self, z):
        """The unknowns as an (n, 2 H + 1) array: one row of coefficients per coordinate.

        A stack of unknowns (..., n (2H+1)) gives (..., n, 2 H + 1).
        """
        z = np.asarray(z, dtype=float)
        return z.reshape(z.shape[:-1] + (self.n_dof, self.nc))

    def signals(self, z, omega, tau=None):
        """q, q' and q'' (time derivatives) at phases ``tau`` (default the AFT phases).

        Returns
        -------
        q, qd, qdd : ndarray, shape (n, len(tau))
        """
        phases = None if tau is None else np.asarray(tau, dtype=float)[None]
        q, qd, qdd = self.signals_batch(np.asarray(z)[None], [omega], phases)
        return q[:, 0], qd[:, 0], qdd[:, 0]

    def signals_batch(self, z, omega, tau=None):
        """:meth:`signals` of a stack of orbits: ``z`` (b, n (2H+1)), ``omega`` (b,).

        ``tau`` is None (the AFT phases), one set of phases (k,) for all, or (b, k).

        Returns
        -------
        q, qd, qdd : ndarray, shape (n, b, k)
        """
        c = self.coefficients(z)  # (b, n, nc)
        omega = np.asarray(omega, dtype=float)[None, :, None]
        if tau is None:
            stack = self._stack[:, None]  # (3, 1, N, nc): the same phases for every orbit
        else:
            E = self.basis(tau)
            stack = np.stack([E, E @ self.D, E @ self.D @ self.D])
            stack = stack[:, None] if stack.ndim == 3 else stack
        if stack.shape[1] == 1:  # shared phases
            q, first, second = (np.einsum("bvc,kc->vbk", c, basis[0]) for basis in stack)
        else:
            q, first, second = (np.einsum("bvc,bkc->vbk", c, basis) for basis in stack)
        return q, omega * first, omega**2 * second

    def residual(self, z, omega, jacobian=False):
        """Projected residual R(z, omega); with ``jacobian``, also dR/dz and dR/domega.

        Returns
        -------
        R : ndarray, shape (n (2H+1),)
        J : ndarray, shape (n (2H+1), n (2H+1)), only with ``jacobian``
        dR : ndarray, shape (n (2H+1),), only with ``jacobian``
        """
        out = self.residual_batch(np.asarray(z, dtype=float)[None], [omega], jacobian)
        return out[0] if not jacobian else tuple(part[0] for part in out)

    def residual_batch(self, z, omega, jacobian=False):
        """:meth:`residual` of a stack of unknowns ``z`` (b, n (2H+1)) at ``omega`` (b,).

        Returns
        -------
        R : ndarray, shape (b, n (2H+1))
        J : ndarray, shape (b, n (2H+1), n (2H+1)), only with ``jacobian``
        dR : ndarray, shape (b, n (2H+1)), only with ``jacobian``
        """
        omega = np.asarray(omega, dtype=float)
        b = len(omega)
        q, qd, qdd = self.signals_batch(z, omega)  # (n, b, N)
        r = self._residual(self.tau, q, qd, qdd)  # (b, N, n)
        R = (self.P @ r).transpose(0, 2, 1).reshape(b, -1)
        if not jacobian:
            return R
        dq, dqd, dqdd = self._partials(self.tau, q, qd, qdd)  # (b, N, n, n) each
        chain = np.stack([np.ones_like(omega), omega, omega**2])  # (3, b): d/dz of q, q', q''
        weights = np.stack([dq, dqd, dqdd]) * chain[:, :, None, None, None]
        inner = np.einsum("kbnev,knc->bevnc", weights, self._stack, optimize=False)
        J = (self.P @ inner).transpose(0, 1, 3, 2, 4).reshape(b, self.size, self.size)
        c = self.coefficients(z)
        first = np.einsum("bvc,nc->bvn", c, self._stack[1])  # dq/dtau
        second = np.einsum("bvc,nc->bvn", c, self._stack[2])  # d2q/dtau2
        rate = np.einsum("bnev,bvn->bne", dqd, first) + 2 * omega[:, None, None] * np.einsum(
            "bnev,bvn->bne", dqdd, second
        )
        dR = (self.P @ rate).transpose(0, 2, 1).reshape(b, -1)
        return R, J, dR

    def solve(self, omega, z0, tol=1e-12, max_iter=30):
        """Newton's method on R(z, omega) = 0 at fixed ``omega`` from ``z0``.

        Converged when the largest projected residual is below ``tol * scale``.

        Returns
        -------
        NewtonResult
        """
        return self.solve_batch([omega], np.asarray(z0, dtype=float)[None], tol, max_iter)[0]

    def solve_batch(self, omega, z0, tol=1e-12, max_iter=30):
        """:meth:`solve` at each frequency of ``omega`` (b,) from the rows of ``z0`` (b, n).

        Each is solved exactly as :meth:`solve` would alone; the batch shares the calls
        (:func:`~bva_lib.numerics.newton.newton_batch`).

        Returns
        -------
        list of NewtonResult
        """
        omega = np.asarray(omega, dtype=float)

        def fun(z, rows, jacobian):
            if not jacobian:
                return self.residual_batch(z, omega[rows])
            R, J, _ = self.residual_batch(z, omega[rows], jacobian=True)
            return R, J

        return newton_batch(fun, z0, tol=tol * self.scale, max_iter=max_iter)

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
        batch = self.variational_generator_batch(np.asarray(z)[None], [omega])
        return lambda t: batch(np.asarray(t, dtype=float)[None])[0]

    def variational_generator_batch(self, z, omega):
        """:meth:`variational_generator` of a stack of orbits ``z`` (b, n), ``omega`` (b,).

        Returns
        -------
        callable
            ``generator(t)`` for times ``t`` (s), shape (b, k), returns (b, k, 2n, 2n).
        """
        n = self.n_dof
        omega = np.asarray(omega, dtype=float)

        def generator(t):
            phase = omega[:, None] * np.asarray(t, dtype=float)
            q, qd, qdd = self.signals_batch(z, omega, phase)
            dq, dqd, dqdd = self._partials(phase, q, qd, qdd)
            blocks = -np.linalg.solve(dqdd, np.concatenate([dq, dqd], axis=-1))
            a = np.zeros(phase.shape + (2 * n, 2 * n))
            a[..., :n, n:] = np.eye(n)
            a[..., n:, :] = blocks
            return a

        return generator
