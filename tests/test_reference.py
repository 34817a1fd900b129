"""The library reference chapter (book/reference.md) of the built site, _build/html.

These tests read the site `make book` built; they skip when there is none. The chapter
is generated from the docstrings at each build, so after changing the library's public
names, rebuild the book before running them.
"""

import importlib
import pkgutil
import re
from pathlib import Path

import pytest

import bva_lib

ROOT = Path(__file__).resolve().parent.parent
SITE = ROOT / "_build" / "html"
LAYERS = (
    "system",
    "numerics",
    "compiled",
    "dynamics",
    "linear",
    "rolling",
    "sliding",
    "spatial",
    "loads",
    "design",
    "book",
    "cli",
)


@pytest.fixture(scope="module")
def default_site():
    """The default book's site, built by `make book` (_build/html)."""
    if not (SITE / "index.html").is_file():
        pytest.skip("the book is not built (no _build/html/index.html): run `make book` first")
    return SITE


def _anchors(page):
    return set(re.findall(r'\bid="([^"]+)"', page.read_text(encoding="utf-8")))


def _hrefs(page):
    return set(re.findall(r'\bhref="([^"]+)"', page.read_text(encoding="utf-8")))


def test_reference_page_documents_the_flat_api(default_site):
    page = default_site / "reference.html"
    assert page.is_file(), "the site has no reference.html: is book/reference.md in _toc.yml?"
    anchors = _anchors(page)
    missing = [name for name in bva_lib.__all__ if f"bva_lib.{name}" not in anchors]
    missing = ", ".join(f"bva_lib.{name}" for name in missing)
    assert not missing, f"reference.html does not document {missing} (rebuild the book?)"


def test_each_layer_and_module_has_its_page(default_site):
    for layer in LAYERS:
        package = importlib.import_module(f"bva_lib.{layer}")
        modules = pkgutil.iter_modules(package.__path__)
        names = [package.__name__] + [f"{package.__name__}.{m.name}" for m in modules]
        for name in names:
            page = default_site / "_api" / f"{name}.html"
            assert page.is_file(), f"no page for {name} in the library reference"
            assert f"module-{name}" in _anchors(page), f"{page.name} does not document {name}"
        pages = {href.split("#")[0] for href in _hrefs(default_site / "reference.html")}
        assert f"_api/{package.__name__}.html" in pages  # its table links the layer's page


def test_intro_links_to_the_reference(default_site):
    hrefs = _hrefs(default_site / "intro.html")
    assert "reference.html" in hrefs, "the intro does not link to the library reference"
    for name in ("frequency_response", "tune"):
        assert f"reference.html#bva_lib.{name}" in hrefs, f"the intro does not link bva_lib.{name}"
