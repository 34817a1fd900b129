"""The largest carrier amplitude of the nonlinear model over a band of frequencies.

:func:`nonlinear_peak` reads the peak off :func:`bva_lib.frequency_response` on a grid
that resolves the resonances (:func:`frequency_grid`, :func:`peak_widths`), and says
which frequencies have no number and why (:func:`response_notes`). The nonlinear
optimum (:mod:`bva_lib.design.nonlinear_tuning`) minimises it.
"""

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ..dynamics.model import linearisation
from ..linear.afc import bare_peak, linear_amplitude, linear_peaks
from ..linear.fixed_points import fixed_point_frequencies
from ..rolling.response import ETA_MARGIN, NORMAL_MARGIN, frequency_response, response_extreme
from ..system import validation
from ..system.outcome import DETACHED, EQUATOR, SOLVER_FAILED, Outcome

__all__ = [
    "status_spans",
    "response_notes",
    "doubtful_frequencies",
    "settling_periods",
    "BudgetedResponse",
    "budgeted_response",
    "resonant_band",
    "peak_widths",
    "frequency_grid",
    "NonlinearPeak",
    "nonlinear_peak",
]


def _band(params, band):
    if band is None:
        return 0.8 * params.omega0, 1.25 * params.omega0
    return validation.band("band", band)


def _frequencies_text(omega, mask):
    """The frequencies where ``mask`` holds, as spans: ``"1.31-1.36, 1.4 rad/s"``."""
    spans = status_spans(omega, mask)
    parts = [f"{low:.4g}" if low == high else f"{low:.4g}–{high:.4g}" for low, high, _ in spans]
    return ", ".join(parts) + " rad/s"


def status_spans(omega, mask):
    """The runs of consecutive frequencies where ``mask`` holds.

    Parameters
    ----------
    omega : array_like
        Frequencies, rad/s, in ascending order.
    mask : array_like of bool
        Same length as ``omega``.

    Returns
    -------
    list of (float, float, int)
        ``(first, last, count)`` of each run: its first and last frequency (rad/s) and
        how many frequencies it holds.
    """
    omega = np.asarray(omega, dtype=float)
    mask = np.asarray(mask, dtype=bool)
    if omega.shape != mask.shape:
        raise ValueError(f"mask has shape {mask.shape}, omega {omega.shape}")
    edges = np.diff(np.concatenate(([0], mask.astype(int), [0])))
    starts, stops = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
    return [
        (float(omega[a]), float(omega[b - 1]), int(b - a))
        for a, b in zip(starts, stops, strict=True)
    ]


def _not_settled(response):
    """Frequencies whose numbers come from an integration from rest that had not settled."""
    # the message of bva_lib.numerics.settle for max_periods reached
    pairs = zip(response.valid, response.messages, strict=True)
    return np.array([bool(ok) and "NOT converged" in message for ok, message in pairs])


def response_notes(response):
    """Sentences saying where a frequency response has no numbers, and why.

    Three cases are told apart, never one taken for another: the ball leaves the
    model's domain (it reaches the cavity's equator or detaches: physics, the model has
    no steady state there), the solver found no periodic solution (a numerical
    failure), and the integration from rest that settles a doubtful frequency had not
    converged within its ``max_periods`` (the numbers there describe the last period).

    Parameters
    ----------
    response : FrequencyResponse
        From :func:`bva_lib.frequency_response`.

    Returns
    -------
    list of str
        One clause per case that occurs, in plain text without a final full stop (empty
        when every frequency was solved and settled). The frequencies are given as spans
        in rad/s.
    """
    omega, status, total = response.omega, response.status, len(response.omega)
    notes = []
    left = response.left_domain
    if left.any():
        named = (("reaches the cavity's equator", EQUATOR), ("detaches", DETACHED))
        kinds = [name for name, code in named if (status == code).any()]
        notes.append(
            f"the ball leaves the model's domain ({' or '.join(kinds)}) at "
            f"{int(left.sum())} of {total} frequencies, {_frequencies_text(omega, left)}"
        )
    failed = status == SOLVER_FAILED
    if failed.any():
        notes.append(
            f"the solver found no periodic solution at {int(failed.sum())} of {total} "
            f"frequencies, {_frequencies_text(omega, failed)} (a numerical failure, not a "
            "property of the motion)"
        )
    unsettled = _not_settled(response)
    if unsettled.any():
        notes.append(
            f"from rest the motion had not settled at {int(unsettled.sum())} of {total} "
            f"frequencies, {_frequencies_text(omega, unsettled)} (the numbers there are "
            "those of the last period integrated)"
        )
    return notes


def doubtful_frequencies(response):
    """Where :func:`bva_lib.frequency_response` settles the choice by integrating from rest.

    That is where no single stable periodic orbit was found (none, or several that
    coexist), or where the only stable one comes close to the model's limits (a normal
    reaction below ``NORMAL_MARGIN`` m g or ``|eta|`` above ``ETA_MARGIN`` rad, the
    constants of :mod:`bva_lib.rolling.response`).

    Parameters
    ----------
    response : FrequencyResponse
        Computed with or without ``check_from_rest``.

    Returns
    -------
    ndarray of bool
    """
    doubtful = np.zeros(len(response.omega), dtype=bool)
    for i, orbits in enumerate(response.orbits):
        stable = [orbit for orbit in orbits if orbit.stable]
        if len(stable) != 1:
            doubtful[i] = True
            continue
        orbit = stable[0]
        doubtful[i] = orbit.normal_min < NORMAL_MARGIN or orbit.eta_max > ETA_MARGIN
    return doubtful


def settling_periods(params, omega, tol=1e-7):
    """Forcing periods a transient of the linearised system takes to decay by ``tol``.

    The slowest mode of the linearisation about rest decays like exp(-sigma t); the
    transient from rest has shrunk by ``tol`` after ln(1/tol) / sigma seconds, that is
    ln(1/tol) omega / (2 pi sigma) periods of the force. The nonlinear motion, which
    swings wider, usually takes longer (two or three times), so this is an estimate of
    the cost of :func:`bva_lib.steady_state` from rest, not a bound.

    Parameters
    ----------
    params : Params
    omega : float or array_like
        Forcing frequency, rad/s.
    tol : float
        Relative size of the transient left.

    Returns
    -------
    float or ndarray
        Periods (inf for an undamped mode).
    """
    mass, damping, stiffness, _ = linearisation(params)
    state = np.zeros((4, 4))
    state[:2, 2:] = np.eye(2)
    state[2:, :2], state[2:, 2:] = (
        -np.linalg.solve(mass, stiffness),
        -np.linalg.solve(mass, damping),
    )
    sigma = float(np.min(-np.linalg.eigvals(state).real))
    omega = np.asarray(omega, dtype=float)
    rate = 2 * math.pi * sigma
    periods = math.log(1 / tol) * omega / rate if rate > 0 else np.full(omega.shape, math.inf)
    return float(periods) if periods.ndim == 0 else periods


@dataclass(frozen=True)
class BudgetedResponse:
    """A frequency response checked from rest only if that fits a budget, from
    :func:`budgeted_response`.

    Attributes
    ----------
    response : FrequencyResponse
    checked : bool
        The doubtful frequencies were settled by integrating from rest; if False the
        response gives the periodic orbits only (the stable one, the largest where several
        coexist), and a transient from rest that leaves the domain is not caught.
    doubtful : int
        Frequencies that needed an integration from rest.
    periods : float
        Estimated periods of integration those need (:func:`settling_periods`, each at
        most ``max_periods``).
    """

    response: object
    checked: bool
    doubtful: int
    periods: float


def budgeted_response(params, omega, budget, *, max_periods=800, **options):
    """:func:`bva_lib.frequency_response`, its checks from rest only within a budget.

    The periodic orbits are found first without the checks; the frequencies that would
    need one are counted (:func:`doubtful_frequencies`) and the periods of integration
    they take estimated (:func:`settling_periods`, at most ``max_periods`` each). If the
    estimate fits ``budget`` the response is computed again with the checks.

    Parameters
    ----------
    params : Params
    omega : array_like
        Frequencies, rad/s.
    budget : float
        Periods of integration from rest allowed (estimated); 0 never integrates.
    max_periods : int
        Passed to :func:`bva_lib.steady_state` for each check.
    **options
        Passed to :func:`bva_lib.frequency_response`.

    Returns
    -------
    BudgetedResponse
    """
    budget = validation.real("budget", budget, low=0.0)
    max_periods = validation.count("max_periods", max_periods, 20)
    orbits_only = frequency_response(params, omega, check_from_rest=False, **options)
    doubtful = doubtful_frequencies(orbits_only)
    estimate = np.minimum(settling_periods(params, orbits_only.omega[doubtful]), max_periods)
    periods = float(np.sum(estimate))
    if not doubtful.any():
        return BudgetedResponse(orbits_only, True, 0, 0.0)
    if periods > budget:
        return BudgetedResponse(orbits_only, False, int(doubtful.sum()), periods)
    checked = frequency_response(params, omega, max_periods=max_periods, **options)
    return BudgetedResponse(checked, True, int(doubtful.sum()), periods)


def resonant_band(params, below=0.75, above=0.75, *, rounding=20, least_peak=0.0):
    """The band of a system's resonances, from its own fixed points and linear peaks.

    The band runs from ``below`` times the spread of the fixed points,
    omega2 - omega1 (:func:`bva_lib.fixed_point_frequencies`), under the lowest of the
    fixed points and the linear AFC's maxima with and without the absorber (those at
    least ``least_peak`` times the largest), to ``above`` spreads over the highest. Its
    ends are rounded outwards to a round step (1, 2 or 5 times a power of ten) of at
    most a ``rounding``-th of its width. Without a ball (``nu`` = 0) the spread is
    replaced by four half-power widths of the bare carrier's peak, ``8 n_x`` (or
    ``0.1 omega0`` without damping).

    Parameters
    ----------
    params : Params
    below, above : float
        Margins under and over the resonances, in fixed-point spreads (>= 0).
    rounding : int
        The ends are multiples of a round step of at most width / ``rounding``.
    least_peak : float
        Maxima of the AFC with the absorber lower than this fraction of its largest are
        left out (for example a small resonance of a detuned ball far from the structure's).

    Returns
    -------
    (float, float)
        ``(low, high)`` in rad/s, ``0 < low < high``.
    """
    below = validation.real("below", below, low=0.0)
    above = validation.real("above", above, low=0.0)
    rounding = validation.count("rounding", rounding, 1)
    least_peak = validation.real("least_peak", least_peak, low=0.0, high=1.0)
    omega1, omega2 = fixed_point_frequencies(params)
    points = [omega1, omega2]
    try:
        peaks = linear_peaks(params)
        largest = max((peak.amplitude for peak in peaks), default=0.0)
        points += [peak.omega for peak in peaks if peak.amplitude >= least_peak * largest]
    except ValueError:  # an undamped mode: no finite maxima, the fixed points remain
        pass
    try:
        points.append(bare_peak(params).omega)
    except ValueError:  # no damping or no force: no bare peak
        pass
    spread = omega2 - omega1
    if not spread > 0:
        spread = 8 * params.n_x if params.n_x > 0 else 0.1 * params.omega0
    low, high = min(points) - below * spread, max(points) + above * spread
    if low <= 0:
        low = 0.5 * min(points)
    exponent = math.floor(math.log10((high - low) / rounding))
    mantissa = (high - low) / rounding / 10.0**exponent
    step = (5 if mantissa >= 5 else 2 if mantissa >= 2 else 1) * 10.0**exponent
    digits = max(0, -exponent)
    rounded_low = round(math.floor(low / step) * step, digits)
    rounded_high = round(math.ceil(high / step) * step, digits)
    if rounded_low <= 0:
        rounded_low = low
    return float(rounded_low), float(rounded_high)


def peak_widths(params):
    """Half-power widths of the linear AFC's maxima.

    For each maximum of :func:`bva_lib.linear_peaks` the frequencies on either side where
    the amplitude has fallen to 1/sqrt(2) of the peak are found (a side on which the AFC
    rises above the peak first, towards a higher maximum, is skipped, and the width is
    then twice the other side's half width).

    Parameters
    ----------
    params : Params

    Returns
    -------
    list of (float, float)
        ``(omega, width)`` per maximum, rad/s; empty when the AFC has no finite maximum
        (an undamped mode, or no force).
    """
    try:
        peaks = linear_peaks(params)
    except ValueError:
        return []
    offsets = np.geomspace(1e-7, 0.9, 800)  # relative to the peak's frequency
    widths = []
    for peak in peaks:
        level = peak.amplitude / math.sqrt(2)

        def drop(w, level=level):
            return linear_amplitude(params, w) - level

        halves = []
        for sign in (-1.0, 1.0):
            w = peak.omega * (1 + sign * offsets)
            a = linear_amplitude(params, w)
            below = np.flatnonzero(a < level)
            higher = np.flatnonzero(a > peak.amplitude * (1 + 1e-9))
            if below.size and not (higher.size and higher[0] < below[0]):
                k = below[0]
                inner = peak.omega if k == 0 else w[k - 1]
                halves.append(abs(brentq(drop, inner, w[k], xtol=1e-12) - peak.omega))
        if halves:
            widths.append((peak.omega, sum(halves) if len(halves) == 2 else 2 * halves[0]))
    return widths


def frequency_grid(params, band, n_omega, *, per_width=8, max_points=2001):
    """Evenly spaced frequencies over ``band``, enough of them across the narrowest peak.

    Parameters
    ----------
    params : Params
    band : (float, float)
        rad/s.
    n_omega : int
        The least number of frequencies (>= 3).
    per_width : int
        Frequencies wanted across the half-power width of the narrowest linear maximum
        inside the band (:func:`peak_widths`).
    max_points : int
        The most frequencies returned, whatever the peaks.

    Returns
    -------
    ndarray
        ``max(n_omega, per_width * (high - low) / narrowest width + 1)`` frequencies, at
        most ``max_points``, from ``low`` to ``high`` (rad/s).
    """
    low, high = validation.band("band", band)
    n_omega = validation.count("n_omega", n_omega, 3)
    per_width = validation.count("per_width", per_width, 1)
    max_points = validation.count("max_points", max_points, n_omega)
    inside = [width for omega, width in peak_widths(params) if low <= omega <= high]
    n = n_omega
    if inside:
        n = max(n, math.ceil(per_width * (high - low) / min(inside)) + 1)
    return np.linspace(low, high, min(n, max_points))


@dataclass(frozen=True)
class NonlinearPeak(Outcome):
    """The largest steady-state carrier amplitude over a band, from :func:`nonlinear_peak`.

    Attributes
    ----------
    peak : float
        m; ``inf`` when the ball leaves the model's domain somewhere in the band (no
        bounded motion of the model to speak of), NaN when the solver failed.
    omega : float
        Frequency of the peak, rad/s; NaN unless ``status`` is ``"ok"``.
    status : str
        ``"ok"``, ``"left_domain"``, ``"not_planar"`` (asked for, see
        :func:`nonlinear_peak`) or ``"solver_failed"``.
    message : str
        A sentence on the outcome, naming the frequencies concerned.
    solves : int
        The work it took, in harmonic-balance solves: the points of the continuation
        curve and the frequencies of the band (a measure of the processor time that does
        not depend on the machine or on its load).
    """

    peak: float
    omega: float
    status: str
    message: str
    solves: int = 0


def nonlinear_peak(params, band=None, n_omega=81, *, max_iter=30, planar=False):
    """Largest steady-state carrier amplitude of the nonlinear model over a band.

    The frequency response is computed on ``n_omega`` frequencies of the band
    (default 0.8 to 1.25 omega0) and its maximum refined between them along the
    solution curve (:func:`bva_lib.response_extreme`, the routine every chapter takes
    its peaks from). Where several stable solutions coexist the larger is
    taken (the conservative choice). If the motion leaves the model's domain
    anywhere in the band the peak is ``inf``; if the solver fails anywhere it is NaN,
    and ``status`` and ``message`` tell the two apart.

    Parameters
    ----------
    params : Params
    band : (float, float), optional
        Frequency band, rad/s.
    n_omega : int
        Frequencies in the band.
    max_iter : int
        Newton iterations per frequency (passed to :func:`bva_lib.frequency_response`).
    planar : bool
        Demand that the ball stay in its plane: where a stable planar orbit anywhere in
        the band is unstable out of its plane (an out-of-plane Floquet multiplier of
        modulus 1 or more), the peak is ``inf`` and ``status`` is ``"not_planar"``.

    Returns
    -------
    NonlinearPeak
    """
    low, high = _band(params, band)
    n_omega = validation.count("n_omega", n_omega, 3)
    omega = np.linspace(low, high, n_omega)
    # the out-of-plane multipliers only where the plane is asked about (they change no
    # amplitude and no choice of orbit), the in-plane ones only where they decide something
    response = frequency_response(
        params,
        omega,
        check_from_rest=False,
        max_iter=max_iter,
        planar_stability=planar,
        stability="choice",
    )
    solves = len(response.branch.omega) + n_omega
    if response.solver_failed.any():
        where = _frequencies_text(omega, response.solver_failed)
        first = response.messages[int(np.argmax(response.solver_failed))]
        message = f"the solver failed at {where}: {first}"
        return NonlinearPeak(math.nan, math.nan, "solver_failed", message, solves)
    if response.left_domain.any():
        where = _frequencies_text(omega, response.left_domain)
        return NonlinearPeak(
            math.inf,
            math.nan,
            "left_domain",
            f"the ball leaves the model's domain at {where}",
            solves,
        )
    if planar:
        leaves = np.array(
            [any(o.stable and not o.planar_stable for o in orbits) for orbits in response.orbits]
        )
        if leaves.any():
            where = _frequencies_text(omega, leaves)
            return NonlinearPeak(
                math.inf, math.nan, "not_planar", f"the ball leaves its plane at {where}", solves
            )
    peak = response_extreme(params, response, "x_amplitude")
    peak, at = peak.value, peak.omega
    return NonlinearPeak(peak, at, "ok", f"peak {peak:.6g} m at {at:.6g} rad/s", solves)
