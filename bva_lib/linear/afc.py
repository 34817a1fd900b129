"""The linearised system: amplitude-frequency characteristic (AFC) and its peaks.

Linearising (4.13)-(4.14) about x = eta = 0 (cos eta = 1, sin eta = eta, no
squared rates) and forcing with ``f0 sin(omega t)`` gives, in complex
amplitudes ``X``, ``E`` (``x = Im(X e^{i omega t})``)::

    (omega0^2 - (1 + nu) omega^2 + 2 i n_x omega) X + nu rbar omega^2 E = f0
    omega^2 X + (g - 1.4 rbar omega^2 + 2 i n_eta rbar omega) E = 0

:func:`linear_amplitude` evaluates the paper's closed form (5.1);
:func:`linear_response` solves (K - omega^2 M + i omega C) q = f0 b directly, with
the matrices of :func:`bva_lib.dynamics.model.linearisation` (the one definition).
"""

import dataclasses
from dataclasses import dataclass

import numpy as np
from numpy.polynomial import polynomial as poly

from ..dynamics.model import linearisation
from ..system.constants import ROLLING_INERTIA

__all__ = [
    "afc_terms",
    "linear_amplitude",
    "linear_response",
    "linear_peaks",
    "LinearPeak",
    "bare_carrier",
    "bare_peak",
]


def _check_omega(omega):
    omega = np.asarray(omega, dtype=float)
    if not np.all(np.isfinite(omega)) or np.any(omega < 0):
        raise ValueError("omega must be finite and >= 0 rad/s")
    return omega


def afc_terms(params, omega):
    """The auxiliary functions F1..F10 and Omega of the closed form (5.1).

    Parameters
    ----------
    params : Params
    omega : float or ndarray
        Forcing frequency, rad/s.

    Returns
    -------
    dict of ndarray
        Keys ``"F1"`` ... ``"F10"`` and ``"Omega"``, exactly as printed in section V.
    """
    w = _check_omega(omega)
    p = params
    f = {}
    f["F1"] = 2 * p.n_x * w
    f["F2"] = p.g - ROLLING_INERTIA * p.rbar * w**2
    f["F3"] = 2 * p.n_eta * p.rbar * w
    f["Omega"] = p.omega0**2 - (1 + p.nu) * w**2
    f["F4"] = f["F1"] * f["F3"] - f["F2"] * f["Omega"]
    f["F5"] = p.nu * p.rbar * w**4
    f["F6"] = f["Omega"] ** 2 + f["F1"] ** 2
    f["F7"] = f["F2"] ** 2 + f["F3"] ** 2
    f["F8"] = f["F6"] * f["F7"]
    f["F9"] = 2 * f["F4"] * f["F5"]
    f["F10"] = f["F5"] ** 2
    return f


def _scalar_or_array(value, omega):
    return float(value) if np.ndim(omega) == 0 else value


def linear_amplitude(params, omega):
    """Carrier amplitude of the linearised system by the paper's closed form (5.1).

    Parameters
    ----------
    params : Params
    omega : float or array_like
        Forcing frequency, rad/s (>= 0).

    Returns
    -------
    float or ndarray
        Amplitude A of the carrier displacement, m; a float for a scalar ``omega``.
    """
    f = afc_terms(params, omega)
    amplitude = params.f0 * np.sqrt(f["F7"] / (f["F8"] + f["F9"] + f["F10"]))
    return _scalar_or_array(amplitude, omega)


def linear_response(params, omega):
    """Complex amplitudes of x and eta from a direct solve of the linearised equations.

    Parameters
    ----------
    params : Params
    omega : float or array_like
        Forcing frequency, rad/s (>= 0).

    Returns
    -------
    x_amp : complex or ndarray of complex
        Carrier displacement amplitude, m: ``x(t) = Im(x_amp exp(i omega t))``.
    eta_amp : complex or ndarray of complex
        Ball angle amplitude, rad, in the same convention.
    """
    w = _check_omega(omega)
    mass, damping, stiffness, load_vector = linearisation(params)
    w_ = w[..., None, None]
    matrix = stiffness - w_**2 * mass + 1j * w_ * damping
    load = np.broadcast_to((params.f0 * load_vector)[:, None], w.shape + (2, 1)).astype(complex)
    solution = np.linalg.solve(matrix, load)[..., 0]
    x_amp, eta_amp = solution[..., 0], solution[..., 1]
    if np.ndim(omega) == 0:
        return complex(x_amp), complex(eta_amp)
    return x_amp, eta_amp


@dataclass(frozen=True)
class LinearPeak:
    """A local maximum of the linear AFC.

    Attributes
    ----------
    omega : float
        Frequency of the maximum, rad/s.
    amplitude : float
        Carrier amplitude there, m.
    """

    omega: float
    amplitude: float


def _afc_polynomials(params):
    """Numerator N(s) and denominator D(s) of A^2 / f0^2 as polynomials in s = omega^2.

    Coefficient arrays, lowest power first, from NumPy's polynomial functions (the
    operations ``numpy.polynomial.Polynomial`` performs, without its objects).
    """
    p = params
    s = np.array([0.0, 1.0])
    f1_sq = poly.polymul(4 * p.n_x**2, s)
    f2 = poly.polysub(p.g, poly.polymul(ROLLING_INERTIA * p.rbar, s))
    f3_sq = poly.polymul(4 * p.n_eta**2 * p.rbar**2, s)
    f1f3 = poly.polymul(4 * p.n_x * p.n_eta * p.rbar, s)  # F1 F3 = 4 n_x n_eta rbar omega^2
    big_omega = poly.polysub(p.omega0**2, poly.polymul(1 + p.nu, s))
    f4 = poly.polysub(f1f3, poly.polymul(f2, big_omega))
    f5 = poly.polymul(p.nu * p.rbar, poly.polypow(s, 2))
    f7 = poly.polyadd(poly.polypow(f2, 2), f3_sq)
    denominator = poly.polyadd(
        poly.polyadd(
            poly.polymul(poly.polyadd(poly.polypow(big_omega, 2), f1_sq), f7),
            poly.polymul(poly.polymul(2, f4), f5),
        ),
        poly.polypow(f5, 2),
    )
    return f7, denominator


def linear_peaks(params):
    """All local maxima of the linear AFC, found from the exact stationarity condition.

    A^2 = f0^2 N(s) / D(s) with polynomials N, D in s = omega^2, so the
    stationary points are the positive real roots of N' D - N D'. The roots are
    polished by Newton's method on that polynomial, which makes the frequencies
    accurate to about 1e-12 relative.

    Parameters
    ----------
    params : Params

    Returns
    -------
    list of LinearPeak
        The maxima in ascending frequency (empty when ``f0`` is 0).

    Raises
    ------
    ValueError
        If a mode is undamped (``n_x`` = 0 with ``nu`` = 0 or ``n_eta`` = 0): the
        AFC is then unbounded.
    """
    if params.n_x == 0 and (params.nu == 0 or params.n_eta == 0):
        raise ValueError(
            "linear_peaks: the AFC is unbounded for an undamped mode; "
            "need n_x > 0, or nu > 0 and n_eta > 0"
        )
    if params.f0 == 0:
        return []
    numerator, denominator = _afc_polynomials(params)
    stationary_c = poly.polysub(
        poly.polymul(poly.polyder(numerator), denominator),
        poly.polymul(numerator, poly.polyder(denominator)),
    )
    stationary_d_c = poly.polyder(stationary_c)

    def horner(v, coefficients):  # numpy.polynomial.polynomial.polyval's steps, for one v
        value = coefficients[-1] + v * 0
        for c in coefficients[-2::-1]:
            value = c + value * v
        return value

    def stationary(v):
        return horner(v, stationary_c)

    def stationary_d(v):
        return horner(v, stationary_d_c)

    peaks = []
    for root in poly.polyroots(stationary_c):
        if abs(root.imag) > 1e-6 * max(1.0, abs(root.real)) or root.real <= 0:
            continue
        s = root.real
        for _ in range(8):  # Newton polish on the real axis
            slope = stationary_d(s)
            if slope == 0:
                break
            step = stationary(s) / slope
            s -= step
            if abs(step) <= 1e-15 * s:
                break
        if s <= 0:
            continue
        # a maximum of N/D: the stationarity polynomial falls through zero
        h = 1e-6 * s
        if not (stationary(s - h) > 0 > stationary(s + h)):
            continue
        omega = float(np.sqrt(s))
        peaks.append(LinearPeak(omega, linear_amplitude(params, omega)))
    return sorted(peaks, key=lambda q: q.omega)


def bare_carrier(params):
    """The same carrier without the ball (``nu = 0``), for the "without absorber" curves."""
    return dataclasses.replace(params, nu=0.0)


def bare_peak(params):
    """The resonance peak of the carrier without the ball, from the linear AFC.

    Returns
    -------
    LinearPeak
        Frequency (rad/s) and amplitude (m) of the single maximum.

    Raises
    ------
    ValueError
        If ``n_x`` is 0 (the bare carrier's peak is unbounded) or ``f0`` is 0 (no peak).
    """
    peaks = linear_peaks(bare_carrier(params))
    if not peaks:
        raise ValueError("bare_peak: f0 = 0, the carrier does not move")
    return peaks[0]
