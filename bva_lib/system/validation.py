"""Checks of user input, with one set of type rules for the whole library.

A real number is an ``int`` or ``float`` (NumPy scalars included) that is not a
``bool``; it must be finite. A count is an integer that is not a ``bool``. Every
error is a :class:`ValueError` whose message names the parameter, the value and
the allowed range, so that the command line, the widgets and the notebooks can
show it as it is.
"""

import math
import numbers

import numpy as np

__all__ = ["real", "count", "choice", "frequencies", "state"]


def _is_real(value):
    return isinstance(value, numbers.Real) and not isinstance(value, bool | np.bool_)


def _range_text(low, high, low_open, high_open, unit):
    unit = f" {unit}" if unit else ""
    parts = []
    if low is not None:
        parts.append(f"{'>' if low_open else '>='} {low:g}{unit}")
    if high is not None:
        parts.append(f"{'<' if high_open else '<='} {high:g}{unit}")
    return " and ".join(parts) if parts else "finite"


def real(name, value, *, low=None, high=None, low_open=False, high_open=False, unit=""):
    """``value`` as a finite float inside the given bounds.

    Parameters
    ----------
    name : str
        The parameter's name, used in the message.
    value : object
        What the user gave.
    low, high : float, optional
        Bounds; ``None`` means unbounded on that side.
    low_open, high_open : bool
        Exclude the bound itself (``> low`` instead of ``>= low``).
    unit : str
        Unit shown in the message.

    Returns
    -------
    float

    Raises
    ------
    ValueError
        ``"<name> must be a real number <range>, got <value>"`` or
        ``"<name> = <value> is out of range: need <name> <range>"``.
    """
    allowed = _range_text(low, high, low_open, high_open, unit)
    if not _is_real(value):
        raise ValueError(f"{name} must be a real number ({name} {allowed}), got {value!r}")
    value = float(value)
    bad = not math.isfinite(value)
    if low is not None:
        bad = bad or value < low or (low_open and value == low)
    if high is not None:
        bad = bad or value > high or (high_open and value == high)
    if bad:
        raise ValueError(f"{name} = {value!r} is out of range: need {name} {allowed}")
    return value


def count(name, value, minimum=0, maximum=None):
    """``value`` as an ``int`` with ``minimum <= value (<= maximum)``.

    Raises
    ------
    ValueError
        Naming the parameter and the allowed range.
    """
    allowed = f">= {minimum}" + (f" and <= {maximum}" if maximum is not None else "")
    if not isinstance(value, numbers.Integral) or isinstance(value, bool | np.bool_):
        raise ValueError(f"{name} must be an integer {allowed}, got {value!r}")
    if value < minimum or (maximum is not None and value > maximum):
        raise ValueError(f"{name} = {value!r} is out of range: need {name} {allowed}")
    return int(value)


def choice(name, value, allowed):
    """``value`` if it is one of ``allowed``, else a ValueError listing them."""
    if value not in allowed:
        raise ValueError(f"{name} must be one of {', '.join(map(str, allowed))}; got {value!r}")
    return value


def frequencies(name, values, *, allow_zero=False):
    """A non-empty 1-D float array of finite frequencies (> 0, or >= 0), rad/s."""
    array = np.atleast_1d(np.asarray(values, dtype=float))
    bad = array.size == 0 or array.ndim != 1 or not np.all(np.isfinite(array))
    bad = bad or np.any(array < 0) or (not allow_zero and np.any(array == 0))
    if bad:
        need = ">= 0" if allow_zero else "> 0"
        raise ValueError(
            f"{name} must be a non-empty 1-D array of finite frequencies {need} rad/s, "
            f"got {values!r}"
        )
    return array


def state(name, value, size, labels):
    """A finite float state vector of ``size`` entries, named by ``labels`` in the message."""
    array = np.asarray(value, dtype=float)
    if array.shape != (size,):
        raise ValueError(f"{name} must have {size} entries ({labels}), got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite, got {array.tolist()}")
    return array
