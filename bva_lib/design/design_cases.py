"""The load cases of a design basis and what the design reads off them.

The serviceability and ultimate winds (EN 1991-1-4's log law, turbulence and c_prob),
vortex shedding (EN 1991-1-4 Annex E, :mod:`bva_lib.loads.vortex`) and the design
earthquake, each run through the nonlinear model; the alternatives of the same effective
mass (the pendulum and the spring TMD); and the hardware sized from the governing case.
:func:`bva_lib.design.design_basis.design_tower` assembles them and checks them.
"""

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import quad

from ..linear.optimal import equivalent_tmd
from ..loads.earthquake import recorded_motion
from ..loads.monte_carlo import monte_carlo, warm_up_time
from ..loads.spectra import peak_factor, upcrossing_rate, wind_force_spectrum, wind_variances
from ..loads.tower import Tower, tower_mode
from ..loads.vortex import (
    STROUHAL,
    critical_speed,
    reynolds_number,
    scruton_number,
    vortex_amplitude,
)
from ..rolling.records import response_to
from ..rolling.steady import steady_state
from ..system import validation
from ..system.constants import G
from .added_damping import damping_curve, equivalent_damping, linear_damping
from .nonlinear_peak import nonlinear_peak
from .sizing import DENSITIES, ball_radius

__all__ = [
    "CaseResult",
    "Alternative",
    "site_wind",
    "probability_factor",
    "tower_of",
    "equivalent_mass",
    "wind_load_case",
    "vortex_load_case",
    "vortex_amplitude_of",
    "swing_at",
    "earthquake_load_case",
    "tmd_acceleration_peak",
    "alternatives_of",
    "hardware_of",
    "governing_case",
]

Z_MIN = {"0": 1.0, "I": 1.0, "II": 2.0, "III": 5.0, "IV": 10.0}
"""EN 1991-1-4, Table 4.1: the height below which the log law is held constant, m."""


RTOL = 1e-8
"""The spectral integrals' relative tolerance: far below the uncertainty of any load."""


DURATION = 600.0
"""The averaging time of the wind's mean and of its peaks, s (EN 1991-1-4, 10 minutes)."""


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


def tower_of(mode_input, alpha):
    """The sections, or a uniform cantilever with the mode's modal mass and drag area."""
    if mode_input.tower is not None:
        return mode_input.tower
    h, b = mode_input.height_m, mode_input.width_m
    mass = 4.0 * mode_input.modal_mass_kg / h  # a uniform cantilever's modal mass is m h / 4
    unit = tower_mode(Tower([h], [b], [mass], [1.0]), profile_exponent=alpha).drag_area
    return Tower([h], [b], [mass], [mode_input.drag_area_m2 / unit])


def equivalent_mass(tower):
    """m_e = integral m phi^2 dz / integral phi^2 dz over the height (EN 1991-1-4, F.4)."""
    z = np.linspace(0.0, tower.height, 4001)
    phi = tower.shape(z)
    index = np.minimum(np.searchsorted(tower.tops, z), len(tower.tops) - 1)
    m = tower.masses[index]
    return float(np.trapezoid(m * phi**2, z) / np.trapezoid(phi**2, z))


def wind_load_case(name, params, wind, ball, options):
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


def vortex_load_case(params, geometry, site, wind_info, with_swing=True):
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

    swing = swing_at(params, governing.amplitude) if governing and with_swing else NO_SWING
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


NO_SWING = {"eta": math.nan, "mu": math.nan, "normal_max": math.nan, "normal_min": math.nan}
"""The swing of a vortex case whose amplitude is not determined (or not asked for)."""


def swing_at(params, amplitude):
    """The ball's swing, friction and reactions in the steady state of that carrier amplitude."""
    result = equivalent_damping(params, max(amplitude, 1e-6))
    if result.status != "ok":
        return NO_SWING
    forced = dataclasses.replace(params, f0=result.force)
    peak = nonlinear_peak(forced)
    if peak.status != "ok":
        return NO_SWING
    state = steady_state(forced, peak.omega)
    if not state.converged:
        return NO_SWING
    return {
        "eta": float(state.eta_amplitude),
        "mu": float(state.mu_max),
        "normal_max": float(np.max(state.normal)),
        "normal_min": float(state.normal_min),
    }


def earthquake_load_case(params, record, pga):
    """The design earthquake: the ``record`` (a name of
    :data:`bva_lib.loads.earthquake.RECORDS`), scaled to ``pga`` (m/s^2) when given, run
    through the nonlinear model; a :class:`CaseResult`."""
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


def tmd_acceleration_peak(omega0, zeta, mu, f, zeta_t, wind):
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


def alternatives_of(params, modal_mass, ball, uls_wind, sls_wind, bare_peak, ball_case, uls_case):
    """A pendulum and a spring TMD of the ball's effective mass ratio, frequency ratio and
    damping (:func:`bva_lib.linear.optimal.equivalent_tmd`) on the bare tower."""
    tmd = equivalent_tmd(params)
    zeta = params.n_x / params.omega0
    mu, f, zeta_t = tmd.mass_ratio, tmd.frequency_ratio, tmd.absorber_damping
    m_t = mu * modal_mass
    omega_t = f * params.omega0
    peak, _ = tmd_acceleration_peak(params.omega0, zeta, mu, f, zeta_t, sls_wind)
    _, stroke = tmd_acceleration_peak(params.omega0, zeta, mu, f, zeta_t, uls_wind)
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


def hardware_of(params, modal_mass, material, count=1):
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


def governing_case(cases, key):
    """The case with the largest value of ``key`` and the value (NaN and a note if none)."""
    known = [(c.values[key][0], c.name) for c in cases if key in c.values]
    if not known:
        return math.nan, "none of the cases"
    finite = [k for k in known if math.isfinite(k[0])]
    return max(finite) if finite else known[0]
