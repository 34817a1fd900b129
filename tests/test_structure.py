"""A reader's structure: a structure file in, the absorber tuned for it, nonsense refused."""

import dataclasses
import math

import pytest
from conftest import ROOT
from minimax_reference import minimax, peak

import bva_lib
from bva_lib.design.structure import (
    DEFAULT_TUNING,
    STRUCTURE_RANGES,
    Structure,
    check_structure,
    load_structure,
    merge,
    structure_from,
)
from bva_lib.system.inputs import damping_ratio_from_log_decrement

ROOT_EXAMPLES = ROOT / "examples"
TOWER = {"omega0": 0.85, "nu": 0.03, "n_x": 0.012, "f0_g": 0.012}
ONE = {"omega0": 1.131, "nu": 0.02, "n_x": 0.009, "f0_g": 0.002}

# structures of different kinds, as a user gives them, with their values in rad/s and m/s^2
KINDS = {
    "a building": (ONE, {"omega0": 1.131, "nu": 0.02, "n_x": 0.009, "f0": 0.002 * 9.81}),
    "stiff and light": (
        {"omega0": 6.0, "nu": 0.005, "n_x": 0.012, "f0_g": 0.001},
        {"omega0": 6.0, "nu": 0.005, "n_x": 0.012, "f0": 0.001 * 9.81},
    ),
    "slow and heavy": (
        {"omega0": 0.3, "nu": 0.15, "n_x": 0.015, "f0_g": 0.08},
        {"omega0": 0.3, "nu": 0.15, "n_x": 0.015, "f0": 0.08 * 9.81},
    ),
    "in engineers' units": (
        {
            "frequency_hz": 0.5,
            "nu": 0.08,
            "damping_ratio": 0.02,
            "force_n": 3e4,
            "modal_mass_kg": 1e6,
            "g": 9.8,
        },
        {"omega0": math.pi, "nu": 0.08, "n_x": 0.02 * math.pi, "f0": 0.03, "g": 9.8},
    ),
}


def write(tmp_path, text, name="tower.yaml"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def yaml_text(values):
    return "".join(f"{key}: {value!r}\n" for key, value in values.items())


def assert_minimax(params, expected):
    """``params`` carry the absorber the independent minimax optimisation finds, to 2 %."""
    rbar, n_eta, height = minimax(expected)
    assert params.rbar == pytest.approx(rbar, rel=0.02)
    assert params.n_eta == pytest.approx(n_eta, rel=0.02)
    assert peak(expected, params.rbar, params.n_eta) == pytest.approx(height, rel=0.005)


# ---------------------------------------------------------------------------- the paper's system


@pytest.mark.parametrize("empty", [None, {}, {"modal_mass_kg": 2e5}])
def test_the_paper_s_absorber_only_without_a_structure(empty):
    structure = structure_from(empty)
    assert isinstance(structure, Structure)
    assert structure.params == bva_lib.PAPER and structure.tuning is None
    assert structure.origin == "paper" and structure.reference is None
    assert structure.message.startswith("The absorber is the paper's (section V)")
    assert "4.559 m" in structure.message
    assert structure.peak == pytest.approx(bva_lib.linear.optimal.peak_amplitude(bva_lib.PAPER))


def test_the_paper_s_own_structure_given_gets_its_absorber_tuned():
    # the paper's structure described by a user is a structure like any other: its absorber
    # is the minimax one, not the paper's graphical setting
    described = {"omega0": 1.3, "nu": 0.05, "n_x": 0.03, "f0_g": 0.03}
    structure = structure_from(described)
    assert structure.origin == "tuned" and structure.tuning == "minimax"
    assert structure.params != bva_lib.PAPER
    assert_minimax(structure.params, described | {"f0": 0.03 * 9.81})
    assert structure.peak < bva_lib.linear.optimal.peak_amplitude(bva_lib.PAPER)


def test_a_structure_is_a_mapping():
    for bad in ([("nu", 0.1)], "nu: 0.1", 3):
        with pytest.raises(ValueError, match="mapping"):
            structure_from(bad)


# ---------------------------------------------------------------------------- the absorber rule


@pytest.mark.parametrize("kind", list(KINDS))
def test_the_absorber_is_the_minimax_one_for_the_structure(kind):
    given, expected = KINDS[kind]
    structure = structure_from(given)
    assert structure.origin == "tuned" and structure.tuning == DEFAULT_TUNING == "minimax"
    for key, value in expected.items():
        assert getattr(structure.params, key) == pytest.approx(value, rel=1e-12), key
    assert_minimax(structure.params, expected)
    assert structure.peak == pytest.approx(
        peak(expected, structure.params.rbar, structure.params.n_eta), rel=1e-6
    )
    assert f"{structure.params.rbar:.4g} m" in structure.message
    assert "tuned for this structure by the minimax" in structure.message


def test_the_building_s_ball_is_about_five_point_seven_metres():
    assert structure_from(ONE).params.rbar == pytest.approx(5.683, abs=0.005)


@pytest.mark.parametrize("kind", ["a building", "slow and heavy"])
def test_a_structure_file_gets_the_absorber_tuned_for_it(tmp_path, kind):
    given, expected = KINDS[kind]
    system, structure = load_structure(write(tmp_path, yaml_text(given)))
    assert system == given and "tuning" not in system
    assert structure.origin == "tuned" and structure.tuning == "minimax"
    assert_minimax(structure.params, expected)
    # the notebooks rebuild the same system from what they receive
    assert structure_from(system).params == structure.params


def test_a_file_with_options_on_top_is_tuned_for_the_final_structure(tmp_path):
    path = write(tmp_path, yaml_text(ONE | {"rbar": 5.7, "n_eta": 0.1}))
    # the options change the structure and ask for a tuning: the file's absorber goes
    system, structure = load_structure(path, {"nu": 0.04, "tuning": "minimax"})
    assert system == ONE | {"nu": 0.04, "tuning": "minimax"}
    assert structure.origin == "tuned" and structure.params.nu == 0.04
    assert_minimax(structure.params, ONE | {"nu": 0.04, "f0": 0.002 * 9.81})
    # without an absorber in the file, any change of the structure retunes it
    path = write(tmp_path, yaml_text(ONE), name="plain.yaml")
    _, plain = load_structure(path)
    _, heavier = load_structure(path, {"nu": 0.04})
    assert heavier.params == structure.params != plain.params
    _, in_hz = load_structure(path, {"frequency_hz": 0.25})
    assert in_hz.params.omega0 == pytest.approx(2 * math.pi * 0.25)
    assert_minimax(in_hz.params, ONE | {"omega0": 0.5 * math.pi, "f0": 0.002 * 9.81})


def test_the_same_tuning_whatever_the_starting_absorber():
    structure = structure_from(TOWER)
    for rbar, n_eta in ((5.0, 0.05), (15.0, 0.2)):
        start = dataclasses.replace(structure.params, rbar=rbar, n_eta=n_eta)
        again = bva_lib.tune(start, DEFAULT_TUNING)
        assert structure.params.rbar == pytest.approx(again.rbar, rel=1e-4)
        assert structure.params.n_eta == pytest.approx(again.n_eta, rel=1e-3)
    # not the paper's absorber: the tall tower needs a ball of about 10 m
    assert 9.0 < structure.params.rbar < 11.5


def test_another_method_can_be_asked(tmp_path):
    text = yaml_text(TOWER)
    _, den_hartog = load_structure(write(tmp_path, text + "tuning: den_hartog\n"))
    assert den_hartog.origin == "tuned" and den_hartog.tuning == "den_hartog"
    expected = bva_lib.tune(den_hartog.params, "den_hartog")  # a closed form: no start
    assert den_hartog.params.rbar == pytest.approx(expected.rbar, rel=1e-12)
    assert "Den Hartog" in den_hartog.message or "den_hartog" in den_hartog.message
    minimax_one = structure_from(TOWER)
    assert den_hartog.peak > minimax_one.peak  # the minimax method minimises the peak


def test_a_given_absorber_is_kept_and_compared_with_the_tuned_one(tmp_path):
    given = TOWER | {"rbar": 9.9, "n_eta": 0.09}
    system, structure = load_structure(write(tmp_path, yaml_text(given)))
    assert system == given
    assert structure.params.rbar == 9.9 and structure.params.n_eta == 0.09
    assert structure.tuning is None and structure.origin == "given"
    assert structure.message.startswith("The absorber is as given: R̄ = 9.9 m, n_η = 0.09 1/s")
    # compared with the minimax absorber of this structure, found independently
    expected = TOWER | {"f0": 0.012 * 9.81}
    rbar, n_eta, tuned_peak = minimax(expected)
    reference = structure.reference
    assert reference.method == "minimax"
    assert reference.rbar == pytest.approx(rbar, rel=0.02)
    assert reference.n_eta == pytest.approx(n_eta, rel=0.02)
    assert reference.peak == pytest.approx(tuned_peak, rel=1e-4)
    given_peak = peak(expected, 9.9, 0.09)
    assert structure.peak == pytest.approx(given_peak, rel=1e-6)
    change = 100 * (given_peak / tuned_peak - 1)
    assert change > 0
    assert f"is {change:.3g} % above that of the absorber the minimax method tunes" in (
        structure.message
    )
    assert f"{given_peak:.4g} m" in structure.message


def test_a_given_absorber_better_than_the_tuned_one_cannot_be():
    # the minimax absorber has the least peak: any other is above it (or equal)
    for rbar, n_eta in ((5.4, 0.11), (5.683, 0.1147), (6.2, 0.2)):
        structure = structure_from(ONE | {"rbar": rbar, "n_eta": n_eta})
        assert structure.origin == "given"
        assert structure.peak >= structure.reference.peak * (1 - 1e-6)
        assert " % above that of the absorber" in structure.message


def test_the_paper_s_absorber_given_with_its_structure_is_kept():
    described = {"omega0": 1.3, "nu": 0.05, "n_x": 0.03, "f0_g": 0.03}
    structure = structure_from(described | {"rbar": 4.559, "n_eta": 0.18})
    assert structure.params == bva_lib.PAPER and structure.origin == "given"
    assert "above that of the absorber the minimax method tunes" in structure.message


@pytest.mark.parametrize(
    ("system", "message"),
    [
        (ONE | {"rbar": 5.0}, "give both rbar and n_eta, or neither"),
        (ONE | {"n_eta": 0.1}, "give both rbar and n_eta, or neither"),
        (ONE | {"rbar": 5.0, "n_eta": 0.1, "tuning": "h2"}, "or a tuning method, not both"),
        (ONE | {"rbar": 5.0, "tuning": "h2"}, "not both"),
        (ONE | {"tuning": "best"}, "tuning must be one of"),
        ({"rbar": 5.0, "n_eta": 0.1}, "a structure must give omega0 or frequency_hz, nu, "),
        ({"nu": 0.1, "tuning": "h2"}, "a structure must give omega0 or frequency_hz, n_x or"),
        ({"omega0": 1.0, "nu": 0.02, "n_x": 0.01}, "a structure must give f0 or f0_g or force_n"),
        (
            {"omega0": 1.0, "nu": 0.02, "f0_g": 0.01},
            "a structure must give n_x or damping_ratio or log_decrement",
        ),
        ({"omega0": 1.0, "n_x": 0.01, "f0_g": 0.01}, "a structure must give nu"),
        (ONE | {"nu": 0.0}, "nu = 0.0 is out of range: need nu >= 0.001"),
    ],
)
def test_half_a_structure_or_an_absorber_is_refused(system, message):
    with pytest.raises(ValueError, match=message):
        structure_from(system)


def test_an_unforced_structure_gets_the_absorber_of_the_forced_one():
    # the linear response is proportional to the force: the same minimax absorber
    unforced = structure_from(ONE | {"f0_g": 0.0})
    forced = structure_from(ONE)
    assert unforced.origin == "tuned"
    assert unforced.params.rbar == pytest.approx(forced.params.rbar, rel=1e-3)


def test_a_damping_ratio_along_y_without_the_frequency_along_y_is_refused():
    with pytest.raises(ValueError, match="omega0_y"):
        structure_from(ONE | {"damping_ratio_y": 0.05})


@pytest.mark.parametrize(("n_x", "n_eta"), [(0.0, 1e-12), (1e-12, 0.0), (1e-100, 5e-324)])
def test_a_nearly_undamped_given_absorber_is_refused_or_has_a_finite_peak(n_x, n_eta):
    system = ONE | {"n_x": n_x, "rbar": 5.0, "n_eta": n_eta}
    try:
        structure = structure_from(system)
    except ValueError:
        return  # refused, as an undamped one is
    assert math.isfinite(structure.peak)
    assert "nan" not in structure.message and "inf %" not in structure.message


# ---------------------------------------------------------------------------- engineers' units


def test_a_structure_in_hertz_and_ratios_is_the_same_as_in_radians(tmp_path):
    frequency, zeta, force, mass = 0.2, 0.01, 4e3, 2e6
    omega0 = 2 * math.pi * frequency
    in_rad = {"omega0": omega0, "nu": 0.03, "n_x": zeta * omega0, "f0": force / mass}
    in_hz = {
        "frequency_hz": frequency,
        "nu": 0.03,
        "damping_ratio": zeta,
        "force_n": force,
        "modal_mass_kg": mass,
    }
    _, a = load_structure(write(tmp_path, yaml_text(in_rad), "rad.yaml"))
    _, b = load_structure(write(tmp_path, yaml_text(in_hz), "hz.yaml"))
    assert a.params == b.params
    assert a.params.omega0 == omega0 and a.params.f0 == 0.002
    # the same by the logarithmic decrement
    delta = 2 * math.pi * zeta / math.sqrt(1 - zeta**2)
    by_ratio = {key: value for key, value in in_hz.items() if key != "damping_ratio"}
    by_decrement = structure_from(by_ratio | {"log_decrement": delta})
    assert by_decrement.params.n_x == pytest.approx(a.params.n_x, rel=1e-12)
    assert by_decrement.params.rbar == pytest.approx(a.params.rbar, rel=1e-6)


def test_the_log_decrement_gives_the_damping_ratio():
    structure = structure_from({"omega0": 2.0, "nu": 0.02, "log_decrement": 0.05, "f0_g": 0.01})
    zeta = 0.05 / math.sqrt(4 * math.pi**2 + 0.05**2)  # 0.0079574952...
    assert zeta == pytest.approx(0.0079574952, rel=1e-9)
    assert structure.params.n_x == pytest.approx(2.0 * zeta, rel=1e-12)
    assert damping_ratio_from_log_decrement(0.05) == pytest.approx(zeta, rel=1e-15)


def test_a_force_in_newtons_is_per_modal_mass():
    structure = structure_from(
        {"omega0": 1.0, "nu": 0.02, "n_x": 0.01, "force_n": 5e3, "modal_mass_kg": 5e5}
    )
    assert structure.params.f0 == pytest.approx(0.01, rel=1e-15)
    with pytest.raises(ValueError, match="force_n \\(N\\) needs modal_mass_kg"):
        structure_from({"omega0": 1.0, "nu": 0.02, "n_x": 0.01, "force_n": 5e3})


def test_a_force_in_g_takes_the_structure_s_g():
    structure = structure_from(ONE | {"f0_g": 0.05, "g": 9.78})
    assert structure.params.g == 9.78 and structure.params.f0 == pytest.approx(0.05 * 9.78)


# ---------------------------------------------------------------------------- merge


def test_an_option_replaces_the_file_s_value_of_the_same_quantity_in_any_unit():
    file = {"omega0": 1.0, "nu": 0.02, "damping_ratio": 0.01, "f0_g": 0.01, "tuning": "h2"}
    assert merge(file, {"frequency_hz": 0.2}) == {
        "nu": 0.02,
        "damping_ratio": 0.01,
        "f0_g": 0.01,
        "tuning": "h2",
        "frequency_hz": 0.2,
    }
    assert merge(file, {"n_x": 0.02})["n_x"] == 0.02
    assert "damping_ratio" not in merge(file, {"n_x": 0.02})
    assert "f0_g" not in merge(file, {"force_n": 1.0, "modal_mass_kg": 10.0})
    assert merge(file, {"nu": 0.05})["nu"] == 0.05
    assert merge(file, {}) == file and merge({}, file) == file


def test_an_absorber_option_drops_the_file_s_tuning_and_the_reverse():
    file = ONE | {"tuning": "h2"}
    merged = merge(file, {"rbar": 5.0, "n_eta": 0.1})
    assert "tuning" not in merged and merged["rbar"] == 5.0
    file = ONE | {"rbar": 5.0, "n_eta": 0.1}
    merged = merge(file, {"tuning": "den_hartog"})
    assert merged == ONE | {"tuning": "den_hartog"}
    # one of the absorber's values changes the given absorber
    assert merge(file, {"rbar": 6.0}) == ONE | {"rbar": 6.0, "n_eta": 0.1}


def test_load_structure_with_options(tmp_path):
    path = write(tmp_path, yaml_text(ONE | {"tuning": "h2"}))
    _, given = load_structure(path, {"rbar": 5.5, "n_eta": 0.1})
    assert given.origin == "given" and given.params.rbar == 5.5
    path = write(tmp_path, yaml_text(ONE | {"rbar": 5.5, "n_eta": 0.1}), "given.yaml")
    _, tuned = load_structure(path, {"tuning": "den_hartog"})
    assert tuned.origin == "tuned" and tuned.tuning == "den_hartog"


# ---------------------------------------------------------------------------- strict files


BAD_FILES = [
    (yaml_text(ONE) + "nu: 0.03\n", "nu", "given twice"),
    (yaml_text(ONE) + "tuning: null\n", "tuning", "empty (null)"),
    (yaml_text(ONE).replace("nu: 0.02", "nu: null"), "nu", "empty (null)"),
    (yaml_text(ONE).replace("nu: 0.02", "nu:"), "nu", "empty (null)"),
    (yaml_text(ONE).replace("nu: 0.02", 'nu: "0.1"'), "nu", "must be a real number"),
    (yaml_text(ONE).replace("nu: 0.02", "nu: true"), "nu", "must be a real number"),
    (yaml_text(ONE).replace("nu: 0.02", "nu: [0.02]"), "nu", "must be a real number"),
    (yaml_text(ONE).replace("nu: 0.02", "nu: {value: 0.02}"), "nu", "must be a real number"),
    (yaml_text(ONE).replace("omega0", "omgea0"), "omgea0", "did you mean 'omega0'"),
    (yaml_text(ONE).replace("omega0: 1.131", "omega0: -1.131"), "omega0", "out of range"),
    (yaml_text(ONE).replace("omega0: 1.131", "omega0: fast"), "omega0", "must be a real number"),
    (yaml_text(ONE).replace("omega0: 1.131", "omega0: .nan"), "omega0", "out of range"),
    (
        yaml_text(ONE).replace("omega0: 1.131", "frequency_hz: -0.2"),
        "frequency_hz",
        "out of range",
    ),
    (yaml_text(ONE).replace("omega0: 1.131", "omega0: 1e9"), "omega0", "out of range"),
    (yaml_text(ONE) + "tuning: best\n", "tuning", "must be one of"),
    (yaml_text(ONE) + "rbar: 5.0\n", "rbar", "give both rbar and n_eta"),
    (yaml_text(ONE) + "frequency_hz: 0.2\n", "frequency_hz", "give the frequency once"),
    (yaml_text(ONE).replace("f0_g: 0.002\n", ""), "f0_g", "must give"),
]


@pytest.mark.parametrize(("text", "key", "message"), BAD_FILES, ids=lambda v: repr(v)[-40:])
def test_a_bad_structure_file_is_refused_naming_the_file_and_the_key(tmp_path, text, key, message):
    path = write(tmp_path, text)
    with pytest.raises(ValueError) as error:
        load_structure(path)
    text = str(error.value)
    assert text.startswith(f"{path}: ") and key in text and message in text
    assert "\n" not in text


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (bytes(range(256)), "not a text file"),
        (b"", "got an empty document"),
        (b"- omega0\n- 1.131\n", "got a list"),
        (b"omega0: 1.131\x00\n", "NUL bytes"),
    ],
    ids=["binary", "empty", "a list", "NUL"],
)
def test_a_file_that_is_no_structure_is_refused_naming_it(tmp_path, content, message):
    path = tmp_path / "structure.yaml"
    path.write_bytes(content)
    with pytest.raises(ValueError, match=message) as error:
        load_structure(path)
    assert str(error.value).startswith(f"{path}: ")


# ---------------------------------------------------------------------------- the ranges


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


def test_check_structure_asks_for_a_ball():
    assert check_structure(bva_lib.PAPER) is bva_lib.PAPER
    with pytest.raises(ValueError, match="a ball absorber needs 0.001 <= nu <= 0.3"):
        check_structure(dataclasses.replace(bva_lib.PAPER, nu=0.0))


def test_the_range_of_rbar_is_given_in_metres_for_this_structure():
    with pytest.raises(ValueError, match=r"m <= rbar <= .* m for this omega0"):
        structure_from(ONE | {"rbar": 0.01, "n_eta": 0.01})
    with pytest.raises(ValueError, match=r"rbar = 0.0001 is out of range: need rbar > 0.001 m"):
        structure_from(ONE | {"rbar": 1e-4, "n_eta": 0.01})


def test_the_paper_s_system_and_the_family_s_corners_are_accepted():
    check_structure(bva_lib.PAPER)
    for omega0 in (0.3, 6.0):
        for nu in (0.005, 0.15):
            for zeta in (0.002, 0.05):
                for force_g in (0.001, 0.08):
                    base = {"omega0": omega0, "nu": nu, "n_x": zeta * omega0, "f0_g": force_g}
                    structure_from(base | {"tuning": "den_hartog"})
    assert set(STRUCTURE_RANGES) >= {"omega0", "nu", "damping_ratio", "force_g"}


STRUCTURE_FILES = sorted(p for p in ROOT_EXAMPLES.rglob("*.yaml") if p.parent.name != "towers")


@pytest.mark.parametrize("path", STRUCTURE_FILES, ids=lambda path: path.stem)
def test_every_example_file_is_a_structure_the_book_accepts(path):
    system, structure = load_structure(path)
    assert structure.message and structure.origin in ("tuned", "given")
    assert any(key in system for key in ("omega0", "frequency_hz")) and "nu" in system
    check_structure(structure.params)
