"""The kernels (bva_lib.compiled.kernels) against the vectorised definition.

At random states they must give the accelerations, contact forces and event functions of
bva_lib.dynamics.model.free_equations and of the spatial model's Lagrange accelerations.
"""

import math

import numpy as np
import pytest
from reference import OTHER
from test_definition import definition, random_states

import bva_lib
from bva_lib import PAPER
from bva_lib.compiled import kernels
from bva_lib.dynamics import model
from bva_lib.dynamics import spatial_model as spatial

MAST = bva_lib.system_from({"omega0_y": 1.1 * PAPER.omega0, "n_y": 0.02}, base=PAPER)


def kernel_call(function, kind, p, t, y, size):
    out = np.empty(size)
    function(kind, p, t, np.asarray(y, dtype=float), out)
    return out


@pytest.mark.parametrize("params", [PAPER, OTHER])
@pytest.mark.parametrize("friction", [None, 0.3, -0.3, 0.0])
def test_the_kernels_are_the_definition(params, friction):
    t, y, omega = random_states(30, seed=11)
    expected = definition(params, t, y, omega, friction=friction)
    for k in range(len(t)):
        q, qd = (y[0, k], y[2, k]), (y[1, k], y[3, k])
        n0, n1 = model.normal_coefficients(params, q, qd)
        normal = n0 + n1[0] * expected[0][k] + n1[1] * expected[1][k]
        if friction is None:
            p = kernels.parameters(params, omega[k], mu_s=0.35)
            rolling = kernel_call(kernels.derivatives, kernels.ROLLING, p, t[k], y[:, k], 4)
            rates = [y[1, k], expected[0][k], y[3, k], expected[1][k]]
            np.testing.assert_allclose(rolling, rates, rtol=1e-12, atol=1e-12)
            stick = kernel_call(kernels.derivatives, kernels.STICK, p, t[k], [*y[:, k], 0.1], 5)
            tangential = -model.SPIN_INERTIA * params.rbar * expected[1][k]
            assert stick[4] == pytest.approx(tangential / 0.4, rel=1e-12, abs=1e-12)
            events = kernel_call(kernels.event_values, kernels.STICK, p, t[k], [*y[:, k], 0.1], 3)
            np.testing.assert_allclose(
                events,
                [math.pi / 2 - abs(y[2, k]), normal, 0.35 * normal - abs(tangential)],
                rtol=1e-12,
                atol=1e-12,
            )
        else:
            mode = 1.0 if friction >= 0 else -1.0
            p = kernels.parameters(params, omega[k], slip=friction, mode=mode)
            state = [*y[:, k], 0.2]
            slip = kernel_call(kernels.derivatives, kernels.SLIP, p, t[k], state, 5)
            rates = [y[1, k], expected[0][k], y[3, k], expected[1][k]]
            np.testing.assert_allclose(slip[:4], rates, rtol=1e-12, atol=1e-12)
            assert slip[4] == pytest.approx(-friction * normal / 0.4, rel=1e-12, abs=1e-12)
            events = kernel_call(kernels.event_values, kernels.SLIP, p, t[k], state, 3)
            np.testing.assert_allclose(
                events,
                [math.pi / 2 - abs(y[2, k]), normal, mode * (params.rbar * y[3, k] + 0.2)],
                rtol=1e-12,
                atol=1e-12,
            )


@pytest.mark.parametrize("params", [PAPER, MAST], ids=["fixed-in-y", "mast"])
def test_the_spatial_kernel_is_the_lagrange_route(params):
    rng = np.random.default_rng(12)
    for _ in range(20):
        t, omega, direction = rng.uniform(0, 20), rng.uniform(0.5, 2.5), rng.uniform(-1, 1)
        state = np.concatenate(
            [rng.uniform(-1, 1, 2), rng.uniform(-1.2, 1.2, 2), rng.uniform(-1.5, 1.5, 4)]
        )
        if not spatial.carrier_moves_in_y(params):
            state[[1, 5]] = 0.0
        p = kernels.spatial_parameters(params, omega, direction=direction)
        rates = kernel_call(kernels.derivatives, kernels.SPATIAL, p, t, state, 8)
        acc = spatial.lagrange_accelerations(
            params, t, state[:4], state[4:], omega, direction=direction
        )
        if not spatial.carrier_moves_in_y(params):
            acc = [acc[0], 0.0, acc[2], acc[3]]
        np.testing.assert_allclose(rates[4:], acc, rtol=1e-11, atol=1e-11)
        normal = spatial.contact_force(params, t, state, omega, direction=direction)[0]
        events = kernel_call(kernels.event_values, kernels.SPATIAL, p, t, state, 2)
        assert events[0] == pytest.approx(math.cos(state[2]) * math.cos(state[3]), abs=1e-15)
        assert events[1] == pytest.approx(float(normal), rel=1e-10, abs=1e-10)
