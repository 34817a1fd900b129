"""The compiled time integration (compiled.integrate): a study's numbers are solve_ivp's."""

import unittest.mock

import numpy as np
import pytest
from compiled_cases import MAST

import bva_lib
from bva_lib import PAPER
from bva_lib.compiled import dop853, kernels
from bva_lib.compiled import integrate as integrate_module
from bva_lib.sliding import sliding
from bva_lib.spatial import spatial_motion as spatial_study


def without_kernel(*args, kernel=None, **options):
    return integrate_module.integrate(*args, **options)


@pytest.fixture
def compiled_calls(monkeypatch):
    """Counts the compiled integrations, to show a study took the compiled route."""
    calls = []
    original = dop853.run

    def counted(*args, **options):
        calls.append(args[0])
        return original(*args, **options)

    monkeypatch.setattr(dop853, "run", counted)
    return calls


@pytest.mark.parametrize("omega", [1.1, 1.3])
def test_the_steady_state_is_solve_ivp_s(omega, compiled_calls):
    fast = bva_lib.steady_state(PAPER, omega)
    assert set(compiled_calls) == {kernels.ROLLING}
    slow = bva_lib.steady_state(PAPER, omega, compiled=False)
    assert (fast.status, fast.periods) == (slow.status, slow.periods)
    for name in ("x_amplitude", "eta_amplitude", "mu_max", "normal_min"):
        assert getattr(fast, name) == pytest.approx(getattr(slow, name), rel=1e-10)


def test_the_sliding_steady_state_is_solve_ivp_s(compiled_calls):
    fast = sliding.steady_state_sliding(PAPER, 1.3, 0.2, 0.16)
    assert set(compiled_calls) == {kernels.STICK, kernels.SLIP}  # it slides and sticks
    with unittest.mock.patch.object(sliding, "integrate", without_kernel):
        slow = sliding.steady_state_sliding(PAPER, 1.3, 0.2, 0.16)
    assert (fast.status, fast.periods) == (slow.status, slow.periods)
    fast_run = sliding.simulate_sliding(PAPER, 1.3, 60.0, 0.2, 0.16)
    with unittest.mock.patch.object(sliding, "integrate", without_kernel):
        slow_run = sliding.simulate_sliding(PAPER, 1.3, 60.0, 0.2, 0.16)
    assert [kind for _, kind in fast_run.transitions] == [k for _, k in slow_run.transitions]
    assert len(fast_run.transitions) > 2
    np.testing.assert_allclose(
        [t for t, _ in fast_run.transitions], [t for t, _ in slow_run.transitions], rtol=1e-9
    )
    assert fast.x_amplitude == pytest.approx(slow.x_amplitude, rel=1e-10)
    assert fast.x_amplitude > 0


def test_the_spatial_steady_state_is_solve_ivp_s(compiled_calls):
    fast = spatial_study.steady_state_spatial(MAST, 1.25)
    assert set(compiled_calls) == {kernels.SPATIAL}
    with unittest.mock.patch.object(spatial_study, "integrate", without_kernel):
        slow = spatial_study.steady_state_spatial(MAST, 1.25)
    assert (fast.status, fast.periods) == (slow.status, slow.periods)
    for name in ("x_amplitude", "psi_amplitude", "eta_amplitude"):
        assert getattr(fast, name) == pytest.approx(getattr(slow, name), rel=1e-9, abs=1e-12)
