"""What the mount bases attach to when it is not the rigid ground: a flexible receiver.

Three kinds, one interface (``mounts``, ``points``, `output_names`,
``receptance``):

- `ModalReceiver`: modes; its coordinates join the model, every method works.
- `LTIReceiver`: any python-control state space with force inputs
  ``Fb_<name>_<axis>`` and displacement outputs ``b_<name>_<axis>`` (an
  FE-reduced or identified body); coupled by `control.interconnect` in the
  state space and by its receptance in Method I.
- `ReceptanceReceiver`: measured receptance FRFs at the attachments and
  points; coupled by frequency-based substructuring in Method I only.

A `ModalReceiver` is the modal model of a vehicle body or subframe: natural
frequencies, modal damping ratios and mass-normalised mode shapes at the
mounts' base attachments (and at any other named response points, such as a
seat rail).  Coupled to a `MountingSystem` (``receiver=``), its modal
coordinates ``eta`` join the body coordinates ``q``; the compression of an
element on it becomes ``c_j = -G_j q + e_j . (Phi_m eta)`` (``Phi_m`` the
shape rows of the element's mount, ``e_j`` its axis), and its modes add
``eta'' + 2 zeta w eta' + w^2 eta = Phi^T F_b`` with ``F_b`` the forces the
mounts put into it.  See ``docs/ports.md``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import ClassVar

import control
import numpy as np

from ..errors import ModelError, ModelTypeError
from ..validation import frequencies_hz, identifier
from .body import AXES

__all__ = ["ModalReceiver", "LTIReceiver", "ReceptanceReceiver",
           "receiver_signal"]

#: Axes of a receiver's displacement at an attachment or point (global frame).


#: Above this condition number of the eigenvector matrix, a receptance is solved directly.
_MODAL_CONDITION = 1e8


def receiver_signal(prefix: str, names, axes=AXES) -> list:
    """``<prefix>_<name>_<axis>`` for every name and axis, names first.

    Parameters
    ----------
    prefix : str
        ``"b"`` (displacement) or ``"Fb"`` (force).
    names : sequence of str
    axes : sequence of str
        Default `AXES`.

    Examples
    --------
    >>> from pt_active_mount.model.receivers import receiver_signal
    >>> receiver_signal("b", ["m1"])
    ['b_m1_x', 'b_m1_y', 'b_m1_z']
    """
    return [f"{prefix}_{name}_{axis}" for name in names for axis in axes]


def _shape_table(label: str, table, modes: int) -> tuple:
    if table is None:
        return ()
    if not isinstance(table, dict):
        raise ModelTypeError(f"{label} = {table!r:.80}: must be a dict name -> (3, n_modes) "
                             "array of mode-shape values (m per unit modal coordinate)")
    checked = []
    for name, values in table.items():
        identifier(f"{label} name", name)
        try:
            array = np.array(values, dtype=float)
        except (TypeError, ValueError):
            raise ModelTypeError(f"{label}[{name!r}]: must be a (3, {modes}) array of numbers"
                                 ) from None
        if array.shape != (3, modes):
            raise ModelError(f"{label}[{name!r}]: has shape {array.shape}; must be (3, {modes}): "
                             "global x, y, z rows, one column per mode")
        if not np.all(np.isfinite(array)):
            raise ModelError(f"{label}[{name!r}]: holds non-finite values")
        array.setflags(write=False)
        checked.append((name, array))
    return tuple(checked)


class _Receiver:
    """What every receiver tells the model about itself: its ``kind``.

    - ``"modal"`` (`ModalReceiver`): its modes are coordinates of the model, so every
      method, the modes and the state space see it;
    - ``"lti"`` (`LTIReceiver`): a state space joined to the powertrain by
      `control.interconnect` (the state space and Method I);
    - ``"receptance"`` (`ReceptanceReceiver`): measured FRFs, coupled by frequency-based
      substructuring in Method I only.
    """

    kind: str = ""

    # immutable: a receiver is shared by every system built on it and by their caches
    def __setattr__(self, name, value):
        raise AttributeError(f"{type(self).__name__} is immutable: cannot set {name!r}")

    def __delattr__(self, name):
        raise AttributeError(f"{type(self).__name__} is immutable: cannot delete {name!r}")

    def receptance(self, f_hz, rows=None, columns=None) -> np.ndarray:
        """The free receiver's receptance at ``f_hz`` (Hz), shape (len(f), 3 R, 3 C), m/N.

        Rows ``b_<name>_<axis>`` of ``rows``, columns ``Fb_<name>_<axis>`` of ``columns``
        (default every attachment and point), evaluated at ``s = j 2 pi f``.

        Parameters
        ----------
        f_hz : float or array_like
            Frequencies in Hz (finite, >= 0).
        rows, columns : sequence of str, optional
            Attachment or point names (default every name).

        Returns
        -------
        numpy.ndarray
            Complex receptance, m/N.

        See Also
        --------
        laplace_receptance : the same at complex ``s`` (the formulations' convention)
        """
        f = np.atleast_1d(frequencies_hz("f_hz", f_hz)).ravel()
        return self.laplace_receptance(2j * np.pi * f, rows, columns)

    @property
    def in_coordinates(self) -> bool:
        """Whether the receiver's coordinates are in the model (its modes are the system's)."""
        return self.kind == "modal"


@dataclass(frozen=True, eq=False)
class ModalReceiver(_Receiver):
    """A flexible receiver (vehicle body, subframe) as mass-normalised modes.

    Parameters
    ----------
    frequencies_hz : sequence of float
        Natural frequencies of the free (uncoupled) receiver, Hz, > 0.
    damping_ratios : sequence of float
        Modal damping ratios, fractions in [0, 1), one per mode.
    shapes : dict
        ``{mount: (3, n_modes) array}``: the mass-normalised mode shapes at
        the base attachment of each mount that sits on the receiver (global
        x, y, z rows, m per unit modal coordinate, i.e. 1/sqrt(kg)).  Mounts
        not named here stay on the rigid ground.
    points : dict, optional
        Further response points ``{name: (3, n_modes) array}`` (a seat rail,
        a steering wheel); their displacements become outputs ``b_<name>_<axis>``.
    name : str
        The receiver's name, in the modal coordinates ``<name>_mode<k>``.

    Examples
    --------
    >>> import numpy as np
    >>> import pt_active_mount as pam
    >>> body = pam.ModalReceiver([25.0, 40.0], [0.02, 0.02],
    ...                          {"m1": np.full((3, 2), 0.01)}, name="body")
    >>> body.coordinates, body.modal_stiffness().round(1).tolist()
    (('body_mode1', 'body_mode2'), [24674.0, 63165.5])
    """

    frequencies_hz: tuple
    damping_ratios: tuple
    shapes: dict
    points: dict = field(default_factory=dict)
    name: str = "receiver"
    kind: ClassVar[str] = "modal"

    def __post_init__(self):
        identifier("receiver name", self.name)
        frequencies = self._vector("frequencies_hz", self.frequencies_hz)
        modes = len(frequencies)
        if modes == 0:
            raise ModelError("frequencies_hz = []: a receiver needs at least one mode")
        if np.any(frequencies <= 0.0):
            k = int(np.argmin(frequencies))
            raise ModelError(f"frequencies_hz[{k}] = {float(frequencies[k])!r}: must be > 0 Hz (a "
                             "free receiver's rigid-body modes are not supported: fix it to the "
                             "ground with stiff mounts or leave them out)")
        damping = self._vector("damping_ratios", self.damping_ratios)
        if len(damping) != modes:
            raise ModelError(f"damping_ratios: {len(damping)} values for {modes} modes; give one "
                             "per mode")
        if np.any((damping < 0.0) | (damping >= 1.0)):
            k = int(np.flatnonzero((damping < 0.0) | (damping >= 1.0))[0])
            raise ModelError(f"damping_ratios[{k}] = {float(damping[k])!r}: must be in [0, 1) "
                             "(negative modal damping is not a passive body)")
        if not self.shapes:
            raise ModelError("shapes = {}: name at least one mount that sits on the receiver")
        shapes = _shape_table("shapes", self.shapes, modes)
        points = _shape_table("points", self.points, modes)
        clash = sorted({n for n, _ in shapes} & {n for n, _ in points})
        if clash:
            raise ModelError(f"points {clash}: have the names of attached mounts; the outputs "
                             "b_<name>_<axis> would be ambiguous")
        object.__setattr__(self, "frequencies_hz", tuple(map(float, frequencies)))
        object.__setattr__(self, "damping_ratios", tuple(map(float, damping)))
        object.__setattr__(self, "shapes", dict(shapes))
        object.__setattr__(self, "points", dict(points))

    @staticmethod
    def _vector(label, values) -> np.ndarray:
        if isinstance(values, (str, bytes)) or np.ndim(values) != 1:
            raise ModelTypeError(f"{label} = {values!r:.80}: must be a sequence of numbers")
        try:
            array = np.array(values, dtype=float)
        except (TypeError, ValueError):
            raise ModelTypeError(f"{label} = {values!r:.80}: must be a sequence of numbers"
                                 ) from None
        if not np.all(np.isfinite(array)):
            raise ModelError(f"{label} = {list(values)!r:.80}: must be finite")
        return array

    def __eq__(self, other):
        if not isinstance(other, ModalReceiver):
            return NotImplemented
        return (self.name, self.frequencies_hz, self.damping_ratios) == (
            other.name, other.frequencies_hz, other.damping_ratios) and all(
            a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)
            for a, b in ((self.shapes, other.shapes), (self.points, other.points)))

    def __hash__(self):
        return hash((self.name, self.frequencies_hz, self.damping_ratios))

    @property
    def modes(self) -> int:
        """Number of modes."""
        return len(self.frequencies_hz)

    @property
    def coordinates(self) -> tuple:
        """Names of the modal coordinates, ``<name>_mode1`` ...."""
        return tuple(f"{self.name}_mode{k}" for k in range(1, self.modes + 1))

    @property
    def mounts(self) -> tuple:
        """The mounts that sit on the receiver."""
        return tuple(self.shapes)

    @property
    def names(self) -> tuple:
        """Every attachment, then every point."""
        return tuple(self.shapes) + tuple(self.points)

    def split(self, mounts) -> tuple[tuple, tuple]:
        """(attachments, points); the attachments must be among ``mounts``.

        Parameters
        ----------
        mounts : sequence of str
            The mount names of a system.
        """
        unknown = [m for m in self.shapes if m not in mounts]
        if unknown:
            raise ModelError(f"receiver {self.name!r}: shapes for mounts {unknown}, which "
                             f"the system does not have; its mounts are {list(mounts)}")
        clash = [p for p in self.points if p in mounts]
        if clash:
            raise ModelError(f"receiver {self.name!r}: points {clash} have the names of "
                             "mounts of the system; the outputs b_<name>_<axis> would be "
                             "ambiguous")
        return tuple(self.shapes), tuple(self.points)

    def modal_stiffness(self) -> np.ndarray:
        """``w_r^2`` (1/s^2; per unit modal mass), shape (n_modes,)."""
        return (2 * np.pi * np.array(self.frequencies_hz)) ** 2

    def modal_damping(self) -> np.ndarray:
        """``2 zeta_r w_r`` (1/s), shape (n_modes,)."""
        return 2 * np.array(self.damping_ratios) * 2 * np.pi * np.array(self.frequencies_hz)

    def output_names(self) -> tuple:
        """``b_<mount>_<axis>`` for every attachment, then ``b_<point>_<axis>``."""
        return tuple(receiver_signal("b", list(self.shapes) + list(self.points)))

    def output_matrix(self) -> np.ndarray:
        """Rows of `output_names`: displacement per unit modal coordinate, shape (3 P, n_modes)."""
        return np.vstack([self.shapes[n] for n in self.shapes]
                         + [self.points[n] for n in self.points])

    def _rows(self, names) -> np.ndarray:
        table = {**self.shapes, **self.points}
        unknown = [n for n in names if n not in table]
        if unknown:
            raise ModelError(f"names {unknown}: not attachments or points of receiver "
                             f"{self.name!r}; it has {list(table)}")
        return np.vstack([table[n] for n in names])

    def laplace_receptance(self, s, rows=None, columns=None) -> np.ndarray:
        """The free receiver's receptance between attachments/points, shape (len(s), 3 R, 3 C).

        ``H(s) = sum_r phi_r phi_r^T / (s^2 + 2 zeta_r w_r s + w_r^2)``, rows
        ``b_<name>_<axis>`` of ``rows`` and columns ``Fb_<name>_<axis>`` of
        ``columns`` (default every attachment and point).

        Parameters
        ----------
        s : array_like
            Complex frequencies, 1/s.
        rows, columns : sequence of str, optional
            Attachment or point names (default every name).
        """
        rows = list(self.names) if rows is None else list(rows)
        columns = rows if columns is None else list(columns)
        s = np.atleast_1d(np.asarray(s, dtype=complex))
        modal = 1.0 / (s[:, None] ** 2 + self.modal_damping() * s[:, None]
                       + self.modal_stiffness())                         # (f, r)
        return np.einsum("ir,fr,jr->fij", self._rows(rows), modal, self._rows(columns))

    def state_space(self) -> control.StateSpace:
        """The receiver as a python-control state space: ``Fb_<name>_<axis>`` in, ``b_...`` out.

        States ``eta_k`` and ``deta_k``; for `LTIReceiver` or for coupling by hand.

        Examples
        --------
        >>> import numpy as np
        >>> import pt_active_mount as pam
        >>> body = pam.ModalReceiver([25.0], [0.02], {"m1": [[0.0], [0.0], [0.01]]})
        >>> body.state_space().input_labels
        ['Fb_m1_x', 'Fb_m1_y', 'Fb_m1_z']
        """
        n = self.modes
        phi = self.output_matrix()
        A = np.block([[np.zeros((n, n)), np.eye(n)],
                      [-np.diag(self.modal_stiffness()), -np.diag(self.modal_damping())]])
        B = np.vstack([np.zeros((n, len(phi))), phi.T])
        C = np.hstack([phi, np.zeros_like(phi)])
        names = list(self.shapes) + list(self.points)
        return control.ss(A, B, C, np.zeros((len(phi), len(phi))), name=self.name,
                          inputs=receiver_signal("Fb", names), outputs=receiver_signal("b", names),
                          states=[f"eta{k}" for k in range(1, n + 1)]
                          + [f"deta{k}" for k in range(1, n + 1)])


def _names_of(signals, prefix: str, label: str) -> list:
    """The names of ``<prefix>_<name>_<axis>`` signals, each with all three axes, in order."""
    names = []
    for signal in signals:
        head, _, axis = signal.rpartition("_")
        if not head.startswith(prefix + "_") or axis not in AXES:
            raise ModelError(f"{label} {signal!r}: must be named {prefix}_<name>_<x|y|z>")
        name = head[len(prefix) + 1:]
        if name not in names:
            names.append(name)
    expected = receiver_signal(prefix, names)
    if sorted(expected) != sorted(signals):
        missing = sorted(set(expected) - set(signals))
        raise ModelError(f"{label}s: {missing} are missing; every name needs x, y and z")
    return names


class LTIReceiver(_Receiver):
    """A receiver given as any python-control LTI system: forces in, displacements out.

    Parameters
    ----------
    system : control.StateSpace or control.TransferFunction
        Inputs ``Fb_<name>_<axis>`` (N, global, the force the mounts put into
        it) and outputs ``b_<name>_<axis>`` (m, its displacement there), the
        same names in both, every name with x, y and z.  Names that are mounts
        of the `MountingSystem` are attachments; the others are points (their
        forces become inputs of the coupled system).  Its displacement must not
        respond instantly to force (``D = 0``, it has mass), and for the state
        space coupling neither may its velocity (``C B = 0``).
    name : str, optional
        Default: the system's name (``"receiver"`` if that is python-control's
        generated ``sys[k]``).

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> modal = pam.ModalReceiver([25.0], [0.02], {"m1": [[0.0], [0.0], [0.01]]})
    >>> pam.LTIReceiver(modal.state_space()).names
    ('m1',)
    """

    kind = "lti"

    def __init__(self, system, name: str | None = None):
        if isinstance(system, control.TransferFunction):
            system = control.ss(system)
        if not isinstance(system, control.StateSpace):
            raise ModelTypeError(f"system = {system!r:.80}: must be a control.StateSpace (or "
                                 "TransferFunction) with inputs Fb_<name>_<axis> and outputs "
                                 "b_<name>_<axis>")
        if not system.isctime():
            raise ModelError(f"system {system.name!r}: must be continuous-time (dt = 0), not "
                             f"dt = {system.dt!r}")
        inputs = _names_of(system.input_labels, "Fb", "input")
        outputs = _names_of(system.output_labels, "b", "output")
        if inputs != outputs:
            raise ModelError(f"system {system.name!r}: inputs for {inputs} but outputs for "
                             f"{outputs}; force and displacement must be given at the same names")
        order_in = [system.input_labels.index(n) for n in receiver_signal("Fb", inputs)]
        order_out = [system.output_labels.index(n) for n in receiver_signal("b", inputs)]
        A, B = np.asarray(system.A), np.asarray(system.B)[:, order_in]
        C, D = np.asarray(system.C)[order_out], np.asarray(system.D)[np.ix_(order_out, order_in)]
        for letter, matrix in zip("ABCD", (A, B, C, D)):
            if not np.all(np.isfinite(matrix)):
                raise ModelError(f"system {system.name!r}: its {letter} matrix holds NaN or "
                                 "inf; a receiver needs finite matrices")
        if np.any(D != 0.0):
            raise ModelError(f"system {system.name!r}: D != 0, its displacement responds "
                             "instantly to force; a receiver has mass at its attachments "
                             "(give D = 0)")
        if name is None:   # python-control's generated names ("sys[3]") are not identifiers
            name = system.name if re.fullmatch(r"[A-Za-z]\w*", system.name) else "receiver"
        object.__setattr__(self, "name", identifier("receiver name", name))
        kept = control.ss(A, B, C, D, inputs=receiver_signal("Fb", inputs),
                          outputs=receiver_signal("b", inputs), states=system.state_labels,
                          name=self.name)
        for matrix in (kept.A, kept.B, kept.C, kept.D):
            matrix.setflags(write=False)
        object.__setattr__(self, "_ss", kept)
        object.__setattr__(self, "_names", tuple(inputs))

    @property
    def system(self) -> control.StateSpace:
        """The receiver's state space, signals in the order of `names` (a copy: setting its
        ``dt`` or names changes nothing of the receiver)."""
        ss = self._ss
        return control.ss(ss.A, ss.B, ss.C, ss.D, inputs=ss.input_labels,
                          outputs=ss.output_labels, states=ss.state_labels, name=ss.name)

    @property
    def names(self) -> tuple:
        """Every attachment and point, in the order of its signals."""
        return self._names

    def split(self, mounts) -> tuple[tuple, tuple]:
        """(attachments, points): the names that are among ``mounts``, and the others.

        Parameters
        ----------
        mounts : sequence of str
            The mount names of a system.
        """
        attached = tuple(n for n in self._names if n in mounts)
        if not attached:
            raise ModelError(f"receiver {self.name!r}: none of its names {list(self._names)} is "
                             f"a mount of the system ({list(mounts)}); name its signals "
                             "Fb_<mount>_<axis> / b_<mount>_<axis>")
        return attached, tuple(n for n in self._names if n not in attached)

    def velocity_system(self) -> control.StateSpace:
        """Displacements and velocities ``vb_<name>_<axis> = C A x`` (needs ``C B = 0``)."""
        A, B, C = self._ss.A, self._ss.B, self._ss.C
        if np.any(np.abs(C @ B) > 1e-12 * max(np.abs(C).max() * np.abs(B).max(), 1e-300)):
            raise ModelError(f"receiver {self.name!r}: C B != 0, its velocity responds "
                             "instantly to force, which the state-space coupling with damped "
                             "mounts cannot take; use method='direct' (its receptance)")
        names = list(self._names)
        return control.ss(A, B, np.vstack([C, C @ A]), np.zeros((2 * len(C), B.shape[1])),
                          inputs=self._ss.input_labels, states=self._ss.state_labels,
                          outputs=receiver_signal("b", names) + receiver_signal("vb", names),
                          name=self.name)

    def laplace_receptance(self, s, rows=None, columns=None) -> np.ndarray:
        """``C (s I - A)^-1 B`` between attachments/points, shape (len(s), 3 R, 3 C).

        Parameters
        ----------
        s : array_like
            Complex frequencies, 1/s.
        rows, columns : sequence of str, optional
            Names (default every name).
        """
        rows = list(self._names) if rows is None else list(rows)
        columns = rows if columns is None else list(columns)
        s = np.atleast_1d(np.asarray(s, dtype=complex))
        index = {n: k for k, n in enumerate(self._names)}
        r = [3 * index[n] + a for n in rows for a in range(3)]
        c = [3 * index[n] + a for n in columns for a in range(3)]
        A, B, C = self._ss.A, self._ss.B[:, c], self._ss.C[r]
        values, vectors = np.linalg.eig(A)
        if np.linalg.cond(vectors) < _MODAL_CONDITION:
            left = np.linalg.solve(vectors, B)                          # (n, C)
            right = C @ vectors                                         # (R, n)
            return np.einsum("rk,fk,kc->frc", right, 1.0 / (s[:, None] - values[None, :]),
                             left)
        # repeated poles without a full set of eigenvectors (a double pole, a critically
        # damped mode): the modal sum does not exist; solve (s I - A) X = B directly, a
        # stack of frequencies at a time
        n = len(A)
        out = np.empty((len(s), len(r), len(c)), dtype=complex)
        chunk = max(1, 2_000_000 // max(n * n, 1))
        for start in range(0, len(s), chunk):
            part = s[start:start + chunk]
            pencil = part[:, None, None] * np.eye(n) - A
            out[start:start + chunk] = C @ np.linalg.solve(pencil, np.broadcast_to(
                B, (len(part),) + B.shape))
        return out

    def __eq__(self, other):
        return isinstance(other, LTIReceiver) and self.name == other.name and all(
            np.array_equal(getattr(self._ss, m), getattr(other._ss, m)) for m in "ABCD")

    def __hash__(self):
        return hash((self.name, self._names))

    def __repr__(self):
        return (f"LTIReceiver(name={self.name!r}, names={list(self._names)}, "
                f"states={self._ss.nstates})")


class ReceptanceReceiver(_Receiver):
    """A receiver known by measured receptance FRFs: coupled in Method I only.

    Parameters
    ----------
    f_hz : array_like, shape (nf,)
        Increasing frequencies of the measurement, Hz.
    receptance : array_like, complex, shape (nf, 3 N, 3 N)
        ``H[k, 3 i + a, 3 j + b]`` = displacement (m) at name ``i`` along
        global axis ``a`` per unit force (N) at name ``j`` along ``b``.
        Between the measured frequencies it is interpolated linearly (real
        and imaginary parts); outside their range it is refused.
    names : sequence of str
        The ``N`` names: mounts of the system are attachments, the others
        response points.
    name : str

    Examples
    --------
    >>> import numpy as np
    >>> import pt_active_mount as pam
    >>> f = np.linspace(1.0, 100.0, 100)
    >>> H = np.broadcast_to(np.eye(3) * 1e-7, (100, 3, 3)).astype(complex)
    >>> pam.ReceptanceReceiver(f, H, ["m1"]).receptance([10.5]).shape
    (1, 3, 3)
    """

    kind = "receptance"

    def __init__(self, f_hz, receptance, names, name: str = "receiver"):
        object.__setattr__(self, "name", identifier("receiver name", name))
        if isinstance(names, str) or not hasattr(names, "__iter__"):
            raise ModelTypeError(f"names = {names!r:.80}: must be a sequence of attachment/point "
                                 "names")
        names = tuple(names)
        for n in names:
            identifier("receiver point name", n)
        if len(set(names)) != len(names):
            raise ModelError(f"names = {list(names)}: must be unique")
        f = np.asarray(f_hz, dtype=float) if np.ndim(f_hz) == 1 else None
        if f is None or len(f) < 2 or not np.all(np.isfinite(f)) or np.any(np.diff(f) <= 0) \
                or f[0] < 0:
            raise ModelError(f"f_hz = {np.asarray(f_hz).tolist()!r:.80}: must be at least two "
                             "finite, increasing frequencies >= 0 Hz")
        H = np.asarray(receptance)
        if not np.issubdtype(H.dtype, np.number):
            raise ModelTypeError("receptance: must be a complex array")
        size = 3 * len(names)
        if H.shape != (len(f), size, size):
            raise ModelError(f"receptance: has shape {H.shape}; must be ({len(f)}, {size}, "
                             f"{size}) for {len(f)} frequencies and the names {list(names)} "
                             "(x, y, z each)")
        if not np.all(np.isfinite(H)):
            bad = np.argwhere(~np.isfinite(H))[0]
            raise ModelError(f"receptance[{bad[0]}, {bad[1]}, {bad[2]}] = {H[tuple(bad)]!r} at "
                             f"{f[bad[0]]:g} Hz: must be finite")
        f = np.array(f)
        f.setflags(write=False)
        matrix = np.array(H, dtype=complex)
        matrix.setflags(write=False)
        object.__setattr__(self, "f_hz", f)
        object.__setattr__(self, "_H", matrix)
        object.__setattr__(self, "_names", names)

    names = property(lambda self: self._names, doc="Every attachment and point.")
    matrix = property(lambda self: self._H, doc="The measured receptance, (nf, 3 N, 3 N).")
    split = LTIReceiver.split

    @classmethod
    def from_receiver(cls, receiver, f_hz, names=None) -> "ReceptanceReceiver":
        """The receptance of another receiver sampled on ``f_hz`` (a measurement's stand-in).

        Parameters
        ----------
        receiver : ModalReceiver or LTIReceiver
        f_hz : array_like
        names : sequence of str, optional
            Default: every name of ``receiver``.
        """
        names = list(receiver.names) if names is None else list(names)
        f = np.asarray(f_hz, dtype=float)
        return cls(f, receiver.receptance(f, names, names), names, receiver.name)

    def laplace_receptance(self, s, rows=None, columns=None) -> np.ndarray:
        """The measured receptance at ``s = j 2 pi f``, interpolated, shape (len(s), 3 R, 3 C).

        Parameters
        ----------
        s : array_like
            Purely imaginary complex frequencies, 1/s.
        rows, columns : sequence of str, optional
            Names (default every name).
        """
        rows = list(self._names) if rows is None else list(rows)
        columns = rows if columns is None else list(columns)
        f = np.atleast_1d(np.asarray(s, dtype=complex)).imag / (2 * np.pi)
        outside = (f < self.f_hz[0] * (1 - 1e-12)) | (f > self.f_hz[-1] * (1 + 1e-12))
        if np.any(outside):
            raise ModelError(f"receiver {self.name!r}: {float(f[outside][0]):g} Hz is outside "
                             f"its measured range {self.f_hz[0]:g}-{self.f_hz[-1]:g} Hz")
        index = {n: k for k, n in enumerate(self._names)}
        r = [3 * index[n] + a for n in rows for a in range(3)]
        c = [3 * index[n] + a for n in columns for a in range(3)]
        H = self._H[:, r][:, :, c]
        k = np.clip(np.searchsorted(self.f_hz, f) - 1, 0, len(self.f_hz) - 2)
        t = ((f - self.f_hz[k]) / (self.f_hz[k + 1] - self.f_hz[k]))[:, None, None]
        return (1 - t) * H[k] + t * H[k + 1]

    def __eq__(self, other):
        return isinstance(other, ReceptanceReceiver) and self.name == other.name and \
            self._names == other._names and np.array_equal(self.f_hz, other.f_hz) and \
            np.array_equal(self._H, other._H)

    def __hash__(self):
        return hash((self.name, self._names, len(self.f_hz)))

    def __repr__(self):
        return (f"ReceptanceReceiver(name={self.name!r}, names={list(self._names)}, "
                f"{self.f_hz[0]:g}-{self.f_hz[-1]:g} Hz, {len(self.f_hz)} frequencies)")
