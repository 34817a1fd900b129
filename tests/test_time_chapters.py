"""What the time-domain chapters (04, 05, 06, 11) add to the library, checked by other routes.

The sweep of the sliding model that integrates only where the ball can slip
(``sliding_band_sweep``). The windows and the domain's threshold are in test_thresholds.py.
"""

import numpy as np
import pytest

import bva_lib
from bva_lib import PAPER, steady_state_sliding
from bva_lib.sliding.sliding_sweeps import SlidingBandSweep, sliding_band_sweep, sliding_peak_sweep


@pytest.fixture(scope="module")
def band_sweep():
    band = np.array([1.2, 1.33, 1.4])
    rolling = bva_lib.frequency_response(PAPER, band)
    return rolling, sliding_band_sweep(PAPER, [0.1, 0.5], band, rolling=rolling)


def test_a_lining_above_the_need_is_the_rolling_response(band_sweep):
    rolling, sweep = band_sweep
    assert isinstance(sweep, SlidingBandSweep)
    assert np.all(rolling.mu_max < 0.5) and sweep.rolling[1].all()
    np.testing.assert_array_equal(sweep.x_amplitude[1], rolling.x_amplitude)
    assert np.all(sweep.slip_fraction[1] == 0) and np.all(sweep.periods[1] == 0)
    assert list(sweep.status[1]) == ["ok"] * 3  # the rolling response: sweep.rolling
    direct = steady_state_sliding(PAPER, 1.33, 0.5, 0.4)  # the ball indeed never slips
    assert direct.converged and direct.slip_fraction == 0
    assert direct.x_amplitude == pytest.approx(sweep.x_amplitude[1, 1], rel=1e-6)


def test_a_slippery_lining_is_integrated_as_before(band_sweep):
    rolling, sweep = band_sweep
    assert not sweep.rolling[0].any() and sweep.integrated[0].all()
    before = sliding_peak_sweep(PAPER, [0.1], rolling.omega)
    np.testing.assert_array_equal(sweep.x_amplitude[0], before.x_amplitude[0])
    np.testing.assert_array_equal(sweep.slip_fraction[0], before.slip_fraction[0])
    assert sweep.peak[0] == before.peak[0] and np.all(sweep.periods[0] > 0)
    assert list(sweep.status[0]) == ["ok"] * 3


def test_the_band_sweep_bounds_its_effort():
    sweep = sliding_band_sweep(PAPER, [0.05], [1.33], min_periods=20, max_periods=20)
    assert sweep.status[0, 0] == "not_converged" and not sweep.converged[0, 0]
    assert sweep.valid[0, 0] and sweep.periods[0, 0] == 20 == sweep.max_periods
    tight = sliding_band_sweep(PAPER, [0.05], [1.33], budget=50, min_periods=20)
    assert tight.max_periods == 60 and tight.periods[0, 0] <= 60  # 1.5 * 50 in whole chunks


def test_the_budget_leaves_frequencies_out_evenly():
    band = np.linspace(1.1, 1.45, 5)
    rolling = bva_lib.frequency_response(PAPER, band)
    sweep = sliding_band_sweep(
        PAPER, [0.05, 0.5], band, rolling=rolling, budget=120, min_periods=40, tol=1e-5
    )
    assert sweep.rolling[1].all()  # free: the ball cannot slip, kept everywhere
    integrated = sweep.status[0] != "budget"
    assert integrated.tolist() == [True, False, True, False, True]  # the ends and the middle
    assert np.isnan(sweep.x_amplitude[0, ~integrated]).all() and not sweep.valid[0, 1]
    assert sweep.left_out[0].tolist() == (~integrated).tolist()
    assert sweep.peak[0] == np.nanmax(sweep.x_amplitude[0])
    # shared as it goes: the first may use 1.5 times its share of 120 / 3, in whole chunks
    assert sweep.max_periods == 60 and sweep.periods[0].sum() <= 1.5 * 120
    assert sweep.converged[0, 0]  # then it is the same steady state as without a budget
    alone = steady_state_sliding(PAPER, 1.1, 0.05, 0.04, tol=1e-5)
    assert alone.x_amplitude == pytest.approx(sweep.x_amplitude[0, 0], rel=1e-12)
    assert alone.periods == sweep.periods[0, 0]


def test_the_band_sweep_refuses_a_response_at_other_frequencies():
    rolling = bva_lib.frequency_response(PAPER, [1.2, 1.3])
    with pytest.raises(ValueError, match="rolling"):
        sliding_band_sweep(PAPER, [0.1], [1.2, 1.33], rolling=rolling)
