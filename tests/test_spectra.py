"""Ground motion: the linear base-excitation responses against independent routes."""

import dataclasses
import math

import numpy as np
import pytest
from reference import OTHER

from bva_lib import PAPER, bare_carrier, linear_response
from bva_lib.dynamics.model import state_space
from bva_lib.linear.optimal import equivalent_tmd
from bva_lib.loads import spectra as loads

FIRM = loads.KanaiTajimi(s0=0.01, omega_g=15.6, zeta_g=0.6)  # firm soil
SOFT = loads.KanaiTajimi(s0=0.02, omega_g=1.5, zeta_g=0.2)  # soft soil near the tower's mode


def _tmd_under_base_excitation(params, omega):
    """The primary's displacement relative to the ground of the equivalent tuned mass
    damper, per unit harmonic ground acceleration, written out here:

        u'' + 2 zp wp u' + wp^2 u - mu (2 za wa v' + wa^2 v) = -a_g
        v'' + 2 za wa v' + wa^2 v = -(u'' + a_g)      (v: absorber relative to primary)
    """
    t = equivalent_tmd(params)
    wp, wa = t.primary_frequency, t.frequency_ratio * t.primary_frequency
    zp, za, mu = t.primary_damping, t.absorber_damping, t.mass_ratio
    out = []
    for w in np.atleast_1d(omega):
        primary = wp**2 - w**2 + 2j * zp * wp * w
        absorber = wa**2 - w**2 + 2j * za * wa * w
        spring = wa**2 + 2j * za * wa * w
        matrix = np.array([[primary, -mu * spring], [-(w**2), absorber]])
        out.append(np.linalg.solve(matrix, [-1.0, -1.0])[0])
    return np.array(out)


@pytest.mark.parametrize("params", [PAPER, OTHER], ids=["paper", "other"])
def test_base_transfer_is_that_of_the_equivalent_tuned_mass_damper(params):
    omega = np.linspace(0.0, 3.0 * params.omega0, 301)
    got = loads.base_transfer(params, omega)
    np.testing.assert_allclose(
        got["x"], _tmd_under_base_excitation(params, omega), rtol=1e-11, atol=1e-14
    )
    np.testing.assert_allclose(got["absolute_acceleration"], 1 - omega**2 * got["x"])


def test_base_transfer_static_limit():
    # at omega = 0 the ground's steady acceleration is carried by the springs: the whole
    # mass (1 + nu) M on the carrier's spring, the ball tilted until g eta = a_g
    got = loads.base_transfer(PAPER, [0.0])
    assert got["x"][0] == pytest.approx(-(1 + PAPER.nu) / PAPER.omega0**2, rel=1e-13)
    assert got["eta"][0] == pytest.approx(1 / PAPER.g, rel=1e-13)
    assert got["absolute_acceleration"][0] == pytest.approx(1.0)


@pytest.mark.parametrize("spectrum", [FIRM, SOFT], ids=["firm", "soft"])
@pytest.mark.parametrize("params", [PAPER, OTHER], ids=["paper", "other"])
def test_spectral_integral_and_lyapunov_equation_agree(params, spectrum):
    exact = loads.lyapunov_variances(params, spectrum)
    integrated = loads.spectral_variances(params, spectrum)
    assert set(exact) == set(integrated) == set(loads.RESPONSES)
    for name in loads.RESPONSES:
        assert exact[name] > 0
        assert integrated[name] == pytest.approx(exact[name], rel=1e-8), name


def test_white_noise_is_the_limit_of_a_stiff_soil():
    # a soil filter far above the structure passes the bedrock's noise unchanged
    stiff = loads.KanaiTajimi(s0=0.01, omega_g=2000.0, zeta_g=0.7)
    got = loads.lyapunov_variances(PAPER, stiff)["x"]
    assert got == pytest.approx(loads.white_noise_variance(PAPER, 0.01), rel=1e-5)


@pytest.mark.parametrize("nu", [0.05, 0.15])
def test_base_h2_tuning_of_an_undamped_carrier_is_warburtons(nu):
    params = dataclasses.replace(PAPER, n_x=0.0, nu=nu)
    rbar, n_eta = loads.base_h2_tuning(params)
    tmd = equivalent_tmd(dataclasses.replace(params, rbar=rbar, n_eta=n_eta))
    mu = tmd.mass_ratio
    # Warburton (1982), base acceleration, white noise, least primary displacement
    f_opt = math.sqrt(1 - mu / 2) / (1 + mu)
    zeta_opt = math.sqrt(mu * (1 - mu / 4) / (4 * (1 + mu) * (1 - mu / 2)))
    assert tmd.frequency_ratio == pytest.approx(f_opt, rel=1e-7)
    assert tmd.absorber_damping == pytest.approx(zeta_opt, rel=1e-6)
    # and it is not the optimum for a harmonic force (Den Hartog's frequency ratio)
    assert abs(tmd.frequency_ratio - 1 / (1 + mu)) > 1e-3


def test_kanai_tajimi_spectrum():
    omega = np.array([0.0, FIRM.omega_g, 1e6])
    got = loads.kanai_tajimi(FIRM, omega)
    z = FIRM.zeta_g
    assert got[0] == pytest.approx(FIRM.s0)
    assert got[1] == pytest.approx(FIRM.s0 * (1 + 4 * z**2) / (4 * z**2))
    assert got[2] < 1e-6 * FIRM.s0


@pytest.mark.parametrize("spectrum", [FIRM, SOFT], ids=["firm", "soft"])
def test_kanai_tajimi_variance_is_the_spectrums_integral(spectrum):
    from scipy.integrate import quad

    def density(w):
        return float(loads.kanai_tajimi(spectrum, [w])[0])

    parts = [(0.0, spectrum.omega_g), (spectrum.omega_g, math.inf)]
    total = sum(quad(density, a, b, limit=500, epsrel=1e-12)[0] for a, b in parts)
    assert spectrum.variance == pytest.approx(total, rel=1e-9)
    scaled = loads.KanaiTajimi.with_rms(1.5, spectrum.omega_g, spectrum.zeta_g)
    assert math.sqrt(scaled.variance) == pytest.approx(1.5, rel=1e-14)
    with pytest.raises(ValueError, match="rms"):
        loads.KanaiTajimi.with_rms(0.0, spectrum.omega_g, spectrum.zeta_g)


@pytest.mark.parametrize(
    ("arguments", "name"),
    [
        ({"s0": -1.0, "omega_g": 15.6, "zeta_g": 0.6}, "s0"),
        ({"s0": 0.01, "omega_g": 0.0, "zeta_g": 0.6}, "omega_g"),
        ({"s0": 0.01, "omega_g": math.nan, "zeta_g": 0.6}, "omega_g"),
        ({"s0": 0.01, "omega_g": 15.6, "zeta_g": 0.0}, "zeta_g"),
        ({"s0": 0.01, "omega_g": 15.6, "zeta_g": 1.5}, "zeta_g"),
    ],
)
def test_bad_spectra_are_refused(arguments, name):
    with pytest.raises(ValueError, match=name):
        loads.KanaiTajimi(**arguments)


def test_bad_frequencies_and_undamped_structures_are_refused():
    with pytest.raises(ValueError, match="omega"):
        loads.base_transfer(PAPER, [-1.0])
    with pytest.raises(ValueError, match="s0"):
        loads.white_noise_variance(PAPER, 0.0)
    for undamped in (
        dataclasses.replace(PAPER, n_x=0.0, n_eta=0.0),
        dataclasses.replace(PAPER, nu=0.0, n_eta=0.0),  # the ball's mode
        dataclasses.replace(PAPER, nu=0.0, n_x=0.0),
    ):
        for call in (
            lambda p=undamped: loads.lyapunov_variances(p, FIRM),
            lambda p=undamped: loads.white_noise_variance(p),
        ):
            with pytest.raises(ValueError, match="undamped mode"):
                call()


@pytest.mark.parametrize("params", [PAPER, OTHER], ids=["paper", "other"])
def test_modes_are_those_of_the_equivalent_tuned_mass_damper(params):
    # the eigenvalues of the damper's free vibration, written out here:
    # [1 0; 1 1] (u'', v'') + C (u', v') + K (u, v) = 0
    t = equivalent_tmd(params)
    wp, wa = t.primary_frequency, t.frequency_ratio * t.primary_frequency
    zp, za, mu = t.primary_damping, t.absorber_damping, t.mass_ratio
    mass = np.array([[1.0, 0.0], [1.0, 1.0]])
    damping = np.array([[2 * zp * wp, -2 * mu * za * wa], [0.0, 2 * za * wa]])
    stiffness = np.array([[wp**2, -mu * wa**2], [0.0, wa**2]])
    inverse = np.linalg.inv(mass)
    a = np.block([[np.zeros((2, 2)), np.eye(2)], [-inverse @ stiffness, -inverse @ damping]])
    want = sorted((v for v in np.linalg.eigvals(a) if v.imag > 0), key=abs)
    modes = loads.modal_damping(params)
    assert len(modes) == 2
    for mode, value in zip(modes, want, strict=True):
        assert mode.frequency == pytest.approx(abs(value), rel=1e-12)
        assert mode.damped_frequency == pytest.approx(value.imag, rel=1e-12)
        assert mode.damping_ratio == pytest.approx(-value.real / abs(value), rel=1e-10)
        # the decrement of a free decay in the mode: ln of successive peaks of e^(lambda t)
        period = 2 * math.pi / value.imag
        assert mode.log_decrement == pytest.approx(-value.real * period, rel=1e-10)


def test_the_ball_adds_damping_to_the_carriers_mode():
    bare = loads.modal_damping(dataclasses.replace(PAPER, nu=0.0))
    # uncoupled: the carrier's own mode at omega0 with n_x / omega0, and the ball's
    carrier = min(bare, key=lambda m: abs(m.frequency - PAPER.omega0))
    assert carrier.frequency == pytest.approx(PAPER.omega0, rel=1e-12)
    assert carrier.damping_ratio == pytest.approx(PAPER.n_x / PAPER.omega0, rel=1e-12)
    tuned = loads.modal_damping(PAPER)
    assert all(m.damping_ratio > 2.5 * carrier.damping_ratio for m in tuned)


WIND = loads.DavenportWind(mean_speed=25.0, drag_area=30.0, carrier_mass=2e5)


def test_davenports_gust_spectrum_has_the_variance_6_kappa_u_squared():
    from scipy.integrate import quad

    for wind in (WIND, loads.DavenportWind(12.0, 10.0, 5e4, surface_drag=0.015)):
        total = quad(
            lambda w, wind=wind: loads.davenport_spectrum(wind, [w])[0],
            0,
            np.inf,
            limit=400,
            epsrel=1e-11,
        )[0]
        assert total == pytest.approx(6 * wind.surface_drag * wind.mean_speed**2, rel=1e-8)
        assert wind.gust_variance == pytest.approx(total, rel=1e-8)
    # the mean of the quasi-steady drag rho C_D A (U + u)^2 / 2 per carrier mass
    assert WIND.mean_force == pytest.approx(1.25 * 30.0 * (25.0**2 + 6 * 0.005 * 25.0**2) / 4e5)


def test_wind_variances_of_a_bare_carrier_by_a_second_integration():
    # the carrier alone, its transfer and the force's spectrum written out here, integrated
    # on a logarithmic grid (with the acceleration's omega^(-5/3) tail added in closed form)
    bare = bare_carrier(PAPER)
    w = np.geomspace(1e-6, 1e4, 400001)
    h = 1 / (bare.omega0**2 - w**2 + 2j * bare.n_x * w)
    u, kappa = WIND.mean_speed, WIND.surface_drag
    x = 1200 * w / (2 * np.pi) / u
    gust = 4 * kappa * u**2 * x * (1200 / u) / (1 + x**2) ** (4 / 3) / (2 * np.pi)
    force = (1.25 * 30.0 * u / 2e5) ** 2 * gust
    got = loads.wind_variances(bare, WIND)
    assert got["x"] == pytest.approx(np.trapezoid(abs(h) ** 2 * force, w), rel=1e-5)
    acceleration = abs(w**2 * h) ** 2 * force
    tail = acceleration[-1] * w[-1] * 3 / 2  # the integral of c omega^(-5/3) beyond w[-1]
    assert got["absolute_acceleration"] == pytest.approx(
        np.trapezoid(acceleration, w) + tail, rel=1e-4
    )


@pytest.mark.parametrize("params", [PAPER, OTHER], ids=["paper", "other"])
def test_force_transfer_is_the_linear_afcs(params):
    omega = np.linspace(0.0, 3 * params.omega0, 61)
    x, eta = linear_response(dataclasses.replace(params, f0=1.0), omega)
    got = loads.force_transfer(params, omega)
    np.testing.assert_allclose(got["x"], x, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(got["eta"], eta, rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("params", [PAPER, OTHER], ids=["paper", "other"])
def test_the_spectral_integral_of_a_white_force_is_the_lyapunov_variance(params):
    # the integration behind wind_variances, for a flat spectrum, against the covariance
    # of the state-space form (white noise of one-sided intensity s0: intensity pi s0)
    from scipy.linalg import solve_continuous_lyapunov

    s0 = 0.01
    got = loads._integrated_variances(params, False, lambda w: s0, [], 1e-10, names=("x", "eta"))
    a, b = state_space(params)
    covariance = solve_continuous_lyapunov(a, -math.pi * s0 * (b @ b.T))
    assert got["x"] == pytest.approx(covariance[0, 0], rel=1e-8)
    assert got["eta"] == pytest.approx(covariance[1, 1], rel=1e-8)


@pytest.mark.parametrize("params", [PAPER, OTHER], ids=["paper", "other"])
def test_the_integrations_transfer_is_the_transfer_functions(params):
    # the variance of a narrow band of white input, integrated, against the transfer
    # functions' squares at its centre times its width
    for ground, transfer in ((True, loads.base_transfer), (False, loads.force_transfer)):
        for w in (0.3, params.omega0, 2.7):
            band = (w * (1 - 1e-7), w * (1 + 1e-7))

            def density(v, band=band):
                return 1.0 if band[0] <= v <= band[1] else 0.0

            got = loads._integrated_variances(params, ground, density, list(band), 1e-12)
            exact = transfer(params, [w])
            for name, value in got.items():
                expected = abs(exact[name][0]) ** 2 * (band[1] - band[0])
                assert value == pytest.approx(expected, rel=1e-6), (ground, w, name)


def test_the_tuned_ball_calms_the_buffeted_carrier():
    with_ball = loads.wind_variances(PAPER, WIND)
    bare = loads.wind_variances(bare_carrier(PAPER), WIND)
    assert all(v > 0 for v in with_ball.values())
    assert with_ball["x"] < 0.5 * bare["x"]
    assert with_ball["absolute_acceleration"] < 0.6 * bare["absolute_acceleration"]


@pytest.mark.parametrize(
    ("arguments", "name"),
    [
        ({"mean_speed": -5.0}, "mean_speed"),
        ({"drag_area": 0.0}, "drag_area"),
        ({"carrier_mass": math.inf}, "carrier_mass"),
        ({"surface_drag": 0.2}, "surface_drag"),
        ({"surface_drag": 0.0}, "surface_drag"),
        ({"admittance": 0.0}, "admittance"),
        ({"admittance": 1.5}, "admittance"),
        ({"mean_speed": "fast"}, "mean_speed"),
        ({"air_density": -1.0}, "air_density"),
    ],
)
def test_bad_winds_are_refused(arguments, name):
    given = {"mean_speed": 25.0, "drag_area": 30.0, "carrier_mass": 2e5} | arguments
    with pytest.raises(ValueError, match=name):
        loads.DavenportWind(**given)


def test_rices_rate_comes_from_the_responses_own_spectral_moments():
    """nu_0 = sqrt(m2/m0) / (2 pi) against a plain Riemann sum of omega^2 |H|^2 S on a fine
    grid, for the displacement and, with a tower's joint acceptance, the acceleration."""
    from bva_lib.loads import tower as tw

    shaft = tw.Tower([170.0], [10.0], [36000.0], [0.7])
    wind = tw.tower_wind(shaft, 24.0)
    # the acceleration's spectrum falls like omega^(-5/3) beyond the joint acceptance's
    # knee, so its second moment converges slowly: the grid reaches 6000 rad/s
    omega = np.geomspace(1e-5, 6000.0, 2_000_001)
    for response, tolerance in (("x", 1e-6), ("absolute_acceleration", 2e-3)):
        weights = np.abs(loads.force_transfer(PAPER, omega)[response]) ** 2
        weights = weights * loads.wind_force_spectrum(wind, omega)
        m0, m2 = np.trapezoid(weights, omega), np.trapezoid(omega**2 * weights, omega)
        expected = math.sqrt(m2 / m0) / (2 * math.pi)
        rate = loads.upcrossing_rate(PAPER, wind, response)
        assert rate == pytest.approx(expected, rel=tolerance)
    # the mode's frequency is not the rate: the peak factor differs by a fraction of a percent
    mode_rate = PAPER.omega0 / (2 * math.pi)
    rice = loads.upcrossing_rate(PAPER, wind)
    assert rice != pytest.approx(mode_rate, rel=1e-3)
    ratio = loads.peak_factor(rice, 600.0) / loads.peak_factor(mode_rate, 600.0)
    assert 1.0 < ratio < 1.05
    with pytest.raises(ValueError, match="diverges"):
        loads.upcrossing_rate(PAPER, WIND)  # a constant admittance
    assert set(loads.wind_moments(PAPER, WIND, 0)) == set(loads.RESPONSES)
