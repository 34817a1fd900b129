"""The damping a ball absorber adds (bva_lib.design.added_damping): the bare mode's exact
peak, the linear limit, an independent dense-grid peak, and the nonlinear model's force."""

import dataclasses
import math

import numpy as np
import pytest

from bva_lib import PAPER, G, linear_amplitude
from bva_lib.design import added_damping
from bva_lib.design.nonlinear_tuning import nonlinear_peak


def bare_peak(force, omega0, zeta):
    """The exact largest amplitude of a bare SDOF mode, f0 / (omega0^2 2 zeta sqrt(1-zeta^2))."""
    return force / (omega0**2 * 2 * zeta * math.sqrt(1 - zeta**2))


def zeta_from_grid_peak(force, omega0, peak):
    """2 zeta sqrt(1 - zeta^2) = s solved as the smaller root of a quadratic in zeta^2."""
    s = force / (omega0**2 * peak)
    return math.sqrt((1 - math.sqrt(1 - s * s)) / 2)


# ------------------------------------------------------------- damping_from_peak


@pytest.mark.parametrize("zeta", [0.001, 0.02, 0.1, 0.3, 0.6])
def test_the_bare_modes_exact_peak_gives_its_damping_back(zeta):
    force, omega0 = 0.3, 1.7
    peak = bare_peak(force, omega0, zeta)
    assert added_damping.damping_from_peak(force, omega0, peak) == pytest.approx(zeta, rel=1e-10)


def test_the_bare_modes_peak_on_a_dense_grid():
    """The peak found on a grid of the SDOF transfer function, not from the formula."""
    force, omega0, zeta = 0.05, 2.0, 0.02
    w = np.linspace(0.5 * omega0, 1.5 * omega0, 2_000_001)
    x = force / np.sqrt((omega0**2 - w**2) ** 2 + (2 * zeta * omega0 * w) ** 2)
    found = added_damping.damping_from_peak(force, omega0, float(x.max()))
    assert found == pytest.approx(0.02, rel=1e-6)


@pytest.mark.parametrize(
    "args, name",
    [
        ((0.0, 1.0, 1.0), "force"),
        ((-1.0, 1.0, 1.0), "force"),
        ((1.0, 0.0, 1.0), "omega0"),
        ((1.0, 1.0, 0.5), "peak"),  # below the static deflection f0 / omega0^2 = 1
        ((1.0, 1.0, 1.0), "peak"),  # equal to it: no dynamic amplification
        ((1.0, 1.0, "big"), "peak"),
    ],
)
def test_damping_from_peak_refuses_bad_inputs(args, name):
    with pytest.raises(ValueError, match=name):
        added_damping.damping_from_peak(*args)


# ------------------------------------------------------------- the linear model


def test_a_tiny_ball_leaves_the_carriers_own_damping():
    tiny = dataclasses.replace(PAPER, nu=1e-6)
    assert added_damping.linear_damping(tiny) == pytest.approx(PAPER.n_x / PAPER.omega0, rel=1e-3)


@pytest.mark.parametrize("nu", [0.01, 0.05, 0.1])
def test_the_linear_damping_against_a_dense_frequency_grid(nu):
    params = dataclasses.replace(PAPER, nu=nu, f0=1.0)
    w = np.linspace(0.5 * params.omega0, 2.0 * params.omega0, 600_001)
    peak = float(np.max(linear_amplitude(params, w)))
    expected = zeta_from_grid_peak(1.0, params.omega0, peak)
    assert added_damping.linear_damping(params) == pytest.approx(expected, rel=1e-6)
    # the ball adds damping to the carrier's own
    assert added_damping.linear_damping(params) > params.n_x / params.omega0


def test_the_linear_damping_does_not_depend_on_the_force():
    a = added_damping.linear_damping(dataclasses.replace(PAPER, f0=0.001))
    b = added_damping.linear_damping(dataclasses.replace(PAPER, f0=2.0))
    assert a == pytest.approx(b, rel=1e-12)


# ------------------------------------------------------------- the nonlinear model


def test_a_small_amplitude_gives_the_linear_damping():
    result = added_damping.equivalent_damping(PAPER, 1e-3)
    assert result.status == "ok"
    assert result.damping_ratio == pytest.approx(added_damping.linear_damping(PAPER), rel=1e-3)
    # and its force is the linear model's for that amplitude
    zeta = added_damping.linear_damping(PAPER)
    linear_force = 1e-3 * PAPER.omega0**2 * 2 * zeta * math.sqrt(1 - zeta**2)
    assert result.force == pytest.approx(linear_force, rel=1e-3)


@pytest.mark.parametrize("amplitude", [0.05, 0.5, 2.0])
def test_the_force_returned_reproduces_the_amplitude(amplitude):
    result = added_damping.equivalent_damping(PAPER, amplitude)
    assert result.status == "ok", result.message
    assert result.amplitude == amplitude
    peak = nonlinear_peak(dataclasses.replace(PAPER, f0=result.force)).peak
    assert peak == pytest.approx(amplitude, rel=2e-3)
    # and the damping is the bare mode's that reaches that peak under that force
    assert result.damping_ratio == pytest.approx(
        zeta_from_grid_peak(result.force, PAPER.omega0, amplitude), rel=5e-3
    )


def test_the_papers_force_for_the_papers_nonlinear_peak():
    """The paper's system at 0.03 g peaks at 1.3913 m on the nonlinear model: the force
    for that amplitude is 0.03 g back."""
    assert nonlinear_peak(PAPER).peak == pytest.approx(1.3913, abs=1e-4)
    result = added_damping.equivalent_damping(PAPER, 1.3913)
    assert result.status == "ok"
    assert result.force == pytest.approx(0.03 * 9.81, rel=1e-3)
    assert result.force == pytest.approx(0.03 * G, rel=1e-3)
    # the ball's swing softens it: less damping than the linear model's at that amplitude
    assert result.damping_ratio < added_damping.linear_damping(PAPER)


@pytest.mark.parametrize("amplitude", [0.0, -1.0, math.inf, "far"])
def test_equivalent_damping_refuses_a_bad_amplitude(amplitude):
    with pytest.raises(ValueError, match="amplitude"):
        added_damping.equivalent_damping(PAPER, amplitude)


def test_no_ball_is_refused():
    with pytest.raises(ValueError):
        added_damping.equivalent_damping(dataclasses.replace(PAPER, nu=0.0), 0.1)
    with pytest.raises(ValueError):
        added_damping.damping_curve(dataclasses.replace(PAPER, nu=0.0))


# ------------------------------------------------------------- the curve


@pytest.fixture(scope="module")
def curve():
    return added_damping.damping_curve(PAPER)


def test_the_curve_is_linear_valued_at_the_smallest_amplitudes(curve):
    linear = added_damping.linear_damping(PAPER)
    assert np.all(np.diff(curve.amplitude) > 0)
    assert curve.damping_ratio[0] == pytest.approx(linear, rel=1e-5)
    assert curve.at(0.5 * curve.amplitude[0]) == pytest.approx(linear, rel=1e-5)
    assert curve.at(1e-9) == curve.damping_ratio[0]
    # every point is the bare mode's damping for its own force and peak
    for a, zeta, force in zip(curve.amplitude, curve.damping_ratio, curve.force, strict=True):
        assert zeta == pytest.approx(zeta_from_grid_peak(force, PAPER.omega0, a), rel=1e-9)


def test_the_curve_agrees_with_equivalent_damping_at_its_amplitudes(curve):
    for k in (4, 12, 20, 26, len(curve.amplitude) - 2):
        exact = added_damping.equivalent_damping(PAPER, float(curve.amplitude[k]))
        assert exact.status == "ok"
        assert curve.at(float(curve.amplitude[k])) == pytest.approx(
            exact.damping_ratio, rel=1e-3
        ), curve.amplitude[k]


def test_the_curve_interpolates_equivalent_damping_between_its_points(curve):
    """Between the default ladder's points, where zeta_eq still bends gently (below
    0.3 m for the paper's system; near 1 m the 36-force ladder is 0.6 % off)."""
    for k in (8, 16, 22):
        between = math.sqrt(curve.amplitude[k] * curve.amplitude[k + 1])
        exact = added_damping.equivalent_damping(PAPER, between)
        assert exact.status == "ok"
        assert curve.at(between) == pytest.approx(exact.damping_ratio, rel=1e-3), between


def test_the_curve_is_nan_beyond_its_largest(curve):
    assert math.isnan(curve.at(1.001 * curve.largest))
    assert curve.largest == curve.amplitude[-1]


def test_the_curves_largest_is_at_the_domains_edge(curve):
    """Its last force is inside the domain and one 1 % larger leaves it (the ladder's
    refinement), and an amplitude just below the largest is still reached."""
    last = curve.force[np.argmax(curve.amplitude)]
    inside = nonlinear_peak(dataclasses.replace(PAPER, f0=float(last)), None, 41)
    assert inside.status == "ok"
    outside = nonlinear_peak(dataclasses.replace(PAPER, f0=1.01 * float(last)), None, 41)
    assert outside.status == "left_domain"
    assert added_damping.equivalent_damping(PAPER, 0.99 * curve.largest).status == "ok"


def test_an_amplitude_past_the_domains_edge_is_left_domain(curve):
    amplitude = 1.05 * curve.largest
    result = added_damping.equivalent_damping(PAPER, amplitude)
    if result.status == "ok":  # then it must have reached the amplitude it reports
        peak = nonlinear_peak(dataclasses.replace(PAPER, f0=result.force), None, 41).peak
        assert peak == pytest.approx(amplitude, rel=1e-3)
    else:
        assert result.status == "left_domain"
        assert math.isnan(result.damping_ratio)
