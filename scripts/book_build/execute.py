"""Execute the book's notebooks into a folder, all or nothing, reusing those that are current.

:func:`execute_notebooks` writes the executed notebooks to a staging folder beside the
target and puts them in place only when every notebook succeeded. A notebook whose
fingerprint in the ``reuse`` folder is the one this run would make (the same source,
parameters, library and example files) is copied from there instead of executed
(:func:`_reused`); the others run one by one in this process
(:func:`~book_build.execute_one._execute_one`) or on persistent workers
(:func:`~book_build.workers._execute_parallel`). The kernels share the build's cache
and draw no progress bars.
"""

import os
import shutil
import tempfile
import time
from pathlib import Path

from .execute_one import _execute_one, _fingerprint_of, fingerprint
from .layout import CACHE, CACHE_VARIABLE, CELL_TIMEOUT, HEADLESS, NOTEBOOKS, ROOT
from .workers import _execute_parallel


def source_notebooks(folder=NOTEBOOKS):
    """The book's notebooks in reading order: ``NN_name.ipynb`` sorted by name."""
    return sorted(Path(folder).glob("[0-9][0-9]_*.ipynb"))


def execute_notebooks(
    out_dir,
    notebooks=None,
    parameters=None,
    timeout=CELL_TIMEOUT,
    quiet=False,
    jobs=None,
    cache=CACHE,
    reuse=None,
):
    """Execute notebooks with papermill into ``out_dir``, all or nothing.

    Parameters
    ----------
    out_dir : path
        Folder for the executed notebooks; replaced only when all succeeded.
    notebooks : list of path, optional
        Default: every ``notebooks/NN_*.ipynb``.
    parameters : dict or callable, optional
        Parameters injected into every notebook (papermill's ``-p``), or a function of
        the notebook's path that returns its own.
    timeout : int
        Seconds allowed per cell.
    quiet : bool
        Do not print each notebook's time.
    jobs : int, optional
        Notebooks executed at the same time (default: the machine's cores), on as many
        worker processes (:func:`_start_worker`), each notebook in a kernel of its own.
        The notebooks are independent, so what each computes does not depend on
        ``jobs``; those that took longest in the build that wrote ``out_dir`` start
        first. With 1, they run one by one in this process.
    cache : path
        Folder of the build's cache (:mod:`bva_lib.system.cache`), shared by the notebooks so
        that no result is computed twice; its keys hold the library's code, so a result
        of an older library is never read.
    reuse : path, optional
        A folder of executed notebooks (the default book's ``book/executed``): a notebook
        whose :func:`fingerprint` there is the one this run would make (the same source,
        parameters, library and example files) is copied instead of executed.

    Raises
    ------
    NotebookFailed
        Naming the notebook and the failing cell; ``out_dir`` is left untouched, and
        the notebooks still running are stopped.
    """
    notebooks = source_notebooks() if notebooks is None else [Path(p) for p in notebooks]
    jobs = max(1, int(jobs or os.cpu_count() or 1))

    def given(notebook):
        return (parameters(notebook) if callable(parameters) else parameters) or {}

    out_dir = Path(out_dir)
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{out_dir.name}-", dir=out_dir.parent))
    before = {name: os.environ.get(name) for name in (HEADLESS, CACHE_VARIABLE)}
    os.environ[HEADLESS] = "1"  # the kernels inherit it: no progress bar in a built page
    os.environ[CACHE_VARIABLE] = str(cache)
    try:
        notebooks = [nb for nb in notebooks if not _reused(nb, given(nb), reuse, staging, quiet)]
        if jobs == 1 or len(notebooks) == 1:
            for notebook in notebooks:
                started = time.perf_counter()
                _execute_one(notebook, staging / notebook.name, given(notebook), timeout)
                if not quiet:
                    print(
                        f"executed {notebook.name} in {time.perf_counter() - started:.1f} s",
                        flush=True,
                    )
        else:
            _execute_parallel(notebooks, staging, given, timeout, quiet, jobs, out_dir)
        if out_dir.exists():
            shutil.rmtree(out_dir)
        staging.rename(out_dir)
    finally:
        shutil.rmtree(staging, ignore_errors=True)
        for name, value in before.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value
    return sorted(out_dir.glob("*.ipynb"))


def _reused(notebook, parameters, reuse, staging, quiet):
    """Copy ``notebook`` executed from ``reuse`` into ``staging`` if it was executed there from
    the same source, parameters, library and example files; True if it was."""
    if reuse is None or not (Path(reuse) / notebook.name).exists():
        return False
    if _fingerprint_of(Path(reuse) / notebook.name) != fingerprint(notebook, parameters):
        return False
    shutil.copy(Path(reuse) / notebook.name, staging / notebook.name)
    if not quiet:
        shown = Path(reuse).relative_to(ROOT) if Path(reuse).is_relative_to(ROOT) else reuse
        print(
            f"reused {notebook.name} from {shown} (the same source, parameters and library)",
            flush=True,
        )
    return True
