"""Across-wind vortex shedding on a slender tower by EN 1991-1-4, Annex E.

Vortices shed alternately from the two sides of a tower at the frequency St U / b (St the
Strouhal number, b the width across the wind). When that frequency meets the tower's own,
at the **critical speed** ``v_crit = b n / St`` (E.2), the lateral force locks in to the
motion and the tower swings across the wind; how far depends on the **Scruton number**
``Sc = 2 delta m_e / (rho b^2)`` (E.4), the structure's damping (the logarithmic
decrement delta) times its equivalent mass per unit length m_e over the air's.

The Annex gives two methods for the largest amplitude, both here:

- **Method 1** (E.1.5.2, :func:`method_one`): ``y_F,max / b = K K_w c_lat / (St^2 Sc)``
  (E.7), with the mode's shape factor K (0.13 for a cantilever, Table E.5), the
  correlation length factor K_w of a cantilever (E.8) from the effective correlation
  length L_j, which grows with the amplitude (Table E.4), so that y is found by
  iteration, and the lateral force coefficient c_lat from the Reynolds number (Figure E.2
  and Table E.3).
- **Method 2** (E.1.5.3, :func:`method_two`), the spectral method of Vickery and Basu
  in the form of the Annex: the standard deviation of the motion from (E.14) to (E.16),
  with the aerodynamic damping constant K_a, C_c and the limiting amplitude a_L of
  Table E.6, and the peak factor k_p of (E.17).

A ball absorber raises the damping, and by an amount that depends on the amplitude (the
nonlinear model): the Annex's delta is then the tower's own decrement plus the one the
absorber adds at that amplitude, and each method is solved for the amplitude at which the
two agree (:func:`vortex_amplitude` takes the decrement as a function of the amplitude).
The book departs from the Annex in that one point, which the Annex leaves to the
designer (its delta_s is the structure's, and "other" damping devices are to be added,
F.5(1)); everything else is the Annex's recommended values.
"""

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ..system import validation

__all__ = [
    "STROUHAL",
    "AIR_VISCOSITY",
    "CANTILEVER_SHAPE_FACTOR",
    "critical_speed",
    "scruton_number",
    "reynolds_number",
    "basic_lateral_coefficient",
    "lateral_coefficient",
    "correlation_length",
    "correlation_factor",
    "method_one",
    "method_two",
    "VortexAmplitude",
    "vortex_amplitude",
]

STROUHAL = {"circular": 0.18, "square": 0.12}
"""The Strouhal numbers of EN 1991-1-4, Table E.1, of a circular section (all Reynolds
numbers) and of a square one with sharp corners."""

AIR_VISCOSITY = 15e-6
"""The kinematic viscosity of air, m^2/s (EN 1991-1-4, E.1.3.4)."""

CANTILEVER_SHAPE_FACTOR = 0.13
"""K of a cantilever's first mode, EN 1991-1-4, Table E.5."""

# Figure E.2: c_lat,0 of a circular cylinder against Re, log-linear between the corners
_CIRCULAR_CLAT = ((3e5, 0.7), (5e5, 0.2), (5e6, 0.2), (1e7, 0.3))
_SQUARE_CLAT = 1.1  # Table E.2, a square section, all Reynolds numbers
# Table E.6: C_c, K_a,max (against Re for a circle) and a_L
_METHOD_TWO = {
    "circular": (0.02, ((1e5, 2.0), (5e5, 0.5), (1e6, 1.0)), 0.4),
    "square": (0.04, ((1.0, 6.0),), 0.4),
}


def _shape(shape):
    return validation.choice("shape", shape, tuple(STROUHAL))


def critical_speed(width, frequency, strouhal):
    """``v_crit = b n / St``, m/s (EN 1991-1-4, (E.2)).

    Parameters
    ----------
    width : float
        b, the width across the wind (a circle's outer diameter), m (> 0).
    frequency : float
        n, the mode's natural frequency, Hz (> 0).
    strouhal : float
        St (> 0), :data:`STROUHAL`.
    """
    b = validation.real("width", width, low=0.0, low_open=True, unit="m")
    n = validation.real("frequency", frequency, low=0.0, low_open=True, unit="Hz")
    st = validation.real("strouhal", strouhal, low=0.0, low_open=True)
    return b * n / st


def scruton_number(log_decrement, equivalent_mass, width, air_density=1.25):
    """``Sc = 2 delta m_e / (rho b^2)`` (EN 1991-1-4, (E.4)).

    Parameters
    ----------
    log_decrement : float
        delta, the logarithmic decrement of the mode's damping (>= 0).
    equivalent_mass : float
        m_e, the mode's equivalent mass per unit length, kg/m (> 0; F.4).
    width : float
        b, m (> 0).
    air_density : float
        rho, kg/m^3 (> 0; 1.25 recommended).
    """
    delta = validation.real("log_decrement", log_decrement, low=0.0)
    m_e = validation.real("equivalent_mass", equivalent_mass, low=0.0, low_open=True, unit="kg/m")
    b = validation.real("width", width, low=0.0, low_open=True, unit="m")
    rho = validation.real("air_density", air_density, low=0.0, low_open=True, unit="kg/m^3")
    return 2 * delta * m_e / (rho * b * b)


def reynolds_number(width, speed, viscosity=AIR_VISCOSITY):
    """``Re = b v / nu`` (EN 1991-1-4, (E.5)), at the critical speed for the Annex."""
    b = validation.real("width", width, low=0.0, low_open=True, unit="m")
    v = validation.real("speed", speed, low=0.0, low_open=True, unit="m/s")
    nu = validation.real("viscosity", viscosity, low=0.0, low_open=True, unit="m^2/s")
    return b * v / nu


def _log_linear(table, x):
    """Log-linear interpolation in x of a table of (x, y) corners, constant outside."""
    xs = np.log([point[0] for point in table])
    ys = [point[1] for point in table]
    return float(np.interp(math.log(x), xs, ys))


def basic_lateral_coefficient(reynolds, shape="circular"):
    """c_lat,0 of EN 1991-1-4: Figure E.2 for a circle (0.7 up to Re = 3e5, 0.2 from 5e5
    to 5e6, 0.3 from 1e7, log-linear between), Table E.2 for a square (1.1)."""
    re = validation.real("reynolds", reynolds, low=0.0, low_open=True)
    return _log_linear(_CIRCULAR_CLAT, re) if _shape(shape) == "circular" else _SQUARE_CLAT


def lateral_coefficient(basic, critical, mean_speed):
    """c_lat of EN 1991-1-4, Table E.3, from c_lat,0 and the ratio v_crit / v_m,Lj.

    Parameters
    ----------
    basic : float
        c_lat,0.
    critical : float
        v_crit, m/s.
    mean_speed : float
        v_m,Lj, the mean wind speed at the centre of the correlation length, m/s (> 0).

    Returns
    -------
    float
        c_lat,0 up to a ratio of 0.83, falling linearly to 0 at 1.25, 0 beyond.
    """
    basic = validation.real("basic", basic, low=0.0)
    ratio = validation.real("critical", critical, low=0.0) / validation.real(
        "mean_speed", mean_speed, low=0.0, low_open=True, unit="m/s"
    )
    if ratio <= 0.83:
        return basic
    if ratio >= 1.25:
        return 0.0
    return (3.0 - 2.4 * ratio) * basic


def correlation_length(amplitude_ratio):
    """L_j / b of EN 1991-1-4, Table E.4, for the amplitude y_F(s_j) / b."""
    y = validation.real("amplitude_ratio", amplitude_ratio, low=0.0)
    if y < 0.1:
        return 6.0
    if y > 0.6:
        return 12.0
    return 4.8 + 12.0 * y


def correlation_factor(length_ratio, slenderness):
    """K_w of a cantilever, EN 1991-1-4, (E.8): ``3 (L/lam) [1 - L/lam + (L/lam)^2 / 3]``
    with L = L_j / b and lam = l / b, at most 0.6 (Table E.5)."""
    length = validation.real("length_ratio", length_ratio, low=0.0, low_open=True)
    lam = validation.real("slenderness", slenderness, low=0.0, low_open=True)
    r = min(length / lam, 1.0)
    return min(3.0 * r * (1.0 - r + r * r / 3.0), 0.6)


@dataclass(frozen=True)
class VortexAmplitude:
    """The largest across-wind amplitude by one method of EN 1991-1-4, Annex E.

    Attributes
    ----------
    method : str
        ``"method 1"`` (E.1.5.2) or ``"method 2"`` (E.1.5.3).
    amplitude : float
        y_max at the top, m.
    log_decrement : float
        delta at that amplitude (the tower's own, plus the absorber's where there is one).
    scruton : float
        Sc at that amplitude.
    converged : bool
        The amplitude and the damping agree (the fixed point was found).
    message : str
        How the computation ended, in a sentence.
    """

    method: str
    amplitude: float
    log_decrement: float
    scruton: float
    converged: bool
    message: str


def method_one(
    width, height, strouhal, scruton, lateral, shape_factor=CANTILEVER_SHAPE_FACTOR, max_iter=200
):
    """Method 1 of EN 1991-1-4 (E.1.5.2) for a cantilever: the largest amplitude, m.

    ``y / b = K K_w c_lat / (St^2 Sc)`` (E.7), with K_w (E.8) from the correlation length
    of Table E.4, which depends on y itself: iterated to a fixed point.

    Parameters
    ----------
    width, height : float
        b and the tower's height l, m (> 0).
    strouhal, scruton : float
        St and Sc (> 0).
    lateral : float
        c_lat (>= 0).
    shape_factor : float
        K (default a cantilever's 0.13).
    max_iter : int

    Returns
    -------
    float
    """
    b = validation.real("width", width, low=0.0, low_open=True, unit="m")
    lam = validation.real("height", height, low=0.0, low_open=True, unit="m") / b
    sc = validation.real("scruton", scruton, low=0.0, low_open=True)
    st = validation.real("strouhal", strouhal, low=0.0, low_open=True)
    c_lat = validation.real("lateral", lateral, low=0.0)
    ratio = 0.0
    for _ in range(max_iter):
        k_w = correlation_factor(correlation_length(ratio), lam)
        new = shape_factor * k_w * c_lat / (st * st * sc)
        if abs(new - ratio) <= 1e-12 * max(new, 1e-300):
            return new * b
        ratio = new
    return ratio * b


def _method_two_constants(reynolds, shape):
    c_c, table, a_l = _METHOD_TWO[_shape(shape)]
    return c_c, _log_linear(table, reynolds), a_l


def method_two(
    width, height, strouhal, scruton, equivalent_mass, reynolds, shape="circular", air_density=1.25
):
    """Method 2 of EN 1991-1-4 (E.1.5.3): the largest amplitude ``k_p sigma_y``, m.

    The standard deviation from (E.14)-(E.16)::

        (sigma_y / b)^2 = c1 + sqrt(c1^2 + c2),
        c1 = a_L^2 / 2 (1 - Sc / (4 pi K_a)),
        c2 = rho b^2 / m_e  a_L^2 / K_a  C_c^2 / St^4  b / h,

    and the peak factor (E.17) ``k_p = sqrt(2) (1 + 1.2 arctan(0.75 (Sc / (4 pi K_a))^4))``,
    with C_c, K_a and a_L of Table E.6 (K_a,max against Re for a circle, log-linear
    between its values).

    Parameters
    ----------
    width, height : float
        b and the tower's height h, m (> 0).
    strouhal, scruton : float
    equivalent_mass : float
        m_e, kg/m (> 0).
    reynolds : float
        Re at the critical speed.
    shape : str
        ``"circular"`` or ``"square"``.
    air_density : float
        rho, kg/m^3.

    Returns
    -------
    float
    """
    b = validation.real("width", width, low=0.0, low_open=True, unit="m")
    h = validation.real("height", height, low=0.0, low_open=True, unit="m")
    st = validation.real("strouhal", strouhal, low=0.0, low_open=True)
    sc = validation.real("scruton", scruton, low=0.0)
    m_e = validation.real("equivalent_mass", equivalent_mass, low=0.0, low_open=True, unit="kg/m")
    rho = validation.real("air_density", air_density, low=0.0, low_open=True)
    c_c, k_a, a_l = _method_two_constants(
        validation.real("reynolds", reynolds, low=0.0, low_open=True), shape
    )
    c1 = a_l * a_l / 2 * (1 - sc / (4 * math.pi * k_a))
    c2 = rho * b * b / m_e * a_l * a_l / k_a * c_c * c_c / st**4 * b / h
    sigma = b * math.sqrt(c1 + math.sqrt(c1 * c1 + c2))
    k_p = math.sqrt(2) * (1 + 1.2 * math.atan(0.75 * (sc / (4 * math.pi * k_a)) ** 4))
    return k_p * sigma


def vortex_amplitude(
    method,
    decrement,
    *,
    width,
    height,
    frequency,
    equivalent_mass,
    mean_speed_at_top,
    shape="circular",
    air_density=1.25,
    largest=None,
):
    """The largest across-wind amplitude at which a method and the damping agree.

    Parameters
    ----------
    method : {"method 1", "method 2"}
    decrement : float or callable
        delta, the logarithmic decrement: a number, or a function of the amplitude at the
        top (m) when an absorber's damping depends on it.
    width, height : float
        b (at the top) and the tower's height, m.
    frequency : float
        n, Hz.
    equivalent_mass : float
        m_e, kg/m.
    mean_speed_at_top : float
        v_m at the top, m/s, for c_lat's Table E.3 (method 1).
    shape : str
    air_density : float
    largest : float, optional
        The amplitude beyond which the damping is not known (the ball leaves the model's
        domain), m; the search stops there.

    Returns
    -------
    VortexAmplitude
    """
    validation.choice("method", method, ("method 1", "method 2"))
    st = STROUHAL[_shape(shape)]
    v_crit = critical_speed(width, frequency, st)
    re = reynolds_number(width, v_crit)

    if not callable(decrement):
        validation.real("decrement", decrement, low=0.0)
    if largest is not None:
        largest = validation.real("largest", largest, low=0.0, low_open=True, unit="m")

    def delta_at(amplitude):
        if not callable(decrement):
            return float(decrement)
        return validation.real("decrement(amplitude)", decrement(amplitude), low=0.0)

    def amplitude_for(delta):
        sc = scruton_number(delta, equivalent_mass, width, air_density)
        if method == "method 1":
            c_lat = lateral_coefficient(
                basic_lateral_coefficient(re, shape), v_crit, mean_speed_at_top
            )
            return method_one(width, height, st, sc, c_lat) if c_lat > 0 else 0.0
        return method_two(width, height, st, sc, equivalent_mass, re, shape, air_density)

    if not callable(decrement):
        delta = delta_at(0.0)
        y = amplitude_for(delta)
        sc = scruton_number(delta, equivalent_mass, width, air_density)
        return VortexAmplitude(method, y, delta, sc, True, f"{method}: y_max = {y:.4g} m")
    smallest = 1e-6 * width
    if amplitude_for(delta_at(smallest)) == 0.0:  # c_lat = 0: no lock-in (Table E.3)
        delta = delta_at(smallest)
        sc = scruton_number(delta, equivalent_mass, width, air_density)
        return VortexAmplitude(
            method,
            0.0,
            delta,
            sc,
            True,
            f"{method}: v_crit is beyond 1.25 v_m, no lock-in (c_lat = 0)",
        )

    def gap(log_y):
        y = math.exp(log_y)
        return math.log(amplitude_for(delta_at(y))) - log_y

    top = largest if largest is not None else 10.0 * width
    grid = np.linspace(math.log(1e-6 * width), math.log(top), 61)
    gaps = [gap(g) for g in grid]
    # the motion grows from rest until the first amplitude whose damping holds it: the
    # smallest fixed point where the gap turns from growth (+) to decay (-)
    turn = next((k for k in range(len(grid) - 1) if gaps[k] > 0 >= gaps[k + 1]), None)
    if gaps[0] <= 0:  # even a vanishing amplitude is damped: no lock-in motion
        y = math.exp(grid[0])
        converged, message = True, f"{method}: the damping allows no lock-in amplitude"
    elif turn is None:  # the motion grows past the largest amplitude the model knows
        y = math.exp(grid[-1])
        converged = False
        message = (
            f"{method}: the amplitude grows past {y:.3g} m, beyond which the "
            "absorber's damping is not known (the ball leaves the model's domain)"
        )
    else:
        y = math.exp(brentq(gap, grid[turn], grid[turn + 1], xtol=1e-10, rtol=1e-10))
        converged, message = True, f"{method}: y_max = {y:.4g} m"
    delta = delta_at(y)
    sc = scruton_number(delta, equivalent_mass, width, air_density)
    return VortexAmplitude(method, y, delta, sc, converged, message)
