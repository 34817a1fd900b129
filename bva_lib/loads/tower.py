"""A tower's first bending mode as the book's carrier: its modal mass and the wind's modal force.

The book's carrier is one mode of a structure. For a cantilevered tower of height H with a
mass ``m(z)`` per unit height, a width ``b(z)`` and a drag coefficient ``C_D(z)``, and the
mode shape ``phi(z)`` scaled to 1 at the top, where the ball sits:

- the **modal mass** is ``M = integral m phi^2 dz + M_top`` (a mass at the top, its
  antennas or a platform), the carrier mass of the book's equations, so that a ball of
  mass m has ``nu = m / M``;
- the **modal force of the gusts**, quasi-steady and linearised in the gust u as in
  :class:`~bva_lib.loads.spectra.DavenportWind`, is ``rho U_10 u(t) A`` with the
  **effective drag area** ``A = integral C_D b (U(z) / U_10) phi dz``, where the mean
  speed grows with height as the power law ``U(z) = U_10 (z / 10 m)^alpha`` (the gust's
  spectrum, Davenport's, is the same at every height).

So a tower enters the wind model of chapter 13 as a ``DavenportWind(U_10, A, M)``
(:func:`tower_wind`). The integrals are Gauss-Legendre sums over the tower's sections
(the tests check them against ``scipy.integrate.quad`` and against closed forms).

A gust is smaller than a tall tower: two points of the tower, at heights z1 and z2 and
across its width, feel gusts of the frequency f that are correlated by Davenport's
exponential coherence (Davenport 1961), ``exp(-C f |dz| / U_m)`` with ``U_m`` the
mean of the two heights' speeds, and the same across the width (the product of the two,
as in EN 1991-1-4). The modal force's spectrum is then the fully correlated one times
the **joint acceptance** ``chi^2(f)`` (:func:`joint_acceptance`: 1 at f = 0, falling like
1 / f once the gusts are small against the height, then like 1 / f^2 once they are small
against the width too), the ``admittance`` of the wind model; taking the gusts fully
correlated instead (``coherent=True``) is on the safe side. For a uniform influence it is the size
reduction ``R_h R_b`` of EN 1991-1-4, Annex B, whose ``eta_h = 4.6 h f / U`` is the decay
constant C = 9.2, the default here.

The mode shape is that of a uniform cantilever (the default), or ``(z / H)^k`` for a
given exponent k.

:func:`return_period_factor` turns a wind speed of one return period into that of
another (EN 1991-1-4, eq. (4.2)).
"""

import bisect
import math
from dataclasses import dataclass, field

import numpy as np
from scipy.interpolate import PchipInterpolator

from ..system import validation
from .spectra import DavenportWind

__all__ = [
    "CANTILEVER_ROOT",
    "OPEN_COUNTRY_EXPONENT",
    "Tower",
    "TowerMode",
    "JointAcceptance",
    "DECAY",
    "joint_acceptance",
    "cantilever_mode",
    "tower_mode",
    "tower_wind",
    "return_period_factor",
]

CANTILEVER_ROOT = 1.875104068711961
"""beta H of a uniform cantilever's first bending mode, the least root of
cos(beta H) cosh(beta H) = -1."""

OPEN_COUNTRY_EXPONENT = 0.16
"""The power law's exponent alpha of the mean wind speed over open country."""

DECAY = 9.2
"""C, the decay constant of the gusts' coherence, the value EN 1991-1-4's size reduction
functions (Annex B) imply."""

_POINTS = 48  # Gauss-Legendre points per section
_SIGMA = (math.cosh(CANTILEVER_ROOT) + math.cos(CANTILEVER_ROOT)) / (
    math.sinh(CANTILEVER_ROOT) + math.sin(CANTILEVER_ROOT)
)


def _cantilever_raw(xi):
    b = CANTILEVER_ROOT * xi
    return np.cosh(b) - np.cos(b) - _SIGMA * (np.sinh(b) - np.sin(b))


_TIP = float(_cantilever_raw(1.0))


def cantilever_mode(xi):
    """The first bending mode of a uniform cantilever, 1 at the free end.

    Parameters
    ----------
    xi : float or ndarray
        The height over the tower's height, z / H, in [0, 1].

    Returns
    -------
    float or ndarray
        ``phi(xi)``: 0 with zero slope at the base, 1 at the top.
    """
    return _cantilever_raw(np.asarray(xi, dtype=float)) / _TIP


@dataclass(frozen=True)
class Tower:
    """A cantilevered tower by sections from the ground up, each uniform.

    Attributes
    ----------
    tops : sequence of float
        The top of each section, m (increasing, the last the tower's height H).
    widths : sequence of float
        Each section's width facing the wind, m (> 0).
    masses : sequence of float
        Each section's mass per unit height, kg/m (> 0).
    drag_coefficients : sequence of float
        Each section's drag coefficient C_D (> 0).
    top_mass : float
        A mass at the top (antennas, a platform), kg (>= 0).
    mode_exponent : float, optional
        The mode shape ``(z / H)^k`` with this k (> 0); default the uniform cantilever's
        (:func:`cantilever_mode`).
    name : str
        What the tower is, for tables.
    """

    tops: tuple
    widths: tuple
    masses: tuple
    drag_coefficients: tuple
    top_mass: float = 0.0
    mode_exponent: float | None = None
    name: str = "tower"

    def __post_init__(self):
        tops = validation.reals("tops", np.atleast_1d(self.tops), low=0.0, low_open=True, unit="m")
        if np.any(np.diff(tops) <= 0):
            raise ValueError(f"tops must increase from the ground up (m), got {list(tops)}")
        checked = {"tops": tops}
        for key, unit in (("widths", "m"), ("masses", "kg/m"), ("drag_coefficients", "")):
            values = validation.reals(
                key, np.atleast_1d(getattr(self, key)), low=0.0, low_open=True, unit=unit
            )
            if values.size != tops.size:
                raise ValueError(
                    f"{key} needs one value per section ({tops.size}), got {values.size}"
                )
            checked[key] = values
        for key, values in checked.items():
            values.flags.writeable = False
            object.__setattr__(self, key, values)
        top_mass = validation.real("top_mass", self.top_mass, low=0.0, unit="kg")
        object.__setattr__(self, "top_mass", top_mass)
        if self.mode_exponent is not None:
            k = validation.real("mode_exponent", self.mode_exponent, low=0.0, low_open=True)
            object.__setattr__(self, "mode_exponent", k)

    @property
    def height(self):
        """H, the tower's height, m."""
        return float(self.tops[-1])

    @property
    def mass(self):
        """The tower's whole mass, its top mass included, kg."""
        lengths = np.diff(np.concatenate([[0.0], self.tops]))
        return float(np.sum(self.masses * lengths) + self.top_mass)

    def shape(self, z):
        """The mode shape at the heights ``z`` (m), 1 at the top."""
        xi = np.asarray(z, dtype=float) / self.height
        return cantilever_mode(xi) if self.mode_exponent is None else xi**self.mode_exponent


@dataclass(frozen=True)
class TowerMode:
    """The carrier a tower's mode makes, from :func:`tower_mode`.

    Attributes
    ----------
    modal_mass : float
        M, kg.
    drag_area : float
        The effective drag area of the gusts' modal force, ``integral C_D b (z/10)^alpha
        phi dz``, m^2.
    mean_drag_area : float
        The same for the mean drag, with the square of the speed, ``integral C_D b
        (z/10)^(2 alpha) phi dz``, m^2.
    plain_drag_area : float
        ``integral C_D b phi dz``, m^2: the effective area with the speed at 10 m over the
        whole height (alpha = 0).
    """

    modal_mass: float
    drag_area: float
    mean_drag_area: float
    plain_drag_area: float


def _checked_profile(tower, profile_exponent, reference_height):
    """The tower checked, and the wind profile's exponent and reference height (m)."""
    if not isinstance(tower, Tower):
        raise ValueError(f"tower must be a Tower, got {tower!r:.80}")
    alpha = validation.real(
        "profile_exponent", profile_exponent, low=0.0, high=1.0, high_open=True
    )
    z_ref = validation.real("reference_height", reference_height, low=0.0, low_open=True, unit="m")
    return alpha, z_ref


def _sections(tower):
    """Gauss-Legendre nodes z (m) and weights over every section, ground to top."""
    nodes, weights = np.polynomial.legendre.leggauss(_POINTS)
    bottoms = np.concatenate([[0.0], tower.tops[:-1]])
    half = (tower.tops - bottoms) / 2
    z = (bottoms + half)[:, None] + half[:, None] * nodes[None, :]
    return z, half[:, None] * weights[None, :]


def tower_mode(tower, *, profile_exponent=OPEN_COUNTRY_EXPONENT, reference_height=10.0):
    """The modal mass and the effective drag areas of a tower's first mode.

    Parameters
    ----------
    tower : Tower
    profile_exponent : float
        alpha of the mean speed's power law ``U(z) = U_10 (z / z_ref)^alpha``, in [0, 1)
        (default :data:`OPEN_COUNTRY_EXPONENT`).
    reference_height : float
        z_ref, the height of the reference speed, m (> 0; default 10 m).

    Returns
    -------
    TowerMode
    """
    alpha, z_ref = _checked_profile(tower, profile_exponent, reference_height)
    z, w = _sections(tower)
    phi = tower.shape(z)
    drag = (tower.drag_coefficients * tower.widths)[:, None]
    speed = (z / z_ref) ** alpha

    def total(integrand):
        return float(np.sum(integrand * w))

    return TowerMode(
        modal_mass=total(tower.masses[:, None] * phi**2) + tower.top_mass,
        drag_area=total(drag * speed * phi),
        mean_drag_area=total(drag * speed**2 * phi),
        plain_drag_area=total(drag * phi),
    )


@dataclass(frozen=True, eq=False)
class JointAcceptance:
    """The joint acceptance of a tower's mode against the reduced frequency f / U_10.

    From :func:`joint_acceptance`; the ``admittance`` of a
    :class:`~bva_lib.loads.spectra.DavenportWind`, which evaluates it at each frequency.

    Attributes
    ----------
    reduced : ndarray
        The reduced frequencies n = f / U_10 of the table, 1/m (increasing, > 0).
    values : ndarray
        chi^2 at them, in (0, 1].
    decay : float
        C, the coherence's decay constant.
    """

    reduced: np.ndarray = field(repr=False)
    values: np.ndarray = field(repr=False)
    decay: float
    _spline: object = field(init=False, repr=False)
    _tail: float = field(init=False, repr=False)

    def __post_init__(self):
        reduced = validation.reals(
            "reduced", np.atleast_1d(self.reduced), low=0.0, low_open=True, unit="1/m"
        )
        values = validation.reals(
            "values", np.atleast_1d(self.values), low=0.0, high=1.0, low_open=True
        )
        if reduced.size < 2 or reduced.size != values.size or np.any(np.diff(reduced) <= 0):
            raise ValueError(
                "reduced and values: need at least two increasing reduced "
                "frequencies (1/m) and one value in (0, 1] at each"
            )
        object.__setattr__(self, "reduced", reduced)
        object.__setattr__(self, "values", values)
        decay = validation.real("decay", self.decay, low=0.0, low_open=True)
        object.__setattr__(self, "decay", decay)
        spline = PchipInterpolator(np.log(reduced), np.log(values))
        object.__setattr__(self, "_spline", spline)
        tail = math.log(values[-1] / values[-2]) / math.log(reduced[-1] / reduced[-2])
        object.__setattr__(self, "_tail", tail)  # the power law beyond the table

    def at(self, reduced):
        """chi^2 at the reduced frequencies ``reduced`` = f / U_10 (1/m, >= 0): the table's
        monotone cubic interpolation (PCHIP) in log-log, straight to 1 at 0 below the
        table, and above it the power law of its last two entries (1 / n^2 far out, where
        the gusts are small against both the height and the width)."""
        first, last = self.reduced[0], self.reduced[-1]
        slope = self._tail
        if isinstance(reduced, float):  # one frequency, as the spectral integral asks
            if not reduced >= 0:
                raise ValueError(f"reduced = {reduced!r} is out of range: need >= 0 (1/m)")
            if reduced < first:
                return 1 + (self.values[0] - 1) * reduced / first
            if reduced > last:
                return float(self.values[-1] * (reduced / last) ** slope)
            # the spline's own piece, evaluated as scipy's PPoly does, without its overhead
            breaks, c = self._spline.x, self._spline.c
            x = math.log(reduced)
            k = min(bisect.bisect_right(breaks, x) - 1, breaks.size - 2)
            dx = x - breaks[k]
            return math.exp(((c[0, k] * dx + c[1, k]) * dx + c[2, k]) * dx + c[3, k])
        n = validation.reals("reduced", reduced, low=0.0, unit="1/m")
        inside = np.exp(self._spline(np.log(np.clip(n, first, last))))
        below = 1 + (self.values[0] - 1) * n / first
        above = self.values[-1] * (np.maximum(n, last) / last) ** slope
        value = np.where(n < first, below, np.where(n > last, above, inside))
        return float(value) if value.ndim == 0 else value


def _strips(tower, strip):
    """Midpoints (m), heights (m) and section index of strips of at most ``strip`` m."""
    bottoms = np.concatenate([[0.0], tower.tops[:-1]])
    centres, heights, index = [], [], []
    for k, (bottom, top) in enumerate(zip(bottoms, tower.tops, strict=True)):
        count = max(1, math.ceil((top - bottom) / strip - 1e-9))
        h = (top - bottom) / count
        centres.append(bottom + h * (np.arange(count) + 0.5))
        heights.append(np.full(count, h))
        index.append(np.full(count, k))
    return np.concatenate(centres), np.concatenate(heights), np.concatenate(index)


def _interval_pairs(a, d, e1, e2):
    """integral of exp(-a |x - y|) over two intervals that do not overlap, of half-lengths
    e1 and e2 and centres d >= e1 + e2 apart, a > 0."""
    return (
        np.exp(-a * (d - e1 - e2))
        - np.exp(-a * (d + e1 - e2))
        - np.exp(-a * (d - e1 + e2))
        + np.exp(-a * (d + e1 + e2))
    ) / a**2


def _centred_pairs(a, p, q):
    """integral over [-p, p] x [-q, q] of exp(-a |x - y|), p <= q, a > 0."""
    return (4 * p - 2 * (np.exp(-a * (q - p)) - np.exp(-a * (q + p))) / a) / a


def joint_acceptance(
    tower,
    *,
    decay=DECAY,
    profile_exponent=OPEN_COUNTRY_EXPONENT,
    reference_height=10.0,
    strip=None,
    reduced=None,
):
    """The joint acceptance chi^2 of a tower's mode for gusts of Davenport's coherence.

    ``chi^2(n) = sum_ij c_i c_j Z_ij B_ij / (sum_i c_i b_i h_i)^2`` over strips i of height
    h_i, with ``c_i = C_D b (z/z_ref)^alpha phi`` / b at the strip's middle, ``Z_ij`` the
    integral of ``exp(-a_ij |z1 - z2|)`` over the two strips and ``B_ij`` that of
    ``exp(-a_ij |y1 - y2|)`` across their widths, both in closed form, and
    ``a_ij = C n U_10 / U_m`` with n = f / U_10 and U_m the mean of the two strips' speeds.
    Exact for a tower whose c and speed are constant over each strip; the tests check it
    against EN 1991-1-4's closed form for a uniform influence and against ``scipy``'s
    double quadrature for a cantilever's mode.

    Parameters
    ----------
    tower : Tower
    decay : float
        C (> 0; default :data:`DECAY`).
    profile_exponent, reference_height
        As in :func:`tower_mode`.
    strip : float, optional
        The largest strip, m (> 0; default H / 200).
    reduced : array_like, optional
        The reduced frequencies of the table, 1/m (at least two; default 160 from
        1e-3 / H to 1e3 / (the least width), where the tail is that of both directions).

    Returns
    -------
    JointAcceptance
    """
    alpha, z_ref = _checked_profile(tower, profile_exponent, reference_height)
    decay = validation.real("decay", decay, low=0.0, low_open=True)
    height = tower.height
    strip = (
        height / 200
        if strip is None
        else validation.real("strip", strip, low=0.0, high=height, low_open=True, unit="m")
    )
    if reduced is None:
        reduced = np.geomspace(1e-3 / height, 1e3 / float(np.min(tower.widths)), 160)
    reduced = validation.reals(
        "reduced", np.atleast_1d(reduced), low=0.0, low_open=True, unit="1/m"
    )
    if reduced.size < 2 or np.any(np.diff(reduced) <= 0):
        raise ValueError(
            f"reduced must hold at least two increasing frequencies (1/m), got {list(reduced)}"
        )
    z, h, k = _strips(tower, strip)
    speed = (z / z_ref) ** alpha  # U(z) / U_10
    c = tower.drag_coefficients[k] * speed * tower.shape(z)
    half_width = tower.widths[k] / 2
    mean_speed = (speed[:, None] + speed[None, :]) / 2
    apart = np.abs(z[:, None] - z[None, :])
    np.fill_diagonal(apart, np.inf)  # a strip with itself: the closed form of its own
    e1, e2 = h[:, None] / 2, h[None, :] / 2
    p = np.minimum(half_width[:, None], half_width[None, :])
    q = np.maximum(half_width[:, None], half_width[None, :])
    full = np.sum(c * tower.widths[k] * h) ** 2
    values = []
    for n in reduced:
        a = decay * n / mean_speed
        vertical = _interval_pairs(a, apart, e1, e2)
        same = 2 * (a.diagonal() * h + np.expm1(-a.diagonal() * h)) / a.diagonal() ** 2
        vertical[np.diag_indices_from(vertical)] = same
        across = _centred_pairs(a, p, q)
        values.append(float(np.sum(c[:, None] * c[None, :] * vertical * across) / full))
    return JointAcceptance(reduced.copy(), np.array(values), decay)


def tower_wind(
    tower,
    mean_speed,
    *,
    profile_exponent=OPEN_COUNTRY_EXPONENT,
    surface_drag=0.005,
    reference_height=10.0,
    decay=DECAY,
    coherent=False,
    **options,
):
    """The gusts on a tower's first mode as the wind model of the book.

    Parameters
    ----------
    tower : Tower
    mean_speed : float
        U_10, the mean wind speed at the reference height, m/s (> 0).
    profile_exponent, reference_height
        As in :func:`tower_mode`.
    surface_drag : float
        Davenport's kappa of the same terrain (default 0.005, open country).
    decay : float
        C of the gusts' coherence (:func:`joint_acceptance`).
    coherent : bool
        True: the gusts fully correlated over the tower (admittance 1, the safe side);
        default False, the joint acceptance of Davenport's coherence.
    **options
        ``air_density`` of :class:`~bva_lib.loads.spectra.DavenportWind`.

    Returns
    -------
    DavenportWind
        With the mode's effective drag area and modal mass, and the joint acceptance as its
        admittance: its force per carrier mass is the gusts' modal force over M; its
        ``mean_force`` is the mean drag's, with ``TowerMode.mean_drag_area`` for the mean
        speed's square and ``TowerMode.plain_drag_area`` for the gusts' variance, which is
        the same at every height.
    """
    mode = tower_mode(tower, profile_exponent=profile_exponent, reference_height=reference_height)
    admittance = (
        1.0
        if coherent
        else joint_acceptance(
            tower,
            decay=decay,
            profile_exponent=profile_exponent,
            reference_height=reference_height,
        )
    )
    return DavenportWind(
        mean_speed,
        mode.drag_area,
        mode.modal_mass,
        surface_drag=surface_drag,
        admittance=admittance,
        mean_drag_area=mode.mean_drag_area,
        gust_drag_area=mode.plain_drag_area,
        **options,
    )


def return_period_factor(years, *, shape=0.2, exponent=0.5, reference_years=50.0):
    """The ratio of the mean wind speed of one return period to that of another.

    EN 1991-1-4, eq. (4.2), with the annual probability of exceedance p = 1 / years::

        c_prob = ((1 - K ln(-ln(1 - p))) / (1 - K ln(-ln(1 - p_ref))))^n

    (K = 0.2 and n = 0.5 the recommended values, p_ref = 1/50 the basic wind speed's).

    Parameters
    ----------
    years : float
        The return period wanted, years (> 1).
    shape, exponent : float
        K (> 0) and n (> 0).
    reference_years : float
        The return period of the speed given, years (> 1; default 50).

    Returns
    -------
    float
        c_prob: the speed of ``years`` over the speed of ``reference_years``.
    """
    years = validation.real("years", years, low=1.0, low_open=True, unit="years")
    reference = validation.real(
        "reference_years", reference_years, low=1.0, low_open=True, unit="years"
    )
    k = validation.real("shape", shape, low=0.0, low_open=True)
    n = validation.real("exponent", exponent, low=0.0, low_open=True)

    def numerator(period):
        value = 1 - k * math.log(-math.log(1 - 1 / period))
        if value <= 0:
            raise ValueError(
                f"years = {period!r} is out of range for K = {k!r}: "
                "1 - K ln(-ln(1 - 1/years)) must be > 0"
            )
        return value

    return (numerator(years) / numerator(reference)) ** n
