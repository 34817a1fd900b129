"""The command-line tool ``bva``: tune, simulate, sweep and size a ball absorber.

Every subcommand takes the system's parameters as options (default: the paper's
system :data:`bva_lib.PAPER`) or from a structure file given by ``--params``, the same
file ``make book PARAMS=...`` reads (:func:`bva_lib.studies.structure.load_structure`:
the structure and its load, and the absorber or a ``tuning`` method); options on the
command line override the file. Results are printed as an aligned table, or
with ``--json`` as one JSON document (NaN and infinities become ``null``).

Examples
--------
::

    bva tune --method all
    bva simulate --omega 1.3 --t-end 200 --json
    bva simulate --omega 1.3 --steady --f0-g 0.05
    bva sweep --omega-min 1.0 --omega-max 1.6 --n 31
    bva design --mass 2e5 --material concrete --params building.yaml
    bva design --mass 2e5 --wind-speed 30 --drag-area 30
    bva design --mass 2e5 --record Kobe --pga 2.5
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

from ..studies.design import DENSITIES, DENSITY_UNIT, ELASTIC, AbsorberDesign, size_absorber
from ..studies.earthquake import RECORDS
from ..studies.load_case import earthquake_case, wind_case
from ..studies.loads import DavenportWind
from ..studies.optimal import METHODS, tune
from ..studies.response import frequency_response
from ..studies.spatial import simulate_spatial, steady_state_spatial
from ..studies.steady import simulate, steady_state
from ..studies.structure import DEFAULT_TUNING, load_structure
from ..system import validation
from ..system.params import FILE_KEYS, PAPER, field_info, system_from, units

__all__ = ["main", "build_parser", "system_from_args", "to_json", "UsageError"]

PROG = "bva"


class UsageError(Exception):
    """A command line argparse rejects (raised instead of argparse's exit)."""


class _Parser(argparse.ArgumentParser):
    """An argument parser that raises :class:`UsageError` instead of printing usage and exiting.

    :func:`main` then reports it on one line, like every other error.
    """

    def error(self, message):
        raise UsageError(message)


# ---------------------------------------------------------------------------- the parser


def _system_options():
    """The parent parser holding the system options shared by every subcommand.

    One option per field of :class:`~bva_lib.Params`, its help text from the field's
    description and unit; the force also as ``--f0-g``, a multiple of g.
    """
    common = _Parser(add_help=False)
    group = common.add_argument_group("system (default: the paper's system bva_lib.PAPER)")
    group.add_argument(
        "--params",
        metavar="FILE.yaml",
        help="YAML structure file as for `make book PARAMS=...`: omega0, nu, n_x and f0 or "
        "f0_g, optionally g, and rbar and n_eta or `tuning: METHOD` (default "
        f"{DEFAULT_TUNING}); the options below override it",
    )
    for name in units():
        info = field_info(name)
        unit = f", {info.unit}" if info.unit else ""
        default = getattr(PAPER, name)
        text = f"{info.description}{unit} ({'none' if default is None else f'{default:g}'})"
        option = "--" + name.replace("_", "-")
        container = group.add_mutually_exclusive_group() if name == "f0" else group
        container.add_argument(option, dest=name, type=float, help=text)
        if name == "f0":
            text = f"force per carrier mass in units of g ({PAPER.f0 / PAPER.g:g})"
            container.add_argument("--f0-g", dest="f0_g", type=float, help=text)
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
    parser.add_argument("--omega", type=float, required=True, help="forcing frequency, rad/s")
    parser.add_argument("--t-end", type=float, help="end time, s")
    parser.add_argument(
        "--samples-per-period",
        type=int,
        default=None,
        help="output samples per forcing period (>= 2, default 100)",
    )
    parser.add_argument(
        "--steady", action="store_true", help="find the steady state reached from rest instead"
    )
    parser.add_argument(
        "--spatial",
        action="store_true",
        help="the spatial model: the ball may leave its plane (with --steady: the motion it "
        "settles into)",
    )
    parser.add_argument(
        "--perturbation",
        type=float,
        default=None,
        help="with --spatial: the start's angle out of the plane, rad (default 1e-3)",
    )
    parser.set_defaults(handler=run_simulate)


def _add_sweep(subparsers, common):
    parser = subparsers.add_parser(
        "sweep", parents=[common], help="nonlinear frequency response reached from rest"
    )
    parser.add_argument(
        "--omega-min", type=float, help="lowest frequency, rad/s (default 0.8 omega0)"
    )
    parser.add_argument(
        "--omega-max", type=float, help="highest frequency, rad/s (default 1.25 omega0)"
    )
    parser.add_argument("--n", type=int, default=46, help="number of frequencies (default 46)")
    parser.set_defaults(handler=run_sweep)


def _add_design(subparsers, common):
    parser = subparsers.add_parser(
        "design", parents=[common], help="size the ball and cavity for a real carrier"
    )
    parser.add_argument(
        "--mass", type=float, required=True, help="modal mass M of the carrier, kg"
    )
    material = parser.add_mutually_exclusive_group()
    material.add_argument("--density", type=float, help=f"ball density, {DENSITY_UNIT}")
    material.add_argument(
        "--material", choices=sorted(DENSITIES), help="ball material (default: steel)"
    )
    load = parser.add_argument_group("a load case (besides the harmonic force)")
    load.add_argument("--wind-speed", type=float, help="mean wind speed at 10 m, m/s (Davenport)")
    load.add_argument("--drag-area", type=float, help="drag area C_D A of the mode, m^2")
    load.add_argument(
        "--record",
        choices=RECORDS,
        help="an earthquake record of gmspy (default with --pga: Imperial_Valley)",
    )
    load.add_argument("--pga", type=float, help="scale the record to this PGA, m/s^2")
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


def system_from_args(args):
    """The :class:`~bva_lib.Params` given by the paper's defaults, ``--params`` and the options.

    The file is read by :func:`~bva_lib.studies.structure.load_structure` (it must give
    the structure and its load; an absorber it does not give is tuned by its ``tuning``
    method), and the options given change that system by
    :func:`~bva_lib.system.params.system_from`. A force is converted from a multiple of g
    with the g of its own layer, so ``--g`` alone changes g and keeps f0 in m/s^2.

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
    base = load_structure(args.params)[1].params if args.params is not None else PAPER
    options = {key: getattr(args, key) for key in FILE_KEYS if getattr(args, key) is not None}
    return system_from(options, base)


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
    validation.real("--t-end", args.t_end, low=0.0, low_open=True, unit="s")
    options = {}
    if args.samples_per_period is not None:
        options["samples_per_period"] = validation.count(
            "--samples-per-period", args.samples_per_period, minimum=2
        )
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


def _run_spatial(args, params):
    """``bva simulate --spatial``: the spatial model from rest, pushed out of its plane."""
    push = 1e-3 if args.perturbation is None else args.perturbation
    push = validation.real("--perturbation", push, unit="rad")
    if args.samples_per_period is not None:
        raise ValueError("--samples-per-period does not apply with --spatial")
    if args.steady:
        if args.t_end is not None:
            raise ValueError("--t-end does not apply with --steady")
        state = steady_state_spatial(params, args.omega, perturbation=push)
        return [
            ("omega", args.omega, "rad/s"),
            ("status", state.status, ""),
            ("message", state.message, ""),
            ("x_amplitude", state.x_amplitude, "m"),
            ("y_amplitude", state.y_amplitude, "m"),
            ("eta_amplitude", state.eta_amplitude, "rad"),
            ("psi_amplitude", state.psi_amplitude, "rad"),
            ("polar_amplitude", state.polar_amplitude, "rad"),
            ("mu_max", state.mu_max, ""),
            ("normal_min", state.normal_min, "m g"),
            ("periods", state.periods, ""),
        ]
    t_end = 100 * 2 * math.pi / args.omega if args.t_end is None else args.t_end
    run = simulate_spatial(params, args.omega, t_end, perturbation=push)
    inside = run.y
    return [
        ("omega", args.omega, "rad/s"),
        ("status", run.status, ""),
        ("message", run.message, ""),
        ("t_end", float(run.t[-1]), "s"),
        ("x_max", float(np.max(np.abs(inside[0]))), "m"),
        ("psi_max", float(np.max(np.abs(inside[3]))), "rad"),
    ]


def run_simulate(args, params):
    """``bva simulate``: a trajectory from rest, or with ``--steady`` the steady state.

    Returns
    -------
    (dict, str)
        The quantities by name and their table.
    """
    validation.real("--omega", args.omega, low=0.0, low_open=True, unit="rad/s")
    if args.perturbation is not None and not args.spatial:
        raise ValueError("--perturbation applies with --spatial only")
    if args.spatial:
        quantities = _run_spatial(args, params)
    elif args.steady:
        quantities = _run_steady(args, params)
    else:
        quantities = _run_trajectory(args, params)
    return {name: value for name, value, _ in quantities}, format_quantities(quantities)


SWEEP_COLUMNS = (
    ("omega", "omega (rad/s)"),
    ("x_amplitude", "x_amplitude (m)"),
    ("eta_amplitude", "eta_amplitude (rad)"),
    ("mu_max", "mu_max"),
    ("normal_min", "normal_min (m g)"),
    ("stable", "stable"),
    ("out_of_plane_multiplier", "out-of-plane multiplier"),
    ("planar_stable", "stays planar"),
    ("valid", "valid"),
)


def run_sweep(args, params):
    """``bva sweep``: the nonlinear frequency response over a band.

    Returns
    -------
    (dict, str)
        The columns as arrays by name and the table, one row per frequency.
    """
    n = validation.count("--n", args.n, minimum=1)
    low = args.omega_min if args.omega_min is not None else 0.8 * params.omega0
    high = args.omega_max if args.omega_max is not None else 1.25 * params.omega0
    low = validation.real("--omega-min", low, low=0.0, low_open=True, unit="rad/s")
    high = validation.real("--omega-max", high, low=0.0, low_open=True, unit="rad/s")
    if n > 1:
        validation.band("(--omega-min, --omega-max)", (low, high))
    response = frequency_response(params, np.linspace(low, high, n))
    columns = {key: getattr(response, key) for key, _ in SWEEP_COLUMNS}
    rows = [dict(zip(columns, row, strict=True)) for row in zip(*columns.values(), strict=True)]
    return columns, format_table(SWEEP_COLUMNS, rows)


def run_design(args, params):
    """``bva design``: the ball and cavity sized for a carrier of modal mass ``--mass``.

    Returns
    -------
    (dict, str)
        The material, density, the :class:`~bva_lib.studies.design.AbsorberDesign` fields and
        their ``units``, and the table.
    """
    mass = validation.real("--mass", args.mass, low=0.0, low_open=True, unit="kg")
    if args.density is not None:
        material = "custom"
        density = validation.real(
            "--density", args.density, low=0.0, low_open=True, unit=DENSITY_UNIT
        )
    else:
        material = args.material or "steel"
        density = DENSITIES[material]
    elastic = ELASTIC.get(material, ELASTIC["steel"])  # a custom density: a steel-like ball
    cases = _load_cases(args, params, mass)
    design = dataclasses.asdict(size_absorber(params, mass, density=density, ball=elastic))
    design_units = {"density": DENSITY_UNIT} | units(AbsorberDesign)
    quantities = [("material", material, ""), ("density", density, DENSITY_UNIT)]
    quantities += [(name, value, design_units[name]) for name, value in design.items()]
    document = {name: value for name, value, _ in quantities}
    document["units"] = design_units
    for key, case in cases.items():
        rows = _case_quantities(case)
        quantities += [(f"{key}: {name}", value, unit) for name, value, unit in rows]
        document[key] = {name: value for name, value, _ in rows}
    return document, format_quantities(quantities)


def _load_cases(args, params, mass):
    """The load cases the options ask for, every option checked before any computation."""
    wind = pga = None
    if args.wind_speed is not None or args.drag_area is not None:
        if args.wind_speed is None or args.drag_area is None:
            raise ValueError("--wind-speed and --drag-area go together (the wind load case)")
        speed = validation.real("--wind-speed", args.wind_speed, low=0.0, low_open=True,
                                unit="m/s")  # fmt: skip
        area = validation.real("--drag-area", args.drag_area, low=0.0, low_open=True,
                               unit="m^2")  # fmt: skip
        wind = DavenportWind(speed, area, mass)
    quake = args.record is not None or args.pga is not None
    if args.pga is not None:
        pga = validation.real("--pga", args.pga, low=0.0, low_open=True, unit="m/s^2")
    cases = {}
    if wind is not None:
        cases["wind"] = wind_case(params, wind)
    if quake:
        cases["earthquake"] = earthquake_case(params, args.record or "Imperial_Valley", pga)
    return cases


def _case_quantities(case):
    """(name, value, unit) of a :class:`~bva_lib.studies.load_case.LoadCase`."""
    s = case.statistic
    return [
        ("load", case.load, ""),
        (f"{s} x with the ball", case.x, "m"),
        (f"{s} x without", case.x_bare, "m"),
        (f"{s} acceleration with the ball", case.acceleration, "m/s^2"),
        (f"{s} acceleration without", case.acceleration_bare, "m/s^2"),
        ("ball's largest angle", case.eta_max, "rad"),
        ("friction rolling needs", case.mu_max, ""),
        ("ball inside the model", case.in_domain, ""),
        ("outcome", case.message, ""),
    ]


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
    unit = units()
    parts = [f"{key} = {value:g} {unit[key]}".rstrip() for key, value in params.as_dict().items()
             if value is not None and not (key == "n_y" and params.omega0_y is None)]  # fmt: skip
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
