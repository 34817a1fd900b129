"""Where a planar orbit of the ball is unstable out of its plane, its edges refined.

The Floquet multipliers of the out-of-plane perturbation along the planar orbits of
:func:`bva_lib.rolling.response.frequency_response` (the monodromy matrix of
:func:`bva_lib.dynamics.spatial_model.out_of_plane_matrices`) cross the unit circle at
the band's edges; :func:`out_of_plane_band` finds them by Brent's method.
"""

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..rolling.orbits import BallHarmonicBalance
from ..rolling.response import frequency_response, orbits_on_branch
from ..system import validation
from ..system.outcome import Outcome

__all__ = [
    "PlaneBand",
    "out_of_plane_band",
    "PlaneBandChart",
    "plane_band_chart",
    "PlanarDamping",
    "least_planar_n_eta",
]


@dataclass(frozen=True)
class PlaneBand:
    """Where the planar response is unstable out of its plane, its edges refined.

    Attributes
    ----------
    intervals : list of (float, float)
        The unstable frequency intervals (low, high), rad/s, in ascending order.
    refined : list of (bool, bool)
        Per interval, whether each edge was refined between the response's frequencies
        (where the out-of-plane multiplier crosses 1); an edge that is not refined is
        the response's own frequency (at the grid's end, next to a frequency without a
        stable orbit of the curve, or where the multiplier does not cross 1 along it).
    message : str
        One sentence on the result.
    """

    intervals: list
    refined: list
    message: str

    @property
    def text(self):
        """The intervals as text, "1.307–1.338, 1.400" (empty when there are none), rad/s:
        4 significant figures, trailing zeros kept (the book's precision policy)."""
        edges = [(f"{low:#.4g}", f"{high:#.4g}") for low, high in self.intervals]
        return ", ".join(low if low == high else f"{low}–{high}" for low, high in edges)

    @property
    def width(self):
        """The total width of the intervals, rad/s."""
        return float(sum(high - low for low, high in self.intervals))


class _NoCrossing(Exception):
    """The out-of-plane multiplier cannot be followed between two frequencies."""


def _plane_crossing(hb, response, j, xtol):
    """The frequency between ``omega[j]`` and ``omega[j + 1]`` where the out-of-plane
    multiplier of the selected orbits crosses 1, following the curve between them."""
    from scipy.optimize import brentq

    a, b = float(response.omega[j]), float(response.omega[j + 1])
    xa, xb = response.x_amplitude[j], response.x_amplitude[j + 1]
    known = {
        a: response.out_of_plane_multiplier[j] - 1,
        b: response.out_of_plane_multiplier[j + 1] - 1,
    }
    if known[a] * known[b] > 0:
        raise _NoCrossing

    def excess(w):
        if w in known:  # the response's own orbits at the two frequencies
            return known[w]
        orbits, _ = orbits_on_branch(hb, response.branch, np.array([w]))
        target = xa + (xb - xa) * (w - a) / (b - a)  # the selected orbits' amplitude, in between
        near = [o for o in orbits[0] if o.valid]
        if not near:
            raise _NoCrossing
        return min(near, key=lambda o: abs(o.x_amplitude - target)).out_of_plane_multiplier - 1

    return brentq(excess, a, b, xtol=xtol)


def out_of_plane_band(params, response, *, harmonics=10, xtol=1e-6):
    """The frequencies where the planar response is unstable out of its plane, refined.

    Every chapter (and the explorer) that states where the ball leaves its plane takes
    it from here, so that the band does not depend on the grid. The frequencies where
    the selected planar orbit is unstable out of its plane (out-of-plane multiplier
    >= 1) form runs on the grid; each edge of a run between two stable orbits of the
    continuation curve is refined to where the multiplier crosses 1 (Brent's method
    on the multiplier minus 1, following the curve's stable orbit nearest in amplitude
    to the selected ones). Frequencies without a multiplier (no orbit, or a state
    reached by integration off the curve) count as not unstable, as in
    ``FrequencyResponse.planar_stable``.

    Parameters
    ----------
    params : Params
        The system the response was computed for.
    response : FrequencyResponse
        From :func:`~bva_lib.rolling.response.frequency_response` with the same ``harmonics`` and
        the out-of-plane multipliers computed (``planar_stability=True``, the default). An edge is
        refined only between orbits known to be stable (not with ``stability="choice"``).
    harmonics : int
        Harmonics of the harmonic balance the response was computed with.
    xtol : float
        Tolerance of each edge, rad/s.

    Returns
    -------
    PlaneBand
    """
    xtol = validation.real("xtol", xtol, low=0.0, low_open=True, unit="rad/s")
    omega = response.omega
    with np.errstate(invalid="ignore"):
        unstable = response.valid & (response.out_of_plane_multiplier >= 1.0)
    edges = np.flatnonzero(np.diff(np.concatenate([[0], unstable.astype(int), [0]])))
    runs = edges.reshape(-1, 2)
    if not len(runs):
        return PlaneBand([], [], "stable out of the plane at every frequency with an orbit")
    # between two stable neighbours of one curve: the out-of-plane multipliers only
    hb = BallHarmonicBalance(params, harmonics=harmonics, stability=False)

    def followable(k):
        # a stable orbit of the curve, with its out-of-plane multiplier
        if not (0 <= k < len(omega) and response.valid[k] and response.stable[k]):
            return False
        x = response.x_amplitude[k]
        on_curve = any(abs(o.x_amplitude - x) <= 1e-9 * x for o in response.orbits[k])
        return on_curve and bool(np.isfinite(response.out_of_plane_multiplier[k]))

    def edge(j, fallback):
        # the crossing between omega[j] and omega[j + 1], or the grid's frequency
        if not (followable(j) and followable(j + 1)):
            return fallback, False
        try:
            return float(_plane_crossing(hb, response, j, xtol)), True
        except _NoCrossing:
            return fallback, False

    intervals, refined = [], []
    for first, stop in runs:  # unstable at omega[first] ... omega[stop - 1]
        low, low_refined = edge(first - 1, float(omega[first]))
        high, high_refined = edge(stop - 1, float(omega[stop - 1]))
        intervals.append((low, high))
        refined.append((low_refined, high_refined))
    n_refined = sum(map(sum, refined))
    return PlaneBand(
        intervals,
        refined,
        (
            f"unstable out of the plane at {', '.join(f'{a:.6g}–{b:.6g}' for a, b in intervals)} "
            f"rad/s ({n_refined} of {2 * len(intervals)} edges refined)"
        ),
    )


@dataclass(frozen=True)
class PlaneBandChart(Outcome):
    """Where the planar orbits lose their plane, over frequency and force level.

    Attributes
    ----------
    omega : ndarray
        Forcing frequencies, rad/s.
    force_g : ndarray
        Force levels, multiples of g.
    multiplier : ndarray, shape (levels, frequencies)
        Largest out-of-plane Floquet multiplier of the planar orbit reached from rest;
        NaN where there is none (see ``status``).
    status : ndarray of str, shape (levels, frequencies)
        The :func:`bva_lib.frequency_response` status.
    messages : ndarray of str, shape (levels, frequencies)
        The :func:`bva_lib.frequency_response` message of each frequency.
    bands : list of PlaneBand
        Per level, the unstable intervals with their edges refined between the
        frequencies (:func:`bva_lib.out_of_plane_band`).
    """

    omega: np.ndarray
    force_g: np.ndarray
    multiplier: np.ndarray
    status: np.ndarray
    messages: np.ndarray
    bands: list

    @property
    def unstable(self):
        """Where the planar orbit exists and is unstable out of its plane."""
        with np.errstate(invalid="ignore"):
            return self.multiplier >= 1.0

    def intervals(self, level):
        """The unstable frequency intervals at force level index ``level``, as (low, high)
        in rad/s, their edges refined (``bands[level].intervals``)."""
        return self.bands[level].intervals


def plane_band_chart(params, omega, force_g, *, from_rest=True):
    """The out-of-plane stability of the planar response at each force level.

    Parameters
    ----------
    params : Params
        The system (with ``omega0_y`` for a carrier moving in y); its force is replaced
        by each level.
    omega : array_like
        Forcing frequencies, rad/s.
    force_g : array_like
        Force levels, multiples of g, > 0.
    from_rest : bool
        Where several stable planar orbits coexist, judge the one reached from rest (a
        time integration, as :func:`bva_lib.frequency_response` does by default); with
        False, the largest (the conservative choice, and much quicker where the response
        folds).

    Returns
    -------
    PlaneBandChart
    """
    omega = validation.frequencies("omega", omega)
    levels = validation.reals("force_g", force_g, low=0.0, low_open=True)
    multiplier = np.full((levels.size, omega.size), np.nan)
    status = np.empty((levels.size, omega.size), dtype=object)
    messages = np.empty((levels.size, omega.size), dtype=object)
    bands = []
    for i, level in enumerate(levels):
        forced = dataclasses.replace(params, f0=float(level) * params.g)
        response = frequency_response(forced, omega, check_from_rest=from_rest)
        multiplier[i], status[i] = response.out_of_plane_multiplier, response.status
        messages[i] = response.messages
        bands.append(out_of_plane_band(forced, response))
    return PlaneBandChart(omega, levels, multiplier, status, messages, bands)


@dataclass(frozen=True)
class PlanarDamping(Outcome):
    """The least absorber damping that keeps the ball planar (:func:`least_planar_n_eta`).

    Attributes
    ----------
    n_eta : float
        The least n_eta (1/s) at which every frequency of the band has a planar orbit
        inside the model's domain that is stable out of its plane (to the bisection's
        tolerance, from above); NaN when the bracket holds none.
    status : str
        ``"found"``, ``"below_bracket"`` (planar already at the low end searched, which
        is then returned), or ``"none_in_bracket"`` (not planar at the high end).
    message : str
        A sentence on the outcome.
    """

    n_eta: float
    status: str
    message: str


def _keeps_planar(params, omega, from_rest):
    response = frequency_response(params, omega, check_from_rest=from_rest)
    if not (response.valid.all() and response.planar_stable.all()):
        return False
    if from_rest:
        return True
    stable = [o for orbits in response.orbits for o in orbits if o.stable]
    return all(o.planar_stable for o in stable)


def least_planar_n_eta(params, omega, *, bracket=None, rtol=1e-3, from_rest=True):
    """The least n_eta that keeps the ball planar and in the model's domain over ``omega``.

    Bisection on n_eta (everything else as in ``params``), with the out-of-plane Floquet
    multipliers of :func:`bva_lib.frequency_response`. More damping is assumed to keep
    the plane better. Without a ``bracket`` one is found first by stepping from the
    system's own n_eta by factors of 2 (down while the ball stays planar, up while it
    does not), within 1/20 to 20 times that n_eta, so that the search stays near the
    system's damping; the result is checked at its end points.

    Parameters
    ----------
    params : Params
    omega : array_like
        The band's frequencies, rad/s.
    bracket : (float, float), optional
        The n_eta range searched, 1/s (default: found from the system's own, see above).
    rtol : float
        Relative width of the final bracket.
    from_rest : bool
        As in :func:`plane_band_chart`: with False, where stable planar orbits coexist every
        one of them must stay planar (the conservative choice, and quicker).

    Returns
    -------
    PlanarDamping
    """
    omega = validation.frequencies("omega", omega)
    rtol = validation.real("rtol", rtol, low=0.0, low_open=True)

    def planar(n_eta):
        return _keeps_planar(dataclasses.replace(params, n_eta=n_eta), omega, from_rest)

    if bracket is not None:
        low, high = validation.band("bracket", bracket, unit="1/s")
        if not planar(high):
            return _none_in_bracket(high)
        if planar(low):
            return _below_bracket(low)
    else:
        floor, ceiling = params.n_eta / 20, params.n_eta * 20
        if planar(params.n_eta):
            high, low = params.n_eta, params.n_eta / 2
            while planar(low):
                if low <= floor:
                    return _below_bracket(low)
                high, low = low, max(low / 2, floor)
        else:
            low, high = params.n_eta, 2 * params.n_eta
            while not planar(high):
                if high >= ceiling:
                    return _none_in_bracket(high)
                low, high = high, min(2 * high, ceiling)
    while high - low > rtol * high:
        middle = math.sqrt(low * high)
        low, high = (low, middle) if planar(middle) else (middle, high)
    return PlanarDamping(
        high,
        "found",
        f"the ball stays planar over the band for n_eta >= {high:.4g} 1/s (not at {low:.4g} 1/s)",
    )


def _none_in_bracket(high):
    message = f"no n_eta up to {high:.4g} 1/s keeps the ball planar over the band"
    return PlanarDamping(math.nan, "none_in_bracket", message)


def _below_bracket(low):
    return PlanarDamping(
        low,
        "below_bracket",
        f"the ball stays planar over the band already at n_eta = {low:.4g} "
        "1/s, the low end searched",
    )
