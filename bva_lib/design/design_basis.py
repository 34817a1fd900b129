"""A design basis for a tower's ball absorber: every load case, checks with pass or fail.

From a tower file (:mod:`bva_lib.design.tower_file`), :func:`design_tower`:

1. makes the carrier from the tower's first mode (modal mass, effective drag areas and
   the gusts' joint acceptance, :mod:`bva_lib.loads.tower`) and the site's wind by
   EN 1991-1-4 (the terrain's log law, section 4.3.2, fitted by the book's power law over
   the tower's height; the return period's factor, eq. (4.2); the turbulence of
   section 4.4, ``sigma_u = k_r v_b``, as Davenport's spectrum's variance);
2. tunes the absorber for that mode (:func:`bva_lib.structure_from`, minimax unless the
   file names another method);
3. runs the load cases on the model that holds for each: the serviceability and the
   ultimate wind by Monte Carlo of the nonlinear model (the linear spectral result
   beside it, with Rice's peak factor), the design earthquake's record on the nonlinear
   model, and across-wind vortex shedding by EN 1991-1-4 Annex E with the damping the
   absorber adds at the amplitude the tower moves with (:mod:`bva_lib.loads.vortex`,
   :mod:`bva_lib.design.added_damping`);
4. sizes the hardware from the case that governs each figure (the stroke and end stops,
   the friction the lining must give, the contact stress, the cavity's room), and checks
   each against its limit;
5. repeats the checks over the tower's uncertainty (frequency +-10 %, damping halved and
   doubled) on the linear spectral model and the vortex case, with the absorber fixed;
6. sets the ball beside a pendulum and a spring tuned mass damper on the bare tower with
   the effective mass ratio, frequency ratio and damping of the ball's equivalent damper
   (:func:`bva_lib.linear.optimal.equivalent_tmd`).

The contact stress is checked against the onset of yield below the surface of Hertz's
contact, p0 = 1.6 Y for a sphere (Johnson 1985, section 6.2, von Mises), Y the lining's
yield strength: EN 1337-4 and -6 give design values for the line contact of rollers and
rockers, not for a ball in a spherical seat, and ISO 76's 4200 MPa holds for hardened
bearing steel only. Rolling-contact fatigue is checked by keeping the contact elastic at
every cycle of the serviceability wind (p0 below first yield, so no plastic strain
accumulates, the idea of ISO 281's fatigue load limit of bearings), whose cycle count
over the design life is reported. The friction needed for rolling is checked against the
lining's handbook coefficient over a margin of 1.5.
"""

import dataclasses
import math
from dataclasses import dataclass

from ..loads.spectra import peak_factor, upcrossing_rate, wind_variances
from ..loads.tower import tower_mode, tower_wind
from ..system import validation
from ..system.constants import EQUATOR_ANGLE
from ..system.params import RANGES
from .design_cases import (
    DURATION,
    RTOL,
    alternatives_of,
    earthquake_load_case,
    equivalent_mass,
    governing_case,
    hardware_of,
    probability_factor,
    site_wind,
    tower_of,
    vortex_amplitude_of,
    vortex_load_case,
    wind_load_case,
)
from .materials import FRICTION_PAIRS
from .sizing import ELASTIC, hertz_contact
from .structure import structure_from
from .tower_file import read_tower

__all__ = [
    "YIELD_STRENGTH",
    "Check",
    "DesignBasis",
    "design_tower",
    "design_tower_file",
]

YIELD_STRENGTH = {"steel": 355e6, "cast iron": 250e6, "concrete": 30e6, "lead": 5e6}
"""The yield (or, for concrete, the compressive) strength of the ball's and seat's
material, Pa: structural steel S355 (EN 10025-2), ductile iron EN-GJS-400 (its 0.2 % proof
stress), C30/37 concrete, lead."""


FRICTION_MARGIN = 1.5
"""The margin kept below a lining's handbook friction coefficient, which varies with its
finish, moisture and wear (bva_lib.design.materials)."""

SOURCES = {"serway_beichner_2000": "Serway and Beichner (2000)", "aci_318_19": "ACI 318-19"}
"""The friction pairs' sources as a design basis cites them."""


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


# ---------------------------------------------------------------------------- load cases


# ---------------------------------------------------------------------------- alternatives


# ---------------------------------------------------------------------------- the design


def design_tower(
    tower_file, *, realisations=4, seed=1, executor=None, robustness=True, report=None
):
    """The design basis of a ball absorber for the tower a tower file describes.

    Parameters
    ----------
    tower_file : TowerFile
        From :func:`~bva_lib.design.tower_file.read_tower`.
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
    tower = tower_of(spec.mode, wind_info["alpha"])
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
    ball = hardware_of(params, modal_mass, spec.absorber.material, spec.absorber.number_of_balls)

    def wind_at(years):
        speed = probability_factor(years) * wind_info["speed_10"]
        return tower_wind(
            tower, speed, profile_exponent=wind_info["alpha"], surface_drag=wind_info["kappa"]
        )

    sls_wind, uls_wind = wind_at(spec.site.serviceability_years), wind_at(spec.site.ultimate_years)
    say("the serviceability wind (Monte Carlo of the nonlinear model)")
    sls = wind_load_case(
        f"serviceability wind ({spec.site.serviceability_years:g}-year)",
        params,
        sls_wind,
        ball,
        options,
    )
    say("the ultimate wind (Monte Carlo of the nonlinear model)")
    uls = wind_load_case(
        f"ultimate wind ({spec.site.ultimate_years:g}-year)", params, uls_wind, ball, options
    )
    width = float(tower.widths[-1])
    geometry = {
        "width": width,
        "height": tower.height,
        "shape": spec.mode.shape,
        "m_e": spec.mode.equivalent_mass_per_m_kg or equivalent_mass(tower),
    }
    say("vortex shedding (EN 1991-1-4 Annex E, the absorber's damping at each amplitude)")
    vortex, curve = vortex_load_case(params, geometry, spec.site, wind_info)
    cases = [sls, uls, vortex]
    if spec.site.earthquake_record is not None:
        say("the design earthquake")
        cases.append(
            earthquake_load_case(params, spec.site.earthquake_record, spec.site.earthquake_pga)
        )
    checks = _checks(spec, params, ball, cases, sls, vortex)
    say("the tower's uncertainty: frequency +-10 %, damping halved and doubled")
    robust = (
        _robustness(spec, params, sls_wind, uls_wind, geometry, wind_info) if robustness else []
    )
    bare_peak = sls.value("acceleration_peak_bare")
    alternatives = alternatives_of(
        params, modal_mass, ball, uls_wind, sls_wind, bare_peak, sls, uls
    )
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
    stroke, where = governing_case(cases, "stroke")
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
    friction, where = governing_case(cases, "friction_needed")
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
    normal, where = governing_case(cases, "normal_max")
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
    hertz = (
        f"Hertz's contact of the ball in its seat, both {spec.absorber.material} "
        f"(E = {modulus / 1e9:.3g} GPa, Poisson's ratio {poisson:g}), Y = "
        f"{strength / 1e6:.4g} MPa"
    )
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
    eta, where = governing_case(cases, "ball_angle_max")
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
            stroke = trial.rbar * math.sin(min(eta, EQUATOR_ANGLE))
            vortex, _ = vortex_load_case(trial, geometry, spec.site, wind_info, with_swing=False)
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
    :func:`~bva_lib.design.tower_file.read_tower`."""
    return design_tower(read_tower(path), **options)
