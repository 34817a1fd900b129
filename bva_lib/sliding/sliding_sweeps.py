"""Sweeps of the sliding ball over its friction coefficient: the carrier's peak, the band
where rolling gives way to sliding, and the peaks refined.

:func:`sliding_peak_sweep` and :func:`sliding_band_sweep` run
:func:`bva_lib.sliding.sliding.steady_state_sliding` over coefficients and frequencies;
:func:`refined_sliding_peaks` refines each coefficient's peak by Brent's method.
"""

from dataclasses import dataclass

import numpy as np

from ..system import validation
from ..system.outcome import BUDGET, OK, Outcome
from .sliding import steady_state_sliding

__all__ = [
    "SlidingPeakSweep",
    "sliding_peak_sweep",
    "SlidingBandSweep",
    "sliding_band_sweep",
    "RefinedSlidingPeaks",
    "refined_sliding_peaks",
]


@dataclass(frozen=True)
class SlidingPeakSweep(Outcome):
    """Steady states of the sliding model over friction coefficients and frequencies.

    The result of :func:`sliding_peak_sweep`. Rows are static coefficients, columns
    frequencies.

    Attributes
    ----------
    mu_s : ndarray, shape (n_mu,)
        Static friction coefficients, dimensionless.
    mu_k : ndarray, shape (n_mu,)
        Kinetic coefficients ``kinetic_ratio * mu_s``, dimensionless.
    omega : ndarray, shape (n_omega,)
        Forcing frequencies, rad/s.
    x_amplitude : ndarray, shape (n_mu, n_omega)
        Steady carrier amplitude, m; NaN where the ball left the model's domain.
    slip_fraction : ndarray, shape (n_mu, n_omega)
        Share of the period spent slipping, 0 to 1; NaN where the ball left the domain.
    valid : ndarray of bool, shape (n_mu, n_omega)
        True where the steady state lies inside the model's domain.
    converged : ndarray of bool, shape (n_mu, n_omega)
        True where the steady state converged to its tolerance.
    status : ndarray of str, shape (n_mu, n_omega)
        The ``status`` of :func:`~bva_lib.sliding.sliding.steady_state_sliding` at each
        coefficient and frequency (:mod:`bva_lib.system.outcome`).
    """

    mu_s: np.ndarray
    mu_k: np.ndarray
    omega: np.ndarray
    x_amplitude: np.ndarray
    slip_fraction: np.ndarray
    valid: np.ndarray
    converged: np.ndarray
    status: np.ndarray

    @property
    def peak(self):
        """Largest carrier amplitude over the frequencies, per ``mu_s``, m (NaN if none valid)."""
        a = np.where(self.valid, self.x_amplitude, -np.inf)
        return np.where(self.valid.any(axis=1), a.max(axis=1), np.nan)

    @property
    def omega_peak(self):
        """Frequency of :attr:`peak` per ``mu_s``, rad/s (NaN if none valid)."""
        a = np.where(self.valid, self.x_amplitude, -np.inf)
        return np.where(self.valid.any(axis=1), self.omega[np.argmax(a, axis=1)], np.nan)


def sliding_peak_sweep(params, mu_s, omega, *, kinetic_ratio=0.8, progress=None, **options):
    """Peak steady carrier amplitude of the sliding model against the lining's friction.

    For each static coefficient, :func:`~bva_lib.sliding.sliding.steady_state_sliding` (from rest)
    at every frequency, with the kinetic coefficient ``mu_k = kinetic_ratio * mu_s``.

    Parameters
    ----------
    params : Params
        The system.
    mu_s : array_like
        Static friction coefficients, dimensionless, >= 0; a non-empty 1-D sequence.
    omega : array_like
        Forcing frequencies, rad/s, > 0; a non-empty 1-D sequence.
    kinetic_ratio : float
        mu_k / mu_s, dimensionless, 0 <= kinetic_ratio <= 1. Default 0.8.
    progress : callable, optional
        Wraps the loop's iterable in a progress bar, called as ``progress(iterable,
        desc=..., unit=...)``: :func:`bva_lib.book.progress.progress` in a notebook.
        None (the default) shows none.
    **options
        Passed to :func:`~bva_lib.sliding.sliding.steady_state_sliding` (``tol``, ``rtol``, ...).

    Returns
    -------
    SlidingPeakSweep
        With ``peak`` (m) per coefficient, the amplitudes (m) and slip fractions per
        coefficient and frequency.

    Raises
    ------
    ValueError
        If a coefficient is negative or not a real number, ``mu_s`` or ``omega`` is
        empty or not 1-D, a frequency is not > 0, or ``kinetic_ratio`` is outside [0, 1].
    """
    from ..system import validation

    mu_s = np.atleast_1d(validation.reals("mu_s", mu_s, low=0.0))
    if mu_s.ndim != 1 or mu_s.size == 0:
        raise ValueError(f"mu_s must be a non-empty 1-D sequence of coefficients, got {mu_s!r}")
    omega = validation.frequencies("omega", omega)
    kinetic_ratio = validation.real("kinetic_ratio", kinetic_ratio, low=0.0, high=1.0)
    mu_k = kinetic_ratio * mu_s
    coefficients = zip(mu_s, mu_k, strict=True)
    if progress is not None:
        coefficients = progress(list(coefficients), desc="friction coefficients")
    states = [
        [steady_state_sliding(params, w, float(s), float(k), **options) for w in omega]
        for s, k in coefficients
    ]

    def table(get, dtype=float):
        return np.array([[get(state) for state in row] for row in states], dtype=dtype)

    valid = table(lambda state: state.valid, bool)
    return SlidingPeakSweep(
        mu_s=mu_s,
        mu_k=mu_k,
        omega=omega,
        x_amplitude=np.where(valid, table(lambda state: state.x_amplitude), np.nan),
        slip_fraction=np.where(valid, table(lambda state: state.slip_fraction), np.nan),
        valid=valid,
        converged=table(lambda state: state.converged, bool),
        status=table(lambda state: state.status, object),
    )


@dataclass(frozen=True)
class SlidingBandSweep(SlidingPeakSweep):
    """A :class:`SlidingPeakSweep` that integrates only where the ball can slip.

    The result of :func:`sliding_band_sweep`; rows are static coefficients, columns
    frequencies, as in :class:`SlidingPeakSweep` (``peak``, ``omega_peak``, ...).

    Attributes
    ----------
    rolling : ndarray of bool, shape (n_mu, n_omega)
        True where rolling needs less friction than ``mu_s`` all through the stable
        periodic response of the rolling model (harmonic balance): the ball sticks there,
        the sliding model's steady state is the rolling one, and its numbers (slip
        fraction 0) were taken from it instead of integrating.
    status : ndarray of str, shape (n_mu, n_omega)
        ``"ok"`` where the rolling response was taken (``rolling``), ``"budget"`` where the
        budget of periods left no room for an integration (no numbers), else the ``status``
        of :func:`~bva_lib.sliding.sliding.steady_state_sliding` (``"ok"``,
        ``"not_converged"``, ``"detached"``, ``"equator"`` or ``"solver_failed"``).
    periods : ndarray of int, shape (n_mu, n_omega)
        Forcing periods integrated (0 where the rolling response was taken or left out).
    max_periods : int
        The most periods any integration was allowed.
    """

    rolling: np.ndarray
    periods: np.ndarray
    max_periods: int

    @property
    def left_out(self):
        """Where the budget left no room for an integration, (n_mu, n_omega) bool."""
        return self.status == BUDGET

    @property
    def integrated(self):
        """Where the sliding model was integrated, (n_mu, n_omega) bool."""
        return ~self.rolling


def sliding_band_sweep(
    params,
    mu_s,
    omega,
    *,
    kinetic_ratio=0.8,
    rolling=None,
    budget=None,
    min_periods=40,
    max_periods=3000,
    progress=None,
    **options,
):
    """Like :func:`sliding_peak_sweep`, integrating only where the ball can slip.

    Where the rolling model's periodic response reached from rest (harmonic balance,
    :func:`bva_lib.frequency_response`) is stable and needs a friction ratio below ``mu_s`` over
    the whole period, the ball sticks all the time: the rolling orbit is then a steady state of the
    sliding model too, and its amplitude is taken (slip fraction 0) instead of integrating the
    sliding model from rest. (A transient that slips on the way is assumed to end on that orbit.)
    Everywhere else :func:`~bva_lib.sliding.sliding.steady_state_sliding` integrates from rest,
    each for at most ``max_periods`` periods, and for about ``budget`` periods in all. The budget
    is shared as the sweep goes: each integration may use one and a half times the average left per
    remaining integration (whole chunks of periods, at least ``min_periods``), so that what the
    quickly settling ones leave over goes to the slow ones. Where the budget would leave fewer than
    ``min_periods`` per integration, whole frequencies are left out of the integration (evenly over
    the band, their rolling entries kept) until it does not.

    Parameters
    ----------
    params : Params
    mu_s : array_like
        Static friction coefficients, dimensionless, >= 0; a non-empty 1-D sequence.
    omega : array_like
        Forcing frequencies, rad/s, > 0; a non-empty 1-D sequence.
    kinetic_ratio : float
        mu_k / mu_s, 0 <= kinetic_ratio <= 1. Default 0.8.
    rolling : FrequencyResponse, optional
        The rolling model's response at ``omega``; computed when not given.
    budget : int, optional
        Most forcing periods integrated in all; None for no bound but ``max_periods``.
    min_periods : int
        Fewest periods an integration is given under the budget (>= 20).
    max_periods : int
        Most periods of each integration (>= ``min_periods``).
    progress : callable, optional
        Wraps the loop's iterable in a progress bar, called as ``progress(iterable,
        desc=..., unit=...)``: :func:`bva_lib.book.progress.progress` in a notebook.
        None (the default) shows none.
    **options
        Passed to :func:`~bva_lib.sliding.sliding.steady_state_sliding` (``tol``, ...).

    Returns
    -------
    SlidingBandSweep

    Raises
    ------
    ValueError
        As :func:`sliding_peak_sweep`, or if ``rolling`` is not at the frequencies ``omega``.
    """
    from ..rolling.response import frequency_response

    mu_s = np.atleast_1d(validation.reals("mu_s", mu_s, low=0.0))
    if mu_s.ndim != 1 or mu_s.size == 0:
        raise ValueError(f"mu_s must be a non-empty 1-D sequence of coefficients, got {mu_s!r}")
    omega = validation.frequencies("omega", omega)
    kinetic_ratio = validation.real("kinetic_ratio", kinetic_ratio, low=0.0, high=1.0)
    if rolling is None:
        rolling = frequency_response(params, omega)
    elif rolling.omega.shape != omega.shape or not np.allclose(rolling.omega, omega):
        raise ValueError("rolling: a frequency response at other frequencies than omega")
    min_periods = validation.count("min_periods", min_periods, 20)
    max_periods = validation.count("max_periods", max_periods, min_periods)
    sticks = rolling.valid & rolling.stable
    use_rolling = sticks[None, :] & (rolling.mu_max[None, :] < mu_s[:, None])
    columns = np.arange(omega.size)
    if budget is not None:
        budget = validation.count("budget", budget, min_periods)
        while columns.size > 1 and (~use_rolling[:, columns]).sum() * min_periods > budget:
            # thin the integrated frequencies evenly, the band's ends kept
            keep = np.unique(np.round(np.linspace(0, omega.size - 1, columns.size - 1)))
            columns = keep.astype(int)
    integrate_here = np.zeros(omega.size, dtype=bool)
    integrate_here[columns] = True
    shape = (mu_s.size, omega.size)
    x = np.full(shape, np.nan)
    slip = np.full(shape, np.nan)
    valid = np.zeros(shape, dtype=bool)
    converged = np.zeros(shape, dtype=bool)
    used = np.zeros(shape, dtype=bool)
    status = np.full(shape, "", dtype=object)
    periods = np.zeros(shape, dtype=int)
    chunk = options.get("chunk", 20)
    remaining_periods = budget
    remaining_states = int((~use_rolling[:, integrate_here]).sum())
    allowed_most = 0
    rows = range(mu_s.size)
    if progress is not None:
        rows = progress(rows, desc="friction coefficients")
    for i in rows:
        s = float(mu_s[i])
        for j, w in enumerate(omega):
            if use_rolling[i, j]:
                x[i, j], slip[i, j] = rolling.x_amplitude[j], 0.0
                valid[i, j] = converged[i, j] = used[i, j] = True
                status[i, j] = OK
                continue
            if not integrate_here[j]:
                status[i, j] = BUDGET
                continue
            allowed = max_periods
            if budget is not None:
                share = 1.5 * max(remaining_periods, 0) / remaining_states
                allowed = min(max_periods, max(min_periods, int(share // chunk) * chunk))
            allowed_most = max(allowed_most, allowed)
            state = steady_state_sliding(
                params, float(w), s, kinetic_ratio * s, max_periods=allowed, **options
            )
            if budget is not None:
                remaining_periods -= state.periods
                remaining_states -= 1
            valid[i, j], converged[i, j] = state.valid, state.converged
            status[i, j], periods[i, j] = state.status, state.periods
            if state.valid:
                x[i, j], slip[i, j] = state.x_amplitude, state.slip_fraction
    return SlidingBandSweep(
        mu_s=mu_s,
        mu_k=kinetic_ratio * mu_s,
        omega=omega,
        x_amplitude=x,
        slip_fraction=slip,
        valid=valid,
        converged=converged,
        rolling=used,
        status=status,
        periods=periods,
        max_periods=allowed_most,
    )


@dataclass(frozen=True)
class RefinedSlidingPeaks:
    """Each lining's peak carrier amplitude, refined between a sweep's frequencies.

    The result of :func:`refined_sliding_peaks`; one entry per static coefficient.

    Attributes
    ----------
    peak : ndarray, shape (n_mu,)
        Largest steady carrier amplitude, m (NaN where the sweep has none).
    omega_peak : ndarray, shape (n_mu,)
        Where it lies, rad/s.
    refined : ndarray of bool, shape (n_mu,)
        True where the peak was refined; False where the sweep's own value is kept (its
        largest amplitude at the band's edge, next to a frequency without a converged
        steady state, or a trial integration that did not converge inside the domain).
    evaluations : int
        Steady states integrated for the refinement, in all.
    """

    peak: np.ndarray
    omega_peak: np.ndarray
    refined: np.ndarray
    evaluations: int


def refined_sliding_peaks(
    params, sweep, rolling_peak, *, xatol=3e-3, max_evaluations=10, **options
):
    """Each lining's peak of a :class:`SlidingBandSweep`, refined between its frequencies.

    The peak of a lining over the sweep's frequencies depends on how finely the band is sampled.
    Around each lining's largest amplitude, between its two neighbours, the amplitude is maximised
    by a bounded Brent search in omega: by integrating the sliding model from rest
    (:func:`~bva_lib.sliding.sliding.steady_state_sliding`) where the ball slips at either
    neighbour, or, where it sticks at all three frequencies, by taking the rolling model's refined
    peak (``rolling_peak``) if it lies between them.

    Parameters
    ----------
    params : Params
    sweep : SlidingBandSweep
    rolling_peak : ResponseExtreme
        The rolling model's peak over the band, from :func:`bva_lib.response_extreme`.
    xatol : float
        Tolerance of the search in frequency, rad/s.
    max_evaluations : int
        Most integrations per lining.
    **options
        Passed to :func:`~bva_lib.sliding.sliding.steady_state_sliding` (``tol``, ``chunk``,
        ``max_periods``...).

    Returns
    -------
    RefinedSlidingPeaks
    """
    from scipy.optimize import minimize_scalar

    xatol = validation.real("xatol", xatol, low=0.0, low_open=True, unit="rad/s")
    max_evaluations = validation.count("max_evaluations", max_evaluations, 3)
    peak, omega_peak = sweep.peak.copy(), sweep.omega_peak.copy()
    refined = np.zeros(peak.shape, dtype=bool)
    evaluations = 0
    omega = sweep.omega
    for i in range(len(sweep.mu_s)):
        if not np.isfinite(peak[i]):
            continue
        j = int(np.argmax(np.where(sweep.valid[i], sweep.x_amplitude[i], -np.inf)))
        if not (0 < j < len(omega) - 1 and sweep.converged[i, j - 1 : j + 2].all()):
            continue
        low, high = float(omega[j - 1]), float(omega[j + 1])
        if sweep.rolling[i, j - 1 : j + 2].all():
            if rolling_peak.refined and low <= rolling_peak.omega <= high:
                peak[i], omega_peak[i], refined[i] = rolling_peak.value, rolling_peak.omega, True
            continue
        s, k = float(sweep.mu_s[i]), float(sweep.mu_k[i])
        failed = []

        def negated(w, s=s, k=k, failed=failed):
            state = steady_state_sliding(params, w, s, k, **options)
            if not (state.valid and state.converged):
                failed.append(w)
                return 0.0
            return -state.x_amplitude

        found = minimize_scalar(
            negated,
            bounds=(low, high),
            method="bounded",
            options={"xatol": xatol, "maxiter": max_evaluations},
        )
        evaluations += int(found.nfev)
        if not failed and -found.fun >= peak[i]:
            peak[i], omega_peak[i], refined[i] = -float(found.fun), float(found.x), True
    return RefinedSlidingPeaks(
        peak=peak, omega_peak=omega_peak, refined=refined, evaluations=evaluations
    )
