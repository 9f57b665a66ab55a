"""Argument checks shared by every layer: each names the parameter, its value and the rule.

Only the size limits are public (`MAX_FREQUENCIES`, `MAX_TIME_STEPS`); the checks are
the package's own.
"""

from __future__ import annotations

import difflib
import numbers
import re

import numpy as np

from .errors import ModelError, ModelTypeError
from .units import with_units

__all__ = ["MAX_FREQUENCIES", "MAX_TIME_STEPS"]

_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")


def real_number(name: str, value, *, minimum: float | None = None,
                strict: bool = False, unit: str | None = None) -> float:
    """Return ``value`` as a float after checking it is a finite real number.

    ``minimum`` with ``strict`` requires ``value > minimum``, without it
    ``value >= minimum``.  With ``unit`` (SI), a string with units (``"100 Nm"``) is read
    as that quantity (`pt_active_mount.units.with_units`).
    """
    if unit is not None and isinstance(value, str):
        value = with_units(name, value, unit)
    if isinstance(value, bool) or not isinstance(value, (numbers.Real, np.floating, np.integer)):
        raise ModelTypeError(f"{name} = {value!r:.80}: must be a real number, not "
                             f"{type(value).__name__}")
    try:
        value = float(value)
    except OverflowError:                   # an int beyond the floats, e.g. 10**400
        digits = len(str(abs(value)))
        raise ModelError(f"{name} = a {digits}-digit number: must be finite (beyond the "
                         "largest float, 1.8e308)") from None
    if not np.isfinite(value):
        raise ModelError(f"{name} = {value!r}: must be finite")
    if minimum is not None:
        if strict and not value > minimum:
            raise ModelError(f"{name} = {value!r}: must be > {minimum:g}")
        if not strict and not value >= minimum:
            raise ModelError(f"{name} = {value!r}: must be >= {minimum:g}")
    return value


def flag(name: str, value) -> bool:
    """Check that ``value`` is a boolean (``True``/``False``, not 0/1 or a string)."""
    if not isinstance(value, (bool, np.bool_)):
        raise ModelTypeError(f"{name} = {value!r}: must be True or False, not "
                             f"{type(value).__name__}")
    return bool(value)


def real_vector(name: str, value, length: int | None = None) -> tuple[float, ...]:
    """Return ``value`` as a tuple of finite floats (of ``length`` items if given)."""
    if isinstance(value, (str, bytes)) or np.ndim(value) != 1:
        raise ModelTypeError(f"{name} = {value!r}: must be a sequence of numbers")
    array = np.asarray(value)
    if array.dtype.kind in "fiu" and array.size and np.all(np.isfinite(array)):
        items = tuple(array.astype(float).tolist())  # the common case, without a loop
    else:  # the loop names the first bad item
        items = tuple(real_number(f"{name}[{i}]", v) for i, v in enumerate(value))
    if length is not None and len(items) != length:
        raise ModelError(f"{name} = {value!r}: must have {length} items, has {len(items)}")
    if not items:
        raise ModelError(f"{name} = {value!r}: must not be empty")
    return items


def identifier(name: str, value) -> str:
    """Check that ``value`` can be used inside signal names (letters, digits, ``_``)."""
    if not isinstance(value, str):
        raise ModelTypeError(f"{name} = {value!r}: must be a string")
    if not _NAME.match(value):
        raise ModelError(f"{name} = {value!r}: must start with a letter and contain only "
                         "letters, digits and '_' (it becomes part of signal names)")
    return value


def label(name: str, value) -> str:
    """A free-text name (of a system, a loop): a non-empty string of printable characters."""
    if not isinstance(value, str):
        raise ModelTypeError(f"{name} = {value!r:.80}: must be a string")
    if not value or not value.isprintable():
        raise ModelError(f"{name} = {value!r:.80}: must be a non-empty line of printable "
                         "characters (no line breaks or control characters)")
    return value


def _holds_bool(value) -> bool:
    """Whether ``value`` is, or (nested lists, tuples, arrays) holds, a bool."""
    if isinstance(value, (bool, np.bool_)):
        return True
    if isinstance(value, np.ndarray):
        return value.dtype == bool or (value.dtype == object and any(map(_holds_bool,
                                                                         value.flat)))
    if isinstance(value, (list, tuple)):
        return any(_holds_bool(v) for v in value)
    return False


def float_array(name: str, value, rule: str) -> np.ndarray:
    """``value`` as a float array, or `ModelTypeError` naming ``name`` and ``rule`` (the type wanted)."""
    if isinstance(value, (str, bytes)) or _holds_bool(value):
        raise ModelTypeError(f"{name} = {value!r:.200}: {rule} (True/False are not numbers)"
                             if _holds_bool(value) else f"{name} = {value!r}: {rule}")
    try:
        return np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ModelTypeError(f"{name} = {value!r}: {rule}") from None


#: The most frequencies one evaluation takes (8 inputs x 18 outputs at 10^6 frequencies are
#: 2.3 GB of complex amplitudes); more are refused before anything is allocated.
MAX_FREQUENCIES = 1_000_000
#: The most time points one simulation takes.
MAX_TIME_STEPS = 10_000_000


def frequency_grid(f_hz) -> np.ndarray:
    """``f_hz`` as a validated 1-D float array: finite, >= 0 Hz, 1 to `MAX_FREQUENCIES` values."""
    f = np.atleast_1d(float_array("f_hz", f_hz, "must be a number or a 1-D array of numbers (Hz)"))
    if f.ndim != 1 or f.size == 0:
        raise ModelError(f"f_hz: must be a non-empty 1-D array of frequencies, has shape {f.shape}")
    if f.size > MAX_FREQUENCIES:
        raise ModelError(f"f_hz: {f.size:,} frequencies is more than MAX_FREQUENCIES = "
                         f"{MAX_FREQUENCIES:,}; evaluate the band in pieces")
    if not np.all(np.isfinite(f)) or np.any(f < 0.0):
        bad = f[~np.isfinite(f) | (f < 0.0)][0]
        raise ModelError(f"f_hz contains {float(bad)!r}: frequencies must be finite and >= 0 Hz")
    return f


def engine_speeds(rpm) -> np.ndarray:
    """``rpm`` as a validated 1-D float array of engine speeds: finite and > 0 rev/min."""
    speeds = np.atleast_1d(float_array("rpm", rpm, "must be engine speeds, rev/min"))
    if speeds.ndim != 1 or not speeds.size or not np.all(np.isfinite(speeds) & (speeds > 0.0)):
        raise ModelError(f"rpm = {rpm!r:.60}: engine speeds must be finite and > 0 (rev/min)")
    return speeds


def uniform_steps(t: np.ndarray) -> bool:
    """Whether increasing times ``t`` are equally spaced, to what their floats can hold.

    Each time is rounded to its float (an ulp of ``|t|``): the steps of a uniform grid far
    from 0 (a logger's Unix time stamps at 1 kHz) or thousands of seconds long vary by a
    few of those ulps, not by a share of the step.
    """
    steps = np.diff(t)
    return bool(np.ptp(steps) <= max(1e-9 * steps.mean(), 8 * np.spacing(np.abs(t).max())))


def frequency_band(name: str, value) -> tuple[float, float]:
    """``value`` as a band ``(low, high)`` in Hz, ``0 <= low < high`` (unit strings read)."""
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) != 2:
        raise ModelTypeError(f"{name} = {value!r:.60}: must be a pair (low, high) of "
                             "frequencies, Hz")
    low, high = (real_number(f"{name}[0]", value[0], minimum=0.0, unit="Hz"),
                 real_number(f"{name}[1]", value[1], minimum=0.0, unit="Hz"))
    if not low < high:
        raise ModelError(f"{name} = {value!r}: must be (low, high) with low < high")
    return low, high


def frequencies_hz(name: str, value) -> np.ndarray:
    """``value`` (Hz, any shape) as a float array: real, finite and >= 0, or one clear error.

    The engineer's frequencies (``f_hz``) everywhere a quantity is evaluated at
    ``s = j 2 pi f``; a complex value is refused, since it is a Laplace variable ``s``
    given where Hz are asked for (the ``laplace_*`` methods take those).
    """
    if np.iscomplexobj(value):
        raise ModelTypeError(f"{name} = {np.asarray(value).ravel()[:3].tolist()!r:.80}: "
                             "frequencies in Hz are real numbers; for complex s use the "
                             "laplace_* method, or pass abs(s) / (2 pi)")
    f = float_array(name, value, "must be a number or an array of numbers (Hz)")
    if not np.all(np.isfinite(f)) or np.any(f < 0.0):
        bad = f[~np.isfinite(f) | (f < 0.0)].ravel()[0]
        raise ModelError(f"{name} contains {float(bad)!r}: frequencies must be finite and "
                         ">= 0 Hz")
    return f


def name_selection(label: str, given, available, default=None, what: str = "names") -> tuple:
    """``given`` (a name or a sequence of names) checked against ``available``: a tuple.

    ``None`` gives ``default``.  Refused, naming ``label`` and the value: no
    names, a name that is not available (with the closest ones), a name given
    twice (which would count one signal twice), and anything but strings.

    Examples
    --------
    >>> name_selection("targets", "rx", ("x", "rx"))
    ('rx',)
    """
    if given is None:
        given = default
    names = [given] if isinstance(given, str) else given
    if not isinstance(names, (list, tuple)) or not all(isinstance(n, str) for n in names):
        raise ModelTypeError(f"{label} = {given!r:.120}: must be a name or a list of names")
    names = tuple(names)
    if not names:
        raise ModelError(f"{label} = []: give at least one of {list(available)}")
    unknown = [n for n in names if n not in available]
    if unknown:
        close = difflib.get_close_matches(unknown[0], list(available), n=3)
        hint = f" (did you mean {', '.join(map(repr, close))}?)" if close else ""
        raise ModelError(f"{label} = {list(names)}: {unknown[0]!r} is not one of the {what} "
                         f"{list(available)}{hint}")
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise ModelError(f"{label} = {list(names)}: {twice} given twice; each may appear once")
    return names
