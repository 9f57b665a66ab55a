"""The extended second-order system (paper Eq. 27) and its symmetric first-order form (Eq. 30).

``M_e q_e'' + C_e q_e' + K_e q_e = f_e`` with ``q_e = [q, f_1, ..., f_n]``: the
force of every element whose K_TP(s) has a non-constant denominator becomes a
coordinate.  `extended_matrices_batch` builds it for N variants of an
`Assembly`; `extended_matrices` is the single-system case.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import scipy.linalg

from ..errors import ModelError
from ..model.assembly import Assembly
from ..model.system import require_system

__all__ = ["ExtendedMatrices", "extended_matrices", "extended_matrices_batch"]


class ExtendedMatrices(NamedTuple):
    """The extended second-order system of Eq. (27): ``M_e q_e'' + C_e q_e' + K_e q_e = f_e``.

    ``q_e = [q, f_1, ..., f_n]`` where ``f_j`` is the force (N) of each element
    whose K_TP(s) has a non-constant denominator (``coordinates`` names them
    ``f_<mount>_<axis>``).

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> extended = pam.core.extended_matrices(pam.example("park-singh-active"))
    >>> extended.M.shape, extended.coordinates[-1]
    ((7, 7), 'f_m1_z')
    """

    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    coordinates: tuple
    dof: int = 6

    def duncan_form(self) -> tuple[np.ndarray, np.ndarray]:
        """The symmetric-structure first-order matrices of Eq. (30): ``A``, ``B``."""
        n = len(self.M)
        zero = np.zeros((n, n))
        return np.block([[self.M, zero], [zero, -self.K]]), np.block([[self.C, self.K],
                                                                      [self.K, zero]])

    def eigenvalues(self) -> np.ndarray:
        """Finite eigenvalues of ``lambda A U + B U = 0`` (Eq. 31) with the Duncan form, by modulus.

        Before the QZ step the problem is balanced, which leaves the eigenvalues
        unchanged: time is scaled by the body's stiffness-to-mass frequency, the
        force coordinates by the body stiffness, and each element row by its
        largest entry.  The body stiffness is the powertrain's static one, with
        every force coordinate condensed out (``K_qq - K_qf K_ff^-1 K_fq``):
        when every element is dynamic, ``K_qq`` alone is zero.
        """
        d = self.dof
        stiffness = _static_stiffness_scale(self.K, d)
        omega = np.sqrt(stiffness / np.abs(np.diag(self.M)[:6]).max())
        M, C, K = self.M * omega**2, self.C * omega, self.K.copy()
        force_scale = stiffness
        M[:, d:] *= force_scale
        C[:, d:] *= force_scale
        K[:, d:] *= force_scale
        rows = np.max(np.abs(np.stack([M[d:], C[d:], K[d:]])), axis=(0, 2))
        for matrix in (M, C, K):
            matrix[d:] /= rows[:, None]
        A, B = ExtendedMatrices(M, C, K, self.coordinates, d).duncan_form()
        values = scipy.linalg.eigvals(-B, A) * omega
        finite = values[np.isfinite(values)]
        # det(lambda^2 M_e + lambda C_e + K_e) has degree 2 d + sum of the element
        # denominator orders; a singular M_e (first-order denominators) adds infinite
        # eigenvalues that can come out as huge finite numbers, so keep that many
        orders = sum(2 if self.M[j, j] != 0.0 else 1 for j in range(d, len(self.M)))
        return finite[np.argsort(np.abs(finite))][:2 * d + orders]


def _static_stiffness_scale(K: np.ndarray, d: int) -> float:
    """The largest entry of the powertrain's static stiffness, the force coordinates condensed out.

    ``K_ff`` is diagonal (each element's ``beta(0)``); an element whose
    ``beta(0)`` is zero (a force that needs motion to build up) is left out of
    the condensation.  Falls back to the largest entry of ``K`` if the
    condensed stiffness vanishes.
    """
    static = K[:d, :d].copy()
    beta0 = np.diag(K)[d:]
    kept = beta0 != 0.0
    if kept.any():
        static -= K[:d, d:][:, kept] @ (K[d:, :d][kept] / beta0[kept, None])
    scale = np.abs(static[:6, :6]).max()
    if not np.isfinite(scale) or scale == 0.0:
        scale = np.abs(K).max()
    return float(scale) if np.isfinite(scale) and scale > 0.0 else 1.0


def extended_matrices_batch(assembly: Assembly) -> tuple:
    """``M_e, C_e, K_e`` of Eq. (27) for every variant, shapes (N, n, n), and the coordinate slots.

    Parameters
    ----------
    assembly : Assembly
        Every K_TP(s) at most second order over second order.

    Returns
    -------
    M, C, K : ndarray
    dynamic : list of SlotStack
        The slots whose force is a coordinate, in order.

    See Also
    --------
    extended_matrices : one system

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> M, C, K, dynamic = pam.core.extended_matrices_batch(pam.example("park-singh-active").assembly())
    >>> M.shape, [slot.label for slot in dynamic]
    ((1, 7, 7), ['m1_z'])
    """
    for slot in assembly.slots:
        if not slot.has_transfer_function:
            raise ModelError(f"extended_matrices() needs transfer-function elements, but "
                             f"{slot.label} is frequency-domain only")
        num, den = slot.numerator.shape[1], slot.denominator.shape[1]
        if num > 3 or den > 3:
            raise ModelError(f"element {slot.label}: K_TP(s) has numerator order {num - 1} and "
                             f"denominator order {den - 1}; the extended form of Eq. (27) needs "
                             "at most 2 over 2 (use first_order_form() or state_space())")
    dynamic = [slot for slot in assembly.slots if slot.denominator.shape[1] > 1]
    count, d = assembly.count, assembly.dof
    n = d + len(dynamic)
    M, C, K = np.zeros((count, n, n)), np.zeros((count, n, n)), np.zeros((count, n, n))
    M[:, :d, :d] = assembly.mass
    K[:, :d, :d], C[:, :d, :d] = assembly.structural()
    for slot in assembly.slots:
        num = np.zeros((count, 3))
        num[:, 3 - slot.numerator.shape[1]:] = slot.numerator
        den = np.zeros((count, 3))
        den[:, 3 - slot.denominator.shape[1]:] = slot.denominator
        G = slot.kinematics
        if slot not in dynamic:
            outer = np.einsum("ni,nj->nij", G, G) / den[:, 2, None, None]
            for matrix, k in ((M, 0), (C, 1), (K, 2)):
                matrix[:, :d, :d] += num[:, k, None, None] * outer
            continue
        j = d + dynamic.index(slot)
        # body: -G^T f_j; element: beta(s) f_j + alpha(s) G q = 0 since c = -G q
        K[:, :d, j] = -G
        for matrix, k in ((M, 0), (C, 1), (K, 2)):
            matrix[:, j, :d] = num[:, k, None] * G
            matrix[:, j, j] = den[:, k]
    return M, C, K, dynamic


def extended_matrices(system) -> ExtendedMatrices:
    """The extended matrices ``M_e, C_e, K_e`` of Eq. (27) of a system.

    Elements with a constant denominator go straight into ``M, C, K``; every
    other element adds its force as a coordinate.  Requires every K_TP(s) to
    be at most second order over second order (else use `first_order_form`).

    Parameters
    ----------
    system : MountingSystem

    Returns
    -------
    ExtendedMatrices
        ``M_e``, ``C_e``, ``K_e`` and the coordinate names.

    See Also
    --------
    extended_matrices_batch : batched
    first_order_form : the same system in first order

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> pam.core.extended_matrices(pam.example("park-singh-passive")).M.shape
    (6, 6)
    """
    require_system(system)
    system.require_transfer_functions("extended_matrices()")
    system.require_coordinates("extended_matrices()")
    assembly = system.assembly()
    M, C, K, dynamic = extended_matrices_batch(assembly)
    return ExtendedMatrices(M[0], C[0], K[0], assembly.coordinates
                            + tuple(f"f_{s.label}" for s in dynamic), assembly.dof)
