"""Tuning the absorber on the nonlinear model.

The paper tunes ``rbar`` and ``n_eta`` on the linearised model. Here the
objective is the largest steady-state carrier amplitude of the full nonlinear
model over a resonant band, at a chosen force level, computed with
:func:`bva_lib.frequency_response`, and minimised over (rbar, n_eta) by the
Nelder-Mead method in logarithmic variables.

The frequency windows of the nonlinear chapters come from the system itself:
:func:`~bva_lib.design.nonlinear_peak.resonant_band` spans its fixed points and linear peaks,
:func:`~bva_lib.design.nonlinear_peak.frequency_grid` puts enough frequencies across its narrowest
peak (:func:`~bva_lib.design.nonlinear_peak.peak_widths`), and
:func:`~bva_lib.design.nonlinear_peak.response_notes` says in words where a frequency response has
no numbers and why.
"""

import dataclasses
import math
import time
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize

from ..system import validation
from ..system.cache import cached
from ..system.outcome import Outcome
from ..system.params import units
from .nonlinear_peak import frequency_grid, nonlinear_peak, resonant_band

__all__ = [
    "NonlinearTuning",
    "nonlinear_optimum",
    "search_arguments",
]


@dataclass(frozen=True)
class NonlinearTuning(Outcome):
    """Result of :func:`nonlinear_optimum`.

    Attributes
    ----------
    rbar : float
        Optimum R - r, m (the start when no setting inside the domain was found).
    n_eta : float
        Optimum absorber damping, 1/s (likewise).
    peak : float
        Largest carrier amplitude over the band at the optimum, m; ``inf`` when no
        setting tried keeps the ball inside the model's domain, NaN when only solver
        failures were met.
    omega_peak : float
        Where that peak lies, rad/s; NaN unless a setting inside the domain was found.
    start_peak : float
        The same for the starting setting, m (``inf``: the ball leaves the domain at the
        start; NaN: the solver failed there).
    evaluations : int
        Peak evaluations used.
    seconds : float
        Wall time, s.
    status : str
        ``"ok"`` (converged to the tolerance), ``"budget"`` (stopped by
        ``max_evaluations`` or ``max_seconds``; the best setting found is returned),
        ``"left_domain"`` (no setting tried keeps the ball inside the model's domain),
        ``"not_planar"`` (with ``planar``: none keeps it inside and in its plane)
        or ``"solver_failed"`` (no setting tried was solved inside the domain, and the
        solver failed at some).
    message : str
        A sentence on the outcome.
    start_status : str
        ``status`` of :class:`~bva_lib.design.nonlinear_peak.NonlinearPeak` at the start.
    outside : int
        Settings tried at which the ball left the model's domain.
    failed : int
        Settings tried at which the solver failed.
    solves : int
        The work spent, in harmonic-balance solves (``NonlinearPeak.solves`` summed
        over the settings tried).
    """

    rbar: float
    n_eta: float
    peak: float
    omega_peak: float
    start_peak: float
    evaluations: int
    seconds: float
    status: str = "ok"
    message: str = ""
    start_status: str = "ok"
    outside: int = 0
    failed: int = 0
    solves: int = 0

    @property
    def found(self):
        """A setting inside the model's domain was found (``peak`` is finite)."""
        return self.status in ("ok", "budget")


class _OutOfBudget(Exception):
    """Raised inside the objective when a budget (``max_seconds``, ``max_solves``) is spent."""


# Settings tried around a start at which the ball leaves the domain: factors on rbar and
# n_eta (a shorter, better damped ball swings less).
RESCUE_RBAR = (1.0, 0.9, 0.8, 1.1)
RESCUE_N_ETA = (1.0, 2.0, 4.0)


def search_arguments(params, band_spreads=(0.55, 1.25)):
    """The band, grid and fallback setting of the book's nonlinear search, from the system.

    The chapter on nonlinear tuning and the chapter on spatial motion search with these,
    so that both find the same optimum for the same system.

    Parameters
    ----------
    params : Params
        The system at its design force.
    band_spreads : (float, float)
        Multiples of the spread between the fixed points by which the band reaches below and above
        the system's fixed points and main linear peaks
        (:func:`~bva_lib.design.nonlinear_peak.resonant_band`, leaving out resonances below half
        the largest peak).

    Returns
    -------
    dict
        Keyword arguments of :func:`nonlinear_optimum`: ``band`` (rad/s), ``n_omega``
        (61 frequencies, more where the start's peaks are narrow; each peak is refined
        between them by :func:`bva_lib.response_extreme`) and ``alternatives`` (the
        linear minimax optimum, where the search may begin if the start leaves the
        model's domain).
    """
    from ..linear.optimal import tune

    band = resonant_band(params, *band_spreads, least_peak=0.5)
    n_omega = len(frequency_grid(params, band, 61, per_width=3))
    optimum = tune(params, "minimax")
    return {"band": band, "n_omega": n_omega, "alternatives": [(optimum.rbar, optimum.n_eta)]}


def nonlinear_optimum(
    params,
    band=None,
    start=None,
    n_omega=61,
    xatol=1e-4,
    *,
    max_evaluations=400,
    max_solves=None,
    max_seconds=None,
    alternatives=(),
    planar=False,
):
    """Minimise the nonlinear peak carrier amplitude over (rbar, n_eta).

    A setting at which the ball leaves the model's domain somewhere in the band (or at
    which the solver fails) counts as infinitely bad. If the start is such a setting,
    the ``alternatives`` and a few settings around the start are tried first (rbar
    times 0.8 to 1.1, n_eta times 1 to 4) and the search starts from the best of them
    inside the domain; if none is, the result says so (``status``) instead of searching.

    Parameters
    ----------
    params : Params
        The system, with its force level ``f0``; ``rbar`` and ``n_eta`` are the start
        unless ``start`` is given.
    band : (float, float), optional
        Resonant band, rad/s; default 0.8 to 1.25 omega0.
    start : (float, float), optional
        Starting (rbar, n_eta).
    n_omega : int
        Frequencies per peak evaluation.
    xatol : float
        Tolerance on log(rbar) and log(n_eta).
    max_evaluations : int
        Most evaluations the Nelder-Mead search may use (its ``maxfev``).
    max_solves : int, optional
        Most harmonic-balance solves the whole search may spend
        (``NonlinearPeak.solves``; a budget of work proportional to processor time,
        the same on every machine): once spent, the search stops with the best setting
        found so far.
    max_seconds : float, optional
        Processor time (of this process, ``time.process_time()``, s) after which the
        search stops with the best setting found so far. Processor time rather than wall
        time, so that other work on a shared machine does not cut the search short.
    alternatives : sequence of (float, float)
        Settings (rbar, n_eta) to try when the start leaves the model's domain, for
        example the linear optimum of the structure.
    planar : bool
        Keep the ball in its plane: a setting at which a stable planar orbit in the band is
        unstable out of its plane counts as infinitely bad, like one that leaves the model's domain
        (:func:`~bva_lib.design.nonlinear_peak.nonlinear_peak` with ``planar=True``).

    The result is kept in the build's cache (:mod:`bva_lib.system.cache`) unless a budget of
    processor seconds makes it depend on the machine.

    Returns
    -------
    NonlinearTuning
        ``status`` and ``message`` say whether the search converged, stopped at its
        budget, or found no setting inside the model's domain.
    """
    search = _nonlinear_optimum if max_seconds is not None else _cached_optimum
    return search(
        params,
        band,
        start,
        n_omega,
        xatol,
        max_evaluations=max_evaluations,
        max_solves=max_solves,
        max_seconds=max_seconds,
        alternatives=alternatives,
        planar=planar,
    )


def _nonlinear_optimum(
    params,
    band=None,
    start=None,
    n_omega=61,
    xatol=1e-4,
    *,
    max_evaluations=400,
    max_solves=None,
    max_seconds=None,
    alternatives=(),
    planar=False,
):
    """:func:`nonlinear_optimum`, not cached."""
    began, began_cpu = time.perf_counter(), time.process_time()
    rbar0, n_eta0 = start if start is not None else (params.rbar, params.n_eta)
    unit = units()
    rbar0 = validation.real("start rbar", rbar0, low=0.0, low_open=True, unit=unit["rbar"])
    n_eta0 = validation.real("start n_eta", n_eta0, low=0.0, low_open=True, unit=unit["n_eta"])
    max_evaluations = validation.count("max_evaluations", max_evaluations, 3)
    if max_solves is not None:
        max_solves = validation.count("max_solves", max_solves, 1)
    if max_seconds is not None:
        max_seconds = validation.real("max_seconds", max_seconds, low=0.0, low_open=True, unit="s")
    count = 0
    spent = {"solves": 0, "over": ""}  # work done, and which budget ran out
    tried = {}  # (log rbar, log n_eta) -> NonlinearPeak: no setting is solved twice
    best = {"value": math.inf, "x": None}

    def peak_at(v):
        key = (float(v[0]), float(v[1]))
        if key not in tried:
            if tried:  # the start is always evaluated
                if max_seconds is not None and time.process_time() - began_cpu > max_seconds:
                    spent["over"] = (
                        f"{time.process_time() - began_cpu:.0f} s of processor time (the "
                        f"budget of {max_seconds:g} s)"
                    )
                    raise _OutOfBudget
                if max_solves is not None and spent["solves"] >= max_solves:
                    spent["over"] = (
                        f"{spent['solves']} harmonic-balance solves (the budget of {max_solves})"
                    )
                    raise _OutOfBudget
            trial = dataclasses.replace(params, rbar=math.exp(key[0]), n_eta=math.exp(key[1]))
            tried[key] = nonlinear_peak(trial, band, n_omega, planar=planar)
            spent["solves"] += tried[key].solves
        return tried[key]

    def objective(v):
        nonlocal count
        count += 1
        found = peak_at(v)
        value = found.peak if found.status == "ok" else math.inf  # NaN, inf: unusable
        if value < best["value"]:
            best.update(value=value, x=np.array(v, dtype=float))
        return value

    def result(x, status, message):
        statuses = [p.status for p in tried.values()]
        outside, failed = statuses.count("left_domain"), statuses.count("solver_failed")
        at_start = np.array_equal(x, np.log([rbar0, n_eta0]))
        rbar, n_eta = (rbar0, n_eta0) if at_start else (float(v) for v in np.exp(x))
        found = tried.get((float(x[0]), float(x[1])))
        peak, omega_peak = (found.peak, found.omega) if found else (math.nan, math.nan)
        if status not in ("ok", "budget"):
            peak = math.inf if status in ("left_domain", "not_planar") else math.nan
        return NonlinearTuning(
            rbar,
            n_eta,
            peak,
            omega_peak,
            start_found.peak,
            count + 1,
            time.perf_counter() - began,
            status,
            message,
            start_found.status,
            outside,
            failed,
            spent["solves"],
        )

    x0 = np.log([rbar0, n_eta0])
    start_peak = objective(x0)
    start_found = tried[(float(x0[0]), float(x0[1]))]
    out_of_time = False
    if not math.isfinite(start_peak):
        others = [
            np.log(validation.reals("alternative", pair, low=0.0, low_open=True))
            for pair in alternatives
        ]
        others += [
            x0 + np.log([factor_r, factor_n])
            for factor_r in RESCUE_RBAR
            for factor_n in RESCUE_N_ETA
            if (factor_r, factor_n) != (1.0, 1.0)
        ]
        try:
            for other in others:
                objective(other)
        except _OutOfBudget:
            out_of_time = True
        if best["x"] is None:
            statuses = [p.status for p in tried.values()]
            status = (
                "solver_failed"
                if "solver_failed" in statuses
                else ("not_planar" if "not_planar" in statuses else "left_domain")
            )
            outside, failed = statuses.count("left_domain"), statuses.count("solver_failed")
            off_plane = statuses.count("not_planar")
            parts = []  # what happened at the settings tried
            if outside:
                parts.append(f"at {outside} the ball leaves the model's domain in the band")
            if off_plane:
                parts.append(f"at {off_plane} it leaves its plane in the band")
            if failed:
                parts.append(f"at {failed} the solver failed")
            budget = f" before the budget ran out at {spent['over']}" if out_of_time else ""
            kept_in = " with the ball in its plane" if planar else ""
            message = (
                f"no setting inside the model's domain{kept_in}: of {len(tried)} settings tried "
                f"{'(the alternatives given and those) ' if alternatives else ''}"
                f"around the start{budget} (rbar x {min(RESCUE_RBAR):g} to "
                f"{max(RESCUE_RBAR):g}, n_eta x {min(RESCUE_N_ETA):g} to "
                f"{max(RESCUE_N_ETA):g}), {' and '.join(parts)}"
            )
            return result(x0, status, message)
        x0 = best["x"]
    if not out_of_time:
        simplex = np.array([x0, x0 + [0.05, 0.0], x0 + [0.0, 0.2]])
        try:
            search = minimize(
                objective,
                x0,
                method="Nelder-Mead",
                options={
                    "xatol": xatol,
                    "fatol": 1e-7,
                    "initial_simplex": simplex,
                    "maxfev": max_evaluations,
                },
            )
        except _OutOfBudget:
            out_of_time = True
    if out_of_time:
        message = (
            f"stopped after {spent['over']} before converging: the best setting found is returned"
        )
        return result(best["x"], "budget", message)
    if search.status == 0:
        return result(search.x, "ok", f"converged after {count + 1} evaluations")
    message = (
        f"stopped after {count + 1} evaluations (the budget of {max_evaluations}) before "
        "converging: the best setting found is returned"
    )
    return result(search.x, "budget", message)


_cached_optimum = cached(_nonlinear_optimum)
