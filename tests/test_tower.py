"""A tower's mode as the carrier: the cantilever's mode shape, the modal mass and the
effective drag areas, and the return period's factor.

Routes: the mode shape against the beam's boundary conditions and its characteristic
equation (derivatives written out here); the uniform cantilever's modal mass against the
classical m H / 4; power-law shapes against closed forms of both integrals; a tower of
several sections against scipy's adaptive quadrature; the wind model of a tower against
DavenportWind built by hand; EN 1991-1-4's factor against the affine law of its square in
the Gumbel variate.
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from bva_lib.loads import tower as tw
from bva_lib.loads.spectra import DavenportWind

BETA = tw.CANTILEVER_ROOT


def test_the_cantilever_root_and_the_mode_meet_the_beams_conditions():
    assert math.cos(BETA) * math.cosh(BETA) == pytest.approx(-1.0, abs=1e-13)
    # the free end's two conditions give the same shape only at a root: no moment, no shear
    from_moment = (math.cosh(BETA) + math.cos(BETA)) / (math.sinh(BETA) + math.sin(BETA))
    from_shear = (math.sinh(BETA) - math.sin(BETA)) / (math.cosh(BETA) + math.cos(BETA))
    assert from_moment == pytest.approx(from_shear, rel=1e-13)
    # the library's shape: the fourth derivative is beta^4 phi inside (central differences)
    h = 3e-3
    xi = np.linspace(0.1, 0.9, 9)
    weights = (1, -4, 6, -4, 1)
    fourth = (
        sum(c * tw.cantilever_mode(xi + j * h) for j, c in zip(range(-2, 3), weights, strict=True))
        / h**4
    )
    np.testing.assert_allclose(fourth, BETA**4 * tw.cantilever_mode(xi), rtol=0, atol=1e-4)
    # a clamped base and a free top: no curvature at the top (one-sided differences)
    h = 1e-2
    end = tw.cantilever_mode(1 - h * np.arange(3))
    curvature = (end[0] - 2 * end[1] + end[2]) / h**2
    base_curvature = (tw.cantilever_mode(2 * h) - 2 * tw.cantilever_mode(h)) / h**2
    assert abs(curvature) < 0.02 * base_curvature
    assert tw.cantilever_mode(0.0) == 0.0 and tw.cantilever_mode(1.0) == pytest.approx(1.0)
    assert tw.cantilever_mode(1e-3) < 1e-5  # phi ~ xi^2 at the base: no slope
    assert np.all(np.diff(tw.cantilever_mode(np.linspace(0, 1, 101))) > 0)


def uniform(height=170.0, width=10.0, mass=36000.0, drag=0.7, **extra):
    return tw.Tower([height], [width], [mass], [drag], **extra)


def test_a_uniform_cantilever_has_the_classical_modal_mass():
    mode = tw.tower_mode(uniform(), profile_exponent=0.0)
    assert mode.modal_mass == pytest.approx(36000.0 * 170.0 / 4, rel=1e-12)
    with_top = tw.tower_mode(uniform(top_mass=5e5), profile_exponent=0.0)
    assert with_top.modal_mass - mode.modal_mass == pytest.approx(5e5, rel=1e-12)
    area = quad(lambda z: 7.0 * tw.cantilever_mode(z / 170.0), 0, 170.0)[0]
    assert mode.drag_area == pytest.approx(area, rel=1e-12) == mode.plain_drag_area


@pytest.mark.parametrize("k", [1.0, 1.5, 2.0])
@pytest.mark.parametrize("alpha", [0.0, 0.16, 0.3])
def test_power_law_shapes_give_the_closed_forms(k, alpha):
    height, width, mass, drag = 120.0, 4.0, 9000.0, 0.6
    mode = tw.tower_mode(
        uniform(height, width, mass, drag, mode_exponent=k), profile_exponent=alpha
    )
    assert mode.modal_mass == pytest.approx(mass * height / (2 * k + 1), rel=1e-12)
    expected = drag * width * height * (height / 10) ** alpha / (alpha + k + 1)
    assert mode.drag_area == pytest.approx(expected, rel=1e-7)  # z^alpha: not a polynomial
    mean = drag * width * height * (height / 10) ** (2 * alpha) / (2 * alpha + k + 1)
    assert mode.mean_drag_area == pytest.approx(mean, rel=1e-7)


def test_a_tower_of_sections_against_quadrature():
    tower = tw.Tower(
        [40.0, 110.0, 170.0],
        [14.0, 10.0, 6.0],
        [60000.0, 36000.0, 15000.0],
        [0.8, 0.7, 1.2],
        top_mass=2e5,
    )
    mode = tw.tower_mode(tower, profile_exponent=0.16)
    bottoms = (0.0, 40.0, 110.0)
    mass = sum(
        quad(lambda z, m=m: m * tw.cantilever_mode(z / 170) ** 2, a, b)[0]
        for a, b, m in zip(bottoms, tower.tops, tower.masses, strict=True)
    )
    area = sum(
        quad(lambda z, cb=c * w: cb * (z / 10) ** 0.16 * tw.cantilever_mode(z / 170), a, b)[0]
        for a, b, w, c in zip(
            bottoms, tower.tops, tower.widths, tower.drag_coefficients, strict=True
        )
    )
    assert mode.modal_mass == pytest.approx(mass + 2e5, rel=1e-12)
    assert mode.drag_area == pytest.approx(area, rel=1e-10)
    assert tower.height == 170.0
    assert tower.mass == pytest.approx(40 * 60000 + 70 * 36000 + 60 * 15000 + 2e5)
    wind = tw.tower_wind(tower, 25.0, surface_drag=0.015, air_density=1.2, coherent=True)
    assert (wind.mean_speed, wind.air_density, wind.surface_drag) == (25.0, 1.2, 0.015)
    assert wind.drag_area == pytest.approx(area, rel=1e-10)
    assert wind.carrier_mass == pytest.approx(mass + 2e5, rel=1e-12)
    assert isinstance(wind, DavenportWind) and wind.admittance == 1.0


def test_the_profile_raises_the_force_of_a_tall_tower():
    tall = tw.tower_mode(uniform(height=300.0))
    assert tall.drag_area > tall.plain_drag_area * (100 / 10) ** 0.16  # the top's speed counts
    assert tall.mean_drag_area > tall.drag_area


def test_the_return_period_factor_is_en_1991_1_4s():
    assert tw.return_period_factor(50.0) == pytest.approx(1.0, rel=1e-15)

    def gumbel(period):
        return -math.log(-math.log(1 - 1 / period))

    slope = 0.2 / (1 + 0.2 * gumbel(50.0))  # c^2 = 1 + slope (y - y_50), y the Gumbel variate
    for years in (2.0, 10.0, 100.0, 1000.0):
        square = tw.return_period_factor(years) ** 2
        assert square == pytest.approx(1 + slope * (gumbel(years) - gumbel(50.0)), rel=1e-13)
    assert tw.return_period_factor(10.0) < 1 < tw.return_period_factor(100.0)


def test_bad_towers_and_periods_name_the_argument():
    with pytest.raises(ValueError, match="tops must increase"):
        tw.Tower([50.0, 40.0], [1.0, 1.0], [1.0, 1.0], [1.0, 1.0])
    with pytest.raises(ValueError, match="widths needs one value per section"):
        tw.Tower([50.0, 60.0], [1.0], [1.0, 1.0], [1.0, 1.0])
    with pytest.raises(ValueError, match="masses"):
        tw.Tower([50.0], [1.0], [-1.0], [1.0])
    with pytest.raises(ValueError, match="drag_coefficients"):
        tw.Tower([50.0], [1.0], [1.0], [math.nan])
    with pytest.raises(ValueError, match="top_mass"):
        uniform(top_mass=-1.0)
    with pytest.raises(ValueError, match="mode_exponent"):
        uniform(mode_exponent=0.0)
    with pytest.raises(ValueError, match="profile_exponent"):
        tw.tower_mode(uniform(), profile_exponent=1.2)
    with pytest.raises(ValueError, match="tower must be a Tower"):
        tw.tower_mode({"tops": [1.0]})
    with pytest.raises(ValueError, match="mean_speed"):
        tw.tower_wind(uniform(), -3.0)
    with pytest.raises(ValueError, match="years"):
        tw.return_period_factor(1.0)


def en_size_reduction(eta):
    """EN 1991-1-4, (B.7)-(B.8): R(eta) = 1/eta - (1 - exp(-2 eta)) / (2 eta^2)."""
    return 1 / eta - (1 - math.exp(-2 * eta)) / (2 * eta**2)


@pytest.mark.parametrize("n", [1e-4, 2e-3, 0.02, 0.3])
def test_a_uniform_influence_has_en_1991_1_4s_size_reduction(n):
    height, width = 120.0, 8.0
    flat = uniform(height, width, mode_exponent=1e-12)  # phi = 1, and no profile below
    chi = tw.joint_acceptance(flat, profile_exponent=0.0, reduced=[n / 2, n, 2 * n])
    eta_h, eta_b = 9.2 * n * height / 2, 9.2 * n * width / 2  # eta = 4.6 h f / U
    assert chi.values[1] == pytest.approx(
        en_size_reduction(eta_h) * en_size_reduction(eta_b), rel=1e-9
    )


def test_the_joint_acceptance_of_a_cantilever_against_double_quadrature():
    from scipy.integrate import dblquad

    height = 170.0
    slim = uniform(height, 1e-4)  # no reduction across the width
    reduced = np.array([1e-3, 6e-3, 3e-2])
    chi = tw.joint_acceptance(slim, reduced=reduced)

    def c(z):
        return (z / 10) ** 0.16 * tw.cantilever_mode(z / height)

    for n, value in zip(reduced, chi.values, strict=True):

        def integrand(z2, z1, n=n):  # z2 below z1: one triangle, smooth
            mean = ((z1 / 10) ** 0.16 + (z2 / 10) ** 0.16) / 2
            return c(z1) * c(z2) * math.exp(-9.2 * n * (z1 - z2) / mean)

        twice = 2 * dblquad(integrand, 0, height, 0, lambda z1: z1, epsabs=0, epsrel=1e-9)[0]
        full = quad(c, 0, height)[0] ** 2
        assert value == pytest.approx(twice / full, rel=2e-4)  # strips of H / 200


def test_the_joint_acceptance_between_and_beyond_its_table():
    chi = tw.joint_acceptance(uniform())
    assert chi.at(0.0) == 1.0
    n = np.geomspace(1e-7, 1.0, 400)
    values = chi.at(n)
    assert np.all(np.diff(values) < 0) and np.all(values > 0) and values[0] > 0.9999
    last = chi.reduced[-1]
    np.testing.assert_allclose(chi.at(chi.reduced), chi.values, rtol=1e-12)
    wide = np.geomspace(1e-9, 1e3, 500)  # below, inside and beyond the table
    one_by_one = [chi.at(float(v)) for v in wide]  # the scalar path of the spectral integral
    np.testing.assert_allclose(one_by_one, chi.at(wide), rtol=1e-13)
    with pytest.raises(ValueError, match="reduced"):
        chi.at(-0.1)
    with pytest.raises(ValueError, match="reduced"):
        chi.at(np.array([0.1, -0.1]))
    with pytest.raises(ValueError, match="values"):
        tw.JointAcceptance(np.array([0.1, 0.2]), np.array([0.5, 1.5]), 9.2)
    # beyond the table the power law of its end, 1 / n^2 (small gusts both ways)
    far = tw.joint_acceptance(uniform(), reduced=[last, 10 * last, 100 * last])
    assert chi.at(100 * last) == pytest.approx(far.values[2], rel=0.01)
    assert far.values[2] / far.values[1] == pytest.approx(0.01, rel=0.01)
    with pytest.raises(ValueError, match="at least two increasing"):
        tw.joint_acceptance(uniform(), reduced=[0.1])


def test_the_joint_acceptance_of_two_sections_counts_each_width_and_drag_once():
    from scipy.integrate import dblquad

    # narrow sections (no reduction across them) of different widths and drag coefficients
    tower = tw.Tower([60.0, 150.0], [3e-4, 1e-4], [9000.0, 5000.0], [1.2, 0.6])
    n = 4e-3
    (value,) = tw.joint_acceptance(tower, reduced=[n, 2 * n]).values[:1]

    def c(z):  # C_D b (z/10)^alpha phi, section by section
        drag = np.where(z < 60.0, 1.2 * 3e-4, 0.6 * 1e-4)
        return drag * (z / 10) ** 0.16 * tw.cantilever_mode(z / 150.0)

    def kernel(z2, z1):
        mean = ((z1 / 10) ** 0.16 + (z2 / 10) ** 0.16) / 2
        return c(z1) * c(z2) * math.exp(-9.2 * n * abs(z1 - z2) / mean)

    options = {"epsabs": 0, "epsrel": 1e-9}
    lower = dblquad(kernel, 0, 60, 0, lambda z1: z1, **options)[0]
    across = dblquad(kernel, 60, 150, 0, 60, **options)[0]
    upper = dblquad(kernel, 60, 150, 60, lambda z1: z1, **options)[0]
    full = (quad(c, 0, 60)[0] + quad(c, 60, 150)[0]) ** 2
    assert value == pytest.approx(2 * (lower + across + upper) / full, rel=3e-4)


def test_a_tower_wind_takes_the_acceptance_at_each_frequency():
    import pickle

    from bva_lib import PAPER
    from bva_lib.loads.spectra import wind_force_spectrum, wind_variances

    height, width, speed = 150.0, 8.0, 24.0
    flat = uniform(height, width, mode_exponent=1e-12)  # a uniform influence, no profile
    reduced = tw.tower_wind(flat, speed, profile_exponent=0.0)
    coherent = tw.tower_wind(flat, speed, profile_exponent=0.0, coherent=True)
    for f in (0.05, 0.2, 1.0):  # Hz
        omega = 2 * math.pi * f
        ratio = wind_force_spectrum(reduced, omega) / wind_force_spectrum(coherent, omega)
        eta_h, eta_b = 4.6 * height * f / speed, 4.6 * width * f / speed
        expected = en_size_reduction(eta_h) * en_size_reduction(eta_b)
        assert ratio == pytest.approx(expected, rel=1e-5)  # PCHIP between the table points
    assert wind_variances(PAPER, reduced)["x"] < wind_variances(PAPER, coherent)["x"]
    tall = tw.tower_wind(uniform(), 24.0)
    mode = tw.tower_mode(uniform())
    # the mean of rho C_D b (U(z) + u)^2 / 2 over the height, with the mode shape: the
    # gusts' variance 6 kappa U_10^2 is the same at every height, U(z) grows as a power law
    sigma_sq = 6 * 0.005 * 24.0**2
    drag = quad(
        lambda z: (
            0.7
            * 10.0
            * ((24.0 * (z / 10) ** 0.16) ** 2 + sigma_sq)
            * tw.cantilever_mode(z / 170.0)
        ),
        0.0,
        170.0,
        epsrel=1e-12,
        limit=200,
    )[0]
    mass = quad(lambda z: 36000.0 * tw.cantilever_mode(z / 170.0) ** 2, 0.0, 170.0)[0]
    assert tall.mean_force == pytest.approx(1.25 * drag / (2 * mass), rel=1e-9)
    lumped = 1.25 * mode.mean_drag_area * (24.0**2 + sigma_sq) / (2 * mode.modal_mass)
    assert tall.mean_force < lumped / 1.01  # the gusts' variance taken with U's growth
    again = pickle.loads(pickle.dumps(tall))  # for a process pool
    assert again.admittance.at(0.01) == tall.admittance.at(0.01)
    with pytest.raises(ValueError, match="decay"):
        tw.joint_acceptance(flat, decay=0.0)
    with pytest.raises(ValueError, match="increasing"):
        tw.joint_acceptance(flat, reduced=[0.1, 0.01])
    with pytest.raises(ValueError, match="mean_drag_area"):
        DavenportWind(20.0, 10.0, 1e5, mean_drag_area=-1.0)
