"""Execute the notebooks with papermill and build the Jupyter Book.

The flow is one direction::

    notebooks/NN_*.ipynb --papermill--> book/executed/NN_*.ipynb --jupyter-book--> _build/html

Every notebook runs with the ``python3`` kernel of the running interpreter's
environment, the ``notebooks/`` folder as working directory and a timeout per
cell. Outputs are written to a staging folder first and only replace the
previous ones when every notebook succeeded; the HTML is likewise built in a
staging folder and moved into place only when the build (warnings as errors)
succeeded. Source notebooks are only read.

Usage::

    python scripts/build_book.py                 # execute all, build _build/html
    python scripts/build_book.py --execute-only  # only book/executed
    python scripts/build_book.py --params my_tower.yaml
        # the whole book for another system: _build/params/my_tower/{executed,html}

A structure file (YAML) gives the structure and its load: omega0, nu, n_x, and
f0 (m/s^2) or f0_g (multiple of g), optionally g; and either the absorber (rbar
and n_eta) or ``tuning``, the method that tunes it for this structure (default
minimax; see ``bva_lib.load_structure``). The paper's values are never a default
for another structure. The file is checked, ranges included, before any notebook
runs. Every notebook with a ``system`` parameter then receives the file's values
as ``system`` (``bva_lib.structure_from(system)``); nothing else is passed. The notebooks
express their frequency windows, forcing frequencies and force levels relative
to the system, so they follow it by themselves.

The steps are modules of the package ``scripts/book_build`` beside this script (its
docstring lists them); this script parses the arguments, runs the steps, and re-exports
the names the tests, the benchmarks and ``scripts/build_pdf.py`` use.
"""

import argparse
import importlib.util
import sys
from pathlib import Path


def _load_steps():
    """Make the package ``scripts/book_build`` importable as ``book_build``.

    This script is run as a program and imported with ``scripts`` on ``sys.path``, but it
    is also loaded by path without it (the tests' ``load_script``); the package is then
    loaded from its folder beside this script, without changing ``sys.path``.

    Returns
    -------
    module
        The package ``book_build`` (already imported, or loaded now).
    """
    if "book_build" not in sys.modules:
        folder = Path(__file__).resolve().parent / "book_build"
        spec = importlib.util.spec_from_file_location(
            "book_build", folder / "__init__.py", submodule_search_locations=[str(folder)]
        )
        package = importlib.util.module_from_spec(spec)
        sys.modules["book_build"] = package
        spec.loader.exec_module(package)
    return sys.modules["book_build"]


_load_steps()

from book_build.execute import execute_notebooks, source_notebooks  # noqa: E402
from book_build.execute_one import NotebookFailed, fingerprint  # noqa: E402
from book_build.figures import compact_figure  # noqa: E402
from book_build.glue import glued_markdown, glued_values, glued_values_or_none  # noqa: E402
from book_build.layout import (  # noqa: E402
    BOOK,
    CACHE,
    CACHE_VARIABLE,
    CELL_TIMEOUT,
    CONFIG,
    HEADLESS,
    NOTEBOOKS,
    ROOT,
    _vendor_assets,
)
from book_build.pages import (  # noqa: E402
    ROUNDED_TO_THREE,
    SETTING,
    SYSTEM_RESULTS,
    system_results_page,
)
from book_build.site import FONTAWESOME_SCRIPT, build_site, compact_html  # noqa: E402
from book_build.variants import (  # noqa: E402
    DEFAULT_EXECUTED,
    TOWER_CHAPTER,
    build_for_parameters,
    build_for_tower,
    notebook_parameters,
    tower_parameters,
)
from book_build.workers import NOTEBOOK_SECONDS, _previous_seconds, _worker_main  # noqa: E402

__all__ = [  # what other code reads from this script
    "BOOK",
    "CACHE",
    "CACHE_VARIABLE",
    "CELL_TIMEOUT",
    "CONFIG",
    "DEFAULT_EXECUTED",
    "FONTAWESOME_SCRIPT",
    "HEADLESS",
    "NOTEBOOKS",
    "NOTEBOOK_SECONDS",
    "ROOT",
    "ROUNDED_TO_THREE",
    "SETTING",
    "SYSTEM_RESULTS",
    "TOWER_CHAPTER",
    "NotebookFailed",
    "_previous_seconds",
    "_vendor_assets",
    "build_for_parameters",
    "build_for_tower",
    "build_site",
    "compact_figure",
    "compact_html",
    "execute_notebooks",
    "fingerprint",
    "glued_markdown",
    "glued_values",
    "glued_values_or_none",
    "main",
    "notebook_parameters",
    "source_notebooks",
    "system_results_page",
    "tower_parameters",
]


def _build_other(build, path, jobs):
    """``make book PARAMS=`` or ``TOWER=``: ``build(path)``, its errors on one line; the
    exit status (2 for a bad file, before any notebook runs; 1 for a failed build)."""
    try:
        index = build(path, jobs=jobs)
    except (ValueError, OSError) as error:
        print(f"make book: {error}; no notebook was run", file=sys.stderr)
        return 2
    except (NotebookFailed, RuntimeError) as error:  # RuntimeError: build or vendoring
        print(f"make book: {error}; nothing from this run was published", file=sys.stderr)
        return 1
    print(f"book for {path} built: {index.relative_to(ROOT)}")
    return 0


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--executed", default=str(BOOK / "executed"), help="executed notebooks")
    parser.add_argument("--html", default=str(ROOT / "_build" / "html"), help="site folder")
    parser.add_argument("--timeout", type=int, default=CELL_TIMEOUT, help="seconds per cell")
    parser.add_argument("--execute-only", action="store_true", help="do not build the HTML")
    parser.add_argument("--params", help="YAML file: build the whole book for that system")
    parser.add_argument("--tower", help="tower file: chapter 14's design basis for that tower")
    parser.add_argument("--jobs", type=int, help="notebooks executed at once (default: cores)")
    parser.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)  # of --jobs
    args = parser.parse_args(argv)
    if args.worker:
        return _worker_main()
    if args.params and args.tower:
        print("make book: give PARAMS=... or TOWER=..., not both", file=sys.stderr)
        return 2
    for path, build in ((args.tower, build_for_tower), (args.params, build_for_parameters)):
        if path:
            return _build_other(build, path, args.jobs)
    try:
        if not args.execute_only:
            _vendor_assets().vendor(BOOK)  # fail early, before the notebooks run
        execute_notebooks(args.executed, timeout=args.timeout, jobs=args.jobs)
    except RuntimeError as error:  # NotebookFailed, or vendoring
        print(f"make book: {error}; nothing from this run was published", file=sys.stderr)
        return 1
    if args.execute_only:
        return 0
    try:
        index = build_site(BOOK, Path(args.html))
    except RuntimeError as error:
        print(f"make book: {error}; the previous site is unchanged", file=sys.stderr)
        return 1
    print(f"book built: {index.relative_to(ROOT) if index.is_relative_to(ROOT) else index}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
