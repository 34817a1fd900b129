"""A tower file: the tower, its site, the criteria and the absorber's room, in engineers' units.

A tower file is YAML with four blocks and two keys (every key says its unit; the README
and chapter 14 list them with their meaning)::

    name: 60 m steel chimney
    design_life_years: 50
    tower:
      frequency_hz: 0.55              # the first mode, measured or from the structural model
      log_decrement: 0.015            # or damping_ratio (the structure's own damping)
      shape: circular                 # circular or square (Strouhal, Annex E)
      density_kg_m3: 7850             # of the walls, when sections give wall_thickness_m
      sections:                       # from the ground up, each uniform
        - {top_m: 20, outer_diameter_m: 3.6, wall_thickness_m: 0.018, drag_coefficient: 0.8}
        - {top_m: 60, outer_diameter_m: 3.2, mass_per_m_kg: 1400}
      top_mass_kg: 0
      # or the mode directly: modal_mass_kg, height_m, width_m, drag_area_m2 and
      # equivalent_mass_per_m_kg instead of sections
    site:
      terrain_category: II            # EN 1991-1-4 Table 4.1: 0, I, II, III, IV
      basic_wind_speed_m_s: 26        # v_b: 10-minute mean at 10 m, terrain II, 50 years
      serviceability_return_period_years: 1
      ultimate_return_period_years: 50
      earthquake: {record: Imperial_Valley, pga_m_s2: 2.0}   # optional
    criteria:
      comfort_acceleration_m_s2: 0.15
      comfort_source: ISO 10137:2007, Annex D
      stroke_limit_m: 0.8             # the end stops: the ball centre's horizontal travel
      vortex_amplitude_limit_m: 0.16  # optional: the across-wind amplitude allowed at the top
    absorber:
      mass_ratio: 0.02                # or ball_mass_kg (of all the balls)
      material: steel                 # a key of bva_lib.design.sizing.DENSITIES
      lining: steel on steel          # a pair of bva_lib.design.materials.FRICTION_PAIRS
      tuning: minimax
      space_diameter_m: 4.0           # the room available at the top
      space_height_m: 3.0
      contact_yield_strength_mpa: 355 # the softer of ball and seat (default the ball's)
      number_of_balls: 1              # identical balls, each in its own cavity

Everything is read strictly (:func:`read_tower`): an unknown key (with the nearest known
one), a duplicate, a null, a value of the wrong type or out of its range is refused with
one line naming the file and the key.
"""

import difflib
import math
from dataclasses import dataclass

from ..linear.optimal import METHODS
from ..loads.earthquake import RECORDS
from ..loads.tower import Tower
from ..loads.vortex import STROUHAL
from ..system import inputs, validation
from ..system.params import RANGES
from .materials import FRICTION_PAIRS
from .sizing import DENSITIES

__all__ = [
    "TERRAIN",
    "TowerModeInput",
    "Site",
    "Criteria",
    "AbsorberSpace",
    "TowerFile",
    "tower_from",
    "read_tower",
]

TERRAIN = {"0": 0.003, "I": 0.01, "II": 0.05, "III": 0.3, "IV": 1.0}
"""The roughness length z0 (m) of each terrain category, EN 1991-1-4, Table 4.1."""

DEFAULT_DRAG = {"circular": 0.7, "square": 2.1}
"""Drag coefficients taken when a section gives none: a circular shaft in the
supercritical range (EN 1991-1-4, Figure 7.28, rough concrete or steel at Re > 1e7, about
0.7) and a square one with sharp corners (Figure 7.23, about 2.1)."""

_W_LOW, _W_HIGH = RANGES["omega0"][:2]


@dataclass(frozen=True)
class TowerModeInput:
    """The tower's first mode as the file gives it (sections, or the mode directly).

    Attributes
    ----------
    frequency_hz : float
    damping_ratio : float
        The structure's own, zeta (a logarithmic decrement is converted).
    shape : str
        ``"circular"`` or ``"square"``.
    tower : Tower or None
        The sections, where the file gives them.
    modal_mass_kg, height_m, width_m, drag_area_m2, equivalent_mass_per_m_kg : float or None
        The mode directly, where the file gives no sections.
    """

    frequency_hz: float
    damping_ratio: float
    shape: str
    tower: Tower | None
    modal_mass_kg: float | None = None
    height_m: float | None = None
    width_m: float | None = None
    drag_area_m2: float | None = None
    equivalent_mass_per_m_kg: float | None = None


@dataclass(frozen=True)
class Site:
    """The site: terrain, wind climate and, optionally, an earthquake.

    Attributes
    ----------
    terrain_category : str
    roughness_length : float
        z0, m (Table 4.1).
    basic_wind_speed : float
        v_b, m/s.
    serviceability_years, ultimate_years : float
        Return periods, years.
    earthquake_record : str or None
    earthquake_pga : float or None
        m/s^2.
    """

    terrain_category: str
    roughness_length: float
    basic_wind_speed: float
    serviceability_years: float
    ultimate_years: float
    earthquake_record: str | None = None
    earthquake_pga: float | None = None


@dataclass(frozen=True)
class Criteria:
    """What the design must meet, with the comfort criterion's source.

    Attributes
    ----------
    comfort_acceleration : float
        m/s^2, the peak at the serviceability wind.
    comfort_source : str
    stroke_limit : float
        m, the ball centre's largest horizontal travel the end stops allow.
    vortex_amplitude_limit : float or None
        m, the across-wind amplitude allowed at the top.
    """

    comfort_acceleration: float
    comfort_source: str
    stroke_limit: float
    vortex_amplitude_limit: float | None = None


@dataclass(frozen=True)
class AbsorberSpace:
    """The absorber asked for and the room it has.

    Attributes
    ----------
    mass_ratio, ball_mass_kg : float or None
        One of them.
    contact_yield_strength_mpa : float or None
        The yield strength of the softer of ball and seat, MPa (default the ball
        material's, :data:`bva_lib.design.design_basis.YIELD_STRENGTH`).
    number_of_balls : int
        Identical balls, each in its own cavity, sharing the mass (default 1).
    material : str
    lining : str
    tuning : str
    space_diameter_m, space_height_m : float or None
    """

    mass_ratio: float | None
    ball_mass_kg: float | None
    material: str
    lining: str
    tuning: str
    space_diameter_m: float | None = None
    space_height_m: float | None = None
    contact_yield_strength_mpa: float | None = None
    number_of_balls: int = 1


@dataclass(frozen=True)
class TowerFile:
    """A tower file read: the mode, the site, the criteria, the absorber and the life."""

    name: str
    mode: TowerModeInput
    site: Site
    criteria: Criteria
    absorber: AbsorberSpace
    design_life_years: float
    source: str = "tower"


# ---------------------------------------------------------------------------- checks

_BLOCKS = {
    "name": None,
    "design_life_years": None,
    "tower": {
        "frequency_hz",
        "damping_ratio",
        "log_decrement",
        "shape",
        "density_kg_m3",
        "sections",
        "top_mass_kg",
        "modal_mass_kg",
        "height_m",
        "width_m",
        "drag_area_m2",
        "equivalent_mass_per_m_kg",
    },
    "site": {
        "terrain_category",
        "basic_wind_speed_m_s",
        "serviceability_return_period_years",
        "ultimate_return_period_years",
        "earthquake",
    },
    "criteria": {
        "comfort_acceleration_m_s2",
        "comfort_source",
        "stroke_limit_m",
        "vortex_amplitude_limit_m",
    },
    "absorber": {
        "contact_yield_strength_mpa",
        "mass_ratio",
        "number_of_balls",
        "ball_mass_kg",
        "material",
        "lining",
        "tuning",
        "space_diameter_m",
        "space_height_m",
    },
}
_SECTION_KEYS = {
    "top_m",
    "outer_diameter_m",
    "width_m",
    "wall_thickness_m",
    "mass_per_m_kg",
    "drag_coefficient",
}
_EARTHQUAKE_KEYS = {"record", "pga_m_s2"}


class _Reader:
    """Strict reads of one file's values, every message naming the file and the key."""

    def __init__(self, where):
        self.where = where

    def fail(self, text):
        raise ValueError(f"{self.where}: {text}")

    def mapping(self, value, name, known, required=()):
        if not isinstance(value, dict):
            self.fail(f"{name} must be a mapping of keys to values, got {_kind(value)}")
        top = name == "the tower file"
        for key in value:
            full = f"{key}" if top else f"{name}.{key}"
            if key not in known:
                close = difflib.get_close_matches(str(key), sorted(known), n=1, cutoff=0.6)
                hint = f"; did you mean {close[0]!r}?" if close else ""
                self.fail(f"unknown key {full}{hint} (known: {', '.join(sorted(known))})")
            if value[key] is None:
                self.fail(f"{full} is empty (null): give a value or leave it out")
        for key in required:
            if key not in value:
                self.fail(f"{name} must give {key}")
        return value

    def number(
        self, block, name, key, low, high, unit, *, required=False, low_open=False, default=None
    ):
        if key not in block:
            if required:
                self.fail(f"{name} must give {key} ({unit})")
            return default
        try:
            return validation.real(
                f"{name}.{key}", block[key], low=low, high=high, low_open=low_open, unit=unit
            )
        except ValueError as error:
            self.fail(str(error))

    def text(self, block, name, key, choices=None, *, default=None):
        if key not in block:
            return default
        value = block[key]
        if not isinstance(value, str | int) or isinstance(value, bool):
            self.fail(f"{name}.{key} must be a text, got {value!r}")
        value = str(value)
        if choices is not None and value not in choices:
            names = list(map(str, choices))
            close = [c for c in names if value.lower() in c.lower()] or difflib.get_close_matches(
                value, names, n=1, cutoff=0.6
            )
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            self.fail(
                f"{name}.{key} must be one of {', '.join(map(str, choices))}; got {value!r}{hint}"
            )
        return value


def _kind(value):
    return {list: "a list", str: "a text", type(None): "nothing"}.get(
        type(value), f"a {type(value).__name__}"
    )


def _one_of(reader, block, name, keys):
    given = [key for key in keys if key in block]
    if len(given) > 1:
        reader.fail(f"give {name} once: {' or '.join(given)}, not both")
    return given[0] if given else None


def _sections(reader, block, shape):
    sections = block["sections"]
    if not isinstance(sections, list) or not sections:
        reader.fail(f"tower.sections must be a list of sections, got {_kind(sections)}")
    if len(sections) > 200:
        reader.fail("tower.sections: at most 200 sections")
    density = reader.number(
        block, "tower", "density_kg_m3", 500.0, 25_000.0, "kg/m^3", default=DENSITIES["steel"]
    )
    tops, widths, masses, drags = [], [], [], []
    for k, section in enumerate(sections):
        name = f"tower.sections[{k}]"
        reader.mapping(section, name, _SECTION_KEYS, required=("top_m",))
        tops.append(reader.number(section, name, "top_m", 0.0, 2000.0, "m", low_open=True))
        if _one_of(reader, section, f"{name}'s width", ("outer_diameter_m", "width_m")) is None:
            reader.fail(f"{name} must give outer_diameter_m (or width_m)")
        width_key = "outer_diameter_m" if "outer_diameter_m" in section else "width_m"
        width = reader.number(section, name, width_key, 0.0, 200.0, "m", low_open=True)
        widths.append(width)
        mass_key = _one_of(
            reader, section, f"{name}'s mass", ("wall_thickness_m", "mass_per_m_kg")
        )
        if mass_key is None:
            reader.fail(f"{name} must give wall_thickness_m or mass_per_m_kg")
        if mass_key == "mass_per_m_kg":
            masses.append(reader.number(section, name, mass_key, 0.0, 1e7, "kg/m", low_open=True))
        else:
            t = reader.number(section, name, mass_key, 0.0, width / 2, "m", low_open=True)
            if shape == "circular":
                area = math.pi * (width * width - (width - 2 * t) ** 2) / 4
            else:
                area = width * width - (width - 2 * t) ** 2
            masses.append(density * area)
        drags.append(
            reader.number(
                section,
                name,
                "drag_coefficient",
                0.0,
                5.0,
                "",
                low_open=True,
                default=DEFAULT_DRAG[shape],
            )
        )
    if any(b <= a for a, b in zip(tops[:-1], tops[1:], strict=True)):
        reader.fail("tower.sections: top_m must increase from the ground up")
    top_mass = reader.number(block, "tower", "top_mass_kg", 0.0, 1e10, "kg", default=0.0)
    return Tower(tops, widths, masses, drags, top_mass=top_mass)


def _mode(reader, block):
    reader.mapping(block, "tower", _BLOCKS["tower"], required=("frequency_hz",))
    frequency = reader.number(
        block,
        "tower",
        "frequency_hz",
        _W_LOW / (2 * math.pi),
        _W_HIGH / (2 * math.pi),
        "Hz",
        low_open=True,
        required=True,
    )
    damping_key = _one_of(reader, block, "the damping", ("damping_ratio", "log_decrement"))
    if damping_key is None:
        reader.fail("tower must give damping_ratio or log_decrement (the structure's own)")
    high = RANGES["damping_ratio"][1]
    if damping_key == "damping_ratio":
        zeta = reader.number(block, "tower", damping_key, 0.0, high, "", low_open=True)
    else:
        delta_high = inputs.log_decrement_from_damping_ratio(high)
        delta = reader.number(block, "tower", damping_key, 0.0, delta_high, "", low_open=True)
        zeta = inputs.damping_ratio_from_log_decrement(delta)
    shape = reader.text(block, "tower", "shape", tuple(STROUHAL), default="circular")
    if "sections" in block:
        direct = [
            key
            for key in (
                "modal_mass_kg",
                "height_m",
                "width_m",
                "drag_area_m2",
                "equivalent_mass_per_m_kg",
            )
            if key in block
        ]
        if direct:
            reader.fail(f"give the tower's sections or its mode ({', '.join(direct)}), not both")
        return TowerModeInput(frequency, zeta, shape, _sections(reader, block, shape))
    for key in ("density_kg_m3", "top_mass_kg"):
        if key in block:
            reader.fail(f"tower.{key} belongs to sections; give tower.sections too")
    values = {}
    for key, low, high, unit in (
        ("modal_mass_kg", 1.0, 1e11, "kg"),
        ("height_m", 1.0, 2000.0, "m"),
        ("width_m", 0.01, 200.0, "m"),
        ("drag_area_m2", 0.0, 1e6, "m^2"),
        ("equivalent_mass_per_m_kg", 0.1, 1e7, "kg/m"),
    ):
        values[key] = reader.number(
            block, "tower", key, low, high, unit, required=True, low_open=True
        )
    return TowerModeInput(frequency, zeta, shape, None, **values)


def _site(reader, block):
    reader.mapping(block, "site", _BLOCKS["site"], required=("basic_wind_speed_m_s",))
    category = reader.text(block, "site", "terrain_category", tuple(TERRAIN), default="II")
    speed = reader.number(block, "site", "basic_wind_speed_m_s", 5.0, 80.0, "m/s", required=True)
    service = reader.number(
        block, "site", "serviceability_return_period_years", 1.0, 50.0, "years", default=1.0
    )
    ultimate = reader.number(
        block, "site", "ultimate_return_period_years", 2.0, 10_000.0, "years", default=50.0
    )
    record = pga = None
    if "earthquake" in block:
        quake = reader.mapping(
            block["earthquake"], "site.earthquake", _EARTHQUAKE_KEYS, required=("record",)
        )
        record = reader.text(quake, "site.earthquake", "record", RECORDS)
        pga = reader.number(
            quake, "site.earthquake", "pga_m_s2", 0.0, 30.0, "m/s^2", low_open=True
        )
    return Site(category, TERRAIN[category], speed, service, ultimate, record, pga)


def _criteria(reader, block):
    reader.mapping(
        block,
        "criteria",
        _BLOCKS["criteria"],
        required=("comfort_acceleration_m_s2", "comfort_source", "stroke_limit_m"),
    )
    comfort = reader.number(
        block, "criteria", "comfort_acceleration_m_s2", 0.0, 10.0, "m/s^2", low_open=True
    )
    source = reader.text(block, "criteria", "comfort_source")
    stroke = reader.number(block, "criteria", "stroke_limit_m", 0.0, 100.0, "m", low_open=True)
    vortex = reader.number(
        block, "criteria", "vortex_amplitude_limit_m", 0.0, 100.0, "m", low_open=True
    )
    return Criteria(comfort, source, stroke, vortex)


def _absorber(reader, block):
    reader.mapping(block, "absorber", _BLOCKS["absorber"])
    mass_key = _one_of(reader, block, "the ball's mass", ("mass_ratio", "ball_mass_kg"))
    if mass_key is None:
        reader.fail("absorber must give mass_ratio or ball_mass_kg")
    nu_low, nu_high = RANGES["nu"][:2]
    ratio = reader.number(block, "absorber", "mass_ratio", nu_low, nu_high, "")
    mass = reader.number(block, "absorber", "ball_mass_kg", 0.0, 1e9, "kg", low_open=True)
    material = reader.text(block, "absorber", "material", tuple(DENSITIES), default="steel")
    linings = tuple(pair.name for pair in FRICTION_PAIRS)
    lining = reader.text(block, "absorber", "lining", linings, default="steel on steel")
    tuning = reader.text(block, "absorber", "tuning", METHODS, default="minimax")
    diameter = reader.number(block, "absorber", "space_diameter_m", 0.0, 200.0, "m", low_open=True)
    height = reader.number(block, "absorber", "space_height_m", 0.0, 200.0, "m", low_open=True)
    strength = reader.number(
        block, "absorber", "contact_yield_strength_mpa", 1.0, 5000.0, "MPa", low_open=True
    )
    count = 1
    if "number_of_balls" in block:
        try:
            count = validation.count("absorber.number_of_balls", block["number_of_balls"], 1, 100)
        except ValueError as error:
            reader.fail(str(error))
    return AbsorberSpace(ratio, mass, material, lining, tuning, diameter, height, strength, count)


def tower_from(data, where="tower"):
    """The :class:`TowerFile` a mapping describes (a tower file's content).

    Parameters
    ----------
    data : dict
    where : str
        What to name in messages (the file's path).

    Returns
    -------
    TowerFile

    Raises
    ------
    ValueError
        Naming ``where`` and the key, for anything missing, unknown, empty, of the wrong
        type or out of its range.
    """
    reader = _Reader(where)
    if (
        isinstance(data, dict)
        and "tower" not in data
        and {"omega0", "frequency_hz", "nu"} & set(data)
    ):
        reader.fail("this is a structure file (give it to --params), not a tower file")
    reader.mapping(
        data, "the tower file", set(_BLOCKS), required=("tower", "site", "criteria", "absorber")
    )
    name = reader.text(data, "the tower file", "name", default="tower")
    life = reader.number(
        data, "the tower file", "design_life_years", 1.0, 500.0, "years", default=50.0
    )
    return TowerFile(
        name,
        _mode(reader, data["tower"]),
        _site(reader, data["site"]),
        _criteria(reader, data["criteria"]),
        _absorber(reader, data["absorber"]),
        life,
        where,
    )


def read_tower(path):
    """The :class:`TowerFile` of a YAML tower file, read strictly.

    Raises
    ------
    ValueError
        Naming the file: unreadable, not text, not YAML, a duplicate key, not a mapping,
        or any value :func:`tower_from` refuses.
    """
    return tower_from(inputs.read_mapping(path), str(path))
