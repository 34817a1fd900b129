"""A tower's design basis (bva_lib.design.design_basis) and ``bva design --tower``: the TV
tower's figures from closed forms, the JSON contract, the exit statuses and the printable
page. EN 1991-1-4's wind, worked by hand, is in test_design_cases.py."""

import base64
import contextlib
import html
import io
import json
import math
import re
import subprocess
import time
from pathlib import Path

import pytest
import yaml
from test_design_cases import hand_c_prob
from test_vortex import hand_clat0, hand_kw, hand_lj, hand_method_two

from bva_lib.cli import main
from bva_lib.design import design_basis
from bva_lib.design.design_basis import (
    design_tower,
    design_tower_file,
)
from bva_lib.design.tower_file import tower_from

ROOT = Path(__file__).resolve().parent.parent
BVA = ROOT / ".venv" / "bin" / "bva"
TOWERS = ROOT / "examples" / "towers"
TV = TOWERS / "tv_tower.yaml"
CHIMNEY = TOWERS / "steel_chimney.yaml"
G = 9.81


def raw(path):
    return yaml.safe_load(path.read_text(encoding="utf-8"))


# ------------------------------------------------------------- the TV tower's design


@pytest.fixture(scope="module")
def tv():
    return design_tower_file(TV)


@pytest.fixture(scope="module")
def tv_file():
    return raw(TV)


def case(basis, start):
    return next(c for c in basis.load_cases if c.name.startswith(start))


@pytest.mark.slow
def test_the_json_contract(tv):
    data = tv.as_dict()
    assert {"name", "passed", "absorber", "load_cases", "checks", "alternatives"} <= set(data)
    assert {"rbar_m", "n_eta_per_s", "ball_mass_kg", "ball_radius_m", "cavity_radius_m"} <= set(
        data["absorber"]
    )
    names = [c["name"] for c in data["load_cases"]]
    assert len(names) == 4
    assert any(n.startswith("serviceability wind") for n in names)
    assert any(n.startswith("ultimate wind") for n in names)
    assert any(n.startswith("vortex shedding") for n in names)
    assert any(n.startswith("earthquake") for n in names)
    assert data["checks"]
    for check in data["checks"]:
        assert {"name", "value", "limit", "unit", "passed", "load_case"} <= set(check)
        assert isinstance(check["passed"], bool)
    assert [a["name"] for a in data["alternatives"]] == [
        "ball absorber",
        "pendulum TMD",
        "spring TMD",
    ]
    assert data["passed"] == all(c["passed"] for c in data["checks"])
    json.dumps(data)  # plain data


@pytest.mark.slow
def test_passed_is_every_check(tv):
    assert tv.passed == all(c.passed for c in tv.checks)
    assert tv.passed  # the TV tower's design holds


@pytest.mark.slow
def test_the_absorber_is_tuned_near_the_towers_frequency(tv, tv_file):
    omega_t = 2 * math.pi * tv_file["tower"]["frequency_hz"]
    assert omega_t == pytest.approx(2 * math.pi * 0.207, rel=1e-12)
    omega_a = math.sqrt(G / (1.4 * tv.absorber["rbar_m"]))
    assert abs(omega_a / omega_t - 1) < 0.15


@pytest.mark.slow
def test_the_modal_mass_and_the_ball_mass(tv, tv_file):
    """A uniform cantilever (36000 kg/m over 170 m) has the modal mass m H / 4, its
    equivalent mass per unit length (F.4) is m, and the ball is the mass ratio of it."""
    (section,) = tv_file["tower"]["sections"]
    m, h = section["mass_per_m_kg"], section["top_m"]
    assert m * h / 4 == pytest.approx(1.53e6, rel=1e-12)
    assert tv.tower["modal_mass_kg"] == pytest.approx(m * h / 4, rel=1e-6)
    assert tv.tower["equivalent_mass_per_m_kg"] == pytest.approx(m, rel=1e-6)
    nu = tv_file["absorber"]["mass_ratio"]
    assert tv.absorber["mass_ratio"] == nu
    assert tv.absorber["ball_mass_kg"] == pytest.approx(nu * m * h / 4, rel=1e-6)
    radius = (3 * tv.absorber["ball_mass_kg"] / (4 * math.pi * 7850)) ** (1 / 3)
    assert tv.absorber["ball_radius_m"] == pytest.approx(radius, rel=1e-12)
    assert tv.absorber["cavity_radius_m"] == pytest.approx(
        tv.absorber["rbar_m"] + radius, rel=1e-12
    )


@pytest.mark.slow
def test_the_site_and_the_wind_cases(tv, tv_file):
    site = tv_file["site"]
    v_b = site["basic_wind_speed_m_s"]
    u_10 = 0.19 * math.log(10 / 0.05) * v_b
    assert tv.site["mean_speed_10_m_s"] == pytest.approx(u_10, rel=1e-12)
    sls = case(tv, "serviceability wind")
    uls = case(tv, "ultimate wind")
    t_s, t_u = site["serviceability_return_period_years"], site["ultimate_return_period_years"]
    assert sls.value("mean_speed_10") == pytest.approx(hand_c_prob(t_s) * u_10, rel=1e-9)
    assert uls.value("mean_speed_10") == pytest.approx(hand_c_prob(t_u) * u_10, rel=1e-9)


@pytest.mark.slow
def test_the_vortex_case_by_hand(tv, tv_file):
    """b = 10 m, n = 0.207 Hz, St = 0.18: v_crit = 11.5 m/s; the bare tower's amplitudes
    by Annex E's methods worked by hand."""
    vortex = case(tv, "vortex shedding")
    b, n, st = 10.0, tv_file["tower"]["frequency_hz"], 0.18
    assert vortex.value("critical_speed") == pytest.approx(b * n / st, rel=1e-9)
    assert vortex.value("critical_speed") == pytest.approx(11.5, rel=1e-9)
    re = b * (b * n / st) / 15e-6
    assert vortex.value("reynolds") == pytest.approx(re, rel=1e-9)
    delta = 2 * math.pi * tv_file["tower"]["damping_ratio"]  # F.5
    m_e = 36000.0
    sc = 2 * delta * m_e / (1.25 * b * b)
    assert vortex.value("scruton_bare") == pytest.approx(sc, rel=1e-6)
    h = 170.0
    top = tv.site["top_speed_m_s"]
    assert b * n / st / top <= 0.83  # c_lat = c_lat,0 (Table E.3)
    c_lat = hand_clat0(re)

    def gap(y):
        return y - b * 0.13 * hand_kw(hand_lj(y / b), h / b) * c_lat / (st * st * sc)

    from scipy.optimize import brentq

    method_1 = brentq(gap, 1e-9, 10 * b, xtol=1e-14)
    assert vortex.value("amplitude_method_1_bare") == pytest.approx(method_1, rel=1e-6)
    method_2, _ = hand_method_two(b, h, st, sc, m_e, k_a=1.0)  # Re > 1e6: K_a = 1
    assert vortex.value("amplitude_method_2_bare") == pytest.approx(method_2, rel=1e-6)
    # the absorber's damping lowers both
    assert vortex.value("amplitude_method_1") < vortex.value("amplitude_method_1_bare")
    assert vortex.value("amplitude_method_2") < vortex.value("amplitude_method_2_bare")
    assert vortex.value("log_decrement_with_absorber") > delta


@pytest.mark.slow
def test_the_pendulums_length_is_g_over_its_frequency_squared(tv):
    """The TMDs keep the ball's equivalent mass ratio mu = (5 nu / 7) / (1 + 2 nu / 7) and
    frequency ratio f = omega_a / omega_p, omega_p = omega0 / sqrt(1 + 2 nu / 7) (the
    rotational inertia moves 2/7 of the ball onto the carrier), on the bare tower: the
    pendulum's frequency is omega_t = f omega0 and its length g / omega_t^2."""
    nu, rbar = tv.absorber["mass_ratio"], tv.absorber["rbar_m"]
    share = 1 + 2 * nu / 7
    omega0 = 2 * math.pi * tv.tower["frequency_hz"]
    omega_a = math.sqrt(tv.params.g / (1.4 * rbar))
    f = omega_a / (omega0 / math.sqrt(share))
    omega_t = f * omega0
    length = tv.params.g / omega_t**2
    assert length == pytest.approx(1.4 * rbar / share, rel=1e-12)
    pendulum = next(a for a in tv.alternatives if a.name == "pendulum TMD")
    shown = re.search(r"length g/ω_t² = ([0-9.]+) m", pendulum.space)
    assert shown, pendulum.space
    assert float(shown.group(1)) == pytest.approx(length, rel=5e-3)
    assert pendulum.moving_mass_kg == pytest.approx(
        (5 * nu / 7) / share * tv.tower["modal_mass_kg"], rel=1e-9
    )
    ball = next(a for a in tv.alternatives if a.name == "ball absorber")
    assert ball.moving_mass_kg == pytest.approx(tv.absorber["ball_mass_kg"], rel=1e-12)


@pytest.mark.slow
def test_each_check_compares_its_value_with_its_limit(tv):
    cases = {c.name for c in tv.load_cases}
    for check in tv.checks:
        held = check.value <= check.limit if check.sense == "<=" else check.value >= check.limit
        assert check.passed == (math.isfinite(check.value) and held), check.name
        assert check.load_case in cases or check.load_case == "none of the cases"


@pytest.mark.slow
def test_a_tower_whose_critical_speed_is_beyond_the_climate():
    """The steel chimney made stiff (3 Hz): v_crit = 3.2 3 / 0.18 = 53 m/s, above
    1.25 v_m at the top, so no lock-in (EN 1991-1-4 E.1.2(2)) and c_lat = 0."""
    data = raw(CHIMNEY)
    data["tower"]["frequency_hz"] = 3.0
    basis = design_tower(tower_from(data, "stiff.yaml"), realisations=2, robustness=False)
    vortex = case(basis, "vortex shedding")
    assert vortex.value("critical_speed") > 1.25 * basis.site["top_speed_m_s"]
    assert vortex.value("amplitude_method_1_bare") == 0.0
    assert vortex.value("amplitude_method_1") <= 1e-6 * 3.2


# ------------------------------------------------------------- the command line


def run_cli(*argv):
    """``bva`` in-process: its exit status, stdout and stderr."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = main(list(argv))
    return status, out.getvalue(), err.getvalue()


@pytest.fixture(scope="module")
def tv_cli(tmp_path_factory):
    page = tmp_path_factory.mktemp("page") / "tv tower.html"
    status, out, err = run_cli("design", "--tower", str(TV), "--json", "--html", str(page))
    return status, out, err, page


@pytest.fixture(scope="module")
def chimney_cli():
    return run_cli("design", "--tower", str(CHIMNEY), "--json")


@pytest.mark.slow
def test_the_cli_passes_the_tv_tower(tv_cli, tv):
    status, out, err, _ = tv_cli
    data = json.loads(out)
    assert data["command"] == "design"
    assert status == 0
    assert data["passed"] is True
    assert {"rbar_m", "n_eta_per_s", "ball_mass_kg", "ball_radius_m", "cavity_radius_m"} <= set(
        data["absorber"]
    )
    assert len(data["load_cases"]) == 4
    assert [a["name"] for a in data["alternatives"]] == [
        "ball absorber",
        "pendulum TMD",
        "spring TMD",
    ]
    # the same design as the library's (the same seed)
    assert [c["name"] for c in data["checks"]] == [c.name for c in tv.checks]
    assert [c["passed"] for c in data["checks"]] == [c.passed for c in tv.checks]
    assert data["absorber"]["rbar_m"] == pytest.approx(tv.absorber["rbar_m"], rel=1e-12)


@pytest.mark.slow
def test_the_cli_fails_the_steel_chimney(chimney_cli):
    status, out, err = chimney_cli
    data = json.loads(out)
    assert status == 1
    assert data["passed"] is False
    assert not all(c["passed"] for c in data["checks"])
    for check in data["checks"]:
        assert {"name", "value", "limit", "unit", "passed", "load_case"} <= set(check)


@pytest.mark.slow
def test_the_page(tv_cli, tv):
    *_, page = tv_cli
    text = page.read_text(encoding="utf-8")
    assert "Design basis" in text
    for check in tv.checks:
        assert html.escape(check.name) in text, check.name
    found = re.search(r'src="data:image/png;base64,([A-Za-z0-9+/=]+)"', text)
    assert found
    assert base64.b64decode(found.group(1)).startswith(b"\x89PNG\r\n\x1a\n")


BAD_FILES = (
    "empty",
    "a list",
    "a negative frequency",
    "a non-numeric frequency",
    "an unknown key",
)


def bad_file(tmp_path, kind):
    text = TV.read_text(encoding="utf-8")
    edits = {
        "empty": "",
        "a list": "- tower\n- site\n",
        "a negative frequency": re.sub(r"frequency_hz: [0-9.]+", "frequency_hz: -0.2", text),
        "a non-numeric frequency": re.sub(r"frequency_hz: [0-9.]+", "frequency_hz: abc", text),
        "an unknown key": text.replace("\nname:", "\nnmae:"),
    }
    assert edits[kind] != text
    path = tmp_path / f"{kind.replace(' ', '_')}.yaml"
    path.write_text(edits[kind], encoding="utf-8")
    return path


@pytest.mark.parametrize("kind", BAD_FILES)
def test_a_bad_tower_file_exits_2_at_once(tmp_path, kind):
    path = bad_file(tmp_path, kind)
    start = time.perf_counter()
    status, out, err = run_cli("design", "--tower", str(path), "--json")
    assert time.perf_counter() - start < 5.0
    assert status == 2
    assert out == ""
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("bva: error: ")
    assert str(path) in lines[0]


@pytest.mark.slow
def test_a_bad_tower_file_in_a_process(tmp_path):
    path = bad_file(tmp_path, "a negative frequency")
    start = time.perf_counter()
    done = subprocess.run(
        [str(BVA), "design", "--tower", str(path), "--json"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert time.perf_counter() - start < 5.0
    assert done.returncode == 2
    assert done.stdout == ""
    lines = done.stderr.splitlines()
    assert len(lines) == 1, done.stderr
    assert str(path) in lines[0]
    assert "tower.frequency_hz" in lines[0]


@pytest.mark.parametrize(
    "argv, words",
    [
        (("design", "--tower", str(TV), "--nu", "0.1"), "--nu"),
        (("design", "--tower", str(TV), "--material", "lead"), "--material"),
        (("design", "--html", "page.html"), "--tower"),
        (("design", "--realisations", "8"), "--tower"),
    ],
)
def test_options_that_do_not_go_with_tower(argv, words):
    start = time.perf_counter()
    status, out, err = run_cli(*argv)
    assert time.perf_counter() - start < 5.0
    assert status == 2
    assert out == ""
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert words in lines[0]


def test_an_unwritable_page_exits_2_before_any_work(monkeypatch):
    def no_work(*args, **kwargs):
        raise AssertionError("the design ran")

    monkeypatch.setattr(design_basis, "design_tower", no_work)
    start = time.perf_counter()
    status, out, err = run_cli("design", "--tower", str(TV), "--html", "/nonexistent/dir/x.html")
    assert time.perf_counter() - start < 5.0
    assert status == 2
    assert out == ""
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert "/nonexistent/dir/x.html" in lines[0]


def test_a_folder_as_the_page_exits_2(tmp_path, monkeypatch):
    monkeypatch.setattr(design_basis, "design_tower", None)
    status, out, err = run_cli("design", "--tower", str(TV), "--html", str(tmp_path))
    assert status == 2
    assert len(err.splitlines()) == 1


@pytest.mark.parametrize("ball_mass", ["5.0", "1.0e9"])
def test_a_ball_mass_out_of_range_names_the_file_and_the_key(tmp_path, ball_mass):
    text = re.sub(r"mass_ratio: [0-9.]+", f"ball_mass_kg: {ball_mass}", TV.read_text())
    path = tmp_path / "heavy.yaml"
    path.write_text(text, encoding="utf-8")
    start = time.perf_counter()
    status, out, err = run_cli("design", "--tower", str(path), "--json")
    assert time.perf_counter() - start < 5.0
    assert status == 2
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert str(path) in lines[0]
    assert "ball_mass_kg" in lines[0]


def test_a_checks_margin_is_its_room_to_the_limit_over_the_limit():
    from bva_lib.design.design_basis import Check

    below = Check("comfort", 0.15, 0.2, "m/s^2", True, "wind")
    above = Check("friction", 0.9, 0.6, "", True, "lining", sense=">=")
    failed = Check("stroke", 0.5, 0.4, "m", False, "earthquake")
    assert below.margin == pytest.approx(0.25) and above.margin == pytest.approx(0.5)
    assert failed.margin == pytest.approx(-0.25)
    assert math.isnan(Check("x", math.nan, 1.0, "", False, "c").margin)
