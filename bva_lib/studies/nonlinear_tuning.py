"""Tuning the absorber on the nonlinear model.

The paper tunes ``rbar`` and ``n_eta`` on the linearised model. Here the
objective is the largest steady-state carrier amplitude of the full nonlinear
model over a resonant band, at a chosen force level, computed with
:func:`bva_lib.frequency_response`, and minimised over (rbar, n_eta) by the
Nelder-Mead method in logarithmic variables.
"""

import dataclasses
import math
import time
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize

from .response import frequency_response

__all__ = ["NonlinearTuning", "nonlinear_peak", "nonlinear_optimum"]


def _band(params, band):
    if band is None:
        return 0.8 * params.omega0, 1.25 * params.omega0
    low, high = float(band[0]), float(band[1])
    if not 0 < low < high:
        raise ValueError(f"band must be (low, high) with 0 < low < high rad/s, got {band!r}")
    return low, high


def nonlinear_peak(params, band=None, n_omega=81):
    """Largest steady-state carrier amplitude of the nonlinear model over a band, m.

    The frequency response is computed on ``n_omega`` frequencies of the band
    (default 0.8 to 1.25 omega0) and its maximum refined by a parabola through the
    three samples around it. Where several stable solutions coexist the larger is
    taken (the conservative choice). If the motion leaves the model's domain
    anywhere in the band, the result is ``inf``.

    Returns
    -------
    peak : float
        m.
    omega_peak : float
        Frequency of the peak, rad/s.
    """
    low, high = _band(params, band)
    omega = np.linspace(low, high, int(n_omega))
    response = frequency_response(params, omega, check_from_rest=False)
    if not response.valid.all():
        return math.inf, math.nan
    a = response.x_amplitude
    i = int(np.argmax(a))
    if 0 < i < len(a) - 1:
        left, mid, right = a[i - 1], a[i], a[i + 1]
        curvature = left - 2 * mid + right
        if curvature < 0:
            shift = 0.5 * (left - right) / curvature
            step = omega[1] - omega[0]
            return float(mid - 0.25 * (left - right) * shift), float(omega[i] + shift * step)
    return float(a[i]), float(omega[i])


@dataclass(frozen=True)
class NonlinearTuning:
    """Result of :func:`nonlinear_optimum`.

    Attributes
    ----------
    rbar : float
        Optimum R - r, m.
    n_eta : float
        Optimum absorber damping, 1/s.
    peak : float
        Largest carrier amplitude over the band at the optimum, m.
    omega_peak : float
        Where that peak lies, rad/s.
    start_peak : float
        The same for the starting setting, m.
    evaluations : int
        Peak evaluations used.
    seconds : float
        Wall time, s.
    """

    rbar: float
    n_eta: float
    peak: float
    omega_peak: float
    start_peak: float
    evaluations: int
    seconds: float


def nonlinear_optimum(params, band=None, start=None, n_omega=61, xatol=1e-4):
    """Minimise the nonlinear peak carrier amplitude over (rbar, n_eta).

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

    Returns
    -------
    NonlinearTuning
    """
    began = time.perf_counter()
    rbar0, n_eta0 = start if start is not None else (params.rbar, params.n_eta)
    if not (rbar0 > 0 and n_eta0 > 0):
        raise ValueError("start must have rbar > 0 m and n_eta > 0 1/s")
    count = 0

    def objective(v):
        nonlocal count
        count += 1
        trial = dataclasses.replace(params, rbar=math.exp(v[0]), n_eta=math.exp(v[1]))
        return nonlinear_peak(trial, band, n_omega)[0]

    x0 = np.log([rbar0, n_eta0])
    start_peak = objective(x0)
    simplex = np.array([x0, x0 + [0.05, 0.0], x0 + [0.0, 0.2]])
    result = minimize(
        objective,
        x0,
        method="Nelder-Mead",
        options={"xatol": xatol, "fatol": 1e-7, "initial_simplex": simplex, "maxfev": 400},
    )
    rbar, n_eta = (float(v) for v in np.exp(result.x))
    best = dataclasses.replace(params, rbar=rbar, n_eta=n_eta)
    peak, omega_peak = nonlinear_peak(best, band, n_omega)
    return NonlinearTuning(
        rbar, n_eta, peak, omega_peak, start_peak, count + 1, time.perf_counter() - began
    )
