"""What the mount bases attach to when it is not the rigid ground: a flexible receiver.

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

from dataclasses import dataclass, field

import numpy as np

from ..errors import ModelError, ModelTypeError
from ..validation import identifier

__all__ = ["ModalReceiver", "RECEIVER_AXES"]

#: Axes of a receiver's displacement at an attachment or point (global frame).
RECEIVER_AXES = ("x", "y", "z")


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


@dataclass(frozen=True, eq=False)
class ModalReceiver:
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
            raise ModelError(f"damping_ratios[{k}] = {float(damping[k])!r}: must be in [0, 1) (negative "
                             "modal damping is not a passive body)")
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

    def modal_stiffness(self) -> np.ndarray:
        """``w_r^2`` (1/s^2; per unit modal mass), shape (n_modes,)."""
        return (2 * np.pi * np.array(self.frequencies_hz)) ** 2

    def modal_damping(self) -> np.ndarray:
        """``2 zeta_r w_r`` (1/s), shape (n_modes,)."""
        return 2 * np.array(self.damping_ratios) * 2 * np.pi * np.array(self.frequencies_hz)

    def output_names(self) -> tuple:
        """``b_<mount>_<axis>`` for every attachment, then ``b_<point>_<axis>``."""
        return tuple(f"b_{name}_{axis}" for name in list(self.shapes) + list(self.points)
                     for axis in RECEIVER_AXES)

    def output_matrix(self) -> np.ndarray:
        """Rows of `output_names`: displacement per unit modal coordinate, shape (3 P, n_modes)."""
        return np.vstack([self.shapes[n] for n in self.shapes]
                         + [self.points[n] for n in self.points])

    def receptance(self, s, names=None) -> np.ndarray:
        """The free receiver's receptance between attachments/points, shape (len(s), 3 P, 3 P).

        ``H(s) = sum_r phi_r phi_r^T / (s^2 + 2 zeta_r w_r s + w_r^2)``, rows and
        columns ``b_<name>_<axis>`` of ``names`` (default every attachment).

        Parameters
        ----------
        s : array_like
            Complex frequencies, 1/s.
        names : sequence of str, optional
            Attachment or point names.
        """
        names = list(self.shapes) if names is None else list(names)
        table = {**self.shapes, **self.points}
        unknown = [n for n in names if n not in table]
        if unknown:
            raise ModelError(f"names {unknown}: not attachments or points of receiver "
                             f"{self.name!r}; it has {list(table)}")
        phi = np.vstack([table[n] for n in names])                       # (3P, r)
        s = np.atleast_1d(np.asarray(s, dtype=complex))
        modal = 1.0 / (s[:, None] ** 2 + self.modal_damping() * s[:, None]
                       + self.modal_stiffness())                         # (f, r)
        return np.einsum("ir,fr,jr->fij", phi, modal, phi)
