"""The numbers the paper prints, and a table that sets ours beside them.

Each value carries the number of decimals the paper prints it with; "agrees
at the printed precision" means our value rounds to the printed one.
"""

from dataclasses import dataclass

import numpy as np

__all__ = [
    "PaperValue",
    "PAPER_VALUES",
    "Comparison",
    "compare",
    "comparison_table",
    "glue_comparisons",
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
        PaperValue("rbar_min_3rad", "rbar for omega_abs <= 3 rad/s", 0.78, 2, "m", "Sec. I"),
        PaperValue("omega1", "fixed frequency omega1", 1.1654, 4, "rad/s", "Sec. V, (5.1)"),
        PaperValue("omega2", "fixed frequency omega2", 1.3641, 4, "rad/s", "Sec. V, (5.1)"),
        PaperValue("rbar_opt", "equal-height rbar at n_eta = 0.18", 4.559, 3, "m", "Fig. 2"),
        PaperValue("n_eta_opt", "lower-amplitude equal-height n_eta", 0.18, 2, "1/s", "Fig. 3"),
        PaperValue("peak_tuned", "AFC maximum with the tuned absorber", 1.03, 2, "m", "Fig. 4"),
        PaperValue("peak_bare", "AFC maximum without absorber", 3.774, 3, "m", "Fig. 5"),
        PaperValue("mu_max_omega2", "largest mu for rolling at omega2", 0.296, 3, "", "Fig. 6"),
        PaperValue("reduction", "reduction of the resonant amplitude", 3.5, 1, "", "Sec. VII"),
    ]
}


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
    """A Markdown table: quantity, where, paper, ours, relative difference, agreement."""
    lines = [
        "| quantity | where | paper | this book | relative difference "
        "| agrees at printed precision |",
        "|---|---|---:|---:|---:|:---:|",
    ]
    for c in comparisons:
        unit = f" {c.paper.unit}" if c.paper.unit else ""
        ours = np.format_float_positional(c.ours, precision=c.paper.decimals + 3, trim="-")
        lines.append(
            f"| {c.paper.description} | {c.paper.where} | {c.paper.value}{unit} | {ours}{unit} "
            f"| {c.relative_difference:+.2e} | {'yes' if c.agrees else '**no**'} |"
        )
    return "\n".join(lines)


def glue_comparisons(comparisons, prefix="paper"):
    """Glue comparisons (not displayed) for the book's page of results, ``book/results.md``.

    For each comparison of the paper's value ``key`` three values are glued:
    ``{prefix}_{key}`` (ours, float), ``{prefix}_{key}_diff`` (relative difference,
    float) and ``{prefix}_{key}_agrees`` ("yes" or "no" at the printed precision).
    Needs a notebook run by the book (myst_nb's ``glue``).
    """
    from myst_nb import glue

    for c in comparisons:
        name = f"{prefix}_{c.paper.key}"
        glue(name, c.ours, display=False)
        glue(f"{name}_diff", c.relative_difference, display=False)
        glue(f"{name}_agrees", "yes" if c.agrees else "no", display=False)
