"""Newton's method (bva_lib.numerics.newton) against closed forms.

On x^2 - a, Newton's iterates are Heron's: x -> (x + a / x) / 2, known exactly from 1
(3/2, 17/12, 577/408 for a = 2); a batch takes each member's own steps.
"""

import math

import numpy as np
import pytest

from bva_lib.numerics.newton import newton, newton_batch


def square_root_of(a):
    def fun(x, jacobian):
        residual = x**2 - a
        return (residual, np.diag(2 * x)) if jacobian else residual

    return fun


@pytest.mark.parametrize(("max_iter", "expected"), [(1, 3 / 2), (2, 17 / 12), (3, 577 / 408)])
def test_the_iterates_are_herons(max_iter, expected):
    run = newton(square_root_of(2.0), [1.0], tol=1e-14, max_iter=max_iter)
    assert run.status == "max_iter" and not run.ok
    assert run.iterations == max_iter
    assert run.x[0] == pytest.approx(expected, rel=1e-15)
    assert run.residual == pytest.approx(abs(expected**2 - 2), rel=1e-9)


def test_it_converges_on_the_square_root():
    run = newton(square_root_of(2.0), [1.0], tol=1e-12)
    assert run.ok and run.status == "ok"
    assert run.x[0] == pytest.approx(math.sqrt(2), rel=1e-14)
    assert run.residual < 1e-12
    assert run.iterations <= 6  # quadratic convergence: 1e-12 after five steps from 1


def test_a_system_of_two_equations():
    # the circle x^2 + y^2 = 1 meets the line x = y at (1/sqrt 2, 1/sqrt 2)
    def fun(v, jacobian):
        x, y = v
        residual = np.array([x**2 + y**2 - 1, x - y])
        return (residual, np.array([[2 * x, 2 * y], [1.0, -1.0]])) if jacobian else residual

    run = newton(fun, [1.0, 0.2], tol=1e-13)
    assert run.ok
    np.testing.assert_allclose(run.x, [1 / math.sqrt(2)] * 2, rtol=1e-13)


def test_a_batch_takes_each_member_s_own_steps():
    a = np.array([2.0, 3.0, 5.0, 1e6])

    def fun(x, rows, jacobian):
        residual = x**2 - a[rows, None]
        return (residual, 2 * x[:, :, None]) if jacobian else residual

    runs = newton_batch(fun, np.ones((len(a), 1)), tol=1e-9)
    for value, run in zip(a, runs, strict=True):
        alone = newton(square_root_of(value), [1.0], tol=1e-9)
        assert run.ok and run.iterations == alone.iterations
        assert run.x[0] == alone.x[0]
        # |x^2 - a| < tol puts x within tol / (2 sqrt a) of the root, to first order
        assert abs(run.x[0] - math.sqrt(value)) < 1.01e-9 / (2 * math.sqrt(value))
    assert runs[-1].iterations > runs[0].iterations  # farther from 1: more steps
    assert newton_batch(fun, np.ones((0, 1)), tol=1e-9) == []


def test_a_zero_slope_is_singular_not_a_step():
    run = newton(square_root_of(2.0), [0.0], tol=1e-12)  # the tangent at 0 is flat
    assert run.status == "singular" and not run.ok
    assert run.iterations == 0 and run.x[0] == 0.0
