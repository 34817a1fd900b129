import dataclasses
import math

import numpy as np
import pytest

from bva_lib import PAPER, Params

VALID = dict(omega0=1.3, nu=0.05, n_x=0.03, f0=0.2943, rbar=4.559, n_eta=0.18, g=9.81)

# one invalid value per field, with the text the message must contain
INVALID = [
    ("omega0", 0.0, "omega0 > 0"),
    ("omega0", -1.0, "omega0 > 0"),
    ("nu", -0.01, "nu >= 0"),
    ("n_x", -0.1, "n_x >= 0"),
    ("f0", -1.0, "f0 >= 0"),
    ("rbar", 0.0, "rbar > 0"),
    ("n_eta", -0.2, "n_eta >= 0"),
    ("g", 0.0, "g > 0"),
]


def test_paper_system():
    assert PAPER.omega0 == 1.3 and PAPER.nu == 0.05 and PAPER.n_x == 0.03
    assert PAPER.f0 == pytest.approx(0.03 * 9.81, rel=1e-15)
    assert (PAPER.rbar, PAPER.n_eta, PAPER.g) == (4.559, 0.18, 9.81)


@pytest.mark.parametrize(("field", "value", "allowed"), INVALID)
def test_out_of_range_field_is_named(field, value, allowed):
    with pytest.raises(ValueError) as error:
        Params(**{**VALID, field: value})
    message = str(error.value)
    assert f"Params.{field}" in message and allowed in message and repr(value) in message


@pytest.mark.parametrize("field", list(VALID))
@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_non_finite_field_is_named(field, value):
    with pytest.raises(ValueError, match=f"Params.{field}"):
        Params(**{**VALID, field: value})


@pytest.mark.parametrize("field", list(VALID))
def test_non_number_field_is_named(field):
    with pytest.raises(ValueError, match=f"Params.{field} must be a real number"):
        Params(**{**VALID, field: "fast"})
    with pytest.raises(ValueError, match=f"Params.{field}"):
        Params(**{**VALID, field: True})


def test_zero_allowed_where_meaningful():
    bare = Params(**{**VALID, "nu": 0.0, "n_x": 0.0, "f0": 0.0, "n_eta": 0.0})
    assert bare.nu == 0.0 and bare.n_eta == 0.0


def test_replace_validates_and_keeps_frozen():
    changed = dataclasses.replace(PAPER, rbar=2.0)
    assert changed.rbar == 2.0 and changed.omega0 == PAPER.omega0
    with pytest.raises(ValueError, match="Params.rbar"):
        dataclasses.replace(PAPER, rbar=-2.0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        PAPER.rbar = 1.0


def test_numpy_scalars_become_floats():
    p = Params(**{**VALID, "rbar": np.float32(2.5), "nu": np.int64(0)})
    assert type(p.rbar) is float and p.rbar == 2.5 and type(p.nu) is float


def test_omega_abs_small_oscillation_frequency():
    # a ball rolling in a fixed cavity is a pendulum of length 1.4 rbar
    assert PAPER.omega_abs == pytest.approx(math.sqrt(9.81 / (1.4 * 4.559)), rel=1e-15)
