"""Harmonic excitation (Eq. 3): the response to the torque ``T e^{j w t}``, actuator commands and
base motion by superposition, with the transmitted forces and the load into the base."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..core.signals import (ROUNDOFF, phase_in_degrees, roundoff_scale, signal_unit,
                            without_roundoff)
from ..errors import ModelError, ModelTypeError
from ..model.body import AXES
from ..model.system import require_system
from ..results import ZERO_TEXT, Result, magnitude_text
from ..validation import frequency_grid, identifier, real_number
from ._plausibility import (command_judgements, lift_off_judgements, motion_judgements,
                           warn)
from .statics import static_analysis
from .methods import (_ACCELERATION_REFERENCE, _GROUND_INPUTS, _base_load, _evaluate_response,
                      _require_stable)

__all__ = ["harmonic_response", "HarmonicResponse"]


def _commands(system, commands, count: int) -> dict:
    """``{mount: (amplitude, phase_deg)}``, each a number or one per frequency (``count``).

    Accepted: ``(amplitude, phase_deg)`` pairs; complex phasors ``X_A e^{j phi_A}``
    (m), one number or one per frequency; an `ActuatorDesign` (its ``as_commands()``).
    """
    if commands is None:
        return {}
    if callable(getattr(commands, "as_commands", None)):    # a design: its own commands
        commands = commands.as_commands()
    if not isinstance(commands, dict):
        raise ModelTypeError(f"commands = {commands!r:.80}: must be a dict mount -> "
                             "(amplitude, phase_deg) or -> complex phasors (m), or an "
                             "ActuatorDesign")
    checked = {}
    for mount, command in commands.items():
        identifier("actuator mount", mount)
        where = f"commands[{mount!r}]"
        if mount not in [m.name for m in system.mounts]:
            raise ModelError(f"{where}: unknown mount; {system.name!r} has mounts "
                             f"{[m.name for m in system.mounts]}")
        if mount not in system.active_mounts:
            raise ModelError(f"{where}: not an active mount of {system.name!r}; "
                             f"active mounts are {list(system.active_mounts)}")
        checked[mount] = _command(where, command, count)
    return checked


def _command(where: str, command, count: int) -> tuple:
    """One actuator's command as (amplitude, phase): floats, or arrays of ``count``."""
    if isinstance(command, (str, bytes)):
        raise ModelTypeError(f"{where} = {command!r:.80}: must be (amplitude, phase_deg) or "
                             "a complex phasor (m)")
    # (amplitude, phase), each a number or an array; complex values are phasors instead
    pair = isinstance(command, (tuple, list)) and len(command) == 2 and not any(
        np.iscomplexobj(v) for v in command)
    values = None if pair else np.asarray(command)
    if values is not None and np.iscomplexobj(values) and values.ndim <= 1:   # phasors
        if values.ndim == 1 and values.size != count:
            raise ModelError(f"{where}: {values.size} phasors for {count} frequencies; give "
                             "one phasor, or one per frequency")
        if not np.all(np.isfinite(values)):
            raise ModelError(f"{where}: phasors must be finite")
        if values.ndim == 0:
            return float(abs(values)), float(np.degrees(np.angle(values)))
        return np.abs(values), np.degrees(np.angle(values))
    if pair:
        amplitude, phase = (np.asarray(v, dtype=float) if np.ndim(v) else v for v in command)
        if np.ndim(amplitude) == 0 and np.ndim(phase) == 0:
            return (real_number(f"{where} amplitude", amplitude, minimum=0.0, unit="m"),
                    real_number(f"{where} phase_deg", phase))
        for name, part in (("amplitude", amplitude), ("phase_deg", phase)):
            if np.ndim(part) not in (0, 1) or (np.ndim(part) == 1 and len(part) != count):
                raise ModelError(f"{where} {name}: one number or one per frequency ({count}), "
                                 f"not shape {np.shape(part)}")
            if not np.all(np.isfinite(part)):
                raise ModelError(f"{where} {name}: must be finite")
        if np.any(np.asarray(amplitude) < 0):
            raise ModelError(f"{where} amplitude: must be >= 0 m")
        return (np.broadcast_to(amplitude, (count,)).astype(float),
                np.broadcast_to(phase, (count,)).astype(float))
    raise ModelError(f"{where} = {command!r:.80}: must be (amplitude, phase_deg), each a "
                     "number or one per frequency, or complex phasors X_A e^(j phi_A) in m")


@dataclass(frozen=True)
class HarmonicResponse(Result):
    """Complex amplitudes of every output under a harmonic torque and actuator commands.

    ``y(t) = Re(Y e^{j w t})`` for ``T(t) = T_eng e^{j w t}`` and
    ``x_A(t) = X_A e^{j (w t + phi_A)}``; phases are relative to the torque.

    Attributes
    ----------
    system_name : str
    f_hz : ndarray
    outputs : tuple of str
    amplitudes : ndarray, complex, shape (outputs, frequencies)
    torque : float
        T_eng, N m.
    commands : dict
        Actuator commands: mount -> (amplitude m, phase deg), each a number or
        one per frequency.
    method : str
    base : dict
        Base motion: input (``xb_<mount>_<axis>`` or ``xb_x``, ``xb_y``, ``xb_z``) ->
        (amplitude m, phase deg); empty on the fixed ground.
    system : MountingSystem
        The system it came from (`mount_forces`, `base_load` and the plots take
        its geometry from it).

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> response = pam.harmonic_response(pam.example("park-singh-active"), [10.0, 20.0])
    >>> response.amplitudes.shape, response.outputs[3]
    ((18, 2), 'rx')
    """

    system_name: str
    f_hz: np.ndarray
    outputs: tuple
    amplitudes: np.ndarray
    torque: float
    commands: dict
    method: str
    base: dict = field(default_factory=dict)
    system: Any = field(default=None, repr=False, compare=False)

    def __getitem__(self, output: str) -> np.ndarray:
        """The complex amplitude of one output over frequency."""
        if output not in self.outputs:
            raise ModelError(f"output {output!r}: unknown; the outputs are {list(self.outputs)}")
        return self.amplitudes[self.outputs.index(output)]

    def magnitude(self, output: str) -> np.ndarray:
        """``|Y|`` of one output."""
        return np.abs(self[output])

    def significant_magnitude(self, output: str) -> np.ndarray:
        """``|Y|`` with round-off as 0: below 1e-9 of the largest output of its kind.

        The kind is motion or load (m and rad share a scale, rotations on a 1 m arm).

        Parameters
        ----------
        output : str
        """
        return np.abs(self.significant(output))

    def significant(self, output: str) -> np.ndarray:
        """The complex amplitude with round-off as exactly 0 (see `significant_magnitude`).

        Parameters
        ----------
        output : str
        """
        return without_roundoff(self[output], roundoff_scale(self.outputs, self.amplitudes,
                                                             output))

    def zero_outputs(self) -> tuple:
        """The outputs that are 0 at every frequency, to round-off: still by symmetry."""
        return tuple(name for name in self.outputs if not self.significant(name).any())

    def phase_deg(self, output: str) -> np.ndarray:
        """Phase of one output relative to the torque, degrees in [0, 360)."""
        return phase_in_degrees(self[output])

    def acceleration(self, output: str) -> np.ndarray:
        """Complex acceleration ``-w^2 Y`` of a motion output: m/s^2 (rad/s^2 for a rotation).

        Parameters
        ----------
        output : str
            A displacement or rotation output (``z``, ``b_seat_rail_z``, ...).
        """
        if signal_unit(output) not in ("m", "rad"):
            raise ModelError(f"output {output!r}: is a {signal_unit(output)} signal; an "
                             "acceleration exists for motions (m, rad) only")
        return -(2 * np.pi * self.f_hz) ** 2 * self[output]

    def acceleration_db(self, output: str) -> np.ndarray:
        """The acceleration level ``20 log10(|a| / 1e-6 m/s^2)``, dB re 1e-6 m/s^2.

        Round-off (`significant`) and 0 Hz are ``-inf`` dB: no acceleration.

        Parameters
        ----------
        output : str
            A translation output (m).
        """
        if signal_unit(output) != "m":
            raise ModelError(f"output {output!r}: acceleration levels in dB re 1e-6 m/s^2 are "
                             "for translations (m)")
        magnitude = np.abs(-(2 * np.pi * self.f_hz) ** 2 * self.significant(output))
        with np.errstate(divide="ignore"):
            return 20.0 * np.log10(magnitude / _ACCELERATION_REFERENCE)

    def _system(self):
        if self.system is None:
            raise ModelError(f"this response of {self.system_name!r} keeps no system (it was "
                             "built by hand); use harmonic_response()")
        return self.system

    def base_load(self) -> np.ndarray:
        """Total force (N) and moment about the CG (N m) into the base, global frame.

        Each element pushes the base with ``-w F_T`` at its mount point, so the
        load is ``-sum_j G_j^T F_T,j``; shape (6, frequencies), ordered as
        ``base_Fx``..``base_Mz``; from the geometry of the system the response came from.
        """
        system = self._system()
        forces = np.array([self[name] for name in system.force_output_names])
        return _base_load(system, forces)

    def mount_forces(self, frame: str = "principal") -> dict:
        """Transmitted force of every mount: mount -> (3, frequencies) complex, N.

        ``frame="principal"``: along the mount's local x, y, z (compression
        positive, as the outputs); ``"global"``: the force the mount exerts on
        the body, ``Theta @ F_principal``, in global X, Y, Z (the mounts of the
        system the response came from).
        """
        if frame not in ("principal", "global"):
            raise ModelError(f"frame = {frame!r}: must be 'principal' or 'global'")
        result = {}
        for mount in self._system().mounts:
            local = np.zeros((3, len(self.f_hz)), dtype=complex)
            for j, axis in enumerate(AXES):
                name = f"F_{mount.name}_{axis}"
                if name in self.outputs:
                    local[j] = self[name]
            result[mount.name] = local if frame == "principal" else mount.rotation @ local
        return result

    def plausibility(self) -> tuple:
        """What makes this response implausible for the linear model, one message each.

        Commands beyond a plausible stroke, body motions beyond the small-motion range or
        a mount's travel, mounts whose dynamic force passes their static preload (lift-off):
        ``analyses._plausibility``, the one place they are judged.
        `harmonic_response` warns each as a `PlausibilityWarning`; the report lists them.
        """
        system = self._system()
        mounts = list(self.commands)
        messages = command_judgements(mounts, [np.broadcast_to(np.abs(np.asarray(
            self.commands[m][0], dtype=float)), self.f_hz.shape) for m in mounts],
            self.f_hz) if mounts else []
        messages += motion_judgements(self, system)
        if any(name.startswith("F_") for name in self.outputs):
            messages += lift_off_judgements(self, static_analysis(system))
        return tuple(messages)

    def table(self) -> str:
        """Peak magnitude of every output, its unit and the frequency where it occurs."""
        lines = [f"{'output':<10} {'peak':>15} {'unit':<4} {'at [Hz]':>8}"]
        for name in self.outputs:
            magnitude = self.significant_magnitude(name)
            k = int(np.argmax(magnitude))
            at = f"{self.f_hz[k]:8.2f}" if magnitude[k] else f"{'-':>8}"
            lines.append(f"{name:<10} {magnitude_text(magnitude[k]):>15} {signal_unit(name):<4} "
                         f"{at}")
        if self.zero_outputs():
            lines.append(f"{ZERO_TEXT}: below {ROUNDOFF:g} of the largest motion (or load) at "
                         "every frequency")
        return "\n".join(lines)

    def plot(self, **options):
        """The CG motions over frequency: `plot_motions` (its keywords are accepted)."""
        from ..presentation.response_plots import plot_motions
        return plot_motions(self, **options)

    def as_dict(self) -> dict:
        """The JSON form of the command line's ``frf --json``.

        Amplitudes below 1e-9 of the largest output of their unit are
        written as exact zeros; ``zero_by_symmetry`` lists the outputs that are
        zero at every frequency.
        """
        moved = {"base": {name: {"amplitude": a, "phase_deg": p}
                          for name, (a, p) in self.base.items()}} if self.base else {}
        return {"system": self.system_name, "method": self.method, "torque": self.torque,
                "actuators": {m: {"amplitude": np.asarray(a).tolist(),
                                  "phase_deg": np.asarray(p).tolist()}
                              for m, (a, p) in self.commands.items()}, **moved,
                "frequency_hz": self.f_hz.tolist(),
                "response": {name: {"real": values.real.tolist(), "imag": values.imag.tolist()}
                             for name, values in ((n, self.significant(n))
                                                  for n in self.outputs)},
                "zero_by_symmetry": list(self.zero_outputs()), "roundoff": ROUNDOFF}


def _base_motion(system, base) -> dict:
    if base is None:
        return {}
    if not isinstance(base, dict):
        raise ModelTypeError(f"base = {base!r:.80}: must be a dict input -> (amplitude, "
                             "phase_deg), e.g. {'xb_z': (1e-3, 0.0)}")
    names = system.base_input_names + _GROUND_INPUTS
    checked = {}
    for name, motion in base.items():
        if name not in names:
            mounts = list(dict.fromkeys(slot.mount.name for slot in system.element_slots()))
            raise ModelError(f"base[{name!r}]: unknown base input; {system.name!r} has "
                             f"{list(_GROUND_INPUTS)} (the whole ground) and "
                             f"xb_<mount>_<x|y|z> for the mounts {mounts}")
        if isinstance(motion, (str, bytes)) or np.ndim(motion) != 1 or len(motion) != 2:
            raise ModelError(f"base[{name!r}] = {motion!r}: must be (amplitude, phase_deg)")
        checked[name] = (real_number(f"base[{name!r}] amplitude", motion[0], minimum=0.0),
                         real_number(f"base[{name!r}] phase_deg", motion[1]))
    return checked


def harmonic_response(system, f_hz, torque: float = 100.0, commands=None,
                      method: str = "modal", outputs=None,
                      allow_unstable: bool = False, base=None) -> HarmonicResponse:
    """Response to ``T_eng e^{j w t}``, actuator commands and base motion, by superposition.

    Each active mount may be driven with ``X_A e^{j (w t + phi_A)}`` and each
    base attachment moved with ``X_b e^{j (w t + phi_b)}`` (global axes; see
    ``docs/ports.md``); phases are relative to the torque.

    Parameters
    ----------
    system : MountingSystem
    f_hz : array_like
        Frequencies, Hz.
    torque : float
        ``T_eng``, N m (default 100 N m, as in the paper's Figs. 8-12).
    commands : dict or ActuatorDesign, optional
        ``{mount: (amplitude, phase_deg)}`` (each a number or one per
        frequency), ``{mount: phasor}`` with complex ``X_A e^{j phi_A}`` in m (one,
        or one per frequency), or an `ActuatorDesign` on the same frequencies
        (its optimal commands); phases relative to the torque.
    method : {"modal", "direct", "state-space"}
    outputs : list of str, optional
        Default: every output of the system; ``base_Fx``..``base_Mz`` may be added.
    allow_unstable : bool
        A system with growing modes has no steady state and is refused
        (an unstable system is refused); ``True`` returns the formal response all the same.
    base : dict, optional
        ``{input: (amplitude, phase_deg)}`` with inputs
        ``xb_<mount>_<x|y|z>`` (`MountingSystem.base_input_names`) or
        ``xb_x``, ``xb_y``, ``xb_z`` (``"xb_z"``: the whole ground, a uniform road input).

    Returns
    -------
    HarmonicResponse
        The complex amplitudes of every output, by superposition.

    Warns
    -----
    PlausibilityWarning
        For each of `HarmonicResponse.plausibility`: a command beyond a plausible stroke,
        a rotation beyond 0.1 rad or a translation beyond a mount's travel, a mount whose
        dynamic force passes its static preload (lift-off).

    See Also
    --------
    design_actuator : the commands that minimise chosen outputs
    frf : the transfer functions behind it
    plot_motions : the six CG motions drawn

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> system = pam.example("park-singh-active")
    >>> off = pam.harmonic_response(system, [20.0])
    >>> on = pam.harmonic_response(system, [20.0], commands={"m1": (1.5e-3, 180.0)})
    >>> bool(on.magnitude("rx")[0] < off.magnitude("rx")[0])
    True
    >>> road = pam.harmonic_response(system, [8.0], torque=0.0, base={"xb_z": (1e-3, 0.0)})
    >>> round(float(road.magnitude("z")[0] * 1e3), 3)   # mm of bounce per mm of road
    1.124
    """
    require_system(system)
    torque = real_number("torque", torque, unit="N*m")
    f = frequency_grid(f_hz)
    commands = _commands(system, commands, len(f))
    base = _base_motion(system, base)
    if not allow_unstable:
        _require_stable(system, "harmonic_response()")
    inputs = ["T"] + [f"xa_{m}" for m in commands] + list(base)
    phasors = [np.asarray(a) * np.exp(1j * np.radians(p))
               for a, p in list(commands.values()) + list(base.values())]
    if all(np.ndim(v) == 0 for v in phasors):
        # the amplitudes fold into the residues: one complex input combination, not one
        # response per input
        amplitude = np.array([torque] + phasors)
        f, _, outputs, data = _evaluate_response(system, f, inputs, outputs, method,
                                                amplitude[:, None])
        amplitudes = data[:, 0, :]
    else:   # commands per frequency (a design's): each input's response, weighted per f
        weights = np.array([np.broadcast_to(v, f.shape) for v in [torque] + phasors])
        f, _, outputs, data = _evaluate_response(system, f, inputs, outputs, method)
        amplitudes = np.einsum("oif,if->of", data, weights)
    response = HarmonicResponse(system.name, f, tuple(outputs), amplitudes, torque, commands,
                                method, base, system)
    warn(system.name, response.plausibility())
    return response
