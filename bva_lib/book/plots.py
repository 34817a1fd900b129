"""One figure style for the whole book.

Call :func:`use_book_style` once at the top of a notebook; then use
:func:`new_figure` and the small helpers here so every figure has the same
size, fonts, grid and colours, labelled axes with units and a legend.
"""

import matplotlib as mpl
import matplotlib.pyplot as plt
import numpy as np

from ..linear.optimal import METHOD_NAMES

__all__ = [
    "COLORS",
    "BOOK_STYLE",
    "FAMILY_LINESTYLES",
    "FAMILY_MARKERS",
    "use_book_style",
    "new_figure",
    "mark_point",
    "shade_intervals",
    "family_styles",
    "label_curve",
    "coinciding_groups",
    "METHOD_LOOKS",
    "methods_figure",
    "mark_peaks_above",
    "with_and_without",
]

COLORS = {
    "absorber": "#1f5fa8",  # with the ball absorber
    "bare": "#b8382b",  # carrier without absorber
    "omega1": "#2a8a4a",  # quantities at the fixed frequency omega1
    "omega2": "#c77c12",  # quantities at the fixed frequency omega2
    "paper": "#000000",  # values printed in the paper
    "nonlinear": "#6a3d9a",
}

FAMILY_LINESTYLES = ("-", "--", "-.", ":")
"""Line styles cycled through the members of a family of curves (see :func:`family_styles`)."""

FAMILY_MARKERS = ("o", "s", "^", "v", "D", "x", "P", "*")
"""Markers given in turn to the members of a family of curves (see :func:`family_styles`)."""

BOOK_STYLE = {
    "figure.figsize": (7.0, 4.2),
    "figure.dpi": 110,
    "savefig.dpi": 110,
    "savefig.bbox": "tight",
    "font.size": 10.5,
    "axes.titlesize": 11,
    "axes.labelsize": 10.5,
    "axes.grid": True,
    "grid.alpha": 0.35,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "legend.frameon": False,
    "lines.linewidth": 1.8,
}


def use_book_style():
    """Apply the book's Matplotlib style (rcParams) for the rest of the session."""
    mpl.rcParams.update(BOOK_STYLE)


def new_figure(xlabel, ylabel, title=None, **subplot_kw):
    """A figure with one axes, labelled with the given axis labels (include units).

    Returns
    -------
    fig, ax : matplotlib Figure and Axes
    """
    fig, ax = plt.subplots(**subplot_kw)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title)
    return fig, ax


def mark_point(ax, x, y, label, color=COLORS["paper"], marker="o", **kwargs):
    """Mark one point (a paper value, a crossing, a maximum) with a labelled marker."""
    ax.plot([x], [y], linestyle="none", marker=marker, color=color, label=label, **kwargs)


def shade_intervals(ax, t, mask, label, color=COLORS["bare"], alpha=0.15):
    """Shade the stretches of ``t`` where ``mask`` holds (slip phases, say), one legend entry.

    Parameters
    ----------
    ax : matplotlib Axes
    t : ndarray
        Sample times (or any abscissa), in the axis' unit.
    mask : ndarray of bool
        Where to shade, per sample.
    label : str
        Legend text, given to the first shaded stretch only.
    """
    mask = np.asarray(mask, dtype=bool)
    edges = np.flatnonzero(np.diff(mask.astype(int))) + 1
    for idx in np.split(np.arange(len(t)), edges):
        if mask[idx[0]]:
            ax.axvspan(t[idx[0]], t[idx[-1]], color=color, alpha=alpha, lw=0, label=label)
            label = None


def family_styles(count, cmap="viridis", span=(0.0, 0.85), markevery=0.1, ms=5):
    """Looks for a family of curves that differ by one parameter, readable in grey print.

    Each member gets a shade of ``cmap`` (dark to light, so the shade still orders the
    family in grey print), a line style from :data:`FAMILY_LINESTYLES` and a marker from
    :data:`FAMILY_MARKERS`, so that two members never look alike without colour.

    Parameters
    ----------
    count : int
        Number of curves in the family.
    cmap : str
        Matplotlib colour map the shades are taken from.
    span : tuple of float
        The part of the colour map used, from the first member to the last.
    markevery : float or None
        Spacing of the markers along each curve as a fraction of the axes' diagonal; the
        members' markers are staggered so that curves that run together do not put their
        markers on one another. None: a marker on every point (for curves of few points).
    ms : float
        Marker size, points.

    Returns
    -------
    list of dict
        Keyword arguments for ``matplotlib.axes.Axes.plot``, one dict per member.
    """
    shades = plt.get_cmap(cmap)(np.linspace(*span, count)) if count else []
    looks = []
    for k, shade in enumerate(shades):
        look = {
            "color": shade,
            "ls": FAMILY_LINESTYLES[k % len(FAMILY_LINESTYLES)],
            "marker": FAMILY_MARKERS[k % len(FAMILY_MARKERS)],
            "ms": ms,
        }
        if markevery is not None:
            look["markevery"] = (markevery * k / max(count, 1), markevery)
        looks.append(look)
    return looks


def label_curve(ax, x, y, text, at="max", offset=(0, 4), **kwargs):
    """Write ``text`` beside a curve (a direct label instead of a legend entry).

    Parameters
    ----------
    ax : matplotlib Axes
    x, y : array_like
        The curve; NaN where it is cut.
    text : str
    at : {"max", "end", "start"} or float
        Where: at the curve's highest finite point, its last or first finite point, or the
        finite point nearest this abscissa.
    offset : tuple of float
        Shift of the text from that point, points.
    **kwargs
        Passed to ``matplotlib.axes.Axes.annotate`` (fontsize, ha, va, color, ...).

    Returns
    -------
    matplotlib Text or None
        None where the curve has no finite point.
    """
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    finite = np.flatnonzero(np.isfinite(x) & np.isfinite(y))
    if not finite.size:
        return None
    if at == "max":
        i = finite[np.argmax(y[finite])]
    elif at == "end":
        i = finite[-1]
    elif at == "start":
        i = finite[0]
    else:
        i = finite[np.argmin(np.abs(x[finite] - at))]
    options = {"fontsize": 8.5, "ha": "center", "va": "bottom", "textcoords": "offset points"}
    options.update(kwargs)
    return ax.annotate(text, (x[i], y[i]), xytext=offset, **options)


def coinciding_groups(curves, rtol=2e-3):
    """Group the curves that coincide (to ``rtol``) at every point, to plot each group once.

    Parameters
    ----------
    curves : dict
        Name to array of values, all on the same abscissa.
    rtol : float
        Largest relative difference between two curves that are said to coincide, about a
        line width in a figure.

    Returns
    -------
    list of list
        The names, grouped, in the order of ``curves``; a curve that coincides with no
        other is a group of one.
    """
    groups = []
    for name, values in curves.items():
        values = np.asarray(values, dtype=float)
        for group in groups:
            first = np.asarray(curves[group[0]], dtype=float)
            if first.shape == values.shape and np.allclose(
                values, first, rtol=rtol, atol=0.0, equal_nan=True
            ):
                group.append(name)
                break
        else:
            groups.append([name])
    return groups


METHOD_LOOKS = {
    "graphical": ("-", "o", "C0"),
    "minimax": ("--", "s", "C1"),
    "h2": ("-.", "^", "C2"),
    "den_hartog": (":", "D", "C3"),
    "nishihara_asami": ("-", "v", "C4"),
    "ioi_ikeda": ((0, (5, 1.5, 1, 1.5, 1, 1.5)), "x", "C5"),  # dash-dot-dot
}
"""A line style, a marker and a colour for each tuning method of
:data:`bva_lib.linear.optimal.METHODS`, readable in grey print."""


def methods_figure(x, curves, xlabel):
    """Each tuning method's peak (top panel) and its ratio to the minimax one (below).

    Methods whose peaks coincide (:func:`coinciding_groups`) share one line and one legend
    entry; the markers are staggered along x so that lines on top of each other stay told
    apart.

    Parameters
    ----------
    x : array_like
        The abscissa of every curve.
    curves : dict of str to ndarray
        The peak carrier amplitude, m, of each method (a key of :data:`METHOD_LOOKS`) at x.
    xlabel : str
        The abscissa's label, with its unit.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, (ax, ax_ratio) = plt.subplots(
        2, 1, sharex=True, figsize=(7.0, 6.0), gridspec_kw={"height_ratios": [3, 2]}
    )
    reference = "minimax" if "minimax" in curves else next(iter(curves))
    groups = coinciding_groups(curves)
    every = max(1, len(x) // 10)
    for k, group in enumerate(groups):
        style, marker, color = METHOD_LOOKS[group[0]]
        look = dict(
            ls=style,
            marker=marker,
            color=color,
            ms=6,
            mfc="none",
            lw=1.2,
            markevery=(k * every // len(groups), every),
        )
        peaks = curves[group[0]]
        ax.plot(x, peaks, label=" = ".join(METHOD_NAMES[m] for m in group), **look)
        ax_ratio.plot(x, peaks / curves[reference], **look)
    ax.set_ylabel("peak carrier amplitude (m)")
    ax_ratio.set_ylabel(f"peak / {METHOD_NAMES[reference]} peak (-)")
    ax_ratio.set_xlabel(xlabel)
    ax.legend(loc="lower left", bbox_to_anchor=(0.0, 1.0), frameon=False, fontsize=9, ncol=2)
    return fig


def mark_peaks_above(ax, peaks, top, label="peak above the axes"):
    """Mark at the top edge of the axes each maximum that rises above them.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    peaks : sequence of (float, color)
        The abscissa of each maximum above ``top`` and the colour of its curve.
    top : float
        The axes' upper limit, where the markers sit.
    label : str
        The legend entry of the markers (given to the first only).
    """
    for k, (x, color) in enumerate(peaks):
        ax.plot(
            [x],
            [top],
            "^",
            color=color,
            ms=7,
            clip_on=False,
            zorder=5,
            label=label if k == 0 else None,
        )


def with_and_without(ax, with_ball, without):
    """The carrier's displacement in time without the ball (dashed) and with it (nonlinear).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    with_ball, without : object
        Responses with the attributes ``t`` (s) and ``x`` (m), such as
        :class:`bva_lib.rolling.records.Response`.
    """
    ax.plot(without.t, without.x, "--", color=COLORS["bare"], lw=1.2, label="without the ball")
    ax.plot(
        with_ball.t,
        with_ball.x,
        color=COLORS["absorber"],
        lw=1.2,
        label="with the ball, nonlinear",
    )
