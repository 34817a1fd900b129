"""Physical sizing of the absorber."""

import dataclasses
import math

import pytest

from bva_lib import PAPER, frequency_response
from bva_lib.studies.design import DENSITIES, size_absorber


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
