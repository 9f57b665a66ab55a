"""Small argument checks shared by the model classes (not public)."""

from __future__ import annotations

import numbers
import re

import numpy as np

from .errors import ModelError, ModelTypeError

_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")


def real_number(name: str, value, *, minimum: float | None = None,
                strict: bool = False) -> float:
    """Return ``value`` as a float after checking it is a finite real number.

    ``minimum`` with ``strict`` requires ``value > minimum``, without it
    ``value >= minimum``.
    """
    if isinstance(value, bool) or not isinstance(value, (numbers.Real, np.floating, np.integer)):
        raise ModelTypeError(f"{name} = {value!r}: must be a real number, not {type(value).__name__}")
    value = float(value)
    if not np.isfinite(value):
        raise ModelError(f"{name} = {value!r}: must be finite")
    if minimum is not None:
        if strict and not value > minimum:
            raise ModelError(f"{name} = {value!r}: must be > {minimum:g}")
        if not strict and not value >= minimum:
            raise ModelError(f"{name} = {value!r}: must be >= {minimum:g}")
    return value


def real_vector(name: str, value, length: int | None = None) -> tuple[float, ...]:
    """Return ``value`` as a tuple of finite floats (of ``length`` items if given)."""
    if isinstance(value, (str, bytes)) or np.ndim(value) != 1:
        raise ModelTypeError(f"{name} = {value!r}: must be a sequence of numbers")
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
