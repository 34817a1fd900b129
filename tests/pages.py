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
