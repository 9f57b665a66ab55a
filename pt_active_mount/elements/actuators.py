"""Actuators that drive an active mount's actuator port: electrodynamic (voice-coil) models.

A `VoiceCoilActuator` is a moving mass ``m`` on a suspension ``k, c`` pushed by
``Bl i``: ``m x'' + c x' + k x = Bl i``, its stroke ``x`` being the mount's
actuator displacement ``x_A``.  Driven by current, ``x / i = Bl / (m s^2 + c s
+ k)``; driven by voltage, the coil adds ``L i' + R i + Bl x' = V``, so
``x / V = Bl / ((m s^2 + c s + k)(L s + R) + Bl^2 s)``.  The mount's reaction on
the actuator piston is neglected (the suspension is taken much stiffer than
the fluid's back-stiffness on the piston).  With ``m = c = 0`` and ``k = Bl``
the actuator is the ideal displacement input.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import control
import numpy as np

from ..errors import ModelError
from ..validation import real_number

__all__ = ["VoiceCoilActuator"]


@dataclass(frozen=True)
class VoiceCoilActuator:
    """An electrodynamic actuator from physical parameters, as a python-control system.

    Parameters
    ----------
    moving_mass : float
        ``m``, kg (>= 0).
    stiffness : float
        Suspension ``k``, N/m (> 0).
    damping : float
        Suspension ``c``, N s/m (>= 0).
    force_constant : float
        ``Bl``, N/A (> 0).
    resistance, inductance : float
        Coil ``R`` (ohm, > 0) and ``L`` (H, >= 0); used with ``drive="voltage"``.
    drive : {"current", "voltage"}
        The electrical input.
    stroke_limit, force_limit, current_limit : float, optional
        Limits (m, N, A), for the controller and the checks of a run.

    Examples
    --------
    >>> import numpy as np
    >>> import pt_active_mount as pam
    >>> coil = pam.VoiceCoilActuator(0.2, 2e5, 20.0, 50.0)
    >>> round(float(abs(coil.stroke_per_input(0.0))), 9)   # Bl / k, m per A
    0.00025
    """

    kind: ClassVar[str] = "voice-coil"

    moving_mass: float
    stiffness: float
    damping: float
    force_constant: float
    resistance: float = 1.0
    inductance: float = 0.0
    drive: str = "current"
    stroke_limit: float | None = None
    force_limit: float | None = None
    current_limit: float | None = None

    def __post_init__(self):
        for name, minimum, strict in (("moving_mass", 0.0, False), ("stiffness", 0.0, True),
                                      ("damping", 0.0, False), ("force_constant", 0.0, True),
                                      ("resistance", 0.0, True), ("inductance", 0.0, False)):
            object.__setattr__(self, name, real_number(name, getattr(self, name),
                                                       minimum=minimum, strict=strict))
        if self.drive not in ("current", "voltage"):
            raise ModelError(f"drive = {self.drive!r}: must be 'current' or 'voltage'")
        for name in ("stroke_limit", "force_limit", "current_limit"):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, real_number(name, getattr(self, name),
                                                           minimum=0.0, strict=True))

    def _polynomials(self):
        """Numerators of stroke, current and force over the input, and the common denominator."""
        m, c, k, bl = self.moving_mass, self.damping, self.stiffness, self.force_constant
        mechanics = np.trim_zeros(np.array([m, c, k]), "f")
        if self.drive == "current":
            return [bl], [1.0] * 1, mechanics, None
        coil = np.trim_zeros(np.array([self.inductance, self.resistance]), "f")
        den = np.polyadd(np.polymul(mechanics, coil), [bl ** 2, 0.0])
        return [bl], mechanics, den, coil

    def system(self, mount: str) -> control.StateSpace:
        """The actuator of ``mount`` as a named state space.

        Input ``u_<mount>`` (A, or V with ``drive="voltage"``); outputs the
        stroke ``xa_<mount>`` (m), the coil current ``i_<mount>`` (A) and the
        actuator force ``Fa_<mount> = Bl i`` (N).

        Parameters
        ----------
        mount : str
            The active mount it drives.
        """
        bl = self.force_constant
        stroke_num, current_num, den, _ = self._polynomials()
        if self.drive == "current":
            stroke = control.tf(stroke_num, list(den))
            current = control.tf([1.0], [1.0])
        else:
            stroke = control.tf(stroke_num, list(den))
            current = control.tf(list(current_num), list(den))
        force = bl * current
        blocks = control.ss(control.tf([[stroke.num[0][0]], [current.num[0][0]],
                                         [force.num[0][0]]],
                                        [[stroke.den[0][0]], [current.den[0][0]],
                                         [force.den[0][0]]]))
        reduced = control.minreal(blocks, verbose=False)
        return control.ss(reduced.A, reduced.B, reduced.C, reduced.D, inputs=[f"u_{mount}"],
                          outputs=[f"xa_{mount}", f"i_{mount}", f"Fa_{mount}"],
                          name=f"{self.kind}-{mount}")

    def stroke_per_input(self, s) -> np.ndarray:
        """``x / i`` (current drive) or ``x / V`` (voltage drive) at ``s``, the closed form."""
        stroke_num, _, den, _ = self._polynomials()
        s = np.asarray(s, dtype=complex)
        return np.polyval(stroke_num, s) / np.polyval(den, s)
