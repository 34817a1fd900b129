"""The figure helpers."""

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402

from bva_lib.faces import plots  # noqa: E402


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
