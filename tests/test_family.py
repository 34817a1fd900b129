"""Property-based tests over the family of structures the book is built for.

Systems are drawn (Hypothesis) from the family the book must cover: omega0 from 0.3 to
6 rad/s, nu from 0.005 to 0.15, a carrier damping ratio from 0.2 % to 5 %, a force
from 0.001 to 0.08 g, the absorber tuned (a closed form, to keep the examples quick)
or given and detuned. Every library call the chapters make must give a finite result
or a clear, named status (the ball left the model's domain; a solver failed; no
solution of the paper's method) with a message, never NaN or inf silently and never
an unexpected exception.
"""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import bva_lib
from bva_lib.design.nonlinear_tuning import nonlinear_peak
from bva_lib.linear.optimal import mean_square_response, peak_amplitude

QUICK = settings(
    max_examples=25, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)
SLOW = settings(
    max_examples=8, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)

STATUSES = {"ok", "equator", "detached", "solver_failed"}


@st.composite
def structures(draw):
    """A structure file's content drawn from the family, absorber tuned or given."""
    omega0 = draw(st.floats(0.3, 6.0))
    nu = draw(st.floats(0.005, 0.15))
    zeta = draw(st.floats(0.002, 0.05))
    force_g = draw(st.floats(0.001, 0.08))
    system = {"omega0": omega0, "nu": nu, "n_x": zeta * omega0, "f0_g": force_g}
    if draw(st.booleans()):
        return system | {"tuning": draw(st.sampled_from(["den_hartog", "ioi_ikeda"]))}
    # given absorber: the ball's frequency off the carrier's by a factor, any damping
    detuning = draw(st.floats(0.7, 1.4))
    absorber_zeta = draw(st.floats(0.01, 0.3))
    omega_abs = detuning * omega0
    return system | {"rbar": 9.81 / (1.4 * omega_abs**2), "n_eta": 1.4 * absorber_zeta * omega_abs}


def resolve(system):
    return bva_lib.structure_from(system).params


@QUICK
@given(structures())
def test_linear_calls_give_finite_results(system):
    params = resolve(system)
    omega1, omega2 = bva_lib.fixed_point_frequencies(params)
    assert 0 < omega1 < params.omega0 < omega2
    peaks = bva_lib.linear_peaks(params)
    assert peaks and all(math.isfinite(p.amplitude) and p.amplitude > 0 for p in peaks)
    assert peak_amplitude(params) == max(p.amplitude for p in peaks)
    bare = bva_lib.bare_peak(params)
    assert math.isfinite(bare.amplitude) and bare.amplitude > 0
    assert math.isfinite(mean_square_response(params))
    heights = bva_lib.fixed_point_heights(params, "n_eta", [params.n_eta])
    assert np.all(np.isfinite(heights))


@QUICK
@given(structures())
def test_the_paper_s_tuning_steps_give_a_crossing_or_say_there_is_none(system):
    params = resolve(system)
    try:
        rbar = bva_lib.equal_height_rbar(params)
    except ValueError as error:  # the named outcome: no crossing
        assert "no rbar with equal heights" in str(error)
    else:
        assert math.isfinite(rbar) and rbar > 0
        a1, a2 = bva_lib.fixed_point_heights(params, "rbar", [rbar])[0]
        assert a1 == pytest.approx(a2, rel=1e-7)
    crossings = bva_lib.equal_height_n_eta(params)
    assert crossings.ndim == 1 and np.all(np.isfinite(crossings)) and np.all(crossings > 0)
    curve = bva_lib.equal_height_curve(params, [params.rbar])
    assert curve.shape in ((0, 3), (1, 3)) and np.all(np.isfinite(curve))


@QUICK
@given(structures(), st.sampled_from(["den_hartog", "nishihara_asami", "ioi_ikeda", "h2"]))
def test_tunings_give_a_setting_a_real_absorber_can_have(system, method):
    params = resolve(system)
    result = bva_lib.tune(params, method)
    assert math.isfinite(result.rbar) and math.isfinite(result.n_eta) and result.peak > 0
    tuned = bva_lib.system_from({"rbar": result.rbar, "n_eta": result.n_eta}, base=params)
    bva_lib.design.structure.check_structure(tuned)


@pytest.mark.slow
@SLOW
@given(structures())
def test_the_nonlinear_response_is_finite_or_names_why_not(system):
    params = resolve(system)
    omega1, omega2 = bva_lib.fixed_point_frequencies(params)
    omega = np.linspace(0.85 * omega1, 1.15 * omega2, 15)
    response = bva_lib.frequency_response(params, omega)
    assert set(response.status) <= STATUSES
    ok = response.valid
    for name in ("x_amplitude", "eta_amplitude", "mu_max", "normal_min"):
        values = getattr(response, name)
        assert np.all(np.isfinite(values[ok])), name
        assert np.all(np.isnan(values[~ok])), name
    assert np.all(response.normal_min[ok] > 0) and np.all(response.eta_amplitude[ok] < np.pi / 2)
    assert all(message for message in response.messages)
    assert not (response.left_domain & response.solver_failed).any()
    peak = nonlinear_peak(params, band=(omega[0], omega[-1]), n_omega=15)
    expected = {"ok": math.isfinite, "left_domain": math.isinf, "solver_failed": math.isnan}
    assert expected[peak.status](peak.peak) and peak.message


@pytest.mark.slow
@SLOW
@given(structures())
def test_a_bounded_steady_state_is_finite_or_names_why_not(system):
    params = resolve(system)
    omega2 = bva_lib.fixed_point_frequencies(params)[1]
    state = bva_lib.steady_state(params, omega2, max_periods=200)
    assert state.status in {"ok", "not_converged", "equator", "detached", "solver_failed"}
    assert state.message
    numbers = (state.x_amplitude, state.eta_amplitude, state.mu_max, state.normal_min)
    if state.valid:
        assert all(math.isfinite(v) for v in numbers) and state.normal_min > 0
    else:
        assert all(math.isnan(v) for v in numbers)


@QUICK
@given(structures())
def test_the_chapters_windows_follow_the_system(system):
    """Frequency bands frame the fixed points and linear peaks; grids resolve the peaks."""
    from bva_lib.design.nonlinear_peak import peak_widths
    from bva_lib.design.nonlinear_tuning import frequency_grid, resonant_band
    from bva_lib.linear.fixed_points import fixed_point_band
    from bva_lib.rolling.thresholds import decay_time, transient_window

    params = resolve(system)
    omega1, omega2 = bva_lib.fixed_point_frequencies(params)
    peaks = [peak.omega for peak in bva_lib.linear_peaks(params)]
    low, high = resonant_band(params)
    assert 0 < low < min(omega1, *peaks) and high > max(omega2, *peaks)
    low_fp, high_fp = fixed_point_band(params, include=peaks)
    assert 0 < low_fp < min(omega1, *peaks) and high_fp > max(omega2, *peaks)
    grid = frequency_grid(params, (low, high), 61)
    assert grid[0] == pytest.approx(low) and grid[-1] == pytest.approx(high)
    assert np.all(np.diff(grid) > 0) and len(grid) >= 61
    for omega, width in peak_widths(params):
        if low < omega < high:  # at least a few points across each half-power width
            assert np.count_nonzero(np.abs(grid - omega) < width) >= 3, (omega, width)
    tau = decay_time(params)
    assert math.isfinite(tau) and tau > 0
    window = transient_window(params, omega2)
    period = 2 * math.pi / omega2
    assert 19 * period <= window.t_end <= 401 * period
    assert window.message and "nan" not in window.message
