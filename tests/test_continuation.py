"""Pseudo-arclength continuation (numerics.continuation) on curves known in closed form."""

import numpy as np
import pytest

from bva_lib.numerics import continuation as continuation_module


def test_continuation_stopping_short_is_reported():
    # a residual whose solution curve ends (z^2 + lam^2 = 1 cannot pass lam = 2)
    def fun(u, jacobian):
        r = np.array([u[0] ** 2 + u[1] ** 2 - 1.0])
        if not jacobian:
            return r
        return r, np.array([[2 * u[0], 2 * u[1]]])

    curve = continuation_module.continuation(fun, [1.0], 0.0, 2.0, max_points=400)
    assert curve.status in ("min_step", "max_points") and not curve.ok
    assert curve.message
    failed = continuation_module.continuation(fun, [1.0], 3.0, 4.0)
    assert failed.status == "start_failed" and "no solution" in failed.message


def test_the_curve_and_its_tangents_are_those_of_a_closed_form():
    # R(z, lam) = z - lam^3: the curve z = lam^3, its unit tangent along (1, 3 lam^2)
    def fun(u, jacobian):
        r = np.array([u[0] - u[1] ** 3])
        if not jacobian:
            return r
        return r, np.array([[1.0, -3 * u[1] ** 2]])

    curve = continuation_module.continuation(fun, [-0.9], -1.0, 1.0, tol=1e-12)
    assert curve.ok and curve.status == "ok" and curve.parameter[-1] > 1.0
    assert curve.parameter[0] == pytest.approx(-1.0, abs=1e-15)
    np.testing.assert_allclose(curve.z[:, 0], curve.parameter**3, rtol=0, atol=1e-9)
    lam = curve.parameter
    direction = np.stack([3 * lam**2, np.ones_like(lam)], axis=1)
    direction /= np.linalg.norm(direction, axis=1, keepdims=True)
    np.testing.assert_allclose(curve.tangents, direction, rtol=0, atol=1e-6)
    assert np.all(np.diff(lam) > 0) and curve.folds.size == 0  # no turning point


def test_a_fold_is_passed_and_found():
    # z^2 + lam^2 = 1 from lam = -0.5 towards lam = -1.5, which it cannot reach: the branch
    # turns at lam = -1 (a fold) and goes on round the circle, every point on it
    def fun(u, jacobian):
        r = np.array([u[0] ** 2 + u[1] ** 2 - 1.0])
        if not jacobian:
            return r
        return r, np.array([[2 * u[0], 2 * u[1]]])

    curve = continuation_module.continuation(fun, [-1.0], -0.5, -1.5, max_points=2000)
    radius = np.hypot(curve.z[:, 0], curve.parameter)
    np.testing.assert_allclose(radius, 1.0, rtol=0, atol=1e-8)
    assert curve.folds.size >= 1
    np.testing.assert_allclose(curve.folds[0], -1.0, atol=0.05)
