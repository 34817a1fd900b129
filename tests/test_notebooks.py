"""The notebooks under papermill, the source notebooks, and the built book."""

import json
import re
from pathlib import Path

import pytest
from pages import page_faults, plain_symbols

ROOT = Path(__file__).resolve().parent.parent
SOURCES = sorted((ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb"))
EXPECTED = [
    "01_model",
    "02_linear_afc",
    "03_optimum_tuning",
    "04_friction_time",
    "05_friction_frequency",
    "06_contact_reaction",
    "07_nonlinear_afc",
    "08_nonlinear_tuning",
    "09_optimal_design",
    "10_explorer",
    "11_sliding",
    "12_spatial_motion",
    "13_earthquakes_and_wind",
    "14_designing_an_absorber",
]
WIDGET_PAGES = ["10_explorer"]  # figures are widget images, checked in test_browser.py


def load(path):
    return json.loads(Path(path).read_text())


def test_the_book_has_its_notebooks():
    names = [p.stem for p in SOURCES]
    assert names[: len(EXPECTED)] == EXPECTED
    toc = (ROOT / "book" / "_toc.yml").read_text()
    for name in names:
        assert f"executed/{name}" in toc, f"{name} is not in book/_toc.yml"


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: p.stem)
def test_source_notebook_is_clean(path):
    notebook = load(path)
    assert notebook["metadata"]["kernelspec"]["name"] == "python3"
    code = [c for c in notebook["cells"] if c["cell_type"] == "code"]
    for cell in code:
        assert cell.get("outputs") == [], f"{path.name} holds outputs"
        assert cell.get("execution_count") is None, f"{path.name} holds execution counts"
    tagged = [c for c in code if "parameters" in c["metadata"].get("tags", [])]
    assert len(tagged) == 1, f"{path.name} needs exactly one cell tagged 'parameters'"
    # the parameters cell holds plain assignments only, so papermill can override them
    for line in "".join(tagged[0]["source"]).splitlines():
        stripped = line.split("#")[0].strip()
        assert not stripped or re.match(r"^[A-Za-z_]\w* = ", stripped), line


@pytest.mark.parametrize("name", EXPECTED)
def test_notebook_executes_without_errors(executed_notebooks, name):
    notebook = load(executed_notebooks[name])
    errors = [
        output
        for cell in notebook["cells"]
        for output in cell.get("outputs", [])
        if output.get("output_type") == "error"
    ]
    assert not errors
    images = [
        output
        for cell in notebook["cells"]
        for output in cell.get("outputs", [])
        if "image/png" in output.get("data", {})
    ]
    if name in WIDGET_PAGES:  # its figures are PNG images inside the saved widget state
        state = notebook["metadata"]["widgets"]["application/vnd.jupyter.widget-state+json"]
        images = [
            model
            for model in state["state"].values()
            if model["model_name"] == "ImageModel" and model["state"].get("format") == "png"
        ]
        assert len(images) == 2, f"{name}: {len(images)} figures in its widget state"
    assert images, f"{name} draws no figure"


@pytest.mark.parametrize("name", EXPECTED)
def test_executed_page_shows_no_warning_error_nan_or_progress_bar(executed_notebooks, name):
    assert not page_faults(executed_notebooks[name]), page_faults(executed_notebooks[name])


def test_page_faults_are_found(tmp_path):
    """The check above fails on each kind of fault (and passes a clean page)."""
    clean = {"output_type": "stream", "name": "stdout", "text": ["A1 = 0.4 m\n"]}
    outputs = {
        "clean": clean,
        "stderr": {"output_type": "stream", "name": "stderr", "text": ["oops"]},
        "warning": {**clean, "text": ["RuntimeWarning: overflow"]},
        "nan": {**clean, "text": ["mu_max = nan"]},
        "bar": {
            "output_type": "display_data",
            "metadata": {},
            "data": {"text/plain": "levels:  40%|####      | 2/5 [00:03<00:04, 1.5s/it]"},
        },
        "error": {"output_type": "error", "ename": "IndexError", "evalue": "x", "traceback": []},
    }
    stray = {"cell_type": "code", "outputs": [clean], "metadata": {"tags": ["hide-input"]}}
    path = tmp_path / "stray.ipynb"
    path.write_text(json.dumps({"cells": [stray], "metadata": {}}))
    assert page_faults(path) and "stray print" in page_faults(path)[0]
    for kind, output in outputs.items():
        notebook = {"cells": [{"cell_type": "code", "outputs": [output]}], "metadata": {}}
        path = tmp_path / f"{kind}.ipynb"
        path.write_text(json.dumps(notebook))
        assert bool(page_faults(path)) == (kind != "clean"), kind


def _notebook(path, sources):
    """Write a notebook of code cells ``sources`` to ``path``."""
    cells = [{"cell_type": "code", "metadata": {}, "source": s, "outputs": []} for s in sources]
    for number, cell in enumerate(cells):
        cell.update(execution_count=None, id=f"cell-{number}")
    path.parent.mkdir(exist_ok=True)
    kernel = {"name": "python3", "display_name": "Python 3", "language": "python"}
    metadata = {"kernelspec": kernel}
    path.write_text(
        json.dumps({"cells": cells, "metadata": metadata, "nbformat": 4, "nbformat_minor": 5})
    )
    return path


@pytest.mark.parametrize("jobs", [1, 2])
def test_failing_notebook_stops_and_publishes_nothing(build_book, tmp_path, jobs):
    """One by one and two at a time: the failure names its cell, the other one is stopped."""
    import time

    boom = ["x = 1", "raise RuntimeError('boom')"]
    failing = _notebook(tmp_path / "src" / "99_fails.ipynb", boom)
    slow = _notebook(tmp_path / "src" / "98_slow.ipynb", ["import time", "time.sleep(120)"])
    before = failing.read_text()
    out_dir = tmp_path / "executed"
    out_dir.mkdir()
    (out_dir / "previous.ipynb").write_text("{}")
    notebooks = [failing] if jobs == 1 else [slow, failing]
    started = time.perf_counter()
    with pytest.raises(build_book.NotebookFailed) as error:
        build_book.execute_notebooks(out_dir, notebooks=notebooks, quiet=True, jobs=jobs)
    assert time.perf_counter() - started < 60  # the slow one did not run to its end
    message = str(error.value)
    assert "99_fails.ipynb" in message and "cell 1" in message and "boom" in message
    assert sorted(p.name for p in out_dir.iterdir()) == ["previous.ipynb"]
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".executed")]
    assert failing.read_text() == before  # the source is never written to


def test_notebooks_run_two_at_a_time_get_their_own_parameters_and_no_progress_bars(
    build_book, tmp_path
):
    sources = ["import os", "print(os.environ.get('BVA_HEADLESS'), x)"]
    folder = tmp_path / "src"
    notebooks = [_notebook(folder / f"0{k}_n.ipynb", ["x = 0", *sources]) for k in (1, 2, 3)]
    for notebook in notebooks:
        cells = json.loads(notebook.read_text())
        cells["cells"][0]["metadata"]["tags"] = ["parameters"]
        notebook.write_text(json.dumps(cells))
    paths = build_book.execute_notebooks(
        tmp_path / "out",
        notebooks=notebooks,
        quiet=True,
        jobs=2,
        parameters=lambda notebook: {"x": int(notebook.name[1])},
    )
    printed = [
        "".join(o["text"])
        for path in paths
        for c in load(path)["cells"]
        for o in c.get("outputs", [])
        if o.get("name") == "stdout"
    ]
    assert printed == ["1 1\n", "1 2\n", "1 3\n"]  # headless, each its own parameters


def test_a_notebook_is_reused_only_when_source_and_parameters_are_the_same(build_book, tmp_path):
    """A book for another system copies the default book's notebooks that do not depend on
    it; a changed source or other parameters execute it again."""
    source = _notebook(tmp_path / "src" / "01_n.ipynb", ["x = 0", "import os\nprint(os.getpid())"])
    cells = json.loads(source.read_text())
    cells["cells"][0]["metadata"]["tags"] = ["parameters"]
    source.write_text(json.dumps(cells))
    (first,) = build_book.execute_notebooks(tmp_path / "a", notebooks=[source], quiet=True)
    assert load(first)["metadata"]["bva"]["fingerprint"] == build_book.fingerprint(source)

    def pid(path):  # what the kernel printed
        outputs = [o for c in load(path)["cells"] for o in c.get("outputs", [])]
        return "".join("".join(o["text"]) for o in outputs if o.get("name") == "stdout")

    def again(folder, **options):
        (path,) = build_book.execute_notebooks(
            tmp_path / folder, notebooks=[source], quiet=True, reuse=tmp_path / "a", **options
        )
        return path

    assert pid(again("b")) == pid(first)  # copied, not run: the same kernel's output
    assert pid(again("c", parameters={"x": 1})) != pid(first)
    source.write_text(source.read_text().replace('"x = 0"', '"x = 2"'))
    assert pid(again("d")) != pid(first)


def test_injected_parameters_run_and_are_collapsed(build_book, tmp_path):
    source = ROOT / "notebooks" / "02_linear_afc.ipynb"
    before = source.read_text()
    # a whole structure: the paper's with a heavier ball, its absorber given as the paper's
    system = {"omega0": 1.3, "nu": 0.1, "n_x": 0.03, "f0_g": 0.03, "rbar": 4.559, "n_eta": 0.18}
    parameters = {"system": system, "n_points": 201}
    (path,) = build_book.execute_notebooks(
        tmp_path / "out", notebooks=[source], parameters=parameters, quiet=True
    )
    cells = load(path)["cells"]
    injected = [c for c in cells if "injected-parameters" in c["metadata"].get("tags", [])]
    assert len(injected) == 1 and "hide-cell" in injected[0]["metadata"]["tags"]
    assert '"nu": 0.1' in "".join(injected[0]["source"])
    import bva_lib
    from bva_lib.linear.optimal import peak_amplitude

    # the chapter computed for the injected system: its AFC maximum is that system's
    peak = build_book.glued_values(path)["peak_tuned"]
    assert peak == pytest.approx(peak_amplitude(bva_lib.system_from({"nu": 0.1})), rel=1e-9)
    assert peak != pytest.approx(peak_amplitude(bva_lib.PAPER), rel=1e-3)
    assert source.read_text() == before


# 01: symbols, PAPER only; 14: a tower's design basis, whose parameter is a tower file
SYSTEM_NOTEBOOKS = [
    name for name in EXPECTED if name not in ("01_model", "14_designing_an_absorber")
]


def code_source(name):
    cells = load(ROOT / "notebooks" / f"{name}.ipynb")["cells"]
    return ["".join(c["source"]) for c in cells if c["cell_type"] == "code"]


@pytest.mark.parametrize("name", SYSTEM_NOTEBOOKS)
def test_notebook_takes_its_system_as_overrides_of_the_paper(name):
    cells = load(ROOT / "notebooks" / f"{name}.ipynb")["cells"]
    (parameters,) = [c for c in cells if "parameters" in c["metadata"].get("tags", [])]
    assert re.search(r"^system = \{\}", "".join(parameters["source"]), flags=re.M)
    code = "\n".join(code_source(name))
    assert "bva_lib.structure_from(system)" in code
    # the paper's values are written once, in the library: no notebook rebuilds the system
    # or decides by itself whether it is the paper's
    for retyped in ("Params(", "== bva_lib.PAPER", "PAPER ==", "omega == 1.36", "9.81"):
        assert retyped not in code, f"{name}: {retyped!r}"


def test_no_notebook_builds_a_markdown_table_by_hand():
    for name in EXPECTED:
        for source in code_source(name):
            assert "|---" not in source and "Markdown(" not in source, name


def test_the_build_script_passes_only_the_system(build_book):
    system = {"omega0": 2.0, "f0_g": 0.02}
    for path in SOURCES:
        expected = {"system": system} if path.stem in SYSTEM_NOTEBOOKS else {}
        assert build_book.notebook_parameters(path, system) == expected, path.stem


def test_built_book_has_every_page_with_figures(built_site):
    assert (built_site / "index.html").is_file()
    intro = (built_site / "intro.html").read_text()
    assert "ball vibration absorber" in intro.lower()
    assert "Key findings" in intro and "_images/" in intro  # the findings, and the drawing
    references = re.sub(r"<[^>]+>", "", (built_site / "references.html").read_text())
    assert "Hu" in references and "n.d." not in references  # the source paper, by name
    for name in EXPECTED:
        page = (built_site / "executed" / f"{name}.html").read_text()
        if name in WIDGET_PAGES:
            assert "application/vnd.jupyter.widget-state+json" in page, name
            continue
        images = re.findall(r'<img[^>]+src="([^"]+)"', page)
        assert images, f"{name}.html shows no figure"
        for src in images:
            assert (built_site / "executed" / src).resolve().is_file(), src
        assert "Traceback" not in page


PAPER_FIGURES = {
    1: "01_model",
    2: "03_optimum_tuning",
    3: "03_optimum_tuning",
    4: "02_linear_afc",
    5: "02_linear_afc",
    6: "04_friction_time",
    7: "05_friction_frequency",
    8: "06_contact_reaction",
}


def captions(page):
    """The text of every figure caption of a built page."""
    found = re.findall(r"<figcaption>(.*?)</figcaption>", page, flags=re.S)
    return [re.sub(r"<[^>]+>", "", c).replace("\u2019", "'") for c in found]


@pytest.mark.parametrize(("paper_figure", "name"), PAPER_FIGURES.items())
def test_paper_figures_are_numbered_captions(built_site, paper_figure, name):
    page = (built_site / "executed" / f"{name}.html").read_text()
    texts = captions(page)
    assert texts and all(re.match(r"\s*Figure \d+", t) for t in texts), texts
    assert any(
        f"paper's Fig. {paper_figure}" in t or f"paper's Figs. {paper_figure}" in t for t in texts
    ), texts


def test_results_page_lists_every_paper_value_with_glued_numbers(
    built_site, executed_notebooks, build_book
):
    from bva_lib.book.paper import PAPER_VALUES

    source = (ROOT / "book" / "results.md").read_text()
    # the table of printed numbers, its own section before the claims and the errata
    comparison = source.split("\n## The printed numbers\n")[1].split("\n## ")[0]
    rows = re.findall(r"^\|(.+)\|$", comparison, flags=re.M)[2:]
    page = re.sub(r"<[^>]+>", "", (built_site / "results.html").read_text())
    for key, value in PAPER_VALUES.items():
        row = next((r for r in rows if f"::paper_{key}:" in r), None)
        assert row, f"paper value {key} is missing from book/results.md"
        cells = [c.strip() for c in row.split("|")]
        assert cells[2] == f"{value.value} {value.unit}".strip(), (key, cells[2])
    pasted = re.findall(
        r"executed/(\w+)\.ipynb::((?:paper|nonlinear)_\w+?):([.+\w]+)`", comparison
    )
    ours = [(d, n, f) for d, n, f in pasted if not n.endswith(("_diff", "_agrees"))]
    assert len(ours) == len(rows) == len(PAPER_VALUES)
    for doc, name, fmt in ours:
        glued = build_book.glued_values(executed_notebooks[doc])
        value = glued[name]
        key = name.split("_", 1)[1]
        diff = glued[f"{name}_diff"]
        assert diff == pytest.approx((value - PAPER_VALUES[key].value) / PAPER_VALUES[key].value)
        agrees = glued[f"{name}_agrees"]
        assert agrees == (
            "yes"
            if abs(value - PAPER_VALUES[key].value)
            <= 0.5 * 10.0 ** (-PAPER_VALUES[key].decimals) * (1 + 1e-9)
            else "no"
        )
        assert format(value, fmt) in page and format(diff, "+.2e") in page, (doc, name)


def test_results_page_claims_figures_and_nonlinear_numbers(
    built_site, executed_notebooks, build_book
):
    """The paper's claims in words, judged by a second route; its figures; no verdict on
    the nonlinear numbers the paper never computed."""
    import numpy as np

    import bva_lib
    from bva_lib.design.materials import FRICTION_PAIRS

    html = (built_site / "results.html").read_text()
    article = re.search(r"<article.*?</article>", html, flags=re.S).group(0)  # not the menus
    page = re.sub(r"<[^>]+>", "", article).replace("\u2019", "'")
    claims = page.split("The paper's claims in words")[1].split("Beyond the paper's linear")[0]
    # Fig. 4: two maxima, each 1.03 m at the paper's precision
    heights = [peak.amplitude for peak in bva_lib.linear_peaks(bva_lib.PAPER)]
    glued = build_book.glued_values(executed_notebooks["02_linear_afc"])
    expected = "yes" if len(heights) == 2 and all(round(h, 2) == 1.03 for h in heights) else "no"
    assert glued["paper_equal_maxima_agrees"] == expected == "yes"
    # Fig. 8: the ball keeps contact at omega2 (a steady state integrated here)
    omega2 = bva_lib.fixed_point_frequencies(bva_lib.PAPER)[1]
    steady = bva_lib.steady_state(bva_lib.PAPER, omega2)
    glued = build_book.glued_values(executed_notebooks["06_contact_reaction"])
    assert glued["paper_contact_agrees"] == ("yes" if steady.normal_min > 0 else "no") == "yes"
    # the friction pairs: steel on steel alone exceeds what rolling needs in the band
    response = bva_lib.frequency_response(bva_lib.PAPER, np.linspace(1.1, 1.45, 141))
    steel = next(p for p in FRICTION_PAIRS if p.name == "steel on steel")
    glued = build_book.glued_values(executed_notebooks["05_friction_frequency"])
    assert steel.mu_static > np.nanmax(response.mu_max)
    assert glued["paper_pairs_agrees"] == "no"
    assert claims.count("yes") >= 2 and "computed" in claims
    # the concordance: each of the paper's eight figures with a numbered figure of the book
    figures = page.split("The paper's figures in this book")[1].split("The paper's errata")[0]
    for n in range(1, 9):
        row = re.search(rf"Fig\. {n}\b(.*?)\n\s*\n", figures, flags=re.S)
        assert row and re.search(r"Figure \d+\.\d+", row.group(1)), n
    # the nonlinear numbers: beside the linear ones, without an agreement verdict
    beyond = page.split("Beyond the paper's linear model")[1].split("The paper's figures")[0]
    nonlinear = build_book.glued_values(executed_notebooks["07_nonlinear_afc"])
    assert f"{nonlinear['nonlinear_peak_tuned']:.4g}" in beyond
    assert "yes" not in beyond


def test_the_results_page_and_chapter_07_say_where_the_ball_leaves_its_plane(
    built_site, executed_notebooks, build_book
):
    """The band chapter 12 reports, against a direct computation on the chapter's grid."""
    import ast

    import numpy as np
    import papermill

    import bva_lib
    from bva_lib.design.nonlinear_tuning import frequency_grid, resonant_band

    defaults = papermill.inspect_notebook(str(ROOT / "notebooks" / "12_spatial_motion.ipynb"))
    spreads = ast.literal_eval(defaults["window_spreads"]["default"])
    n_omega = ast.literal_eval(defaults["n_omega"]["default"])
    omega = frequency_grid(bva_lib.PAPER, resonant_band(bva_lib.PAPER, *spreads), n_omega)
    direct = bva_lib.frequency_response(bva_lib.PAPER, omega)
    with np.errstate(invalid="ignore"):
        leaves = np.flatnonzero(direct.valid & (direct.out_of_plane_multiplier >= 1.0))
    assert leaves.size and np.all(np.diff(leaves) == 1)  # one band, at the paper's force
    ((low, high),) = bva_lib.out_of_plane_band(bva_lib.PAPER, direct).intervals
    # refined between the grid's frequencies, on both sides of the grid's band
    assert omega[leaves[0] - 1] < low < omega[leaves[0]]
    assert omega[leaves[-1]] < high < omega[leaves[-1] + 1]
    band = f"{low:#.4g}–{high:#.4g} rad/s"
    validity = build_book.glued_values(executed_notebooks["12_spatial_motion"])["validity_text"]
    assert f"carrier fixed in y at {band}" in validity
    page = re.sub(r"<[^>]+>", "", (built_site / "results.html").read_text()).replace("\u2019", "'")
    assert "Where the planar results hold" in page and band in page
    plane = build_book.glued_values(executed_notebooks["07_nonlinear_afc"])["plane_text"]
    assert "unstable out of its plane" in plane and band in plane  # one value in both chapters
    chapter = (built_site / "executed" / "07_nonlinear_afc.html").read_text()
    assert "12_spatial_motion.html" in chapter


def _code_lines(source):
    lines = (line for line in source.splitlines() if line.strip())
    return [line for line in lines if not line.strip().startswith("#")]


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: p.stem)
def test_computation_is_collapsed_and_the_checks_are_left_out_of_the_page(path):
    """Long cells and figure cells show their output with the code a click away; the
    cells of checks (asserts that stop the build) run but are not in the page."""
    for cell in load(path)["cells"]:
        if cell["cell_type"] != "code":
            continue
        tags = cell["metadata"].get("tags", [])
        source = "".join(cell["source"])
        if "parameters" in tags or "Explorer(" in source:  # shown: they teach the library
            continue
        if "remove-cell" in tags:  # not in the page at all (glue, checks)
            continue
        lines = _code_lines(source)
        if any(line.lstrip().startswith("assert") for line in lines) and all(
            line.lstrip().startswith(("assert", "if ", "for ")) or line.startswith("        ")
            for line in lines
        ):
            assert "remove-cell" in tags, (path.stem, source[:80])
        elif len(lines) > 6 or "plt.show" in source:
            assert "hide-input" in tags, (path.stem, source[:80])


def test_the_pages_show_no_check_cell_progress_bar_or_collapsed_code_open(built_site):
    progress_bar = re.compile(r"\d+%\|[█▏▎▍▌▋▊▉ #]*\|")
    for name in EXPECTED:
        page = (built_site / "executed" / f"{name}.html").read_text()
        assert "if paper_checks:" not in page, name  # the check cells are removed
        assert not progress_bar.search(page), name
        source = load(ROOT / "notebooks" / f"{name}.ipynb")
        hidden = sum("hide-input" in c["metadata"].get("tags", []) for c in source["cells"])
        assert page.count("tag_hide-input") >= hidden, name


def test_the_prose_writes_symbols_typeset(built_site):
    pages = [built_site / "executed" / f"{name}.html" for name in EXPECTED]
    pages += [built_site / "results.html", built_site / "intro.html"]
    found = {page.stem: plain_symbols(page.read_text()) for page in pages}
    assert not any(found.values()), {name: hits for name, hits in found.items() if hits}


def test_the_symbol_check_finds_a_plain_name():
    page = (
        '<main><p>Here <span class="math notranslate nohighlight">\\(n_\\eta\\)</span> = 0.18'
        "</p><pre>rbar = 4.5</pre><p>and {}</p></main>"
    )
    assert plain_symbols(page.format("nothing else")) == []
    for plain in ("n_η = 0.2 1/s", "for every rbar", "A1 stays above A2", "mu_s"):
        assert plain_symbols(page.format(plain)), plain


def test_a_figure_is_stored_with_a_palette_close_to_the_original(build_book):
    import base64
    import io

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from PIL import Image

    def png(figure, **kwargs):
        buffer = io.BytesIO()
        figure.savefig(buffer, format="png", dpi=110, **kwargs)
        plt.close(figure)
        return base64.b64encode(buffer.getvalue()).decode()

    figure, axes = plt.subplots()
    t = np.linspace(0, 20, 400)
    axes.plot(t, np.sin(t), t, np.cos(t) * np.exp(-t / 9), "--")
    axes.fill_between(t, -0.2, 0.2, alpha=0.3, label="band")
    axes.legend()
    original = png(figure)
    compact = build_book.compact_figure(original)
    assert compact == build_book.compact_figure(original)  # the same bytes every time
    assert len(compact) < 0.6 * len(original)

    def pixels(data):
        return Image.open(io.BytesIO(base64.b64decode(data)))

    assert pixels(compact).mode == "P"
    a, b = (np.asarray(pixels(d).convert("RGB"), float) for d in (original, compact))
    error = np.abs(a - b).max(axis=2)
    assert np.percentile(error, 99) <= 8 and (error > 0).mean() < 0.15
    figure, _ = plt.subplots()
    transparent = png(figure, transparent=True)
    assert build_book.compact_figure(transparent) == transparent  # left as it is


def test_the_executed_notebooks_store_their_figures_with_a_palette(executed_notebooks):
    import base64
    import io

    from PIL import Image

    for name in EXPECTED:
        for cell in load(executed_notebooks[name])["cells"]:
            for output in cell.get("outputs", []):
                if "image/png" in output.get("data", {}):
                    data = base64.b64decode(output["data"]["image/png"])
                    assert Image.open(io.BytesIO(data)).mode == "P", name


def test_the_prose_quotes_no_build_timing():
    """Timings change with every build and say nothing of the physics: `make bench` has them."""
    for name in EXPECTED:
        cells = load(ROOT / "notebooks" / f"{name}.ipynb")["cells"]
        prose = " ".join("".join(c["source"]) for c in cells if c["cell_type"] == "markdown")
        for phrase in ("processor time", "in this build", "took {glue"):
            assert phrase not in prose, (name, phrase)


def test_the_glossary_explains_the_terms_readers_ask_for():
    text = (ROOT / "book" / "glossary.md").read_text(encoding="utf-8")
    terms = (
        "Floquet multiplier",
        "harmonic balance",
        "joint acceptance",
        "continuation",
        "invariant points",
        "damping ratio",
        "logarithmic decrement",
        "Scruton number",
    )
    for term in terms:
        assert f"\n{term}\n" in text, term
    assert "glossary" in (ROOT / "book" / "_toc.yml").read_text()


FINDINGS = "```{admonition} What this chapter finds"
CLOSING = "## Limits and what comes next"
BEYOND_THE_PAPER = EXPECTED[6:]  # chapters 7 to 14


def findings_of(markdown):
    """The bullets of the findings block in a Markdown text (its options line left out)."""
    block = markdown.partition(FINDINGS)[2].partition("```")[0]
    return re.split(r"\n- ", "\n" + block.split("\n", 2)[-1].strip())[1:]


def findings_and_closing(name):
    """The findings block of a source notebook (its bullets) and its closing section's text."""
    cells = load(ROOT / "notebooks" / f"{name}.ipynb")["cells"]
    prose = ["".join(c["source"]) for c in cells if c["cell_type"] == "markdown"]
    bullets = findings_of(next((text for text in prose[:2] if FINDINGS in text), ""))
    sections = "\n".join(prose).split("\n## ")
    closing = "## " + sections[-1] if len(sections) > 1 else ""
    return bullets, closing


@pytest.mark.parametrize("name", EXPECTED)
def test_each_chapter_opens_with_its_findings_and_ends_with_its_limits(name):
    """Three to five findings at the top, each with a number of this build (glued); the
    chapter's last section states its limits and what the next chapter takes from it."""
    bullets, closing = findings_and_closing(name)
    assert 3 <= len(bullets) <= 5, (name, len(bullets))
    for bullet in bullets:
        assert "{glue:" in bullet, (name, bullet[:80])
    assert closing.startswith(CLOSING), (name, closing[:80])
    assert "**Next.**" in closing or name == EXPECTED[-1], name
    if name in BEYOND_THE_PAPER:
        assert "**Where these results hold.**" in closing, name


def test_the_findings_check_reads_a_block():
    text = (
        f"# T\n\nIntro.\n\n{FINDINGS}\n:class: tip\n- one {{glue:text}}`a`\n- two\n  more\n```\n"
    )
    bullets = findings_of(text)
    assert bullets == ["one {glue:text}`a`", "two\n  more"]


def test_each_chapter_page_shows_its_findings_before_its_first_section(built_site):
    for name in EXPECTED:
        page = (built_site / "executed" / f"{name}.html").read_text(encoding="utf-8")
        main = page[page.find("<main") :]
        first_section = re.search(r"<h2>(?!\s*Contents\s*</h2>)", main)  # not the print TOC
        assert "What this chapter finds" in main, name
        assert main.find("What this chapter finds") < first_section.start(), name


def test_each_glued_number_has_one_rounding_on_every_page(
    built_site, executed_notebooks, build_book
):
    from pages import book_numbers, site_texts, two_values

    from bva_lib.book.paper import PAPER_VALUES

    quoted = {f"{v.value:.{v.decimals}f}" for v in PAPER_VALUES.values()}
    executed = next(iter(executed_notebooks.values())).parent
    numbers = book_numbers(executed, build_book.glued_values)
    faults = two_values(numbers, site_texts(built_site), quoted)
    assert not faults, "\n".join(faults)


def test_the_rounding_check_finds_a_number_written_twice():
    from pages import read_text, two_values

    texts = {"a.html": "the peak is 1.391 m", "b.html": "a peak of 1.3913 m and 0.18 1/s"}
    assert len(two_values({"peak": 1.3912879, "n_eta": 0.18}, texts)) == 1
    assert two_values({"peak": 1.3912879}, texts, quoted={"1.3913"}) == []
    assert two_values({"peak": 1.3912879}, {"a.html": "1.391 and 1.391"}) == []
    # two quantities that happen to be close, told apart by their units
    assert two_values({"x": 1.3291}, {"a.html": "a radius of 1.33 m at 1.329 rad/s"}) == []
    assert two_values({"x": 1.3291}, {"a.html": "1.33 m", "b.html": "1.329 m in a table"})
    compared = "<main><table><thead><tr><th>paper</th><th>ours</th></tr></thead>1.3913</table>"
    assert read_text(compared + " 1.391</main>").split() == ["1.391"]
    units = "<thead><tr><th>swing (°)</th><th>mu</th></tr></thead><tr><td>35.6</td><td>0.3"
    assert (
        read_text(f"<main><table>{units}</td></tr></table></main>").strip()
        == "swing (°) | mu ; 35.6 ° | 0.3"
    )


def test_the_prose_links_library_names_and_prints_no_markdown_table(built_site):
    from pages import bare_library_paths, raw_markdown_tables

    for page in sorted(built_site.rglob("*.html")):
        if "_api" in page.parts:
            continue
        text = page.read_text(encoding="utf-8")
        assert not bare_library_paths(text), (page.name, bare_library_paths(text))
        assert not raw_markdown_tables(text), (page.name, raw_markdown_tables(text))


def test_the_page_checks_find_a_bare_path_and_a_raw_table():
    from pages import bare_library_paths, raw_markdown_tables

    bare = '<main><code class="docutils literal notranslate"><span class="pre">bva_lib.tune</span>'
    linked = '<a><code class="xref py py-func docutils literal notranslate">bva_lib.tune</code>'
    assert bare_library_paths(bare + "</code></main>") == ["bva_lib.tune"]
    assert bare_library_paths(f"<main>{linked}</a></main>") == []
    assert raw_markdown_tables("<main><p>| a | b |\n|---|---|</p></main>")
    assert not raw_markdown_tables("<main><table><tr><td>a</td></tr></table></main>")
