"""The pages a book for another system has in place of the paper's.

The paper's results page compares the paper's numbers with the paper's system; a book
built for another structure file gets :func:`system_results_page` instead, the system's
own main numbers, each pasted (glued) from the executed chapter that computes it, and
its introduction says which structure it was built for (:func:`_mark_intro`).
"""

from pathlib import Path

from .glue import glued_markdown, glued_values, glued_values_or_none

# The page that replaces the paper's results page in a book for another system: this
# system's main numbers, each glued from the chapter that computes it (label, chapter,
# glued name, unit). A number a chapter did not find is left out, with its words.
SYSTEM_RESULTS = [
    ("fixed frequency $\\omega_1$", "03_optimum_tuning", "omega1", "rad/s"),
    ("fixed frequency $\\omega_2$", "03_optimum_tuning", "omega2", "rad/s"),
    ("linear AFC maximum without absorber", "02_linear_afc", "peak_bare", "m"),
    ("linear AFC maximum with this absorber", "02_linear_afc", "peak_tuned", "m"),
    ("reduction of the resonant amplitude, linear model", "02_linear_afc", "reduction", ""),
    ("equal-height $\\bar R$ of the paper's first step", "03_optimum_tuning", "rbar_opt", "m"),
    ("equal-height $n_\\eta$ of the paper's second step", "03_optimum_tuning", "n_eta_opt", "1/s"),
    (
        "largest friction ratio for rolling in the band, nonlinear model",
        "05_friction_frequency",
        "mu_band_max",
        "",
    ),
    (
        "forcing frequency of that largest ratio",
        "05_friction_frequency",
        "omega_at_mu_max",
        "rad/s",
    ),
    (
        "carrier's peak, nonlinear model at the system's force",
        "07_nonlinear_afc",
        "nonlinear_peak_tuned",
        "m",
    ),
    (
        "reduction of the resonant amplitude, nonlinear model",
        "07_nonlinear_afc",
        "nonlinear_reduction",
        "",
    ),
    (
        "smallest normal reaction $R/(m g)$ in the steady state at $\\omega_2$ (Fig. 8's "
        "quantity)",
        "06_contact_reaction",
        "normal_min",
        "",
    ),
    (
        "force above which the ball leaves the model's domain from rest at $\\omega_2$",
        "06_contact_reaction",
        "threshold_g",
        "g",
    ),
]
ROUNDED_TO_THREE = {"threshold_g"}
"""Numbers of that page the chapter computing them writes with 3 significant figures, not
the model's 4: the force threshold holds to about 0.5 % (chapter 06)."""


SETTING = "absorber_setting_md"  # chapter 02's sentence on how the absorber is set


def system_results_page(executed, path):
    """The results page of a book for the system of the structure file ``path``.

    The paper's results page compares the paper's numbers with the paper's system; for
    another system that comparison means nothing, so this page lists the system's own
    main numbers instead, each pasted (glued) from the executed chapter that computes it.
    A number that is not a finite float in this build (a method without a solution), or
    whose chapter is not in ``executed``, is left out of the table.
    """
    import math

    values = {}
    rows = []
    for label, chapter, name, unit in SYSTEM_RESULTS:
        if chapter not in values:
            notebook = Path(executed) / f"{chapter}.ipynb"
            values[chapter] = glued_values(notebook) if notebook.exists() else {}
        value = values[chapter].get(name)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            continue
        if not math.isfinite(value):
            continue
        spec = "#.3g" if name in ROUNDED_TO_THREE else "#.4g"  # the precision policy
        number = f"{{glue:text}}`executed/{chapter}.ipynb::{name}:{spec}` {unit}".rstrip()
        rows.append(
            f"| {label} | {number} | {{doc}}`ch. {int(chapter[:2])} <executed/{chapter}>` |"
        )
    setting = glued_markdown(Path(executed) / "02_linear_afc.ipynb", SETTING)
    return "\n".join(
        [
            "# This system's results",
            "",
            f"This book was built for the structure in `{Path(path).name}`. {setting}",
            "",
            "The paper's numbers refer to the paper's own system, so this book does not set them "
            "beside its own; the book built without a parameter file compares them. The main "
            "numbers for this system, each pasted from the chapter that computes it in this "
            "build:",
            "",
            "| quantity | this system | chapter |",
            "|---|---:|---|",
            *rows,
            "",
            "A number a chapter could not find for this system (one of the paper's methods "
            "without a solution, or the ball leaving the model's domain) is not in the table; "
            "the chapter says why.",
            "",
            *_planar_validity(executed),
        ]
    )


def _planar_validity(executed):
    """The results page's words on where the planar results hold (chapter 12), if it ran."""
    chapter = "12_spatial_motion"
    if "validity_text" not in glued_values_or_none(Path(executed) / f"{chapter}.ipynb"):
        return []
    return [
        "**Where the planar results hold.** The chapters from the nonlinear AFC on let the "
        "ball move only in the plane of the force. "
        f"{{glue:text}}`executed/{chapter}.ipynb::validity_text:s` "
        f"({{doc}}`ch. 12 <executed/{chapter}>`)",
        "",
    ]


def _mark_intro(source, path):
    """Say at the top of the copied introduction which structure the book was built for."""
    intro = Path(source) / "intro.md"
    title, _, rest = intro.read_text().partition("\n")
    note = (
        "\n\n```{note}\nThis site was built for the structure in "
        f"`{Path(path).name}` (`make book PARAMS=...`), not for the paper's system. "
        f"{glued_markdown(Path(source) / 'executed' / '02_linear_afc.ipynb', SETTING)}\n```\n"
    )
    paper_line = (
        "- {doc}`results`: every number the paper prints beside ours, in one table, with the\n"
        "  paper's claims, its errata and where each of its figures is redrawn."
    )
    if paper_line not in rest:
        raise ValueError(f"{intro}: the line on the results page is not there to replace")
    rest = rest.replace(paper_line, "- {doc}`results`: this system's main numbers in one table.")
    start, end = "<!-- key findings", "<!-- end of key findings -->"
    if start in rest and end in rest:  # the paper's findings; this system's: its results page
        before, _, after = rest.partition(start)
        rest = before + after.partition(end)[2]
    intro.write_text(title + note + rest)
