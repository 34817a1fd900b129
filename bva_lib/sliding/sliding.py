"""When rolling fails: the ball may slide in its cavity (Coulomb friction, stick-slip).

The rolling model treats "no sliding" as a constraint. Here the ball's spin is
a degree of freedom of its own, u = r phi_dot (m/s, the spin's speed at the
ball's surface), and the contact obeys Coulomb's law with a static coefficient
``mu_s`` and a kinetic coefficient ``mu_k <= mu_s``:

- **stick** (rolling): the slip velocity v = rbar eta_dot + u is zero and the
  friction force is whatever rolling needs, R_tau = -0.4 m rbar eta'', as long as
  ``|R_tau|`` <= mu_s R_N;
- **slip**: R_tau = -mu_k R_N sign(v), opposing the slip, and the spin follows
  0.4 u' = R_tau / m.

Both modes close the same free equations of carrier and ball centre, with the
normal force (6.4) unchanged; they are defined once, in
:mod:`bva_lib.dynamics.model` (:func:`~bva_lib.dynamics.model.free_equations`,
:func:`~bva_lib.dynamics.model.scalar_rhs` with ``slip=``), and taken from there.

Stick turns into slip when ``|R_tau|`` reaches mu_s R_N; slip turns into stick when
v reaches zero and rolling then needs no more than mu_s R_N (otherwise the ball
slips on, in the direction the friction cannot hold). Both transitions are
integration events, located exactly; so are the cavity's equator and
detachment, which end the integration as in :func:`bva_lib.simulate`.

The ball radius drops out: the spin enters only through u.
"""

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from ..compiled import kernels
from ..compiled.integrate import FAILED, integrate
from ..dynamics.model import scalar_rhs
from ..numerics.settle import settle
from ..rolling.domain import check_start_contact, check_start_state, domain_events, positive
from ..rolling.orbits import periodic_minimum
from ..rolling.records import GROUND, Response, checked_run_arguments
from ..rolling.steady import SteadyState
from ..system import validation
from ..system.constants import SPIN_INERTIA
from ..system.outcome import (
    DETACHED,
    DOMAIN_EXITS,
    EQUATOR,
    NOT_CONVERGED,
    OK,
    SOLVER_FAILED,
    Outcome,
)

__all__ = [
    "SlidingSimulation",
    "SlidingSteadyState",
    "simulate_sliding",
    "steady_state_sliding",
    "sliding_energy",
    "sliding_power",
    "SlidingResponse",
    "sliding_response_to",
]

STICK = 0  # modes: 0 stick, +1 slipping forward (v > 0), -1 slipping backward (v < 0)


def _check_friction(mu_s, mu_k):
    mu_s = validation.real("mu_s", mu_s, low=0.0)
    mu_k = validation.real("mu_k", mu_k, low=0.0)
    if mu_k > mu_s:
        raise ValueError(f"need 0 <= mu_k <= mu_s, got mu_k = {mu_k!r} > mu_s = {mu_s!r}")
    return mu_s, mu_k


def _models(params, omega, mu_k, record=None):
    """The model's equations by mode: rolling (stick) and slipping either way (+1, -1),
    under the sampled load ``record`` (of :func:`bva_lib.compiled.kernels.parameters`)."""
    return {
        STICK: scalar_rhs(params, omega, record=record),
        1: scalar_rhs(params, omega, slip=mu_k, record=record),
        -1: scalar_rhs(params, omega, slip=-mu_k, record=record),
    }


def _mode_after_stick_ends(models, mu_s, t, y):
    """Stick if rolling needs no more than mu_s R_N, else the slip direction."""
    _, _, tangential, normal = models[STICK](t, y)
    if abs(tangential) <= mu_s * normal:
        return STICK
    return -1 if tangential > 0 else 1  # friction opposes slip: R_tau = -mu_k R_N sign(v)


def _segment(
    params, omega, models, mode, t_span, y, *, options, frictionless, mu_s, mu_k, record=None
):
    """Integrate one mode until its end (a transition or a domain limit) or t_span[1].

    Under a ``record``, every step ends at the record's next sample (its grid from the
    record's start, wherever the segment starts)."""
    rbar, model = params.rbar, models[mode]
    kind = kernels.STICK if mode == STICK else kernels.SLIP
    kernel = (
        kind,
        kernels.parameters(params, omega, slip=mode * mu_k, mu_s=mu_s, mode=mode, record=record),
    )
    if record is not None:
        options = {**options, "breaks": record[2], "break_origin": record[1]}

    def rhs(t, z):
        x_dd, eta_dd, tangential, _ = model(t, z)
        return [z[1], x_dd, z[3], eta_dd, tangential / SPIN_INERTIA]

    events = domain_events(lambda t, z: model(t, z)[3])
    if not frictionless:
        if mode == STICK:

            def switch(t, z):
                _, _, tangential, normal = model(t, z)
                return mu_s * normal - abs(tangential)

        else:

            def switch(t, z):
                return mode * (rbar * z[3] + z[4])  # the slip velocity falls to zero

        events["switch"] = (switch, "")
    return integrate(rhs, t_span, y, events=events, kernel=kernel, **options)


@dataclass(frozen=True)
class SlidingSimulation(Outcome):
    """A trajectory of the sliding model, from :func:`simulate_sliding`.

    Attributes
    ----------
    t : ndarray
        Sample times, s.
    y : ndarray, shape (5, len(t))
        ``(x, x_dot, eta, eta_dot, u)``: as in the rolling model, plus the spin speed
        u = r phi_dot at the ball's surface, m/s.
    slipping : ndarray of bool
        The ball slides at the sample.
    slip_velocity : ndarray
        v = rbar eta_dot + u, m/s (0 while rolling).
    x_ddot, eta_ddot : ndarray
        Accelerations, m/s^2 and rad/s^2.
    normal, tangential : ndarray
        Contact forces per ball weight, R_N / (m g) and R_tau / (m g).
    transitions : list of (float, str)
        Times and kinds of the mode changes: "slip" or "stick".
    status : str
        "ok", "equator", "detached" or "solver_failed".
    message : str
        A sentence on how the integration ended.
    t_event : float or None
        When the integration stopped early, s.
    """

    params: object
    omega: float
    mu_s: float
    mu_k: float
    t: np.ndarray
    y: np.ndarray
    slipping: np.ndarray
    slip_velocity: np.ndarray
    x_ddot: np.ndarray
    eta_ddot: np.ndarray
    normal: np.ndarray
    tangential: np.ndarray
    transitions: list
    status: str
    message: str
    t_event: float | None
    segments: list = field(repr=False)

    x = property(lambda self: self.y[0], doc="Carrier displacement, m.")
    eta = property(lambda self: self.y[2], doc="Ball angle, rad.")
    spin = property(lambda self: self.y[4], doc="Spin speed u = r phi_dot, m/s.")

    @property
    def valid(self):
        """True when the trajectory stayed inside the model's domain."""
        return self.status == OK

    @property
    def left_domain(self):
        """True when the ball left the model's domain (equator or detachment)."""
        return self.status in DOMAIN_EXITS

    def resample(self, t):
        """The same trajectory sampled at times ``t`` (s) from the dense output."""
        t = np.asarray(t, dtype=float)
        if t.min() < self.segments[0][0] or t.max() > self.segments[-1][1]:
            raise ValueError("resample: times outside the simulated span")
        return _sampled(
            self.params,
            self.omega,
            self.mu_s,
            self.mu_k,
            self.segments,
            t,
            transitions=self.transitions,
            status=self.status,
            message=self.message,
            t_event=self.t_event,
        )


@dataclass(frozen=True)
class _Hybrid(Outcome):
    """The segments of a stick-slip integration and how it ended."""

    segments: list
    transitions: list
    status: str
    message: str
    t_event: float | None
    y: np.ndarray
    mode: int


def _hybrid(params, omega, t_span, y, mode, *, mu_s, mu_k, options, max_transitions, record=None):
    """Integrate through mode changes from state ``y`` in ``mode`` over ``t_span``."""
    models = _models(params, omega, mu_k, record)
    frictionless = mu_s == 0 and mu_k == 0
    t, t_end = t_span
    segments, transitions = [], []
    if mode == STICK and mu_s > 0:
        mode = _mode_after_stick_ends(models, mu_s, t, y)
        if mode != STICK:
            transitions.append((t, "slip"))
    elif mu_s == 0:
        mode = 1  # frictionless: the "slip" equations with zero friction
    while True:
        run = _segment(
            params,
            omega,
            models,
            mode,
            (t, t_end),
            y,
            options=options,
            frictionless=frictionless,
            mu_s=mu_s,
            mu_k=mu_k,
            record=record,
        )
        t_stop = run.end
        segments.append((t, t_stop, run.solution, mode))
        y = np.array(run.solution(t_stop))
        if run.status in (EQUATOR, DETACHED, FAILED):
            status = SOLVER_FAILED if run.status == FAILED else run.status
            return _Hybrid(segments, transitions, status, run.message, t_stop, y, mode)
        if run.status == OK or t_stop >= t_end:
            message = f"completed: t = {t_stop:.6g} s, {len(transitions)} stick-slip transitions"
            return _Hybrid(segments, transitions, OK, message, None, y, mode)
        t = t_stop
        if mode == STICK:
            tangential = models[STICK](t, y)[2]
            mode = -1 if tangential > 0 else 1
            transitions.append((t, "slip"))
        else:
            y[4] = -params.rbar * y[3]  # v = 0 exactly at the event
            new = _mode_after_stick_ends(models, mu_s, t, y)
            if new == STICK:
                transitions.append((t, "stick"))
            mode = new
        if len(transitions) > max_transitions:
            message = f"more than {max_transitions} stick-slip transitions (chattering)"
            return _Hybrid(segments, transitions, SOLVER_FAILED, message, t, y, mode)


def _describe(params, omega, mu_s, mu_k, segments, t, record=None):
    """Sample the segments at times t: states, accelerations, forces, mode."""
    models = _models(params, omega, mu_k, record)
    y = np.empty((5, len(t)))
    out = np.empty((5, len(t)))  # x_dd, eta_dd, tangential, normal, slipping
    index = np.searchsorted([s[1] for s in segments], t, side="left")
    index = np.minimum(index, len(segments) - 1)
    for k, (_, _, solution, mode) in enumerate(segments):
        mask = index == k
        if not mask.any():
            continue
        states = solution(t[mask])
        if mode == STICK:
            states[4] = -params.rbar * states[3]
        y[:, mask] = states
        model = models[mode]
        for j, i in enumerate(np.flatnonzero(mask)):
            x_dd, eta_dd, tangential, normal = model(t[i], states[:, j])
            out[:, i] = (x_dd, eta_dd, tangential, normal, mode != STICK)
    return y, out


def _start(params, y4, spin0):
    """The initial state with the spin (default rolling, -rbar eta_dot) and its mode."""
    spin = -params.rbar * y4[3] if spin0 is None else validation.real("spin0", spin0)
    slip = params.rbar * y4[3] + spin
    mode = STICK if slip == 0 else (1 if slip > 0 else -1)
    return np.append(y4, spin), mode


def simulate_sliding(
    params,
    omega,
    t_end,
    mu_s,
    mu_k,
    y0=(0.0, 0.0, 0.0, 0.0),
    spin0=None,
    *,
    rtol=1e-10,
    atol=1e-12,
    method="DOP853",
    samples_per_period=100,
    max_transitions=100000,
):
    """Integrate the sliding model with exact stick-slip transitions.

    Parameters
    ----------
    params : Params
    omega : float
        Forcing frequency, rad/s (> 0).
    t_end : float
        End time, s (> 0).
    mu_s, mu_k : float
        Static and kinetic friction coefficients, 0 <= mu_k <= mu_s.
    y0 : sequence of 4 floats
        Initial ``(x, x_dot, eta, eta_dot)``, ``|eta|`` < pi/2; default rest.
    spin0 : float, optional
        Initial spin speed u = r phi_dot, m/s; default -rbar eta_dot (rolling).
    rtol, atol, method, samples_per_period
        As in :func:`bva_lib.simulate`.
    max_transitions : int
        Guard against endless chattering.

    Returns
    -------
    SlidingSimulation
    """
    omega = positive("omega", omega)
    t_end = positive("t_end", t_end)
    mu_s, mu_k = _check_friction(mu_s, mu_k)
    y4 = check_start_state(y0)
    check_start_contact(params, omega, y4)
    samples_per_period = validation.count("samples_per_period", samples_per_period, 2)
    options = {"rtol": positive("rtol", rtol), "atol": positive("atol", atol), "method": method}
    max_transitions = validation.count("max_transitions", max_transitions, 1)
    y, mode = _start(params, y4, spin0)
    run = _hybrid(
        params,
        omega,
        (0.0, t_end),
        y,
        mode,
        mu_s=mu_s,
        mu_k=mu_k,
        options=options,
        max_transitions=max_transitions,
    )
    end = t_end if run.t_event is None else run.t_event
    count = max(2, int(math.ceil(end * omega / (2 * math.pi) * samples_per_period)) + 1)
    t = np.linspace(0.0, end, count)
    return _sampled(
        params,
        omega,
        mu_s,
        mu_k,
        run.segments,
        t,
        transitions=run.transitions,
        status=run.status,
        message=run.message,
        t_event=run.t_event,
    )


def _sampled(params, omega, mu_s, mu_k, segments, t, *, transitions, status, message, t_event):
    states, out = _describe(params, omega, mu_s, mu_k, segments, t)
    return SlidingSimulation(
        params=params,
        omega=omega,
        mu_s=mu_s,
        mu_k=mu_k,
        t=t,
        y=states,
        slipping=out[4].astype(bool),
        slip_velocity=params.rbar * states[3] + states[4],
        x_ddot=out[0],
        eta_ddot=out[1],
        normal=out[3] / params.g,
        tangential=out[2] / params.g,
        transitions=transitions,
        status=status,
        message=message,
        t_event=t_event,
        segments=segments,
    )


@dataclass(frozen=True)
class SlidingResponse(Response):
    """The carrier and the ball under a record when the ball may slide, from
    :func:`sliding_response_to`.

    The attributes of :class:`bva_lib.rolling.records.Response`, with ``mu`` the
    friction ratio the contact carries, ``|R_tau| / R_N`` (at most ``mu_s`` while the
    ball rolls, ``mu_k`` while it slides), plus:

    Attributes
    ----------
    mu_s, mu_k : float
        The static and kinetic friction coefficients.
    y : ndarray, shape (5, len(t))
        The states ``(x, x_dot, eta, eta_dot, u)`` (relative to the ground), u = r phi_dot
        the spin's speed at the ball's surface, m/s.
    slipping : ndarray of bool
        The ball slides at the sample.
    slip_velocity : ndarray
        v = rbar eta_dot + u, m/s (0 while rolling).
    tangential : ndarray
        The friction force per ball weight, R_tau / (m g) (opposing v while sliding).
    transitions : list of (float, str)
        Times (s) and kinds ("slip" or "stick") of the mode changes.
    """

    mu_s: float = 0.0
    mu_k: float = 0.0
    y: np.ndarray = field(default=None, repr=False)
    slipping: np.ndarray = field(default=None, repr=False)
    slip_velocity: np.ndarray = field(default=None, repr=False)
    tangential: np.ndarray = field(default=None, repr=False)
    transitions: list = field(default_factory=list, repr=False)

    spin = property(lambda self: self.y[4], doc="Spin speed u = r phi_dot, m/s.")

    @property
    def slip_fraction(self):
        """The share of the samples at which the ball slides."""
        return float(np.mean(self.slipping)) if self.slipping.size else math.nan

    @property
    def first_slip(self):
        """The first time the ball slides, s (None if it rolls throughout)."""
        slips = [time for time, kind in self.transitions if kind == "slip"]
        return slips[0] if slips else None

    def slides_at(self, mu_available):
        """Not defined here: the ball's sliding is computed (``first_slip``)."""
        raise ValueError(
            "slides_at is for the rolling model's response; a sliding "
            "response says when the ball slides: first_slip"
        )


def sliding_response_to(
    params,
    record,
    mu_s,
    mu_k,
    *,
    tail=None,
    y0=(0.0, 0.0, 0.0, 0.0),
    spin0=None,
    rtol=1e-10,
    atol=None,
    max_transitions=100000,
):
    """The sliding model under ``record``: rolling while friction holds the ball, Coulomb
    sliding when it does not, with exact stick-slip transitions.

    The equations of :func:`simulate_sliding` with the record's term (the ground's
    acceleration or a force per carrier mass, as in
    :func:`bva_lib.rolling.records.response_to`); every step of every segment ends at
    the record's next sample, counted from the record's start.

    Parameters
    ----------
    params : Params
        The system; its harmonic force ``f0`` is left out.
    record : Record
    mu_s, mu_k : float
        Static and kinetic friction coefficients, 0 <= mu_k <= mu_s.
    tail, y0, rtol, atol
        As in :func:`bva_lib.rolling.records.response_to`.
    spin0 : float, optional
        Initial spin speed u = r phi_dot, m/s; default -rbar eta_dot (rolling).
    max_transitions : int
        Guard against endless chattering.

    Returns
    -------
    SlidingResponse
        Sampled at the record's steps, up to the end or to the event that ended the run
        (the cavity's equator, detachment).
    """
    record, y4, rtol, atol, t = checked_run_arguments(params, record, y0, rtol, atol, tail)
    mu_s, mu_k = _check_friction(mu_s, mu_k)
    max_transitions = validation.count("max_transitions", max_transitions, 1)
    y, mode = _start(params, y4, spin0)
    still = dataclasses.replace(params, f0=0.0)
    omega, load = params.omega0, record.kernel_record()
    options = {"rtol": rtol, "atol": atol, "method": "DOP853"}
    run = _hybrid(
        still,
        omega,
        (0.0, float(t[-1])),
        y,
        mode,
        mu_s=mu_s,
        mu_k=mu_k,
        options=options,
        max_transitions=max_transitions,
        record=load,
    )
    if run.t_event is not None:
        t = t[t <= run.t_event]
    states, out = _describe(still, omega, mu_s, mu_k, run.segments, t, record=load)
    ground = record.at(t) if record.kind == GROUND else 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        carried = np.abs(out[2]) / out[3]
    status = run.status
    if status == OK:
        message = (
            f"{record.name}: inside the model's domain to t = {t[-1]:.6g} s, "
            f"{len(run.transitions)} stick-slip transitions"
        )
    else:
        message = f"{record.name}: {run.message}"
    return SlidingResponse(
        record=record,
        t=t,
        x=states[0],
        eta=states[2],
        absolute_acceleration=out[0] + ground,
        mu=carried,
        normal=out[3] / params.g,
        status=status,
        message=message,
        model="sliding",
        mu_s=mu_s,
        mu_k=mu_k,
        y=states,
        slipping=out[4].astype(bool),
        slip_velocity=params.rbar * states[3] + states[4],
        tangential=out[2] / params.g,
        transitions=run.transitions,
    )


@dataclass(frozen=True)
class SlidingSteadyState(Outcome):
    """The periodic steady state of the sliding model from rest, from :func:`steady_state_sliding`.

    Attributes mirror :class:`bva_lib.SteadyState` (``status``, ``message``, ``valid``,
    ``converged``, ``detached``, ``equator``, ``left_domain``, ``solver_failed``), plus
    ``slipping`` (bool samples over the period), ``slip_fraction`` (share of the
    period spent slipping) and ``spin`` (u = r phi_dot, m/s).
    """

    omega: float
    period: float
    t: np.ndarray
    x: np.ndarray
    eta: np.ndarray
    spin: np.ndarray
    slipping: np.ndarray
    normal: np.ndarray
    x_amplitude: float
    eta_amplitude: float
    slip_fraction: float
    normal_min: float
    status: str
    message: str
    periods: int
    t_event: float | None
    distance: float

    valid = SteadyState.valid
    converged = SteadyState.converged
    detached = SteadyState.detached
    equator = SteadyState.equator
    left_domain = SteadyState.left_domain
    solver_failed = SteadyState.solver_failed


def steady_state_sliding(
    params,
    omega,
    mu_s,
    mu_k,
    *,
    tol=1e-7,
    max_periods=3000,
    chunk=20,
    rtol=1e-10,
    atol=1e-12,
    method="DOP853",
    samples=2048,
):
    """Periodic steady state of the sliding model reached from rest.

    Convergence as in :func:`bva_lib.steady_state` (the same helper,
    :func:`bva_lib.numerics.settle.settle`): the state (x, x_dot, eta, eta_dot, u)
    sampled once per period, the distance to the periodic orbit estimated from the
    contraction of successive changes, below ``tol``.

    Returns
    -------
    SlidingSteadyState
        With NaN numbers and ``status`` and ``message`` saying why if the ball leaves
        the model's domain on the way or the integration fails.
    """
    omega = positive("omega", omega)
    mu_s, mu_k = _check_friction(mu_s, mu_k)
    tol = positive("tol", tol)
    options = {"rtol": positive("rtol", rtol), "atol": positive("atol", atol), "method": method}
    if tol < 10 * rtol:
        raise ValueError(f"tol = {tol!r} must be at least 10 rtol = {10 * rtol!r}")
    max_periods = validation.count("max_periods", max_periods, 20)
    chunk = validation.count("chunk", chunk, 2)
    samples = validation.count("samples", samples, 16)
    period = 2 * math.pi / omega

    def no_numbers(status, message, periods, t_event):
        nan, empty = math.nan, np.array([])
        series = dict.fromkeys(("t", "x", "eta", "spin", "slipping", "normal"), empty)
        return SlidingSteadyState(
            omega=omega,
            period=period,
            **series,
            x_amplitude=nan,
            eta_amplitude=nan,
            slip_fraction=nan,
            normal_min=nan,
            status=status,
            message=message,
            periods=periods,
            t_event=t_event,
            distance=nan,
        )

    def advance(state, first, n):
        y, mode = state
        t0 = first * period
        run = _hybrid(
            params,
            omega,
            (t0, t0 + n * period),
            y,
            mode,
            mu_s=mu_s,
            mu_k=mu_k,
            options=options,
            max_transitions=10**6,
        )
        if run.status != OK:
            return run.status, run.message, run.t_event, None, None, state
        boundaries = t0 + period * np.arange(n + 1)
        samples_k, _ = _describe(params, omega, mu_s, mu_k, run.segments, boundaries)
        fine, _ = _describe(
            params,
            omega,
            mu_s,
            mu_k,
            run.segments,
            np.linspace(boundaries[0], boundaries[-1], 64 * n),
        )
        return OK, run.message, None, samples_k.T, np.ptp(fine, axis=1), (run.y, run.mode)

    settled = settle(advance, (np.zeros(5), STICK), tol=tol, max_periods=max_periods, chunk=chunk)
    if settled.status not in (OK, NOT_CONVERGED):
        return no_numbers(settled.status, settled.message, settled.periods, settled.t_event)
    periods, (y, mode) = settled.periods, settled.state
    t0 = periods * period
    run = _hybrid(
        params,
        omega,
        (t0, t0 + period),
        y,
        mode,
        mu_s=mu_s,
        mu_k=mu_k,
        options=options,
        max_transitions=10**6,
    )
    if run.status != OK:
        return no_numbers(run.status, run.message, periods, run.t_event)
    t = t0 + np.linspace(0.0, period, samples + 1)
    states, out = _describe(params, omega, mu_s, mu_k, run.segments, t)
    slipping = out[4].astype(bool)
    normal = out[3] / params.g
    normal_min = periodic_minimum(normal[:-1])
    if normal_min <= 0:
        message = (
            f"the normal reaction falls to {normal_min:.3g} m g <= 0 within the steady period: "
            "the ball detaches (6.8), outside the model"
        )
        return no_numbers(DETACHED, message, periods, None)
    return SlidingSteadyState(
        omega=omega,
        period=period,
        t=t,
        x=states[0],
        eta=states[2],
        spin=states[4],
        slipping=slipping,
        normal=normal,
        x_amplitude=_half_range(states[0][:-1]),
        eta_amplitude=_half_range(states[2][:-1]),
        slip_fraction=float(np.mean(slipping[:-1])),
        normal_min=normal_min,
        status=settled.status,
        message=settled.message,
        periods=periods,
        t_event=None,
        distance=float(settled.distance),
    )


def _half_range(periodic_samples):
    """Half peak-to-peak of a sampled periodic signal, extremes refined by parabolas."""
    return (-periodic_minimum(-periodic_samples) - periodic_minimum(periodic_samples)) / 2


def sliding_energy(params, y):
    """Mechanical energy per carrier mass with the spin as its own degree of freedom, J/kg.

    e = (1 + nu)/2 x'^2 - nu rbar cos(eta) x' eta' + nu rbar^2 eta'^2 / 2 + 0.2 nu u^2
        + omega0^2 x^2 / 2 + nu g rbar (1 - cos eta)

    (With u = -rbar eta', the rolling case, it equals :func:`bva_lib.energy`.)
    """
    x, xd, eta, etad, u = (np.asarray(v, dtype=float) for v in y)
    p = params
    kinetic = (1 + p.nu) / 2 * xd**2 - p.nu * p.rbar * np.cos(eta) * xd * etad
    kinetic = kinetic + p.nu * p.rbar**2 * etad**2 / 2 + 0.2 * p.nu * u**2
    return kinetic + p.omega0**2 * x**2 / 2 + p.nu * p.g * p.rbar * 2 * np.sin(eta / 2) ** 2


def sliding_power(simulation):
    """Input, damper and friction power per carrier mass along a :class:`SlidingSimulation`, W/kg.

    Returns
    -------
    input_power, damper_power, friction_power : ndarray
        d(energy)/dt = input - damper - friction; friction = -nu R_tau v / m >= 0.
    """
    p, s = simulation.params, simulation
    xd, etad = s.y[1], s.y[3]
    input_power = p.f0 * np.sin(s.omega * s.t) * xd
    damper = 2 * p.n_x * xd**2 + 2 * p.n_eta * p.nu * p.rbar**2 * etad**2
    friction = -p.nu * s.tangential * p.g * s.slip_velocity
    return input_power, damper, friction
