"""The parameter set of the damping system, validated on construction.

The notation follows the paper, equations (4.13)-(4.14):

``omega0``  natural frequency of the carrier alone, sqrt(k/M), rad/s
``nu``      mass ratio m/M of ball to carrier, dimensionless
``n_x``     carrier damping, C_x/(2M), 1/s
``f0``      force amplitude per carrier mass, F0/M, m/s^2
``rbar``    R - r, cavity radius minus ball radius, m
``n_eta``   absorber damping, C_eta/(2m), 1/s
``g``       gravitational acceleration, m/s^2

and, for the spatial model (:mod:`bva_lib.dynamics.spatial_model`), a carrier that moves along y:

``omega0_y``  natural frequency of the carrier along y, rad/s (None, the default: the
paper's carrier, which does not move along y)

``n_y``  carrier damping along y, 1/s
"""

import dataclasses
import functools
import math
from typing import NamedTuple

from . import validation
from .constants import G
from .equivalent import ball_damping_ratio, ball_frequency, ball_setting

__all__ = [
    "Params",
    "PAPER",
    "FieldInfo",
    "RANGES",
    "check_ranges",
    "quantity",
    "field_info",
    "units",
    "is_paper",
    "carrier_moves_in_y",
    "force_direction",
]


# ---------------------------------------------------------------------------- field metadata


class FieldInfo(NamedTuple):
    """What the metadata of a dataclass field says about it (see :func:`quantity`).

    Attributes
    ----------
    name : str
        The field.
    unit : str
        Its unit, "" for dimensionless.
    description : str
        A few words on what it is, for help texts and tables.
    low : float or None
        Lower bound of the allowed values; None for none (an output, say).
    low_open : bool
        The bound itself is excluded (``> low``; else ``>= low``).
    optional : bool
        None is allowed (it means the feature is off).
    """

    name: str
    unit: str
    description: str
    low: float | None
    low_open: bool
    optional: bool = False

    def check(self, value, owner=""):
        """``value`` as a float in this field's range (:func:`bva_lib.system.validation.real`).

        The message names the field as ``<owner>.<name>`` when ``owner`` is given. None
        passes for an optional field.
        """
        if value is None and self.optional:
            return None
        name = f"{owner}.{self.name}" if owner else self.name
        return validation.real(name, value, low=self.low, low_open=self.low_open, unit=self.unit)


def quantity(unit, description, *, low=None, low_open=False, optional=False, **field_options):
    """A :func:`dataclasses.field` carrying its unit, description and allowed range.

    Parameters
    ----------
    unit : str
        The unit, "" for dimensionless.
    description : str
        A few words on what the field is.
    low : float, optional
        Lower bound (None: none).
    low_open : bool
        Exclude the bound itself.
    optional : bool
        Allow None.
    **field_options
        Passed on to :func:`dataclasses.field` (``default``, ...).
    """
    metadata = {
        "unit": unit,
        "description": description,
        "low": low,
        "low_open": low_open,
        "optional": optional,
    }
    return dataclasses.field(metadata=metadata, **field_options)


@functools.cache
def _infos(cls):
    """The :class:`FieldInfo` of every field of the dataclass ``cls``, by name."""
    infos = {}
    for field in dataclasses.fields(cls):
        meta = field.metadata
        infos[field.name] = FieldInfo(
            field.name,
            meta["unit"],
            meta["description"],
            meta.get("low"),
            meta.get("low_open", False),
            meta.get("optional", False),
        )
    return infos


def field_info(name, cls=None):
    """The unit, description and range of the field ``name`` of ``cls`` (default :class:`Params`).

    Raises
    ------
    ValueError
        For a name that is not a field of ``cls``, listing the fields.
    """
    infos = _infos(cls or Params)
    if name not in infos:
        raise ValueError(f"unknown field {name!r} (fields: {', '.join(infos)})")
    return infos[name]


def units(cls=None):
    """The unit of every field of ``cls`` (default :class:`Params`), by name, in field order."""
    return {name: info.unit for name, info in _infos(cls or Params).items()}


# ---------------------------------------------------------------------------- the ranges

RANGES = {
    "omega0": (0.05, 50.0, "rad/s", "omega0", "the carrier's natural frequency"),
    "nu": (0.001, 0.3, "", "nu", "the mass ratio m/M"),
    "damping_ratio": (1e-4, 0.2, "", "n_x/omega0", "the carrier's damping ratio"),
    "force_g": (0.0, 0.3, "", "f0/g", "the force per carrier weight"),
    "tuning_ratio": (
        0.2,
        5.0,
        "",
        "omega_abs/omega0",
        "the ball's frequency sqrt(g/(1.4 rbar)) over the carrier's",
    ),
    "absorber_damping": (1e-4, 1.0, "", "n_eta/(1.4 omega_abs)", "the absorber's damping ratio"),
    "g": (9.7, 9.9, "m/s^2", "g", "the gravitational acceleration"),
    "omega0_y": (0.05, 50.0, "rad/s", "omega0_y", "the carrier's natural frequency along y"),
    "damping_ratio_y": (0.0, 0.2, "", "n_y/omega0_y", "the carrier's damping ratio along y"),
}
"""The values a real structure with a ball absorber can have, by quantity:
(low, high, unit, symbol, description). Wherever a structure comes in (the command
line's options, a structure file, a notebook's ``system``, :func:`bva_lib.system_from`,
:func:`bva_lib.structure_from`, and the design functions that size hardware for one),
its system is checked against them (:func:`check_ranges`). A
:class:`Params` made in code may go beyond them, to the limits of the model itself that
the book studies (a locked ball, a force that drives the ball to the cavity's equator);
it is then no real structure, and the design functions refuse it. The theoretical limits
inside the ranges or allowed besides: no ball (nu = 0), an undamped carrier (n_x = 0), an
undamped absorber (n_eta = 0) and no force (f0 = 0)."""

ZERO_ALLOWED = {
    "nu": "no ball",
    "damping_ratio": "an undamped carrier",
    "absorber_damping": "an undamped absorber",
}
"""Quantities that may be exactly 0 below their range, with what 0 means."""


def _ranged_values(p):
    """The quantities of :data:`RANGES` for the system ``p``, by name."""
    omega_abs = ball_frequency(p.rbar, p.g)
    values = {
        "omega0": p.omega0,
        "nu": p.nu,
        "damping_ratio": p.n_x / p.omega0,
        "force_g": p.f0 / p.g,
        "tuning_ratio": omega_abs / p.omega0,
        "absorber_damping": ball_damping_ratio(p.n_eta, omega_abs),
        "g": p.g,
    }
    if p.omega0_y is not None:
        values["omega0_y"] = p.omega0_y
        values["damping_ratio_y"] = p.n_y / p.omega0_y
    return values


def _in_own_units(key, p, low, high):
    """The range of a ratio in the units of the field a user gives, for the message."""
    omega_abs = ball_frequency(p.rbar, p.g)
    if key == "damping_ratio":
        return f", that is {low * p.omega0:.3g} <= n_x <= {high * p.omega0:.3g} 1/s"
    if key == "force_g":
        return f", that is f0 <= {high * p.g:.4g} m/s^2"
    if key == "tuning_ratio":
        r_high, _ = ball_setting(low * p.omega0, 0.0, p.g)
        r_low, _ = ball_setting(high * p.omega0, 0.0, p.g)
        return f", that is {r_low:.3g} m <= rbar <= {r_high:.3g} m for this omega0"
    if key == "absorber_damping":
        n_low, n_high = (ball_setting(omega_abs, ratio, p.g)[1] for ratio in (low, high))
        return f", that is {n_low:.3g} <= n_eta <= {n_high:.3g} 1/s for this rbar"
    if key == "damping_ratio_y":
        return f", that is n_y <= {high * p.omega0_y:.3g} 1/s"
    return ""


def check_ranges(params):
    """``params`` if every value lies in :data:`RANGES`; else a ValueError naming it.

    Parameters
    ----------
    params : Params

    Returns
    -------
    Params

    Raises
    ------
    ValueError
        ``"<symbol> = <value> (<what it is>) is outside the range of a real structure:
        need <low> <= <symbol> <= <high>"``, for rbar, n_eta and n_x also in their own
        units for this structure.
    """
    for key, value in _ranged_values(params).items():
        low, high, unit, symbol, description = RANGES[key]
        if low <= value <= high or (value == 0 and key in ZERO_ALLOWED):
            continue
        unit = f" {unit}" if unit else ""
        zero = f" (or 0: {ZERO_ALLOWED[key]})" if key in ZERO_ALLOWED else ""
        raise ValueError(
            f"{symbol} = {value:.4g}{unit} ({description}) is outside the range of a real "
            f"structure: need {low:g} <= {symbol} <= {high:g}{unit}"
            f"{_in_own_units(key, params, low, high)}{zero}"
        )
    return params


# ---------------------------------------------------------------------------- the system


@dataclasses.dataclass(frozen=True)
class Params:
    """Parameters of the carrier body with a ball vibration absorber.

    Each field's unit, description and allowed range are its metadata
    (:func:`~bva_lib.system.params.field_info`, :func:`~bva_lib.system.params.units`);
    the command line, the explorer and the tables read them from there.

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
    omega0_y : float or None, optional
        Natural frequency of the carrier along y, rad/s; > 0. Default None: the paper's
        carrier, which moves along x only. Only the spatial model (ball out of its
        plane, :mod:`bva_lib.dynamics.spatial_model`) reads it; an axisymmetric tower has
        ``omega0_y = omega0`` and ``n_y = n_x``.
    n_y : float, optional
        Carrier damping along y, C_y/(2M), 1/s; >= 0. Default 0; read only when
        ``omega0_y`` is given.

    Raises
    ------
    ValueError
        If a value is not a finite real number or lies outside its range; the
        message names the field, the value and the allowed range.
    """

    omega0: float = quantity("rad/s", "carrier frequency sqrt(k/M)", low=0.0, low_open=True)
    nu: float = quantity("", "mass ratio m/M of ball to carrier", low=0.0)
    n_x: float = quantity("1/s", "carrier damping C_x/(2M)", low=0.0)
    f0: float = quantity("m/s^2", "force per carrier mass F0/M", low=0.0)
    rbar: float = quantity("m", "cavity radius minus ball radius R - r", low=0.0, low_open=True)
    n_eta: float = quantity("1/s", "absorber damping C_eta/(2m)", low=0.0)
    g: float = quantity("m/s^2", "gravitational acceleration", low=0.0, low_open=True, default=G)
    omega0_y: float | None = quantity(
        "rad/s",
        "carrier frequency along y (none: fixed in y)",
        low=0.0,
        low_open=True,
        optional=True,
        default=None,
    )
    n_y: float = quantity("1/s", "carrier damping along y C_y/(2M)", low=0.0, default=0.0)

    def __post_init__(self):
        for name, info in _infos(type(self)).items():
            object.__setattr__(self, name, info.check(getattr(self, name), "Params"))

    @property
    def omega_abs(self):
        """Small-oscillation frequency of the ball in a fixed cavity, sqrt(g/(1.4 rbar)), rad/s."""
        return ball_frequency(self.rbar, self.g)

    def as_dict(self):
        """The fields as a plain ``dict`` (for papermill parameters, JSON, tables)."""
        return dataclasses.asdict(self)


PAPER = Params(omega0=1.3, nu=0.05, n_x=0.03, f0=0.03 * G, rbar=4.559, n_eta=0.18)
"""The paper's system, section V, with omega0 = 1.3 rad/s, F0/M = 0.03 g, nu = 0.05,
n_x = 0.03 1/s, and the optimum rbar = 4.559 m, n_eta = 0.18 1/s."""


def is_paper(params):
    """True when ``params`` is exactly the paper's system :data:`PAPER`.

    The notebooks compare with the paper's printed numbers exactly when this holds,
    so a reader cannot switch those checks off by mistyping a default.
    """
    return params == PAPER


def carrier_moves_in_y(params):
    """True when the system gives the carrier a y-motion (``omega0_y`` set)."""
    return getattr(params, "omega0_y", None) is not None


def force_direction(direction):
    """The unit force direction (cos a, sin a) for ``direction`` a, rad from the x-axis.

    Raises
    ------
    ValueError
        For a direction that is not a finite number.
    """
    angle = validation.real("direction", direction, unit="rad")
    return math.cos(angle), math.sin(angle)
