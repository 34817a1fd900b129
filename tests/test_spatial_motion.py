"""Spatial motion (spatial.spatial_motion): the ball's steady whirl out of its plane."""

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from spatial_cases import TIGHT, TOWER

import bva_lib
from bva_lib import PAPER
from bva_lib.dynamics import spatial_model as spatial
from bva_lib.spatial import spatial_motion as spatial_study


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
    ],
)
def test_bad_carrier_is_refused_with_its_name(change, name):
    with pytest.raises(ValueError, match=name):
        bva_lib.system_from(change)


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
    assert state.status in ("equator", "detached") and not state.valid
    assert math.isnan(state.x_amplitude) and math.isnan(state.mu_max)
    run = bva_lib.simulate_spatial(strong, 1.3641441, 200.0, perturbation=0.01)
    assert run.status in ("equator", "detached") and not run.valid
    assert run.t[-1] < 200.0 and ("equator" in run.message or "normal reaction" in run.message)


@pytest.mark.parametrize(
    ("arguments", "name"),
    [
        ({"perturbation": math.nan}, "perturbation"),
        ({"direction": math.inf}, "direction"),
        ({"max_periods": 0}, "max_periods"),
    ],
)
def test_bad_arguments_of_the_steady_state_are_refused_by_name(arguments, name):
    with pytest.raises(ValueError, match=name):
        bva_lib.steady_state_spatial(PAPER, 1.3, **arguments)


def test_structure_files_and_the_command_line_take_the_carrier_s_y_motion(tmp_path, capsys):
    from bva_lib import cli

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

    from bva_lib import cli

    assert cli.main(["simulate", "--omega", "1.32", "--spatial", "--steady", "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    state = bva_lib.steady_state_spatial(PAPER, 1.32)
    assert document["status"] == state.status == "periodic"
    assert document["psi_amplitude"] == pytest.approx(state.psi_amplitude, rel=1e-12)
    assert cli.main(["simulate", "--omega", "1.2", "--spatial", "--t-end", "50", "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    assert document["status"] == "ok" and 0 < document["psi_max"] < 0.01
    assert cli.main(["simulate", "--omega", "1.2", "--perturbation", "0.1"]) == 2
    assert "--perturbation applies with --spatial only" in capsys.readouterr().err


# ------------------------------------------------------------------- designing against it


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


@pytest.mark.parametrize(
    ("params", "omega"),
    [(PAPER, 1.32), (TOWER, 1.317), (PAPER, 1.0)],
    ids=["unstable", "tower", "stable"],
)
def test_the_growth_in_time_and_the_monodromy_check_the_multiplier(params, omega):
    check = spatial_study.out_of_plane_growth(params, omega)
    direct = bva_lib.frequency_response(params, [omega], check_from_rest=False)
    assert check.multiplier == direct.out_of_plane_multiplier[0]
    assert check.finite_difference == pytest.approx(check.multiplier, rel=1e-5)
    assert check.growth == pytest.approx(check.multiplier, rel=5e-3)


def test_a_fast_decay_out_of_the_plane_is_still_measured():
    """A heavily damped ball: the perturbation shrinks a thousandfold per period."""
    from bva_lib.design.structure import load_structure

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


# ------------------------------------------------------------------- the band's edges
