"""The spatial model's equations (dynamics.spatial_model): planar limit, second route, energy."""

import math

import numpy as np
import pytest
from scipy.integrate import cumulative_simpson, solve_ivp
from spatial_cases import MAST, START, TIGHT, TOWER

import bva_lib
from bva_lib import PAPER
from bva_lib.dynamics import spatial_model as spatial
from bva_lib.rolling.response import BallHarmonicBalance


def lagrange_run(params, omega, y0, t_eval, **options):
    rhs = spatial.lagrange_rhs(params, omega, **options)
    return solve_ivp(rhs, (0, t_eval[-1]), y0, t_eval=t_eval, **TIGHT)


@pytest.mark.slow
def test_a_planar_start_is_the_planar_model():
    t = np.linspace(0, 60, 301)
    planar = solve_ivp(
        bva_lib.rhs, (0, 60), [0.01, 0, 0.2, 0], args=(PAPER, 1.3), t_eval=t, **TIGHT
    )
    for params in (PAPER, TOWER):  # a y-carrier stays at rest: nothing pushes it off the plane
        run = lagrange_run(params, 1.3, [0.01, 0, 0.2, 0, 0, 0, 0, 0], t)
        np.testing.assert_allclose(run.y[[0, 4, 2, 6]], planar.y, rtol=0, atol=1e-10)
        np.testing.assert_array_equal(run.y[[1, 3, 5, 7]], 0.0)


@pytest.mark.parametrize(
    ("params", "options"),
    [(PAPER, {}), (PAPER, {"spin": 0.3}), (TOWER, {}), (MAST, {"direction": 0.7, "spin": -0.2})],
    ids=["fixed-in-y", "spinning", "tower", "mast-oblique-force"],
)
def test_lagrange_and_newton_euler_agree(params, options):
    """Two derivations: the chart with the conserved spin, and Cartesian Newton-Euler."""
    t = np.linspace(0, 30, 61)
    spin = options.get("spin", 0.0)
    lagrange = lagrange_run(params, 1.25, START, t, **options)
    rhs = spatial.newton_euler_rhs(params, 1.25, direction=options.get("direction", 0.0))
    start = spatial.newton_euler_state(START, params, spin)
    newton = solve_ivp(rhs, (0, 30), start, t_eval=t, **TIGHT)
    back = [spatial.lagrange_state(state, params) for state in newton.y.T]
    states = np.array([state for state, _ in back]).T
    moving = [0, 2, 3, 4, 6, 7] + ([1, 5] if spatial.carrier_moves_in_y(params) else [])
    np.testing.assert_allclose(states[moving], lagrange.y[moving], rtol=0, atol=1e-8)
    # the spin about the normal is conserved by Newton-Euler, which does not assume it
    np.testing.assert_allclose([s for _, s in back], spin, atol=1e-9)


@pytest.mark.parametrize("params", [PAPER, MAST], ids=["fixed-in-y", "mast"])
def test_energy_balance(params):
    """d(energy)/dt = power in - power dissipated, integrated along a spatial run."""
    t = np.linspace(0, 10, 20001)
    run = lagrange_run(params, 1.25, START, t, direction=0.4)
    energy = spatial.energy(params, run.y)
    power_in, dissipated = spatial.power(params, run.t, run.y, 1.25, direction=0.4)
    work = cumulative_simpson(power_in - dissipated, x=run.t, initial=0)
    assert np.max(np.abs(energy - energy[0] - work)) < 1e-9 * np.max(np.abs(energy))


def test_planar_energy_and_contact_force_are_the_planar_model_s():
    x, xd, eta, etad = 0.01, 0.3, 0.2, -0.2
    state = [x, 0, eta, 0, xd, 0, etad, 0]
    assert spatial.energy(PAPER, state) == pytest.approx(
        bva_lib.energy(PAPER, [x, xd, eta, etad]), rel=1e-14
    )
    normal, tangential, friction = spatial.contact_force(PAPER, 1.0, state, 1.3)
    x_dd, eta_dd = bva_lib.accelerations(PAPER, 1.0, [x, xd, eta, etad], 1.3)
    planar_normal = bva_lib.normal_reaction(PAPER, eta, etad, x_dd)
    assert normal == pytest.approx(planar_normal, rel=1e-12)
    assert tangential[1] == 0.0
    planar_friction = bva_lib.required_friction(PAPER, eta, etad, eta_dd)
    assert friction == pytest.approx(planar_friction, rel=1e-12)


@pytest.mark.parametrize("params", [PAPER, TOWER], ids=["fixed-in-y", "tower"])
def test_out_of_plane_linearisation_is_the_spatial_model_s(params):
    """The linear out-of-plane equations against finite differences of the full model."""
    rng = np.random.default_rng(3)
    eta, etad, xd, x = rng.uniform(-0.6, 0.6, 4)
    t = 0.7
    planar = np.array([x, 0, eta, 0, xd, 0, etad, 0])
    acc = spatial.lagrange_accelerations(params, t, planar[:4], planar[4:], 1.25)
    mass, damping, stiffness = spatial.out_of_plane_matrices(params, eta, etad, acc[0])
    moving = [1, 3] if spatial.carrier_moves_in_y(params) else [3]
    h = 1e-6

    def accelerations(state):
        return spatial.lagrange_accelerations(params, t, state[:4], state[4:], 1.25)

    columns, in_plane = [], []
    for index in [*moving, *[4 + i for i in moving]]:
        step = np.zeros(8)
        step[index] = h
        up, down = accelerations(planar + step), accelerations(planar - step)
        columns.append((up - down)[moving] / (2 * h))
        in_plane.append(np.max(np.abs(up[[0, 2]] - acc[[0, 2]])))
    numeric = np.array(columns).T  # d(q'')/d(q, q') of the out-of-plane coordinates
    expected = -np.linalg.solve(mass, np.concatenate([stiffness, damping], axis=-1))
    np.testing.assert_allclose(numeric, expected, rtol=1e-6, atol=1e-7)
    # and the in-plane accelerations do not change at first order (the two decouple)
    assert max(in_plane) < 1e-10


@pytest.mark.parametrize(
    ("params", "omega"),
    [(PAPER, 1.2), (PAPER, 1.32), (TOWER, 1.32)],
    ids=["stable", "unstable", "tower"],
)
@pytest.mark.slow
def test_out_of_plane_multipliers_against_the_growth_in_time(params, omega):
    """The Floquet multipliers against a small perturbation grown in the full spatial model."""
    response = bva_lib.frequency_response(params, [omega], check_from_rest=False)
    (orbit,) = [o for o in response.orbits[0] if o.stable]
    largest = orbit.out_of_plane_multiplier
    assert response.out_of_plane_multiplier[0] == largest
    assert response.planar_stable[0] == (largest < 1)
    hb = BallHarmonicBalance(params)
    (x, eta), (xd, etad), _ = hb.signals(orbit.coefficients.reshape(-1), omega, [0.0])
    period = 2 * math.pi / omega
    periods = 80
    start = [x[0], 0, eta[0], 1e-7, xd[0], 0, etad[0], 0]
    t = np.arange(periods + 1) * period
    run = solve_ivp(
        spatial.scalar_lagrange_rhs(params, omega),
        (0, t[-1]),
        start,
        t_eval=t,
        method="DOP853",
        rtol=1e-11,
        atol=1e-15,
    )
    size = np.linalg.norm(
        run.y[[1, 3, 5, 7]] * np.array([[1], [1], [1 / omega], [1 / omega]]), axis=0
    )
    growth = (size[-1] / size[-41]) ** (1 / 40)
    assert growth == pytest.approx(largest, rel=2e-2)


@pytest.mark.parametrize("direction", [math.nan, math.inf, "x"])
def test_a_force_direction_that_is_not_a_number_is_refused(direction):
    with pytest.raises(ValueError, match="direction"):
        spatial.lagrange_rhs(PAPER, 1.3, direction=direction)(0.0, START)
    with pytest.raises(ValueError, match="direction"):
        spatial.newton_euler_rhs(PAPER, 1.3, direction=direction)


def test_the_cross_product_is_numpy_s_bit_for_bit():
    # the right-hand sides take their cross products from spatial.cross (NumPy's products
    # and differences without numpy.cross's generality): the same bits, broadcast alike
    rng = np.random.default_rng(21)
    for shape_a, shape_b in (((3,), (3,)), ((5, 3), (3,)), ((4, 1, 3), (1, 6, 3))):
        a, b = rng.normal(size=shape_a), rng.normal(size=shape_b) * 1e3
        np.testing.assert_array_equal(spatial.cross(a, b), np.cross(a, b))
