"""The compiled route of the time integration and the harmonic balance against the generic one.

Every study that uses the compiled integrator must give the numbers of the same study on
solve_ivp. The kernels themselves are checked in test_kernels.py, the compiled DOP853 in
test_dop853.py, Numba's cache in test_numba_cache.py, the compiled integration in
test_integrate.py, the compiled Newton and continuation in test_ball_balance.py, the
generic harmonic balance in test_harmonic_balance.py.
"""

import numpy as np
import pytest
from compiled_cases import MAST, orbit_stack
from reference import OTHER
from test_definition import random_states

from bva_lib import PAPER
from bva_lib.compiled import kernels
from bva_lib.dynamics import model
from bva_lib.dynamics import spatial_model as spatial


@pytest.mark.parametrize("params", [PAPER, OTHER])
def test_the_harmonic_balance_kernel_is_the_residual_and_its_partials(params):
    t, y, omega = random_states(40, seed=13)
    qdd = np.random.default_rng(14).uniform(-3, 3, (2, 40))
    q, qd = (y[0], y[2]), (y[1], y[3])
    p = kernels.parameters(params, 1.0)
    phase = omega * t
    r, *blocks = kernels.rolling_residual(p, phase, q, qd, qdd, partials=True)
    np.testing.assert_allclose(
        r, model.residual(params, phase, q, qd, qdd, 1.0), rtol=1e-13, atol=1e-13
    )
    expected = model.residual_partials(params, phase, q, qd, qdd, 1.0)
    for got, want in zip(blocks, expected, strict=True):
        np.testing.assert_allclose(got, want, rtol=1e-13, atol=1e-13)
    # a stack of orbits at shared phases, as the harmonic balance calls it
    coordinates = (np.reshape(v, (2, 4, 10)) for v in (y[[0, 2]], y[[1, 3]], qdd))
    stacked = kernels.rolling_residual(p, phase[:10], *coordinates)
    assert stacked.shape == (4, 10, 2)
    np.testing.assert_allclose(
        stacked[1],
        model.residual(params, phase[:10], y[[0, 2], 10:20], y[[1, 3], 10:20], qdd[:, 10:20], 1.0),
        rtol=1e-13,
        atol=1e-13,
    )


@pytest.mark.parametrize("params", [PAPER, MAST], ids=["fixed-in-y", "mast"])
def test_the_out_of_plane_generator_is_the_linearised_spatial_model(params):
    hb, stack, frequencies, times = orbit_stack(params)
    got = hb.out_of_plane_generator(stack, frequencies)(times)
    phase = frequencies[:, None] * times
    (_, e), (_, ed), (xdd, _) = hb.signals_batch(stack, frequencies, phase)
    mass, damping, stiffness = spatial.out_of_plane_matrices(params, e, ed, xdd)
    m = mass.shape[-1]
    assert got.shape == (4, 9, 2 * m, 2 * m)
    np.testing.assert_allclose(got[..., :m, m:], np.broadcast_to(np.eye(m), (4, 9, m, m)))
    # M q'' = -K q - C q'
    for block, matrix in ((got[..., m:, :m], stiffness), (got[..., m:, m:], damping)):
        np.testing.assert_allclose(mass @ block, -matrix, rtol=1e-12, atol=1e-12)


def test_an_out_of_plane_mass_that_changes_is_solved_at_each_time(monkeypatch):
    # the generator inverts the mass matrix once because it does not change over an orbit;
    # were it to change, each time has its own solve
    hb, stack, frequencies, times = orbit_stack(MAST)
    matrices = spatial.out_of_plane_matrices

    def changing(params, eta, eta_dot, x_ddot):
        mass, damping, stiffness = matrices(params, eta, eta_dot, x_ddot)
        return mass * (1.5 + np.sin(eta))[..., None, None], damping, stiffness

    monkeypatch.setattr(spatial, "out_of_plane_matrices", changing)
    got = hb.out_of_plane_generator(stack, frequencies)(times)
    (_, e), (_, ed), (xdd, _) = hb.signals_batch(stack, frequencies, frequencies[:, None] * times)
    mass, damping, stiffness = changing(MAST, e, ed, xdd)
    np.testing.assert_allclose(mass @ got[..., 2:, :2], -stiffness, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(mass @ got[..., 2:, 2:], -damping, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("params", [PAPER, MAST], ids=["fixed-in-y", "mast"])
def test_the_compiled_monodromy_is_the_numpy_product(params):
    from bva_lib.numerics.floquet import expm_stack, magnus_product, monodromy_batch

    hb, stack, frequencies, _ = orbit_stack(params)
    periods = 2 * np.pi / frequencies
    for generator in (
        hb.variational_generator_batch(stack, frequencies),
        hb.out_of_plane_generator(stack, frequencies),
    ):
        compiled = monodromy_batch(generator, periods, 16)
        numpy_route = monodromy_batch(generator, periods, 16, compiled=False)
        np.testing.assert_allclose(
            compiled, numpy_route, rtol=1e-12, atol=1e-12 * np.max(np.abs(numpy_route))
        )
    # one step: the exponential of a large matrix (scaled and squared), against expm_stack
    rng = np.random.default_rng(17)
    a = rng.normal(scale=3.0, size=(3, 1, 4, 4))
    h = np.array([0.5, 1.0, 2.0])
    np.testing.assert_allclose(
        magnus_product(a, a, h), expm_stack(h[:, None, None] * a[:, 0]), rtol=1e-12, atol=1e-12
    )


@pytest.mark.parametrize("params", [PAPER, OTHER])
def test_the_compiled_orbit_extremes_are_the_numpy_description(params):
    # the extremes an orbit is read for, from one compiled pass, against the signals of
    # the generic harmonic balance, contact_forces, required_friction and the NumPy
    # refinement of a sampled minimum; random orbits inside and outside the domain
    from bva_lib.dynamics.contact import required_friction
    from bva_lib.numerics.harmonic_balance import HarmonicBalance, fourier_signals
    from bva_lib.rolling.orbits import periodic_minimum as _refined_min

    hb, stack, frequencies, _ = orbit_stack(params, size=12, seed=18)
    stack[6:] *= 6.0  # large swings: over the equator or detached
    phases = np.broadcast_to(hb.fine_tau, (12, hb.fine_tau.size))
    (x, e), (xd, ed), (xdd, edd) = HarmonicBalance.signals_batch(hb, stack, frequencies, phases)
    normal, _ = model.contact_forces(params, (x, e), (xd, ed), (xdd, edd))
    eta_max = np.max(np.abs(e), axis=1)
    normal_min = _refined_min(normal)
    valid = (eta_max < np.pi / 2) & (normal_min > 0)
    with np.errstate(invalid="ignore"):
        mu = required_friction(params, e, ed, edd)
    mu_max = np.where(valid, -_refined_min(-np.where(valid[:, None], mu, 0.0)), np.nan)
    want = np.column_stack(
        [
            -_refined_min(-x),
            _refined_min(x),
            -_refined_min(-e),
            _refined_min(e),
            eta_max,
            normal_min,
            mu_max,
        ]
    )
    signals = fourier_signals(hb.coefficients(stack), frequencies, hb.fine_tau)
    got = kernels.orbit_extremes(hb._constants, *signals)
    assert valid.any() and not valid.all()
    np.testing.assert_allclose(got, want, rtol=1e-11, atol=1e-12)
    orbits = hb.orbits(stack, frequencies)
    assert [o.valid for o in orbits] == list(valid)
    np.testing.assert_allclose(
        [o.x_amplitude for o in orbits], (want[:, 0] - want[:, 1]) / 2, rtol=1e-11
    )
