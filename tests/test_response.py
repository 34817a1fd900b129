"""Harmonic balance, continuation, stability, extremes (bva_lib.rolling.response).

Against independent routes: brute force, the linear AFC, integrated monodromies.
"""

import dataclasses
import math

import numpy as np
import pytest
from reference import OTHER, brute_force
from scipy.integrate import solve_ivp

from bva_lib import (
    PAPER,
    frequency_response,
    linear_amplitude,
    response_extreme,
    rhs,
    steady_state,
)
from bva_lib.rolling.response import BallHarmonicBalance as HarmonicBalance
from bva_lib.rolling.response import branch as continuation

# a lightly damped absorber whose response folds over near omega = 1.11 rad/s
FOLDING = dataclasses.replace(PAPER, n_eta=0.03, f0=0.02 * 9.81)


@pytest.mark.parametrize(
    ("params", "omegas"),
    [(PAPER, [1.05, 1.2, 1.3641441, 1.55]), (OTHER, [1.8, 2.15, 2.5])],
)
@pytest.mark.slow
def test_frequency_response_agrees_with_brute_force(params, omegas):
    response = frequency_response(params, omegas)
    assert response.valid.all() and response.stable.all() and not response.coexisting.any()
    for i, omega in enumerate(omegas):
        amplitude, mu_max, normal_min, _ = brute_force(params, omega, periods=400)
        assert response.x_amplitude[i] == pytest.approx(amplitude, rel=1e-4)
        assert response.mu_max[i] == pytest.approx(mu_max, rel=1e-4)
        assert response.normal_min[i] == pytest.approx(normal_min, rel=1e-4)


def test_frequency_response_agrees_with_steady_state():
    omegas = [1.1, 1.25, 1.33, 1.45]
    response = frequency_response(PAPER, omegas)
    for i, omega in enumerate(omegas):
        s = steady_state(PAPER, omega, tol=1e-9)
        assert response.x_amplitude[i] == pytest.approx(s.x_amplitude, rel=1e-6)
        assert response.eta_amplitude[i] == pytest.approx(s.eta_amplitude, rel=1e-6)
        assert response.mu_max[i] == pytest.approx(s.mu_max, rel=1e-6)
        assert response.normal_min[i] == pytest.approx(s.normal_min, rel=1e-6)


def test_small_force_limit_is_the_linear_afc():
    weak = dataclasses.replace(PAPER, f0=0.0005 * 9.81)
    omega = np.linspace(0.9, 1.7, 41)
    response = frequency_response(weak, omega)
    np.testing.assert_allclose(response.x_amplitude, linear_amplitude(weak, omega), rtol=1e-3)


def test_harmonic_balance_jacobian_by_finite_differences():
    hb = HarmonicBalance(OTHER)
    z = hb.linear_guess(2.1) + np.random.default_rng(0).normal(scale=0.01, size=2 * hb.nc)
    _, J, dR = hb.residual(z, 2.1, jacobian=True)
    h = 1e-6
    J_fd = np.array(
        [
            (hb.residual(z + h * e, 2.1) - hb.residual(z - h * e, 2.1)) / (2 * h)
            for e in np.eye(len(z))
        ]
    ).T
    np.testing.assert_allclose(J, J_fd, atol=1e-7)
    np.testing.assert_allclose(
        dR, (hb.residual(z, 2.1 + h) - hb.residual(z, 2.1 - h)) / (2 * h), atol=1e-7
    )


@pytest.mark.parametrize(("params", "omega"), [(PAPER, 1.3641441), (OTHER, 2.0)])
def test_floquet_multipliers_against_integrated_monodromy(params, omega):
    hb = HarmonicBalance(params)
    solved = hb.solve(omega, hb.linear_guess(omega))
    assert solved.ok, solved.message
    z = solved.x
    orbit = hb.orbit(z, omega)
    # the state at phase 0 from the Fourier series, then the flow's Jacobian by finite differences
    cx, ce = z[: hb.nc], z[hb.nc :]
    b0, db0 = hb.basis(0.0), hb.basis(0.0) @ hb.D
    y0 = np.array([b0 @ cx, omega * db0 @ cx, b0 @ ce, omega * db0 @ ce])
    period, h = 2 * math.pi / omega, 1e-6

    def flow(y):
        return solve_ivp(
            rhs, (0, period), y, args=(params, omega), method="DOP853", rtol=1e-12, atol=1e-14
        ).y[:, -1]

    np.testing.assert_allclose(flow(y0), y0, atol=1e-8)  # it is periodic
    monodromy = np.array([(flow(y0 + h * e) - flow(y0 - h * e)) / (2 * h) for e in np.eye(4)]).T
    expected = np.sort(np.abs(np.linalg.eigvals(monodromy)))
    np.testing.assert_allclose(np.sort(np.abs(orbit.multipliers)), expected, atol=1e-6)
    assert orbit.stable


def test_folds_are_followed_and_the_middle_branch_is_unstable():
    hb = HarmonicBalance(FOLDING)
    branch = continuation(hb, 1.0, 1.3)
    assert branch.ok and branch.status == "ok", branch.message
    assert len(branch.folds) == 2
    low, high = sorted(branch.folds)
    inside = (branch.omega > low) & (branch.omega < high)
    # between the folds the curve passes three times; its middle pass is unstable
    assert not branch.stable.all() and branch.stable[0] and branch.stable[-1]
    omega = (low + high) / 2
    response = frequency_response(FOLDING, [omega])
    orbits = response.orbits[0]
    assert len(orbits) == 3 and response.coexisting[0] and inside.any()
    assert sorted(o.stable for o in orbits) == [False, True, True]


@pytest.mark.slow
def test_up_and_down_sweeps_land_on_the_coexisting_orbits():
    """Brute force, hysteresis: sweep up and down, each frequency starting from the last state."""
    hb = HarmonicBalance(FOLDING)
    branch = continuation(hb, 1.0, 1.3, describe=False)
    low, high = sorted(branch.folds)
    # outside the folds on either side, and the middle: where the sweeps up and down differ
    omegas = np.linspace(low - 0.004, high + 0.004, 3)
    response = frequency_response(FOLDING, omegas, check_from_rest=False)
    ends = {}
    for name, order in (("up", omegas), ("down", omegas[::-1])):
        y, found = (0, 0, 0, 0), {}
        for omega in order:
            amplitude, _, _, y = brute_force(FOLDING, omega, periods=300, y0=y)
            found[omega] = amplitude
        ends[name] = found
    middle = omegas[1]
    up, down = ends["up"][middle], ends["down"][middle]
    assert abs(up - down) > 0.05 * max(up, down)  # hysteresis: two different states
    stable = [o.x_amplitude for o in response.orbits[1] if o.stable]
    for amplitude in (up, down):
        assert min(abs(amplitude - s) for s in stable) < 1e-4 * amplitude


def test_leaving_the_domain_is_reported():
    strong = dataclasses.replace(PAPER, f0=0.1 * 9.81)
    response = frequency_response(strong, [1.0, 1.3641441])
    assert response.valid.tolist() == [True, False]
    assert response.status.tolist() == ["ok", "detached"]
    assert response.left_domain.tolist() == [False, True] and not response.solver_failed.any()
    assert "detaches" in response.messages[1]
    assert math.isnan(response.mu_max[1]) and np.isfinite(response.mu_max[0])
    assert math.isnan(response.x_amplitude[1])  # no number where the model does not hold


@pytest.mark.parametrize("bad", [[], [1.0, -1.0], [1.0, math.nan]])
def test_bad_frequencies(bad):
    with pytest.raises(ValueError, match="omega"):
        frequency_response(PAPER, bad)


@pytest.mark.parametrize("quantity", ["x_amplitude", "mu_max", "normal_min"])
def test_refined_extreme_does_not_depend_on_the_grid(quantity):
    coarse = frequency_response(PAPER, np.linspace(1.0, 1.6, 21), check_from_rest=False)
    fine = frequency_response(PAPER, np.linspace(1.0, 1.6, 201), check_from_rest=False)
    a = response_extreme(PAPER, coarse, quantity)
    b = response_extreme(PAPER, fine, quantity)
    assert a.refined and b.refined
    assert a.value == pytest.approx(b.value, rel=1e-10)
    assert a.omega == pytest.approx(b.omega, abs=1e-4)
    # the refinement only ever improves on the grid
    sign = -1 if quantity == "normal_min" else 1
    assert sign * b.value >= np.nanmax(sign * getattr(fine, quantity))


def test_refined_peak_against_the_time_domain():
    response = frequency_response(PAPER, np.linspace(1.0, 1.6, 25), check_from_rest=False)
    peak = response_extreme(PAPER, response)
    at = steady_state(PAPER, peak.omega, tol=1e-8)
    assert at.x_amplitude == pytest.approx(peak.value, rel=1e-6)
    for side in (-3e-3, 3e-3):  # a maximum: lower on either side, by integration too
        beside = steady_state(PAPER, peak.omega + side, tol=1e-8)
        assert beside.x_amplitude < peak.value


def test_extreme_at_the_edge_or_without_numbers_is_not_refined():
    rising = frequency_response(PAPER, np.linspace(1.0, 1.1, 9), check_from_rest=False)
    edge = response_extreme(PAPER, rising)
    assert not edge.refined and edge.omega == pytest.approx(1.1)
    assert edge.value == rising.x_amplitude[-1]
    strong = dataclasses.replace(PAPER, f0=0.5 * PAPER.g)
    gone = frequency_response(strong, [1.3, 1.35], check_from_rest=False)
    assert not gone.valid.any()
    none = response_extreme(strong, gone)
    assert math.isnan(none.value) and not none.refined


def test_extreme_of_an_unknown_quantity():
    response = frequency_response(PAPER, [1.2, 1.3, 1.4], check_from_rest=False)
    with pytest.raises(ValueError, match="quantity"):
        response_extreme(PAPER, response, "speed")
    with pytest.raises(ValueError, match="xatol"):
        response_extreme(PAPER, response, xatol=0.0)


@pytest.mark.parametrize(
    "params",
    [FOLDING, PAPER, dataclasses.replace(PAPER, n_eta=0.05, f0=0.3 * 9.81), OTHER],
    ids=["folding", "paper", "strong", "other"],
)
def test_stability_only_where_it_decides_gives_the_same_response(params):
    """stability="choice" computes fewer multipliers, never another orbit or peak."""
    omega = np.linspace(0.8 * params.omega0, 1.3 * params.omega0, 41)
    full = frequency_response(params, omega, check_from_rest=False)
    lazy = frequency_response(params, omega, check_from_rest=False, stability="choice")
    for field in (
        "x_amplitude",
        "eta_amplitude",
        "mu_max",
        "normal_min",
        "out_of_plane_multiplier",
    ):
        np.testing.assert_array_equal(getattr(lazy, field), getattr(full, field))
    assert list(lazy.status) == list(full.status) and lazy.messages == full.messages
    assert full.stability_known.all()
    known = lazy.stability_known
    np.testing.assert_array_equal(lazy.stable[known], full.stable[known])
    assert response_extreme(params, lazy) == response_extreme(params, full)
    # every orbit at a frequency with several, and every orbit that leaves the plane, is known
    for orbits_full, orbits_lazy in zip(full.orbits, lazy.orbits, strict=True):
        for a, b in zip(orbits_full, orbits_lazy, strict=True):
            if len(orbits_full) > 1 or not a.planar_stable:
                assert a.stable == b.stable
                np.testing.assert_array_equal(a.multipliers, b.multipliers)
    # whether a stable orbit leaves the plane (nonlinear_peak(..., planar=True)) is known
    leaves = [[o.stable and not o.planar_stable for o in orbits] for orbits in full.orbits]
    assert leaves == [[o.stable and not o.planar_stable for o in orbits] for orbits in lazy.orbits]
    if params is FOLDING:
        assert lazy.coexisting.any() and not known.all()
    if params is PAPER:  # near 1.32 rad/s the planar orbit is unstable out of its plane
        assert any(not o.planar_stable for orbits in full.orbits for o in orbits)


def test_stability_choice_is_checked_and_complete_when_integrating_from_rest():
    omega = [1.2, 1.3]
    with pytest.raises(ValueError, match="stability must be one of all, choice"):
        frequency_response(PAPER, omega, stability="some")
    full = frequency_response(PAPER, omega)
    lazy = frequency_response(PAPER, omega, stability="choice")
    assert lazy.stability_known.all()
    np.testing.assert_array_equal(lazy.stable, full.stable)


def test_with_stability_gives_the_multipliers_of_a_full_description():
    omega = np.array([1.1, 1.25, 1.4])
    with_floquet, without = HarmonicBalance(PAPER), HarmonicBalance(PAPER, stability=False)
    z = np.array(
        [with_floquet.solve_batch([w], with_floquet.linear_guess(w)[None])[0].x for w in omega]
    )
    described = with_floquet.orbits(z, omega)
    bare = without.orbits(z, omega)
    assert all(not o.stable and np.isnan(o.multipliers).all() for o in bare)
    added = without.with_stability(bare)
    for a, b in zip(described, added, strict=True):
        np.testing.assert_array_equal(a.multipliers, b.multipliers)
        assert a.stable == b.stable
    assert without.with_stability([]) == []
