"""The book's one table helper, bva_lib.book.tables.markdown_table."""

import math
import re
from pathlib import Path

import numpy as np
import pytest

import bva_lib.book
from bva_lib.book.tables import MarkdownTable, markdown_table


def lines(table):
    return str(table).splitlines()


def test_markdown_text_and_notebook_display_are_the_same():
    table = markdown_table([("a", 1.5), ("b", 2)], ["name", "value"])
    assert isinstance(table, MarkdownTable)
    assert table._repr_markdown_() == str(table) == table.text
    assert lines(table) == ["| name | value |", "|---|---:|", "| a | 1.5 |", "| b | 2 |"]
    assert table.headers == ("name", "value")
    assert table.rows == (("a", "1.5"), ("b", "2"))


@pytest.mark.parametrize("module", ["tables", "paper"])
def test_no_jupyter_import_in_the_faces_that_make_tables(module):
    source = (Path(bva_lib.book.__file__).parent / f"{module}.py").read_text()
    imports = [line for line in source.splitlines() if re.match(r"\s*(import|from) ", line)]
    assert not [line for line in imports if re.search(r"IPython|myst_nb|jupyter", line)]


@pytest.mark.parametrize(
    ("align", "separator"),
    [
        ("lrc", "|:---|---:|:---:|"),
        (["left", "right", "center"], "|:---|---:|:---:|"),
        ([None, "r", "-"], "|---|---:|---|"),
        ("r", "|---:|---:|---:|"),
    ],
)
def test_alignment(align, separator):
    table = markdown_table([(1, 2, 3)], ["x", "y", "z"], align=align)
    assert lines(table)[1] == separator


def test_default_alignment_right_for_numeric_columns_only():
    table = markdown_table([("a", 1.0, True), ("b", np.float64(2.0), False)], ["s", "n", "flag"])
    assert lines(table)[1] == "|---|---:|---|"
    assert lines(table)[2:] == ["| a | 1.0 | yes |", "| b | 2.0 | no |"]


def test_formats_per_column_and_for_all():
    rows = [("steel", 0.74123, 12345.6), ("PTFE", 0.04, math.nan)]
    table = markdown_table(rows, ["pair", "mu", "force"], formats=[None, ".2f", ".0f"])
    assert lines(table)[2:] == ["| steel | 0.74 | 12346 |", "| PTFE | 0.04 | nan |"]
    table = markdown_table([(1.23456, "--")], ["a", "b"], formats=".3f")
    assert lines(table)[2] == "| 1.235 | -- |"  # text is never formatted by a specification
    table = markdown_table([(0.5,)], ["p"], formats=lambda v: f"{100 * v:.0f} %")
    assert lines(table)[2] == "| 50 % |"


def test_pipes_are_escaped_and_cells_kept_on_one_line():
    table = markdown_table([("a|b", "two\nlines")], ["x | y", "z"])
    assert lines(table)[0] == "| x \\| y | z |"
    assert lines(table)[2] == "| a\\|b | two lines |"
    assert len(lines(table)) == 3


def test_none_is_an_empty_cell_and_markdown_passes_through():
    table = markdown_table([("$n_\\eta$", None, "**no**")], ["a", "b", "c"])
    assert lines(table)[2] == "| $n_\\eta$ |  | **no** |"


def test_empty_table_has_its_header():
    assert lines(markdown_table([], ["a", "b"])) == ["| a | b |", "|---|---|"]


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"rows": [(1, 2)], "headers": []}, "at least one header"),
        ({"rows": [(1, 2)], "headers": ["a"]}, "row 0 has 2 cells for 1 columns"),
        ({"rows": [(1,)], "headers": ["a"], "align": "x"}, "unknown alignment 'x'"),
        ({"rows": [(1, 2)], "headers": ["a", "b"], "align": "lrc"}, "align has 3 entries"),
        ({"rows": [(1,)], "headers": ["a"], "formats": [".1f", ".2f"]}, "formats has 2 entries"),
    ],
)
def test_bad_input(kwargs, message):
    with pytest.raises(ValueError, match=message):
        markdown_table(**kwargs)


def test_status_line_is_markdown_text_with_full_sentences():
    from bva_lib.book.tables import status_line

    line = status_line("The run from rest", "integrated to 200 s", "converged after 40 periods.")
    assert line._repr_markdown_() == (
        "**The run from rest.** Integrated to 200 s. Converged after 40 periods."
    )
    assert str(status_line("Empty", "")) == "**Empty.** "
    typeset_line = status_line("Step 2", "flat for n_η = 0.1 1/s")
    assert typeset_line.text == "**Step 2.** Flat for $n_\\eta$ = 0.1 1/s."
    assert typeset_line.plain == "Step 2. Flat for n_η = 0.1 1/s."


def test_a_library_sentence_is_typeset_for_the_page():
    from bva_lib.book.tables import MarkdownText, typeset

    message = bva_lib.structure_from({}).message
    shown = typeset(message)
    assert isinstance(shown, MarkdownText) and "n_η" in message
    assert "$n_\\eta$" in shown.text and "n_η" not in shown.text
    assert "$\\bar R$" in shown.text and "R̄" not in shown.text
    untyped = shown.text.replace("$n_\\eta$", "n_η").replace("$\\bar R$", "R̄")
    assert untyped == message  # nothing else changed
    from IPython.core.formatters import DisplayFormatter

    data, _ = DisplayFormatter().format(shown)
    assert data == {"text/plain": message, "text/markdown": shown.text}  # glue:text, glue:md
