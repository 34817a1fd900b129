"""The command line's output (bva_lib.cli.output): every number with its unit, the tables."""

import re

import pytest
from cli_runs import ONE, PAPER_GIVEN, run_json, run_text, without_units

from bva_lib.cli import format_table


def is_numeric(value):
    if isinstance(value, bool) or value is None:
        return False
    if isinstance(value, int | float):
        return True
    if isinstance(value, list):
        return any(is_numeric(item) for item in value) and all(
            item is None or is_numeric(item) for item in value
        )
    return False


def assert_units_everywhere(block, where="document"):
    """Every numeric key of ``block`` and of every block in it has an entry in its units."""
    units = block.get("units", {})
    for key, value in block.items():
        if key == "units":
            continue
        if isinstance(value, dict):
            assert_units_everywhere(value, f"{where}.{key}")
        elif isinstance(value, list) and value and all(isinstance(row, dict) for row in value):
            for row in value:  # rows of a table, under the block's units
                for name, item in row.items():
                    if is_numeric(item):
                        assert units.get(name), f"{where}.{key}[].{name} has no unit"
        elif is_numeric(value):
            assert isinstance(units.get(key), str) and units[key], f"{where}.{key} has no unit"


def is_number(text):
    parts = text.split(" to ")
    try:
        [float(part) for part in parts]
    except ValueError:
        return False
    return True


def assert_text_shows_units(text):
    """The system line, and every table column or row holding numbers, shows its unit."""
    lines = text.splitlines()
    assert lines[0].startswith("system: ") and lines[1].startswith("absorber: ")
    # the frequency, damping and force are echoed in engineers' units in brackets
    plain = re.sub(r" \([^)]*\)", "", lines[0])
    assert (
        plain != lines[0] and " Hz, a period of " in lines[0] and "a damping ratio of" in lines[0]
    )
    for part in plain.removeprefix("system: ").split(", "):
        name, value = part.split(" = ")
        if name != "nu":  # the mass ratio has no unit
            assert len(value.split(" ")) == 2, part
    header, rule, *rows = lines[2:]
    spans = [match.span() for match in re.finditer(r"-+", rule)]
    assert rows and len(spans) >= 2

    def cells(line):
        return [line[start:end].strip() for start, end in spans]

    headers = cells(header)
    table = [cells(row) for row in rows]
    if headers == ["quantity", "value", "unit"]:
        for name, value, unit in table:
            if is_number(value):
                assert unit, f"{name} = {value} has no unit"
    else:
        for index, title in enumerate(headers):
            if any(is_number(row[index]) for row in table):
                assert re.search(r"\(.+\)$", title), f"column {title!r} has no unit"
    return headers, table


COMMANDS = {
    "tune": ("tune", "--method", "all"),
    "tune given": ("tune", *ONE, "--rbar", "5", "--n-eta", "0.1"),
    "simulate steady": ("simulate", "--steady", "--omega", "1.1", *ONE),
    "simulate trajectory": ("simulate", "--omega", "1.1", "--t-end", "20", *ONE),
    "simulate detaching": (
        "simulate",
        "--steady",
        *PAPER_GIVEN,
        "--f0-g",
        "0.1",
        "--omega",
        "1.3641441",
    ),
    "simulate spatial": ("simulate", "--spatial", "--omega", "1.3", "--t-end", "20"),
    "sweep": ("sweep", "--n", "3", *ONE),
    "design": ("design", "--mass", "2e5", *ONE),
    "design wind": ("design", "--mass", "2e5", *ONE, "--wind-speed", "30", "--drag-area", "30"),
}


@pytest.mark.parametrize("argv", list(COMMANDS.values()), ids=list(COMMANDS))
def test_every_number_carries_its_unit(capsys, argv):
    document = run_json(capsys, *argv)
    assert_units_everywhere(document)
    assert document["params"]["units"]["omega0"] == "rad/s"
    assert document["params"]["units"]["nu"] == "1"
    assert set(document["params"]["units"]) == set(without_units(document["params"]))
    assert set(document["absorber"]["units"]) >= {"rbar", "n_eta", "linear_peak"}
    headers, _ = assert_text_shows_units(run_text(capsys, *argv))
    if argv[0] == "design" and "--wind-speed" in argv:
        assert set(document["wind"]["units"]) >= {"RMS x with the ball", "friction needed"}
    if argv[0] == "sweep":
        assert "mu_max (1 (friction coefficient))" in headers


def test_format_table_takes_key_header_and_unit():
    rows = [{"a": 1.5, "b": "x", "c": True}, {"a": 20.25, "b": "yz", "c": False}]
    text = format_table((("a", "alpha", "m"), ("b", "name", ""), ("c", "flag", "")), rows)
    assert text.splitlines() == [
        "alpha (m)  name  flag",
        "---------  ----  ----",
        "      1.5  x      yes",
        "    20.25  yz      no",
    ]
