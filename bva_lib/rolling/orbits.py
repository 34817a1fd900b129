"""The ball's harmonic balance and the periodic orbits it finds.

:class:`BallHarmonicBalance` gives the harmonic balance
(:mod:`bva_lib.numerics.harmonic_balance`) the ball's residual and partial derivatives
from the one definition in :mod:`bva_lib.compiled.kernels`, starts it from the linear
response, and describes an orbit (:class:`PeriodicOrbit`: amplitudes, the friction
rolling needs, the normal reaction, Floquet stability by :mod:`bva_lib.numerics.floquet`).
"""

import dataclasses
import math
from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np

from ..compiled import ball_balance, kernels
from ..dynamics import spatial_model as spatial
from ..linear.afc import linear_response
from ..numerics.floquet import floquet, floquet_batch
from ..numerics.harmonic_balance import HarmonicBalance, fourier_signals
from ..system import validation
from ..system.constants import EQUATOR_ANGLE

__all__ = ["PeriodicOrbit", "BallHarmonicBalance", "periodic_minimum"]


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
        Largest friction needed for rolling (6.7); NaN if the orbit is invalid.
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
        carrier that moves in y; :func:`bva_lib.dynamics.spatial_model.out_of_plane_matrices`).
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
    :func:`bva_lib.dynamics.model.residual` and :func:`~bva_lib.dynamics.model.residual_partials`
    with the forcing written in the phase tau = omega t, computed by their compiled kernel
    (:func:`bva_lib.compiled.kernels.rolling_residual`, a test checks that they agree).
    Everything done per orbit runs compiled, each piece checked against the generic NumPy
    route of :class:`~bva_lib.numerics.harmonic_balance.HarmonicBalance` by a test: the
    projected residual and Jacobian (:func:`~bva_lib.compiled.kernels.rolling_balance`),
    Newton's method and the continuation (:mod:`bva_lib.compiled.ball_balance`), the
    description of an orbit (:func:`~bva_lib.compiled.kernels.orbit_extremes`) and the
    Floquet generator and monodromy product (:func:`~bva_lib.compiled.kernels.rolling_generator`,
    :func:`~bva_lib.numerics.floquet.magnus_product`).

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

    def __init__(
        self,
        params,
        harmonics=10,
        samples=None,
        fine=512,
        magnus_steps=64,
        out_of_plane=True,
        stability=True,
    ):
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
        """:meth:`~bva_lib.numerics.harmonic_balance.HarmonicBalance.residual_batch`, in one
        compiled call (:func:`bva_lib.compiled.kernels.rolling_balance`, the same quantities)."""
        z = np.asarray(z, dtype=float).reshape(-1, self.size)
        return kernels.rolling_balance(
            self._constants, self.tau, self._bases, self._projection, z, omega, jacobian
        )

    def solve_batch(self, omega, z0, tol=1e-12, max_iter=30):
        """:meth:`~bva_lib.numerics.harmonic_balance.HarmonicBalance.solve_batch` in one compiled
        loop (:func:`bva_lib.compiled.ball_balance.newton_batch`, the same steps)."""
        return ball_balance.newton_batch(
            self._balance_data,
            omega,
            np.asarray(z0, dtype=float),
            tol=tol * self.scale,
            max_iter=max_iter,
        )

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
        result = floquet(
            self.variational_generator(z, omega), 2 * np.pi / omega, self.magnus_steps
        )
        return result.multipliers

    def variational_generator_batch(self, z, omega):
        """:meth:`~bva_lib.numerics.harmonic_balance.HarmonicBalance.variational_generator_batch`,
        compiled (:func:`~bva_lib.numerics.harmonic_balance.fourier_signals` and
        :func:`bva_lib.compiled.kernels.rolling_generator`, the same quantities)."""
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
        :func:`bva_lib.dynamics.spatial_model.out_of_plane_matrices` give dw/dt = A(t) w.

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
        results = floquet_batch(
            self.variational_generator_batch(z, omega), 2 * np.pi / omega, self.magnus_steps
        )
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
            "valid": (eta_max < EQUATOR_ANGLE) & (normal_min > 0),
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
        eta_max, mu_max, normal_min, valid = (
            read[k] for k in ("eta_max", "mu_max", "normal_min", "valid")
        )
        unknown = np.full(4, np.nan + 0j)
        stability = [SimpleNamespace(multipliers=unknown, stable=False)] * len(omega)
        if self.stability:
            generator = self.variational_generator_batch(z, omega)
            stability = floquet_batch(generator, 2 * np.pi / omega, self.magnus_steps)
        out_of_plane = [None] * len(omega)
        if self.out_of_plane:
            out_of_plane = floquet_batch(
                self.out_of_plane_generator(z, omega), 2 * np.pi / omega, self.magnus_steps
            )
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
            )
            for k in range(len(omega))
        ]


def periodic_minimum(values):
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
