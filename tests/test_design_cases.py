"""The design cases' wind (bva_lib.design.design_cases): EN 1991-1-4's site wind and
probability factor, worked by hand."""

import math

import pytest

from bva_lib.design.design_cases import probability_factor, site_wind
from bva_lib.design.tower_file import TERRAIN, Site

Z_MIN = {"0": 1.0, "I": 1.0, "II": 2.0, "III": 5.0, "IV": 10.0}  # EN 1991-1-4 Table 4.1


@pytest.mark.parametrize("category", sorted(TERRAIN))
@pytest.mark.parametrize("height", [30.0, 170.0])
def test_the_site_wind_is_en_1991_1_4s(category, height):
    v_b = 26.0
    z0 = TERRAIN[category]
    site = Site(category, z0, v_b, 1.0, 50.0)
    k_r = 0.19 * (z0 / 0.05) ** 0.07  # (4.5)

    def c_r(z):  # (4.4), constant below z_min
        return k_r * math.log(max(z, Z_MIN[category]) / z0)

    u_10 = c_r(10.0) * v_b
    alpha = math.log(c_r(height) / c_r(10.0)) / math.log(height / 10.0)
    sigma_u = k_r * v_b  # (4.7) with k_I = 1
    wind = site_wind(site, height)
    assert wind["k_r"] == pytest.approx(k_r, rel=1e-12)
    assert wind["speed_10"] == pytest.approx(u_10, rel=1e-12)
    assert wind["top_speed"] == pytest.approx(c_r(height) * v_b, rel=1e-12)
    assert wind["alpha"] == pytest.approx(alpha, rel=1e-12)
    # the power law meets the log law at 10 m and at the top
    assert u_10 * (height / 10.0) ** wind["alpha"] == pytest.approx(wind["top_speed"], rel=1e-12)
    # Davenport's variance 6 kappa U_10^2 is sigma_u^2
    assert 6 * wind["kappa"] * u_10**2 == pytest.approx(sigma_u**2, rel=1e-12)


def test_the_site_wind_of_open_country_in_numbers():
    """Terrain II: k_r = 0.19, U_10 = 0.19 ln(200) v_b."""
    wind = site_wind(Site("II", 0.05, 27.0, 10.0, 50.0), 170.0)
    assert wind["k_r"] == pytest.approx(0.19, rel=1e-12)
    assert wind["speed_10"] == pytest.approx(0.19 * math.log(200) * 27, rel=1e-12)
    assert wind["top_speed"] == pytest.approx(0.19 * math.log(3400) * 27, rel=1e-12)
    assert wind["kappa"] == pytest.approx(1 / (6 * math.log(200) ** 2), rel=1e-12)


def hand_c_prob(years, k=0.2, n=0.5):
    p = 1 - math.exp(-1 / years)
    p_ref = 1 - math.exp(-1 / 50)  # the basic wind speed's 50 years by the same Poisson rule
    return ((1 - k * math.log(-math.log(1 - p))) / (1 - k * math.log(-math.log(1 - p_ref)))) ** n


def test_the_probability_factor_is_one_at_fifty_years():
    assert probability_factor(50.0) == pytest.approx(1.0, abs=1e-3)


@pytest.mark.parametrize("years", [1.0, 2.0, 10.0, 100.0, 1000.0])
def test_the_probability_factor_is_en_eq_4_2(years):
    assert probability_factor(years) == pytest.approx(hand_c_prob(years), rel=1e-12)


def test_the_probability_factor_at_ten_years_in_numbers():
    # p = 1 - exp(-1/T) makes -ln(1 - p) = 1/T: sqrt((1 + 0.2 ln 10) / (1 + 0.2 ln 50))
    expected = math.sqrt((1 + 0.2 * math.log(10)) / (1 + 0.2 * math.log(50)))
    assert expected == pytest.approx(0.9052, abs=1e-4)
    assert probability_factor(10.0) == pytest.approx(expected, rel=1e-12)


def test_the_probability_factor_grows_with_the_return_period():
    values = [probability_factor(t) for t in (1, 2, 5, 10, 50, 100, 1000)]
    assert all(b > a for a, b in zip(values[:-1], values[1:], strict=True))


@pytest.mark.parametrize("years", [0.5, 0.0, -10.0, "ten", math.nan])
def test_the_probability_factor_refuses_bad_years(years):
    with pytest.raises(ValueError, match="years"):
        probability_factor(years)
