"""The numbers the paper prints, and a table that sets ours beside them.

Each value carries the number of decimals the paper prints it with; "agrees
at the printed precision" means our value rounds to the printed one.
"""

from dataclasses import dataclass

import numpy as np

from .tables import markdown_table

__all__ = [
    "PaperValue",
    "PAPER_VALUES",
    "Comparison",
    "compare",
    "comparison_table",
    "glue_items",
]


@dataclass(frozen=True)
class PaperValue:
    """One number printed in the paper.

    Attributes
    ----------
    key : str
        Short name used across the book (also the glue name).
    description : str
        What the number is.
    value : float
        As printed.
    decimals : int
        Decimals printed.
    unit : str
        Unit, "" for dimensionless.
    where : str
        Where in the paper it stands.
    """

    key: str
    description: str
    value: float
    decimals: int
    unit: str
    where: str


PAPER_VALUES = {
    v.key: v
    for v in [
        PaperValue(
            "rbar_min_3rad", "$\\bar R$ for $\\omega_{abs} \\le 3$ rad/s", 0.78, 2, "m", "Sec. I"
        ),
        PaperValue("omega1", "fixed frequency $\\omega_1$", 1.1654, 4, "rad/s", "Sec. V, (5.1)"),
        PaperValue("omega2", "fixed frequency $\\omega_2$", 1.3641, 4, "rad/s", "Sec. V, (5.1)"),
        PaperValue(
            "rbar_opt", "equal-height $\\bar R$ at $n_\\eta$ = 0.18 1/s", 4.559, 3, "m", "Fig. 2"
        ),
        PaperValue(
            "n_eta_opt", "lower-amplitude equal-height $n_\\eta$", 0.18, 2, "1/s", "Fig. 3"
        ),
        PaperValue("peak_tuned", "AFC maximum with the tuned absorber", 1.03, 2, "m", "Fig. 4"),
        PaperValue("peak_bare", "AFC maximum without absorber", 3.774, 3, "m", "Fig. 5"),
        PaperValue(
            "mu_max_omega2", "largest $\\mu$ for rolling at $\\omega_2$", 0.296, 3, "", "Fig. 6"
        ),
        PaperValue("reduction", "reduction of the resonant amplitude", 3.5, 1, "", "Sec. VII"),
    ]
}
"""The paper's printed numbers by key."""


@dataclass(frozen=True)
class Comparison:
    """Our value of a paper number, with the difference.

    Attributes
    ----------
    paper : PaperValue
    ours : float
    relative_difference : float
        (ours - paper) / paper.
    agrees : bool
        True when ours rounds to the printed value at the printed decimals.
    """

    paper: PaperValue
    ours: float

    @property
    def relative_difference(self):
        return (self.ours - self.paper.value) / self.paper.value

    @property
    def agrees(self):
        tolerance = 0.5 * 10.0 ** (-self.paper.decimals) * (1 + 1e-9)
        return bool(abs(self.ours - self.paper.value) <= tolerance)


def compare(key, ours):
    """Compare our value with the paper's number ``key`` of :data:`PAPER_VALUES`."""
    if key not in PAPER_VALUES:
        raise ValueError(f"unknown paper value {key!r}; known: {', '.join(PAPER_VALUES)}")
    return Comparison(PAPER_VALUES[key], float(ours))


def comparison_table(comparisons):
    """The comparisons as a table: quantity, where, paper, ours, relative difference, agreement.

    Returns
    -------
    MarkdownTable
        Shows as a table when it ends a notebook cell; ``str()`` is the Markdown.
    """
    rows = []
    for c in comparisons:
        unit = f" {c.paper.unit}" if c.paper.unit else ""
        ours = np.format_float_positional(c.ours, precision=c.paper.decimals + 3, trim="-")
        rows.append(
            (
                c.paper.description,
                c.paper.where,
                f"{c.paper.value}{unit}",
                f"{ours}{unit}",
                f"{c.relative_difference:+.2e}",
                "yes" if c.agrees else "**no**",
            )
        )
    headers = [
        "quantity",
        "where",
        "paper",
        "this book",
        "relative difference",
        "agrees at printed precision",
    ]
    return markdown_table(rows, headers, align=[None, None, "r", "r", "r", "c"])


def glue_items(comparisons, prefix="paper"):
    """The (name, value) pairs to glue for the book's page of results, ``book/results.md``.

    For each comparison of the paper's value ``key`` three pairs:
    ``{prefix}_{key}`` (ours, float), ``{prefix}_{key}_diff`` (relative difference,
    float) and ``{prefix}_{key}_agrees`` ("yes" or "no" at the printed precision).
    A notebook glues them itself::

        for name, value in glue_items(comparisons):
            glue(name, value, display=False)  # bva_lib.book.glue

    Returns
    -------
    list of (str, float or str)
    """
    items = []
    for c in comparisons:
        name = f"{prefix}_{c.paper.key}"
        items += [
            (name, c.ours),
            (f"{name}_diff", c.relative_difference),
            (f"{name}_agrees", "yes" if c.agrees else "no"),
        ]
    return items
