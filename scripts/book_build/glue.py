"""Read the values and the Markdown glued in an executed notebook.

A chapter glues its numbers and sentences (scrapbook's records in its outputs); the pages
this build writes for another system (:mod:`book_build.pages`) and the tests read them
back from the executed notebooks with :func:`glued_values` and :func:`glued_markdown`.
"""

import json
from pathlib import Path


def _glued_outputs(notebook):
    """``(name, data, mime_prefix)`` of every value glued in an executed notebook."""
    for cell in json.loads(Path(notebook).read_text())["cells"]:
        for output in cell.get("outputs", []):
            scrap = output.get("metadata", {}).get("scrapbook")
            if scrap:
                yield scrap["name"], output["data"], scrap["mime_prefix"]


def glued_values(notebook):
    """The values glued in an executed notebook, by name.

    Numbers and strings are evaluated from their ``text/plain`` form; a glued table or
    figure is kept as its text.
    """
    import ast

    values = {}
    for name, data, prefix in _glued_outputs(notebook):
        text = data.get(prefix + "text/plain")
        if text is not None:
            try:
                values[name] = ast.literal_eval(text)
            except (ValueError, SyntaxError):
                values[name] = text
    return values


def glued_markdown(notebook, name):
    """The Markdown form of the value glued as ``name`` in an executed notebook.

    myst-nb pastes Markdown (``{glue:md}``) only within the notebook that glued it, so a
    page written by this script takes the text from the executed notebook of the same
    build. Raises ``KeyError`` when the notebook glued no Markdown under ``name``.
    """
    for glued, data, prefix in _glued_outputs(notebook):
        if glued == name and prefix + "text/markdown" in data:
            return data[prefix + "text/markdown"]
    raise KeyError(f"{notebook}: no Markdown glued as {name!r}")


def glued_values_or_none(notebook):
    """:func:`glued_values` of ``notebook``, or an empty dict when it was not executed."""
    return glued_values(notebook) if Path(notebook).exists() else {}
