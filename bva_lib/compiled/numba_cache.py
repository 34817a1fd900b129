"""Numba's on-disk cache of compiled code that calls the model's kernels, kept current.

Numba caches a compiled function (``cache=True``) under the name of its own source file
and recompiles it when that file changes, but not when a function it calls from
another file does. The integrator (:mod:`bva_lib.compiled.dop853`) and the compiled
Newton and continuation loops (:mod:`bva_lib.compiled.ball_balance`) call the kernels of
:mod:`bva_lib.compiled.kernels` (and the constants they import from
:mod:`bva_lib.dynamics.model`), so each of those modules calls :func:`forget_stale` on its
functions when it is imported: their cached code is removed when the kernels' source
differs from the one it was compiled with, wherever Numba keeps it (beside the package,
in a per-user folder when the package is read-only, or in ``NUMBA_CACHE_DIR``).
"""

import hashlib
from pathlib import Path

from ..system import constants
from . import kernels

__all__ = ["KERNEL_SOURCES", "forget_stale", "is_cached"]

KERNEL_SOURCES = (Path(kernels.__file__), Path(constants.__file__))
"""The source files compiled into code that calls the kernels."""


def forget_stale(dispatchers, sources=KERNEL_SOURCES):
    """Remove the cached compilations of ``dispatchers`` if ``sources`` changed since.

    A stamp beside each function's cache records the digest of the sources it was
    compiled with; without a stamp, or with another digest, the function's cached files
    are removed (Numba compiles it again on its next call) and the stamp is written.

    Parameters
    ----------
    dispatchers : sequence of numba dispatcher
        Functions compiled with ``cache=True``.
    sources : sequence of path
        The source files compiled into them.

    Returns
    -------
    bool
        True when cached code was removed (or there was no record of the sources).
    """
    digest = hashlib.sha256(b"".join(Path(p).read_bytes() for p in sources)).hexdigest()
    removed = False
    for dispatcher in dispatchers:
        cache = dispatcher._cache  # Numba's FunctionCache: its folder and file names
        folder, base = Path(cache._cache_path), cache._impl.filename_base
        stamp = folder / f"{base}.kernels.sha256"
        try:
            if stamp.read_text() == digest:
                continue
        except OSError:
            pass
        removed = True
        try:
            for path in [*folder.glob(f"{base}.nbi"), *folder.glob(f"{base}.*.nbc")]:
                path.unlink(missing_ok=True)
            folder.mkdir(parents=True, exist_ok=True)
            stamp.write_text(digest)
        except OSError:  # a folder Numba cannot write either: nothing of it is cached
            pass
    return removed


def is_cached(dispatchers):
    """True when every one of ``dispatchers`` has compiled code in Numba's on-disk cache.

    Parameters
    ----------
    dispatchers : sequence of numba dispatcher
        Functions compiled with ``cache=True``.

    Returns
    -------
    bool
        False when one has none yet: its first call compiles it.
    """
    for dispatcher in dispatchers:
        cache = dispatcher._cache
        folder, base = Path(cache._cache_path), cache._impl.filename_base
        if not any(folder.glob(f"{base}.*.nbc")) or not (folder / f"{base}.nbi").exists():
            return False
    return True
