"""Where the book's files are, and the settings every step of the build shares.

The checkout's folders (the source notebooks, the book's pages, its configuration, the
build's cache), the time allowed per cell, the names of the environment variables the
kernels read, and ``scripts/vendor_assets.py`` loaded as a module (MathJax, RequireJS and
the widget manager vendored into a book's source before it is built).
"""

import functools
import importlib.util
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent.parent
NOTEBOOKS = ROOT / "notebooks"
BOOK = ROOT / "book"
CONFIG = ROOT / "_config.yml"
CELL_TIMEOUT = 600  # seconds per cell
HEADLESS = "BVA_HEADLESS"  # bva_lib.book.progress.HEADLESS: no progress bars
CACHE_VARIABLE = "BVA_CACHE"  # bva_lib.system.cache.ENVIRONMENT: where the build keeps its results
CACHE = ROOT / "_build" / "cache"  # shared by every build of this checkout


@functools.cache
def _vendor_assets():
    """scripts/vendor_assets.py as a module (the build script is also loaded by path)."""
    spec = importlib.util.spec_from_file_location(
        "vendor_assets", ROOT / "scripts" / "vendor_assets.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
