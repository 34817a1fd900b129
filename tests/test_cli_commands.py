"""The command-line tool ``bva``: JSON output of every subcommand, the YAML route, errors."""

import json
import math
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest
from cli_runs import (
    ONE,
    ONE_VALUES,
    PAPER_GIVEN,
    STRUCTURE,
    run_error,
    run_json,
    run_text,
    without_units,
    write,
)
from minimax_reference import minimax, peak

import bva_lib
from bva_lib import PAPER, cli
from bva_lib.cli import main
from bva_lib.linear.optimal import METHODS

ROOT = Path(__file__).resolve().parent.parent
BVA = ROOT / ".venv" / "bin" / "bva"


# ---------------------------------------------------------------------------- the subcommands


def test_tune_minimax_json(capsys):
    document = run_json(capsys, "tune")
    assert document["command"] == "tune"
    assert without_units(document["params"]) == PAPER.as_dict()
    assert document["absorber"]["origin"] == "paper" and document["absorber"]["tuning"] is None
    (result,) = document["results"]
    assert set(result) == {"method", "rbar", "n_eta", "peak", "mean_square"}
    assert result["method"] == "minimax"
    assert result["peak"] < 1.030  # below the paper's graphical optimum, 1.0298 m
    assert 4.4 < result["rbar"] < 4.7 and 0.1 < result["n_eta"] < 0.3
    assert result["mean_square"] > 0
    assert document["units"] == {"rbar": "m", "n_eta": "1/s", "peak": "m", "mean_square": "s^3"}


def test_tune_all_methods_and_table(capsys):
    document = run_json(capsys, "tune", "--method", "all")
    results = {result["method"]: result for result in document["results"]}
    assert list(results) == list(METHODS)
    assert min(results.values(), key=lambda r: r["peak"])["method"] == "minimax"
    assert min(results.values(), key=lambda r: r["mean_square"])["method"] == "h2"
    lines = run_text(capsys, "tune", "--method", "graphical").splitlines()
    assert lines[0].startswith(
        "system: omega0 = 1.3 rad/s (0.2069 Hz, a period of 4.833 s), nu = 0.05, "
        "n_x = 0.03 1/s (a damping ratio of 2.31 %), f0 = 0.2943 m/s^2 (0.03 g)"
    )
    assert lines[1] == (
        "absorber: The absorber is the paper's (section V): R̄ = 4.559 m, n_η = 0.18 1/s."
    )
    assert re.split(r"\s{2,}", lines[2]) == [
        "method",
        "rbar (m)",
        "n_eta (1/s)",
        "largest linear amplitude (m)",
        "mean square per white-noise intensity (s^3)",
    ]
    assert lines[4].split()[0] == "graphical"


def test_simulate_json(capsys):
    document = run_json(capsys, "simulate", "--omega", "1.3", "--t-end", "20")
    assert document["status"] == "ok" and document["t_event"] is None
    assert "completed" in document["message"]
    assert 0 < document["x_max"] < 2 and 0 < document["eta_max"] < math.pi / 2
    assert 0 < document["mu_max"] < 1 and 0 < document["normal_min"] < 1
    assert document["units"]["mu_max"] == "1 (friction coefficient)"
    assert document["units"]["normal_min"] == "m g (multiples of the ball's weight)"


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
    argv = ("simulate", "--steady", *PAPER_GIVEN, "--f0-g", "0.1", "--omega", "1.3641441")
    document = run_json(capsys, *argv)
    assert document["params"]["f0"] == pytest.approx(0.1 * 9.81)
    assert document["absorber"]["origin"] == "given"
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
    assert document["absorber"]["origin"] == "paper"
    assert document["ball_mass"] == pytest.approx(PAPER.nu * 2e5)
    assert document["material"] == "steel" and document["density"] == 7850
    radius = (3 * document["ball_mass"] / (4 * math.pi * 7850)) ** (1 / 3)
    assert document["ball_radius"] == pytest.approx(radius)
    assert document["cavity_radius"] == pytest.approx(PAPER.rbar + radius)
    assert document["damper_coefficient"] == pytest.approx(2 * PAPER.n_eta * 1e4)
    assert document["in_contact"] is True and 0 < document["friction_needed"] < 1
    assert len(document["omega_band"]) == 2
    assert document["units"]["ball_mass"] == "kg"
    assert run_json(capsys, "design", "--modal-mass-kg", "2e5") == document


def test_design_density_and_table(capsys):
    lead = run_json(capsys, "design", "--mass", "2e5", "--material", "lead")
    custom = run_json(capsys, "design", "--mass", "2e5", "--density", "11340")
    assert lead["ball_radius"] == pytest.approx(custom["ball_radius"])
    table = run_text(capsys, "design", "--mass", "2e5")
    assert re.search(r"\nball_mass +10000 +kg\n", table)


def test_design_with_a_wind_and_an_earthquake_load_case(capsys):
    from bva_lib.loads import earthquake
    from bva_lib.loads import spectra as loads
    from bva_lib.rolling import records

    document = run_json(
        capsys,
        "design",
        "--mass",
        "2e5",
        "--wind-speed",
        "30",
        "--drag-area",
        "30",
        "--record",
        "Kobe",
        "--pga",
        "2.5",
    )
    wind, quake = document["wind"], document["earthquake"]
    variances = loads.wind_variances(PAPER, loads.DavenportWind(30.0, 30.0, 2e5))
    assert wind["RMS x with the ball"] == pytest.approx(math.sqrt(variances["x"]), rel=1e-12)
    assert wind["RMS acceleration without"] > wind["RMS acceleration with the ball"]
    assert wind["ball inside the model"] is True and 0 < wind["friction needed"] < 0.1
    run = records.response_to(PAPER, earthquake.recorded_motion("Kobe").scaled(2.5))
    assert quake["peak x with the ball"] == pytest.approx(run.peaks.x_peak, rel=1e-12)
    assert quake["ball's largest angle"] == pytest.approx(run.peaks.eta_max, rel=1e-12)
    assert "Kobe" in quake["load"] and quake["ball inside the model"] is True
    table = run_text(capsys, "design", "--mass", "2e5", "--record", "Kobe")
    assert "earthquake: peak acceleration with the ball" in table


# ---------------------------------------------------------------------------- the absorber rule

KINDS = [
    (ONE, ONE_VALUES),
    (
        ("--omega0", "6", "--nu", "0.005", "--n-x", "0.012", "--f0-g", "0.001"),
        {"omega0": 6.0, "nu": 0.005, "n_x": 0.012, "f0": 0.001 * 9.81},
    ),
    (
        ("--omega0", "0.3", "--nu", "0.15", "--damping-ratio", "0.05", "--f0-g", "0.08"),
        {"omega0": 0.3, "nu": 0.15, "n_x": 0.015, "f0": 0.08 * 9.81},
    ),
    (
        (
            "--frequency-hz",
            "0.5",
            "--nu",
            "0.08",
            "--log-decrement",
            "0.1",
            "--force-n",
            "3e4",
            "--g",
            "9.8",
        ),
        {
            "omega0": math.pi,
            "nu": 0.08,
            "f0": 0.03,
            "g": 9.8,
            "n_x": math.pi * 0.1 / math.sqrt(4 * math.pi**2 + 0.01),
        },
    ),
]
KIND_IDS = ["a building", "stiff and light", "slow and heavy", "engineers' units"]


def assert_tuned_for(document, expected):
    """The document's absorber is the minimax one of ``expected``, found independently."""
    params, absorber = document["params"], document["absorber"]
    for key, value in expected.items():
        assert params[key] == pytest.approx(value, rel=1e-12), key
    assert absorber["origin"] == "tuned" and absorber["tuning"] == "minimax"
    assert (absorber["rbar"], absorber["n_eta"]) == (params["rbar"], params["n_eta"])
    rbar, n_eta, height = minimax(expected)
    assert params["rbar"] == pytest.approx(rbar, rel=0.02)
    assert params["n_eta"] == pytest.approx(n_eta, rel=0.02)
    assert absorber["linear_peak"] == pytest.approx(height, rel=0.005)
    assert "tuned for this structure by the minimax method" in absorber["message"]


@pytest.mark.parametrize(("options", "expected"), KINDS, ids=KIND_IDS)
def test_design_with_options_tunes_the_absorber_for_the_structure(capsys, options, expected):
    document = run_json(capsys, "design", "--mass", "1e6", *options)
    assert_tuned_for(document, expected)
    assert document["cavity_radius"] - document["ball_radius"] == pytest.approx(
        document["params"]["rbar"], rel=1e-12
    )
    assert document["ball_mass"] == pytest.approx(expected["nu"] * 1e6)


def test_the_building_s_ball_is_about_five_point_seven_metres(capsys):
    document = run_json(capsys, "tune", *ONE)
    assert document["params"]["rbar"] == pytest.approx(5.683, abs=0.005)
    assert document["results"][0]["rbar"] == pytest.approx(5.683, abs=0.005)


@pytest.mark.parametrize(("options", "expected"), KINDS[:3], ids=KIND_IDS[:3])
def test_design_with_a_file_tunes_the_absorber_for_the_structure(
    capsys, tmp_path, options, expected
):
    text = "".join(
        f"{options[i][2:].replace('-', '_')}: {options[i + 1]}\n"
        for i in range(0, len(options), 2)
    )
    path = write(tmp_path, text + "modal_mass_kg: 1e6\n")
    document = run_json(capsys, "design", "--params", path)
    assert_tuned_for(document, expected)
    assert document["carrier_mass"] == 1e6


def test_design_with_a_file_and_overrides_tunes_for_the_final_structure(capsys, tmp_path):
    # the file's structure has a heavier ball and even gives an absorber for it ...
    path = write(tmp_path, "omega0: 1.131\nnu: 0.05\nn_x: 0.009\nf0_g: 0.002\ntuning: h2\n")
    alone = run_json(capsys, "design", "--mass", "1e6", "--params", path)
    assert alone["absorber"]["tuning"] == "h2" and alone["params"]["nu"] == 0.05
    # ... the options change the structure and ask for the default tuning: it is done for
    # the final structure, not for the file's
    document = run_json(
        capsys, "design", "--mass", "1e6", "--params", path, "--nu", "0.02", "--tuning", "minimax"
    )
    assert_tuned_for(document, ONE_VALUES)
    # without a tuning in the file, an override alone retunes
    plain = write(tmp_path, "omega0: 1.131\nnu: 0.05\nn_x: 0.009\nf0_g: 0.002\n", "plain.yaml")
    file_only = run_json(capsys, "design", "--mass", "1e6", "--params", plain)
    assert_tuned_for(file_only, ONE_VALUES | {"nu": 0.05})
    overridden = run_json(capsys, "design", "--mass", "1e6", "--params", plain, "--nu", "0.02")
    assert_tuned_for(overridden, ONE_VALUES)
    assert overridden["params"]["rbar"] != file_only["params"]["rbar"]
    # an override in another unit replaces the file's value of the same quantity
    in_hz = run_json(capsys, "tune", "--params", plain, "--frequency-hz", "0.18")
    assert_tuned_for(in_hz, ONE_VALUES | {"nu": 0.05, "omega0": 2 * math.pi * 0.18})


def test_a_given_absorber_is_kept_and_compared_with_the_tuned_one(capsys, tmp_path):
    document = run_json(capsys, "design", "--mass", "1e6", *ONE, "--rbar", "5", "--n-eta", "0.1")
    params, absorber = document["params"], document["absorber"]
    assert params["rbar"] == 5.0 and params["n_eta"] == 0.1
    assert absorber["origin"] == "given" and absorber["tuning"] is None
    rbar, n_eta, height = minimax(ONE_VALUES)
    assert absorber["tuned_method"] == "minimax"
    assert absorber["tuned_rbar"] == pytest.approx(rbar, rel=0.02)
    assert absorber["tuned_n_eta"] == pytest.approx(n_eta, rel=0.02)
    assert absorber["tuned_peak"] == pytest.approx(height, rel=1e-4)
    given_peak = peak(ONE_VALUES, 5.0, 0.1)
    assert absorber["linear_peak"] == pytest.approx(given_peak, rel=1e-6)
    change = 100 * (given_peak / height - 1)
    assert (
        f"is {change:.3g} % above that of the absorber the minimax method tunes"
        in (absorber["message"])
    )
    assert set(absorber["units"]) == {
        "rbar",
        "n_eta",
        "linear_peak",
        "tuned_rbar",
        "tuned_n_eta",
        "tuned_peak",
    }
    # the same from a file, and in the text output
    path = write(
        tmp_path, "omega0: 1.131\nnu: 0.02\nn_x: 0.009\nf0_g: 0.002\nrbar: 5\nn_eta: 0.1\n"
    )
    assert run_json(capsys, "design", "--mass", "1e6", "--params", path) == document
    lines = run_text(capsys, "tune", "--params", path).splitlines()
    assert lines[0].startswith("system: omega0 = 1.131 rad/s") and "rbar = 5 m" in lines[0]
    assert lines[1].startswith("absorber: The absorber is as given: R̄ = 5 m, n_η = 0.1 1/s;")
    assert f"{change:.3g} % above" in lines[1]


def test_the_paper_s_absorber_appears_only_without_a_structure(capsys, tmp_path):
    for argv in (
        ("tune",),
        ("design", "--mass", "2e5"),
        ("tune", "--params", write(tmp_path, "modal_mass_kg: 2e5\n")),
    ):
        absorber = run_json(capsys, *argv)["absorber"]
        assert absorber["origin"] == "paper" and absorber["rbar"] == PAPER.rbar
    # the paper's structure given: its absorber is tuned, not the paper's
    document = run_json(
        capsys, "tune", "--omega0", "1.3", "--nu", "0.05", "--n-x", "0.03", "--f0-g", "0.03"
    )
    assert document["absorber"]["origin"] == "tuned"
    assert document["params"]["rbar"] != PAPER.rbar
    # a partial structure is no structure: refused, not completed by the paper's values
    assert "a structure must give" in run_error(capsys, "tune", "--nu", "0.1")
    assert "a structure must give" in run_error(capsys, "tune", "--f0-g", "0.1")


# ---------------------------------------------------------------------------- an interrupt


def test_an_interrupt_exits_130(capsys, monkeypatch):
    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(cli.commands, "tune", interrupted)
    assert main(["tune"]) == 130
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err == "bva: error: interrupted\n"


# ---------------------------------------------------------------------------- as a program

BAD_COMMANDS = [
    ("tune", "--nu", "5"),
    ("tune", "--params", "{ok}", "--nu", "5"),
    ("tune", "--omega0", "1e9"),
    ("sweep", "--n", "100000000"),
    ("simulate", "--omega", "1e9", "--t-end", "5"),
    ("simulate", "--omega", "1.3", "--t-end", "1e12"),
    ("sweep", "--omega0", "1e-9"),
    ("design",),
    ("design", *ONE),
    ("tune", "--frequency-hz", "-1"),
    ("tune", "--damping-ratio", "2"),
    ("tune", "--force-n", "5"),
    ("tune", "--omega0", "1", "--frequency-hz", "0.2"),
    ("tune", *ONE, "--rbar", "5"),
    ("tune", "--params", "{binary}"),
    ("tune", "--params", "{typo}"),
    ("simulate", "--omega", "1.3", "--t-end", "9e4", "--samples-per-period", "1000"),
]


@pytest.mark.slow
def test_bad_input_to_the_program_fails_fast_with_one_line(tmp_path):
    files = {
        "ok": write(tmp_path, STRUCTURE, "ok.yaml"),
        "typo": write(tmp_path, STRUCTURE.replace("nu", "mu"), "typo.yaml"),
    }
    (tmp_path / "binary.yaml").write_bytes(bytes(range(256)))
    files["binary"] = str(tmp_path / "binary.yaml")
    for command in BAD_COMMANDS:
        argv = [str(BVA), *(arg.format(**files) for arg in command)]
        start = time.perf_counter()
        result = subprocess.run(argv, capture_output=True, text=True, timeout=60, check=False)
        elapsed = time.perf_counter() - start
        assert result.returncode == 2, (command, result.stderr)
        assert result.stdout == "", command
        lines = result.stderr.splitlines()
        assert len(lines) == 1 and lines[0].startswith("bva: error: "), (command, result.stderr)
        assert elapsed < 5.0, (command, elapsed)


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
