"""The books the tests read, executed on two local processes in the background.

Executing a book keeps one core busy for minutes. So that the suite fits its time budget
on a two-core machine, ``conftest.pytest_collection_finish`` submits every notebook the
collected tests need to two worker processes as soon as the tests are collected: the
paper's own book (``conftest.executed_notebooks``), one complete site by ``make book
PARAMS=...``'s route (``test_params_build.py``) and the chapters for more of the family
(``test_family_books.py``). Each notebook is a task of its own; the paper's chapters go
first, so that the tests of the paper's site can start while the other books execute,
and within each book the longest first (by ``make bench``'s times), so the two cores stay busy. A
test waits for its book with :func:`result`.

One process of the test run owns the workers: pytest itself, or under pytest-xdist
(``make test`` runs ``pytest -n 2``) its first worker, ``gw0``. Each finished task
publishes its result as a file in the run's folder (:func:`run_folder`, named after the
run, so every xdist worker finds it), and :func:`result` reads it there: a test on any
worker gets the book the owner's workers executed. The executed notebooks are written
in that folder too, and it is removed at the end of the run.
"""

import functools
import json
import multiprocessing
import os
import pickle
import shutil
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from conftest import ROOT, load_script

FAMILY = ROOT / "examples" / "family"
SITE = FAMILY / "tall_tower_given.yaml"
"""The structure whose complete site is built: the tall tower with the ball radius a user
first thinks of, at which chapter 03 once stopped the build."""

FAMILY_SYSTEMS = ["slow_heavy_strong", "stiff_light", "detuned"]
"""More of the family, whose chapters are executed (``examples/family/<name>.yaml``)."""

LIGHTER = {
    "07_nonlinear_afc": {"force_factors": [1 / 3, 1.0, 2.0], "integration_budget": 1500},
    "08_nonlinear_tuning": {"chart_factors": [1.0], "search_solves": 4000, "chart_solves": 4000},
    "09_optimal_design": {
        "mass_ratio_factors": [0.5, 1.0, 2.0],
        "map_nu_factors": [1.0],
        "map_detuning": [-0.33, 0.33],
        "map_force_factors": [1.0],
    },
    "11_sliding": {"sweep_budget": 600, "n_band": 5},
    "12_spatial_motion": {
        "n_omega": 41,
        "integration_budget": 300,
        "check_seconds": 10.0,
        "growth_periods": 40,
        "max_steady_states": 1,
        "max_cost_states": 1,
        "force_levels_g": [],
        "n_omega_design": 15,
        "steady_max_periods": 400,
        "chart_rtol": 0.1,
        "search_solves": 600,
    },
    "13_earthquakes_and_wind": {
        "pga_ladder": [3.5],
        "wind_speeds": [20.0, 40.0],
        "realisations": 2,
        "statistics_duration": 200.0,
        "decay_amplitudes": [0.01, 1.0],
        "decay_cycles": 10,
    },
}
"""Smaller budgets of the costliest searches and fewer force levels and mass ratios, given
to those chapters (their own parameters, as a reader may set them) in the site and the
family's books: the words a chapter prints when a budget stops a search are then checked
too. The paper's book runs them at their full budgets."""

_pool = None
_folder = None
WAIT = 3600.0
"""Seconds a test waits for a book from the owner's workers before it says so and fails."""


def run_folder():
    """The folder of this run's books, the same for every process of the run.

    Set by :func:`open_run` (from ``conftest.pytest_configure``); a folder of its own when a
    module is used outside a test run.
    """
    global _folder
    if _folder is None:
        _folder = Path(tempfile.mkdtemp(prefix="bva-books-"))
    return _folder


def open_run(name):
    """Use the folder of the run called ``name`` (xdist's ``testrunuid``, or a fresh one)."""
    global _folder
    _folder = Path(tempfile.gettempdir()) / f"bva-books-{name}"
    _folder.mkdir(exist_ok=True)


def close_run():
    """Remove the run's folder: its executed notebooks and results (the tests copy what
    they keep into their own temporary folders)."""
    if _folder is not None:
        shutil.rmtree(_folder, ignore_errors=True)


def build_site(folder):
    """The complete site for :data:`SITE` by ``make book PARAMS=...``'s route, in ``folder``.

    With the smaller budgets of :data:`LIGHTER` for the costliest searches. The chapters
    that take no system (01 and 14) are reused from this run's paper's book when it
    executes them, as ``make book PARAMS=...`` reuses the default book's: the site's own
    build then shows that they are current.
    """
    build_book = load_script("build_book")
    reuse = Path(tempfile.mkdtemp(prefix="site-reuse-", dir=folder))
    for notebook in build_book.source_notebooks():
        if notebook in family_chapters():
            continue
        published = _awaited(folder, ("paper", notebook.stem))
        if published is not None and published[1] is None and published[0][1] is None:
            shutil.copy(published[0][0], reuse / notebook.name)
    target = Path(tempfile.mkdtemp(prefix="site-", dir=folder))
    index = build_book.build_for_parameters(
        SITE, target=target, chapter_parameters=LIGHTER, jobs=1, reuse=reuse
    )
    return index.parent


def execute_chapter(folder, notebook, system=None, parameters=None, prefix=""):
    """Execute one notebook (papermill, as the book's build does) into a folder of its own.

    The folder is made in ``folder``. ``system`` is a structure's system
    (``load_structure``), or None for the paper's. Returns ``(path, None)``, or ``(None,
    message)`` when it failed (the message names the cell; an exception of the build
    script would not survive the trip from a worker).
    """
    build_book = load_script("build_book")
    notebook = Path(notebook)
    given = {} if system is None else build_book.notebook_parameters(notebook, system)
    out = Path(tempfile.mkdtemp(prefix=f"{prefix}{notebook.stem}-", dir=folder))
    try:
        (path,) = build_book.execute_notebooks(
            out / "executed",
            notebooks=[notebook],
            parameters=given | (parameters or {}),
            quiet=True,
            jobs=1,
        )
    except build_book.NotebookFailed as error:
        return None, str(error)
    return path, None


@functools.cache
def family_chapters():
    """The chapters of a family book: those with a ``system`` parameter, 02 to 13.

    Chapter 01 derives the equations and chapter 14 designs for a tower file; neither takes a
    system, so a family book would run each of them exactly as the paper's book and the
    site do, and prove nothing more.
    """
    build_book = load_script("build_book")
    return tuple(
        notebook
        for notebook in build_book.source_notebooks()
        if build_book.notebook_parameters(notebook, {"nu": 0.05})
    )


@functools.cache
def _seconds():
    """Each notebook's wall time in the last ``make bench``, s, by stem: the order of the
    tasks, the longest first (the file the book's build reads for its own order)."""
    return json.loads(load_script("build_book").NOTEBOOK_SECONDS.read_text())


LOG = Path(tempfile.gettempdir()) / "bva-other-books.log"
"""Where the workers' own output goes (the kernels' start-up chatter), not the terminal."""


def _quiet_worker():
    """Send a worker's stdout and stderr to :data:`LOG` (a failure is still returned)."""
    log = os.open(LOG, os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o644)
    os.dup2(log, 1)
    os.dup2(log, 2)


def _name(key):
    """The file name of a task's result: ``paper-08_nonlinear_tuning``, ``site``, ..."""
    return key if isinstance(key, str) else "-".join(key)


def _publish(folder, key, function, *arguments):
    """Run a task and write ``(value, None)`` to ``folder`` (renamed into place when complete).

    Whatever it raises is published as ``(None, message)``, so that no test waits for ever.
    """
    try:
        outcome = (function(folder, *arguments), None)
    except Exception as error:  # noqa: BLE001 - reported to the test that reads the book
        outcome = (None, f"{type(error).__name__}: {error}")
    partial = folder / f"{_name(key)}.partial"
    partial.write_bytes(pickle.dumps(outcome))
    partial.rename(folder / f"{_name(key)}.result")


def _tasks(paper, site, family):
    """``(order, key, function, arguments)`` of every book the collected tests read."""
    build_book = load_script("build_book")
    tasks = []
    if paper:  # first: the tests of the paper's site can then run while the rest executes
        for notebook in build_book.source_notebooks():
            seconds = _seconds().get(notebook.stem, 0.0)
            arguments = _chapter_arguments("paper", notebook)
            tasks.append(((0, -seconds), ("paper", notebook.stem), execute_chapter, arguments))
    if site:
        tasks.append(((1, 0), "site", build_site, ()))
    if family:
        for name in FAMILY_SYSTEMS:
            for notebook in family_chapters():
                seconds = _seconds().get(notebook.stem, 0.0)
                arguments = _chapter_arguments(name, notebook)
                tasks.append(((2, -seconds), (name, notebook.stem), execute_chapter, arguments))
    return sorted(tasks, key=lambda task: task[0])


def start(paper=False, site=False, family=False):
    """Submit the notebooks the collected tests need to two workers, and list them.

    Called by the run's owner only. The list (``started``) tells the other processes of
    the run which books are coming; a book not in it is computed where it is needed.
    """
    global _pool
    folder = run_folder()
    tasks = _tasks(paper, site, family)
    started = [_name(key) for _, key, _, _ in tasks]
    (folder / "started.partial").write_text("\n".join(started))
    (folder / "started.partial").rename(folder / "started")
    if tasks:
        context = multiprocessing.get_context("spawn")
        _pool = ProcessPoolExecutor(max_workers=2, mp_context=context, initializer=_quiet_worker)
        for _, key, function, arguments in tasks:
            _pool.submit(_publish, folder, key, function, *arguments)


def _wait_for(path, seconds):
    """Wait until ``path`` exists; False when ``seconds`` passed first."""
    deadline = time.monotonic() + seconds
    while not path.exists():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.2)
    return True


def _awaited(folder, key):
    """The published ``(value, failure)`` of a task the owner started, waited for (at most
    :data:`WAIT` seconds); None when it did not start it."""
    path = folder / f"{_name(key)}.result"
    if not path.exists():
        listed = folder / "started"
        if not (_wait_for(listed, 120.0) and _name(key) in listed.read_text().split()):
            return None
        if not _wait_for(path, WAIT):
            raise TimeoutError(f"the book {_name(key)} did not arrive in {WAIT:.0f} s ({LOG})")
    return pickle.loads(path.read_bytes())


def _task_result(key, function, *arguments):
    """A task's ``(value, None)``, or ``(None, message)`` when it raised.

    Read from the run's folder: published by the owner's workers when they run it, else
    computed here once (the test was run alone).
    """
    folder = run_folder()
    published = _awaited(folder, key)
    if published is None:
        _publish(folder, key, function, *arguments)
        published = pickle.loads((folder / f"{_name(key)}.result").read_bytes())
    return published


@functools.cache
def _system(name):
    """The system of the family's structure ``name`` (``examples/family/<name>.yaml``)."""
    from bva_lib.design.structure import load_structure

    return load_structure(FAMILY / f"{name}.yaml")[0]


def _chapter_arguments(name, notebook):
    """:func:`execute_chapter`'s arguments for ``notebook`` of the book ``name``: the
    paper's as it is, a family structure's with its system and smaller budgets."""
    if name == "paper":
        return (notebook,)
    return (notebook, _system(name), LIGHTER.get(notebook.stem), f"{name}-")


def _chapters(name, notebooks):
    """``(executed, errors)`` of the book ``name``: paths and failure messages by stem."""
    executed, errors = {}, {}
    for notebook in notebooks:
        arguments = _chapter_arguments(name, notebook)
        value, failure = _task_result((name, notebook.stem), execute_chapter, *arguments)
        path, error = value if failure is None else (None, failure)
        if error is None:
            executed[notebook.stem] = path
        else:
            errors[notebook.stem] = error
    return executed, errors


def result(key):
    """A background book's result; computed here if it was not started.

    ``"paper"``: ``(executed, errors)`` of the paper's book, every chapter; ``"site"``: the
    tower's site folder; a family system's name: ``(executed, errors)`` of chapters 02 on.
    """
    if key == "paper":
        return _chapters("paper", load_script("build_book").source_notebooks())
    if key == "site":
        folder, error = _task_result("site", build_site)
        if error is not None:
            raise RuntimeError(error)
        return folder
    return _chapters(key, family_chapters())


def stop(cancel=True):
    """Wait for the workers at the owner's end of the run; ``cancel``: first cancel the
    tasks that have not started (no other process of the run waits for them)."""
    if _pool is not None:
        _pool.shutdown(wait=True, cancel_futures=cancel)
