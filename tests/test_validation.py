"""The checks of every argument (bva_lib.system.validation): reals, counts, choices, bands."""

import dataclasses
import math

import numpy as np
import pytest

from bva_lib import PAPER
from bva_lib.system import validation


@pytest.mark.parametrize("value", [True, False, np.bool_(True)])
def test_real_refuses_bools(value):
    with pytest.raises(ValueError, match=r"x must be a real number \(x >= 0\), got"):
        validation.real("x", value, low=0.0)


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf, np.float64("nan")])
def test_real_refuses_non_finite(value):
    with pytest.raises(ValueError, match="x = .* is out of range: need x finite"):
        validation.real("x", value)


@pytest.mark.parametrize("value", ["1.0", None, [1.0], 1j])
def test_real_refuses_non_numbers(value):
    with pytest.raises(ValueError, match="x must be a real number"):
        validation.real("x", value)


def test_real_accepts_numpy_and_int_as_float():
    for value in (np.float32(0.5), np.int64(2), 3, 0.25):
        result = validation.real("x", value)
        assert type(result) is float and result == float(value)


def test_real_open_and_closed_bounds():
    assert validation.real("x", 0, low=0.0) == 0.0
    assert validation.real("x", 1, high=1.0) == 1.0
    with pytest.raises(ValueError, match=r"x = 0.0 is out of range: need x > 0 m$"):
        validation.real("x", 0, low=0.0, low_open=True, unit="m")
    with pytest.raises(ValueError, match=r"need x >= 1 and < 2"):
        validation.real("x", 2.0, low=1.0, high=2.0, high_open=True)
    with pytest.raises(ValueError, match=r"need x >= 1 and < 2"):
        validation.real("x", 0.5, low=1.0, high=2.0, high_open=True)
    assert validation.real("x", 1.5, low=1.0, high=2.0, low_open=True, high_open=True) == 1.5


def test_count_rules():
    assert validation.count("n", 3) == 3 and type(validation.count("n", np.int64(3))) is int
    assert validation.count("n", 5, minimum=1, maximum=5) == 5
    for bad in (True, 3.0, "3", None):
        with pytest.raises(ValueError, match="n must be an integer >= 0"):
            validation.count("n", bad)
    with pytest.raises(ValueError, match=r"n = 0 is out of range: need n >= 1$"):
        validation.count("n", 0, minimum=1)
    with pytest.raises(ValueError, match=r"n = 6 is out of range: need n >= 1 and <= 5"):
        validation.count("n", 6, minimum=1, maximum=5)


def test_choice_lists_what_is_allowed():
    assert validation.choice("method", "h2", ("h2", "minimax")) == "h2"
    with pytest.raises(ValueError, match="method must be one of h2, minimax; got 'best'"):
        validation.choice("method", "best", ("h2", "minimax"))


def test_frequencies_rules():
    np.testing.assert_array_equal(validation.frequencies("omega", 1.3), [1.3])
    np.testing.assert_array_equal(validation.frequencies("omega", [0, 1], allow_zero=True), [0, 1])
    for bad in ([0.0, 1.0], [], [[1.0, 2.0]], [1.0, math.nan], [True], ["1.0"], -1.0):
        with pytest.raises(ValueError, match="omega must be a non-empty 1-D array"):
            validation.frequencies("omega", bad)


def test_reals_keeps_the_shape_and_the_rules():
    array = validation.reals("a", [[0.0, 1.0], [2.0, 3.0]], low=0.0, high=np.pi, high_open=True)
    assert array.shape == (2, 2) and array.dtype == float
    assert validation.reals("a", 0.5).ndim == 0
    for bad in ([0.0, np.pi], [-1.0], [True], "x", [1.0, math.inf]):
        with pytest.raises(ValueError, match=r"a must hold finite real numbers \(a >= 0"):
            validation.reals("a", bad, low=0.0, high=np.pi, high_open=True, unit="rad")


def test_band_rules():
    assert validation.band("band", (1, 2.5)) == (1.0, 2.5)
    assert validation.band("band", np.array([0.5, 0.6])) == (0.5, 0.6)
    for bad in ((2.0, 1.0), (0.0, 1.0), (1.0, 1.0), (1.0, math.inf), (True, 2.0), (1.0,), 1.0):
        with pytest.raises(ValueError, match=r"band must be \(low, high\) with 0 < low < high"):
            validation.band("band", bad)


def test_absorber_needs_a_ball():
    assert validation.absorber("tuning", PAPER) is PAPER
    with pytest.raises(ValueError, match="tuning needs an absorber: Params.nu must be > 0"):
        validation.absorber("tuning", dataclasses.replace(PAPER, nu=0.0))
