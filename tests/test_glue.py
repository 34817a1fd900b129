"""The book's glue writes what myst-nb's glue writes, without importing nbformat."""

import subprocess
import sys
import unittest.mock

import numpy as np
import pytest

from bva_lib.book import glue as book_glue
from bva_lib.book.tables import MarkdownText, markdown_table


def recorded(module, attribute, call):
    calls = []
    with unittest.mock.patch.object(module, attribute, lambda *a, **k: calls.append((a, k))):
        call()
    return calls


@pytest.mark.parametrize("display", [True, False])
@pytest.mark.parametrize(
    "value",
    [
        1.3913,
        np.float64(0.3496),
        "text",
        MarkdownText("$\\bar R$ = 4.3 m", plain="rbar = 4.3 m"),
        markdown_table([(1, 2)], ["a", "b"]),
    ],
    ids=["float", "numpy", "str", "markdown", "table"],
)
def test_the_output_is_myst_nb_s(value, display):
    import IPython.display
    import myst_nb.ext.glue

    theirs = recorded(
        myst_nb.ext.glue, "ipy_display", lambda: myst_nb.glue("key", value, display=display)
    )
    ours = recorded(
        IPython.display, "display", lambda: book_glue.glue("key", value, display=display)
    )
    assert ours == theirs and len(ours) == 1
    assert book_glue.GLUE_PREFIX == myst_nb.ext.glue.GLUE_PREFIX


def test_gluing_imports_neither_nbformat_nor_jsonschema():
    code = (
        "import sys; from bva_lib.book.glue import glue; glue('a', 1.0, display=False); "
        "print(sorted({'nbformat', 'jsonschema', 'myst_nb'} & set(sys.modules)))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
