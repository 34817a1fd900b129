import importlib.util
import shutil
from pathlib import Path

import pytest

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
def executed_notebooks(tmp_path_factory, build_book):
    """Every notebook executed once by papermill with its default parameters."""
    out_dir = tmp_path_factory.mktemp("book") / "executed"
    paths = build_book.execute_notebooks(out_dir, quiet=True)
    return {path.stem: path for path in paths}


@pytest.fixture(scope="session")
def built_site(tmp_path_factory, build_book, executed_notebooks):
    """The book built from a copy of book/ and the executed notebooks, warnings as errors."""
    source = tmp_path_factory.mktemp("source") / "book"
    shutil.copytree(ROOT / "book", source, ignore=shutil.ignore_patterns("executed", ".*"))
    shutil.copytree(next(iter(executed_notebooks.values())).parent, source / "executed")
    index = build_book.build_site(source, tmp_path_factory.mktemp("site") / "html")
    return index.parent


def pytest_collection_finish(session):
    """Start the books for other systems in the background once their tests are collected.

    See ``other_books``: they then run while the paper's book is executed.
    """
    if session.config.option.collectonly:
        return
    import other_books

    files = {item.path.name for item in session.items}
    other_books.start(
        site=bool(files & {"test_params_build.py", "test_family_books.py"}),
        family="test_family_books.py" in files,
    )


def pytest_sessionfinish(session):
    import other_books

    other_books.stop()
