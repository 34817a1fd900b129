"""A reader's own structure: the system from a structure description, the absorber tuned for it.

A structure file (or the ``system`` parameter of a notebook) describes the carrier and
its load; the absorber is either given (``rbar`` and ``n_eta``) or tuned for that
structure by a stated method (``tuning``, default
:data:`~bva_lib.studies.structure.DEFAULT_TUNING`). The paper's values are the defaults
of the paper's book only: a structure file must give the structure itself (``omega0``,
``nu``, ``n_x`` and the force), and every value must lie in the range a real structure
and absorber can have (:data:`~bva_lib.studies.structure.STRUCTURE_RANGES`), so that
nonsense is refused with the allowed range before any notebook runs.
"""

import dataclasses
import math
from dataclasses import dataclass

from ..system import validation
from ..system.params import PAPER, read_params_file, system_from
from .optimal import METHOD_NAMES, METHODS, tune

__all__ = [
    "DEFAULT_TUNING",
    "STRUCTURE_KEYS",
    "STRUCTURE_RANGES",
    "Structure",
    "check_structure",
    "structure_from",
    "load_structure",
]

DEFAULT_TUNING = "minimax"
"""The tuning of a structure whose file gives no absorber, the exact H-infinity optimum of
the linear model with the damped carrier (:func:`bva_lib.tune`)."""

STRUCTURE_KEYS = ("omega0", "nu", "n_x")
"""What a structure file must give, besides the force (``f0`` or ``f0_g``)."""

STRUCTURE_RANGES = {
    "omega0": (0.05, 50.0, "rad/s", "omega0", "the carrier's natural frequency"),
    "nu": (0.001, 0.3, "", "nu", "the mass ratio m/M"),
    "damping_ratio": (1e-4, 0.2, "", "n_x/omega0", "the carrier's damping ratio"),
    "force_g": (1e-6, 0.3, "", "f0/g", "the force per carrier weight"),
    "tuning_ratio": (0.2, 5.0, "", "omega_abs/omega0", "the ball's frequency sqrt(g/(1.4 rbar)) "
                     "over the carrier's"),
    "absorber_damping": (0.0, 1.0, "", "n_eta/(1.4 omega_abs)", "the absorber's damping ratio"),
    "g": (9.7, 9.9, "m/s^2", "g", "the gravitational acceleration"),
}  # fmt: skip
"""The ranges a real structure with a ball absorber can have, by quantity:
(low, high, unit, symbol, description)."""


def check_structure(params):
    """``params`` if every value is one a real structure and ball absorber can have.

    Parameters
    ----------
    params : Params

    Returns
    -------
    Params

    Raises
    ------
    ValueError
        Naming the quantity, its value and the allowed range (for rbar, n_eta and n_x
        also in their own units for this structure).
    """
    p = params
    omega_abs = p.omega_abs
    values = {
        "omega0": p.omega0,
        "nu": p.nu,
        "damping_ratio": p.n_x / p.omega0,
        "force_g": p.f0 / p.g,
        "tuning_ratio": omega_abs / p.omega0,
        "absorber_damping": p.n_eta / (1.4 * omega_abs),
        "g": p.g,
    }
    for key, value in values.items():
        low, high, unit, symbol, description = STRUCTURE_RANGES[key]
        if low <= value <= high:
            continue
        unit = f" {unit}" if unit else ""
        extra = ""
        if key == "damping_ratio":
            extra = f", that is {low * p.omega0:.3g} <= n_x <= {high * p.omega0:.3g} 1/s"
        elif key == "tuning_ratio":
            r_high = p.g / (1.4 * (low * p.omega0) ** 2)
            r_low = p.g / (1.4 * (high * p.omega0) ** 2)
            extra = f", that is {r_low:.3g} m <= rbar <= {r_high:.3g} m for this omega0"
        elif key == "absorber_damping":
            extra = f", that is 0 <= n_eta <= {high * 1.4 * omega_abs:.3g} 1/s for this rbar"
        raise ValueError(
            f"{symbol} = {value:.4g}{unit} ({description}) is outside the range of a real "
            f"structure: need {low:g} <= {symbol} <= {high:g}{unit}{extra}"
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
        The method that tuned the absorber (one of :data:`bva_lib.studies.optimal.METHODS`),
        or None when ``rbar`` and ``n_eta`` were given (or are the paper's).
    message : str
        A sentence saying where the absorber setting comes from, for the book's text.
    """

    params: object
    tuning: str | None
    message: str


def structure_from(system=None, base=None):
    """The system a notebook or a structure file describes, its absorber tuned if asked.

    Parameters
    ----------
    system : dict, optional
        Values by key of :data:`~bva_lib.system.params.FILE_KEYS` and optionally
        ``tuning`` (a method of :func:`bva_lib.tune`). Missing keys come from ``base``;
        with ``tuning`` the absorber (``rbar``, ``n_eta``) is tuned by that method for the
        resulting structure and must not be given as well. Empty: the paper's system.
    base : Params, optional
        Where missing keys come from; default :data:`~bva_lib.system.params.PAPER`.

    Returns
    -------
    Structure

    Raises
    ------
    ValueError
        For an unknown key, an unknown method, both a tuning and an absorber, or a value
        outside :data:`~bva_lib.studies.structure.STRUCTURE_RANGES` (the message names
        it and the range).
    """
    values = dict(system or {})
    method = values.pop("tuning", None)
    if method is not None:
        validation.choice("tuning", method, METHODS)
        given = [key for key in ("rbar", "n_eta") if key in values]
        if given:
            raise ValueError(
                f"give the absorber ({', '.join(given)}) or a tuning method, not both: "
                f"tuning = {method!r} sets rbar and n_eta itself"
            )
    params = system_from(values, base)
    if method is None:
        check_structure(params)
        same = all(getattr(params, k) == getattr(PAPER, k) for k in ("rbar", "n_eta"))
        where = "the paper's" if same else "the given"
        message = (
            f"The absorber is {where} setting: R̄ = {params.rbar:.4g} m, "
            f"n_η = {params.n_eta:.4g} 1/s."
        )
        return Structure(params, None, message)
    start = _classical_start(params)
    check_structure(start)  # the structure itself, before tuning
    tuned = tune(start, method)
    params = dataclasses.replace(start, rbar=tuned.rbar, n_eta=tuned.n_eta)
    check_structure(params)
    message = (
        f"The absorber is tuned for this structure by the {METHOD_NAMES[method]} method: "
        f"R̄ = {params.rbar:.4g} m, n_η = {params.n_eta:.4g} 1/s."
    )
    return Structure(params, method, message)


def _classical_start(params):
    """The structure with Den Hartog's tuning of the equivalent TMD (a starting absorber)."""
    share = 1 + 2 * params.nu / 7
    mu = (5 * params.nu / 7) / share
    omega_a = params.omega0 / math.sqrt(share) / (1 + mu)
    zeta = math.sqrt(3 * mu / (8 * (1 + mu)))
    rbar = params.g / (1.4 * omega_a**2)
    return dataclasses.replace(params, rbar=rbar, n_eta=1.4 * zeta * omega_a)


def load_structure(path):
    """The structure of a YAML structure file, its absorber tuned unless given.

    The file must give ``omega0``, ``nu``, ``n_x`` and the force (``f0`` in m/s^2 or
    ``f0_g``); it may give ``g``, and either the absorber (``rbar`` and ``n_eta``, both)
    or ``tuning`` (a method of :func:`bva_lib.tune`; default
    :data:`~bva_lib.studies.structure.DEFAULT_TUNING`).

    Returns
    -------
    system : dict
        What the notebooks receive as their ``system`` parameter: every structure value
        of the file and either its absorber or ``tuning``.
    structure : Structure

    Raises
    ------
    ValueError
        Naming the file and the problem: a missing structure value, an unknown key,
        half an absorber, or a value no structure has.
    """
    values = read_params_file(path, extra_keys=("tuning",))
    missing = [key for key in STRUCTURE_KEYS if key not in values]
    if not any(key in values for key in ("f0", "f0_g")):
        missing.append("f0 or f0_g")
    if missing:
        raise ValueError(
            f"{path}: a structure file must give {', '.join(missing)} "
            "(the paper's values are not a default for another structure)"
        )
    absorber = [key for key in ("rbar", "n_eta") if key in values]
    if len(absorber) == 1:
        raise ValueError(
            f"{path}: give both rbar and n_eta, or neither (then the absorber is tuned by "
            f"'tuning', default {DEFAULT_TUNING})"
        )
    if not absorber:
        values.setdefault("tuning", DEFAULT_TUNING)
    full = {"g": PAPER.g} | values
    try:
        return full, structure_from(full)
    except ValueError as error:
        raise ValueError(f"{path}: {error}") from None
