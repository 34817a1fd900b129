"""The generic harmonic balance (numerics.harmonic_balance) against the compiled ball's."""

import numpy as np
import pytest
from compiled_cases import orbit_stack
from reference import OTHER

from bva_lib import PAPER


@pytest.mark.parametrize("params", [PAPER, OTHER])
def test_the_compiled_balance_is_the_generic_one(params):
    # the ball's harmonic balance projects its residual in one compiled call; the generic
    # HarmonicBalance does it with NumPy from the residual and partials callables
    from bva_lib.numerics.harmonic_balance import HarmonicBalance
    from bva_lib.rolling.orbits import BallHarmonicBalance

    hb = BallHarmonicBalance(params, harmonics=7)
    omega = 1.2 * params.omega0
    z = hb.solve(omega, hb.linear_guess(omega)).x
    rng = np.random.default_rng(15)
    stack = z + 0.2 * rng.normal(size=(4, hb.size)) * np.max(np.abs(z))
    frequencies = rng.uniform(0.7, 1.6, 4) * params.omega0
    compiled = hb.residual_batch(stack, frequencies, jacobian=True)
    generic = HarmonicBalance.residual_batch(hb, stack, frequencies, jacobian=True)
    for got, want in zip(compiled, generic, strict=True):
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12 * np.max(np.abs(want)))
    np.testing.assert_allclose(
        hb.residual_batch(stack, frequencies),
        generic[0],
        rtol=1e-12,
        atol=1e-12 * np.max(np.abs(generic[0])),
    )


@pytest.mark.parametrize("params", [PAPER, OTHER])
def test_the_compiled_signals_and_floquet_generator_are_the_generic_ones(params):
    # the Fourier synthesis at phases of each orbit and the variational generator, compiled,
    # against HarmonicBalance's basis matrices and its NumPy generator from the partials
    from bva_lib.numerics.harmonic_balance import HarmonicBalance, fourier_signals

    hb, stack, frequencies, times = orbit_stack(params)
    phase = frequencies[:, None] * times
    compiled = fourier_signals(hb.coefficients(stack), frequencies, phase)
    generic = HarmonicBalance.signals_batch(hb, stack, frequencies, phase)
    for got, want in zip(compiled, generic, strict=True):
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12 * np.max(np.abs(want)))
    # phases common to every orbit: their table made once, the same signals bit for bit
    common = fourier_signals(hb.coefficients(stack), frequencies, hb.fine_tau)
    each = np.broadcast_to(hb.fine_tau, (len(stack), hb.fine_tau.size))
    spread = fourier_signals(hb.coefficients(stack), frequencies, each)
    np.testing.assert_array_equal(np.array(common), np.array(spread))
    constant = fourier_signals(np.full((2, 2, 1), 0.5), [1.0, 2.0], hb.fine_tau)  # no harmonic
    np.testing.assert_array_equal(np.array(constant)[0], 0.5)
    np.testing.assert_array_equal(np.array(constant)[1:], 0.0)
    assert np.array(
        fourier_signals(hb.coefficients(stack[:0]), frequencies[:0], hb.fine_tau)
    ).shape == (3, 2, 0, hb.fine_tau.size)
    got = hb.variational_generator_batch(stack, frequencies)(times)
    want = HarmonicBalance.variational_generator_batch(hb, stack, frequencies)(times)
    assert got.shape == want.shape == (4, 9, 4, 4)
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12 * np.max(np.abs(want)))
