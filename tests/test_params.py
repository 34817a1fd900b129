import dataclasses
import json
import math

import numpy as np
import pytest

import bva_lib
from bva_lib import PAPER, Params, cli, structure_from, system_from
from bva_lib.book.widgets import SLIDERS, Explorer, slider_unit
from bva_lib.design.sizing import AbsorberDesign, size_absorber
from bva_lib.design.structure import check_structure, load_structure
from bva_lib.linear.optimal import METHODS
from bva_lib.system import inputs, params
from bva_lib.system.params import RANGES, check_ranges, field_info, units

VALID = dict(omega0=1.3, nu=0.05, n_x=0.03, f0=0.2943, rbar=4.559, n_eta=0.18, g=9.81)

# one invalid value per field, with the text the message must contain
INVALID = [
    ("omega0", 0.0, "omega0 > 0"),
    ("omega0", -1.0, "omega0 > 0"),
    ("nu", -0.01, "nu >= 0"),
    ("n_x", -0.1, "n_x >= 0"),
    ("f0", -1.0, "f0 >= 0"),
    ("rbar", 0.0, "rbar > 0"),
    ("n_eta", -0.2, "n_eta >= 0"),
    ("g", 0.0, "g > 0"),
]


def test_paper_system():
    assert PAPER.omega0 == 1.3 and PAPER.nu == 0.05 and PAPER.n_x == 0.03
    assert PAPER.f0 == pytest.approx(0.03 * 9.81, rel=1e-15)
    assert (PAPER.rbar, PAPER.n_eta, PAPER.g) == (4.559, 0.18, 9.81)


@pytest.mark.parametrize(("field", "value", "allowed"), INVALID)
def test_out_of_range_field_is_named(field, value, allowed):
    with pytest.raises(ValueError) as error:
        Params(**{**VALID, field: value})
    message = str(error.value)
    assert f"Params.{field}" in message and allowed in message and repr(value) in message


@pytest.mark.parametrize("field", list(VALID))
@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_non_finite_field_is_named(field, value):
    with pytest.raises(ValueError, match=f"Params.{field}"):
        Params(**{**VALID, field: value})


@pytest.mark.parametrize("field", list(VALID))
def test_non_number_field_is_named(field):
    with pytest.raises(ValueError, match=f"Params.{field} must be a real number"):
        Params(**{**VALID, field: "fast"})
    with pytest.raises(ValueError, match=f"Params.{field}"):
        Params(**{**VALID, field: True})


def test_zero_allowed_where_meaningful():
    bare = Params(**{**VALID, "nu": 0.0, "n_x": 0.0, "f0": 0.0, "n_eta": 0.0})
    assert bare.nu == 0.0 and bare.n_eta == 0.0


def test_replace_validates_and_keeps_frozen():
    changed = dataclasses.replace(PAPER, rbar=2.0)
    assert changed.rbar == 2.0 and changed.omega0 == PAPER.omega0
    with pytest.raises(ValueError, match="Params.rbar"):
        dataclasses.replace(PAPER, rbar=-2.0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        PAPER.rbar = 1.0


def test_numpy_scalars_become_floats():
    p = Params(**{**VALID, "rbar": np.float32(2.5), "nu": np.int64(0)})
    assert type(p.rbar) is float and p.rbar == 2.5 and type(p.nu) is float


def test_omega_abs_small_oscillation_frequency():
    # a ball rolling in a fixed cavity is a pendulum of length 1.4 rbar
    assert PAPER.omega_abs == pytest.approx(math.sqrt(9.81 / (1.4 * 4.559)), rel=1e-15)


# ---------------------------------------------------------------------------- field metadata


def test_every_field_carries_unit_description_and_range():
    for field in dataclasses.fields(Params):
        info = field_info(field.name)
        assert info.name == field.name
        assert isinstance(info.unit, str) and field.metadata["unit"] == info.unit
        assert info.description and info.low == 0.0
    assert units() == {
        "omega0": "rad/s",
        "nu": "",
        "n_x": "1/s",
        "f0": "m/s^2",
        "rbar": "m",
        "n_eta": "1/s",
        "g": "m/s^2",
        "omega0_y": "rad/s",
        "n_y": "1/s",
    }
    # the ranges on the fields are the ones Params enforces
    for name in ("omega0", "rbar", "g"):
        assert field_info(name).low_open
        with pytest.raises(ValueError, match=f"Params.{name} > 0"):
            Params(**{**VALID, name: 0.0})
    with pytest.raises(ValueError, match="unknown field 'colour'"):
        field_info("colour")


def test_the_design_fields_carry_units():
    design_units = units(AbsorberDesign)
    assert list(design_units) == [field.name for field in dataclasses.fields(AbsorberDesign)]
    assert design_units["ball_mass"] == "kg" and design_units["damper_coefficient"] == "N s/m"
    assert all(field_info(name, AbsorberDesign).description for name in design_units)


def test_the_cli_takes_its_units_from_the_fields(capsys):
    assert not hasattr(cli, "UNITS") and not hasattr(cli, "DESIGN_UNITS")
    line = cli.output.system_lines(structure_from()).splitlines()[0]
    assert line.startswith("system: ")
    for name, unit in units().items():
        if getattr(PAPER, name) is None or name == "n_y":  # a carrier fixed in y: no y values
            assert f"{name} =" not in line
            continue
        assert f"{name} = {getattr(PAPER, name):g} {unit}".rstrip() in line
    tower = structure_from(
        {"omega0": 1.3, "nu": 0.05, "n_x": 0.03, "f0_g": 0.03, "omega0_y": 1.3, "n_y": 0.03}
    )
    line = cli.output.system_lines(tower).splitlines()[0]
    assert "omega0_y = 1.3 rad/s" in line and "n_y = 0.03 1/s" in line
    # every key a structure may give is an option, with its unit and description
    options = {action.dest: action for action in cli.options._system_options()._actions}
    for key, (unit, description) in inputs.KEYS.items():
        if key == "tuning":  # a method's name, listed
            assert all(method in options[key].help for method in METHODS)
            continue
        assert description in options[key].help
        assert unit in options[key].help
    assert cli.main(["design", "--mass", "2e5", "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    design_units = units(AbsorberDesign)
    assert document["units"]["density"] == "kg/m^3"
    for name, unit in design_units.items():
        if name == "in_contact":  # a yes or no
            assert name not in document["units"]
        elif name == "friction_needed":
            assert document["units"][name] == "1 (friction coefficient)"
        else:  # the field's unit, "m g" explained
            assert document["units"][name].startswith(unit), name
    assert document["units"]["normal_min"] == "m g (multiples of the ball's weight)"
    assert document["params"]["units"] == {name: unit or "1" for name, unit in units().items()}


def test_the_widgets_take_their_units_from_the_fields():
    explorer = Explorer(auto_nonlinear=False)
    for name, slider in explorer.sliders.items():
        unit = units()[name].replace("^2", "²")
        assert slider_unit(name) == unit
        assert slider.description == (
            f"{SLIDERS[name].label} ({unit})" if unit else SLIDERS[name].label
        )
    assert explorer.sliders["f0"].description.endswith("(m/s²)")
    assert explorer.sliders["nu"].description == "ν = m/M"


# ---------------------------------------------------------------------------- the ranges

# Params at the edges of every range of a real structure (omega0 = 1.3 rad/s, g = 9.81)
OMEGA_ABS = {"low": 0.2 * 1.3, "high": 5.0 * 1.3}


def rbar_for(omega_abs, g=9.81):
    return g / (1.4 * omega_abs**2)


def test_the_ranges_of_a_real_structure():
    assert RANGES["omega0"][:2] == (0.05, 50.0)
    assert RANGES["nu"][:2] == (0.001, 0.3)
    assert RANGES["damping_ratio"][:2] == (1e-4, 0.2)
    assert RANGES["force_g"][:2] == (0.0, 0.3)
    assert RANGES["tuning_ratio"][:2] == (0.2, 5.0)
    assert RANGES["absorber_damping"][:2] == (1e-4, 1.0)
    assert RANGES["g"][:2] == (9.7, 9.9)
    assert RANGES["omega0_y"][:2] == (0.05, 50.0)
    assert RANGES["damping_ratio_y"][:2] == (0.0, 0.2)
    for key, (low, high, unit, symbol, description) in RANGES.items():
        assert low < high and isinstance(unit, str) and symbol and description, key


@pytest.mark.parametrize(
    "change",
    [
        {"omega0": 0.05, "n_x": 0.005, "rbar": rbar_for(0.05), "n_eta": 0.0},
        {"omega0": 50.0, "n_x": 5.0, "rbar": rbar_for(50.0)},
        {"nu": 0.001},
        {"nu": 0.3},
        {"nu": 0.0},  # no ball
        {"n_x": 1e-4 * 1.3},
        {"n_x": 0.2 * 1.3},
        {"n_x": 0.0},  # an undamped carrier
        {"f0": 0.0},
        {"f0": 0.3 * 9.81},
        {"rbar": rbar_for(OMEGA_ABS["low"]) * (1 - 1e-9)},
        {"rbar": rbar_for(OMEGA_ABS["high"]) * (1 + 1e-9), "n_eta": 0.0},
        {"n_eta": 0.0},
        {"n_eta": 1.4 * math.sqrt(9.81 / (1.4 * 4.559)) * (1 - 1e-12)},
        {"g": 9.7, "f0": 0.29},
        {"g": 9.9},
        {"omega0_y": 0.05},
        {"omega0_y": 50.0, "n_y": 10.0},
    ],
    ids=repr,
)
def test_values_at_the_edges_of_the_ranges_are_accepted(change):
    p = Params(**{**VALID, **change})
    assert check_ranges(p) is p


@pytest.mark.parametrize(
    ("change", "fragments"),
    [
        (
            {"omega0": 0.049, "n_x": 0.0049, "rbar": rbar_for(0.049), "n_eta": 0.0},
            [
                "omega0 = 0.049 rad/s (the carrier's natural frequency) is outside the range of a "
                "real structure: need 0.05 <= omega0 <= 50 rad/s"
            ],
        ),
        ({"omega0": 1e9}, ["omega0 = 1e+09 rad/s", "need 0.05 <= omega0 <= 50 rad/s"]),
        (
            {"nu": 0.0005},
            [
                "nu = 0.0005 (the mass ratio m/M) is outside the range of a real "
                "structure: need 0.001 <= nu <= 0.3 (or 0: no ball)"
            ],
        ),
        ({"nu": 0.31}, ["nu = 0.31 ", "need 0.001 <= nu <= 0.3"]),
        ({"nu": 5.0}, ["nu = 5 "]),
        (
            {"n_x": 0.27},
            [
                "n_x/omega0 = 0.2077 (the carrier's damping ratio) is outside the "
                "range of a real structure: need ",
                " <= n_x/omega0 <= 0.2, that is ",
                " <= n_x <= 0.26 1/s",
            ],
        ),
        (
            {"f0": 0.31 * 9.81},
            [
                "f0/g = 0.31 (the force per carrier weight) is outside the range "
                "of a real structure: need 0 <= f0/g <= 0.3, that is "
                "f0 <= 2.943 m/s^2"
            ],
        ),
        (
            {"rbar": rbar_for(OMEGA_ABS["low"]) * 1.01},
            [
                "omega_abs/omega0 = 0.199 (the ball's frequency sqrt(g/(1.4 rbar)) "
                "over the carrier's)",
                "need 0.2 <= omega_abs/omega0 <= 5, that is 0.166 m <= rbar <= 104 m "
                "for this omega0",
            ],
        ),
        (
            {"rbar": rbar_for(OMEGA_ABS["high"]) * 0.99},
            ["omega_abs/omega0 = 5.025 ", "0.166 m <= rbar <= 104 m"],
        ),
        (
            {"n_eta": 1.4 * math.sqrt(9.81 / (1.4 * 4.559)) * 1.01},
            [
                "n_eta/(1.4 omega_abs) = 1.01 (the absorber's damping ratio)",
                "need 0.0001 <= n_eta/(1.4 omega_abs) <= 1, that is 0.000174 <= n_eta <= 1.74 1/s "
                "for this rbar",
            ],
        ),
        (
            {"g": 9.69},
            [
                "g = 9.69 m/s^2 (the gravitational acceleration) is outside the range of "
                "a real structure: need 9.7 <= g <= 9.9 m/s^2"
            ],
        ),
        ({"g": 1.62}, ["g = 1.62 m/s^2"]),
        ({"omega0_y": 0.04}, ["omega0_y = 0.04 rad/s", "need 0.05 <= omega0_y <= 50 rad/s"]),
        ({"omega0_y": 1.3, "n_y": 0.27}, ["n_y/omega0_y = 0.2077 ", "that is n_y <= 0.26 1/s"]),
    ],
    ids=lambda value: repr(value)[:40],
)
def test_values_no_real_structure_has_are_refused_naming_the_range(change, fragments):
    # a Params made in code may go beyond the ranges (the book's theoretical limits) ...
    p = Params(**{**VALID, **change})
    # ... but it is no real structure: check_ranges, and every entrance, refuse it
    for check in (check_ranges, check_structure, lambda p: size_absorber(p, 2e5)):
        with pytest.raises(ValueError, match="is outside the range of a real structure") as error:
            check(p)
        for fragment in fragments:
            assert fragment in str(error.value)


def test_the_ranges_hold_on_every_way_to_a_system():
    with pytest.raises(ValueError, match="nu = 5.0 is out of range"):
        system_from({"nu": 5})
    with pytest.raises(ValueError, match="omega0 = 1000000000.0 is out of range"):
        system_from({"omega0": 1e9})
    with pytest.raises(ValueError, match="nu = 0.5 is out of range"):
        system_from({"nu": 0.5}, base=PAPER)
    with pytest.raises(ValueError, match="omega_abs/omega0"):
        system_from({"omega0": 10.0})  # the paper's ball far too slow for it
    with pytest.raises(ValueError, match="a structure must give f0 or f0_g or force_n"):
        structure_from({"omega0": 1.3, "nu": 0.05, "n_x": 0.03})
    with pytest.raises(ValueError, match="outside the range of a real structure"):
        structure_from(
            {"omega0": 1.3, "nu": 0.05, "n_x": 0.03, "f0_g": 0.03, "rbar": 500.0, "n_eta": 0.1}
        )


def test_the_old_entrances_are_gone_from_params():
    for name in ("system_from", "read_params_file", "load_params", "FILE_KEYS"):
        assert not hasattr(params, name), name
    assert bva_lib.system_from is bva_lib.design.structure.system_from
    assert bva_lib.structure_from is bva_lib.design.structure.structure_from


# ---------------------------------------------------------------------------- system_from


def test_system_from_changes_only_what_is_named():
    assert system_from() == PAPER and system_from({}) == PAPER
    assert system_from({"nu": 0.1}) == dataclasses.replace(PAPER, nu=0.1)
    assert system_from({"nu": 0.1}, base=PAPER) == dataclasses.replace(PAPER, nu=0.1)
    base = dataclasses.replace(PAPER, omega0=1.6)
    assert system_from({"rbar": 3.0}, base) == dataclasses.replace(base, rbar=3.0)
    assert system_from(None, base) == base
    assert system_from({}, base) == base


def test_system_from_keeps_the_absorber_where_structure_from_tunes_it():
    structure = {"omega0": 1.3, "nu": 0.05, "n_x": 0.03, "f0_g": 0.03}
    assert system_from(structure) == PAPER  # the paper's structure, the paper's absorber
    tuned = structure_from(structure).params
    assert (tuned.rbar, tuned.n_eta) != (PAPER.rbar, PAPER.n_eta)
    assert system_from({"rbar": tuned.rbar, "n_eta": tuned.n_eta}) == tuned


def test_system_from_takes_the_engineers_units():
    assert system_from({"damping_ratio": 0.05}, base=PAPER).n_x == pytest.approx(0.065)
    zeta = inputs.damping_ratio_from_log_decrement(0.1)
    assert system_from({"log_decrement": 0.1}).n_x == pytest.approx(zeta * 1.3)
    changed = system_from({"frequency_hz": 0.25}, base=PAPER)
    assert changed.omega0 == pytest.approx(2 * math.pi * 0.25) and changed.rbar == PAPER.rbar
    # a new frequency and a damping ratio: the ratio is of the new frequency
    both = system_from({"frequency_hz": 0.25, "damping_ratio": 0.02})
    assert both.n_x == pytest.approx(0.02 * 2 * math.pi * 0.25)
    assert system_from({"force_n": 6000, "modal_mass_kg": 2e5}).f0 == 0.03
    tower = system_from({"omega0_y": 1.4, "n_y": 0.014}, base=PAPER)
    assert tower.omega0_y == 1.4 and tower.n_y == 0.014
    tower = system_from({"damping_ratio_y": 0.02}, base=tower)
    assert tower.n_y == pytest.approx(0.028)
    with pytest.raises(ValueError, match="a damping ratio along y needs omega0_y"):
        system_from({"damping_ratio_y": 0.01}, base=PAPER)
    with pytest.raises(ValueError, match="a tuning method belongs to structure_from"):
        system_from({"tuning": "h2"}, base=PAPER)


def test_system_from_names_an_unknown_key():
    with pytest.raises(ValueError, match="unknown key 'colour'"):
        system_from({"nu": 0.1, "colour": "red"}, base=PAPER)
    with pytest.raises(ValueError, match="unknown key 'omgea0'; did you mean 'omega0'"):
        system_from({"omgea0": 1.3}, base=PAPER)


def test_system_from_refuses_two_units_of_one_quantity():
    with pytest.raises(ValueError, match="give the force once: f0 or f0_g, not both"):
        system_from({"f0": 0.3, "f0_g": 0.03}, base=PAPER)
    with pytest.raises(ValueError, match="give the damping once: n_x or damping_ratio, not"):
        system_from({"n_x": 0.03, "damping_ratio": 0.02}, base=PAPER)


def test_system_from_converts_f0_g_with_the_systems_g():
    assert system_from({"f0_g": 0.05}, base=PAPER).f0 == pytest.approx(0.05 * 9.81, rel=1e-15)
    assert system_from({"f0_g": 0.1, "g": 9.8}, base=PAPER).f0 == pytest.approx(0.98, rel=1e-15)
    assert system_from({"f0_g": 0}, base=PAPER).f0 == 0.0
    # the base's own g when none is named
    base = system_from({"g": 9.78}, base=PAPER)
    assert system_from({"f0_g": 0.05}, base=base).f0 == pytest.approx(0.05 * 9.78, rel=1e-15)
    for bad in (-0.1, math.nan, True, "0.1", 0.31):
        with pytest.raises(ValueError, match="f0_g"):
            system_from({"f0_g": bad}, base=PAPER)


def test_system_from_names_a_value_out_of_range():
    with pytest.raises(ValueError, match=r"rbar = -1.0 is out of range: need rbar > 0.001 m"):
        system_from({"rbar": -1.0}, base=PAPER)
    with pytest.raises(ValueError, match=r"Params.rbar = -1.0 is out of range: need Params.rbar"):
        dataclasses.replace(PAPER, rbar=-1.0)


def test_load_structure_names_the_file(tmp_path):
    path = tmp_path / "system.yaml"
    path.write_text("omega0: 1.3\nnu: 0.1\nn_x: 0.03\nf0_g: 0.05\n", encoding="utf-8")
    values, structure = load_structure(path)
    assert values == {"omega0": 1.3, "nu": 0.1, "n_x": 0.03, "f0_g": 0.05}
    assert structure.params.nu == 0.1 and structure.params.f0 == pytest.approx(0.05 * 9.81)
    path.write_text("omega0: 1.3\nnu: 0.1\nn_x: 0.03\nf0_g: 0.05\nrbar: -2\n", encoding="utf-8")
    with pytest.raises(ValueError, match=r"system.yaml: rbar = -2.0 is out of range"):
        load_structure(path)
    path.write_text("omega0: 1.3\nnu: 0.1\nn_x: 0.03\nf0_g: 0.5\n", encoding="utf-8")
    with pytest.raises(ValueError, match=r"system.yaml: f0_g = 0.5 is out of range"):
        load_structure(path)
