"""A design basis for a tower's ball absorber: every load case, checks with pass or fail.

From a tower file (:mod:`bva_lib.studies.tower_file`), :func:`design_tower`:

1. makes the carrier from the tower's first mode (modal mass, effective drag areas and
   the gusts' joint acceptance, :mod:`bva_lib.studies.tower`) and the site's wind by
   EN 1991-1-4 (the terrain's log law, section 4.3.2, fitted by the book's power law over
   the tower's height; the return period's factor, eq. (4.2); the turbulence of
   section 4.4, ``sigma_u = k_r v_b``, as Davenport's spectrum's variance);
2. tunes the absorber for that mode (:func:`bva_lib.structure_from`, minimax unless the
   file names another method);
3. runs the load cases on the model that holds for each: the serviceability and the
   ultimate wind by Monte Carlo of the nonlinear model (the linear spectral result
   beside it, with Rice's peak factor), the design earthquake's record on the nonlinear
   model, and across-wind vortex shedding by EN 1991-1-4 Annex E with the damping the
   absorber adds at the amplitude the tower moves with (:mod:`bva_lib.studies.vortex`,
   :mod:`bva_lib.studies.added_damping`);
4. sizes the hardware from the case that governs each figure (the stroke and end stops,
   the friction the lining must give, the contact stress, the cavity's room), and checks
   each against its limit;
5. repeats the checks over the tower's uncertainty (frequency +-10 %, damping halved and
   doubled) on the linear spectral model and the vortex case, with the absorber fixed;
6. sets the ball beside a pendulum and a spring tuned mass damper on the bare tower with
   the effective mass ratio, frequency ratio and damping of the ball's equivalent damper
   (:func:`bva_lib.studies.optimal.equivalent_tmd`).

The contact stress is checked against the onset of yield below the surface of Hertz's
contact, p0 = 1.6 Y for a sphere (Johnson 1985, section 6.2, von Mises), Y the lining's
yield strength: EN 1337-4 and -6 give design values for the line contact of rollers and
rockers, not for a ball in a spherical seat, and ISO 76's 4200 MPa holds for hardened
bearing steel only. Rolling-contact fatigue is checked by keeping the contact elastic at
every cycle of the serviceability wind (p0 below first yield, so no plastic strain
accumulates, the idea of ISO 281's fatigue load limit of bearings), whose cycle count
over the design life is reported. The friction rolling needs is checked against the
lining's handbook coefficient over a margin of 1.5.
"""

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import quad

from ..system import validation
from ..system.params import RANGES, G
from .added_damping import damping_curve, equivalent_damping, linear_damping
from .design import DENSITIES, ELASTIC, ball_radius, hertz_contact
from .earthquake import recorded_motion
from .loads import (
    peak_factor,
    upcrossing_rate,
    wind_force_spectrum,
    wind_variances,
)
from .materials import FRICTION_PAIRS
from .monte_carlo import monte_carlo, warm_up_time
from .nonlinear_tuning import nonlinear_peak
from .optimal import equivalent_tmd
from .records import response_to
from .steady import steady_state
from .structure import structure_from
from .tower import Tower, tower_mode, tower_wind
from .tower_file import read_tower
from .vortex import STROUHAL, critical_speed, reynolds_number, scruton_number, vortex_amplitude

__all__ = [
    "YIELD_STRENGTH",
    "Check",
    "CaseResult",
    "Alternative",
    "DesignBasis",
    "site_wind",
    "vortex_amplitude_of",
    "probability_factor",
    "design_tower",
    "design_tower_file",
]

YIELD_STRENGTH = {"steel": 355e6, "cast iron": 250e6, "concrete": 30e6, "lead": 5e6}
"""The yield (or, for concrete, the compressive) strength of the ball's and seat's
material, Pa: structural steel S355 (EN 10025-2), ductile iron EN-GJS-400 (its 0.2 % proof
stress), C30/37 concrete, lead."""

Z_MIN = {"0": 1.0, "I": 1.0, "II": 2.0, "III": 5.0, "IV": 10.0}
"""EN 1991-1-4, Table 4.1: the height below which the log law is held constant, m."""

RTOL = 1e-8
"""The spectral integrals' relative tolerance: far below the uncertainty of any load."""

FRICTION_MARGIN = 1.5
"""The margin kept below a lining's handbook friction coefficient, which varies with its
finish, moisture and wear (bva_lib.studies.materials)."""

SOURCES = {"serway_beichner_2000": "Serway and Beichner (2000)", "aci_318_19": "ACI 318-19"}
"""The friction pairs' sources as a design basis cites them."""

DURATION = 600.0
"""The averaging time of the wind's mean and of its peaks, s (EN 1991-1-4, 10 minutes)."""


@dataclass(frozen=True)
class Check:
    """One check of the design basis.

    Attributes
    ----------
    name : str
    value, limit : float
    unit : str
    passed : bool
    load_case : str
        The case the value comes from (the governing one).
    sense : str
        ``"<="`` (the value must not exceed the limit) or ``">="``.
    basis : str
        Where the limit comes from.
    """

    name: str
    value: float
    limit: float
    unit: str
    passed: bool
    load_case: str
    sense: str = "<="
    basis: str = ""

    @property
    def margin(self):
        """How far the value stays inside its limit, as a fraction of the limit (negative
        when the check fails; NaN for a value that is not determined)."""
        room = self.limit - self.value if self.sense == "<=" else self.value - self.limit
        return room / self.limit if self.limit else math.nan


def _check(name, value, limit, unit, case, sense="<=", basis=""):
    ok = math.isfinite(value) and (value <= limit if sense == "<=" else value >= limit)
    return Check(name, float(value), float(limit), unit, bool(ok), case, sense, basis)


@dataclass(frozen=True)
class CaseResult:
    """One load case: what it is, on which model, whether the ball stays in its domain.

    Attributes
    ----------
    name : str
    description : str
    model : str
    in_domain : bool
    message : str
    values : dict
        Its figures: name -> (value, unit).
    """

    name: str
    description: str
    model: str
    in_domain: bool
    message: str
    values: dict = field(default_factory=dict)

    def value(self, name):
        return self.values[name][0]


@dataclass(frozen=True)
class Alternative:
    """An absorber beside the ball, on the same tower and loads (the linear model).

    Attributes
    ----------
    name : str
    moving_mass_kg : float
    stroke_m : float
        The peak travel at the ultimate wind, m (the ball's by the nonlinear model).
    space : str
        The room it needs, in words.
    size_m : float
        Its governing dimension, m: the cavity's radius, the pendulum's length, the
        guides' travel.
    added_damping_ratio : float
        The equivalent damping it adds (linear model).
    acceleration_peak_m_s2 : float
        The serviceability wind's linear peak acceleration with it, m/s^2.
    reduction : float
        1 - that peak over the bare tower's.
    hardware : str
        What it is made of, in words.
    """

    name: str
    moving_mass_kg: float
    stroke_m: float
    space: str
    size_m: float
    added_damping_ratio: float
    acceleration_peak_m_s2: float
    reduction: float
    hardware: str


@dataclass(frozen=True)
class DesignBasis:
    """The design of a tower's ball absorber, from :func:`design_tower`."""

    name: str
    params: object
    absorber: dict
    load_cases: list
    checks: list
    robustness: list
    alternatives: list
    tower: dict
    site: dict
    damping: object = None
    source: str = "tower"

    @property
    def passed(self):
        """True when every check passes."""
        return all(check.passed for check in self.checks)

    def as_dict(self):
        """The design basis as plain data (the JSON of ``bva design --tower``)."""
        return {
            "name": self.name,
            "passed": self.passed,
            "tower": self.tower,
            "site": self.site,
            "absorber": self.absorber,
            "load_cases": [
                {
                    "name": c.name,
                    "description": c.description,
                    "model": c.model,
                    "in_domain": c.in_domain,
                    "message": c.message,
                    **{key: value for key, (value, _) in c.values.items()},
                    "units": {key: unit for key, (_, unit) in c.values.items()},
                }
                for c in self.load_cases
            ],
            "checks": [dataclasses.asdict(c) for c in self.checks],
            "robustness": [dataclasses.asdict(c) for c in self.robustness],
            "alternatives": [dataclasses.asdict(a) for a in self.alternatives],
        }


# ---------------------------------------------------------------------------- the wind


def site_wind(site, height):
    """The site's 50-year wind as the book's model takes it, by EN 1991-1-4.

    The terrain's mean speed ``v_m(z) = k_r ln(z / z0) v_b`` (4.3, 4.4) with
    ``k_r = 0.19 (z0 / 0.05)^0.07`` (4.5), held below z_min; the book's power law
    ``U_10 (z / 10)^alpha`` through it at 10 m and at the top; the turbulence
    ``sigma_u = k_r v_b`` (4.7, k_I = 1) as Davenport's variance ``6 kappa U_10^2``.

    Returns
    -------
    dict
        ``speed_10`` (U_10, m/s), ``alpha``, ``kappa``, ``k_r``, ``top_speed`` (v_m at the
        top, m/s).
    """
    z0 = site.roughness_length
    k_r = 0.19 * (z0 / 0.05) ** 0.07

    def c_r(z):
        return k_r * math.log(max(z, Z_MIN[site.terrain_category]) / z0)

    speed_10 = c_r(10.0) * site.basic_wind_speed
    alpha = math.log(c_r(height) / c_r(10.0)) / math.log(height / 10.0) if height > 10 else 0.0
    kappa = min((k_r * site.basic_wind_speed) ** 2 / (6 * speed_10**2), 0.05)
    return {
        "speed_10": speed_10,
        "alpha": max(alpha, 0.0),
        "kappa": kappa,
        "k_r": k_r,
        "top_speed": c_r(height) * site.basic_wind_speed,
    }


def probability_factor(years, shape=0.2, exponent=0.5):
    """c_prob of EN 1991-1-4, eq. (4.2), for a return period of ``years`` (>= 1).

    The annual probability of exceedance of a T-year wind is taken as
    p = 1 - exp(-1/T) (a Poisson process of exceedances), which is 1/T to 1 % from T = 50
    and stays defined down to the 1-year wind that comfort criteria use (p = 1/T is not);
    the basic wind speed's 50-year return period by the same rule (p = 0.0198, EN
    1991-1-4's 0.02), so that the factor is 1 at 50 years.
    """
    years = validation.real("years", years, low=1.0, unit="years")

    def numerator(p):
        return 1 - shape * math.log(-math.log(1 - p))

    return (numerator(-math.expm1(-1 / years)) / numerator(-math.expm1(-1 / 50))) ** exponent


def _tower_of(mode_input, alpha):
    """The sections, or a uniform cantilever with the mode's modal mass and drag area."""
    if mode_input.tower is not None:
        return mode_input.tower
    h, b = mode_input.height_m, mode_input.width_m
    mass = 4.0 * mode_input.modal_mass_kg / h  # a uniform cantilever's modal mass is m h / 4
    unit = tower_mode(Tower([h], [b], [mass], [1.0]), profile_exponent=alpha).drag_area
    return Tower([h], [b], [mass], [mode_input.drag_area_m2 / unit])


def _equivalent_mass(tower):
    """m_e = integral m phi^2 dz / integral phi^2 dz over the height (EN 1991-1-4, F.4)."""
    z = np.linspace(0.0, tower.height, 4001)
    phi = tower.shape(z)
    index = np.minimum(np.searchsorted(tower.tops, z), len(tower.tops) - 1)
    m = tower.masses[index]
    return float(np.trapezoid(m * phi**2, z) / np.trapezoid(phi**2, z))


# ---------------------------------------------------------------------------- load cases


def _wind_case(name, params, wind, ball, options):
    """A wind case: linear spectral peaks with Rice's rate, and the nonlinear Monte Carlo."""
    bare = dataclasses.replace(params, nu=0.0)
    sigma = math.sqrt(wind_variances(params, wind, rtol=RTOL)["absolute_acceleration"])
    sigma_bare = math.sqrt(wind_variances(bare, wind, rtol=RTOL)["absolute_acceleration"])
    rate = upcrossing_rate(params, wind)
    rate_bare = upcrossing_rate(bare, wind)
    linear_peak = peak_factor(rate, DURATION) * sigma
    bare_peak = peak_factor(rate_bare, DURATION) * sigma_bare
    eta_sigma = math.sqrt(wind_variances(params, wind, rtol=RTOL)["eta"])
    eta_rate = upcrossing_rate(params, wind, "eta")
    warm = warm_up_time(params)
    run = monte_carlo(
        params,
        wind,
        realisations=options["realisations"],
        duration=warm + DURATION,
        seed=options["seed"],
        warm_up=warm,
        executor=options["executor"],
    )
    values = {
        "mean_speed_10": (wind.mean_speed, "m/s"),
        "acceleration_peak_linear": (linear_peak, "m/s^2"),
        "acceleration_peak_bare": (bare_peak, "m/s^2"),
        "upcrossing_rate": (rate, "1/s"),
        "ball_angle_peak_linear": (peak_factor(eta_rate, DURATION) * eta_sigma, "rad"),
        "ball_cycle_rate": (eta_rate, "1/s"),
    }
    if run.valid:
        peak, error = run.mean("acceleration_peak"), run.standard_error("acceleration_peak")
        eta = run.mean("eta_max")
        values |= {
            "acceleration_peak": (peak, "m/s^2"),
            "acceleration_peak_standard_error": (error, "m/s^2"),
            "ball_angle_max": (float(np.max(run.values["eta_max"])), "rad"),
            "ball_angle_mean_max": (eta, "rad"),
            "stroke": (params.rbar * math.sin(float(np.max(run.values["eta_max"]))), "m"),
            "friction_needed": (float(np.max(run.values["mu_max"])), "1"),
            "normal_max": (float(np.max(run.values["normal_max"])), "m g"),
            "normal_min": (float(np.min(run.values["normal_min"])), "m g"),
        }
        message = f"{run.realisations} realisations of {DURATION:.0f} s inside the model's domain"
    else:
        message = "a realisation left the model's domain (equator or detachment)"
    description = (
        f"{name}: U_10 = {wind.mean_speed:.3g} m/s, Davenport's gusts with the "
        "tower's joint acceptance"
    )
    return CaseResult(name, description, "nonlinear, Monte Carlo", run.valid, message, values)


def _vortex_case(params, geometry, site, wind_info, with_swing=True):
    """Across-wind vortex shedding by EN 1991-1-4 Annex E, without and with the absorber;
    with ``with_swing``, also the ball's swing, friction and reactions at the amplitude
    (the robustness grid, which reads the amplitudes only, leaves them out)."""
    width, height, m_e, shape = (geometry[k] for k in ("width", "height", "m_e", "shape"))
    frequency = params.omega0 / (2 * math.pi)
    st = STROUHAL[shape]
    v_crit = critical_speed(width, frequency, st)
    re = reynolds_number(width, v_crit)
    zeta_s = params.n_x / params.omega0
    delta_s = 2 * math.pi * zeta_s  # EN 1991-1-4 F.5 writes delta = 2 pi zeta
    top = wind_info["top_speed"]
    common = dict(
        width=width,
        height=height,
        frequency=frequency,
        equivalent_mass=m_e,
        mean_speed_at_top=top,
        shape=shape,
    )
    bare = {m: vortex_amplitude(m, delta_s, **common) for m in ("method 1", "method 2")}
    bare_zeta = zeta_s  # the bare mode's equivalent damping is its own

    curve = damping_curve(params)

    def delta_with(amplitude):
        zeta = curve.at(amplitude)
        if not math.isfinite(zeta):
            return delta_s  # beyond the domain: the absorber's damping is not counted
        return delta_s + 2 * math.pi * max(zeta - bare_zeta, 0.0)

    damped = {
        m: vortex_amplitude(m, delta_with, largest=curve.largest, **common)
        for m in ("method 1", "method 2")
    }
    # a method that did not converge has no amplitude (its search stopped where the ball
    # leaves the model's domain: a lower bound, never a design value)
    converged = [r for r in damped.values() if r.converged]
    governing = max(converged, key=lambda r: r.amplitude) if converged else None
    nan = math.nan

    def amplitude(result):
        return result.amplitude if result.converged else nan

    swing = _swing_at(params, governing.amplitude) if governing and with_swing else _NO_SWING
    in_climate = v_crit <= 1.25 * top
    values = {
        "critical_speed": (v_crit, "m/s"),
        "mean_speed_top": (top, "m/s"),
        "strouhal": (st, "1"),
        "reynolds": (re, "1"),
        "log_decrement_structure": (delta_s, "1"),
        "scruton_bare": (scruton_number(delta_s, m_e, width), "1"),
        "amplitude_method_1_bare": (bare["method 1"].amplitude, "m"),
        "amplitude_method_2_bare": (bare["method 2"].amplitude, "m"),
        "amplitude_method_1": (amplitude(damped["method 1"]), "m"),
        "amplitude_method_2": (amplitude(damped["method 2"]), "m"),
        "log_decrement_with_absorber": (governing.log_decrement if governing else nan, "1"),
        "scruton_with_absorber": (governing.scruton if governing else nan, "1"),
        "ball_angle_max": (swing["eta"], "rad"),
        "stroke": (params.rbar * math.sin(swing["eta"]), "m"),
        "friction_needed": (swing["mu"], "1"),
        "normal_max": (swing["normal_max"], "m g"),
        "normal_min": (swing["normal_min"], "m g"),
    }
    in_domain = all(r.converged for r in damped.values()) and math.isfinite(swing["eta"])
    where = "inside" if in_climate else "outside"
    message = (
        f"v_crit = {v_crit:.3g} m/s is {where} the site's wind climate (1.25 v_m at "
        f"the top = {1.25 * top:.3g} m/s, E.1.2(2)); "
        + "; ".join(r.message for r in damped.values())
    )
    if not in_domain:  # the swing at the domain's edge is no design value
        for key in ("ball_angle_max", "stroke", "friction_needed", "normal_max", "normal_min"):
            values[key] = (math.nan, values[key][1])
    case = CaseResult(
        "vortex shedding (EN 1991-1-4 Annex E)",
        f"lock-in at v_crit = b n / St = {v_crit:.3g} m/s",
        "Annex E, the ball's nonlinear damping",
        in_domain,
        message,
        values,
    )
    return case, curve


def vortex_amplitude_of(case):
    """The larger of the vortex case's two amplitudes, m; NaN when either is not determined
    (its search reached the edge of the model's domain)."""
    values = [case.value("amplitude_method_1"), case.value("amplitude_method_2")]
    return max(values) if all(math.isfinite(v) for v in values) else math.nan


_NO_SWING = {"eta": math.nan, "mu": math.nan, "normal_max": math.nan, "normal_min": math.nan}
"""The swing of a vortex case whose amplitude is not determined (or not asked for)."""


def _swing_at(params, amplitude):
    """The ball's swing, friction and reactions in the steady state of that carrier amplitude."""
    result = equivalent_damping(params, max(amplitude, 1e-6))
    if result.status != "ok":
        return _NO_SWING
    forced = dataclasses.replace(params, f0=result.force)
    peak = nonlinear_peak(forced)
    if peak.status != "ok":
        return _NO_SWING
    state = steady_state(forced, peak.omega)
    if not state.converged:
        return _NO_SWING
    return {
        "eta": float(state.eta_amplitude),
        "mu": float(state.mu_max),
        "normal_max": float(np.max(state.normal)),
        "normal_min": float(state.normal_min),
    }


def _earthquake_case(params, record, pga):
    motion = recorded_motion(record)
    if pga is not None:
        motion = motion.scaled(pga)
    run = response_to(params, motion)
    bare = response_to(dataclasses.replace(params, nu=0.0), motion)
    values = {"pga": (motion.peak, "m/s^2")}
    if run.valid:
        peaks = run.peaks
        values |= {
            "acceleration_peak": (peaks.acceleration_peak, "m/s^2"),
            "acceleration_peak_bare": (bare.peaks.acceleration_peak, "m/s^2"),
            "ball_angle_max": (peaks.eta_max, "rad"),
            "stroke": (params.rbar * math.sin(peaks.eta_max), "m"),
            "friction_needed": (peaks.mu_max, "1"),
            "normal_max": (float(np.max(run.normal)), "m g"),
            "normal_min": (float(np.min(run.normal)), "m g"),
        }
    return CaseResult(
        f"earthquake ({record.replace('_', ' ')})",
        f"the record {record.replace('_', ' ')}"
        + (f" scaled to a PGA of {pga:.3g} m/s²" if pga else ""),
        "nonlinear, the record",
        bool(run.valid),
        run.message,
        values,
    )


# ---------------------------------------------------------------------------- alternatives


def _tmd_acceleration_peak(omega0, zeta, mu, f, zeta_t, wind):
    """The linear peak acceleration of a tower mode with a classical TMD under the wind.

    Per unit primary mass: x'' + 2 zeta w x' + w^2 x - mu (2 zeta_t w_t u' + w_t^2 u) = F,
    u'' + 2 zeta_t w_t u' + w_t^2 u = -x'' (u relative to the primary). Returns the peak
    (Rice's rate, 10 minutes), the peak relative stroke (m) and the RMS acceleration.
    """
    w_t = f * omega0

    def transfer(w):
        d_t = w_t**2 - w * w + 2j * zeta_t * w_t * w
        coupling = mu * (w_t**2 + 2j * zeta_t * w_t * w)
        # u = w^2 x / d_t ; primary: (w0^2 - w^2 + 2i z w0 w) x - coupling u = F
        x = 1.0 / (omega0**2 - w * w + 2j * zeta * omega0 * w - coupling * w * w / d_t)
        return x, w * w * x / d_t

    def moment(kind, order):
        def integrand(w):
            x, u = transfer(w)
            value = -w * w * x if kind == "a" else u
            return abs(value) ** 2 * w**order * float(wind_force_spectrum(wind, w)[0])

        points = [0.0, 0.5 * omega0, omega0, 1.5 * omega0, 5 * omega0]
        total = sum(
            quad(integrand, a, b, limit=400, epsrel=1e-8)[0]
            for a, b in zip(points[:-1], points[1:], strict=True)
        )
        return total + quad(integrand, points[-1], np.inf, limit=400, epsrel=1e-8)[0]

    m0, m2 = moment("a", 0), moment("a", 2)
    u0, u2 = moment("u", 0), moment("u", 2)
    peak = peak_factor(math.sqrt(m2 / m0) / (2 * math.pi), DURATION) * math.sqrt(m0)
    stroke = peak_factor(math.sqrt(u2 / u0) / (2 * math.pi), DURATION) * math.sqrt(u0)
    return peak, stroke


def _alternatives(params, modal_mass, ball, uls_wind, sls_wind, bare_peak, ball_case, uls_case):
    """A pendulum and a spring TMD of the ball's effective mass ratio, frequency ratio and
    damping (:func:`bva_lib.studies.optimal.equivalent_tmd`) on the bare tower."""
    tmd = equivalent_tmd(params)
    zeta = params.n_x / params.omega0
    mu, f, zeta_t = tmd.mass_ratio, tmd.frequency_ratio, tmd.absorber_damping
    m_t = mu * modal_mass
    omega_t = f * params.omega0
    peak, _ = _tmd_acceleration_peak(params.omega0, zeta, mu, f, zeta_t, sls_wind)
    _, stroke = _tmd_acceleration_peak(params.omega0, zeta, mu, f, zeta_t, uls_wind)
    added = linear_damping(params) - zeta
    length = G / omega_t**2
    ball_peak = ball_case.value("acceleration_peak_linear")
    ball_stroke = uls_case.values.get("stroke", (math.nan, "m"))[0]
    return [
        Alternative(
            "ball absorber",
            ball["total_ball_mass_kg"],
            ball_stroke,
            f"a cavity of radius {ball['cavity_radius_m']:.3g} m "
            f"(R̄ = g/(1.4 ω_a²) = {params.rbar:#.4g} m)",
            ball["cavity_radius_m"],
            added,
            ball_peak,
            1 - ball_peak / bare_peak,
            "a ball and a lined spherical cavity; the ball's damping n_eta from an "
            "eddy-current or viscous damper, or a lossy lining",
        ),
        Alternative(
            "pendulum TMD",
            m_t,
            stroke,
            f"a pendulum of length g/ω_t² = {length:.3g} m",
            length,
            added,
            peak,
            1 - peak / bare_peak,
            f"a mass of {m_t / 1000:.3g} t on cables of {length:.3g} m and a "
            f"damper of {2 * zeta_t * m_t * omega_t:.3g} N s/m",
        ),
        Alternative(
            "spring TMD",
            m_t,
            stroke,
            f"guides of {2 * stroke:.3g} m travel",
            2 * stroke,
            added,
            peak,
            1 - peak / bare_peak,
            f"springs of {m_t * omega_t**2:.4g} N/m in all, a damper of "
            f"{2 * zeta_t * m_t * omega_t:.3g} N s/m, guides and end stops",
        ),
    ]


# ---------------------------------------------------------------------------- the design


def _hardware(params, modal_mass, material, count=1):
    """The balls: ``count`` identical balls share the mass nu M, each in its own cavity with
    the same R - r and damping (they move together: the model's one ball of mass nu M)."""
    ball_mass = params.nu * modal_mass / count
    density = DENSITIES[material]
    radius = ball_radius(ball_mass, density)
    return {
        "rbar_m": params.rbar,
        "n_eta_per_s": params.n_eta,
        "ball_mass_kg": ball_mass,
        "ball_radius_m": radius,
        "cavity_radius_m": params.rbar + radius,
        "damper_coefficient_n_s_per_m": 2 * params.n_eta * ball_mass,
        "mass_ratio": params.nu,
        "number_of_balls": count,
        "total_ball_mass_kg": ball_mass * count,
        "material": material,
        "damping_hardware": (
            "C_eta = 2 n_eta m for each ball: an eddy-current damper on the ball's rolling, "
            "a viscous fluid in the cavity, or a lossy lining"
        ),
    }


def _governing(cases, key):
    """The case with the largest value of ``key`` and the value (NaN and a note if none)."""
    known = [(c.values[key][0], c.name) for c in cases if key in c.values]
    if not known:
        return math.nan, "none of the cases"
    finite = [k for k in known if math.isfinite(k[0])]
    return max(finite) if finite else known[0]


def design_tower(
    tower_file, *, realisations=4, seed=1, executor=None, robustness=True, report=None
):
    """The design basis of a ball absorber for the tower a tower file describes.

    Parameters
    ----------
    tower_file : TowerFile
        From :func:`~bva_lib.studies.tower_file.read_tower`.
    realisations : int
        Monte Carlo realisations of each wind case (>= 2).
    seed : int
        The realisations' seed.
    executor : concurrent.futures.Executor, optional
        Where the realisations run (a process pool, a dask client).
    robustness : bool
        Repeat the checks over the tower's uncertainty.
    report : callable, optional
        Called with a few words as each step starts (the command line shows them on a
        terminal); default silent.

    Returns
    -------
    DesignBasis
    """
    say = report or (lambda text: None)
    realisations = validation.count("realisations", realisations, minimum=2, maximum=64)
    options = {"realisations": realisations, "seed": seed, "executor": executor}
    spec = tower_file
    geometry_tower = spec.mode.tower
    height = geometry_tower.height if geometry_tower is not None else spec.mode.height_m
    wind_info = site_wind(spec.site, height)
    tower = _tower_of(spec.mode, wind_info["alpha"])
    mode = tower_mode(tower, profile_exponent=wind_info["alpha"])
    modal_mass = mode.modal_mass
    nu = spec.absorber.mass_ratio
    if nu is None:
        nu = spec.absorber.ball_mass_kg / modal_mass
        low, high = RANGES["nu"][:2]
        if not low <= nu <= high:
            raise ValueError(
                f"{spec.source}: absorber.ball_mass_kg = {spec.absorber.ball_mass_kg:.4g} kg is "
                f"{nu:.3g} of the mode's modal mass M = {modal_mass:.4g} kg: need "
                f"{low * modal_mass:.4g} kg <= ball_mass_kg <= {high * modal_mass:.4g} kg "
                f"(a mass ratio from {low:g} to {high:g})"
            )
    structure = structure_from(
        {
            "frequency_hz": spec.mode.frequency_hz,
            "nu": nu,
            "damping_ratio": spec.mode.damping_ratio,
            "f0": 0.0,
            "tuning": spec.absorber.tuning,
        },
        where=spec.source,
    )
    params = structure.params
    ball = _hardware(params, modal_mass, spec.absorber.material, spec.absorber.number_of_balls)

    def wind_at(years):
        speed = probability_factor(years) * wind_info["speed_10"]
        return tower_wind(
            tower, speed, profile_exponent=wind_info["alpha"], surface_drag=wind_info["kappa"]
        )

    sls_wind, uls_wind = wind_at(spec.site.serviceability_years), wind_at(spec.site.ultimate_years)
    say("the serviceability wind (Monte Carlo of the nonlinear model)")
    sls = _wind_case(
        f"serviceability wind ({spec.site.serviceability_years:g}-year)",
        params,
        sls_wind,
        ball,
        options,
    )
    say("the ultimate wind (Monte Carlo of the nonlinear model)")
    uls = _wind_case(
        f"ultimate wind ({spec.site.ultimate_years:g}-year)", params, uls_wind, ball, options
    )
    width = float(tower.widths[-1])
    geometry = {
        "width": width,
        "height": tower.height,
        "shape": spec.mode.shape,
        "m_e": spec.mode.equivalent_mass_per_m_kg or _equivalent_mass(tower),
    }
    say("vortex shedding (EN 1991-1-4 Annex E, the absorber's damping at each amplitude)")
    vortex, curve = _vortex_case(params, geometry, spec.site, wind_info)
    cases = [sls, uls, vortex]
    if spec.site.earthquake_record is not None:
        say("the design earthquake")
        cases.append(
            _earthquake_case(params, spec.site.earthquake_record, spec.site.earthquake_pga)
        )
    checks = _checks(spec, params, ball, cases, sls, vortex)
    say("the tower's uncertainty: frequency +-10 %, damping halved and doubled")
    robust = (
        _robustness(spec, params, sls_wind, uls_wind, geometry, wind_info) if robustness else []
    )
    bare_peak = sls.value("acceleration_peak_bare")
    alternatives = _alternatives(params, modal_mass, ball, uls_wind, sls_wind, bare_peak, sls, uls)
    tower_info = {
        "height_m": tower.height,
        "width_top_m": width,
        "frequency_hz": spec.mode.frequency_hz,
        "damping_ratio": spec.mode.damping_ratio,
        "modal_mass_kg": modal_mass,
        "equivalent_mass_per_m_kg": geometry["m_e"],
        "drag_area_m2": mode.drag_area,
        "shape": spec.mode.shape,
    }
    site_info = {
        "terrain_category": spec.site.terrain_category,
        "basic_wind_speed_m_s": spec.site.basic_wind_speed,
        "mean_speed_10_m_s": wind_info["speed_10"],
        "profile_exponent": wind_info["alpha"],
        "surface_drag": wind_info["kappa"],
        "top_speed_m_s": wind_info["top_speed"],
    }
    absorber = ball | {
        "tuning": spec.absorber.tuning,
        "message": structure.message,
        "lining": spec.absorber.lining,
    }
    return DesignBasis(
        spec.name,
        params,
        absorber,
        cases,
        checks,
        robust,
        alternatives,
        tower_info,
        site_info,
        curve,
        spec.source,
    )


def _lining(name):
    return next(pair for pair in FRICTION_PAIRS if pair.name == name)


def _checks(spec, params, ball, cases, sls, vortex):
    criteria = spec.criteria
    checks = []
    # the larger of the linear spectral peak and the nonlinear Monte Carlo's mean plus two
    # standard errors: the two models agree at small swings, and the Monte Carlo's records
    # stop at their Nyquist frequency, where the acceleration's spectrum still carries weight
    comfort = sls.value("acceleration_peak_linear")
    if "acceleration_peak" in sls.values:
        nonlinear = sls.value("acceleration_peak") + 2 * sls.value(
            "acceleration_peak_standard_error"
        )
        comfort = max(comfort, nonlinear)
    checks.append(
        _check(
            "comfort: peak acceleration at the serviceability wind (the larger of the linear "
            "peak and the nonlinear mean + 2 standard errors)",
            comfort,
            criteria.comfort_acceleration,
            "m/s^2",
            sls.name,
            basis=criteria.comfort_source,
        )
    )
    for case in cases:
        normal = case.values.get("normal_min", (math.nan, ""))[0]
        checks.append(
            _check(
                f"ball inside the model's domain: least normal reaction ({case.name})",
                normal if case.in_domain else math.nan,
                0.0,
                "m g",
                case.name,
                ">=",
                "contact kept, below the equator",
            )
        )
    stroke, where = _governing(cases, "stroke")
    checks.append(
        _check(
            "stroke: the ball centre's horizontal travel",
            stroke,
            criteria.stroke_limit,
            "m",
            where,
            basis="the end stops (tower file)",
        )
    )
    lining = _lining(spec.absorber.lining)
    friction, where = _governing(cases, "friction_needed")
    checks.append(
        _check(
            f"friction pure rolling needs ({lining.name}: {lining.mu_static:g} / "
            f"{FRICTION_MARGIN:g})",
            friction,
            lining.mu_static / FRICTION_MARGIN,
            "1",
            where,
            basis=f"the lining's static coefficient, {SOURCES.get(lining.source, lining.source)}"
            f", over a margin of {FRICTION_MARGIN:g} for its finish, moisture and wear",
        )
    )
    normal, where = _governing(cases, "normal_max")
    elastic = ELASTIC[spec.absorber.material]
    strength = YIELD_STRENGTH[spec.absorber.material]
    if spec.absorber.contact_yield_strength_mpa is not None:
        strength = 1e6 * spec.absorber.contact_yield_strength_mpa
    pressure = math.nan
    if math.isfinite(normal):
        contact = hertz_contact(
            normal * ball["ball_mass_kg"] * params.g,
            ball["ball_radius_m"],
            ball["cavity_radius_m"],
            elastic,
            elastic,
        )
        pressure = contact.max_pressure
    modulus, poisson = elastic
    hertz = (f"Hertz's contact of the ball in its seat, both {spec.absorber.material} "
             f"(E = {modulus / 1e9:.3g} GPa, Poisson's ratio {poisson:g}), Y = "
             f"{strength / 1e6:.4g} MPa")  # fmt: skip
    checks.append(
        _check(
            "contact stress: Hertz's p0 under the largest reaction",
            pressure / 1e6,
            1.6 * strength / 1e6,
            "MPa",
            where,
            basis=f"first yield below the surface, p0 = 1.6 Y (Johnson 1985); {hertz}",
        )
    )
    sls_normal = sls.values.get("normal_max", (math.nan, ""))[0]
    sls_pressure = math.nan
    if math.isfinite(sls_normal):
        sls_pressure = hertz_contact(
            sls_normal * ball["ball_mass_kg"] * params.g,
            ball["ball_radius_m"],
            ball["cavity_radius_m"],
            elastic,
            elastic,
        ).max_pressure
    cycles = sls.value("ball_cycle_rate") * spec.design_life_years * 365.25 * 86400
    checks.append(
        _check(
            f"rolling-contact fatigue: p0 at the serviceability wind, elastic over "
            f"{cycles:.3g} cycles of the design life",
            sls_pressure / 1e6,
            1.6 * strength / 1e6,
            "MPa",
            sls.name,
            basis="the contact stays elastic at every cycle (below first yield, p0 = 1.6 Y), "
            "so no plastic strain accumulates (as ISO 281's fatigue load limit of bearings)",
        )
    )
    if criteria.vortex_amplitude_limit is not None:
        amplitude = vortex_amplitude_of(vortex)
        checks.append(
            _check(
                "vortex shedding: across-wind amplitude at the top",
                amplitude,
                criteria.vortex_amplitude_limit,
                "m",
                vortex.name,
                basis="EN 1991-1-4 Annex E, the larger of methods 1 and 2",
            )
        )
    eta, where = _governing(cases, "ball_angle_max")
    if spec.absorber.space_diameter_m is not None and math.isfinite(eta):
        needed = 2 * (params.rbar * math.sin(eta) + ball["ball_radius_m"])
        checks.append(
            _check(
                "room: the cavity's diameter at the largest swing",
                needed,
                spec.absorber.space_diameter_m,
                "m",
                where,
                basis="the room available (tower file)",
            )
        )
    if spec.absorber.space_height_m is not None and math.isfinite(eta):
        needed = ball["cavity_radius_m"] * (1 - math.cos(eta)) + 2 * ball["ball_radius_m"]
        checks.append(
            _check(
                "room: the cavity's depth at the largest swing",
                needed,
                spec.absorber.space_height_m,
                "m",
                where,
                basis="the room available (tower file)",
            )
        )
    return checks


def _robustness(spec, params, sls_wind, uls_wind, geometry, wind_info):
    """The checks that the linear spectral model and the vortex case give, over the tower's
    uncertainty (frequency +-10 %, damping halved and doubled), the absorber fixed: the
    worst of each."""
    worst = {}
    zeta = params.n_x / params.omega0
    for k in (0.9, 1.0, 1.1):
        for d in (0.5, 1.0, 2.0):
            trial = dataclasses.replace(
                params, omega0=k * params.omega0, n_x=d * zeta * k * params.omega0
            )
            label = f"frequency × {k:g}, damping × {d:g}"
            sigma = math.sqrt(wind_variances(trial, sls_wind, rtol=RTOL)["absolute_acceleration"])
            comfort = peak_factor(upcrossing_rate(trial, sls_wind), DURATION) * sigma
            eta_sigma = math.sqrt(wind_variances(trial, uls_wind, rtol=RTOL)["eta"])
            eta = peak_factor(upcrossing_rate(trial, uls_wind, "eta"), DURATION) * eta_sigma
            stroke = trial.rbar * math.sin(min(eta, math.pi / 2))
            vortex, _ = _vortex_case(trial, geometry, spec.site, wind_info, with_swing=False)
            amplitude = vortex_amplitude_of(vortex)
            if not math.isfinite(amplitude):  # not determined: the worst there is
                amplitude = math.inf
            for name, value in (("comfort", comfort), ("stroke", stroke), ("vortex", amplitude)):
                if name not in worst or value > worst[name][0]:
                    worst[name] = (value, label)
    criteria = spec.criteria
    checks = [
        _check(
            "comfort (linear) at the worst of the tower's uncertainty",
            worst["comfort"][0],
            criteria.comfort_acceleration,
            "m/s^2",
            worst["comfort"][1],
            basis=criteria.comfort_source,
        ),
        _check(
            "stroke (linear, ultimate wind) at the worst of the tower's uncertainty",
            worst["stroke"][0],
            criteria.stroke_limit,
            "m",
            worst["stroke"][1],
        ),
    ]
    if criteria.vortex_amplitude_limit is not None:
        checks.append(
            _check(
                "vortex amplitude at the worst of the tower's uncertainty",
                worst["vortex"][0],
                criteria.vortex_amplitude_limit,
                "m",
                worst["vortex"][1],
            )
        )
    return checks


def design_tower_file(path, **options):
    """:func:`design_tower` of the tower file at ``path``, read by
    :func:`~bva_lib.studies.tower_file.read_tower`."""
    return design_tower(read_tower(path), **options)
