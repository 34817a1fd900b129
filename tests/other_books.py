"""The book for systems other than the paper's, executed on local processes in the background.

Executing a book keeps one core busy for minutes, and the paper's own book (executed by
the session fixture ``executed_notebooks``) uses one. So that the suite fits its time
budget on a two-core machine, ``conftest.pytest_collection_finish`` starts the books for
the other systems (one complete site by ``make book PARAMS=...``'s route,
``test_params_build.py``, and the chapters for more of the family,
``test_family_books.py``) on two worker processes as soon as the tests
that need them are collected; the tests then wait for their results with :func:`result`.
"""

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
    index = build_book.build_for_parameters(SITE, target=target, chapter_parameters=LIGHTER)
    return index.parent


def execute_family_book(name):
    """Execute chapters 02-11 for ``examples/family/<name>.yaml``.

    Chapter 01 derives the equations and takes no system. Returns
    ``(executed, errors)``: the executed notebooks' paths and the failures' messages, by
    notebook stem.
    """
    from bva_lib.studies.structure import load_structure

    build_book = load_script("build_book")
    system, _ = load_structure(FAMILY / f"{name}.yaml")
    folder = Path(tempfile.mkdtemp(prefix=f"bva-{name}-"))
    executed, errors = {}, {}
    for notebook in build_book.source_notebooks()[1:]:
        parameters = build_book.notebook_parameters(notebook, system)
        parameters |= LIGHTER.get(notebook.stem, {})
        try:
            (path,) = build_book.execute_notebooks(
                folder / notebook.stem, notebooks=[notebook], parameters=parameters, quiet=True
            )
        except build_book.NotebookFailed as error:
            errors[notebook.stem] = str(error)
        else:
            executed[notebook.stem] = path
    return executed, errors


LOG = Path(tempfile.gettempdir()) / "bva-other-books.log"
"""Where the workers' own output goes (the kernels' start-up chatter), not the terminal."""


def _quiet_worker():
    """Send a worker's stdout and stderr to :data:`LOG` (a failure is still returned)."""
    log = os.open(LOG, os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o644)
    os.dup2(log, 1)
    os.dup2(log, 2)


def start(site=False, family=False):
    """Submit the books the collected tests need; the longest first."""
    global _pool
    jobs = {}
    if site:
        jobs["site"] = (build_site,)
    if family:
        jobs |= {name: (execute_family_book, name) for name in FAMILY_SYSTEMS}
    if not jobs:
        return
    context = multiprocessing.get_context("spawn")
    _pool = ProcessPoolExecutor(max_workers=2, mp_context=context, initializer=_quiet_worker)
    for key, (function, *arguments) in jobs.items():
        _futures[key] = _pool.submit(function, *arguments)


def result(key):
    """The result of a background book; computed here if it was not started."""
    if key not in _futures:
        return build_site() if key == "site" else execute_family_book(key)
    return _futures[key].result()


def stop():
    """Cancel what has not started and wait for the rest (at the session's end)."""
    if _pool is not None:
        _pool.shutdown(wait=True, cancel_futures=True)
