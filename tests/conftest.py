import importlib.util
import shutil
from pathlib import Path

import pytest
from hypothesis import settings

settings.register_profile("fast", max_examples=20)
"""``make test-fast``'s profile (``--hypothesis-profile=fast``): a fifth of the examples."""

ROOT = Path(__file__).resolve().parent.parent


def load_script(name):
    """``scripts/<name>.py`` as a module (the scripts are not a package)."""
    spec = importlib.util.spec_from_file_location(name, ROOT / "scripts" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="session")
def build_book():
    """The book's build script (scripts/build_book.py) as a module."""
    return load_script("build_book")


@pytest.fixture(scope="session")
def vendor_assets():
    """scripts/vendor_assets.py as a module."""
    return load_script("vendor_assets")


@pytest.fixture(scope="session")
def explore_script():
    """scripts/explore.py (what `make explore` runs) as a module."""
    return load_script("explore")


@pytest.fixture(scope="session")
def executed_notebooks(tmp_path_factory):
    """Every notebook executed once by papermill with its default parameters.

    In the background from the start of the session (``other_books``); one folder.
    """
    import other_books

    executed, errors = other_books.result("paper")
    if errors:
        raise RuntimeError("; ".join(errors.values()))
    out_dir = tmp_path_factory.mktemp("book") / "executed"
    out_dir.mkdir()
    for path in executed.values():
        shutil.copy(path, out_dir / path.name)
    return {stem: out_dir / path.name for stem, path in executed.items()}


@pytest.fixture(scope="session")
def built_site(tmp_path_factory, build_book, executed_notebooks):
    """The book built from a copy of book/ and the executed notebooks, warnings as errors."""
    source = tmp_path_factory.mktemp("source") / "book"
    shutil.copytree(ROOT / "book", source, ignore=shutil.ignore_patterns("executed", ".*"))
    shutil.copytree(next(iter(executed_notebooks.values())).parent, source / "executed")
    index = build_book.build_site(source, tmp_path_factory.mktemp("site") / "html")
    return index.parent


BOOK_FIXTURES = {"executed_notebooks", "built_site", "site", "books"}
"""Fixtures that wait for a book from the background (``other_books``)."""


def pytest_collection_modifyitems(session, config, items):
    """Run the tests that read a book last: the library tests run while the books execute."""
    items.sort(key=lambda item: bool(BOOK_FIXTURES & set(getattr(item, "fixturenames", ()))))


def pytest_collection_finish(session):
    """Start the books the collected tests read, in the background (``other_books``).

    They then execute while the library tests run.
    """
    if session.config.option.collectonly:
        return
    import other_books

    fixtures = set().union(*(getattr(item, "fixturenames", ()) for item in session.items))
    files = {item.path.name for item in session.items}
    other_books.start(
        paper=bool(fixtures & {"executed_notebooks", "built_site"}),
        site="site" in fixtures or "test_family_books.py" in files,
        family="test_family_books.py" in files,
    )


def pytest_sessionfinish(session):
    import other_books

    other_books.stop()
