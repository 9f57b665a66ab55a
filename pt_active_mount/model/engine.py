"""The engine a system carries: cylinders, strokes, speed range and torques.

A system that names its engine lets the analyses choose their defaults from it:
the report's band reaches the firing order at the top speed, its harmonic torque
is the engine's firing-order torque, and the statics carry its mean torque
through the gear ratio.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ModelError, ModelTypeError
from ..units import with_units
from ..validation import real_number

__all__ = ["Engine", "engine_order"]

def engine_order(cylinders: int, strokes: int = 4) -> float:
    """The firing (dominant torque) order of an evenly firing engine.

    ``cylinders * 2 / strokes``: 2 for a four-cylinder four-stroke, 3 for a
    six-cylinder four-stroke, ``cylinders`` for a two-stroke.

    Parameters
    ----------
    cylinders : int
        Number of cylinders (>= 1).
    strokes : {2, 4}
        Two- or four-stroke.

    Returns
    -------
    float
        The order (multiples of the crank speed).

    See Also
    --------
    Engine, firing_orders

    Examples
    --------
    >>> from pt_active_mount import engine_order
    >>> engine_order(4), engine_order(6), engine_order(3, strokes=2)
    (2.0, 3.0, 3.0)
    """
    if isinstance(cylinders, bool) or not isinstance(cylinders, (int, np.integer)) \
            or cylinders < 1:
        raise ModelError(f"cylinders = {cylinders!r}: must be a whole number >= 1")
    if strokes not in (2, 4):
        raise ModelError(f"strokes = {strokes!r}: must be 2 or 4")
    return cylinders * 2.0 / strokes


@dataclass(frozen=True)
class Engine:
    """An evenly firing engine: what excites the powertrain and over which speeds.

    Parameters
    ----------
    cylinders : int
        Number of cylinders (>= 1).
    strokes : {2, 4}
        Two- or four-stroke.
    rpm : pair of float
        Idle and highest crank speed, rpm (idle > 0, highest > idle).
    torque : float
        Amplitude of the firing-order torque pulsation about the crank axis,
        N m (> 0): the harmonic torque of the frequency-domain analyses.
    mean_torque : float
        Mean crank torque the statics carry (full load), N m; 0 for the
        powertrain at rest.
    gear_ratio : float, optional
        Overall ratio of the gear the statics take (> 0): the powertrain then
        carries ``gear_ratio * mean_torque`` (the gearbox reaction); ``None``
        for the crank torque alone.

    Examples
    --------
    >>> from pt_active_mount import Engine
    >>> engine = Engine(cylinders=4, rpm=(800.0, 6000.0), torque=120.0)
    >>> engine.firing_order, engine.band_hz
    (2.0, (26.666666666666668, 200.0))
    """

    cylinders: int = 4
    strokes: int = 4
    rpm: tuple = (800.0, 6000.0)
    torque: float = 100.0
    mean_torque: float = 0.0
    gear_ratio: float | None = None

    def __post_init__(self):
        engine_order(self.cylinders, self.strokes)   # checks both
        object.__setattr__(self, "cylinders", int(self.cylinders))
        for key, unit in (("rpm", "rpm"), ("torque", "N*m"), ("mean_torque", "N*m")):
            value = getattr(self, key)
            if key != "rpm" or not isinstance(value, str):
                object.__setattr__(self, key, with_units(f"engine {key}", value, unit))
        if isinstance(self.rpm, (str, bytes)) or np.ndim(self.rpm) != 1 or len(self.rpm) != 2:
            raise ModelTypeError(f"engine rpm = {self.rpm!r:.80}: must be a pair (idle, "
                                 "highest) in rpm")
        idle = real_number("engine rpm[0] (idle)", self.rpm[0], minimum=0.0, strict=True)
        top = real_number("engine rpm[1] (highest)", self.rpm[1], minimum=idle, strict=True)
        object.__setattr__(self, "rpm", (idle, top))
        object.__setattr__(self, "torque", real_number("engine torque", self.torque,
                                                       minimum=0.0, strict=True))
        object.__setattr__(self, "mean_torque", real_number("engine mean_torque",
                                                            self.mean_torque))
        if self.gear_ratio is not None:
            object.__setattr__(self, "gear_ratio", real_number(
                "engine gear_ratio", self.gear_ratio, minimum=0.0, strict=True))

    @property
    def firing_order(self) -> float:
        """The firing order, ``2 cylinders / strokes`` (`engine_order`)."""
        return engine_order(self.cylinders, self.strokes)

    @property
    def band_hz(self) -> tuple:
        """The firing order's frequency at idle and at the highest speed, Hz."""
        return tuple(self.firing_order * n / 60.0 for n in self.rpm)

    @property
    def carried_torque(self) -> float:
        """The mean torque the mounts carry, N m: ``gear_ratio * mean_torque`` (or the
        crank torque without a gear ratio)."""
        return self.mean_torque * (1.0 if self.gear_ratio is None else self.gear_ratio)

    def describe(self) -> str:
        """One line: cylinders, strokes, speed range, torques."""
        gear = "" if self.gear_ratio is None else f", gear ratio {self.gear_ratio:g}"
        return (f"{self.cylinders}-cylinder {self.strokes}-stroke, {self.rpm[0]:g}-"
                f"{self.rpm[1]:g} rpm (firing order {self.firing_order:g}: "
                f"{self.band_hz[0]:.4g}-{self.band_hz[1]:.4g} Hz), firing-order torque "
                f"{self.torque:g} N m, mean torque {self.mean_torque:g} N m{gear}")
