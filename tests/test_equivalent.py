"""The ball's equivalent tuned mass damper (bva_lib.system.equivalent), by other routes.

The frequency against a timed small swing of the rolling ball's own equation
1.4 rbar eta'' = -g sin(eta) and against the backbone's limit; the setting as the inverse
of the frequency and the damping ratio; the mass ratio at hand-worked values and limits.
"""

import math

import pytest
from scipy.integrate import solve_ivp

from bva_lib import PAPER, ball_free_frequency
from bva_lib.system.equivalent import (
    ball_damping_ratio,
    ball_frequency,
    ball_setting,
    carrier_share,
    effective_mass_ratio,
)


@pytest.mark.parametrize(("rbar", "g"), [(0.5, 9.81), (2.0, 9.81), (0.3, 1.62)])
def test_the_frequency_is_that_of_a_timed_small_swing(rbar, g):
    def ball(t, y):
        return [y[1], -g * math.sin(y[0]) / (1.4 * rbar)]

    def crossing(t, y):
        return y[0]

    crossing.direction = -1  # released at rest from a small angle: a quarter period later
    run = solve_ivp(ball, (0, 100), [1e-4, 0.0], events=crossing, rtol=1e-12, atol=1e-16)
    timed = 2 * math.pi / (4 * run.t_events[0][0])
    assert ball_frequency(rbar, g) == pytest.approx(timed, rel=1e-8)


def test_the_frequency_is_the_backbone_s_small_amplitude_limit():
    assert ball_frequency(PAPER.rbar, PAPER.g) == pytest.approx(
        ball_free_frequency(PAPER, 0.0), rel=1e-14
    )


@pytest.mark.parametrize(("omega_a", "zeta_a"), [(1.3, 0.02), (0.4, 0.1), (6.0, 0.0)])
def test_the_setting_gives_back_its_frequency_and_damping_ratio(omega_a, zeta_a):
    rbar, n_eta = ball_setting(omega_a, zeta_a, 9.81)
    assert ball_frequency(rbar, 9.81) == pytest.approx(omega_a, rel=1e-14)
    assert ball_damping_ratio(n_eta, omega_a) == pytest.approx(zeta_a, rel=1e-14, abs=0)


def test_the_mass_ratio_at_hand_worked_values_and_its_limits():
    # nu = 7/2: the swing's 5/7 of it is 5/2, the carrier 1 + 1 = 2: a ratio of 5/4
    assert carrier_share(3.5) == pytest.approx(2.0, rel=1e-15)
    assert effective_mass_ratio(3.5) == pytest.approx(1.25, rel=1e-15)
    assert effective_mass_ratio(0.0) == 0.0
    small = 1e-6  # a light ball: 5 nu / 7, less its spin on the carrier at second order
    assert effective_mass_ratio(small) == pytest.approx(
        5 * small / 7 * (1 - 2 * small / 7), rel=1e-10
    )
    assert effective_mass_ratio(1e12) == pytest.approx(2.5, rel=1e-9)  # all ball: 5/2
