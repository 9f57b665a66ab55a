"""Nonlinear static force-deflection curves of mount elements (snubbers, measured curves).

A curve gives the static force ``F(c)`` (N, compression positive) of one element
for its compression ``c`` (m), and its tangent rate ``dF/dc`` (N/m); the load-case
solver (`solve_load_cases`) uses them in place of the linear ``K(0) c``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from scipy.interpolate import PchipInterpolator

from ..errors import ModelError
from ..validation import real_number, real_vector

__all__ = ["StaticCurve", "SnubberCurve", "ForceDeflectionTable"]


class StaticCurve:
    """Base class of static curves: ``force(c)``, ``rate(c)`` and ``in_contact(c)``.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> isinstance(pam.SnubberCurve(280e3), pam.StaticCurve)
    True
    """

    kind: ClassVar[str] = ""

    def force(self, c) -> np.ndarray:  # pragma: no cover - every subclass defines it
        """Static force, N, at the compressions ``c`` (m), vectorised."""
        raise NotImplementedError

    def rate(self, c) -> np.ndarray:  # pragma: no cover - every subclass defines it
        """Tangent rate ``dF/dc``, N/m, vectorised."""
        raise NotImplementedError

    def in_contact(self, c) -> np.ndarray:
        """Whether a snubber (or the end stop of a table) is engaged; none by default."""
        return np.zeros(np.shape(c), dtype=bool)


@dataclass(frozen=True)
class SnubberCurve(StaticCurve):
    """A linear rate with snubbers: ``F = k c`` inside the gaps, plus ``k_s`` beyond each gap.

    ``F(c) = k c + k_s (c - g_c)`` for ``c > g_c`` (compression snubber) and
    ``F(c) = k c + k_s (c + g_r)`` for ``c < -g_r`` (rebound snubber).

    Parameters
    ----------
    linear_rate : float
        The rate ``k`` inside the gaps, N/m (> 0).
    gap_compression, gap_rebound : float
        The free travel before each snubber, m (>= 0; ``inf``: none).
    snubber_rate : float
        The extra rate ``k_s`` of a snubber in contact, N/m (>= 0).

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> curve = pam.SnubberCurve(280e3, gap_compression=2e-3, snubber_rate=2e6)
    >>> float(curve.force(3e-3)), float(curve.rate(3e-3)), bool(curve.in_contact(3e-3))
    (2840.0, 2280000.0, True)
    """

    kind: ClassVar[str] = "snubber"

    linear_rate: float
    gap_compression: float = float("inf")
    gap_rebound: float = float("inf")
    snubber_rate: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "linear_rate", real_number("linear_rate", self.linear_rate,
                                                            minimum=0.0, strict=True))
        for name in ("gap_compression", "gap_rebound"):
            value = getattr(self, name)
            if not (isinstance(value, float) and value == float("inf")):
                value = real_number(name, value, minimum=0.0)
            object.__setattr__(self, name, float(value))
        object.__setattr__(self, "snubber_rate", real_number("snubber_rate", self.snubber_rate,
                                                             minimum=0.0))

    def force(self, c) -> np.ndarray:
        c = np.asarray(c, dtype=float)
        over = np.maximum(c - self.gap_compression, 0.0) + np.minimum(c + self.gap_rebound, 0.0)
        return self.linear_rate * c + self.snubber_rate * over

    def rate(self, c) -> np.ndarray:
        return self.linear_rate + self.snubber_rate * self.in_contact(c)

    def in_contact(self, c) -> np.ndarray:
        c = np.asarray(c, dtype=float)
        return (c > self.gap_compression) | (c < -self.gap_rebound)


@dataclass(frozen=True)
class ForceDeflectionTable(StaticCurve):
    """A measured force-deflection curve, interpolated by monotone cubics (PCHIP).

    Beyond the measured deflections the curve continues with its end slopes
    and counts as in contact (past the end of what was measured).

    Parameters
    ----------
    deflections : sequence of float
        Compressions, m, strictly increasing, at least 2, including 0.
    forces : sequence of float
        Static forces at them, N, increasing (a mount curve is monotone),
        0 at zero deflection.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> curve = pam.ForceDeflectionTable((-0.004, 0.0, 0.004), (-1200.0, 0.0, 1200.0))
    >>> float(curve.force(0.002)), float(curve.rate(0.0))
    (600.0, 300000.0)
    """

    kind: ClassVar[str] = "table"

    deflections: tuple
    forces: tuple

    def __post_init__(self):
        c = real_vector("deflections", self.deflections)
        F = real_vector("forces", self.forces, len(c))
        if len(c) < 2 or np.any(np.diff(c) <= 0):
            raise ModelError(f"deflections = {list(c)!r}: at least 2 values, strictly "
                             "increasing")
        if 0.0 not in c:
            raise ModelError(f"deflections = {list(c)!r}: must include 0 (the free length)")
        if F[c.index(0.0)] != 0.0:
            raise ModelError(f"forces = {list(F)!r}: must be 0 at zero deflection")
        if np.any(np.diff(F) <= 0):
            raise ModelError(f"forces = {list(F)!r}: must increase with the deflection (a "
                             "mount curve is monotone)")
        object.__setattr__(self, "deflections", c)
        object.__setattr__(self, "forces", F)
        curve = PchipInterpolator(c, F, extrapolate=False)
        object.__setattr__(self, "_curve", (curve, curve.derivative()))

    def _parts(self, c):
        c = np.asarray(c, dtype=float)
        low, high = self.deflections[0], self.deflections[-1]
        return c, np.clip(c, low, high), low, high

    def force(self, c) -> np.ndarray:
        curve, slope = self._curve
        c, inside, low, high = self._parts(c)
        return curve(inside) + slope(inside) * (c - inside)

    def rate(self, c) -> np.ndarray:
        _, slope = self._curve
        _, inside, _, _ = self._parts(c)
        return slope(inside)

    def in_contact(self, c) -> np.ndarray:
        c, _, low, high = self._parts(c)
        return (c < low) | (c > high)
