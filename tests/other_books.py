"""The books the tests read, executed on two local processes in the background.

Executing a book keeps one core busy for minutes. So that the suite fits its time budget
on a two-core machine, ``conftest.pytest_collection_finish`` submits every notebook the
collected tests need to two worker processes as soon as the tests are collected: the
paper's own book (``conftest.executed_notebooks``), one complete site by ``make book
PARAMS=...``'s route (``test_params_build.py``) and the chapters for more of the family
(``test_family_books.py``). Each notebook is a task of its own, the longest first
(:data:`SECONDS`), so the two cores stay busy; ``conftest`` runs the library tests in the
meantime and the tests that read a book last. A test waits for its book with
:func:`result`.
"""

import functools
import multiprocessing
import os
import tempfile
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
    "14_designing_an_absorber": {"realisations": 2},
}
"""Smaller budgets of the costliest searches and fewer force levels and mass ratios, given
to those chapters (their own parameters, as a reader may set them) in the site and the
family's books: the words a chapter prints when a budget stops a search are then checked
too. The paper's book runs them at their full budgets."""

_pool = None
_futures = {}


def build_site():
    """The complete site for :data:`SITE` by ``make book PARAMS=...``'s route.

    With the smaller budgets of :data:`LIGHTER` for the costliest searches.
    """
    target = Path(tempfile.mkdtemp(prefix="bva-site-"))
    build_book = load_script("build_book")
    index = build_book.build_for_parameters(
        SITE, target=target, chapter_parameters=LIGHTER, jobs=1
    )
    return index.parent


def execute_chapter(notebook, system=None, parameters=None, prefix="bva-"):
    """Execute one notebook (papermill, as the book's build does) into a folder of its own.

    ``system`` is a structure's system (``load_structure``), or None for the paper's.
    Returns ``(path, None)``, or ``(None, message)`` when it failed (the message names the
    cell; an exception of the build script would not survive the trip from a worker).
    """
    build_book = load_script("build_book")
    notebook = Path(notebook)
    given = {} if system is None else build_book.notebook_parameters(notebook, system)
    folder = Path(tempfile.mkdtemp(prefix=f"{prefix}{notebook.stem}-"))
    try:
        (path,) = build_book.execute_notebooks(
            folder / "executed",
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


SECONDS = {
    "08": 120,
    "12": 80,
    "07": 45,
    "09": 25,
    "11": 20,
    "13": 14,
    "14": 12,
    "01": 13,
    "06": 6,
}
"""Seconds a chapter of the paper's book takes on the two-core machine (measured; the
others take about 4 s), to start the longest first."""


LOG = Path(tempfile.gettempdir()) / "bva-other-books.log"
"""Where the workers' own output goes (the kernels' start-up chatter), not the terminal."""


def _quiet_worker():
    """Send a worker's stdout and stderr to :data:`LOG` (a failure is still returned)."""
    log = os.open(LOG, os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o644)
    os.dup2(log, 1)
    os.dup2(log, 2)


def start(paper=False, site=False, family=False):
    """Submit the notebooks the collected tests need: the longest first."""
    global _pool
    build_book = load_script("build_book")
    tasks = []  # (seconds, key, function, arguments)
    if paper:
        for notebook in build_book.source_notebooks():
            seconds = SECONDS.get(notebook.stem[:2], 4)
            tasks.append((seconds, ("paper", notebook.stem), execute_chapter, (notebook,)))
    if site:
        tasks.append((200, "site", build_site, ()))
    if family:
        from bva_lib.design.structure import load_structure

        for name in FAMILY_SYSTEMS:
            system, _ = load_structure(FAMILY / f"{name}.yaml")
            for notebook in family_chapters():
                arguments = (notebook, system, LIGHTER.get(notebook.stem), f"bva-{name}-")
                seconds = SECONDS.get(notebook.stem[:2], 4) / 3  # smaller budgets
                tasks.append((seconds, (name, notebook.stem), execute_chapter, arguments))
    if not tasks:
        return
    context = multiprocessing.get_context("spawn")
    _pool = ProcessPoolExecutor(max_workers=2, mp_context=context, initializer=_quiet_worker)
    for _, key, function, arguments in sorted(tasks, key=lambda task: -task[0]):
        _futures[key] = _pool.submit(function, *arguments)


def _chapters(name, notebooks):
    """``(executed, errors)`` of the book ``name``: paths and failure messages by stem."""
    executed, errors = {}, {}
    for notebook in notebooks:
        key = (name, notebook.stem)
        if key not in _futures:  # not started (the test was run alone): run it here
            system = None
            if name != "paper":
                from bva_lib.design.structure import load_structure

                system, _ = load_structure(FAMILY / f"{name}.yaml")
            arguments = (notebook, system, LIGHTER.get(notebook.stem) if system else None)
            _futures[key] = _done(execute_chapter, *arguments)
        path, error = _futures[key].result()
        if error is None:
            executed[notebook.stem] = path
        else:
            errors[notebook.stem] = error
    return executed, errors


def _done(function, *arguments):
    """A finished future of ``function(*arguments)`` computed here."""
    from concurrent.futures import Future

    future = Future()
    future.set_result(function(*arguments))
    return future


def result(key):
    """A background book's result; computed here if it was not started.

    ``"paper"``: ``(executed, errors)`` of the paper's book, every chapter; ``"site"``: the
    tower's site folder; a family system's name: ``(executed, errors)`` of chapters 02 on.
    """
    if key == "paper":
        return _chapters("paper", load_script("build_book").source_notebooks())
    if key == "site":
        if key not in _futures:
            _futures[key] = _done(build_site)
        return _futures[key].result()
    return _chapters(key, family_chapters())


def stop():
    """Cancel what has not started and wait for the rest (at the session's end)."""
    if _pool is not None:
        _pool.shutdown(wait=True, cancel_futures=True)
