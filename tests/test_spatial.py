"""The spatial model (ball out of its plane) against the planar model and by a second route."""

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import cumulative_simpson, solve_ivp

import bva_lib
from bva_lib import PAPER
from bva_lib.studies import spatial as spatial_study
from bva_lib.studies.response import BallHarmonicBalance
from bva_lib.system import spatial

TIGHT = {"method": "DOP853", "rtol": 1e-12, "atol": 1e-13}
TOWER = dataclasses.replace(PAPER, omega0_y=PAPER.omega0, n_y=PAPER.n_x)  # axisymmetric
MAST = dataclasses.replace(PAPER, omega0_y=1.21, n_y=0.02, nu=0.08, rbar=3.9, n_eta=0.25)
# a state well out of the plane, moving in every direction
START = np.array([0.02, -0.01, 0.3, 0.2, 0.1, 0.05, -0.1, 0.15])


def lagrange_run(params, omega, y0, t_eval, **options):
    rhs = spatial.lagrange_rhs(params, omega, **options)
    return solve_ivp(rhs, (0, t_eval[-1]), y0, t_eval=t_eval, **TIGHT)


@pytest.mark.slow
def test_a_planar_start_is_the_planar_model():
    t = np.linspace(0, 60, 301)
    planar = solve_ivp(bva_lib.rhs, (0, 60), [0.01, 0, 0.2, 0], args=(PAPER, 1.3), t_eval=t,
                       **TIGHT)  # fmt: skip
    for params in (PAPER, TOWER):  # a y-carrier stays at rest: nothing pushes it off the plane
        run = lagrange_run(params, 1.3, [0.01, 0, 0.2, 0, 0, 0, 0, 0], t)
        np.testing.assert_allclose(run.y[[0, 4, 2, 6]], planar.y, rtol=0, atol=1e-10)
        np.testing.assert_array_equal(run.y[[1, 3, 5, 7]], 0.0)


@pytest.mark.parametrize(
    ("params", "options"),
    [(PAPER, {}), (PAPER, {"spin": 0.3}), (TOWER, {}), (MAST, {"direction": 0.7, "spin": -0.2})],
    ids=["fixed-in-y", "spinning", "tower", "mast-oblique-force"],
)
def test_lagrange_and_newton_euler_agree(params, options):
    """Two derivations: the chart with the conserved spin, and Cartesian Newton-Euler."""
    t = np.linspace(0, 30, 61)
    spin = options.get("spin", 0.0)
    lagrange = lagrange_run(params, 1.25, START, t, **options)
    rhs = spatial.newton_euler_rhs(params, 1.25, direction=options.get("direction", 0.0))
    start = spatial.newton_euler_state(START, params, spin)
    newton = solve_ivp(rhs, (0, 30), start, t_eval=t, **TIGHT)
    back = [spatial.lagrange_state(state, params) for state in newton.y.T]
    states = np.array([state for state, _ in back]).T
    moving = [0, 2, 3, 4, 6, 7] + ([1, 5] if spatial.carrier_moves_in_y(params) else [])
    np.testing.assert_allclose(states[moving], lagrange.y[moving], rtol=0, atol=1e-8)
    # the spin about the normal is conserved by Newton-Euler, which does not assume it
    np.testing.assert_allclose([s for _, s in back], spin, atol=1e-9)


@pytest.mark.parametrize("params", [PAPER, MAST], ids=["fixed-in-y", "mast"])
def test_energy_balance(params):
    """d(energy)/dt = power in - power dissipated, integrated along a spatial run."""
    t = np.linspace(0, 10, 20001)
    run = lagrange_run(params, 1.25, START, t, direction=0.4)
    energy = spatial.energy(params, run.y)
    power_in, dissipated = spatial.power(params, run.t, run.y, 1.25, direction=0.4)
    work = cumulative_simpson(power_in - dissipated, x=run.t, initial=0)
    assert np.max(np.abs(energy - energy[0] - work)) < 1e-9 * np.max(np.abs(energy))


def test_planar_energy_and_contact_force_are_the_planar_model_s():
    x, xd, eta, etad = 0.01, 0.3, 0.2, -0.2
    state = [x, 0, eta, 0, xd, 0, etad, 0]
    assert spatial.energy(PAPER, state) == pytest.approx(bva_lib.energy(PAPER, [x, xd, eta, etad]),
                                                         rel=1e-14)  # fmt: skip
    normal, tangential, friction = spatial.contact_force(PAPER, 1.0, state, 1.3)
    x_dd, eta_dd = bva_lib.accelerations(PAPER, 1.0, [x, xd, eta, etad], 1.3)
    planar_normal = bva_lib.normal_reaction(PAPER, eta, etad, x_dd)
    assert normal == pytest.approx(planar_normal, rel=1e-12)
    assert tangential[1] == 0.0
    planar_friction = bva_lib.required_friction(PAPER, eta, etad, eta_dd)
    assert friction == pytest.approx(planar_friction, rel=1e-12)


@pytest.mark.parametrize("params", [PAPER, TOWER], ids=["fixed-in-y", "tower"])
def test_out_of_plane_linearisation_is_the_spatial_model_s(params):
    """The linear out-of-plane equations against finite differences of the full model."""
    rng = np.random.default_rng(3)
    eta, etad, xd, x = rng.uniform(-0.6, 0.6, 4)
    t = 0.7
    planar = np.array([x, 0, eta, 0, xd, 0, etad, 0])
    acc = spatial.lagrange_accelerations(params, t, planar[:4], planar[4:], 1.25)
    mass, damping, stiffness = spatial.out_of_plane_matrices(params, eta, etad, acc[0])
    moving = [1, 3] if spatial.carrier_moves_in_y(params) else [3]
    h = 1e-6

    def accelerations(state):
        return spatial.lagrange_accelerations(params, t, state[:4], state[4:], 1.25)

    columns, in_plane = [], []
    for index in [*moving, *[4 + i for i in moving]]:
        step = np.zeros(8)
        step[index] = h
        up, down = accelerations(planar + step), accelerations(planar - step)
        columns.append((up - down)[moving] / (2 * h))
        in_plane.append(np.max(np.abs(up[[0, 2]] - acc[[0, 2]])))
    numeric = np.array(columns).T  # d(q'')/d(q, q') of the out-of-plane coordinates
    expected = -np.linalg.solve(mass, np.concatenate([stiffness, damping], axis=-1))
    np.testing.assert_allclose(numeric, expected, rtol=1e-6, atol=1e-7)
    # and the in-plane accelerations do not change at first order (the two decouple)
    assert max(in_plane) < 1e-10


@pytest.mark.parametrize(("params", "omega"), [(PAPER, 1.2), (PAPER, 1.32), (TOWER, 1.32)],
                         ids=["stable", "unstable", "tower"])  # fmt: skip
@pytest.mark.slow
def test_out_of_plane_multipliers_against_the_growth_in_time(params, omega):
    """The Floquet multipliers against a small perturbation grown in the full spatial model."""
    response = bva_lib.frequency_response(params, [omega], check_from_rest=False)
    (orbit,) = [o for o in response.orbits[0] if o.stable]
    largest = orbit.out_of_plane_multiplier
    assert response.out_of_plane_multiplier[0] == largest
    assert response.planar_stable[0] == (largest < 1)
    hb = BallHarmonicBalance(params)
    (x, eta), (xd, etad), _ = hb.signals(orbit.coefficients.reshape(-1), omega, [0.0])
    period = 2 * math.pi / omega
    periods = 80
    start = [x[0], 0, eta[0], 1e-7, xd[0], 0, etad[0], 0]
    t = np.arange(periods + 1) * period
    run = solve_ivp(spatial.scalar_lagrange_rhs(params, omega), (0, t[-1]), start, t_eval=t,
                    method="DOP853", rtol=1e-11, atol=1e-15)  # fmt: skip
    size = np.linalg.norm(run.y[[1, 3, 5, 7]] * np.array([[1], [1], [1 / omega], [1 / omega]]),
                          axis=0)  # fmt: skip
    growth = (size[-1] / size[-41]) ** (1 / 40)
    assert growth == pytest.approx(largest, rel=2e-2)


def test_frequency_response_reports_planar_stability_where_it_has_numbers():
    strong = bva_lib.system_from({"f0_g": 0.1})
    response = bva_lib.frequency_response(strong, [1.0, 1.3641441])
    assert response.status.tolist() == ["ok", "detached"]
    assert np.isfinite(response.out_of_plane_multiplier[0])
    assert math.isnan(response.out_of_plane_multiplier[1]) and not response.planar_stable[1]


@pytest.mark.parametrize(
    ("change", "name"),
    [
        ({"omega0_y": -1.0}, "omega0_y"),
        ({"omega0_y": math.nan}, "omega0_y"),
        ({"n_y": -0.1}, "n_y"),
    ],  # fmt: skip
)
def test_bad_carrier_is_refused_with_its_name(change, name):
    with pytest.raises(ValueError, match=name):
        bva_lib.system_from(change)


@pytest.mark.parametrize("direction", [math.nan, math.inf, "x"])
def test_a_force_direction_that_is_not_a_number_is_refused(direction):
    with pytest.raises(ValueError, match="direction"):
        spatial.lagrange_rhs(PAPER, 1.3, direction=direction)(0.0, START)
    with pytest.raises(ValueError, match="direction"):
        spatial.newton_euler_rhs(PAPER, 1.3, direction=direction)


# ---------------------------------------------------------------- spatial steady states


@pytest.fixture(scope="module")
def whirl():
    """The paper's system at 1.32 rad/s, where the planar orbit is unstable out of its plane."""
    return bva_lib.steady_state_spatial(PAPER, 1.32)


@pytest.mark.slow
def test_where_the_plane_is_stable_the_ball_comes_back_to_it():
    state = bva_lib.steady_state_spatial(PAPER, 1.2)
    assert state.status == "planar" and state.valid and "back in the plane" in state.message
    planar = bva_lib.frequency_response(PAPER, [1.2])
    assert planar.planar_stable[0]
    assert state.x_amplitude == pytest.approx(planar.x_amplitude[0], rel=1e-5)
    assert state.mu_max == pytest.approx(planar.mu_max[0], rel=1e-4)
    assert state.psi_amplitude < 1e-6 and state.y_amplitude == 0.0


@pytest.mark.slow
def test_where_it_is_unstable_the_ball_settles_out_of_its_plane(whirl):
    assert not bva_lib.frequency_response(PAPER, [1.32]).planar_stable[0]
    assert whirl.status == "periodic" and whirl.valid
    assert whirl.psi_amplitude > 0.05 and "out of the plane" in whirl.message
    assert whirl.polar_amplitude > whirl.eta_amplitude  # it swings out of the x-z plane
    assert 0 < whirl.normal_min < 1 and 0 < whirl.mu_max < 1


@pytest.mark.slow
def test_the_out_of_plane_motion_is_periodic_by_the_second_route(whirl):
    """Newton-Euler from the settled state comes back to it after one forcing period."""
    period = 2 * math.pi / 1.32
    start = whirl.y[:, -1]
    t0 = whirl.t[-1]
    rhs = spatial.newton_euler_rhs(PAPER, 1.32)
    run = solve_ivp(rhs, (t0, t0 + period), spatial.newton_euler_state(start, PAPER), **TIGHT)
    back, spin = spatial.lagrange_state(run.y[:, -1], PAPER)
    moving = [0, 2, 3, 4, 6, 7]
    np.testing.assert_allclose(back[moving], start[moving], atol=1e-5)
    assert abs(spin) < 1e-9
    # the extremes are the sampled ones refined by a parabola: a little beyond them
    normal, _, friction = spatial.contact_force(PAPER, whirl.t, whirl.y, 1.32)
    assert np.min(normal) - 1e-5 < whirl.normal_min <= np.min(normal)
    assert np.max(friction) <= whirl.mu_max < np.max(friction) + 1e-5


@pytest.mark.slow
def test_leaving_the_model_s_domain_gives_no_numbers():
    strong = bva_lib.system_from({"f0_g": 0.1})
    state = bva_lib.steady_state_spatial(strong, 1.3641441)
    assert state.status in ("rim", "detached") and not state.valid
    assert math.isnan(state.x_amplitude) and math.isnan(state.mu_max)
    run = bva_lib.simulate_spatial(strong, 1.3641441, 200.0, perturbation=0.01)
    assert run.status in ("rim", "detached") and not run.valid
    assert run.t[-1] < 200.0 and ("rim" in run.message or "normal reaction" in run.message)


@pytest.mark.parametrize(
    ("arguments", "name"),
    [
        ({"perturbation": math.nan}, "perturbation"),
        ({"direction": math.inf}, "direction"),
        ({"max_periods": 0}, "max_periods"),
    ],  # fmt: skip
)
def test_bad_arguments_of_the_steady_state_are_refused_by_name(arguments, name):
    with pytest.raises(ValueError, match=name):
        bva_lib.steady_state_spatial(PAPER, 1.3, **arguments)


def test_structure_files_and_the_command_line_take_the_carrier_s_y_motion(tmp_path, capsys):
    from bva_lib.faces import cli

    path = tmp_path / "tower.yaml"
    structure_only = "omega0: 0.85\nnu: 0.03\nn_x: 0.012\nf0_g: 0.012\n"
    path.write_text(structure_only + "omega0_y: 0.85\nn_y: 0.012\n")
    _, structure = bva_lib.load_structure(path)
    assert (structure.params.omega0_y, structure.params.n_y) == (0.85, 0.012)
    (tmp_path / "planar.yaml").write_text(structure_only)
    planar = bva_lib.load_structure(tmp_path / "planar.yaml")[1].params
    assert planar.rbar == structure.params.rbar  # the tuning ignores the y-motion
    structure = ["--omega0", "0.85", "--nu", "0.03", "--n-x", "0.012", "--f0-g", "0.012"]
    assert cli.main(["tune", *structure, "--omega0-y", "1.3", "--n-y", "0.03", "--json"]) == 0
    assert '"omega0_y": 1.3' in capsys.readouterr().out


@pytest.mark.slow
def test_the_command_line_runs_the_spatial_model(capsys):
    import json

    from bva_lib.faces import cli

    assert cli.main(["simulate", "--omega", "1.32", "--spatial", "--steady", "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    state = bva_lib.steady_state_spatial(PAPER, 1.32)
    assert document["status"] == state.status == "periodic"
    assert document["psi_amplitude"] == pytest.approx(state.psi_amplitude, rel=1e-12)
    assert cli.main(["simulate", "--omega", "1.2", "--spatial", "--t-end", "50", "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    assert document["status"] == "completed" and 0 < document["psi_max"] < 0.01
    assert cli.main(["simulate", "--omega", "1.2", "--perturbation", "0.1"]) == 2
    assert "--perturbation applies with --spatial only" in capsys.readouterr().err


# ------------------------------------------------------------------- designing against it


@pytest.mark.slow
def test_the_unstable_band_grows_with_the_force():
    from bva_lib.studies.spatial import planar_band

    omega = np.linspace(1.28, 1.38, 11)
    band = planar_band(PAPER, omega, [0.02, 0.03, 0.04])
    assert band.intervals(0) == []  # weak force: the plane holds
    ((low, high),) = band.intervals(1)  # the paper's force: near the upper peak
    assert 1.30 < low < 1.31 and 1.34 < high < 1.35  # refined between the grid's 1.31-1.34
    assert band.bands[1].refined == [(True, True)]
    assert band.unstable[2].sum() > band.unstable[1].sum()
    direct = bva_lib.frequency_response(bva_lib.system_from({"f0_g": 0.03}), omega)
    np.testing.assert_allclose(band.multiplier[1], direct.out_of_plane_multiplier, rtol=1e-12)


@pytest.mark.slow
def test_the_least_damping_that_keeps_the_ball_planar():
    from bva_lib.studies.spatial import least_planar_n_eta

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


# ----------------------------------------------- starts on the orbit, checks, planar tuning


def test_the_planar_orbit_start_is_on_the_planar_orbit():
    """One forcing period of the planar model from the start comes back to it."""
    start = spatial_study.planar_orbit_start(PAPER, 1.2)
    assert start[[1, 3, 5, 7]].tolist() == [0.0] * 4
    period = 2 * math.pi / 1.2
    run = solve_ivp(bva_lib.rhs, (0, period), start[[0, 4, 2, 6]], args=(PAPER, 1.2), **TIGHT)
    np.testing.assert_allclose(run.y[:, -1], start[[0, 4, 2, 6]], atol=1e-7)
    with pytest.raises(ValueError, match="no stable planar orbit"):
        spatial_study.planar_orbit_start(bva_lib.system_from({"f0_g": 0.1}), 1.3641441)


@pytest.mark.slow
def test_from_the_planar_orbit_the_ball_settles_into_the_same_whirl(whirl):
    start = spatial_study.planar_orbit_start(PAPER, 1.32)
    state = bva_lib.steady_state_spatial(PAPER, 1.32, start=start)
    assert state.status == "periodic" and state.periods < whirl.periods
    for name in ("x_amplitude", "psi_amplitude", "mu_max", "normal_min"):
        assert getattr(state, name) == pytest.approx(getattr(whirl, name), rel=1e-6), name
    with pytest.raises(ValueError, match="start"):
        bva_lib.steady_state_spatial(PAPER, 1.32, start=[0.0, 1.0])


@pytest.mark.parametrize(("params", "omega"), [(PAPER, 1.32), (TOWER, 1.317), (PAPER, 1.0)],
                         ids=["unstable", "tower", "stable"])  # fmt: skip
def test_the_growth_in_time_and_the_monodromy_check_the_multiplier(params, omega):
    check = spatial_study.out_of_plane_growth(params, omega)
    direct = bva_lib.frequency_response(params, [omega], check_from_rest=False)
    assert check.multiplier == direct.out_of_plane_multiplier[0]
    assert check.finite_difference == pytest.approx(check.multiplier, rel=1e-5)
    assert check.growth == pytest.approx(check.multiplier, rel=5e-3)


def test_a_fast_decay_out_of_the_plane_is_still_measured():
    """A heavily damped ball: the perturbation shrinks a thousandfold per period."""
    from bva_lib.studies.structure import load_structure

    system, _ = load_structure(Path(__file__).parent.parent / "examples/family/overdamped.yaml")
    check = spatial_study.out_of_plane_growth(bva_lib.system_from(system), 1.99)
    assert check.multiplier < 0.01
    assert check.finite_difference == pytest.approx(check.multiplier, rel=1e-4)
    assert check.growth == pytest.approx(check.multiplier, rel=2e-2)


def test_the_derivation_checks_pass_for_both_carriers():
    for params in (PAPER, TOWER):
        checks = spatial_study.derivation_checks(params, 1.3, t_end=10.0)
        assert checks.planar_difference < 1e-10 and checks.route_difference < 1e-8
        assert checks.spin_drift < 1e-10 and checks.energy_error < 1e-9


def test_the_quick_band_agrees_with_the_band_from_rest_where_no_orbits_coexist():
    from bva_lib.studies.spatial import planar_band

    omega = np.linspace(1.28, 1.38, 11)
    quick = planar_band(PAPER, omega, [0.03], from_rest=False)
    direct = bva_lib.frequency_response(PAPER, omega)
    assert not direct.coexisting.any()
    np.testing.assert_allclose(quick.multiplier[0], direct.out_of_plane_multiplier, rtol=1e-12)


@pytest.mark.slow
def test_the_nonlinear_tuning_can_keep_the_ball_planar():
    from bva_lib.studies.nonlinear_tuning import nonlinear_optimum, nonlinear_peak

    at_paper = nonlinear_peak(PAPER, n_omega=41, planar=True)
    assert at_paper.status == "not_planar" and at_paper.peak == math.inf
    assert "leaves its plane at" in at_paper.message
    assert nonlinear_peak(PAPER, n_omega=41).status == "ok"  # planar only when asked
    kept = nonlinear_optimum(PAPER, n_omega=41, planar=True, max_solves=3000)
    assert kept.found and kept.start_status == "not_planar"
    setting = dataclasses.replace(PAPER, rbar=kept.rbar, n_eta=kept.n_eta)
    omega = np.linspace(1.0, 1.6, 41)
    response = bva_lib.frequency_response(setting, omega, check_from_rest=False)
    assert response.planar_stable.all()
    assert kept.peak < nonlinear_peak(PAPER, n_omega=41).peak


def test_a_planar_search_with_no_planar_setting_says_so(monkeypatch):
    from bva_lib.studies import nonlinear_tuning

    def never_planar(params, band=None, n_omega=81, *, max_iter=30, planar=False):
        message = "the ball leaves its plane at 1.3 rad/s"
        return nonlinear_tuning.NonlinearPeak(math.inf, math.nan, "not_planar", message, 1)

    monkeypatch.setattr(nonlinear_tuning, "nonlinear_peak", never_planar)
    found = nonlinear_tuning.nonlinear_optimum(PAPER, planar=True)
    assert found.status == "not_planar" and not found.found and found.peak == math.inf
    assert "with the ball in its plane" in found.message and "leaves its plane" in found.message


# ------------------------------------------------------------------- the band's edges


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


def test_the_cross_product_is_numpy_s_bit_for_bit():
    # the right-hand sides take their cross products from spatial.cross (NumPy's products
    # and differences without numpy.cross's generality): the same bits, broadcast alike
    rng = np.random.default_rng(21)
    for shape_a, shape_b in (((3,), (3,)), ((5, 3), (3,)), ((4, 1, 3), (1, 6, 3))):
        a, b = rng.normal(size=shape_a), rng.normal(size=shape_b) * 1e3
        np.testing.assert_array_equal(spatial.cross(a, b), np.cross(a, b))
