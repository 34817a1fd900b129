"""Periodic steady states of the ball absorber computed directly, and its frequency response.

The study layer over the generic solvers: :class:`BallHarmonicBalance` gives the
harmonic balance (:mod:`bva_lib.solvers.harmonic_balance`) the ball's residual
and partial derivatives from the one definition in :mod:`bva_lib.system.model`,
starts it from the linear response, and describes an orbit (amplitudes, the
friction rolling needs, the normal reaction, Floquet stability by
:mod:`bva_lib.solvers.floquet`). :func:`branch` follows the periodic orbits in
omega by pseudo-arclength continuation (:mod:`bva_lib.solvers.continuation`),
and :func:`frequency_response` reads the response reached from rest off that
curve, frequency by frequency, saying why a frequency has no numbers: the ball
left the model's domain, or a solver failed.
"""

import dataclasses
import math
from dataclasses import dataclass
from types import SimpleNamespace

import numba
import numpy as np

from ..solvers import ball_balance
from ..solvers.continuation import continuation as follow
from ..solvers.floquet import floquet, floquet_batch
from ..solvers.harmonic_balance import HarmonicBalance, fourier_signals
from ..system import kernels, spatial, validation
from .linear import linear_response

__all__ = [
    "BallHarmonicBalance",
    "PeriodicOrbit",
    "ResponseBranch",
    "branch",
    "continuation",
    "FrequencyResponse",
    "frequency_response",
    "ResponseExtreme",
    "response_extreme",
    "PlaneBand",
    "out_of_plane_band",
    "OK",
    "EQUATOR",
    "DETACHED",
    "SOLVER_FAILED",
]

OK, EQUATOR, DETACHED, SOLVER_FAILED = "ok", "equator", "detached", "solver_failed"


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
        Largest ``|eta|`` over the period, rad.
    mu_max : float
        Largest friction ratio needed for rolling (6.7); NaN if the orbit is invalid.
    normal_min : float
        Smallest normal reaction per ball weight.
    valid : bool
        The orbit stays inside the model's domain (``|eta|`` < pi/2 and R_N > 0).
    multipliers : ndarray of complex, shape (4,)
        Floquet multipliers of the in-plane perturbations.
    stable : bool
        All in-plane multipliers inside the unit circle.
    residual : float
        Norm of the harmonic-balance residual at the solution, m/s^2.
    out_of_plane_multipliers : ndarray of complex, shape (2,) or (4,)
        Floquet multipliers of the perturbations out of the plane (psi, and y for a
        carrier that moves in y; :func:`bva_lib.system.spatial.out_of_plane_matrices`).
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
    out_of_plane_multipliers: np.ndarray = None

    @property
    def out_of_plane_multiplier(self):
        """The largest modulus of the out-of-plane Floquet multipliers (NaN if unknown)."""
        if self.out_of_plane_multipliers is None:
            return math.nan
        return float(np.max(np.abs(self.out_of_plane_multipliers)))

    @property
    def planar_stable(self):
        """True when the ball stays in its plane, every out-of-plane multiplier inside 1."""
        return bool(self.out_of_plane_multiplier < 1.0)


class BallHarmonicBalance(HarmonicBalance):
    """Harmonic balance of the rolling ball model for one parameter set.

    The residual and its partial derivatives are those of
    :func:`bva_lib.system.model.residual` and :func:`~bva_lib.system.model.residual_partials`
    with the forcing written in the phase tau = omega t, computed by their compiled kernel
    (:func:`bva_lib.system.kernels.rolling_residual`, a test checks that they agree).
    Everything done per orbit runs compiled, each piece checked against the generic NumPy
    route of :class:`~bva_lib.solvers.harmonic_balance.HarmonicBalance` by a test: the
    projected residual and Jacobian (:func:`~bva_lib.system.kernels.rolling_balance`),
    Newton's method and the continuation (:mod:`bva_lib.solvers.ball_balance`), the
    description of an orbit (:func:`~bva_lib.system.kernels.orbit_extremes`) and the
    Floquet generator and monodromy product (:func:`~bva_lib.system.kernels.rolling_generator`,
    :func:`~bva_lib.solvers.floquet.magnus_product`).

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
    out_of_plane : bool
        Describe orbits with their out-of-plane Floquet multipliers too.
    stability : bool
        Describe orbits with their in-plane Floquet multipliers (default). Without,
        ``multipliers`` is NaN and ``stable`` False: for refinements between orbits
        already known to be stable, where only amplitudes and forces are read, and for
        computing the multipliers later where they are needed (:meth:`with_stability`).
    """

    def __init__(self, params, harmonics=10, samples=None, fine=512, magnus_steps=64,
                 out_of_plane=True, stability=True):  # fmt: skip
        harmonics = validation.count("harmonics", harmonics, 1)
        self.params = params

        constants = kernels.parameters(params, 1.0)  # the force written in the phase

        def residual(phase, q, qd, qdd):
            return kernels.rolling_residual(constants, phase, q, qd, qdd)

        def partials(phase, q, qd, qdd):
            return kernels.rolling_residual(constants, phase, q, qd, qdd, partials=True)[1:]

        super().__init__(residual, partials, 2, harmonics, samples, scale=max(params.f0, 1e-6))
        self._constants = constants
        self._bases = tuple(np.ascontiguousarray(basis) for basis in self._stack)
        self._projection = np.ascontiguousarray(self.P)
        # the arguments of the compiled balance (kernels.rolling_balance)
        self._balance_data = (constants, self.tau, *self._bases, self._projection)
        self.fine_tau = 2 * np.pi * np.arange(fine) / fine
        self.magnus_steps = validation.count("magnus_steps", magnus_steps, 2)
        self.out_of_plane = bool(out_of_plane)
        self.stability = bool(stability)

    def residual_batch(self, z, omega, jacobian=False):
        """:meth:`~bva_lib.solvers.harmonic_balance.HarmonicBalance.residual_batch`, in one
        compiled call (:func:`bva_lib.system.kernels.rolling_balance`, the same quantities)."""
        z = np.asarray(z, dtype=float).reshape(-1, self.size)
        return kernels.rolling_balance(self._constants, self.tau, self._bases,
                                       self._projection, z, omega, jacobian)  # fmt: skip

    def solve_batch(self, omega, z0, tol=1e-12, max_iter=30):
        """:meth:`~bva_lib.solvers.harmonic_balance.HarmonicBalance.solve_batch` in one compiled
        loop (:func:`bva_lib.solvers.ball_balance.newton_batch`, the same steps)."""
        return ball_balance.newton_batch(self._balance_data, omega, np.asarray(z0, dtype=float),
                                         tol=tol * self.scale, max_iter=max_iter)  # fmt: skip

    def linear_guess(self, omega):
        """Coefficients of the linearised steady state (a good start far from folds)."""
        x_amp, eta_amp = linear_response(self.params, omega)
        z = np.zeros(2 * self.nc)
        # Im(A e^{i tau}) = Re(A) sin tau + Im(A) cos tau
        z[1], z[2] = x_amp.imag, x_amp.real
        z[self.nc + 1], z[self.nc + 2] = eta_amp.imag, eta_amp.real
        return z

    def floquet(self, z, omega):
        """Floquet multipliers of the orbit (fourth-order Magnus, ``magnus_steps`` steps)."""
        result = floquet(self.variational_generator(z, omega), 2 * np.pi / omega,
                         self.magnus_steps)  # fmt: skip
        return result.multipliers

    def variational_generator_batch(self, z, omega):
        """:meth:`~bva_lib.solvers.harmonic_balance.HarmonicBalance.variational_generator_batch`,
        compiled (:func:`~bva_lib.solvers.harmonic_balance.fourier_signals` and
        :func:`bva_lib.system.kernels.rolling_generator`, the same quantities)."""
        omega = np.asarray(omega, dtype=float)
        c = self.coefficients(np.asarray(z, dtype=float).reshape(-1, self.size))

        def generator(t):
            phase = omega[:, None] * np.asarray(t, dtype=float)
            q, qd, qdd = fourier_signals(c, omega, phase)
            return kernels.rolling_generator(self._constants, phase, q, qd, qdd)

        return generator

    def out_of_plane_generator(self, z, omega):
        """Generator A(t) of the out-of-plane perturbations about the planar orbits ``z``.

        For w = (q, q'), q = (y, psi) (or psi alone for a carrier fixed in y), the
        linearised spatial equations M q'' + C q' + K(t) q = 0 of
        :func:`bva_lib.system.spatial.out_of_plane_matrices` give dw/dt = A(t) w.

        Returns
        -------
        callable
            ``generator(t)``, ``t`` (b, k) in s, returns (b, k, 2m, 2m).
        """
        omega = np.asarray(omega, dtype=float)
        c = self.coefficients(np.asarray(z, dtype=float).reshape(-1, self.size))

        def generator(t):
            phase = omega[:, None] * np.asarray(t, dtype=float)
            (_, e), (_, ed), (xdd, _) = fourier_signals(c, omega, phase)
            mass, damping, stiffness = spatial.out_of_plane_matrices(self.params, e, ed, xdd)
            m = mass.shape[-1]
            right = np.concatenate([stiffness, damping], axis=-1)
            # the out-of-plane mass matrix does not change over an orbit: inverted once
            first = mass.reshape(-1, m, m)[0] if mass.size else np.eye(m)
            if np.array_equal(mass, np.broadcast_to(first, mass.shape)):
                blocks = -np.linalg.inv(first) @ right
            else:  # (a mass that changes, should the linearisation ever give one)
                blocks = -np.linalg.solve(mass, right)
            a = np.zeros(phase.shape + (2 * m, 2 * m))
            a[..., :m, m:] = np.eye(m)
            a[..., m:, :] = blocks
            return a

        return generator

    def with_stability(self, orbits):
        """The same orbits with their in-plane Floquet multipliers and ``stable``.

        For orbits described without them (``stability=False``, or
        ``frequency_response(..., stability="choice")``); each orbit's multipliers are
        those :meth:`orbits` gives it (the same arithmetic, orbit by orbit).
        """
        if not orbits:
            return []
        z = np.array([orbit.coefficients.ravel() for orbit in orbits])
        omega = np.array([orbit.omega for orbit in orbits])
        results = floquet_batch(self.variational_generator_batch(z, omega), 2 * np.pi / omega,
                                self.magnus_steps)  # fmt: skip
        return [
            dataclasses.replace(orbit, multipliers=result.multipliers, stable=result.stable)
            for orbit, result in zip(orbits, results, strict=True)
        ]

    def orbit(self, z, omega):
        """Describe the orbit with coefficients ``z``: extremes, friction, reaction, stability."""
        return self.orbits(np.asarray(z, dtype=float)[None], [omega])[0]

    def measures(self, z, omega):
        """What :meth:`orbits` reads off the orbits ``z`` (b, 2 (2H+1)) at ``omega`` (b,),
        as arrays (b,): ``x_amplitude``, ``eta_amplitude``, ``eta_max``, ``mu_max``,
        ``normal_min`` and ``valid`` (the extremes over the fine phases, compiled; no
        multipliers).

        Returns
        -------
        dict of ndarray
        """
        signals = fourier_signals(self.coefficients(z), omega, self.fine_tau)
        extremes = kernels.orbit_extremes(self._constants, *signals)
        x_max, x_min, e_max, e_min, eta_max, normal_min, mu_max = extremes.T
        return {
            "x_amplitude": (x_max - x_min) / 2,
            "eta_amplitude": (e_max - e_min) / 2,
            "eta_max": eta_max,
            "mu_max": mu_max,
            "normal_min": normal_min,
            "valid": (eta_max < np.pi / 2) & (normal_min > 0),
        }

    def orbits(self, z, omega):
        """:meth:`orbit` of each row of ``z`` (b, 2 (2H+1)) at ``omega`` (b,), together.

        Returns
        -------
        list of PeriodicOrbit
        """
        z = np.asarray(z, dtype=float).reshape(-1, self.size)
        omega = np.asarray(omega, dtype=float)
        if not len(omega):
            return []
        read = self.measures(z, omega)
        x_amplitude, eta_amplitude = read["x_amplitude"], read["eta_amplitude"]
        eta_max, mu_max, normal_min, valid = (read[k] for k in ("eta_max", "mu_max",
                                                               "normal_min", "valid"))  # fmt: skip
        unknown = np.full(4, np.nan + 0j)
        stability = [SimpleNamespace(multipliers=unknown, stable=False)] * len(omega)
        if self.stability:
            generator = self.variational_generator_batch(z, omega)
            stability = floquet_batch(generator, 2 * np.pi / omega, self.magnus_steps)
        out_of_plane = [None] * len(omega)
        if self.out_of_plane:
            out_of_plane = floquet_batch(self.out_of_plane_generator(z, omega),
                                         2 * np.pi / omega, self.magnus_steps)  # fmt: skip
        residuals = np.linalg.norm(self.residual_batch(z, omega), axis=1)
        coefficients = self.coefficients(z)
        return [
            PeriodicOrbit(
                omega=float(omega[k]),
                coefficients=coefficients[k].copy(),
                x_amplitude=float(x_amplitude[k]),
                eta_amplitude=float(eta_amplitude[k]),
                eta_max=float(eta_max[k]),
                mu_max=float(mu_max[k]),
                normal_min=float(normal_min[k]),
                valid=bool(valid[k]),
                multipliers=stability[k].multipliers,
                stable=stability[k].stable,
                residual=float(residuals[k]),
                out_of_plane_multipliers=getattr(out_of_plane[k], "multipliers", None),
            )  # fmt: skip
            for k in range(len(omega))
        ]


def _refined_min(values):
    """Minimum of a smooth periodic sampled signal, refined by a parabola through three samples.

    ``values`` (n,) gives a float; a stack (b, n) gives the minimum of each row, (b,).
    """
    values = np.asarray(values, dtype=float)
    rows = np.atleast_2d(values)
    n = rows.shape[1]
    i = np.argmin(rows, axis=1)
    pick = np.arange(len(rows))
    a, b, c = rows[pick, (i - 1) % n], rows[pick, i], rows[pick, (i + 1) % n]
    curvature = a - 2 * b + c
    with np.errstate(divide="ignore", invalid="ignore"):
        refined = np.where(curvature > 0, b - (a - c) ** 2 / (8 * curvature), b)
    return float(refined[0]) if values.ndim == 1 else refined


@dataclass(frozen=True)
class ResponseBranch:
    """A curve of periodic orbits in omega, from :func:`branch`.

    Attributes
    ----------
    omega : ndarray
        Frequencies along the curve, rad/s (not monotonic where it folds).
    z : ndarray, shape (n, 2 (2H+1))
        Fourier coefficients along the curve.
    tangents : ndarray, shape (n, 2 (2H+1) + 1)
        Unit tangents of the curve in (z, omega).
    x_amplitude : ndarray
        Half peak-to-peak carrier displacement along the curve, m (NaN unless described).
    stable : ndarray of bool
        Floquet stability along the curve (False unless described).
    folds : ndarray
        Frequencies of the fold (turning) points, rad/s.
    status : str
        How the continuation ended: ``"completed"``, ``"min_step"``, ``"max_points"`` or
        ``"start_failed"`` (see :class:`bva_lib.solvers.continuation.Branch`).
    message : str
        A sentence on how it ended.
    """

    omega: np.ndarray
    z: np.ndarray
    tangents: np.ndarray
    x_amplitude: np.ndarray
    stable: np.ndarray
    folds: np.ndarray
    status: str
    message: str

    @property
    def success(self):
        """True when the curve was followed over the whole range asked for."""
        return self.status == "completed"


def branch(hb, omega_start, omega_stop, *, step=0.01, max_step=0.2, min_step=1e-5,
           max_points=5000, describe=True, max_iter=10, compiled=True):  # fmt: skip
    """The periodic orbits of ``hb`` from ``omega_start`` (from the linear solution there) on.

    Parameters
    ----------
    hb : BallHarmonicBalance
    omega_start, omega_stop : float
        The curve is followed until omega passes ``omega_stop``, rad/s.
    step, max_step, min_step : float
        Initial, largest and smallest arclength steps (in the scaled variables).
    max_points : int
        Stop after this many points.
    describe : bool
        Compute amplitudes and stability at every point (slower).
    max_iter : int
        Corrector iterations per step.
    compiled : bool
        Follow the curve in one compiled loop (:func:`bva_lib.solvers.ball_balance.continuation`,
        default); without, by :func:`bva_lib.solvers.continuation.continuation` in Python
        on :meth:`~bva_lib.solvers.harmonic_balance.HarmonicBalance.continuation_residual`
        (the same steps, the route a test compares it with).

    Returns
    -------
    ResponseBranch
        Its ``status`` and ``message`` say whether the range was covered.
    """
    scale = _continuation_scale(hb)

    def scaled(v, jacobian=False):
        if not jacobian:
            return hb.continuation_residual(v * scale, False)
        R, J = hb.continuation_residual(v * scale, True)
        return R, J * scale

    options = {
        "step": step,
        "max_step": max_step,
        "min_step": min_step,
        "max_points": max_points,
        "max_iter": max_iter,
        "start_tol": 1e-12 * hb.scale,
    }
    start = hb.linear_guess(omega_start) / scale[:-1]
    if compiled:
        data = (*hb._balance_data, scale)
        curve = ball_balance.continuation(scaled, data, start, omega_start, omega_stop, **options)
    else:
        curve = follow(scaled, start, omega_start, omega_stop, **options)  # fmt: skip
    tangents = curve.tangents * scale
    tangents /= np.linalg.norm(tangents, axis=1, keepdims=True)
    curve = dataclasses.replace(curve, u=curve.u * scale, tangents=tangents)
    amplitudes = np.full(len(curve.u), np.nan)
    stable = np.zeros(len(curve.u), dtype=bool)
    if describe and curve.status != "start_failed":
        for i, orbit in enumerate(hb.orbits(curve.u[:, :-1], curve.u[:, -1])):
            amplitudes[i], stable[i] = orbit.x_amplitude, orbit.stable
    return ResponseBranch(
        omega=curve.parameter, z=curve.z, tangents=curve.tangents, x_amplitude=amplitudes,
        stable=stable, folds=curve.folds, status=curve.status, message=curve.message,
    )  # fmt: skip


def _continuation_scale(hb):
    """Scales of the unknowns (z, omega) for the arclength of the continuation.

    The carrier's Fourier coefficients are measured in units of its largest linear
    amplitude (at least 1 m), the ball's in radians and omega in rad/s, so that the step
    control sees a curve of about the same length for a 30 m tower as for the paper's
    1 m carrier.
    """
    from .linear import linear_peaks

    peaks = [peak.amplitude for peak in linear_peaks(hb.params)]
    x_scale = max([1.0, *[a for a in peaks if np.isfinite(a)]])
    scale = np.ones(2 * hb.nc + 1)
    scale[: hb.nc] = x_scale
    return scale


continuation = branch  # the name the book's chapters have used


@dataclass(frozen=True)
class FrequencyResponse:
    """The periodic response the system settles into from rest, over frequency.

    Attributes
    ----------
    omega : ndarray
        Forcing frequencies, rad/s.
    x_amplitude, eta_amplitude : ndarray
        Half peak-to-peak carrier displacement (m) and ball angle (rad); NaN where
        ``status`` is not ``"ok"``.
    mu_max : ndarray
        Largest friction ratio needed for rolling; NaN where ``status`` is not ``"ok"``.
    normal_min : ndarray
        Smallest normal reaction per ball weight.
    stable : ndarray of bool
        The selected periodic orbit is stable (Floquet); False where
        ``stability_known`` is False.
    status : ndarray of str
        Per frequency: ``"ok"``; ``"equator"`` or ``"detached"`` (the ball leaves the
        model's domain, on the orbit or in the transient from rest); or
        ``"solver_failed"`` (no periodic solution was found there: a numerical
        failure, not a property of the motion).
    messages : list of str
        One sentence per frequency on its outcome.
    coexisting : ndarray of bool
        Other periodic solutions exist at this frequency on the computed branch.
    orbits : list of list of PeriodicOrbit
        Every periodic solution found at each frequency (stable and unstable).
    branch : ResponseBranch
        The continuation curve the solutions were taken from.
    out_of_plane_multiplier : ndarray
        Largest modulus of the Floquet multipliers of the perturbations out of the
        plane, on the selected orbit; NaN where there is no orbit (status not ``"ok"``,
        or a state reached by integration off the computed curve).
    planar_stable : ndarray of bool
        The ball stays in its plane there (``out_of_plane_multiplier`` < 1); ``stable``
        says the same of the in-plane perturbations.
    stability_known : ndarray of bool
        The selected orbit's in-plane multipliers were computed (everywhere but with
        ``frequency_response(..., stability="choice")``).
    """

    omega: np.ndarray
    x_amplitude: np.ndarray
    eta_amplitude: np.ndarray
    mu_max: np.ndarray
    normal_min: np.ndarray
    stable: np.ndarray
    status: np.ndarray
    messages: list
    coexisting: np.ndarray
    orbits: list
    branch: ResponseBranch
    out_of_plane_multiplier: np.ndarray
    planar_stable: np.ndarray
    stability_known: np.ndarray

    @property
    def valid(self):
        """Per frequency, numbers inside the model's domain (``status == "ok"``)."""
        return self.status == OK

    @property
    def left_domain(self):
        """Per frequency, the ball leaves the model's domain (equator or detachment)."""
        return (self.status == EQUATOR) | (self.status == DETACHED)

    @property
    def solver_failed(self):
        """Per frequency, no solution was found (a numerical failure)."""
        return self.status == SOLVER_FAILED

    @property
    def message(self):
        """One sentence on the whole sweep."""
        counts = {k: int(np.sum(self.status == k)) for k in (OK, EQUATOR, DETACHED,
                                                              SOLVER_FAILED)}  # fmt: skip
        parts = [f"{counts[OK]} of {len(self.omega)} frequencies solved"]
        if counts[EQUATOR] or counts[DETACHED]:
            parts.append(
                f"the ball leaves the model's domain at {counts[EQUATOR] + counts[DETACHED]} "
                f"(equator {counts[EQUATOR]}, detachment {counts[DETACHED]})"
            )
        if counts[SOLVER_FAILED]:
            parts.append(f"the solver failed at {counts[SOLVER_FAILED]}")
        if not self.branch.success:
            parts.append(f"continuation: {self.branch.message}")
        return "; ".join(parts)


# Orbits this close to the model's limits are checked by integrating from rest,
# since the transient can overshoot them: normal reaction (m g) and angle (rad).
NORMAL_MARGIN, ETA_MARGIN = 0.5, 1.0


def _hermite_guesses(branch, segments, omega):
    """Cubic Hermite interpolation of z(omega) on the segments ``segments`` (j to j+1) of
    the branch, at the frequencies ``omega`` (one per segment), all at once.

    On each segment the curve parameter s in [0, 1] where the interpolated omega(s)
    equals the frequency is found by bisection (omega(s) is monotonic on a segment that
    crosses it between two continuation points); z(s) is then interpolated.

    Returns
    -------
    ndarray, shape (len(segments), 2 (2H+1))
    """
    segments, omega = np.asarray(segments, dtype=int), np.asarray(omega, dtype=float)
    u0 = np.column_stack([branch.z[segments], branch.omega[segments]])
    u1 = np.column_stack([branch.z[segments + 1], branch.omega[segments + 1]])
    chord = np.linalg.norm(u1 - u0, axis=1)[:, None]
    t0, t1 = branch.tangents[segments] * chord, branch.tangents[segments + 1] * chord

    s = _hermite_parameters(u0[:, -1], t0[:, -1], u1[:, -1], t1[:, -1], omega)[:, None]
    h00, h10, h01, h11 = _hermite_weights.py_func(s)  # the same weights, with NumPy
    return (h00 * u0 + h10 * t0 + h01 * u1 + h11 * t1)[:, :-1]


@numba.njit(cache=True, error_model="numpy")
def _hermite_weights(s):
    """The cubic Hermite basis at s in [0, 1]: ends' values and slopes."""
    return 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2


@numba.njit(cache=True, error_model="numpy")
def _hermite_parameters(w0, m0, w1, m1, omega):
    """Per segment, the s in [0, 1] where the cubic Hermite omega(s) (ends w0, w1, slopes
    m0, m1) equals ``omega``: 40 bisections of the interval, compiled."""
    found = np.empty(omega.size)
    for i in range(omega.size):
        lo, hi = 0.0, 1.0
        rising = w1[i] > w0[i]
        for _ in range(40):
            mid = (lo + hi) / 2
            h00, h10, h01, h11 = _hermite_weights(mid)
            at = h00 * w0[i] + h10 * m0[i] + h01 * w1[i] + h11 * m1[i]
            if (at > omega[i]) == rising:
                hi = mid
            else:
                lo = mid
        found[i] = (lo + hi) / 2
    return found


def _orbits_on(hb, curve, omega, max_iter=30):
    """All solutions of the curve at each frequency of ``omega``, described together
    (:func:`_solutions_on`, :meth:`BallHarmonicBalance.orbits`).

    Returns
    -------
    orbits : list of list of PeriodicOrbit
        Per frequency.
    failures : list of list of str
        Per frequency, the messages of the Newton solves that failed.
    """
    found, failures = _solutions_on(hb, curve, omega, max_iter)
    flat = [(i, z) for i in range(len(omega)) for z in found[i]]
    described = hb.orbits(np.array([z for _, z in flat]), omega[[i for i, _ in flat]])
    orbits = [[] for _ in omega]
    for (i, _), orbit in zip(flat, described, strict=True):
        orbits[i].append(orbit)
    return orbits, failures


def _solutions_on(hb, curve, omega, max_iter=30):
    """All solutions of the curve at each frequency of ``omega``: Newton from each crossing.

    Every segment of the curve that crosses a frequency gives a start (cubic Hermite
    interpolation); all starts are solved together (:meth:`HarmonicBalance.solve_batch`)
    and repeated solutions at a frequency are dropped.

    Returns
    -------
    found : list of list of ndarray
        Per frequency, the unknowns z of each solution.
    failures : list of list of str
        Per frequency, the messages of the Newton solves that failed.
    """
    w, targets = curve.omega, np.asarray(omega, dtype=float)[:, None]
    # (frequency, segment) pairs in the order of the frequencies, then of the segments
    crossings = list(zip(*np.nonzero((w[:-1] - targets) * (w[1:] - targets) <= 0), strict=True))
    guesses = (_hermite_guesses(curve, [j for _, j in crossings], omega[[i for i, _ in crossings]])
               if crossings else [])  # fmt: skip
    starts = [(i, z) for (i, _), z in zip(crossings, guesses, strict=True)]
    failures = [[] for _ in omega]
    found = [[] for _ in omega]
    if starts:
        at = np.array([i for i, _ in starts])
        solved = hb.solve_batch(omega[at], np.array([z for _, z in starts]), max_iter=max_iter)
        for i, result in zip(at, solved, strict=True):
            if not result.success:
                failures[i].append(result.message)
                continue
            z = result.x
            scale = 1e-7 * max(1.0, np.max(np.abs(z)))
            if not any(np.max(np.abs(z - other)) < scale for other in found[i]):
                found[i].append(z)
    return found, failures


def _decisive_stability(hb, orbits_on):
    """The in-plane multipliers of the orbits whose stability decides the choice of orbit.

    Those at frequencies with several orbits, and those unstable out of their plane
    (whether a stable orbit leaves its plane), in one batch.

    Returns
    -------
    orbits_on : list of list of PeriodicOrbit
        The same orbits, those multipliers filled in.
    known : ndarray of bool
        Per frequency, the stability of every orbit there is known.
    """

    def decisive(orbits, orbit):
        leaves_plane = orbit.out_of_plane_multipliers is not None and not orbit.planar_stable
        return len(orbits) > 1 or leaves_plane

    picked = [(i, k) for i, orbits in enumerate(orbits_on) for k, orbit in enumerate(orbits)
              if decisive(orbits, orbit)]  # fmt: skip
    orbits_on = [list(orbits) for orbits in orbits_on]
    described = hb.with_stability([orbits_on[i][k] for i, k in picked])
    for (i, k), orbit in zip(picked, described, strict=True):
        orbits_on[i][k] = orbit
    known = np.array([all(decisive(orbits, o) for o in orbits) for orbits in orbits_on],
                     dtype=bool)  # fmt: skip
    return orbits_on, known


def _orbit_status(orbit):
    if orbit.valid:
        return OK, f"periodic orbit at {orbit.omega:.6g} rad/s"
    if orbit.eta_max >= np.pi / 2:
        return EQUATOR, f"the orbit at {orbit.omega:.6g} rad/s reaches the cavity's equator"
    return DETACHED, (
        f"the orbit at {orbit.omega:.6g} rad/s has a normal reaction down to "
        f"{orbit.normal_min:.3g} m g: the ball detaches"
    )


def frequency_response(params, omega, *, harmonics=10, check_from_rest=True, max_iter=30,
                       planar_stability=True, stability="all", **steady_options):  # fmt: skip
    """Periodic response reached from rest at each frequency, by harmonic balance.

    The solution curve is followed by pseudo-arclength continuation from well
    below to well above the resonances (0.7 to 1.4 times omega0 and omega_abs, and
    the requested range), every solution on it is found at each requested frequency,
    and the stable one is taken. Where several stable solutions coexist, or where
    none is stable, or where the orbit comes close to the model's limits (normal
    reaction below 0.5 m g or ``|eta|`` above 1 rad), the choice is settled by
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
    max_iter : int
        Newton iterations allowed at each frequency (the continuation keeps its own);
        a small value makes the solver fail on purpose, which the result then reports
        as ``"solver_failed"``.
    planar_stability : bool
        Compute the out-of-plane Floquet multipliers of each orbit (whether the ball
        stays in its plane); without it ``out_of_plane_multiplier`` is NaN.
    stability : {"all", "choice"}
        Whose in-plane Floquet multipliers are computed. ``"all"`` (default): every
        orbit's. ``"choice"``: without ``check_from_rest`` only those that decide
        something (every orbit at a frequency with several, every orbit unstable out
        of its plane, and the selected orbits at the largest carrier amplitude and its
        two neighbours, where :func:`response_extreme` refines the peak), so the
        amplitudes, the peak and the choice of orbit are those of ``"all"``; ``stable``
        is False where ``stability_known`` is False. With ``check_from_rest`` every
        orbit's stability decides whether to integrate, and all are computed.
    **steady_options
        Passed to :func:`bva_lib.steady_state` for those checks (default
        ``max_periods=800``; a motion that has not settled by then, such as a
        quasi-periodic one, is reported with ``stable=False``; and the integrator's
        ``rtol=1e-8``, ``atol=1e-10``: a check only tells which orbit the motion from rest
        reaches, matched to 1e-4 in amplitude, or where it leaves the model's domain, so
        it needs less accuracy than the brute-force route, and takes 1.7 times less time).

    Returns
    -------
    FrequencyResponse
        ``status`` and ``messages`` say, per frequency, whether the numbers exist and
        if not, why.
    """
    from .steady import steady_state

    steady_options = {"max_periods": 800, "rtol": 1e-8, "atol": 1e-10} | steady_options
    omega = validation.frequencies("omega", omega)
    max_iter = validation.count("max_iter", max_iter, 1)
    stability = validation.choice("stability", stability, ("all", "choice"))
    lazy = stability == "choice" and not check_from_rest
    hb = BallHarmonicBalance(params, harmonics=harmonics, out_of_plane=planar_stability,
                             stability=not lazy)  # fmt: skip
    # follow the curve from well below to well above the resonances, where the response is
    # small and unique, so every fold in between is passed
    resonances = (params.omega0, params.omega_abs)
    low = min(float(omega.min()) * 0.98, 0.7 * min(resonances))
    high = max(float(omega.max()) * 1.02, 1.4 * max(resonances))
    curve = branch(hb, low, high, describe=False)
    columns = {k: np.full(omega.shape, np.nan) for k in ("x", "eta", "mu", "normal", "plane")}
    stable = np.zeros(omega.shape, dtype=bool)
    known = np.full(omega.shape, not lazy)
    chosen_orbits = [None] * len(omega)
    status = np.full(omega.shape, SOLVER_FAILED, dtype=object)
    messages = [""] * len(omega)
    coexisting = np.zeros(omega.shape, dtype=bool)
    all_orbits = []

    def record(i, source, sentence):
        columns["x"][i], columns["eta"][i] = source.x_amplitude, source.eta_amplitude
        columns["mu"][i], columns["normal"][i] = source.mu_max, source.normal_min
        columns["plane"][i] = getattr(source, "out_of_plane_multiplier", math.nan)
        status[i], messages[i] = OK, sentence

    if curve.status != "start_failed":
        orbits_on, failures_on = _orbits_on(hb, curve, omega, max_iter)
    else:
        orbits_on, failures_on = [[] for _ in omega], [[curve.message] for _ in omega]
    if lazy:
        orbits_on, known = _decisive_stability(hb, orbits_on)
    for i, w in enumerate(omega):
        orbits, failures = orbits_on[i], failures_on[i]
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
                mapped = SOLVER_FAILED if reached.solver_failed else reached.status
                status[i], messages[i] = mapped, f"from rest at {w:.6g} rad/s: {reached.message}"
                continue  # no orbit to call stable: status says why
            if orbits:
                chosen = min(orbits, key=lambda o: abs(o.x_amplitude - reached.x_amplitude))
                if abs(chosen.x_amplitude - reached.x_amplitude) > 1e-4 * reached.x_amplitude:
                    chosen = None  # reached a state off the branch: report the integration
            if chosen is None:
                record(i, reached, f"from rest at {w:.6g} rad/s: {reached.message}")
                stable[i] = reached.converged
                continue
        elif chosen is None:
            pool = candidates or orbits
            if not pool:
                reasons = "; ".join(failures) or (
                    f"the continuation did not reach this frequency ({curve.message})"
                )
                messages[i] = f"no periodic solution found at {w:.6g} rad/s: {reasons}"
                continue
            chosen = max(pool, key=lambda o: o.x_amplitude)
        state, sentence = _orbit_status(chosen)
        if state == OK:
            record(i, chosen, sentence)
        else:
            status[i], messages[i] = state, sentence
        stable[i] = chosen.stable
        chosen_orbits[i] = chosen
    if lazy:  # the selected orbits around the largest amplitude, for response_extreme
        values = np.where(status == OK, columns["x"], np.nan)
        top = int(np.nanargmax(values)) if np.isfinite(values).any() else 0
        around = [j for j in range(max(top - 1, 0), min(top + 2, len(omega)))
                  if chosen_orbits[j] is not None and not known[j]]  # fmt: skip
        for j, orbit in zip(around, hb.with_stability([chosen_orbits[j] for j in around]),
                            strict=True):  # fmt: skip
            all_orbits[j] = [orbit if o is chosen_orbits[j] else o for o in all_orbits[j]]
            stable[j], known[j] = orbit.stable, True
    return FrequencyResponse(
        omega=omega, x_amplitude=columns["x"], eta_amplitude=columns["eta"],
        mu_max=columns["mu"], normal_min=columns["normal"], stable=stable, status=status,
        messages=messages, coexisting=coexisting, orbits=all_orbits, branch=curve,
        out_of_plane_multiplier=columns["plane"], planar_stable=columns["plane"] < 1.0,
        stability_known=known,
    )  # fmt: skip


@dataclass(frozen=True)
class ResponseExtreme:
    """The largest (or smallest) value of a quantity over a frequency response.

    Attributes
    ----------
    value : float
        The extreme, in the quantity's unit; NaN when no frequency has numbers.
    omega : float
        Where it lies, rad/s.
    refined : bool
        True when it was refined between the frequencies of the response (the grid's
        extreme is interior and its neighbours are stable orbits of the same curve);
        False when it is the grid's own value (at the grid's edge, next to a frequency
        without numbers, or from an integration off the curve).
    message : str
        One sentence on the result.
    """

    value: float
    omega: float
    refined: bool
    message: str


_EXTREMES = {"x_amplitude": 1, "eta_amplitude": 1, "mu_max": 1, "normal_min": -1}


def response_extreme(params, response, quantity="x_amplitude", *, harmonics=10, xatol=1e-6):
    """The extreme of a quantity over a frequency response, refined between its frequencies.

    Every chapter that prints the peak of the nonlinear response (or the largest
    friction, the widest swing, the smallest normal reaction over a band) takes it
    from here, so that the value does not depend on the chapter's grid. The grid's
    extreme over the frequencies with numbers is found first; when it is interior and
    its two neighbours are stable periodic orbits, the quantity is maximised (or
    minimised) over the interval between them along the continuation curve of the
    response (bounded Brent search; at each trial frequency the orbit closest to the
    grid's extreme is solved by Newton from the curve and described; the orbits between
    two stable neighbours are taken as stable, their multipliers are not computed).

    Parameters
    ----------
    params : Params
        The system the response was computed for.
    response : FrequencyResponse
        From :func:`frequency_response` with the same ``harmonics``. With
        ``stability="choice"`` only the largest ``x_amplitude`` is sure to be refined:
        elsewhere the neighbours' stability may be unknown, and the grid's value is
        returned.
        ``"x_amplitude"`` (m), ``"eta_amplitude"`` (rad) or ``"mu_max"`` (-), whose
        largest value is sought, or ``"normal_min"`` (per m g), whose smallest is.
    harmonics : int
        Harmonics of the harmonic balance the response was computed with.
    xatol : float
        Tolerance of the refinement in frequency, rad/s.

    Returns
    -------
    ResponseExtreme
    """
    from scipy.optimize import minimize_scalar

    quantity = validation.choice("quantity", quantity, tuple(_EXTREMES))
    xatol = validation.real("xatol", xatol, low=0.0, low_open=True, unit="rad/s")
    sign = _EXTREMES[quantity]
    values = np.where(response.valid, getattr(response, quantity), np.nan)
    if not np.isfinite(values).any():
        return ResponseExtreme(math.nan, math.nan, False,
                               "no frequency of the response has numbers")  # fmt: skip
    i = int(np.nanargmax(sign * values))
    grid_value, omega = float(values[i]), response.omega
    where = f"{grid_value:.6g} at {omega[i]:.6g} rad/s, on the grid"
    on_grid = ResponseExtreme(grid_value, float(omega[i]), False, where)
    interior = 0 < i < len(omega) - 1 and bool(response.valid[i - 1 : i + 2].all())
    on_curve = (
        interior
        and bool(response.stable[i - 1 : i + 2].all())
        and any(
            abs(getattr(o, quantity) - grid_value) <= 1e-9 * max(abs(grid_value), 1e-12)
            for o in response.orbits[i]
        )
    )
    if not on_curve:
        return on_grid
    # between two stable neighbours of one curve: amplitudes and forces only
    hb = BallHarmonicBalance(params, harmonics=harmonics, out_of_plane=False, stability=False)

    def negated(w):
        found, _ = _solutions_on(hb, response.branch, np.array([w]))
        values = np.array([])
        if found[0]:
            read = hb.measures(np.array(found[0]), np.full(len(found[0]), w))
            values = read[quantity][read["valid"]]
        if not values.size:  # no orbit in the domain here: worse than the grid's extreme
            return -sign * grid_value + abs(grid_value) + 1.0  # (finite, as Brent's needs)
        nearest = values[np.argmin(np.abs(values - grid_value))]
        return -sign * float(nearest)

    low, high = sorted((float(omega[i - 1]), float(omega[i + 1])))
    found = minimize_scalar(negated, bounds=(low, high), method="bounded",
                            options={"xatol": xatol})  # fmt: skip
    value = -sign * float(found.fun)
    if sign * value < sign * grid_value:
        return on_grid
    return ResponseExtreme(value, float(found.x), True,
                           f"{value:.6g} at {found.x:.6g} rad/s, refined")  # fmt: skip


@dataclass(frozen=True)
class PlaneBand:
    """Where the planar response is unstable out of its plane, its edges refined.

    Attributes
    ----------
    intervals : list of (float, float)
        The unstable frequency intervals (low, high), rad/s, in ascending order.
    refined : list of (bool, bool)
        Per interval, whether each edge was refined between the response's frequencies
        (where the out-of-plane multiplier crosses 1); an edge that is not refined is
        the response's own frequency (at the grid's end, next to a frequency without a
        stable orbit of the curve, or where the multiplier does not cross 1 along it).
    message : str
        One sentence on the result.
    """

    intervals: list
    refined: list
    message: str

    @property
    def text(self):
        """The intervals as text, "1.307–1.338, 1.400" (empty when there are none), rad/s:
        4 significant figures, trailing zeros kept (the book's precision policy)."""
        edges = [(f"{low:#.4g}", f"{high:#.4g}") for low, high in self.intervals]
        return ", ".join(low if low == high else f"{low}–{high}" for low, high in edges)

    @property
    def width(self):
        """The total width of the intervals, rad/s."""
        return float(sum(high - low for low, high in self.intervals))


class _NoCrossing(Exception):
    """The out-of-plane multiplier cannot be followed between two frequencies."""


def _plane_crossing(hb, response, j, xtol):
    """The frequency between ``omega[j]`` and ``omega[j + 1]`` where the out-of-plane
    multiplier of the selected orbits crosses 1, following the curve between them."""
    from scipy.optimize import brentq

    a, b = float(response.omega[j]), float(response.omega[j + 1])
    xa, xb = response.x_amplitude[j], response.x_amplitude[j + 1]
    known = {
        a: response.out_of_plane_multiplier[j] - 1,
        b: response.out_of_plane_multiplier[j + 1] - 1,
    }
    if known[a] * known[b] > 0:
        raise _NoCrossing

    def excess(w):
        if w in known:  # the response's own orbits at the two frequencies
            return known[w]
        orbits, _ = _orbits_on(hb, response.branch, np.array([w]))
        target = xa + (xb - xa) * (w - a) / (b - a)  # the selected orbits' amplitude, in between
        near = [o for o in orbits[0] if o.valid]
        if not near:
            raise _NoCrossing
        return min(near, key=lambda o: abs(o.x_amplitude - target)).out_of_plane_multiplier - 1

    return brentq(excess, a, b, xtol=xtol)


def out_of_plane_band(params, response, *, harmonics=10, xtol=1e-6):
    """The frequencies where the planar response is unstable out of its plane, refined.

    Every chapter (and the explorer) that states where the ball leaves its plane takes
    it from here, so that the band does not depend on the grid. The frequencies where
    the selected planar orbit is unstable out of its plane (out-of-plane multiplier
    >= 1) form runs on the grid; each edge of a run between two stable orbits of the
    continuation curve is refined to where the multiplier crosses 1 (Brent's method
    on the multiplier minus 1, following the curve's stable orbit nearest in amplitude
    to the selected ones). Frequencies without a multiplier (no orbit, or a state
    reached by integration off the curve) count as not unstable, as in
    ``FrequencyResponse.planar_stable``.

    Parameters
    ----------
    params : Params
        The system the response was computed for.
    response : FrequencyResponse
        From :func:`frequency_response` with the same ``harmonics`` and the out-of-plane
        multipliers computed (``planar_stability=True``, the default). An edge is refined
        only between orbits known to be stable (not with ``stability="choice"``).
    harmonics : int
        Harmonics of the harmonic balance the response was computed with.
    xtol : float
        Tolerance of each edge, rad/s.

    Returns
    -------
    PlaneBand
    """
    xtol = validation.real("xtol", xtol, low=0.0, low_open=True, unit="rad/s")
    omega = response.omega
    with np.errstate(invalid="ignore"):
        unstable = response.valid & (response.out_of_plane_multiplier >= 1.0)
    edges = np.flatnonzero(np.diff(np.concatenate([[0], unstable.astype(int), [0]])))
    runs = edges.reshape(-1, 2)
    if not len(runs):
        return PlaneBand([], [], "stable out of the plane at every frequency with an orbit")
    # between two stable neighbours of one curve: the out-of-plane multipliers only
    hb = BallHarmonicBalance(params, harmonics=harmonics, stability=False)

    def followable(k):
        # a stable orbit of the curve, with its out-of-plane multiplier
        if not (0 <= k < len(omega) and response.valid[k] and response.stable[k]):
            return False
        x = response.x_amplitude[k]
        on_curve = any(abs(o.x_amplitude - x) <= 1e-9 * x for o in response.orbits[k])
        return on_curve and bool(np.isfinite(response.out_of_plane_multiplier[k]))

    def edge(j, fallback):
        # the crossing between omega[j] and omega[j + 1], or the grid's frequency
        if not (followable(j) and followable(j + 1)):
            return fallback, False
        try:
            return float(_plane_crossing(hb, response, j, xtol)), True
        except _NoCrossing:
            return fallback, False

    intervals, refined = [], []
    for first, stop in runs:  # unstable at omega[first] ... omega[stop - 1]
        low, low_refined = edge(first - 1, float(omega[first]))
        high, high_refined = edge(stop - 1, float(omega[stop - 1]))
        intervals.append((low, high))
        refined.append((low_refined, high_refined))
    n_refined = sum(map(sum, refined))
    return PlaneBand(intervals, refined, (
        f"unstable out of the plane at {', '.join(f'{a:.6g}–{b:.6g}' for a, b in intervals)} "
        f"rad/s ({n_refined} of {2 * len(intervals)} edges refined)"))  # fmt: skip
