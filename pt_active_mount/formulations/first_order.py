"""The first-order form ``A p' + B p = g u`` (paper Eq. 28), for elements of any order.

The state is ``p = [q', q, xi]``: body velocities, body coordinates and the
internal states of the mount elements.  `first_order_matrices` builds it for
N variants at once from an `Assembly`; `first_order_form` is the single-system
case with the signal names.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..model.assembly import Assembly
from ..model.system import require_system

__all__ = ["FirstOrderForm", "first_order_form", "first_order_matrices", "first_order_ports",
           "first_order_base_ports", "proper_base_inputs"]


class FirstOrderForm(NamedTuple):
    """``A dp/dt + B p = input_matrix @ u`` (Eq. 28), for every element order.

    The state is ``p = [dq/dt, q, xi]``: body velocities, body coordinates
    and the internal states of the mount elements (``state_names``); ``u`` is
    ordered as `MountingSystem.input_names`.  The outputs of
    `MountingSystem.output_names` are
    ``y = output_matrix @ p + output_rate_matrix @ dp/dt + feedthrough @ u``
    (the rate term carries the force of mass-like ``s^2`` element terms).

    Base motion ``x_b`` (`MountingSystem.base_input_names`) enters with its
    rates, because an element's polynomial part ``p0 + p1 s + p2 s^2`` acts on
    the compression ``c = -G q + e . x_b``:
    ``A p' + B p = g_0 x_b + g_1 x_b' + g_2 x_b''`` and
    ``y = ... + D_0 x_b + D_1 x_b' + D_2 x_b''``, with ``g_k`` =
    ``base_input_matrices[k]`` and ``D_k`` = ``base_feedthrough[k]``.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> form = pam.core.first_order_form(pam.example("park-singh-active"))
    >>> form.A.shape, form.state_names[:2]
    ((14, 14), ('vx', 'vy'))
    """

    A: np.ndarray
    B: np.ndarray
    input_matrix: np.ndarray
    state_names: tuple
    output_matrix: np.ndarray
    output_rate_matrix: np.ndarray
    feedthrough: np.ndarray
    base_input_matrices: np.ndarray = np.zeros((3, 0, 0))
    base_feedthrough: np.ndarray = np.zeros((3, 0, 0))


def _blocks(assembly: Assembly) -> list:
    sizes = [slot.order for slot in assembly.slots]
    starts = 2 * assembly.dof + np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(int)
    return [slice(int(a), int(a) + n) for a, n in zip(starts, sizes)]


def first_order_matrices(assembly: Assembly) -> tuple[np.ndarray, np.ndarray]:
    """``A`` and ``B`` of Eq. (28) for every variant of an assembly, shapes (N, n, n).

    ``A = diag(M + M_added, I, I)``; ``B`` couples the body to the mount
    states: the polynomial parts ``p0 + p1 s`` of the elements act on ``q``
    directly, the strictly proper rests through their states ``xi``.

    Parameters
    ----------
    assembly : Assembly
        From `MountingSystem.assembly` or a sweep; transfer-function elements only.

    Returns
    -------
    tuple of ndarray
        ``(A, B)``, each of shape (N, n, n).

    See Also
    --------
    first_order_ports : the input and output matrices
    first_order_form : one system

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> A, B = pam.core.first_order_matrices(pam.example("park-singh-active").assembly())
    >>> A.shape, B.shape
    ((1, 14, 14), (1, 14, 14))
    """
    count, d = assembly.count, assembly.dof
    blocks = _blocks(assembly)
    n = 2 * d + sum(slot.order for slot in assembly.slots)
    stiffness, damping, added = assembly.polynomial_matrices()
    A = np.zeros((count, n, n))
    A[:, :d, :d] = assembly.mass + added
    A[:, d:, d:] = np.eye(n - d)
    B = np.zeros((count, n, n))
    B[:, :d, :d] = damping
    B[:, :d, d:2 * d] = stiffness
    B[:, d:2 * d, :d] = -np.eye(d)
    for slot, block in zip(assembly.slots, blocks):
        if not slot.order:
            continue
        # F_T = ... + C xi acts on the body as -G^T F_T; dxi/dt = A xi + B c with c = -G q
        B[:, :d, block] = -np.einsum("ni,nj->nij", slot.kinematics, slot.C[:, 0, :])
        B[:, block, d:2 * d] = np.einsum("ni,nj->nij", slot.B[:, :, 0], slot.kinematics)
        B[:, block, block] = -slot.A
    return A, B


def first_order_ports(assembly: Assembly) -> tuple:
    """Input and output matrices of Eq. (28) for every variant: ``g, C, E, D``.

    Inputs are ``T, Fx..Mz, xa_<mount>`` (in ``Assembly.actuators`` order);
    outputs are ``q``, the element forces and the named points, with
    ``y = C p + E p' + D u``.

    Parameters
    ----------
    assembly : Assembly

    Returns
    -------
    tuple of ndarray
        ``(g, C, E, D)`` stacked over the variants.

    See Also
    --------
    first_order_matrices : ``A`` and ``B``
    first_order_base_ports : the base-motion ports

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> g, C, E, D = pam.core.first_order_ports(pam.example("park-singh-active").assembly())
    >>> g.shape, C.shape
    ((1, 14, 8), (1, 18, 14))
    """
    count, d = assembly.count, assembly.dof
    blocks = _blocks(assembly)
    n = 2 * d + sum(slot.order for slot in assembly.slots)
    n_in = len(assembly.load_names) + len(assembly.actuators)
    n_slots = len(assembly.slots)
    P = assembly.point_matrix
    n_out = 6 + n_slots + len(P)
    g = np.zeros((count, n, n_in))
    g[:, :d, :len(assembly.load_names)] = assembly.load_matrix
    C = np.zeros((count, n_out, n))
    C[:, :6, d:d + 6] = np.eye(6)
    C[:, 6 + n_slots:, d:2 * d] = P
    E = np.zeros((count, n_out, n))
    D = np.zeros((count, n_out, n_in))
    for j, (slot, block) in enumerate(zip(assembly.slots, blocks)):
        G, p = slot.kinematics, slot.polynomial
        # F_T = p0 c + p1 c' + p2 c'' + C xi + d_a x_A with c = -G q
        C[:, 6 + j, :d] = -p[:, 1, None] * G
        C[:, 6 + j, d:2 * d] = -p[:, 0, None] * G
        C[:, 6 + j, block] = slot.C[:, 0, :]
        E[:, 6 + j, :d] = -p[:, 2, None] * G
        if slot.active:
            column = len(assembly.load_names) + assembly.actuators.index(slot.mount)
            g[:, :d, column] = G * slot.d_a[:, None]
            g[:, block, column] = slot.B[:, :, 1]
            D[:, 6 + j, column] = slot.d_a
    return g, C, E, D


def first_order_base_ports(assembly: Assembly) -> tuple[np.ndarray, np.ndarray]:
    """Base-motion input and feedthrough matrices of Eq. (28) for every variant.

    Columns are `Assembly.base_inputs`.  With ``w_j = e_j . x_b`` the
    compression of element ``j`` by base motion, the element force gains
    ``p0 w + p1 w' + p2 w''`` (it acts on the body as ``G_j^T`` of it) and the
    element states are driven by ``B_j w``.

    Parameters
    ----------
    assembly : Assembly

    Returns
    -------
    g : ndarray, shape (3, N, n, inputs)
        ``g_0, g_1, g_2``: the state equation's terms in ``x_b, x_b', x_b''``.
    D : ndarray, shape (3, N, outputs, inputs)
        The same for the outputs (the element forces).

    See Also
    --------
    first_order_ports : the load ports

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> g, D = pam.core.first_order_base_ports(pam.example("park-singh-active").assembly())
    >>> g.shape, D.shape
    ((3, 1, 14, 12), (3, 1, 18, 12))
    """
    count, d = assembly.count, assembly.dof
    blocks = _blocks(assembly)
    n = 2 * d + sum(slot.order for slot in assembly.slots)
    n_slots = len(assembly.slots)
    n_out = 6 + n_slots + len(assembly.point_matrix)
    inputs = assembly.base_inputs
    weights = assembly.base_weights(inputs)                            # (N, slots, inputs)
    g = np.zeros((3, count, n, len(inputs)))
    D = np.zeros((3, count, n_out, len(inputs)))
    for j, (slot, block) in enumerate(zip(assembly.slots, blocks)):
        w = weights[:, j, :]                                           # (N, inputs)
        for k in range(3):
            g[k, :, :d] += slot.kinematics[:, :, None] * (slot.polynomial[:, k, None, None]
                                                          * w[:, None, :])
            D[k, :, 6 + j] = slot.polynomial[:, k, None] * w
        g[0, :, block] += slot.B[:, :, :1] * w[:, None, :]
    return g, D


def proper_base_inputs(form: FirstOrderForm) -> tuple[np.ndarray, np.ndarray]:
    """Base motion as a constant input plus a polynomial feedthrough (for the modal expansion).

    With ``X = (s A + B)^-1``, ``s X = A^-1 - X B A^-1`` turns
    ``X (g_0 + s g_1 + s^2 g_2)`` into ``X h + P_0 + s P_1`` with
    ``h = g_0 - B A^-1 g_1 + (B A^-1)^2 g_2``, ``P_0 = A^-1 g_1 - A^-1 B A^-1 g_2``
    and ``P_1 = A^-1 g_2``, so the output
    ``y = (C + s E) X h + d_0 + s d_1 + s^2 d_2`` is the modal response to a
    constant input ``h`` plus a polynomial in ``s`` (the dashpot's direct
    force ``p1 s x_b`` makes it improper: the force of a damper on a moving
    base has no state-space form with a displacement input alone).

    Parameters
    ----------
    form : FirstOrderForm

    Returns
    -------
    h : ndarray, shape (n, inputs)
    d : ndarray, shape (3, outputs, inputs)
        ``d_0, d_1, d_2``.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> h, d = proper_base_inputs(pam.core.first_order_form(pam.example("park-singh-passive")))
    >>> h.shape, d.shape
    ((12, 12), (3, 18, 12))
    """
    g0, g1, g2 = form.base_input_matrices
    D0, D1, D2 = form.base_feedthrough
    BA = form.B @ np.linalg.inv(form.A)
    h = g0 - BA @ g1 + BA @ (BA @ g2)
    P1 = np.linalg.solve(form.A, g2)
    P0 = np.linalg.solve(form.A, g1) - np.linalg.solve(form.A, form.B @ P1)
    C, E = form.output_matrix, form.output_rate_matrix
    return h, np.stack([C @ P0 + D0, C @ P1 + E @ P0 + D1, E @ P1 + D2])


def first_order_form(system) -> FirstOrderForm:
    """The first-order form ``A p' + B p = g`` (Eq. 28) of a system, with its state names.

    ``A = diag(M + M_added, I, I)`` and ``p = [q', q, xi]`` with the element
    states of `state_space`; ``g = input_matrix @ u``.  Computed once per
    system; the arrays are read-only.

    Parameters
    ----------
    system : MountingSystem
        With transfer-function elements only.

    Returns
    -------
    FirstOrderForm
        ``A``, ``B``, the ports ``g, C, E, D`` and the state names; cached read-only.

    See Also
    --------
    first_order_matrices : the batched kernel
    solve_modes : the eigensolution of this form

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> form = pam.core.first_order_form(pam.example("park-singh-passive"))
    >>> form.state_names[6:8], form.B.shape
    (('x', 'y'), (12, 12))
    """
    require_system(system)
    def build(system):
        system.require_transfer_functions("first_order_form()")
        system.require_coordinates("first_order_form()")
        assembly = system.assembly()
        A, B = first_order_matrices(assembly)
        g, C, E, D = first_order_ports(assembly)
        base_g, base_D = first_order_base_ports(assembly)
        names = [f"v{c}" for c in assembly.coordinates] + list(assembly.coordinates)
        for slot in assembly.slots:
            names += [f"{slot.label}_xi{k}" for k in range(slot.order)]
        arrays = [A[0], B[0], g[0], C[0], E[0], D[0], base_g[:, 0], base_D[:, 0]]
        for array in arrays:
            array.setflags(write=False)
        A, B, g, C, E, D, base_g, base_D = arrays
        return FirstOrderForm(A, B, g, tuple(names), C, E, D, base_g, base_D)
    return system.cached("first_order_form", build)
