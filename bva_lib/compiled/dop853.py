"""SciPy's DOP853 with terminal events, compiled by Numba for the model's kernels.

The algorithm of ``scipy.integrate.DOP853`` as :func:`scipy.integrate.solve_ivp`
runs it with ``dense_output=True`` and terminal events of direction -1: the same
coefficients (taken from SciPy), initial step, error norm, step control, dense output,
event detection at step ends and root search (Brent's method with SciPy's tolerances).
What changes is the cost of a step, about a hundred times less: the loop and the
equations are compiled, instead of one Python call per stage. The equations are the
kernels of :mod:`bva_lib.compiled.kernels`, chosen by their ``kind``; a solver of any
other equations uses :func:`bva_lib.compiled.integrate.integrate`.

The step sizes differ from SciPy's only by rounding (the error estimate is a difference
of stages, summed in another order), about 1e-8 relative; tests check the steps,
trajectories, event times and dense output against ``solve_ivp``.

Compiled code is cached on disk (Numba's ``cache=True``), so a new process loads it in
a fraction of a second instead of compiling it again. Numba notices a change of this
file but not of the kernels compiled into the integrator, so on import the integrator's
cached code is removed when the kernels' source differs from the one it was compiled
with (:func:`bva_lib.compiled.numba_cache.forget_stale`).
"""

import math
from typing import NamedTuple

import numba
import numpy as np
from scipy.integrate._ivp import dop853_coefficients as _coefficients

from . import kernels
from .kernels import derivatives, event_values
from .numba_cache import forget_stale

__all__ = [
    "run",
    "Run",
    "EVENTS",
    "CACHED",
    "DenseSolution",
    "COMPLETED_CODE",
    "EVENT_CODE",
    "FAILED_CODE",
]

COMPLETED_CODE, EVENT_CODE, FAILED_CODE = 0, 1, -1


_N_STAGES = _coefficients.N_STAGES  # 12
_A = np.ascontiguousarray(_coefficients.A[:_N_STAGES, :_N_STAGES])
_B = np.ascontiguousarray(_coefficients.B)
_C = np.ascontiguousarray(_coefficients.C[:_N_STAGES])
_E3 = np.ascontiguousarray(_coefficients.E3)
_E5 = np.ascontiguousarray(_coefficients.E5)
_D = np.ascontiguousarray(_coefficients.D)
_A_EXTRA = np.ascontiguousarray(_coefficients.A[_N_STAGES + 1 :])
_C_EXTRA = np.ascontiguousarray(_coefficients.C[_N_STAGES + 1 :])
_N_EXTENDED = _coefficients.N_STAGES_EXTENDED  # 16
_POWER = _coefficients.INTERPOLATOR_POWER  # 7
_EPS = np.finfo(float).eps
SAFETY, MIN_FACTOR, MAX_FACTOR = 0.9, 0.2, 10.0
_ERROR_EXPONENT = -1.0 / (7 + 1)  # the error estimator's order is 7


@numba.njit(cache=True, error_model="numpy")
def _rms(v):
    return math.sqrt(np.sum(v * v) / v.size)


@numba.njit(cache=True, error_model="numpy")
def _initial_step(kind, p, t0, y0, f0, t_bound, max_step, rtol, atol):
    """SciPy's select_initial_step for order 7, forwards."""
    interval = abs(t_bound - t0)
    if interval == 0.0:
        return 0.0
    scale = atol + np.abs(y0) * rtol
    d0, d1 = _rms(y0 / scale), _rms(f0 / scale)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h0 = min(h0, interval)
    f1 = np.empty_like(y0)
    derivatives(kind, p, t0 + h0, y0 + h0 * f0, f1)
    d2 = _rms((f1 - f0) / scale) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / 8.0)
    return min(100 * h0, h1, interval, max_step)


@numba.njit(cache=True, error_model="numpy")
def _dense(t_old, h, y_old, F, t, out):
    """SciPy's Dop853DenseOutput at one time t, written into ``out``."""
    x = (t - t_old) / h
    out[:] = 0.0
    for i in range(_POWER):
        out += F[_POWER - 1 - i]
        if i % 2 == 0:
            out *= x
        else:
            out *= 1 - x
    out += y_old


@numba.njit(cache=True, error_model="numpy")
def _event_at(kind, p, t_old, h, y_old, F, t, which, y_tmp, g_tmp):
    _dense(t_old, h, y_old, F, t, y_tmp)
    event_values(kind, p, t, y_tmp, g_tmp)
    return g_tmp[which]


@numba.njit(cache=True, error_model="numpy")
def _brentq(kind, p, t_old, h, y_old, F, xa, xb, which, y_tmp, g_tmp):
    """scipy.optimize.brentq (its C algorithm) on one event over the dense output,
    with solve_ivp's tolerances xtol = rtol = 4 eps; NaN where SciPy raises (no sign
    change over the step, or no convergence)."""
    xtol = rtol = 4 * _EPS
    xpre, xcur = xa, xb
    xblk, fblk, spre, scur = 0.0, 0.0, 0.0, 0.0
    fpre = _event_at(kind, p, t_old, h, y_old, F, xpre, which, y_tmp, g_tmp)
    fcur = _event_at(kind, p, t_old, h, y_old, F, xcur, which, y_tmp, g_tmp)
    if fpre == 0:
        return xpre
    if fcur == 0:
        return xcur
    if np.signbit(fpre) == np.signbit(fcur):  # SciPy's brentq raises ValueError here
        return np.nan
    for _ in range(100):
        if fpre != 0 and fcur != 0 and (np.signbit(fpre) != np.signbit(fcur)):
            xblk, fblk = xpre, fpre
            spre = scur = xcur - xpre
        if abs(fblk) < abs(fcur):
            xpre, xcur, xblk = xcur, xblk, xcur
            fpre, fcur, fblk = fcur, fblk, fcur
        delta = (xtol + rtol * abs(xcur)) / 2
        sbis = (xblk - xcur) / 2
        if fcur == 0 or abs(sbis) < delta:
            return xcur
        if abs(spre) > delta and abs(fcur) < abs(fpre):
            if xpre == xblk:
                stry = -fcur * (xcur - xpre) / (fcur - fpre)
            else:
                dpre = (fpre - fcur) / (xpre - xcur)
                dblk = (fblk - fcur) / (xblk - xcur)
                stry = -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
            if 2 * abs(stry) < min(abs(spre), 3 * abs(sbis) - delta):
                spre, scur = scur, stry
            else:
                spre, scur = sbis, sbis
        else:
            spre, scur = sbis, sbis
        xpre, fpre = xcur, fcur
        if abs(scur) > delta:
            xcur += scur
        else:
            xcur += delta if sbis > 0 else -delta
        fcur = _event_at(kind, p, t_old, h, y_old, F, xcur, which, y_tmp, g_tmp)
    return np.nan  # not converged in 100 iterations (SciPy raises RuntimeError)


@numba.njit(cache=True, error_model="numpy")
def _run(kind, p, n_events, t0, t_bound, y0, rtol, atol, max_step, t_eval, breaks, break_origin):
    n = y0.size
    capacity = 256
    ts = np.empty(capacity + 1)
    hs = np.empty(capacity)
    y_olds = np.empty((capacity, n))
    Fs = np.empty((capacity, _POWER, n))
    y_eval = np.empty((t_eval.size, n))
    K = np.empty((_N_EXTENDED, n))
    y = y0.copy()
    f = np.empty(n)
    y_new = np.empty(n)
    y_tmp, y_out = np.empty(n), np.empty(n)
    g, g_new, g_tmp = np.empty(n_events), np.empty(n_events), np.empty(n_events)
    derivatives(kind, p, t0, y, f)
    if n_events:
        event_values(kind, p, t0, y, g)
    h_abs = _initial_step(kind, p, t0, y, f, t_bound, max_step, rtol, atol)
    t = t0
    ts[0] = t0
    steps, i_eval = 0, 0
    if t_bound == t0:  # nothing to integrate: SciPy finishes at once
        while i_eval < t_eval.size and t_eval[i_eval] <= t0:
            y_eval[i_eval] = y
            i_eval += 1
        return (COMPLETED_CODE, -1, np.nan, ts[:1], hs[:0], y_olds[:0], Fs[:0], y_eval[:i_eval], y)
    status, which, t_event = COMPLETED_CODE, -1, np.nan
    # with breaks > 0, steps end at break_origin + k breaks (the kinks of an input): the
    # first after t0, less one within 1e-9 breaks of t0 (a kink already behind the start)
    next_break = 1
    if breaks > 0:
        next_break = int(np.floor((t0 - break_origin) / breaks + 1e-9)) + 1
    while True:
        # --- one step of RungeKutta._step_impl
        min_step = 10 * abs(np.nextafter(t, np.inf) - t)
        if h_abs > max_step:
            h_abs = max_step
        elif h_abs < min_step:
            h_abs = min_step
        rejected = False
        while True:
            if h_abs < min_step:
                return (
                    FAILED_CODE,
                    -1,
                    t,
                    ts[: steps + 1],
                    hs[:steps],
                    y_olds[:steps],
                    Fs[:steps],
                    y_eval[:i_eval],
                    y,
                )
            t_new = t + h_abs
            if t_new - t_bound > 0:
                t_new = t_bound
            at_break = False
            if breaks > 0:
                t_break = break_origin + next_break * breaks
                if t_new >= t_break:
                    t_new, at_break = t_break, True
            h = t_new - t
            h_abs = abs(h)
            K[0] = f
            for s in range(1, _N_STAGES):  # rk_step: y + np.dot(K[:s].T, a[:s]) * h
                for i in range(n):
                    acc = 0.0
                    for j in range(s):
                        acc += K[j, i] * _A[s, j]
                    y_tmp[i] = y[i] + acc * h
                derivatives(kind, p, t + _C[s] * h, y_tmp, K[s])
            for i in range(n):  # y + h * np.dot(K[:-1].T, B)
                acc = 0.0
                for j in range(_N_STAGES):
                    acc += K[j, i] * _B[j]
                y_new[i] = y[i] + h * acc
            derivatives(kind, p, t + h, y_new, K[_N_STAGES])
            err5_2, err3_2 = 0.0, 0.0
            for i in range(n):
                scale = atol + max(abs(y[i]), abs(y_new[i])) * rtol
                e5, e3 = 0.0, 0.0
                for j in range(_N_STAGES + 1):
                    e5 += K[j, i] * _E5[j]
                    e3 += K[j, i] * _E3[j]
                err5_2 += (e5 / scale) ** 2
                err3_2 += (e3 / scale) ** 2
            if err5_2 == 0 and err3_2 == 0:
                error_norm = 0.0
            else:
                error_norm = abs(h) * err5_2 / math.sqrt((err5_2 + 0.01 * err3_2) * n)
            if error_norm < 1:
                if error_norm == 0:
                    factor = MAX_FACTOR
                else:
                    factor = min(MAX_FACTOR, SAFETY * error_norm**_ERROR_EXPONENT)
                if rejected:
                    factor = min(1.0, factor)
                h_abs *= factor
                break
            h_abs *= max(MIN_FACTOR, SAFETY * error_norm**_ERROR_EXPONENT)
            rejected = True
        # --- dense output of the step (DOP853._dense_output_impl)
        if steps == capacity:
            capacity *= 2
            ts2 = np.empty(capacity + 1)
            ts2[: steps + 1] = ts[: steps + 1]
            ts = ts2
            hs2 = np.empty(capacity)
            hs2[:steps] = hs[:steps]
            hs = hs2
            y2 = np.empty((capacity, n))
            y2[:steps] = y_olds[:steps]
            y_olds = y2
            F2 = np.empty((capacity, _POWER, n))
            F2[:steps] = Fs[:steps]
            Fs = F2
        for s in range(_N_STAGES + 1, _N_EXTENDED):
            a = _A_EXTRA[s - _N_STAGES - 1]
            for i in range(n):
                acc = 0.0
                for j in range(s):
                    acc += K[j, i] * a[j]
                y_tmp[i] = y[i] + acc * h
            derivatives(kind, p, t + _C_EXTRA[s - _N_STAGES - 1] * h, y_tmp, K[s])
        F = Fs[steps]
        f_new = K[_N_STAGES]
        for i in range(n):
            delta_y = y_new[i] - y[i]
            F[0, i] = delta_y
            F[1, i] = h * K[0, i] - delta_y
            F[2, i] = 2 * delta_y - h * (f_new[i] + K[0, i])
            for r in range(_POWER - 3):
                acc = 0.0
                for j in range(_N_EXTENDED):
                    acc += _D[r, j] * K[j, i]
                F[3 + r, i] = h * acc
        y_olds[steps] = y
        hs[steps] = h
        t_old = t
        t = t_new
        if at_break:
            next_break += 1
        y[:] = y_new
        f[:] = f_new
        steps += 1
        ts[steps] = t
        finished = t - t_bound >= 0
        # --- terminal events of direction -1, found at the step's end
        if n_events:
            event_values(kind, p, t, y, g_new)
            first = np.inf
            for e in range(n_events):
                if g[e] >= 0 and g_new[e] <= 0:
                    root = _brentq(
                        kind, p, t_old, h, y_olds[steps - 1], F, t_old, t, e, y_tmp, g_tmp
                    )
                    if np.isnan(root):  # the event's root search failed
                        ts[steps] = t
                        return (
                            FAILED_CODE,
                            e,
                            t,
                            ts[: steps + 1],
                            hs[:steps],
                            y_olds[:steps],
                            Fs[:steps],
                            y_eval[:i_eval],
                            y,
                        )
                    if root < first:
                        first, which = root, e
            if first < np.inf:
                status, t_event = EVENT_CODE, first
                t = first
                ts[steps] = first
                _dense(t_old, h, y_olds[steps - 1], F, first, y)  # the state at the event
            g[:] = g_new
        # --- outputs at t_eval within (t_old, t]
        while i_eval < t_eval.size and t_eval[i_eval] <= t:
            _dense(t_old, h, y_olds[steps - 1], F, t_eval[i_eval], y_out)
            y_eval[i_eval] = y_out
            i_eval += 1
        if status == EVENT_CODE or finished:
            return (
                status,
                which,
                t_event,
                ts[: steps + 1],
                hs[:steps],
                y_olds[:steps],
                Fs[:steps],
                y_eval[:i_eval],
                y,
            )


class DenseSolution:
    """The dense output of a compiled integration, called like SciPy's ``OdeSolution``.

    ``solution(t)`` gives the state at a time (shape (n,)) or at an array of times
    (shape (n, m)); at a step boundary the earlier step's interpolant is used, as
    SciPy does. Before the first step (an integration that failed at once) it is the
    initial state.
    """

    def __init__(self, ts, hs, y_olds, Fs, y0):
        self.ts, self.hs, self.y_olds, self.Fs, self.y0 = ts, hs, y_olds, Fs, y0
        self.t_min, self.t_max = float(ts[0]), float(ts[-1])

    def __call__(self, t):
        t = np.asarray(t, dtype=float)
        scalar = t.ndim == 0
        times = np.atleast_1d(t)
        if len(self.hs) == 0:
            y = np.repeat(self.y0[None, :], times.size, axis=0)
            return y[0] if scalar else y.T
        segment = np.clip(np.searchsorted(self.ts, times, side="left") - 1, 0, len(self.hs) - 1)
        x = ((times - self.ts[segment]) / self.hs[segment])[:, None]
        F = self.Fs[segment]
        y = np.zeros((times.size, self.y_olds.shape[1]))
        for i in range(_POWER):
            y += F[:, _POWER - 1 - i]
            y *= x if i % 2 == 0 else 1 - x
        y += self.y_olds[segment]
        return y[0] if scalar else y.T


class Run(NamedTuple):
    """The outcome of :func:`run`.

    Attributes
    ----------
    code : int
        ``COMPLETED_CODE`` (0), ``EVENT_CODE`` (1) or ``FAILED_CODE`` (-1).
    which : int
        The event that stopped the integration, or whose root search failed (-1 if none).
    t_end : float
        The event's time, or where the integrator failed, s; NaN when completed.
    ts : ndarray
        The step boundaries, from the start (the last one the event's time).
    y_eval : ndarray, shape (len(t_eval), n)
        The states at the output times reached.
    solution : DenseSolution
    states : ndarray, shape (len(ts), n)
        The states at the step boundaries (the last one at the event).
    """

    code: int
    which: int
    t_end: float
    ts: np.ndarray
    y_eval: np.ndarray
    solution: DenseSolution
    states: np.ndarray


EVENTS = {
    kernels.ROLLING: (0, 2),
    kernels.STICK: (0, 2, 3),
    kernels.SLIP: (0, 2, 3),
    kernels.SPATIAL: (0, 2),
}
"""The numbers of terminal events each kernel can give (its first 0, 2 or 3 events)."""


def run(
    kind,
    parameters,
    n_events,
    t_span,
    y0,
    *,
    rtol,
    atol,
    t_eval=None,
    max_step=np.inf,
    breaks=0.0,
    break_origin=None,
):
    """Integrate a model kernel from ``t_span[0]`` to ``t_span[1]`` (forwards).

    Parameters
    ----------
    kind : int
        The kernel's model (``bva_lib.compiled.kernels.ROLLING``, ...).
    parameters : ndarray
        From :func:`bva_lib.compiled.kernels.parameters`.
    n_events : int
        How many of the kernel's events are terminal (:data:`EVENTS`).
    t_span : (float, float)
        Start and end times, s (end >= start).
    y0 : array_like
        Initial state.
    rtol, atol : float
        Tolerances, as in :func:`scipy.integrate.solve_ivp`.
    t_eval : array_like, optional
        Output times (sorted, inside ``t_span``).
    max_step : float
        Largest step, s.
    breaks : float
        With ``breaks > 0``, no step crosses a time ``break_origin + k breaks`` (k an
        integer): each step ends at the next such time at the latest, so that the kinks
        of an input sampled at that step (a record, linear between samples, from
        ``break_origin``) fall on step ends and every step integrates a smooth
        right-hand side. 0: no breaks (SciPy's steps).
    break_origin : float, optional
        The time of one break, s (a record's first sample); default ``t_span[0]``. A
        run that starts between breaks (a segment of a stick-slip motion, from an
        event) keeps the record's grid.

    Returns
    -------
    Run

    Raises
    ------
    ValueError
        For an unknown ``kind``, a number of events the kernel does not give, or an end
        time before the start.
    """
    if kind not in EVENTS:
        raise ValueError(f"kind must be one of {sorted(EVENTS)}, got {kind!r}")
    if n_events not in EVENTS[kind]:
        raise ValueError(
            f"n_events: the kernel {kind} gives {EVENTS[kind]} events, got {n_events!r}"
        )
    if not t_span[1] >= t_span[0]:
        raise ValueError(f"t_span: the end must not come before the start, got {t_span!r}")
    if not (math.isfinite(breaks) and breaks >= 0):
        raise ValueError(f"breaks must be a finite step >= 0 s, got {breaks!r}")
    break_origin = float(t_span[0]) if break_origin is None else break_origin
    if not math.isfinite(break_origin):
        raise ValueError(f"break_origin must be a finite time, s, got {break_origin!r}")
    t_eval = np.ascontiguousarray(np.empty(0) if t_eval is None else t_eval, dtype=float)
    y0 = np.array(y0, dtype=float)  # a contiguous copy
    code, which, t_end, ts, hs, y_olds, Fs, y_eval, y_end = _run(
        int(kind),
        np.ascontiguousarray(parameters, dtype=float),
        int(n_events),
        float(t_span[0]),
        float(t_span[1]),
        y0,
        float(rtol),
        float(atol),
        float(max_step),
        t_eval,
        float(breaks),
        float(break_origin),
    )
    states = np.vstack([y_olds, y_end[None]])
    return Run(code, which, t_end, ts, y_eval, DenseSolution(ts, hs, y_olds, Fs, y0), states)


CACHED = (_rms, _initial_step, _dense, _event_at, _brentq, _run)
"""The functions compiled into Numba's on-disk cache."""

forget_stale(CACHED)  # before Numba loads them
