"""What a user writes, in engineers' units: the keys, their checks, their conversions, files."""

import itertools
import math

import pytest

from bva_lib.linear.optimal import METHODS
from bva_lib.system import inputs
from bva_lib.system.inputs import (
    GROUPS,
    KEYS,
    check_keys,
    damping_ratio_from_log_decrement,
    force_field,
    option_name,
    params_fields,
    read_mapping,
)

TWO_PI = 2 * math.pi

# a value of each numeric key inside its range
GOOD = {
    "omega0": 1.3,
    "frequency_hz": 0.2,
    "nu": 0.05,
    "n_x": 0.03,
    "damping_ratio": 0.02,
    "log_decrement": 0.1,
    "f0": 0.3,
    "f0_g": 0.03,
    "force_n": 5000.0,
    "modal_mass_kg": 2e5,
    "g": 9.81,
    "omega0_y": 1.4,
    "frequency_y_hz": 0.22,
    "n_y": 0.02,
    "damping_ratio_y": 0.01,
    "log_decrement_y": 0.05,
    "rbar": 4.5,
    "n_eta": 0.2,
}

# (key, the lowest allowed, the highest allowed, the lowest is excluded); the ranges the
# issue asks for, in each key's own unit
BOUNDS = [
    ("omega0", 0.05, 50.0, True),
    ("frequency_hz", 0.05 / TWO_PI, 50.0 / TWO_PI, True),
    ("omega0_y", 0.05, 50.0, True),
    ("frequency_y_hz", 0.05 / TWO_PI, 50.0 / TWO_PI, True),
    ("nu", 0.001, 0.3, False),
    ("damping_ratio", 0.0, 0.2, False),
    ("damping_ratio_y", 0.0, 0.2, False),
    ("f0_g", 0.0, 0.3, False),
    ("g", 9.7, 9.9, False),
    ("modal_mass_kg", 1.0, 1e11, False),
]


def write(tmp_path, content, name="structure.yaml"):
    path = tmp_path / name
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content, encoding="utf-8")
    return path


# ---------------------------------------------------------------------------- the tables


def test_every_key_has_a_unit_and_a_description():
    assert set(GOOD) | {"tuning"} == set(KEYS)
    for key, (unit, description) in KEYS.items():
        assert isinstance(unit, str) and description, key
    assert KEYS["frequency_hz"][0] == "Hz" and KEYS["omega0"][0] == "rad/s"
    assert KEYS["force_n"][0] == "N" and KEYS["modal_mass_kg"][0] == "kg"
    assert KEYS["n_x"][0] == "1/s" and KEYS["rbar"][0] == "m"


def test_the_groups_give_each_quantity_once():
    assert GROUPS["frequency"] == ("omega0", "frequency_hz")
    assert GROUPS["mass ratio"] == ("nu",)
    assert GROUPS["damping"] == ("n_x", "damping_ratio", "log_decrement")
    assert GROUPS["force"] == ("f0", "f0_g", "force_n")
    assert GROUPS["frequency along y"] == ("omega0_y", "frequency_y_hz")
    assert GROUPS["damping along y"] == ("n_y", "damping_ratio_y", "log_decrement_y")
    grouped = [key for keys in GROUPS.values() for key in keys]
    assert len(grouped) == len(set(grouped)) and set(grouped) <= set(KEYS)
    assert set(KEYS) - set(grouped) == {"g", "rbar", "n_eta", "tuning", "modal_mass_kg"}
    assert inputs.STRUCTURE_GROUPS == ("frequency", "mass ratio", "damping", "force")
    assert inputs.ABSORBER_KEYS == ("rbar", "n_eta")


def test_option_names_are_the_keys_with_dashes():
    assert option_name("frequency_hz") == "--frequency-hz"
    assert option_name("omega0") == "--omega0"
    assert option_name("log_decrement_y") == "--log-decrement-y"


# ---------------------------------------------------------------------------- check_keys


def test_check_keys_returns_floats():
    checked = check_keys({"omega0": 2, "nu": 0.05, "tuning": "h2"}, methods=METHODS)
    assert checked == {"omega0": 2.0, "nu": 0.05, "tuning": "h2"}
    assert type(checked["omega0"]) is float
    for key, value in GOOD.items():
        if key != "force_n":  # alone; with the modal mass below
            assert check_keys({key: value}, cross=False) == {key: value}
    assert check_keys({}) == {}


@pytest.mark.parametrize(
    ("typo", "meant"),
    [
        ("omgea0", "omega0"),
        ("frequency_Hz", "frequency_hz"),
        ("dampingratio", "damping_ratio"),
        ("nu_", "nu"),
        ("n_eat", "n_eta"),
        ("modal_mass", "modal_mass_kg"),
        ("tunning", "tuning"),
    ],
)
def test_an_unknown_key_suggests_the_nearest(typo, meant):
    with pytest.raises(ValueError, match=f"unknown key '{typo}'; did you mean '{meant}'") as error:
        check_keys({typo: 1.0}, where="tower.yaml")
    assert str(error.value).startswith("tower.yaml: ")


def test_an_unknown_key_without_a_near_one_lists_the_known_keys():
    with pytest.raises(ValueError, match="unknown key 'colour' \\(known keys: omega0, ") as error:
        check_keys({"colour": "red"})
    assert "did you mean" not in str(error.value)


@pytest.mark.parametrize("key", list(KEYS))
def test_a_null_is_refused(key):
    with pytest.raises(ValueError, match=f"f.yaml: {key} is empty \\(null\\)"):
        check_keys({key: None}, where="f.yaml", methods=METHODS)


@pytest.mark.parametrize("key", list(GOOD))
@pytest.mark.parametrize("value", ["0.1", True, False, [0.1], {"value": 0.1}, "", 1j])
def test_a_value_that_is_not_a_number_is_refused(key, value):
    with pytest.raises(ValueError, match=f"f.yaml: {key} must be a real number") as error:
        check_keys({key: value}, where="f.yaml")
    assert repr(value) in str(error.value)


@pytest.mark.parametrize("key", list(GOOD))
@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf, -1.0, 1e300])
def test_a_number_out_of_the_keys_range_is_refused(key, value):
    with pytest.raises(ValueError, match=f"{key} = .* is out of range: need {key}"):
        check_keys({key: value})


@pytest.mark.parametrize(("key", "low", "high", "low_open"), BOUNDS)
def test_the_ranges_of_the_keys(key, low, high, low_open):
    def check(values):  # one key alone: what it needs of another is checked elsewhere
        return check_keys(values, cross=False)

    assert check({key: high}) == {key: high}
    assert check({key: 0.5 * (low + high)}) == {key: 0.5 * (low + high)}
    for bad in (high * 1.001, low * 0.999 if low else -1e-9):
        with pytest.raises(ValueError, match=f"need {key} "):
            check({key: bad})
    if low_open:
        with pytest.raises(ValueError, match=f"need {key} > "):
            check({key: low})
    else:
        assert check({key: low}) == {key: low}


def test_the_range_of_the_damping_ratio_is_that_of_the_log_decrement():
    # the highest damping ratio, 0.2, is a decrement of 2 pi 0.2 / sqrt(1 - 0.04)
    delta = TWO_PI * 0.2 / math.sqrt(0.96)
    assert check_keys({"log_decrement": delta}) == {"log_decrement": delta}
    with pytest.raises(ValueError, match="log_decrement"):
        check_keys({"log_decrement": delta * 1.001})


@pytest.mark.parametrize(
    "pair",
    [pair for keys in GROUPS.values() for pair in itertools.combinations(keys, 2)],
    ids="-".join,
)
def test_two_keys_of_one_quantity_are_refused(pair):
    values = {key: GOOD[key] for key in pair} | {"modal_mass_kg": 1e5}
    with pytest.raises(ValueError, match=f"f.yaml: give the .* once: {pair[0]} or {pair[1]}"):
        check_keys(values, where="f.yaml")


def test_the_command_line_spells_the_keys_as_options():
    with pytest.raises(ValueError, match="give the frequency once: --omega0 or --frequency-hz"):
        check_keys({"omega0": 1.0, "frequency_hz": 0.2}, spell=option_name)
    with pytest.raises(ValueError, match=r"--damping-ratio = 2.0 is out of range"):
        check_keys({"damping_ratio": 2.0}, spell=option_name)


def test_a_force_in_newtons_needs_the_modal_mass():
    with pytest.raises(ValueError, match="force_n \\(N\\) needs modal_mass_kg \\(kg\\)"):
        check_keys({"force_n": 5.0})
    assert check_keys({"force_n": 5.0, "modal_mass_kg": 10.0}) == {
        "force_n": 5.0,
        "modal_mass_kg": 10.0,
    }


def test_tuning_takes_a_method():
    for method in METHODS:
        assert check_keys({"tuning": method}, methods=METHODS) == {"tuning": method}
    for bad in ("best", 3, ["minimax"], ""):
        with pytest.raises(ValueError, match="f.yaml: tuning must be one of graphical, minimax"):
            check_keys({"tuning": bad}, where="f.yaml", methods=METHODS)


def test_check_keys_wants_a_mapping():
    for bad in ([("nu", 0.1)], "nu: 0.1", 3, None):
        with pytest.raises(ValueError, match="f.yaml: expected a mapping"):
            check_keys(bad, where="f.yaml")


# ---------------------------------------------------------------------------- conversions


def test_damping_ratio_from_log_decrement_by_hand():
    # delta = 0.05: zeta = 0.05 / sqrt(4 pi^2 + 0.0025) = 0.05 / 6.2833842... = 0.0079574952
    assert damping_ratio_from_log_decrement(0.05) == pytest.approx(0.0079574952, rel=1e-9)
    # EN 1991-1-4's delta = 2 pi zeta is the same to 4e-5 here
    assert damping_ratio_from_log_decrement(0.05) == pytest.approx(0.05 / TWO_PI, rel=5e-5)
    assert damping_ratio_from_log_decrement(0.0) == 0.0
    # the free decay of x'' + 2 zeta w x' + w^2 x = 0 falls by exp(delta) per period
    for zeta in (0.001, 0.02, 0.2):
        period = TWO_PI / (math.sqrt(1 - zeta**2))  # damped period for w = 1
        delta = zeta * period  # ln(x_k / x_k+1) = zeta w T_d
        assert damping_ratio_from_log_decrement(delta) == pytest.approx(zeta, rel=1e-12)
        assert inputs.log_decrement_from_damping_ratio(zeta) == pytest.approx(delta, rel=1e-12)


def test_params_fields_in_engineers_units():
    omega0 = TWO_PI * 0.2
    assert params_fields({"frequency_hz": 0.2}) == {"omega0": pytest.approx(omega0, rel=1e-15)}
    assert params_fields({"omega0": 1.3}) == {"omega0": 1.3}
    ratio = params_fields({"frequency_hz": 0.2, "damping_ratio": 0.02})
    assert ratio["n_x"] == pytest.approx(0.02 * omega0, rel=1e-15)
    decrement = params_fields({"omega0": 2.0, "log_decrement": 0.05})
    assert decrement["n_x"] == pytest.approx(2.0 * 0.0079574952, rel=1e-9)
    assert params_fields({"omega0": 2.0, "n_x": 0.04})["n_x"] == 0.04
    along_y = params_fields({"frequency_y_hz": 0.25, "damping_ratio_y": 0.01})
    assert along_y["omega0_y"] == pytest.approx(TWO_PI * 0.25, rel=1e-15)
    assert along_y["n_y"] == pytest.approx(0.01 * TWO_PI * 0.25, rel=1e-15)
    assert params_fields({"omega0_y": 2.0, "log_decrement_y": 0.05})["n_y"] == pytest.approx(
        2.0 * 0.0079574952, rel=1e-9
    )
    absorber = params_fields({"rbar": 4.0, "n_eta": 0.2, "g": 9.8, "nu": 0.05})
    assert absorber == {"rbar": 4.0, "n_eta": 0.2, "g": 9.8, "nu": 0.05}
    # the modal mass and the force are no field of Params by themselves
    assert params_fields({"modal_mass_kg": 1e5, "f0_g": 0.03, "tuning": "h2"}) == {}


def test_force_field_in_engineers_units():
    assert force_field({"f0": 0.4}, 9.81) == 0.4
    assert force_field({"f0_g": 0.03}, 9.78) == pytest.approx(0.03 * 9.78, rel=1e-15)
    assert force_field({"force_n": 6000.0, "modal_mass_kg": 2e5}, 9.81) == pytest.approx(0.03)
    assert force_field({"omega0": 1.0}, 9.81) is None


# ---------------------------------------------------------------------------- files


def test_read_mapping_reads_a_structure_file(tmp_path):
    path = write(tmp_path, "# a tower\nomega0: 1.3\nnu: 5e-2\nn_x: 3E-2\nf0_g: 1.5e+0\nn: 2\n")
    data = read_mapping(path)
    assert data == {"omega0": 1.3, "nu": 0.05, "n_x": 0.03, "f0_g": 1.5, "n": 2}
    assert type(data["nu"]) is float and type(data["n_x"]) is float
    assert read_mapping(str(path)) == data
    # engineers write 1e-3; YAML 1.1 alone would read it as text
    assert read_mapping(write(tmp_path, "nu: 1e-3\n"))["nu"] == 1e-3
    assert read_mapping(write(tmp_path, "nu: -2.5e-3\n"))["nu"] == -2.5e-3
    assert read_mapping(write(tmp_path, "tuning: minimax\n")) == {"tuning": "minimax"}


@pytest.mark.parametrize(
    ("content", "message"),
    [
        ("nu: 0.1\nnu: 0.2\n", "key 'nu' is given twice"),
        ("omega0: 1\nnu: 0.1\nomega0: 1\n", "key 'omega0' is given twice"),
        (bytes(range(256)), "not a text file \\(not UTF-8\\)"),
        (b"nu: 0.1 # caf\xe9\n", "not a text file \\(not UTF-8\\)"),
        (b"nu: 0.1\n\x00", "not a text file \\(it holds NUL bytes\\)"),
        ("", "expected a YAML mapping of keys to values, got an empty document"),
        ("# only a comment\n", "got an empty document"),
        ("- nu\n- 0.1\n", "got a list"),
        ("0.1\n", "got a number"),
        ("hello\n", "got a text"),
        ("nu: [0.1\n", "invalid YAML"),
        ("omega0:\t1.3\n", "invalid YAML"),
        ("nu: 0.1\n---\nnu: 0.2\n", "invalid YAML: expected a single document"),
        ("rbar: !!python/object/apply:os.system ['true']\n", "invalid YAML: could not determine"),
        ("[" * 5000, "invalid YAML"),
        ("1: 0.1\n", "a key must be a name, got 1"),
        ("null: 0.1\n", "a key must be a name, got None"),
    ],
    ids=lambda value: repr(value)[:30],
)
def test_read_mapping_refuses_a_bad_file_naming_it(tmp_path, content, message):
    path = write(tmp_path, content)
    with pytest.raises(ValueError, match=message) as error:
        read_mapping(path)
    assert str(error.value).startswith(f"{path}: ")
    assert "\n" not in str(error.value)


def test_read_mapping_names_a_file_it_cannot_read(tmp_path):
    with pytest.raises(ValueError, match=f"cannot read the file {tmp_path / 'missing.yaml'}"):
        read_mapping(tmp_path / "missing.yaml")
    with pytest.raises(ValueError, match=f"{tmp_path} is a folder: give a YAML file"):
        read_mapping(tmp_path)


def test_read_mapping_refuses_a_huge_file(tmp_path):
    path = write(tmp_path, b"# " + b"x" * 10_000_001)
    with pytest.raises(ValueError, match="too large"):
        read_mapping(path)
