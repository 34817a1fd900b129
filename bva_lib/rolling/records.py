"""The response to a sampled load: a ground acceleration under the carrier, or a force on it.

A :class:`Record` is an acceleration sampled at equal steps, linear between samples: the
ground's (x is then the carrier's displacement relative to the ground) or a force per
carrier mass. The equations are those of :mod:`bva_lib.dynamics.model` with the record's
term (``ground`` or ``force`` of :func:`~bva_lib.dynamics.model.free_equations`),
integrated by the compiled DOP853 with the record in the kernel's parameters
(:func:`bva_lib.compiled.kernels.record_value`). The model's domain limits stop the
integration as for a harmonic force: the ball at the cavity's equator, or the normal
reaction at zero; the friction pure rolling needs, (6.7), is reported along the record,
so that a ball whose friction falls short can be said to slide (:meth:`Response.slides_at`).

The linear response (:func:`linear_response_to`) is the state-space solution of the
linearised equations for the same piecewise-linear input (``scipy.signal.lsim``,
exact for it); with nu = 0 it is the carrier without the ball.

Random records come from :func:`spectral_sample`, the spectral representation of a
stationary process (Shinozuka and Deodatis 1991).
"""

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from ..compiled import kernels
from ..compiled.integrate import FAILED, integrate
from ..dynamics.model import LOAD, ground_load, state_space
from ..system import validation
from ..system.outcome import OK, SOLVER_FAILED, Outcome
from .domain import along_trajectory, check_start_state, domain_events

__all__ = [
    "GROUND",
    "FORCE",
    "Record",
    "ResponsePeaks",
    "Response",
    "response_to",
    "linear_response_to",
    "spectral_sample",
    "representation_frequencies",
    "check_seed",
]

GROUND, FORCE = "ground", "force"
"""The two kinds of record, the ground's acceleration or a force per carrier mass."""

_KERNEL_KIND = {GROUND: kernels.GROUND, FORCE: kernels.FORCE}


@dataclass(frozen=True)
class Record:
    """An acceleration sampled at equal steps from t = 0: the ground's, or a force per
    carrier mass.

    Linear between samples, falling linearly to zero over the step after the last
    sample and zero from then on (a record ends at rest).

    Attributes
    ----------
    acceleration : ndarray
        The samples, m/s^2 (at least two, finite).
    dt : float
        The step, s (> 0).
    kind : str
        :data:`GROUND` or :data:`FORCE`.
    name : str
        What the record is, for tables and messages.
    source : str
        Where it comes from.
    """

    acceleration: np.ndarray = field(repr=False)
    dt: float
    kind: str = GROUND
    name: str = "record"
    source: str = ""

    def __post_init__(self):
        dt = validation.real("dt", self.dt, low=0.0, low_open=True, unit="s")
        validation.choice("kind", self.kind, (GROUND, FORCE))
        try:
            samples = np.array(self.acceleration, dtype=float).ravel()
        except (TypeError, ValueError):
            raise ValueError(
                f"acceleration must hold real numbers (m/s^2), got {self.acceleration!r:.60}"
            ) from None
        if samples.size < 2:
            raise ValueError(f"acceleration needs at least two samples, got {samples.size}")
        bad = np.flatnonzero(~np.isfinite(samples))
        if bad.size:
            raise ValueError(
                f"acceleration: sample {bad[0]} (t = {bad[0] * dt:g} s) is "
                f"{float(samples[bad[0]])}; a record must hold finite numbers (m/s^2)"
            )
        samples.flags.writeable = False
        object.__setattr__(self, "acceleration", samples)
        object.__setattr__(self, "dt", dt)

    @property
    def t(self):
        """The sample times, s."""
        return np.arange(self.acceleration.size) * self.dt

    @property
    def duration(self):
        """The time until the record is at rest, the last sample's time plus one step, s."""
        return self.acceleration.size * self.dt

    @property
    def peak(self):
        """The largest ``|sample|``, m/s^2 (for the ground: the peak ground acceleration)."""
        return float(np.max(np.abs(self.acceleration)))

    @property
    def rms(self):
        """Root mean square of the samples, m/s^2."""
        return float(np.sqrt(np.mean(self.acceleration**2)))

    def scaled(self, peak):
        """The same record scaled to the largest ``|sample|`` ``peak`` (m/s^2, > 0)."""
        peak = validation.real("peak", peak, low=0.0, low_open=True, unit="m/s^2")
        if self.peak == 0:
            raise ValueError(f"{self.name}: a record of zeros cannot be scaled to a peak")
        return dataclasses.replace(self, acceleration=self.acceleration * (peak / self.peak))

    def at(self, t):
        """The record at the times ``t`` (s), m/s^2."""
        samples = np.append(self.acceleration, 0.0)
        grid = np.arange(samples.size) * self.dt
        return np.interp(np.asarray(t, dtype=float), grid, samples, left=0.0, right=0.0)

    def kernel_record(self):
        """The ``record`` of :func:`bva_lib.compiled.kernels.parameters`, with the closing
        zero of :meth:`at`."""
        return _KERNEL_KIND[self.kind], 0.0, self.dt, np.append(self.acceleration, 0.0)


@dataclass(frozen=True)
class ResponsePeaks:
    """Peak and RMS figures of a response to a record (NaN where not defined).

    Attributes
    ----------
    x_peak, x_rms : float
        The carrier's largest ``|x|`` and RMS displacement (relative to the ground), m.
    acceleration_peak, acceleration_rms : float
        The carrier's largest and RMS absolute acceleration, m/s^2.
    eta_max : float
        The ball's largest ``|eta|``, rad (NaN without a ball).
    mu_max : float
        The largest friction ratio pure rolling needs (NaN for the linear model; for the
        sliding model, the largest the contact carries).
    normal_min : float
        The smallest normal reaction per ball weight (NaN for the linear model).
    """

    x_peak: float
    x_rms: float
    acceleration_peak: float
    acceleration_rms: float
    eta_max: float = math.nan
    mu_max: float = math.nan
    normal_min: float = math.nan


def _peaks(x, acceleration, eta=None, mu=None, normal=None):
    def peak(v):
        return math.nan if v is None else float(np.max(np.abs(v)))

    return ResponsePeaks(
        x_peak=peak(x),
        x_rms=float(np.sqrt(np.mean(x**2))),
        acceleration_peak=peak(acceleration),
        acceleration_rms=float(np.sqrt(np.mean(acceleration**2))),
        eta_max=peak(eta),
        mu_max=peak(mu),
        normal_min=math.nan if normal is None else float(np.min(normal)),
    )


@dataclass(frozen=True)
class Response(Outcome):
    """The carrier and the ball under a record, from :func:`response_to` or
    :func:`linear_response_to`.

    Attributes
    ----------
    record : Record
    t : ndarray
        Sample times, s (the record's steps, on to the end of the run or the event).
    x, eta : ndarray
        The carrier's displacement (relative to the ground) and the ball's angle, m, rad.
    absolute_acceleration : ndarray
        The carrier's absolute acceleration (x'' + a_g on a moving ground), m/s^2.
    mu : ndarray or None
        The friction ratio pure rolling needs, (6.7) (nonlinear model only; the sliding
        model's is the ratio the contact carries, ``|R_tau| / R_N``).
    normal : ndarray or None
        The normal reaction per ball weight, (6.4) (nonlinear model only).
    status : str
        ``"ok"``, ``"equator"`` or ``"detached"`` (the ball left the model's
        domain: the samples stop there) or ``"solver_failed"``.
    message : str
        A sentence on the outcome.
    model : str
        ``"nonlinear"``, ``"linear"`` or ``"sliding"``
        (:func:`bva_lib.sliding.sliding.sliding_response_to`).
    """

    record: Record = field(repr=False)
    t: np.ndarray = field(repr=False)
    x: np.ndarray = field(repr=False)
    eta: np.ndarray = field(repr=False)
    absolute_acceleration: np.ndarray = field(repr=False)
    mu: np.ndarray | None = field(repr=False)
    normal: np.ndarray | None = field(repr=False)
    status: str
    message: str
    model: str

    @property
    def valid(self):
        """True when the whole run stayed inside the model's domain."""
        return self.status == OK

    @property
    def peaks(self):
        """:class:`ResponsePeaks` over the run; all NaN when it left the model's domain
        or failed (the figures before the event would understate the response)."""
        if not self.valid:
            return ResponsePeaks(*[math.nan] * 4)
        return _peaks(self.x, self.absolute_acceleration, self.eta, self.mu, self.normal)

    def slides_at(self, mu_available):
        """The first sample time (s) at which rolling needs more friction than
        ``mu_available`` (> 0): the ball slides there and the rolling model no longer
        holds. None if it never does (nonlinear model only)."""
        mu_available = validation.real("mu_available", mu_available, low=0.0, low_open=True)
        if self.mu is None:
            raise ValueError("slides_at needs the nonlinear model's friction (response_to)")
        over = np.flatnonzero(~(self.mu <= mu_available))  # NaN: no friction suffices
        return None if over.size == 0 else float(self.t[over[0]])


def _times(record, tail, params):
    tail = (
        (3 * 2 * math.pi / params.omega0)
        if tail is None
        else validation.real("tail", tail, low=0.0, unit="s")
    )
    count = int(math.ceil((record.duration + tail) / record.dt - 1e-9)) + 1
    return np.arange(count) * record.dt


def _check_record(record):
    if not isinstance(record, Record):
        raise ValueError(f"record must be a Record, got {record!r:.80}")
    return record


def checked_run_arguments(params, record, y0, rtol, atol, tail):
    """The arguments of a run under ``record`` checked: the record, the initial state, the
    tolerances (``atol`` by default scaled to the record, as :func:`response_to` says)
    and the sample times."""
    record = _check_record(record)
    y0 = check_start_state(y0)
    rtol = validation.real("rtol", rtol, low=0.0, low_open=True)
    if atol is None:  # a record of zeros: the scale of a unit record
        atol = 1e-3 * rtol * (record.peak or 1.0) / params.omega0**2
    atol = validation.real("atol", atol, low=0.0, low_open=True)
    return record, y0, rtol, atol, _times(record, tail, params)


def response_to(params, record, *, tail=None, y0=(0.0, 0.0, 0.0, 0.0), rtol=1e-10, atol=None):
    """The nonlinear rolling model under ``record``.

    Parameters
    ----------
    params : Params
        The system; its harmonic force ``f0`` is left out (only the record loads it).
    record : Record
    tail : float, optional
        How long to follow the free motion after the record ends, s (>= 0; default three
        periods 2 pi / omega0, where a tall tower's peak can still come).
    y0 : sequence of 4 floats
        The initial state (relative to the ground), default rest.
    rtol, atol : float
        The integration's tolerances (> 0); the absolute one by default ``1e-3 rtol``
        times the carrier's static displacement under the record's peak,
        ``peak / omega0^2``, so that a weak record is integrated as accurately as a strong
        one. Every step of the integrator ends at the next sample at the latest, so that it
        integrates a smooth right-hand side.

    Returns
    -------
    Response
        Sampled at the record's steps.
    """
    record, y0, rtol, atol, t = checked_run_arguments(params, record, y0, rtol, atol, tail)
    still = dataclasses.replace(params, f0=0.0)
    constants = kernels.parameters(still, params.omega0, record=record.kernel_record())

    def model(time, y):
        return kernels.accelerations(kernels.ROLLING, constants, float(time), np.asarray(y))

    events = domain_events(lambda time, y: model(time, y)[3])
    run = integrate(
        None,
        (0.0, float(t[-1])),
        y0,
        events=events,
        rtol=rtol,
        atol=atol,
        t_eval=t,
        kernel=(kernels.ROLLING, constants),
        breaks=record.dt,
    )  # every step ends at the next sample
    status = SOLVER_FAILED if run.status == FAILED else run.status
    t, y = run.t, run.y
    value = record.at(t)
    ground = value if record.kind == GROUND else 0.0
    force = value if record.kind == FORCE else 0.0
    x_dd, _, mu, normal, _ = along_trajectory(still, params.omega0, t, y, ground, force)
    absolute = x_dd + ground
    if status == OK:
        message = f"{record.name}: inside the model's domain to t = {t[-1]:.6g} s"
    else:
        message = f"{record.name}: {run.message}"
    return Response(
        record=record,
        t=t,
        x=y[0],
        eta=y[2],
        absolute_acceleration=absolute,
        mu=mu,
        normal=normal,
        status=status,
        message=message,
        model="nonlinear",
    )


def linear_response_to(params, record, *, tail=None):
    """The linearised model under ``record``: the state-space solution for the
    piecewise-linear input (``scipy.signal.lsim``, exact for it).

    With ``dataclasses.replace(params, nu=0)`` this is the carrier without the ball.

    Parameters
    ----------
    params : Params
    record : Record
    tail : float, optional
        As in :func:`response_to`.

    Returns
    -------
    Response
        ``mu`` and ``normal`` None; always ``"ok"`` (the linear model has no
        domain limit: compare its ``eta`` with the nonlinear one).
    """
    record = _check_record(record)
    t = _times(record, tail, params)
    load = ground_load(params) if record.kind == GROUND else LOAD
    a, b = state_space(params, load=load)
    value = record.at(t)
    from scipy.signal import lsim  # here: importing scipy.signal costs 0.4 s at start-up

    _, _, y = lsim((a, b, np.eye(4), np.zeros((4, 1))), value, t, interp=True)
    y = y.T
    absolute = (a @ y)[2] + b[2, 0] * value + (value if record.kind == GROUND else 0.0)
    return Response(
        record=record,
        t=t,
        x=y[0],
        eta=y[1],
        absolute_acceleration=absolute,
        mu=None,
        normal=None,
        status=OK,
        message=f"{record.name}: linear model",
        model="linear",
    )


def check_seed(seed):
    """``seed`` as an int >= 0 (NumPy integers accepted), else a ValueError naming it."""
    if not isinstance(seed, int | np.integer) or isinstance(seed, bool | np.bool_):
        raise ValueError(f"seed must be an integer >= 0, got {seed!r}")
    if seed < 0:
        raise ValueError(f"seed = {seed!r} is out of range: need seed >= 0")
    return int(seed)


def representation_frequencies(duration, dt, cutoff=None):
    """The grid of the spectral representation, its arguments checked.

    Parameters
    ----------
    duration : float
        The record's length, s (> 0).
    dt : float
        The step, s (> 0, at most duration / 2).
    cutoff : float, optional
        The highest frequency, rad/s (default the Nyquist frequency pi / dt).

    Returns
    -------
    steps : int
        The samples, ``round(duration / dt)``.
    omega : ndarray
        The frequencies ``(k - 1/2) d_omega`` up to the cutoff, rad/s.
    d_omega : float
        ``pi / (steps dt)``, rad/s.
    """
    duration = validation.real("duration", duration, low=0.0, low_open=True, unit="s")
    dt = validation.real("dt", dt, low=0.0, high=duration / 2, low_open=True, unit="s")
    nyquist = math.pi / dt
    cutoff = (
        nyquist
        if cutoff is None
        else validation.real("cutoff", cutoff, low=0.0, high=nyquist, low_open=True, unit="rad/s")
    )
    steps = int(round(duration / dt))
    d_omega = math.pi / (steps * dt)
    count = max(1, int(cutoff / d_omega))
    return steps, (np.arange(count) + 0.5) * d_omega, d_omega


def spectral_sample(density, *, duration, seed, dt, cutoff=None):
    """A seeded sample of a stationary process with the one-sided spectrum ``density``.

    ``a(t) = sum_k sqrt(2 S(omega_k) d_omega) cos(omega_k t + phi_k)`` at the times
    ``t_j = j dt`` of the N = round(duration / dt) samples, with frequencies
    ``omega_k = (k - 1/2) d_omega`` up to the cutoff, ``d_omega = pi / (N dt)`` (the sum
    does not repeat within the record) and phases uniform on [0, 2 pi) drawn by
    ``numpy.random.default_rng`` from ``seed``. Its variance is ``sum S(omega_k)
    d_omega``, the midpoint rule of the spectrum's integral up to the cutoff. The same
    arguments give the same samples, bit for bit (with the same NumPy).

    Parameters
    ----------
    density : callable
        ``density(omega)``: the one-sided spectral density at an array of frequencies
        (rad/s), (unit)^2 / (rad/s).
    duration : float
        The record's length, s (> 0).
    seed : int
        The phases' seed (>= 0).
    dt : float
        The step, s (> 0, at most duration / 2).
    cutoff : float, optional
        The highest frequency, rad/s (default the Nyquist frequency pi / dt).

    Returns
    -------
    ndarray
        The samples at t = 0, dt, ... (``round(duration / dt)`` of them).
    """
    steps, omega, d_omega = representation_frequencies(duration, dt, cutoff)
    seed = check_seed(seed)
    values = np.asarray(density(omega), dtype=float)
    if not np.all(np.isfinite(values) & (values >= 0)):
        raise ValueError("density must give finite values >= 0 at every frequency")
    amplitude = np.sqrt(2 * values * d_omega)
    phase = np.random.default_rng(seed).uniform(0.0, 2 * math.pi, omega.size)
    count = omega.size
    # the sum at t_j = j dt by one FFT: omega_k t_j = 2 pi k j / (2 N) + d_omega t_j / 2
    size = max(2 * steps, count)
    total = np.fft.ifft(amplitude * np.exp(1j * phase), n=size)[:steps] * size
    j = np.arange(steps)
    return np.real(total * np.exp(0.5j * d_omega * dt * j))
