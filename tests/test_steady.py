"""The steady state's refined extremes (bva_lib.rolling.steady) across the period boundary."""

import math

import numpy as np
import pytest

from bva_lib.rolling.steady import _refined_extreme


def test_extremes_are_refined_across_the_period_boundary():
    # a peak 0.3 sample before the start of the sampled period, 16 samples
    period, n = 2 * math.pi, 16
    t = np.linspace(0.0, period, n + 1)
    shift = -0.3 * period / n

    def signal(s):
        return math.cos(s - shift)

    values = np.array([signal(s) for s in t])
    assert _refined_extreme(signal, t, values, +1) == pytest.approx(1.0, abs=1e-10)
    assert _refined_extreme(signal, t, values, -1) == pytest.approx(-1.0, abs=1e-10)
