"""The figure helpers."""

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402

from bva_lib.book import plots


def test_shade_intervals_shades_each_stretch_once_with_one_label():
    fig, ax = plots.new_figure("t (s)", "x (m)")
    t = np.arange(10.0)
    mask = np.array([0, 1, 1, 0, 0, 1, 0, 1, 1, 1], dtype=bool)
    plots.shade_intervals(ax, t, mask, "slipping")
    spans = ax.patches
    assert len(spans) == 3
    labels = [p.get_label() for p in spans]
    assert labels.count("slipping") == 1
    assert spans[0].get_x() == 1.0


def test_a_family_of_curves_never_looks_alike_in_grey():
    from bva_lib.book.plots import family_styles

    looks = family_styles(7)
    pairs = {(look["ls"], look["marker"]) for look in looks}
    assert len(pairs) == 7  # each member differs by line style or marker, not colour alone
    grey = [float(np.dot(look["color"][:3], [0.299, 0.587, 0.114])) for look in looks]
    assert all(a < b for a, b in zip(grey, grey[1:], strict=False))  # dark to light, in order
    assert family_styles(0) == []


def test_coinciding_curves_are_grouped():
    from bva_lib.book.plots import coinciding_groups

    x = np.linspace(0.0, 1.0, 11)
    curves = {"a": 1 + x, "b": (1 + x) * (1 + 1e-4), "c": 2 + x, "d": 1 + x + 0.1}
    assert coinciding_groups(curves) == [["a", "b"], ["c"], ["d"]]
    assert coinciding_groups(curves, rtol=1e-6) == [["a"], ["b"], ["c"], ["d"]]
