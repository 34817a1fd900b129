"""A reader's structure: a structure file in, the absorber tuned for it, nonsense refused."""

import dataclasses

import pytest
from conftest import ROOT

import bva_lib
from bva_lib.studies.structure import (
    DEFAULT_TUNING,
    STRUCTURE_RANGES,
    check_structure,
    load_structure,
    structure_from,
)

ROOT_EXAMPLES = ROOT / "examples"
TOWER = {"omega0": 0.85, "nu": 0.03, "n_x": 0.012, "f0_g": 0.012}


def write(tmp_path, text):
    path = tmp_path / "tower.yaml"
    path.write_text(text)
    return path


def test_the_paper_s_book_keeps_the_paper_s_system():
    structure = structure_from({})
    assert structure.params == bva_lib.PAPER and structure.tuning is None
    assert "paper's setting" in structure.message


def test_a_structure_file_gets_its_absorber_tuned_by_the_default_method(tmp_path):
    path = write(tmp_path, "".join(f"{k}: {v}\n" for k, v in TOWER.items()))
    system, structure = load_structure(path)
    assert system["tuning"] == DEFAULT_TUNING == structure.tuning
    assert "rbar" not in system and "n_eta" not in system
    # the same tuning as bva_lib.tune on the structure, whatever the starting absorber
    bare = bva_lib.system_from(TOWER)
    expected = bva_lib.tune(bare, DEFAULT_TUNING)
    assert structure.params.rbar == pytest.approx(expected.rbar, rel=1e-4)
    assert structure.params.n_eta == pytest.approx(expected.n_eta, rel=1e-3)
    # not the paper's absorber: the tall tower needs a ball of about 10 m
    assert 9.0 < structure.params.rbar < 11.5
    assert f"{structure.params.rbar:.4g} m" in structure.message and "minimax" in structure.message
    # the notebooks rebuild the same system from what they receive
    assert structure_from(system).params == structure.params


def test_a_given_absorber_is_kept_and_another_method_can_be_asked(tmp_path):
    text = "".join(f"{k}: {v}\n" for k, v in TOWER.items())
    system, structure = load_structure(write(tmp_path, text + "rbar: 9.9\nn_eta: 0.09\n"))
    assert structure.params.rbar == 9.9 and structure.params.n_eta == 0.09
    assert structure.tuning is None and "given setting" in structure.message
    _, den_hartog = load_structure(write(tmp_path, text + "tuning: den_hartog\n"))
    expected = bva_lib.tune(bva_lib.system_from(TOWER), "den_hartog")
    assert den_hartog.params.rbar == pytest.approx(expected.rbar, rel=1e-12)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("omega0: 0.85\nnu: 0.03\nf0_g: 0.01\n", "must give n_x"),
        ("omega0: 0.85\nnu: 0.03\nn_x: 0.01\n", "must give f0 or f0_g"),
        ("omega0: 0.85\nnu: 0.03\nn_x: 0.01\nf0_g: 0.01\nn_eta: 0.1\n", "give both rbar"),
        ("omega0: 0.85\nnu: 0.03\nn_x: 0.01\nf0_g: 0.01\nrbar: 9\nn_eta: 0.1\ntuning: h2\n",
         "not both"),
        ("omega0: 0.85\nnu: 0.03\nn_x: 0.01\nf0_g: 0.01\ntuning: best\n", "tuning must be one"),
    ],
)  # fmt: skip
def test_incomplete_or_contradictory_files_are_refused(tmp_path, text, message):
    with pytest.raises(ValueError, match=message):
        load_structure(write(tmp_path, text))


@pytest.mark.parametrize(
    ("change", "named"),
    [
        ({"omega0": 1e9}, "omega0"),
        ({"omega0": 0.01}, "omega0"),
        ({"nu": 0.5}, "nu"),
        ({"n_x": 0.5}, "n_x/omega0"),
        ({"f0": 0.5 * 9.81}, "f0/g"),
        ({"rbar": 1e-4}, "omega_abs/omega0"),
        ({"rbar": 500.0}, "omega_abs/omega0"),
        ({"n_eta": 5.0}, "n_eta/(1.4 omega_abs)"),
        ({"g": 1.6}, "g"),
    ],
)
def test_values_no_structure_has_are_refused_with_the_range(change, named):
    params = dataclasses.replace(bva_lib.PAPER, **change)
    with pytest.raises(ValueError, match="range of a real structure") as error:
        check_structure(params)
    assert f"{named} = " in str(error.value) and "need" in str(error.value)


def test_the_range_of_rbar_is_given_in_metres_for_this_structure():
    with pytest.raises(ValueError, match=r"m <= rbar <= .* m for this omega0"):
        structure_from({"rbar": 1e-4})


def test_the_paper_s_system_and_the_family_s_corners_are_accepted():
    check_structure(bva_lib.PAPER)
    for omega0 in (0.3, 6.0):
        for nu in (0.005, 0.15):
            for zeta in (0.002, 0.05):
                for force_g in (0.001, 0.08):
                    base = {"omega0": omega0, "nu": nu, "n_x": zeta * omega0, "f0_g": force_g}
                    structure_from(base | {"tuning": "den_hartog"})
    assert set(STRUCTURE_RANGES) >= {"omega0", "nu", "damping_ratio", "force_g"}


@pytest.mark.parametrize("path", sorted(ROOT_EXAMPLES.rglob("*.yaml")), ids=lambda path: path.stem)
def test_every_example_file_is_a_structure_the_book_accepts(path):
    system, structure = load_structure(path)
    assert {"omega0", "nu", "n_x"} <= set(system) and structure.message
    check_structure(structure.params)
