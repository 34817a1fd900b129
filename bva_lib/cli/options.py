"""The command line's options: the parser, the structure they describe, and their limits.

Every option is checked before anything runs (:func:`structure_from_args` through
:func:`bva_lib.design.structure.structure_from`, the work sizes against
``MAX_FREQUENCIES``, ``MAX_PERIODS`` and ``MAX_SAMPLES``); a bad one is a
:class:`UsageError` of one line.
"""

import argparse
import math
import re

from ..design.sizing import DENSITIES, DENSITY_UNIT
from ..design.structure import DEFAULT_TUNING, load_structure, structure_from
from ..linear.optimal import METHODS
from ..loads.earthquake import RECORDS
from ..loads.spectra import DavenportWind
from ..system import inputs, validation
from ..system.params import PAPER

__all__ = [
    "UsageError",
    "build_parser",
    "structure_from_args",
    "forcing",
    "duration",
    "check_load_cases",
    "tower_only",
    "negative_values",
]

PROG = "bva"


FREQUENCY_WINDOW = (0.1, 10.0)
"""Forcing frequencies the commands take, as multiples of the structure's omega0: the
model's resonances lie within 0.2 to 5 omega0 (the ranges of a real structure)."""


MAX_PERIODS = 20_000
"""The most forcing periods (or carrier periods, whichever are more) one simulation runs."""


MAX_SAMPLES = 2_000_000
"""The most output samples one simulation keeps."""


MAX_FREQUENCIES = 2001
"""The most frequencies one sweep takes."""


MASS_RANGE = (1.0, 1e11)
"""Modal masses the commands take, kg."""


class UsageError(Exception):
    """A command line argparse rejects (raised instead of argparse's exit)."""


class _Parser(argparse.ArgumentParser):
    """An argument parser that raises :class:`UsageError` instead of printing usage and exiting.

    :func:`main` then reports it on one line, like every other error.
    """

    def __init__(self, *args, **kwargs):
        super().__init__(*args, allow_abbrev=False, **kwargs)  # --rb is no --rbar

    def error(self, message):
        if message.startswith("unrecognized arguments:"):
            import difflib

            known = [s for action in self._all_actions() for s in action.option_strings]
            hints = []
            for token in message.split(":", 1)[1].split():
                option = token.split("=")[0]
                if option.startswith("--"):
                    close = difflib.get_close_matches(option, known, n=1, cutoff=0.6)
                    hints += [f"{option}: did you mean {close[0]}?"] if close else []
            if hints:
                message = f"{message} ({'; '.join(hints)})"
        raise UsageError(message)

    def _all_actions(self):
        actions = list(self._actions)
        for action in self._actions:
            for sub in getattr(action, "choices", None) or {}:
                parser = action.choices[sub] if isinstance(action.choices, dict) else None
                if isinstance(parser, argparse.ArgumentParser):
                    actions += parser._actions
        return actions


def _count(text):
    """An option's whole number, or its text when it is none (the checks then name the range)."""
    try:
        return int(text)
    except ValueError:
        return text


def _number(text):
    """An option's number, or its text when it is none (the checks then name the range)."""
    try:
        return float(text)
    except ValueError:
        return text


_PAPER_DEFAULTS = {
    "omega0": PAPER.omega0,
    "nu": PAPER.nu,
    "n_x": PAPER.n_x,
    "f0_g": PAPER.f0 / PAPER.g,
    "rbar": PAPER.rbar,
    "n_eta": PAPER.n_eta,
    "g": PAPER.g,
}


def _system_options():
    """The parent parser holding the structure's options shared by every subcommand.

    One option per key of :data:`bva_lib.system.inputs.KEYS` (``frequency_hz`` is
    ``--frequency-hz``), its help text from the key's unit and description.
    """
    common = _Parser(add_help=False)
    group = common.add_argument_group(
        "the structure (none given: the paper's system, its absorber included; any given: "
        "the whole structure, each quantity in one of its units, and the absorber tuned for "
        "it unless --rbar and --n-eta are both given)"
    )
    group.add_argument(
        "--params",
        metavar="FILE.yaml",
        help="YAML structure file as for `make book PARAMS=...` (the same keys as these "
        "options, with underscores); the options override it",
    )
    for key, (unit, description) in inputs.KEYS.items():
        if key == "tuning":
            continue
        paper = _PAPER_DEFAULTS.get(key)
        text = f"{description}{f', {unit}' if unit else ''}"
        text += f" (paper: {paper:g})" if paper is not None else ""
        names = [inputs.option_name(key)] + (["--mass"] if key == "modal_mass_kg" else [])
        group.add_argument(*names, dest=key, type=_number, metavar=key.upper(), help=text)
    group.add_argument(
        "--tuning",
        metavar="METHOD",
        help=f"how the absorber is tuned when --rbar and --n-eta are not given: "
        f"{', '.join(METHODS)} (default {DEFAULT_TUNING})",
    )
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


def _add_simulate(subparsers, common):
    parser = subparsers.add_parser(
        "simulate", parents=[common], help="integrate the nonlinear model from rest"
    )
    parser.add_argument("--omega", type=_number, required=True, help="forcing frequency, rad/s")
    parser.add_argument("--t-end", type=_number, help="end time, s")
    parser.add_argument(
        "--samples-per-period",
        type=_count,
        default=None,
        help="output samples per forcing period (2 to 1000, default 100)",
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
        type=_number,
        default=None,
        help="with --spatial: the start's angle out of the plane, rad (default 1e-3)",
    )


def _add_sweep(subparsers, common):
    parser = subparsers.add_parser(
        "sweep", parents=[common], help="nonlinear frequency response reached from rest"
    )
    parser.add_argument(
        "--omega-min", type=_number, help="lowest frequency, rad/s (default 0.8 omega0)"
    )
    parser.add_argument(
        "--omega-max", type=_number, help="highest frequency, rad/s (default 1.25 omega0)"
    )
    parser.add_argument(
        "--n",
        type=_count,
        default=46,
        help=f"number of frequencies (1 to {MAX_FREQUENCIES}, default 46)",
    )


def _add_design(subparsers, common):
    parser = subparsers.add_parser(
        "design", parents=[common], help="size the ball and cavity for a real carrier"
    )
    material = parser.add_mutually_exclusive_group()
    material.add_argument("--density", type=_number, help=f"ball density, {DENSITY_UNIT}")
    material.add_argument(
        "--material", choices=sorted(DENSITIES), help="ball material (default: steel)"
    )
    load = parser.add_argument_group("a load case (besides the harmonic force)")
    load.add_argument(
        "--wind-speed", type=_number, help="mean wind speed at 10 m, m/s (Davenport)"
    )
    load.add_argument("--drag-area", type=_number, help="drag area C_D A of the mode, m^2")
    load.add_argument(
        "--record",
        choices=RECORDS,
        help="an earthquake record of gmspy (default with --pga: Imperial_Valley)",
    )
    load.add_argument("--pga", type=_number, help="scale the record to this PGA, m/s^2")
    tower = parser.add_argument_group(
        "a tower's design basis (instead of the options above): every load case, the "
        "hardware from the governing one, checks with pass or fail; exit 0 when every "
        "check passes, 1 when one fails"
    )
    tower.add_argument("--tower", metavar="FILE.yaml", help="a tower file (examples/towers/)")
    tower.add_argument("--html", metavar="PAGE.html", help="also write a printable page")
    tower.add_argument(
        "--workers", type=_count, help="processes for the Monte Carlo (1 to 64; default 1)"
    )
    tower.add_argument(
        "--realisations",
        type=_count,
        help="Monte Carlo realisations per wind case (2 to 64, default 4)",
    )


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


def _given_options(args):
    """The structure's keys given as options, by key of :data:`bva_lib.system.inputs.KEYS`."""
    return {key: getattr(args, key) for key in inputs.KEYS if getattr(args, key) is not None}


def structure_from_args(args):
    """The :class:`~bva_lib.Structure` the options (and ``--params``) describe.

    The file's values with the options on top (:func:`bva_lib.design.structure.merge`: an
    option replaces the file's value of the same quantity, whatever its unit) are resolved
    by :func:`bva_lib.structure_from`: the absorber tuned for that final structure unless
    both ``rbar`` and ``n_eta`` are given. Without a file and without options, the paper's
    system. The modal mass is not part of the structure's dynamics and is read apart.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options; ``None`` means "not given".

    Returns
    -------
    structure : Structure
    modal_mass : float or None
        ``modal_mass_kg`` (option ``--modal-mass-kg`` or ``--mass``, or the file's), kg.

    Raises
    ------
    ValueError
        For an unreadable or invalid file or a value out of its range, naming it.
    """
    options = inputs.check_keys(
        _given_options(args), "", METHODS, spell=inputs.option_name, cross=args.params is None
    )
    if args.params is not None:
        where = f"{args.params} with the options" if options else None
        values, structure = load_structure(args.params, options, where=where)
    else:
        values, structure = options, structure_from(options)
    return structure, values.get("modal_mass_kg")


def forcing(name, value, params):
    """A forcing frequency inside ``FREQUENCY_WINDOW`` times the structure's omega0."""
    low, high = (factor * params.omega0 for factor in FREQUENCY_WINDOW)
    return validation.real(name, value, low=low, high=high, unit="rad/s")


def duration(t_end, omega, params):
    """``--t-end`` checked against ``MAX_PERIODS`` of the faster of forcing and carrier."""
    fastest = max(omega, params.omega0, params.omega_abs)
    high = MAX_PERIODS * 2 * math.pi / fastest
    return validation.real("--t-end", t_end, low=0.0, high=high, low_open=True, unit="s")


def check_load_cases(args, mass):
    """The load cases' options, every one checked before any computation."""
    wind = pga = None
    if args.wind_speed is not None or args.drag_area is not None:
        if args.wind_speed is None or args.drag_area is None:
            raise ValueError("--wind-speed and --drag-area go together (the wind load case)")
        speed = validation.real(
            "--wind-speed", args.wind_speed, low=0.0, high=80.0, low_open=True, unit="m/s"
        )
        area = validation.real(
            "--drag-area", args.drag_area, low=0.0, high=1e5, low_open=True, unit="m^2"
        )
        wind = DavenportWind(speed, area, mass)
    quake = args.record is not None or args.pga is not None
    if args.pga is not None:
        pga = validation.real("--pga", args.pga, low=0.0, high=30.0, low_open=True, unit="m/s^2")
    return wind, (args.record or "Imperial_Valley") if quake else None, pga


TOWER_OPTIONS = ("html", "workers", "realisations")


def tower_only(args):
    """The tower's options given without ``--tower``, which
    :func:`~bva_lib.cli.commands.run_tower` refuses."""
    return any(getattr(args, name, None) is not None for name in TOWER_OPTIONS)


_NEGATIVE = re.compile(r"^-(\d|\.\d)")


def negative_values(argv):
    """``--opt -1e-3`` as ``--opt=-1e-3``: argparse takes a value like ``-1e-3`` for an option."""
    out = []
    for token in argv:
        if out and _NEGATIVE.match(token) and out[-1].startswith("--") and "=" not in out[-1]:
            out[-1] = f"{out[-1]}={token}"
        else:
            out.append(token)
    return out
