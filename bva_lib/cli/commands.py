"""The command-line tool ``bva``: tune, simulate, sweep and size a ball absorber.

Every subcommand takes the structure as options or from a structure file given by
``--params`` (the file ``make book PARAMS=...`` reads, with the same keys,
:mod:`bva_lib.system.inputs`), options overriding the file's values of the same quantity
whatever their unit. The absorber follows one rule (:func:`bva_lib.structure_from`): it
is tuned for the final structure by ``--tuning`` (default minimax) unless both
``--rbar`` and ``--n-eta`` are given, and every output says where it came from. With no
structure at all, the commands study the paper's system, its absorber included.

Every input is checked before anything is computed, against the ranges of a real
structure and against sizes of work a command can finish; a bad one ends with exit status
2 and one line ``bva: error: ...`` naming it and its allowed range. Results are printed as
an aligned table with units, or with ``--json`` as one JSON document whose blocks carry a
``units`` table (NaN and infinities become ``null``).

Examples
--------
::

    bva tune --method all
    bva simulate --omega 1.3 --t-end 200 --json
    bva sweep --omega-min 1.0 --omega-max 1.6 --n 31
    bva design --frequency-hz 0.18 --nu 0.02 --damping-ratio 0.008 --f0-g 0.002 --mass 5e5
    bva design --params building.yaml --nu 0.03 --material concrete
    bva design --mass 2e5 --wind-speed 30 --drag-area 30
    bva design --mass 2e5 --record Kobe --pga 2.5
"""

import dataclasses
import math
import os
import sys

import numpy as np

from ..design.sizing import DENSITIES, DENSITY_UNIT, ELASTIC, AbsorberDesign, size_absorber
from ..linear.optimal import METHODS, tune
from ..loads.load_case import earthquake_case, wind_case
from ..rolling.response import frequency_response
from ..rolling.steady import simulate, steady_state
from ..spatial.spatial_motion import simulate_spatial, steady_state_spatial
from ..system import inputs, validation
from ..system.params import units
from .options import (
    MASS_RANGE,
    MAX_FREQUENCIES,
    MAX_SAMPLES,
    PROG,
    TOWER_OPTIONS,
    UsageError,
    build_parser,
    check_load_cases,
    duration,
    forcing,
    negative_values,
    structure_from_args,
    tower_only,
)
from .output import (
    DIMENSIONLESS,
    FRICTION,
    WEIGHTS,
    case_quantities,
    design_units,
    finite_max,
    finite_min,
    format_quantities,
    format_table,
    quantities_document,
    system_document,
    system_lines,
    to_json,
    tower_table,
)

__all__ = ["main", "COMMANDS", "run_tune", "run_simulate", "run_sweep", "run_design", "run_tower"]


# ---------------------------------------------------------------------------- the parser


# ---------------------------------------------------------------------------- the system


# ---------------------------------------------------------------------------- checks of work


# ---------------------------------------------------------------------------- subcommands


TUNE_COLUMNS = (
    ("method", "method", ""),
    ("rbar", "rbar", "m"),
    ("n_eta", "n_eta", "1/s"),
    ("peak", "largest linear amplitude", "m"),
    ("mean_square", "mean square per white-noise intensity", "s^3"),
)


def run_tune(args, structure, mass):
    """``bva tune``: the absorber setting by one method or all of them.

    Returns
    -------
    (dict, str)
        The JSON content ``{"results": [...], "units": {...}}`` and the table.
    """
    methods = METHODS if args.method == "all" else (args.method,)
    results = [tune(structure.params, method) for method in methods]
    rows = [{key: getattr(result, key) for key, _, _ in TUNE_COLUMNS} for result in results]
    column_units = {key: unit for key, _, unit in TUNE_COLUMNS if unit}
    return {"results": rows, "units": column_units}, format_table(TUNE_COLUMNS, rows)


def _run_trajectory(args, params, omega):
    """``bva simulate``: one trajectory from rest up to ``--t-end``."""
    if args.t_end is None:
        raise ValueError("simulate needs --t-end T (or --steady)")
    t_end = duration(args.t_end, omega, params)
    options = {}
    per_period = 100
    if args.samples_per_period is not None:
        per_period = validation.count(
            "--samples-per-period", args.samples_per_period, minimum=2, maximum=1000
        )
        options["samples_per_period"] = per_period
    samples = t_end * omega / (2 * math.pi) * per_period
    if samples > MAX_SAMPLES:
        raise ValueError(
            f"--t-end {t_end:g} s with {per_period} samples per period keeps {samples:.3g} "
            f"samples: need at most {MAX_SAMPLES:g} (a shorter --t-end or fewer "
            "--samples-per-period)"
        )
    _announce_compilation()
    run = simulate(params, omega, t_end, **options)
    return [
        ("omega", omega, "rad/s"),
        ("t_end", t_end, "s"),
        ("status", run.status, ""),
        ("message", run.message, ""),
        ("t_event", run.t_event, "s"),
        ("x_max", finite_max(np.abs(run.x)), "m"),
        ("eta_max", finite_max(np.abs(run.eta)), "rad"),
        ("mu_max", finite_max(run.mu), FRICTION),
        ("normal_min", finite_min(run.normal), WEIGHTS),
    ]


def _run_steady(args, params, omega):
    """``bva simulate --steady``: the periodic steady state reached from rest."""
    for option, value in (
        ("--t-end", args.t_end),
        ("--samples-per-period", args.samples_per_period),
    ):
        if value is not None:
            raise ValueError(f"{option} does not apply with --steady")
    _announce_compilation()
    state = steady_state(params, omega)
    return [
        ("omega", omega, "rad/s"),
        ("message", state.message, ""),
        ("x_amplitude", state.x_amplitude, "m"),
        ("eta_amplitude", state.eta_amplitude, "rad"),
        ("mu_max", state.mu_max, FRICTION),
        ("normal_min", state.normal_min, WEIGHTS),
        ("detached", state.detached, ""),
        ("equator", state.equator, ""),
        ("converged", state.converged, ""),
        ("periods", state.periods, "forcing periods"),
        ("t_event", state.t_event, "s"),
    ]


def _run_spatial(args, params, omega):
    """``bva simulate --spatial``: the spatial model from rest, pushed out of its plane."""
    push = 1e-3 if args.perturbation is None else args.perturbation
    push = validation.real("--perturbation", push, low=-0.5, high=0.5, unit="rad")
    if args.samples_per_period is not None:
        raise ValueError("--samples-per-period does not apply with --spatial")
    if args.steady:
        if args.t_end is not None:
            raise ValueError("--t-end does not apply with --steady")
        _announce_compilation()
        state = steady_state_spatial(params, omega, perturbation=push)
        return [
            ("omega", omega, "rad/s"),
            ("status", state.status, ""),
            ("message", state.message, ""),
            ("x_amplitude", state.x_amplitude, "m"),
            ("y_amplitude", state.y_amplitude, "m"),
            ("eta_amplitude", state.eta_amplitude, "rad"),
            ("psi_amplitude", state.psi_amplitude, "rad"),
            ("polar_amplitude", state.polar_amplitude, "rad"),
            ("mu_max", state.mu_max, FRICTION),
            ("normal_min", state.normal_min, WEIGHTS),
            ("periods", state.periods, "forcing periods"),
        ]
    t_end = 100 * 2 * math.pi / omega if args.t_end is None else args.t_end
    t_end = duration(t_end, omega, params)
    _announce_compilation()
    run = simulate_spatial(params, omega, t_end, perturbation=push)
    inside = run.y
    return [
        ("omega", omega, "rad/s"),
        ("status", run.status, ""),
        ("message", run.message, ""),
        ("t_end", float(run.t[-1]), "s"),
        ("x_max", float(np.max(np.abs(inside[0]))), "m"),
        ("psi_max", float(np.max(np.abs(inside[3]))), "rad"),
    ]


def run_simulate(args, structure, mass):
    """``bva simulate``: a trajectory from rest, or with ``--steady`` the steady state.

    Returns
    -------
    (dict, str)
        The quantities by name with their ``units``, and their table.
    """
    params = structure.params
    omega = forcing("--omega", args.omega, params)
    if args.perturbation is not None and not args.spatial:
        raise ValueError("--perturbation applies with --spatial only")
    if args.spatial:
        quantities = _run_spatial(args, params, omega)
    elif args.steady:
        quantities = _run_steady(args, params, omega)
    else:
        quantities = _run_trajectory(args, params, omega)
    return quantities_document(quantities), format_quantities(quantities)


SWEEP_COLUMNS = (
    ("omega", "omega", "rad/s"),
    ("x_amplitude", "x_amplitude", "m"),
    ("eta_amplitude", "eta_amplitude", "rad"),
    ("mu_max", "mu_max", FRICTION),
    ("normal_min", "normal_min", WEIGHTS),
    ("stable", "stable", ""),
    ("out_of_plane_multiplier", "out-of-plane multiplier", DIMENSIONLESS),
    ("planar_stable", "stays planar", ""),
    ("valid", "valid", ""),
)


def run_sweep(args, structure, mass):
    """``bva sweep``: the nonlinear frequency response over a band.

    Returns
    -------
    (dict, str)
        The columns as arrays by name with their ``units``, and the table, one row per
        frequency.
    """
    params = structure.params
    n = validation.count("--n", args.n, minimum=1, maximum=MAX_FREQUENCIES)
    low = args.omega_min if args.omega_min is not None else 0.8 * params.omega0
    high = args.omega_max if args.omega_max is not None else 1.25 * params.omega0
    low = forcing("--omega-min", low, params)
    high = forcing("--omega-max", high, params)
    if n > 1:
        validation.band("(--omega-min, --omega-max)", (low, high))
    _announce_compilation()
    response = frequency_response(params, np.linspace(low, high, n))
    columns = {key: getattr(response, key) for key, _, _ in SWEEP_COLUMNS}
    rows = [dict(zip(columns, row, strict=True)) for row in zip(*columns.values(), strict=True)]
    column_units = {key: unit for key, _, unit in SWEEP_COLUMNS if unit}
    return columns | {"units": column_units}, format_table(SWEEP_COLUMNS, rows)


def run_design(args, structure, mass):
    """``bva design``: the ball and cavity sized for a carrier of modal mass ``--mass``.

    Returns
    -------
    (dict, str)
        The material, density, the :class:`~bva_lib.design.sizing.AbsorberDesign` fields and
        their ``units``, and the table.
    """
    if mass is None:
        raise ValueError(
            "design needs the carrier's modal mass: --mass KG (or --modal-mass-kg, or "
            "modal_mass_kg in the file)"
        )
    mass = validation.real("--mass", mass, low=MASS_RANGE[0], high=MASS_RANGE[1], unit="kg")
    params = structure.params
    if args.density is not None:
        material = "custom"
        density = validation.real(
            "--density", args.density, low=500.0, high=25_000.0, unit=DENSITY_UNIT
        )
    else:
        material = args.material or "steel"
        density = DENSITIES[material]
    elastic = ELASTIC.get(material, ELASTIC["steel"])  # a custom density: a steel-like ball
    checked = check_load_cases(args, mass)
    _announce_compilation()
    design = dataclasses.asdict(size_absorber(params, mass, density=density, ball=elastic))
    field_units = units(AbsorberDesign)
    quantities = [("material", material, ""), ("density", density, DENSITY_UNIT)]
    quantities += [(n, v, design_units(n, field_units[n])) for n, v in design.items()]
    document = quantities_document(quantities)
    for key, case in _load_cases(params, checked).items():
        rows = case_quantities(case)
        quantities += [(f"{key}: {name}", value, unit) for name, value, unit in rows]
        document[key] = quantities_document(rows)
    return document, format_quantities(quantities)


def _load_cases(params, checked):
    wind, record, pga = checked
    cases = {}
    if wind is not None:
        cases["wind"] = wind_case(params, wind)
    if record is not None:
        cases["earthquake"] = earthquake_case(params, record, pga)
    return cases


# ---------------------------------------------------------------------------- output


# ---------------------------------------------------------------------------- entry point


def _one_line(exc):
    """The message of an exception on one line."""
    return " ".join(str(exc).split()) or type(exc).__name__


def _error(message, status):
    print(f"{PROG}: error: {message}", file=sys.stderr)
    return status


def _announce_compilation():
    """Say on stderr, at once, when the compiled kernels are not yet in Numba's cache."""
    from ..compiled import ball_balance, dop853
    from ..compiled.numba_cache import is_cached

    if not is_cached(dop853.CACHED + ball_balance.CACHED):
        print(
            f"{PROG}: compiling the model's kernels into Numba's cache, once (about one to "
            "three minutes on two cores; later runs start within seconds)",
            file=sys.stderr,
            flush=True,
        )


def run_tower(args):
    """``bva design --tower FILE``: the design basis; exit 0 when every check passes, else 1."""
    from concurrent.futures import ProcessPoolExecutor

    from ..book.report import design_basis_html
    from ..design.design_basis import design_tower
    from ..design.tower_file import read_tower

    if args.tower is None:
        given = [f"--{name}" for name in TOWER_OPTIONS if getattr(args, name) is not None]
        verb = "belongs" if len(given) == 1 else "belong"
        raise ValueError(f"{', '.join(given)} {verb} to --tower FILE (a tower's design basis)")
    others = [inputs.option_name(key) for key in inputs.KEYS if getattr(args, key) is not None]
    others += [
        f"--{name.replace('_', '-')}"
        for name in ("params", "density", "material", "wind_speed", "drag_area", "record", "pga")
        if getattr(args, name) is not None
    ]
    if others:
        raise ValueError(
            f"--tower FILE describes the whole tower; {', '.join(others)} cannot be given with "
            "it (write them in the file)"
        )
    spec = read_tower(args.tower)
    workers = 1 if args.workers is None else validation.count("--workers", args.workers, 1, 64)
    count = (
        4
        if args.realisations is None
        else validation.count("--realisations", args.realisations, 2, 64)
    )
    if args.html is not None:
        _writable(args.html)
    _announce_compilation()
    terminal = sys.stderr.isatty()

    def report(text):
        if terminal:
            print(f"{PROG}: {text} ...", file=sys.stderr, flush=True)

    if workers > 1:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            basis = design_tower(spec, realisations=count, executor=pool, report=report)
    else:
        basis = design_tower(spec, realisations=count, report=report)
    if args.html is not None:
        with open(args.tower, encoding="utf-8") as stream:
            source_text = stream.read()
        with open(args.html, "w", encoding="utf-8") as stream:
            stream.write(design_basis_html(basis, source_text))
    if args.json:
        text = to_json({"command": "design"} | basis.as_dict())
    else:
        text = tower_table(basis)
    _emit(text)
    return 0 if basis.passed else 1


def _writable(path):
    """Refuse at once a page that cannot be written (before a minute of work)."""
    import os.path

    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise ValueError(f"--html {path}: the folder {folder} does not exist")
    if os.path.isdir(path):
        raise ValueError(f"--html {path} is a folder; give a file name")


COMMANDS = {"tune": run_tune, "simulate": run_simulate, "sweep": run_sweep, "design": run_design}
"""The function that runs each subcommand, by its name."""


def main(argv=None):
    """Run ``bva`` with the arguments ``argv`` (default: ``sys.argv[1:]``).

    Parameters
    ----------
    argv : list of str, optional

    Returns
    -------
    int
        0 on success; 2 for bad input (one line ``bva: error: ...`` on stderr, before
        anything is computed); 1 when a computation fails; 130 when interrupted (Ctrl-C).
    """
    try:
        args = build_parser().parse_args(negative_values(sys.argv[1:] if argv is None else argv))
        if getattr(args, "tower", None) is not None or tower_only(args):
            return run_tower(args)
        structure, mass = structure_from_args(args)
        document, table = COMMANDS[args.command](args, structure, mass)
    except SystemExit as exc:  # --help
        return exc.code if isinstance(exc.code, int) else 0
    except (UsageError, ValueError, OSError) as exc:
        return _error(_one_line(exc), 2)
    except RuntimeError as exc:
        return _error(_one_line(exc), 1)
    except KeyboardInterrupt:
        return _error("interrupted", 130)
    except MemoryError:
        return _error("out of memory: ask for less work (fewer frequencies, a shorter run)", 1)
    if args.json:
        text = to_json({"command": args.command} | system_document(structure) | document)
    else:
        text = f"{system_lines(structure)}\n{table}"
    return _emit(text)


def _emit(text):
    """Print ``text`` on stdout; a reader that closed the pipe early (``| head``) is no error."""
    try:
        print(text, flush=True)
    except BrokenPipeError:
        # keep Python from complaining again when it flushes stdout at exit
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    return 0
