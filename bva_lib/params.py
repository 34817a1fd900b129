"""The parameter set of the damping system, validated on construction.

The notation follows the paper, equations (4.13)-(4.14):

``omega0``  natural frequency of the carrier alone, sqrt(k/M), rad/s
``nu``      mass ratio m/M of ball to carrier, dimensionless
``n_x``     carrier damping, C_x/(2M), 1/s
``f0``      force amplitude per carrier mass, F0/M, m/s^2
``rbar``    R - r, cavity radius minus ball radius, m
``n_eta``   absorber damping, C_eta/(2m), 1/s
``g``       gravitational acceleration, m/s^2
"""

import dataclasses
import math
import numbers

import numpy as np

__all__ = ["Params", "PAPER", "G"]

G = 9.81
"""Gravitational acceleration used by the paper, m/s^2."""

# field name -> (lower bound, zero allowed, description of the allowed range)
_RANGES = {
    "omega0": (0.0, False, "omega0 > 0 rad/s"),
    "nu": (0.0, True, "nu >= 0 (0 means no absorber)"),
    "n_x": (0.0, True, "n_x >= 0 1/s"),
    "f0": (0.0, True, "f0 >= 0 m/s^2"),
    "rbar": (0.0, False, "rbar > 0 m"),
    "n_eta": (0.0, True, "n_eta >= 0 1/s"),
    "g": (0.0, False, "g > 0 m/s^2"),
}


@dataclasses.dataclass(frozen=True)
class Params:
    """Parameters of the carrier body with a ball vibration absorber.

    Parameters
    ----------
    omega0 : float
        Natural frequency of the carrier without the ball, sqrt(k/M), rad/s; > 0.
    nu : float
        Mass ratio m/M, dimensionless; >= 0 (0 is the carrier without absorber).
    n_x : float
        Carrier damping C_x/(2M), 1/s; >= 0.
    f0 : float
        Amplitude of the harmonic force per carrier mass, F0/M, m/s^2; >= 0.
    rbar : float
        Difference R - r of cavity and ball radii, m; > 0.
    n_eta : float
        Absorber damping C_eta/(2m), 1/s; >= 0.
    g : float, optional
        Gravitational acceleration, m/s^2; > 0. Default 9.81.

    Raises
    ------
    ValueError
        If a value is not a finite real number or lies outside its range; the
        message names the field, the value and the allowed range.
    """

    omega0: float
    nu: float
    n_x: float
    f0: float
    rbar: float
    n_eta: float
    g: float = G

    def __post_init__(self):
        for name, (lower, zero_ok, allowed) in _RANGES.items():
            value = getattr(self, name)
            if isinstance(value, bool | np.bool_) or not isinstance(value, numbers.Real):
                raise ValueError(f"Params.{name} must be a real number ({allowed}), got {value!r}")
            value = float(value)
            bad = not math.isfinite(value) or value < lower or (value == lower and not zero_ok)
            if bad:
                raise ValueError(f"Params.{name} = {value!r} is out of range: need {allowed}")
            object.__setattr__(self, name, value)

    @property
    def omega_abs(self):
        """Small-oscillation frequency of the ball in a fixed cavity, sqrt(g/(1.4 rbar)), rad/s."""
        return math.sqrt(self.g / (1.4 * self.rbar))

    def as_dict(self):
        """The fields as a plain ``dict`` (for papermill parameters, JSON, tables)."""
        return dataclasses.asdict(self)


PAPER = Params(omega0=1.3, nu=0.05, n_x=0.03, f0=0.03 * G, rbar=4.559, n_eta=0.18)
"""The paper's system, section V: omega0 = 1.3 rad/s, F0/M = 0.03 g, nu = 0.05,
n_x = 0.03 1/s, and the optimum rbar = 4.559 m, n_eta = 0.18 1/s."""
