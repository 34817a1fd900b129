"""One way to show a table in the book: Markdown, rendered by myst-nb.

:func:`markdown_table` returns a :class:`MarkdownTable`. A notebook cell that ends
with one shows it as a formatted table (Jupyter and myst-nb call
``_repr_markdown_``); ``str()`` gives the Markdown text, for a terminal, a file or
:func:`bva_lib.book.glue.glue`. Nothing here imports IPython or Jupyter.
"""

import numbers

import numpy as np

__all__ = ["MarkdownTable", "markdown_table", "MarkdownText", "SYMBOLS", "typeset", "status_line"]

_SEPARATORS = {
    None: "---",
    "": "---",
    "-": "---",
    "l": ":---",
    "left": ":---",
    "r": "---:",
    "right": "---:",
    "c": ":---:",
    "center": ":---:",
}


class MarkdownTable:
    """A table as Markdown text, displayed as a table by Jupyter and myst-nb.

    Attributes
    ----------
    headers : tuple of str
        The column headings, as given.
    rows : tuple of tuple of str
        The cells as shown (formatted, escaped).
    text : str
        The Markdown source of the table.
    """

    def __init__(self, headers, rows, text):
        self.headers = tuple(headers)
        self.rows = tuple(tuple(row) for row in rows)
        self.text = text

    def _repr_markdown_(self):
        return self.text

    def __str__(self):
        return self.text

    def __repr__(self):
        return self.text

    def __eq__(self, other):
        return isinstance(other, MarkdownTable) and other.text == self.text

    def __hash__(self):
        return hash(self.text)


def _is_number(value):
    return isinstance(value, numbers.Number) and not isinstance(value, bool | np.bool_)


def _escape(text):
    """Cell text safe inside a Markdown table row: ``|`` escaped, one line."""
    return " ".join(str(text).replace("|", "\\|").split())


def _cell(value, fmt):
    if value is None:
        return ""
    if callable(fmt):
        return _escape(fmt(value))
    if fmt is not None and _is_number(value):
        return _escape(format(value, fmt))
    if isinstance(value, bool | np.bool_):
        return "yes" if value else "no"
    return _escape(value)


def _per_column(name, spec, n_columns):
    """``spec`` as one entry per column: a sequence as it is, anything else repeated."""
    if spec is None or isinstance(spec, str) or callable(spec):
        return [spec] * n_columns
    spec = list(spec)
    if len(spec) != n_columns:
        raise ValueError(f"{name} has {len(spec)} entries for {n_columns} columns")
    return spec


def markdown_table(rows, headers, align=None, formats=None):
    """A Markdown table of ``rows`` under ``headers``.

    Parameters
    ----------
    rows : iterable of sequences
        One sequence of cells per row, as many cells as ``headers``. A cell is a
        number, a string (Markdown: math, roles and emphasis pass through), a bool
        (shown as "yes"/"no") or None (an empty cell).
    headers : sequence of str
        Column headings (Markdown).
    align : str or sequence, optional
        Alignment per column: a string of one letter per column such as ``"lrrc"``,
        or a sequence of ``"l"``/``"left"``, ``"r"``/``"right"``, ``"c"``/``"center"``,
        or ``None``/``"-"`` for Markdown's default. Default: numbers right-aligned,
        other columns left as Markdown's default.
    formats : str, callable or sequence, optional
        How numbers are shown: a format specification such as ``".4f"`` for every
        column, a callable applied to each cell, or one entry per column (a
        specification, a callable or None for ``str``). Strings are never formatted
        by a specification, so a column may mix numbers with text such as "--".

    Returns
    -------
    MarkdownTable
        Shows as a table when it ends a notebook cell; ``str()`` is the Markdown.

    Raises
    ------
    ValueError
        If there are no headers, a row has the wrong number of cells, or ``align`` or
        ``formats`` does not match the columns.

    Examples
    --------
    >>> print(markdown_table([("a", 1.23456)], ["name", "value"], formats=[None, ".2f"]))
    | name | value |
    |---|---:|
    | a | 1.23 |
    """
    headers = [str(h) for h in headers]
    n = len(headers)
    if n == 0:
        raise ValueError("markdown_table needs at least one header")
    rows = [list(row) for row in rows]
    for number, row in enumerate(rows):
        if len(row) != n:
            raise ValueError(f"row {number} has {len(row)} cells for {n} columns")
    formats = _per_column("formats", formats, n)
    if align is None:
        numeric = [bool(rows) and all(_is_number(row[k]) for row in rows) for k in range(n)]
        align = ["r" if is_numeric else None for is_numeric in numeric]
    elif isinstance(align, str) and align not in _SEPARATORS:
        align = list(align)
    align = _per_column("align", align, n)
    for a in align:
        if a not in _SEPARATORS:
            raise ValueError(f"unknown alignment {a!r}; use l, r, c or None")
    cells = [[_cell(value, fmt) for value, fmt in zip(row, formats, strict=True)] for row in rows]
    lines = [
        "| " + " | ".join(_escape(h) for h in headers) + " |",
        "|" + "|".join(_SEPARATORS[a] for a in align) + "|",
    ]
    lines += ["| " + " | ".join(row) + " |" for row in cells]
    return MarkdownTable(headers, cells, "\n".join(lines))


class MarkdownText:
    """A line of Markdown, displayed as text by Jupyter and myst-nb (not as raw output).

    Its plain-text form (``text/plain``, what ``{glue:text}`` pastes and a terminal shows)
    is ``plain``: the sentence before its symbols were typeset, or the Markdown itself.

    Attributes
    ----------
    text : str
        The Markdown source.
    plain : str
        The same line as plain text.
    """

    def __init__(self, text, plain=None):
        self.text = str(text)
        self.plain = self.text if plain is None else str(plain)

    def _repr_markdown_(self):
        return self.text

    def _repr_pretty_(self, printer, cycle):
        printer.text(self.plain)

    def __str__(self):
        return self.text

    def __repr__(self):
        return f"MarkdownText({self.text!r})"


SYMBOLS = {"n_η": "$n_\\eta$", "n_x": "$n_x$", "ω_abs": "$\\omega_{abs}$", "R̄": "$\\bar R$"}
"""Plain-text names of symbols in the library's sentences, and their typeset forms."""


def typeset(text):
    """A sentence of the library (``Structure.message``, ...) as Markdown, its symbols typeset.

    The library's sentences are plain text, for the terminal; a page pastes this form
    (myst-nb's ``{glue:md}`` role, format ``myst``), in which n_η reads $n_\\eta$.

    Parameters
    ----------
    text : str

    Returns
    -------
    MarkdownText
    """
    plain = markdown = str(text)
    for name, math in SYMBOLS.items():
        markdown = markdown.replace(name, math)
    return MarkdownText(markdown, plain=plain)


def status_line(label, *sentences):
    """One line of the book saying how a computation ended: a bold label, then sentences.

    The solvers report their outcome in a sentence (``message``); a cell that shows it
    ends with this instead of printing it, so the page shows it as text.

    Parameters
    ----------
    label : str
        What ended, for example ``"The run from rest"``.
    *sentences : str
        The solvers' messages; each is capitalised and ends with a full stop.

    Returns
    -------
    MarkdownText
    """
    parts = []
    for sentence in sentences:
        sentence = str(sentence).strip()
        if not sentence:
            continue
        sentence = sentence[0].upper() + sentence[1:]
        parts.append(sentence if sentence.endswith((".", "!", "?")) else sentence + ".")
    line = typeset(" ".join(parts))
    return MarkdownText(f"**{label}.** {line.text}", plain=f"{label}. {line.plain}")
