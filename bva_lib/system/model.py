"""Nonlinear equations of motion (4.13)-(4.14) as a first-order system.

State vector ``y = (x, x_dot, eta, eta_dot)``: carrier displacement (m), its
velocity (m/s), the ball's angle from the vertical (rad) and its rate (rad/s).

The two second-order equations, with the dots the printed paper lost restored
(see the notebook ``01_model``), are linear in the accelerations::

    (1 + nu) x'' - nu rbar cos(eta) eta''
        = f0 sin(omega t) - 2 n_x x' - omega0^2 x - nu rbar sin(eta) eta'^2
    cos(eta) x'' - 1.4 rbar eta''
        = 2 n_eta rbar eta' + g sin(eta)

The 2x2 mass matrix has determinant -rbar (1.4 (1 + nu) - nu cos^2 eta) < 0,
so it is never singular and the accelerations follow by Cramer's rule.
"""

import numpy as np

__all__ = ["accelerations", "rhs", "forcing", "energy", "power"]


def forcing(params, t, y, omega):
    """Right-hand sides of (4.13)-(4.14) after moving the acceleration terms left.

    Returns
    -------
    tuple of ndarray
        ``(b_x, b_eta)`` in m/s^2: the mass matrix times (x'', eta'') equals them.
    """
    x, xd, eta, etad = (np.asarray(v, dtype=float) for v in y)
    p = params
    b_x = (
        p.f0 * np.sin(omega * t)
        - 2 * p.n_x * xd
        - p.omega0**2 * x
        - p.nu * p.rbar * np.sin(eta) * etad**2
    )
    b_eta = 2 * p.n_eta * p.rbar * etad + p.g * np.sin(eta)
    return b_x, b_eta


def accelerations(params, t, y, omega):
    """Accelerations of the carrier and the ball from the nonlinear model.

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

    Returns
    -------
    x_ddot, eta_ddot : float or ndarray
        Carrier acceleration (m/s^2) and ball angular acceleration (rad/s^2).
    """
    eta = np.asarray(y[2], dtype=float)
    b_x, b_eta = forcing(params, t, y, omega)
    c = np.cos(eta)
    a11, a12 = 1 + params.nu, -params.nu * params.rbar * c
    a21, a22 = c, -1.4 * params.rbar
    det = a11 * a22 - a12 * a21
    x_ddot = (b_x * a22 - a12 * b_eta) / det
    eta_ddot = (a11 * b_eta - a21 * b_x) / det
    return x_ddot, eta_ddot


def rhs(t, y, params, omega):
    """First-order right-hand side ``dy/dt`` for :func:`scipy.integrate.solve_ivp`.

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


def energy(params, y):
    """Mechanical energy of carrier and ball per carrier mass, J/kg.

    Kinetic (carrier, ball centre, ball spin J = 0.4 m r^2) plus potential (spring,
    gravity on the ball, zero with the ball at the bottom)::

        e = (1 + nu)/2 x'^2 - nu rbar cos(eta) x' eta' + 0.7 nu rbar^2 eta'^2
            + omega0^2 x^2 / 2 + nu g rbar (1 - cos eta)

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
    potential = p.omega0**2 * x**2 / 2 + p.nu * p.g * p.rbar * (1 - np.cos(eta))
    return kinetic + potential


def power(params, t, y, omega):
    """Power of the external force and power dissipated by the two dampers, per carrier mass.

    Returns
    -------
    input_power, dissipated_power : float or ndarray
        ``f0 sin(omega t) x'`` and ``2 n_x x'^2 + 2 n_eta nu rbar^2 eta'^2``, W/kg.
        Along a solution, d(energy)/dt = input_power - dissipated_power.
    """
    xd, etad = np.asarray(y[1], dtype=float), np.asarray(y[3], dtype=float)
    p = params
    dissipated = 2 * p.n_x * xd**2 + 2 * p.n_eta * p.nu * p.rbar**2 * etad**2
    return p.f0 * np.sin(omega * t) * xd, dissipated
