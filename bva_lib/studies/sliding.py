"""When rolling fails: the ball may slide in its cavity (Coulomb friction, stick-slip).

The rolling model treats "no sliding" as a constraint. Here the ball's spin is
a degree of freedom of its own, u = r phi_dot (m/s, the spin's speed at the
ball's surface), and the contact obeys Coulomb's law with a static coefficient
``mu_s`` and a kinetic coefficient ``mu_k <= mu_s``:

- **stick** (rolling): the slip velocity v = rbar eta_dot + u is zero and the
  friction force is whatever rolling needs, R_tau = -0.4 m rbar eta'', as long as
  |R_tau| <= mu_s R_N;
- **slip**: R_tau = -mu_k R_N sign(v), opposing the slip, with the equations

      (1 + nu) x'' - nu rbar cos(eta) eta'' = f0 sin(omega t) - 2 n_x x' - omega0^2 x
                                             - nu rbar sin(eta) eta'^2          (4.13)
      rbar eta'' = R_tau / m - g sin(eta) + x'' cos(eta) - 2 n_eta rbar eta'  (ball centre)
      0.4 u'     = R_tau / m                                                 (ball spin)

  with R_N / m = g cos(eta) + x'' sin(eta) + rbar eta'^2 (6.4) unchanged.

Stick turns into slip when |R_tau| reaches mu_s R_N; slip turns into stick when
v reaches zero and rolling then needs no more than mu_s R_N (otherwise the ball
slips on, in the direction the friction cannot hold). Both transitions are
integration events, located exactly; so are the cavity's equator and
detachment, which end the integration as in :mod:`bva_lib.simulate`.

The ball radius drops out: the spin enters only through u.
"""

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp

from .response import _refined_min
from .steady import (
    _MESSAGES,
    COMPLETED,
    DETACHED,
    EQUATOR,
    _check_contact,
    _check_count,
    _check_positive,
    _check_state,
    _distance_to_orbit,
    _scalar_rhs,
)

__all__ = [
    "SlidingSimulation",
    "SlidingSteadyState",
    "simulate_sliding",
    "steady_state_sliding",
    "sliding_energy",
    "sliding_power",
]

STICK = 0  # modes: 0 stick, +1 slipping forward (v > 0), -1 slipping backward (v < 0)


def _check_friction(mu_s, mu_k):
    for name, value in (("mu_s", mu_s), ("mu_k", mu_k)):
        if not isinstance(value, int | float | np.floating | np.integer) or isinstance(
            value, bool
        ):
            raise ValueError(f"{name} must be a real number >= 0, got {value!r}")
        if not math.isfinite(value) or value < 0:
            raise ValueError(f"{name} must be finite and >= 0, got {value!r}")
    if mu_k > mu_s:
        raise ValueError(f"need 0 <= mu_k <= mu_s, got mu_k = {mu_k!r} > mu_s = {mu_s!r}")
    return float(mu_s), float(mu_k)


def _slip_accelerations(params, mu_k, sign, t, y, omega):
    """x'', eta'', u' and R_N/m while slipping with slip direction ``sign``."""
    p = params
    x, xd, eta, etad, _ = y
    s, c = math.sin(eta), math.cos(eta)
    sm = sign * mu_k
    b1 = (
        p.f0 * math.sin(omega * t) - 2 * p.n_x * xd - p.omega0**2 * x - p.nu * p.rbar * s * etad**2
    )
    b2 = -sm * (p.g * c + p.rbar * etad**2) - p.g * s - 2 * p.n_eta * p.rbar * etad
    a11, a12 = 1 + p.nu, -p.nu * p.rbar * c
    a21, a22 = -(c - sm * s), p.rbar
    det = a11 * a22 - a12 * a21
    x_dd = (b1 * a22 - a12 * b2) / det
    eta_dd = (a11 * b2 - a21 * b1) / det
    normal = p.g * c + x_dd * s + p.rbar * etad**2
    return x_dd, eta_dd, -sm * normal / 0.4, normal


def _stick_forces(params, rolling, t, y):
    """Rolling accelerations and the friction and normal forces per ball mass they need."""
    x_dd, eta_dd = rolling(t, y[:4])[1::2]
    eta, etad = y[2], y[3]
    normal = params.g * math.cos(eta) + x_dd * math.sin(eta) + params.rbar * etad**2
    return x_dd, eta_dd, -0.4 * params.rbar * eta_dd, normal


def _mode_after_stick_ends(params, rolling, mu_s, t, y):
    """Stick if rolling needs no more than mu_s R_N, else the slip direction."""
    _, _, tangential, normal = _stick_forces(params, rolling, t, y)
    if abs(tangential) <= mu_s * normal:
        return STICK
    return -1 if tangential > 0 else 1  # friction opposes slip: R_tau = -mu_k R_N sign(v)


def _segment(params, omega, mu_s, mu_k, mode, t_span, y, rtol, atol, method, rolling):
    """Integrate one mode until its end (a transition or a domain limit) or t_span[1]."""
    rbar = params.rbar

    if mode == STICK:

        def rhs(t, z):
            dz = rolling(t, z[:4])
            return [*dz, -rbar * dz[3]]

        def switch(t, z):
            _, _, tangential, normal = _stick_forces(params, rolling, t, z)
            return mu_s * normal - abs(tangential)

        def detach(t, z):
            return _stick_forces(params, rolling, t, z)[3]

    else:

        def rhs(t, z):
            x_dd, eta_dd, u_dot, _ = _slip_accelerations(params, mu_k, mode, t, z, omega)
            return [z[1], x_dd, z[3], eta_dd, u_dot]

        def switch(t, z):
            return rbar * z[3] + z[4]  # slip velocity

        def detach(t, z):
            return _slip_accelerations(params, mu_k, mode, t, z, omega)[3]

    def equator(t, z):
        return math.pi / 2 - abs(z[2])

    events = [equator, detach]
    for event in events:
        event.terminal, event.direction = True, -1
    frictionless = mu_s == 0 and mu_k == 0
    if not frictionless:
        switch.terminal = True
        switch.direction = -1 if mode == STICK else -mode
        events.append(switch)
    result = solve_ivp(rhs, t_span, y, method=method, rtol=rtol, atol=atol, events=events,
                       dense_output=True)  # fmt: skip
    if result.status < 0:
        raise RuntimeError(f"integration failed: {result.message}")
    ends = [float(times[0]) if len(times) else math.inf for times in result.t_events]
    names = [EQUATOR, DETACHED, "switch"][: len(ends)]
    first = int(np.argmin(ends)) if ends else 0
    outcome = names[first] if ends and math.isfinite(ends[first]) else COMPLETED
    return result, outcome


@dataclass(frozen=True)
class SlidingSimulation:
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
        "completed", "equator" or "detached".
    t_event : float or None
        When the model's domain was left, s.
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
    t_event: float | None
    segments: list = field(repr=False)

    x = property(lambda self: self.y[0], doc="Carrier displacement, m.")
    eta = property(lambda self: self.y[2], doc="Ball angle, rad.")
    spin = property(lambda self: self.y[4], doc="Spin speed u = r phi_dot, m/s.")

    @property
    def valid(self):
        """True when the trajectory stayed inside the model's domain."""
        return self.status == COMPLETED

    @property
    def message(self):
        """A sentence on how the integration ended."""
        if self.valid:
            return (f"completed: t = {self.t[-1]:.6g} s, {len(self.transitions)} stick-slip "
                    "transitions")  # fmt: skip
        return _MESSAGES[self.status].format(t=self.t_event)

    def resample(self, t):
        """The same trajectory sampled at times ``t`` (s) from the dense output."""
        t = np.asarray(t, dtype=float)
        if t.min() < self.segments[0][0] or t.max() > self.segments[-1][1]:
            raise ValueError("resample: times outside the simulated span")
        return _sampled(self.params, self.omega, self.mu_s, self.mu_k, self.segments, t,
                        self.transitions, self.status, self.t_event)  # fmt: skip


def _hybrid(params, omega, mu_s, mu_k, t_span, y, mode, rtol, atol, method, max_transitions):
    """Integrate through mode changes; returns segments, transitions, status, t_event, y, mode."""
    rolling = _scalar_rhs(params, omega)
    t, t_end = t_span
    segments, transitions = [], []
    if mode == STICK and mu_s > 0:
        mode = _mode_after_stick_ends(params, rolling, mu_s, t, y)
        if mode != STICK:
            transitions.append((t, "slip"))
    elif mu_s == 0:
        mode = 1  # frictionless: the "slip" equations with zero friction
    while True:
        result, outcome = _segment(params, omega, mu_s, mu_k, mode, (t, t_end), y, rtol, atol,
                                   method, rolling)  # fmt: skip
        t_stop = float(result.t[-1])
        segments.append((t, t_stop, result.sol, mode))
        y = np.array(result.y[:, -1])
        if outcome in (EQUATOR, DETACHED):
            return segments, transitions, outcome, t_stop, y, mode
        if outcome == COMPLETED or t_stop >= t_end:
            return segments, transitions, COMPLETED, None, y, mode
        t = t_stop
        if mode == STICK:
            _, _, tangential, _ = _stick_forces(params, rolling, t, y)
            mode = -1 if tangential > 0 else 1
            transitions.append((t, "slip"))
        else:
            y[4] = -params.rbar * y[3]  # v = 0 exactly at the event
            new = _mode_after_stick_ends(params, rolling, mu_s, t, y)
            if new == STICK:
                transitions.append((t, "stick"))
            mode = new
        if len(transitions) > max_transitions:
            raise RuntimeError(f"more than {max_transitions} stick-slip transitions")


def _describe(params, omega, mu_s, mu_k, segments, t):
    """Sample the segments at times t: states, accelerations, forces, mode."""
    rolling = _scalar_rhs(params, omega)
    y = np.empty((5, len(t)))
    out = np.empty((5, len(t)))  # x_dd, eta_dd, tangential, normal, slipping
    index = np.searchsorted([s[1] for s in segments], t, side="left")
    index = np.minimum(index, len(segments) - 1)
    for k, (_, _, solution, mode) in enumerate(segments):
        mask = index == k
        if not mask.any():
            continue
        states = solution(t[mask])
        y[:, mask] = states
        for j, i in enumerate(np.flatnonzero(mask)):
            z = states[:, j]
            if mode == STICK:
                z[4] = -params.rbar * z[3]
                y[4, i] = z[4]
                x_dd, eta_dd, tangential, normal = _stick_forces(params, rolling, t[i], z)
            else:
                x_dd, eta_dd, u_dot, normal = _slip_accelerations(params, mu_k, mode, t[i], z,
                                                                  omega)  # fmt: skip
                tangential = 0.4 * u_dot
            out[:, i] = (x_dd, eta_dd, tangential, normal, mode != STICK)
    return y, out


def simulate_sliding(params, omega, t_end, mu_s, mu_k, y0=(0.0, 0.0, 0.0, 0.0), spin0=None, *,
                     rtol=1e-10, atol=1e-12, method="DOP853", samples_per_period=100,
                     max_transitions=100000):  # fmt: skip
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
        Initial ``(x, x_dot, eta, eta_dot)``, |eta| < pi/2; default rest.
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
    omega = _check_positive("omega", omega)
    t_end = _check_positive("t_end", t_end)
    mu_s, mu_k = _check_friction(mu_s, mu_k)
    y4 = _check_state(y0)
    _check_contact(params, omega, y4)
    samples_per_period = _check_count("samples_per_period", samples_per_period, 2)
    spin = -params.rbar * y4[3] if spin0 is None else float(spin0)
    if not math.isfinite(spin):
        raise ValueError(f"spin0 must be finite, got {spin0!r}")
    y = np.append(y4, spin)
    rolling_start = spin == -params.rbar * y4[3]
    mode = STICK if rolling_start else (1 if params.rbar * y4[3] + spin > 0 else -1)
    segments, transitions, status, t_event, _, _ = _hybrid(
        params, omega, mu_s, mu_k, (0.0, t_end), y, mode, rtol, atol, method, max_transitions
    )
    end = t_end if t_event is None else t_event
    count = max(2, int(math.ceil(end * omega / (2 * math.pi) * samples_per_period)) + 1)
    t = np.linspace(0.0, end, count)
    return _sampled(params, omega, mu_s, mu_k, segments, t, transitions, status, t_event)


def _sampled(params, omega, mu_s, mu_k, segments, t, transitions, status, t_event):
    states, out = _describe(params, omega, mu_s, mu_k, segments, t)
    return SlidingSimulation(
        params, omega, mu_s, mu_k, t, states, out[4].astype(bool),
        params.rbar * states[3] + states[4], out[0], out[1], out[3] / params.g,
        out[2] / params.g, transitions, status, t_event, segments,
    )  # fmt: skip


@dataclass(frozen=True)
class SlidingSteadyState:
    """The periodic steady state of the sliding model from rest, from :func:`steady_state_sliding`.

    Attributes mirror :class:`bva_lib.SteadyState`, plus ``slipping`` (bool samples over
    the period), ``slip_fraction`` (share of the period spent slipping) and ``spin``.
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


def steady_state_sliding(params, omega, mu_s, mu_k, *, tol=1e-7, max_periods=3000, chunk=20,
                         rtol=1e-10, atol=1e-12, method="DOP853", samples=2048):  # fmt: skip
    """Periodic steady state of the sliding model reached from rest.

    Convergence as in :func:`bva_lib.steady_state`: the state (x, x_dot, eta,
    eta_dot, u) sampled once per period, the distance to the periodic orbit
    estimated from the contraction of successive changes, below ``tol``.

    Returns
    -------
    SlidingSteadyState
        With NaN numbers and ``detached`` or ``equator`` set if the ball leaves the
        model's domain on the way.
    """
    omega = _check_positive("omega", omega)
    mu_s, mu_k = _check_friction(mu_s, mu_k)
    tol = _check_positive("tol", tol)
    if tol < 10 * rtol:
        raise ValueError(f"tol = {tol!r} must be at least 10 rtol = {10 * rtol!r}")
    max_periods = _check_count("max_periods", max_periods, 20)
    chunk = _check_count("chunk", chunk, 2)
    samples = _check_count("samples", samples, 16)
    period = 2 * math.pi / omega
    y, mode = np.zeros(5), STICK
    history, distance, converged, periods = [], math.inf, False, 0
    nan = math.nan

    def left(status, t_event):
        empty = np.array([])
        return SlidingSteadyState(
            omega, period, empty, empty, empty, empty, empty, empty, nan, nan, nan, nan,
            status == DETACHED, status == EQUATOR, False, periods, t_event, nan,
        )  # fmt: skip

    while periods < max_periods and not converged:
        n = min(chunk, max_periods - periods)
        t0 = periods * period
        segments, _, status, t_event, y, mode = _hybrid(
            params, omega, mu_s, mu_k, (t0, t0 + n * period), y, mode, rtol, atol, method, 10**6
        )
        if status != COMPLETED:
            return left(status, t_event)
        boundaries = t0 + period * np.arange(n + 1)
        samples_k, _ = _describe(params, omega, mu_s, mu_k, segments, boundaries)
        fine, _ = _describe(params, omega, mu_s, mu_k, segments,
                            np.linspace(boundaries[0], boundaries[-1], 64 * n))  # fmt: skip
        scale = np.ptp(fine, axis=1)
        scale = np.where(scale > 0, scale, 1.0)
        history.extend(np.max(np.abs(np.diff(samples_k, axis=1)) / scale[:, None], axis=0))
        periods += n
        distance = _distance_to_orbit(history)
        converged = distance < tol or max(history[-chunk:]) < 1e-2 * tol
    t0 = periods * period
    segments, _, status, t_event, _, _ = _hybrid(
        params, omega, mu_s, mu_k, (t0, t0 + period), y, mode, rtol, atol, method, 10**6
    )
    if status != COMPLETED:
        return left(status, t_event)
    t = t0 + np.linspace(0.0, period, samples + 1)
    states, out = _describe(params, omega, mu_s, mu_k, segments, t)
    slipping = out[4].astype(bool)
    normal = out[3] / params.g
    normal_min = _refined_min(normal[:-1])
    return SlidingSteadyState(
        omega, period, t, states[0], states[2], states[4], slipping, normal,
        _half_range(states[0][:-1]), _half_range(states[2][:-1]),
        float(np.mean(slipping[:-1])), normal_min, normal_min <= 0, False, converged, periods,
        None, float(distance),
    )  # fmt: skip


def _half_range(periodic_samples):
    """Half peak-to-peak of a sampled periodic signal, extremes refined by parabolas."""
    return (-_refined_min(-periodic_samples) - _refined_min(periodic_samples)) / 2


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
    return kinetic + p.omega0**2 * x**2 / 2 + p.nu * p.g * p.rbar * (1 - np.cos(eta))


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
