"""The ball in its bowl in three dimensions: the spatial equations of motion, by two routes.

The carrier translates horizontally (it does not turn): along x as in the paper, and
along y as well when the system gives ``omega0_y``. The ball's centre moves on the sphere
of radius rbar = R - r about the cavity's centre O, fixed in the carrier. Its place is
the unit vector ``u`` from O, in the chart

    u(eta, psi) = (-sin eta cos psi, sin psi, -cos eta cos psi),

where eta is the paper's angle in the x-z plane (psi = 0 is the paper's planar model,
with the same sign: the ball's centre sits at x - rbar sin eta) and psi the angle out of
that plane. The polar angle theta from the bottom has cos theta = cos eta cos psi, so
the chart covers the whole open lower half of the bowl, abs(eta) < pi/2 and abs(psi) < pi/2,
and is regular there: it fails only on the equator, where the model ends anyway.

Rolling without sliding ties the ball's angular velocity w to its centre's velocity
relative to the carrier: rbar u' = r u x w. Only the part of w along the normal u, the
spin s = w . u, is left free, and it is conserved: the contact force acts at r u from
the ball's centre, so its torque is normal to u, and w . u' = 0 by the constraint; hence
d(w . u)/dt = w' . u + w . u' = 0. With the scaled angular velocity
Omega = r w (m/s) the ball's radius r drops out of the equations; the conserved spin
enters as sigma = r s (m/s), and sigma = 0 for every motion that starts without spin,
the planar one included.

Two independent derivations are written here:

- :func:`lagrange_accelerations`: Lagrange's equations in (x, y, eta, psi), with the
  rolling constraint's tangential part substituted into the kinetic energy (legitimate
  because the spin is conserved) and the conserved spin's gyroscopic force
  0.4 sigma u' x u (zero for sigma = 0);
- :func:`newton_euler_rhs`: Newton's and Euler's laws for the ball in Cartesian
  coordinates, with its whole angular velocity vector and the contact force as an
  unknown solved from the rolling constraint at every instant; no chart.

Everything is per unit mass: the carrier rows per carrier mass M (as the paper's
equation for x), the ball's per ball mass m; the contact force per ball weight m g.
Ball damping acts on the ball centre's velocity relative to the carrier in every
direction, -2 n_eta m rbar u'; in the plane it is the paper's n_eta term.
"""

import math

import numpy as np

from ..system.constants import ROLLING_INERTIA, SPIN_INERTIA
from ..system.params import carrier_moves_in_y, force_direction

__all__ = [
    "cross",
    "chart",
    "lagrange_accelerations",
    "lagrange_rhs",
    "scalar_lagrange_rhs",
    "newton_euler_rhs",
    "newton_euler_state",
    "lagrange_state",
    "contact_force",
    "polar_angle",
    "energy",
    "power",
    "out_of_plane_matrices",
]


def cross(a, b):
    """``numpy.cross`` of 3-vectors along the last axis, by the same products and differences
    (bit for bit, a test checks), without its generality's cost on the small arrays of a
    right-hand side."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    a0, a1, a2, b0, b1, b2 = a[..., 0], a[..., 1], a[..., 2], b[..., 0], b[..., 1], b[..., 2]
    return _vector(a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0)


def _vector(a, b, c):
    """The components a, b, c (broadcast against each other) as vectors, shape (..., 3)."""
    if np.ndim(a) == np.ndim(b) == np.ndim(c) == 0:  # one state (solve_ivp's calls)
        return np.array((a, b, c), dtype=float)
    out = np.empty(np.broadcast_shapes(np.shape(a), np.shape(b), np.shape(c)) + (3,))
    out[..., 0], out[..., 1], out[..., 2] = a, b, c
    return out


def _dot(a, b):
    """Sum of a * b over the last axis (``numpy.sum``'s reduction, without its wrapper)."""
    return np.add.reduce(a * b, axis=-1)


def chart(eta, psi):
    """The unit vector u and its first and second derivatives in the chart (eta, psi).

    Parameters
    ----------
    eta, psi : float or ndarray
        Angles, rad.

    Returns
    -------
    u, u_eta, u_psi, u_eta_eta, u_eta_psi, u_psi_psi : ndarray, shape (..., 3)
    """
    se, ce, sp, cp = np.sin(eta), np.cos(eta), np.sin(psi), np.cos(psi)
    zero = np.zeros_like(se * sp)
    vector = _vector
    u = vector(-se * cp, sp, -ce * cp)
    u_eta = vector(-ce * cp, zero, se * cp)
    u_psi = vector(se * sp, cp, ce * sp)
    u_eta_eta = vector(se * cp, zero, ce * cp)
    u_eta_psi = vector(ce * sp, zero, -se * sp)
    u_psi_psi = vector(se * cp, -sp, ce * cp)
    return u, u_eta, u_psi, u_eta_eta, u_eta_psi, u_psi_psi


def polar_angle(eta, psi):
    """Angle of the ball's centre from the bottom of the bowl, rad (pi/2 at the equator)."""
    return np.arccos(np.clip(np.cos(eta) * np.cos(psi), -1.0, 1.0))


def _carrier(params):
    """Frequencies and dampings of the carrier's moving directions, and their count."""
    if carrier_moves_in_y(params):
        return np.array([params.omega0, params.omega0_y]), np.array([params.n_x, params.n_y]), 2
    return np.array([params.omega0]), np.array([params.n_x]), 1


def lagrange_accelerations(params, t, q, qd, omega, *, direction=0.0, spin=0.0):
    """Accelerations (x'', y'', eta'', psi'') from Lagrange's equations.

    The equations, with rho = rbar u the ball centre's place in the carrier, X the
    carrier's displacement (x, y, 0) and a_f = f0 (cos a, sin a) sin(omega t)::

        carrier, per M:   X'' + nu (X'' + rho'')_h + 2 n X' + omega0^2 X = a_f
        ball, per m:      u_k . [X'' + 1.4 rho'' + 0.4 sigma u x u' + g e_z
                                 + 2 n_eta rho'] = 0,   k = eta, psi

    (u_k the derivative of u by k; 0.4 sigma u x u' is the gyroscopic term of the
    conserved spin sigma). With the carrier fixed in y, y = y' = y'' = 0 and the y-row
    is dropped.

    Parameters
    ----------
    params : Params
    t : float or ndarray
        Time, s.
    q, qd : sequence of four float or ndarray
        ``(x, y, eta, psi)`` in m, m, rad, rad and their rates.
    omega : float
        Forcing frequency, rad/s.
    direction : float
        Direction of the force in the x-y plane, rad from the x-axis (0: along x).
    spin : float
        The conserved spin sigma = r (w . u), m/s; 0 for a ball that starts without spin.

    Returns
    -------
    ndarray, shape (..., 4)
        ``(x'', y'', eta'', psi'')``; y'' = 0 for a carrier fixed in y.
    """
    p = params
    x, y, eta, psi = (np.asarray(v, dtype=float) for v in q)
    xd, yd, etad, psid = (np.asarray(v, dtype=float) for v in qd)
    u, u_e, u_p, u_ee, u_ep, u_pp = chart(eta, psi)
    shape = u.shape[:-1]
    velocity_part = (
        u_ee * (etad**2)[..., None]
        + 2 * u_ep * (etad * psid)[..., None]
        + u_pp * (psid**2)[..., None]
    )
    u_dot = u_e * etad[..., None] + u_p * psid[..., None]
    frequencies, dampings, k = _carrier(p)
    cos_a, sin_a = force_direction(direction)
    push = p.f0 * np.sin(omega * np.asarray(t, dtype=float)) * np.broadcast_to(1.0, shape)
    positions, rates, loads = (x, y)[:k], (xd, yd)[:k], (push * cos_a, push * sin_a)[:k]
    n = k + 2
    a = np.zeros(shape + (n, n))
    b = np.zeros(shape + (n,))
    # carrier rows: (1 + nu) X''_i + nu rbar (u_eta_i eta'' + u_psi_i psi'') = ...
    for i in range(k):
        a[..., i, i] = 1 + p.nu
        a[..., i, k] = p.nu * p.rbar * u_e[..., i]
        a[..., i, k + 1] = p.nu * p.rbar * u_p[..., i]
        b[..., i] = (
            loads[i]
            - 2 * dampings[i] * rates[i]
            - frequencies[i] ** 2 * positions[i]
            - p.nu * p.rbar * velocity_part[..., i]
        )
    # ball rows: u_j . (X'' + 1.4 rbar (u_eta eta'' + u_psi psi'' + velocity part) + ...) = 0
    gyroscopic = SPIN_INERTIA * spin * cross(u, u_dot)
    rest = ROLLING_INERTIA * p.rbar * velocity_part + gyroscopic + 2 * p.n_eta * p.rbar * u_dot
    rest[..., 2] += p.g
    for row, u_j in ((k, u_e), (k + 1, u_p)):
        for i in range(k):
            a[..., row, i] = u_j[..., i]
        a[..., row, k] = ROLLING_INERTIA * p.rbar * _dot(u_j, u_e)
        a[..., row, k + 1] = ROLLING_INERTIA * p.rbar * _dot(u_j, u_p)
        b[..., row] = -_dot(u_j, rest)
    solved = np.linalg.solve(a, b[..., None])[..., 0]
    out = np.zeros(shape + (4,))
    out[..., 0] = solved[..., 0]
    if k == 2:
        out[..., 1] = solved[..., 1]
    out[..., 2:] = solved[..., k:]
    return out


def lagrange_rhs(params, omega, *, direction=0.0, spin=0.0):
    """First-order form of :func:`lagrange_accelerations` for :func:`scipy.integrate.solve_ivp`.

    Returns
    -------
    callable
        ``f(t, y)`` with ``y = (x, y, eta, psi, x', y', eta', psi')``.
    """
    force_direction(direction)  # a bad direction is refused here, not in the integrator

    fixed = not carrier_moves_in_y(params)

    def rhs(t, state):
        acc = lagrange_accelerations(
            params, t, state[:4], state[4:], omega, direction=direction, spin=spin
        )
        rates = np.array(state[4:], dtype=float)
        if fixed:
            rates[1] = 0.0  # y stays where it is (0): the carrier does not move along y
        return np.concatenate([rates, acc])

    return rhs


def scalar_lagrange_rhs(params, omega, *, direction=0.0, spin=0.0):
    """:func:`lagrange_rhs` for one state, by its compiled kernel (solve_ivp calls it per stage).

    The carrier rows give x'' (and y'') in terms of eta'' and psi''; put into the two
    ball rows they leave a 2 x 2 system, solved by Cramer's rule
    (:func:`bva_lib.compiled.kernels.derivatives` with ``SPATIAL``). A test checks it
    against :func:`lagrange_accelerations` at random states.

    Returns
    -------
    callable
        ``f(t, y)`` with ``y = (x, y, eta, psi, x', y', eta', psi')``, an array.
    """
    from ..compiled import kernels

    constants = kernels.spatial_parameters(params, omega, direction=direction, spin=spin)
    derivatives, kind = kernels.derivatives, kernels.SPATIAL

    def rhs(t, state):
        out = np.empty(8)
        derivatives(kind, constants, float(t), np.asarray(state, dtype=float), out)
        return out

    return rhs


def contact_force(params, t, state, omega, *, direction=0.0, spin=0.0):
    """The contact force on the ball from a state of the Lagrange route, per ball weight.

    From the ball's translation, m (X'' + rho'') = -m g e_z + F - 2 n_eta m rho'.

    Parameters
    ----------
    params : Params
    t : float or ndarray
        Time, s.
    state : array_like, shape (8,) or (8, n)
        ``(x, y, eta, psi, x', y', eta', psi')``.
    omega, direction, spin
        As for :func:`lagrange_accelerations`.

    Returns
    -------
    normal : float or ndarray
        R_N / (m g), the reaction pressing the ball onto the bowl (> 0 in contact).
    tangential : ndarray, shape (..., 3)
        The tangential force vector / (m g), in carrier axes.
    friction : float or ndarray
        norm(tangential) / normal, the least friction coefficient that keeps it rolling
        (NaN where the normal reaction is not positive).
    """
    p = params
    state = np.asarray(state, dtype=float)
    q, qd = state[:4], state[4:]
    acc = lagrange_accelerations(p, t, q, qd, omega, direction=direction, spin=spin)
    eta, psi, etad, psid = q[2], q[3], qd[2], qd[3]
    u, u_e, u_p, u_ee, u_ep, u_pp = chart(eta, psi)
    etadd, psidd = acc[..., 2], acc[..., 3]
    u_dot = u_e * np.asarray(etad)[..., None] + u_p * np.asarray(psid)[..., None]
    u_ddot = (
        u_e * etadd[..., None]
        + u_p * psidd[..., None]
        + u_ee * (np.asarray(etad) ** 2)[..., None]
        + 2 * u_ep * (np.asarray(etad) * psid)[..., None]
        + u_pp * (np.asarray(psid) ** 2)[..., None]
    )
    carrier = np.zeros_like(u)
    carrier[..., 0], carrier[..., 1] = acc[..., 0], acc[..., 1]
    force = carrier + p.rbar * u_ddot + 2 * p.n_eta * p.rbar * u_dot
    force[..., 2] += p.g
    along = np.sum(force * u, axis=-1)
    normal = -along / p.g
    tangential = (force - along[..., None] * u) / p.g
    size = np.linalg.norm(tangential, axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        friction = np.where(normal > 0, size / normal, np.nan)
    return normal, tangential, friction


def lagrange_state(newton_euler, params):
    """The Lagrange route's state ``(x, y, eta, psi, rates)`` and spin of a Newton-Euler state."""
    k = 2 if carrier_moves_in_y(params) else 1
    s = np.asarray(newton_euler, dtype=float)
    position, rate = np.zeros(2), np.zeros(2)
    position[:k], rate[:k] = s[:k], s[k : 2 * k]
    rho, scaled = s[2 * k : 2 * k + 3], s[2 * k + 3 : 2 * k + 6]
    u = rho / np.linalg.norm(rho)
    u_dot = cross(u, scaled) / params.rbar
    psi = math.asin(np.clip(u[1], -1, 1))
    eta = math.atan2(-u[0], -u[2])
    _, u_e, u_p, *_ = chart(eta, psi)
    rates = np.linalg.lstsq(np.stack([u_e, u_p], axis=1), u_dot, rcond=None)[0]
    return np.concatenate([position, [eta, psi], rate, rates]), float(scaled @ u)


def newton_euler_state(lagrange, params, spin=0.0):
    """The Newton-Euler state of a Lagrange state ``(x, y, eta, psi, rates)`` with ``spin``.

    The Newton-Euler state is ``(X, X', rho, Omega)``: the carrier's moving coordinates
    and rates (x, or x and y), the ball centre's place in the carrier (m) and its
    scaled angular velocity Omega = r w (m/s), Omega = rho' x u + sigma u.
    """
    k = 2 if carrier_moves_in_y(params) else 1
    s = np.asarray(lagrange, dtype=float)
    u, u_e, u_p, *_ = chart(s[2], s[3])
    rho_dot = params.rbar * (u_e * s[6] + u_p * s[7])
    scaled = cross(rho_dot, u) + spin * u
    return np.concatenate([s[:k], s[4 : 4 + k], params.rbar * u, scaled])


def newton_euler_rhs(params, omega, *, direction=0.0):
    """Newton's and Euler's laws for carrier and ball, the contact force an unknown.

    State ``(X, X', rho, Omega)`` (see :func:`newton_euler_state`). At each instant,
    with u = rho / norm(rho), rho' = u x Omega (rolling), the force f = F/m of the bowl on
    the ball and the carrier's accelerations X'' solve::

        ball:     X'' + rho'' = -g e_z + f - 2 n_eta rho',
                  rho'' = u' x Omega + u x Omega',   0.4 Omega' = u x f   (Euler),
        carrier:  X''_h = a_f - 2 n X' - omega0^2 X - nu (f - 2 n_eta rho')_h,

    a linear system of k + 3 equations in (X''_h, f).

    Returns
    -------
    callable
        ``f(t, state)`` for :func:`scipy.integrate.solve_ivp`.
    """
    p = params
    frequencies, dampings, k = _carrier(p)
    cos_a, sin_a = force_direction(direction)
    load = np.array([cos_a, sin_a])[:k]
    n = k + 3
    matrix = np.zeros((n, n))
    matrix[:k, :k] = np.eye(k)
    nu_eye, ball_eye, eye = p.nu * np.eye(k), 3.5 * np.eye(3), np.eye(k)  # made once

    def rhs(t, state):
        position, rate = state[:k], state[k : 2 * k]
        rho, scaled = state[2 * k : 2 * k + 3], state[2 * k + 3 :]
        u = rho / math.sqrt(rho @ rho)
        rho_dot = cross(u, scaled)
        u_dot = rho_dot / p.rbar
        a = matrix.copy()
        # carrier rows: X''_h + nu f_h = a_f - 2 n X' - omega0^2 X + 2 nu n_eta rho'_h
        a[:k, k : k + k] += nu_eye
        b = np.empty(n)
        b[:k] = (
            p.f0 * math.sin(omega * t) * load
            - 2 * dampings * rate
            - frequencies**2 * position
            + 2 * p.nu * p.n_eta * rho_dot[:k]
        )
        # ball rows: 3.5 f - 2.5 u (u . f) - X''_3 = g e_z + 2 n_eta rho' + u' x Omega
        a[k:, k:] = ball_eye - 2.5 * np.outer(u, u)
        a[k : k + k, :k] -= eye
        b[k:] = 2 * p.n_eta * rho_dot + cross(u_dot, scaled)
        b[k + 2] += p.g
        solved = np.linalg.solve(a, b)
        accel, force = solved[:k], solved[k:]
        return np.concatenate([rate, accel, rho_dot, cross(u, force) / SPIN_INERTIA])

    return rhs


def _planar_carrier(params, state):
    """The rows of a Lagrange state, with y = y' = 0 for a carrier fixed in y."""
    rows = [np.asarray(row, dtype=float) for row in state]
    if not carrier_moves_in_y(params):
        rows[1], rows[5] = np.zeros_like(rows[1]), np.zeros_like(rows[5])
    return rows


def energy(params, state, spin=0.0):
    """Mechanical energy per carrier mass of a Lagrange state, J/kg::

        e = X'.X'/2 + nu/2 (X' + rho').(X' + rho') + 0.2 nu rho'.rho' + 0.2 nu sigma^2
            + omega0^2 x^2/2 + omega0_y^2 y^2/2 + nu g (rbar + rho_z)

    In the plane it is :func:`bva_lib.dynamics.model.energy`.
    """
    p = params
    x, y, eta, psi, xd, yd, etad, psid = _planar_carrier(p, state)
    u, u_e, u_p, *_ = chart(eta, psi)
    rho_dot = p.rbar * (u_e * np.asarray(etad)[..., None] + u_p * np.asarray(psid)[..., None])
    absolute = rho_dot.copy()
    absolute[..., 0] += xd
    absolute[..., 1] += yd
    omega_y = p.omega0_y if carrier_moves_in_y(p) else 0.0
    kinetic = (xd**2 + yd**2) / 2 + p.nu / 2 * np.sum(absolute**2, axis=-1)
    kinetic = kinetic + 0.2 * p.nu * (np.sum(rho_dot**2, axis=-1) + spin**2)
    potential = (p.omega0**2 * x**2 + omega_y**2 * y**2) / 2 + p.nu * p.g * (
        p.rbar + p.rbar * u[..., 2]
    )
    return kinetic + potential


def power(params, t, state, omega, *, direction=0.0):
    """Power of the force and power dissipated by the dampers, per carrier mass, W/kg.

    Along a solution d(:func:`energy`)/dt = input - dissipated.
    """
    p = params
    _, _, eta, psi, xd, yd, etad, psid = _planar_carrier(p, state)
    _, u_e, u_p, *_ = chart(eta, psi)
    rho_dot = p.rbar * (u_e * np.asarray(etad)[..., None] + u_p * np.asarray(psid)[..., None])
    cos_a, sin_a = force_direction(direction)
    n_y = p.n_y if carrier_moves_in_y(p) else 0.0
    push = p.f0 * np.sin(omega * np.asarray(t, dtype=float))
    dissipated = 2 * p.n_x * xd**2 + 2 * n_y * yd**2
    dissipated = dissipated + 2 * p.n_eta * p.nu * np.sum(rho_dot**2, axis=-1)
    return push * (cos_a * xd + sin_a * yd), dissipated


def out_of_plane_matrices(params, eta, eta_dot, x_ddot):
    """The out-of-plane motion linearised about a planar motion, M q'' + C q' + K(t) q = 0.

    About psi = 0 (and y = 0) the out-of-plane coordinates q = (y, psi) (or psi alone for
    a carrier fixed in y) decouple from the in-plane ones at first order, by the
    symmetry y -> -y, psi -> -psi, and obey::

        (1 + nu) y'' + nu rbar psi'' + 2 n_y y' + omega0_y^2 y = 0,
        y'' + 1.4 rbar psi'' + 2 n_eta rbar psi'
            + (g cos eta + x'' sin eta + 1.4 rbar eta'^2) psi = 0.

    Parameters
    ----------
    params : Params
    eta, eta_dot, x_ddot : ndarray
        The planar motion's angle, rate and carrier acceleration at some times.

    Returns
    -------
    mass, damping, stiffness : ndarray, shape (..., m, m)
        With m = 2 for a carrier that moves in y, else 1.
    """
    p = params
    eta = np.asarray(eta, dtype=float)
    shape = eta.shape
    stiff_psi = (
        p.g * np.cos(eta)
        + x_ddot * np.sin(eta)
        + ROLLING_INERTIA * p.rbar * np.asarray(eta_dot) ** 2
    )
    if not carrier_moves_in_y(p):
        ones = np.ones(shape + (1, 1))
        return (
            ROLLING_INERTIA * p.rbar * ones,
            2 * p.n_eta * p.rbar * ones,
            stiff_psi[..., None, None],
        )
    mass = np.broadcast_to(
        np.array([[1 + p.nu, p.nu * p.rbar], [1.0, ROLLING_INERTIA * p.rbar]]), shape + (2, 2)
    ).copy()
    damping = np.broadcast_to(np.diag([2 * p.n_y, 2 * p.n_eta * p.rbar]), shape + (2, 2)).copy()
    stiffness = np.zeros(shape + (2, 2))
    stiffness[..., 0, 0] = p.omega0_y**2
    stiffness[..., 1, 1] = stiff_psi
    return mass, damping, stiffness
