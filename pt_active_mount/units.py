"""Unit handling at the edges (system files, measurement files, command line), with pint.

Inside the package every number is SI.  A system file may give a quantity as a
plain number, taken as already in the SI unit of that key, or as a string with
units such as ``"280 N/mm"`` or ``"318 mm"``, converted to SI.  Angles are the
one exception: their unit is the degree.

A quantity string is **a number and a unit**, nothing else: the number is read
by a regular expression, and the unit must be names (``N``, ``mm``, ``rpm``,
``deg``...) joined by ``*``, ``/``, ``·`` or spaces, with parentheses and
single-digit integer powers (``^2``, ``**-1``).  Only then does pint see the
unit, so no arithmetic in a file or on the command line is ever evaluated (no
``"1/0 N"``, no ``"m**99999999"``).
"""

from __future__ import annotations

import functools
import math
import numbers
import re

from .errors import ModelError, SystemFileError

__all__ = ["to_si", "unit_factor", "with_units"]

_NUMBER = re.compile(r"^\s*(?P<number>[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?)"
                     r"\s*(?P<unit>.*?)\s*$")
_UNIT = re.compile(r"(?:[A-Za-z_\u00b5\u03bc\u00b0\u2126%]+|\s+|[*/\u00b7()]|^1(?=\s*/)"
                   r"|(?:\^|\*\*)\s*[+-]?[0-9](?![0-9.]))+")
#: The longest unit string read (longer ones are refused before parsing).
MAX_UNIT_LENGTH = 64

#: How NVH engineers write some units, and what they mean: ``Nm`` is a newton metre (pint would
#: read a "nano-metre" of no dimension it knows), ``N.m`` the same with a dot, ``mNm``,
#: ``kNm``, ``MNm`` and ``Nmm`` their prefixed forms, ``U/min`` (the German Umdrehungen pro
#: Minute) and ``1/min`` are rpm; superscript powers (``m/s²``) are ``^2``.
_ALIASES = ((re.compile(r"(?<![A-Za-z])([mkM]?)N\.?m(m?)(?![A-Za-z])"), r"\1N*\2m"),
            (re.compile("\u00b2"), "^2"), (re.compile("\u00b3"), "^3"),
            (re.compile("\u207b\u00b9"), "^-1"), (re.compile("\u207b\u00b2"), "^-2"),
            (re.compile(r"(?<![A-Za-z])U\s*/\s*min(?![A-Za-z])"), "rpm"),
            (re.compile(r"^\s*1\s*/\s*min\s*$"), "rpm"))


def _plain(unit: str) -> str:
    """``unit`` with the field's spellings (`_ALIASES`) in the names pint knows."""
    for pattern, name in _ALIASES:
        unit = pattern.sub(name, unit)
    return unit


@functools.lru_cache(maxsize=1)
def _registry():
    import pint
    return pint.UnitRegistry()


#: Pieces of pint's names of angle units (pint treats angles as dimensionless).
_ANGLES = ("radian", "degree", "turn", "revolution", "arcminute", "arcsecond", "grad")


def _angular(quantity) -> bool:
    """Whether a pint quantity's units hold an angle (rad, deg, turn, revolution, ...)."""
    return any(piece in name for name, _ in quantity.unit_items() for piece in _ANGLES)


@functools.lru_cache(maxsize=256)
def _factor(unit: str, target: str) -> float:
    """SI factor of a checked unit string; raises ValueError with the reason."""
    import pint
    registry = _registry()
    try:
        parsed = registry.parse_units(unit)
    except (pint.errors.PintError, ValueError, TypeError, AttributeError, SyntaxError,
            KeyError) as error:
        raise ValueError(f"unknown unit ({error})") from None
    quantity = registry.Quantity(1.0, parsed)
    if quantity.unitless and not _angular(quantity):
        raise ValueError("has no unit")
    target_units = registry.parse_units(target)
    target_quantity = registry.Quantity(1.0, target_units)
    frequency = registry.hertz.dimensionality
    # a frequency (Hz, kHz, 1/s) counts cycles: 1 Hz is one turn (2 pi rad) per second, both
    # ways (pint, which drops the radian, would take 1 Hz for 1 rad/s)
    if _angular(target_quantity) and not _angular(quantity) and \
            quantity.dimensionality == frequency:
        quantity = quantity * registry.turn
    elif _angular(quantity) and not _angular(target_quantity) and \
            target_quantity.dimensionality == frequency:
        target_units = target_units * registry.turn
    try:
        return float(quantity.to(target_units).magnitude)
    except pint.errors.DimensionalityError:
        raise ValueError(f"has dimension {quantity.dimensionality}, expected that of "
                         f"{target} (write it as e.g. '2.5 {target}')") from None


def _checked_factor(unit: str, target: str) -> float:
    """`_factor` of a unit string in the accepted form; ValueError with the reason otherwise."""
    unit = _plain(unit)
    if len(unit) > MAX_UNIT_LENGTH or not _UNIT.fullmatch(unit) or unit.lstrip()[:1] in "*/^·)":
        raise ValueError("the unit must be names joined by '*', '/' or spaces, with "
                         "single-digit integer powers (e.g. 'N/mm', 'N*s/m', 'kg*m^2'); "
                         "arithmetic is not evaluated")
    return _factor(" ".join(unit.split()), target)


def unit_factor(key: str, unit: str, target: str) -> float:
    """The factor that converts numbers in ``unit`` to ``target`` (one pint call per unit).

    Parameters
    ----------
    key : str
        Where the unit comes from, for error messages (e.g. a column name).
    unit : str
        A unit string (see the module docstring for what is accepted).
    target : str
        The unit of the result (SI, or ``"deg"`` for angles).

    Raises
    ------
    SystemFileError
        For a unit that is not in the accepted form, unknown, or of another dimension.

    Examples
    --------
    >>> from pt_active_mount.units import unit_factor
    >>> unit_factor("k", "N/mm", "N/m"), unit_factor("frequency", "rpm", "Hz")
    (1000.0, 0.016666666666666666)
    """
    if not isinstance(unit, str) or not unit.strip():
        raise SystemFileError(f"{key}: unit {unit!r}: give a unit of {target}")
    try:
        return _checked_factor(unit, target)
    except ValueError as error:
        raise SystemFileError(f"{key}: unit {unit[:MAX_UNIT_LENGTH]!r}: {error}") from None


def to_si(key: str, value, unit: str) -> float:
    """Convert ``value`` (a number in ``unit`` or a string with units) to a float in ``unit``.

    Parameters
    ----------
    key : str
        Where the value comes from, for error messages (e.g. ``"mount m1: z.k"``).
    value : float, int or str
        A plain number (already in ``unit``) or a string: a number and a unit,
        like ``"280 N/mm"`` (see the module docstring).
    unit : str
        The unit the result is expressed in (SI, or ``"deg"`` for angles).

    Returns
    -------
    float
        The value in ``unit``.

    Raises
    ------
    SystemFileError
        For anything that is not a finite number or a quantity with the
        dimension of ``unit``.

    See Also
    --------
    RigidBody : a constructor that reads unit strings
    read_system : files read with units

    Examples
    --------
    >>> from pt_active_mount.units import to_si
    >>> to_si("k", "280 N/mm", "N/m")
    280000.0
    >>> to_si("location", 0.318, "m")
    0.318
    >>> to_si("frequency", "600 rpm", "Hz"), to_si("frequency", "62.83185307179586 rad/s", "Hz")
    (10.0, 10.0)
    >>> to_si("torque", "100 Nm", "N*m"), to_si("torque", "0.1 kN.m", "N*m")
    (100.0, 100.0)
    >>> to_si("speed", "3000 U/min", "Hz")
    50.0
    """
    if isinstance(value, bool):
        raise SystemFileError(f"{key} = {value!r}: must be a number or a string with units "
                              f"of {unit}, not a boolean")
    if isinstance(value, numbers.Real):
        result = float(value)
    elif isinstance(value, str):
        match = _NUMBER.match(value[:MAX_UNIT_LENGTH + 40])
        if match is None or len(value) > MAX_UNIT_LENGTH + 40:
            raise SystemFileError(f"{key} = {value[:80]!r}: must be a number followed by a unit "
                                  f"of {unit}, e.g. '2.5 {unit}'")
        if not match["unit"]:
            raise SystemFileError(f"{key} = {value!r}: has no unit; give a plain number in "
                                  f"{unit} or a string with units of {unit}")
        try:
            factor = _checked_factor(match["unit"], unit)
        except ValueError as error:
            raise SystemFileError(f"{key} = {value!r}: {error}") from None
        result = float(match["number"]) * factor
    else:
        raise SystemFileError(f"{key} = {value!r}: must be a number or a string with units of "
                              f"{unit}, not {type(value).__name__}")
    if not math.isfinite(result):
        raise SystemFileError(f"{key} = {value!r}: must be finite")
    return result


def with_units(where: str, value, unit: str):
    """``value`` with every string in it read as a quantity in ``unit`` (SI); the rest as given.

    What a constructor does with its arguments: ``Rubber("280 N/mm", "30 N*s/m")``
    is ``Rubber(280e3, 30.0)``; a sequence is read item by item (``("318 mm",
    "-198 mm", 0.0)``).  Plain numbers are taken as SI already, as in files.

    Parameters
    ----------
    where : str
        The parameter, for messages (``"Rubber k"``).
    value : object
        A number, a string with units, or a (nested) sequence of them.
    unit : str
        The SI unit the parameter is in (``"rpm"``: a speed, read through Hz).

    Returns
    -------
    object
        ``value`` with its strings converted to floats.

    Raises
    ------
    ModelError
        For a string that is not a number and a unit of that dimension.

    See Also
    --------
    to_si

    Examples
    --------
    >>> from pt_active_mount.units import with_units
    >>> with_units("location", ("318 mm", "-198 mm", 0.0), "m")
    (0.318, -0.198, 0.0)
    """
    if isinstance(value, str):
        try:
            if unit == "rpm":                    # a speed: turns per second, then per minute
                return 60.0 * to_si(where, value, "Hz")
            return to_si(where, value, unit)
        except SystemFileError as error:
            raise ModelError(str(error)) from None
    if isinstance(value, (list, tuple)) and any(isinstance(v, (str, list, tuple)) for v in value):
        converted = [with_units(f"{where}[{i}]", v, unit) for i, v in enumerate(value)]
        return tuple(converted) if isinstance(value, tuple) else converted
    return value
