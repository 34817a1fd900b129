"""The design map (bva_lib.design.design_map): its points, executors and bad grids."""

import dataclasses
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from bva_lib import PAPER
from bva_lib.design.design_map import design_map
from bva_lib.design.nonlinear_tuning import (
    nonlinear_peak,
)
from bva_lib.linear.optimal import tune

GRID = dict(nu=[0.03, 0.05], detuning=[0.95, 1.05], force_g=[0.01, 0.03])


@pytest.fixture(scope="module")
def serial():
    with ThreadPoolExecutor(max_workers=1) as one:
        return design_map(PAPER, **GRID, n_omega=31, executor=one)


@pytest.mark.slow
def test_map_points_are_the_nonlinear_peaks(serial):
    # one point recomputed directly
    best = tune(dataclasses.replace(PAPER, nu=0.05), "minimax")
    actual = dataclasses.replace(
        PAPER, nu=0.05, omega0=1.3 * 1.05, f0=0.03 * 9.81, rbar=best.rbar, n_eta=best.n_eta
    )
    band = (0.8 * actual.omega0, 1.25 * actual.omega0)
    assert serial.peak[1, 1, 1] == pytest.approx(nonlinear_peak(actual, band, 31).peak, rel=1e-12)
    assert serial.peak.shape == (2, 2, 2) and np.all(serial.reduction > 1)
    np.testing.assert_allclose(
        serial.rbar,
        [t.rbar for t in (tune(dataclasses.replace(PAPER, nu=m), "minimax") for m in GRID["nu"])],
        rtol=1e-12,
    )


@pytest.mark.slow
def test_local_processes_give_the_same_map(serial):
    pooled = design_map(PAPER, **GRID, n_omega=31)  # default: a local process pool
    np.testing.assert_array_equal(pooled.peak, serial.peak)


@pytest.mark.slow
def test_a_local_dask_cluster_gives_the_same_map(serial):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        with distributed.Client(cluster) as client:
            mapped = design_map(PAPER, **GRID, n_omega=31, executor=client)
            via_executor = design_map(PAPER, **GRID, n_omega=31, executor=client.get_executor())
    np.testing.assert_array_equal(mapped.peak, serial.peak)
    np.testing.assert_array_equal(via_executor.peak, serial.peak)


@pytest.mark.parametrize(
    ("changes", "named"),
    [
        ({"nu": [0.0]}, "nu must hold finite real numbers (nu > 0)"),
        ({"nu": [0.05, True]}, "nu must hold finite real numbers"),
        ({"detuning": [1.0, -1.0]}, "detuning must hold finite real numbers (detuning > 0)"),
        ({"force_g": [-0.01]}, "force_g must hold finite real numbers (force_g >= 0)"),
        ({"force_g": [np.nan]}, "force_g must hold finite real numbers"),
        ({"band": (1.25, 0.8)}, "band must be (low, high) with 0 < low < high"),
        ({"n_omega": 2}, "n_omega = 2 is out of range: need n_omega >= 3"),
    ],
)
def test_bad_grid(changes, named):
    grid = {"nu": [0.05], "detuning": [1.0], "force_g": [0.01]} | changes
    with pytest.raises(ValueError) as error:
        design_map(PAPER, **grid)
    assert named in str(error.value)
