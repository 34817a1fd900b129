"""The whole book rerun for another structure: make book PARAMS=file.yaml."""

import ast
import json
import re
import subprocess
import sys
from pathlib import Path

import other_books
import pytest
from pages import plain_symbols, read_text

ROOT = Path(__file__).resolve().parent.parent
SITE = other_books.SITE  # the tall tower with the ball radius a user first thinks of


def default_book_state():
    """Modification times of the default book's generated files (if they exist)."""
    folders = [ROOT / "book" / "executed", ROOT / "_build" / "html"]
    return {
        p: p.stat().st_mtime_ns
        for folder in folders
        if folder.exists()
        for p in folder.rglob("*")
        if p.is_file()
    }


BEFORE = default_book_state()  # taken at collection, before any parameter build

STRUCTURE = "nu: 0.04\nn_x: 0.02\nf0_g: 0.02\n"  # a structure, to which a test adds omega0


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("omega0: 2.0\nheight: 300\n", "unknown key 'height'"),
        (f"{STRUCTURE}omega0: -2.0\n", "omega0 = -2.0 is out of range: need omega0 > 0.05"),
        ("- 1\n- 2\n", "expected a YAML mapping"),
        ("f0: 0.1\nf0_g: 0.01\n", "not both"),
        ("omega0: 2.0\nnu: 0.04\nf0_g: 0.02\n", "must give n_x"),
        (f"{STRUCTURE}omega0: 1.0e9\n", "omega0 = 1000000000.0 is out of range"),
        (f"{STRUCTURE}omega0: 2.0\nrbar: 0.0001\nn_eta: 0.2\n", "rbar = 0.0001 is out of range"),
        (f"{STRUCTURE}omega0: 2.0\nrbar: 0.01\nn_eta: 0.2\n", "range of a real structure"),
        (f"{STRUCTURE}omega0: 2.0\nrbar: 1.9\n", "give both rbar and n_eta"),
        (f"{STRUCTURE}omega0: 2.0\ntuning: best\n", "tuning must be one of"),
    ],
)
def test_bad_parameter_file_stops_before_any_notebook(tmp_path, text, message):
    bad = tmp_path / "bad.yaml"
    bad.write_text(text)
    run = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "build_book.py"), "--params", str(bad)],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert run.returncode == 2
    assert message in run.stderr and "no notebook was run" in run.stderr
    assert "executed" not in run.stdout
    assert not (ROOT / "_build" / "params" / "bad").exists()


@pytest.fixture(scope="module")
def site():
    """The tower's site, built in the background while the paper's book runs (other_books)."""
    return other_books.result("site")


def test_a_second_complete_site_with_its_own_numbers(site, built_site):
    for page in sorted((built_site / "executed").glob("*.html")):
        mine = site / "executed" / page.name
        assert mine.is_file(), f"{page.name} missing from the second site"
        figures = re.findall(r"<img|\"ImageModel\"", mine.read_text())  # ImageModel: widgets
        assert figures, f"{page.name} has no figure"
    default = (built_site / "executed" / "02_linear_afc.html").read_text()
    tower = (site / "executed" / "02_linear_afc.html").read_text()
    # the carrier without absorber: f0 / (2 n_x sqrt(omega0^2 - n_x^2))
    default, tower = read_text(default), read_text(tower)
    assert "3.774 m" in default and "3.774 m" not in tower
    assert "5.771 m" in tower  # 0.012 g / (2 * 0.012 * sqrt(0.85^2 - 0.012^2)) for the tower

    # notebooks that do not depend on the system are the same: the model's derivation
    def article(folder):
        html = (folder / "executed" / "01_model.html").read_text()
        text = re.search(r"<article.*?</article>", html, flags=re.S).group(0)
        return re.sub(r"<[^>]+>", "", text)  # the words and numbers, not the image names

    assert "0.78" in article(site) and article(site) == article(built_site)


def test_the_chapters_without_a_system_are_reused_not_run_again(site, executed_notebooks):
    """As ``make book PARAMS=...`` reuses the default book's chapters 01 and 14 (they take
    no system), the site reuses the paper's book of this run: the very files."""
    for stem in ("01_model", "14_designing_an_absorber"):
        mine = site.parent / "executed" / f"{stem}.ipynb"
        assert mine.read_bytes() == executed_notebooks[stem].read_bytes(), stem


def test_the_default_book_is_untouched_by_a_parameter_build(site):
    assert (site / "index.html").is_file()
    assert default_book_state() == BEFORE


def test_every_system_notebook_receives_the_file_s_system(site):
    from bva_lib.design.structure import load_structure

    for path in sorted((site.parent / "executed").glob("*.ipynb")):
        cells = json.loads(path.read_text())["cells"]
        injected = [c for c in cells if "injected-parameters" in c["metadata"].get("tags", [])]
        if path.stem in ("01_model", "14_designing_an_absorber"):  # no system parameter
            assert not injected  # run as it is: the paper's book's own, reused
            continue
        (cell,) = injected
        tree = ast.parse("".join(cell["source"]))
        names = [target.id for node in tree.body for target in node.targets]
        # the system, and the smaller budgets the tests give the costliest searches
        assert names == ["system", *other_books.LIGHTER.get(path.stem, {})], (path.stem, names)
        assert ast.literal_eval(tree.body[0].value) == load_structure(SITE)[0], path.stem


def test_the_notebooks_derive_the_forcing_frequency_from_the_system(site):
    import bva_lib
    from bva_lib.design.structure import load_structure

    omega2 = bva_lib.fixed_point_frequencies(load_structure(SITE)[1].params)[1]
    for name in ("04_friction_time", "06_contact_reaction", "11_sliding"):
        page = read_text((site / "executed" / f"{name}.html").read_text())
        assert f"{omega2:#.4g} rad/s" in page, name  # the frequency of the run, by the policy


def test_the_tower_s_prose_writes_symbols_typeset(site):
    pages = [
        *sorted((site / "executed").glob("*.html")),
        site / "results.html",
        site / "intro.html",
    ]
    found = {page.stem: plain_symbols(page.read_text()) for page in pages}
    assert not any(found.values()), {name: hits for name, hits in found.items() if hits}


def test_the_results_page_gives_the_system_s_own_numbers(site):
    import html

    def text(name):
        page = html.unescape(re.sub(r"<[^>]+>", "", (site / name).read_text()))
        return page.replace("\u2019", "'")

    page = text("results.html")
    assert "This system's results" in page and "tall_tower_given.yaml" in page
    assert "5.771 m" in page  # the tower's bare peak, as in chapter 02
    assert r"\(\bar R\) = 9.9 m, \(n_\eta\) = 0.09 1/s" in page  # the file's absorber, typeset
    assert "agrees" not in page and "3.774" not in page  # no comparison with the paper's
    assert "Where the planar results hold" in page  # from chapter 12 of this build
    assert "At 0.012 g the ball stays in its plane" in page
    intro = text("intro.html")
    assert "This site was built for the structure in tall_tower_given.yaml" in intro
    assert "this system's main numbers" in intro
    assert "Key findings" not in intro  # the paper's, left out of a book for another system


def test_a_tower_book_gives_chapter_14_the_tower_file_and_refuses_a_bad_file(build_book, tmp_path):
    tower = ROOT / "examples" / "towers" / "tv_tower.yaml"
    for path in build_book.source_notebooks():
        expected = {"tower_file": str(tower)} if path.stem == "14_designing_an_absorber" else {}
        assert build_book.tower_parameters(path, tower) == expected, path.stem
    import papermill

    assert "tower_file" in papermill.inspect_notebook(
        str(ROOT / "notebooks" / "14_designing_an_absorber.ipynb")
    )
    bad = tmp_path / "tower.yaml"
    bad.write_text("tower: {frequency_hz: -1}\n")
    with pytest.raises(ValueError, match="tower.yaml"):
        build_book.build_for_tower(bad, target=tmp_path / "out")
    assert not (tmp_path / "out" / "executed").exists()  # no notebook ran
