"""A drawing of the system: the carrier on its spring and damper, the cavity and the ball.

:func:`system_diagram` draws the counterpart of the paper's Fig. 1 with matplotlib: the
carrier body of mass M on rollers, tied to a wall by the spring k and the damper C_x and
driven by the force F0 sin(omega t); the spherical cavity of radius R about its centre O;
the ball of radius r and mass m, whose centre C sits at the distance rbar = R - r from O at
the angle eta from the vertical (positive to the left, as in the paper: the ball's centre
is at x - rbar sin eta); the contact point B and the normal n from B towards O.
"""

import math

import matplotlib.pyplot as plt
import numpy as np
from matplotlib import patches

__all__ = ["system_diagram"]


def _spring(ax, x0, x1, y, coils=6, height=0.09):
    """A zigzag spring from (x0, y) to (x1, y)."""
    ends = 0.12 * (x1 - x0)
    xs = np.linspace(x0 + ends, x1 - ends, 2 * coils + 1)
    ys = y + height * np.array([0, *[(-1) ** k for k in range(2 * coils - 1)], 0])
    ax.plot([x0, *xs, x1], [y, *ys, y], color="black", lw=1.2)


def _damper(ax, x0, x1, y, width=0.09):
    """A dashpot from (x0, y) to (x1, y)."""
    middle = (x0 + x1) / 2
    ax.plot([x0, middle + 0.05], [y, y], color="black", lw=1.2)
    ax.plot(
        [middle - 0.12, middle + 0.12, middle + 0.12, middle - 0.12],
        [y + width, y + width, y - width, y - width],
        color="black",
        lw=1.2,
    )
    ax.plot(
        [middle + 0.05, middle + 0.05], [y - 0.7 * width, y + 0.7 * width], color="black", lw=2.0
    )
    ax.plot([middle + 0.05, x1], [y, y], color="black", lw=1.2)


DRAWN_ETA = 0.66
"""The angle drawn by default, rad (about 38 degrees)."""


def system_diagram(ax=None, eta=DRAWN_ETA):
    """Draw the ball absorber on its carrier (the counterpart of the paper's Fig. 1).

    Parameters
    ----------
    ax : matplotlib Axes, optional
        Where to draw (default a new figure).
    eta : float
        The ball's angle drawn, rad (positive: the ball to the left of the bottom).

    Returns
    -------
    matplotlib Figure
    """
    if ax is None:
        _, ax = plt.subplots(figsize=(7.0, 4.4))
    R, r = 1.0, 0.36
    rbar = R - r
    left, right, bottom, top = -1.45, 1.45, -1.55, 0.25
    # the carrier: a block with the spherical cavity cut into its top
    arc = np.linspace(math.pi, 2 * math.pi, 200)
    outline_x = [left, left, -R, *(R * np.cos(arc)), R, right, right, left]
    outline_y = [bottom, top, top, *(R * np.sin(arc) + 0.0), top, top, bottom, bottom]
    outline_y = [y if y != top else top for y in outline_y]
    ax.fill(
        outline_x, [min(y, top) for y in outline_y], facecolor="#e8e8e8", edgecolor="black", lw=1.4
    )
    ax.text(0.0, -1.3, "carrier, mass $M$", ha="center", fontsize=10)
    # rollers and ground
    for cx in (left + 0.35, right - 0.35):
        ax.add_patch(
            patches.Circle((cx, bottom - 0.09), 0.09, facecolor="white", edgecolor="black", lw=1.1)
        )
    ground = bottom - 0.18
    ax.plot([-2.6, 2.3], [ground, ground], color="black", lw=1.2)
    for hx in np.arange(-2.55, 2.3, 0.15):
        ax.plot([hx, hx - 0.08], [ground, ground - 0.08], color="black", lw=0.7)
    # the wall, the spring k and the damper C_x
    wall = -2.5
    ax.plot([wall, wall], [ground, 0.1], color="black", lw=1.6)
    for hy in np.arange(ground + 0.05, 0.1, 0.15):
        ax.plot([wall, wall - 0.08], [hy, hy - 0.08], color="black", lw=0.7)
    _spring(ax, wall, left, -0.35)
    ax.text((wall + left) / 2, -0.2, "$k$", ha="center", fontsize=11)
    _damper(ax, wall, left, -1.0)
    ax.text((wall + left) / 2, -0.82, "$C_x$", ha="center", fontsize=11)
    # the force and the displacement
    ax.annotate(
        "",
        xy=(right + 0.75, -0.6),
        xytext=(right, -0.6),
        arrowprops={"arrowstyle": "-|>", "lw": 1.6, "color": "black"},
    )
    ax.text(right + 0.4, -0.48, r"$F_0 \sin\omega t$", ha="center", fontsize=11)
    ax.annotate(
        "",
        xy=(1.45, 0.5),
        xytext=(0.9, 0.5),
        arrowprops={"arrowstyle": "-|>", "lw": 1.1, "color": "black"},
    )
    ax.plot([0.9, 0.9], [0.4, 0.6], color="black", lw=1.0)
    ax.text(1.52, 0.5, "$x$", va="center", fontsize=11)
    # the cavity's centre O, the vertical through it and the radius R
    ax.plot([0], [0], "o", color="black", ms=3)
    ax.text(0.06, 0.06, "$O$", fontsize=11)
    ax.plot([0, 0], [0, -R], color="black", lw=0.8, ls="--")
    radius_angle = math.radians(-35)
    ax.annotate(
        "",
        xy=(R * math.cos(radius_angle), R * math.sin(radius_angle)),
        xytext=(0, 0),
        arrowprops={"arrowstyle": "-|>", "lw": 0.9, "color": "#555555"},
    )
    ax.text(0.52, -0.22, "$R$", fontsize=11, color="#555555")
    # the ball: centre C at rbar from O, angle eta from the vertical, to the left
    centre = np.array([-rbar * math.sin(eta), -rbar * math.cos(eta)])
    ax.add_patch(patches.Circle(tuple(centre), r, facecolor="#9db7d9", edgecolor="black", lw=1.3))
    ax.plot(*centre, "o", color="black", ms=3)
    ax.text(centre[0] + 0.07, centre[1] + 0.03, "$C$", fontsize=11)
    ax.annotate(
        "ball: mass $m$, radius $r$",
        xy=(centre[0] - 0.2, centre[1] + 0.22),
        xytext=(-1.35, 0.5),
        fontsize=10,
        arrowprops={"arrowstyle": "-", "lw": 0.8, "color": "black"},
    )
    ax.plot([0, centre[0]], [0, centre[1]], color="black", lw=0.9)
    normal = np.array([-centre[1], centre[0]]) / rbar  # perpendicular to OC, to the left
    # R - r beside the upper half of OC, on the side away from the angle, clear of the ball
    label = 0.42 * centre - 0.15 * normal
    ax.text(label[0], label[1], r"$\bar R$", fontsize=11, ha="center", va="center")
    # the ball's radius r, down and to the right of its centre; its label inside the ball
    end = centre + r * np.array([math.cos(-0.9), math.sin(-0.9)])
    ax.plot([centre[0], end[0]], [centre[1], end[1]], color="black", lw=0.8)
    inside = centre + 0.55 * r * np.array([math.cos(-0.9 - 0.5), math.sin(-0.9 - 0.5)])
    ax.text(inside[0], inside[1], "$r$", fontsize=11, ha="center", va="center")
    # the angle eta between the vertical and OC, named outside its arc with a leader line
    angles = np.linspace(-math.pi / 2, -math.pi / 2 - eta, 40)
    ax.plot(0.22 * np.cos(angles), 0.22 * np.sin(angles), color="black", lw=0.9)
    middle = -math.pi / 2 - eta / 2
    ax.annotate(
        r"$\eta$",
        xy=(0.22 * math.cos(middle), 0.22 * math.sin(middle)),
        xytext=(0.2, -0.36),
        fontsize=12,
        ha="center",
        va="center",
        arrowprops={"arrowstyle": "-", "lw": 0.6, "color": "black", "shrinkB": 0},
    )
    # the contact point B and the normal n, from B towards O
    direction = centre / np.linalg.norm(centre)
    contact = R * direction
    ax.plot(*contact, "o", color="black", ms=4)
    ax.text(contact[0] - 0.14, contact[1] - 0.12, "$B$", fontsize=11)
    tip = contact - 0.3 * direction
    ax.annotate(
        "",
        xy=tuple(tip),
        xytext=tuple(contact),
        arrowprops={"arrowstyle": "-|>", "lw": 1.4, "color": "#b8382b"},
    )
    side = np.array([direction[1], -direction[0]])  # across the normal, below it
    place = contact - 0.2 * direction + 0.14 * side
    ax.text(
        place[0], place[1], r"$\vec n$", fontsize=12, color="#b8382b", ha="center", va="center"
    )
    # the damper on the ball's motion in the cavity, C_eta, as a note
    ax.text(
        0.0,
        ground - 0.32,
        r"the damper $C_\eta$ acts on the ball's motion in the cavity",
        fontsize=9,
        ha="center",
        color="#333333",
    )
    ax.set_xlim(-2.75, 2.45)
    ax.set_ylim(ground - 0.4, 0.8)
    ax.set_aspect("equal")
    ax.grid(False)
    ax.axis("off")
    return ax.figure
