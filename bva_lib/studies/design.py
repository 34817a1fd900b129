"""Physical sizing of a ball absorber for a real structure.

From the carrier's modal mass M, the mass ratio nu and the ball material's
density, the ball's radius r and the cavity's radius R = rbar + r follow, and the
damper coefficient C_eta = 2 n_eta m. The nonlinear frequency response over the
resonant band at the design force gives the largest excursions, the friction the
lining must provide and whether the ball stays in contact.
"""

import math
from dataclasses import dataclass

import numpy as np

from ..system import validation
from ..system.params import quantity
from .response import frequency_response

__all__ = ["AbsorberDesign", "size_absorber", "DENSITIES", "DENSITY_UNIT"]

DENSITY_UNIT = "kg/m^3"
"""The unit of the densities."""

DENSITIES = {"steel": 7850.0, "cast iron": 7200.0, "concrete": 2400.0, "lead": 11340.0}
"""Typical densities of ball materials, kg/m^3 (:data:`DENSITY_UNIT`)."""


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
    in_contact: bool = quantity("", "the ball stays in contact below the equator")
    omega_band: tuple = quantity("rad/s", "the band examined")


def size_absorber(params, carrier_mass, density=DENSITIES["steel"], band=None, n_omega=121):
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

    Returns
    -------
    AbsorberDesign
    """
    carrier_mass = validation.real("carrier_mass", carrier_mass, low=0.0, low_open=True, unit="kg")
    density = validation.real("density", density, low=0.0, low_open=True, unit=DENSITY_UNIT)
    validation.absorber("size_absorber", params)
    if band is None:
        low, high = 0.7 * params.omega0, 1.4 * params.omega0
    else:
        low, high = validation.band("band", band)
    n_omega = validation.count("n_omega", n_omega, minimum=1)
    ball_mass = params.nu * carrier_mass
    radius = (3 * ball_mass / (4 * math.pi * density)) ** (1 / 3)
    response = frequency_response(params, np.linspace(low, high, n_omega), planar_stability=False)
    in_contact = bool(response.valid.all())
    angle = float(np.nanmax(response.eta_amplitude))
    return AbsorberDesign(
        carrier_mass=carrier_mass,
        ball_mass=ball_mass,
        ball_radius=radius,
        cavity_radius=params.rbar + radius,
        damper_coefficient=2 * params.n_eta * ball_mass,
        carrier_amplitude=float(np.nanmax(response.x_amplitude)),
        ball_angle=angle,
        ball_excursion=params.rbar * math.sin(min(angle, math.pi / 2)),
        friction_needed=float(np.nanmax(response.mu_max)) if in_contact else math.nan,
        normal_min=float(np.nanmin(response.normal_min)),
        in_contact=in_contact,
        omega_band=(low, high),
    )
