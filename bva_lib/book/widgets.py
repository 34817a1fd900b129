"""The parameter explorer: ipywidgets sliders over the system, live AFC and friction views.

:class:`Explorer` holds one slider per field of :class:`~bva_lib.Params`
(except ``g`` and the carrier's y-motion, which a dropdown chooses: fixed in y as in the
paper, moving in y like in x as an axisymmetric tower does, or the start system's own),
a reset-to-start button, a tune button (any method of :func:`bva_lib.tune`) and three
views:

* the linear AFC of the carrier with and without the absorber, redrawn on every
  change (a direct solve on a dense grid and the exact maxima: a few tens of
  milliseconds, most of it drawing);
* the nonlinear steady-state amplitude (:func:`bva_lib.frequency_response`, harmonic
  balance) beside the linear one, with the band where the planar motion is unstable out
  of its plane (the ball leaves its plane there) drawn over it when there is one;
* the friction coefficient mu(omega) needed for pure rolling in those steady states.

The sliders' ranges and the views' frequency windows follow the start system (its own
values, its classical tuning, its fixed points and peaks), so that any structure gets
usable sliders and framed views. On a slider move the two nonlinear views show the
periodic orbits by harmonic balance (a fraction of a second); the doubtful frequencies
(coexisting orbits, orbits near the model's limits) are settled by integrating from rest
only on **Compute nonlinear**, while that fits a budget (otherwise the status line says
so); while they compute, the ``status`` line of :class:`Explorer` says so, and it
tells the ball leaving the model's domain apart from a solver that failed. The figures
are PNG images in ``ipywidgets.Image`` widgets, so a notebook saved with its widget state
shows them without a kernel (the static book), and the same code runs in JupyterLab and
Voila.

Example
-------
>>> from bva_lib.book.widgets import Explorer
>>> explorer = Explorer()
>>> explorer.widget  # doctest: +SKIP
"""

import dataclasses
import io
import math
import time
from typing import NamedTuple

import ipywidgets as widgets
import matplotlib as mpl
import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ..design.nonlinear_peak import (
    doubtful_frequencies,
    frequency_grid,
    peak_widths,
    response_notes,
    settling_periods,
)
from ..linear.afc import linear_amplitude, linear_peaks
from ..linear.fixed_points import fixed_point_frequencies
from ..linear.optimal import METHOD_NAMES, METHODS, peak_amplitude, tune
from ..rolling.response import frequency_response, response_extreme
from ..spatial.plane_band import out_of_plane_band
from ..system import validation
from ..system.constants import G
from ..system.params import PAPER, Params, units
from .plots import BOOK_STYLE, COLORS

__all__ = ["Explorer", "Slider", "SLIDERS", "slider_range", "slider_unit"]


class Slider(NamedTuple):
    """How the explorer shows one field of :class:`~bva_lib.Params` (its unit is the field's).

    Attributes
    ----------
    label : str
        The symbol shown before the unit.
    fmt : str
        Number format of the readout.
    low_factor, high_factor : float
        The range's ends as factors of the start value.
    least_high : float
        The upper end when the start value is 0 (so that it still gets a range).
    digits : int
        Significant digits the readout shows of the start value at least (``fmt`` gives
        the least number of decimals).
    """

    label: str
    fmt: str
    low_factor: float
    high_factor: float
    least_high: float
    digits: int = 3


SLIDERS = {
    "nu": Slider("ν = m/M", ".3f", 0.0, 4.0, 0.2, 2),
    "omega0": Slider("ω₀", ".3f", 0.25, 2.5, 0.0, 3),
    "n_x": Slider("n_x", ".3f", 0.0, 4.0, 0.2, 2),
    "f0": Slider("F̄₀ = F₀/M", ".4f", 0.0, 3.0, 0.1 * G, 3),
    "rbar": Slider("R̄ = R − r", ".3f", 0.1, 3.0, 0.0, 3),
    "n_eta": Slider("n_η", ".3f", 0.0, 4.0, 1.0, 3),
}
"""One slider per field of :class:`~bva_lib.Params` except ``g``, ``omega0_y`` and ``n_y``."""

CARRIERS = {
    "fixed": "fixed in y (the paper's)",
    "axisymmetric": "moves in y as in x (a tower)",
    "own": "the start system's own y-motion",
}
"""The carrier's y-motion the explorer offers (``own`` only when the start system has one)."""

N_STEPS = 400  # slider steps over its range
NONLINEAR_RESULTS = ("nonlinear_peak", "mu_max", "nonlinear_valid", "nonlinear_notes", "off_plane")
LEAST_DAMPING_RATIO = 0.01  # the n_x slider reaches at least 4 n_x for this ratio
NONLINEAR_MAX_PERIODS = 400  # integrations from rest that settle doubtful orbits stop here
NONLINEAR_BUDGET = 1500  # estimated periods of those integrations per update, at most


def slider_unit(name):
    """The unit of the field ``name`` as the slider shows it (``m/s^2`` as ``m/s²``)."""
    return units()[name].replace("^2", "²")


def _description(name):
    """The slider's label with the field's unit."""
    label, unit = SLIDERS[name].label, slider_unit(name)
    return f"{label} ({unit})" if unit else label


def _classical(params):
    """Den Hartog's tuning of the equivalent TMD, (rbar, n_eta), or None without a ball."""
    try:
        tuned = tune(params, "den_hartog")
    except ValueError:
        return None
    return tuned.rbar, tuned.n_eta


def slider_range(name, start, params=None):
    """The (min, max, step) of the slider for ``name`` around the start value ``start``.

    The range runs from ``low_factor`` to ``high_factor`` times ``start`` (up to
    ``least_high`` when ``start`` is 0), so it follows the start system whatever its
    scale. Given the whole start system ``params``, the range also covers that system's
    own scales: ``n_x`` reaches 4 times the damping of a 1 % damping ratio, and ``rbar``
    and ``n_eta`` cover the classical (Den Hartog) tuning of the system, so that **Tune**
    lands inside the range. Fields that must stay positive (``omega0``, ``rbar``) have a
    positive lower end.
    """
    slider = SLIDERS[name]
    high = slider.high_factor * start if start > 0 else slider.least_high
    low = slider.low_factor * start
    if params is not None:
        classical = _classical(params) if name in ("rbar", "n_eta") else None
        if name == "n_x":
            high = max(high, slider.high_factor * LEAST_DAMPING_RATIO * params.omega0)
        elif name == "rbar" and classical:
            low, high = min(low, 0.5 * classical[0]), max(high, 1.5 * classical[0])
        elif name == "n_eta" and classical:
            high = max(high, 2.0 * classical[1])
    return low, high, (high - low) / N_STEPS


def readout_format(name, start):
    """The readout format of the slider for ``name``: enough decimals for ``start``.

    At least the decimals of the slider's ``fmt``, and as many as show ``digits``
    significant digits of ``start`` (``".3f"`` for the paper's rbar, ``".5f"`` for an
    n_x of 0.0006 1/s).
    """
    slider = SLIDERS[name]
    decimals = int(slider.fmt[1:-1])
    if start > 0:
        decimals = max(decimals, slider.digits - 1 - math.floor(math.log10(start)))
    return f".{decimals}f"


def _png(figure):
    # the fastest zlib level: the image is drawn for a screen, not stored
    buffer = io.BytesIO()
    FigureCanvasAgg(figure).print_png(buffer, pil_kwargs={"compress_level": 1})
    return buffer.getvalue()


class _View:
    """A figure kept from one slider move to the next: its lines get new data, and the
    artists that come and go (bands, markers) are removed before each redraw. Drawing a
    kept figure takes a third less time than building one."""

    def __init__(self, nrows, height):
        self.figure, self.axes = _figure(nrows, height)
        self.lines = {}
        self._passing = []

    def line(self, ax, key, x, y, *args, **style):
        """The line ``key`` on ``ax`` with data (x, y), drawn once and updated after."""
        if key not in self.lines:
            (self.lines[key],) = ax.plot(x, y, *args, **style)
        else:
            self.lines[key].set_data(x, y)
            self.lines[key].set_label(style.get("label"))
            self.lines[key].set_visible(True)
        return self.lines[key]

    def hide(self, key):
        """Leave the line ``key`` out of this drawing (and out of its legend)."""
        if key in self.lines:
            self.lines[key].set_visible(False)
            self.lines[key].set_label("_hidden")

    def passing(self, artist):
        """An artist for this drawing only."""
        self._passing.append(artist)
        return artist

    def start(self):
        """Remove the artists of the previous drawing."""
        for artist in self._passing:
            artist.remove()
        self._passing.clear()

    def rescale(self):
        """Limits from the data drawn now (before a caller sets its own)."""
        for ax in self.axes:
            ax.autoscale(enable=True)  # set_xlim and set_ylim of the last drawing turned it off
            ax.relim(visible_only=True)
            ax.autoscale_view()

    def png(self):
        return _png(self.figure)


def _message_png(text):
    """A small figure that only says ``text`` (in place of a view that failed)."""
    figure, (ax,) = _figure(1, 1.6)
    ax.axis("off")
    ax.text(0.5, 0.5, text, ha="center", va="center", color=COLORS["bare"], wrap=True)
    return _png(figure)


def _figure(nrows=1, height=3.6):
    # fixed margins (inches) instead of a layout engine, which redraws the figure to fit
    # it: a third of the time of a slider move
    with mpl.rc_context(BOOK_STYLE):
        figure = Figure(figsize=(7.0, height), dpi=96)
        axes = figure.subplots(nrows, 1, sharex=True, squeeze=False)[:, 0]
    space = 0.75 * nrows / (height - 0.9)  # between panels, in units of a panel's height
    figure.subplots_adjust(
        left=0.75 / 7.0,
        right=1 - 0.15 / 7.0,
        bottom=0.55 / height,
        top=1 - 0.35 / height,
        hspace=space,
    )
    return figure, axes


def _band(params, widen=(0.6, 1.45), spreads=None):
    """A frequency band around both resonances, rad/s.

    ``widen`` gives the ends as factors of the lower and the higher of omega0 and
    omega_abs. With ``spreads`` the band is then fitted to the system's resonances: it
    is narrowed to at most ``spreads`` spreads of the fixed points (omega2 - omega1)
    beyond the fixed points and the linear peaks, and widened to at least a quarter of
    a spread beyond them, so that close resonances (a light ball) fill the view and far
    ones (a detuned ball) stay in it.
    """
    low = min(params.omega0, params.omega_abs) * widen[0]
    high = max(params.omega0, params.omega_abs) * widen[1]
    if spreads is None:
        return low, high
    omega1, omega2 = fixed_point_frequencies(params)
    points = [omega1, omega2]
    for system in (params, dataclasses.replace(params, nu=0.0)):
        try:
            points += [peak.omega for peak in linear_peaks(system)]
        except ValueError:  # an undamped mode
            pass
    spread = omega2 - omega1 if omega2 > omega1 else 0.1 * params.omega0
    low = min(max(low, min(points) - spreads * spread), min(points) - 0.25 * spread)
    high = max(min(high, max(points) + spreads * spread), max(points) + 0.25 * spread)
    return max(low, 0.5 * min(points)), high


def _linear_grid(params, band, n):
    """``n`` frequencies over ``band``, and more around each linear peak, so each is drawn."""
    extra = []
    for system in (params, dataclasses.replace(params, nu=0.0)):
        for omega, width in peak_widths(system):
            extra.append(omega + width * np.linspace(-2.0, 2.0, 41))
    grid = np.concatenate([np.linspace(*band, n), *extra])
    return np.unique(grid[(grid >= band[0]) & (grid <= band[1])])


def _number(value, unit):
    """A value for the table of numbers; inf is an undamped resonance, nan no value.

    Four significant figures, the book's precision for the model's quantities (trailing
    zeros kept: 1.030, 0.1800), in fixed notation; zero is written 0.
    """
    if math.isinf(value):
        return "unbounded (an undamped mode)"
    if math.isnan(value):
        return "none"
    if value == 0:
        return f"0 {unit}".strip()
    decimals = max(0, 3 - math.floor(math.log10(abs(float(f"{value:.4g}")))))
    return f"{value:.{decimals}f} {unit}".strip()


def _largest_peak(params):
    """(omega, amplitude) of the largest linear maximum; amplitude inf for an undamped mode.

    The amplitude is :func:`~bva_lib.linear.optimal.peak_amplitude` (what the tuning
    minimises), its frequency that of the same maximum among
    :func:`~bva_lib.linear.afc.linear_peaks`. With no force (f0 = 0) every amplitude
    is zero: (omega0, 0.0).
    """
    if params.f0 == 0:
        return params.omega0, 0.0
    try:
        amplitude = peak_amplitude(params)
    except ValueError:  # an undamped mode: the AFC is unbounded
        return math.nan, math.inf
    omega = next(peak.omega for peak in linear_peaks(params) if peak.amplitude == amplitude)
    return omega, amplitude


class Explorer:
    """Sliders over a system and its linear AFC, nonlinear response and mu(omega).

    Parameters
    ----------
    params : Params
        The start (and reset) values; default the paper's system.
    n_linear : int
        Frequencies of the linear AFC grid.
    n_nonlinear : int
        Frequencies of the nonlinear views.
    auto_nonlinear : bool
        Recompute the nonlinear views after every change (else on the button).

    Attributes
    ----------
    sliders : dict of str to ipywidgets.FloatSlider
        One per field: ``nu``, ``omega0``, ``n_x``, ``f0``, ``rbar``, ``n_eta``.
    results : dict
        The numbers shown, updated with the views: ``peak``, ``peak_omega``,
        ``bare_peak``, ``reduction`` (linear, m, rad/s, -), ``omega_abs`` (rad/s), and after
        the nonlinear views ``nonlinear_peak`` (m), ``mu_max`` (-), ``nonlinear_valid``
        (bool: the whole band stays in the model's domain).
    timings : dict
        Seconds taken by the last ``linear`` and ``nonlinear`` update.
    widget : ipywidgets.Box
        The whole explorer, for display.
    """

    def __init__(self, params=PAPER, *, n_linear=600, n_nonlinear=49, auto_nonlinear=True):
        if not isinstance(params, Params):
            raise TypeError(f"params must be a bva_lib.Params, got {type(params).__name__}")
        self.n_linear = validation.count("n_linear", n_linear, minimum=10)
        self.n_nonlinear = validation.count("n_nonlinear", n_nonlinear, minimum=5)
        self.start = params
        self.results, self.timings = {}, {}
        self._holding = False
        self._linear_view, self._nonlinear_view = _View(1, 3.6), _View(2, 5.2)
        self.sliders = {}
        for name in SLIDERS:
            low, high, step = slider_range(name, getattr(params, name), params)
            self.sliders[name] = widgets.FloatSlider(
                value=getattr(params, name),
                min=low,
                max=high,
                step=step,
                description=_description(name),
                readout_format=readout_format(name, getattr(params, name)),
                continuous_update=False,
                style={"description_width": "9em"},
                layout=widgets.Layout(width="32em"),
            )
            self.sliders[name].observe(self._changed, names="value")
        choices = ["fixed", "axisymmetric"] + (["own"] if params.omega0_y is not None else [])
        self.carrier = widgets.Dropdown(
            options=[(CARRIERS[key], key) for key in choices],
            value="own" if params.omega0_y is not None else "fixed",
            description="carrier",
            style={"description_width": "9em"},
            layout=widgets.Layout(width="32em"),
        )
        self.carrier.observe(self._carrier_changed, names="value")
        self.reset_button = widgets.Button(
            description="Reset", icon="undo", tooltip="back to the start values"
        )
        self.method = widgets.Dropdown(
            options=[(METHOD_NAMES[method], method) for method in METHODS],
            value="graphical",
            description="method",
            layout=widgets.Layout(width="16em"),
        )
        self.tune_button = widgets.Button(
            description="Tune", icon="sliders", tooltip="set rbar and n_eta by the chosen method"
        )
        self.auto_nonlinear = widgets.Checkbox(
            value=auto_nonlinear,
            indent=False,
            description="update nonlinear views on every change",
        )
        self.compute_button = widgets.Button(
            description="Compute nonlinear", icon="refresh", layout=widgets.Layout(width="auto")
        )
        self.reset_button.on_click(self.reset)
        self.tune_button.on_click(self.tune)
        self.compute_button.on_click(lambda _: self.update_nonlinear(settle=True))
        self.auto_nonlinear.observe(self._auto_changed, names="value")
        self.status = widgets.HTML()
        self.summary = widgets.HTML()
        self.linear_image = widgets.Image(format="png", layout=widgets.Layout(max_width="100%"))
        self.nonlinear_image = widgets.Image(format="png", layout=widgets.Layout(max_width="100%"))
        controls = widgets.VBox(
            [
                *self.sliders.values(),
                self.carrier,
                widgets.HBox([self.reset_button, self.method, self.tune_button]),
                widgets.HBox([self.compute_button, self.auto_nonlinear]),
                self.status,
                self.summary,
            ]
        )
        views = widgets.VBox([self.linear_image, self.nonlinear_image])
        self.widget = widgets.HBox([controls, views], layout=widgets.Layout(flex_flow="row wrap"))
        self.update()

    def _ipython_display_(self):
        from IPython.display import display

        display(self.widget)

    @property
    def params(self):
        """The system the sliders describe now (the other fields from the start values)."""
        values = {name: slider.value for name, slider in self.sliders.items()}
        if self.carrier.value == "fixed":
            values.update(omega0_y=None, n_y=0.0)
        elif self.carrier.value == "axisymmetric":
            values.update(omega0_y=values["omega0"], n_y=values["n_x"])
        return dataclasses.replace(self.start, **values)

    def set_params(self, **values):
        """Move several sliders at once, then update the views once.

        Raises
        ------
        ValueError
            For an unknown field or a value outside that slider's range.
        """
        unit, checked = units(), {}
        for name, value in values.items():
            if name not in self.sliders:
                raise ValueError(f"unknown parameter {name!r}; sliders: {', '.join(self.sliders)}")
            slider = self.sliders[name]
            checked[name] = validation.real(
                name, value, low=slider.min, high=slider.max, unit=unit[name]
            )
        self._holding = True
        try:
            for name, value in checked.items():
                self.sliders[name].value = value
        finally:
            self._holding = False
        self.update()

    def reset(self, _button=None):
        """Every slider back to the start values (the paper's by default)."""
        self.set_params(**{name: getattr(self.start, name) for name in self.sliders})

    def tune(self, _button=None):
        """Set ``rbar`` and ``n_eta`` by the method chosen in the dropdown."""
        try:
            result = tune(self.params, self.method.value)
            rbar = min(max(result.rbar, self.sliders["rbar"].min), self.sliders["rbar"].max)
            n_eta = min(max(result.n_eta, self.sliders["n_eta"].min), self.sliders["n_eta"].max)
        except ValueError as error:
            self._say(f"cannot tune: {error}", error=True)
            return
        self.set_params(rbar=rbar, n_eta=n_eta)
        if (rbar, n_eta) != (result.rbar, result.n_eta):
            self._say(
                f"the {METHOD_NAMES[result.method]} optimum lies outside the slider range",
                error=True,
            )

    def _changed(self, _change):
        if not self._holding:
            self.update()

    def _carrier_changed(self, _change):
        # only the stability out of the plane depends on the carrier's y-motion
        self._refresh_nonlinear()

    def update(self):
        """Redraw the linear view, then the nonlinear ones if they update automatically."""
        self.update_linear()
        self._refresh_nonlinear()

    def _refresh_nonlinear(self):
        if self.auto_nonlinear.value:
            self.update_nonlinear()
        else:
            self._forget_nonlinear()
            self._say("nonlinear views out of date: press “Compute nonlinear”")
            self._show_summary()

    def _forget_nonlinear(self):
        for key in NONLINEAR_RESULTS:
            self.results.pop(key, None)

    def _auto_changed(self, change):
        if change["new"]:
            self.update_nonlinear()

    def _say(self, text, error=False):
        color = COLORS["bare"] if error else "inherit"
        self.status.value = f'<span style="color:{color}">{text}</span>'

    def update_linear(self):
        """Linear AFC with and without the absorber, and its numbers (a few tens of ms)."""
        started = time.perf_counter()
        params = self.params
        bare = dataclasses.replace(params, nu=0.0)
        omega = _linear_grid(params, _band(params, spreads=3.0), self.n_linear)
        top_omega, top = _largest_peak(params)
        _, bare_top = _largest_peak(bare)
        self.results.update(
            peak=top,
            peak_omega=top_omega,
            bare_peak=bare_top,
            reduction=bare_top / top if top > 0 else math.nan,
            omega_abs=params.omega_abs,
        )
        view = self._linear_view
        view.start()
        (ax,) = view.axes
        view.line(
            ax,
            "absorber",
            omega,
            linear_amplitude(params, omega),
            color=COLORS["absorber"],
            label="with absorber",
        )
        view.line(
            ax,
            "bare",
            omega,
            linear_amplitude(bare, omega),
            color=COLORS["bare"],
            linestyle="--",
            label="without absorber (ν = 0)",
        )
        if math.isfinite(top) and top > 0:
            view.line(
                ax,
                "top",
                [top_omega],
                [top],
                "o",
                color=COLORS["absorber"],
                label=f"largest maximum {top:.4g} m",
            )
        else:
            view.hide("top")
        shown = top if math.isfinite(top) else np.max(linear_amplitude(params, omega))
        view.rescale()
        ax.set_ylim(0, 1.25 * max(shown, min(bare_top, 4 * shown)) or 1.0)
        ax.set_xlabel("forcing frequency ω (rad/s)")
        ax.set_ylabel("carrier amplitude A (m)")
        ax.set_title("Linear AFC (the paper's Figs. 4 and 5)")
        ax.legend(loc="upper right", fontsize=9)
        self.linear_image.value = view.png()
        self.timings["linear"] = time.perf_counter() - started
        self._show_summary()

    def update_nonlinear(self, settle=False):
        """Nonlinear steady-state amplitude and mu(omega) over the band.

        On a slider move (``settle`` False) only the periodic orbits are computed (harmonic
        balance), the larger stable one where several coexist, so the views answer at
        once; the doubtful frequencies are named. **Compute nonlinear** (``settle`` True)
        also settles them by integrating from rest, within ``NONLINEAR_BUDGET`` periods.
        """
        self._say("⏳ computing the nonlinear response…")
        self.compute_button.disabled = True
        started = time.perf_counter()
        try:
            params = self.params
            band = _band(params, (0.8, 1.25), spreads=1.5)
            # at least n_nonlinear frequencies, three across the narrowest linear peak
            omega = frequency_grid(
                params, band, self.n_nonlinear, per_width=3, max_points=4 * self.n_nonlinear
            )
            # the orbits first; the doubtful ones settled from rest if that fits the budget
            response = frequency_response(params, omega, check_from_rest=False)
            doubtful = doubtful_frequencies(response)
            periods = np.minimum(settling_periods(params, omega[doubtful]), NONLINEAR_MAX_PERIODS)
            settled = not doubtful.any() or (settle and periods.sum() <= NONLINEAR_BUDGET)
            if doubtful.any() and settled:
                response = frequency_response(params, omega, max_periods=NONLINEAR_MAX_PERIODS)
        except (ValueError, ArithmeticError, RuntimeError) as error:
            self._forget_nonlinear()
            self.nonlinear_image.value = _message_png(f"nonlinear response failed:\n{error}")
            self._say(f"nonlinear response failed: {error}", error=True)
            self._show_summary()
            return
        finally:
            self.compute_button.disabled = False
        valid = response.valid
        x_amp = np.where(valid, response.x_amplitude, np.nan)
        mu = np.where(valid, response.mu_max, np.nan)
        plane = out_of_plane_band(params, response)  # edges refined, as in every chapter
        notes = response_notes(response)
        if not settled:
            why = (
                "too slow to integrate here"
                if settle
                else "press “Compute nonlinear” to integrate them"
            )
            notes.append(
                f"{doubtful.sum()} doubtful frequencies were not settled from rest ({why}): "
                "the periodic orbits are shown, the larger stable one where several coexist"
            )
        self.results.update(
            # refined between the frequencies, as in every chapter (bva_lib.response_extreme)
            nonlinear_peak=response_extreme(params, response).value,
            mu_max=response_extreme(params, response, "mu_max").value,
            nonlinear_valid=bool(valid.all()),
            nonlinear_notes=notes,
            off_plane=plane.text,
        )
        view = self._nonlinear_view
        view.start()
        ax_x, ax_mu = view.axes
        dense = _linear_grid(params, (omega[0], omega[-1]), self.n_linear)
        view.line(
            ax_x,
            "linear",
            dense,
            linear_amplitude(params, dense),
            color=COLORS["absorber"],
            linestyle=":",
            label="linear",
        )
        view.line(
            ax_x,
            "x",
            omega,
            x_amp,
            "o-",
            markersize=3,
            color=COLORS["nonlinear"],
            label="nonlinear steady state",
        )
        view.line(
            ax_mu,
            "mu",
            omega,
            mu,
            "o-",
            markersize=3,
            color=COLORS["omega2"],
            label="needed for pure rolling",
        )
        for k, (low, high) in enumerate(plane.intervals):
            label = None if k else "ball unstable out of its plane"
            for ax in (ax_x, ax_mu):
                view.passing(
                    ax.axvspan(low, high, color=COLORS["bare"], alpha=0.15, lw=0, label=label)
                )
        missing = (
            (response.left_domain, "x", COLORS["bare"], "leaves the model's domain"),
            (response.solver_failed, "+", "grey", "no periodic solution found"),
        )
        for where, marker, color, label in missing:
            if where.any():
                for ax in (ax_x, ax_mu):
                    view.passing(
                        ax.plot(
                            omega[where], np.zeros(where.sum()), marker, color=color, label=label
                        )[0]
                    )
        view.rescale()
        ax_x.set_xlim(omega[0], omega[-1])
        ax_x.set_ylabel("carrier amplitude (m)")
        ax_x.set_title(f"Nonlinear response at F̄₀ = {params.f0:.4g} m/s² (Figs. 4 and 7)")
        ax_mu.set_ylabel("friction coefficient μ (-)")
        ax_mu.set_xlabel("forcing frequency ω (rad/s)")
        for ax in (ax_x, ax_mu):
            ax.set_ylim(bottom=0)
            ax.legend(loc="best", fontsize=9)  # off the curves, wherever the peak lies
        self.nonlinear_image.value = view.png()
        self.timings["nonlinear"] = time.perf_counter() - started
        if not notes:
            self._say(f"nonlinear views computed in {self.timings['nonlinear']:.2f} s")
        else:
            text = "; ".join(notes)
            self._say(f"{text[0].upper()}{text[1:]}.", error=not valid.all())
        self._show_summary()

    def summary_rows(self):
        """The numbers shown, as (quantity, value with its unit) rows of text.

        A value that does not exist is said in words (an undamped mode; no frequency
        inside the model's domain), never shown as inf or nan; a nonlinear value taken
        over part of the band only says so.
        """
        r = self.results
        peak = _number(r["peak"], "m")
        if math.isfinite(r["peak"]) and r["peak"] > 0:
            peak += f" at {_number(r['peak_omega'], 'rad/s')}"
        rows = [
            ("largest linear amplitude", peak),
            ("without absorber", _number(r["bare_peak"], "m")),
            ("reduction (linear)", _number(r["reduction"], "")),
            ("ball frequency √(g/(1.4 R̄))", _number(r["omega_abs"], "rad/s")),
        ]
        if "nonlinear_peak" in r:
            names = ("largest nonlinear amplitude", "largest μ needed")
            if math.isnan(r["nonlinear_peak"]):
                rows += [
                    (name, "none: no frequency solved inside the model's domain") for name in names
                ]
            else:
                part = "" if r["nonlinear_valid"] else " (where solved inside the domain)"
                values = (_number(r["nonlinear_peak"], "m"), _number(r["mu_max"], ""))
                rows += [(name, value + part) for name, value in zip(names, values, strict=True)]
            if "off_plane" in r and not math.isnan(r["nonlinear_peak"]):
                leaves = r["off_plane"]
                rows.append(
                    (
                        "ball out of its plane",
                        f"unstable at {leaves} rad/s"
                        if leaves
                        else "never: the planar motion is stable",
                    )
                )
        return rows

    def _show_summary(self):
        rows = self.summary_rows()
        body = "".join(f"<tr><td>{name}</td><td><b>{value}</b></td></tr>" for name, value in rows)
        self.summary.value = f'<table class="bva-explorer-numbers">{body}</table>'
