"""The paper's numerical-graphical tuning: equal AFC heights at two fixed frequencies.

Section V of the paper fixes the two frequencies omega1, omega2 of the
classical fixed points (formula (5.1) for gamma_{1,2}, from the theory of the
tuned mass damper on an undamped carrier) and asks for the absorber setting at
which the linear AFC has the same height at both: first in ``rbar`` with
``n_eta`` held (Fig. 2), then in ``n_eta`` with ``rbar`` held (Fig. 3).
"""

import dataclasses
from types import SimpleNamespace

import numpy as np
from scipy.optimize import brentq

from ..system import validation
from ..system.constants import ROLLING_INERTIA, SPIN_INERTIA
from ..system.equivalent import ball_setting
from ..system.params import field_info
from .afc import linear_amplitude

__all__ = [
    "fixed_point_frequencies",
    "fixed_point_heights",
    "fixed_point_band",
    "equal_height_rbar",
    "equal_height_n_eta",
    "equal_height_curve",
    "invariant_frequencies",
    "invariant_heights",
    "invariant_rbar",
    "flat_n_eta",
    "invariant_point_tuning",
]


def fixed_point_frequencies(params):
    """The two frequencies of the paper's equal-peaks method.

    gamma_{1,2}^2 = (1 -/+ sqrt(nu / (2 + nu))) / (1 + nu), omega_{1,2} = gamma_{1,2} omega0.

    Parameters
    ----------
    params : Params
        Only ``omega0`` and ``nu`` are used.

    Returns
    -------
    (float, float)
        ``(omega1, omega2)`` in rad/s, ``omega1 <= omega2``.
    """
    root = np.sqrt(params.nu / (2 + params.nu))
    gamma1 = np.sqrt((1 - root) / (1 + params.nu))
    gamma2 = np.sqrt((1 + root) / (1 + params.nu))
    return float(gamma1 * params.omega0), float(gamma2 * params.omega0)


# fields that the closed form (5.1) reads and the fixed frequencies do not
_CLOSED_FORM_ONLY = ("rbar", "n_eta", "n_x", "f0", "g")


def fixed_point_heights(params, name, values):
    """Heights A(omega1), A(omega2) of the linear AFC while one parameter varies.

    Parameters
    ----------
    params : Params
    name : str
        The field that varies, for example ``"rbar"`` or ``"n_eta"``.
    values : array_like
        Its values, in the field's unit.

    Returns
    -------
    ndarray, shape (len(values), 2)
        Carrier amplitudes at omega1 and omega2, m (the curves A1, A2 of Figs. 2 and 3).
    """
    validation.choice("name", name, [field.name for field in dataclasses.fields(params)])
    values = np.atleast_1d(values)
    if name not in _CLOSED_FORM_ONLY or not values.size:  # (omega0, nu: the fixed points move)
        heights = []
        for value in values:
            p = dataclasses.replace(params, **{name: float(value)})
            heights.append(linear_amplitude(p, np.array(fixed_point_frequencies(p))))
        return np.array(heights, dtype=float).reshape(-1, 2)  # (0, 2) for no values
    # the closed form is elementwise in every parameter: all values at once, each checked
    # as Params checks it
    info = field_info(name, type(params))
    checked = np.array([info.check(float(value), "Params") for value in values])
    fields = dataclasses.asdict(params) | {name: checked[:, None]}
    omega = np.array(fixed_point_frequencies(params))
    return np.asarray(linear_amplitude(SimpleNamespace(**fields), omega), dtype=float)


def fixed_point_band(params, margins=(1.0, 1.0), include=()):
    """A frequency band framing the fixed frequencies omega1, omega2 and given frequencies.

    The band reaches ``margins[0]`` times the spacing omega2 - omega1 below the lowest of
    omega1 and ``include``, and ``margins[1]`` times it above the highest of omega2 and
    ``include``, so it follows the system: narrow for a light ball, wide for a heavy one,
    and stretched to show, say, the maxima of a detuned absorber's AFC.

    Parameters
    ----------
    params : Params
        Only ``omega0`` and ``nu`` are used (through :func:`fixed_point_frequencies`).
    margins : (float, float)
        Margins below and above, in units of omega2 - omega1 (>= 0).
    include : sequence of float
        Further frequencies to frame, rad/s (for example the AFC's maxima).

    Returns
    -------
    (float, float)
        ``(low, high)``, rad/s, with ``0 < low < high``; ``low`` is at least a tenth of
        omega1.

    Raises
    ------
    ValueError
        If ``params.nu`` is 0 (the fixed frequencies coincide) or a margin is negative.
    """
    validation.absorber("fixed_point_band", params)
    below, above = (validation.real("margin", m, low=0.0) for m in margins)
    omega1, omega2 = fixed_point_frequencies(params)
    spacing = omega2 - omega1
    include = [validation.real("include", w, low=0.0, low_open=True) for w in include]
    low = min([omega1, *include]) - below * spacing
    high = max([omega2, *include]) + above * spacing
    return max(low, 0.1 * omega1), high


def _height_difference(params, name):
    """A1 - A2 (m) as a function of an array of values of the field ``name``."""

    def difference(values):
        heights = fixed_point_heights(params, name, values)
        return np.subtract(heights[:, 0], heights[:, 1])

    return difference


def _roots_on_grid(function, grid):
    """All sign changes of ``function`` on ``grid``, each refined by Brent's method.

    ``function`` takes an array of values and returns one number per value.
    """
    values = np.asarray(function(grid), dtype=float)
    roots = []
    for i in np.flatnonzero(np.sign(values[:-1]) * np.sign(values[1:]) <= 0):
        a, b = grid[i], grid[i + 1]
        if values[i] == 0:
            roots.append(a)
        elif values[i + 1] == 0:
            roots.append(b)
        else:
            roots.append(
                brentq(lambda v: float(function(np.array([v]))[0]), a, b, xtol=1e-14, rtol=1e-13)
            )
    return sorted(set(roots))


def equal_height_rbar(params, n_eta=None):
    """The ``rbar`` at which the linear AFC has equal heights at omega1 and omega2 (Fig. 2).

    Parameters
    ----------
    params : Params
        The system; its ``rbar`` is ignored.
    n_eta : float, optional
        Absorber damping held fixed, 1/s. Default ``params.n_eta``.

    Returns
    -------
    float
        The crossing ``rbar``, m. The search covers rbar from 1e-3 to 1e3 times
        g / (1.4 omega0^2); should several crossings exist, the one nearest (in
        ratio) to the classical tuning omega_abs = omega0 / (1 + nu) is returned.

    Raises
    ------
    ValueError
        If ``params.nu`` is 0 or there is no crossing.
    """
    validation.absorber("tuning", params)
    n_eta = params.n_eta if n_eta is None else n_eta
    base = dataclasses.replace(params, n_eta=n_eta)
    scale, _ = ball_setting(base.omega0, 0.0, base.g)
    grid = scale * np.geomspace(1e-3, 1e3, 601)
    roots = _roots_on_grid(_height_difference(base, "rbar"), grid)
    if not roots:
        raise ValueError(f"no rbar with equal heights at omega1, omega2 for n_eta = {n_eta}")
    classical = scale * (1 + base.nu) ** 2
    return float(min(roots, key=lambda r: abs(np.log(r / classical))))


def equal_height_n_eta(params, rbar=None):
    """Every ``n_eta > 0`` at which the heights at omega1 and omega2 are equal (Fig. 3).

    Parameters
    ----------
    params : Params
        The system; its ``n_eta`` is ignored.
    rbar : float, optional
        Absorber parameter held fixed, m. Default ``params.rbar``.

    Returns
    -------
    ndarray
        The crossings, 1/s, ascending (possibly empty). The search covers n_eta
        from 1e-6 to 1e3 times omega0.
    """
    validation.absorber("tuning", params)
    rbar = params.rbar if rbar is None else rbar
    base = dataclasses.replace(params, rbar=rbar)
    grid = base.omega0 * np.geomspace(1e-6, 1e3, 1801)
    roots = _roots_on_grid(_height_difference(base, "n_eta"), grid)
    return np.array(roots, dtype=float)


def equal_height_curve(params, rbar):
    """The paper's equal-height settings as a curve: for each ``rbar``, its n_eta and height.

    At each ``rbar`` the lower-amplitude crossing of :func:`equal_height_n_eta` (the one
    the paper chooses) and the common height there; rbar values without a crossing are
    left out.

    Parameters
    ----------
    params : Params
    rbar : array_like
        Values of R - r, m.

    Returns
    -------
    ndarray, shape (k, 3)
        Rows ``(rbar (m), n_eta (1/s), height A(omega1) = A(omega2) (m))``; k may be 0.
    """
    rows = []
    for r in np.atleast_1d(np.asarray(rbar, dtype=float)):
        roots = equal_height_n_eta(params, rbar=float(r))
        if len(roots):
            at_r = dataclasses.replace(params, rbar=float(r))
            heights = fixed_point_heights(at_r, "n_eta", roots)
            k = int(np.argmin(heights[:, 0]))
            rows.append((float(r), float(roots[k]), float(heights[k, 0])))
    return np.array(rows, dtype=float).reshape(-1, 3)


# ------------------------------------------------- the ball's own invariant points (erratum)


def invariant_frequencies(params, rbar=None):
    """The invariant points of the ball's AFC: where the height does not depend on n_eta.

    On an undamped carrier (n_x = 0) the closed form (5.1) is
    A = f0 abs(F2 + i F3) / abs(Omega F2 - F5 + i Omega F3) with F3 = 2 n_eta rbar omega,
    so A is the same for every n_eta where abs(F2) / abs(Omega F2 - F5) = 1 / abs(Omega),
    that is where 2 Omega F2 = F5. In s = omega^2 this is the quadratic::

        rbar (2.8 + 1.8 nu) s^2 - 2 (1.4 rbar omega0^2 + (1 + nu) g) s + 2 omega0^2 g = 0,

    whose discriminant is 4 ((1.4 rbar omega0^2 - (1 + nu) g)^2 + 2 nu g rbar omega0^2),
    positive for nu > 0: there are always two. They are not the paper's omega_{1,2}
    (:func:`fixed_point_frequencies`), which are Den Hartog's for a point mass with the
    ratio nu, and they depend on rbar.

    Parameters
    ----------
    params : Params
        ``omega0``, ``nu``, ``g`` and (unless given) ``rbar`` are used.
    rbar : float or array_like, optional
        R - r, m, > 0 (default the system's).

    Returns
    -------
    (float, float) or (ndarray, ndarray)
        ``(omega1, omega2)``, rad/s, ``omega1 < omega2``.

    Raises
    ------
    ValueError
        Without a ball (``nu = 0``), or for an rbar that is not positive.
    """
    validation.absorber("invariant_frequencies", params)
    given = params.rbar if rbar is None else rbar
    r = validation.reals("rbar", np.atleast_1d(given), low=0.0, low_open=True)
    w0, nu, g = params.omega0, params.nu, params.g
    # the locked ball's (1 + nu) 1.4 plus the free ball's 1.4 + 0.4 nu
    a = r * (ROLLING_INERTIA * (1 + nu) + ROLLING_INERTIA + SPIN_INERTIA * nu)
    b = ROLLING_INERTIA * r * w0**2 + (1 + nu) * g  # minus half the linear coefficient
    root = np.sqrt((ROLLING_INERTIA * r * w0**2 - (1 + nu) * g) ** 2 + 2 * nu * g * r * w0**2)
    low, high = np.sqrt((b - root) / a), np.sqrt((b + root) / a)
    if np.ndim(given) == 0:
        return float(low[0]), float(high[0])
    return low, high


def invariant_heights(params, rbar=None):
    """The AFC's heights at the invariant points, m: f0 / abs(omega0^2 - (1 + nu) omega^2).

    At an invariant point the height is that of every n_eta, the locked ball's
    (n_eta to infinity) included, for which the carrier and ball move as one mass.

    Parameters
    ----------
    params : Params
    rbar : float or array_like, optional
        R - r, m (default the system's).

    Returns
    -------
    (float, float) or (ndarray, ndarray)
    """
    omegas = invariant_frequencies(params, rbar)
    heights = [
        params.f0 / np.abs(params.omega0**2 - (1 + params.nu) * np.asarray(w) ** 2) for w in omegas
    ]
    return tuple(float(h) if np.ndim(h) == 0 else h for h in heights)


def invariant_rbar(params):
    """The rbar at which the invariant points have equal heights, m.

    Equal heights f0 / abs(Omega) with Omega of opposite signs at the two points:
    s1 + s2 = 2 omega0^2 / (1 + nu), and with the sum of the roots of
    :func:`invariant_frequencies` this gives
    rbar = (1 + nu)^2 g / (omega0^2 (1.4 + 0.4 nu)).

    Raises
    ------
    ValueError
        Without a ball (``nu = 0``).
    """
    validation.absorber("invariant_rbar", params)
    nu = params.nu
    return float(
        (1 + nu) ** 2 * params.g / (params.omega0**2 * (ROLLING_INERTIA + SPIN_INERTIA * nu))
    )


def _undamped_carrier(params):
    return dataclasses.replace(params, n_x=0.0)


def flat_n_eta(params, omega):
    """The n_eta at which the AFC of an undamped carrier is flat (zero slope) at ``omega``.

    Brent's method on the slope d A / d omega (central differences of the closed form)
    as n_eta varies; the slope at an invariant point changes sign once as n_eta grows.

    Parameters
    ----------
    params : Params
        The system; its n_x is set to 0 and its n_eta varied.
    omega : float
        rad/s, > 0 (an invariant point, :func:`invariant_frequencies`).

    Returns
    -------
    float
        1/s; NaN when the slope does not change sign for n_eta between 1e-6 and 1e3 times
        omega0.
    """
    omega = validation.real("omega", omega, low=0.0, low_open=True, unit="rad/s")
    base = _undamped_carrier(params)
    h = 1e-6 * omega

    def slope(log_n):
        p = dataclasses.replace(base, n_eta=float(np.exp(log_n)))
        return (linear_amplitude(p, omega + h) - linear_amplitude(p, omega - h)) / (2 * h)

    grid = np.log(params.omega0) + np.linspace(np.log(1e-6), np.log(1e3), 91)
    values = np.array([slope(x) for x in grid])
    change = np.flatnonzero(np.sign(values[:-1]) != np.sign(values[1:]))
    if change.size == 0:
        return float("nan")
    k = int(change[0])
    return float(np.exp(brentq(slope, grid[k], grid[k + 1], xtol=1e-12)))


def invariant_point_tuning(params):
    """The paper's graphical method done with the ball's own invariant points.

    Step 1: the rbar at which the invariant points have equal heights
    (:func:`invariant_rbar`); these heights do not depend on n_eta, so step 1 needs no
    n_eta held. Step 2 cannot ask for equal heights again (every n_eta has them); as in
    Den Hartog's method the damping is chosen to make the AFC flat there: n_eta at the
    two points (:func:`flat_n_eta`), and their root mean square.

    Returns
    -------
    dict
        ``rbar`` (m), ``omega1``, ``omega2`` (rad/s), ``height`` (m, at both points),
        ``n_eta_1``, ``n_eta_2`` (flat at each point) and ``n_eta`` (their root mean
        square), 1/s.
    """
    rbar = invariant_rbar(params)
    at = dataclasses.replace(params, rbar=rbar)
    omega1, omega2 = invariant_frequencies(at)
    n1, n2 = flat_n_eta(at, omega1), flat_n_eta(at, omega2)
    return {
        "rbar": rbar,
        "omega1": omega1,
        "omega2": omega2,
        "height": float(invariant_heights(at)[0]),
        "n_eta_1": n1,
        "n_eta_2": n2,
        "n_eta": float(np.sqrt((n1**2 + n2**2) / 2)),
    }
