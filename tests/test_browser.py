"""Every page of the built book in headless Chromium, with the network cut off.

Each page is served from a local HTTP server; any request to another host is
blocked and counts as a failure. A page passes when no request failed, the console
shows no error, every image loaded, every equation was typeset by the vendored
MathJax (no raw TeX left), and saved widget states were rendered. A page with a
problem is saved as a screenshot in ``_build/screenshots/``.
"""

import re
import shutil
from pathlib import Path

import pytest
import yaml
from browser import chromium, inspect_page, open_page, serve

ROOT = Path(__file__).resolve().parent.parent
SCREENSHOTS = ROOT / "_build" / "screenshots"


@pytest.fixture(scope="module")
def browser():
    with chromium() as browser:
        yield browser


def _toc_pages():
    toc = yaml.safe_load((ROOT / "book" / "_toc.yml").read_text())
    pages = [toc["root"]]
    for part in toc["parts"]:
        pages += [chapter["file"] for chapter in part["chapters"]]
    return pages


@pytest.fixture(scope="module")
def inspected(built_site, browser):
    """Every page of the site, each loaded once: ``{name: (problems, state)}``.

    ``state`` is what :func:`browser.inspect_page` read in the page (None when the page did
    not load). A page with a problem is saved as a screenshot.
    """
    pages = sorted(p.relative_to(built_site).as_posix() for p in built_site.glob("**/*.html"))
    pages = [p for p in pages if not p.startswith("_")]  # _static, _sources
    results = {}
    with serve(built_site) as base:
        for name in pages:
            if name == "index.html":  # a redirect to intro.html
                continue
            page, log = open_page(browser, base)
            state = None
            try:
                found, state = inspect_page(page, log, base + name)
                if name.startswith("executed/") and not state["math"]:
                    found.append("no math on a chapter page: is MathJax's input recognised?")
                if found:  # a picture of the page with the problem, for the reader of the log
                    shot = SCREENSHOTS / (name.removesuffix(".html").replace("/", "__") + ".png")
                    shot.parent.mkdir(parents=True, exist_ok=True)
                    page.screenshot(path=str(shot), full_page=True)
            except Exception as error:  # a time-out: record it, go on with the other pages
                found = [f"page did not load: {error}"]
            finally:
                page.context.close()
            results[name] = (found, state)
    return results


def test_every_page_renders_offline(inspected):
    for doc in _toc_pages():
        assert f"{doc}.html" in inspected, f"{doc} is in the table of contents but was not built"
    problems = {name: found for name, (found, _) in inspected.items() if found}
    assert not problems, "\n".join(f"{n}: {p}" for n, ps in problems.items() for p in ps)


def test_explorer_page_shows_its_saved_widgets(built_site, browser):
    with serve(built_site) as base:
        page, log = open_page(browser, base)
        try:
            found, state = inspect_page(page, log, base + "executed/10_explorer.html")
            sizes = page.eval_on_selector_all(
                ".jupyter-widgets img", "els => els.map(e => [e.naturalWidth, e.naturalHeight])"
            )
            text = page.inner_text("body")
        finally:
            page.context.close()
    assert not found
    assert state["widgets"] >= 6  # one slider per parameter
    # the two figures of the saved state, as images inside the widget area
    assert len(sizes) == 2 and all(w > 300 and h > 200 for w, h in sizes), sizes
    assert "live Python kernel" in text and "make explore" in text


def test_the_site_names_no_outside_script(built_site):
    """No script, style sheet or font is loaded from outside the site."""
    pattern = re.compile(r'<(?:script|link)[^>]+(?:src|href)="(https?:)?//', re.IGNORECASE)
    offenders = [
        p.name for p in built_site.glob("**/*.html") if pattern.search(p.read_text("utf-8"))
    ]
    assert not offenders


# bytes: the built site, pages, pictures and vendored files (16.09 MB with the library
# reference at one page per module of the layout by topic: 74 pages, 3.0 MB; 15.05 MB before,
# with 40)
SITE_BUDGET = 16_500_000


def test_the_site_weighs_at_most_its_budget_and_draws_icons_from_the_font(built_site, browser):
    files = [p for p in built_site.rglob("*") if p.is_file()]
    total = sum(p.stat().st_size for p in files)
    assert total <= SITE_BUDGET, f"the site weighs {total / 1e6:.2f} MB"
    assert not any(p.name.startswith("fontawesome.js") for p in files)  # 1.5 MB of SVG icons
    with serve(built_site) as base:
        page, log = open_page(browser, base)
        try:
            page.goto(base + "intro.html", wait_until="networkidle")
            icon = page.evaluate(
                """() => {
                const shown = [...document.querySelectorAll("i.fa-solid")].filter(
                    (i) => i.getBoundingClientRect().width > 0);
                const i = shown[0], before = getComputedStyle(i, "::before");
                return {font: before.fontFamily, glyph: before.content, shown: shown.length,
                        width: i.getBoundingClientRect().width};
            }"""
            )
        finally:
            page.context.close()
    assert "Font Awesome" in icon["font"] and icon["glyph"] not in ("", "none"), icon
    assert icon["shown"] >= 3 and icon["width"] > 5, icon  # drawn, not an empty box
    assert not log.failed, log.failed


# The checks above must be able to fail: break a copy of a page and look again.


def _inspect(site, browser, page_name):
    with serve(site) as base:
        page, log = open_page(browser, base)
        try:
            found, _ = inspect_page(page, log, base + page_name)
        finally:
            page.context.close()
    return found


def _broken_copy(built_site, tmp_path, page, old, new):
    site = tmp_path / "site"
    shutil.copytree(built_site, site, ignore=shutil.ignore_patterns("executed"))
    (site / "executed").mkdir()
    text = (built_site / page).read_text("utf-8")
    assert old in text
    (site / page).write_text(text.replace(old, new, 1), "utf-8")
    return site


@pytest.mark.parametrize(
    "old, new, expected",
    [
        (
            '<span class="math',
            '<span class="math">\\(\\notamacro{x}\\)</span> <span class="math',
            "MathJax error",
        ),
        (
            "<img alt=",
            '<img src="_images/missing.png" alt="missing"> <img alt=',
            "image not loaded",
        ),
        (
            "</body>",
            '<script src="https://example.invalid/x.js"></script></body>',
            "request outside the site",
        ),
        ("</body>", "<script>undefined_function()</script></body>", "console error"),
        ("</article>", "<p>left over: \\omega_1 = \\frac{a}{b}</p></article>", "raw TeX"),
        (
            "</article>",
            "<pre>frequencies:  40%|████      | 24/61 [00:03&lt;00:05]</pre></article>",
            "progress bar",
        ),
        (
            "</article>",
            "<pre>Traceback (most recent call last):\n  File x</pre></article>",
            "traceback",
        ),
        (
            "</article>",
            '<div class="output stderr"><pre>RuntimeWarning: overflow</pre></div></article>',
            "raw output shown",
        ),
        ('<span class="caption-number">', '<span class="caption-gone">', "numbered caption"),
    ],
    ids=[
        "math-error",
        "missing-image",
        "outside-request",
        "script-error",
        "raw-tex",
        "progress-bar",
        "traceback",
        "stderr",
        "unnumbered-figure",
    ],
)
def test_the_checks_catch_a_broken_page(built_site, browser, tmp_path, old, new, expected):
    page_name = "executed/02_linear_afc.html"
    site = _broken_copy(built_site, tmp_path, page_name, old, new)
    found = _inspect(site, browser, page_name)
    assert any(expected in problem for problem in found), found


def test_pages_without_mathjax_fail(built_site, browser, tmp_path):
    page_name = "executed/02_linear_afc.html"
    site = _broken_copy(
        built_site, tmp_path, page_name, 'src="../_static/vendor/mathjax/', 'data-gone="'
    )
    found = _inspect(site, browser, page_name)
    assert any("MathJax is not loaded" in p for p in found), found
    assert any("math not typeset" in p for p in found), found
    assert not any("failed request" in p for p in found), found  # nothing else was broken


def test_every_chapter_offers_its_executed_notebook(built_site):
    """The download button of each chapter gives the executed notebook, outputs included."""
    import json

    for page in sorted((built_site / "executed").glob("*.html")):
        links = re.findall(r'href="(\.\./_sources/executed/[^"]+\.ipynb)"', page.read_text())
        assert links, f"{page.name} has no download link for its notebook"
        notebook = json.loads((page.parent / links[0]).resolve().read_text())
        outputs = [o for c in notebook["cells"] if c["cell_type"] == "code" for o in c["outputs"]]
        assert outputs, f"{links[0]} has no outputs"


def _hidden_inputs(notebook_path):
    """Cells of an executed notebook whose input the book collapses (tag ``hide-input``)."""
    import json

    cells = json.loads(Path(notebook_path).read_text())["cells"]
    return sum("hide-input" in c.get("metadata", {}).get("tags", []) for c in cells)


def test_code_inputs_are_collapsed_where_intended(built_site, inspected):
    """Every cell tagged hide-input shows its code only on a click, and no other does."""
    pages = sorted((built_site / "executed").glob("*.html"))
    assert pages
    wrong = {}
    for html in pages:
        intended = _hidden_inputs(built_site / "_sources" / "executed" / f"{html.stem}.ipynb")
        _, state = inspected[f"executed/{html.name}"]
        shown = None if state is None else state["collapsedInputs"]
        if shown != intended:
            wrong[html.stem] = (shown, intended)
    assert not wrong, f"collapsed inputs shown against intended: {wrong}"


def _content_pages(built_site):
    return [
        p
        for p in sorted(built_site.glob("**/*.html"))
        if not p.relative_to(built_site).as_posix().startswith("_")
    ]


def test_every_citation_resolves_to_a_dated_reference(built_site):
    """Each citation links to an entry of the references page; no entry lacks its year."""
    references = (built_site / "references.html").read_text("utf-8")
    entries = dict(
        re.findall(
            r'<div class="citation" id="([^"]+)" role="doc-biblioentry">(.*?)</div>',
            references,
            re.S,
        )
    )
    assert len(entries) >= 10
    undated = [key for key, text in entries.items() if "n.d." in text]
    assert not undated, f"references without a date: {undated}"
    citations = 0
    for page in _content_pages(built_site):
        text = page.read_text("utf-8")
        for span in re.findall(r'<span class="bibtex-citation"[^>]*>(.*?)</span>', text, re.S):
            targets = re.findall(r'href="[^"]*references\.html#([^"]+)"', span)
            assert targets, f"{page.name}: a citation without a link: {span[:120]}"
            assert all(t in entries for t in targets), f"{page.name}: unresolved {targets}"
            assert "n.d." not in span, f"{page.name}: an undated citation {span[:120]}"
            citations += 1
        assert "[?]" not in text or page.name == "search.html", f"{page.name}: unresolved [?]"
    assert citations >= 10
