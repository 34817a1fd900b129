"""A reader's own structure: the system from a structure description, the absorber tuned for it.

One rule for the absorber, wherever a structure comes in (the command line's options, a
structure file, a file with options on top, a notebook's ``system`` parameter, the
library): the absorber is the one tuned for the final structure by the method named
(``tuning``, default :data:`~bva_lib.design.structure.DEFAULT_TUNING`), unless both
``rbar`` and ``n_eta`` are given; then they are kept, and the result says how far the
response is from the tuned absorber's. The paper's absorber belongs to the paper's system,
which is what an empty description gives, and to nothing else: a structure must give all
of itself (frequency, mass ratio, damping and force, :mod:`bva_lib.system.inputs`), and
every value must lie in the range a real structure and absorber can have
(:data:`~bva_lib.system.params.RANGES`), so that nonsense is refused with the allowed
range before anything is computed.
"""

import dataclasses
import math
from dataclasses import dataclass

from ..linear.afc import linear_peaks
from ..linear.optimal import METHOD_NAMES, METHODS, tune
from ..system import inputs
from ..system.equivalent import ball_setting, carrier_share, effective_mass_ratio
from ..system.params import PAPER, RANGES, check_ranges

__all__ = [
    "DEFAULT_TUNING",
    "STRUCTURE_RANGES",
    "Structure",
    "check_structure",
    "structure_from",
    "system_from",
    "load_structure",
    "merge",
]

DEFAULT_TUNING = "minimax"
"""The tuning of a structure whose description gives no absorber, the exact H-infinity
optimum of the linear model with the damped carrier (:func:`bva_lib.tune`)."""

STRUCTURE_RANGES = RANGES
"""The ranges a real structure with a ball absorber can have (the same table as
:data:`bva_lib.system.params.RANGES`, which every :class:`~bva_lib.Params` is held to)."""


def check_structure(params):
    """``params`` if every value is one a real structure and ball absorber can have.

    Every :class:`~bva_lib.Params` is checked so when it is made; this checks again
    (:func:`~bva_lib.system.params.check_ranges`) and also asks for a ball.

    Raises
    ------
    ValueError
        Naming the quantity, its value and the allowed range.
    """
    check_ranges(params)
    if params.nu == 0:
        low, high = RANGES["nu"][:2]
        raise ValueError(
            f"nu = 0: a structure with a ball absorber needs {low:g} <= nu <= {high:g}"
        )
    dampers = (
        (params.n_x, "n_x (the carrier's damping)", "1/s"),
        (params.n_eta, "n_eta (the absorber's damping)", "1/s"),
    )
    for value, what, unit in dampers:
        if value == 0:
            raise ValueError(
                f"{what} = 0: a real structure and a real absorber are damped (the "
                f"undamped limits are for code, Params); give {what.split()[0]} > 0 {unit}"
            )
    return params


@dataclass(frozen=True)
class Structure:
    """A system resolved from a structure description, from :func:`structure_from`.

    Attributes
    ----------
    params : Params
        The system, absorber included.
    tuning : str or None
        The method that tuned the absorber (one of :data:`bva_lib.linear.optimal.METHODS`),
        or None when the absorber was given (or is the paper's).
    origin : str
        Where the absorber comes from: ``"paper"`` (the paper's system, section V),
        ``"tuned"`` (by ``tuning`` for this structure) or ``"given"`` (``rbar`` and
        ``n_eta`` as the user gave them).
    message : str
        A sentence saying where the absorber comes from (and, for a given one, how its
        linear peak compares with the tuned absorber's), for the book's text and the CLI.
    reference : TuningResult or None
        For a given absorber, the absorber the default method tunes for this structure,
        against which it is compared; None otherwise.
    peak : float
        The largest linear carrier amplitude with this absorber, m.
    """

    params: object
    tuning: str | None
    message: str
    origin: str = "paper"
    reference: object = None
    peak: float = math.nan


def _missing(values):
    """The structure's groups (:data:`~bva_lib.system.inputs.STRUCTURE_GROUPS`) not given."""
    return [
        " or ".join(inputs.GROUPS[group])
        for group in inputs.STRUCTURE_GROUPS
        if not any(key in values for key in inputs.GROUPS[group])
    ]


def _peak(params):
    peaks = linear_peaks(params)
    return max((p.amplitude for p in peaks), default=0.0)


def _absorber_text(params):
    return f"R̄ = {params.rbar:.4g} m, n_η = {params.n_eta:.4g} 1/s"


def structure_from(system=None, where=""):
    """The system a structure description gives, its absorber tuned unless given.

    Parameters
    ----------
    system : dict, optional
        Keys of :data:`~bva_lib.system.inputs.KEYS`: the structure (frequency, mass
        ratio, damping and force, each in one of its units), optionally ``g``, the
        carrier along y, and either the absorber (``rbar`` and ``n_eta``, both) or
        ``tuning`` (a method of :func:`bva_lib.tune`, default
        :data:`~bva_lib.design.structure.DEFAULT_TUNING`). Empty or None: the paper's
        system :data:`~bva_lib.PAPER`, its absorber included.
    where : str
        What to name in messages (a file's path).

    Returns
    -------
    Structure

    Raises
    ------
    ValueError
        For an unknown key, a missing part of the structure, half an absorber, both a
        tuning and an absorber, an unknown method, or a value outside the range of a real
        structure (the message names it and the range).
    """
    prefix = f"{where}: " if where else ""
    if not system:
        if system is not None and not isinstance(system, dict):
            raise ValueError(f"{prefix}a structure is a mapping of keys to values, got {system!r}")
        message = f"The absorber is the paper's (section V): {_absorber_text(PAPER)}."
        return Structure(PAPER, None, message, "paper", None, _peak(PAPER))
    values = inputs.check_keys(system, where, METHODS)
    if not set(values) - {"modal_mass_kg"}:  # a mass alone describes no structure
        return structure_from(None)
    missing = _missing(values)
    if missing:
        raise ValueError(
            f"{prefix}a structure must give {', '.join(missing)} (the paper's values are no "
            "default for another structure; give none of them for the paper's system)"
        )
    given = [key for key in inputs.ABSORBER_KEYS if key in values]
    method = values.pop("tuning", None)
    if method is not None and given:
        raise ValueError(
            f"{prefix}give the absorber ({', '.join(given)}) or a tuning method, not both: "
            f"tuning = {method!r} sets rbar and n_eta itself"
        )
    if len(given) == 1:
        raise ValueError(
            f"{prefix}give both rbar and n_eta, or neither (then the absorber is tuned by "
            f"'tuning', default {DEFAULT_TUNING})"
        )
    try:
        if given:
            return _given(values)
        return _tuned(values, method or DEFAULT_TUNING)
    except ValueError as error:
        raise ValueError(f"{prefix}{error}") from None


def _structure_params(values, absorber):
    """The :class:`~bva_lib.Params` of checked ``values`` with the ``absorber`` (rbar, n_eta)."""
    fields = inputs.params_fields(values)
    g = fields.get("g", PAPER.g)
    fields = {"g": g, "rbar": absorber[0], "n_eta": absorber[1]} | {
        key: value for key, value in fields.items() if key not in ("rbar", "n_eta")
    }
    fields["f0"] = inputs.force_field(values, g)
    return check_ranges(type(PAPER)(**fields))


def _classical_start(values):
    """The structure with Den Hartog's tuning of the equivalent TMD (a starting absorber)."""
    fields = inputs.params_fields(values)
    g = fields.get("g", PAPER.g)
    nu = fields["nu"]
    mu = effective_mass_ratio(nu)
    omega_a = fields["omega0"] / math.sqrt(carrier_share(nu)) / (1 + mu)
    zeta = math.sqrt(3 * mu / (8 * (1 + mu)))
    return _structure_params(values, ball_setting(omega_a, zeta, g))


def _tuned(values, method):
    start = _classical_start(values)
    check_structure(start)  # the structure itself, before tuning
    tuned = tune(start, method)
    params = dataclasses.replace(start, rbar=tuned.rbar, n_eta=tuned.n_eta)
    message = (
        f"The absorber is tuned for this structure by the {METHOD_NAMES[method]} method: "
        f"{_absorber_text(params)}."
    )
    return Structure(params, method, message, "tuned", None, tuned.peak)


def _given(values):
    params = _structure_params(values, (values["rbar"], values["n_eta"]))
    check_structure(params)
    reference = tune(params, DEFAULT_TUNING)
    peak = _peak(params)
    if reference.peak > 0:
        change = 100.0 * (peak / reference.peak - 1.0)
        comparison = (
            f"its largest linear amplitude, {peak:.4g} m, is {abs(change):.3g} % "
            f"{'above' if change >= 0 else 'below'} that of the absorber the "
            f"{METHOD_NAMES[DEFAULT_TUNING]} method tunes for this structure "
            f"(R̄ = {reference.rbar:.4g} m, n_η = {reference.n_eta:.4g} 1/s)"
        )
    else:
        comparison = "the structure is not forced, so no amplitude compares it with a tuned one"
    message = f"The absorber is as given: {_absorber_text(params)}; {comparison}."
    return Structure(params, None, message, "given", reference, peak)


def system_from(overrides=None, base=None):
    """The system ``base`` (default :data:`~bva_lib.PAPER`) with some values changed.

    A researcher's way to vary a system: the values named change ``base`` and everything
    else is kept, its absorber included (``system_from({"nu": 0.1})`` is the paper's
    system with a heavier ball and the paper's absorber). A structure of one's own is
    described by :func:`structure_from` instead, which tunes the absorber for it.

    Parameters
    ----------
    overrides : dict, optional
        Keys of :data:`~bva_lib.system.inputs.KEYS` but ``tuning`` (a damping ratio is
        taken relative to the resulting omega0, a force in g with the resulting g).
    base : Params, optional
        The system the overrides apply to; default :data:`~bva_lib.PAPER`.

    Returns
    -------
    Params

    Raises
    ------
    ValueError
        For an unknown key (a typo is never ignored), two keys of one quantity, or a
        resulting system outside the range of a real structure
        (:data:`~bva_lib.system.params.RANGES`); the message names the key.
    """
    base = PAPER if base is None else base
    values = inputs.check_keys(dict(overrides or {}), cross=False)
    if "force_n" in values and "modal_mass_kg" not in values:
        raise ValueError("force_n (N) needs modal_mass_kg (kg) to give F0/M")
    if "tuning" in values:
        raise ValueError(
            "system_from changes values of a system; a tuning method belongs to structure_from"
        )
    fields = inputs.params_fields(values)
    if "n_x" not in fields and any(k in values for k in ("damping_ratio", "log_decrement")):
        values_with_frequency = {"omega0": fields.get("omega0", base.omega0)} | values
        fields["n_x"] = inputs.params_fields(values_with_frequency)["n_x"]
    if "n_y" not in fields and any(k in values for k in ("damping_ratio_y", "log_decrement_y")):
        if base.omega0_y is None:
            raise ValueError("a damping ratio along y needs omega0_y (the carrier along y)")
        values_with_frequency = {"omega0_y": base.omega0_y} | values
        fields["n_y"] = inputs.params_fields(values_with_frequency)["n_y"]
    g = fields.get("g", base.g)
    force = inputs.force_field(values, g)
    if force is not None:
        fields["f0"] = force
    return check_ranges(dataclasses.replace(base, **fields))


def merge(file_values, options):
    """The values of a structure file with the command line's ``options`` on top.

    An option replaces the file's value of the same quantity, whatever its unit (a
    ``frequency_hz`` option replaces the file's ``omega0``); an absorber given by options
    replaces the file's ``tuning`` and a ``tuning`` option the file's absorber.

    Parameters
    ----------
    file_values, options : dict
        Keys of :data:`~bva_lib.system.inputs.KEYS`.

    Returns
    -------
    dict
    """
    merged = dict(file_values)
    for keys in inputs.GROUPS.values():
        if any(key in options for key in keys):
            for key in keys:
                merged.pop(key, None)
    if "tuning" in options:
        for key in inputs.ABSORBER_KEYS:
            merged.pop(key, None)
    if any(key in options for key in inputs.ABSORBER_KEYS):
        merged.pop("tuning", None)
    return merged | options


def load_structure(path, options=None, where=None):
    """The structure of a YAML structure file, its absorber tuned unless given.

    Parameters
    ----------
    path : str or path-like
        A YAML mapping of the keys of :data:`~bva_lib.system.inputs.KEYS`: the structure
        (frequency, mass ratio, damping and force), optionally ``g`` and the carrier along
        y, and either the absorber (``rbar`` and ``n_eta``, both) or ``tuning``.
    options : dict, optional
        Values on top of the file's (:func:`~bva_lib.design.structure.merge`), as the
        command line's options.
    where : str, optional
        What messages about the merged description name (default the file's path).

    Returns
    -------
    system : dict
        What the notebooks receive as their ``system`` parameter: the description with
        its numbers checked (the absorber tuned again from it gives the same system).
    structure : Structure

    Raises
    ------
    ValueError
        Naming the file and the problem: a duplicate, empty, unknown (with the nearest
        known key) or wrongly typed key, a missing part of the structure, half an
        absorber, or a value no structure has.
    """
    data = inputs.read_mapping(path)
    values = inputs.check_keys(data, str(path), METHODS, cross=False)
    values = merge(values, dict(options or {}))
    structure = structure_from(values, where=str(path) if where is None else where)
    return values, structure
