"""Transfer path analysis from operational test data: the path forces, then their contributions.

Two ways to the forces each mount puts into the body (global X, Y, Z, N, channels
``<mount>_<X|Y|Z>``):

- **Mount stiffness** (`mount_stiffness_forces`): the motions measured on both sides of
  each mount (active side: the powertrain at the mount point; passive side: the body at
  the attachment, global, m) times the model's dynamic stiffness,
  ``f_m = K_m(j w) (x_active - x_passive)`` with ``K_m = sum_j e_j K_j e_j^T`` over the
  mount's elements (``e_j`` the element's axis, global; ``docs/conventions.md``).  It
  needs exactly the package's ``K(j w)`` and is as good as it: a rate 10 % off is a force
  10 % off along that axis.
- **Inversion** (`inverse_forces`): operational responses at indicator points and the FRFs
  from the path forces to them, ``f = H^+ y``, the pseudo-inverse regularised by truncating
  the singular values below ``rcond`` times the largest (or keeping ``keep``), with the
  condition number of ``H`` reported per frequency.  With FRFs of the **receiver alone**
  (the powertrain removed) ``f`` are the operational interface forces (classical matrix
  inversion); with FRFs of the **assembled** vehicle from forces at the interface, ``f``
  are the source's **blocked forces** (in-situ), the forces it would put into a rigid
  body, a property of the source alone that any receiver's FRFs turn into responses.

`OperationalForces.contributions` multiplies the forces by the transfers from each path force
to a target (measured with the source removed for interface forces, on the assembly for
blocked forces) into the same `PathContributions` the model gives.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import control
import numpy as np

from ..analyses.transfer_paths import PathContributions, path_channels
from ..errors import ModelError, ModelTypeError
from ..model.system import require_system
from ..results import Result, Table
from ..validation import frequency_grid, real_number

__all__ = ["mount_stiffness_forces", "inverse_forces", "OperationalForces", "mount_motions",
           "path_frf"]

_GLOBAL = ("X", "Y", "Z")


@dataclass(frozen=True)
class OperationalForces(Result):
    """Path forces found from operational test data.

    Attributes
    ----------
    f_hz : ndarray
    channels : tuple of str
        ``<mount>_<X|Y|Z>``.
    forces : ndarray
        ``(channels, frequencies)``, N.
    method : str
        ``"mount stiffness"``, ``"matrix inversion"`` or ``"blocked forces"``.
    condition : ndarray or None
        Per frequency, the condition number of the inverted FRF matrix.
    kept : ndarray or None
        Per frequency, the singular values kept.
    std : ndarray or None
        ``(channels, frequencies)``: the forces' standard deviations from the stated
        response noise (first order), N.
    system : MountingSystem or None
        The model whose stiffness was used (mount stiffness).

    Examples
    --------
    >>> import control, numpy as np
    >>> from pt_active_mount import rig
    >>> H = control.frd(np.eye(3)[:, :, None] * np.ones(2), [1.0, 2.0],
    ...                 inputs=["m1_X", "m1_Y", "m1_Z"], outputs=["a", "b", "c"])
    >>> y = control.frd(np.ones((3, 1, 2)), [1.0, 2.0], outputs=["a", "b", "c"])
    >>> rig.inverse_forces(H, y).forces.real.tolist()
    [[1.0, 1.0], [1.0, 1.0], [1.0, 1.0]]
    """

    f_hz: np.ndarray
    channels: tuple
    forces: np.ndarray
    method: str
    condition: object = None
    kept: object = None
    std: object = None
    system: object = field(default=None, repr=False, compare=False)

    def __post_init__(self):
        for name in ("f_hz", "forces", "condition", "kept", "std"):
            value = getattr(self, name)
            if value is not None:
                value = np.array(value)
                value.flags.writeable = False
                object.__setattr__(self, name, value)

    def contributions(self, transfer, target: str, unit: str = "") -> PathContributions:
        """The forces times the transfers to a target: each path's contribution.

        Parameters
        ----------
        transfer : control.FrequencyResponseData
            One output (the target), inputs named as ``channels`` (any subset; a channel
            without a transfer contributes nothing and is refused), on the forces'
            frequencies.
        target : str
            The target's name.
        unit : str
            The target's unit.

        Returns
        -------
        PathContributions
            Its ``total`` is the sum of the contributions (a test can hold it against a
            measured target).
        """
        if not isinstance(transfer, control.FrequencyResponseData) or transfer.noutputs != 1:
            raise ModelTypeError(f"transfer = {transfer!r:.80}: must be a "
                                 "control.FrequencyResponseData with one output (the target)")
        missing = [c for c in self.channels if c not in transfer.input_labels]
        if missing:
            raise ModelError(f"transfer: no input {missing[0]!r} ({len(missing)} of the force "
                             f"channels missing; it has {list(transfer.input_labels)[:6]})")
        H = _on_grid("transfer", transfer, self.f_hz)[0]
        T = np.array([H[list(transfer.input_labels).index(c)] for c in self.channels])
        return PathContributions(self.f_hz, target, unit, self.channels, self.forces, T,
                                 (T * self.forces).sum(axis=0), self.method,
                                 system=self.system)

    def tables(self) -> tuple:
        rows = []
        for k, channel in enumerate(self.channels):
            value = np.abs(self.forces[k])
            j = int(np.argmax(value))
            rows.append((channel, float(value[j]), float(self.f_hz[j]),
                         float(np.sqrt(np.mean(value ** 2))),
                         float(self.std[k, j]) if self.std is not None else "-"))
        extra = ""
        if self.condition is not None:
            extra = (f"; condition of H {np.min(self.condition):.3g}-"
                     f"{np.max(self.condition):.3g}, {int(np.min(self.kept))}-"
                     f"{int(np.max(self.kept))} singular values kept")
        return (Table(f"path forces ({self.method}, {self.f_hz.min():g}-{self.f_hz.max():g} Hz"
                      f"{extra})", ("path force", "peak [N]", "at [Hz]", "RMS [N]",
                                    "std at peak [N]"),
                      tuple(rows), ("s", ".4g", "g", ".4g", ".3g")),)

    def table(self) -> str:
        return self.tables()[0].text()

    def plot(self, **options):
        """The forces over frequency and the condition number (`plot_path_forces`)."""
        from ..presentation.rig_plots import plot_path_forces
        return plot_path_forces(self, **options)

    def as_dict(self) -> dict:
        return {"method": self.method, "f_hz": self.f_hz.tolist(),
                "channels": list(self.channels),
                "forces": [self.forces.real.tolist(), self.forces.imag.tolist()],
                "condition": None if self.condition is None else self.condition.tolist()}


def _on_grid(name, frd, f):
    """``frd.frdata`` at ``f`` (Hz): the same grid, or refused."""
    w = np.asarray(frd.omega, dtype=float)
    if w.size != f.size or not np.allclose(w, 2 * np.pi * f, rtol=1e-9):
        raise ModelError(f"{name}: its {w.size} frequencies ({w.min() / 2 / np.pi:g}-"
                         f"{w.max() / 2 / np.pi:g} Hz) are not the forces' {f.size} "
                         f"({f.min():g}-{f.max():g} Hz); give both on one grid")
    data = np.asarray(frd.frdata, dtype=complex)
    if not np.all(np.isfinite(data)):
        raise ModelError(f"{name}: NaN or inf in its data")
    return data


def _motions(name, value, mounts, f):
    if not isinstance(value, dict):
        raise ModelTypeError(f"{name} = {value!r:.60}: must be a dict mount -> (3, "
                             "frequencies) complex displacement, m, global X, Y, Z")
    unknown = sorted(set(value) - set(mounts))
    if unknown:
        raise ModelError(f"{name}: mount {unknown[0]!r} is not a mount of the system "
                         f"({list(mounts)})")
    out = {}
    for mount, motion in value.items():
        array = np.asarray(motion, dtype=complex)
        if array.shape != (3, f.size) or not np.all(np.isfinite(array)):
            raise ModelError(f"{name}[{mount!r}]: shape {array.shape}, expected (3, {f.size}) "
                             "finite complex displacements (global X, Y, Z per frequency)")
        out[mount] = array
    return out


def mount_stiffness_forces(system, f_hz, active: dict, passive: dict) -> OperationalForces:
    """Path forces by the mount-stiffness method: the model's K(j w) times the measured motions.

    Parameters
    ----------
    system : MountingSystem
        The model whose elements give ``K_j(j w)`` (an active element's passive path; its
        actuator at rest).
    f_hz : array_like
        Frequencies of the motions, Hz.
    active, passive : dict
        Mount -> ``(3, frequencies)`` complex displacement, m, global X, Y, Z: the
        powertrain at the mount point and the body at the attachment; the same mounts in
        both (a mount on the rigid ground needs no passive entry: its base stands still).

    Returns
    -------
    OperationalForces
        The force each mount puts into the body.

    See Also
    --------
    inverse_forces : forces from indicator responses instead

    Examples
    --------
    >>> import numpy as np, pt_active_mount as pam
    >>> from pt_active_mount import rig
    >>> system = pam.example("park-singh-passive")
    >>> down = {"m1": np.array([[0.0], [0.0], [-1e-3]])}           # 1 mm down, at 0.1 Hz
    >>> forces = rig.mount_stiffness_forces(system, [0.1], down, {})
    >>> round(float(forces.forces[2, 0].real), 1)                  # N, into the ground: down
    -280.0
    """
    system = require_system(system)
    f = frequency_grid(f_hz)
    names = [m.name for m in system.mounts]
    active = _motions("active", active, names, f)
    passive = _motions("passive", passive, names, f)
    on_receiver = set(system.attached_mounts)
    for mount in active:
        if mount in on_receiver and mount not in passive:
            raise ModelError(f"passive: no motion of mount {mount!r}'s attachment; it sits on "
                             f"the receiver, so its base moves")
    extra = sorted(set(passive) - set(active))
    if extra:
        raise ModelError(f"passive: mount {extra[0]!r} has no active-side motion")
    mounts = [m for m in names if m in active]
    if not mounts:
        raise ModelError("active = {}: give the motions of at least one mount")
    forces = []
    for mount in mounts:
        K = np.zeros((f.size, 3, 3), dtype=complex)
        for slot in system.element_slots():
            if slot.mount.name == mount:
                e = _axis(slot)
                K += np.asarray(slot.element.dynamic_stiffness(f))[:, None, None] * \
                    np.outer(e, e)[None]
        delta = active[mount] - passive.get(mount, 0.0)
        forces.append(np.einsum("fij,jf->if", K, delta))
    return OperationalForces(f, path_channels(mounts), np.concatenate(forces),
                             "mount stiffness", system=system)


def _axis(slot) -> np.ndarray:
    """The element's axis ``e_j`` in global coordinates: the column of the mount's rotation."""
    return np.asarray(slot.mount.rotation)[:, "xyz".index(slot.axis)]


def inverse_forces(frf, responses, *, rcond: float = 1e-6, keep: int | None = None,
                   noise: float | None = None, frf_noise: float | None = None,
                   what: str = "matrix inversion") -> OperationalForces:
    """Path forces by inverting indicator responses: ``f = H^+ y``, regularised by truncated SVD.

    Parameters
    ----------
    frf : control.FrequencyResponseData
        Indicators (outputs) per unit path force (inputs named ``<mount>_<X|Y|Z>``): the
        receiver's FRFs with the source removed (interface forces) or the assembly's from
        forces at the interface (blocked forces).
    responses : control.FrequencyResponseData
        The operational responses at the same indicators (outputs named as ``frf``'s, in
        any order; one input: the operating condition), on the same frequencies.
    rcond : float
        Singular values below ``rcond`` times the largest are dropped (default 1e-6).
    keep : int, optional
        Keep this many singular values instead (a truncation chosen by the user).
    noise : float, optional
        The responses' relative standard deviation (0.01 = 1 %): gives the forces'
        standard deviations to first order, ``sqrt(sum_i |H^+_ci|^2 S_i)`` with ``S_i`` the
        variance of indicator ``i``.
    frf_noise : float, optional
        The FRFs' relative standard deviation, each entry alike: adds
        ``sum_k (frf_noise |H_ik| |f_k|)^2`` to ``S_i`` (``delta f = H^+ (delta y - delta H
        f)``).
    what : {"matrix inversion", "blocked forces"}
        What the FRFs make of the forces (a label: the arithmetic is the same).

    Returns
    -------
    OperationalForces
        With the condition number of ``H`` and the singular values kept, per frequency.

    See Also
    --------
    mount_stiffness_forces : forces from the motions across the mounts
    OperationalForces.contributions : the forces times transfers to a target

    Examples
    --------
    >>> import control, numpy as np
    >>> from pt_active_mount import rig
    >>> H = control.frd(np.array([[[1.0]], [[2.0]]]) * np.ones(3), [1.0, 2.0, 3.0],
    ...                 inputs=["m1_Z"], outputs=["a", "b"])
    >>> y = control.frd(np.array([[[3.0]], [[6.0]]]) * np.ones(3), [1.0, 2.0, 3.0],
    ...                 outputs=["b", "a"])
    >>> rig.inverse_forces(H, y).forces.real.round(6).tolist()   # b first: f = 2.4
    [[2.4, 2.4, 2.4]]
    """
    for name, value in (("frf", frf), ("responses", responses)):
        if not isinstance(value, control.FrequencyResponseData):
            raise ModelTypeError(f"{name} = {value!r:.80}: must be a "
                                 "control.FrequencyResponseData")
    if what not in ("matrix inversion", "blocked forces"):
        raise ModelError(f"what = {what!r}: must be 'matrix inversion' or 'blocked forces'")
    channels = tuple(frf.input_labels)
    for channel in channels:
        mount, _, axis = channel.rpartition("_")
        if not mount or axis not in _GLOBAL:
            raise ModelError(f"frf input {channel!r}: must be a path force <mount>_<X|Y|Z>")
    if responses.ninputs != 1:
        raise ModelError(f"responses: {responses.ninputs} inputs; operational responses have "
                         "one (the operating condition)")
    indicators = list(frf.output_labels)
    missing = [o for o in indicators if o not in responses.output_labels]
    if missing:
        raise ModelError(f"responses: no indicator {missing[0]!r} ({len(missing)} of frf's "
                         f"outputs missing)")
    if len(indicators) < len(channels):
        raise ModelError(f"frf: {len(indicators)} indicators for {len(channels)} path forces; "
                         "an inversion needs at least as many indicators as forces (twice as "
                         "many is the rule of thumb)")
    f = np.asarray(frf.omega, dtype=float) / (2 * np.pi)
    H = np.moveaxis(_on_grid("frf", frf, f), 2, 0)                         # (F, I, C)
    Y = _on_grid("responses", responses, f)
    y = np.stack([Y[list(responses.output_labels).index(o), 0] for o in indicators], axis=1)
    U, s, Vh = np.linalg.svd(H, full_matrices=False)                       # batched over F
    if keep is not None:
        if not isinstance(keep, (int, np.integer)) or not 1 <= keep <= len(channels):
            raise ModelError(f"keep = {keep!r}: must be a whole number in 1..{len(channels)}")
        mask = np.arange(s.shape[1])[None, :] < keep
    else:
        rcond = real_number("rcond", rcond, minimum=0.0)
        if not rcond < 1:
            raise ModelError(f"rcond = {rcond:g}: must be below 1")
        mask = s > rcond * s[:, :1]
    inverse_s = np.where(mask, 1.0 / np.where(s > 0, s, 1.0), 0.0)
    pinv = np.einsum("fji,fj,fkj->fik", Vh.conj(), inverse_s, U.conj())    # (F, C, I)
    forces = np.einsum("fci,fi->cf", pinv, y)
    with np.errstate(divide="ignore"):
        condition = np.where(s[:, -1] > 0, s[:, 0] / s[:, -1], np.inf)
    std = None
    if noise is not None or frf_noise is not None:
        noise = 0.0 if noise is None else real_number("noise", noise, minimum=0.0)
        frf_noise = 0.0 if frf_noise is None else real_number("frf_noise", frf_noise,
                                                              minimum=0.0)
        variance = (noise * np.abs(y)) ** 2 + np.einsum(                      # (F, I)
            "fik,kf->fi", (frf_noise * np.abs(H)) ** 2, np.abs(forces) ** 2)
        std = np.sqrt(np.einsum("fci,fi->cf", np.abs(pinv) ** 2, variance))
    return OperationalForces(f, channels, forces, what, condition, mask.sum(axis=1), std)


def _mount_nodes(mounts) -> dict:
    if not isinstance(mounts, dict) or not mounts:
        raise ModelTypeError(f"mounts = {mounts!r:.80}: must be a dict mount -> (active node, "
                             "passive node or None)")
    checked = {}
    for mount, nodes in mounts.items():
        try:
            active, passive = nodes
        except (TypeError, ValueError):
            raise ModelTypeError(f"mounts[{mount!r}] = {nodes!r}: must be (active node, passive "
                                 "node or None)") from None
        checked[str(mount)] = (active, passive)
    return checked


def mount_motions(data, mounts) -> tuple:
    """The motions on both sides of each mount from a test's spectra (for
    `mount_stiffness_forces`).

    Parameters
    ----------
    data : UffData
        Its spectra (dataset 58, function type 12) at the nodes named, three translations each
        (any sense: a ``-X`` channel is negated).
    mounts : dict
        Mount -> ``(active node, passive node)``: the node on the powertrain at the mount and
        the node on the body at its attachment (``None`` for a mount on the rig's ground).

    Returns
    -------
    tuple
        ``(f_hz, active, passive)``: the frequencies and the two dicts of ``(3, frequencies)``
        global displacements `mount_stiffness_forces` takes.

    See Also
    --------
    path_frf : the FRFs over the attachment forces, for `inverse_forces`

    Examples
    --------
    >>> from pt_active_mount import rig
    >>> vehicle = rig.read_uff(rig.sample_campaign()["vehicle"])
    >>> f, active, passive = rig.mount_motions(vehicle, {"m1": (11, 101)})
    >>> active["m1"].shape, f[0]
    ((3, 76), np.float64(5.0))
    """
    spectra = data.spectra()
    names = list(spectra.output_labels)
    values = np.asarray(spectra.frdata)[:, 0]
    f = np.asarray(spectra.omega) / (2 * np.pi)

    def motion(mount, node, side):
        rows = np.zeros((3, f.size), dtype=complex)
        for axis in range(3):
            for sign, name in ((1.0, f"{node}:+{'XYZ'[axis]}"), (-1.0, f"{node}:-{'XYZ'[axis]}")):
                if name in names:
                    rows[axis] = sign * values[names.index(name)]
                    break
            else:
                raise ModelError(f"mounts[{mount!r}]: the {side} node {node} has no spectrum "
                                 f"along {'XYZ'[axis]} in {data.source}")
        return rows

    active, passive = {}, {}
    for mount, (a, p) in _mount_nodes(mounts).items():
        active[mount] = motion(mount, a, "active")
        if p is not None:
            passive[mount] = motion(mount, p, "passive")
    return f, active, passive


def path_frf(data, mounts, outputs=None):
    """A test's FRFs over the forces at the mounts' attachments, inputs named as path forces.

    Parameters
    ----------
    data : UffData
        FRFs whose references are the attachment nodes along X, Y and Z (any sense).
    mounts : dict
        Mount -> ``(active node, passive node)`` as in `mount_motions`; the passive nodes are
        the references.
    outputs : sequence of str, optional
        The response DOFs (`dof_name`); default every response of the FRFs.

    Returns
    -------
    control.FrequencyResponseData
        Receptances (m/N), inputs ``<mount>_<X|Y|Z>``: for `inverse_forces` (indicators) and
        `OperationalForces.contributions` (a target).

    See Also
    --------
    mount_motions : the motions on both sides of the mounts
    inverse_forces : the forces from indicator responses

    Examples
    --------
    >>> from pt_active_mount import rig
    >>> vehicle = rig.read_uff(rig.sample_campaign()["vehicle"])
    >>> rig.path_frf(vehicle, {"m1": (11, 101)}, ["301:+Z"]).input_labels
    ['m1_X', 'm1_Y', 'm1_Z']
    """
    measured = data.frf("receptance", outputs=outputs)
    inputs = list(measured.input_labels)
    H = np.asarray(measured.frdata)
    columns, channels = [], []
    for mount, (_, passive) in _mount_nodes(mounts).items():
        if passive is None:
            raise ModelError(f"mounts[{mount!r}]: no passive node; the FRFs are over forces "
                             "at the attachments")
        for axis in "XYZ":
            for sign, name in ((1.0, f"{passive}:+{axis}"), (-1.0, f"{passive}:-{axis}")):
                if name in inputs:
                    columns.append(sign * H[:, inputs.index(name)])
                    break
            else:
                raise ModelError(f"mounts[{mount!r}]: no FRF over a force at node {passive} "
                                 f"along {axis} in {data.source}")
            channels.append(f"{mount}_{axis}")
    return control.frd(np.stack(columns, axis=1), measured.omega, inputs=channels,
                       outputs=list(measured.output_labels))
