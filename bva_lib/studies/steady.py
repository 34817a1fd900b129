"""Time integration of the nonlinear model and its periodic steady state.

:func:`simulate` integrates (4.13)-(4.14) from a given state; :func:`steady_state`
integrates from rest, as the paper does, until the state sampled once per
forcing period stops changing, and then describes one period of the periodic
motion: amplitudes, the friction needed for pure rolling (6.7) and the normal
reaction (6.4).

The model holds while the ball stays below the cavity's equator
(``|eta|`` < pi/2) and pressed against its surface (R_N > 0). Both limits are
integration events: when one is reached the integration stops there and the
result says which and when, instead of returning numbers outside the model.
"""

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import minimize_scalar

from ..faces.progress import progress as progress_bar
from ..solvers.integrate import COMPLETED, FAILED, integrate
from ..solvers.settle import CONVERGED, NOT_CONVERGED, settle
from ..system import kernels, validation
from ..system.contact import required_friction
from ..system.model import accelerations, contact_forces, scalar_rhs

__all__ = [
    "Simulation",
    "SteadyState",
    "SteadyStateSweep",
    "simulate",
    "steady_state",
    "steady_state_sweep",
    "domain_events",
    "detachment_threshold",
]

EQUATOR, DETACHED, SOLVER_FAILED = "equator", "detached", "solver_failed"
LEFT_DOMAIN = (EQUATOR, DETACHED)
MESSAGES = {
    EQUATOR: "the ball reached the cavity's equator |eta| = pi/2 at t = {t:#.4g} s: "
    "outside the model",
    DETACHED: "the normal reaction fell to zero at t = {t:#.4g} s: the ball detaches (6.8), "
    "outside the model",
}


def _first_order(accelerations_of):
    """The solve_ivp right-hand side (x', x'', eta', eta'') from a scalar model function."""

    def rhs(t, y):
        x_dd, eta_dd = accelerations_of(t, y)[:2]
        return [y[1], x_dd, y[3], eta_dd]

    return rhs


def domain_events(contact_of):
    """The model's domain limits as events for :func:`bva_lib.solvers.integrate.integrate`.

    Parameters
    ----------
    contact_of : callable
        ``contact_of(t, y)`` returns the normal force per ball mass at the state y.

    Returns
    -------
    dict
        ``{"equator": ..., "detached": ...}``: ``|eta|`` reaching pi/2 and the normal
        reaction reaching zero, with their messages.
    """

    def equator(t, y):
        return math.pi / 2 - abs(y[2])

    def detach(t, y):
        return contact_of(t, y)

    return {EQUATOR: (equator, MESSAGES[EQUATOR]), DETACHED: (detach, MESSAGES[DETACHED])}


def _rolling_integration(params, omega):
    model = scalar_rhs(params, omega)
    return _first_order(model), domain_events(lambda t, y: model(t, y)[3])


def _check_state(y0):
    y0 = validation.state("y0", y0, 4, "x, x_dot, eta, eta_dot")
    if abs(y0[2]) >= math.pi / 2:
        raise ValueError(f"y0: eta must satisfy |eta| < pi/2 rad, got {y0[2]!r}")
    return y0


def _check_contact(params, omega, y0):
    """The ball must press on the cavity at the start (R_N > 0), or the model does not apply."""
    normal = scalar_rhs(params, omega)(0.0, y0)[3] / params.g
    if normal <= 0:
        raise ValueError(
            f"y0: the normal reaction at the start is {float(normal):.3g} m g <= 0; "
            "the ball is not pressed on the cavity there"
        )


def _positive(name, value):
    return validation.real(name, value, low=0.0, low_open=True)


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
        ``"completed"`` (reached ``t_end``), ``"equator"`` (``|eta|`` reached pi/2),
        ``"detached"`` (R_N reached 0) or ``"solver_failed"`` (the integrator gave up);
        in the last three cases the samples stop there.
    message : str
        A sentence on how the integration ended.
    t_event : float or None
        When the integration stopped early, s.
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
    message: str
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
    def left_domain(self):
        """True when the ball left the model's domain (equator or detachment)."""
        return self.status in LEFT_DOMAIN


def _derived(params, omega, t, y, ground=0.0, force=0.0):
    """Accelerations, friction needed, normal and tangential reactions along samples.

    With a moving ground (``ground``, m/s^2 at the samples) x'' is relative to it and the
    contact takes the absolute acceleration x'' + a_g; ``force`` is a force per carrier
    mass besides the harmonic one (:func:`bva_lib.system.model.free_equations`).
    """
    x_ddot, eta_ddot = accelerations(params, t, y, omega, ground, force)
    q, qd, qdd = (y[0], y[2]), (y[1], y[3]), (x_ddot + ground, eta_ddot)
    normal, tangential = contact_forces(params, q, qd, qdd)
    mu = required_friction(params, y[2], y[3], eta_ddot)
    return x_ddot, eta_ddot, np.atleast_1d(mu), normal, tangential


def _integrate(params, omega, t_span, y0, rtol, atol, method, t_eval=None, compiled=True):
    rhs, events = _rolling_integration(params, omega)
    kernel = (kernels.ROLLING, kernels.parameters(params, omega)) if compiled else None
    run = integrate(rhs, t_span, y0, events=events, rtol=rtol, atol=atol, method=method,
                    t_eval=t_eval, kernel=kernel)  # fmt: skip
    if run.status == FAILED:
        return run, SOLVER_FAILED
    return run, run.status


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
        Initial state ``(x, x_dot, eta, eta_dot)`` in m, m/s, rad, rad/s, ``|eta|`` < pi/2.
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
        The time series; ``status`` and ``message`` say whether the ball left the
        model's domain or the integrator failed.

    Raises
    ------
    ValueError
        For a non-positive or non-finite ``omega``, ``t_end``, ``rtol`` or ``atol``,
        or a ``y0`` that is not 4 finite numbers with ``|eta|`` < pi/2.
    """
    omega = _positive("omega", omega)
    t_end = _positive("t_end", t_end)
    rtol, atol = _positive("rtol", rtol), _positive("atol", atol)
    y0 = _check_state(y0)
    _check_contact(params, omega, y0)
    samples_per_period = validation.count("samples_per_period", samples_per_period, 2)
    run, status = _integrate(params, omega, (0.0, t_end), y0, rtol, atol, method)
    end = t_end if status == COMPLETED else run.end
    count = max(2, int(math.ceil(end * omega / (2 * math.pi) * samples_per_period)) + 1)
    t = np.linspace(0.0, end, count)
    y = run.solution(t)
    x_ddot, eta_ddot, mu, normal, tangential = _derived(params, omega, t, y)
    return Simulation(
        params=params, omega=omega, t=t, y=y, x_ddot=x_ddot, eta_ddot=eta_ddot, mu=mu,
        normal=normal, tangential=tangential, status=status, message=run.message,
        t_event=None if status == COMPLETED else run.end, solution=run.solution,
    )  # fmt: skip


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
    status : str
        ``"converged"``, ``"not_converged"`` (``max_periods`` reached first; the
        numbers describe the last period), ``"equator"`` or ``"detached"`` (the ball
        left the model's domain: no numbers) or ``"solver_failed"`` (the integrator
        gave up: no numbers).
    message : str
        A sentence on the outcome.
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
    status: str
    message: str
    periods: int
    t_event: float | None
    distance: float

    @property
    def valid(self):
        """True when the steady state was computed and lies inside the model's domain."""
        return self.status in (CONVERGED, NOT_CONVERGED)

    @property
    def converged(self):
        """The once-per-period samples stopped changing within ``tol``."""
        return self.status == CONVERGED

    @property
    def detached(self):
        """The normal reaction reached zero (6.8)."""
        return self.status == DETACHED

    @property
    def equator(self):
        """``|eta|`` reached pi/2."""
        return self.status == EQUATOR

    @property
    def left_domain(self):
        """The ball left the model's domain (equator or detachment)."""
        return self.status in LEFT_DOMAIN

    @property
    def solver_failed(self):
        """The integrator gave up; a numerical failure, not a property of the motion."""
        return self.status == SOLVER_FAILED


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


def _no_numbers(omega, period, periods, status, message, t_event):
    """A :class:`SteadyState` without numbers: the ball left the domain or the solver failed."""
    nan, empty = math.nan, np.array([])
    series = dict.fromkeys(("t", "x", "x_dot", "eta", "eta_dot", "x_ddot", "eta_ddot", "mu",
                            "normal"), empty)  # fmt: skip
    return SteadyState(
        omega=omega, period=period, **series, x_amplitude=nan, eta_amplitude=nan, mu_max=nan,
        normal_min=nan, status=status, message=message, periods=periods, t_event=t_event,
        distance=nan,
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
    compiled=True,
):
    """The periodic steady state the system settles into from ``y0`` (default: rest).

    The equations are integrated in chunks of ``chunk`` forcing periods, sampling
    the state once per period (a Poincare map); :func:`bva_lib.solvers.settle.settle`
    estimates the distance to the periodic orbit from the contraction of successive
    changes and stops below ``tol``. Then one more period is integrated and described.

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
        Give up (``status="not_converged"``) after this many periods.
    chunk : int
        Periods per integration call.
    rtol, atol : float
        Integrator tolerances.
    method : str
        :func:`scipy.integrate.solve_ivp` method.
    samples : int
        Samples over the recorded period (extremes are refined between samples).
    compiled : bool
        With ``method="DOP853"``, run the compiled integrator of the model's kernel
        (:mod:`bva_lib.solvers.dop853`, the default); False runs
        :func:`scipy.integrate.solve_ivp` itself, the same algorithm about a hundred
        times slower (the baseline of the benchmarks).

    Returns
    -------
    SteadyState
        If the ball leaves the model's domain on the way (detachment or the
        equator), or the integrator fails, ``status`` and ``message`` say so and the
        numbers are NaN.
    """
    omega = _positive("omega", omega)
    tol = _positive("tol", tol)
    rtol, atol = _positive("rtol", rtol), _positive("atol", atol)
    y = _check_state(y0)
    _check_contact(params, omega, y)
    if tol < 10 * rtol:
        raise ValueError(f"tol = {tol!r} must be at least 10 rtol = {10 * rtol!r}")
    max_periods = validation.count("max_periods", max_periods, 20)
    chunk = validation.count("chunk", chunk, 2)
    samples = validation.count("samples", samples, 16)
    period = 2 * math.pi / omega

    def advance(y, first, n):
        boundaries = period * (first + np.arange(n + 1))
        run, status = _integrate(params, omega, boundaries[[0, -1]], y, rtol, atol, method,
                                 boundaries, compiled)  # fmt: skip
        if status != COMPLETED:
            return status, run.message, run.end, None, None, y
        scale = np.ptp(run.solution(np.linspace(*boundaries[[0, -1]], 64 * n)), axis=1)
        return status, run.message, None, run.y.T, scale, run.y[:, -1]

    settled = settle(advance, y, tol=tol, max_periods=max_periods, chunk=chunk)
    if settled.status not in (CONVERGED, NOT_CONVERGED):
        return _no_numbers(omega, period, settled.periods, settled.status, settled.message,
                           settled.t_event)  # fmt: skip
    periods, y = settled.periods, settled.state
    t0 = periods * period
    t = t0 + np.linspace(0.0, period, samples + 1)
    run, status = _integrate(params, omega, (t0, t0 + period), y, rtol, atol, method,
                             compiled=compiled)  # fmt: skip
    if status != COMPLETED:
        return _no_numbers(omega, period, periods, status, run.message, run.end)
    state = run.solution(t)
    x_ddot, eta_ddot, mu, normal, _ = _derived(params, omega, t, state)

    def derived_at(s, index):
        return _derived(params, omega, np.array([s]), run.solution(s)[:, None])[index][0]

    def state_at(s, row):
        return float(run.solution(s)[row])

    x_max = _refined_extreme(lambda s: state_at(s, 0), t, state[0], +1)
    x_min = _refined_extreme(lambda s: state_at(s, 0), t, state[0], -1)
    eta_max = _refined_extreme(lambda s: state_at(s, 2), t, state[2], +1)
    eta_min = _refined_extreme(lambda s: state_at(s, 2), t, state[2], -1)
    normal_min = _refined_extreme(lambda s: derived_at(s, 3), t, normal, -1)
    if normal_min <= 0:  # between samples of the recorded period
        return _no_numbers(omega, period, periods, DETACHED,
                           f"the normal reaction falls to {normal_min:.3g} m g <= 0 within the "
                           "steady period: the ball detaches (6.8), outside the model",
                           None)  # fmt: skip
    mu_max = _refined_extreme(lambda s: derived_at(s, 2), t, mu, +1)
    series = dict(zip(("x", "x_dot", "eta", "eta_dot"), state, strict=True))
    return SteadyState(
        omega=omega, period=period, t=t, **series, x_ddot=x_ddot, eta_ddot=eta_ddot, mu=mu,
        normal=normal, x_amplitude=(x_max - x_min) / 2, eta_amplitude=(eta_max - eta_min) / 2,
        mu_max=mu_max, normal_min=normal_min, status=settled.status, message=settled.message,
        periods=periods, t_event=None, distance=float(settled.distance),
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
    status : ndarray of str
        ``status`` of :class:`SteadyState` at each frequency.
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
    status: np.ndarray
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
        Show a progress bar (``tqdm.auto``: a widget in Jupyter, text elsewhere; none while
        the book is built).
    **options
        Passed to :func:`steady_state` (``tol``, ``rtol``, ...).

    Returns
    -------
    SteadyStateSweep
    """
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    frequencies = omega
    if progress:
        frequencies = progress_bar(omega, desc="steady states", unit="frequency")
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
        status=column("status", object),
        converged=column("converged", bool),
        periods=column("periods", int),
    )


def detachment_threshold(params, omega, high_g, *, xtol=1e-4, **options):
    """The force level (in g) above which the ball detaches on the way from rest at ``omega``.

    Bisection on the force between the system's own ``f0 / g`` and ``high_g``, each trial
    a :func:`steady_state` from rest.

    Parameters
    ----------
    params : Params
    omega : float
        Forcing frequency, rad/s.
    high_g : float
        An upper force level, as a multiple of g, at which the ball should detach.
    xtol : float
        Bisection tolerance, in g.
    **options
        Passed to :func:`steady_state`.

    Returns
    -------
    float
        The threshold in g; NaN when the ball already detaches at the system's force,
        or still does not at ``high_g`` (no threshold in between).
    """
    from scipy.optimize import bisect

    low = params.f0 / params.g
    high_g = validation.real("high_g", high_g, low=low, low_open=True)

    def detaches(force_g):
        forced = dataclasses.replace(params, f0=force_g * params.g)
        return steady_state(forced, omega, **options).detached

    if detaches(low) or not detaches(high_g):
        return math.nan
    return float(bisect(lambda s: 0.5 - detaches(s), low, high_g, xtol=xtol))


# --- Windows and thresholds from the system's own time scales ------------------------------

__all__ += ["decay_time", "TimeWindow", "transient_window", "ForceThreshold", "domain_threshold"]


def decay_time(params):
    """The slowest decay time of the linearised free motion about rest, s.

    The free motion of the linearised system (:func:`bva_lib.system.model.linearisation`)
    is a sum of modes decaying like exp(-sigma_k t); the transient from rest dies out on
    the slowest of them, 1 / min(sigma_k). For a lightly damped system that is far longer
    than a forcing period, which sets how long a time history from rest must be.

    Parameters
    ----------
    params : Params

    Returns
    -------
    float
        1 / min(sigma_k), s; ``inf`` if some mode is undamped.
    """
    from ..system.model import linearisation

    mass, damping, stiffness, _ = linearisation(params)
    state_matrix = np.block([
        [np.zeros((2, 2)), np.eye(2)],
        [-np.linalg.solve(mass, stiffness), -np.linalg.solve(mass, damping)],
    ])  # fmt: skip
    slowest = float(np.min(-np.linalg.eigvals(state_matrix).real))
    return math.inf if slowest <= 0 else 1.0 / slowest


@dataclass(frozen=True)
class TimeWindow:
    """A time window from rest sized by the system's periods and decay time.

    The result of :func:`transient_window`.

    Attributes
    ----------
    t_end : float
        Length of the window, s.
    period : float
        Forcing period 2 pi / omega, s.
    periods : float
        Forcing periods in the window.
    decay_time : float
        Slowest decay time of the linearised motion (:func:`decay_time`), s.
    decay_times : float
        Decay times the window covers, t_end / decay_time.
    limit : str or None
        ``"min_periods"`` or ``"max_periods"`` when that bound set the length, else None.
    message : str
        A sentence on how the window was chosen, for the book's text.
    """

    t_end: float
    period: float
    periods: float
    decay_time: float
    decay_times: float
    limit: str | None
    message: str


def transient_window(
    params, omega, *, decay_times=12.0, min_periods=20, max_periods=400, significant=2
):
    """A window from rest long enough for the transient to die out, within bounds.

    ``decay_times`` times the slowest decay time of the linearised motion
    (:func:`decay_time`), but at least ``min_periods`` and at most ``max_periods``
    forcing periods 2 pi / omega (the latter bounds the effort for a lightly damped
    system, whose transient lasts thousands of periods).

    Parameters
    ----------
    params : Params
    omega : float
        Forcing frequency, rad/s (> 0).
    decay_times : float
        Decay times the window should cover (> 0). After 12 of them a linear
        transient has fallen to exp(-12), about 6e-6, of its start.
    min_periods, max_periods : float
        Bounds on the window in forcing periods, 0 < min_periods <= max_periods.
    significant : int or None
        Round the window to this many significant digits (a round length for a figure's
        axis; down when ``max_periods`` set it, up when ``min_periods`` did), or None.

    Returns
    -------
    TimeWindow
    """
    omega = _positive("omega", omega)
    decay_times = _positive("decay_times", decay_times)
    min_periods = _positive("min_periods", min_periods)
    max_periods = validation.real("max_periods", max_periods, low=min_periods)
    period = 2 * math.pi / omega
    tau = decay_time(params)
    wanted = decay_times * tau
    t_end, limit = wanted, None
    if not wanted >= min_periods * period:  # also an infinite decay time: capped below
        t_end, limit = min_periods * period, "min_periods"
    if not t_end <= max_periods * period:
        t_end, limit = max_periods * period, "max_periods"
    if significant is not None:
        significant = validation.count("significant", significant, 1)
        unit = 10.0 ** (math.floor(math.log10(t_end)) + 1 - significant)
        rounding = {"max_periods": math.floor, "min_periods": math.ceil}.get(limit, round)
        t_end = max(rounding(t_end / unit), 1) * unit
    periods, covered = t_end / period, t_end / tau
    text = (
        f"{periods:.0f} forcing periods ({_seconds(t_end)}), {covered:.3g} decay times of the "
        f"linearised motion ({_seconds(tau)} each)"
    )
    if limit == "max_periods":
        text += (
            f"; bounded at {max_periods:g} periods, short of the {decay_times:g} decay times "
            "the transient needs to die out"
        )
    elif limit == "min_periods":
        text += f"; at least {min_periods:g} periods are shown"
    return TimeWindow(t_end=t_end, period=period, periods=periods, decay_time=tau,
                      decay_times=covered, limit=limit, message=text)  # fmt: skip


def _seconds(t):
    """A duration for the book's text: 3 significant digits, no exponent."""
    return f"{t:.0f} s" if t >= 100 else f"{t:.3g} s"


@dataclass(frozen=True)
class ForceThreshold:
    """The force above which the ball leaves the model's domain from rest, from
    :func:`domain_threshold`.

    Attributes
    ----------
    force_g : float
        The threshold as a multiple of g; NaN when there is none in ``[low_g, high_g]``.
    low_g, high_g : float
        The range searched, multiples of g (``low_g`` is the system's own force).
    status : str
        ``"found"``; ``"at_low"`` (the ball already leaves the domain at ``low_g``);
        ``"not_reached"`` (it stays inside up to ``high_g``); or ``"solver_failed"``
        (a trial failed numerically, so nothing can be said).
    limit : str or None
        How the ball leaves the domain just above the threshold (or at ``low_g`` for
        ``"at_low"``): ``"detached"`` (the normal reaction reaches zero, (6.8)) or
        ``"equator"`` (``|eta|`` reaches pi/2); None when it does not.
    message : str
        A sentence on the outcome, for the book's text.
    trials : int
        Steady states computed.
    unsettled : int
        Trials that stayed inside the domain but had not converged within the bound on
        periods; they count as staying inside (the search is then bounded in time too).
    """

    force_g: float
    low_g: float
    high_g: float
    status: str
    limit: str | None
    message: str
    trials: int
    unsettled: int


LIMIT_WORDS = {
    DETACHED: "the ball detaches (6.8)",
    EQUATOR: "the ball reaches the cavity's equator",
}


def domain_threshold(params, omega, high_g, *, relative_tol=1e-3, **options):
    """The force level above which the ball leaves the model's domain on the way from rest.

    Like :func:`detachment_threshold`, a bisection on the force between the system's own
    ``f0 / g`` and ``high_g`` with a :func:`steady_state` from rest at each trial, but
    counting both ways out of the model (detachment and the cavity's equator) and
    saying which, why there is no threshold, and how many trials had not settled
    within the bound on periods (``max_periods`` in ``options``). The bracket is halved
    in the logarithm of the force (the range may span orders of magnitude); leaving the
    domain is taken to be monotonic in the force. It is not quite: close to the threshold
    the transient from rest may detach at one force and not at a slightly larger one (for
    the paper's system at omega2 the outcome alternates within about 0.5 % of the value
    found, 0.995 and 0.998 of it detaching and 0.999 not), so the threshold holds to about
    that width, and the book prints it to three digits.

    Parameters
    ----------
    params : Params
    omega : float
        Forcing frequency, rad/s.
    high_g : float
        Upper force level of the search, a multiple of g, above ``f0 / g``.
    relative_tol : float
        Bisection tolerance relative to the threshold (> 0).
    **options
        Passed to :func:`steady_state` (``max_periods``, ``tol``, ...).

    Returns
    -------
    ForceThreshold
    """
    low = params.f0 / params.g
    high_g = validation.real("high_g", high_g, low=low, low_open=True)
    relative_tol = _positive("relative_tol", relative_tol)
    counts = {"trials": 0, "unsettled": 0}

    def trial(force_g):
        counts["trials"] += 1
        state = steady_state(dataclasses.replace(params, f0=force_g * params.g), omega, **options)
        counts["unsettled"] += state.status == NOT_CONVERGED
        return state.status

    def result(force, status, limit, message):
        return ForceThreshold(force, low, high_g, status, limit, message, **counts)

    where = f"from rest at {omega:.6g} rad/s"
    first = trial(low)
    if first == SOLVER_FAILED:
        return result(math.nan, SOLVER_FAILED, None, f"{where} the integration failed at the "
                      f"system's force {low:.3g} g: no threshold can be given")  # fmt: skip
    if first in LEFT_DOMAIN:
        return result(math.nan, "at_low", first, f"{where} the ball already leaves the model's "
                      f"domain at the system's force {low:.3g} g, where {LIMIT_WORDS[first]}: "
                      "there is no threshold above it")  # fmt: skip
    last = trial(high_g)
    if last == SOLVER_FAILED:
        return result(math.nan, SOLVER_FAILED, None, f"{where} the integration failed at "
                      f"{high_g:.3g} g: no threshold can be given")  # fmt: skip
    if last not in LEFT_DOMAIN:
        return result(math.nan, "not_reached", None, f"{where} the ball stays inside the "
                      f"model's domain (in contact, below the equator) from the system's "
                      f"{low:.3g} g up to {high_g:.3g} g: no threshold in between")  # fmt: skip
    lo, hi, limit = low, high_g, last
    while hi - lo > relative_tol * lo:
        mid = math.sqrt(lo * hi)
        status = trial(mid)
        if status == SOLVER_FAILED:
            return result(math.nan, SOLVER_FAILED, None, f"{where} the integration failed at "
                          f"{mid:.4g} g: no threshold can be given")  # fmt: skip
        if status in LEFT_DOMAIN:
            hi, limit = mid, status
        else:
            lo = mid
    force = math.sqrt(lo * hi)
    message = (
        f"{where} the ball stays inside the model's domain up to {force:.3g} g; above it "
        f"{LIMIT_WORDS[limit]}"
    )
    if counts["unsettled"]:
        message += (
            f" ({counts['unsettled']} of {counts['trials']} trials had not settled within the "
            "bound on periods and count as staying inside)"
        )
    return result(force, "found", limit, message)
