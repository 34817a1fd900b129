"""The out-of-plane band (spatial.plane_band): its edges, charts and least planar damping."""

import dataclasses

import numpy as np
import pytest
from spatial_cases import TOWER

import bva_lib
from bva_lib import PAPER
from bva_lib.spatial import spatial_motion as spatial_study


@pytest.mark.slow
def test_the_unstable_band_grows_with_the_force():
    from bva_lib.spatial.plane_band import plane_band_chart

    omega = np.linspace(1.28, 1.38, 11)
    band = plane_band_chart(PAPER, omega, [0.02, 0.03, 0.04])
    assert band.intervals(0) == []  # weak force: the plane holds
    ((low, high),) = band.intervals(1)  # the paper's force: near the upper peak
    assert 1.30 < low < 1.31 and 1.34 < high < 1.35  # refined between the grid's 1.31-1.34
    assert band.bands[1].refined == [(True, True)]
    assert band.unstable[2].sum() > band.unstable[1].sum()
    direct = bva_lib.frequency_response(bva_lib.system_from({"f0_g": 0.03}), omega)
    np.testing.assert_allclose(band.multiplier[1], direct.out_of_plane_multiplier, rtol=1e-12)


@pytest.mark.slow
def test_the_least_damping_that_keeps_the_ball_planar():
    from bva_lib.spatial.plane_band import least_planar_n_eta

    omega = np.linspace(1.30, 1.35, 6)
    found = least_planar_n_eta(PAPER, omega, bracket=(0.12, 0.3), rtol=1e-2)
    assert found.status == "found" and PAPER.n_eta < found.n_eta < 0.2
    above = bva_lib.frequency_response(dataclasses.replace(PAPER, n_eta=found.n_eta), omega)
    below = bva_lib.frequency_response(dataclasses.replace(PAPER, n_eta=0.98 * found.n_eta), omega)
    assert above.valid.all() and above.planar_stable.all()
    assert not below.planar_stable.all()
    assert least_planar_n_eta(PAPER, omega, bracket=(0.25, 0.3)).status == "below_bracket"
    # without a bracket: stepped out from the system's own n_eta, the same answer
    stepped = least_planar_n_eta(PAPER, omega, rtol=1e-2, from_rest=False)
    assert stepped.status == "found"
    assert stepped.n_eta == pytest.approx(found.n_eta, rel=2e-2)
    with pytest.raises(ValueError, match="bracket"):
        least_planar_n_eta(PAPER, omega, bracket=(0.3, 0.1))


def test_the_quick_band_agrees_with_the_band_from_rest_where_no_orbits_coexist():
    from bva_lib.spatial.plane_band import plane_band_chart

    omega = np.linspace(1.28, 1.38, 11)
    quick = plane_band_chart(PAPER, omega, [0.03], from_rest=False)
    direct = bva_lib.frequency_response(PAPER, omega)
    assert not direct.coexisting.any()
    np.testing.assert_allclose(quick.multiplier[0], direct.out_of_plane_multiplier, rtol=1e-12)


FIXED = dataclasses.replace(PAPER, omega0_y=None, n_y=0.0)


@pytest.fixture(scope="module")
def band_on_grids():
    """The paper's band of out-of-plane instability from two grids over 1.0-1.6 rad/s."""
    bands = {}
    for n in (31, 121):
        response = bva_lib.frequency_response(
            FIXED, np.linspace(1.0, 1.6, n), check_from_rest=False
        )
        bands[n] = bva_lib.out_of_plane_band(FIXED, response)
    return bands


def test_the_band_s_edges_do_not_depend_on_the_grid(band_on_grids):
    coarse, fine = band_on_grids[31], band_on_grids[121]
    assert coarse.refined == fine.refined == [(True, True)]
    np.testing.assert_allclose(coarse.intervals, fine.intervals, rtol=0, atol=2e-6)
    ((low, high),) = fine.intervals
    assert fine.text == f"{low:#.4g}–{high:#.4g}" and fine.width == pytest.approx(high - low)


@pytest.mark.parametrize("side", [0, 1])
def test_the_band_s_edges_are_where_the_multiplier_crosses_one(band_on_grids, side):
    """Second route: the multiplier a little inside and outside each edge, from new solves of
    the response there, and from the monodromy of the full spatial model."""
    edge = band_on_grids[121].intervals[0][side]
    inward = 1.0 if side == 0 else -1.0
    for offset, unstable in ((2e-3 * inward, True), (-2e-3 * inward, False)):
        at = edge + offset
        direct = bva_lib.frequency_response(FIXED, [at], check_from_rest=False)
        assert (direct.out_of_plane_multiplier[0] > 1.0) == unstable
        check = spatial_study.out_of_plane_growth(FIXED, at, periods=4)
        assert (check.finite_difference > 1.0) == unstable


def test_a_band_that_reaches_the_grid_s_end_keeps_the_grid_s_edge():
    omega = np.linspace(1.31, 1.33, 5)  # inside the band: no crossing to refine
    response = bva_lib.frequency_response(FIXED, omega, check_from_rest=False)
    band = bva_lib.out_of_plane_band(FIXED, response)
    assert band.intervals == [(1.31, 1.33)] and band.refined == [(False, False)]


def test_no_band_where_the_plane_is_stable():
    response = bva_lib.frequency_response(TOWER, np.linspace(1.0, 1.6, 31), check_from_rest=False)
    band = bva_lib.out_of_plane_band(TOWER, response)
    assert band.intervals == [] and band.text == "" and band.width == 0.0


def test_a_bad_tolerance_of_the_band_is_refused_by_name(band_on_grids):
    response = bva_lib.frequency_response(FIXED, [1.3], check_from_rest=False)
    with pytest.raises(ValueError, match="xtol"):
        bva_lib.out_of_plane_band(FIXED, response, xtol=0.0)
