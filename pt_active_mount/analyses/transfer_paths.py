"""Transfer path analysis on the model: what each mount contributes to a target.

The paths are the mounts.  A mount ``m`` puts the force ``f_m = -sum_j e_j F_T,j``
(global X, Y, Z, N; ``docs/conventions.md``) into what its base sits on, and a target on
that side (a receiver's attachment or point, ``b_<name>_<axis>``, or anything a measured
transfer reaches: a seat rail's acceleration, the sound pressure at the driver's ear) is
``y = sum_m sum_a T_m,a f_m,a``: the contribution of path ``m`` along global axis ``a`` is
``T_m,a f_m,a``, complex, and the contributions sum to the target exactly.  ``T`` is the
receiver's own receptance from a force at the attachment to the target (m/N), or a
transfer the user gives (any unit per N: measured noise transfer functions).  For a
receiver the target is also computed by the coupled model, independently: the sum agrees
with it to round-off (a test holds 1e-10).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import control
import numpy as np

from ..errors import ModelError, ModelTypeError
from ..model.body import AXES
from ..model.system import require_system
from ..results import Result, Table
from ..validation import engine_speeds, frequency_grid, real_number
from .harmonic import harmonic_response

__all__ = ["path_contributions", "order_path_contributions", "PathContributions",
           "path_channels"]

#: Global axes of a path force.
_GLOBAL = ("X", "Y", "Z")


def path_channels(mounts) -> tuple:
    """``<mount>_<X|Y|Z>``: the path-force channels of ``mounts``, mount then global axis.

    Examples
    --------
    >>> from pt_active_mount.analyses.transfer_paths import path_channels
    >>> path_channels(["m1"])
    ('m1_X', 'm1_Y', 'm1_Z')
    """
    return tuple(f"{m}_{a}" for m in mounts for a in _GLOBAL)


@dataclass(frozen=True)
class PathContributions(Result):
    """Each path's contribution to a target: forces, transfers and their products.

    Attributes
    ----------
    f_hz : ndarray
        Frequencies, Hz.
    target : str
        The target's name.
    unit : str
        The target's unit (``"m"`` for a receiver's displacement).
    channels : tuple of str
        ``<mount>_<X|Y|Z>``: each path force along a global axis.
    forces : ndarray
        ``(channels, frequencies)``, N: the force each path puts into the receiver side.
    transfers : ndarray
        ``(channels, frequencies)``: target per unit path force (unit per N).
    total : ndarray
        ``(frequencies,)``: the target, computed by the model when it can be (else the sum).
    method : str
        How the forces were found (``"model"``, ``"mount stiffness"``, ``"matrix inversion"``,
        ``"blocked forces"``).
    rpm, order : ndarray or None, float or None
        For an engine order over speed: the speeds and the order (``f = order rpm / 60``).
    system : MountingSystem or None
        The system the forces came from.

    Examples
    --------
    >>> import numpy as np, pt_active_mount as pam
    >>> car = pam.example("park-singh-active").replace(receiver=pam.ModalReceiver(
    ...     [24.0], [0.02], {m: [[0.0], [0.0], [0.05]] for m in ("m1", "m2", "m3", "m4")},
    ...     points={"seat": [[0.0], [0.0], [0.06]]}))
    >>> tpa = pam.path_contributions(car, [20.0, 30.0], "b_seat_z")
    >>> bool(np.allclose(tpa.contributions.sum(axis=0), tpa.total, rtol=1e-10))
    True
    """

    f_hz: np.ndarray
    target: str
    unit: str
    channels: tuple
    forces: np.ndarray
    transfers: np.ndarray
    total: np.ndarray
    method: str = "model"
    rpm: object = None
    order: object = None
    system: object = field(default=None, repr=False, compare=False)

    def __post_init__(self):
        for name in ("f_hz", "forces", "transfers", "total"):
            value = np.array(getattr(self, name))
            value.flags.writeable = False
            object.__setattr__(self, name, value)
        if self.rpm is not None:
            rpm = np.array(self.rpm, dtype=float)
            rpm.flags.writeable = False
            object.__setattr__(self, "rpm", rpm)
        shape = (len(self.channels), self.f_hz.size)
        if self.forces.shape != shape or self.transfers.shape != shape:
            raise ModelError(f"PathContributions: forces {self.forces.shape} and transfers "
                             f"{self.transfers.shape} must both be (channels, frequencies) = "
                             f"{shape}")

    @property
    def contributions(self) -> np.ndarray:
        """``(channels, frequencies)``: ``transfers * forces``, in the target's unit."""
        out = self.transfers * self.forces
        out.flags.writeable = False
        return out

    @property
    def paths(self) -> tuple:
        """The mounts, in the order of ``channels``."""
        return tuple(dict.fromkeys(c.rsplit("_", 1)[0] for c in self.channels))

    def by_path(self) -> dict:
        """Mount -> ``(frequencies,)``: its contribution summed over the three axes."""
        c = self.contributions
        return {p: c[[k for k, ch in enumerate(self.channels) if ch.rsplit("_", 1)[0] == p]]
                .sum(axis=0) for p in self.paths}

    def ranking(self, f_hz=None) -> tuple:
        """Paths by the size of their contribution, largest first: ``(path, value)`` pairs.

        Parameters
        ----------
        f_hz : float, optional
            At this frequency (the nearest computed), the magnitude of each contribution;
            default the RMS over all frequencies.
        """
        paths = self.by_path()
        if f_hz is None:
            size = {p: float(np.sqrt(np.mean(np.abs(v) ** 2))) for p, v in paths.items()}
        else:
            k = self.nearest(f_hz)
            size = {p: float(abs(v[k])) for p, v in paths.items()}
        return tuple(sorted(size.items(), key=lambda item: -item[1]))

    def nearest(self, f_hz) -> int:
        """The index of the computed frequency nearest ``f_hz`` (Hz)."""
        f = real_number("f_hz", f_hz, minimum=0.0, unit="Hz")
        return int(np.argmin(np.abs(self.f_hz - f)))

    def tables(self) -> tuple:
        total = float(np.sqrt(np.mean(np.abs(self.total) ** 2)))
        where = (f"order {self.order:g}, {self.rpm.min():.0f}-{self.rpm.max():.0f} rpm"
                 if self.rpm is not None else
                 f"{self.f_hz.min():g}-{self.f_hz.max():g} Hz")
        peak = int(np.argmax(np.abs(self.total)))
        paths = self.by_path()
        rows = []
        for p, size in self.ranking():
            value = paths[p]
            k = int(np.argmax(np.abs(value)))
            rows.append((p, size, 100 * size / total if total else 0.0, float(abs(value[k])),
                         float(self.f_hz[k]), float(abs(value[peak])),
                         float(np.degrees(np.angle(value[peak])) % 360)))
        unit = self.unit
        return (Table(f"paths into {self.target} ({self.method}, {where}): ranked by RMS; "
                      f"target RMS {total:.4g} {unit}, peak {abs(self.total[peak]):.4g} {unit} "
                      f"at {self.f_hz[peak]:g} Hz",
                      ("path", f"RMS [{unit}]", "% of target RMS", f"peak [{unit}]",
                       "at [Hz]", f"at the target's peak [{unit}]", "phase there [deg]"),
                      tuple(rows), ("s", ".4g", ".1f", ".4g", "g", ".4g", ".1f")),)

    def table(self) -> str:
        return self.tables()[0].text()

    def as_dict(self) -> dict:
        return {"target": self.target, "unit": self.unit, "method": self.method,
                "f_hz": self.f_hz.tolist(),
                "ranking": [{"path": p, "rms": v} for p, v in self.ranking()],
                "total_abs": np.abs(self.total).tolist(),
                "paths_abs": {p: np.abs(v).tolist() for p, v in self.by_path().items()}}

    def plot(self, **options):
        """Bars per path at a frequency, or each path over frequency (rpm for an order):
        `plot_path_contributions`."""
        from ..presentation.tpa_plots import plot_path_contributions
        return plot_path_contributions(self, **options)


def _target_transfer(system, target, transfer, f):
    """(mounts, (3 mounts, F) transfers, unit) of a receiver target or a given transfer."""
    if transfer is not None:
        if not isinstance(transfer, control.FrequencyResponseData):
            raise ModelTypeError(f"transfer = {transfer!r:.80}: must be a "
                                 "control.FrequencyResponseData (one output, the target; "
                                 "inputs <mount>_X, <mount>_Y, <mount>_Z)")
        if transfer.noutputs != 1:
            raise ModelError(f"transfer: {transfer.noutputs} outputs; give one, the target")
        inputs = list(transfer.input_labels)
        mounts = list(dict.fromkeys(name.rsplit("_", 1)[0] for name in inputs))
        known = [m.name for m in system.mounts]
        for name in inputs:
            mount, _, axis = name.rpartition("_")
            if mount not in known or axis not in _GLOBAL:
                raise ModelError(f"transfer input {name!r}: must be <mount>_<X|Y|Z> with a "
                                 f"mount of {system.name!r} ({known})")
        w = np.asarray(transfer.omega, dtype=float)
        if f.min() < w.min() / (2 * np.pi) * (1 - 1e-9) or \
                f.max() > w.max() / (2 * np.pi) * (1 + 1e-9):
            raise ModelError(f"f_hz: {f.min():g}-{f.max():g} Hz lies outside the transfer's "
                             f"{w.min() / 2 / np.pi:g}-{w.max() / 2 / np.pi:g} Hz; it is not "
                             "extrapolated")
        data = np.asarray(transfer.frdata, dtype=complex)[0]
        values = np.zeros((3 * len(mounts), f.size), dtype=complex)
        for k, name in enumerate(inputs):
            row = 3 * mounts.index(name.rsplit("_", 1)[0]) + _GLOBAL.index(name[-1])
            values[row] = (np.interp(2 * np.pi * f, w, data[k].real) +
                           1j * np.interp(2 * np.pi * f, w, data[k].imag))
        return tuple(mounts), values, None
    receiver = system.receiver
    if receiver is None or not target.startswith("b_"):
        raise ModelError(f"target = {target!r}: a path target is a receiver's displacement "
                         "b_<name>_<axis> (the system has "
                         f"{'no receiver' if receiver is None else 'receiver ' + repr(receiver.name)}"
                         "), or give transfer= (measured transfers from the mount forces)")
    name, _, axis = target[2:].rpartition("_")
    if name not in receiver.names or axis not in AXES:
        raise ModelError(f"target = {target!r}: not an output of receiver {receiver.name!r} "
                         f"(names {list(receiver.names)}, axes x, y, z)")
    mounts = tuple(system.attached_mounts)
    R = receiver.receptance(f, [name], list(mounts))          # (F, 3, 3 mounts)
    return mounts, R[:, AXES.index(axis), :].T, "m"


def path_contributions(system, f_hz, target: str, torque=100.0, commands=None, base=None,
                       transfer=None, unit: str = "", method: str = "direct") -> PathContributions:
    """Every mount's contribution to a target under the engine torque (and commands, base motion).

    Parameters
    ----------
    system : MountingSystem
    f_hz : array_like
        Frequencies, Hz.
    target : str
        A receiver's displacement ``b_<name>_<axis>`` (m), or with ``transfer`` the name of
        the target it reaches.
    torque : float or array_like
        ``T_eng``, N m (one value, or one per frequency).
    commands, base : dict, optional
        Actuator commands and base motion, as in `harmonic_response`.
    transfer : control.FrequencyResponseData, optional
        One output (the target, in its unit), inputs ``<mount>_X``, ``<mount>_Y``,
        ``<mount>_Z``: the target per unit force into the body at the mount's attachment
        (global axes), e.g. measured noise transfer functions; interpolated onto ``f_hz``
        (linearly, real and imaginary parts), never extrapolated.
    unit : str
        With ``transfer``: the target's unit (``"Pa"``, ``"m/s^2"``), for the tables.
    method : {"direct", "modal", "state-space"}
        The frequency-response method of the forces (default ``"direct"``: every receiver).

    Returns
    -------
    PathContributions

    See Also
    --------
    order_path_contributions : one engine order over a speed range
    harmonic_response : the forces behind it

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> car = pam.example("park-singh-active").replace(receiver=pam.ModalReceiver(
    ...     [24.0], [0.02], {m: [[0.0], [0.0], [0.05]] for m in ("m1", "m2", "m3", "m4")},
    ...     points={"seat": [[0.0], [0.0], [0.06]]}))
    >>> pam.path_contributions(car, [20.0], "b_seat_z").ranking()[0][0]
    'm1'
    """
    system = require_system(system)
    if not isinstance(target, str):
        raise ModelTypeError(f"target = {target!r:.60}: must be an output name (str)")
    f = frequency_grid(f_hz)
    mounts, transfers, own_unit = _target_transfer(system, target, transfer, f)
    outputs = [n for n in system.output_names if n.startswith("F_")]
    own = transfer is None
    if own:
        outputs.append(target)
    response = harmonic_response(system, f, torque, commands, method=method, outputs=outputs,
                                 base=base)
    forces_on_body = response.mount_forces("global")
    forces = np.concatenate([-forces_on_body[m] for m in mounts])
    contributions = transfers * forces
    total = response[target] if own else contributions.sum(axis=0)
    if not isinstance(unit, str):
        raise ModelTypeError(f"unit = {unit!r:.60}: must be a string")
    return PathContributions(f, target, own_unit if own else unit, path_channels(mounts), forces,
                             transfers, total, "model", system=system)


def order_path_contributions(system, rpm, order: float, target: str, torque=100.0,
                             transfer=None, unit: str = "",
                             method: str = "direct") -> PathContributions:
    """Every mount's contribution to a target at one engine order, over engine speed.

    Parameters
    ----------
    system : MountingSystem
    rpm : array_like
        Engine speeds, rev/min (> 0).
    order : float
        The torque order (2 for a four-cylinder four-stroke's firing order).
    target, transfer, unit, method
        As in `path_contributions`.
    torque : float or array_like
        The order's amplitude, N m (one, or one per speed).

    Returns
    -------
    PathContributions
        With ``rpm`` and ``order``; ``f_hz = order * rpm / 60``.

    See Also
    --------
    path_contributions : over frequency

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> car = pam.example("park-singh-active").replace(receiver=pam.ModalReceiver(
    ...     [24.0], [0.02], {m: [[0.0], [0.0], [0.05]] for m in ("m1", "m2", "m3", "m4")},
    ...     points={"seat": [[0.0], [0.0], [0.06]]}))
    >>> tpa = pam.order_path_contributions(car, [600.0, 900.0], 2.0, "b_seat_z")
    >>> tpa.f_hz.tolist()
    [20.0, 30.0]
    """
    speeds = engine_speeds(rpm)
    order = real_number("order", order, minimum=0.0, strict=True)
    result = path_contributions(system, order * speeds / 60.0, target, torque,
                                transfer=transfer, unit=unit, method=method)
    return PathContributions(result.f_hz, result.target, result.unit, result.channels,
                             result.forces, result.transfers, result.total, result.method,
                             speeds, order, result.system)
