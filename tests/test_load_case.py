"""Design load cases (loads.load_case): a record's own PGA, the linear bare carrier, refusals."""

import dataclasses

import numpy as np
import pytest

from bva_lib import PAPER
from bva_lib.loads import earthquake as eq
from bva_lib.rolling import records


def test_load_cases_refuse_bad_input_and_keep_the_records_own_pga():
    from bva_lib.loads import load_case

    case = load_case.earthquake_case(PAPER, "Imperial_Valley")
    motion = eq.recorded_motion("Imperial_Valley")
    assert f"PGA {motion.peak:.4g}" in case.load
    bare = records.linear_response_to(dataclasses.replace(PAPER, nu=0.0), motion)
    assert case.acceleration_bare == pytest.approx(np.max(np.abs(bare.absolute_acceleration)))
    assert case.reduction > 1
    with pytest.raises(ValueError, match="wind must be a DavenportWind"):
        load_case.wind_case(PAPER, 30.0)
    with pytest.raises(ValueError, match="pga"):
        load_case.earthquake_case(PAPER, "Kobe", pga=-1.0)
    with pytest.raises(ValueError, match="name must be one of"):
        load_case.earthquake_case(PAPER, "Nowhere")


def test_the_bare_carrier_scales_with_the_pga_and_the_ball_does_not_change_the_record():
    # the carrier alone is linear: twice the ground's peak, twice its peaks
    from bva_lib.loads import load_case

    one = load_case.earthquake_case(PAPER, "Kobe", pga=0.5)
    two = load_case.earthquake_case(PAPER, "Kobe", pga=1.0)
    assert two.x_bare == pytest.approx(2 * one.x_bare, rel=1e-9)
    assert two.acceleration_bare == pytest.approx(2 * one.acceleration_bare, rel=1e-9)
    assert "PGA 0.5 m/s^2" in one.load and one.statistic == "peak"
    assert one.reduction == one.acceleration_bare / one.acceleration
