"""What a reader sees of an executed notebook, and the faults no page of the book may show."""

import json
import re
from pathlib import Path

# a tqdm bar as text: "desc:  40%|####      | 2/5 [00:03<00:04,  1.50s/it]"
PROGRESS_BAR = re.compile(r"\d+%\|.*\|\s*\d+/\d+|\bit/s\]|\bs/it\]|\?it/s")
PROGRESS_MODELS = {"FloatProgressModel", "IntProgressModel"}
FAULTS = re.compile(r"\bnan\b|\binf\b|Traceback|Warning", re.I)


def reader_texts(path):
    """``(kind, text)`` for every text a reader sees: stream, error, text and glued outputs."""
    found = []
    for cell in json.loads(Path(path).read_text())["cells"]:
        for output in cell.get("outputs", []):
            if output["output_type"] == "stream":
                found.append((output["name"], "".join(output["text"])))
            elif output["output_type"] == "error":
                found.append(("error", f"{output['ename']}: {output['evalue']}"))
            for key, value in output.get("data", {}).items():
                if "text/" in key and not key.endswith("html"):
                    found.append((key, "".join(value)))
    return found


def page_faults(path):
    """What must not be in a built page: stderr, errors, warnings, NaN or inf, progress bars,
    and stray prints (printed output of a cell whose code the page collapses: raw text
    without the code that explains it; such a cell glues its numbers into the prose or
    shows a table or a status line instead).

    Returns
    -------
    list of str
        One line per fault, empty for a clean page.
    """
    faults = []
    for kind, text in reader_texts(path):
        where = f"{Path(path).stem} ({kind}): {text[:200]!r}"
        if kind in ("stderr", "error"):
            faults.append(f"{kind} output in {where}")
        elif PROGRESS_BAR.search(text):
            faults.append(f"progress bar in {where}")
        elif FAULTS.search(text):
            faults.append(f"{FAULTS.search(text).group(0)} in {where}")
    notebook = json.loads(Path(path).read_text())
    for cell in notebook["cells"]:
        if "hide-input" not in cell.get("metadata", {}).get("tags", []):
            continue
        for output in cell.get("outputs", []):
            if output["output_type"] == "stream" and output["name"] == "stdout":
                text = "".join(output["text"])[:200]
                faults.append(f"stray print under collapsed code in {Path(path).stem}: {text!r}")
    widgets = notebook["metadata"].get("widgets", {})
    for state in widgets.values():
        for model in state.get("state", {}).values():
            if model.get("model_name") in PROGRESS_MODELS:
                faults.append(f"progress bar widget in {Path(path).stem}")
    return faults


# a symbol written as its code name or with a plain underscore instead of typeset
PLAIN_SYMBOLS = re.compile(
    r"(?<![\\\w])(?:rbar|n_eta|n_x|omega\d?|mu_[sk]|R_B\w*|f0_g|A[12])\b|n_η|ω_abs"
)  # not a TeX command (\omega) left for MathJax in an output
_NOT_PROSE = re.compile(
    r'<div class="cell_input.*?</div>\s*</div>|<pre.*?</pre>|<code.*?</code>'
    r'|<span class="math[^"]*">.*?</span>|<div class="math[^"]*">.*?</div>|<script.*?</script>',
    re.S,
)


def plain_symbols(page_html):
    """Symbols a built page writes in its prose (text, tables, captions) as plain names.

    Code, its output in ``<pre>`` blocks and typeset mathematics are left out: what is
    left is what a reader reads, where $\\bar R$ must not read ``rbar`` nor $n_\\eta$
    ``n_η``.

    Returns
    -------
    list of str
        Each plain name with some words around it, empty for a clean page.
    """
    import html

    main = page_html[page_html.find("<main") : page_html.find("</main>")]
    text = html.unescape(re.sub(r"<[^>]+>", " ", _NOT_PROSE.sub(" ", main)))
    text = re.sub(r"\s+", " ", text)
    return [text[max(0, m.start() - 40) : m.end() + 20] for m in PLAIN_SYMBOLS.finditer(text)]


# What a reader reads of a built page: its <main>, without code cells, scripts and styles.
_NOT_READ = re.compile(
    r'<div class="cell_input.*?</div>\s*</div>|<script.*?</script>|<style.*?</style>', re.S
)
_TABLE = re.compile(r"<table\b.*?</table>", re.S)
_HEADER_CELL = re.compile(r"<th\b[^>]*>(.*?)</th>", re.S)
# a decimal number as printed: 1.391, 0.0797, 35.61 (not part of a longer token or a version),
# with the unit that follows it, if any
_UNITS = r"rad/s|1/s|m/s²|m/s|mm|Hz|kg|kN|MPa|m|s|g|t|N|%|°|degrees"
_DECIMAL = re.compile(rf"(?<![\w.\-])(\d+\.\d+)(?![\w.])\s?({_UNITS})?(?![\w/²])")
_BARE_DECIMAL = re.compile(rf"(?<![\w.\-])(\d+\.\d+)(?![\w.])(?!\s?(?:{_UNITS})(?![\w/²]))")
_HEADER_UNIT = re.compile(rf"\(({_UNITS})\)\s*$")
_ROW = re.compile(r"<tr\b.*?</tr>", re.S)
_CELL = re.compile(r"<t[hd]\b[^>]*>(.*?)</t[hd]>", re.S)


def _text(fragment):
    import html

    return re.sub(r"\s+", " ", html.unescape(re.sub(r"<[^>]+>", " ", fragment)))


def read_text(page_html):
    """The text a reader reads on a built page, with the tables that compare the book's
    numbers with the paper's left out (a table with a column headed "paper": there the book's
    value carries the figures that show the difference, by the precision policy). A number
    in a table's cell is followed by its column's unit, given in the header as "(m/s²)"."""
    start = page_html.find("<main")
    main = page_html[start : page_html.find("</main>")] if start >= 0 else page_html
    main = _NOT_READ.sub(" ", main)

    def keep(table):
        headers = [_text(cell).strip() for cell in _HEADER_CELL.findall(table.group(0))]
        if "paper" in [header.lower() for header in headers]:
            return " "
        units = [(_HEADER_UNIT.search(header) or [None, ""])[1] for header in headers]
        lowered = [header.lower() for header in headers]
        unit_column = lowered.index("unit") if "unit" in lowered else None
        rows = []
        for row in _ROW.findall(table.group(0)):
            cells = [_text(cell).strip() for cell in _CELL.findall(row)]
            if "<th" not in row:
                given = [cells[unit_column]] * len(cells) if unit_column is not None else units
                cells = [
                    _BARE_DECIMAL.sub(rf"\1 {unit}", cell) if unit else cell
                    for cell, unit in zip(cells, given + [""] * len(cells), strict=False)
                ]
            rows.append(" | ".join(cells))
        return " ; ".join(rows)

    return _text(_TABLE.sub(keep, main))


def significant_figures(number):
    """Significant figures of a decimal as printed: ``"0.0797"`` 3, ``"1.030"`` 4."""
    return len(number.replace(".", "").lstrip("0"))


def renderings(value, texts, least_figures=3):
    """How the texts print ``value``: each decimal with at least ``least_figures``
    significant figures that rounds from it, with its unit, and the pages it is on.

    Parameters
    ----------
    value : float
    texts : dict of str to str
        Page name to the text a reader reads (:func:`read_text`).

    Returns
    -------
    dict of (str, str) to set of str
        Printed form and its unit ("" for none) to the pages that print it.
    """
    found = {}
    for page, text in texts.items():
        for match in _DECIMAL.finditer(text):
            printed, unit = match.group(1), (match.group(2) or "").replace("degrees", "°")
            if significant_figures(printed) < least_figures:
                continue
            half_unit = 0.5 * 10.0 ** -len(printed.split(".")[1])
            if abs(float(printed) - abs(value)) <= half_unit * (1 + 1e-9):
                found.setdefault((printed, unit), set()).add(page)
    return found


def two_values(values, texts, quoted=()):
    """The numbers a book prints in two forms: the glued values that appear, on one page or
    several, with two different roundings (1.391 m here, 1.3913 m there).

    Two roundings of one value are compared only when they carry the same unit (or none):
    with two different units they are two quantities that happen to be close (a radius of
    1.33 m, a frequency of 1.329 rad/s), not one written twice. A table's cell takes its
    unit from its column's header, "(m/s²)", or from the row's cell under "unit".

    Parameters
    ----------
    values : dict of str to float
        The glued numbers by name (``chapter::name``).
    texts : dict of str to str
        Page name to the text a reader reads (:func:`read_text`).
    quoted : iterable of str
        Printed forms that are not the book's (the paper's numbers as the paper prints them).

    Returns
    -------
    list of str
        One line per number printed in two forms, empty when each has one.
    """
    quoted = set(quoted)
    faults = []
    for name, value in values.items():
        if value == 0 or float(f"{abs(value):.2g}") == abs(value):
            continue  # a round number (0.05, 20): its printed forms say nothing of a rounding
        forms = {k: v for k, v in renderings(value, texts).items() if k[0] not in quoted}
        clashes = {(a, b) for a in forms for b in forms if a[0] < b[0] and a[1] == b[1]}
        if clashes:
            where = "; ".join(
                f"{' '.join(filter(None, (a, unit)))} on {', '.join(sorted(forms[a, unit]))}"
                for a, unit in sorted({f for pair in clashes for f in pair})
            )
            faults.append(f"{name} = {value!r} printed as {where}")
    return faults


def book_numbers(executed, glued_values):
    """The finite numbers glued in the executed notebooks, by ``chapter::name``;
    ``glued_values`` is the build script's reader of one notebook
    (``scripts/build_book.py``)."""
    import math

    return {
        f"{notebook.stem}::{name}": float(value)
        for notebook in sorted(Path(executed).glob("*.ipynb"))
        for name, value in glued_values(notebook).items()
        if isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)
    }


def site_texts(site):
    """What a reader reads on each page of a built site (the API reference and the
    generated index pages left out), by page name."""
    skip = {"genindex.html", "search.html", "py-modindex.html"}
    return {
        page.relative_to(site).as_posix(): read_text(page.read_text(encoding="utf-8"))
        for page in sorted(Path(site).rglob("*.html"))
        if "_api" not in page.parts and page.name not in skip
    }


# a code literal that is not a cross-reference: <code class="docutils literal ...">, no "xref"
_LITERAL = re.compile(r'<code class="(?![^"]*\bxref\b)[^"]*\bliteral\b[^"]*">(.*?)</code>', re.S)
# a Markdown table printed as text: its rule of dashes between pipes
_RAW_TABLE = re.compile(r"\|\s*:?-{3,}:?\s*\|")


def bare_library_paths(page_html):
    """Library names a page's prose writes as plain code instead of a link to the API
    reference (``bva_lib.rolling.thresholds.transient_window`` not made a ``{py:func}`` role)."""
    start = page_html.find("<main")
    main = page_html[start : page_html.find("</main>")] if start >= 0 else page_html
    main = _NOT_READ.sub(" ", main)
    main = re.sub(r"<pre.*?</pre>", " ", main, flags=re.S)
    return [
        _text(literal).replace(" ", "")
        for literal in _LITERAL.findall(main)
        if _text(literal).strip().startswith("bva_lib")
    ]


def raw_markdown_tables(page_html):
    """Markdown tables a page prints as text (pipes and dashes) instead of rendering them."""
    text = read_text(page_html)
    return [text[max(0, m.start() - 60) : m.end() + 20] for m in _RAW_TABLE.finditer(text)]


if __name__ == "__main__":  # python tests/pages.py SITE EXECUTED: what the checks find
    import sys

    from conftest import load_script

    from bva_lib.book.paper import PAPER_VALUES

    site, executed = Path(sys.argv[1]), Path(sys.argv[2])
    quoted = {f"{v.value:.{v.decimals}f}" for v in PAPER_VALUES.values()}
    numbers = book_numbers(executed, load_script("build_book").glued_values)
    for line in two_values(numbers, site_texts(site), quoted):
        print("two values:", line)
    for page in sorted(site.rglob("*.html")):
        if "_api" in page.parts:
            continue
        html_text = page.read_text(encoding="utf-8")
        for path in bare_library_paths(html_text):
            print(f"bare library path: {page.name}: {path}")
        for table in raw_markdown_tables(html_text):
            print(f"raw table: {page.name}: {table!r}")
