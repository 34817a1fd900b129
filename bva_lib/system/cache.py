"""A cache of costly results for one build of the book, kept on disk under ``_build/``.

Two chapters that compute the same thing (the nonlinear optimum of chapter 08, searched
again by chapter 12) get one computation: a function wrapped by :func:`cached` stores
its result in the folder named by the environment variable ``BVA_CACHE``, under a key
made of the function's name, its arguments and a hash of the library's source (and of
the versions of Python, NumPy and SciPy). The book's build sets ``BVA_CACHE``;
interactive use does not, and then nothing is stored or read. A changed library gives
other keys, so a stale result is never returned. Chapters executed at the same time wait
for each other's result instead of computing it twice (a lock file per key).
"""

import fcntl
import functools
import hashlib
import os
import pickle
from pathlib import Path

__all__ = ["ENVIRONMENT", "cached", "library_hash", "source_hash"]

ENVIRONMENT = "BVA_CACHE"
"""The environment variable that names the cache's folder (no cache when it is unset)."""


@functools.cache
def library_hash():
    """A hash of every source file of :mod:`bva_lib` (their paths and contents) and of the
    versions of Python, NumPy and SciPy that compute with it, hex."""
    return source_hash(Path(__file__).parents[1])


def source_hash(root):
    """:func:`library_hash` of the Python package in the folder ``root``, hex."""
    import sys

    import numpy
    import scipy

    digest = hashlib.sha256(f"{sys.version} {numpy.__version__} {scipy.__version__}".encode())
    root = Path(root)
    for path in sorted(root.rglob("*.py")):
        digest.update(str(path.relative_to(root)).encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def _key(function, args, kwargs):
    blob = pickle.dumps(
        (function.__module__, function.__qualname__, args, sorted(kwargs.items()), library_hash()),
        protocol=4,
    )
    return hashlib.sha256(blob).hexdigest()[:32]


def cached(function):
    """Wrap ``function`` so that its results are kept in the build's cache.

    The arguments must pickle the same way each time they are equal (numbers, strings,
    tuples, NumPy arrays and the frozen dataclasses of :mod:`bva_lib` do), and the
    function must be deterministic: its result depends only on its arguments and the
    library's code, not on time or on a budget of processor seconds.
    """

    @functools.wraps(function)
    def wrapper(*args, **kwargs):
        folder = os.environ.get(ENVIRONMENT)
        if not folder:
            return function(*args, **kwargs)
        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        path = folder / f"{function.__name__}-{_key(function, args, kwargs)}.pickle"
        with open(path.with_suffix(".lock"), "w") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)  # another chapter computing it: wait for it
            if path.exists():
                with open(path, "rb") as stored:
                    return pickle.load(stored)
            result = function(*args, **kwargs)
            partial = path.with_suffix(".partial")
            with open(partial, "wb") as out:
                pickle.dump(result, out, protocol=4)
            partial.replace(path)
        return result

    return wrapper
