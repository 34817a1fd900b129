import dataclasses
import json
import math

import numpy as np
import pytest

from bva_lib import PAPER, Params, system_from
from bva_lib.faces import cli
from bva_lib.faces.widgets import SLIDERS, Explorer, slider_unit
from bva_lib.studies.design import AbsorberDesign
from bva_lib.system import validation
from bva_lib.system.params import field_info, load_params, units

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
    line = cli._system_line(PAPER)
    for name, unit in units().items():
        if getattr(PAPER, name) is None or name == "n_y":  # a carrier fixed in y: no y values
            assert f"{name} =" not in line
            continue
        assert f"{name} = {getattr(PAPER, name):g} {unit}".rstrip() in line
    tower = cli._system_line(dataclasses.replace(PAPER, omega0_y=1.3, n_y=0.03))
    assert "omega0_y = 1.3 rad/s" in tower and "n_y = 0.03 1/s" in tower
    options = {action.dest: action for action in cli._system_options()._actions}
    for name in units():
        info = field_info(name)
        assert info.description in options[name].help
        assert info.unit in options[name].help
    assert cli.main(["design", "--mass", "2e5", "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    assert document["units"] == {"density": "kg/m^3"} | units(AbsorberDesign)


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


# ---------------------------------------------------------------------------- system_from


def test_system_from_changes_only_what_is_named():
    assert system_from() == PAPER
    assert system_from({"nu": 0.1}) == dataclasses.replace(PAPER, nu=0.1)
    base = dataclasses.replace(PAPER, omega0=2.0)
    assert system_from({"rbar": 3.0}, base) == dataclasses.replace(base, rbar=3.0)
    assert system_from(None, base) == base


def test_system_from_names_an_unknown_key():
    with pytest.raises(ValueError, match="unknown parameter 'colour'"):
        system_from({"nu": 0.1, "colour": "red"})


def test_system_from_refuses_f0_and_f0_g_together():
    with pytest.raises(ValueError, match="f0 or f0_g, not both"):
        system_from({"f0": 0.3, "f0_g": 0.03})


def test_system_from_converts_f0_g_with_the_systems_g():
    assert system_from({"f0_g": 0.05}).f0 == pytest.approx(0.05 * 9.81, rel=1e-15)
    assert system_from({"f0_g": 0.1, "g": 10.0}).f0 == pytest.approx(1.0, rel=1e-15)
    assert system_from({"f0_g": 0}).f0 == 0.0
    for bad in (-0.1, math.nan, True, "0.1"):
        with pytest.raises(ValueError, match="f0_g"):
            system_from({"f0_g": bad})


def test_system_from_names_a_value_out_of_range():
    with pytest.raises(
        ValueError, match=r"Params.rbar = -1.0 is out of range: need Params.rbar > 0 m"
    ):
        system_from({"rbar": -1.0})


def test_load_params_names_the_file(tmp_path):
    path = tmp_path / "system.yaml"
    path.write_text("nu: 0.1\nf0_g: 0.05\n", encoding="utf-8")
    params = load_params(path)
    assert params.nu == 0.1 and params.f0 == pytest.approx(0.05 * 9.81)
    path.write_text("rbar: -2\n", encoding="utf-8")
    with pytest.raises(ValueError, match=r"system.yaml: Params.rbar"):
        load_params(path)


# ---------------------------------------------------------------------------- validation


@pytest.mark.parametrize("value", [True, False, np.bool_(True)])
def test_real_refuses_bools(value):
    with pytest.raises(ValueError, match=r"x must be a real number \(x >= 0\), got"):
        validation.real("x", value, low=0.0)


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf, np.float64("nan")])
def test_real_refuses_non_finite(value):
    with pytest.raises(ValueError, match="x = .* is out of range: need x finite"):
        validation.real("x", value)


@pytest.mark.parametrize("value", ["1.0", None, [1.0], 1j])
def test_real_refuses_non_numbers(value):
    with pytest.raises(ValueError, match="x must be a real number"):
        validation.real("x", value)


def test_real_accepts_numpy_and_int_as_float():
    for value in (np.float32(0.5), np.int64(2), 3, 0.25):
        result = validation.real("x", value)
        assert type(result) is float and result == float(value)


def test_real_open_and_closed_bounds():
    assert validation.real("x", 0, low=0.0) == 0.0
    assert validation.real("x", 1, high=1.0) == 1.0
    with pytest.raises(ValueError, match=r"x = 0.0 is out of range: need x > 0 m$"):
        validation.real("x", 0, low=0.0, low_open=True, unit="m")
    with pytest.raises(ValueError, match=r"need x >= 1 and < 2"):
        validation.real("x", 2.0, low=1.0, high=2.0, high_open=True)
    with pytest.raises(ValueError, match=r"need x >= 1 and < 2"):
        validation.real("x", 0.5, low=1.0, high=2.0, high_open=True)
    assert validation.real("x", 1.5, low=1.0, high=2.0, low_open=True, high_open=True) == 1.5


def test_count_rules():
    assert validation.count("n", 3) == 3 and type(validation.count("n", np.int64(3))) is int
    assert validation.count("n", 5, minimum=1, maximum=5) == 5
    for bad in (True, 3.0, "3", None):
        with pytest.raises(ValueError, match="n must be an integer >= 0"):
            validation.count("n", bad)
    with pytest.raises(ValueError, match=r"n = 0 is out of range: need n >= 1$"):
        validation.count("n", 0, minimum=1)
    with pytest.raises(ValueError, match=r"n = 6 is out of range: need n >= 1 and <= 5"):
        validation.count("n", 6, minimum=1, maximum=5)


def test_choice_lists_what_is_allowed():
    assert validation.choice("method", "h2", ("h2", "minimax")) == "h2"
    with pytest.raises(ValueError, match="method must be one of h2, minimax; got 'best'"):
        validation.choice("method", "best", ("h2", "minimax"))


def test_frequencies_rules():
    np.testing.assert_array_equal(validation.frequencies("omega", 1.3), [1.3])
    np.testing.assert_array_equal(validation.frequencies("omega", [0, 1], allow_zero=True), [0, 1])
    for bad in ([0.0, 1.0], [], [[1.0, 2.0]], [1.0, math.nan], [True], ["1.0"], -1.0):
        with pytest.raises(ValueError, match="omega must be a non-empty 1-D array"):
            validation.frequencies("omega", bad)


def test_reals_keeps_the_shape_and_the_rules():
    array = validation.reals("a", [[0.0, 1.0], [2.0, 3.0]], low=0.0, high=np.pi, high_open=True)
    assert array.shape == (2, 2) and array.dtype == float
    assert validation.reals("a", 0.5).ndim == 0
    for bad in ([0.0, np.pi], [-1.0], [True], "x", [1.0, math.inf]):
        with pytest.raises(ValueError, match=r"a must hold finite real numbers \(a >= 0"):
            validation.reals("a", bad, low=0.0, high=np.pi, high_open=True, unit="rad")


def test_band_rules():
    assert validation.band("band", (1, 2.5)) == (1.0, 2.5)
    assert validation.band("band", np.array([0.5, 0.6])) == (0.5, 0.6)
    for bad in ((2.0, 1.0), (0.0, 1.0), (1.0, 1.0), (1.0, math.inf), (True, 2.0), (1.0,), 1.0):
        with pytest.raises(ValueError, match=r"band must be \(low, high\) with 0 < low < high"):
            validation.band("band", bad)


def test_absorber_needs_a_ball():
    assert validation.absorber("tuning", PAPER) is PAPER
    with pytest.raises(ValueError, match="tuning needs an absorber: Params.nu must be > 0"):
        validation.absorber("tuning", dataclasses.replace(PAPER, nu=0.0))
