"""Whether a result describes a design the linear model can speak for: judged here, once.

Every path that produces one of these results asks the same functions (the API's
`harmonic_response`, `complex_modes`, `design_actuator` and `fxlms`, the command line
through them, the report by listing the same messages), so a judgement reads the same
everywhere and warns on every path:

- an actuator command beyond a plausible stroke (`PLAUSIBLE_STROKE`, 3 mm);
- a rotation beyond the small-motion range of the linearised kinematics
  (`SMALL_ROTATION`, 0.1 rad), a translation beyond a mount's travel (`MOUNT_TRAVEL`,
  10 mm);
- a mount's dynamic force beyond its static preload along its compressive axis: the
  mount would lift off (unload through zero), where rubber in tension and a fluid mount's
  cavitation leave the linear model;
- a body mode damped less than `LEAST_DAMPING` (1 %): resonant responses then rest on a
  damping that small (rubber mounts give 5-15 %).

Each function returns messages (one line each, naming the value and the rule); `warn`
issues one `PlausibilityWarning` per message.  The numbers are exact; the design is the
question.
"""

from __future__ import annotations

import warnings

import numpy as np

from ..errors import PlausibilityWarning
from ..model.body import DOF_NAMES

__all__ = ["PLAUSIBLE_STROKE", "SMALL_ROTATION", "MOUNT_TRAVEL", "LEAST_DAMPING",
           "command_judgements", "motion_judgements", "lift_off_judgements",
           "damping_judgements", "warn"]

#: The largest stroke (amplitude) a real active-mount actuator makes, m.
PLAUSIBLE_STROKE = 3e-3
#: The largest rotation amplitude the linearised (small-angle) kinematics speak for, rad.
SMALL_ROTATION = 0.1
#: The largest translation amplitude of the CG before a mount reaches its travel, m.
MOUNT_TRAVEL = 10e-3
#: The least modal damping ratio of a body mode on rubber or fluid mounts.
LEAST_DAMPING = 0.01


def command_judgements(mounts, amplitudes, f_hz, limits=None) -> list:
    """A message per actuator whose command amplitude passes `PLAUSIBLE_STROKE`.

    Parameters
    ----------
    mounts : sequence of str
        The actuators' mounts.
    amplitudes : array_like, shape (actuators, frequencies)
        Command amplitudes, m.
    f_hz : array_like
        The frequencies (or orders' frequencies) of the columns, Hz.
    limits : array_like, optional
        A stroke limit per actuator (inf for none): a limited actuator is not judged.

    Returns
    -------
    list of str

    Examples
    --------
    >>> command_judgements(["m1"], [[1e-3, 4e-3]], [10.0, 20.0])[0][:42]
    'actuator m1: commands up to 4 mm (at 20 Hz'
    """
    amplitudes = np.atleast_2d(np.abs(np.asarray(amplitudes, dtype=complex)))
    f = np.atleast_1d(np.asarray(f_hz, dtype=float))
    limits = np.full(len(mounts), np.inf) if limits is None else np.asarray(limits, float)
    messages = []
    for mount, row, limit in zip(mounts, amplitudes, limits):
        if not np.isfinite(limit) and row.size and row.max() > PLAUSIBLE_STROKE:
            k = int(np.argmax(row))
            messages.append(f"actuator {mount}: commands up to {1e3 * row[k]:.3g} mm (at "
                            f"{f[min(k, f.size - 1)]:.4g} Hz), beyond a plausible stroke of "
                            f"{1e3 * PLAUSIBLE_STROKE:g} mm")
    return messages


def motion_judgements(response, system) -> list:
    """Messages for body motions beyond the small-motion range or the mounts' travel.

    Parameters
    ----------
    response : HarmonicResponse
        A response with the CG outputs ``x``..``rz`` (and placed bodies' ``<body>_x``..).
    system : MountingSystem
        The system it is the response of.

    Returns
    -------
    list of str
    """
    messages = []
    rotations, translations = [], []
    for name in DOF_NAMES + tuple(system.body_output_names):
        if name not in response.outputs:
            continue
        dof = name.rpartition("_")[2]
        magnitude = np.abs(response[name])
        k = int(np.argmax(magnitude))
        if dof in ("rx", "ry", "rz"):
            rotations.append((magnitude[k], name, response.f_hz[k]))
        elif dof in ("x", "y", "z"):
            translations.append((magnitude[k], name, response.f_hz[k]))
    worst = max(rotations, default=None)
    if worst is not None and worst[0] > SMALL_ROTATION:
        messages.append(f"{worst[1]} reaches {worst[0]:.3g} rad (at {worst[2]:.4g} Hz), beyond "
                        f"the small-motion range of the linear model ({SMALL_ROTATION:g} rad)")
    worst = max(translations, default=None)
    if worst is not None and worst[0] > MOUNT_TRAVEL:
        messages.append(f"{worst[1]} reaches {1e3 * worst[0]:.3g} mm (at {worst[2]:.4g} Hz), "
                        f"beyond a mount's travel ({1e3 * MOUNT_TRAVEL:g} mm)")
    return messages


def lift_off_judgements(response, statics) -> list:
    """A message per mount whose dynamic force along its compressive axis passes its preload.

    Parameters
    ----------
    response : HarmonicResponse
        With the force outputs ``F_<mount>_z``.
    statics : StaticResult
        The static equilibrium (preloads) of the same system.

    Returns
    -------
    list of str
    """
    worst = []
    for element, preload in zip(statics.elements, statics.force):
        mount, _, axis = element.rpartition("_")
        name = f"F_{element}"
        if axis != "z" or preload <= 0.0 or name not in response.outputs:
            continue
        magnitude = np.abs(response[name])
        k = int(np.argmax(magnitude))
        if magnitude[k] > preload:
            worst.append((magnitude[k] / preload, element, magnitude[k], preload,
                          response.f_hz[k]))
    if not worst:
        return []
    worst.sort(reverse=True)
    ratio, element, force, preload, at = worst[0]
    others = f" ({len(worst) - 1} more mounts too: {', '.join(w[1] for w in worst[1:])})" \
        if len(worst) > 1 else ""
    return [f"mount lift-off: {element} carries a dynamic force of {force:.4g} N (at "
            f"{at:.4g} Hz) against a static preload of {preload:.4g} N ({ratio:.3g}x){others}: "
            "the mount unloads through zero each cycle, where the linear model no longer holds"]


def damping_judgements(modes) -> list:
    """A message for the body modes damped less than `LEAST_DAMPING`.

    Parameters
    ----------
    modes : ModeSet

    Returns
    -------
    list of str
    """
    light = [m for m in modes if m.kind == "body" and m.damping_ratio < LEAST_DAMPING]
    if not light:
        return []
    listed = ", ".join(f"{m.frequency_hz:.4g} Hz ({100 * m.damping_ratio:.2f} %)"
                       for m in light)
    return [f"{len(light)} body mode(s) damped less than {100 * LEAST_DAMPING:g} %: {listed}; "
            "resonant responses rest on so little damping (rubber mounts give 5-15 %): "
            "check the mounts' damping"]


def warn(system_name: str, messages, stacklevel: int = 3) -> None:
    """One `PlausibilityWarning` per message, each prefixed with the system's name."""
    for message in messages:
        warnings.warn(f"{system_name}: {message}", PlausibilityWarning, stacklevel=stacklevel)
