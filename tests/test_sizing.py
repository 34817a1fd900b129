"""Physical sizing of the absorber, the dimensionless design chart and the contact stress."""

import dataclasses
import math

import numpy as np
import pytest

from bva_lib import PAPER, frequency_response, linear_response, system_from, tune
from bva_lib.design import sizing as design
from bva_lib.design.sizing import DENSITIES, size_absorber
from bva_lib.linear.optimal import equivalent_tmd


def test_sizing_from_mass_and_density():
    d = size_absorber(PAPER, 2.0e5, DENSITIES["steel"])
    assert d.ball_mass == pytest.approx(0.05 * 2.0e5)
    # the ball's volume times the density is its mass
    assert 4 / 3 * math.pi * d.ball_radius**3 * 7850 == pytest.approx(d.ball_mass, rel=1e-12)
    assert d.cavity_radius == pytest.approx(PAPER.rbar + d.ball_radius, rel=1e-15)
    # C_eta = 2 n_eta m (the paper's 2 n_eta = C_eta / m), N s/m
    assert d.damper_coefficient == pytest.approx(2 * 0.18 * 1.0e4, rel=1e-15)
    response = frequency_response(PAPER, [1.33])
    assert d.carrier_amplitude >= response.x_amplitude[0] * (1 - 1e-9)
    assert d.ball_excursion == pytest.approx(PAPER.rbar * math.sin(d.ball_angle), rel=1e-12)
    assert d.in_contact and 0.3 < d.friction_needed < 0.4 and d.normal_min > 0
    # the largest reaction, at the bottom of the largest swing: 1 + eta^2 (omega/omega_abs)^2
    # / 1.4 to second order in the swing, omega near omega_abs
    lowest, highest = (1 + d.ball_angle**2 * k / 1.4 for k in (0.8, 1.3))
    assert lowest < d.normal_max < highest
    contact = design.hertz_contact(
        d.normal_max * d.ball_mass * PAPER.g, d.ball_radius, d.cavity_radius
    )
    assert (
        d.contact_pressure == contact.max_pressure and d.contact_radius == contact.contact_radius
    )


def test_a_lighter_ball_material_needs_a_bigger_ball():
    steel = size_absorber(PAPER, 1.0e5, DENSITIES["steel"])
    concrete = size_absorber(PAPER, 1.0e5, DENSITIES["concrete"])
    assert concrete.ball_radius == pytest.approx(steel.ball_radius * (7850 / 2400) ** (1 / 3))


@pytest.mark.slow
def test_detachment_is_reported_and_bad_input_refused():
    strong = size_absorber(dataclasses.replace(PAPER, f0=0.1 * 9.81), 1.0e5)
    assert not strong.in_contact and math.isnan(strong.friction_needed)
    with pytest.raises(ValueError, match="carrier_mass"):
        size_absorber(PAPER, -1.0)
    with pytest.raises(ValueError, match="density"):
        size_absorber(PAPER, 1.0e5, density=0.0)
    with pytest.raises(ValueError, match="nu must be > 0"):
        size_absorber(dataclasses.replace(PAPER, nu=0.0), 1.0e5)


@pytest.mark.parametrize(
    ("options", "named"),
    [
        ({"carrier_mass": True}, "carrier_mass must be a real number"),
        ({"carrier_mass": math.inf}, "carrier_mass = inf is out of range"),
        ({"density": "steel"}, "density must be a real number (density > 0 kg/m^3)"),
        ({"band": (1.5, 1.0)}, "band must be (low, high) with 0 < low < high rad/s"),
        ({"band": (0.0, 1.0)}, "band must be (low, high)"),
        ({"n_omega": 0}, "n_omega = 0 is out of range: need n_omega >= 1"),
        ({"n_omega": 12.5}, "n_omega must be an integer"),
    ],
)
def test_bad_input_is_named(options, named):
    with pytest.raises(ValueError) as error:
        size_absorber(PAPER, **({"carrier_mass": 1.0e5} | options))
    assert named in str(error.value)


# ---------------------------------------------------------------- the dimensionless chart


def test_chart_of_an_undamped_structure_is_nishihara_and_asamis_optimum():
    mass_ratios = [0.01, 0.05, 0.1]
    minimax = design.design_chart(mass_ratios, [0.0])
    closed = design.design_chart(mass_ratios, [0.0], method="nishihara_asami")
    for name in ("frequency_ratio", "absorber_damping", "amplification", "travel"):
        assert getattr(minimax, name) == pytest.approx(getattr(closed, name), rel=1e-5), name
    mu = minimax.effective_mass_ratio
    assert mu == pytest.approx([(5 * m / 7) / (1 + 2 * m / 7) for m in mass_ratios], rel=1e-15)
    assert (minimax.reduction == math.inf).all()


@pytest.mark.parametrize(("omega0", "g", "f0"), [(0.85, 9.81, 0.2), (2.3, 9.7, 1.5)])
def test_chart_holds_for_structures_of_any_frequency(omega0, g, f0):
    """The chart's numbers, tuned on a structure of unit frequency, are those of another
    structure with the same mass ratio and damping ratio, tuned on its own."""
    chart = design.design_chart([0.04], [0.015], n_omega=4001)
    n_x = 0.015 * omega0  # the damping ratio n_x / omega0 = 0.015
    structure = system_from({"omega0": omega0, "nu": 0.04, "n_x": n_x, "f0": f0, "g": g})
    tuned = tune(structure, "minimax")
    structure = dataclasses.replace(structure, rbar=tuned.rbar, n_eta=tuned.n_eta)
    tmd = equivalent_tmd(structure)
    static = f0 / omega0**2
    assert tmd.primary_damping == pytest.approx(0.015 / math.sqrt(1 + 2 * 0.04 / 7), rel=1e-12)
    assert tmd.frequency_ratio == pytest.approx(chart.frequency_ratio[0, 0], rel=1e-6)
    assert tmd.absorber_damping == pytest.approx(chart.absorber_damping[0, 0], rel=1e-5)
    assert tuned.peak / static == pytest.approx(chart.amplification[0, 0], rel=1e-6)
    omega = [w * omega0 for w in np.linspace(0.5, 1.5, 4001)]
    eta = np.abs(linear_response(structure, omega)[1])
    assert structure.rbar * eta.max() / static == pytest.approx(chart.travel[0, 0], rel=1e-5)


def test_chart_setting_reads_the_tuning_off_the_chart():
    # Ioi and Ikeda's closed form: a tuning for a damped structure that costs no search
    zeta = PAPER.n_x / PAPER.omega0
    chart = design.design_chart([0.03, 0.05, 0.08], [0.01, zeta, 0.03], method="ioi_ikeda")
    rbar, n_eta = design.chart_setting(chart, PAPER)  # at a grid point: the tuning itself
    tuned = tune(PAPER, "ioi_ikeda")
    assert rbar == pytest.approx(tuned.rbar, rel=1e-12)
    assert n_eta == pytest.approx(tuned.n_eta, rel=1e-12)
    between = design.chart_setting(chart, dataclasses.replace(PAPER, nu=0.04))
    direct = tune(dataclasses.replace(PAPER, nu=0.04), "ioi_ikeda")
    assert between[0] == pytest.approx(direct.rbar, rel=1e-3)  # interpolated in nu
    assert between[1] == pytest.approx(direct.n_eta, rel=3e-2)
    rounded = design.design_chart([0.03, 0.05], [0.0, zeta * (1 - 1e-12)], method="ioi_ikeda")
    design.chart_setting(rounded, PAPER)  # an end rounded below the structure's: read there
    with pytest.raises(ValueError, match="the mass ratio 0.2 is outside the chart"):
        design.chart_setting(chart, dataclasses.replace(PAPER, nu=0.2))


def test_chart_axes_are_sorted_and_a_single_value_cannot_be_read():
    shuffled = design.design_chart([0.08, 0.03, 0.05, 0.03], [0.02, 0.0], method="den_hartog")
    assert list(shuffled.mass_ratio) == [0.03, 0.05, 0.08]
    assert list(shuffled.structure_damping) == [0.0, 0.02]
    single = design.design_chart([0.05], [0.0, 0.05], method="den_hartog")
    with pytest.raises(ValueError, match="one value of the mass ratio only"):
        design.chart_setting(single, PAPER)


def test_chart_bad_input():
    with pytest.raises(ValueError, match="mass_ratios"):
        design.design_chart([0.0, 0.05])
    with pytest.raises(ValueError, match="structure_damping"):
        design.design_chart([0.05], [1.0])
    with pytest.raises(ValueError, match="method must be one of"):
        design.design_chart([0.05], [0.0], method="best")


# ---------------------------------------------------------------- Hertz's contact


def test_hertz_contact_against_its_approach_written_another_way():
    c = design.hertz_contact(1.0e5, 0.67, 5.2)
    a, p0 = c.contact_radius, c.max_pressure
    # Johnson (1985), eq. 4.23: delta = (9 N^2 / (16 R* E*^2))^(1/3), p0 = (6 N E*^2 /
    # (pi^3 R*^2))^(1/3), written here from the radii and the moduli, not from a
    e, v = design.ELASTIC["steel"]
    modulus, radius = e / (2 * (1 - v**2)), 0.67 * 5.2 / (5.2 - 0.67)
    assert c.approach == pytest.approx((9 * 1e10 / (16 * radius * modulus**2)) ** (1 / 3))
    assert p0 == pytest.approx((6 * 1e5 * modulus**2 / (math.pi**3 * radius**2)) ** (1 / 3))
    assert a == pytest.approx((3 * 1e5 * radius / (4 * modulus)) ** (1 / 3), rel=1e-12)
    # Hertz's load-approach law, N = 4/3 E* sqrt(R*) delta^(3/2)
    law = 4 / 3 * c.effective_modulus * math.sqrt(c.effective_radius) * c.approach**1.5
    assert law == pytest.approx(1.0e5, rel=1e-12)
    e, v = design.ELASTIC["steel"]
    assert c.effective_modulus == pytest.approx(e / (2 * (1 - v**2)), rel=1e-15)
    assert c.effective_radius == pytest.approx(0.67 * 5.2 / (5.2 - 0.67), rel=1e-15)
    assert c.max_shear == pytest.approx(0.31 * p0)


def test_a_conforming_seat_spreads_the_contact():
    flat = design.hertz_contact(5.0e4, 0.5, 1e9)  # a seat of huge radius: a flat plate
    seat = design.hertz_contact(5.0e4, 0.5, 0.6)
    assert flat.effective_radius == pytest.approx(0.5, rel=1e-8)
    assert seat.contact_radius > flat.contact_radius and seat.max_pressure < flat.max_pressure
    # p0 scales as (N E*^2 / R*^2)^(1/3)
    ratio = (flat.effective_radius / seat.effective_radius) ** (2 / 3)
    assert seat.max_pressure / flat.max_pressure == pytest.approx(ratio, rel=1e-12)


@pytest.mark.parametrize(
    ("arguments", "named"),
    [
        ((-1.0, 0.5, 1.0), "normal_force"),
        ((1.0, 0.5, 0.5), "cavity_radius"),
        ((1.0, 0.0, 1.0), "ball_radius"),
    ],
)
def test_hertz_contact_bad_input(arguments, named):
    with pytest.raises(ValueError, match=named):
        design.hertz_contact(*arguments)
    with pytest.raises(ValueError, match="ball Poisson ratio"):
        design.hertz_contact(1.0, 0.5, 1.0, ball=(2e11, 0.5))
