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


def test_methods_whose_peaks_coincide_share_one_line_and_the_ratio_is_to_minimax():
    import matplotlib.pyplot as plt

    from bva_lib.linear.optimal import METHODS

    x = np.linspace(0.9, 1.1, 21)
    minimax = 1.0 + (x - 1.0) ** 2
    curves = {"minimax": minimax, "h2": minimax * (1 + 1e-5), "den_hartog": 1.1 * minimax}
    fig = plots.methods_figure(x, curves, "detuning (-)")
    top, ratio = fig.axes
    labels = [line.get_label() for line in top.get_lines()]
    assert labels == ["minimax = H₂", "Den Hartog"]  # h2 within 2e-3 of minimax: one line
    ratios = [line.get_ydata() for line in ratio.get_lines()]
    np.testing.assert_allclose(ratios[0], 1.0)
    np.testing.assert_allclose(ratios[1], 1.1)
    assert ratio.get_xlabel() == "detuning (-)" and "minimax" in ratio.get_ylabel()
    assert set(plots.METHOD_LOOKS) == set(METHODS)  # every method has its look
    plt.close(fig)


def test_peaks_above_the_axes_sit_on_its_top_edge_with_one_legend_entry():
    fig, ax = plots.new_figure("omega (rad/s)", "A (m)")
    plots.mark_peaks_above(ax, [(1.2, "red"), (1.4, "blue")], top=3.0)
    lines = ax.get_lines()
    assert [(line.get_xdata()[0], line.get_ydata()[0]) for line in lines] == [
        (1.2, 3.0),
        (1.4, 3.0),
    ]
    assert [line.get_label() for line in lines][0] == "peak above the axes"
    assert not lines[1].get_label() or lines[1].get_label().startswith("_")
    assert not any(line.get_clip_on() for line in lines)  # drawn on the edge, not cut


def test_with_and_without_draws_both_histories_as_given():
    from types import SimpleNamespace

    t = np.linspace(0.0, 10.0, 11)
    with_ball, without = SimpleNamespace(t=t, x=np.sin(t)), SimpleNamespace(t=t, x=2 * np.sin(t))
    fig, ax = plots.new_figure("t (s)", "x (m)")
    plots.with_and_without(ax, with_ball, without)
    bare, damped = ax.get_lines()
    np.testing.assert_array_equal(bare.get_ydata(), without.x)
    np.testing.assert_array_equal(damped.get_ydata(), with_ball.x)
    assert bare.get_linestyle() == "--" and bare.get_label() == "without the ball"
