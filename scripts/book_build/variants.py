"""Build the whole book for another system (``PARAMS``) or tower (``TOWER``).

``make book PARAMS=FILE`` reruns every notebook that has a ``system`` parameter for the
structure in the file (:func:`build_for_parameters`, :func:`notebook_parameters`) and
puts this system's results page in place of the paper's; ``make book TOWER=FILE`` reruns
chapter 14 for the tower file (:func:`build_for_tower`, :func:`tower_parameters`). Each
builds a site of its own from a copy of the book's source (:func:`_staged_build`); a
chapter that does not depend on the file is copied from the default book when it is
current there. The default book is not touched.
"""

import shutil
import tempfile
from pathlib import Path

from .execute import execute_notebooks
from .layout import BOOK, CACHE, ROOT, _vendor_assets
from .pages import _mark_intro, system_results_page
from .site import build_site


def notebook_parameters(notebook, system):
    """The papermill parameters that rerun ``notebook`` for another system.

    Parameters
    ----------
    notebook : path
        A source notebook.
    system : dict
        Overrides of the paper's system, keys as in a parameter file.

    Returns
    -------
    dict
        ``{"system": system}`` if the notebook has a ``system`` parameter, else ``{}``
        (a notebook that does not depend on the system).
    """
    import papermill

    if "system" not in papermill.inspect_notebook(str(notebook)):
        return {}
    return {"system": dict(system)}


DEFAULT_EXECUTED = BOOK / "executed"
"""The default book's executed notebooks: a book for another system or tower reuses those
that do not depend on it (:func:`execute_notebooks`' ``reuse``)."""


def build_for_parameters(
    path, target=None, chapter_parameters=None, jobs=None, cache=CACHE, reuse=DEFAULT_EXECUTED
):
    """Execute every notebook for the system in the YAML file ``path`` and build its own site.

    The executed notebooks go to ``target/executed`` and the site to ``target/html``
    (default ``_build/params/<file stem>``). Returns the site's index page. The default
    book is not touched. ``chapter_parameters`` (by notebook stem) adds parameters of a
    chapter's own, such as a smaller budget for its searches (the tests use it; ``make
    book PARAMS=...`` passes the system only). ``jobs``, ``cache`` and ``reuse`` are those
    of :func:`execute_notebooks`: a chapter that does not depend on the system (chapter 14,
    whose parameter is a tower file) is copied from the default book when it is current.
    """
    from bva_lib.design.structure import load_structure

    system, _ = load_structure(path)  # raises ValueError before any notebook runs
    target = Path(target) if target else ROOT / "_build" / "params" / Path(path).stem

    def pages(source):  # this system's results page in place of the paper's comparison
        (source / "results.md").write_text(system_results_page(source / "executed", path))
        _mark_intro(source, path)

    def parameters(notebook):
        chapter = (chapter_parameters or {}).get(notebook.stem, {})
        return notebook_parameters(notebook, system) | chapter

    return _staged_build(target, parameters, jobs, cache, pages, reuse)


def _staged_build(target, parameters, jobs, cache, pages=None, reuse=None):
    """A site of its own in ``target``: the book's source copied to a staging folder, the
    notebooks executed with ``parameters`` (a function of the notebook) into
    ``target/executed``, ``pages(source)`` given the chance to rewrite pages, and the HTML
    built into ``target/html``. Returns the site's index page."""
    target.mkdir(parents=True, exist_ok=True)
    staging_source = Path(tempfile.mkdtemp(prefix=".source-", dir=target))
    try:
        source = staging_source / "book"
        shutil.copytree(BOOK, source, ignore=shutil.ignore_patterns("executed", ".*"))
        _vendor_assets().vendor(source)  # fail early, before the notebooks run
        executed = target / "executed"
        execute_notebooks(executed, parameters=parameters, jobs=jobs, cache=cache, reuse=reuse)
        shutil.copytree(executed, source / "executed")
        if pages is not None:
            pages(source)
        return build_site(source, target / "html")
    finally:
        shutil.rmtree(staging_source, ignore_errors=True)


TOWER_CHAPTER = "14_designing_an_absorber"
"""The chapter a tower file is the parameter of (``make book TOWER=FILE``)."""


def tower_parameters(notebook, tower):
    """The papermill parameters of ``notebook`` in a book for the tower file ``tower``:
    the tower file for chapter 14, nothing for the others (the paper's chapters)."""
    return {"tower_file": str(tower)} if Path(notebook).stem == TOWER_CHAPTER else {}


def build_for_tower(path, target=None, jobs=None, cache=CACHE, reuse=DEFAULT_EXECUTED):
    """The book with the design basis of the tower in the tower file ``path``.

    The tower file is read first (:func:`bva_lib.design.tower_file.read_tower`), so that
    a bad file stops the build before any notebook runs. Chapter 14 is executed for it;
    the other chapters are the paper's, copied from the default book (``reuse``) when they
    are current there. The site goes to ``_build/towers/<file stem>/html``; the default
    book is not touched. Returns the site's index page.
    """
    from bva_lib.design.tower_file import read_tower

    read_tower(path)  # raises ValueError before any notebook runs
    tower = str(Path(path).resolve())
    target = Path(target) if target else ROOT / "_build" / "towers" / Path(path).stem
    return _staged_build(
        target, lambda notebook: tower_parameters(notebook, tower), jobs, cache, reuse=reuse
    )
