"""Helper library of the ball vibration absorber book.

The physics of the paper "Mathematical Model of the Damping Process in a One
System with a Ball Vibration Absorber": the parameter set, the nonlinear
equations of motion, the linear amplitude-frequency characteristic, the
equal-peaks tuning, and one plotting style for the whole book.
"""

from .design.structure import Structure, load_structure, structure_from, system_from
from .dynamics.contact import normal_reaction, required_friction, tangential_reaction
from .dynamics.model import accelerations, energy, power, rhs
from .linear.afc import (
    LinearPeak,
    afc_terms,
    bare_carrier,
    bare_peak,
    linear_amplitude,
    linear_peaks,
    linear_response,
)
from .linear.fixed_points import (
    equal_height_curve,
    equal_height_n_eta,
    equal_height_rbar,
    fixed_point_frequencies,
    fixed_point_heights,
)
from .linear.optimal import TuningResult, tune
from .rolling.backbone import ball_free_frequency
from .rolling.response import (
    FrequencyResponse,
    ResponseExtreme,
    continuation,
    frequency_response,
    response_extreme,
)
from .rolling.steady import Simulation, SteadyState, simulate, steady_state
from .rolling.thresholds import SteadyStateSweep, detachment_threshold, steady_state_sweep
from .sliding.sliding import (
    SlidingSimulation,
    SlidingSteadyState,
    simulate_sliding,
    steady_state_sliding,
)
from .sliding.sliding_sweeps import SlidingPeakSweep, sliding_peak_sweep
from .spatial.plane_band import PlaneBand, out_of_plane_band
from .spatial.spatial_motion import (
    SpatialRun,
    SpatialSteadyState,
    simulate_spatial,
    steady_state_spatial,
)
from .system.constants import G
from .system.params import PAPER, Params, is_paper

__all__ = [
    "G",
    "PAPER",
    "Params",
    "system_from",
    "is_paper",
    "Structure",
    "structure_from",
    "load_structure",
    "LinearPeak",
    "afc_terms",
    "linear_amplitude",
    "linear_peaks",
    "linear_response",
    "bare_carrier",
    "bare_peak",
    "accelerations",
    "rhs",
    "energy",
    "power",
    "normal_reaction",
    "tangential_reaction",
    "required_friction",
    "Simulation",
    "SteadyState",
    "simulate",
    "steady_state",
    "SteadyStateSweep",
    "steady_state_sweep",
    "FrequencyResponse",
    "frequency_response",
    "ResponseExtreme",
    "response_extreme",
    "PlaneBand",
    "out_of_plane_band",
    "SpatialRun",
    "simulate_spatial",
    "SpatialSteadyState",
    "steady_state_spatial",
    "continuation",
    "ball_free_frequency",
    "TuningResult",
    "tune",
    "SlidingSimulation",
    "SlidingSteadyState",
    "simulate_sliding",
    "steady_state_sliding",
    "SlidingPeakSweep",
    "sliding_peak_sweep",
    "detachment_threshold",
    "fixed_point_frequencies",
    "fixed_point_heights",
    "equal_height_rbar",
    "equal_height_n_eta",
    "equal_height_curve",
]
