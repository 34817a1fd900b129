"""The linear response to the loads a tower sees (ground motion: base excitation and a
stationary random earthquake; wind: along-wind buffeting) and the damping the absorber
adds to the structure's modes.

The carrier's support moves with a ground acceleration a_g(t); x is the carrier's
displacement relative to the ground. The carrier row (the horizontal momentum of
carrier and ball, per carrier mass) and the ball row (its centre along the tangent, per
ball mass) of :mod:`bva_lib.dynamics.model` gain the ground's share of the accelerations::

    (1 + nu) (x'' + a_g) - nu rbar cos(eta) eta'' = ...      (as for the force)
    -cos(eta) (x'' + a_g) + 1.4 rbar eta''        = ...

so that, linearised about rest, M q'' + C q' + K q = -M (1, 0) a_g with the matrices of
:func:`bva_lib.dynamics.model.linearisation`: the load is the first column of the mass
matrix, (1 + nu, -1), with its sign changed. With q = 1.4 rbar eta this is exactly a
tuned mass damper under base excitation, primary mass M + 2m/7 and absorber 5m/7
(:func:`bva_lib.linear.optimal.equivalent_tmd`), which is one of the two routes the
tests take; Warburton's optimum of that damper for white-noise ground acceleration is
the other.

The earthquake is a stationary Kanai-Tajimi acceleration: white noise on the bedrock
filtered by the soil layer. The variances of the response come from two independent
routes: the integral of the transfer function's square against the spectrum
(:func:`spectral_variances`), and the Lyapunov equation of the structure with the soil
filter appended as two more states (:func:`lyapunov_variances`).

Spectral densities are one-sided, over omega >= 0 in rad/s: a signal of spectrum S has
variance the integral of S from 0 to infinity.
"""

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import quad
from scipy.linalg import solve_continuous_lyapunov

from ..dynamics.model import ground_load, linearisation, state_space
from ..system import validation

__all__ = [
    "KanaiTajimi",
    "base_transfer",
    "force_transfer",
    "DavenportWind",
    "davenport_spectrum",
    "wind_force_spectrum",
    "wind_variances",
    "wind_moments",
    "upcrossing_rate",
    "peak_factor",
    "kanai_tajimi",
    "spectral_variances",
    "lyapunov_variances",
    "white_noise_variance",
    "base_h2_tuning",
    "Mode",
    "modal_damping",
    "RESPONSES",
]

RESPONSES = ("x", "eta", "absolute_acceleration")
"""The responses whose variances both routes give, in order the carrier's displacement
relative to the ground (m), the ball's angle (rad) and the carrier's absolute
acceleration (m/s^2)."""


@dataclass(frozen=True)
class KanaiTajimi:
    """A stationary Kanai-Tajimi ground acceleration.

    One-sided spectral density of the ground acceleration, (m/s^2)^2 / (rad/s)::

        S(omega) = s0 (omega_g^4 + 4 zeta_g^2 omega_g^2 omega^2)
                   / ((omega_g^2 - omega^2)^2 + 4 zeta_g^2 omega_g^2 omega^2)

    Attributes
    ----------
    s0 : float
        One-sided intensity of the bedrock's white noise, (m/s^2)^2 / (rad/s), > 0.
    omega_g : float
        The soil layer's frequency, rad/s, > 0 (about 15.6 rad/s for firm ground).
    zeta_g : float
        The soil layer's damping ratio, in (0, 1] (about 0.6 for firm ground).
    """

    s0: float
    omega_g: float
    zeta_g: float

    def __post_init__(self):
        checked = {
            "s0": validation.real("s0", self.s0, low=0.0, low_open=True, unit="(m/s^2)^2/(rad/s)"),
            "omega_g": validation.real(
                "omega_g", self.omega_g, low=0.0, low_open=True, unit="rad/s"
            ),
            "zeta_g": validation.real("zeta_g", self.zeta_g, low=0.0, high=1.0, low_open=True),
        }
        for name, value in checked.items():  # stored as floats
            object.__setattr__(self, name, value)

    @property
    def variance(self):
        """The ground acceleration's variance, the spectrum's integral over omega >= 0,
        ``pi s0 omega_g (1 + 4 zeta_g^2) / (4 zeta_g)``, (m/s^2)^2."""
        zg = self.zeta_g
        return math.pi * self.s0 * self.omega_g * (1 + 4 * zg**2) / (4 * zg)

    @classmethod
    def with_rms(cls, rms, omega_g, zeta_g):
        """The spectrum of the soil ``(omega_g, zeta_g)`` whose ground acceleration has the
        RMS value ``rms`` (m/s^2, > 0): s0 from :attr:`variance`."""
        rms = validation.real("rms", rms, low=0.0, low_open=True, unit="m/s^2")
        shape = cls(1.0, omega_g, zeta_g)
        return cls(rms**2 / shape.variance, shape.omega_g, shape.zeta_g)


def kanai_tajimi(spectrum, omega):
    """The one-sided spectral density of a :class:`KanaiTajimi` ground acceleration.

    Parameters
    ----------
    spectrum : KanaiTajimi
    omega : array_like
        Frequencies, rad/s (>= 0).

    Returns
    -------
    ndarray
        (m/s^2)^2 / (rad/s), the shape of ``omega``.
    """
    return _kanai_tajimi_at(spectrum, validation.frequencies("omega", omega, allow_zero=True))


def _kanai_tajimi_at(spectrum, omega):
    """The formula of :func:`kanai_tajimi` at a float or an array, unchecked."""
    wg, zg = spectrum.omega_g, spectrum.zeta_g
    filtered = 4 * zg**2 * wg**2 * omega**2
    return spectrum.s0 * (wg**4 + filtered) / ((wg**2 - omega**2) ** 2 + filtered)


def _transfer(params, omega, load):
    """Complex amplitudes of x and eta per unit input entering the linearised equations
    as ``load`` (shape (2,)), at the frequencies ``omega`` (checked), each its shape."""
    mass, damping, stiffness, _ = linearisation(params)
    w = omega.reshape(-1, 1, 1)
    dynamic = -(w**2) * mass + 1j * w * damping + stiffness
    q = np.linalg.solve(dynamic, np.broadcast_to(load, (len(w), 2))[..., None])[..., 0]
    return q[:, 0].reshape(omega.shape), q[:, 1].reshape(omega.shape)


def base_transfer(params, omega):
    """Linear steady-state responses per unit harmonic ground acceleration.

    For a_g = Re(A e^{i omega t}) the responses are Re(H A e^{i omega t}).

    Parameters
    ----------
    params : Params
    omega : array_like
        Frequencies, rad/s (>= 0).

    Returns
    -------
    dict of ndarray of complex
        ``"x"`` (m per m/s^2, the carrier relative to the ground), ``"eta"`` (rad per
        m/s^2) and ``"absolute_acceleration"`` (the carrier's, per unit ground
        acceleration: x'' + a_g), each the shape of ``omega``.
    """
    omega = validation.frequencies("omega", omega, allow_zero=True)
    x, eta = _transfer(params, omega, ground_load(params))
    return {"x": x, "eta": eta, "absolute_acceleration": 1.0 - omega**2 * x}


def force_transfer(params, omega):
    """Linear steady-state responses per unit harmonic force per carrier mass (m/s^2).

    Returns
    -------
    dict of ndarray of complex
        ``"x"`` (m per m/s^2), ``"eta"`` (rad per m/s^2) and ``"absolute_acceleration"``
        (the carrier's, -omega^2 x: the ground does not move), each the shape of ``omega``.
    """
    omega = validation.frequencies("omega", omega, allow_zero=True)
    x, eta = _transfer(params, omega, linearisation(params)[3])
    return {"x": x, "eta": eta, "absolute_acceleration": -(omega**2) * x}


def _state_space(params, spectrum):
    """dy/dt = A y + B w for the structure on the soil filter, w the bedrock's noise.

    The filter s'' + 2 zeta_g omega_g s' + omega_g^2 s = -w gives the ground
    acceleration a_g = s'' + w = -(2 zeta_g omega_g s' + omega_g^2 s).

    Returns
    -------
    a : ndarray, shape (6, 6)
    b : ndarray, shape (6, 1)
    rows : dict of ndarray, shape (6,)
        ``c`` with response = c @ y for each of :data:`RESPONSES`.
    """
    structure, load = state_space(params, ground_load(params))
    wg, zg = spectrum.omega_g, spectrum.zeta_g
    ground = np.zeros(6)  # a_g = ground @ y
    ground[4], ground[5] = -(wg**2), -2 * zg * wg
    a = np.zeros((6, 6))
    a[:4, :4] = structure
    a[:4] += np.outer(load[:, 0], ground)
    a[4, 5] = 1.0
    a[5] = ground
    b = np.zeros((6, 1))
    b[5, 0] = -1.0
    rows = {"x": np.eye(6)[0], "eta": np.eye(6)[1]}
    rows["absolute_acceleration"] = a[2] + ground  # x'' + a_g
    return a, b, rows


def _check_damped(who, a):
    """Refuse a state matrix with a mode that does not decay (to rounding: an eigenvalue
    with real part above -1e-9 of its modulus)."""
    values = np.linalg.eigvals(a)
    if np.any(values.real >= -1e-9 * np.maximum(np.abs(values), 1e-300)):
        raise ValueError(
            f"{who}: the structure has an undamped mode (need n_x > 0 and n_eta > 0, or "
            "one of them with the ball coupled, nu > 0): no stationary variance"
        )


def lyapunov_variances(params, spectrum):
    """Stationary variances of the linear responses to a Kanai-Tajimi earthquake, exactly.

    The structure with the soil filter appended (six states) is driven by the bedrock's
    white noise of one-sided intensity s0, that is of intensity pi s0 in
    dy = A y dt + B dW; the covariance solves A P + P A^T + pi s0 B B^T = 0.

    Parameters
    ----------
    params : Params
        The carrier must be damped, or the absorber coupled and damped (an undamped mode
        has no stationary variance).
    spectrum : KanaiTajimi

    Returns
    -------
    dict of float
        The variance of each of :data:`RESPONSES`: m^2, rad^2, (m/s^2)^2.

    Raises
    ------
    ValueError
        If the structure has an undamped mode.
    """
    a, b, rows = _state_space(params, spectrum)
    _check_damped("lyapunov_variances", a)
    covariance = solve_continuous_lyapunov(a, -math.pi * spectrum.s0 * (b @ b.T))
    return {name: float(row @ covariance @ row) for name, row in rows.items()}


def _power_tail(integrand, start):
    """The integral of ``integrand`` from ``start`` to infinity where it falls as a power
    of the frequency (the wind's spectrum, omega^(-5/3) times the transfer and the
    admittance): the power read off at ``start`` and ``2 start``, integrated exactly."""
    low, high = integrand(start), integrand(2 * start)
    if low <= 0 or high <= 0:
        return 0.0
    power = math.log(high / low) / math.log(2.0)
    if power >= -1.0:
        raise ValueError(
            "the spectral moment diverges: its integrand falls more slowly than 1/omega"
        )
    return low * start / (-power - 1.0)


def _integrated_variances(params, ground, density, breaks, rtol, names=RESPONSES, tail_from=None):
    """The integral of abs(H)^2 S from 0 to infinity for the responses ``names`` of
    :func:`base_transfer` (``ground`` True) or :func:`force_transfer`, ``density(omega)``
    the input's one-sided spectrum at a float, by adaptive quadrature split at ``breaks``
    and the modes. The transfer is the same 2x2 solve as theirs, written for one float
    frequency (a test checks it against them), so that each of the quadrature's many
    points costs microseconds."""
    mass, damping, stiffness, _ = linearisation(params)
    load = ground_load(params) if ground else linearisation(params)[3]
    (m00, m01), (m10, m11) = mass.tolist()
    (c00, c01), (c10, c11) = damping.tolist()
    (k00, k01), (k10, k11) = stiffness.tolist()
    b0, b1 = load.tolist()
    base = 1.0 if ground else 0.0

    def transfer(w):
        a00, a01 = k00 - w * w * m00 + 1j * w * c00, k01 - w * w * m01 + 1j * w * c01
        a10, a11 = k10 - w * w * m10 + 1j * w * c10, k11 - w * w * m11 + 1j * w * c11
        det = a00 * a11 - a01 * a10
        x = (a11 * b0 - a01 * b1) / det
        eta = (a00 * b1 - a10 * b0) / det
        return {"x": x, "eta": eta, "absolute_acceleration": base - w * w * x}

    modes = np.sqrt(np.abs(np.linalg.eigvals(np.linalg.solve(mass, stiffness))))
    points = sorted({0.0, *[float(w) for w in modes if w > 0], *[float(b) for b in breaks]})
    out = {}
    for name in names:

        def integrand(w, name=name):
            return abs(transfer(w)[name]) ** 2 * density(w)

        total = 0.0
        ends = points if tail_from is None else [*points, max(tail_from, points[-1])]
        for low, high in zip(ends[:-1], ends[1:], strict=True):
            total += quad(integrand, low, high, epsrel=rtol, epsabs=0.0, limit=400)[0]
        if tail_from is None:
            total += quad(integrand, ends[-1], np.inf, epsrel=rtol, epsabs=0.0, limit=400)[0]
        else:  # a slowly falling power: integrated in closed form
            total += _power_tail(integrand, ends[-1])
        out[name] = total
    return out


def spectral_variances(params, spectrum, *, rtol=1e-10):
    """The same variances as :func:`lyapunov_variances`, by integration over frequency.

    Integrates ``abs(H(omega))**2 S(omega)`` from 0 to infinity (adaptive quadrature,
    ``scipy.integrate.quad``, split at the structure's and the soil's resonances).

    Parameters
    ----------
    params : Params
    spectrum : KanaiTajimi
    rtol : float
        Relative tolerance of each integral.

    Returns
    -------
    dict of float
    """
    rtol = validation.real("rtol", rtol, low=0.0, low_open=True)
    return _integrated_variances(
        params, True, lambda w: _kanai_tajimi_at(spectrum, w), [spectrum.omega_g], rtol
    )


def white_noise_variance(params, s0=1.0):
    """Stationary variance of x under white-noise ground acceleration, exactly, m^2.

    Parameters
    ----------
    params : Params
    s0 : float
        One-sided intensity of the ground acceleration, (m/s^2)^2 / (rad/s), > 0.

    Returns
    -------
    float
        The integral of ``abs(H_x(omega))**2 s0`` from 0 to infinity, from the Lyapunov equation
        of the structure (four states, noise intensity pi s0).
    """
    s0 = validation.real("s0", s0, low=0.0, low_open=True, unit="(m/s^2)^2/(rad/s)")
    a, b = state_space(params, ground_load(params))
    _check_damped("white_noise_variance", a)
    return float(solve_continuous_lyapunov(a, -math.pi * s0 * (b @ b.T))[0, 0])


def base_h2_tuning(params):
    """The absorber setting (rbar, n_eta) of least x variance under white ground acceleration.

    Nelder-Mead in (log rbar, log n_eta) on :func:`white_noise_variance`, from the
    system's own setting and from Den Hartog's equal peaks of the equivalent damper
    (the optimum for a harmonic force). For an undamped carrier the result is
    Warburton's closed form for a damper under base excitation (a test checks it).

    Returns
    -------
    (float, float)
        rbar (m) and n_eta (1/s).
    """
    from ..linear.optimal import closed_form_setting, nelder_mead_setting

    starts = [(params.rbar, params.n_eta), closed_form_setting(params, "den_hartog")]
    rbar, n_eta = nelder_mead_setting(params, white_noise_variance, starts)
    return float(rbar), float(n_eta)


@dataclass(frozen=True)
class Mode:
    """A damped mode of the linearised structure with its absorber.

    Attributes
    ----------
    frequency : float
        Undamped natural frequency ``abs(lambda)``, rad/s.
    damped_frequency : float
        Imaginary part of the eigenvalue lambda, rad/s.
    damping_ratio : float
        ``-Re(lambda) / abs(lambda)``.
    log_decrement : float
        Logarithmic decrement of a free decay in this mode alone,
        2 pi (-Re lambda) / Im(lambda).
    """

    frequency: float
    damped_frequency: float
    damping_ratio: float
    log_decrement: float


def modal_damping(params):
    """The two modes of the linearised system, from the eigenvalues of its state matrix.

    The damping an absorber adds shows in them: without the ball (nu = 0) the carrier's
    mode has the damping ratio n_x / omega0; with a tuned ball both modes are damped
    far more (the small-amplitude limit of a free decay of the nonlinear model).

    Returns
    -------
    list of Mode
        The oscillating modes in ascending frequency (a mode damped beyond critical has
        no frequency and is left out).
    """
    eigenvalues = np.linalg.eigvals(state_space(params)[0])
    modes = []
    for value in sorted(eigenvalues[eigenvalues.imag > 0], key=abs):
        size = abs(value)
        modes.append(
            Mode(
                float(size),
                float(value.imag),
                float(-value.real / size),
                float(2 * math.pi * -value.real / value.imag),
            )
        )
    return modes


@dataclass(frozen=True)
class DavenportWind:
    """Along-wind buffeting of the carrier by Davenport's gust spectrum, quasi-steady.

    The drag ``rho C_D A (U + u)^2 / 2`` on the structure, linearised in the gust u, gives a
    fluctuating force ``rho C_D A U u`` (per carrier mass: divided by M), reduced by an
    aerodynamic admittance ``chi^2``, and a mean force ``rho C_D A (U^2 + sigma_u^2) / 2``.
    Limits of this model as it stands: U is the speed at 10 m, used for the whole loaded
    area (at a tower's height the speed, and the force, are larger); a constant admittance
    keeps the gusts of high frequency, which a real one reduces, so the acceleration (whose
    spectrum falls only like omega^(-5/3)) comes out on the safe side; and M must be the
    carrier mass that defines the system's ``nu``. A tower's mode
    (:func:`bva_lib.loads.tower.tower_wind`) lifts the first two: its drag area holds the
    speed's growth with height, and its admittance the gusts' coherence over the tower,
    falling with the frequency.
    Davenport's spectrum of the gust at 10 m, one-sided in the frequency f (Hz)::

        f S_u(f) = 4 kappa U^2 x^2 / (1 + x^2)^(4/3),    x = 1200 f / U,

    whose variance is 6 kappa U^2.

    Attributes
    ----------
    mean_speed : float
        U, the mean wind speed at 10 m, m/s (> 0).
    drag_area : float
        C_D A, the drag coefficient times the loaded area of the mode, m^2 (> 0).
    carrier_mass : float
        M, the carrier's (modal) mass, kg (> 0).
    air_density : float
        rho, kg/m^3 (default 1.25).
    surface_drag : float
        kappa, Davenport's surface drag coefficient (default 0.005, open country; about
        0.015 for a town), in (0, 0.05].
    admittance : float or JointAcceptance
        chi^2, a constant in (0, 1] (default 1: no reduction for the size of the structure
        against the gusts, the conservative choice), or a function of the frequency, a
        :class:`bva_lib.loads.tower.JointAcceptance`.
    mean_drag_area : float, optional
        The drag area of the mean speed's square in the mean force, m^2 (> 0), where it
        differs from ``drag_area`` (a tower's mode, whose mean drag grows with the square
        of the speed, ``integral C_D b (z/10)^(2 alpha) phi dz``); default ``drag_area``.
    gust_drag_area : float, optional
        The drag area of the gusts' variance in the mean force, m^2 (> 0): the gusts'
        variance is the same at every height, so for a tower's mode it is
        ``integral C_D b phi dz``; default ``drag_area``.
    """

    mean_speed: float
    drag_area: float
    carrier_mass: float
    air_density: float = 1.25
    surface_drag: float = 0.005
    admittance: float = 1.0
    mean_drag_area: float | None = None
    gust_drag_area: float | None = None

    def __post_init__(self):
        checked = {
            "mean_speed": validation.real(
                "mean_speed", self.mean_speed, low=0.0, low_open=True, unit="m/s"
            ),
            "drag_area": validation.real(
                "drag_area", self.drag_area, low=0.0, low_open=True, unit="m^2"
            ),
            "carrier_mass": validation.real(
                "carrier_mass", self.carrier_mass, low=0.0, low_open=True, unit="kg"
            ),
            "air_density": validation.real(
                "air_density", self.air_density, low=0.0, low_open=True, unit="kg/m^3"
            ),
            "surface_drag": validation.real(
                "surface_drag", self.surface_drag, low=0.0, high=0.05, low_open=True
            ),
        }
        for name in ("mean_drag_area", "gust_drag_area"):
            if getattr(self, name) is not None:
                checked[name] = validation.real(
                    name, getattr(self, name), low=0.0, low_open=True, unit="m^2"
                )
        if not callable(getattr(self.admittance, "at", None)):  # else a JointAcceptance
            checked["admittance"] = validation.real(
                "admittance", self.admittance, low=0.0, high=1.0, low_open=True
            )
        for name, value in checked.items():  # stored as floats
            object.__setattr__(self, name, value)

    @property
    def mean_force(self):
        """The mean drag per carrier mass in m/s^2, the mean of rho C_D A (U + u)^2 / (2 M),
        which is rho (A_U U^2 + A_u sigma_u^2) / (2 M) with A_U = ``mean_drag_area`` and
        A_u = ``gust_drag_area`` where they are given (else both C_D A)."""
        area_speed = self.drag_area if self.mean_drag_area is None else self.mean_drag_area
        area_gust = self.drag_area if self.gust_drag_area is None else self.gust_drag_area
        squares = area_speed * self.mean_speed**2 + area_gust * self.gust_variance
        return self.air_density * squares / (2 * self.carrier_mass)

    @property
    def gust_variance(self):
        """The variance of the gust, 6 kappa U^2, (m/s)^2."""
        return 6 * self.surface_drag * self.mean_speed**2


def davenport_spectrum(wind, omega):
    """Davenport's one-sided gust spectrum in the circular frequency, (m/s)^2 / (rad/s).

    ``S_u(omega) = S_u(f) / (2 pi)`` with f = omega / (2 pi) (see :class:`DavenportWind`).
    """
    return _davenport_at(wind, validation.frequencies("omega", omega, allow_zero=True))


def _davenport_at(wind, omega):
    """The formula of :func:`davenport_spectrum` at a float or an array, unchecked."""
    u, kappa = wind.mean_speed, wind.surface_drag
    x = 1200 * omega / (2 * math.pi) / u
    # f S_u(f) / f, written without dividing by f: 4 kappa U^2 x (1200 / U) / (1 + x^2)^(4/3)
    per_hertz = 4 * kappa * u**2 * x * (1200 / u) / (1 + x**2) ** (4 / 3)
    return per_hertz / (2 * math.pi)


def wind_force_spectrum(wind, omega):
    """One-sided spectrum of the fluctuating drag per carrier mass, (m/s^2)^2 / (rad/s):
    ``(rho C_D A U / M)^2 chi^2 S_u(omega)``, chi^2 at omega when it depends on it."""
    return _wind_force_at(wind, validation.frequencies("omega", omega, allow_zero=True))


def _wind_force_at(wind, omega):
    """The formula of :func:`wind_force_spectrum` at a float or an array, unchecked."""
    scale = wind.air_density * wind.drag_area * wind.mean_speed / wind.carrier_mass
    chi = wind.admittance
    if not isinstance(chi, float):  # a JointAcceptance, of the reduced frequency f / U
        chi = chi.at(omega / (2 * math.pi * wind.mean_speed))
    return scale**2 * chi * _davenport_at(wind, omega)


def wind_variances(params, wind, *, rtol=1e-10):
    """Variances of the linear buffeting response, by integration over frequency.

    Integrates ``abs(H(omega))**2`` of :func:`force_transfer` against
    :func:`wind_force_spectrum` from 0 to infinity. The mean drag adds a static
    deflection ``mean_force / omega0^2`` to x (the ball, at rest in the mean, does not
    tilt), which the variances leave out.

    Parameters
    ----------
    params : Params
        Per carrier mass, as everywhere in the library (its ``f0`` is not used).
    wind : DavenportWind
    rtol : float
        Relative tolerance of each integral.

    Returns
    -------
    dict of float
        The variance of each of :data:`RESPONSES`: m^2, rad^2, (m/s^2)^2.
    """
    rtol = validation.real("rtol", rtol, low=0.0, low_open=True)
    gust_peak = 2 * math.pi * wind.mean_speed * math.sqrt(0.6) / 1200  # S_u's maximum
    return _integrated_variances(
        params, False, lambda w: _wind_force_at(wind, w), [gust_peak], rtol
    )


def wind_moments(params, wind, order, *, rtol=1e-8):
    """Spectral moments of the linear buffeting response, ``integral omega^k S(omega)``.

    Parameters
    ----------
    params : Params
    wind : DavenportWind
        Its admittance must fall with the frequency (a tower's joint acceptance,
        :func:`bva_lib.loads.tower.tower_wind`) for the second moment of the
        acceleration to exist: with a constant one its spectrum falls only like
        omega^(-5/3), and the integral of omega^2 times it diverges.
    order : int
        k, 0 (the variances of :func:`wind_variances`), 1 or 2.

    Returns
    -------
    dict of float
        The moment of each of :data:`RESPONSES`, in their units squared times (rad/s)^k.

    Raises
    ------
    ValueError
        For a second moment of the acceleration with a constant admittance.
    """
    rtol = validation.real("rtol", rtol, low=0.0, low_open=True)
    order = validation.count("order", order, minimum=0, maximum=2)
    if order == 2 and isinstance(wind.admittance, float):
        names = ("x", "eta")  # the acceleration's second moment diverges
    else:
        names = RESPONSES
    gust_peak = 2 * math.pi * wind.mean_speed * math.sqrt(0.6) / 1200  # S_u's maximum
    # beyond 100 times the faster mode the spectrum is a power of the frequency
    tail_from = 100 * max(params.omega0, params.omega_abs, gust_peak)
    return _integrated_variances(
        params,
        False,
        lambda w: w**order * _wind_force_at(wind, w),
        [gust_peak],
        rtol,
        names,
        tail_from,
    )


def upcrossing_rate(params, wind, response="absolute_acceleration"):
    """Rice's mean rate of up-crossings of zero of a linear buffeting response, 1/s.

    ``nu_0 = sqrt(m2 / m0) / (2 pi)`` with the response's own spectral moments
    (:func:`wind_moments`; Rice 1944, as EN 1991-1-4 Annex B, eq. (B.5), writes it for the
    structure's response), the rate :func:`peak_factor` takes.

    Parameters
    ----------
    params : Params
    wind : DavenportWind
    response : str
        One of :data:`RESPONSES`.

    Returns
    -------
    float
    """
    validation.choice("response", response, RESPONSES)
    m0 = wind_moments(params, wind, 0)[response]
    moments = wind_moments(params, wind, 2)
    if response not in moments:
        raise ValueError(
            "upcrossing_rate: the acceleration's second spectral moment diverges with a "
            "constant admittance; give the wind a tower's joint acceptance (tower_wind)"
        )
    return math.sqrt(moments[response] / m0) / (2 * math.pi)


def peak_factor(rate, duration, absolute=True):
    """Davenport's expected peak factor of a stationary Gaussian response: the mean of its
    largest value over ``duration`` in units of its RMS value,

        g = sqrt(2 ln(n)) + 0.5772 / sqrt(2 ln(n)),    n = nu T (2 nu T for the largest
                                                            absolute value),

    with nu the mean rate of up-crossings of zero, Rice's sqrt(m2 / m0) / (2 pi) from the
    response's own spectral moments (:func:`upcrossing_rate`; for a lightly damped mode
    near its natural frequency in Hz, but not equal to it), and T the duration. The
    largest absolute value counts the crossings of both signs (the tests check it against
    Monte Carlo peaks).

    Parameters
    ----------
    rate : float
        nu, 1/s (> 0).
    duration : float
        T, s (nu T >= 5: the formula is asymptotic in many crossings).
    absolute : bool
        The largest absolute value (default), or the largest value of one sign.

    Returns
    -------
    float
    """
    rate = validation.real("rate", rate, low=0.0, low_open=True, unit="1/s")
    duration = validation.real("duration", duration, low=5.0 / rate, unit="s")
    count = (2.0 if absolute else 1.0) * rate * duration
    root = math.sqrt(2 * math.log(count))
    return root + 0.5772 / root
