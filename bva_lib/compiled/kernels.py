"""The model's equations as compiled scalar kernels, for the compiled integrator.

The equations of :func:`bva_lib.dynamics.model.free_equations` with the friction law
closed, and of the spatial model's Lagrange route, as plain scalar functions of a time,
a state array and a parameter array that Numba compiles. :mod:`bva_lib.compiled.dop853`
integrates them, and the scalar right-hand sides that ``solve_ivp`` is given
(:func:`bva_lib.dynamics.model.scalar_rhs`,
:func:`bva_lib.dynamics.spatial_model.scalar_lagrange_rhs`) call them; a test checks every
kernel against the vectorised definition at random states.

Four models, chosen by an integer ``kind``:

- ``ROLLING``: the paper's rolling model, state ``(x, x_dot, eta, eta_dot)``;
- ``STICK``: rolling with the ball's spin speed u = r phi_dot as a fifth state
  (u' = T / 0.4), for the stick phases of the sliding model;
- ``SLIP``: slipping with T = -s mu_k N, the same five states;
- ``SPATIAL``: the ball anywhere on the sphere (:mod:`bva_lib.dynamics.spatial_model`,
  :func:`~bva_lib.dynamics.spatial_model.scalar_lagrange_rhs`), state ``(x, y, eta, psi, x',
  y', eta', psi')``, its events the equator ``cos eta cos psi`` and the normal force per
  ball weight.

Their events (functions positive inside the domain that fall through zero at its
limit), in this order: the cavity's equator ``pi/2 - |eta|``, the normal force per ball
mass ``N`` (detachment) and, for the sliding model's stick and slip phases, the end of
the phase (``mu_s N - |T|`` while sticking, ``s (rbar eta' + u)`` while slipping).

The parameter array is made by :func:`parameters` (:func:`spatial_parameters`). For a
sampled load it ends with a record (what it is, its start time, step and samples): a
ground acceleration under the carrier or a force on it, which the planar kernels
interpolate linearly in time (:func:`record_value`) and enter as
:func:`bva_lib.dynamics.model.free_equations` does.

For the harmonic balance, :func:`rolling_residual` gives the residual r = M q'' - f of
the rolling model and its partial derivatives at many phases in one compiled call
(:func:`bva_lib.dynamics.model.residual` and
:func:`~bva_lib.dynamics.model.residual_partials`, the same formulas), and
:func:`rolling_balance` the whole projected residual with its Jacobian (what
:class:`bva_lib.numerics.harmonic_balance.HarmonicBalance` computes from them with NumPy),
and :func:`rolling_generator` the generator of the variational equation for Floquet
stability.
"""

import math

import numba
import numpy as np

from ..system.constants import EQUATOR_ANGLE, ROLLING_INERTIA, SPIN_INERTIA
from ..system.params import carrier_moves_in_y, force_direction

__all__ = [
    "ROLLING",
    "STICK",
    "SLIP",
    "SPATIAL",
    "parameters",
    "spatial_parameters",
    "GROUND",
    "FORCE",
    "record_value",
    "accelerations",
    "derivatives",
    "event_values",
    "rolling_residual",
    "rolling_balance",
    "rolling_generator",
    "rolling_arclength_residual",
    "orbit_extremes",
]

ROLLING, STICK, SLIP, SPATIAL = 0, 1, 2, 3

# positions in the parameter array
_A11, _RBAR, _NU_RBAR, _W0_SQ, _TWO_NX, _TWO_NETA_RBAR, _G, _F0, _OMEGA = range(9)
_SPIN, _SLIP, _MU_S, _MODE = range(9, 13)
_RECORD_KIND, _RECORD_T0, _RECORD_DT, _RECORD = range(13, 17)  # a sampled load, if any
GROUND, FORCE = 1.0, 2.0
"""The two kinds of record, the ground's acceleration or a force per carrier mass (m/s^2)."""


def parameters(params, omega, *, slip=0.0, mu_s=0.0, mode=0.0, record=None):
    """The parameter array of the kernels.

    Parameters
    ----------
    params : Params
    omega : float
        Forcing frequency, rad/s.
    slip : float
        ``s mu_k`` of ``SLIP`` (s the sign of the slip velocity).
    mu_s : float
        Static friction coefficient, for the end of a stick phase.
    mode : float
        +1 or -1, the slip direction, for the end of a slip phase.
    record : (float, float, float, array_like), optional
        A sampled load ``(kind, t0, dt, samples)``: :data:`GROUND` (the ground's
        acceleration, x relative to the ground) or :data:`FORCE` (a force per carrier
        mass on the carrier row, added to the harmonic one), the time of the first
        sample (s), the step (s, > 0) and at least two samples (m/s^2), linear between
        samples and zero outside the record. ``None``: no record.

    Returns
    -------
    ndarray, shape (13,), or (17 + len(samples),) with a record
    """
    p = params
    constants = np.array(
        [
            1 + p.nu,
            p.rbar,
            p.nu * p.rbar,
            p.omega0**2,
            2 * p.n_x,
            2 * p.n_eta * p.rbar,
            p.g,
            p.f0,
            omega,
            SPIN_INERTIA * p.rbar,
            slip,
            mu_s,
            mode,
        ],
        dtype=float,
    )
    if record is None:
        return constants
    kind, t0, dt, samples = record
    samples = np.asarray(samples, dtype=float).ravel()
    finite = math.isfinite(t0) and math.isfinite(dt) and bool(np.all(np.isfinite(samples)))
    if kind not in (GROUND, FORCE) or not (finite and dt > 0 and len(samples) >= 2):
        raise ValueError(
            f"record: needs the kind GROUND or FORCE, a finite start, a step "
            f"dt > 0 s and at least two finite samples, got {kind!r}, t0 = "
            f"{t0!r}, dt = {dt!r} and {len(samples)} samples"
        )
    return np.concatenate([constants, [kind, float(t0), float(dt)], samples])


@numba.njit(cache=True, error_model="numpy")
def record_value(p, t):
    """The sampled load at ``t`` from the record in ``p``, m/s^2: linear between
    samples, zero before the first and after the last (and without a record)."""
    n = p.shape[0] - _RECORD
    if n < 2:
        return 0.0
    s = (t - p[_RECORD_T0]) / p[_RECORD_DT]
    if s < 0.0 or s > n - 1:
        return 0.0
    k = min(int(s), n - 2)
    a = p[_RECORD + k]
    return a + (s - k) * (p[_RECORD + k + 1] - a)


def spatial_parameters(params, omega, *, direction=0.0, spin=0.0):
    """The parameter array of ``SPATIAL``.

    Parameters
    ----------
    params : Params
        With ``omega0_y`` for a carrier that moves along y.
    omega : float
        Forcing frequency, rad/s.
    direction : float
        The force's direction, rad from the x-axis.
    spin : float
        The ball's spin about the normal, as in
        :func:`~bva_lib.dynamics.spatial_model.scalar_lagrange_rhs`.

    Returns
    -------
    ndarray, shape (14,)
    """
    p = params
    cos_a, sin_a = force_direction(direction)
    moving = carrier_moves_in_y(p)
    return np.array(
        [
            cos_a,
            sin_a,
            1.0 if moving else 0.0,
            p.omega0**2,
            p.omega0_y**2 if moving else 0.0,
            p.n_x,
            p.n_y if moving else 0.0,
            p.nu,
            p.rbar,
            p.g,
            p.n_eta,
            p.f0,
            omega,
            spin,
        ],
        dtype=float,
    )


@numba.njit(cache=True, error_model="numpy")
def _ball_row(uj, ue, up, rest, b_x, b_y, moving, rbar, share, nu):
    c_e = (
        ROLLING_INERTIA * rbar * (uj[0] * ue[0] + uj[1] * ue[1] + uj[2] * ue[2])
        - share * uj[0] * ue[0]
    )
    c_p = (
        ROLLING_INERTIA * rbar * (uj[0] * up[0] + uj[1] * up[1] + uj[2] * up[2])
        - share * uj[0] * up[0]
    )
    right = -(uj[0] * rest[0] + uj[1] * rest[1] + uj[2] * rest[2]) - uj[0] * b_x / (1 + nu)
    if moving:
        c_e -= share * uj[1] * ue[1]
        c_p -= share * uj[1] * up[1]
        right -= uj[1] * b_y / (1 + nu)
    return c_e, c_p, right


@numba.njit(cache=True, error_model="numpy")
def _spatial(p, t, state, out):
    """scalar_lagrange_rhs of :mod:`bva_lib.dynamics.spatial_model`, the same operations."""
    cos_a, sin_a, moving = p[0], p[1], p[2] != 0.0
    w_x2, w_y2, n_x, n_y, nu, rbar, g, n_eta, f0, omega, spin = (
        p[3],
        p[4],
        p[5],
        p[6],
        p[7],
        p[8],
        p[9],
        p[10],
        p[11],
        p[12],
        p[13],
    )
    share = nu * rbar / (1 + nu)
    x, y, eta, psi = state[0], state[1], state[2], state[3]
    xd, yd, etad, psid = state[4], state[5], state[6], state[7]
    se, ce, sp, cp = math.sin(eta), math.cos(eta), math.sin(psi), math.cos(psi)
    u = (-se * cp, sp, -ce * cp)
    ue = (-ce * cp, 0.0, se * cp)
    up = (se * sp, cp, ce * sp)
    e2, ep, p2 = etad * etad, 2 * etad * psid, psid * psid
    vel = (
        se * cp * e2 + ce * sp * ep + se * cp * p2,
        -sp * p2,
        ce * cp * e2 - se * sp * ep + ce * cp * p2,
    )
    ud = (ue[0] * etad + up[0] * psid, up[1] * psid, ue[2] * etad + up[2] * psid)
    push = f0 * math.sin(omega * t)
    b_x = push * cos_a - 2 * n_x * xd - w_x2 * x - nu * rbar * vel[0]
    b_y = (push * sin_a - 2 * n_y * yd - w_y2 * y - nu * rbar * vel[1]) if moving else 0.0
    gx = SPIN_INERTIA * spin * (u[1] * ud[2] - u[2] * ud[1])
    gy = SPIN_INERTIA * spin * (u[2] * ud[0] - u[0] * ud[2])
    gz = SPIN_INERTIA * spin * (u[0] * ud[1] - u[1] * ud[0])
    rest = (
        ROLLING_INERTIA * rbar * vel[0] + gx + 2 * n_eta * rbar * ud[0],
        ROLLING_INERTIA * rbar * vel[1] + gy + 2 * n_eta * rbar * ud[1],
        ROLLING_INERTIA * rbar * vel[2] + gz + 2 * n_eta * rbar * ud[2] + g,
    )
    a11, a12, r1 = _ball_row(ue, ue, up, rest, b_x, b_y, moving, rbar, share, nu)
    a21, a22, r2 = _ball_row(up, ue, up, rest, b_x, b_y, moving, rbar, share, nu)
    det = a11 * a22 - a12 * a21
    etadd = (r1 * a22 - a12 * r2) / det
    psidd = (a11 * r2 - a21 * r1) / det
    out[0], out[1], out[2], out[3] = xd, yd if moving else 0.0, etad, psid
    out[4] = (b_x - nu * rbar * (ue[0] * etadd + up[0] * psidd)) / (1 + nu)
    out[5] = (b_y - nu * rbar * (ue[1] * etadd + up[1] * psidd)) / (1 + nu) if moving else 0.0
    out[6], out[7] = etadd, psidd


@numba.njit(cache=True, error_model="numpy")
def accelerations(kind, p, t, y):
    """(x'', eta'', T, N): accelerations and contact forces per ball mass, m/s^2."""
    eta, etad = y[2], y[3]
    s, c = math.sin(eta), math.cos(eta)
    a11, rbar, nu_rbar = p[_A11], p[_RBAR], p[_NU_RBAR]
    a_g = push = 0.0
    if p.shape[0] > _RECORD:  # the ground's inertia -(1 + nu) a_g, cos(eta) a_g, or a force
        if p[_RECORD_KIND] == GROUND:
            a_g = record_value(p, t)
        else:
            push = record_value(p, t)
    b_x = (
        p[_F0] * math.sin(p[_OMEGA] * t)
        + push
        - p[_TWO_NX] * y[1]
        - p[_W0_SQ] * y[0]
        - nu_rbar * s * etad * etad
        - a11 * a_g
    )
    a12 = -nu_rbar * c
    if kind == SLIP:
        sm = p[_SLIP]
        n0 = p[_G] * c + rbar * etad * etad + s * a_g
        b_eta = -p[_G] * s - p[_TWO_NETA_RBAR] * etad - sm * n0 + c * a_g
        a21 = -c + sm * s
        det = a11 * rbar - a12 * a21
        x_dd = (b_x * rbar - a12 * b_eta) / det
        eta_dd = (a11 * b_eta - a21 * b_x) / det
        normal = n0 + x_dd * s
        return x_dd, eta_dd, -sm * normal, normal
    spin = p[_SPIN]
    b_eta = -p[_G] * s - p[_TWO_NETA_RBAR] * etad + c * a_g
    a22 = rbar + spin
    det = a11 * a22 + a12 * c
    x_dd = (b_x * a22 - a12 * b_eta) / det
    eta_dd = (a11 * b_eta + c * b_x) / det
    return x_dd, eta_dd, -spin * eta_dd, p[_G] * c + (x_dd + a_g) * s + rbar * etad * etad


@numba.njit(cache=True, error_model="numpy")
def derivatives(kind, p, t, y, out):
    """dy/dt of the model ``kind`` at (t, y), written into ``out``."""
    if kind == SPATIAL:
        _spatial(p, t, y, out)
        return
    x_dd, eta_dd, tangential, _ = accelerations(kind, p, t, y)
    out[0] = y[1]
    out[1] = x_dd
    out[2] = y[3]
    out[3] = eta_dd
    if kind != ROLLING:
        out[4] = tangential / SPIN_INERTIA


@numba.njit(cache=True, error_model="numpy")
def event_values(kind, p, t, y, out):
    """The event functions of the model ``kind`` at (t, y), written into ``out``.

    ``out`` has 2 entries (equator, detachment) or 3 (and the end of the phase);
    for ``SPATIAL`` 2: the equator and the normal force per ball weight.
    """
    if kind == SPATIAL:
        acc = np.empty(8)
        _spatial(p, t, y, acc)
        se, ce, sp, cp = math.sin(y[2]), math.cos(y[2]), math.sin(y[3]), math.cos(y[3])
        speed2 = (cp * y[6]) ** 2 + y[7] ** 2
        out[0] = ce * cp
        out[1] = (se * cp * acc[4] - sp * acc[5] + p[9] * ce * cp + p[8] * speed2) / p[9]
        return
    _, _, tangential, normal = accelerations(kind, p, t, y)
    out[0] = EQUATOR_ANGLE - abs(y[2])
    out[1] = normal
    if out.size > 2:
        if kind == SLIP:
            out[2] = p[_MODE] * (p[_RBAR] * y[3] + y[4])
        else:
            out[2] = p[_MU_S] * normal - abs(tangential)


@numba.njit(cache=True, error_model="numpy")
def _residual_at(p, i, phase, x, eta, xd, etad, xdd, etadd, with_partials, r, dq, dqd, dqdd):
    """Row i of the rolling residual r = M q'' - f and, with partials, of its derivatives
    (the entries the rows' zero-filled arrays do not already hold)."""
    a11, rbar, nu_rbar, w0_sq = p[_A11], p[_RBAR], p[_NU_RBAR], p[_W0_SQ]
    two_nx, two_neta_rbar, g, spin = p[_TWO_NX], p[_TWO_NETA_RBAR], p[_G], p[_SPIN]
    s, c = math.sin(eta), math.cos(eta)
    force_x = (
        -two_nx * xd - w0_sq * x - nu_rbar * s * etad**2 + p[_F0] * math.sin(p[_OMEGA] * phase)
    )
    force_eta = -g * s - two_neta_rbar * etad
    r[i, 0] = a11 * xdd + (-nu_rbar * c) * etadd - force_x
    r[i, 1] = -c * xdd + (rbar + spin) * etadd - force_eta
    if with_partials:
        dq[i, 0, 0], dq[i, 1, 0] = w0_sq, 0.0
        dq[i, 0, 1] = nu_rbar * s * etadd + nu_rbar * c * etad**2
        dq[i, 1, 1] = s * xdd + g * c
        dqd[i, 0, 0], dqd[i, 1, 0] = two_nx, 0.0
        dqd[i, 0, 1], dqd[i, 1, 1] = 2 * nu_rbar * s * etad, two_neta_rbar
        dqdd[i, 0, 0], dqdd[i, 0, 1] = a11, -nu_rbar * c
        dqdd[i, 1, 0], dqdd[i, 1, 1] = -c, rbar + spin


@numba.njit(cache=True, error_model="numpy")
def _rolling_residual(p, phase, x, eta, xd, etad, xdd, etadd, with_partials, r, dq, dqd, dqdd):
    for i in range(phase.size):
        _residual_at(
            p,
            i,
            phase[i],
            x[i],
            eta[i],
            xd[i],
            etad[i],
            xdd[i],
            etadd[i],
            with_partials,
            r,
            dq,
            dqd,
            dqdd,
        )


def rolling_residual(p, phase, q, qd, qdd, partials=False):
    """Residual r = M(q) q'' - f of the rolling model at many phases, and its partials.

    Parameters
    ----------
    p : ndarray
        From :func:`parameters` (its ``omega`` multiplies ``phase`` in the force).
    phase : ndarray
        Times or phases, broadcast against the coordinates.
    q, qd, qdd : sequence of two ndarray
        ``(x, eta)``, their rates and accelerations, of one shape.
    partials : bool
        Also return dr/dq, dr/dq' and dr/dq'' (the mass matrix).

    Returns
    -------
    r : ndarray, shape (..., 2)
    dr_dq, dr_dqd, dr_dqdd : ndarray, shape (..., 2, 2), only with ``partials``
    """
    arrays = np.broadcast_arrays(phase, q[0], q[1], qd[0], qd[1], qdd[0], qdd[1])
    shape = arrays[0].shape
    flat = [np.array(a, dtype=float).reshape(-1) for a in arrays]  # contiguous copies
    n = flat[0].size
    r = np.empty((n, 2))
    blocks = [np.empty((n, 2, 2)) for _ in range(3)] if partials else [np.empty((0, 2, 2))] * 3
    _rolling_residual(np.asarray(p, dtype=float), *flat, partials, r, *blocks)
    if not partials:
        return r.reshape(shape + (2,))
    return (r.reshape(shape + (2,)), *(b.reshape(shape + (2, 2)) for b in blocks))


@numba.njit(cache=True, error_model="numpy")
def _rolling_balance(p, tau, E, ED, EDD, P, z, omega, jacobian, R, J, dR):
    n_phases, nc = E.shape
    r = np.empty((n_phases, 2))
    dq = np.zeros((n_phases, 2, 2))
    dqd = np.zeros((n_phases, 2, 2))
    dqdd = np.empty((n_phases, 2, 2))
    W = np.empty((n_phases, nc))
    rate = np.empty((n_phases, 2))
    for b in range(z.shape[0]):
        w = omega[b]
        c = np.ascontiguousarray(z[b].reshape(2, nc).T)  # (nc, 2)
        q, first, second = E @ c, ED @ c, EDD @ c  # (N, 2): q, dq/dtau, d2q/dtau2
        for n in range(n_phases):
            _residual_at(
                p,
                n,
                tau[n],
                q[n, 0],
                q[n, 1],
                w * first[n, 0],
                w * first[n, 1],
                w * w * second[n, 0],
                w * w * second[n, 1],
                jacobian,
                r,
                dq,
                dqd,
                dqdd,
            )
        projected = P @ r  # (nc, 2)
        for i in range(2):
            R[b, i * nc : (i + 1) * nc] = projected[:, i]
        if not jacobian:
            continue
        for e in range(2):
            for v in range(2):
                for n in range(n_phases):
                    k0, k1, k2 = dq[n, e, v], w * dqd[n, e, v], w * w * dqdd[n, e, v]
                    for k in range(nc):
                        W[n, k] = k0 * E[n, k] + k1 * ED[n, k] + k2 * EDD[n, k]
                J[b, e * nc : (e + 1) * nc, v * nc : (v + 1) * nc] = P @ W
        for n in range(n_phases):
            for i in range(2):
                rate[n, i] = (
                    dqd[n, i, 0] * first[n, 0]
                    + dqd[n, i, 1] * first[n, 1]
                    + 2 * w * (dqdd[n, i, 0] * second[n, 0] + dqdd[n, i, 1] * second[n, 1])
                )
        projected = P @ rate
        for i in range(2):
            dR[b, i * nc : (i + 1) * nc] = projected[:, i]


def rolling_balance(p, tau, bases, projection, z, omega, jacobian=False):
    """The harmonic balance's projected residual of the rolling model, compiled.

    The same quantities as :meth:`bva_lib.numerics.harmonic_balance.HarmonicBalance.residual_batch`
    with the residual and partials of :func:`rolling_residual`, in one compiled call per
    stack of orbits (a test compares the two).

    Parameters
    ----------
    p : ndarray
        From :func:`parameters` with omega = 1 (the force written in the phase).
    tau : ndarray, shape (N,)
        The AFT phases.
    bases : (ndarray, ndarray, ndarray), each (N, 2 H + 1)
        The Fourier basis at the phases and its first and second phase derivatives.
    projection : ndarray, shape (2 H + 1, N)
        The Galerkin projection.
    z : ndarray, shape (b, 2 (2 H + 1))
        The unknowns of b orbits.
    omega : ndarray, shape (b,)
        Their frequencies, rad/s.
    jacobian : bool
        Also dR/dz and dR/domega.

    Returns
    -------
    R : ndarray, shape (b, 2 (2 H + 1))
    J : ndarray, shape (b, 2 (2 H + 1), 2 (2 H + 1)), only with ``jacobian``
    dR : ndarray, shape (b, 2 (2 H + 1)), only with ``jacobian``
    """
    z = np.ascontiguousarray(z, dtype=float)
    omega = np.ascontiguousarray(omega, dtype=float).reshape(-1)
    b, size = z.shape
    R = np.empty((b, size))
    J = np.empty((b, size, size) if jacobian else (0, 0, 0))
    dR = np.empty((b, size) if jacobian else (0, 0))
    _rolling_balance(p, tau, *bases, projection, z, omega, bool(jacobian), R, J, dR)
    return (R, J, dR) if jacobian else R


@numba.njit(cache=True, error_model="numpy")
def _rolling_generator(p, phase, x, eta, xd, etad, xdd, etadd, out):
    r = np.empty((1, 2))
    dq, dqd, dqdd = np.empty((1, 2, 2)), np.empty((1, 2, 2)), np.empty((1, 2, 2))
    for i in range(phase.size):
        _residual_at(
            p, 0, phase[i], x[i], eta[i], xd[i], etad[i], xdd[i], etadd[i], True, r, dq, dqd, dqdd
        )
        m00, m01, m10, m11 = dqdd[0, 0, 0], dqdd[0, 0, 1], dqdd[0, 1, 0], dqdd[0, 1, 1]
        det = m00 * m11 - m01 * m10
        out[i] = 0.0
        out[i, 0, 2] = out[i, 1, 3] = 1.0
        for col in range(4):  # -M^-1 [dr/dq, dr/dq']
            b0 = dq[0, 0, col] if col < 2 else dqd[0, 0, col - 2]
            b1 = dq[0, 1, col] if col < 2 else dqd[0, 1, col - 2]
            out[i, 2, col] = -(m11 * b0 - m01 * b1) / det
            out[i, 3, col] = -(m00 * b1 - m10 * b0) / det


def rolling_generator(p, phase, q, qd, qdd):
    """The generator A of the rolling model's variational equation at many phases, compiled.

    For y = (dq, dq'), dy/dt = A y with A = [[0, I], [-M^-1 dr/dq, -M^-1 dr/dq']] and
    M = dr/dq'', the partials of :func:`rolling_residual` (what
    :meth:`bva_lib.numerics.harmonic_balance.HarmonicBalance.variational_generator_batch`
    computes from them with NumPy; a test compares the two).

    Parameters
    ----------
    p : ndarray
        From :func:`parameters`.
    phase : ndarray
        Phases, of the shape of the coordinates.
    q, qd, qdd : sequence of two ndarray
        ``(x, eta)``, their rates and accelerations.

    Returns
    -------
    ndarray, shape (..., 4, 4)
    """
    arrays = np.broadcast_arrays(phase, q[0], q[1], qd[0], qd[1], qdd[0], qdd[1])
    shape = arrays[0].shape
    flat = [np.array(a, dtype=float).reshape(-1) for a in arrays]
    out = np.empty((flat[0].size, 4, 4))
    _rolling_generator(np.asarray(p, dtype=float), *flat, out)
    return out.reshape(shape + (4, 4))


@numba.njit(cache=True, error_model="numpy")
def rolling_arclength_residual(data, v, R, J):
    """The rolling harmonic balance as continuation follows it, compiled.

    ``data`` is ``(p, tau, E, ED, EDD, P, scale)``: the arguments of
    :func:`rolling_balance` and the scales of the unknowns u = (z, omega) (the curve is
    followed in v = u / scale). Fills R(u) and J = [dR/dz, dR/domega] times the scales in
    place (for :func:`bva_lib.compiled.ball_balance.continuation`).
    """
    p, tau, E, ED, EDD, P, scale = data
    size = v.size - 1
    u = v * scale
    z = u[:size].copy().reshape(1, size)
    omega = u[size:].copy()
    Rb, Jb, dR = np.empty((1, size)), np.empty((1, size, size)), np.empty((1, size))
    _rolling_balance(p, tau, E, ED, EDD, P, z, omega, True, Rb, Jb, dR)
    R[:] = Rb[0]
    for i in range(size):
        for j in range(size):
            J[i, j] = Jb[0, i, j] * scale[j]
        J[i, size] = dR[0, i] * scale[size]


@numba.njit(cache=True, error_model="numpy")
def periodic_minimum(values):
    # the smallest sample of a periodic signal, refined by a parabola through it and its
    # neighbours (NaN if any sample is NaN, as NumPy's argmin finds a NaN first)
    n, first = values.size, 0
    for k in range(n):
        if math.isnan(values[k]):
            return math.nan
        if values[k] < values[first]:
            first = k
    a, b, c = values[(first - 1) % n], values[first], values[(first + 1) % n]
    curvature = a - 2 * b + c
    return b - (a - c) ** 2 / (8 * curvature) if curvature > 0 else b


@numba.njit(cache=True, error_model="numpy")
def _orbit_extremes(p, x, e, ed, xdd, edd, out):
    rbar, g, two_neta = p[_RBAR], p[_G], p[_TWO_NETA_RBAR] / p[_RBAR]
    samples = x.shape[1]
    normal, mu = np.empty(samples), np.empty(samples)
    for b in range(x.shape[0]):
        for k in range(samples):
            eta, eta_d, x_dd, eta_dd = e[b, k], ed[b, k], xdd[b, k], edd[b, k]
            s, co = math.sin(eta), math.cos(eta)
            normal[k] = (g * co + rbar * eta_d**2 + s * x_dd) / g
            denominator = (
                g / rbar + ROLLING_INERTIA * eta_dd * s + two_neta * eta_d * s + eta_d**2 * co
            )
            inside = denominator > 0 and abs(eta) < EQUATOR_ANGLE
            mu[k] = abs(SPIN_INERTIA * eta_dd * co) / denominator if inside else math.nan
        out[b, 0], out[b, 1] = -periodic_minimum(-x[b]), periodic_minimum(x[b])
        out[b, 2], out[b, 3] = -periodic_minimum(-e[b]), periodic_minimum(e[b])
        out[b, 4] = np.max(np.abs(e[b]))
        out[b, 5] = periodic_minimum(normal)
        valid = out[b, 4] < EQUATOR_ANGLE and out[b, 5] > 0
        out[b, 6] = -periodic_minimum(-mu) if valid else math.nan


def orbit_extremes(p, q, qd, qdd):
    """What an orbit of the rolling model is read for, compiled.

    The carrier displacement and the ball angle, the normal reaction (6.4) per ball weight
    and the friction ratio rolling needs (6.7) at the samples of a period, and their
    extremes refined by a parabola through the extreme sample and its neighbours (what
    :class:`bva_lib.rolling.orbits.BallHarmonicBalance` computed from
    :func:`bva_lib.dynamics.model.contact_forces` and
    :func:`bva_lib.dynamics.contact.required_friction`; a test compares the two).

    Parameters
    ----------
    p : ndarray
        From :func:`parameters`.
    q, qd, qdd : sequence of two ndarray, each (b, samples)
        ``(x, eta)`` of b orbits at equally spaced phases of a period, their rates and
        accelerations.

    Returns
    -------
    ndarray, shape (b, 7)
        Per orbit: largest and smallest x (m), largest and smallest eta (rad), largest
        ``|eta|`` (rad, not refined), smallest normal reaction (per m g) and, for an orbit
        inside the model's domain (``|eta|`` < pi/2, normal reaction > 0), the largest
        friction ratio rolling needs (else NaN).
    """
    signals = [np.ascontiguousarray(v, dtype=float) for v in (q[0], q[1], qd[1], qdd[0], qdd[1])]
    out = np.empty((signals[0].shape[0], 7))
    _orbit_extremes(np.asarray(p, dtype=float), *signals, out)
    return out
