"""One figure style for the whole book.

Call :func:`use_book_style` once at the top of a notebook; then use
:func:`new_figure` and the small helpers here so every figure has the same
size, fonts, grid and colours, labelled axes with units and a legend.
"""

import matplotlib as mpl
import matplotlib.pyplot as plt
import numpy as np

__all__ = ["COLORS", "BOOK_STYLE", "use_book_style", "new_figure", "mark_point", "shade_intervals"]

COLORS = {
    "absorber": "#1f5fa8",  # with the ball absorber
    "bare": "#b8382b",  # carrier without absorber
    "omega1": "#2a8a4a",  # quantities at the fixed frequency omega1
    "omega2": "#c77c12",  # quantities at the fixed frequency omega2
    "paper": "#000000",  # values printed in the paper
    "nonlinear": "#6a3d9a",
}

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
