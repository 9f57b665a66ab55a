"""Signals and round-off: choosing named signals, their SI units, phases in degrees, and the
policy that shows a value at round-off level as zero, not as physics."""

from __future__ import annotations

import numpy as np

from ..errors import ModelError

__all__ = ["select_signals", "ROUNDOFF", "without_roundoff", "signal_unit", "roundoff_scale",
           "phase_in_degrees"]


def select_signals(kind: str, requested, available) -> list:
    if requested is None:
        return list(available)
    if isinstance(requested, str):
        requested = [requested]
    requested = list(requested)
    unknown = [name for name in requested if name not in available]
    if unknown:
        raise ModelError(f"{kind} {unknown}: unknown; this system has {kind} {list(available)}")
    if not requested:
        raise ModelError(f"{kind} = []: choose at least one")
    return requested


#: A response below this fraction of the largest response of the same unit is round-off
#: (the arithmetic, not the physics): reports and figures show it as zero.
ROUNDOFF = 1e-12


def without_roundoff(values, scale) -> np.ndarray:
    """``values`` with the entries below ``ROUNDOFF * scale`` set to exactly 0.

    Parameters
    ----------
    values : array_like
        Complex or real responses.
    scale : float
        The largest response of the same kind (same unit).

    Examples
    --------
    >>> from pt_active_mount.core.signals import without_roundoff
    >>> without_roundoff([1e-3, 2e-19], 1e-3).tolist()
    [0.001, 0.0]
    """
    values = np.asarray(values)
    return np.where(np.abs(values) > ROUNDOFF * scale, values, 0.0)


def signal_unit(name: str) -> str:
    """The SI unit of a signal: ``m`` for translations and points, ``rad``, ``N``, ``N m``.

    Parameters
    ----------
    name : str
        An input or output name (``"rx"``, ``"F_m1_z"``, ``"base_Mx"``, ``"xa_m1"``, ``"T"``).

    Examples
    --------
    >>> from pt_active_mount.core.signals import signal_unit
    >>> signal_unit("rx"), signal_unit("F_m1_z"), signal_unit("base_My"), signal_unit("T")
    ('rad', 'N', 'N m', 'N m')
    """
    if name in ("rx", "ry", "rz"):
        return "rad"
    if name.startswith(("F_", "base_F")) or name in ("Fx", "Fy", "Fz"):
        return "N"
    if name.startswith("base_M") or name in ("T", "Mx", "My", "Mz"):
        return "N m"
    return "m"


def roundoff_scale(outputs, amplitudes, output: str) -> float:
    """The magnitude that round-off of ``output`` is measured against (see `without_roundoff`).

    The largest magnitude, over all ``outputs``, of the signals of the same
    kind: motions (m, and rad on a 1 m arm) or loads (N, and N m on a 1 m arm).
    A unit alone is not enough: in a symmetric layout every translation can be
    round-off (1e-17 m) next to a roll of 0.1 rad.

    Parameters
    ----------
    outputs : sequence of str
        Signal names, one per row of ``amplitudes``.
    amplitudes : array_like, shape (len(outputs), ...)
    output : str
        The signal whose scale is wanted.

    Examples
    --------
    >>> import numpy as np
    >>> from pt_active_mount.core.signals import roundoff_scale
    >>> float(roundoff_scale(["y", "rx", "F_m1_z"], np.array([[2e-17], [0.09], [9e3]]), "y"))
    0.09
    """
    motion = ("m", "rad")
    kind = motion if signal_unit(output) in motion else ("N", "N m")
    magnitudes = np.abs(np.asarray(amplitudes))
    return float(max((magnitudes[i].max(initial=0.0) for i, name in enumerate(outputs)
                      if signal_unit(name) in kind), default=0.0))


def phase_in_degrees(values) -> np.ndarray:
    """The phase of complex amplitudes in degrees, in [0, 360): the package's one phase range.

    Phases are relative to the torque (``arg(Y / T)``); 180 means in anti-phase.

    Parameters
    ----------
    values : complex or array_like

    Examples
    --------
    >>> from pt_active_mount.core.signals import phase_in_degrees
    >>> phase_in_degrees([1.0, -1.0, -1j]).tolist()
    [0.0, 180.0, 270.0]
    """
    return np.mod(np.degrees(np.angle(values)), 360.0)
