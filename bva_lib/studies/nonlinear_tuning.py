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

from ..system import validation
from ..system.params import units
from .response import frequency_response

__all__ = ["NonlinearPeak", "NonlinearTuning", "nonlinear_peak", "nonlinear_optimum"]


def _band(params, band):
    if band is None:
        return 0.8 * params.omega0, 1.25 * params.omega0
    return validation.band("band", band)


@dataclass(frozen=True)
class NonlinearPeak:
    """The largest steady-state carrier amplitude over a band, from :func:`nonlinear_peak`.

    Attributes
    ----------
    peak : float
        m; ``inf`` when the ball leaves the model's domain somewhere in the band (no
        bounded motion of the model to speak of), NaN when the solver failed.
    omega : float
        Frequency of the peak, rad/s; NaN unless ``status`` is ``"ok"``.
    status : str
        ``"ok"``, ``"left_domain"`` or ``"solver_failed"``.
    message : str
        A sentence on the outcome, naming the frequencies concerned.
    """

    peak: float
    omega: float
    status: str
    message: str


def nonlinear_peak(params, band=None, n_omega=81, *, max_iter=30):
    """Largest steady-state carrier amplitude of the nonlinear model over a band.

    The frequency response is computed on ``n_omega`` frequencies of the band
    (default 0.8 to 1.25 omega0) and its maximum refined by a parabola through the
    three samples around it. Where several stable solutions coexist the larger is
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

    Returns
    -------
    NonlinearPeak
    """
    low, high = _band(params, band)
    n_omega = validation.count("n_omega", n_omega, 3)
    omega = np.linspace(low, high, n_omega)
    response = frequency_response(params, omega, check_from_rest=False, max_iter=max_iter)
    if response.solver_failed.any():
        where = ", ".join(f"{w:.4g}" for w in omega[response.solver_failed])
        first = response.messages[int(np.argmax(response.solver_failed))]
        message = f"the solver failed at {where} rad/s: {first}"
        return NonlinearPeak(math.nan, math.nan, "solver_failed", message)
    if response.left_domain.any():
        where = ", ".join(f"{w:.4g}" for w in omega[response.left_domain])
        return NonlinearPeak(math.inf, math.nan, "left_domain",
                             f"the ball leaves the model's domain at {where} rad/s")  # fmt: skip
    a = response.x_amplitude
    i = int(np.argmax(a))
    peak, at = float(a[i]), float(omega[i])
    if 0 < i < len(a) - 1:
        left, mid, right = a[i - 1], a[i], a[i + 1]
        curvature = left - 2 * mid + right
        if curvature < 0:
            shift = 0.5 * (left - right) / curvature
            step = omega[1] - omega[0]
            peak, at = float(mid - 0.25 * (left - right) * shift), float(omega[i] + shift * step)
    return NonlinearPeak(peak, at, "ok", f"peak {peak:.6g} m at {at:.6g} rad/s")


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
    unit = units()
    rbar0 = validation.real("start rbar", rbar0, low=0.0, low_open=True, unit=unit["rbar"])
    n_eta0 = validation.real("start n_eta", n_eta0, low=0.0, low_open=True, unit=unit["n_eta"])
    count = 0

    def objective(v):
        nonlocal count
        count += 1
        trial = dataclasses.replace(params, rbar=math.exp(v[0]), n_eta=math.exp(v[1]))
        return nonlinear_peak(trial, band, n_omega).peak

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
    found = nonlinear_peak(best, band, n_omega)
    peak, omega_peak = found.peak, found.omega
    return NonlinearTuning(
        rbar, n_eta, peak, omega_peak, start_peak, count + 1, time.perf_counter() - began
    )
