"""Progress bars for interactive use only.

A long loop in a notebook shows a ``tqdm.auto`` bar (a widget in Jupyter, text in a
terminal) while someone watches it. The book's build sets :data:`HEADLESS` in the
environment of the kernels it starts (``scripts/build_book.py``), and the bars are then
left out: a built page never shows one. ``tqdm``'s own ``TQDM_DISABLE`` variable does not
serve here, because ``tqdm.notebook`` overrides it.
"""

import os

HEADLESS = "BVA_HEADLESS"
"""The name of the environment variable that turns every progress bar off (any value but
``""`` or ``"0"``)."""


def headless():
    """True when :data:`HEADLESS` is set, as it is while the book is built."""
    return os.environ.get(HEADLESS, "") not in ("", "0")


def progress(iterable, **options):
    """``iterable`` with a progress bar, or ``iterable`` itself when :func:`headless`.

    Parameters
    ----------
    iterable : iterable
        What the loop runs over.
    **options
        Passed to ``tqdm.auto.tqdm`` (``desc``, ``unit``, ``total``, ...).

    Returns
    -------
    iterable
        Yields the same items in the same order either way.
    """
    if headless():
        return iterable
    from tqdm.auto import tqdm

    return tqdm(iterable, **options)
