"""Periodic steady states computed directly: harmonic balance, continuation, Floquet stability.

A T-periodic solution (T = 2 pi / omega) is written as truncated Fourier series in
the phase tau = omega t,

    x(tau)   = c_x[0] + sum_k c_x[2k-1] cos(k tau) + c_x[2k] sin(k tau),   k = 1..H
    eta(tau) = the same with c_eta,

and the residuals of the equations of motion (4.13)-(4.14), evaluated at N
equally spaced phases (alternating frequency-time, AFT), are projected back onto
the same harmonics (Galerkin). Newton's method solves the projected equations;
pseudo-arclength continuation in omega follows the solution curve through folds,
so stable and unstable parts of the branch are both found. Stability comes from
the Floquet multipliers: the eigenvalues of the monodromy matrix of the
equations linearised about the orbit, computed with a fourth-order Magnus
integrator.
"""

import math
from dataclasses import dataclass

import numpy as np
from scipy.linalg import lu_factor, lu_solve

__all__ = [
    "HarmonicBalance",
    "PeriodicOrbit",
    "Branch",
    "continuation",
    "FrequencyResponse",
    "frequency_response",
]


@dataclass(frozen=True)
class PeriodicOrbit:
    """A periodic solution and what the book reads off it.

    Attributes
    ----------
    omega : float
        Forcing frequency, rad/s.
    coefficients : ndarray, shape (2, 2H+1)
        Fourier coefficients of x (m) and eta (rad).
    x_amplitude, eta_amplitude : float
        Half peak-to-peak of x (m) and eta (rad).
    eta_max : float
        Largest |eta| over the period, rad.
    mu_max : float
        Largest friction ratio needed for rolling (6.7); NaN if the orbit is invalid.
    normal_min : float
        Smallest normal reaction per ball weight.
    valid : bool
        The orbit stays inside the model's domain (|eta| < pi/2 and R_N > 0).
    multipliers : ndarray of complex, shape (4,)
        Floquet multipliers.
    stable : bool
        All multipliers inside the unit circle.
    residual : float
        Norm of the harmonic-balance residual at the solution, m/s^2.
    """

    omega: float
    coefficients: np.ndarray
    x_amplitude: float
    eta_amplitude: float
    eta_max: float
    mu_max: float
    normal_min: float
    valid: bool
    multipliers: np.ndarray
    stable: bool
    residual: float


class HarmonicBalance:
    """Harmonic-balance discretisation of the nonlinear model for one parameter set.

    Parameters
    ----------
    params : Params
    harmonics : int
        Number H of harmonics kept (default 10).
    samples : int
        Phases N of the AFT evaluation (default 4 H, at least 2 H + 1).
    fine : int
        Phases used to describe an orbit (extremes, friction, reaction).
    magnus_steps : int
        Steps of the fourth-order Magnus integrator for the monodromy matrix.
    """

    def __init__(self, params, harmonics=10, samples=None, fine=512, magnus_steps=64):
        if int(harmonics) < 1:
            raise ValueError(f"harmonics must be >= 1, got {harmonics!r}")
        self.params = params
        self.H = int(harmonics)
        self.nc = 2 * self.H + 1
        self.N = int(samples) if samples is not None else 4 * self.H
        if self.N < self.nc:
            raise ValueError(f"samples must be >= 2 harmonics + 1 = {self.nc}, got {self.N}")
        tau = 2 * np.pi * np.arange(self.N) / self.N
        self.E = self.basis(tau)
        self.P = np.linalg.pinv(self.E)  # Galerkin projection onto the harmonics
        k = np.arange(1, self.H + 1)
        d = np.zeros((self.nc, self.nc))
        d[2 * k, 2 * k - 1] = -k  # d/dtau cos(k tau) = -k sin(k tau)
        d[2 * k - 1, 2 * k] = k  # d/dtau sin(k tau) = k cos(k tau)
        self.D = d
        self.ED, self.EDD = self.E @ d, self.E @ d @ d
        self._stack = np.stack([self.E, self.ED, self.EDD])
        self.forcing = params.f0 * np.sin(tau)
        self.fine_tau = 2 * np.pi * np.arange(fine) / fine
        self.fine_E = self.basis(self.fine_tau)
        self.fine_ED, self.fine_EDD = self.fine_E @ d, self.fine_E @ d @ d
        self.magnus_steps = int(magnus_steps)
        h = 2 * np.pi / self.magnus_steps
        mid = h * (np.arange(self.magnus_steps) + 0.5)
        offset = h / (2 * np.sqrt(3))
        self._gauss = [self.basis(mid - offset), self.basis(mid + offset)]
        self._gauss_tau = [mid - offset, mid + offset]

    def basis(self, tau):
        """Values of 1, cos tau, sin tau, ..., cos H tau, sin H tau at phases ``tau``."""
        tau = np.asarray(tau, dtype=float)
        k = np.arange(1, self.H + 1)
        out = np.empty(tau.shape + (self.nc,))
        out[..., 0] = 1.0
        out[..., 1::2] = np.cos(np.multiply.outer(tau, k))
        out[..., 2::2] = np.sin(np.multiply.outer(tau, k))
        return out

    # -- the residual and its derivatives -------------------------------------------------
    def _signals(self, z, omega, E, ED, EDD):
        cx, ce = z[: self.nc], z[self.nc :]
        x, xd, xdd = E @ cx, omega * (ED @ cx), omega**2 * (EDD @ cx)
        e, ed, edd = E @ ce, omega * (ED @ ce), omega**2 * (EDD @ ce)
        return x, xd, xdd, e, ed, edd

    def residual(self, z, omega, jacobian=False):
        """Projected residual R(z, omega) of (4.13)-(4.14); optionally dR/dz and dR/domega."""
        p = self.params
        x, xd, xdd, e, ed, edd = self._signals(z, omega, self.E, self.ED, self.EDD)
        s, c = np.sin(e), np.cos(e)
        nr = p.nu * p.rbar
        r1 = (
            (1 + p.nu) * xdd
            - nr * c * edd
            + nr * s * ed**2
            + 2 * p.n_x * xd
            + p.omega0**2 * x
            - self.forcing
        )
        r2 = c * xdd - 1.4 * p.rbar * edd - 2 * p.n_eta * p.rbar * ed - p.g * s
        R = np.concatenate([self.P @ r1, self.P @ r2])
        if not jacobian:
            return R
        # partial derivatives of the two residuals with respect to the signals
        # (x, x', x'') and (eta, eta', eta''), shape (equation, variable, order, phase)
        w, w2 = omega, omega**2
        zero, one = np.zeros_like(x), np.ones_like(x)
        d = np.array(
            [
                [
                    [p.omega0**2 * one, 2 * p.n_x * one, (1 + p.nu) * one],
                    [nr * s * edd + nr * c * ed**2, 2 * nr * s * ed, -nr * c],
                ],
                [
                    [zero, zero, c],
                    [-s * xdd - p.g * c, -2 * p.n_eta * p.rbar * one, -1.4 * p.rbar * one],
                ],
            ]
        )
        weights = d * np.array([1.0, w, w2])[:, None]  # chain rule: x' = omega dx/dtau, ...
        blocks = self.P @ np.einsum("evkn,knc->evnc", weights, self._stack)
        J = blocks.transpose(0, 2, 1, 3).reshape(2 * self.nc, 2 * self.nc)
        cx, ce = z[: self.nc], z[self.nc :]
        derivatives = [(self.ED @ cx, self.EDD @ cx), (self.ED @ ce, self.EDD @ ce)]
        rate = sum(
            d[:, v, 1] * first + 2 * w * d[:, v, 2] * second
            for v, (first, second) in enumerate(derivatives)
        )
        dR = (self.P @ rate.T).T.reshape(-1)
        return R, J, dR

    # -- solving ----------------------------------------------------------------------------
    def linear_guess(self, omega):
        """Coefficients of the linearised steady state (a good start far from folds)."""
        from .linear import linear_response

        x_amp, eta_amp = linear_response(self.params, omega)
        z = np.zeros(2 * self.nc)
        # Im(A e^{i tau}) = Re(A) sin tau + Im(A) cos tau
        z[1], z[2] = x_amp.imag, x_amp.real
        z[self.nc + 1], z[self.nc + 2] = eta_amp.imag, eta_amp.real
        return z

    def solve(self, omega, z0, tol=1e-12, max_iter=30):
        """Newton's method at fixed ``omega`` from ``z0``.

        Converged when the largest projected residual is below ``tol`` times the
        force amplitude ``f0`` (m/s^2).

        Returns
        -------
        z : ndarray or None
            The coefficients, or None if Newton did not converge.
        iterations : int
            Jacobian evaluations used.
        """
        z = np.array(z0, dtype=float)
        limit = tol * max(self.params.f0, 1e-6)
        for iteration in range(max_iter + 1):
            if np.max(np.abs(self.residual(z, omega))) < limit:
                return z, iteration
            if iteration == max_iter:
                break
            R, J, _ = self.residual(z, omega, jacobian=True)
            z -= np.linalg.solve(J, R)
            if not np.all(np.isfinite(z)):
                break
        return None, max_iter

    # -- describing an orbit ------------------------------------------------------------------
    def orbit(self, z, omega):
        """Describe the orbit with coefficients ``z``: extremes, friction, reaction, stability."""
        from ..system.contact import normal_reaction, required_friction

        p = self.params
        x, xd, xdd, e, ed, edd = self._signals(z, omega, self.fine_E, self.fine_ED, self.fine_EDD)
        normal = normal_reaction(p, e, ed, xdd)
        eta_max = float(np.max(np.abs(e)))
        normal_min = _refined_min(normal)
        valid = bool(eta_max < np.pi / 2 and normal_min > 0)
        mu_max = -_refined_min(-required_friction(p, e, ed, edd)) if valid else math.nan
        multipliers = self.floquet(z, omega)
        residual = float(np.linalg.norm(self.residual(z, omega)))
        return PeriodicOrbit(
            omega=float(omega),
            coefficients=z.reshape(2, self.nc).copy(),
            x_amplitude=(-_refined_min(-x) - _refined_min(x)) / 2,
            eta_amplitude=(-_refined_min(-e) - _refined_min(e)) / 2,
            eta_max=eta_max,
            mu_max=float(mu_max),
            normal_min=normal_min,
            valid=valid,
            multipliers=multipliers,
            stable=bool(np.max(np.abs(multipliers)) < 1.0),
            residual=residual,
        )

    def floquet(self, z, omega):
        """Floquet multipliers of the orbit (fourth-order Magnus, ``magnus_steps`` steps)."""
        p = self.params
        generators = []
        for E_g in self._gauss:
            ED_g, EDD_g = E_g @ self.D, E_g @ self.D @ self.D
            x, xd, xdd, e, ed, edd = self._signals(z, omega, E_g, ED_g, EDD_g)
            s, c = np.sin(e), np.cos(e)
            nr = p.nu * p.rbar
            n = len(x)
            # residual r(q, q', q'') = 0; accelerations a = -(dr/dq'')^-1 dr/d(q, q')
            m = np.empty((n, 2, 2))
            m[:, 0, 0], m[:, 0, 1] = 1 + p.nu, -nr * c
            m[:, 1, 0], m[:, 1, 1] = c, -1.4 * p.rbar
            k = np.zeros((n, 2, 4))  # columns: x, x', eta, eta'
            k[:, 0, 0], k[:, 0, 1] = p.omega0**2, 2 * p.n_x
            k[:, 0, 2], k[:, 0, 3] = nr * s * edd + nr * c * ed**2, 2 * nr * s * ed
            k[:, 1, 2], k[:, 1, 3] = -s * xdd - p.g * c, -2 * p.n_eta * p.rbar
            da = -np.linalg.solve(m, k)
            a = np.zeros((n, 4, 4))
            a[:, 0, 1] = a[:, 2, 3] = 1.0
            a[:, 1, :], a[:, 3, :] = da[:, 0, :], da[:, 1, :]
            generators.append(a)
        h = 2 * np.pi / omega / self.magnus_steps  # time step, s
        a1, a2 = generators
        commutator = a2 @ a1 - a1 @ a2
        steps = _expm_small(h / 2 * (a1 + a2) + np.sqrt(3) * h**2 / 12 * commutator)
        while len(steps) > 1:  # ordered product, later steps on the left
            if len(steps) % 2:
                steps = np.concatenate([steps, np.eye(4)[None]])
            steps = steps[1::2] @ steps[0::2]
        return np.linalg.eigvals(steps[0])


def _expm_small(a, terms=12):
    """Matrix exponentials of a stack of small matrices (norm well below 1) by Taylor series."""
    norm = float(np.max(np.abs(a).sum(axis=-1)))
    squarings = max(0, math.ceil(math.log2(norm / 0.25))) if norm > 0.25 else 0
    a = a / 2**squarings
    result = np.broadcast_to(np.eye(a.shape[-1]), a.shape).copy()
    for k in range(terms, 0, -1):  # Horner: I + a/1 (I + a/2 (I + ...))
        result = np.eye(a.shape[-1]) + (a @ result) / k
    for _ in range(squarings):
        result = result @ result
    return result


def _refined_min(values):
    """Minimum of a smooth periodic sampled signal, refined by a parabola through three samples."""
    i = int(np.argmin(values))
    n = len(values)
    a, b, c = values[(i - 1) % n], values[i], values[(i + 1) % n]
    curvature = a - 2 * b + c
    if curvature <= 0:
        return float(b)
    return float(b - (a - c) ** 2 / (8 * curvature))


@dataclass(frozen=True)
class Branch:
    """A solution curve from :func:`continuation`.

    Attributes
    ----------
    omega : ndarray
        Frequencies along the curve, rad/s (not monotonic where it folds).
    z : ndarray, shape (n, 2 (2H+1))
        Fourier coefficients along the curve.
    tangents : ndarray, shape (n, 2 (2H+1) + 1)
        Unit tangents of the curve in (z, omega).
    x_amplitude : ndarray
        Half peak-to-peak carrier displacement along the curve, m.
    stable : ndarray of bool
        Floquet stability along the curve.
    folds : ndarray
        Frequencies of the fold (turning) points, rad/s.
    """

    omega: np.ndarray
    z: np.ndarray
    tangents: np.ndarray
    x_amplitude: np.ndarray
    stable: np.ndarray
    folds: np.ndarray


def continuation(hb, omega_start, omega_stop, *, step=0.01, max_step=0.2, min_step=1e-5,
                 max_points=5000, describe=True):  # fmt: skip
    """Pseudo-arclength continuation of periodic orbits in omega.

    Parameters
    ----------
    hb : HarmonicBalance
    omega_start, omega_stop : float
        The curve is followed from ``omega_start`` (started from the linear
        solution there) until omega passes ``omega_stop``, rad/s.
    step, max_step, min_step : float
        Initial, largest and smallest arclength steps (in the scaled variables).
    max_points : int
        Stop after this many points.
    describe : bool
        Compute amplitudes and stability at every point (slower).

    Returns
    -------
    Branch
    """
    direction = 1.0 if omega_stop > omega_start else -1.0
    z, _ = hb.solve(omega_start, hb.linear_guess(omega_start))
    if z is None:
        raise RuntimeError(f"no periodic solution found at omega = {omega_start}")
    u = np.append(z, omega_start)
    _, J, dR = hb.residual(z, omega_start, jacobian=True)
    start = np.zeros(len(u))
    start[-1] = direction
    tangent = _tangent(np.hstack([J, dR[:, None]]), start)
    points, tangents = [u], [tangent]
    h = step
    while len(points) < max_points:
        corrected, iterations, jacobian = _correct(hb, u + h * tangent, tangent)
        if corrected is None:
            h /= 2
            if h < min_step:
                break
            continue
        u, tangent = corrected, _tangent(jacobian, tangent)
        points.append(u)
        tangents.append(tangent)
        h = min(max_step, h * (2.0 if iterations <= 2 else 1.3 if iterations <= 4 else 0.6))
        if direction * (u[-1] - omega_stop) > 0:
            break
    u_all = np.array(points)
    omegas = u_all[:, -1]
    turning = np.flatnonzero(np.diff(np.sign(np.diff(omegas))) != 0) + 1
    amplitudes = np.full(len(u_all), np.nan)
    stable = np.zeros(len(u_all), dtype=bool)
    if describe:
        for i, point in enumerate(u_all):
            orbit = hb.orbit(point[:-1], point[-1])
            amplitudes[i], stable[i] = orbit.x_amplitude, orbit.stable
    return Branch(omegas, u_all[:, :-1], np.array(tangents), amplitudes, stable, omegas[turning])


def _tangent(jacobian, previous):
    """Unit tangent of the solution curve, oriented like ``previous``.

    Solves the bordered system [dR/dz dR/domega; previous^T] v = (0, ..., 0, 1), with
    ``jacobian`` = [dR/dz dR/domega] at the point.
    """
    A = np.vstack([jacobian, previous[None, :]])
    rhs = np.zeros(len(previous))
    rhs[-1] = 1.0
    v = np.linalg.solve(A, rhs)
    return v / np.linalg.norm(v)


def _correct(hb, predicted, tangent, tol=1e-9, max_iter=10):
    """Newton's method on R(z, omega) = 0 and tangent . (u - predicted) = 0.

    Returns the solution (or None), the iterations and the Jacobian [dR/dz, dR/domega]
    of the last iteration (reused for the next tangent).
    """
    u = predicted.copy()
    for iteration in range(1, max_iter + 1):
        R, J, dR = hb.residual(u[:-1], u[-1], jacobian=True)
        jacobian = np.hstack([J, dR[:, None]])
        A = np.vstack([jacobian, tangent[None, :]])
        b = np.append(-R, -tangent @ (u - predicted))
        step = lu_solve(lu_factor(A), b)
        u += step
        if np.max(np.abs(step)) < tol * max(1.0, np.max(np.abs(u))):
            return u, iteration, jacobian
    return None, max_iter, None


@dataclass(frozen=True)
class FrequencyResponse:
    """The periodic response the system settles into from rest, over frequency.

    Attributes
    ----------
    omega : ndarray
        Forcing frequencies, rad/s.
    x_amplitude, eta_amplitude : ndarray
        Half peak-to-peak carrier displacement (m) and ball angle (rad).
    mu_max : ndarray
        Largest friction ratio needed for rolling; NaN where ``valid`` is False.
    normal_min : ndarray
        Smallest normal reaction per ball weight.
    stable : ndarray of bool
        The selected periodic orbit is stable (Floquet).
    valid : ndarray of bool
        The motion stays inside the model's domain (|eta| < pi/2, R_N > 0),
        including the transient from rest where the orbit comes close to a limit.
    coexisting : ndarray of bool
        Other periodic solutions exist at this frequency on the computed branch.
    orbits : list of list of PeriodicOrbit
        Every periodic solution found at each frequency (stable and unstable).
    branch : Branch
        The continuation curve the solutions were taken from.
    """

    omega: np.ndarray
    x_amplitude: np.ndarray
    eta_amplitude: np.ndarray
    mu_max: np.ndarray
    normal_min: np.ndarray
    stable: np.ndarray
    valid: np.ndarray
    coexisting: np.ndarray
    orbits: list
    branch: Branch


# Orbits this close to the model's limits are checked by integrating from rest,
# since the transient can overshoot them: normal reaction (m g) and angle (rad).
NORMAL_MARGIN, ETA_MARGIN = 0.5, 1.0


def _hermite_guess(branch, j, omega):
    """Cubic Hermite interpolation of z(omega) on the segment j, j+1 of the branch."""
    u0 = np.append(branch.z[j], branch.omega[j])
    u1 = np.append(branch.z[j + 1], branch.omega[j + 1])
    chord = np.linalg.norm(u1 - u0)
    t0, t1 = branch.tangents[j] * chord, branch.tangents[j + 1] * chord

    def weights(s):
        return (2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2)

    def omega_at(s):
        h00, h10, h01, h11 = weights(s)
        return h00 * u0[-1] + h10 * t0[-1] + h01 * u1[-1] + h11 * t1[-1]

    lo, hi = 0.0, 1.0  # bisection on the scalar omega(s) for the curve parameter s
    rising = u1[-1] > u0[-1]
    for _ in range(40):
        mid = (lo + hi) / 2
        if (omega_at(mid) > omega) == rising:
            hi = mid
        else:
            lo = mid
    h00, h10, h01, h11 = weights((lo + hi) / 2)
    return (h00 * u0 + h10 * t0 + h01 * u1 + h11 * t1)[:-1]


def _orbits_at(hb, branch, omega):
    """All solutions of the branch at ``omega``: Newton from each crossing segment."""
    w = branch.omega
    found = []
    for j in np.flatnonzero((w[:-1] - omega) * (w[1:] - omega) <= 0):
        z, _ = hb.solve(omega, _hermite_guess(branch, j, omega))
        if z is None:
            continue
        if any(np.max(np.abs(z - other)) < 1e-7 * max(1.0, np.max(np.abs(z))) for other in found):
            continue
        found.append(z)
    return [hb.orbit(z, omega) for z in found]


def frequency_response(params, omega, *, harmonics=10, check_from_rest=True, **steady_options):
    """Periodic response reached from rest at each frequency, by harmonic balance.

    The solution curve is followed by pseudo-arclength continuation from well
    below to well above the resonances (0.7 to 1.4 times omega0 and omega_abs, and
    the requested range), every solution on it is found at each requested frequency,
    and the stable one is taken. Where several stable solutions coexist, or where
    none is stable, or where the orbit comes close to the model's limits (normal
    reaction below 0.5 m g or |eta| above 1 rad), the choice is settled by
    integrating from rest (:func:`bva_lib.steady_state`), which is also how a
    transient that leaves the model's domain is caught.

    Parameters
    ----------
    params : Params
    omega : array_like
        Forcing frequencies, rad/s (> 0).
    harmonics : int
        Harmonics kept in the harmonic balance.
    check_from_rest : bool
        Settle ambiguous or marginal frequencies by integration from rest (default).
        Without it the stable orbit of largest amplitude is taken.
    **steady_options
        Passed to :func:`bva_lib.steady_state` for those checks (default
        ``max_periods=800``; a motion that has not settled by then, such as a
        quasi-periodic one, is reported with ``stable=False``).

    Returns
    -------
    FrequencyResponse
    """
    from .steady import steady_state

    steady_options = {"max_periods": 800} | steady_options
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    if omega.size == 0 or not np.all(np.isfinite(omega)) or np.any(omega <= 0):
        raise ValueError("omega must be a non-empty array of finite frequencies > 0 rad/s")
    hb = HarmonicBalance(params, harmonics=harmonics)
    # follow the curve from well below to well above the resonances, where the response is
    # small and unique, so every fold in between is passed
    resonances = (params.omega0, params.omega_abs)
    low = min(float(omega.min()) * 0.98, 0.7 * min(resonances))
    high = max(float(omega.max()) * 1.02, 1.4 * max(resonances))
    branch = continuation(hb, low, high, describe=False)
    columns = {k: np.full(omega.shape, np.nan) for k in ("x", "eta", "mu", "normal")}
    stable = np.zeros(omega.shape, dtype=bool)
    valid = np.zeros(omega.shape, dtype=bool)
    coexisting = np.zeros(omega.shape, dtype=bool)
    all_orbits = []
    for i, w in enumerate(omega):
        orbits = _orbits_at(hb, branch, w)
        all_orbits.append(orbits)
        coexisting[i] = len(orbits) > 1
        candidates = [o for o in orbits if o.stable]
        chosen = candidates[0] if len(candidates) == 1 else None
        marginal = chosen is not None and (
            chosen.normal_min < NORMAL_MARGIN or chosen.eta_max > ETA_MARGIN
        )
        if check_from_rest and (chosen is None or marginal):
            reached = steady_state(params, w, **steady_options)
            if not reached.valid:
                stable[i] = True
                continue  # left the domain on the way: no numbers
            if orbits:
                chosen = min(orbits, key=lambda o: abs(o.x_amplitude - reached.x_amplitude))
                if abs(chosen.x_amplitude - reached.x_amplitude) > 1e-4 * reached.x_amplitude:
                    chosen = None  # reached a state off the branch: report the integration
            if chosen is None:
                columns["x"][i], columns["eta"][i] = reached.x_amplitude, reached.eta_amplitude
                columns["mu"][i], columns["normal"][i] = reached.mu_max, reached.normal_min
                stable[i], valid[i] = reached.converged, True
                continue
        elif chosen is None:
            pool = candidates or orbits
            if not pool:
                continue
            chosen = max(pool, key=lambda o: o.x_amplitude)
        columns["x"][i], columns["eta"][i] = chosen.x_amplitude, chosen.eta_amplitude
        columns["mu"][i], columns["normal"][i] = chosen.mu_max, chosen.normal_min
        stable[i], valid[i] = chosen.stable, chosen.valid
    return FrequencyResponse(
        omega, columns["x"], columns["eta"], columns["mu"], columns["normal"],
        stable, valid, coexisting, all_orbits, branch,
    )  # fmt: skip
