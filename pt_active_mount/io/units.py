"""Unit handling at the edges (system files, command line), with pint.

Inside the package every number is SI.  A system file may give a quantity as a
plain number, taken as already in the SI unit of that key, or as a string with
units such as ``"280 N/mm"`` or ``"318 mm"``; the string is parsed by pint and
converted to SI.  Angles are the one exception: their unit is the degree.
"""

from __future__ import annotations

import functools
import math
import numbers

from ..errors import SystemFileError

__all__ = ["to_si"]


@functools.lru_cache(maxsize=1)
def _registry():
    import pint
    return pint.UnitRegistry()


#: Pieces of pint's names of angle units (pint treats angles as dimensionless).
_ANGLES = ("radian", "degree", "turn", "revolution", "arcminute", "arcsecond", "grad")


def _frequency_target(quantity, unit: str) -> str:
    """The unit to convert to: an angular rate (rpm, rad/s, deg/s) reaches Hz as turns per second.

    pint drops the radian, so ``"60 rpm"`` would otherwise become 2 pi Hz; a
    frequency in Hz is the number of turns (cycles) per second.
    """
    if unit == "Hz" and any(piece in name for name, _ in quantity.unit_items()
                            for piece in _ANGLES):
        return "turn / second"
    return unit


def to_si(key: str, value, unit: str) -> float:
    """Convert ``value`` (a number in ``unit`` or a string with units) to a float in ``unit``.

    Parameters
    ----------
    key : str
        Where the value comes from, for error messages (e.g. ``"mount m1: z.k"``).
    value : float, int or str
        A plain number (already in ``unit``) or a string like ``"280 N/mm"``.
    unit : str
        The unit the result is expressed in (SI, or ``"deg"`` for angles).

    Raises
    ------
    SystemFileError
        For anything that is not a finite number or a quantity with the
        dimension of ``unit``.

    Examples
    --------
    >>> from pt_active_mount.io.units import to_si
    >>> to_si("k", "280 N/mm", "N/m")
    280000.0
    >>> to_si("location", 0.318, "m")
    0.318
    >>> to_si("frequency", "600 rpm", "Hz"), to_si("frequency", "62.83185307179586 rad/s", "Hz")
    (10.0, 10.0)
    """
    if isinstance(value, bool):
        raise SystemFileError(f"{key} = {value!r}: must be a number or a string with units "
                              f"of {unit}, not a boolean")
    if isinstance(value, numbers.Real):
        result = float(value)
    elif isinstance(value, str):
        import pint
        registry = _registry()
        try:
            quantity = registry.Quantity(value)
        except (pint.errors.PintError, ValueError, TypeError, AttributeError, SyntaxError) as error:
            raise SystemFileError(f"{key} = {value!r}: cannot be read as a quantity ({error})") \
                from None
        if not isinstance(quantity, registry.Quantity) or quantity.unitless:
            raise SystemFileError(f"{key} = {value!r}: has no unit; give a plain number in "
                                  f"{unit} or a string with units of {unit}")
        try:
            result = float(quantity.to(_frequency_target(quantity, unit)).magnitude)
        except pint.errors.DimensionalityError:
            raise SystemFileError(f"{key} = {value!r}: has dimension {quantity.dimensionality}, "
                                  f"expected that of {unit}") from None
    else:
        raise SystemFileError(f"{key} = {value!r}: must be a number or a string with units of "
                              f"{unit}, not {type(value).__name__}")
    if not math.isfinite(result):
        raise SystemFileError(f"{key} = {value!r}: must be finite")
    return result
