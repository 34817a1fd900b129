"""The build's cache: one computation for equal arguments and code, none read across changes."""

import json
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import bva_lib
from bva_lib.system import cache

calls = []


@cache.cached
def doubled(value, *, offset=0):
    calls.append((value, offset))
    return {"value": 2 * value + offset}


@pytest.fixture
def folder(tmp_path, monkeypatch):
    monkeypatch.setenv(cache.ENVIRONMENT, str(tmp_path))
    calls.clear()
    return tmp_path


def test_without_the_build_s_folder_nothing_is_kept(monkeypatch, tmp_path):
    monkeypatch.delenv(cache.ENVIRONMENT, raising=False)
    calls.clear()
    assert doubled(3) == doubled(3) == {"value": 6}
    assert len(calls) == 2


def test_equal_arguments_are_computed_once(folder):
    assert doubled(3, offset=1) == {"value": 7}
    assert doubled(3, offset=1) == {"value": 7}
    assert calls == [(3, 1)]
    assert len(list(folder.glob("doubled-*.pickle"))) == 1


def test_other_arguments_are_computed_again(folder):
    doubled(3)
    doubled(4)
    doubled(3, offset=2)
    assert calls == [(3, 0), (4, 0), (3, 2)]


def test_a_changed_library_reads_nothing_of_the_old_one(folder, monkeypatch):
    doubled(3)
    monkeypatch.setattr(cache, "library_hash", lambda: "another library")
    doubled(3)
    assert calls == [(3, 0), (3, 0)]


def test_the_library_hash_follows_its_source(tmp_path):
    import shutil
    from pathlib import Path

    package = Path(cache.__file__).parents[1]
    copy = tmp_path / "bva_lib"
    shutil.copytree(package, copy, ignore=shutil.ignore_patterns("__pycache__"))
    assert cache.source_hash(copy) == cache.library_hash()  # paths and contents only
    assert len(cache.library_hash()) == 64
    module = copy / "system" / "cache.py"
    module.write_text(module.read_text() + "# changed\n")
    assert cache.source_hash(copy) != cache.library_hash()
    module.write_text((package / "system" / "cache.py").read_text())
    (copy / "another.py").write_text("")
    assert cache.source_hash(copy) != cache.library_hash()  # a new module counts too


def test_two_processes_at_once_compute_it_once(folder):
    """The second process waits for the first one's result instead of computing it."""
    log = folder / "computed.txt"
    script = textwrap.dedent(f"""
        import time
        from bva_lib.system import cache

        @cache.cached
        def slow(value):
            with open({str(log)!r}, "a") as out:
                out.write("computed\\n")
            time.sleep(1.0)
            return value + 1

        print(slow(41))
    """)
    runs = [
        subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
        for _ in range(2)
    ]
    outputs = [run.communicate(timeout=60)[0].strip() for run in runs]
    assert outputs == ["42", "42"]
    assert log.read_text().splitlines() == ["computed"]


@pytest.mark.slow
def test_the_nonlinear_optimum_is_kept_but_not_under_a_budget_of_seconds(folder, monkeypatch):
    from bva_lib.design import nonlinear_tuning

    searches = []
    original = nonlinear_tuning._nonlinear_optimum

    def counted(*args, **kwargs):
        searches.append(args)
        return original(*args, **kwargs)

    monkeypatch.setattr(nonlinear_tuning, "_nonlinear_optimum", counted)
    monkeypatch.setattr(nonlinear_tuning, "_cached_optimum", cache.cached(counted))
    options = {"band": (1.1, 1.5), "n_omega": 11, "max_evaluations": 6}
    first = nonlinear_tuning.nonlinear_optimum(bva_lib.PAPER, **options)
    again = nonlinear_tuning.nonlinear_optimum(bva_lib.PAPER, **options)
    assert again == first and len(searches) == 1
    nonlinear_tuning.nonlinear_optimum(bva_lib.PAPER, **options, max_seconds=60.0)
    assert len(searches) == 2  # a budget of processor seconds depends on the machine


def _build_book():
    scripts = str(Path(__file__).resolve().parent.parent / "scripts")
    if scripts not in sys.path:
        sys.path.insert(0, scripts)
    import build_book

    return build_book


def test_a_build_without_earlier_notebooks_starts_the_longest_of_the_last_bench_first(
    tmp_path, monkeypatch
):
    build_book = _build_book()
    hint = tmp_path / "notebook_seconds.json"
    hint.write_text(json.dumps({"01_model": 14.6, "08_nonlinear_tuning": 75.1}))
    monkeypatch.setattr("book_build.workers.NOTEBOOK_SECONDS", hint)  # read by _previous_seconds
    empty = tmp_path / "executed"  # no earlier build here
    assert build_book._previous_seconds(empty, Path("notebooks/08_nonlinear_tuning.ipynb")) == 75.1
    assert build_book._previous_seconds(empty, Path("notebooks/99_new.ipynb")) == float("inf")
    empty.mkdir()
    (empty / "01_model.ipynb").write_text(
        json.dumps({"metadata": {"papermill": {"duration": 3.0}}})
    )
    assert build_book._previous_seconds(empty, Path("notebooks/01_model.ipynb")) == 3.0
