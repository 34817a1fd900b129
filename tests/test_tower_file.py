"""Tower files (bva_lib.design.tower_file): the examples read, the wall's mass by hand,
and every refusal naming the file and the key."""

import copy
import math
from pathlib import Path

import pytest
import yaml

from bva_lib.design import tower_file
from bva_lib.design.tower_file import read_tower, tower_from

ROOT = Path(__file__).resolve().parent.parent
TOWERS = ROOT / "examples" / "towers"
EXAMPLES = sorted(TOWERS.glob("*.yaml"))

BASE = {
    "name": "a test chimney",
    "design_life_years": 50,
    "tower": {
        "frequency_hz": 0.5,
        "log_decrement": 0.015,
        "shape": "circular",
        "density_kg_m3": 7850,
        "sections": [
            {"top_m": 20, "outer_diameter_m": 3.6, "wall_thickness_m": 0.018},
            {"top_m": 60, "outer_diameter_m": 3.2, "mass_per_m_kg": 1400},
        ],
        "top_mass_kg": 500,
    },
    "site": {
        "terrain_category": "II",
        "basic_wind_speed_m_s": 26,
        "earthquake": {"record": "Kobe", "pga_m_s2": 2.0},
    },
    "criteria": {
        "comfort_acceleration_m_s2": 0.15,
        "comfort_source": "ISO 10137",
        "stroke_limit_m": 0.8,
    },
    "absorber": {"mass_ratio": 0.02, "lining": "steel on steel"},
}


def edited(change):
    data = copy.deepcopy(BASE)
    change(data)
    return data


def refusal(tmp_path, data=None, text=None):
    """Write a tower file and read it: the one-line refusal (a ValueError) it gives."""
    path = tmp_path / "bad tower.yaml"
    path.write_text(text if text is not None else yaml.safe_dump(data), encoding="utf-8")
    with pytest.raises(ValueError) as info:
        read_tower(path)
    message = str(info.value)
    assert str(path) in message
    assert "\n" not in message
    return message


def test_the_base_of_these_tests_is_a_valid_file(tmp_path):
    path = tmp_path / "good.yaml"
    path.write_text(yaml.safe_dump(BASE), encoding="utf-8")
    spec = read_tower(path)
    assert spec.name == "a test chimney"
    assert spec.mode.frequency_hz == 0.5
    assert spec.site.earthquake_record == "Kobe"


# ------------------------------------------------------------- the examples


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_the_example_files_read(path):
    spec = read_tower(path)
    assert spec.name
    assert spec.mode.frequency_hz > 0
    assert 0 < spec.mode.damping_ratio < 0.2
    assert spec.criteria.stroke_limit > 0
    assert spec.site.basic_wind_speed > 0


def test_the_three_examples_are_there():
    assert {p.stem for p in EXAMPLES} == {"lattice_mast", "steel_chimney", "tv_tower"}


def raw(path):
    """The file as plain YAML, to compare the reader with."""
    return yaml.safe_load(path.read_text(encoding="utf-8"))


def test_the_tv_tower_as_written():
    path = TOWERS / "tv_tower.yaml"
    data = raw(path)
    spec = read_tower(path)
    assert spec.name == data["name"]
    assert spec.mode.frequency_hz == data["tower"]["frequency_hz"]
    assert spec.mode.damping_ratio == data["tower"]["damping_ratio"]
    assert spec.mode.shape == "circular"
    tower = spec.mode.tower
    sections = data["tower"]["sections"]
    assert list(tower.tops) == [s["top_m"] for s in sections]
    assert list(tower.widths) == [s["outer_diameter_m"] for s in sections]
    assert list(tower.masses) == [s["mass_per_m_kg"] for s in sections]
    assert list(tower.drag_coefficients) == [s.get("drag_coefficient", 0.7) for s in sections]
    assert tower.top_mass == data["tower"].get("top_mass_kg", 0.0)
    site = data["site"]
    assert spec.site.terrain_category == "II"
    assert spec.site.roughness_length == 0.05  # EN 1991-1-4 Table 4.1
    assert spec.site.basic_wind_speed == site["basic_wind_speed_m_s"]
    assert spec.site.serviceability_years == site["serviceability_return_period_years"]
    assert spec.site.ultimate_years == site["ultimate_return_period_years"]
    assert spec.site.earthquake_record == site["earthquake"]["record"]
    assert spec.site.earthquake_pga == site["earthquake"]["pga_m_s2"]
    criteria = data["criteria"]
    assert spec.criteria.comfort_acceleration == criteria["comfort_acceleration_m_s2"]
    assert spec.criteria.comfort_source == criteria["comfort_source"]
    assert spec.criteria.stroke_limit == criteria["stroke_limit_m"]
    assert spec.criteria.vortex_amplitude_limit == criteria.get("vortex_amplitude_limit_m")
    absorber = data["absorber"]
    assert spec.absorber.mass_ratio == absorber["mass_ratio"]
    assert spec.absorber.ball_mass_kg is None
    assert spec.absorber.space_diameter_m == absorber["space_diameter_m"]
    assert spec.absorber.contact_yield_strength_mpa == absorber["contact_yield_strength_mpa"]
    assert spec.design_life_years == data["design_life_years"]


def test_the_steel_chimneys_wall_masses_and_decrement():
    """A circular wall of D, t and density rho weighs rho pi (D^2 - (D - 2t)^2) / 4 per
    metre; the decrement delta is the damping ratio delta / sqrt(4 pi^2 + delta^2)."""
    path = TOWERS / "steel_chimney.yaml"
    data = raw(path)["tower"]
    spec = read_tower(path)
    rho = data["density_kg_m3"]
    walls = [(s["outer_diameter_m"], s["wall_thickness_m"]) for s in data["sections"]]
    expected = [rho * math.pi * (d * d - (d - 2 * t) ** 2) / 4 for d, t in walls]
    assert list(spec.mode.tower.masses) == pytest.approx(expected, rel=1e-12)
    # the thin-wall check: pi D t rho to within t / D
    for mass, (d, t) in zip(spec.mode.tower.masses, walls, strict=True):
        assert mass == pytest.approx(rho * math.pi * d * t, rel=1.01 * t / d)
    assert list(spec.mode.tower.tops) == [s["top_m"] for s in data["sections"]]
    assert list(spec.mode.tower.drag_coefficients) == [
        s.get("drag_coefficient", 0.7)
        for s in data["sections"]  # 0.7 the default
    ]
    assert spec.mode.tower.top_mass == data["top_mass_kg"]
    delta = data["log_decrement"]
    assert spec.mode.damping_ratio == pytest.approx(delta / (2 * math.pi), rel=1e-4)
    assert spec.mode.damping_ratio == pytest.approx(
        delta / math.sqrt(4 * math.pi**2 + delta**2), rel=1e-12
    )


def test_the_lattice_mast_gives_its_mode_directly():
    path = TOWERS / "lattice_mast.yaml"
    data = raw(path)
    mode = read_tower(path).mode
    assert mode.tower is None
    assert mode.shape == data["tower"]["shape"]
    for key in ("modal_mass_kg", "height_m", "width_m", "drag_area_m2"):
        # float(): plain YAML 1.1 reads 4.5e4 (no sign in the exponent) as a text
        assert getattr(mode, key) == float(data["tower"][key])
    assert mode.equivalent_mass_per_m_kg == data["tower"]["equivalent_mass_per_m_kg"]
    assert mode.damping_ratio == data["tower"]["damping_ratio"]
    spec = read_tower(path)
    assert spec.site.roughness_length == tower_file.TERRAIN[data["site"]["terrain_category"]]
    assert spec.site.earthquake_record is None


def test_a_square_wall_and_the_default_density(tmp_path):
    data = edited(lambda d: d["tower"].update(shape="square"))
    del data["tower"]["density_kg_m3"]
    path = tmp_path / "square.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    masses = read_tower(path).mode.tower.masses
    b, t = 3.6, 0.018
    assert masses[0] == pytest.approx(7850.0 * (b * b - (b - 2 * t) ** 2), rel=1e-12)
    assert masses[1] == 1400.0


def test_a_wall_of_half_the_diameter_is_a_solid_shaft():
    data = edited(lambda d: d["tower"]["sections"][0].update(wall_thickness_m=1.8))
    masses = tower_from(data, "solid.yaml").mode.tower.masses
    assert masses[0] == pytest.approx(7850.0 * math.pi * 3.6**2 / 4, rel=1e-12)


def test_the_defaults():
    data = edited(lambda d: d.pop("design_life_years"))
    del data["site"]["terrain_category"]
    spec = tower_from(data, "defaults.yaml")
    assert spec.design_life_years == 50
    assert spec.site.terrain_category == "II"
    assert spec.site.serviceability_years == 1
    assert spec.site.ultimate_years == 50
    assert spec.absorber.material == "steel"
    assert spec.absorber.tuning == "minimax"
    assert tower_file.TERRAIN == {"0": 0.003, "I": 0.01, "II": 0.05, "III": 0.3, "IV": 1.0}


# ------------------------------------------------------------- refusals


def test_an_empty_file(tmp_path):
    message = refusal(tmp_path, text="")
    assert "empty" in message


def test_a_comment_only_file(tmp_path):
    refusal(tmp_path, text="# nothing here\n")


def test_a_list(tmp_path):
    message = refusal(tmp_path, text="- tower\n- site\n")
    assert "list" in message


def test_a_duplicate_key(tmp_path):
    text = yaml.safe_dump(BASE) + "name: again\n"
    message = refusal(tmp_path, text=text)
    assert "name" in message


def test_an_unknown_key_with_the_nearest(tmp_path):
    data = edited(lambda d: d.update(nmae="x"))
    message = refusal(tmp_path, data)
    assert "nmae" in message
    assert "did you mean 'name'" in message


def test_an_unknown_nested_key_with_the_nearest(tmp_path):
    def change(d):
        d["tower"]["frequncy_hz"] = d["tower"].pop("frequency_hz")

    message = refusal(tmp_path, edited(change))
    assert "tower.frequncy_hz" in message
    assert "did you mean 'frequency_hz'" in message


@pytest.mark.parametrize(
    "block, key, nearest",
    [
        ("site", "terrain_categroy", "terrain_category"),
        ("criteria", "stroke_limit", "stroke_limit_m"),
        ("absorber", "mass_ration", "mass_ratio"),
    ],
)
def test_unknown_keys_in_each_block(tmp_path, block, key, nearest):
    message = refusal(tmp_path, edited(lambda d: d[block].update({key: 1})))
    assert f"{block}.{key}" in message
    assert repr(nearest) in message


def test_an_unknown_key_in_a_section(tmp_path):
    def change(d):
        d["tower"]["sections"][1]["mass_per_m"] = d["tower"]["sections"][1].pop("mass_per_m_kg")

    message = refusal(tmp_path, edited(change))
    assert "tower.sections[1].mass_per_m" in message
    assert "mass_per_m_kg" in message


def test_an_unknown_key_in_the_earthquake(tmp_path):
    message = refusal(tmp_path, edited(lambda d: d["site"]["earthquake"].update(pga=2.0)))
    assert "site.earthquake.pga" in message


@pytest.mark.parametrize(
    "path, key",
    [
        (("tower", "log_decrement"), "tower.log_decrement"),
        (("site", "basic_wind_speed_m_s"), "site.basic_wind_speed_m_s"),
        (("absorber", "lining"), "absorber.lining"),
        (("name",), "name"),
    ],
)
def test_a_null_value(tmp_path, path, key):
    def change(d):
        target = d
        for part in path[:-1]:
            target = target[part]
        target[path[-1]] = None

    message = refusal(tmp_path, edited(change))
    assert key in message
    assert "null" in message


@pytest.mark.parametrize("value", [-0.2, 0.0, "abc", "0.5", True, [0.5], float("nan")])
def test_a_bad_frequency(tmp_path, value):
    message = refusal(tmp_path, edited(lambda d: d["tower"].update(frequency_hz=value)))
    assert "tower.frequency_hz" in message


def test_a_missing_frequency(tmp_path):
    message = refusal(tmp_path, edited(lambda d: d["tower"].pop("frequency_hz")))
    assert "frequency_hz" in message


def test_both_damping_ratio_and_log_decrement(tmp_path):
    message = refusal(tmp_path, edited(lambda d: d["tower"].update(damping_ratio=0.01)))
    assert "damping_ratio" in message
    assert "log_decrement" in message


def test_neither_damping_ratio_nor_log_decrement(tmp_path):
    message = refusal(tmp_path, edited(lambda d: d["tower"].pop("log_decrement")))
    assert "damping_ratio" in message
    assert "log_decrement" in message


@pytest.mark.parametrize("value", [0.0, -0.01, 5.0])
def test_a_bad_log_decrement(tmp_path, value):
    message = refusal(tmp_path, edited(lambda d: d["tower"].update(log_decrement=value)))
    assert "tower.log_decrement" in message


def test_sections_not_increasing(tmp_path):
    message = refusal(tmp_path, edited(lambda d: d["tower"]["sections"][1].update(top_m=20)))
    assert "tower.sections" in message
    assert "top_m" in message


def test_sections_not_a_list(tmp_path):
    message = refusal(tmp_path, edited(lambda d: d["tower"].update(sections={"top_m": 5})))
    assert "tower.sections" in message


def test_a_section_without_width(tmp_path):
    message = refusal(
        tmp_path, edited(lambda d: d["tower"]["sections"][0].pop("outer_diameter_m"))
    )
    assert "tower.sections[0]" in message
    assert "outer_diameter_m" in message


def test_a_section_without_mass(tmp_path):
    message = refusal(tmp_path, edited(lambda d: d["tower"]["sections"][1].pop("mass_per_m_kg")))
    assert "tower.sections[1]" in message
    assert "wall_thickness_m" in message
    assert "mass_per_m_kg" in message


def test_a_section_with_two_masses(tmp_path):
    message = refusal(
        tmp_path, edited(lambda d: d["tower"]["sections"][1].update(wall_thickness_m=0.01))
    )
    assert "tower.sections[1]" in message
    assert "wall_thickness_m" in message


def test_a_section_without_its_top(tmp_path):
    message = refusal(tmp_path, edited(lambda d: d["tower"]["sections"][0].pop("top_m")))
    assert "tower.sections[0]" in message
    assert "top_m" in message


def test_a_wall_thicker_than_half_the_diameter(tmp_path):
    message = refusal(
        tmp_path, edited(lambda d: d["tower"]["sections"][0].update(wall_thickness_m=1.81))
    )
    assert "tower.sections[0].wall_thickness_m" in message


def test_both_sections_and_modal_mass(tmp_path):
    message = refusal(tmp_path, edited(lambda d: d["tower"].update(modal_mass_kg=1e5)))
    assert "modal_mass_kg" in message
    assert "sections" in message


def test_a_direct_mode_missing_a_key(tmp_path):
    def change(d):
        d["tower"] = {
            "frequency_hz": 0.9,
            "damping_ratio": 0.008,
            "modal_mass_kg": 4.5e4,
            "height_m": 120,
            "width_m": 1.8,
            "drag_area_m2": 60,
        }

    message = refusal(tmp_path, edited(change))
    assert "equivalent_mass_per_m_kg" in message


def test_density_without_sections(tmp_path):
    def change(d):
        d["tower"] = {
            "frequency_hz": 0.9,
            "damping_ratio": 0.008,
            "density_kg_m3": 7850,
            "modal_mass_kg": 4.5e4,
            "height_m": 120,
            "width_m": 1.8,
            "drag_area_m2": 60,
            "equivalent_mass_per_m_kg": 350,
        }

    message = refusal(tmp_path, edited(change))
    assert "tower.density_kg_m3" in message


def test_an_unknown_shape(tmp_path):
    message = refusal(tmp_path, edited(lambda d: d["tower"].update(shape="hexagonal")))
    assert "tower.shape" in message


@pytest.mark.parametrize("category", ["V", "2", "ii", 2])
def test_an_unknown_terrain_category(tmp_path, category):
    message = refusal(tmp_path, edited(lambda d: d["site"].update(terrain_category=category)))
    assert "site.terrain_category" in message


def test_an_unknown_lining(tmp_path):
    message = refusal(tmp_path, edited(lambda d: d["absorber"].update(lining="rubber on ice")))
    assert "absorber.lining" in message


def test_an_unknown_material(tmp_path):
    message = refusal(tmp_path, edited(lambda d: d["absorber"].update(material="gold")))
    assert "absorber.material" in message


def test_an_unknown_record(tmp_path):
    message = refusal(
        tmp_path, edited(lambda d: d["site"]["earthquake"].update(record="San_Andreas"))
    )
    assert "site.earthquake.record" in message


def test_an_earthquake_without_record(tmp_path):
    message = refusal(tmp_path, edited(lambda d: d["site"]["earthquake"].pop("record")))
    assert "site.earthquake" in message
    assert "record" in message


@pytest.mark.parametrize("ratio", [0.0005, 0.31, 0.0, -0.02, 1.0])
def test_a_mass_ratio_out_of_range(tmp_path, ratio):
    message = refusal(tmp_path, edited(lambda d: d["absorber"].update(mass_ratio=ratio)))
    assert "absorber.mass_ratio" in message


@pytest.mark.parametrize("ratio", [0.001, 0.3])
def test_the_mass_ratios_range_is_closed(ratio):
    data = edited(lambda d: d["absorber"].update(mass_ratio=ratio))
    assert tower_from(data, "edge.yaml").absorber.mass_ratio == ratio


def test_both_mass_ratio_and_ball_mass(tmp_path):
    message = refusal(tmp_path, edited(lambda d: d["absorber"].update(ball_mass_kg=5000)))
    assert "mass_ratio" in message
    assert "ball_mass_kg" in message


def test_neither_mass_ratio_nor_ball_mass(tmp_path):
    message = refusal(tmp_path, edited(lambda d: d["absorber"].pop("mass_ratio")))
    assert "mass_ratio" in message
    assert "ball_mass_kg" in message


@pytest.mark.parametrize("block", ["tower", "site", "criteria", "absorber"])
def test_a_missing_block(tmp_path, block):
    message = refusal(tmp_path, edited(lambda d: d.pop(block)))
    assert block in message


def test_a_block_that_is_not_a_mapping(tmp_path):
    message = refusal(tmp_path, edited(lambda d: d.update(site=[1, 2])))
    assert "site" in message
    assert "list" in message


def test_a_missing_criterion(tmp_path):
    message = refusal(tmp_path, edited(lambda d: d["criteria"].pop("stroke_limit_m")))
    assert "stroke_limit_m" in message


def test_an_unreadable_file(tmp_path):
    missing = tmp_path / "no such tower.yaml"
    with pytest.raises(ValueError, match="no such tower.yaml"):
        read_tower(missing)


def test_tower_from_names_where():
    with pytest.raises(ValueError, match=r"^my place: .*tower\.frequency_hz"):
        tower_from(edited(lambda d: d["tower"].update(frequency_hz=-1)), "my place")


def test_a_structure_file_given_as_a_tower_file_says_so(tmp_path):
    path = tmp_path / "structure.yaml"
    path.write_text("omega0: 0.85\nnu: 0.03\nn_x: 0.012\nf0_g: 0.012\n")
    with pytest.raises(ValueError, match="a structure file .give it to --params."):
        read_tower(path)


def test_a_lining_by_a_part_of_its_name_gets_the_pair_suggested(tmp_path):
    text = (ROOT / "examples" / "towers" / "tv_tower.yaml").read_text()
    path = tmp_path / "tower.yaml"
    path.write_text(text.replace("lining: steel on steel", "lining: teflon"))
    with pytest.raises(ValueError, match="did you mean 'Teflon on Teflon'"):
        read_tower(path)
