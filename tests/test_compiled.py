"""The compiled route of the time integration against its definitions.

The kernels (bva_lib.system.kernels) must give the accelerations, contact forces and
event functions of the vectorised definition (bva_lib.system.model.free_equations, the
spatial model's Lagrange accelerations) at random states; the compiled DOP853
(bva_lib.solvers.dop853) must take SciPy's steps and stop at SciPy's event times, and
every study that uses it must give the numbers of the same study on solve_ivp.
"""

import math
import unittest.mock

import numpy as np
import pytest
from reference import OTHER
from scipy.integrate import solve_ivp
from test_definition import definition, random_states

import bva_lib
from bva_lib import PAPER
from bva_lib.solvers import dop853
from bva_lib.solvers import integrate as integrate_module
from bva_lib.studies import sliding
from bva_lib.studies import spatial as spatial_study
from bva_lib.system import kernels, model, spatial

MAST = bva_lib.system_from({"omega0_y": 1.1 * PAPER.omega0, "n_y": 0.02}, base=PAPER)


def kernel_call(function, kind, p, t, y, size):
    out = np.empty(size)
    function(kind, p, t, np.asarray(y, dtype=float), out)
    return out


@pytest.mark.parametrize("params", [PAPER, OTHER])
@pytest.mark.parametrize("friction", [None, 0.3, -0.3, 0.0])
def test_the_kernels_are_the_definition(params, friction):
    t, y, omega = random_states(30, seed=11)
    expected = definition(params, t, y, omega, friction=friction)
    for k in range(len(t)):
        q, qd = (y[0, k], y[2, k]), (y[1, k], y[3, k])
        n0, n1 = model.normal_coefficients(params, q, qd)
        normal = n0 + n1[0] * expected[0][k] + n1[1] * expected[1][k]
        if friction is None:
            p = kernels.parameters(params, omega[k], mu_s=0.35)
            rolling = kernel_call(kernels.derivatives, kernels.ROLLING, p, t[k], y[:, k], 4)
            rates = [y[1, k], expected[0][k], y[3, k], expected[1][k]]
            np.testing.assert_allclose(rolling, rates, rtol=1e-12, atol=1e-12)
            stick = kernel_call(kernels.derivatives, kernels.STICK, p, t[k],
                                [*y[:, k], 0.1], 5)  # fmt: skip
            tangential = -model.SPIN_INERTIA * params.rbar * expected[1][k]
            assert stick[4] == pytest.approx(tangential / 0.4, rel=1e-12, abs=1e-12)
            events = kernel_call(kernels.event_values, kernels.STICK, p, t[k],
                                 [*y[:, k], 0.1], 3)  # fmt: skip
            np.testing.assert_allclose(events, [math.pi / 2 - abs(y[2, k]), normal,
                                                0.35 * normal - abs(tangential)],
                                       rtol=1e-12, atol=1e-12)  # fmt: skip
        else:
            mode = 1.0 if friction >= 0 else -1.0
            p = kernels.parameters(params, omega[k], slip=friction, mode=mode)
            state = [*y[:, k], 0.2]
            slip = kernel_call(kernels.derivatives, kernels.SLIP, p, t[k], state, 5)
            rates = [y[1, k], expected[0][k], y[3, k], expected[1][k]]
            np.testing.assert_allclose(slip[:4], rates, rtol=1e-12, atol=1e-12)
            assert slip[4] == pytest.approx(-friction * normal / 0.4, rel=1e-12, abs=1e-12)
            events = kernel_call(kernels.event_values, kernels.SLIP, p, t[k], state, 3)
            np.testing.assert_allclose(events, [math.pi / 2 - abs(y[2, k]), normal,
                                                mode * (params.rbar * y[3, k] + 0.2)],
                                       rtol=1e-12, atol=1e-12)  # fmt: skip


@pytest.mark.parametrize("params", [PAPER, MAST], ids=["fixed-in-y", "mast"])
def test_the_spatial_kernel_is_the_lagrange_route(params):
    rng = np.random.default_rng(12)
    for _ in range(20):
        t, omega, direction = rng.uniform(0, 20), rng.uniform(0.5, 2.5), rng.uniform(-1, 1)
        state = np.concatenate([rng.uniform(-1, 1, 2), rng.uniform(-1.2, 1.2, 2),
                                rng.uniform(-1.5, 1.5, 4)])  # fmt: skip
        if not spatial.carrier_moves_in_y(params):
            state[[1, 5]] = 0.0
        p = kernels.spatial_parameters(params, omega, direction=direction)
        rates = kernel_call(kernels.derivatives, kernels.SPATIAL, p, t, state, 8)
        acc = spatial.lagrange_accelerations(params, t, state[:4], state[4:], omega,
                                             direction=direction)  # fmt: skip
        if not spatial.carrier_moves_in_y(params):
            acc = [acc[0], 0.0, acc[2], acc[3]]
        np.testing.assert_allclose(rates[4:], acc, rtol=1e-11, atol=1e-11)
        normal = spatial.contact_force(params, t, state, omega, direction=direction)[0]
        events = kernel_call(kernels.event_values, kernels.SPATIAL, p, t, state, 2)
        assert events[0] == pytest.approx(math.cos(state[2]) * math.cos(state[3]), abs=1e-15)
        assert events[1] == pytest.approx(float(normal), rel=1e-10, abs=1e-10)


def scipy_run(params, omega, t_span, y0, t_eval):
    rhs = model.scalar_rhs(params, omega)

    def fun(t, y):
        a = rhs(t, y)
        return [y[1], a[0], y[3], a[1]]

    def equator(t, y):
        return math.pi / 2 - abs(y[2])

    def detached(t, y):
        return rhs(t, y)[3]

    for event in (equator, detached):
        event.terminal, event.direction = True, -1
    return solve_ivp(fun, t_span, y0, method="DOP853", rtol=1e-10, atol=1e-12,
                     events=[equator, detached], dense_output=True, t_eval=t_eval)  # fmt: skip


@pytest.mark.parametrize(("force_g", "omega"), [(0.05, 1.3), (0.2, 1.3), (0.08, 0.9)])
def test_the_compiled_dop853_takes_scipy_s_steps_and_stops_at_its_events(force_g, omega):
    params = bva_lib.system_from({"f0_g": force_g}, base=PAPER)
    period = 2 * math.pi / omega
    t_eval = period * np.arange(31)
    expected = scipy_run(params, omega, (0, t_eval[-1]), np.zeros(4), t_eval)
    code, which, t_end, ts, y_eval, solution, _ = dop853.run(
        kernels.ROLLING, kernels.parameters(params, omega), 2, (0, t_eval[-1]), np.zeros(4),
        rtol=1e-10, atol=1e-12, t_eval=t_eval)  # fmt: skip
    # the same steps: their sizes differ by rounding in the error estimate (a difference of
    # the stages, summed in another order), relative changes of about 1e-8
    assert len(ts) == len(expected.sol.ts)
    np.testing.assert_allclose(ts, expected.sol.ts, rtol=1e-6)
    np.testing.assert_allclose(y_eval.T, expected.y, rtol=1e-9, atol=1e-11)
    dense = np.linspace(0, ts[-1], 1001)
    np.testing.assert_allclose(solution(dense), expected.sol(dense), rtol=1e-9, atol=1e-11)
    if expected.status == 1:  # an event: the same one at the same time
        assert code == dop853.EVENT_CODE
        times = [e[0] if len(e) else np.inf for e in expected.t_events]
        assert which == int(np.argmin(times))
        assert t_end == pytest.approx(min(times), rel=1e-12)
    else:
        assert code == dop853.COMPLETED_CODE
    assert force_g != 0.2 or code == dop853.EVENT_CODE  # the large force detaches the ball


def test_the_equator_event_and_the_states_at_the_steps_are_scipy_s():
    # thrown upwards fast, the ball stays pressed on the cavity and reaches its equator
    start = [0.0, 0.0, 1.2, 1.5]
    expected = scipy_run(PAPER, 1.3, (0, 20.0), start, None)
    assert expected.status == 1 and len(expected.t_events[0]) == 1  # the equator, in SciPy
    run = dop853.run(kernels.ROLLING, kernels.parameters(PAPER, 1.3), 2, (0, 20.0), start,
                     rtol=1e-10, atol=1e-12)  # fmt: skip
    assert (run.code, run.which) == (dop853.EVENT_CODE, 0)
    assert run.t_end == pytest.approx(expected.t_events[0][0], rel=1e-12)
    assert run.states.shape == expected.y.T.shape  # a state per step, as SciPy gives
    # the step times differ by about 1e-8 (rounding in the step control): compare the
    # trajectory at SciPy's times, and each state with the dense output at its own time
    np.testing.assert_allclose(run.solution(expected.t), expected.y, rtol=1e-9, atol=1e-11)
    np.testing.assert_allclose(run.solution(run.ts), run.states.T, rtol=1e-12, atol=1e-14)
    assert abs(run.states[-1, 2]) == pytest.approx(math.pi / 2, rel=1e-12)
    outcome = integrate_module.integrate(None, (0, 20.0), start, events={
        "equator": (None, "equator at {t:.6g} s"), "detached": (None, "")}, kernel=(
        kernels.ROLLING, kernels.parameters(PAPER, 1.3)))  # fmt: skip
    assert outcome.status == "equator" and outcome.message == f"equator at {run.t_end:.6g} s"
    np.testing.assert_array_equal(outcome.y, run.states.T)


def test_an_empty_span_and_a_wrong_number_of_events():
    run = dop853.run(kernels.ROLLING, kernels.parameters(PAPER, 1.3), 2, (3.0, 3.0),
                     [0.1, 0, 0, 0], rtol=1e-10, atol=1e-12, t_eval=[3.0])  # fmt: skip
    assert run.code == dop853.COMPLETED_CODE and len(run.ts) == 1
    np.testing.assert_array_equal(run.y_eval, [[0.1, 0, 0, 0]])
    np.testing.assert_array_equal(run.solution(3.0), [0.1, 0, 0, 0])
    with pytest.raises(ValueError, match="n_events"):
        dop853.run(kernels.SPATIAL, kernels.spatial_parameters(PAPER, 1.3), 3, (0, 1.0),
                   np.zeros(8), rtol=1e-8, atol=1e-10)  # fmt: skip
    with pytest.raises(ValueError, match="kind"):
        dop853.run(7, kernels.parameters(PAPER, 1.3), 0, (0, 1.0), np.zeros(4), rtol=1e-8,
                   atol=1e-10)  # fmt: skip


def test_an_event_without_a_root_over_its_step_is_a_failure_not_a_time():
    # the root search gets a bracket without a sign change (SciPy's brentq raises there)
    p = kernels.parameters(PAPER, 1.3)
    flat = np.zeros((7, 4))  # a constant interpolant: the events keep their sign
    y = np.zeros(4)
    root = dop853._brentq(kernels.ROLLING, p, 0.0, 1.0, y, flat, 0.0, 1.0, 1, np.empty(4),
                          np.empty(2))  # fmt: skip
    assert math.isnan(root)


def test_a_changed_kernel_source_removes_the_cached_code_that_calls_it(tmp_path):
    from types import SimpleNamespace

    from bva_lib.solvers.numba_cache import forget_stale

    source, cache = tmp_path / "kernels.py", tmp_path / "cache"
    source.write_text("x = 1\n")
    cache.mkdir()
    base = "ball_balance._follow-100.py311"  # how Numba names a function's cache files
    dispatcher = SimpleNamespace(_cache=SimpleNamespace(
        _cache_path=str(cache), _impl=SimpleNamespace(filename_base=base)))  # fmt: skip
    compiled = [cache / f"{base}.nbi", cache / f"{base}.1.nbc", cache / f"{base}.2.nbc"]
    other = cache / "ball_balance._newton-50.py311.nbi"  # another function's: kept
    for path in [*compiled, other]:
        path.write_text("")
    assert forget_stale([dispatcher], [source])  # no record yet: removed
    assert not any(p.exists() for p in compiled) and other.exists()
    for path in compiled:
        path.write_text("")
    assert not forget_stale([dispatcher], [source])  # the same source: kept
    assert all(p.exists() for p in compiled)
    source.write_text("x = 2\n")
    assert forget_stale([dispatcher], [source])  # changed: removed
    assert not any(p.exists() for p in compiled) and other.exists()


def test_the_stale_code_is_looked_for_where_numba_keeps_it(tmp_path):
    # with NUMBA_CACHE_DIR (or a read-only package) Numba caches elsewhere: the stamps are
    # written there, for every module whose compiled code calls the kernels
    import subprocess
    import sys

    script = (
        "from bva_lib.solvers import ball_balance, dop853\n"
        "print(ball_balance._follow._cache._cache_path)\n"
        "print(dop853._run._cache._cache_path)\n"
    )
    env = dict(__import__("os").environ, NUMBA_CACHE_DIR=str(tmp_path))
    out = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True,
                         text=True, check=True).stdout.split()  # fmt: skip
    assert all(path.startswith(str(tmp_path)) for path in out)
    stamps = {p.name.split("-")[0] for p in tmp_path.rglob("*.kernels.sha256")}
    assert {"ball_balance._follow", "ball_balance._newton", "dop853._run"} <= stamps


def test_a_step_below_the_spacing_of_numbers_is_a_failure():
    # at t = 1e20 s the smallest step SciPy allows (ten spacings of the numbers, 163840 s)
    # is longer than the whole span; the step is clipped to the span, which fails the
    # smallest-step test: the integrator must give up and say so
    span = (1e20, 1e20 + 131072.0)
    code, *_ = dop853.run(kernels.ROLLING, kernels.parameters(PAPER, 1.3), 0, span,
                          np.zeros(4), rtol=1e-10, atol=1e-12)  # fmt: skip
    assert code == dop853.FAILED_CODE
    run = integrate_module.integrate(None, span, np.zeros(4), events={}, kernel=(
        kernels.ROLLING, kernels.parameters(PAPER, 1.3)))  # fmt: skip
    assert run.status == integrate_module.FAILED and "failed" in run.message


def without_kernel(*args, kernel=None, **options):
    return integrate_module.integrate(*args, **options)


@pytest.fixture
def compiled_calls(monkeypatch):
    """Counts the compiled integrations, to show a study took the compiled route."""
    calls = []
    original = dop853.run

    def counted(*args, **options):
        calls.append(args[0])
        return original(*args, **options)

    monkeypatch.setattr(dop853, "run", counted)
    return calls


@pytest.mark.parametrize("omega", [1.1, 1.3])
def test_the_steady_state_is_solve_ivp_s(omega, compiled_calls):
    fast = bva_lib.steady_state(PAPER, omega)
    assert set(compiled_calls) == {kernels.ROLLING}
    slow = bva_lib.steady_state(PAPER, omega, compiled=False)
    assert (fast.status, fast.periods) == (slow.status, slow.periods)
    for name in ("x_amplitude", "eta_amplitude", "mu_max", "normal_min"):
        assert getattr(fast, name) == pytest.approx(getattr(slow, name), rel=1e-10)


def test_the_sliding_steady_state_is_solve_ivp_s(compiled_calls):
    fast = sliding.steady_state_sliding(PAPER, 1.3, 0.2, 0.16)
    assert set(compiled_calls) == {kernels.STICK, kernels.SLIP}  # it slides and sticks
    with unittest.mock.patch.object(sliding, "integrate", without_kernel):
        slow = sliding.steady_state_sliding(PAPER, 1.3, 0.2, 0.16)
    assert (fast.status, fast.periods) == (slow.status, slow.periods)
    fast_run = sliding.simulate_sliding(PAPER, 1.3, 60.0, 0.2, 0.16)
    with unittest.mock.patch.object(sliding, "integrate", without_kernel):
        slow_run = sliding.simulate_sliding(PAPER, 1.3, 60.0, 0.2, 0.16)
    assert [kind for _, kind in fast_run.transitions] == [k for _, k in slow_run.transitions]
    assert len(fast_run.transitions) > 2
    np.testing.assert_allclose([t for t, _ in fast_run.transitions],
                               [t for t, _ in slow_run.transitions], rtol=1e-9)  # fmt: skip
    assert fast.x_amplitude == pytest.approx(slow.x_amplitude, rel=1e-10)
    assert fast.x_amplitude > 0


def test_the_spatial_steady_state_is_solve_ivp_s(compiled_calls):
    fast = spatial_study.steady_state_spatial(MAST, 1.25)
    assert set(compiled_calls) == {kernels.SPATIAL}
    with unittest.mock.patch.object(spatial_study, "integrate", without_kernel):
        slow = spatial_study.steady_state_spatial(MAST, 1.25)
    assert (fast.status, fast.periods) == (slow.status, slow.periods)
    for name in ("x_amplitude", "psi_amplitude", "eta_amplitude"):
        assert getattr(fast, name) == pytest.approx(getattr(slow, name), rel=1e-9, abs=1e-12)


@pytest.mark.parametrize("params", [PAPER, OTHER])
def test_the_harmonic_balance_kernel_is_the_residual_and_its_partials(params):
    t, y, omega = random_states(40, seed=13)
    qdd = np.random.default_rng(14).uniform(-3, 3, (2, 40))
    q, qd = (y[0], y[2]), (y[1], y[3])
    p = kernels.parameters(params, 1.0)
    phase = omega * t
    r, *blocks = kernels.rolling_residual(p, phase, q, qd, qdd, partials=True)
    np.testing.assert_allclose(r, model.residual(params, phase, q, qd, qdd, 1.0),
                               rtol=1e-13, atol=1e-13)  # fmt: skip
    expected = model.residual_partials(params, phase, q, qd, qdd, 1.0)
    for got, want in zip(blocks, expected, strict=True):
        np.testing.assert_allclose(got, want, rtol=1e-13, atol=1e-13)
    # a stack of orbits at shared phases, as the harmonic balance calls it
    coordinates = (np.reshape(v, (2, 4, 10)) for v in (y[[0, 2]], y[[1, 3]], qdd))
    stacked = kernels.rolling_residual(p, phase[:10], *coordinates)
    assert stacked.shape == (4, 10, 2)
    np.testing.assert_allclose(stacked[1], model.residual(
        params, phase[:10], y[[0, 2], 10:20], y[[1, 3], 10:20], qdd[:, 10:20], 1.0), rtol=1e-13,
        atol=1e-13)  # fmt: skip


@pytest.mark.parametrize("params", [PAPER, OTHER])
def test_the_compiled_balance_is_the_generic_one(params):
    # the ball's harmonic balance projects its residual in one compiled call; the generic
    # HarmonicBalance does it with NumPy from the residual and partials callables
    from bva_lib.solvers.harmonic_balance import HarmonicBalance
    from bva_lib.studies.response import BallHarmonicBalance

    hb = BallHarmonicBalance(params, harmonics=7)
    omega = 1.2 * params.omega0
    z = hb.solve(omega, hb.linear_guess(omega)).x
    rng = np.random.default_rng(15)
    stack = z + 0.2 * rng.normal(size=(4, hb.size)) * np.max(np.abs(z))
    frequencies = rng.uniform(0.7, 1.6, 4) * params.omega0
    compiled = hb.residual_batch(stack, frequencies, jacobian=True)
    generic = HarmonicBalance.residual_batch(hb, stack, frequencies, jacobian=True)
    for got, want in zip(compiled, generic, strict=True):
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12 * np.max(np.abs(want)))
    np.testing.assert_allclose(hb.residual_batch(stack, frequencies), generic[0], rtol=1e-12,
                               atol=1e-12 * np.max(np.abs(generic[0])))  # fmt: skip


def _orbit_stack(params, harmonics=7, size=4, seed=16):
    from bva_lib.studies.response import BallHarmonicBalance

    hb = BallHarmonicBalance(params, harmonics=harmonics)
    omega = 1.2 * params.omega0
    z = hb.solve(omega, hb.linear_guess(omega)).x
    rng = np.random.default_rng(seed)
    stack = z + 0.2 * rng.normal(size=(size, hb.size)) * np.max(np.abs(z))
    frequencies = rng.uniform(0.7, 1.6, size) * params.omega0
    times = rng.uniform(0.0, 10.0, (size, 9))
    return hb, stack, frequencies, times


@pytest.mark.parametrize("params", [PAPER, OTHER])
def test_the_compiled_signals_and_floquet_generator_are_the_generic_ones(params):
    # the Fourier synthesis at phases of each orbit and the variational generator, compiled,
    # against HarmonicBalance's basis matrices and its NumPy generator from the partials
    from bva_lib.solvers.harmonic_balance import HarmonicBalance, fourier_signals

    hb, stack, frequencies, times = _orbit_stack(params)
    phase = frequencies[:, None] * times
    compiled = fourier_signals(hb.coefficients(stack), frequencies, phase)
    generic = HarmonicBalance.signals_batch(hb, stack, frequencies, phase)
    for got, want in zip(compiled, generic, strict=True):
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12 * np.max(np.abs(want)))
    # phases common to every orbit: their table made once, the same signals bit for bit
    common = fourier_signals(hb.coefficients(stack), frequencies, hb.fine_tau)
    each = np.broadcast_to(hb.fine_tau, (len(stack), hb.fine_tau.size))
    spread = fourier_signals(hb.coefficients(stack), frequencies, each)
    np.testing.assert_array_equal(np.array(common), np.array(spread))
    constant = fourier_signals(np.full((2, 2, 1), 0.5), [1.0, 2.0], hb.fine_tau)  # no harmonic
    np.testing.assert_array_equal(np.array(constant)[0], 0.5)
    np.testing.assert_array_equal(np.array(constant)[1:], 0.0)
    assert np.array(fourier_signals(hb.coefficients(stack[:0]), frequencies[:0],
                                    hb.fine_tau)).shape == (3, 2, 0, hb.fine_tau.size)  # fmt: skip
    got = hb.variational_generator_batch(stack, frequencies)(times)
    want = HarmonicBalance.variational_generator_batch(hb, stack, frequencies)(times)
    assert got.shape == want.shape == (4, 9, 4, 4)
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12 * np.max(np.abs(want)))


@pytest.mark.parametrize("params", [PAPER, MAST], ids=["fixed-in-y", "mast"])
def test_the_out_of_plane_generator_is_the_linearised_spatial_model(params):
    hb, stack, frequencies, times = _orbit_stack(params)
    got = hb.out_of_plane_generator(stack, frequencies)(times)
    phase = frequencies[:, None] * times
    (_, e), (_, ed), (xdd, _) = hb.signals_batch(stack, frequencies, phase)
    mass, damping, stiffness = spatial.out_of_plane_matrices(params, e, ed, xdd)
    m = mass.shape[-1]
    assert got.shape == (4, 9, 2 * m, 2 * m)
    np.testing.assert_allclose(got[..., :m, m:], np.broadcast_to(np.eye(m), (4, 9, m, m)))
    # M q'' = -K q - C q'
    for block, matrix in ((got[..., m:, :m], stiffness), (got[..., m:, m:], damping)):
        np.testing.assert_allclose(mass @ block, -matrix, rtol=1e-12, atol=1e-12)


def test_an_out_of_plane_mass_that_changes_is_solved_at_each_time(monkeypatch):
    # the generator inverts the mass matrix once because it does not change over an orbit;
    # were it to change, each time has its own solve
    hb, stack, frequencies, times = _orbit_stack(MAST)
    matrices = spatial.out_of_plane_matrices

    def changing(params, eta, eta_dot, x_ddot):
        mass, damping, stiffness = matrices(params, eta, eta_dot, x_ddot)
        return mass * (1.5 + np.sin(eta))[..., None, None], damping, stiffness

    monkeypatch.setattr(spatial, "out_of_plane_matrices", changing)
    got = hb.out_of_plane_generator(stack, frequencies)(times)
    (_, e), (_, ed), (xdd, _) = hb.signals_batch(stack, frequencies, frequencies[:, None] * times)
    mass, damping, stiffness = changing(MAST, e, ed, xdd)
    np.testing.assert_allclose(mass @ got[..., 2:, :2], -stiffness, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(mass @ got[..., 2:, 2:], -damping, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("params", [PAPER, MAST], ids=["fixed-in-y", "mast"])
def test_the_compiled_monodromy_is_the_numpy_product(params):
    from bva_lib.solvers.floquet import expm_stack, magnus_product, monodromy_batch

    hb, stack, frequencies, _ = _orbit_stack(params)
    periods = 2 * np.pi / frequencies
    for generator in (hb.variational_generator_batch(stack, frequencies),
                      hb.out_of_plane_generator(stack, frequencies)):  # fmt: skip
        compiled = monodromy_batch(generator, periods, 16)
        numpy_route = monodromy_batch(generator, periods, 16, compiled=False)
        np.testing.assert_allclose(compiled, numpy_route, rtol=1e-12,
                                   atol=1e-12 * np.max(np.abs(numpy_route)))  # fmt: skip
    # one step: the exponential of a large matrix (scaled and squared), against expm_stack
    rng = np.random.default_rng(17)
    a = rng.normal(scale=3.0, size=(3, 1, 4, 4))
    h = np.array([0.5, 1.0, 2.0])
    np.testing.assert_allclose(magnus_product(a, a, h), expm_stack(h[:, None, None] * a[:, 0]),
                               rtol=1e-12, atol=1e-12)  # fmt: skip


@pytest.mark.parametrize(("params", "changes", "max_iter"),
                         [(PAPER, None, 10), (OTHER, None, 10),
                          (PAPER, {"f0_g": 0.05, "n_eta": 0.05}, 10), (PAPER, None, 2)],
                         ids=["paper", "other", "folded", "min-step"])  # fmt: skip
def test_the_compiled_continuation_takes_the_python_loop_s_steps(params, changes, max_iter):
    # the same points, tangents and ending as the loop in Python, through folds (a lightly
    # damped ball at a large force) and where the corrector fails down to the smallest step
    # (two iterations)
    from bva_lib.studies.response import BallHarmonicBalance, branch

    if changes is not None:
        params = bva_lib.system_from(changes, base=params)
    hb = BallHarmonicBalance(params)
    low, high = 0.7 * params.omega0, 1.4 * params.omega0
    least = 1e-2 if max_iter == 2 else 1e-5  # the smallest step
    fast = branch(hb, low, high, describe=False, max_iter=max_iter, min_step=least)
    slow = branch(hb, low, high, describe=False, max_iter=max_iter, min_step=least,
                  compiled=False)  # fmt: skip
    assert fast.status == slow.status and fast.message == slow.message
    assert len(fast.omega) == len(slow.omega) > (0 if max_iter == 2 else 5)
    np.testing.assert_allclose(fast.omega, slow.omega, rtol=1e-11, atol=0)
    np.testing.assert_allclose(fast.z, slow.z, rtol=0, atol=1e-11 * np.max(np.abs(slow.z)))
    np.testing.assert_allclose(fast.tangents, slow.tangents, rtol=0, atol=1e-10)
    if changes is not None:
        assert len(fast.folds) >= 2  # the curve turned back and on
    if max_iter == 2:
        assert fast.status == "min_step"


@pytest.mark.parametrize("params", [PAPER, OTHER])
def test_the_compiled_orbit_extremes_are_the_numpy_description(params):
    # the extremes an orbit is read for, from one compiled pass, against the signals of
    # the generic harmonic balance, contact_forces, required_friction and the NumPy
    # refinement of a sampled minimum; random orbits inside and outside the domain
    from bva_lib.solvers.harmonic_balance import HarmonicBalance, fourier_signals
    from bva_lib.studies.response import _refined_min
    from bva_lib.system.contact import required_friction

    hb, stack, frequencies, _ = _orbit_stack(params, size=12, seed=18)
    stack[6:] *= 6.0  # large swings: over the equator or detached
    phases = np.broadcast_to(hb.fine_tau, (12, hb.fine_tau.size))
    (x, e), (xd, ed), (xdd, edd) = HarmonicBalance.signals_batch(hb, stack, frequencies, phases)
    normal, _ = model.contact_forces(params, (x, e), (xd, ed), (xdd, edd))
    eta_max = np.max(np.abs(e), axis=1)
    normal_min = _refined_min(normal)
    valid = (eta_max < np.pi / 2) & (normal_min > 0)
    with np.errstate(invalid="ignore"):
        mu = required_friction(params, e, ed, edd)
    mu_max = np.where(valid, -_refined_min(-np.where(valid[:, None], mu, 0.0)), np.nan)
    want = np.column_stack([-_refined_min(-x), _refined_min(x), -_refined_min(-e),
                            _refined_min(e), eta_max, normal_min, mu_max])  # fmt: skip
    signals = fourier_signals(hb.coefficients(stack), frequencies, hb.fine_tau)
    got = kernels.orbit_extremes(hb._constants, *signals)
    assert valid.any() and not valid.all()
    np.testing.assert_allclose(got, want, rtol=1e-11, atol=1e-12)
    orbits = hb.orbits(stack, frequencies)
    assert [o.valid for o in orbits] == list(valid)
    np.testing.assert_allclose([o.x_amplitude for o in orbits],
                               (want[:, 0] - want[:, 1]) / 2, rtol=1e-11)  # fmt: skip


@pytest.mark.parametrize("params", [PAPER, OTHER])
def test_the_compiled_newton_takes_newton_batch_s_steps(params):
    # the ball's harmonic balance is solved in one compiled loop; the generic solve_batch
    # runs newton_batch on the same residual: the same iterations, statuses and messages
    from bva_lib.solvers.harmonic_balance import HarmonicBalance

    hb, stack, frequencies, _ = _orbit_stack(params, size=6, seed=19)
    starts = np.array([hb.linear_guess(w) for w in frequencies])
    starts[-1] = np.nan  # a start that is not finite: the residual is not
    for max_iter in (30, 1):
        fast = hb.solve_batch(frequencies, starts, max_iter=max_iter)
        slow = HarmonicBalance.solve_batch(hb, frequencies, starts, max_iter=max_iter)
        assert [r.status for r in fast] == [r.status for r in slow]
        assert [r.message for r in fast] == [r.message for r in slow]
        assert [r.iterations for r in fast] == [r.iterations for r in slow]
        for a, b in zip(fast, slow, strict=True):
            np.testing.assert_allclose(
                a.x, b.x, rtol=0, atol=1e-12 * max(1.0, np.max(np.abs(np.nan_to_num(b.x))))
            )
        statuses = {r.status for r in fast}
        assert statuses == {"converged" if max_iter == 30 else "max_iter", "not_finite"}


def test_the_compiled_newton_and_continuation_at_their_edges():
    # a singular Jacobian, an empty batch, a frequency per start, the fewest points
    from bva_lib.solvers.continuation import continuation as generic
    from bva_lib.solvers.harmonic_balance import HarmonicBalance
    from bva_lib.studies.response import BallHarmonicBalance, branch

    hb, stack, frequencies, _ = _orbit_stack(PAPER, size=3, seed=20)
    singular = BallHarmonicBalance(PAPER, harmonics=7)
    singular._projection[0] = 0.0  # one projected equation reads nothing: J singular
    fast = singular.solve_batch(frequencies, stack)
    slow = HarmonicBalance.solve_batch(singular, frequencies, stack)
    assert [r.status for r in fast] == [r.status for r in slow] == ["singular"] * 3
    assert [r.message for r in fast] == [r.message for r in slow]
    assert [r.iterations for r in fast] == [r.iterations for r in slow]
    assert hb.solve_batch([], np.empty((0, hb.size))) == []
    assert HarmonicBalance.solve_batch(hb, [], np.empty((0, hb.size))) == []
    with pytest.raises(ValueError, match="one frequency per start"):
        hb.solve_batch(frequencies[:2], stack)
    low, high = 0.7 * PAPER.omega0, 1.4 * PAPER.omega0
    one = [branch(hb, low, high, describe=False, max_points=1, compiled=c) for c in (True, False)]
    assert [b.status for b in one] == ["max_points"] * 2 and len(one[0].omega) == 1
    assert one[0].message == one[1].message
    np.testing.assert_allclose(one[0].z, one[1].z, rtol=0, atol=1e-14)
    for compiled in (True, False):
        with pytest.raises(ValueError, match="max_points must be an integer >= 1"):
            branch(hb, low, high, describe=False, max_points=0, compiled=compiled)
    with pytest.raises(ValueError, match="max_points"):
        generic(lambda u, j: u, [0.0], 0.0, 1.0, max_points=0)
    empty = hb.out_of_plane_generator(np.empty((0, hb.size)), np.empty(0))(np.empty((0, 3)))
    assert empty.shape == (0, 3, 2, 2)
