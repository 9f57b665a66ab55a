"""What an analysis of a system uses when the user does not say: taken from the system.

The paper's 1-50 Hz and 100 N m suit the paper's example, not a four-cylinder's
firing order up to 200 Hz.  So the band runs to 1.3 times the highest mode (the
resonances and their flanks) and, when the system names its `Engine`, to the
firing order at the highest speed; the harmonic torque is the engine's
firing-order torque, the static torque its mean torque through the gear ratio.
Every value says where it came from.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from ..model.system import require_system
from ..validation import frequency_grid, real_number
from .modes import complex_modes

__all__ = ["analysis_settings", "AnalysisSettings", "DEFAULT_STROKE"]

#: The stroke limit an actuator design takes unless told, m: an active mount's
#: electromagnetic actuator moves about +-1 mm.
DEFAULT_STROKE = 1e-3
#: The harmonic torque amplitude without an engine named, N m (the paper's example).
_DEFAULT_TORQUE = 100.0
#: The band's step, Hz, and the most points it takes.
_STEP_HZ, _MAX_POINTS = 0.1, 4001
#: The band reaches this factor above the highest mode (its resonance's flank).
_ABOVE_TOP_MODE = 1.3


def _nice_ceiling(value: float) -> float:
    """Up to a round number: tens of Hz below 100 Hz, fifties above."""
    step = 10.0 if value <= 100.0 else 50.0
    return step * math.ceil(value / step - 1e-9)


@dataclass(frozen=True)
class AnalysisSettings:
    """The band, torques and stroke an analysis uses, and where each came from.

    Attributes
    ----------
    system_name : str
    f_hz : ndarray
        The frequency grid, Hz.
    torque : float
        Harmonic torque amplitude, N m.
    stroke_limit : float or None
        Actuator stroke limit, m (``None``: none).
    static_torque : float
        Mean crank torque of the statics, N m.
    gear_ratio : float or None
        The gear ratio the statics carry it through.
    sources : dict
        ``"band"``, ``"torque"``, ``"stroke"``, ``"statics"`` -> ``(value, why)``:
        the setting in words and where it came from.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> settings = pam.analysis_settings(pam.example("transverse-rod"))
    >>> settings.f_hz[[0, -1]].tolist(), settings.torque
    ([1.0, 200.0], 60.0)
    """

    system_name: str
    f_hz: np.ndarray
    torque: float
    stroke_limit: float | None
    static_torque: float
    gear_ratio: float | None
    sources: dict

    def __str__(self) -> str:
        return self.table()

    def table(self) -> str:
        """Each setting in a line: what it is and where it came from."""
        return "\n".join(f"{key}: {value} ({why})" for key, (value, why) in self.sources.items())

    def as_dict(self) -> dict:
        """The settings as JSON-ready numbers (Hz, N m, m)."""
        return {"system": self.system_name, "f_min_hz": float(self.f_hz[0]),
                "f_max_hz": float(self.f_hz[-1]), "points": int(self.f_hz.size),
                "torque": self.torque, "stroke_limit": self.stroke_limit,
                "static_torque": self.static_torque, "gear_ratio": self.gear_ratio,
                "sources": {key: {"value": value, "why": why}
                            for key, (value, why) in self.sources.items()}}


def _band(system) -> tuple:
    """(low, high, why) of the default band."""
    engine = system.engine
    try:
        frequencies = complex_modes(system).frequencies_hz
    except ModelError:            # measured tables: no modes to place the band by
        frequencies = np.array([])
    top = float(frequencies.max()) if frequencies.size else None
    reasons = []
    high = 50.0
    if top is not None:
        high = _nice_ceiling(_ABOVE_TOP_MODE * top)
        reasons.append(f"{_ABOVE_TOP_MODE:g} x the highest mode ({top:.1f} Hz)")
    if engine is not None:
        order_top = engine.band_hz[1]
        reasons.append(f"the firing order (order {engine.firing_order:g}) at "
                       f"{engine.rpm[1]:g} rpm ({order_top:.1f} Hz)")
        high = max(high, _nice_ceiling(order_top)) if top is not None else \
            _nice_ceiling(order_top)
    low = 1.0
    if frequencies.size and frequencies.min() < 2.0:
        low = max(0.1, round(0.5 * float(frequencies.min()), 1))
    if not reasons:
        return low, high, "the paper's band, with no modes and no engine to place it by"
    return low, high, "up to " + " and ".join(reasons) + ", rounded up"


def analysis_settings(system, f_hz=None, torque: float | None = None,
                      stroke_limit: float | None = DEFAULT_STROKE) -> AnalysisSettings:
    """The band, torque and stroke of an analysis: the ones given, else the system's.

    Parameters
    ----------
    system : MountingSystem
        The mounting system.
    f_hz : array_like, optional
        The frequencies (default: from 1 Hz to 1.3 times the highest mode and,
        when the system names its `Engine`, to its firing order at the highest
        speed, rounded up, in 0.1 Hz steps).
    torque : float, optional
        Harmonic torque amplitude, N m (default: the engine's firing-order
        torque, or 100 N m without an engine).
    stroke_limit : float or None
        Actuator stroke limit, m (default 1 mm; ``None`` for none).

    Returns
    -------
    AnalysisSettings

    See Also
    --------
    write_report, Engine

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> settings = pam.analysis_settings(pam.example("park-singh-active"))
    >>> settings.sources["band"]
    ('1-50 Hz in 491 points', 'up to 1.3 x the highest mode (38.3 Hz), rounded up')
    """
    require_system(system)
    engine = system.engine
    if f_hz is None:
        low, high, why = _band(system)
        points = min(_MAX_POINTS, int(round((high - low) / _STEP_HZ)) + 1)
        f = np.linspace(low, high, points)
    else:
        f = frequency_grid(f_hz)
        why = "given"
    band = (f"{f[0]:g}-{f[-1]:g} Hz in {f.size} points", why)
    if torque is None:
        torque = _DEFAULT_TORQUE if engine is None else engine.torque
        why = "the engine's firing-order torque" if engine is not None else \
            "the paper's example, with no engine named"
    else:
        torque = real_number("torque", torque)
        why = "given"
    sources = {"band": band, "torque": (f"{torque:g} N m", why)}
    if stroke_limit is None:
        sources["stroke"] = ("no stroke limit", "given")
    else:
        stroke_limit = real_number("stroke_limit", stroke_limit, minimum=0.0, strict=True)
        sources["stroke"] = (f"{1e3 * stroke_limit:g} mm", "the default, an active mount's "
                             "actuator stroke" if stroke_limit == DEFAULT_STROKE else "given")
    static, gear = (0.0, None) if engine is None else (engine.mean_torque, engine.gear_ratio)
    if engine is None:
        sources["statics"] = ("gravity alone", "no engine named, so no mean torque")
    else:
        through = "" if gear is None else f" x gear ratio {gear:g} = " \
            f"{engine.carried_torque:g} N m carried"
        sources["statics"] = (f"gravity and {static:g} N m mean torque{through}",
                              "the engine's mean torque")
    return AnalysisSettings(system.name, f, float(torque), stroke_limit, float(static), gear,
                            sources)
