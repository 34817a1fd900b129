"""Running ``bva`` in-process and the structures its tests give: shared by ``test_cli_*``."""

import json

from bva_lib.cli import main

# a whole structure, as options: the absorber is tuned for it
ONE = ("--omega0", "1.131", "--nu", "0.02", "--n-x", "0.009", "--f0-g", "0.002")
ONE_VALUES = {"omega0": 1.131, "nu": 0.02, "n_x": 0.009, "f0": 0.002 * 9.81}
# the paper's structure with the paper's absorber, given
PAPER_GIVEN = (
    "--omega0",
    "1.3",
    "--nu",
    "0.05",
    "--n-x",
    "0.03",
    "--rbar",
    "4.559",
    "--n-eta",
    "0.18",
)


def run_json(capsys, *argv):
    """Run ``bva argv --json`` in-process; the parsed document (and exit status 0)."""
    assert main([*argv, "--json"]) == 0
    captured = capsys.readouterr()
    assert captured.err == ""
    return json.loads(captured.out)


def run_text(capsys, *argv):
    """Run ``bva argv`` in-process; its text output (and exit status 0)."""
    assert main(list(argv)) == 0
    captured = capsys.readouterr()
    assert captured.err == ""
    return captured.out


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


def without_units(block):
    return {key: value for key, value in block.items() if key != "units"}


TOWER = "omega0: 0.85\nnu: 0.03\nn_x: 0.012\nf0_g: 0.012\n"
"""A tower's structure file (no absorber)."""
STRUCTURE = "omega0: 1.131\nnu: 0.02\nn_x: 0.009\nf0_g: 0.002\n"
"""The structure of ``ONE`` as a file."""
