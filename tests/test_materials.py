"""Friction pairs and their sources (bva_lib.design.materials) against physics and the book."""

import re
from pathlib import Path

import pytest

from bva_lib.design.materials import FRICTION_PAIRS, FrictionPair

ROOT = Path(__file__).resolve().parent.parent


def test_every_source_is_an_entry_of_the_books_bibliography():
    bib = (ROOT / "book" / "references.bib").read_text(encoding="utf-8")
    keys = set(re.findall(r"^@\w+\{([^,\s]+),", bib, flags=re.MULTILINE))
    assert {pair.source for pair in FRICTION_PAIRS} <= keys


@pytest.mark.parametrize("pair", FRICTION_PAIRS, ids=lambda pair: pair.name)
def test_sliding_needs_no_more_friction_than_sticking(pair):
    # kinetic <= static for a dry contact; both positive and below the rubber's ~1
    assert isinstance(pair, FrictionPair)
    assert 0.0 < pair.mu_static <= 1.0
    if pair.mu_kinetic is not None:
        assert 0.0 < pair.mu_kinetic <= pair.mu_static


def test_each_pair_is_named_once_and_the_handbooks_steel_is_there():
    names = [pair.name for pair in FRICTION_PAIRS]
    assert len(names) == len(set(names))
    steel = next(pair for pair in FRICTION_PAIRS if pair.name == "steel on steel")
    # Serway & Beichner's table: steel on steel 0.74 static, 0.57 kinetic
    assert (steel.mu_static, steel.mu_kinetic) == (0.74, 0.57)
