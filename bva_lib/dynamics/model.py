"""The system's definition, written once: mass matrix, forces and the contact force.

Generalised coordinates ``q = (x, eta)``: the carrier's displacement (m) and the
ball's angle from the vertical (rad); first-order state ``y = (x, x_dot, eta,
eta_dot)``. Every solver of the library (time integration, harmonic balance,
Floquet stability, the linearisation, the sliding model) takes its equations
from the functions of this module, and nowhere else.

**Newton-Euler form with the friction force free.** Per carrier mass (first
row, the horizontal momentum of carrier and ball, (4.13)) and per ball mass
(second row, the ball centre along the tangent tau = (-cos eta, sin eta)),
with T = R_tau / m the tangential contact force per ball mass (m/s^2)::

    (1 + nu) x'' - nu rbar cos(eta) eta'' = f0 sin(omega t) - 2 n_x x' - omega0^2 x
                                             - nu rbar sin(eta) eta'^2
    -cos(eta) x'' + rbar eta''             = T - g sin(eta) - 2 n_eta rbar eta'

and the normal force per ball mass (6.4) and the ball's spin (u = r phi_dot,
m/s, J = 0.4 m r^2)::

    N = g cos(eta) + x'' sin(eta) + rbar eta'^2,        0.4 u' = T.

**Rolling** (the paper's model): u = -rbar eta', so T = -0.4 rbar eta'' and the
second row becomes -cos(eta) x'' + 1.4 rbar eta'' = -g sin(eta) - 2 n_eta rbar eta',
which is (4.14) times -1. **Slipping** (:mod:`bva_lib.sliding.sliding`): T = -s mu_k N
with s the sign of the slip velocity. Both follow from :func:`free_equations` and
:func:`normal_coefficients` with one term added to the mass matrix.

**Base excitation** (:mod:`bva_lib.loads.earthquake`): when the carrier's support
moves with a ground acceleration a_g(t), x is the carrier's displacement relative to
the ground and the inertia terms take the absolute acceleration x'' + a_g of the
carrier: the forces gain ``-(1 + nu) a_g`` in the carrier row and ``cos(eta) a_g`` in
the ball row (``ground`` of :func:`free_equations`), and the normal force is (6.4) with
x'' + a_g in place of x''. The friction pure rolling needs, (6.7), is unchanged: it
holds the ball's accelerations only.

The rolling mass matrix has determinant rbar (1.4 (1 + nu) - nu cos^2 eta) > 0,
so it is never singular.
"""

import numpy as np

from ..system.constants import SPIN_INERTIA

__all__ = [
    "LOAD",
    "free_equations",
    "normal_coefficients",
    "mass_matrix",
    "forces",
    "residual",
    "residual_partials",
    "accelerations",
    "rhs",
    "scalar_rhs",
    "linearisation",
    "state_space",
    "contact_forces",
    "energy",
    "power",
    "ground_load",
]

LOAD = np.array([1.0, 0.0])
"""Where the external force f0 sin(omega t) enters, the carrier row only."""


def _signals(q, qd):
    x, eta = (np.asarray(v) * 1.0 for v in q)  # floats, or complex for complex steps
    xd, etad = (np.asarray(v) * 1.0 for v in qd)
    return x, eta, xd, etad


def free_equations(params, t, q, qd, omega, ground=0.0, force=0.0):
    """Mass matrix and forces of carrier and ball centre with the friction force left free.

    Parameters
    ----------
    params : Params
    t : float or ndarray
        Time, s.
    q, qd : sequence of two float or ndarray
        ``(x, eta)`` in m, rad and their rates in m/s, rad/s.
    omega : float
        Forcing frequency, rad/s.
    ground : float or ndarray
        The ground's acceleration a_g at ``t``, m/s^2 (0: a fixed support); x is then
        relative to the ground.
    force : float or ndarray
        A force per carrier mass at ``t`` besides the harmonic one (a sampled wind
        force), m/s^2, on the carrier row.

    Returns
    -------
    mass : ndarray, shape (..., 2, 2)
        ``[[1 + nu, -nu rbar cos eta], [-cos eta, rbar]]``.
    force : ndarray, shape (..., 2)
        Right-hand sides in m/s^2, without the friction force T; with a moving ground
        the inertia of its acceleration, ``-(1 + nu) a_g`` and ``cos(eta) a_g``.
    friction_row : ndarray, shape (2,)
        Where T enters: ``(0, 1)`` (the ball-centre row only).
    """
    p = params
    x, eta, xd, etad = _signals(q, qd)
    s, c = np.sin(eta), np.cos(eta)
    shape = np.broadcast_shapes(
        np.shape(t), np.shape(ground), np.shape(force), x.shape, eta.shape, xd.shape, etad.shape
    )
    dtype = np.result_type(x, eta, xd, etad, float)  # complex for complex-step derivatives
    mass = np.empty(shape + (2, 2), dtype=dtype)
    mass[..., 0, 0] = 1 + p.nu
    mass[..., 0, 1] = -p.nu * p.rbar * c
    mass[..., 1, 0] = -c
    mass[..., 1, 1] = p.rbar
    force_total = p.f0 * np.sin(omega * np.asarray(t, dtype=float)) + force
    right = np.empty(shape + (2,), dtype=dtype)
    right[..., 0] = -2 * p.n_x * xd - p.omega0**2 * x - p.nu * p.rbar * s * etad**2
    right[..., 1] = -p.g * s - 2 * p.n_eta * p.rbar * etad
    right += LOAD * np.asarray(force_total)[..., None]
    if np.any(ground != 0):  # the ground's inertia: minus the first column of the mass
        right[..., 0] -= (1 + p.nu) * ground
        right[..., 1] += c * ground
    return mass, right, np.array([0.0, 1.0])


def normal_coefficients(params, q, qd, ground=0.0):
    """The normal force per ball mass as ``N = n0 + n1 @ q''`` (6.4).

    ``ground`` is the ground's acceleration a_g, m/s^2 (:func:`free_equations`), with
    q'' relative to the ground.

    Returns
    -------
    n0 : ndarray
        ``g cos eta + rbar eta'^2 + a_g sin eta``, m/s^2.
    n1 : ndarray, shape (..., 2)
        ``(sin eta, 0)``: the part proportional to the accelerations.
    """
    _, eta, _, etad = _signals(q, qd)
    n0 = params.g * np.cos(eta) + params.rbar * etad**2 + ground * np.sin(eta)
    n1 = np.stack([np.sin(eta), np.zeros_like(eta)], axis=-1)
    return n0, n1


def _rolling(params, mass, row):
    """The rolling mass matrix from the free one: the spin's share 0.4 rbar added in the
    ball row (T = -0.4 rbar eta'' moved to the left). Changes ``mass`` in place."""
    mass[..., :, 1] += SPIN_INERTIA * params.rbar * row
    return mass


def mass_matrix(params, q):
    """Mass matrix M(q) of the rolling model, shape (..., 2, 2).

    The free matrix of :func:`free_equations` plus the spin's share 0.4 rbar in the
    ball row (T = -0.4 rbar eta'' moved to the left).
    """
    zero = np.zeros_like(np.asarray(q[0], dtype=float))
    mass, _, row = free_equations(params, 0.0, q, (zero, zero), 0.0)
    return _rolling(params, mass, row)


def forces(params, t, q, qd, omega, ground=0.0, force=0.0):
    """Forces f(t, q, q') of the rolling model, M(q) q'' = f, shape (..., 2), m/s^2
    (``ground`` and ``force`` as in :func:`free_equations`)."""
    return free_equations(params, t, q, qd, omega, ground, force)[1]


def residual(params, t, q, qd, qdd, omega):
    """r = M(q) q'' - f(t, q, q') of the rolling model, shape (..., 2), m/s^2."""
    qdd = np.stack([np.asarray(v, dtype=float) for v in qdd], axis=-1)
    mass, force, row = free_equations(params, t, q, qd, omega)  # M and f of one evaluation
    return (_rolling(params, mass, row) @ qdd[..., None])[..., 0] - force


def residual_partials(params, t, q, qd, qdd, omega):
    """Partial derivatives of :func:`residual` with respect to q, q' and q''.

    Returns
    -------
    dr_dq, dr_dqd, dr_dqdd : ndarray, shape (..., 2, 2)
        ``[..., i, j]`` is the derivative of residual i with respect to coordinate j
        (``dr_dqdd`` is the mass matrix).
    """
    p = params
    x, eta, xd, etad = _signals(q, qd)
    xdd, etadd = (np.asarray(v, dtype=float) for v in qdd)
    s, c = np.sin(eta), np.cos(eta)
    shape = np.broadcast_shapes(np.shape(t), x.shape, eta.shape, xdd.shape, etadd.shape)
    nr = p.nu * p.rbar
    dq, dqd = np.zeros(shape + (2, 2)), np.zeros(shape + (2, 2))
    dq[..., 0, 0] = p.omega0**2
    dq[..., 0, 1] = nr * s * etadd + nr * c * etad**2
    dq[..., 1, 1] = s * xdd + p.g * c
    dqd[..., 0, 0] = 2 * p.n_x
    dqd[..., 0, 1] = 2 * nr * s * etad
    dqd[..., 1, 1] = 2 * p.n_eta * p.rbar
    dqdd = np.broadcast_to(mass_matrix(p, (x, eta)), shape + (2, 2)).copy()
    return dq, dqd, dqdd


def accelerations(params, t, y, omega, ground=0.0, force=0.0):
    """Accelerations of the carrier and the ball from the nonlinear rolling model.

    Parameters
    ----------
    params : Params
        The system.
    t : float or ndarray
        Time, s.
    y : array_like, shape (4,) or (4, n)
        State ``(x, x_dot, eta, eta_dot)`` in m, m/s, rad, rad/s.
    omega : float
        Forcing frequency, rad/s.
    ground, force : float or ndarray
        The ground's acceleration and a force per carrier mass at ``t``, m/s^2
        (:func:`bva_lib.dynamics.model.free_equations`).

    Returns
    -------
    x_ddot, eta_ddot : float or ndarray
        Carrier acceleration (m/s^2, relative to the ground) and ball angular
        acceleration (rad/s^2).
    """
    x, xd, eta, etad = (np.asarray(v) * 1.0 for v in y)
    mass = mass_matrix(params, (x, eta))
    right = forces(params, t, (x, eta), (xd, etad), omega, ground, force)
    qdd = np.linalg.solve(mass, right[..., None])[..., 0]
    return qdd[..., 0], qdd[..., 1]


def rhs(t, y, params, omega):
    """First-order right-hand side ``dy/dt`` of the rolling model.

    Parameters
    ----------
    t : float
        Time, s.
    y : array_like, shape (4,) or (4, n)
        State ``(x, x_dot, eta, eta_dot)``.
    params : Params
    omega : float
        Forcing frequency, rad/s.

    Returns
    -------
    ndarray, shape like ``y``
        ``(x_dot, x_ddot, eta_dot, eta_ddot)``.
    """
    y = np.asarray(y, dtype=float)
    x_ddot, eta_ddot = accelerations(params, t, y, omega)
    return np.array([y[1], x_ddot, y[3], eta_ddot])


def scalar_rhs(params, omega, slip=None, record=None):
    """A fast scalar form of the same equations for :func:`scipy.integrate.solve_ivp`.

    The equations of :func:`free_equations` with the friction law closed, evaluated by
    their compiled kernel (:func:`bva_lib.compiled.kernels.accelerations`; solve_ivp calls
    it once per stage). A test checks it against the vectorised definition at random
    states.

    Parameters
    ----------
    params : Params
    omega : float
        Forcing frequency, rad/s.
    slip : float, optional
        ``None``: rolling, T = -0.4 rbar eta''. A number ``s mu_k``: slipping with
        T = -s mu_k N (s = +1 or -1 the sign of the slip velocity).
    record : tuple, optional
        A sampled ground acceleration or force, ``record`` of
        :func:`bva_lib.compiled.kernels.parameters`.

    Returns
    -------
    callable
        ``f(t, y) -> (x_ddot, eta_ddot, T, N)`` with ``y = (x, x_dot, eta, eta_dot, ...)``:
        the accelerations (m/s^2, rad/s^2), and the tangential and normal contact forces
        per ball mass (m/s^2).
    """
    from ..compiled import kernels

    if slip is None:
        kind, constants = kernels.ROLLING, kernels.parameters(params, omega, record=record)
    else:
        kind = kernels.SLIP
        constants = kernels.parameters(params, omega, slip=float(slip), record=record)
    accelerations = kernels.accelerations

    def rhs(t, y):
        return accelerations(kind, constants, float(t), np.asarray(y, dtype=float))

    return rhs


def linearisation(params):
    """Mass, damping and stiffness matrices of the rolling model about rest, and the load.

    With q = (x, eta) small, M q'' + C q' + K q = b f(t) per unit force per carrier
    mass f(t) (m/s^2), from :func:`residual_partials` at q = q' = q'' = 0.

    Returns
    -------
    mass, damping, stiffness : ndarray, shape (2, 2)
    load : ndarray, shape (2,)
        :data:`LOAD`, ``(1, 0)``: the force acts on the carrier row.
    """
    zero = (0.0, 0.0)
    stiffness, damping, mass = residual_partials(params, 0.0, zero, zero, zero, 0.0)
    return mass, damping, stiffness, LOAD.copy()


def state_space(params, load=None):
    """First-order form dy/dt = A y + B w of the linearised system, y = (x, eta, x', eta').

    From the matrices of :func:`linearisation`, M q'' + C q' + K q = load w.

    Parameters
    ----------
    params : Params
    load : array_like, shape (2,), optional
        Where the input w enters (default :data:`LOAD`, a force per carrier mass on the
        carrier row).

    Returns
    -------
    a : ndarray, shape (4, 4)
    b : ndarray, shape (4, 1)
    """
    mass, damping, stiffness, default = linearisation(params)
    inverse = np.linalg.inv(mass)
    a = np.zeros((4, 4))
    a[:2, 2:] = np.eye(2)
    a[2:, :2] = -inverse @ stiffness
    a[2:, 2:] = -inverse @ damping
    b = np.zeros((4, 1))
    b[2:, 0] = inverse @ (default if load is None else np.asarray(load, dtype=float))
    return a, b


def contact_forces(params, q, qd, qdd):
    """Normal and tangential contact forces on a rolling ball, per ball weight m g.

    The normal force is (6.4); the tangential force is the one the ball's spin needs,
    T = -0.4 rbar eta'' (which equals (6.5) with its sign corrected on a solution).

    Parameters
    ----------
    params : Params
    q, qd, qdd : sequence of two float or ndarray
        ``(x, eta)``, their rates and accelerations; on a moving ground x'' is the
        carrier's absolute acceleration x'' + a_g.

    Returns
    -------
    normal, tangential : float or ndarray
        R_N / (m g) (1 for the ball at rest at the bottom, <= 0 means detachment) and
        R_tau / (m g).
    """
    n0, n1 = normal_coefficients(params, q, qd)
    xdd, etadd = (np.asarray(v, dtype=float) for v in qdd)
    normal = (n0 + n1[..., 0] * xdd + n1[..., 1] * etadd) / params.g
    tangential = -SPIN_INERTIA * params.rbar * etadd / params.g
    return normal, tangential


def energy(params, y):
    """Mechanical energy of carrier and ball per carrier mass, J/kg.

    Kinetic (carrier, ball centre, ball spin J = 0.4 m r^2) plus potential (spring,
    gravity on the ball, zero with the ball at the bottom)::

        e = (1 + nu)/2 x'^2 - nu rbar cos(eta) x' eta' + 0.7 nu rbar^2 eta'^2
            + omega0^2 x^2 / 2 + nu g rbar (1 - cos eta)

    An independent check of the equations: along a solution its rate equals
    :func:`power`'s input minus dissipation.

    Parameters
    ----------
    params : Params
    y : array_like, shape (4,) or (4, n)
        State ``(x, x_dot, eta, eta_dot)``.

    Returns
    -------
    float or ndarray
        Energy per carrier mass, J/kg (m^2/s^2).
    """
    x, xd, eta, etad = (np.asarray(v, dtype=float) for v in y)
    p = params
    kinetic = (
        (1 + p.nu) / 2 * xd**2
        - p.nu * p.rbar * np.cos(eta) * xd * etad
        + 0.7 * p.nu * p.rbar**2 * etad**2
    )
    # 1 - cos eta as 2 sin^2(eta / 2): no cancellation at small angles (a free decay's end)
    potential = p.omega0**2 * x**2 / 2 + p.nu * p.g * p.rbar * 2 * np.sin(eta / 2) ** 2
    return kinetic + potential


def power(params, t, y, omega, ground=0.0, force=0.0):
    """Power of the external force and power dissipated by the two dampers, per carrier mass.

    Parameters
    ----------
    params : Params
    t : float or ndarray
        Time, s.
    y : array_like, shape (4,) or (4, n)
        State ``(x, x_dot, eta, eta_dot)``.
    omega : float
        Forcing frequency, rad/s.
    ground : float or ndarray
        The ground's acceleration at ``t``, m/s^2
        (:func:`bva_lib.dynamics.model.free_equations`); its inertia does the work
        ``-a_g ((1 + nu) x' - nu rbar cos(eta) eta')`` on the relative motion.
    force : float or ndarray
        A force per carrier mass besides the harmonic one, m/s^2
        (:func:`bva_lib.dynamics.model.free_equations`).

    Returns
    -------
    input_power, dissipated_power : float or ndarray
        ``f0 sin(omega t) x'`` (plus the ground's share) and
        ``2 n_x x'^2 + 2 n_eta nu rbar^2 eta'^2``, W/kg. Along a solution,
        d(energy)/dt = input_power - dissipated_power, with the energy of
        :func:`bva_lib.dynamics.model.energy` (relative to the ground).
    """
    xd, etad = np.asarray(y[1], dtype=float), np.asarray(y[3], dtype=float)
    eta = np.asarray(y[2], dtype=float)
    p = params
    dissipated = 2 * p.n_x * xd**2 + 2 * p.n_eta * p.nu * p.rbar**2 * etad**2
    momentum = (1 + p.nu) * xd - p.nu * p.rbar * np.cos(eta) * etad  # relative, per M
    return (p.f0 * np.sin(omega * t) + force) * xd - ground * momentum, dissipated


def ground_load(params):
    """Where the ground acceleration enters the linearised equations, ``-M (1, 0)``.

    M q'' + C q' + K q = ground_load a_g with the matrices of
    :func:`linearisation`: ``(-(1 + nu), 1)``.
    """
    return -linearisation(params)[0][:, 0]
