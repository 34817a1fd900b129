"""The damping a ball absorber adds to its structure, at the amplitude the structure moves with.

A structure with an absorber has two modes, and the absorber's effect is often quoted as
one number: the damping ratio of the bare structure that would reach the same largest
amplitude under the same harmonic force (the "equivalent" or "effective" damping of a
tuned mass damper). A bare mode's largest amplitude is ``f0 / (2 zeta sqrt(1 - zeta^2)
omega0^2)``, so

    zeta_eq = solution of 2 zeta sqrt(1 - zeta^2) = f0 / (omega0^2 X_max),

where X_max is the largest steady-state carrier amplitude over all frequencies. On the
linear model it is a constant; the ball's model is nonlinear (its frequency falls with
the swing), so ``zeta_eq`` depends on the amplitude: :func:`equivalent_damping` finds the
force that makes the nonlinear peak equal to a given amplitude
(:func:`bva_lib.design.nonlinear_peak.nonlinear_peak`) and returns zeta_eq there. It is
what EN 1991-1-4's vortex-shedding methods take as the damping of a structure with a
damping device (:mod:`bva_lib.loads.vortex`).
"""

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ..linear.afc import linear_peaks
from ..system import validation
from ..system.outcome import Outcome
from ..system.params import RANGES
from .nonlinear_peak import nonlinear_peak

__all__ = [
    "EquivalentDamping",
    "equivalent_damping",
    "DampingCurve",
    "damping_curve",
    "damping_from_peak",
    "linear_damping",
]


def damping_from_peak(force, omega0, peak):
    """The bare mode's damping ratio whose largest amplitude under ``force`` is ``peak``.

    Parameters
    ----------
    force : float
        f0 = F0 / M, m/s^2 (> 0).
    omega0 : float
        rad/s (> 0).
    peak : float
        X_max, m (> f0 / omega0^2, the static deflection: some dynamic amplification).

    Returns
    -------
    float
        zeta in (0, 1/sqrt(2)), from 2 zeta sqrt(1 - zeta^2) = f0 / (omega0^2 X_max).
    """
    force = validation.real("force", force, low=0.0, low_open=True, unit="m/s^2")
    omega0 = validation.real("omega0", omega0, low=0.0, low_open=True, unit="rad/s")
    static = force / omega0**2
    peak = validation.real("peak", peak, low=static, low_open=True, unit="m")
    s = static / peak  # = 2 zeta sqrt(1 - zeta^2) = sin(2 theta) with zeta = sin(theta)
    return math.sin(0.5 * math.asin(s))


def linear_damping(params):
    """``zeta_eq`` of the linear model (independent of the amplitude)."""
    unit = dataclasses.replace(params, f0=1.0)
    peak = max(p.amplitude for p in linear_peaks(unit))
    return damping_from_peak(1.0, params.omega0, peak)


@dataclass(frozen=True)
class EquivalentDamping(Outcome):
    """The structure's equivalent damping at one carrier amplitude (:func:`equivalent_damping`).

    Attributes
    ----------
    amplitude : float
        The carrier's largest amplitude asked for, m.
    damping_ratio : float
        zeta_eq (the structure's own damping included); NaN outside the model's domain.
    force : float
        The harmonic force per carrier mass that reaches that amplitude, m/s^2.
    status : str
        ``"ok"``, ``"left_domain"`` (the ball leaves the model's domain before the carrier
        reaches the amplitude) or ``"solver_failed"``.
    message : str
    """

    amplitude: float
    damping_ratio: float
    force: float
    status: str
    message: str


def equivalent_damping(params, amplitude, *, band=None, n_omega=41):
    """The damping ratio of the bare structure that reaches the same largest amplitude.

    Parameters
    ----------
    params : Params
        The structure and its absorber (the force is ignored).
    amplitude : float
        The carrier's largest steady-state amplitude, m (> 0).
    band : (float, float), optional
        The frequencies searched for the largest amplitude, rad/s (default that of
        :func:`~bva_lib.design.nonlinear_peak.nonlinear_peak`).
    n_omega : int
        Frequencies in the band.

    Returns
    -------
    EquivalentDamping
    """
    amplitude = validation.real("amplitude", amplitude, low=0.0, low_open=True, unit="m")
    validation.absorber("equivalent_damping", params)
    linear = linear_damping(params)
    omega0_sq = params.omega0**2

    def peak_at(force):
        return nonlinear_peak(dataclasses.replace(params, f0=force), band, n_omega)

    # the linear model's force for this amplitude, the start of the search
    guess = 2 * linear * math.sqrt(1 - linear**2) * omega0_sq * amplitude
    highest = RANGES["force_g"][1] * params.g
    low, high = min(guess, highest) / 4, min(4 * guess, highest)

    def gap(log_force):
        result = peak_at(math.exp(log_force))
        if result.status == "solver_failed":
            raise RuntimeError(result.message)
        peak = result.peak if math.isfinite(result.peak) else 1e30
        return math.log(peak / amplitude)

    try:
        g_high = gap(math.log(high))
        while g_high < 0 and high < highest:
            high = min(4 * high, highest)
            g_high = gap(math.log(high))
        if g_high < 0:
            return EquivalentDamping(
                amplitude,
                math.nan,
                math.nan,
                "left_domain",
                f"no force in the range of a real structure reaches {amplitude:.3g} m",
            )
        while gap(math.log(low)) > 0:
            low /= 4
        force = math.exp(brentq(gap, math.log(low), math.log(high), xtol=1e-9, rtol=1e-9))
    except RuntimeError as error:
        return EquivalentDamping(amplitude, math.nan, math.nan, "solver_failed", str(error))
    result = peak_at(force)
    if not math.isfinite(result.peak) or abs(result.peak / amplitude - 1) > 1e-6:
        return EquivalentDamping(
            amplitude,
            math.nan,
            force,
            "left_domain",
            f"the ball leaves the model's domain before the carrier "
            f"reaches {amplitude:.3g} m: {result.message}",
        )
    zeta = damping_from_peak(force, params.omega0, result.peak)
    return EquivalentDamping(
        amplitude,
        zeta,
        force,
        "ok",
        f"zeta_eq = {zeta:.4g} at a carrier amplitude of {amplitude:.3g} m",
    )


@dataclass(frozen=True)
class DampingCurve:
    """``zeta_eq`` against the carrier's largest amplitude, from :func:`damping_curve`.

    Attributes
    ----------
    amplitude : ndarray
        Carrier amplitudes, m (increasing).
    damping_ratio : ndarray
        zeta_eq at each.
    force : ndarray
        The harmonic force per carrier mass that reaches each, m/s^2.
    largest : float
        The largest amplitude inside the model's domain found, m (the ball reaches the
        equator or detaches beyond it, or the forces of a real structure end).
    """

    amplitude: np.ndarray
    damping_ratio: np.ndarray
    force: np.ndarray
    largest: float

    def at(self, amplitude):
        """zeta_eq at ``amplitude`` (m), interpolated in log amplitude; the linear value
        below the smallest, NaN beyond ``largest``."""
        if amplitude > self.largest:
            return math.nan
        if amplitude <= self.amplitude[0]:
            return float(self.damping_ratio[0])
        return float(np.interp(math.log(amplitude), np.log(self.amplitude), self.damping_ratio))


def damping_curve(params, *, n_forces=36, band=None, n_omega=41):
    """``zeta_eq`` over the amplitudes the nonlinear model reaches, from a ladder of forces.

    The harmonic force is stepped geometrically from a thousandth of the linear model's
    force for a tenth of ``rbar`` to the largest a real structure has (0.3 g), and each
    force's nonlinear peak (:func:`~bva_lib.design.nonlinear_peak.nonlinear_peak`) gives
    one point; the ladder stops where the ball leaves the model's domain, and the last
    step is halved down to 1 % to find that edge. :func:`equivalent_damping` finds one
    point exactly (the tests check the curve against it).

    Returns
    -------
    DampingCurve
    """
    validation.absorber("damping_curve", params)
    n_forces = validation.count("n_forces", n_forces, minimum=4, maximum=400)
    linear = linear_damping(params)
    first = 2 * linear * params.omega0**2 * 1e-4 * params.rbar
    highest = RANGES["force_g"][1] * params.g
    forces = np.geomspace(min(first, highest / 1e3), highest, n_forces)
    amplitude, zeta, used = [], [], []

    def point(force):
        result = nonlinear_peak(dataclasses.replace(params, f0=float(force)), band, n_omega)
        return result.peak if result.status == "ok" else math.nan

    def reached(force):
        """True, with the point kept, when the force's peak lies inside the domain."""
        peak = point(force)
        if math.isfinite(peak):
            amplitude.append(peak)
            zeta.append(damping_from_peak(force, params.omega0, peak))
            used.append(force)
        return math.isfinite(peak)

    last_good = None
    for force in forces:
        if not reached(force):
            break
        last_good = force
    else:
        force = None
    if force is not None and last_good is not None:  # refine the domain's edge
        low, high = last_good, force
        while high / low > 1.01:
            middle = math.sqrt(low * high)
            if reached(middle):
                low = middle
            else:
                high = middle
    order = np.argsort(amplitude)
    amplitude = np.array(amplitude)[order]
    return DampingCurve(
        amplitude,
        np.array(zeta)[order],
        np.array(used)[order],
        float(amplitude[-1]) if amplitude.size else 0.0,
    )
