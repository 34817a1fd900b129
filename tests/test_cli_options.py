"""The command line's options and files (bva_lib.cli.options): structures, limits, bad input."""

import math

import pytest
from cli_runs import (
    ONE,
    STRUCTURE,
    TOWER,
    run_error,
    run_json,
    without_units,
    write,
)

from bva_lib import PAPER, cli
from bva_lib.cli import build_parser, main


def test_a_structure_file_gets_its_absorber_tuned_as_in_the_book(capsys, tmp_path):
    """The file make book PARAMS=... reads: only the structure, the absorber tuned for it."""
    from bva_lib.design.structure import load_structure

    path = write(tmp_path, TOWER)
    document = run_json(capsys, "tune", "--method", "den_hartog", "--params", path)
    book = load_structure(path)[1].params
    assert without_units(document["params"]) == book.as_dict()
    assert document["params"]["rbar"] > 2 * PAPER.rbar  # a slow tower needs a large cavity
    assert document["params"]["omega0"] == 0.85 and document["params"]["n_x"] == 0.012
    chosen = write(tmp_path, TOWER + "tuning: den_hartog\n", name="chosen.yaml")
    tuned = run_json(capsys, "tune", "--method", "den_hartog", "--params", chosen)["params"]
    assert tuned["rbar"] == pytest.approx(document["results"][0]["rbar"], rel=1e-12)
    assert tuned["n_eta"] == pytest.approx(document["results"][0]["n_eta"], rel=1e-12)


def test_a_given_absorber_is_kept(capsys, tmp_path):
    path = write(tmp_path, TOWER + "rbar: 9.9\nn_eta: 0.09\n")
    document = run_json(capsys, "tune", "--method", "den_hartog", "--params", path)
    assert document["params"]["rbar"] == 9.9 and document["params"]["n_eta"] == 0.09
    assert document["absorber"]["origin"] == "given"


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
    # the file's damping in 1/s replaced by a ratio, the file's force in g by one in N
    document = run_json(
        capsys,
        "design",
        "--params",
        path,
        "--damping-ratio",
        "0.02",
        "--force-n",
        "100",
        "--mass",
        "1e3",
    )
    assert document["params"]["n_x"] == pytest.approx(0.026)
    assert document["params"]["f0"] == pytest.approx(0.1)


def test_a_force_in_g_stays_a_fraction_of_g_when_g_changes(capsys, tmp_path):
    path = write(tmp_path, TOWER.replace("f0_g: 0.012", "f0_g: 0.05") + "g: 9.78\n")
    params = run_json(capsys, "tune", "--method", "den_hartog", "--params", path)["params"]
    assert params["g"] == 9.78 and params["f0"] == pytest.approx(0.05 * 9.78)
    # --g changes g, and the force given as a fraction of g with it
    argv = ("tune", "--method", "den_hartog", "--params", path, "--g", "9.81")
    params = run_json(capsys, *argv)["params"]
    assert params["g"] == 9.81 and params["f0"] == pytest.approx(0.05 * 9.81)
    params = run_json(capsys, *argv, "--f0-g", "0.04")["params"]
    assert params["f0"] == pytest.approx(0.04 * 9.81)
    # a force given per mass, in m/s^2, does not change with g
    per_mass = write(tmp_path, TOWER.replace("f0_g: 0.012", "f0: 0.4"), "per_mass.yaml")
    params = run_json(capsys, "tune", "--params", per_mass, "--g", "9.78")["params"]
    assert params["g"] == 9.78 and params["f0"] == 0.4
    # nor does one in newtons
    options = (
        "--omega0",
        "1",
        "--nu",
        "0.02",
        "--n-x",
        "0.01",
        "--force-n",
        "4000",
        "--mass",
        "2e5",
        "--g",
        "9.78",
    )
    assert run_json(capsys, "tune", *options)["params"]["f0"] == pytest.approx(0.02)


def test_a_force_in_newtons_takes_the_file_s_modal_mass(capsys, tmp_path):
    path = write(tmp_path, STRUCTURE + "modal_mass_kg: 1e5\n")
    params = run_json(capsys, "tune", "--params", path, "--force-n", "3000")["params"]
    assert params["f0"] == pytest.approx(0.03)


def test_engineers_units_as_options(capsys):
    omega0 = 2 * math.pi * 0.2
    in_rad = run_json(
        capsys,
        "tune",
        "--omega0",
        repr(omega0),
        "--nu",
        "0.03",
        "--n-x",
        repr(0.01 * omega0),
        "--f0",
        "0.002",
    )
    in_hz = run_json(
        capsys,
        "tune",
        "--frequency-hz",
        "0.2",
        "--nu",
        "0.03",
        "--damping-ratio",
        "0.01",
        "--force-n",
        "4e3",
        "--modal-mass-kg",
        "2e6",
    )
    assert in_hz["params"] == in_rad["params"] and in_hz["results"] == in_rad["results"]
    decrement = run_json(
        capsys,
        "tune",
        "--frequency-hz",
        "0.2",
        "--nu",
        "0.03",
        "--log-decrement",
        "0.05",
        "--f0",
        "0.002",
    )["params"]
    zeta = 0.05 / math.sqrt(4 * math.pi**2 + 0.05**2)
    assert decrement["n_x"] == pytest.approx(zeta * 2 * math.pi * 0.2, rel=1e-12)


@pytest.mark.parametrize(
    ("argv", "yaml_text", "named"),
    [
        (["tune", "--nu", "-1"], None, "--nu"),
        (["tune", "--nu", "5"], None, "--nu = 5.0 is out of range: need --nu >= 0.001 and <= 0.3"),
        (["tune", "--params", "{file}", "--nu", "5"], STRUCTURE, "--nu = 5.0"),
        (["tune", "--omega0", "1e9"], None, "--omega0 = 1000000000.0 is out of range"),
        (["sweep", "--omega0", "1e-9"], None, "--omega0 = 1e-09 is out of range"),
        (["simulate", "--omega", "0", "--t-end", "20"], None, "--omega"),
        (
            ["simulate", "--omega", "1e9", "--t-end", "5"],
            None,
            "--omega = 1000000000.0 is out of range: need --omega >= 0.13 rad/s and <= 13 rad/s",
        ),
        (["simulate", "--omega", "1.3", "--t-end", "1e12"], None, "--t-end = 1000000000000.0"),
        (
            ["simulate", "--omega", "1.3", "--t-end", "9e4", "--samples-per-period", "1000"],
            None,
            "samples: need at most 2e+06",
        ),
        (
            ["simulate", "--omega", "1.3", "--t-end", "5", "--samples-per-period", "5000"],
            None,
            "--samples-per-period = 5000 is out of range",
        ),
        (["sweep", "--n", "100000000"], None, "--n = 100000000 is out of range"),
        (["sweep", "--n", "2002"], None, "need --n >= 1 and <= 2001"),
        (["sweep", "--n", "3", "--omega-min", "0.1"], None, "--omega-min = 0.1 is out of range"),
        (["sweep", "--n", "3", "--omega-max", "14"], None, "--omega-max = 14.0 is out of range"),
        (["tune", "--params", "{file}"], TOWER + "colour: red\n", "'colour'"),
        (["tune", "--params", "{file}"], TOWER + "omgea0: 1\n", "did you mean 'omega0'"),
        (["tune", "--params", "{file}"], "- nu\n- 0.1\n", "mapping"),
        (["tune", "--params", "{file}"], "nu: [0.1\n", "invalid YAML"),
        (["tune", "--params", "{file}"], TOWER.replace("nu: 0.03", "nu: fifty"), "nu"),
        (["tune", "--params", "{missing}"], None, "missing.yaml"),
        (["tune", "--f0", "1", "--f0-g", "0.1"], None, "--f0 or --f0-g, not both"),
        (
            ["tune", "--omega0", "1", "--frequency-hz", "0.2"],
            None,
            "give the frequency once: --omega0 or --frequency-hz, not both",
        ),
        (["tune", "--method", "best"], None, "--method"),
        (["tune", *ONE, "--tuning", "best"], None, "--tuning must be one of"),
        (["tune", "--frequency-hz", "-1"], None, "--frequency-hz = -1.0 is out of range"),
        (["tune", "--damping-ratio", "2"], None, "--damping-ratio = 2.0 is out of range"),
        (["tune", "--log-decrement", "-0.1"], None, "--log-decrement"),
        (["tune", "--force-n", "5"], None, "--force-n (N) needs --modal-mass-kg (kg)"),
        (["tune", *ONE, "--rbar", "5"], None, "give both rbar and n_eta"),
        (["tune", *ONE, "--rbar", "5", "--n-eta", "0.1", "--tuning", "h2"], None, "not both"),
        (["tune", *ONE, "--rbar", "500", "--n-eta", "0.1"], None, "omega_abs/omega0"),
        (
            ["tune", *ONE, "--nu", "0.0005"],
            None,
            "--nu = 0.0005 is out of range: need --nu >= 0.001",
        ),
        (["sweep", "--omega-min", "1.5", "--omega-max", "1.0"], None, "--omega-min"),
        (["simulate", "--omega", "1.3"], None, "--t-end"),
        (["design"], None, "design needs the carrier's modal mass"),
        (["design", *ONE], None, "design needs the carrier's modal mass"),
        (["design", "--mass", "-5"], None, "--modal-mass-kg = -5.0 is out of range"),
        (["design", "--mass", "0.5"], None, "need --modal-mass-kg >= 1 kg"),
        (["design", "--mass", "1e12"], None, "--modal-mass-kg = 1000000000000.0 is out of range"),
        (["design", "--mass", "1e5", "--density", "0"], None, "--density >= 500 kg/m^3"),
        (["design", "--mass", "1e5", "--density", "30000"], None, "<= 25000 kg/m^3"),
        (
            ["design", "--mass", "1e5", "--wind-speed", "-3", "--drag-area", "30"],
            None,
            "--wind-speed > 0 m/s",
        ),
        (
            ["design", "--mass", "1e5", "--wind-speed", "81", "--drag-area", "30"],
            None,
            "--wind-speed > 0 m/s and <= 80 m/s",
        ),
        (
            ["design", "--mass", "1e5", "--wind-speed", "30", "--drag-area", "nan"],
            None,
            "--drag-area > 0 m^2",
        ),
        (
            ["design", "--mass", "1e5", "--wind-speed", "30", "--drag-area", "2e5"],
            None,
            "--drag-area > 0 m^2 and <= 100000 m^2",
        ),
        (["design", "--mass", "1e5", "--wind-speed", "30"], None, "go together"),
        (["design", "--mass", "1e5", "--pga", "0"], None, "--pga > 0 m/s^2"),
        (["design", "--mass", "1e5", "--pga", "31"], None, "--pga > 0 m/s^2 and <= 30 m/s^2"),
        (["design", "--mass", "1e5", "--record", "ElCentro"], None, "--record"),
        (["simulate", "--omega", "1.3", "--t-end", "0"], None, "--t-end > 0 s"),
        (
            ["simulate", "--omega", "1.3", "--t-end", "5", "--samples-per-period", "1"],
            None,
            "--samples-per-period >= 2",
        ),
        (["simulate", "--omega", "nan", "--t-end", "5"], None, "--omega >= 0.13 rad/s"),
        (["simulate", "--omega", "1.3", "--steady", "--t-end", "5"], None, "--t-end"),
        (
            ["simulate", "--omega", "1.3", "--spatial", "--perturbation", "0.6"],
            None,
            "--perturbation >= -0.5 rad and <= 0.5 rad",
        ),
        (
            ["simulate", "--omega", "1.3", "--t-end", "5", "--perturbation", "0.1"],
            None,
            "--perturbation applies with --spatial only",
        ),
        (["sweep", "--n", "0"], None, "--n >= 1"),
        (["sweep", "--n", "three"], None, "--n must be an integer"),
        (["tune", "--f0-g", "-1"], None, "--f0-g >= 0"),
        (["tune", "--nu", ""], None, "--nu must be a real number"),
        (["tune", "--omgea0", "1"], None, "unrecognized arguments: --omgea0"),
        (
            ["tune", "--params", "{file}"],
            TOWER + "rbar: -1\nn_eta: 0.09\n",
            "system.yaml: rbar = -1.0 is out of range",
        ),
        (["tune", "--params", "{file}"], TOWER + "f0: 1\n", "f0 or f0_g, not both"),
        (
            ["tune", "--params", "{file}"],
            "nu: 0.1\n",
            "must give omega0 or frequency_hz, n_x or damping_ratio or log_decrement, f0 or f0_g "
            "or force_n",
        ),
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


STRICT_FILES = [
    (STRUCTURE + "nu: 0.03\n", "key 'nu' is given twice"),
    (STRUCTURE + "tuning: null\n", "tuning is empty (null)"),
    (STRUCTURE.replace("nu: 0.02", "nu: null"), "nu is empty (null)"),
    (STRUCTURE.replace("nu: 0.02", 'nu: "0.1"'), "nu must be a real number"),
    (STRUCTURE.replace("nu: 0.02", "nu: true"), "nu must be a real number"),
    (STRUCTURE.replace("nu: 0.02", "nu: [0.02, 0.03]"), "nu must be a real number"),
    (STRUCTURE.replace("omega0", "omgea0"), "unknown key 'omgea0'; did you mean 'omega0'?"),
    (bytes(range(256)), "not a text file"),
    ("", "got an empty document"),
    ("- omega0\n- 1.131\n", "got a list"),
    (STRUCTURE.replace("omega0: 1.131", "omega0: -1.131"), "omega0 = -1.131 is out of range"),
    (STRUCTURE.replace("omega0: 1.131", "omega0: fast"), "omega0 must be a real number"),
]


@pytest.mark.parametrize(("content", "named"), STRICT_FILES, ids=lambda v: repr(v)[-30:])
def test_strict_files_exit_2_naming_the_file(capsys, tmp_path, content, named):
    path = tmp_path / "strict.yaml"
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content, encoding="utf-8")
    line = run_error(capsys, "tune", "--params", str(path))
    assert line.startswith(f"bva: error: {path}: ") and named in line


def test_the_work_limits(capsys):
    assert cli.options.FREQUENCY_WINDOW == (0.1, 10.0) and cli.options.MAX_FREQUENCIES == 2001
    assert cli.options.MAX_PERIODS == 20_000 and cli.options.MAX_SAMPLES == 2_000_000
    assert cli.options.MASS_RANGE == (1.0, 1e11)
    # the edges of the forcing window are inside it, for the structure's own omega0
    assert run_json(capsys, "simulate", "--steady", "--omega", "0.13")["omega"] == 0.13
    document = run_json(capsys, "sweep", "--n", "1", *ONE, "--omega-min", "11.31")
    assert document["omega"] == [11.31]
    assert "--omega = 0.1 is out of range" in run_error(
        capsys, "simulate", "--omega", "0.1", "--t-end", "5", *ONE
    )
    # the longest run: MAX_PERIODS periods of the fastest of forcing, carrier and ball
    longest = 20_000 * 2 * math.pi / max(1.3, PAPER.omega_abs)
    assert f"<= {longest:g} s" in run_error(
        capsys, "simulate", "--omega", "1.3", "--t-end", repr(longest * 1.001)
    )


def test_help_shows_each_keys_unit(capsys):
    with pytest.raises(SystemExit):
        build_parser().parse_args(["tune", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "--n-eta N_ETA the absorber's damping C_eta/(2m), 1/s (paper: 0.18)" in text
    assert "--omega0 OMEGA0 the carrier's natural frequency, rad/s (paper: 1.3)" in text
    assert "--frequency-hz FREQUENCY_HZ the carrier's natural frequency, Hz" in text
    assert "--f0-g F0_G the harmonic force per carrier weight F0/(M g), g (paper: 0.03)" in text
    mass = "--modal-mass-kg MODAL_MASS_KG, --mass MODAL_MASS_KG the carrier's modal mass M, kg"
    assert mass in text
    assert "--tuning METHOD" in text and "(default minimax)" in text
    assert main(["design", "--help"]) == 0
    assert "--wind-speed WIND_SPEED" in capsys.readouterr().out
