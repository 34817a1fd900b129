"""The backbone (bva_lib.rolling.backbone): the free ball's frequency against a timed pendulum."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from bva_lib import (
    PAPER,
    ball_free_frequency,
)
from bva_lib.rolling.backbone import ball_amplitude_at_frequency


@pytest.mark.parametrize("amplitude", [0.05, 0.4, 1.0, 1.5, 2.5])
def test_backbone_against_a_timed_pendulum(amplitude):
    """The elliptic-integral frequency against a numerically timed free ball."""
    p = PAPER
    w0 = p.omega_abs

    def ball(t, y):
        return [y[1], -(w0**2) * math.sin(y[0])]

    def crossing(t, y):
        return y[0]

    crossing.direction = -1  # released at +amplitude, first downward zero crossing = T/4
    run = solve_ivp(ball, (0, 100), [amplitude, 0.0], events=crossing, rtol=1e-12, atol=1e-14)
    quarter = run.t_events[0][0]
    assert ball_free_frequency(p, amplitude) == pytest.approx(
        2 * math.pi / (4 * quarter), rel=1e-9
    )


def test_backbone_limits_and_inverse():
    assert ball_free_frequency(PAPER, 0.0) == pytest.approx(PAPER.omega_abs, rel=1e-15)
    amplitudes = np.array([0.1, 0.7, 1.3])
    frequencies = ball_free_frequency(PAPER, amplitudes)
    assert np.all(np.diff(frequencies) < 0)  # softening: slower at larger swings
    np.testing.assert_allclose(
        ball_amplitude_at_frequency(PAPER, frequencies), amplitudes, rtol=1e-9
    )
    with pytest.raises(ValueError, match="eta_amplitude"):
        ball_free_frequency(PAPER, 3.5)
