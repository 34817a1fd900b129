"""The system's diagram (bva_lib.book.diagram): the paper's Fig. 1, part by part."""

import pytest  # noqa: E402


def test_the_system_diagram_names_every_part_of_the_paper_s_figure_1():
    import math

    from bva_lib.book.diagram import system_diagram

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
