"""Progress bars (bva_lib.book.progress): off while the book is built, the same items always."""

import pytest

from bva_lib.book import progress as progress_module
from bva_lib.book.progress import HEADLESS, headless, progress


@pytest.mark.parametrize(
    ("value", "off"), [(None, False), ("", False), ("0", False), ("1", True), ("yes", True)]
)
def test_headless_is_any_value_but_empty_or_zero(monkeypatch, value, off):
    if value is None:
        monkeypatch.delenv(HEADLESS, raising=False)
    else:
        monkeypatch.setenv(HEADLESS, value)
    assert headless() is off


def test_while_the_book_is_built_the_loop_runs_over_the_iterable_itself(monkeypatch):
    monkeypatch.setenv(HEADLESS, "1")
    items = [3, 1, 2]
    assert progress(items, desc="never shown") is items


def test_with_a_bar_the_loop_yields_the_same_items_in_order(monkeypatch, capsys):
    monkeypatch.delenv(HEADLESS, raising=False)
    items = (x * x for x in range(7))  # a generator: read once, through the bar
    bar = progress(items, total=7, desc="squares")
    assert bar is not items
    assert list(bar) == [0, 1, 4, 9, 16, 25, 36]
    assert bar.n == 7  # the bar counted every item
    assert progress_module.headless() is False
