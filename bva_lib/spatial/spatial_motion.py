"""Does the ball stay in its plane? Spatial motion of the ball from a slightly perturbed start.

:func:`simulate_spatial` integrates the spatial equations
(:func:`bva_lib.dynamics.spatial_model.scalar_lagrange_rhs`) and stops, saying so, where the
ball reaches the cavity's equator (polar angle pi/2) or leaves its surface.
:func:`steady_state_spatial` integrates from rest with the ball pushed slightly out of
the plane until the motion settles, and says what it settled into: the planar periodic
orbit, a periodic motion out of the plane, a quasi-periodic one, or none within the
budget. The stability of the planar orbits against such perturbations (their
out-of-plane Floquet multipliers) is part of :func:`bva_lib.frequency_response`.
"""

import math
from dataclasses import dataclass

import numpy as np

from ..compiled import kernels
from ..compiled.integrate import FAILED, integrate
from ..dynamics import spatial_model as spatial
from ..numerics.settle import settle
from ..rolling.orbits import periodic_minimum
from ..rolling.response import frequency_response
from ..system import validation
from ..system.outcome import DETACHED, EQUATOR, OK, SOLVER_FAILED, Outcome

__all__ = [
    "SpatialRun",
    "simulate_spatial",
    "SpatialSteadyState",
    "planar_orbit_start",
    "steady_state_spatial",
    "SpatialChecks",
    "derivation_checks",
    "GrowthCheck",
    "out_of_plane_growth",
]

PLANE_TOLERANCE = 1e-6
"""A settled motion with psi below this (rad) everywhere is back in the plane."""
PLANAR, PERIODIC, SUBHARMONIC = "planar", "periodic", "subharmonic"
QUASI_PERIODIC, NOT_SETTLED = "quasi_periodic", "not_settled"


_MESSAGES = {
    EQUATOR: "the ball reached the cavity's equator (polar angle pi/2) at t = {t:.4g} s: the "
    "model ends there",
    DETACHED: "the normal reaction fell to zero at t = {t:.4g} s: the ball leaves the "
    "bowl's surface, outside the model",
}


def _events(params, omega, direction):
    """Terminal events: the equator (cos eta cos psi = 0) and a normal reaction falling to 0."""
    rhs = spatial.scalar_lagrange_rhs(params, omega, direction=direction)
    p = params

    def equator(t, y):
        return math.cos(y[2]) * math.cos(y[3])

    def contact(t, y):
        # R_N / m = -u . X'' - g u_z + rbar |u'|^2 (u . rho'' = -rbar |u'|^2)
        acc = rhs(t, y)
        se, ce, sp, cp = math.sin(y[2]), math.cos(y[2]), math.sin(y[3]), math.cos(y[3])
        speed2 = (cp * y[6]) ** 2 + y[7] ** 2
        return (se * cp * acc[4] - sp * acc[5] + p.g * ce * cp + p.rbar * speed2) / p.g

    return {EQUATOR: (equator, _MESSAGES[EQUATOR]), DETACHED: (contact, _MESSAGES[DETACHED])}


@dataclass(frozen=True)
class SpatialRun(Outcome):
    """A spatial simulation, from :func:`simulate_spatial`.

    Attributes
    ----------
    t : ndarray
        Times, s.
    y : ndarray, shape (8, n)
        ``(x, y, eta, psi, x', y', eta', psi')`` in m, m, rad, rad and rates.
    status : str
        ``"ok"``, ``"equator"``, ``"detached"`` or ``"failed"``.
    message : str
        A sentence on how it ended.
    """

    t: np.ndarray
    y: np.ndarray
    status: str
    message: str

    @property
    def valid(self):
        """The run stayed inside the model's domain to its end."""
        return self.status == OK


def _start(params, start, perturbation):
    state = (
        np.zeros(8)
        if start is None
        else validation.state(
            "start", start, 8, ("x", "y", "eta", "psi", "x_dot", "y_dot", "eta_dot", "psi_dot")
        )
    )
    state = np.array(state, dtype=float)
    state[3] += validation.real("perturbation", perturbation, unit="rad")
    if not spatial.carrier_moves_in_y(params):
        state[1] = state[5] = 0.0
    return state


def _run(params, omega, direction, y0, t0, t1, samples, rtol, atol):
    rhs = spatial.scalar_lagrange_rhs(params, omega, direction=direction)
    t_eval = np.linspace(t0, t1, samples) if samples else None
    kernel = (kernels.SPATIAL, kernels.spatial_parameters(params, omega, direction=direction))
    outcome = integrate(
        rhs,
        (t0, t1),
        y0,
        events=_events(params, omega, direction),
        t_eval=t_eval,
        rtol=rtol,
        atol=atol,
        kernel=kernel,
    )
    return outcome


def simulate_spatial(
    params,
    omega,
    t_end,
    *,
    start=None,
    perturbation=0.0,
    direction=0.0,
    samples=4000,
    rtol=1e-9,
    atol=1e-11,
):
    """Integrate the spatial model from ``start`` (default rest) to ``t_end``.

    Parameters
    ----------
    params : Params
        With ``omega0_y`` for a carrier that moves along y.
    omega : float
        Forcing frequency, rad/s, > 0.
    t_end : float
        End time, s, > 0.
    start : array_like, shape (8,), optional
        ``(x, y, eta, psi, x', y', eta', psi')``; default rest.
    perturbation : float
        Added to the start's psi, rad (a push out of the plane).
    direction : float
        The force's direction in the x-y plane, rad from the x-axis.
    samples : int
        Output times, evenly spaced.

    Returns
    -------
    SpatialRun
        Ends early, with ``status`` ``"equator"`` or ``"detached"``, where the ball leaves
        the model's domain.
    """
    omega = validation.real("omega", omega, low=0.0, low_open=True, unit="rad/s")
    t_end = validation.real("t_end", t_end, low=0.0, low_open=True, unit="s")
    spatial.force_direction(direction)
    y0 = _start(params, start, perturbation)
    samples = validation.count("samples", samples, 2)
    outcome = _run(params, omega, direction, y0, 0.0, t_end, samples, rtol, atol)
    return SpatialRun(outcome.t, outcome.y, outcome.status, outcome.message)


@dataclass(frozen=True)
class SpatialSteadyState:
    """The motion the ball settles into from a slightly perturbed planar start.

    Attributes
    ----------
    omega : float
        Forcing frequency, rad/s.
    status : str
        ``"planar"`` (back to the plane: the planar orbit is stable), ``"periodic"``
        (a periodic motion out of the plane at the forcing period), ``"subharmonic"``
        (periodic at a multiple of it), ``"quasi_periodic"`` (bounded, its envelope
        steady, not periodic), ``"not_settled"`` (none of these within the budget),
        ``"equator"`` or ``"detached"`` (the ball leaves the model's domain) or
        ``"solver_failed"``.
    message : str
        A sentence on the outcome and its evidence.
    x_amplitude, y_amplitude : float
        Half the carrier's range of motion along x and y over the final window, m.
    eta_amplitude : float
        Half the range of eta, rad.
    psi_amplitude : float
        Largest angle between the ball centre's radius and the x-z plane, rad.
    polar_amplitude : float
        Largest angle of the ball's centre from the bottom, rad.
    mu_max : float
        Largest friction ratio rolling needs over the final window.
    normal_min : float
        Smallest normal reaction per ball weight over the final window.
    periods : int
        Forcing periods integrated.
    t, y : ndarray
        The final window (times, s, and states as in :class:`SpatialRun`).
    """

    omega: float
    status: str
    message: str
    x_amplitude: float
    y_amplitude: float
    eta_amplitude: float
    psi_amplitude: float
    polar_amplitude: float
    mu_max: float
    normal_min: float
    periods: int
    t: np.ndarray
    y: np.ndarray

    @property
    def ok(self):
        """The result protocol's flag (:mod:`bva_lib.system.outcome`): :attr:`valid`."""
        return self.valid

    @property
    def valid(self):
        """True when the motion settled inside the model's domain (the numbers exist)."""
        return self.status in (PLANAR, PERIODIC, SUBHARMONIC, QUASI_PERIODIC)


def _describe(params, omega, direction, t, y):
    """Amplitudes, friction and reaction over a window of the motion.

    Extremes are refined by a parabola through the three samples around each (as for
    the planar orbits), so that a few hundred samples per period give them to 1e-8.
    """
    normal, _, friction = spatial.contact_force(params, t, y, omega, direction=direction)
    polar = spatial.polar_angle(y[2], y[3])

    def largest(values):
        return -periodic_minimum(-np.asarray(values, dtype=float))

    def half_range(values):
        return (largest(values) - periodic_minimum(np.asarray(values, dtype=float))) / 2

    return {
        "x_amplitude": half_range(y[0]),
        "y_amplitude": half_range(y[1]),
        "eta_amplitude": half_range(y[2]),
        "psi_amplitude": largest(np.abs(y[3])),  # u_y = sin psi: psi is that angle itself
        "polar_amplitude": largest(polar),
        "mu_max": largest(friction),
        "normal_min": periodic_minimum(normal),
    }


def _scales(motion):
    """The scale of each state component for relative changes: the swing of its kind.

    ``motion`` (8, k) samples the motion over some periods. Displacements (x, y), angles
    (eta, psi) and their rates are measured against the largest range among their kind,
    so that a psi decaying to nothing counts as settled against the swing of eta, not
    against its own vanishing range.
    """
    ranges = np.ptp(np.asarray(motion), axis=1)
    scale = np.empty(8)
    for group in ([0, 1], [2, 3], [4, 5], [6, 7]):
        scale[group] = max(float(np.max(ranges[group])), 1e-12)
    return scale


def planar_orbit_start(params, omega):
    """The spatial state at t = 0 on the largest stable planar periodic orbit at ``omega``.

    A start for :func:`steady_state_spatial` that skips the in-plane transient from rest,
    so that only the out-of-plane motion has to grow and settle.

    Parameters
    ----------
    params : Params
    omega : float
        Forcing frequency, rad/s, > 0.

    Returns
    -------
    ndarray, shape (8,)
        ``(x, y, eta, psi, x', y', eta', psi')`` with y = psi = 0.

    Raises
    ------
    ValueError
        Where harmonic balance finds no stable planar orbit inside the model's domain.
    """
    omega = validation.real("omega", omega, low=0.0, low_open=True, unit="rad/s")
    return _largest_stable_orbit(params, omega)[1]


def _largest_stable_orbit(params, omega):
    """The largest stable planar orbit at ``omega`` and its spatial state at t = 0."""
    from ..rolling.orbits import BallHarmonicBalance

    response = frequency_response(params, [omega], check_from_rest=False)
    orbits = [o for o in response.orbits[0] if o.stable and o.valid]
    if not orbits:
        raise ValueError(
            f"omega = {omega:.6g} rad/s: no stable planar orbit inside the "
            f"model's domain to start from ({response.messages[0]})"
        )
    orbit = max(orbits, key=lambda o: o.x_amplitude)
    hb = BallHarmonicBalance(params, harmonics=(orbit.coefficients.shape[1] - 1) // 2)
    (x, eta), (x_dot, eta_dot), _ = hb.signals(orbit.coefficients.reshape(-1), omega, [0.0])
    return orbit, np.array([x[0], 0.0, eta[0], 0.0, x_dot[0], 0.0, eta_dot[0], 0.0])


def steady_state_spatial(
    params,
    omega,
    *,
    perturbation=1e-3,
    direction=0.0,
    tol=1e-8,
    max_periods=3000,
    window=60,
    samples_per_period=100,
    start=None,
):
    """The motion the ball settles into from rest, pushed ``perturbation`` out of its plane.

    The Poincare samples (the state once per forcing period) are followed until they
    converge (:func:`bva_lib.numerics.settle.settle`). If they do not within
    ``max_periods``, a further window of ``window`` periods tells the rest apart: samples
    that repeat every k = 2, 3 or 4 periods are a subharmonic motion; samples that do
    not repeat while the envelope (the largest x and psi per period) is the same in the
    window's two halves to 2 % are a quasi-periodic motion; anything else has not
    settled.

    Parameters
    ----------
    params : Params
    omega : float
        Forcing frequency, rad/s, > 0.
    perturbation : float
        The start's angle out of the plane, rad; a finite number (0 keeps the ball in the
        plane).
    direction : float
        The force's direction, rad from the x-axis.
    tol : float
        Tolerance on the relative distance of the Poincare samples to their limit.
    max_periods : int
        Most forcing periods integrated before the final window.
    window : int
        Periods of the final window the numbers are read from.
    samples_per_period : int
        Output times per period in the final window.
    start : array_like, shape (8,), optional
        The state at t = 0 instead of rest, for example
        :func:`bva_lib.spatial.spatial_motion.planar_orbit_start`;
        ``perturbation`` is added to its psi.

    Returns
    -------
    SpatialSteadyState
    """
    omega = validation.real("omega", omega, low=0.0, low_open=True, unit="rad/s")
    perturbation = validation.real("perturbation", perturbation, unit="rad")
    spatial.force_direction(direction)
    tol = validation.real("tol", tol, low=0.0, low_open=True)
    max_periods = validation.count("max_periods", max_periods, 1)
    window = validation.count("window", window, 4)
    samples_per_period = validation.count("samples_per_period", samples_per_period, 8)
    period = 2 * math.pi / omega
    y0 = _start(params, start, perturbation)
    rtol, atol = 1e-10, 1e-12

    def advance(state, first, n):
        t0 = first * period
        bounds = t0 + period * np.arange(n + 1)
        outcome = _run(params, omega, direction, state, t0, bounds[-1], 0, rtol, atol)
        if outcome.status != OK:
            return outcome.status, outcome.message, outcome.t_event, None, None, state
        solution = outcome.solution
        marks = solution(bounds).T
        motion = solution(np.linspace(t0, bounds[-1], 16 * n + 1))  # the chunk's swing
        return OK, "", None, marks, _scales(motion), marks[-1]

    settled = settle(advance, y0, tol=tol, max_periods=max_periods, chunk=20)
    done = settled.periods
    if settled.status in (EQUATOR, DETACHED):
        return _empty(omega, settled.status, settled.message, done)
    if settled.status == FAILED:
        return _empty(omega, SOLVER_FAILED, settled.message, done)
    t0 = done * period
    count = window * samples_per_period + 1
    outcome = _run(
        params, omega, direction, settled.state, t0, t0 + window * period, count, rtol, atol
    )
    if outcome.status != OK:
        status = outcome.status if outcome.status in (EQUATOR, DETACHED) else SOLVER_FAILED
        return _empty(omega, status, outcome.message, done + window)
    t, y = outcome.t, outcome.y
    marks = y[:, ::samples_per_period]  # once per period
    numbers = _describe(params, omega, direction, t, y)
    out_of_plane = numbers["psi_amplitude"] > PLANE_TOLERANCE
    repeats = settled.status == OK
    size = _scales(y)[:, None]
    if not repeats:  # not converged to tol, but the samples may repeat every period anyway
        repeats = np.max(np.abs(marks[:, 1:] - marks[:, :-1]) / size) < 1e-6
    if repeats:
        status = PERIODIC if out_of_plane else PLANAR
        t_last = t[-1] - period + period * np.arange(512) / 512
        last = outcome.solution(t_last)
        numbers = _describe(params, omega, direction, t_last, last)
        where = (
            f"out of the plane, psi up to {numbers['psi_amplitude']:.4f} rad"
            if out_of_plane
            else "back in the plane: the planar orbit is stable"
        )
        evidence = (
            f"Poincare samples converged to {settled.distance:.1e}"
            if settled.status == OK
            else "the once-per-period samples repeat to 1e-6 of the swing"
        )
        message = f"periodic after {done} periods ({evidence}); {where}"
        return SpatialSteadyState(
            omega, status, message, **numbers, periods=done + window, t=t_last, y=last
        )
    for k in (2, 3, 4):
        repeat = np.max(np.abs(marks[:, k:] - marks[:, :-k]) / size)
        if repeat < 1e-4:
            message = (
                f"periodic with {k} forcing periods after {done + window} periods "
                f"(the samples repeat every {k} periods to {repeat:.1e})"
            )
            return SpatialSteadyState(
                omega, SUBHARMONIC, message, **numbers, periods=done + window, t=t, y=y
            )
    half = window // 2 * samples_per_period
    envelope = []
    for part in (y[:, :half], y[:, half:]):
        envelope.append((np.max(np.abs(part[0])), np.max(np.abs(part[3]))))
    (x1, p1), (x2, p2) = envelope
    spread = max(abs(x1 - x2) / max(x1, x2, 1e-12), abs(p1 - p2) / max(p1, p2, 1e-12))
    if spread < 0.02:
        message = (
            f"quasi-periodic: after {done + window} periods the once-per-period samples "
            f"still move (by {np.max(np.abs(np.diff(marks, axis=1)) / size):.2g} of "
            f"their range per period) while the envelope of the last {window} periods "
            f"is steady to {spread:.1%}"
        )
        return SpatialSteadyState(
            omega, QUASI_PERIODIC, message, **numbers, periods=done + window, t=t, y=y
        )
    message = (
        f"not settled after {done + window} periods: neither periodic nor with a "
        f"steady envelope (the two halves of the last window differ by {spread:.1%}); "
        f"raise max_periods"
    )
    return _empty(omega, NOT_SETTLED, message, done + window)


def _empty(omega, status, message, periods):
    nan = math.nan
    return SpatialSteadyState(
        omega,
        status,
        message,
        nan,
        nan,
        nan,
        nan,
        nan,
        nan,
        nan,
        periods,
        np.empty(0),
        np.empty((8, 0)),
    )


# ------------------------------------------------------------------- designing against it


# ------------------------------------------------------------------- checks by second routes


@dataclass(frozen=True)
class SpatialChecks:
    """The spatial model checked against the planar model and by its second derivation.

    Attributes
    ----------
    planar_difference : float
        Largest difference between the spatial model started in the plane and the planar
        model (``bva_lib.rhs``), over x (m), eta (rad) and their rates.
    route_difference : float
        Largest difference between the Lagrange route and the Newton-Euler route from a
        start well out of the plane, over every coordinate and rate.
    spin_drift : float
        Largest change of the spin about the normal (sigma = r w . u, m/s) along the
        Newton-Euler run, which does not assume it constant.
    energy_error : float
        Largest mismatch between the change of energy and the work of the force less the
        dampers' dissipation, relative to the largest energy.
    t_end : float
        Length of each run, s.
    """

    planar_difference: float
    route_difference: float
    spin_drift: float
    energy_error: float
    t_end: float


def derivation_checks(params, omega, *, t_end=30.0):
    """Run the three checks of :class:`SpatialChecks` at ``omega`` over ``t_end`` seconds.

    Parameters
    ----------
    params : Params
    omega : float
        Forcing frequency, rad/s, > 0.
    t_end : float
        Length of each run, s, > 0.

    Returns
    -------
    SpatialChecks
    """
    from scipy.integrate import cumulative_simpson, solve_ivp

    from ..dynamics.model import rhs as planar_rhs

    omega = validation.real("omega", omega, low=0.0, low_open=True, unit="rad/s")
    t_end = validation.real("t_end", t_end, low=0.0, low_open=True, unit="s")
    tight = {"method": "DOP853", "rtol": 1e-12, "atol": 1e-13}
    t = np.linspace(0.0, t_end, 301)
    in_plane = [0.01, 0.0, 0.2, 0.0, 0.0, 0.0, 0.0, 0.0]
    planar = solve_ivp(
        planar_rhs, (0, t_end), [0.01, 0, 0.2, 0], args=(params, omega), t_eval=t, **tight
    )
    lagrange = solve_ivp(
        spatial.lagrange_rhs(params, omega), (0, t_end), in_plane, t_eval=t, **tight
    )
    planar_difference = float(np.max(np.abs(lagrange.y[[0, 4, 2, 6]] - planar.y)))
    start = np.array([0.02, -0.01, 0.3, 0.2, 0.1, 0.05, -0.1, 0.15])  # moving every way
    start = _start(params, start, 0.0)
    lagrange = solve_ivp(spatial.lagrange_rhs(params, omega), (0, t_end), start, t_eval=t, **tight)
    newton = solve_ivp(
        spatial.newton_euler_rhs(params, omega),
        (0, t_end),
        spatial.newton_euler_state(start, params),
        t_eval=t,
        **tight,
    )
    back = [spatial.lagrange_state(state, params) for state in newton.y.T]
    states = np.array([state for state, _ in back]).T
    route_difference = float(np.max(np.abs(states - lagrange.y)))
    spin_drift = float(np.max(np.abs([spin for _, spin in back])))
    dense = np.linspace(0.0, min(t_end, 10.0), 20001)
    run = solve_ivp(
        spatial.lagrange_rhs(params, omega), (0, dense[-1]), start, t_eval=dense, **tight
    )
    energy = spatial.energy(params, run.y)
    power_in, dissipated = spatial.power(params, run.t, run.y, omega)
    work = cumulative_simpson(power_in - dissipated, x=run.t, initial=0)
    energy_error = float(np.max(np.abs(energy - energy[0] - work)) / np.max(np.abs(energy)))
    return SpatialChecks(planar_difference, route_difference, spin_drift, energy_error, t_end)


@dataclass(frozen=True)
class GrowthCheck:
    """An out-of-plane Floquet multiplier against the growth of a perturbation in time.

    Attributes
    ----------
    omega : float
        Forcing frequency, rad/s.
    multiplier : float
        Largest out-of-plane multiplier modulus of the largest stable planar orbit.
    growth : float
        Factor per forcing period by which a small out-of-plane perturbation of that orbit
        grows (or decays) in the full spatial model, over the second half of the run.
    periods : int
        Forcing periods integrated.
    finite_difference : float
        Largest modulus of the eigenvalues of the out-of-plane monodromy matrix of the full
        spatial model, by central differences of one-period runs (a third route).
    """

    omega: float
    multiplier: float
    growth: float
    periods: int
    finite_difference: float = math.nan


def out_of_plane_growth(params, omega, *, periods=80, size=1e-7):
    """The second route to the out-of-plane multiplier: a perturbation grown in time.

    The spatial model (:func:`bva_lib.dynamics.spatial_model.scalar_lagrange_rhs`) is started on
    the planar orbit (:func:`planar_orbit_start`) with psi = ``size`` and integrated one
    forcing period at a time. After each period the out-of-plane part of the state (y,
    psi and their rates over omega) is measured and scaled back to ``size``, so that
    neither a fast decay nor a fast growth leaves the linear range or the integrator's
    resolution; the growth is the geometric mean of the per-period factors over the run's
    second half (the first half lets the largest multiplier's direction take over). Where
    two multipliers of nearly the same modulus beat, that mean converges slowly; the
    monodromy matrix of the same model by central differences over one period
    (``finite_difference``) does not depend on that.

    Parameters
    ----------
    params : Params
    omega : float
        Forcing frequency, rad/s, > 0.
    periods : int
        Forcing periods integrated (>= 4).
    size : float
        The perturbation, rad, small enough to stay linear over a period.

    Returns
    -------
    GrowthCheck
    """
    omega = validation.real("omega", omega, low=0.0, low_open=True, unit="rad/s")
    periods = validation.count("periods", periods, 4)
    size = validation.real("size", size, low=0.0, low_open=True, unit="rad")
    orbit, start = _largest_stable_orbit(params, omega)
    multiplier = orbit.out_of_plane_multiplier
    state = start.copy()
    out = [1, 3, 5, 7]
    weights = np.array([1.0, 1.0, 1 / omega, 1 / omega])
    state[3] = size
    period = 2 * math.pi / omega
    rhs = spatial.scalar_lagrange_rhs(params, omega)
    kernel = (kernels.SPATIAL, kernels.spatial_parameters(params, omega))
    factors = []
    for k in range(periods):
        run = integrate(
            rhs,
            (k * period, (k + 1) * period),
            state,
            rtol=1e-11,
            atol=1e-15 * size / 1e-7,
            kernel=kernel,
        )
        state = run.y[:, -1].copy()
        norm = float(np.linalg.norm(state[out] * weights))
        factors.append(norm / size)
        state[out] *= size / norm
    half = periods // 2
    growth = float(np.exp(np.mean(np.log(factors[-half:]))))
    moving = [3, 7] if not spatial.carrier_moves_in_y(params) else out
    steps = {1: 1e-4, 3: 1e-4, 5: 1e-4 * omega, 7: 1e-4 * omega}
    columns = []
    for i in moving:
        ends = []
        for sign in (1.0, -1.0):
            pushed = start.copy()
            pushed[i] += sign * steps[i]
            run = integrate(rhs, (0.0, period), pushed, rtol=1e-12, atol=1e-14, kernel=kernel)
            ends.append(run.y[moving, -1])
        columns.append((ends[0] - ends[1]) / (2 * steps[i]))
    finite_difference = float(np.max(np.abs(np.linalg.eigvals(np.array(columns).T))))
    return GrowthCheck(omega, float(multiplier), growth, periods, finite_difference)
