"""Physical sizing of a ball absorber for a real structure, and the design charts.

From the carrier's modal mass M, the mass ratio nu and the ball material's
density, the ball's radius r and the cavity's radius R = rbar + r follow, and the
damper coefficient C_eta = 2 n_eta m. The nonlinear frequency response over the
resonant band at the design force gives the largest excursions, the friction the
lining must provide and whether the ball stays in contact.

:func:`design_chart` gives the linear optimum in the dimensionless terms of the
equivalent tuned mass damper (:func:`bva_lib.linear.optimal.equivalent_tmd`): the
frequency ratio and the absorber's damping ratio against the effective mass ratio, for a
few damping ratios n_x / omega0 of the structure, with the amplification and the ball's travel per
static deflection. They hold for any tower, since the linear model depends on these
numbers alone. :func:`hertz_contact` gives the contact stress between ball and cavity
(Hertz's formulas for a sphere in a spherical seat).
"""

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..linear.afc import bare_peak, linear_response
from ..linear.optimal import equivalent_tmd, from_tmd, tune
from ..rolling.response import frequency_response
from ..rolling.steady import steady_state
from ..system import validation
from ..system.constants import EQUATOR_ANGLE, G
from ..system.equivalent import ball_setting, effective_mass_ratio
from ..system.outcome import OK
from ..system.params import Params, check_ranges, quantity

__all__ = [
    "AbsorberDesign",
    "size_absorber",
    "ball_radius",
    "DENSITIES",
    "DENSITY_UNIT",
    "ELASTIC",
    "ContactStress",
    "hertz_contact",
    "DesignChart",
    "design_chart",
    "chart_setting",
]

DENSITY_UNIT = "kg/m^3"
"""The unit of the densities."""

DENSITIES = {"steel": 7850.0, "cast iron": 7200.0, "concrete": 2400.0, "lead": 11340.0}
"""Typical densities of ball materials, kg/m^3 (:data:`DENSITY_UNIT`)."""

ELASTIC = {
    "steel": (210e9, 0.30),
    "cast iron": (110e9, 0.26),
    "concrete": (30e9, 0.20),
    "lead": (16e9, 0.44),
}
"""Typical Young's moduli (Pa) and Poisson's ratios of the same materials, for
:func:`hertz_contact` (a design takes its own material's values)."""


@dataclass(frozen=True)
class AbsorberDesign:
    """A sized absorber and its predicted behaviour at the design force.

    Each field's unit is its metadata: ``bva_lib.system.params.units(AbsorberDesign)``.

    Attributes
    ----------
    carrier_mass, ball_mass : float
        M and m = nu M, kg.
    ball_radius, cavity_radius : float
        r and R = rbar + r, m.
    damper_coefficient : float
        C_eta = 2 n_eta m, N s/m.
    carrier_amplitude : float
        Largest steady-state carrier amplitude over the band, m.
    ball_angle : float
        Largest ball swing eta over the band, rad.
    ball_excursion : float
        Largest horizontal travel of the ball centre relative to the cavity, rbar sin(eta), m.
    friction_needed : float
        Largest friction coefficient pure rolling needs over the band (NaN if the ball
        leaves the model's domain).
    normal_min : float
        Smallest normal reaction over the band, in ball weights.
    normal_max : float
        Largest normal reaction, in ball weights, over the steady state of the frequency
        of the largest swing (NaN if the ball leaves the model's domain or that steady
        state does not converge).
    contact_pressure, contact_radius : float
        Hertz's largest pressure p0 (Pa) and contact radius a (m) under that reaction
        (:func:`hertz_contact`, the ball's and the cavity's elastic constants).
    in_contact : bool
        The ball stays pressed on the cavity (and below its equator) over the whole band.
    omega_band : (float, float)
        The band examined, rad/s.
    """

    carrier_mass: float = quantity("kg", "modal mass M of the carrier")
    ball_mass: float = quantity("kg", "ball mass m = nu M")
    ball_radius: float = quantity("m", "ball radius r")
    cavity_radius: float = quantity("m", "cavity radius R = rbar + r")
    damper_coefficient: float = quantity("N s/m", "damper coefficient C_eta = 2 n_eta m")
    carrier_amplitude: float = quantity("m", "largest carrier amplitude over the band")
    ball_angle: float = quantity("rad", "largest ball swing eta over the band")
    ball_excursion: float = quantity(
        "m", "largest horizontal excursion of the ball centre, rbar sin(eta)"
    )
    friction_needed: float = quantity("", "largest friction coefficient pure rolling needs")
    normal_min: float = quantity("m g", "smallest normal reaction over the band")
    normal_max: float = quantity("m g", "largest normal reaction, in the largest swing")
    contact_pressure: float = quantity("Pa", "Hertz's largest contact pressure p0")
    contact_radius: float = quantity("m", "Hertz's radius of the contact circle")
    in_contact: bool = quantity("", "the ball stays in contact below the equator")
    omega_band: tuple = quantity("rad/s", "the band examined")


def ball_radius(mass, density):
    """The radius of a solid ball of ``mass`` (kg) and ``density`` (kg/m^3), m."""
    return (3 * mass / (4 * math.pi * density)) ** (1 / 3)


def size_absorber(
    params,
    carrier_mass,
    density=DENSITIES["steel"],
    band=None,
    n_omega=121,
    ball=ELASTIC["steel"],
    cavity=ELASTIC["steel"],
):
    """Size the ball absorber ``params`` for a carrier of modal mass ``carrier_mass``.

    Parameters
    ----------
    params : Params
        The system with the design force f0 = F0/M and the tuning (rbar, n_eta).
    carrier_mass : float
        Modal mass M of the structure, kg (> 0).
    density : float
        Ball material density, kg/m^3 (> 0); see :data:`DENSITIES`.
    band : (float, float), optional
        Frequencies examined, rad/s; default 0.7 to 1.4 omega0.
    n_omega : int
        Frequencies in the band.
    ball, cavity : (float, float)
        Young's modulus (Pa) and Poisson's ratio of the ball and of the cavity's lining,
        for the contact stress (:data:`ELASTIC`; default steel on steel).

    Returns
    -------
    AbsorberDesign
    """
    carrier_mass = validation.real("carrier_mass", carrier_mass, low=0.0, low_open=True, unit="kg")
    density = validation.real("density", density, low=0.0, low_open=True, unit=DENSITY_UNIT)
    validation.absorber("size_absorber", params)
    check_ranges(params)  # hardware is sized for a real structure only
    if band is None:
        low, high = 0.7 * params.omega0, 1.4 * params.omega0
    else:
        low, high = validation.band("band", band)
    n_omega = validation.count("n_omega", n_omega, minimum=1)
    ball_mass = params.nu * carrier_mass
    radius = ball_radius(ball_mass, density)
    omega = np.linspace(low, high, n_omega)
    response = frequency_response(params, omega, planar_stability=False)
    in_contact = bool(response.valid.all())
    angle = float(np.nanmax(response.eta_amplitude))
    normal_max = pressure = contact_radius = math.nan
    if in_contact:  # the time-domain period of the largest swing
        swing = steady_state(params, float(omega[int(np.nanargmax(response.eta_amplitude))]))
        if swing.status == OK:
            normal_max = float(np.max(swing.normal))
            contact = hertz_contact(
                normal_max * ball_mass * params.g, radius, params.rbar + radius, ball, cavity
            )
            pressure, contact_radius = contact.max_pressure, contact.contact_radius
    return AbsorberDesign(
        carrier_mass=carrier_mass,
        ball_mass=ball_mass,
        ball_radius=radius,
        cavity_radius=params.rbar + radius,
        damper_coefficient=2 * params.n_eta * ball_mass,
        carrier_amplitude=float(np.nanmax(response.x_amplitude)),
        ball_angle=angle,
        ball_excursion=params.rbar * math.sin(min(angle, EQUATOR_ANGLE)),
        friction_needed=float(np.nanmax(response.mu_max)) if in_contact else math.nan,
        normal_min=float(np.nanmin(response.normal_min)),
        normal_max=normal_max,
        contact_pressure=pressure,
        contact_radius=contact_radius,
        in_contact=in_contact,
        omega_band=(low, high),
    )


@dataclass(frozen=True)
class ContactStress:
    """Hertz's contact between the ball and its cavity, from :func:`hertz_contact`.

    Attributes
    ----------
    normal_force : float
        N, the force pressing the ball on the cavity, N.
    effective_radius : float
        R* = r R / (R - r), m (the ball's and the concave seat's curvatures subtract).
    effective_modulus : float
        E*, with 1/E* = (1 - nu_1^2)/E_1 + (1 - nu_2^2)/E_2, Pa.
    contact_radius : float
        a = (3 N R* / (4 E*))^(1/3), m.
    max_pressure : float
        p0 = 3 N / (2 pi a^2), the pressure at the centre of the contact, Pa.
    approach : float
        delta = a^2 / R*, how far the ball sinks into the seat, m.
    """

    normal_force: float
    effective_radius: float
    effective_modulus: float
    contact_radius: float
    max_pressure: float
    approach: float

    @property
    def max_shear(self):
        """The largest shear stress (below the surface) for Poisson's ratio 0.3, 0.31 p0, Pa."""
        return 0.31 * self.max_pressure


def hertz_contact(
    normal_force, ball_radius, cavity_radius, ball=ELASTIC["steel"], cavity=ELASTIC["steel"]
):
    """The contact stress of a ball of radius r pressed into a spherical seat of radius R.

    Hertz's solution for two spheres, the seat concave: 1/R* = 1/r - 1/R. It holds while the
    contact is small against both radii (a << r, which is stricter than a << R* since
    R* > r) and the materials stay elastic.

    Parameters
    ----------
    normal_force : float
        N, N (> 0): for the ball absorber the largest normal reaction, in ball weights
        times m g.
    ball_radius, cavity_radius : float
        r and R, m (0 < r < R).
    ball, cavity : (float, float)
        Young's modulus (Pa, > 0) and Poisson's ratio (in [0, 0.5)) of each body
        (:data:`ELASTIC`).

    Returns
    -------
    ContactStress
    """
    force = validation.real("normal_force", normal_force, low=0.0, low_open=True, unit="N")
    r = validation.real("ball_radius", ball_radius, low=0.0, low_open=True, unit="m")
    big = validation.real("cavity_radius", cavity_radius, low=r, low_open=True, unit="m")
    compliance = 0.0
    for name, (modulus, poisson) in (("ball", ball), ("cavity", cavity)):
        modulus = validation.real(f"{name} modulus", modulus, low=0.0, low_open=True, unit="Pa")
        poisson = validation.real(
            f"{name} Poisson ratio", poisson, low=0.0, high=0.5, high_open=True
        )
        compliance += (1 - poisson**2) / modulus
    effective_modulus = 1 / compliance
    effective_radius = r * big / (big - r)
    a = (3 * force * effective_radius / (4 * effective_modulus)) ** (1 / 3)
    return ContactStress(
        normal_force=force,
        effective_radius=effective_radius,
        effective_modulus=effective_modulus,
        contact_radius=a,
        max_pressure=3 * force / (2 * math.pi * a**2),
        approach=a**2 / effective_radius,
    )


@dataclass(frozen=True)
class DesignChart:
    """The linear optimum of a ball absorber in dimensionless terms, from :func:`design_chart`.

    Arrays of shape ``(len(structure_damping), len(mass_ratio))``, except the axes.

    Attributes
    ----------
    mass_ratio : ndarray
        nu = m / M.
    effective_mass_ratio : ndarray
        mu = (5 nu / 7) / (1 + 2 nu / 7), the equivalent damper's (the ball's spin moves 2/7
        of its mass onto the structure).
    structure_damping : ndarray
        zeta = n_x / omega0, the structure's own damping ratio without the ball (in the
        equivalent damper's terms zeta / sqrt(1 + 2 nu / 7)).
    frequency_ratio : ndarray
        f = omega_abs / omega_p, the ball's frequency over the equivalent primary's.
    absorber_damping : ndarray
        zeta_a = n_eta / (1.4 omega_abs), the ball's damping ratio.
    amplification : ndarray
        The structure's largest linear amplitude over its static deflection under the
        same force, f0 / omega0^2.
    reduction : ndarray
        The structure's largest amplitude without the ball over that with it (inf for an
        undamped structure).
    travel : ndarray
        The ball centre's largest travel in the cavity, rbar times its largest angle, over
        the static deflection; the friction needed for rolling is about (2/7) eta (eta in rad,
        tuned), and the ball stays in the linear range while eta is small.
    method : str
        The tuning (:func:`bva_lib.linear.optimal.tune`).
    """

    mass_ratio: np.ndarray
    effective_mass_ratio: np.ndarray
    structure_damping: np.ndarray
    frequency_ratio: np.ndarray
    absorber_damping: np.ndarray
    amplification: np.ndarray
    reduction: np.ndarray
    travel: np.ndarray
    method: str


def _chart_system(nu, zeta, g):
    """A system of unit frequency and unit static deflection with the structure's damping
    ratio ``zeta`` = n_x / omega0."""
    rbar, _ = ball_setting(1.0, 0.0, g)  # any setting: the tuning replaces it
    return Params(omega0=1.0, nu=nu, n_x=zeta, f0=1.0, rbar=rbar, n_eta=0.1, g=g)


def design_chart(
    mass_ratios, structure_damping=(0.0, 0.01, 0.02), method="minimax", g=G, n_omega=2001
):
    """The tuned ball absorber in dimensionless terms against the mass ratio.

    For each mass ratio and structural damping ratio, the absorber is tuned on a system
    of unit frequency and unit static deflection; the frequency ratio, the absorber's
    damping ratio, the amplification and the ball's travel are then those of any structure
    with the same two ratios (the linear model depends on them alone; a test checks it on
    systems of other frequencies and g).

    Parameters
    ----------
    mass_ratios : array_like
        nu, > 0 (a few per cent for towers); the chart sorts them.
    structure_damping : array_like
        zeta = n_x / omega0, in [0, 1); sorted likewise.
    method : str
        A tuning of :func:`bva_lib.linear.optimal.tune` (default minimax).
    g : float
        Gravity, m/s^2 (it sets rbar, not the chart).
    n_omega : int
        Frequencies over 0.5 to 1.5 omega0 for the ball's largest travel (>= 11).

    Returns
    -------
    DesignChart
    """
    nu = np.unique(validation.reals("mass_ratios", mass_ratios, low=0.0, low_open=True))
    zeta = np.unique(
        validation.reals("structure_damping", structure_damping, low=0.0, high=1.0, high_open=True)
    )  # sorted, once each
    g = validation.real("g", g, low=0.0, low_open=True, unit="m/s^2")
    n_omega = validation.count("n_omega", n_omega, minimum=11)
    omega = np.linspace(0.5, 1.5, n_omega)
    shape = (zeta.size, nu.size)
    out = {name: np.empty(shape) for name in ("f", "za", "amp", "red", "travel")}
    for (i, zp), (j, m) in ((a, b) for a in enumerate(zeta) for b in enumerate(nu)):
        system = _chart_system(float(m), float(zp), g)
        tuned = tune(system, method)
        system = dataclasses.replace(system, rbar=tuned.rbar, n_eta=tuned.n_eta)
        tmd = equivalent_tmd(system)
        _, eta = linear_response(system, omega)
        out["f"][i, j], out["za"][i, j] = tmd.frequency_ratio, tmd.absorber_damping
        out["amp"][i, j] = tuned.peak  # the static deflection is 1 m
        bare = bare_peak(system).amplitude if system.n_x > 0 else math.inf  # undamped: unbounded
        out["red"][i, j] = bare / tuned.peak
        out["travel"][i, j] = system.rbar * float(np.max(np.abs(eta)))
    return DesignChart(
        mass_ratio=nu,
        effective_mass_ratio=effective_mass_ratio(nu),
        structure_damping=zeta,
        frequency_ratio=out["f"],
        absorber_damping=out["za"],
        amplification=out["amp"],
        reduction=out["red"],
        travel=out["travel"],
        method=method,
    )


def chart_setting(chart, params):
    """Read a structure's absorber off a chart: (rbar, n_eta) from the chart's frequency and
    damping ratios at the structure's mass ratio and damping ratio n_x / omega0
    (interpolated linearly).

    Parameters
    ----------
    chart : DesignChart
    params : Params
        The structure (omega0, nu, n_x, g).

    Returns
    -------
    (float, float)
        rbar (m) and n_eta (1/s).
    """
    own = params.n_x / params.omega0
    k = _bracket(chart.structure_damping, own, "the structure's damping ratio")
    j = _bracket(chart.mass_ratio, params.nu, "the mass ratio")
    zeta = float(np.clip(own, chart.structure_damping[0], chart.structure_damping[-1]))
    nu = float(np.clip(params.nu, chart.mass_ratio[0], chart.mass_ratio[-1]))
    f = _bilinear(chart.frequency_ratio, chart.structure_damping, chart.mass_ratio, k, j, zeta, nu)
    za = _bilinear(
        chart.absorber_damping, chart.structure_damping, chart.mass_ratio, k, j, zeta, nu
    )
    return from_tmd(params, f, za)


def _bracket(axis, value, what):
    if axis.size < 2:
        raise ValueError(f"the chart has one value of {what} only; it needs two to be read")
    slack = 1e-9 * max(abs(axis[0]), abs(axis[-1]))  # an end given as the value, rounded
    if not axis[0] - slack <= value <= axis[-1] + slack:
        raise ValueError(
            f"{what} {value:.4g} is outside the chart's {axis[0]:.4g} to {axis[-1]:.4g}"
        )
    return int(min(np.searchsorted(axis, value, side="right") - 1, axis.size - 2))


def _bilinear(table, rows, columns, k, j, row, column):
    s = (row - rows[k]) / (rows[k + 1] - rows[k])
    t = (column - columns[j]) / (columns[j + 1] - columns[j])
    low = table[k, j] * (1 - t) + table[k, j + 1] * t
    high = table[k + 1, j] * (1 - t) + table[k + 1, j + 1] * t
    return float(low * (1 - s) + high * s)
