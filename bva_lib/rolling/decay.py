"""Free decay of the nonlinear model and the damping it shows, as a function of amplitude.

Ball absorbers on masts and towers are judged by the logarithmic decrement of a free
decay: the carrier is displaced, released, and its oscillation dies out. With a tuned
ball the carrier's own peaks beat, as energy passes between carrier and ball, so the
ratio of two successive carrier peaks can even exceed 1. The decrement here is read off
the mechanical energy of carrier and ball (:func:`bva_lib.dynamics.model.energy`), which
only falls: over the cycle k from one carrier maximum to the next,

    delta_k = ln(E_k / E_{k+1}) / 2,      zeta_k = delta_k / sqrt(4 pi^2 + delta_k^2),

the logarithmic decrement and the equivalent damping ratio of that cycle, attributed to
the carrier amplitude that holds the cycle's mean energy, sqrt(2 sqrt(E_k E_{k+1})) /
omega0 (the carrier's own peaks being no measure of the motion's size where they beat).
Over the whole decay, ``decay_rate`` is ln(E_0 / E_N) / (2 (t_N - t_0)), the mean rate
sigma of exp(-sigma t), which does not depend on how the cycles are counted. For a
carrier alone (nu = 0) the
energy at a maximum is omega0^2 x^2 / 2, and delta_k is the carrier's own decrement
exactly; at small amplitude the ball's decay is that of the linearised system, whose
modes :func:`bva_lib.loads.spectra.modal_damping` gives.
"""

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize_scalar

from ..dynamics.model import energy
from ..system import validation
from ..system.outcome import OK, SOLVER_FAILED, Outcome
from .steady import simulate

__all__ = ["FreeDecay", "free_decay"]


@dataclass(frozen=True)
class FreeDecay(Outcome):
    """A free decay of the nonlinear model from a displaced carrier (:func:`free_decay`).

    Attributes
    ----------
    t_peaks : ndarray
        Times of the carrier's successive local maxima, s, of either sign (near a node of
        the beating a maximum can be negative); the release at 0 first.
    amplitudes : ndarray
        The carrier's displacement at them, m.
    energies : ndarray
        Mechanical energy of carrier and ball per carrier mass there, J/kg.
    log_decrements : ndarray
        Per cycle between two maxima, ln(E_k / E_{k+1}) / 2 (one fewer than the maxima).
    damping_ratios : ndarray
        Per cycle, the equivalent damping ratio delta / sqrt(4 pi^2 + delta^2).
    cycle_amplitudes : ndarray
        Per cycle, the carrier amplitude of the same mean energy,
        sqrt(2 sqrt(E_k E_{k+1})) / omega0, m.
    eta_max : float
        The ball's largest ``|eta|`` over the decay's samples (64 per period of omega0),
        rad.
    status : str
        ``"ok"``, or how the simulation left the model's domain
        (``"equator"``, ``"detached"``) or failed (``"solver_failed"``); the cycles
        are those completed before.
    message : str
        A sentence on the outcome.
    """

    t_peaks: np.ndarray
    amplitudes: np.ndarray
    energies: np.ndarray
    log_decrements: np.ndarray
    damping_ratios: np.ndarray
    cycle_amplitudes: np.ndarray
    eta_max: float
    status: str
    message: str

    @property
    def valid(self):
        """True when the whole decay stayed inside the model's domain."""
        return self.status == OK

    @property
    def mean_log_decrement(self):
        """The decrement averaged over the N cycles, ``ln(E_0 / E_N) / (2 N)``, as a free
        decay measured over N cycles gives it through the beating of carrier and ball."""
        cycles = len(self.energies) - 1
        if cycles < 1:
            return math.nan
        return float(np.log(self.energies[0] / self.energies[-1]) / (2 * cycles))

    @property
    def decay_rate(self):
        """The mean rate sigma of the decay ``exp(-sigma t)`` of the amplitude over the
        cycles, ``ln(E_0 / E_N) / (2 (t_N - t_0))``, 1/s (NaN without a cycle)."""
        if len(self.energies) < 2:
            return math.nan
        span = self.t_peaks[-1] - self.t_peaks[0]
        return float(np.log(self.energies[0] / self.energies[-1]) / (2 * span))


def free_decay(params, x0, *, cycles=30, rtol=1e-11):
    """Release the carrier from ``x0`` (ball at rest at the bottom, no force) and read the
    damping of each cycle off the decay.

    Parameters
    ----------
    params : Params
        The system; its force is ignored (``f0`` = 0 during the decay).
    x0 : float
        The carrier's initial displacement, m (> 0).
    cycles : int
        Cycles of the carrier's frequency omega0 integrated (>= 2).
    rtol : float
        Relative tolerance of the integration (the absolute one is 1e-10 ``x0``).

    Returns
    -------
    FreeDecay
    """
    x0 = validation.real("x0", x0, low=0.0, low_open=True, unit="m")
    cycles = validation.count("cycles", cycles, 2)
    rtol = validation.real("rtol", rtol, low=0.0, low_open=True)
    free = dataclasses.replace(params, f0=0.0)
    omega = params.omega0  # only sets the sampling: the force is zero
    run = simulate(
        free,
        omega,
        cycles * 2 * math.pi / omega,
        (x0, 0.0, 0.0, 0.0),
        rtol=rtol,
        atol=1e-10 * x0,
        samples_per_period=64,
    )
    x, t = run.x, run.t
    inner = np.flatnonzero((x[1:-1] > x[:-2]) & (x[1:-1] >= x[2:])) + 1  # local maxima
    times = [0.0]
    for i in inner:
        found = minimize_scalar(
            lambda s: -run.solution(s)[0],
            bounds=(t[i - 1], t[i + 1]),
            method="bounded",
            options={"xatol": 1e-10},
        )
        times.append(float(found.x))
    times = np.array(times)
    states = run.solution(times)
    amplitudes, energies = states[0], energy(free, states)
    with np.errstate(divide="ignore", invalid="ignore"):
        decrements = np.log(energies[:-1] / energies[1:]) / 2
    ratios = decrements / np.sqrt(4 * math.pi**2 + decrements**2)
    means = np.sqrt(2 * np.sqrt(energies[:-1] * energies[1:])) / params.omega0
    if run.status == OK:
        message = (
            (
                f"{len(times) - 1} cycles from {x0:.4g} m down to {amplitudes[-1]:.3g} m; "
                f"decrement {decrements[0]:.4g} in the first, {decrements[-1]:.4g} in the "
                "last"
            )
            if len(times) > 1
            else "no cycle completed"
        )
    elif run.status == SOLVER_FAILED:
        message = f"the integration of the decay from {x0:.4g} m failed: {run.message}"
    else:
        message = f"the decay from {x0:.4g} m left the model's domain: {run.message}"
    return FreeDecay(
        t_peaks=times,
        amplitudes=amplitudes,
        energies=energies,
        log_decrements=decrements,
        damping_ratios=ratios,
        cycle_amplitudes=means,
        eta_max=float(np.max(np.abs(run.eta))),
        status=run.status,
        message=message,
    )
