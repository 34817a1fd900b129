import importlib.util
import shutil
from pathlib import Path

import pytest
from hypothesis import settings
from xdist.scheduler import LoadScopeScheduling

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

PAPER_FIXTURES = {"executed_notebooks", "built_site"}
"""Those of them that wait for the paper's book, the first to arrive."""

BOOK_FILES = {
    "test_notebooks.py",
    "test_reference.py",
    "test_family_books.py",
    "test_browser.py",
    "test_voila.py",
    "test_params_build.py",
    "test_pdf.py",
}
"""Files whose tests execute notebooks, build books or drive the browser (``make test-fast``
leaves them out): they write to the build's folders, so they run in one process."""


def _worker(config):
    """The pytest-xdist worker's id (``gw0``, ...), or None in a run without workers."""
    return getattr(config, "workerinput", {}).get("workerid")


def _owns_the_books(config):
    """Whether this process runs the background books: pytest itself, or xdist's ``gw0``."""
    return _worker(config) in (None, "gw0")


def pytest_configure(config):
    """Give every process of the run the same folder of books (``other_books.open_run``).

    Under xdist the controller chooses the run's id (``--testrunuid``) and the workers
    receive it; a run without workers makes one.
    """
    import uuid

    import other_books

    if _worker(config) is not None:
        other_books.open_run(config.workerinput["testrunuid"])
        return
    run_id = getattr(config.option, "testrunuid", None) or uuid.uuid4().hex
    if hasattr(config.option, "testrunuid"):  # xdist's option: its workers get this id
        config.option.testrunuid = run_id
    other_books.open_run(run_id)


def _book_order(item):
    """0: a test of a book file that reads no book; 1: one that reads the paper's book;
    2: one that reads another book; None: a library test."""
    fixtures = set(getattr(item, "fixturenames", ()))
    if fixtures & PAPER_FIXTURES:
        return 1
    if fixtures & BOOK_FIXTURES:
        return 2
    return 0 if item.path.name in BOOK_FILES else None


def pytest_collection_modifyitems(session, config, items):
    """The tests of book files in the order their books arrive.

    Without workers they run last, so that the library tests run while the books execute.
    Under xdist (``make test``) they come first, as one unit of work
    (:class:`BookFilesTogether`): one worker waits for the books and runs them while the
    other runs the library tests, and each book's site is built once.
    """
    rank = {item.nodeid: _book_order(item) for item in items}
    if _worker(config) is None:
        items.sort(key=lambda item: -1 if rank[item.nodeid] is None else rank[item.nodeid])
    else:
        items.sort(key=lambda item: (rank[item.nodeid] is None, rank[item.nodeid] or 0))


class BookFilesTogether(LoadScopeScheduling):
    """xdist's scheduling by scope, with the tests of :data:`BOOK_FILES` as one scope and
    every other test a scope of its own.

    xdist's ``xdist_group`` marker would do this, but under pytest 9 it no longer reaches
    the node ids the controller schedules by (xdist 3.8 sets ``item._nodeid``, which
    pytest 9 does not read), so the group is named here by file.
    """

    def _split_scope(self, nodeid):
        return "books" if Path(nodeid.split("::")[0]).name in BOOK_FILES else nodeid


@pytest.hookimpl(optionalhook=True)
def pytest_xdist_make_scheduler(config, log):
    """``--dist loadgroup`` (``make test``) schedules by :class:`BookFilesTogether`."""
    if config.getvalue("dist") == "loadgroup":
        return BookFilesTogether(config, log)
    return None


@pytest.hookimpl(tryfirst=True)  # before xdist tells the controller the collection is done
def pytest_collection_finish(session):
    """Start the books the collected tests read, in the background (``other_books``).

    They then execute while the library tests run. Only the run's owner starts them.
    """
    if session.config.option.collectonly or not _owns_the_books(session.config):
        return
    import other_books

    fixtures = set().union(*(getattr(item, "fixturenames", ()) for item in session.items))
    files = {item.path.name for item in session.items}
    other_books.start(
        paper=bool(fixtures & PAPER_FIXTURES),
        site="site" in fixtures or "test_family_books.py" in files,
        family="test_family_books.py" in files,
    )


def pytest_sessionfinish(session):
    """The owner waits for its workers; the process that is not an xdist worker removes the
    run's folder of books."""
    import other_books

    if _owns_the_books(session.config):
        # under xdist another worker may still wait for a book: let every task finish
        other_books.stop(cancel=_worker(session.config) is None)
    if _worker(session.config) is None:
        other_books.close_run()
