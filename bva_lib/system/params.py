"""The parameter set of the damping system, validated on construction.

The notation follows the paper, equations (4.13)-(4.14):

``omega0``  natural frequency of the carrier alone, sqrt(k/M), rad/s
``nu``      mass ratio m/M of ball to carrier, dimensionless
``n_x``     carrier damping, C_x/(2M), 1/s
``f0``      force amplitude per carrier mass, F0/M, m/s^2
``rbar``    R - r, cavity radius minus ball radius, m
``n_eta``   absorber damping, C_eta/(2m), 1/s
``g``       gravitational acceleration, m/s^2

and, for the spatial model (:mod:`bva_lib.system.spatial`), a carrier that moves along y:

``omega0_y``  natural frequency of the carrier along y, rad/s (None, the default: the
paper's carrier, which does not move along y)

``n_y``  carrier damping along y, 1/s
"""

import dataclasses
import functools
import math
from typing import NamedTuple

from . import validation

__all__ = [
    "Params",
    "PAPER",
    "G",
    "FILE_KEYS",
    "FieldInfo",
    "quantity",
    "field_info",
    "units",
    "system_from",
    "is_paper",
    "read_params_file",
    "load_params",
]

G = 9.81
"""Gravitational acceleration used by the paper, m/s^2."""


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
    metadata = {"unit": unit, "description": description, "low": low, "low_open": low_open,
                "optional": optional}  # fmt: skip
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
        plane, :mod:`bva_lib.system.spatial`) reads it; an axisymmetric tower has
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
        "rad/s", "carrier frequency along y (none: fixed in y)", low=0.0, low_open=True,
        optional=True, default=None,
    )  # fmt: skip
    n_y: float = quantity("1/s", "carrier damping along y C_y/(2M)", low=0.0, default=0.0)

    def __post_init__(self):
        for name, info in _infos(type(self)).items():
            object.__setattr__(self, name, info.check(getattr(self, name), "Params"))

    @property
    def omega_abs(self):
        """Small-oscillation frequency of the ball in a fixed cavity, sqrt(g/(1.4 rbar)), rad/s."""
        return math.sqrt(self.g / (1.4 * self.rbar))

    def as_dict(self):
        """The fields as a plain ``dict`` (for papermill parameters, JSON, tables)."""
        return dataclasses.asdict(self)


PAPER = Params(omega0=1.3, nu=0.05, n_x=0.03, f0=0.03 * G, rbar=4.559, n_eta=0.18)
"""The paper's system, section V, with omega0 = 1.3 rad/s, F0/M = 0.03 g, nu = 0.05,
n_x = 0.03 1/s, and the optimum rbar = 4.559 m, n_eta = 0.18 1/s."""


FILE_KEYS = ("omega0", "nu", "n_x", "f0", "f0_g", "rbar", "n_eta", "g", "omega0_y", "n_y")
"""Keys of a parameter file, the fields of :class:`Params`, with the force given either as
``f0`` (m/s^2) or as ``f0_g`` (a multiple of g)."""

FORCE_KEYS = ("f0", "f0_g")


def _describe(value):
    """A short name of a YAML value's type, for error messages."""
    if value is None:
        return "an empty document"
    return f"a {type(value).__name__}"


def _file_value(path, key, value):
    """A value from the YAML file; numeric text (PyYAML reads ``1e-3`` as text) becomes a float."""
    if not isinstance(value, str):
        return value
    try:
        return float(value)
    except ValueError:
        raise ValueError(f"{path}: {key} must be a number, got {value!r}") from None


def read_params_file(path, extra_keys=()):
    """Read the system fields from a YAML mapping.

    Parameters
    ----------
    path : str or path-like
        A YAML file holding a mapping with keys among :data:`FILE_KEYS`.
    extra_keys : sequence of str
        Further keys allowed, whose values are kept as they are (``tuning``, say).

    Returns
    -------
    dict
        The values by key (not yet validated as :class:`~bva_lib.Params`).

    Raises
    ------
    ValueError
        If the file cannot be read, is not valid YAML, is not a mapping, holds an
        unknown key or a non-numeric string, or gives both ``f0`` and ``f0_g``.
    """
    import yaml

    try:
        with open(path, encoding="utf-8") as stream:
            data = yaml.safe_load(stream)
    except OSError as exc:
        raise ValueError(f"cannot read parameters file {path}: {exc.strerror or exc}") from None
    except yaml.YAMLError as exc:
        raise ValueError(f"{path}: invalid YAML: {exc}") from None
    if not isinstance(data, dict):
        raise ValueError(f"{path}: expected a YAML mapping of parameters, got {_describe(data)}")
    allowed = FILE_KEYS + tuple(extra_keys)
    for key in data:
        if key not in allowed:
            raise ValueError(f"{path}: unknown key {key!r} (allowed: {', '.join(allowed)})")
    if all(key in data for key in FORCE_KEYS):
        raise ValueError(f"{path}: give f0 or f0_g, not both")
    return {
        key: value if key in extra_keys else _file_value(path, key, value)
        for key, value in data.items()
    }


def force_from_g(f0_g, g):
    """The force per carrier mass f0 = f0_g g, m/s^2, with f0_g checked (>= 0)."""
    return validation.real("f0_g", f0_g, low=0.0) * g


def system_from(overrides=None, base=None):
    """The system ``base`` (default :data:`PAPER`) with some values changed.

    This is how every notebook and the command line build their system: the paper's
    values are written once, here, and a reader names only what differs.

    Parameters
    ----------
    overrides : dict, optional
        Values by key of :data:`~bva_lib.system.params.FILE_KEYS`: the fields of
        :class:`Params`, the force as ``f0`` (m/s^2) or ``f0_g`` (a multiple of g).
        Empty or None: ``base`` itself.
    base : Params, optional
        The system the overrides apply to; default :data:`PAPER`.

    Returns
    -------
    Params

    Raises
    ------
    ValueError
        For an unknown key (a typo is never ignored), both ``f0`` and ``f0_g``, or a
        value out of range; the message names the key.
    """
    values = dict(overrides or {})
    for key in values:
        if key not in FILE_KEYS:
            raise ValueError(f"unknown parameter {key!r} (allowed: {', '.join(FILE_KEYS)})")
    if all(key in values for key in FORCE_KEYS):
        raise ValueError("give f0 or f0_g, not both")
    f0_g = values.pop("f0_g", None)
    params = Params(**((base or PAPER).as_dict() | values))
    if f0_g is not None:
        params = dataclasses.replace(params, f0=force_from_g(f0_g, params.g))
    return params


def is_paper(params):
    """True when ``params`` is exactly the paper's system :data:`PAPER`.

    The notebooks compare with the paper's printed numbers exactly when this holds,
    so a reader cannot switch those checks off by mistyping a default.
    """
    return params == PAPER


def load_params(path, base=None):
    """The :class:`Params` of a YAML parameter file; missing keys from ``base`` (default PAPER).

    Raises
    ------
    ValueError
        For an unreadable or invalid file, an unknown key or a value out of range; the
        message names the file and the problem.
    """
    values = read_params_file(path)
    try:
        return system_from(values, base)
    except ValueError as error:
        raise ValueError(f"{path}: {error}") from None
