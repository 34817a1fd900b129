"""How a test gets a book from the background (``other_books``): the owner's file, a task
run here when nobody started it, a failure as a message, and a bounded wait."""

import pickle

import other_books
import pytest


@pytest.fixture
def run(tmp_path, monkeypatch):
    """A run's folder of books of its own, in which the owner listed ``listed``."""
    monkeypatch.setattr(other_books, "_folder", tmp_path)

    def listed(*names):
        (tmp_path / "started").write_text("\n".join(names))
        return tmp_path

    return listed


def _never_called(folder):
    raise AssertionError("a book the owner runs is not computed again by the test")


def _broken(folder):
    return 1 / 0


def _name_of(folder):
    return folder.name


def test_a_book_the_owner_published_is_read_from_its_file(run):
    folder = run("paper-02_linear_afc")
    other_books._publish(folder, ("paper", "02_linear_afc"), _name_of)
    assert pickle.loads((folder / "paper-02_linear_afc.result").read_bytes()) == (
        folder.name,
        None,
    )
    value = other_books._task_result(("paper", "02_linear_afc"), _never_called)
    assert value == (folder.name, None)


def test_a_book_nobody_started_is_computed_where_it_is_needed(run):
    folder = run("site")
    assert other_books._task_result(("detuned", "03_optimum_tuning"), _name_of) == (
        folder.name,
        None,
    )


def test_a_task_that_raises_reaches_its_test_as_a_message(run):
    run()
    value, failure = other_books._task_result("site", _broken)
    assert value is None and failure.startswith("ZeroDivisionError"), failure
    with pytest.raises(RuntimeError, match="ZeroDivisionError"):
        other_books.result("site")


def test_a_book_that_never_arrives_stops_the_wait_with_its_name(run, monkeypatch):
    run("site")
    monkeypatch.setattr(other_books, "WAIT", 0.3)
    with pytest.raises(TimeoutError, match="the book site did not arrive"):
        other_books._task_result("site", _never_called)


def test_a_chapter_s_failure_is_one_of_its_book_s_errors(run, monkeypatch):
    folder = run("paper-02_linear_afc")
    monkeypatch.setattr(other_books, "load_script", lambda name: _Script(folder))
    (folder / "paper-02_linear_afc.result").write_bytes(
        pickle.dumps(((None, "cell 3 failed"), None))
    )
    executed, errors = other_books.result("paper")
    assert executed == {} and errors == {"02_linear_afc": "cell 3 failed"}


class _Script:
    """The build script's one function ``result("paper")`` calls, with one chapter."""

    def __init__(self, folder):
        self.folder = folder

    def source_notebooks(self):
        from pathlib import Path

        return [Path("notebooks/02_linear_afc.ipynb")]
