"""The model as arrays: body mass and element slots of one system or of N design variants.

An `Assembly` is what every formulation and analysis computes from.  It holds,
for N variants at once (N = 1 for a `MountingSystem`), the body mass matrix,
the kinematics ``G`` of every element slot (Eqs. 16-22) and each element's
transfer-function data: K_TP(s) and K_TA(s) as polynomial coefficients and
their minimal realisation split into a polynomial part ``p0 + p1 s + p2 s^2``
and a strictly proper rest (`Element.realisation`).  The sweep builds an
assembly of many variants; `MountingSystem.assembly` is the single case, so
both go through the same formulas.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..errors import ModelError
from .body import AXES, DOF_NAMES

__all__ = ["Assembly", "SlotStack", "polynomial_values", "BASE_PORTS"]

#: Inputs every system has: the engine torque about the crank axis, then the
#: force and moment at the CG in the global frame.
_EXTERNAL_INPUTS = ("T", "Fx", "Fy", "Fz", "Mx", "My", "Mz")

#: Global axes of the motion of a mount's base attachment (``xb_<mount>_<axis>``).

#: Base-motion ports: displacement (m), and in the state space also velocity (m/s) and
#: acceleration (m/s^2), because an element's rate terms pass base rates straight through.
BASE_PORTS = ("xb", "vb", "ab")


def polynomial_values(coefficients: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Batched Horner evaluation: coefficients (n, d + 1) highest power first, s (f,) -> (n, f).

    Parameters
    ----------
    coefficients : ndarray, shape (n, d + 1)
        One polynomial per row, highest power first.
    s : ndarray, shape (f,)
        Where to evaluate (complex).

    Returns
    -------
    ndarray
        Complex, shape (n, f).

    See Also
    --------
    Assembly : whose element polynomials it evaluates

    Examples
    --------
    >>> import numpy as np
    >>> from pt_active_mount.core import polynomial_values
    >>> polynomial_values(np.array([[1.0, 2.0], [0.0, 3.0]]), np.array([0.0, 1.0]))
    array([[2.+0.j, 3.+0.j],
           [3.+0.j, 3.+0.j]])
    """
    coefficients = np.asarray(coefficients)
    result = np.zeros((coefficients.shape[0], np.size(s)), dtype=complex)
    for k in range(coefficients.shape[1]):  # loop over the polynomial degree only
        result = result * s[None, :] + coefficients[:, k, None]
    return result


def _padded(polynomials) -> np.ndarray:
    width = max(len(p) for p in polynomials)
    return np.array([np.concatenate([np.zeros(width - len(p)), p]) for p in polynomials])


def _stacked(arrays, index) -> np.ndarray:
    return np.stack([np.asarray(a) for a in arrays])[index]


@dataclass(frozen=True, eq=False)
class SlotStack:
    """One element slot (a mount's axis) across N variants, as arrays.

    Attributes
    ----------
    label : str
        ``<mount>_<axis>``, as in the signal names.
    mount, axis : str
    active : bool
        The element has an actuator path (input ``xa_<mount>``).
    kinematics : ndarray, shape (N, d)
        Row ``G_j`` of the mount's kinematics for this axis (Eq. 22), over
        every coordinate: the near end's body, minus the far end's (another
        body, or a receiver's modes); ``c_j = -G_j q``.
    direction : ndarray, shape (N, 3)
        The element's axis ``e_j`` in the global frame (a base moving along it
        compresses the element).
    numerator, denominator : ndarray, shape (N, d) or None
        K_TP(s), highest power first (leading zeros pad), ``None`` for a
        frequency-domain element (measured table, structural damping).
    actuator_numerator, actuator_denominator : ndarray or None
        K_TA(s) of an active element.
    polynomial : ndarray, shape (N, 3) or None
        ``p0, p1, p2`` of the realisation.
    A, B, C : ndarray or None
        The strictly proper rest: shapes (N, n, n), (N, n, 1 or 2), (N, 1, n).
    d_a : ndarray, shape (N,) or None
        Feedthrough of the actuator path.
    tables : tuple
        Frequency-domain elements (distinct), with ``table_index`` (N,) and
        ``table_factor`` (N,) choosing and scaling one per variant.

    Parameters
    ----------
    table_index, table_factor : ndarray, shape (N,) or None
        For a frequency-domain element: which of ``tables`` each variant holds, and its scale.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> slot = pam.example("park-singh-active").assembly().slots[-1]
    >>> slot.label, slot.active, slot.A.shape
    ('m4_z', False, (1, 0, 0))
    """

    label: str
    mount: str
    axis: str
    active: bool
    kinematics: np.ndarray
    direction: np.ndarray | None = None
    numerator: np.ndarray | None = None
    denominator: np.ndarray | None = None
    actuator_numerator: np.ndarray | None = None
    actuator_denominator: np.ndarray | None = None
    polynomial: np.ndarray | None = None
    A: np.ndarray | None = None
    B: np.ndarray | None = None
    C: np.ndarray | None = None
    d_a: np.ndarray | None = None
    tables: tuple = ()
    table_index: np.ndarray | None = None
    table_factor: np.ndarray | None = None

    @classmethod
    def from_elements(cls, label: str, mount: str, axis: str, kinematics, direction, elements,
                      index=None, factor=None) -> "SlotStack":
        """A slot whose variant ``i`` holds ``elements[index[i]]`` scaled by ``factor[i]``.

        ``factor`` scales the passive path K_TP (storage and loss together,
        the polynomial part and the remainder's input), never the actuator path.
        """
        kinematics = np.atleast_2d(np.asarray(kinematics, dtype=float))
        direction = np.broadcast_to(np.asarray(direction, dtype=float), (len(kinematics), 3))
        n = len(kinematics)
        index = np.zeros(n, int) if index is None else np.asarray(index)
        factor = np.ones(n) if factor is None else np.asarray(factor, dtype=float)
        kinds = {e.has_transfer_function for e in elements}
        if kinds == {False}:
            return cls(label, mount, axis, False, kinematics, direction, tables=tuple(elements),
                       table_index=index, table_factor=factor)
        if len(kinds) != 1:
            raise ModelError(f"element {label}: its variants mix transfer-function and "
                             "frequency-domain elements")
        active = {e.is_active for e in elements}
        if len(active) != 1:
            raise ModelError(f"element {label}: its variants mix active and passive elements")
        realisations = [e.realisation() for e in elements]
        if len({len(r.A) for r in realisations}) != 1:
            raise ModelError(f"element {label}: its order changes across the variants; sweep "
                             "within one element order")
        B = _stacked([r.B for r in realisations], index) * 1.0
        B[:, :, 0] *= factor[:, None]
        is_active = active.pop()
        actuator = {}
        if is_active:
            actuator = dict(
                actuator_numerator=_padded([e.actuator_numerator for e in elements])[index],
                actuator_denominator=_padded([e.actuator_denominator for e in elements])[index])
        return cls(label, mount, axis, is_active, kinematics, direction,
                   numerator=_padded([e.numerator for e in elements])[index] * factor[:, None],
                   denominator=_padded([e.denominator for e in elements])[index],
                   polynomial=_stacked([r.polynomial for r in realisations], index)
                   * factor[:, None],
                   A=_stacked([r.A for r in realisations], index), B=B,
                   C=_stacked([r.C for r in realisations], index),
                   d_a=_stacked([r.d_a for r in realisations], index), **actuator)

    @classmethod
    def from_polynomials(cls, label: str, mount: str, axis: str, kinematics, direction,
                         numerator) -> "SlotStack":
        """A slot whose K(s) is a polynomial of degree <= 2 per variant (no internal states).

        ``numerator`` (N, 3) holds ``p2, p1, p0`` (highest first), e.g. the
        coefficients of `Rubber.coefficients` for many ``k``, ``c`` at once.
        """
        kinematics = np.atleast_2d(np.asarray(kinematics, dtype=float))
        numerator = np.asarray(numerator, dtype=float).reshape(len(kinematics), 3)
        n = len(kinematics)
        direction = np.broadcast_to(np.asarray(direction, dtype=float), (n, 3))
        return cls(label, mount, axis, False, kinematics, direction, numerator=numerator,
                   denominator=np.ones((n, 1)), polynomial=numerator[:, ::-1].copy(),
                   A=np.zeros((n, 0, 0)), B=np.zeros((n, 0, 1)), C=np.zeros((n, 1, 0)),
                   d_a=np.zeros(n))

    @property
    def has_transfer_function(self) -> bool:
        """Whether the element has a rational K(s) (else it is a frequency-domain table)."""
        return self.numerator is not None

    @property
    def order(self) -> int:
        """Number of internal states of the element."""
        return 0 if self.A is None else self.A.shape[1]

    def stiffness(self, s) -> np.ndarray:
        """K_TP(s) of every variant, shape (N, len(s))."""
        s = np.atleast_1d(np.asarray(s, dtype=complex))
        if self.has_transfer_function:
            return polynomial_values(self.numerator, s) / polynomial_values(self.denominator, s)
        values = np.stack([e.laplace_stiffness(s) for e in self.tables])
        return self.table_factor[:, None] * values[self.table_index]

    def actuator_stiffness(self, s) -> np.ndarray:
        """K_TA(s) of every variant, shape (N, len(s)) (zero for a passive element)."""
        s = np.atleast_1d(np.asarray(s, dtype=complex))
        if not self.active:
            return np.zeros((len(self.kinematics), s.size), dtype=complex)
        return (polynomial_values(self.actuator_numerator, s)
                / polynomial_values(self.actuator_denominator, s))

    def static_stiffness(self) -> np.ndarray:
        """K(0) of every variant, shape (N,); a table must state its static rate."""
        if self.has_transfer_function:
            return self.numerator[:, -1] / self.denominator[:, -1]
        statics = [e.static_stiffness for e in self.tables]
        if any(v is None for v in statics):
            raise ModelError(f"element {self.label} is a measured table without "
                             "static_stiffness; its lowest point is not K(0), so give the "
                             "static rate")
        return self.table_factor * np.array(statics, dtype=float)[self.table_index]


def _frozen(array: np.ndarray) -> np.ndarray:
    array.flags.writeable = False
    return array


@dataclass(frozen=True, eq=False)
class Assembly:
    """Body mass and element slots of N variants: the arrays every formulation uses.

    The coordinates are the body's ``q`` (6) and, with a flexible receiver,
    its modal coordinates after them: ``d`` in all (`dof`).

    Attributes
    ----------
    mass : ndarray, shape (N, d, d)
        Mass matrices of the coordinates (without the mass-like ``s^2`` terms
        of the elements): the body's, and unit modal masses.
    slots : tuple of SlotStack
        The element slots, in mount then axis order (as `MountingSystem.element_slots`).
    load_matrix : ndarray, shape (d, loads)
        Generalised force per unit of each of ``load_names``: ``T, Fx, Fy, Fz,
        Mx, My, Mz`` (the torque acts about the crank axis), then forces at a
        receiver's named points.
    point_matrix : ndarray, shape (P, d)
        The displacement outputs after the forces, per unit coordinate: the
        named body points (Eq. 16), then the receiver's attachments and points.
    actuators : tuple of str
        Mounts with an actuator, in input order (``xa_<mount>``).
    structural_stiffness, structural_damping : ndarray, shape (N, d, d) or None
        Stiffness and damping that are not mount elements: a receiver's
        modal ``w^2`` and ``2 zeta w``; ``None`` on the rigid ground.
    coordinates : tuple of str
        Names of the ``d`` coordinates.
    grounded : tuple of str or None
        The mounts whose base is the ground (base-motion inputs); ``None``: all.
    load_names : tuple of str
        The load inputs, the columns of ``load_matrix``.
    rigid : int or None
        How many coordinates are rigid-body ones (6 per body; a receiver's
        modal coordinates follow them); ``None``: all.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> assembly = pam.example("park-singh-passive").assembly()
    >>> assembly.count, len(assembly.slots), assembly.kinematics.shape
    (1, 12, (1, 12, 6))
    """

    mass: np.ndarray
    slots: tuple
    load_matrix: np.ndarray
    point_matrix: np.ndarray
    actuators: tuple
    structural_stiffness: np.ndarray | None = None
    structural_damping: np.ndarray | None = None
    coordinates: tuple = DOF_NAMES
    grounded: tuple | None = None
    load_names: tuple = _EXTERNAL_INPUTS
    rigid: int | None = None

    @property
    def count(self) -> int:
        """N, the number of variants."""
        return len(self.mass)

    @property
    def dof(self) -> int:
        """d, the number of coordinates (6 on the rigid ground)."""
        return self.mass.shape[-1]

    @property
    def rigid_coordinates(self) -> int:
        """The number of rigid-body coordinates (the first ones; `dof` without a receiver)."""
        return self.dof if self.rigid is None else self.rigid

    def structural(self) -> tuple[np.ndarray, np.ndarray]:
        """``structural_stiffness`` and ``structural_damping``, zeros where there are none."""
        zero = np.zeros((self.count, self.dof, self.dof))
        return (zero if self.structural_stiffness is None else self.structural_stiffness,
                zero if self.structural_damping is None else self.structural_damping)

    @cached_property
    def kinematics(self) -> np.ndarray:
        """``G`` of every slot, shape (N, slots, 6) (read-only: the assembly is shared)."""
        return _frozen(np.stack([slot.kinematics for slot in self.slots], axis=1))

    @cached_property
    def base_inputs(self) -> tuple:
        """``xb_<mount>_<x|y|z>`` of every mount, in mount order: the base-motion inputs."""
        mounts = [m for m in dict.fromkeys(slot.mount for slot in self.slots)
                  if self.grounded is None or m in self.grounded]
        return tuple(f"xb_{mount}_{axis}" for mount in mounts for axis in AXES)

    def base_weights(self, inputs, port: str = "xb") -> np.ndarray:
        """Compression of every slot per unit of each input, shape (N, slots, len(inputs)).

        A base displacement ``x_b`` of a mount's attachment (global axes)
        compresses its element ``j`` by ``e_j . x_b``, ``e_j`` being the
        element's axis in the global frame (``direction``):
        ``c_j = -G_j q + e_j . x_b``.  Inputs
        that are not ``<port>_<mount>_<axis>`` get zero columns.

        Parameters
        ----------
        inputs : sequence of str
            Input names.
        port : {"xb", "vb", "ab"}
            Which base port the names are read as (the weights are the same).

        Examples
        --------
        >>> import pt_active_mount as pam
        >>> assembly = pam.example("park-singh-passive").assembly()
        >>> assembly.base_weights(["T", "xb_m1_z"])[0, :3].tolist()
        [[0.0, 0.0], [0.0, 0.0], [0.0, 1.0]]
        """
        weights = np.zeros((self.count, len(self.slots), len(inputs)))
        column = {name.replace("xb_", f"{port}_", 1): k for k, name in enumerate(self.base_inputs)}
        for k, name in enumerate(inputs):
            if name not in column:
                continue
            mount, axis = name[len(port) + 1:].rsplit("_", 1)
            a = AXES.index(axis)
            for j, slot in enumerate(self.slots):
                if slot.mount == mount:
                    weights[:, j, k] = slot.direction[:, a]
        return weights

    @property
    def has_transfer_functions(self) -> bool:
        """Every element has a rational K(s) (modes and state space exist)."""
        return all(slot.has_transfer_function for slot in self.slots)

    def weighted_sum(self, weights) -> np.ndarray:
        """``sum_j w_j G_j^T G_j`` for weights (N, slots) or (N, slots, f) -> (N, [f,] 6, 6).

        The one assembly of slot quantities into 6x6 matrices (Eq. 3), as a
        matrix product with the slots' outer products ``G_j^T G_j``.

        Parameters
        ----------
        weights : ndarray
            Per-slot weights, shape (N, slots) or (N, slots, f).
        """
        weights = np.asarray(weights)
        G = self.kinematics
        if weights.ndim == 2:  # G^T diag(w) G: no outer products for one weight per slot
            return (np.swapaxes(G, 1, 2) * weights[:, None, :]) @ G
        if weights.shape[2] <= 4:  # a few weights per slot: the same, stacked
            return (np.swapaxes(G, 1, 2)[:, None] * np.swapaxes(weights, 1, 2)[:, :, None, :]) \
                @ G[:, None]
        outer, d = self.outer_products, self.dof
        return (np.swapaxes(weights, 1, 2) @ outer).reshape(weights.shape[0], -1, d, d)

    @cached_property
    def outer_products(self) -> np.ndarray:
        """``G_j^T G_j`` of every slot, flattened: shape (N, slots, d^2)."""
        G = self.kinematics
        return _frozen((G[:, :, :, None] * G[:, :, None, :]).reshape(G.shape[0], G.shape[1], -1))

    def polynomial_matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Stiffness, damping and mass of the elements' polynomial parts, (N, d, d) each.

        The structural (receiver) stiffness and damping are included: these
        are the matrices that multiply ``q``, ``q'`` and ``q''`` directly.
        """
        p = np.stack([slot.polynomial for slot in self.slots], axis=1)  # (N, slots, 3)
        stiffness, damping = self.structural()
        k, c, m = np.moveaxis(self.weighted_sum(p), 1, 0)
        return k + stiffness, c + damping, m

    def stiffness_values(self, s) -> np.ndarray:
        """K_TP(s) of every slot, shape (N, slots, len(s))."""
        return np.stack([slot.stiffness(s) for slot in self.slots], axis=1)

    def stiffness_matrix(self, s) -> np.ndarray:
        """``K(s) = sum_j G_j^T K_j(s) G_j`` (Eq. 3) plus the structural part, (N, len(s), d, d)."""
        s = np.atleast_1d(np.asarray(s, dtype=complex))
        stiffness, damping = self.structural()
        return self.weighted_sum(self.stiffness_values(s)) + stiffness[:, None] + \
            damping[:, None] * s[None, :, None, None]

    def static_stiffness(self) -> np.ndarray:
        """``K(0)``, shape (N, d, d), the structural stiffness included."""
        return self.weighted_sum(np.stack([slot.static_stiffness() for slot in self.slots],
                                          axis=1)) + self.structural()[0]

    def added_mass(self) -> np.ndarray:
        """Mass added by the elements' ``s^2`` terms, shape (N, d, d)."""
        return self.weighted_sum(np.stack([slot.polynomial[:, 2] for slot in self.slots], axis=1))
