"""The figure helpers."""

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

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


def test_the_system_diagram_names_every_part_of_the_paper_s_figure_1():
    import math

    from bva_lib.faces.diagram import system_diagram

    fig = system_diagram(eta=math.radians(30))
    ax = fig.axes[0]
    texts = " ".join(t.get_text() for t in ax.texts)
    parts = ["$M$", "$k$", "$C_x$", "$m$", "$r$", "$R$", r"$\bar R$", r"$\eta$", "$B$"]
    parts += [r"$\vec n$", "$O$", "$C$", r"$F_0 \sin\omega t$", "$x$", r"$C_\eta$"]
    for part in parts:
        assert part in texts, part
    # the ball touches the cavity: its centre is rbar = R - r from O, at eta from the vertical
    (ball,) = [p for p in ax.patches if getattr(p, "radius", 0) > 0.2]
    cx, cy = ball.center
    assert math.hypot(cx, cy) + ball.radius == pytest.approx(1.0)
    assert math.degrees(math.atan2(-cx, -cy)) == pytest.approx(30.0)


def test_a_family_of_curves_never_looks_alike_in_grey():
    from bva_lib.faces.plots import family_styles

    looks = family_styles(7)
    pairs = {(look["ls"], look["marker"]) for look in looks}
    assert len(pairs) == 7  # each member differs by line style or marker, not colour alone
    grey = [float(np.dot(look["color"][:3], [0.299, 0.587, 0.114])) for look in looks]
    assert all(a < b for a, b in zip(grey, grey[1:], strict=False))  # dark to light, in order
    assert family_styles(0) == []


def test_coinciding_curves_are_grouped():
    from bva_lib.faces.plots import coinciding_groups

    x = np.linspace(0.0, 1.0, 11)
    curves = {"a": 1 + x, "b": (1 + x) * (1 + 1e-4), "c": 2 + x, "d": 1 + x + 0.1}
    assert coinciding_groups(curves) == [["a", "b"], ["c"], ["d"]]
    assert coinciding_groups(curves, rtol=1e-6) == [["a"], ["b"], ["c"], ["d"]]
