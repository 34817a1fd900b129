"""The command-line tool ``bva``: JSON output of every subcommand, the YAML route, errors."""

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

import bva_lib
from bva_lib import PAPER
from bva_lib.faces.cli import build_parser, main
from bva_lib.studies.optimal import METHODS

ROOT = Path(__file__).resolve().parent.parent


def run_json(capsys, *argv):
    """Run ``bva argv --json`` in-process; the parsed document (and exit status 0)."""
    assert main([*argv, "--json"]) == 0
    captured = capsys.readouterr()
    assert captured.err == ""
    return json.loads(captured.out)


def run_error(capsys, *argv):
    """Run ``bva argv`` expecting bad input: exit status 2, one stderr line; that line."""
    assert main(list(argv)) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.splitlines()
    assert len(lines) == 1, captured.err
    assert lines[0].startswith("bva: error: ")
    return lines[0]


def write(tmp_path, text, name="system.yaml"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return str(path)


def test_tune_minimax_json(capsys):
    document = run_json(capsys, "tune")
    assert document["command"] == "tune"
    assert document["params"] == PAPER.as_dict()
    (result,) = document["results"]
    assert set(result) == {"method", "rbar", "n_eta", "peak", "mean_square"}
    assert result["method"] == "minimax"
    assert result["peak"] < 1.030  # below the paper's graphical optimum, 1.0298 m
    assert 4.4 < result["rbar"] < 4.7 and 0.1 < result["n_eta"] < 0.3
    assert result["mean_square"] > 0


def test_tune_all_methods_and_table(capsys):
    document = run_json(capsys, "tune", "--method", "all")
    results = {result["method"]: result for result in document["results"]}
    assert list(results) == list(METHODS)
    assert min(results.values(), key=lambda r: r["peak"])["method"] == "minimax"
    assert min(results.values(), key=lambda r: r["mean_square"])["method"] == "h2"
    assert main(["tune", "--method", "graphical"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("system: omega0 = 1.3 rad/s")
    assert lines[1].split() == [
        "method",
        "rbar",
        "(m)",
        "n_eta",
        "(1/s)",
        "peak",
        "(m)",
        "mean_square",
    ]
    assert lines[3].split()[0] == "graphical"


def test_simulate_json(capsys):
    document = run_json(capsys, "simulate", "--omega", "1.3", "--t-end", "20")
    assert document["status"] == "completed" and document["t_event"] is None
    assert "completed" in document["message"]
    assert 0 < document["x_max"] < 2 and 0 < document["eta_max"] < math.pi / 2
    assert 0 < document["mu_max"] < 1 and 0 < document["normal_min"] < 1


def test_simulate_steady_json(capsys):
    document = run_json(capsys, "simulate", "--steady", "--omega", "1.3")
    expected = {
        "x_amplitude",
        "eta_amplitude",
        "mu_max",
        "normal_min",
        "detached",
        "converged",
        "periods",
    }
    assert expected <= set(document)
    assert document["converged"] is True and document["detached"] is False
    assert 1.0 < document["x_amplitude"] < 1.5 and 0 < document["eta_amplitude"] < 1
    assert 0 < document["mu_max"] < 1 and document["normal_min"] > 0
    assert document["periods"] > 0


def test_simulate_steady_detaching_reports_null(capsys):
    argv = ("simulate", "--steady", "--f0-g", "0.1", "--omega", "1.3641441")
    document = run_json(capsys, *argv)
    assert document["params"]["f0"] == pytest.approx(0.1 * 9.81)
    assert document["detached"] is True
    assert document["mu_max"] is None and document["x_amplitude"] is None
    assert document["t_event"] > 0 and "detaches" in document["message"]


def test_sweep_json(capsys):
    document = run_json(capsys, "sweep", "--n", "5")
    columns = ("omega", "x_amplitude", "eta_amplitude", "mu_max", "normal_min", "stable", "valid")
    assert all(len(document[key]) == 5 for key in columns)
    assert document["omega"][0] == pytest.approx(0.8 * PAPER.omega0)
    assert document["omega"][-1] == pytest.approx(1.25 * PAPER.omega0)
    assert all(document["valid"]) and all(document["stable"])
    # whether the ball stays in its plane, from the out-of-plane Floquet multipliers
    sweep = bva_lib.frequency_response(PAPER, document["omega"])
    assert document["out_of_plane_multiplier"] == pytest.approx(sweep.out_of_plane_multiplier)
    assert document["planar_stable"] == sweep.planar_stable.tolist()
    # the response peaks inside the band, between the two resonances
    amplitudes = document["x_amplitude"]
    assert max(amplitudes) == amplitudes[2] and 0 < min(amplitudes) < 1


def test_design_json(capsys):
    document = run_json(capsys, "design", "--mass", "2e5")
    assert document["ball_mass"] == pytest.approx(PAPER.nu * 2e5)
    assert document["material"] == "steel" and document["density"] == 7850
    radius = (3 * document["ball_mass"] / (4 * math.pi * 7850)) ** (1 / 3)
    assert document["ball_radius"] == pytest.approx(radius)
    assert document["cavity_radius"] == pytest.approx(PAPER.rbar + radius)
    assert document["damper_coefficient"] == pytest.approx(2 * PAPER.n_eta * 1e4)
    assert document["in_contact"] is True and 0 < document["friction_needed"] < 1
    assert len(document["omega_band"]) == 2
    assert document["units"]["ball_mass"] == "kg"


def test_design_density_and_table(capsys):
    lead = run_json(capsys, "design", "--mass", "2e5", "--material", "lead")
    custom = run_json(capsys, "design", "--mass", "2e5", "--density", "11340")
    assert lead["ball_radius"] == pytest.approx(custom["ball_radius"])
    assert main(["design", "--mass", "2e5"]) == 0
    table = capsys.readouterr().out
    assert "ball_mass           10000         kg" in table


def test_design_with_a_wind_and_an_earthquake_load_case(capsys):
    from bva_lib.studies import earthquake, loads, records

    document = run_json(capsys, "design", "--mass", "2e5", "--wind-speed", "30", "--drag-area",
                        "30", "--record", "Kobe", "--pga", "2.5")  # fmt: skip
    wind, quake = document["wind"], document["earthquake"]
    variances = loads.wind_variances(PAPER, loads.DavenportWind(30.0, 30.0, 2e5))
    assert wind["RMS x with the ball"] == pytest.approx(math.sqrt(variances["x"]), rel=1e-12)
    assert wind["RMS acceleration without"] > wind["RMS acceleration with the ball"]
    assert wind["ball inside the model"] is True and 0 < wind["friction rolling needs"] < 0.1
    run = records.response_to(PAPER, earthquake.recorded_motion("Kobe").scaled(2.5))
    assert quake["peak x with the ball"] == pytest.approx(run.peaks.x_peak, rel=1e-12)
    assert quake["ball's largest angle"] == pytest.approx(run.peaks.eta_max, rel=1e-12)
    assert "Kobe" in quake["load"] and quake["ball inside the model"] is True
    assert main(["design", "--mass", "2e5", "--record", "Kobe"]) == 0
    table = capsys.readouterr().out
    assert "earthquake: peak acceleration with the ball" in table


TOWER = "omega0: 0.85\nnu: 0.03\nn_x: 0.012\nf0_g: 0.012\n"


def test_a_structure_file_gets_its_absorber_tuned_as_in_the_book(capsys, tmp_path):
    """The file make book PARAMS=... reads: only the structure, the absorber tuned for it."""
    from bva_lib.studies.structure import load_structure

    path = write(tmp_path, TOWER)
    document = run_json(capsys, "tune", "--method", "den_hartog", "--params", path)
    book = load_structure(path)[1].params
    assert document["params"] == book.as_dict()
    assert document["params"]["rbar"] > 2 * PAPER.rbar  # a slow tower needs a large cavity
    assert document["params"]["omega0"] == 0.85 and document["params"]["n_x"] == 0.012
    chosen = write(tmp_path, TOWER + "tuning: den_hartog\n", name="chosen.yaml")
    tuned = run_json(capsys, "tune", "--method", "den_hartog", "--params", chosen)["params"]
    assert tuned["rbar"] == pytest.approx(document["results"][0]["rbar"], rel=1e-12)
    assert tuned["n_eta"] == pytest.approx(document["results"][0]["n_eta"], rel=1e-12)


def test_a_given_absorber_is_kept(capsys, tmp_path):
    path = write(tmp_path, TOWER + "rbar: 9.9\nn_eta: 0.09\n")
    params = run_json(capsys, "tune", "--method", "den_hartog", "--params", path)["params"]
    assert params["rbar"] == 9.9 and params["n_eta"] == 0.09


def test_options_override_the_file(capsys, tmp_path):
    given = "omega0: 1.3\nnu: 0.1\nn_x: 0.025\nf0_g: 0.05\nrbar: 4.559\nn_eta: 0.18\n"
    path = write(tmp_path, given)
    from_file = run_json(capsys, "design", "--mass", "1e3", "--params", path)["params"]
    assert from_file["nu"] == 0.1 and from_file["n_x"] == 0.025
    assert from_file["f0"] == pytest.approx(0.05 * 9.81)
    document = run_json(
        capsys, "design", "--mass", "1e3", "--params", path, "--nu", "0.07", "--f0", "0.2"
    )
    assert document["params"]["nu"] == 0.07 and document["params"]["f0"] == 0.2
    assert document["params"]["n_x"] == 0.025
    assert document["ball_mass"] == pytest.approx(70.0)


@pytest.mark.parametrize(
    ("argv", "yaml_text", "named"),
    [
        (["tune", "--nu", "-1"], None, "nu"),
        (["simulate", "--omega", "0", "--t-end", "20"], None, "--omega"),
        (["tune", "--params", "{file}"], TOWER + "colour: red\n", "'colour'"),
        (["tune", "--params", "{file}"], "- nu\n- 0.1\n", "mapping"),
        (["tune", "--params", "{file}"], "nu: [0.1\n", "invalid YAML"),
        (["tune", "--params", "{file}"], TOWER.replace("nu: 0.03", "nu: fifty"), "nu"),
        (["tune", "--params", "{missing}"], None, "missing.yaml"),
        (["tune", "--f0", "1", "--f0-g", "0.1"], None, "--f0"),
        (["tune", "--method", "best"], None, "--method"),
        (["sweep", "--omega-min", "1.5", "--omega-max", "1.0"], None, "--omega-min"),
        (["simulate", "--omega", "1.3"], None, "--t-end"),
        (["design", "--mass", "-5"], None, "--mass"),
        (["design", "--mass", "1e5", "--density", "0"], None, "--density > 0 kg/m^3"),
        (
            ["design", "--mass", "1e5", "--wind-speed", "-3", "--drag-area", "30"],
            None,
            "--wind-speed > 0 m/s",
        ),
        (
            ["design", "--mass", "1e5", "--wind-speed", "30", "--drag-area", "nan"],
            None,
            "--drag-area > 0 m^2",
        ),
        (["design", "--mass", "1e5", "--wind-speed", "30"], None, "go together"),
        (["design", "--mass", "1e5", "--pga", "0"], None, "--pga > 0 m/s^2"),
        (["design", "--mass", "1e5", "--record", "ElCentro"], None, "--record"),
        (["simulate", "--omega", "1.3", "--t-end", "0"], None, "--t-end > 0 s"),
        (
            ["simulate", "--omega", "1.3", "--t-end", "5", "--samples-per-period", "1"],
            None,
            "--samples-per-period >= 2",
        ),
        (["simulate", "--omega", "nan", "--t-end", "5"], None, "--omega > 0 rad/s"),
        (["simulate", "--omega", "1.3", "--steady", "--t-end", "5"], None, "--t-end"),
        (["sweep", "--n", "0"], None, "--n >= 1"),
        (["tune", "--f0-g", "-1"], None, "f0_g >= 0"),
        (
            ["tune", "--params", "{file}"],
            TOWER + "rbar: -1\nn_eta: 0.09\n",
            "system.yaml: Params.rbar = -1.0 is out of range",
        ),
        (["tune", "--params", "{file}"], TOWER + "f0: 1\n", "f0 or f0_g, not both"),
        (["tune", "--params", "{file}"], "nu: 0.1\n", "must give omega0, n_x, f0 or f0_g"),
        (["tune", "--params", "{file}"], TOWER + "rbar: 9.9\n", "give both rbar and n_eta"),
        (["tune", "--params", "{file}"], TOWER + "tuning: best\n", "tuning"),
        (["tune", "--params", "{file}"], TOWER.replace("0.85", "1e9"), "omega0"),
    ],
)
def test_bad_input_exits_2_with_one_line(capsys, tmp_path, argv, yaml_text, named):
    file = write(tmp_path, yaml_text) if yaml_text is not None else None
    missing = str(tmp_path / "missing.yaml")
    argv = [arg.format(file=file, missing=missing) for arg in argv]
    assert named in run_error(capsys, *argv)


def test_options_change_the_files_system(capsys, tmp_path):
    # the file's force in g is converted with its own g; --g changes g only
    path = write(tmp_path, TOWER.replace("f0_g: 0.012", "f0_g: 0.05") + "g: 9.78\n")
    params = run_json(capsys, "tune", "--method", "den_hartog", "--params", path)["params"]
    assert params["g"] == 9.78 and params["f0"] == pytest.approx(0.05 * 9.78)
    argv = ("tune", "--method", "den_hartog", "--params", path, "--g", "9.81")
    params = run_json(capsys, *argv)["params"]
    assert params["g"] == 9.81 and params["f0"] == pytest.approx(0.05 * 9.78)
    params = run_json(capsys, *argv, "--f0-g", "0.05")["params"]
    assert params["f0"] == pytest.approx(0.05 * 9.81)


def test_help_shows_each_fields_unit(capsys):
    with pytest.raises(SystemExit):
        build_parser().parse_args(["tune", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "--n-eta N_ETA absorber damping C_eta/(2m), 1/s (0.18)" in text
    assert "--omega0 OMEGA0 carrier frequency sqrt(k/M), rad/s (1.3)" in text
    assert "--f0-g F0_G force per carrier mass in units of g (0.03)" in text


@pytest.mark.slow
def test_module_entry_point():
    result = subprocess.run(
        [sys.executable, "-m", "bva_lib", "tune", "--json"],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=120,
        check=False,
    )
    assert result.returncode == 0, result.stderr
    assert json.loads(result.stdout)["results"][0]["method"] == "minimax"
