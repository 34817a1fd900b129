"""The paper's numerical-graphical tuning: equal AFC heights at two fixed frequencies.

Section V of the paper fixes the two frequencies omega1, omega2 of the
classical fixed points (formula (5.1) for gamma_{1,2}, from the theory of the
tuned mass damper on an undamped carrier) and asks for the absorber setting at
which the linear AFC has the same height at both: first in ``rbar`` with
``n_eta`` held (Fig. 2), then in ``n_eta`` with ``rbar`` held (Fig. 3).
"""

import dataclasses

import numpy as np
from scipy.optimize import brentq

from ..system import validation
from .linear import linear_amplitude

__all__ = [
    "fixed_point_frequencies",
    "fixed_point_heights",
    "fixed_point_band",
    "equal_height_rbar",
    "equal_height_n_eta",
    "equal_height_curve",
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
    heights = []
    for value in np.atleast_1d(values):
        p = dataclasses.replace(params, **{name: float(value)})
        heights.append(linear_amplitude(p, np.array(fixed_point_frequencies(p))))
    return np.array(heights, dtype=float).reshape(-1, 2)  # (0, 2) for no values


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


def _roots_on_grid(function, grid):
    """All sign changes of ``function`` on ``grid``, each refined by Brent's method."""
    values = np.array([function(v) for v in grid])
    roots = []
    for i in np.flatnonzero(np.sign(values[:-1]) * np.sign(values[1:]) <= 0):
        a, b = grid[i], grid[i + 1]
        if values[i] == 0:
            roots.append(a)
        elif values[i + 1] == 0:
            roots.append(b)
        else:
            roots.append(brentq(function, a, b, xtol=1e-14, rtol=1e-13))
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
    scale = base.g / (1.4 * base.omega0**2)
    grid = scale * np.geomspace(1e-3, 1e3, 601)
    roots = _roots_on_grid(
        lambda rbar: np.subtract(*fixed_point_heights(base, "rbar", rbar)[0]), grid
    )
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
    roots = _roots_on_grid(
        lambda n_eta: np.subtract(*fixed_point_heights(base, "n_eta", n_eta)[0]), grid
    )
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
