"""The frequency response of the rolling ball, followed along its periodic orbits.

:func:`branch` follows the periodic orbits of the ball's harmonic balance
(:class:`~bva_lib.rolling.orbits.BallHarmonicBalance`) in omega by pseudo-arclength
continuation (:mod:`bva_lib.numerics.continuation`), and :func:`frequency_response` reads the
response reached from rest off that curve, frequency by frequency, saying why a frequency has
no numbers: the ball left the model's domain, or a solver failed. :func:`response_extreme`
refines a largest or smallest value between the frequencies.
"""

import dataclasses
import math
from dataclasses import dataclass

import numba
import numpy as np

from ..compiled import ball_balance
from ..numerics.continuation import continuation as follow
from ..system import validation
from ..system.constants import EQUATOR_ANGLE
from ..system.outcome import DETACHED, EQUATOR, OK, SOLVER_FAILED, Outcome
from .orbits import BallHarmonicBalance

__all__ = [
    "ResponseBranch",
    "branch",
    "continuation",
    "FrequencyResponse",
    "frequency_response",
    "ResponseExtreme",
    "response_extreme",
    "orbits_on_branch",
    "compile_now",
]


@dataclass(frozen=True)
class ResponseBranch(Outcome):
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
        How the continuation ended: ``"ok"``, ``"min_step"``, ``"max_points"`` or
        ``"start_failed"`` (see :class:`bva_lib.numerics.continuation.Branch`).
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


def branch(
    hb,
    omega_start,
    omega_stop,
    *,
    step=0.01,
    max_step=0.2,
    min_step=1e-5,
    max_points=5000,
    describe=True,
    max_iter=10,
    compiled=True,
):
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
        Follow the curve in one compiled loop (:func:`bva_lib.compiled.ball_balance.continuation`,
        default); without, by :func:`bva_lib.numerics.continuation.continuation` in Python
        on :meth:`~bva_lib.numerics.harmonic_balance.HarmonicBalance.continuation_residual`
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
        curve = follow(scaled, start, omega_start, omega_stop, **options)
    tangents = curve.tangents * scale
    tangents /= np.linalg.norm(tangents, axis=1, keepdims=True)
    curve = dataclasses.replace(curve, u=curve.u * scale, tangents=tangents)
    amplitudes = np.full(len(curve.u), np.nan)
    stable = np.zeros(len(curve.u), dtype=bool)
    if describe and curve.status != "start_failed":
        for i, orbit in enumerate(hb.orbits(curve.u[:, :-1], curve.u[:, -1])):
            amplitudes[i], stable[i] = orbit.x_amplitude, orbit.stable
    return ResponseBranch(
        omega=curve.parameter,
        z=curve.z,
        tangents=curve.tangents,
        x_amplitude=amplitudes,
        stable=stable,
        folds=curve.folds,
        status=curve.status,
        message=curve.message,
    )


def _continuation_scale(hb):
    """Scales of the unknowns (z, omega) for the arclength of the continuation.

    The carrier's Fourier coefficients are measured in units of its largest linear
    amplitude (at least 1 m), the ball's in radians and omega in rad/s, so that the step
    control sees a curve of about the same length for a 30 m tower as for the paper's
    1 m carrier.
    """
    from ..linear.afc import linear_peaks

    peaks = [peak.amplitude for peak in linear_peaks(hb.params)]
    x_scale = max([1.0, *[a for a in peaks if np.isfinite(a)]])
    scale = np.ones(2 * hb.nc + 1)
    scale[: hb.nc] = x_scale
    return scale


continuation = branch  # the name the book's chapters have used


@dataclass(frozen=True)
class FrequencyResponse(Outcome):
    """The periodic response the system settles into from rest, over frequency.

    Attributes
    ----------
    omega : ndarray
        Forcing frequencies, rad/s.
    x_amplitude, eta_amplitude : ndarray
        Half peak-to-peak carrier displacement (m) and ball angle (rad); NaN where
        ``status`` is not ``"ok"``.
    mu_max : ndarray
        Largest friction needed for rolling; NaN where ``status`` is not ``"ok"``.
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
        counts = {k: int(np.sum(self.status == k)) for k in (OK, EQUATOR, DETACHED, SOLVER_FAILED)}
        parts = [f"{counts[OK]} of {len(self.omega)} frequencies solved"]
        if counts[EQUATOR] or counts[DETACHED]:
            parts.append(
                f"the ball leaves the model's domain at {counts[EQUATOR] + counts[DETACHED]} "
                f"(equator {counts[EQUATOR]}, detachment {counts[DETACHED]})"
            )
        if counts[SOLVER_FAILED]:
            parts.append(f"the solver failed at {counts[SOLVER_FAILED]}")
        if not self.branch.ok:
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


def orbits_on_branch(hb, curve, omega, max_iter=30):
    """All solutions of the curve at each frequency of ``omega``, described together
    (``_solutions_on``, :meth:`~bva_lib.rolling.orbits.BallHarmonicBalance.orbits`).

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
    guesses = (
        _hermite_guesses(curve, [j for _, j in crossings], omega[[i for i, _ in crossings]])
        if crossings
        else []
    )
    starts = [(i, z) for (i, _), z in zip(crossings, guesses, strict=True)]
    failures = [[] for _ in omega]
    found = [[] for _ in omega]
    if starts:
        at = np.array([i for i, _ in starts])
        solved = hb.solve_batch(omega[at], np.array([z for _, z in starts]), max_iter=max_iter)
        for i, result in zip(at, solved, strict=True):
            if not result.ok:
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

    picked = [
        (i, k)
        for i, orbits in enumerate(orbits_on)
        for k, orbit in enumerate(orbits)
        if decisive(orbits, orbit)
    ]
    orbits_on = [list(orbits) for orbits in orbits_on]
    described = hb.with_stability([orbits_on[i][k] for i, k in picked])
    for (i, k), orbit in zip(picked, described, strict=True):
        orbits_on[i][k] = orbit
    known = np.array(
        [all(decisive(orbits, o) for o in orbits) for orbits in orbits_on], dtype=bool
    )
    return orbits_on, known


def _orbit_status(orbit):
    if orbit.valid:
        return OK, f"periodic orbit at {orbit.omega:.6g} rad/s"
    if orbit.eta_max >= EQUATOR_ANGLE:
        return EQUATOR, f"the orbit at {orbit.omega:.6g} rad/s reaches the cavity's equator"
    return DETACHED, (
        f"the orbit at {orbit.omega:.6g} rad/s has a normal reaction down to "
        f"{orbit.normal_min:.3g} m g: the ball detaches"
    )


def frequency_response(
    params,
    omega,
    *,
    harmonics=10,
    check_from_rest=True,
    max_iter=30,
    planar_stability=True,
    stability="all",
    **steady_options,
):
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
    hb = BallHarmonicBalance(
        params, harmonics=harmonics, out_of_plane=planar_stability, stability=not lazy
    )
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
        orbits_on, failures_on = orbits_on_branch(hb, curve, omega, max_iter)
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
        around = [
            j
            for j in range(max(top - 1, 0), min(top + 2, len(omega)))
            if chosen_orbits[j] is not None and not known[j]
        ]
        for j, orbit in zip(
            around, hb.with_stability([chosen_orbits[j] for j in around]), strict=True
        ):
            all_orbits[j] = [orbit if o is chosen_orbits[j] else o for o in all_orbits[j]]
            stable[j], known[j] = orbit.stable, True
    return FrequencyResponse(
        omega=omega,
        x_amplitude=columns["x"],
        eta_amplitude=columns["eta"],
        mu_max=columns["mu"],
        normal_min=columns["normal"],
        stable=stable,
        status=status,
        messages=messages,
        coexisting=coexisting,
        orbits=all_orbits,
        branch=curve,
        out_of_plane_multiplier=columns["plane"],
        planar_stable=columns["plane"] < 1.0,
        stability_known=known,
    )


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
        return ResponseExtreme(
            math.nan, math.nan, False, "no frequency of the response has numbers"
        )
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
    found = minimize_scalar(
        negated, bounds=(low, high), method="bounded", options={"xatol": xatol}
    )
    value = -sign * float(found.fun)
    if sign * value < sign * grid_value:
        return on_grid
    return ResponseExtreme(
        value, float(found.x), True, f"{value:.6g} at {found.x:.6g} rad/s, refined"
    )


def compile_now():
    """Compile the integrator and its kernels into Numba's on-disk cache (a few seconds
    once; every later process loads them), and the harmonic balance's compiled parts by a
    small frequency response. ``make`` runs it when it installs the library.
    """
    from ..compiled.dop853 import run
    from ..compiled.kernels import ROLLING, parameters
    from ..system.params import PAPER

    run(
        ROLLING,
        parameters(PAPER, 1.3),
        2,
        (0.0, 1.0),
        np.zeros(4),
        rtol=1e-8,
        atol=1e-10,
        t_eval=np.array([0.5]),
    )
    frequency_response(PAPER, [1.2, 1.3], check_from_rest=False)
