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

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import minimize_scalar

from ..compiled import kernels
from ..compiled.integrate import FAILED, integrate
from ..dynamics.model import scalar_rhs
from ..numerics.settle import settle
from ..system import validation
from ..system.outcome import (
    DETACHED,
    DOMAIN_EXITS,
    EQUATOR,
    NOT_CONVERGED,
    OK,
    SOLVER_FAILED,
    Outcome,
)
from .domain import (
    along_trajectory,
    check_start_contact,
    check_start_state,
    domain_events,
    positive,
)

__all__ = [
    "Simulation",
    "SteadyState",
    "simulate",
    "steady_state",
]


def _first_order(accelerations_of):
    """The solve_ivp right-hand side (x', x'', eta', eta'') from a scalar model function."""

    def rhs(t, y):
        x_dd, eta_dd = accelerations_of(t, y)[:2]
        return [y[1], x_dd, y[3], eta_dd]

    return rhs


def _rolling_integration(params, omega):
    model = scalar_rhs(params, omega)
    return _first_order(model), domain_events(lambda t, y: model(t, y)[3])


@dataclass(frozen=True)
class Simulation(Outcome):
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
        Friction needed for pure rolling, (6.7); NaN where R_N <= 0.
    normal : ndarray
        Normal reaction per ball weight, R_N / (m g), (6.4).
    tangential : ndarray
        Tangential reaction per ball weight, R_tau / (m g), (6.5) corrected.
    status : str
        ``"ok"`` (reached ``t_end``), ``"equator"`` (``|eta|`` reached pi/2),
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
        return self.status == OK

    @property
    def left_domain(self):
        """True when the ball left the model's domain (equator or detachment)."""
        return self.status in DOMAIN_EXITS


def _integrate(params, omega, t_span, y0, rtol, atol, method, t_eval=None, compiled=True):
    rhs, events = _rolling_integration(params, omega)
    kernel = (kernels.ROLLING, kernels.parameters(params, omega)) if compiled else None
    run = integrate(
        rhs,
        t_span,
        y0,
        events=events,
        rtol=rtol,
        atol=atol,
        method=method,
        t_eval=t_eval,
        kernel=kernel,
    )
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
    omega = positive("omega", omega)
    t_end = positive("t_end", t_end)
    rtol, atol = positive("rtol", rtol), positive("atol", atol)
    y0 = check_start_state(y0)
    check_start_contact(params, omega, y0)
    samples_per_period = validation.count("samples_per_period", samples_per_period, 2)
    run, status = _integrate(params, omega, (0.0, t_end), y0, rtol, atol, method)
    end = t_end if status == OK else run.end
    count = max(2, int(math.ceil(end * omega / (2 * math.pi) * samples_per_period)) + 1)
    t = np.linspace(0.0, end, count)
    y = run.solution(t)
    x_ddot, eta_ddot, mu, normal, tangential = along_trajectory(params, omega, t, y)
    return Simulation(
        params=params,
        omega=omega,
        t=t,
        y=y,
        x_ddot=x_ddot,
        eta_ddot=eta_ddot,
        mu=mu,
        normal=normal,
        tangential=tangential,
        status=status,
        message=run.message,
        t_event=None if status == OK else run.end,
        solution=run.solution,
    )


@dataclass(frozen=True)
class SteadyState(Outcome):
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
        Friction needed for pure rolling over the period, (6.7).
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
        ``"ok"``, ``"not_converged"`` (``max_periods`` reached first; the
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
        return self.status in (OK, NOT_CONVERGED)

    @property
    def converged(self):
        """The once-per-period samples stopped changing within ``tol``."""
        return self.status == OK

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
        return self.status in DOMAIN_EXITS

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
    series = dict.fromkeys(
        ("t", "x", "x_dot", "eta", "eta_dot", "x_ddot", "eta_ddot", "mu", "normal"), empty
    )
    return SteadyState(
        omega=omega,
        period=period,
        **series,
        x_amplitude=nan,
        eta_amplitude=nan,
        mu_max=nan,
        normal_min=nan,
        status=status,
        message=message,
        periods=periods,
        t_event=t_event,
        distance=nan,
    )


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
    the state once per period (a Poincare map); :func:`bva_lib.numerics.settle.settle`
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
        (:mod:`bva_lib.compiled.dop853`, the default); False runs
        :func:`scipy.integrate.solve_ivp` itself, the same algorithm about a hundred
        times slower (the baseline of the benchmarks).

    Returns
    -------
    SteadyState
        If the ball leaves the model's domain on the way (detachment or the
        equator), or the integrator fails, ``status`` and ``message`` say so and the
        numbers are NaN.
    """
    omega = positive("omega", omega)
    tol = positive("tol", tol)
    rtol, atol = positive("rtol", rtol), positive("atol", atol)
    y = check_start_state(y0)
    check_start_contact(params, omega, y)
    if tol < 10 * rtol:
        raise ValueError(f"tol = {tol!r} must be at least 10 rtol = {10 * rtol!r}")
    max_periods = validation.count("max_periods", max_periods, 20)
    chunk = validation.count("chunk", chunk, 2)
    samples = validation.count("samples", samples, 16)
    period = 2 * math.pi / omega

    def advance(y, first, n):
        boundaries = period * (first + np.arange(n + 1))
        run, status = _integrate(
            params, omega, boundaries[[0, -1]], y, rtol, atol, method, boundaries, compiled
        )
        if status != OK:
            return status, run.message, run.end, None, None, y
        scale = np.ptp(run.solution(np.linspace(*boundaries[[0, -1]], 64 * n)), axis=1)
        return status, run.message, None, run.y.T, scale, run.y[:, -1]

    settled = settle(advance, y, tol=tol, max_periods=max_periods, chunk=chunk)
    if settled.status not in (OK, NOT_CONVERGED):
        return _no_numbers(
            omega, period, settled.periods, settled.status, settled.message, settled.t_event
        )
    periods, y = settled.periods, settled.state
    t0 = periods * period
    t = t0 + np.linspace(0.0, period, samples + 1)
    run, status = _integrate(
        params, omega, (t0, t0 + period), y, rtol, atol, method, compiled=compiled
    )
    if status != OK:
        return _no_numbers(omega, period, periods, status, run.message, run.end)
    state = run.solution(t)
    x_ddot, eta_ddot, mu, normal, _ = along_trajectory(params, omega, t, state)

    def derived_at(s, index):
        return along_trajectory(params, omega, np.array([s]), run.solution(s)[:, None])[index][0]

    def state_at(s, row):
        return float(run.solution(s)[row])

    x_max = _refined_extreme(lambda s: state_at(s, 0), t, state[0], +1)
    x_min = _refined_extreme(lambda s: state_at(s, 0), t, state[0], -1)
    eta_max = _refined_extreme(lambda s: state_at(s, 2), t, state[2], +1)
    eta_min = _refined_extreme(lambda s: state_at(s, 2), t, state[2], -1)
    normal_min = _refined_extreme(lambda s: derived_at(s, 3), t, normal, -1)
    if normal_min <= 0:  # between samples of the recorded period
        return _no_numbers(
            omega,
            period,
            periods,
            DETACHED,
            f"the normal reaction falls to {normal_min:.3g} m g <= 0 within the "
            "steady period: the ball detaches (6.8), outside the model",
            None,
        )
    mu_max = _refined_extreme(lambda s: derived_at(s, 2), t, mu, +1)
    series = dict(zip(("x", "x_dot", "eta", "eta_dot"), state, strict=True))
    return SteadyState(
        omega=omega,
        period=period,
        t=t,
        **series,
        x_ddot=x_ddot,
        eta_ddot=eta_ddot,
        mu=mu,
        normal=normal,
        x_amplitude=(x_max - x_min) / 2,
        eta_amplitude=(eta_max - eta_min) / 2,
        mu_max=mu_max,
        normal_min=normal_min,
        status=settled.status,
        message=settled.message,
        periods=periods,
        t_event=None,
        distance=float(settled.distance),
    )
