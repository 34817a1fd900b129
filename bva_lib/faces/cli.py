"""The command-line tool ``bva``: tune, simulate, sweep and size a ball absorber.

Every subcommand takes the system's parameters as options (default: the paper's
system :data:`bva_lib.PAPER`) or from a YAML file given by ``--params``; options on
the command line override the file. Results are printed as an aligned table, or
with ``--json`` as one JSON document (NaN and infinities become ``null``).

Examples
--------
::

    bva tune --method all
    bva simulate --omega 1.3 --t-end 200 --json
    bva simulate --omega 1.3 --steady --f0-g 0.05
    bva sweep --omega-min 1.0 --omega-max 1.6 --n 31
    bva design --mass 2e5 --material concrete --params building.yaml
"""

import argparse
import dataclasses
import json
import math
import numbers
import os
import sys

import numpy as np
import yaml

from ..studies.design import DENSITIES, size_absorber
from ..studies.optimal import METHODS, tune
from ..studies.response import frequency_response
from ..studies.steady import simulate, steady_state
from ..system.params import FILE_KEYS, FORCE_KEYS, PAPER, Params, force_from_g, read_params_file

__all__ = ["main", "build_parser", "system_from_args", "to_json"]

PROG = "bva"
UNITS = {
    "omega0": "rad/s",
    "nu": "",
    "n_x": "1/s",
    "f0": "m/s^2",
    "rbar": "m",
    "n_eta": "1/s",
    "g": "m/s^2",
}


class UsageError(Exception):
    """A command line argparse rejects (raised instead of argparse's exit)."""


class _Parser(argparse.ArgumentParser):
    """An argument parser that raises :class:`UsageError` instead of printing usage and exiting.

    :func:`main` then reports it on one line, like every other error.
    """

    def error(self, message):
        raise UsageError(message)


# ---------------------------------------------------------------------------- option types


def _positive_float(text):
    """An argparse type: a finite float > 0."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"must be a finite number > 0, got {text!r}")
    return value


def _positive_int(text):
    """An argparse type: an integer >= 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be an integer >= 1, got {text!r}")
    return value


# ---------------------------------------------------------------------------- the parser


def _system_options():
    """The parent parser holding the system options shared by every subcommand."""
    common = _Parser(add_help=False)
    group = common.add_argument_group("system (default: the paper's system bva_lib.PAPER)")
    p = PAPER
    group.add_argument(
        "--params",
        metavar="FILE.yaml",
        help=f"YAML mapping of system fields ({', '.join(FILE_KEYS)}); "
        "the options below override it",
    )
    group.add_argument("--omega0", type=float, help=f"carrier frequency, rad/s ({p.omega0:g})")
    group.add_argument("--nu", type=float, help=f"mass ratio m/M ({p.nu:g})")
    group.add_argument("--n-x", dest="n_x", type=float, help=f"carrier damping, 1/s ({p.n_x:g})")
    force = group.add_mutually_exclusive_group()
    force.add_argument("--f0", type=float, help=f"force per carrier mass, m/s^2 ({p.f0:g})")
    force.add_argument(
        "--f0-g",
        dest="f0_g",
        type=float,
        help=f"force per carrier mass in units of g ({p.f0 / p.g:g})",
    )
    group.add_argument("--rbar", type=float, help=f"R - r, m ({p.rbar:g})")
    group.add_argument(
        "--n-eta", dest="n_eta", type=float, help=f"absorber damping, 1/s ({p.n_eta:g})"
    )
    group.add_argument("--g", type=float, help=f"gravitational acceleration, m/s^2 ({p.g:g})")
    common.add_argument("--json", action="store_true", help="print one JSON document")
    return common


def _add_tune(subparsers, common):
    parser = subparsers.add_parser(
        "tune", parents=[common], help="tune rbar and n_eta on the linear model"
    )
    parser.add_argument(
        "--method",
        choices=METHODS + ("all",),
        default="minimax",
        help="tuning method, or 'all' (default: minimax)",
    )
    parser.set_defaults(handler=run_tune)


def _add_simulate(subparsers, common):
    parser = subparsers.add_parser(
        "simulate", parents=[common], help="integrate the nonlinear model from rest"
    )
    parser.add_argument(
        "--omega", type=_positive_float, required=True, help="forcing frequency, rad/s"
    )
    parser.add_argument("--t-end", type=_positive_float, help="end time, s")
    parser.add_argument(
        "--samples-per-period",
        type=_positive_int,
        default=None,
        help="output samples per forcing period (default 100)",
    )
    parser.add_argument(
        "--steady", action="store_true", help="find the steady state reached from rest instead"
    )
    parser.set_defaults(handler=run_simulate)


def _add_sweep(subparsers, common):
    parser = subparsers.add_parser(
        "sweep", parents=[common], help="nonlinear frequency response reached from rest"
    )
    parser.add_argument(
        "--omega-min", type=_positive_float, help="lowest frequency, rad/s (default 0.8 omega0)"
    )
    parser.add_argument(
        "--omega-max", type=_positive_float, help="highest frequency, rad/s (default 1.25 omega0)"
    )
    parser.add_argument(
        "--n", type=_positive_int, default=46, help="number of frequencies (default 46)"
    )
    parser.set_defaults(handler=run_sweep)


def _add_design(subparsers, common):
    parser = subparsers.add_parser(
        "design", parents=[common], help="size the ball and cavity for a real carrier"
    )
    parser.add_argument(
        "--mass", type=_positive_float, required=True, help="modal mass M of the carrier, kg"
    )
    material = parser.add_mutually_exclusive_group()
    material.add_argument("--density", type=_positive_float, help="ball density, kg/m^3")
    material.add_argument(
        "--material", choices=sorted(DENSITIES), help="ball material (default: steel)"
    )
    parser.set_defaults(handler=run_design)


def build_parser():
    """The argument parser of ``bva`` with its subcommands.

    Returns
    -------
    argparse.ArgumentParser
        Its ``error`` raises :class:`UsageError` instead of exiting.
    """
    parser = _Parser(prog=PROG, description="The ball vibration absorber from the command line.")
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    common = _system_options()
    for add in (_add_tune, _add_simulate, _add_sweep, _add_design):
        add(subparsers, common)
    return parser


# ---------------------------------------------------------------------------- the system


def _merge(*layers):
    """Merge value layers, later ones winning; a force in a layer replaces any earlier force."""
    merged = {}
    for layer in layers:
        if any(key in layer for key in FORCE_KEYS):
            for key in FORCE_KEYS:
                merged.pop(key, None)
        merged.update(layer)
    return merged


def system_from_args(args):
    """The :class:`~bva_lib.Params` given by the paper's defaults, ``--params`` and the options.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options; ``None`` means "not given".

    Returns
    -------
    Params

    Raises
    ------
    ValueError
        For an unreadable or invalid file or a value out of its range.
    """
    from_file = read_params_file(args.params) if args.params is not None else {}
    from_options = {key: getattr(args, key) for key in FILE_KEYS if getattr(args, key) is not None}
    values = _merge(from_file, from_options)
    f0_g = values.pop("f0_g", None)
    params = Params(**(PAPER.as_dict() | values))
    if f0_g is not None:
        params = dataclasses.replace(params, f0=force_from_g(f0_g, params.g))
    return params


# ---------------------------------------------------------------------------- subcommands


def _finite_max(values):
    """Largest finite value of an array (NaN if there is none), without NumPy's warning."""
    values = np.asarray(values, dtype=float)
    finite = values[np.isfinite(values)]
    return float(finite.max()) if finite.size else math.nan


def _finite_min(values):
    """Smallest finite value of an array (NaN if there is none)."""
    return -_finite_max(-np.asarray(values, dtype=float))


TUNE_COLUMNS = (
    ("method", "method"),
    ("rbar", "rbar (m)"),
    ("n_eta", "n_eta (1/s)"),
    ("peak", "peak (m)"),
    ("mean_square", "mean_square"),
)


def run_tune(args, params):
    """``bva tune``: the absorber setting by one method or all of them.

    Returns
    -------
    (dict, str)
        The JSON content ``{"results": [...]}`` and the table.
    """
    methods = METHODS if args.method == "all" else (args.method,)
    results = [tune(params, method) for method in methods]
    rows = [{key: getattr(result, key) for key, _ in TUNE_COLUMNS} for result in results]
    return {"results": rows}, format_table(TUNE_COLUMNS, rows)


def _run_trajectory(args, params):
    """``bva simulate``: one trajectory from rest up to ``--t-end``."""
    if args.t_end is None:
        raise ValueError("simulate needs --t-end T (or --steady)")
    options = {}
    if args.samples_per_period is not None:
        if args.samples_per_period < 2:
            raise ValueError("--samples-per-period must be >= 2")
        options["samples_per_period"] = args.samples_per_period
    run = simulate(params, args.omega, args.t_end, **options)
    quantities = [
        ("omega", args.omega, "rad/s"),
        ("t_end", args.t_end, "s"),
        ("status", run.status, ""),
        ("message", run.message, ""),
        ("t_event", run.t_event, "s"),
        ("x_max", _finite_max(np.abs(run.x)), "m"),
        ("eta_max", _finite_max(np.abs(run.eta)), "rad"),
        ("mu_max", _finite_max(run.mu), ""),
        ("normal_min", _finite_min(run.normal), "m g"),
    ]
    return quantities


def _run_steady(args, params):
    """``bva simulate --steady``: the periodic steady state reached from rest."""
    for option, value in (
        ("--t-end", args.t_end),
        ("--samples-per-period", args.samples_per_period),
    ):
        if value is not None:
            raise ValueError(f"{option} does not apply with --steady")
    state = steady_state(params, args.omega)
    return [
        ("omega", args.omega, "rad/s"),
        ("message", state.message, ""),
        ("x_amplitude", state.x_amplitude, "m"),
        ("eta_amplitude", state.eta_amplitude, "rad"),
        ("mu_max", state.mu_max, ""),
        ("normal_min", state.normal_min, "m g"),
        ("detached", state.detached, ""),
        ("equator", state.equator, ""),
        ("converged", state.converged, ""),
        ("periods", state.periods, ""),
        ("t_event", state.t_event, "s"),
    ]


def run_simulate(args, params):
    """``bva simulate``: a trajectory from rest, or with ``--steady`` the steady state.

    Returns
    -------
    (dict, str)
        The quantities by name and their table.
    """
    quantities = _run_steady(args, params) if args.steady else _run_trajectory(args, params)
    return {name: value for name, value, _ in quantities}, format_quantities(quantities)


SWEEP_COLUMNS = (
    ("omega", "omega (rad/s)"),
    ("x_amplitude", "x_amplitude (m)"),
    ("eta_amplitude", "eta_amplitude (rad)"),
    ("mu_max", "mu_max"),
    ("normal_min", "normal_min (m g)"),
    ("stable", "stable"),
    ("valid", "valid"),
)


def run_sweep(args, params):
    """``bva sweep``: the nonlinear frequency response over a band.

    Returns
    -------
    (dict, str)
        The columns as arrays by name and the table, one row per frequency.
    """
    low = args.omega_min if args.omega_min is not None else 0.8 * params.omega0
    high = args.omega_max if args.omega_max is not None else 1.25 * params.omega0
    if args.n > 1 and not low < high:
        raise ValueError(f"need --omega-min < --omega-max, got {low:g} and {high:g} rad/s")
    response = frequency_response(params, np.linspace(low, high, args.n))
    columns = {key: getattr(response, key) for key, _ in SWEEP_COLUMNS}
    rows = [dict(zip(columns, row, strict=True)) for row in zip(*columns.values(), strict=True)]
    return columns, format_table(SWEEP_COLUMNS, rows)


DESIGN_UNITS = {
    "carrier_mass": "kg",
    "ball_mass": "kg",
    "ball_radius": "m",
    "cavity_radius": "m",
    "damper_coefficient": "N s/m",
    "carrier_amplitude": "m",
    "ball_angle": "rad",
    "ball_excursion": "m",
    "friction_needed": "",
    "normal_min": "m g",
    "in_contact": "",
    "omega_band": "rad/s",
}


def run_design(args, params):
    """``bva design``: the ball and cavity sized for a carrier of modal mass ``--mass``.

    Returns
    -------
    (dict, str)
        The material, density, the :class:`~bva_lib.studies.design.AbsorberDesign` fields and
        their ``units``, and the table.
    """
    if args.density is not None:
        material, density = "custom", args.density
    else:
        material = args.material or "steel"
        density = DENSITIES[material]
    design = dataclasses.asdict(size_absorber(params, args.mass, density=density))
    quantities = [("material", material, ""), ("density", density, "kg/m^3")]
    quantities += [(name, value, DESIGN_UNITS[name]) for name, value in design.items()]
    document = {name: value for name, value, _ in quantities}
    document["units"] = {"density": "kg/m^3"} | DESIGN_UNITS
    return document, format_quantities(quantities)


# ---------------------------------------------------------------------------- output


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
    columns : sequence of (key, header)
        The row keys to show and their headers.
    rows : sequence of dict

    Returns
    -------
    str
        Header, rule and rows; text columns aligned left, numbers right.
    """
    body = [[_cell(row[key]) for key, _ in columns] for row in rows]
    headers = [header for _, header in columns]
    widths = [max(len(text) for text in column) for column in zip(headers, *body, strict=True)]
    numeric = [
        bool(rows) and all(isinstance(row[key], numbers.Number) for row in rows)
        for key, _ in columns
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
        {"name": name, "value": _cell(value), "unit": unit} for name, value, unit in quantities
    ]
    return format_table((("name", "quantity"), ("value", "value"), ("unit", "unit")), rows)


def _system_line(params):
    """One line naming the system used."""
    parts = [f"{key} = {value:g} {UNITS[key]}".rstrip() for key, value in params.as_dict().items()]
    return "system: " + ", ".join(parts)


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


# ---------------------------------------------------------------------------- entry point


def _one_line(exc):
    """The message of an exception on one line."""
    return " ".join(str(exc).split()) or type(exc).__name__


def _error(message, status):
    print(f"{PROG}: error: {message}", file=sys.stderr)
    return status


def main(argv=None):
    """Run ``bva`` with the arguments ``argv`` (default: ``sys.argv[1:]``).

    Parameters
    ----------
    argv : list of str, optional

    Returns
    -------
    int
        0 on success; 2 for bad input (one line ``bva: error: ...`` on stderr);
        1 when a computation fails.
    """
    try:
        args = build_parser().parse_args(argv)
        params = system_from_args(args)
        document, table = args.handler(args, params)
    except SystemExit as exc:  # --help
        return exc.code if isinstance(exc.code, int) else 0
    except (UsageError, ValueError, OSError, yaml.YAMLError) as exc:
        return _error(_one_line(exc), 2)
    except RuntimeError as exc:
        return _error(_one_line(exc), 1)
    if args.json:
        text = to_json({"command": args.command, "params": params.as_dict()} | document)
    else:
        text = f"{_system_line(params)}\n{table}"
    return _emit(text)


def _emit(text):
    """Print ``text`` on stdout; a reader that closed the pipe early (``| head``) is no error."""
    try:
        print(text, flush=True)
    except BrokenPipeError:
        # keep Python from complaining again when it flushes stdout at exit
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    return 0
