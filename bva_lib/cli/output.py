"""How the command line prints: tables with their units, quantities, and JSON.

The text output names each column's unit in its header (:func:`format_table`); --json
writes the same numbers with a ``units`` table (:func:`to_json`), NaN as null.
"""

import json
import math
import numbers

import numpy as np

from ..system.params import units

__all__ = [
    "format_table",
    "format_quantities",
    "to_json",
    "system_lines",
    "system_document",
    "quantities_document",
    "case_quantities",
    "design_units",
    "tower_table",
    "finite_max",
    "finite_min",
]


def finite_max(values):
    """Largest finite value of an array (NaN if there is none), without NumPy's warning."""
    values = np.asarray(values, dtype=float)
    finite = values[np.isfinite(values)]
    return float(finite.max()) if finite.size else math.nan


def finite_min(values):
    """Smallest finite value of an array (NaN if there is none)."""
    return -finite_max(-np.asarray(values, dtype=float))


FRICTION = "1 (friction coefficient)"


WEIGHTS = "m g (multiples of the ball's weight)"


DIMENSIONLESS = "1"


def design_units(name, unit):
    """The unit the command line prints for the design quantity ``name`` of unit ``unit``."""
    if unit == "m g":
        return WEIGHTS
    if name == "friction_needed":
        return FRICTION
    return unit


def case_quantities(case):
    """(name, value, unit) of a :class:`~bva_lib.loads.load_case.LoadCase`."""
    s = case.statistic
    return [
        ("load", case.load, ""),
        (f"{s} x with the ball", case.x, "m"),
        (f"{s} x without", case.x_bare, "m"),
        (f"{s} acceleration with the ball", case.acceleration, "m/s^2"),
        (f"{s} acceleration without", case.acceleration_bare, "m/s^2"),
        ("ball's largest angle", case.eta_max, "rad"),
        ("friction needed", case.mu_max, FRICTION),
        ("ball inside the model", case.in_domain, ""),
        ("outcome", case.message, ""),
    ]


def quantities_document(quantities):
    """The JSON content of (name, value, unit) triples: the values and a ``units`` table."""
    document = {name: value for name, value, _ in quantities}
    document["units"] = {
        name: unit
        for name, value, unit in quantities
        if unit and (value is None or _numeric(value))
    }
    return document


def _numeric(value):
    if isinstance(value, bool | np.bool_ | str) or value is None:
        return False
    return isinstance(value, numbers.Number | tuple | list | np.ndarray)


def _cell(value):
    """A table cell: numbers to 6 significant digits, booleans as yes/no, None as '-'."""
    if value is None:
        return "-"
    if isinstance(value, bool | np.bool_):
        return "yes" if value else "no"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return f"{float(value):.6g}"
    if isinstance(value, tuple | list):
        return " to ".join(_cell(v) for v in value)
    return str(value)


def format_table(columns, rows):
    """An aligned text table.

    Parameters
    ----------
    columns : sequence of (key, header, unit)
        The row keys to show, their headers and units (shown in the header; "" for none).
    rows : sequence of dict

    Returns
    -------
    str
        Header, rule and rows; text columns aligned left, numbers right.
    """
    body = [[_cell(row[key]) for key, _, _ in columns] for row in rows]
    headers = [f"{header} ({unit})" if unit else header for _, header, unit in columns]
    widths = [max(len(text) for text in column) for column in zip(headers, *body, strict=True)]
    numeric = [
        bool(rows) and all(isinstance(row[key], numbers.Number) for row in rows)
        for key, _, _ in columns
    ]

    def line(cells):
        parts = [
            text.rjust(width) if right else text.ljust(width)
            for text, width, right in zip(cells, widths, numeric, strict=True)
        ]
        return "  ".join(parts).rstrip()

    rule = "  ".join("-" * width for width in widths)
    return "\n".join([line(headers), rule, *(line(cells) for cells in body)])


def format_quantities(quantities):
    """A table of named quantities: (name, value, unit) triples."""
    rows = [
        {"name": name, "value": _cell(value), "unit": unit if _numeric(value) else ""}
        for name, value, unit in quantities
    ]
    columns = (("name", "quantity", ""), ("value", "value", ""), ("unit", "unit", ""))
    return format_table(columns, rows)


def system_lines(structure):
    """Two lines naming the system used and where its absorber comes from."""
    params = structure.params
    unit = units()
    frequency = params.omega0 / (2 * math.pi)
    # the same quantities in the units an engineer checks them in
    also = {
        "omega0": f"{frequency:.4g} Hz, a period of {1 / frequency:.4g} s",
        "n_x": f"a damping ratio of {100 * params.n_x / params.omega0:.3g} %",
        "f0": f"{params.f0 / params.g:.3g} g",
    }
    parts = [
        f"{key} = {value:g} {unit[key]}".rstrip() + (f" ({also[key]})" if key in also else "")
        for key, value in params.as_dict().items()
        if value is not None and not (key == "n_y" and params.omega0_y is None)
    ]
    return f"system: {', '.join(parts)}\nabsorber: {structure.message}"


def system_document(structure):
    """The system and its absorber's origin, for the JSON document."""
    params = structure.params
    absorber = {
        "origin": structure.origin,
        "tuning": structure.tuning,
        "message": structure.message,
        "rbar": params.rbar,
        "n_eta": params.n_eta,
        "linear_peak": structure.peak,
    }
    absorber_units = {"rbar": "m", "n_eta": "1/s", "linear_peak": "m"}
    if structure.reference is not None:
        ref = structure.reference
        absorber |= {
            "tuned_rbar": ref.rbar,
            "tuned_n_eta": ref.n_eta,
            "tuned_peak": ref.peak,
            "tuned_method": ref.method,
        }
        absorber_units |= {"tuned_rbar": "m", "tuned_n_eta": "1/s", "tuned_peak": "m"}
    absorber["units"] = absorber_units
    system = params.as_dict()
    system["units"] = {key: unit[key] or DIMENSIONLESS for key in system for unit in (units(),)}
    return {"params": system, "absorber": absorber}


def _jsonable(value):
    """``value`` with arrays as lists, NumPy scalars as Python ones and NaN/inf as None."""
    if isinstance(value, dict):
        return {str(key): _jsonable(item) for key, item in value.items()}
    if isinstance(value, np.ndarray):
        return _jsonable(value.tolist())
    if isinstance(value, list | tuple):
        return [_jsonable(item) for item in value]
    if isinstance(value, bool | np.bool_):
        return bool(value)
    if isinstance(value, numbers.Integral):
        return int(value)
    if isinstance(value, numbers.Real):
        value = float(value)
        return value if math.isfinite(value) else None
    return value


def to_json(document):
    """Strict JSON text of ``document`` (NaN and infinities become ``null``)."""
    return json.dumps(_jsonable(document), indent=2, allow_nan=False)


def tower_table(basis):
    """The design basis as text: the absorber, each check with its verdict, the robustness."""
    a = basis.absorber
    head = [
        f"tower: {basis.name}",
        f"absorber: {a['message']} {a['number_of_balls']} ball(s) of "
        f"{a['ball_mass_kg'] / 1000:.4g} t of "
        f"{a['material']}, radius {a['ball_radius_m']:.4g} m, cavity radius "
        f"{a['cavity_radius_m']:.4g} m, damper {a['damper_coefficient_n_s_per_m']:.4g} N s/m.",
    ]
    vortex = next((c for c in basis.load_cases if c.name.startswith("vortex")), None)
    if vortex is not None:

        def shown(key):
            value = vortex.value(key)
            return f"{value:.3g} m" if math.isfinite(value) else "not determined"

        head.append(
            f"vortex shedding: v_crit = {vortex.value('critical_speed'):.3g} m/s; the top's "
            "amplitude by EN 1991-1-4 Annex E, methods 1 and 2: "
            f"{shown('amplitude_method_1_bare')} and {shown('amplitude_method_2_bare')} "
            "without the ball, "
            f"{shown('amplitude_method_1')} and {shown('amplitude_method_2')} with it"
        )
    columns = (
        ("check", "check", ""),
        ("value", "value", ""),
        ("limit", "limit", ""),
        ("unit", "unit", ""),
        ("verdict", "", ""),
        ("case", "governing case", ""),
    )

    def rows(checks):
        return [
            {
                "check": c.name,
                "value": c.value,
                "limit": f"{c.sense} {c.limit:.4g}",
                "unit": c.unit,
                "verdict": "pass" if c.passed else "FAIL",
                "case": c.load_case,
            }
            for c in checks
        ]

    verdict = "every check passes" if basis.passed else "a check fails"
    text = "\n".join(head) + "\n" + format_table(columns, rows(basis.checks)) + f"\n{verdict}"
    if basis.robustness:
        held = sum(c.passed for c in basis.robustness)
        text += (
            "\n\nover the tower's uncertainty (frequency +-10 %, damping halved and doubled), "
            f"the absorber fixed: {held} of {len(basis.robustness)} hold\n"
            + format_table(columns, rows(basis.robustness))
        )
    return text
