"""The sweep of the sliding model over friction coefficients and frequencies (chapter 11)."""

import numpy as np
import pytest

import bva_lib
from bva_lib.sliding.sliding_sweeps import SlidingPeakSweep, sliding_peak_sweep


@pytest.fixture(scope="module")
def sweep():
    return sliding_peak_sweep(bva_lib.PAPER, [0.1, 0.3], [1.25, 1.36], kinetic_ratio=0.75)


def test_shapes_and_coefficients(sweep):
    assert isinstance(sweep, SlidingPeakSweep)
    assert sweep.x_amplitude.shape == sweep.slip_fraction.shape == sweep.valid.shape == (2, 2)
    np.testing.assert_allclose(sweep.mu_k, [0.075, 0.225])
    assert sweep.valid.all() and sweep.converged.dtype == bool


def test_an_entry_is_the_direct_steady_state(sweep):
    direct = bva_lib.steady_state_sliding(bva_lib.PAPER, 1.36, 0.1, 0.75 * 0.1)
    assert sweep.x_amplitude[0, 1] == direct.x_amplitude
    assert sweep.slip_fraction[0, 1] == direct.slip_fraction
    assert sweep.converged[0, 1] == direct.converged


def test_peak_is_the_largest_amplitude_per_coefficient(sweep):
    np.testing.assert_array_equal(sweep.peak, sweep.x_amplitude.max(axis=1))
    columns = np.argmax(sweep.x_amplitude, axis=1)
    np.testing.assert_array_equal(sweep.omega_peak, sweep.omega[columns])


def test_outside_the_domain_there_is_no_number():
    strong = bva_lib.system_from({"f0_g": 0.1})  # the ball detaches at omega2 (chapter 6)
    omega2 = bva_lib.fixed_point_frequencies(strong)[1]
    result = sliding_peak_sweep(strong, [0.5], [omega2])
    assert not result.valid.any()
    assert np.isnan(result.x_amplitude).all() and np.isnan(result.slip_fraction).all()
    assert np.isnan(result.peak).all() and np.isnan(result.omega_peak).all()


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"mu_s": [-0.1]}, "mu_s"),
        ({"mu_s": [True]}, "mu_s"),
        ({"mu_s": []}, "mu_s"),
        ({"mu_s": [[0.1, 0.2]]}, "mu_s"),
        ({"omega": [0.0]}, "omega"),
        ({"omega": []}, "omega"),
        ({"kinetic_ratio": 1.5}, "kinetic_ratio"),
        ({"kinetic_ratio": "0.8"}, "kinetic_ratio"),
    ],
)
def test_bad_input_is_named(kwargs, message):
    arguments = {"mu_s": [0.1], "omega": [1.3]} | kwargs
    with pytest.raises(ValueError, match=message):
        sliding_peak_sweep(bva_lib.PAPER, **arguments)
