"""Typical dry friction coefficients of common material pairs, with their sources.

Handbook values for clean, dry surfaces; real linings vary with finish,
contamination, moisture and wear, so a design keeps a margin below them.
The keys of ``source`` are entries of ``book/references.bib``.
"""

from dataclasses import dataclass

__all__ = ["FrictionPair", "FRICTION_PAIRS"]


@dataclass(frozen=True)
class FrictionPair:
    """A material pair and its friction coefficients.

    Attributes
    ----------
    name : str
        The pair, for example "steel on steel".
    mu_static : float
        Static (stick) coefficient, dimensionless.
    mu_kinetic : float or None
        Kinetic (slip) coefficient, dimensionless; None where the source gives none.
    source : str
        Citation key in ``book/references.bib``.
    note : str
        What the value is.
    """

    name: str
    mu_static: float
    mu_kinetic: float | None
    source: str
    note: str = ""


_SERWAY = "serway_beichner_2000"
_ACI = "aci_318_19"

FRICTION_PAIRS = [
    FrictionPair("Teflon on Teflon", 0.04, 0.04, _SERWAY),
    FrictionPair("metal on metal, lubricated", 0.15, 0.06, _SERWAY),
    FrictionPair("copper on steel", 0.53, 0.36, _SERWAY),
    FrictionPair("aluminium on steel", 0.61, 0.47, _SERWAY),
    FrictionPair("steel on steel", 0.74, 0.57, _SERWAY, "clean and dry"),
    FrictionPair("rubber on concrete", 1.0, 0.8, _SERWAY, "dry"),
    FrictionPair(
        "concrete on hardened concrete",
        0.6,
        None,
        _ACI,
        "shear-friction design value, surface not intentionally roughened",
    ),
    FrictionPair(
        "concrete on as-rolled structural steel",
        0.7,
        None,
        _ACI,
        "shear-friction design value",
    ),
]
"""Common pairs, weakest first, from Table 5.2 of Serway and Beichner (dry unless noted) and
the shear-friction coefficients of ACI 318-19, Table 22.9.4.2 (normalweight concrete)."""
