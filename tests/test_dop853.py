"""The compiled DOP853 (bva_lib.compiled.dop853) takes SciPy's steps and stops at its events."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import bva_lib
from bva_lib import PAPER
from bva_lib.compiled import dop853, kernels
from bva_lib.compiled import integrate as integrate_module
from bva_lib.dynamics import model


def scipy_run(params, omega, t_span, y0, t_eval):
    rhs = model.scalar_rhs(params, omega)

    def fun(t, y):
        a = rhs(t, y)
        return [y[1], a[0], y[3], a[1]]

    def equator(t, y):
        return math.pi / 2 - abs(y[2])

    def detached(t, y):
        return rhs(t, y)[3]

    for event in (equator, detached):
        event.terminal, event.direction = True, -1
    return solve_ivp(
        fun,
        t_span,
        y0,
        method="DOP853",
        rtol=1e-10,
        atol=1e-12,
        events=[equator, detached],
        dense_output=True,
        t_eval=t_eval,
    )


@pytest.mark.parametrize(("force_g", "omega"), [(0.05, 1.3), (0.2, 1.3), (0.08, 0.9)])
def test_the_compiled_dop853_takes_scipy_s_steps_and_stops_at_its_events(force_g, omega):
    params = bva_lib.system_from({"f0_g": force_g}, base=PAPER)
    period = 2 * math.pi / omega
    t_eval = period * np.arange(31)
    expected = scipy_run(params, omega, (0, t_eval[-1]), np.zeros(4), t_eval)
    code, which, t_end, ts, y_eval, solution, _ = dop853.run(
        kernels.ROLLING,
        kernels.parameters(params, omega),
        2,
        (0, t_eval[-1]),
        np.zeros(4),
        rtol=1e-10,
        atol=1e-12,
        t_eval=t_eval,
    )
    # the same steps: their sizes differ by rounding in the error estimate (a difference of
    # the stages, summed in another order), relative changes of about 1e-8
    assert len(ts) == len(expected.sol.ts)
    np.testing.assert_allclose(ts, expected.sol.ts, rtol=1e-6)
    np.testing.assert_allclose(y_eval.T, expected.y, rtol=1e-9, atol=1e-11)
    dense = np.linspace(0, ts[-1], 1001)
    np.testing.assert_allclose(solution(dense), expected.sol(dense), rtol=1e-9, atol=1e-11)
    if expected.status == 1:  # an event: the same one at the same time
        assert code == dop853.EVENT_CODE
        times = [e[0] if len(e) else np.inf for e in expected.t_events]
        assert which == int(np.argmin(times))
        assert t_end == pytest.approx(min(times), rel=1e-12)
    else:
        assert code == dop853.COMPLETED_CODE
    assert force_g != 0.2 or code == dop853.EVENT_CODE  # the large force detaches the ball


def test_the_equator_event_and_the_states_at_the_steps_are_scipy_s():
    # thrown upwards fast, the ball stays pressed on the cavity and reaches its equator
    start = [0.0, 0.0, 1.2, 1.5]
    expected = scipy_run(PAPER, 1.3, (0, 20.0), start, None)
    assert expected.status == 1 and len(expected.t_events[0]) == 1  # the equator, in SciPy
    run = dop853.run(
        kernels.ROLLING,
        kernels.parameters(PAPER, 1.3),
        2,
        (0, 20.0),
        start,
        rtol=1e-10,
        atol=1e-12,
    )
    assert (run.code, run.which) == (dop853.EVENT_CODE, 0)
    assert run.t_end == pytest.approx(expected.t_events[0][0], rel=1e-12)
    assert run.states.shape == expected.y.T.shape  # a state per step, as SciPy gives
    # the step times differ by about 1e-8 (rounding in the step control): compare the
    # trajectory at SciPy's times, and each state with the dense output at its own time
    np.testing.assert_allclose(run.solution(expected.t), expected.y, rtol=1e-9, atol=1e-11)
    np.testing.assert_allclose(run.solution(run.ts), run.states.T, rtol=1e-12, atol=1e-14)
    assert abs(run.states[-1, 2]) == pytest.approx(math.pi / 2, rel=1e-12)
    outcome = integrate_module.integrate(
        None,
        (0, 20.0),
        start,
        events={"equator": (None, "equator at {t:.6g} s"), "detached": (None, "")},
        kernel=(kernels.ROLLING, kernels.parameters(PAPER, 1.3)),
    )
    assert outcome.status == "equator" and outcome.message == f"equator at {run.t_end:.6g} s"
    np.testing.assert_array_equal(outcome.y, run.states.T)


def test_an_empty_span_and_a_wrong_number_of_events():
    run = dop853.run(
        kernels.ROLLING,
        kernels.parameters(PAPER, 1.3),
        2,
        (3.0, 3.0),
        [0.1, 0, 0, 0],
        rtol=1e-10,
        atol=1e-12,
        t_eval=[3.0],
    )
    assert run.code == dop853.COMPLETED_CODE and len(run.ts) == 1
    np.testing.assert_array_equal(run.y_eval, [[0.1, 0, 0, 0]])
    np.testing.assert_array_equal(run.solution(3.0), [0.1, 0, 0, 0])
    with pytest.raises(ValueError, match="n_events"):
        dop853.run(
            kernels.SPATIAL,
            kernels.spatial_parameters(PAPER, 1.3),
            3,
            (0, 1.0),
            np.zeros(8),
            rtol=1e-8,
            atol=1e-10,
        )
    with pytest.raises(ValueError, match="kind"):
        dop853.run(
            7, kernels.parameters(PAPER, 1.3), 0, (0, 1.0), np.zeros(4), rtol=1e-8, atol=1e-10
        )


def test_an_event_without_a_root_over_its_step_is_a_failure_not_a_time():
    # the root search gets a bracket without a sign change (SciPy's brentq raises there)
    p = kernels.parameters(PAPER, 1.3)
    flat = np.zeros((7, 4))  # a constant interpolant: the events keep their sign
    y = np.zeros(4)
    root = dop853._brentq(
        kernels.ROLLING, p, 0.0, 1.0, y, flat, 0.0, 1.0, 1, np.empty(4), np.empty(2)
    )
    assert math.isnan(root)


def test_a_step_below_the_spacing_of_numbers_is_a_failure():
    # at t = 1e20 s the smallest step SciPy allows (ten spacings of the numbers, 163840 s)
    # is longer than the whole span; the step is clipped to the span, which fails the
    # smallest-step test: the integrator must give up and say so
    span = (1e20, 1e20 + 131072.0)
    code, *_ = dop853.run(
        kernels.ROLLING,
        kernels.parameters(PAPER, 1.3),
        0,
        span,
        np.zeros(4),
        rtol=1e-10,
        atol=1e-12,
    )
    assert code == dop853.FAILED_CODE
    run = integrate_module.integrate(
        None,
        span,
        np.zeros(4),
        events={},
        kernel=(kernels.ROLLING, kernels.parameters(PAPER, 1.3)),
    )
    assert run.status == integrate_module.FAILED and "failed" in run.message
