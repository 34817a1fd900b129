"""The model's domain (rolling.domain): its events, the start's checks, the derived samples."""

import math

import numpy as np
import pytest
from reference import OTHER

import bva_lib
from bva_lib import PAPER
from bva_lib.rolling import domain


def normal_by_hand(params, eta, eta_dot, x_ddot_absolute):
    """R_N / (m g) from the ball's momentum balance across the cavity, written out here."""
    return np.cos(eta) + (x_ddot_absolute * np.sin(eta) + params.rbar * eta_dot**2) / params.g


def test_the_events_are_the_equator_and_the_lost_contact():
    seen = []

    def contact_of(t, y):
        seen.append((t, y[2]))
        return 0.25

    events = domain.domain_events(contact_of)
    assert set(events) == {"equator", "detached"}
    equator, equator_message = events["equator"]
    detached, detached_message = events["detached"]
    # the equator's event: the distance of |eta| to pi/2, zero there, of either sign of eta
    for eta in (0.0, 0.5, -1.2):
        assert equator(0.0, [0.0, 0.0, eta, 0.0]) == pytest.approx(math.pi / 2 - abs(eta))
    assert equator(0.0, [0.0, 0.0, -math.pi / 2, 0.0]) == pytest.approx(0.0, abs=1e-15)
    assert detached(1.5, [0.0, 0.0, 0.3, 0.0]) == 0.25 and seen == [(1.5, 0.3)]
    assert "equator" in equator_message.format(t=2.0) and "2.000 s" in equator_message.format(
        t=2.0
    )
    assert "detaches" in detached_message.format(t=1.0)


@pytest.mark.parametrize("eta", [math.pi / 2, -math.pi / 2, 2.0])
def test_a_start_at_or_beyond_the_equator_is_refused(eta):
    with pytest.raises(ValueError, match="eta must satisfy"):
        domain.check_start_state([0.0, 0.0, eta, 0.0])


def test_a_start_inside_is_taken_as_it_is():
    np.testing.assert_array_equal(
        domain.check_start_state([0.1, 0.2, 1.5, -0.3]), [0.1, 0.2, 1.5, -0.3]
    )
    with pytest.raises(ValueError, match="y0"):
        domain.check_start_state([0.0, 0.0, 0.0])


@pytest.mark.parametrize(
    ("x", "eta", "pressed"),
    [(0.0, 1.4, True), (50.0, 1.4, False), (50.0, -1.4, True), (-50.0, -1.4, False)],
)
def test_the_start_must_press_on_the_cavity(x, eta, pressed):
    # the carrier far from rest pulls the cavity away from a ball high on its wall: the
    # normal reaction by hand, from the accelerations at the start, says which
    y0 = np.array([x, 0.0, eta, 0.0])
    x_ddot, _ = bva_lib.accelerations(PAPER, 0.0, y0, 1.3)
    assert (normal_by_hand(PAPER, eta, 0.0, x_ddot) > 0) == pressed
    if pressed:
        domain.check_start_contact(PAPER, 1.3, y0)
    else:
        with pytest.raises(ValueError, match="not pressed on the cavity"):
            domain.check_start_contact(PAPER, 1.3, y0)


@pytest.mark.parametrize("params", [PAPER, OTHER], ids=["paper", "other"])
def test_the_samples_along_a_trajectory_are_the_contact_by_hand(params):
    rng = np.random.default_rng(8)
    t = rng.uniform(0.0, 10.0, 30)
    y = np.vstack(
        [
            rng.normal(0.0, 0.3, 30),
            rng.normal(size=30),
            rng.uniform(-1.0, 1.0, 30),
            rng.normal(size=30),
        ]
    )
    ground = rng.normal(0.0, 0.5, 30)
    x_ddot, eta_ddot, mu, normal, tangential = domain.along_trajectory(
        params, 1.2, t, y, ground=ground
    )
    want_x, want_eta = bva_lib.accelerations(params, t, y, 1.2, ground)
    np.testing.assert_allclose(x_ddot, want_x, rtol=1e-13)
    np.testing.assert_allclose(eta_ddot, want_eta, rtol=1e-13)
    # the contact takes the absolute acceleration x'' + a_g
    np.testing.assert_allclose(
        normal, normal_by_hand(params, y[2], y[3], x_ddot + ground), rtol=1e-12, atol=1e-14
    )
    # along the equations of motion the friction only spins the ball: -0.4 rbar eta'' / g
    np.testing.assert_allclose(
        tangential, -0.4 * params.rbar * eta_ddot / params.g, rtol=1e-10, atol=1e-13
    )
    pressed = normal > 0
    np.testing.assert_allclose(
        mu[pressed], np.abs(tangential[pressed]) / normal[pressed], rtol=1e-10
    )
    assert np.all(np.isnan(mu[~pressed]))
