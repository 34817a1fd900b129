"""Large design sweeps: maps over mass ratio, detuning and force level.

Each point of a map is a nonlinear frequency sweep (the peak carrier amplitude
over the resonant band, :func:`bva_lib.design.nonlinear_peak.nonlinear_peak`), so the
points are farmed out to a :mod:`concurrent.futures` executor: local processes by
default, or any other executor, such as a ``dask.distributed`` cluster::

    from dask.distributed import Client
    client = Client("tcp://scheduler:8786")      # or Client(LocalCluster(...))
    design_map(params, ..., executor=client.get_executor())

(a ``Client`` itself is accepted too).
"""

import dataclasses
import itertools
import os
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass

import numpy as np

from ..linear.optimal import tune
from ..system import validation
from ..system.params import Params
from .nonlinear_peak import nonlinear_peak

__all__ = ["DesignMap", "design_map"]


@dataclass(frozen=True)
class DesignMap:
    """Peak carrier amplitudes over a grid of designs, from :func:`design_map`.

    Attributes
    ----------
    nu, detuning, force_g : ndarray
        The grid axes: mass ratios, structure-frequency factors (actual omega0 over
        the design omega0) and force levels (multiples of g).
    peak : ndarray, shape (len(nu), len(detuning), len(force_g))
        Largest steady-state carrier amplitude over the band, m (inf where the ball
        leaves the model's domain).
    reduction : ndarray, same shape
        Peak of the carrier without absorber over ``peak``.
    rbar, n_eta : ndarray, shape (len(nu),)
        The absorber tuned (linear minimax) for each mass ratio on the design structure.
    """

    nu: np.ndarray
    detuning: np.ndarray
    force_g: np.ndarray
    peak: np.ndarray
    reduction: np.ndarray
    rbar: np.ndarray
    n_eta: np.ndarray


def _peak_at(task):
    """One map point (module level, so that process and dask executors can send it)."""
    fields, band, n_omega = task
    return nonlinear_peak(Params(**fields), band, n_omega).peak


def _executor_of(executor):
    if executor is None:
        return ProcessPoolExecutor(max_workers=os.cpu_count() or 1), True
    if hasattr(executor, "get_executor"):
        return executor.get_executor(), False  # a dask.distributed Client
    return executor, False


def design_map(
    params, nu, detuning, force_g, *, band=(0.8, 1.25), n_omega=41, executor=None, progress=None
):
    """Peak carrier amplitude over a grid of mass ratio, detuning and force level.

    Parameters
    ----------
    params : Params
        The design structure (omega0, n_x, g); its nu, f0, rbar and n_eta are replaced
        by the grid values and the tuning.
    nu : array_like
        Mass ratios (> 0); for each the absorber is tuned by the linear minimax method
        on the design structure.
    detuning : array_like
        Actual over design omega0 (> 0): the absorber stays tuned for the design.
    force_g : array_like
        Force levels F0/M as multiples of g (>= 0).
    band : (float, float)
        Band searched for the peak, as multiples of the actual omega0.
    n_omega : int
        Frequencies per band (>= 3).
    executor : concurrent.futures.Executor or dask.distributed.Client, optional
        Where the points run; default a local process pool (one worker per core).
    progress : callable, optional
        Wraps the loop's iterable in a progress bar, called as ``progress(iterable,
        desc=..., unit=...)``: :func:`bva_lib.book.progress.progress` in a notebook.
        None (the default) shows none.

    Returns
    -------
    DesignMap
    """
    nu = np.atleast_1d(validation.reals("nu", nu, low=0.0, low_open=True))
    detuning = np.atleast_1d(validation.reals("detuning", detuning, low=0.0, low_open=True))
    force_g = np.atleast_1d(validation.reals("force_g", force_g, low=0.0))
    band = validation.band("band", band, unit="(multiples of omega0)")
    n_omega = validation.count("n_omega", n_omega, minimum=3)  # as nonlinear_peak needs
    tunings = [tune(dataclasses.replace(params, nu=float(m)), "minimax") for m in nu]
    tasks, bare = [], []
    for (i, m), k, f in itertools.product(enumerate(nu), detuning, force_g):
        actual = dataclasses.replace(
            params,
            nu=float(m),
            omega0=params.omega0 * float(k),
            f0=float(f) * params.g,
            rbar=tunings[i].rbar,
            n_eta=tunings[i].n_eta,
        )
        scaled_band = (band[0] * actual.omega0, band[1] * actual.omega0)
        tasks.append((actual.as_dict(), scaled_band, n_omega))
        w0, n = actual.omega0, actual.n_x
        bare.append(actual.f0 / (2 * n * np.sqrt(w0**2 - n**2)) if n > 0 else np.inf)
    pool, owned = _executor_of(executor)
    try:
        futures = [pool.submit(_peak_at, task) for task in tasks]
        if progress is not None:
            futures = progress(futures, desc="design map", unit="point")
        peaks = np.array([future.result() for future in futures], dtype=float)
    finally:
        if owned:
            pool.shutdown()
    shape = (len(nu), len(detuning), len(force_g))
    peak = peaks.reshape(shape)
    return DesignMap(
        nu,
        detuning,
        force_g,
        peak,
        np.array(bare).reshape(shape) / peak,
        np.array([t.rbar for t in tunings]),
        np.array([t.n_eta for t in tunings]),
    )
