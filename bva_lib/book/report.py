"""A design basis as a printable HTML page: its tables and a figure, with no outside file.

:func:`design_basis_html` turns a :class:`~bva_lib.design.design_basis.DesignBasis` into
one self-contained page (the figure embedded as a PNG), which ``bva design --tower FILE
--html PAGE`` writes and a browser prints.
"""

import base64
import html
import io
import math

__all__ = [
    "SETTING_KEYS",
    "design_number",
    "unit_text",
    "design_basis_html",
    "damping_figure",
    "checks_table",
    "cases_table",
    "alternatives_table",
    "quantities_table",
]

_STYLE = """
body { font-family: sans-serif; max-width: 60em; margin: 2em auto; color: #111; }
h1 { font-size: 1.6em; } h2 { font-size: 1.2em; margin-top: 1.6em; }
table { border-collapse: collapse; margin: 0.6em 0; width: 100%; }
th, td { border: 1px solid #999; padding: 0.25em 0.5em; text-align: left; font-size: 0.9em; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
.pass { color: #0b6e2f; font-weight: bold; } .fail { color: #b00020; font-weight: bold; }
.sign { margin-top: 3em; } .sign td { height: 3em; }
@media print { body { margin: 0; } h2 { break-after: avoid; } table { break-inside: avoid; } }
"""


def design_number(value):
    """A load or design quantity as the design basis writes it: 3 significant figures (the
    book's precision policy; the loads are known no better), trailing zeros kept, whole
    numbers from 1,000 on, and thousands separated from 10,000 on (1.53e6 kg as
    ``1,530,000``); NaN as ``–``.

    Examples
    --------
    >>> design_number(0.35323), design_number(0.5), design_number(1530000.0)
    ('0.353', '0.500', '1,530,000')
    >>> design_number(9876.5), design_number(999.7)
    ('9880', '1000')
    """
    if not math.isfinite(value):
        return "–"
    rounded = float(f"{value:.3g}")
    if abs(rounded) >= 1e4:
        return f"{rounded:,.0f}"
    if abs(rounded) >= 1e3:
        return f"{rounded:.0f}"
    return f"{value:#.3g}".rstrip(".")


SETTING_KEYS = ("rbar_m", "n_eta_per_s")
"""The keys of the absorber's setting among its figures, quantities of the model that are
written with 4 significant figures where the hardware has 3 (the precision policy)."""


def unit_text(unit):
    """A unit as a reader reads it: ``m/s^2`` as m/s², ``m2`` and ``m^2`` as m²."""
    return unit.replace("^2", "²").replace("m2", "m²")


def _number(value):
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int | float):
        return design_number(value)
    return html.escape(str(value))


_SUFFIXES = (
    ("_n_s_per_m", "N s/m"),
    ("_per_m_kg", "kg/m"),
    ("_kg_per_m", "kg/m"),
    ("_per_s", "1/s"),
    ("_m_s", "m/s"),
    ("_m2", "m²"),
    ("_hz", "Hz"),
    ("_kg", "kg"),
    ("_m", "m"),
)


def _split_key(key):
    """A key with its unit in its name (``ball_mass_kg``) as its words and its unit."""
    for suffix, unit in _SUFFIXES:
        if key.endswith(suffix):
            return key[: -len(suffix)].replace("_", " "), unit
    return key.replace("_", " "), ""


def _table(headers, rows, numeric=()):
    head = "".join(f"<th>{html.escape(h)}</th>" for h in headers)
    body = []
    for row in rows:
        cells = []
        for k, cell in enumerate(row):
            css = ' class="num"' if k in numeric else ""
            cells.append(f"<td{css}>{cell}</td>")
        body.append(f"<tr>{''.join(cells)}</tr>")
    return f"<table><thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table>"


def _verdict(passed):
    return '<span class="pass">PASS</span>' if passed else '<span class="fail">FAIL</span>'


def damping_figure(basis):
    """The absorber's equivalent damping ratio against the carrier's amplitude (a PNG's bytes).

    The curve of the nonlinear model (:func:`bva_lib.design.added_damping.damping_curve`),
    the structure's own damping ratio, and the vortex-shedding amplitudes of EN 1991-1-4
    Annex E with the absorber.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    curve = basis.damping
    zeta_s = basis.tower["damping_ratio"]
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    if curve is not None and curve.amplitude.size:
        ax.semilogx(
            curve.amplitude,
            100 * curve.damping_ratio,
            color="#1f4e79",
            label="with the ball (nonlinear model)",
        )
    ax.axhline(100 * zeta_s, color="#7f7f7f", ls="--", label="the tower alone")
    vortex = next((c for c in basis.load_cases if c.name.startswith("vortex")), None)
    if vortex is not None:
        for key, marker in (("amplitude_method_1", "o"), ("amplitude_method_2", "s")):
            y = vortex.value(key)
            if math.isfinite(y) and curve is not None and y <= curve.largest:
                ax.plot(
                    [y],
                    [100 * curve.at(y)],
                    marker,
                    color="#c55a11",
                    ls="none",
                    label=f"vortex shedding, {key[-8:].replace('_', ' ')}",
                )
    ax.set_xlabel("carrier amplitude at the top (m)")
    ax.set_ylabel("equivalent damping ratio (%)")
    ax.legend(fontsize=8, loc="best")
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=120)
    plt.close(fig)
    return buffer.getvalue()


def design_basis_html(basis, source_text=None):
    """The design basis as one printable HTML page (a string).

    Parameters
    ----------
    basis : DesignBasis
    source_text : str, optional
        The tower file's text, printed at the end (the input the page was made from).

    Returns
    -------
    str
    """
    import datetime
    from importlib import metadata

    try:
        version = metadata.version("bva_lib")
    except metadata.PackageNotFoundError:
        version = "unknown"
    made = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC")
    parts = [f"<h1>Design basis: {html.escape(basis.name)}</h1>"]
    parts.append(
        f"<p>From the tower file <code>{html.escape(str(basis.source))}</code> by bva_lib "
        f"{html.escape(version)}, {made}.</p>"
    )
    verdict = "every check passes" if basis.passed else "a check fails"
    parts.append(
        f"<p>{_verdict(basis.passed)} {verdict}; the ball absorber is tuned by the "
        f"{html.escape(basis.absorber['tuning'])} method for the tower's first "
        "mode.</p>"
    )
    parts.append("<h2>The tower and the site</h2>")
    rows = [
        (html.escape(_split_key(k)[0]), _number(v), html.escape(_split_key(k)[1]))
        for k, v in (basis.tower | basis.site).items()
    ]
    parts.append(_table(["quantity", "value", "unit"], rows, numeric=(1,)))
    parts.append("<h2>The absorber</h2>")
    rows = [
        (
            html.escape(_split_key(k)[0]),
            f"{v:#.4g}" if k in SETTING_KEYS else _number(v),
            html.escape(_split_key(k)[1]),
        )
        for k, v in basis.absorber.items()
        if k != "message"
    ]
    parts.append(_table(["quantity", "value", "unit"], rows, numeric=(1,)))
    parts.append(f"<p>{html.escape(basis.absorber['message'])}</p>")
    parts.append("<h2>Checks</h2>")
    rows = [
        (
            html.escape(c.name),
            _number(c.value),
            html.escape(c.sense),
            f"{c.limit:.3g}",
            html.escape(unit_text(c.unit)),
            _verdict(c.passed),
            html.escape(c.load_case),
            html.escape(c.basis),
        )
        for c in basis.checks
    ]
    headers = ["check", "value", "", "limit", "unit", "", "governing case", "basis"]
    parts.append(_table(headers, rows, numeric=(1, 3)))
    parts.append("<h2>Load cases</h2>")
    for case in basis.load_cases:
        parts.append(
            f"<h3>{html.escape(case.name)}</h3><p>{html.escape(case.description)}; "
            f"model: {html.escape(case.model)}. {html.escape(case.message)}</p>"
        )
        rows = [(html.escape(k), _number(v), html.escape(u)) for k, (v, u) in case.values.items()]
        parts.append(_table(["figure", "value", "unit"], rows, numeric=(1,)))
    if basis.robustness:
        parts.append("<h2>Robustness over the tower's uncertainty</h2>")
        rows = [
            (
                html.escape(c.name),
                _number(c.value),
                f"{c.limit:.3g}",
                html.escape(unit_text(c.unit)),
                _verdict(c.passed),
                html.escape(c.load_case),
            )
            for c in basis.robustness
        ]
        parts.append(
            _table(["check", "worst value", "limit", "unit", "", "where"], rows, numeric=(1, 2))
        )
    parts.append("<h2>The alternatives on the same tower and loads</h2>")
    rows = [
        (
            html.escape(a.name),
            _number(a.moving_mass_kg),
            _number(a.stroke_m),
            _number(100 * a.added_damping_ratio),
            _number(a.acceleration_peak_m_s2),
            _number(100 * a.reduction),
            html.escape(a.space),
            html.escape(a.hardware),
        )
        for a in basis.alternatives
    ]
    headers = [
        "absorber",
        "moving mass (kg)",
        "stroke (m)",
        "added damping (%)",
        "peak acceleration (m/s²)",
        "reduction (%)",
        "space",
        "hardware",
    ]
    parts.append(_table(headers, rows, numeric=(1, 2, 3, 4, 5)))
    png = base64.b64encode(damping_figure(basis)).decode("ascii")
    parts.append("<h2>The damping the absorber adds</h2>")
    parts.append(
        f'<img alt="equivalent damping ratio against the amplitude" '
        f'src="data:image/png;base64,{png}" style="max-width:100%">'
    )
    if source_text is not None:
        parts.append("<h2>The tower file</h2>")
        parts.append(f"<pre>{html.escape(source_text)}</pre>")
    parts.append(
        '<table class="sign"><tr><th>designed by</th><th>checked by</th>'
        "<th>date</th></tr><tr><td></td><td></td><td></td></tr></table>"
    )
    body = "\n".join(parts)
    title = html.escape(f"Design basis: {basis.name}")
    return (
        f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8"><title>{title}'
        f"</title><style>{_STYLE}</style></head><body>\n{body}\n</body></html>\n"
    )


# ---------------------------------------------------------------------------- the book's tables


def _shown(value):
    """A table's cell: text as it is, a number by :func:`design_number`."""
    if isinstance(value, str) or isinstance(value, bool):
        return str(value)
    return design_number(value)


def checks_table(checks):
    """The checks of a design basis as a table (check, value, limit, unit, verdict, case)."""
    from .tables import markdown_table

    rows = [
        (
            c.name,
            _shown(c.value),
            f"{'≤' if c.sense == '<=' else '≥'} {c.limit:.3g}",
            unit_text(c.unit),
            "**pass**" if c.passed else "**FAIL**",
            c.load_case,
        )
        for c in checks
    ]
    return markdown_table(
        rows, ["check", "value", "limit", "unit", "", "governing case"], align="lrrlll"
    )


def cases_table(cases):
    """The load cases: name (with its model), whether the ball stays in the model's domain,
    and the figures that size the hardware."""
    from .tables import markdown_table

    def figure(case, key, scale=1.0):
        return _shown(case.values.get(key, (math.nan, ""))[0] * scale)

    rows = [
        (
            f"{c.name} ({c.model})",
            "yes" if c.in_domain else "**no**",
            figure(c, "acceleration_peak"),
            figure(c, "stroke"),
            figure(c, "ball_angle_max", 180 / math.pi),
            figure(c, "friction_needed"),
            figure(c, "normal_max"),
        )
        for c in cases
    ]
    headers = [
        "load case (model)",
        "ball in its domain",
        "peak accel. (m/s²)",
        "stroke (m)",
        "swing (°)",
        "friction needed",
        "reaction (m g)",
    ]
    return markdown_table(rows, headers, align="llrrrrr")


def alternatives_table(alternatives):
    """The ball beside the pendulum and the spring TMD."""
    from .tables import markdown_table

    rows = [
        (
            a.name,
            _shown(a.moving_mass_kg / 1000),
            _shown(a.stroke_m),
            _shown(100 * a.added_damping_ratio),
            _shown(a.acceleration_peak_m_s2),
            _shown(100 * a.reduction),
            a.space,
        )
        for a in alternatives
    ]
    headers = [
        "absorber",
        "moving mass (t)",
        "stroke at the ultimate wind (m)",
        "added damping (%)",
        "peak acceleration (m/s²)",
        "reduction (%)",
        "room",
    ]
    return markdown_table(rows, headers, align="lrrrrrl")


def quantities_table(values, labels):
    """Named quantities of a mapping ``values`` (name -> (value, unit) or value) under
    ``labels`` (name -> words), as a two-column table with units."""
    from .tables import markdown_table

    rows = []
    for key, words in labels.items():
        entry = values[key]
        value, unit = entry if isinstance(entry, tuple) else (entry, "")
        rows.append((words, _shown(value), unit_text(unit)))
    return markdown_table(rows, ["quantity", "value", "unit"], align="lrl")
