"""Time integration of the nonlinear model and its periodic steady state.

:func:`simulate` integrates (4.13)-(4.14) from a given state; :func:`steady_state`
integrates from rest, as the paper does, until the state sampled once per
forcing period stops changing, and then describes one period of the periodic
motion: amplitudes, the friction needed for pure rolling (6.7) and the normal
reaction (6.4).

The model holds while the ball stays below the cavity's equator
(|eta| < pi/2) and pressed against its surface (R_N > 0). Both limits are
integration events: when one is reached the integration stops there and the
result says which and when, instead of returning numbers outside the model.
"""

import math
import numbers
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import minimize_scalar

from ..system.contact import normal_reaction, required_friction, tangential_reaction
from ..system.model import accelerations

__all__ = [
    "Simulation",
    "SteadyState",
    "SteadyStateSweep",
    "simulate",
    "steady_state",
    "steady_state_sweep",
]

COMPLETED, EQUATOR, DETACHED = "completed", "equator", "detached"
_MESSAGES = {
    EQUATOR: "the ball reached the cavity's equator |eta| = pi/2 at t = {t:.6g} s: "
    "outside the model",
    DETACHED: "the normal reaction fell to zero at t = {t:.6g} s: the ball detaches (6.8), "
    "outside the model",
}


def _scalar_rhs(params, omega):
    """A fast scalar right-hand side (math instead of NumPy) for solve_ivp."""
    p = params
    a11, rbar, nu_rbar = 1 + p.nu, p.rbar, p.nu * p.rbar
    w0_sq, two_nx, two_neta_rbar, g, f0 = p.omega0**2, 2 * p.n_x, 2 * p.n_eta * p.rbar, p.g, p.f0
    sin, cos = math.sin, math.cos

    def rhs(t, y):
        x, xd, eta, etad = y
        s, c = sin(eta), cos(eta)
        b_x = f0 * sin(omega * t) - two_nx * xd - w0_sq * x - nu_rbar * s * etad * etad
        b_eta = two_neta_rbar * etad + g * s
        a12 = -nu_rbar * c
        a22 = -1.4 * rbar
        det = a11 * a22 - a12 * c
        return [xd, (b_x * a22 - a12 * b_eta) / det, etad, (a11 * b_eta - c * b_x) / det]

    return rhs


def _events(params, omega):
    rhs = _scalar_rhs(params, omega)

    def equator(t, y):
        return math.pi / 2 - abs(y[2])

    def detach(t, y):
        return float(normal_reaction(params, y[2], y[3], rhs(t, y)[1]))

    for event in (equator, detach):
        event.terminal = True
        event.direction = -1
    return rhs, [equator, detach]


def _check_positive(name, value):
    if isinstance(value, bool | np.bool_) or not isinstance(value, numbers.Real):
        raise ValueError(f"{name} must be a positive real number, got {value!r}")
    value = float(value)
    if not math.isfinite(value) or value <= 0:
        raise ValueError(f"{name} must be finite and > 0, got {value!r}")
    return value


def _check_count(name, value, minimum):
    if isinstance(value, bool | np.bool_) or not isinstance(value, numbers.Integral):
        raise ValueError(f"{name} must be an integer >= {minimum}, got {value!r}")
    if value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return int(value)


def _check_state(y0):
    y0 = np.asarray(y0, dtype=float)
    if y0.shape != (4,):
        raise ValueError(f"y0 must have 4 entries (x, x_dot, eta, eta_dot), got shape {y0.shape}")
    if not np.all(np.isfinite(y0)):
        raise ValueError(f"y0 must be finite, got {y0.tolist()}")
    if abs(y0[2]) >= math.pi / 2:
        raise ValueError(f"y0: eta must satisfy |eta| < pi/2 rad, got {y0[2]!r}")
    return y0


def _check_contact(params, omega, y0):
    """The ball must press on the cavity at the start (R_N > 0), or the model does not apply."""
    x_ddot = _scalar_rhs(params, omega)(0.0, y0)[1]
    normal = normal_reaction(params, y0[2], y0[3], x_ddot)
    if normal <= 0:
        raise ValueError(
            f"y0: the normal reaction at the start is {float(normal):.3g} m g <= 0; "
            "the ball is not pressed on the cavity there"
        )


@dataclass(frozen=True)
class Simulation:
    """A trajectory of the nonlinear model, from :func:`simulate`.

    Attributes
    ----------
    params : Params
    omega : float
        Forcing frequency, rad/s.
    t : ndarray
        Sample times, s.
    y : ndarray, shape (4, len(t))
        State ``(x, x_dot, eta, eta_dot)`` in m, m/s, rad, rad/s.
    x_ddot, eta_ddot : ndarray
        Accelerations, m/s^2 and rad/s^2.
    mu : ndarray
        Friction ratio needed for pure rolling, (6.7); NaN where R_N <= 0.
    normal : ndarray
        Normal reaction per ball weight, R_N / (m g), (6.4).
    tangential : ndarray
        Tangential reaction per ball weight, R_tau / (m g), (6.5) corrected.
    status : str
        ``"completed"`` (reached ``t_end``), ``"equator"`` (|eta| reached pi/2) or
        ``"detached"`` (R_N reached 0); in the last two cases the samples stop there.
    t_event : float or None
        When the model's domain was left, s.
    solution : OdeSolution
        Dense output of the integration, for evaluation between samples.
    """

    params: object
    omega: float
    t: np.ndarray
    y: np.ndarray
    x_ddot: np.ndarray
    eta_ddot: np.ndarray
    mu: np.ndarray
    normal: np.ndarray
    tangential: np.ndarray
    status: str
    t_event: float | None
    solution: object = field(repr=False)

    x = property(lambda self: self.y[0], doc="Carrier displacement, m.")
    x_dot = property(lambda self: self.y[1], doc="Carrier velocity, m/s.")
    eta = property(lambda self: self.y[2], doc="Ball angle, rad.")
    eta_dot = property(lambda self: self.y[3], doc="Ball angular rate, rad/s.")

    @property
    def valid(self):
        """True when the whole trajectory stayed inside the model's domain."""
        return self.status == COMPLETED

    @property
    def message(self):
        """A sentence on how the integration ended."""
        if self.valid:
            return f"completed: t = {self.t[-1]:.6g} s inside the model's domain"
        return _MESSAGES[self.status].format(t=self.t_event)


def _derived(params, omega, t, y):
    x_ddot, eta_ddot = accelerations(params, t, y, omega)
    mu = required_friction(params, y[2], y[3], eta_ddot)
    normal = normal_reaction(params, y[2], y[3], x_ddot)
    tangential = tangential_reaction(params, y[2], y[3], eta_ddot, x_ddot)
    return x_ddot, eta_ddot, np.atleast_1d(mu), normal, tangential


def _integrate(params, omega, t_span, y0, rtol, atol, method, t_eval=None):
    rhs, events = _events(params, omega)
    result = solve_ivp(
        rhs,
        t_span,
        y0,
        method=method,
        rtol=rtol,
        atol=atol,
        events=events,
        dense_output=True,
        t_eval=t_eval,
    )
    if result.status < 0:
        raise RuntimeError(f"integration failed: {result.message}")
    status, t_event = COMPLETED, None
    for name, times in zip((EQUATOR, DETACHED), result.t_events, strict=True):
        if len(times):
            status, t_event = name, float(times[0])
    return result, status, t_event


def simulate(
    params,
    omega,
    t_end,
    y0=(0.0, 0.0, 0.0, 0.0),
    *,
    rtol=1e-10,
    atol=1e-12,
    method="DOP853",
    samples_per_period=100,
):
    """Integrate the nonlinear equations of motion (4.13)-(4.14).

    Parameters
    ----------
    params : Params
    omega : float
        Forcing frequency, rad/s (> 0).
    t_end : float
        End time, s (> 0); the integration starts at t = 0.
    y0 : sequence of 4 floats
        Initial state ``(x, x_dot, eta, eta_dot)`` in m, m/s, rad, rad/s, |eta| < pi/2.
        Default: rest, the paper's set-up.
    rtol, atol : float
        Tolerances of :func:`scipy.integrate.solve_ivp`.
    method : str
        Integrator of :func:`scipy.integrate.solve_ivp` (default ``"DOP853"``).
    samples_per_period : int
        Output samples per forcing period 2 pi / omega.

    Returns
    -------
    Simulation
        The time series; ``status`` says whether the ball left the model's domain.

    Raises
    ------
    ValueError
        For a non-positive or non-finite ``omega``, ``t_end``, ``rtol`` or ``atol``,
        or a ``y0`` that is not 4 finite numbers with |eta| < pi/2.
    """
    omega = _check_positive("omega", omega)
    t_end = _check_positive("t_end", t_end)
    rtol, atol = _check_positive("rtol", rtol), _check_positive("atol", atol)
    y0 = _check_state(y0)
    _check_contact(params, omega, y0)
    samples_per_period = _check_count("samples_per_period", samples_per_period, 2)
    result, status, t_event = _integrate(params, omega, (0.0, t_end), y0, rtol, atol, method)
    end = t_end if t_event is None else t_event
    count = max(2, int(math.ceil(end * omega / (2 * math.pi) * samples_per_period)) + 1)
    t = np.linspace(0.0, end, count)
    y = result.sol(t)
    x_ddot, eta_ddot, mu, normal, tangential = _derived(params, omega, t, y)
    return Simulation(
        params, omega, t, y, x_ddot, eta_ddot, mu, normal, tangential, status, t_event, result.sol
    )


@dataclass(frozen=True)
class SteadyState:
    """The periodic steady state reached from rest, from :func:`steady_state`.

    Attributes
    ----------
    omega, period : float
        Forcing frequency (rad/s) and period 2 pi / omega (s).
    t : ndarray
        One period of sample times, s (from ``periods`` periods after the start).
    x, x_dot, eta, eta_dot, x_ddot, eta_ddot : ndarray
        The state and accelerations over that period (m, m/s, rad, rad/s, m/s^2, rad/s^2).
    mu : ndarray
        Friction ratio needed for pure rolling over the period, (6.7).
    normal : ndarray
        Normal reaction over the period per ball weight, R_N / (m g).
    x_amplitude : float
        Half the peak-to-peak carrier displacement, m.
    eta_amplitude : float
        Half the peak-to-peak ball angle, rad.
    mu_max : float
        Largest friction ratio over the period; NaN when the ball left the domain.
    normal_min : float
        Smallest normal reaction over the period, in units of m g.
    detached : bool
        The normal reaction reached zero (6.8) before a steady state was reached.
    equator : bool
        |eta| reached pi/2 before a steady state was reached.
    converged : bool
        The once-per-period samples stopped changing within ``tol``.
    periods : int
        Forcing periods integrated before the recorded one.
    t_event : float or None
        When the domain was left, s.
    distance : float
        Estimated distance of the last sampled state from the periodic orbit,
        relative to the motion's amplitude (the convergence measure).
    """

    omega: float
    period: float
    t: np.ndarray
    x: np.ndarray
    x_dot: np.ndarray
    eta: np.ndarray
    eta_dot: np.ndarray
    x_ddot: np.ndarray
    eta_ddot: np.ndarray
    mu: np.ndarray
    normal: np.ndarray
    x_amplitude: float
    eta_amplitude: float
    mu_max: float
    normal_min: float
    detached: bool
    equator: bool
    converged: bool
    periods: int
    t_event: float | None
    distance: float

    @property
    def valid(self):
        """True when the steady state lies inside the model's domain."""
        return not (self.detached or self.equator)

    @property
    def message(self):
        """A sentence on the outcome."""
        if self.detached:
            return _MESSAGES[DETACHED].format(t=self.t_event)
        if self.equator:
            return _MESSAGES[EQUATOR].format(t=self.t_event)
        state = "converged" if self.converged else "NOT converged"
        return f"steady state {state} after {self.periods} periods (distance {self.distance:.1e})"


def _distance_to_orbit(changes, window=20):
    """Distance to the periodic orbit from the last changes d_k of the Poincare samples.

    The contraction rho per period comes from a least-squares fit of log d_k over
    the last ``window`` periods (two beats of a lightly damped mode average out
    better over a longer window); the remaining distance of a geometric series is
    d_k rho / (1 - rho). Infinite while the changes do not decay.
    """
    d = np.maximum(np.asarray(changes[-window:], dtype=float), 1e-300)
    if len(d) < window:
        return math.inf
    slope, intercept = np.polyfit(np.arange(len(d)), np.log(d), 1)
    rho = math.exp(slope)
    if rho >= 1:
        return math.inf
    latest = max(d[-1], math.exp(intercept + slope * (len(d) - 1)))  # measured or fitted
    return latest * rho / (1 - rho)


def _refined_extreme(function, t, values, sign):
    """Refine the extreme (sign=+1 max, -1 min) of a periodic ``function`` near its best sample.

    ``t`` spans one period with t[-1] = t[0] + T; the bracket wraps around the ends.
    """
    t0, period = t[0], t[-1] - t[0]
    n = len(t) - 1  # the last sample repeats the first phase
    i = int(np.nanargmax(sign * values[:n]))
    step = t[1] - t[0]

    def wrapped(s):
        return function(t0 + (s - t0) % period)

    best = minimize_scalar(
        lambda s: -sign * wrapped(s),
        bounds=(t[i] - step, t[i] + step),
        method="bounded",
        options={"xatol": 1e-12},
    )
    return float(max(sign * values[i], -best.fun) * sign)


def _left_domain(omega, period, periods, status, t_event):
    nan = float("nan")
    empty = np.array([])
    return SteadyState(
        omega, period, *([empty] * 9), nan, nan, nan, nan,
        detached=status == DETACHED, equator=status == EQUATOR, converged=False,
        periods=periods, t_event=t_event, distance=nan,
    )  # fmt: skip


def steady_state(
    params,
    omega,
    *,
    y0=(0.0, 0.0, 0.0, 0.0),
    tol=1e-7,
    max_periods=4000,
    chunk=20,
    rtol=1e-10,
    atol=1e-12,
    method="DOP853",
    samples=1024,
):
    """The periodic steady state the system settles into from ``y0`` (default: rest).

    The equations are integrated in chunks of ``chunk`` forcing periods, sampling
    the state once per period (a Poincare map). With d_k the largest change of a
    component between successive samples, relative to that component's range over
    the chunk, and rho the contraction per period fitted to the last ten changes,
    the distance to the periodic orbit is estimated as d_k rho / (1 - rho).
    Integration stops when that estimate is below ``tol`` (or the changes are below
    the integrator's ``rtol``, its noise floor); then one more period is integrated
    and described.

    Parameters
    ----------
    params : Params
    omega : float
        Forcing frequency, rad/s (> 0).
    y0 : sequence of 4 floats
        Initial state, default rest.
    tol : float
        Convergence tolerance on the relative distance to the periodic orbit.
    max_periods : int
        Give up (``converged=False``) after this many periods.
    chunk : int
        Periods per integration call.
    rtol, atol : float
        Integrator tolerances.
    method : str
        :func:`scipy.integrate.solve_ivp` method.
    samples : int
        Samples over the recorded period (extremes are refined between samples).

    Returns
    -------
    SteadyState
        If the ball leaves the model's domain on the way (detachment or the
        equator), the result says so (``detached`` or ``equator``, ``t_event``) and
        its numbers are NaN.
    """
    omega = _check_positive("omega", omega)
    tol = _check_positive("tol", tol)
    rtol, atol = _check_positive("rtol", rtol), _check_positive("atol", atol)
    y = _check_state(y0)
    _check_contact(params, omega, y)
    if tol < 10 * rtol:
        raise ValueError(f"tol = {tol!r} must be at least 10 rtol = {10 * rtol!r}")
    max_periods = _check_count("max_periods", max_periods, 20)
    chunk = _check_count("chunk", chunk, 2)
    samples = _check_count("samples", samples, 16)
    period = 2 * math.pi / omega
    history, distance, converged, periods = [], math.inf, False, 0
    while periods < max_periods and not converged:
        n = min(chunk, max_periods - periods)
        boundaries = period * (periods + np.arange(n + 1))
        result, status, t_event = _integrate(
            params, omega, (boundaries[0], boundaries[-1]), y, rtol, atol, method, boundaries
        )
        if status != COMPLETED:
            return _left_domain(omega, period, periods, status, t_event)
        samples_k = result.y.T  # the state at each period boundary
        periods += n
        y = samples_k[-1]
        scale = np.ptp(result.sol(np.linspace(*boundaries[[0, -1]], 64 * n)), axis=1)
        scale = np.where(scale > 0, scale, 1.0)
        history.extend(np.max(np.abs(np.diff(samples_k, axis=0)) / scale, axis=1))
        distance = _distance_to_orbit(history)
        # converged on the estimate, or when a whole chunk changed by far less than tol
        # (changes at the integrator's noise floor make the fitted contraction meaningless)
        converged = distance < tol or max(history[-chunk:]) < 1e-2 * tol
    t0 = periods * period
    t = t0 + np.linspace(0.0, period, samples + 1)
    result, status, t_event = _integrate(params, omega, (t0, t0 + period), y, rtol, atol, method)
    if status != COMPLETED:
        return _left_domain(omega, period, periods, status, t_event)
    state = result.sol(t)
    x_ddot, eta_ddot, mu, normal, _ = _derived(params, omega, t, state)

    def derived_at(s, index):
        return _derived(params, omega, np.array([s]), result.sol(s)[:, None])[index][0]

    def state_at(s, row):
        return float(result.sol(s)[row])

    x_max = _refined_extreme(lambda s: state_at(s, 0), t, state[0], +1)
    x_min = _refined_extreme(lambda s: state_at(s, 0), t, state[0], -1)
    eta_max = _refined_extreme(lambda s: state_at(s, 2), t, state[2], +1)
    eta_min = _refined_extreme(lambda s: state_at(s, 2), t, state[2], -1)
    normal_min = _refined_extreme(lambda s: derived_at(s, 3), t, normal, -1)
    detached = normal_min <= 0
    mu_max = float("nan") if detached else _refined_extreme(lambda s: derived_at(s, 2), t, mu, +1)
    return SteadyState(
        omega, period, t, *state, x_ddot, eta_ddot, mu, normal,
        x_amplitude=(x_max - x_min) / 2, eta_amplitude=(eta_max - eta_min) / 2,
        mu_max=mu_max, normal_min=normal_min, detached=bool(detached), equator=False,
        converged=converged, periods=periods, t_event=None, distance=float(distance),
    )  # fmt: skip


@dataclass(frozen=True)
class SteadyStateSweep:
    """Steady states from rest over a set of frequencies, from :func:`steady_state_sweep`.

    Attributes
    ----------
    omega : ndarray
        Forcing frequencies, rad/s.
    x_amplitude, eta_amplitude, mu_max, normal_min : ndarray
        As in :class:`SteadyState` (m, rad, dimensionless, units of m g); NaN where
        the ball left the model's domain.
    valid : ndarray of bool
        The motion stayed inside the model's domain.
    converged : ndarray of bool
        The steady state converged within the tolerance.
    periods : ndarray of int
        Periods integrated at each frequency.
    """

    omega: np.ndarray
    x_amplitude: np.ndarray
    eta_amplitude: np.ndarray
    mu_max: np.ndarray
    normal_min: np.ndarray
    valid: np.ndarray
    converged: np.ndarray
    periods: np.ndarray


def steady_state_sweep(params, omega, *, progress=False, **options):
    """:func:`steady_state` at each frequency of ``omega`` (each from rest).

    Parameters
    ----------
    params : Params
    omega : array_like
        Forcing frequencies, rad/s.
    progress : bool
        Show a progress bar (``tqdm.auto``: a widget in Jupyter, text elsewhere).
    **options
        Passed to :func:`steady_state` (``tol``, ``rtol``, ...).

    Returns
    -------
    SteadyStateSweep
    """
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    frequencies = omega
    if progress:
        from tqdm.auto import tqdm

        frequencies = tqdm(omega, desc="steady states", unit="frequency")
    states = [steady_state(params, w, **options) for w in frequencies]

    def column(name, dtype=float):
        return np.array([getattr(state, name) for state in states], dtype=dtype)

    return SteadyStateSweep(
        omega=omega,
        x_amplitude=column("x_amplitude"),
        eta_amplitude=column("eta_amplitude"),
        mu_max=column("mu_max"),
        normal_min=column("normal_min"),
        valid=column("valid", bool),
        converged=column("converged", bool),
        periods=column("periods", int),
    )
