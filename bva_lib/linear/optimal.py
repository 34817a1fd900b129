"""Optimum tuning of the linear model beyond the paper's equal heights.

:func:`tune` returns the absorber setting (rbar, n_eta) by one of several methods:

``"graphical"``
    the paper's method (equal heights at the fixed frequencies, Figs. 2 and 3);
``"minimax"``
    the true H-infinity optimum with the damped carrier: the smallest largest
    value of the linear AFC over all frequencies;
``"h2"``
    the smallest mean-square carrier displacement under a white-noise force,
    computed exactly from a Lyapunov equation;
``"den_hartog"``, ``"nishihara_asami"``, ``"ioi_ikeda"``
    the classical closed forms of the tuned mass damper, applied through the
    exact equivalence of the linearised ball with a tuned mass damper
    (:func:`equivalent_tmd`): Den Hartog's equal-peaks rule, the exact H-infinity
    solution for an undamped primary of Nishihara and Asami, and the
    damped-primary fit of Ioi and Ikeda.
"""

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
from scipy.linalg import solve_continuous_lyapunov
from scipy.optimize import minimize

from ..dynamics.model import state_space
from ..system import validation
from ..system.equivalent import (
    ball_damping_ratio,
    ball_setting,
    carrier_share,
    effective_mass_ratio,
)
from .afc import linear_peaks
from .fixed_points import equal_height_n_eta, equal_height_rbar

__all__ = [
    "TuningResult",
    "EquivalentTMD",
    "METHODS",
    "METHOD_NAMES",
    "tune",
    "equivalent_tmd",
    "from_tmd",
    "tmd_amplitude",
    "mean_square_response",
    "peak_amplitude",
]

METHODS = ("graphical", "minimax", "h2", "den_hartog", "nishihara_asami", "ioi_ikeda")
"""The methods of :func:`tune`."""

METHOD_NAMES = {
    "graphical": "graphical (the paper's)",
    "minimax": "minimax",
    "h2": "H₂",
    "den_hartog": "Den Hartog",
    "nishihara_asami": "Nishihara–Asami",
    "ioi_ikeda": "Ioi–Ikeda",
}
"""How the book names each method of :func:`tune` in its tables and legends."""


@dataclass(frozen=True)
class TuningResult:
    """An absorber setting and its performance on the linear model.

    Attributes
    ----------
    rbar : float
        R - r, m.
    n_eta : float
        Absorber damping, 1/s.
    peak : float
        Largest linear carrier amplitude over all frequencies, m.
    method : str
        How the setting was found.
    mean_square : float
        Mean-square carrier displacement per unit white-noise intensity of F0/M,
        m^2 / (m^2 s^-3), from :func:`~bva_lib.linear.optimal.mean_square_response`.
    """

    rbar: float
    n_eta: float
    peak: float
    method: str
    mean_square: float


@dataclass(frozen=True)
class EquivalentTMD:
    """The tuned mass damper equivalent to the linearised ball absorber.

    Attributes
    ----------
    mass_ratio : float
        mu = m_e / M_e = (5 nu / 7) / (1 + 2 nu / 7).
    primary_frequency : float
        omega_p = omega0 / sqrt(1 + 2 nu / 7), rad/s.
    primary_damping : float
        zeta_p = n_x / ((1 + 2 nu / 7) omega_p).
    frequency_ratio : float
        f = omega_abs / omega_p.
    absorber_damping : float
        zeta_a = n_eta / (1.4 omega_abs).
    force_scale : float
        The TMD is driven by f0 / (1 + 2 nu / 7) per unit primary mass.
    """

    mass_ratio: float
    primary_frequency: float
    primary_damping: float
    frequency_ratio: float
    absorber_damping: float
    force_scale: float


def equivalent_tmd(params):
    """Map the linearised ball absorber exactly onto a tuned mass damper.

    With q = 1.4 rbar eta (a scaled relative displacement of the ball), the linear
    equations become those of a primary of mass M_e = M + 2m/7 and an absorber of
    mass m_e = 5m/7, stiffness m_e g / (1.4 rbar) and damping 2 n_eta m_e / 1.4:
    the rotational inertia of the ball moves 2/7 of its mass onto the carrier.
    """
    p = params
    share = carrier_share(p.nu)
    omega_p = p.omega0 / math.sqrt(share)
    return EquivalentTMD(
        mass_ratio=effective_mass_ratio(p.nu),
        primary_frequency=omega_p,
        primary_damping=p.n_x / (share * omega_p),
        frequency_ratio=p.omega_abs / omega_p,
        absorber_damping=ball_damping_ratio(p.n_eta, p.omega_abs),
        force_scale=1 / share,
    )


def from_tmd(params, frequency_ratio, absorber_damping):
    """The (rbar, n_eta) realising a TMD frequency ratio f and damping ratio zeta_a."""
    omega_p = equivalent_tmd(params).primary_frequency
    omega_a = frequency_ratio * omega_p
    return ball_setting(omega_a, absorber_damping, params.g)


def tmd_amplitude(tmd, f0, omega):
    """Primary amplitude of a classical TMD under force f0 * force_scale per primary mass, m.

    The textbook two-mass formula in the TMD's own parameters (independent of the
    ball model), for checking the equivalence.
    """
    w = np.asarray(omega, dtype=float)
    wp, mu, f = tmd.primary_frequency, tmd.mass_ratio, tmd.frequency_ratio
    wa = f * wp
    za, zp = tmd.absorber_damping, tmd.primary_damping
    absorber = wa**2 - w**2 + 2j * za * wa * w
    coupling = mu * w**2 * (wa**2 + 2j * za * wa * w)
    denominator = (wp**2 - w**2 + 2j * zp * wp * w) * absorber - coupling
    return np.abs(f0 * tmd.force_scale * absorber / denominator)


def peak_amplitude(params):
    """Largest linear carrier amplitude over all frequencies, m."""
    return max(peak.amplitude for peak in linear_peaks(params))


def mean_square_response(params):
    """Stationary mean square of x under a white-noise force per carrier mass, unit intensity.

    Solves A P + P A^T + B B^T = 0 and returns P[0, 0], which equals
    (1 / 2 pi) times the integral of ``|X(omega) / f0|^2`` over all real frequencies.
    """
    a, b = state_space(params)
    if np.max(np.linalg.eigvals(a).real) >= 0:
        raise ValueError("mean_square_response needs a damped (asymptotically stable) system")
    covariance = solve_continuous_lyapunov(a, -b @ b.T)
    return float(covariance[0, 0])


def _result(params, rbar, n_eta, method):
    tuned = dataclasses.replace(params, rbar=float(rbar), n_eta=float(n_eta))
    return TuningResult(
        float(rbar), float(n_eta), peak_amplitude(tuned), method, mean_square_response(tuned)
    )


def nelder_mead_setting(params, objective, starts):
    """Nelder-Mead in (log rbar, log n_eta) from several starts; the best end point.

    The objective is divided by its value at the first start, so that the tolerance on it
    is relative: the rounding noise of a large or badly conditioned objective (the mean
    square of a light ball, about 1e-12 of its value) would otherwise never let the
    simplex meet an absolute tolerance, and the search would run to its iteration limit.
    Nelder-Mead only compares values, so the scale changes no step, only when it stops.
    """

    def f(v):
        try:
            trial = dataclasses.replace(params, rbar=math.exp(v[0]), n_eta=math.exp(v[1]))
        except ValueError:  # a setting outside the range of a real absorber
            return math.inf
        return objective(trial)

    scale = abs(f(np.log(starts[0]))) or 1.0
    best = None
    for rbar, n_eta in starts:
        x0 = np.log([rbar, n_eta])
        result = minimize(
            lambda v: f(v) / scale,
            x0,
            method="Nelder-Mead",
            options={"xatol": 1e-10, "fatol": 1e-11, "maxiter": 4000},
        )
        if best is None or result.fun < best.fun:
            best = result
    return np.exp(best.x)


def _graphical(params):
    rbar = equal_height_rbar(params, n_eta=params.n_eta)
    roots = equal_height_n_eta(params, rbar=rbar)
    if not len(roots):
        raise ValueError(
            f"the graphical tuning has no solution: at rbar = {rbar:.6g} m (equal heights "
            f"with n_eta = {params.n_eta:.6g} 1/s) no n_eta gives equal heights at omega1, omega2"
        )
    heights = [peak_amplitude(dataclasses.replace(params, rbar=rbar, n_eta=n)) for n in roots]
    return rbar, float(roots[int(np.argmin(heights))])


def closed_form_setting(params, method):
    """The setting (rbar, n_eta) of a closed-form tuning ``method`` of the equivalent TMD
    (``"den_hartog"``, ``"nishihara_asami"``, ...), mapped back to the ball."""
    tmd = equivalent_tmd(params)
    mu, zp = tmd.mass_ratio, tmd.primary_damping
    if method == "den_hartog":
        f, zeta = 1 / (1 + mu), math.sqrt(3 * mu / (8 * (1 + mu)))
    elif method == "nishihara_asami":
        root = math.sqrt(4 + 3 * mu)
        f = (
            2
            / (1 + mu)
            * math.sqrt(
                2
                * (16 + 23 * mu + 9 * mu**2 + 2 * (2 + mu) * root)
                / (3 * (64 + 80 * mu + 27 * mu**2))
            )
        )
        zeta = 0.25 * math.sqrt((8 + 9 * mu - 4 * root) / (1 + mu))
    else:  # Ioi and Ikeda's fit for a damped primary
        f = 1 / (1 + mu) - (0.241 + 1.7 * mu - 2.6 * mu**2) * zp - (1.0 - 1.9 * mu + mu**2) * zp**2
        zeta = (
            math.sqrt(3 * mu / (8 * (1 + mu)))
            + (0.13 + 0.12 * mu + 0.4 * mu**2) * zp
            - (0.01 + 0.9 * mu + 3 * mu**2) * zp**2
        )
    return from_tmd(params, f, zeta)


def tune(params, method="minimax"):
    """Tune the absorber (rbar, n_eta) of the linear model by ``method``.

    Parameters
    ----------
    params : Params
        The system; ``rbar`` and ``n_eta`` are used only as the graphical method's
        starting ``n_eta``.
    method : str
        One of :data:`~bva_lib.linear.optimal.METHODS`.

    Returns
    -------
    TuningResult

    Raises
    ------
    ValueError
        For an unknown method or a system without a ball (``nu = 0``), and for the
        graphical method when it has no solution (no equal-height ``rbar`` with the
        system's ``n_eta`` held, or no equal-height ``n_eta`` at that ``rbar``).
    """
    validation.choice("method", method, METHODS)
    validation.absorber("tuning", params)
    if params.f0 == 0:  # the tuning does not depend on the force: tune a unit force's
        forced = tune(dataclasses.replace(params, f0=1.0), method)
        return dataclasses.replace(forced, peak=0.0)
    if method == "graphical":
        return _result(params, *_graphical(params), method)
    if method in ("den_hartog", "nishihara_asami", "ioi_ikeda"):
        return _result(params, *closed_form_setting(params, method), method)
    starts = [closed_form_setting(params, "den_hartog"), closed_form_setting(params, "ioi_ikeda")]
    objective = peak_amplitude if method == "minimax" else mean_square_response
    return _result(params, *nelder_mead_setting(params, objective, starts), method)
