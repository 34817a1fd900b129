"""The ball's compiled Newton and continuation (compiled.ball_balance) against the generic."""

import numpy as np
import pytest
from compiled_cases import orbit_stack
from reference import OTHER

import bva_lib
from bva_lib import PAPER


@pytest.mark.parametrize(
    ("params", "changes", "max_iter"),
    [
        (PAPER, None, 10),
        (OTHER, None, 10),
        (PAPER, {"f0_g": 0.05, "n_eta": 0.05}, 10),
        (PAPER, None, 2),
    ],
    ids=["paper", "other", "folded", "min-step"],
)
def test_the_compiled_continuation_takes_the_python_loop_s_steps(params, changes, max_iter):
    # the same points, tangents and ending as the loop in Python, through folds (a lightly
    # damped ball at a large force) and where the corrector fails down to the smallest step
    # (two iterations)
    from bva_lib.rolling.orbits import BallHarmonicBalance
    from bva_lib.rolling.response import branch

    if changes is not None:
        params = bva_lib.system_from(changes, base=params)
    hb = BallHarmonicBalance(params)
    low, high = 0.7 * params.omega0, 1.4 * params.omega0
    least = 1e-2 if max_iter == 2 else 1e-5  # the smallest step
    fast = branch(hb, low, high, describe=False, max_iter=max_iter, min_step=least)
    slow = branch(hb, low, high, describe=False, max_iter=max_iter, min_step=least, compiled=False)
    assert fast.status == slow.status and fast.message == slow.message
    assert len(fast.omega) == len(slow.omega) > (0 if max_iter == 2 else 5)
    np.testing.assert_allclose(fast.omega, slow.omega, rtol=1e-11, atol=0)
    np.testing.assert_allclose(fast.z, slow.z, rtol=0, atol=1e-11 * np.max(np.abs(slow.z)))
    np.testing.assert_allclose(fast.tangents, slow.tangents, rtol=0, atol=1e-10)
    if changes is not None:
        assert len(fast.folds) >= 2  # the curve turned back and on
    if max_iter == 2:
        assert fast.status == "min_step"


@pytest.mark.parametrize("params", [PAPER, OTHER])
def test_the_compiled_newton_takes_newton_batch_s_steps(params):
    # the ball's harmonic balance is solved in one compiled loop; the generic solve_batch
    # runs newton_batch on the same residual: the same iterations, statuses and messages
    from bva_lib.numerics.harmonic_balance import HarmonicBalance

    hb, stack, frequencies, _ = orbit_stack(params, size=6, seed=19)
    starts = np.array([hb.linear_guess(w) for w in frequencies])
    starts[-1] = np.nan  # a start that is not finite: the residual is not
    for max_iter in (30, 1):
        fast = hb.solve_batch(frequencies, starts, max_iter=max_iter)
        slow = HarmonicBalance.solve_batch(hb, frequencies, starts, max_iter=max_iter)
        assert [r.status for r in fast] == [r.status for r in slow]
        assert [r.message for r in fast] == [r.message for r in slow]
        assert [r.iterations for r in fast] == [r.iterations for r in slow]
        for a, b in zip(fast, slow, strict=True):
            np.testing.assert_allclose(
                a.x, b.x, rtol=0, atol=1e-12 * max(1.0, np.max(np.abs(np.nan_to_num(b.x))))
            )
        statuses = {r.status for r in fast}
        assert statuses == {"ok" if max_iter == 30 else "max_iter", "not_finite"}


def test_the_compiled_newton_and_continuation_at_their_edges():
    # a singular Jacobian, an empty batch, a frequency per start, the fewest points
    from bva_lib.numerics.continuation import continuation as generic
    from bva_lib.numerics.harmonic_balance import HarmonicBalance
    from bva_lib.rolling.orbits import BallHarmonicBalance
    from bva_lib.rolling.response import branch

    hb, stack, frequencies, _ = orbit_stack(PAPER, size=3, seed=20)
    singular = BallHarmonicBalance(PAPER, harmonics=7)
    singular._projection[0] = 0.0  # one projected equation reads nothing: J singular
    fast = singular.solve_batch(frequencies, stack)
    slow = HarmonicBalance.solve_batch(singular, frequencies, stack)
    assert [r.status for r in fast] == [r.status for r in slow] == ["singular"] * 3
    assert [r.message for r in fast] == [r.message for r in slow]
    assert [r.iterations for r in fast] == [r.iterations for r in slow]
    assert hb.solve_batch([], np.empty((0, hb.size))) == []
    assert HarmonicBalance.solve_batch(hb, [], np.empty((0, hb.size))) == []
    with pytest.raises(ValueError, match="one frequency per start"):
        hb.solve_batch(frequencies[:2], stack)
    low, high = 0.7 * PAPER.omega0, 1.4 * PAPER.omega0
    one = [branch(hb, low, high, describe=False, max_points=1, compiled=c) for c in (True, False)]
    assert [b.status for b in one] == ["max_points"] * 2 and len(one[0].omega) == 1
    assert one[0].message == one[1].message
    np.testing.assert_allclose(one[0].z, one[1].z, rtol=0, atol=1e-14)
    for compiled in (True, False):
        with pytest.raises(ValueError, match="max_points must be an integer >= 1"):
            branch(hb, low, high, describe=False, max_points=0, compiled=compiled)
    with pytest.raises(ValueError, match="max_points"):
        generic(lambda u, j: u, [0.0], 0.0, 1.0, max_points=0)
    empty = hb.out_of_plane_generator(np.empty((0, hb.size)), np.empty(0))(np.empty((0, 3)))
    assert empty.shape == (0, 3, 2, 2)
