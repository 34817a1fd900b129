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

from .response import frequency_response

__all__ = ["AbsorberDesign", "size_absorber", "DENSITIES"]

DENSITIES = {"steel": 7850.0, "cast iron": 7200.0, "concrete": 2400.0, "lead": 11340.0}
"""Typical densities of ball materials, kg/m^3."""


@dataclass(frozen=True)
class AbsorberDesign:
    """A sized absorber and its predicted behaviour at the design force.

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

    carrier_mass: float
    ball_mass: float
    ball_radius: float
    cavity_radius: float
    damper_coefficient: float
    carrier_amplitude: float
    ball_angle: float
    ball_excursion: float
    friction_needed: float
    normal_min: float
    in_contact: bool
    omega_band: tuple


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
    for name, value in (("carrier_mass", carrier_mass), ("density", density)):
        if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    if params.nu <= 0:
        raise ValueError("size_absorber needs an absorber: Params.nu must be > 0")
    low, high = band if band is not None else (0.7 * params.omega0, 1.4 * params.omega0)
    if not 0 < low < high:
        raise ValueError(f"band must be (low, high) with 0 < low < high rad/s, got {band!r}")
    ball_mass = params.nu * carrier_mass
    radius = (3 * ball_mass / (4 * math.pi * density)) ** (1 / 3)
    response = frequency_response(params, np.linspace(low, high, int(n_omega)))
    in_contact = bool(response.valid.all())
    angle = float(np.nanmax(response.eta_amplitude))
    return AbsorberDesign(
        carrier_mass=float(carrier_mass),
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
        omega_band=(float(low), float(high)),
    )
