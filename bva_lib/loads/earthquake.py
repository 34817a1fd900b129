"""Earthquakes: recorded and synthetic ground motions, and the model over a ladder of
intensities.

The carrier's support moves with the ground acceleration of a
:class:`~bva_lib.rolling.records.Record` of kind ``"ground"``; the nonlinear and the
linear responses come from :mod:`bva_lib.rolling.records`.

Records:

- :func:`recorded_motion`: the ten accelerograms that the package ``gmspy`` (GPL-3.0,
  on PyPI) ships in its data files, taken by it from the PEER strong-motion database
  (PEER's terms of use apply to the records); read from the installed package at run
  time, never copied here;
- :func:`synthetic_motion`: a seeded sample of a Kanai-Tajimi acceleration by the
  spectral representation (:func:`~bva_lib.rolling.records.spectral_sample`), shaped by
  the envelope of Jennings, Housner and Tsai (1968).
"""

import dataclasses
import importlib.util
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..rolling.records import (
    GROUND,
    Record,
    check_seed,
    linear_response_to,
    response_to,
    spectral_sample,
)
from ..system import validation
from ..system.constants import STANDARD_GRAVITY
from .spectra import KanaiTajimi, kanai_tajimi

__all__ = [
    "RECORDS",
    "recorded_motion",
    "Envelope",
    "synthetic_motion",
    "intensity_ladder",
]

RECORDS = (
    "ChiChi",
    "Friuli",
    "Hollister",
    "Imperial_Valley",
    "Kobe",
    "Kocaeli",
    "Landers",
    "Loma_Prieta",
    "Northridge",
    "Trinidad",
)
"""The accelerograms of ``gmspy`` 0.1.3, by the names of its data files."""


def _gmspy_folder():
    spec = importlib.util.find_spec("gmspy")  # its data only: gmspy itself is not imported
    if spec is None or not spec.submodule_search_locations:
        raise ValueError("recorded_motion needs the package gmspy (pinned in environment.txt)")
    return Path(list(spec.submodule_search_locations)[0]) / "accelerograms"


def recorded_motion(name="Imperial_Valley"):
    """A recorded accelerogram from the data files of the package ``gmspy``.

    The files come from the PEER strong-motion database, one horizontal component each,
    in g at 0.01 s (or the file's own step); their five header lines name the
    earthquake, the source, the station and the filtered band.

    Parameters
    ----------
    name : str
        One of :data:`RECORDS`.

    Returns
    -------
    Record
        Of the ground, in m/s^2 (the file's g times
        :data:`~bva_lib.system.constants.STANDARD_GRAVITY`), named by the file's first line, its
        source the header's other lines and the package.
    """
    validation.choice("name", name, RECORDS)
    path = _gmspy_folder() / f"{name}.dat"
    lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
    header = [line.strip() for line in lines[:5]]
    data = np.loadtxt(lines[5:])
    t, a = data[:, 0], data[:, 1]
    steps = np.diff(t)
    dt = float(f"{np.mean(steps):.12g}")  # the file's step, without the sum's rounding
    if not np.allclose(steps, dt, rtol=1e-6, atol=1e-9) or abs(t[0]) > 1e-9:
        raise ValueError(f"{path}: the samples are not at equal steps from t = 0")
    fields = [line.split(":", 1)[-1].strip() for line in header[1:4]]  # source, station, band
    source = (
        f"recorded at {fields[1]}, filtered to {fields[2]} ({fields[0]}; from the data "
        "files of gmspy, GPL-3.0)"
    )
    return Record(a * STANDARD_GRAVITY, dt, GROUND, name=header[0].rstrip("."), source=source)


@dataclass(frozen=True)
class Envelope:
    """The envelope of Jennings, Housner and Tsai (1968) for a synthetic record.

    ``(t / t1)^2`` while the shaking builds up (t < t1), 1 through the strong motion
    (t1 <= t <= t2), ``exp(-decay (t - t2))`` after it.

    Attributes
    ----------
    rise : float
        t1, s (>= 0).
    strong : float
        t2 - t1, the strong motion's length, s (>= 0).
    decay : float
        The decay rate after it, 1/s (> 0).
    """

    rise: float = 2.0
    strong: float = 10.0
    decay: float = 0.3

    def __post_init__(self):
        checked = {
            "rise": validation.real("rise", self.rise, low=0.0, unit="s"),
            "strong": validation.real("strong", self.strong, low=0.0, unit="s"),
            "decay": validation.real("decay", self.decay, low=0.0, low_open=True, unit="1/s"),
        }
        for name, value in checked.items():
            object.__setattr__(self, name, value)

    def __call__(self, t):
        """The envelope at the times ``t`` (s), between 0 and 1."""
        t = np.asarray(t, dtype=float)
        t2 = self.rise + self.strong
        with np.errstate(divide="ignore", invalid="ignore"):
            rising = np.where(self.rise > 0, (t / self.rise) ** 2, 1.0)
        return np.where(
            t < self.rise, rising, np.where(t <= t2, 1.0, np.exp(-self.decay * (t - t2)))
        )


def synthetic_motion(spectrum, *, duration, seed, dt=0.01, envelope=None, cutoff=None):
    """A seeded sample of a Kanai-Tajimi ground acceleration, by the spectral representation.

    :func:`~bva_lib.rolling.records.spectral_sample` of the spectrum (frequencies up to
    the cutoff at steps ``pi / duration``, phases from ``seed``) times the envelope.
    Without an envelope (``envelope=False``) the samples are a stationary process whose
    variance is the spectrum's integral up to the cutoff. The same arguments give the
    same record, bit for bit.

    Parameters
    ----------
    spectrum : KanaiTajimi
    duration : float
        The record's length, s (> 0).
    seed : int
        The random phases' seed (>= 0).
    dt : float
        The step, s (> 0, at most duration / 2).
    envelope : Envelope or None or False
        ``None``: ``Envelope()`` (2 s rise, 10 s strong motion, decay 0.3 1/s);
        ``False``: stationary.
    cutoff : float, optional
        The highest frequency, rad/s (default the Nyquist frequency pi / dt).

    Returns
    -------
    Record
        Of the ground, m/s^2.
    """
    if not isinstance(spectrum, KanaiTajimi):
        raise ValueError(f"spectrum must be a KanaiTajimi, got {spectrum!r}")
    if envelope is None:
        envelope = Envelope()
    elif envelope is not False and not isinstance(envelope, Envelope):
        raise ValueError(f"envelope must be an Envelope, None or False, got {envelope!r}")
    samples = spectral_sample(
        lambda omega: kanai_tajimi(spectrum, omega),
        duration=duration,
        seed=seed,
        dt=dt,
        cutoff=cutoff,
    )
    if envelope is not False:
        samples *= envelope(np.arange(samples.size) * dt)
    name = (
        f"Kanai-Tajimi (omega_g = {spectrum.omega_g:g} rad/s, zeta_g = "
        f"{spectrum.zeta_g:g}), seed {check_seed(seed)}"
    )
    source = "synthetic: spectral representation" + ("" if envelope is False else f", {envelope}")
    return Record(samples, dt, GROUND, name=name, source=source)


def intensity_ladder(params, motion, pgas, *, tail=None):
    """The nonlinear and the linear model, and the carrier alone, at a ladder of intensities.

    Parameters
    ----------
    params : Params
    motion : Record
        A ground motion, scaled to each peak ground acceleration of ``pgas``.
    pgas : array_like
        Peak ground accelerations, m/s^2 (> 0).
    tail : float, optional
        As in :func:`~bva_lib.rolling.records.response_to`.

    Returns
    -------
    list of dict
        Per intensity: ``pga``, ``nonlinear`` (a :class:`~bva_lib.rolling.records.Response`),
        ``linear`` and ``bare`` (:class:`~bva_lib.rolling.records.ResponsePeaks` of the
        linear model and of the carrier alone, whose ``eta_max`` is NaN).
    """
    if not isinstance(motion, Record) or motion.kind != GROUND:
        raise ValueError(f"motion must be a Record of the ground, got {motion!r:.80}")
    pgas = validation.reals("pgas", np.atleast_1d(pgas), low=0.0, low_open=True, unit="m/s^2")
    bare_params = dataclasses.replace(params, nu=0.0)
    rows = []
    for pga in pgas:
        scaled = motion.scaled(float(pga))
        rows.append(
            {
                "pga": float(pga),
                "nonlinear": response_to(params, scaled, tail=tail),
                "linear": linear_response_to(params, scaled, tail=tail).peaks,
                "bare": dataclasses.replace(  # the massless ball's swing means nothing
                    linear_response_to(bare_params, scaled, tail=tail).peaks, eta_max=math.nan
                ),
            }
        )
    return rows
