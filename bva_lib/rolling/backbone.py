"""The absorber's backbone: how the ball's free frequency falls as its swing grows.

For a ball rolling without damping in a cavity that does not move, the ball
equation (4.14) reduces to a pendulum of length 1.4 rbar::

    1.4 rbar eta'' + g sin(eta) = 0,

whose period at amplitude eta_a is exactly 4 K(m) / omega_abs, with K the
complete elliptic integral of the first kind, m = sin^2(eta_a / 2) and
omega_abs = sqrt(g / (1.4 rbar)). The ball is therefore not isochronous: its
frequency falls with amplitude, which detunes an absorber tuned on the linear
model when it swings far.
"""

import numpy as np
from scipy.special import ellipk

from ..system import validation

__all__ = ["ball_free_frequency", "ball_amplitude_at_frequency"]


def ball_free_frequency(params, eta_amplitude):
    """Free oscillation frequency of the ball in a fixed cavity at a given swing, rad/s.

    Parameters
    ----------
    params : Params
        Only ``rbar`` and ``g`` are used.
    eta_amplitude : float or array_like
        Amplitude of the ball angle, rad, 0 <= eta_amplitude < pi.

    Returns
    -------
    float or ndarray
        pi omega_abs / (2 K(sin^2(eta_amplitude / 2))), rad/s; omega_abs at zero amplitude.
    """
    a = validation.reals(
        "eta_amplitude", eta_amplitude, low=0.0, high=np.pi, high_open=True, unit="rad"
    )
    frequency = np.pi * params.omega_abs / (2 * ellipk(np.sin(a / 2) ** 2))
    return float(frequency) if frequency.ndim == 0 else frequency


def ball_amplitude_at_frequency(params, omega):
    """The swing (rad) at which the free ball oscillates at ``omega``: the inverse of the above.

    NaN for ``omega`` above omega_abs (the free ball is never faster than that).
    """
    from scipy.optimize import brentq

    def one(w):
        if not 0 < w <= params.omega_abs:
            return np.nan
        if w == params.omega_abs:
            return 0.0
        return brentq(lambda a: ball_free_frequency(params, a) - w, 0.0, np.pi - 1e-12)

    values = np.vectorize(one, otypes=[float])(np.asarray(omega, dtype=float))
    return float(values) if values.ndim == 0 else values
