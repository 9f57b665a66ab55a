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
from ..validation import frequencies_hz, real_number, real_vector

__all__ = ["VoiceCoilActuator", "InertialActuator"]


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

    def stroke_per_input(self, f_hz) -> np.ndarray:
        """``x / i`` (m/A, current drive) or ``x / V`` (m/V, voltage drive) at ``f_hz`` (Hz).

        Parameters
        ----------
        f_hz : float or array_like
            Frequencies in Hz (any shape; finite, >= 0).

        Returns
        -------
        numpy.ndarray
            Complex, the shape of ``f_hz``.

        See Also
        --------
        laplace_stroke_per_input : the same at complex ``s``
        """
        return self.laplace_stroke_per_input(2j * np.pi * frequencies_hz("f_hz", f_hz))

    def laplace_stroke_per_input(self, s) -> np.ndarray:
        """``x / i`` (current drive) or ``x / V`` (voltage drive) at complex ``s``, the closed form."""
        stroke_num, _, den, _ = self._polynomials()
        s = np.asarray(s, dtype=complex)
        return np.polyval(stroke_num, s) / np.polyval(den, s)


@dataclass(frozen=True)
class InertialActuator:
    """A proof-mass (inertial) actuator on the powertrain: a force at a point.

    A mass ``m`` on a suspension ``k, c`` along the unit vector ``direction``
    at ``location`` (m, from the CG) is pushed by ``Bl i`` against the body;
    the body feels ``F = k (x_p - u) + c (x_p' - u') - Bl i`` along
    ``direction``, ``u`` being the body point's displacement there.  The
    coupling with the body's motion is kept (`with_actuators` connects it).

    Parameters
    ----------
    location : sequence of 3 floats
        Where it is fixed on the body, m from the CG.
    direction : sequence of 3 floats
        Its axis (normalised here).
    moving_mass, stiffness, damping, force_constant : float
        ``m`` (kg, > 0), ``k`` (N/m, >= 0), ``c`` (N s/m, >= 0), ``Bl`` (N/A, > 0).
    stroke_limit, force_limit, current_limit : float, optional

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> shaker = pam.InertialActuator((0.3, 0.0, 0.1), (0.0, 0.0, 1.0), 1.0, 4e3, 10.0, 20.0)
    >>> shaker.system("front").input_labels[:2]
    ['u_front', 'x']
    """

    kind: ClassVar[str] = "inertial"

    location: tuple
    direction: tuple
    moving_mass: float
    stiffness: float
    damping: float
    force_constant: float
    stroke_limit: float | None = None
    force_limit: float | None = None
    current_limit: float | None = None

    def __post_init__(self):
        object.__setattr__(self, "location", real_vector("location", self.location, 3))
        direction = np.array(real_vector("direction", self.direction, 3))
        if np.linalg.norm(direction) == 0:
            raise ModelError("direction = (0, 0, 0): must be a non-zero vector")
        object.__setattr__(self, "direction", tuple((direction / np.linalg.norm(direction))
                                                    .tolist()))
        for name, strict in (("moving_mass", True), ("stiffness", False), ("damping", False),
                             ("force_constant", True)):
            object.__setattr__(self, name, real_number(name, getattr(self, name), minimum=0.0,
                                                       strict=strict))
        for name in ("stroke_limit", "force_limit", "current_limit"):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, real_number(name, getattr(self, name),
                                                           minimum=0.0, strict=True))

    @property
    def kinematics(self) -> np.ndarray:
        """``g`` with ``u = g q``: the displacement of the point along the axis per body motion."""
        r, e = np.array(self.location), np.array(self.direction)
        return np.concatenate([e, np.cross(r, e)])

    def system(self, name: str) -> control.StateSpace:
        """The actuator as a named state space between the body and its current.

        Inputs ``u_<name>`` (A), the body motion ``x``..``rz`` and its velocity
        ``v_x``..``v_rz``; outputs the generalised force on the body
        ``Fi_<name>_Fx``..``Fi_<name>_Mz`` (N, N m), the proof-mass stroke
        ``s_<name>`` (m, relative to the body) and the force ``Fa_<name>`` (N).

        Parameters
        ----------
        name : str
            The actuator's name in the signals.
        """
        m, k, c, bl = self.moving_mass, self.stiffness, self.damping, self.force_constant
        g = self.kinematics
        # states [x_p, v_p]: m x_p'' = -k (x_p - g q) - c (v_p - g q') + Bl i
        A = np.array([[0.0, 1.0], [-k / m, -c / m]])
        B = np.zeros((2, 13))
        B[1, 0] = bl / m
        B[1, 1:7] = k / m * g
        B[1, 7:13] = c / m * g
        force_row_C = np.array([k, c])          # F = k (x_p - u) + c (v_p - u') - Bl i
        force_row_D = np.concatenate([[-bl], -k * g, -c * g])
        C = np.vstack([np.outer(g, force_row_C), [1.0, 0.0], np.zeros(2)])
        D = np.vstack([np.outer(g, force_row_D),
                       np.concatenate([[0.0], -g, np.zeros(6)]),
                       np.concatenate([[bl], np.zeros(12)])])
        dofs = ["x", "y", "z", "rx", "ry", "rz"]
        loads = ["Fx", "Fy", "Fz", "Mx", "My", "Mz"]
        return control.ss(A, B, C, D, inputs=[f"u_{name}", *dofs, *[f"v_{d}" for d in dofs]],
                          outputs=[*[f"Fi_{name}_{n}" for n in loads], f"s_{name}",
                                   f"Fa_{name}"], name=f"{self.kind}-{name}")
