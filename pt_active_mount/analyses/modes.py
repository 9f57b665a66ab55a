"""Complex (Eqs. 31-32) and real eigensolutions, with kinetic-energy distributions."""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import scipy.linalg

from ..errors import ModelError
from ..formulations.first_order import first_order_form
from ..model.body import DOF_NAMES
from ..model.system import require_system
from ..results import Result, Table
from ..validation import real_number
from ._plausibility import damping_judgements, warn

__all__ = ["Mode", "ModeSet", "ModalSolution", "solve_modes", "complex_modes", "real_modes",
           "kinetic_energy_fractions"]

#: A DOF is *dominant* in a mode when it holds at least this fraction of the kinetic energy.
_DOMINANT_FRACTION = 0.2

# eigenvalues closer than this (relative) are treated as one repeated eigenvalue
_REPEATED = 1e-9


@dataclass(frozen=True)
class Mode:
    """One mode: a complex-conjugate eigenvalue pair (or one real eigenvalue).

    Attributes
    ----------
    eigenvalue : complex
        ``lambda`` with ``Im >= 0`` (1/s).
    frequency_hz : float
        ``|lambda| / 2 pi``.
    damping_ratio : float
        ``-Re(lambda) / |lambda|`` (a fraction; 0 for real modes).
    kind : str
        ``"body"``, ``"receiver"`` or ``"mount"`` (see `complex_modes`).
    kinetic_energy : ndarray, shape (d,)
        Fractions of the kinetic energy in each coordinate (x, y, z, rx, ry,
        rz, then a receiver's modal coordinates); sum 1.
    dominant : tuple of str
        Coordinates holding at least 20 % of the energy, largest first.
    shape : ndarray, shape (d,)
        Right mode shape ``u`` (the coordinates), scaled so that its largest
        component is 1.
    left_shape : ndarray, shape (d,)
        Adjoint (left) mode shape ``v``, scaled likewise.
    body_participation : float
        Share of the structural states (coordinates and their rates) in the
        mode (participation factors; 1 for a pure body mode, 0 for a pure
        mount mode).
    coordinates : tuple of str
        Names of the entries of ``kinetic_energy`` and ``shape``.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> mode = pam.complex_modes(pam.example("park-singh-passive"))[2]
    >>> mode.kind, mode.dominant
    ('body', ('z',))
    """

    eigenvalue: complex
    frequency_hz: float
    damping_ratio: float
    kind: str
    kinetic_energy: np.ndarray
    dominant: tuple
    shape: np.ndarray
    left_shape: np.ndarray
    body_participation: float
    coordinates: tuple = DOF_NAMES

    def as_dict(self) -> dict:
        """The JSON form used by the command line."""
        return {"frequency_hz": self.frequency_hz, "damping_ratio": self.damping_ratio,
                "kind": self.kind, "dominant": list(self.dominant),
                "kinetic_energy": dict(zip(self.coordinates, map(float, self.kinetic_energy)))}


class ModeSet(Result, tuple):
    """A tuple of `Mode`, sorted by frequency, with the full eigensolution attached.

    Attributes
    ----------
    method : str
        ``"complex"`` or ``"real"``.
    eigenvalues : ndarray
        Every eigenvalue (both members of each pair), sorted like ``right``.
    right, left : ndarray
        Right and left eigenvectors of the first-order form (columns),
        bi-orthonormal: ``left.T @ A @ right == I`` (complex modes only).
    picked : ndarray of int
        Index into ``eigenvalues`` of each mode's eigenvalue (``Im >= 0``; complex modes).
    stiffness : str
        For real modes, which stiffness was used.
    system : MountingSystem
        The system the modes are of.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> modes = pam.complex_modes(pam.example("park-singh-passive"))
    >>> modes.method, modes.kinetic_energy.shape
    ('complex', (6, 6))
    """

    def __new__(cls, modes, **attributes):
        self = super().__new__(cls, modes)
        for key, value in attributes.items():
            object.__setattr__(self, key, value)
        return self

    # a system keeps its modes and hands the same set to every caller: none may change it
    def __setattr__(self, name, value):
        raise AttributeError(f"ModeSet is immutable: cannot set {name!r} (the modes are the "
                             "system's, shared by every later result)")

    def __delattr__(self, name):
        raise AttributeError(f"ModeSet is immutable: cannot delete {name!r}")

    @property
    def frequencies_hz(self) -> np.ndarray:
        """Natural frequencies, Hz."""
        return np.array([m.frequency_hz for m in self])

    @property
    def damping_ratios(self) -> np.ndarray:
        """Damping ratios (fractions)."""
        return np.array([m.damping_ratio for m in self])

    @property
    def kinetic_energy(self) -> np.ndarray:
        """Kinetic-energy distribution matrix: rows modes, columns the coordinates."""
        return np.array([m.kinetic_energy for m in self]).reshape(len(self), -1)

    @property
    def coordinates(self) -> tuple:
        """The coordinates of `kinetic_energy` (``x`` .. ``rz``, then any receiver's modes)."""
        return self[0].coordinates if len(self) else DOF_NAMES

    def plot(self, **options):
        """The kinetic-energy distribution, modes x DOFs: `plot_energy_matrix`.

        For the mode shapes themselves use `plot_mode_sheet` (it needs the system).
        """
        from ..presentation.model_plots import plot_energy_matrix
        return plot_energy_matrix(self, **options)

    def tables(self) -> tuple:
        """The modes as one `Table`: frequency, damping, kind, dominant DOFs, energy in %."""
        return (Table(f"{self.method} modes; kinetic energy in % of each mode",
                      ("#", "f [Hz]", "zeta [%]", "kind", "dominant")
                      + tuple(f"{c} [% KE]" for c in self.coordinates),
                      tuple((i + 1, m.frequency_hz, 100 * m.damping_ratio, m.kind,
                             ",".join(m.dominant)) + tuple(round(100 * e, 1)
                                                           for e in m.kinetic_energy)
                            for i, m in enumerate(self)),
                      ("d", ".3f", ".3f", "", "") + (".1f",) * len(self.coordinates)),)

    def plausibility(self) -> tuple:
        """What makes these modes implausible, one message each: body modes damped less
        than 1 % (``analyses._plausibility``); `complex_modes` warns it once per system."""
        return tuple(damping_judgements(self))

    def table(self) -> str:
        """A readable table: frequency, damping, kind, dominant DOFs, kinetic energy in %."""
        widths = [max(7, len(d) + 1) for d in self.coordinates]
        wide = max([12] + [len(",".join(m.dominant)) for m in self])
        header = (f"{'#':>2} {'f [Hz]':>9} {'zeta [%]':>9}  {'kind':<8} {'dominant':<{wide}}"
                  + "".join(f"{d:>{w}}" for d, w in zip(self.coordinates, widths)))
        lines = [header, "-" * len(header)]
        for i, m in enumerate(self, 1):
            lines.append(f"{i:>2} {m.frequency_hz:9.3f} {100 * m.damping_ratio:9.3f}  "
                         f"{m.kind:<8} {','.join(m.dominant):<{wide}}"
                         + "".join(f"{round(100 * e, 1) + 0.0:{w}.1f}"
                                   for e, w in zip(m.kinetic_energy, widths)))
        return "\n".join(lines)


def kinetic_energy_fractions(shape, mass_matrix) -> np.ndarray:
    """Kinetic-energy fractions of (complex) mode shapes over the six DOFs.

    ``e_i = Re(conj(u_i) (M u)_i) / (u^H M u)``, with the full mass matrix
    (products of inertia included), so the fractions sum to 1.  With products
    of inertia a small fraction can be negative.  Batched: ``shape`` (..., 6)
    and ``mass_matrix`` (..., 6, 6) broadcast; a zero shape gives zeros.

    Parameters
    ----------
    shape : array_like, shape (..., 6)
        Mode shapes in body coordinates.
    mass_matrix : array_like, shape (..., 6, 6)

    Returns
    -------
    ndarray
        The fraction of each mode's kinetic energy per DOF; rows sum to 1.

    See Also
    --------
    complex_modes : which tabulates them

    Examples
    --------
    >>> import numpy as np
    >>> from pt_active_mount.core import kinetic_energy_fractions
    >>> kinetic_energy_fractions([1, 0, 0, 0.5, 0, 0], np.diag([2, 2, 2, 8, 1, 1]))
    array([0.5, 0. , 0. , 0.5, 0. , 0. ])
    """
    u = np.asarray(shape)
    mass = np.asarray(mass_matrix, dtype=float)
    return _energy_fractions(u, np.einsum("...ij,...j->...i", mass, u))


def _energy_fractions(u, Mu) -> np.ndarray:
    """`kinetic_energy_fractions` from the shapes and their products ``M u``."""
    parts = u.real * Mu.real + u.imag * Mu.imag                        # Re(conj(u) M u)
    total = parts.sum(axis=-1, keepdims=True)
    positive = total > 0.0
    return np.where(positive, parts / np.where(positive, total, 1.0), 0.0)


def _dominant(energy, names=DOF_NAMES) -> tuple:
    order = np.argsort(-energy, kind="stable")
    chosen = [names[i] for i in order if energy[i] >= _DOMINANT_FRACTION]
    return tuple(chosen) or (names[order[0]],)


def _scaled(vector):
    k = np.argmax(np.abs(vector))
    return vector / vector[k] if vector[k] != 0 else vector


def _clusters(values):
    """Index groups of (numerically) equal eigenvalues, the order of ``values`` kept."""
    groups, used = [], np.zeros(len(values), bool)
    for i, value in enumerate(values):
        if used[i]:
            continue
        close = np.flatnonzero(~used & (np.abs(values - value) <= _REPEATED * max(abs(value), 1.0)))
        used[close] = True
        groups.append(close)
    return groups


def _purest_basis(values, right, left, A, d):
    """Within each repeated eigenvalue, the eigenvector basis that is purest in the body coordinates.

    For a repeated eigenvalue the eigenvectors are any basis of its
    eigenspace; the basis is chosen so that each vector is as pure as
    possible in the body coordinates (QR with column pivoting), and the left
    vectors are solved from the cluster's Gram matrix so that ``V^T A U = I``
    still holds, never by dividing by a near-zero diagonal.
    """
    right, left = right.copy(), left.copy()
    for group in _clusters(values):
        if len(group) < 2:
            continue
        U, V = right[:, group], left[:, group]
        body = U[d:2 * d]
        if np.linalg.matrix_rank(body) == len(group):
            _, _, pivots = scipy.linalg.qr(body.T, pivoting=True)
            U = U @ np.linalg.inv(body[pivots[:len(group)]])
        gram = V.T @ A @ U
        if np.linalg.cond(gram) > 1e12:
            raise ModelError(f"eigenvalue {values[group[0]]:.6g} is defective (repeated "
                             "without a full set of eigenvectors); the modal expansion does "
                             "not exist for this system")
        V = V @ np.linalg.inv(gram).T
        # a canonical order within the eigenspace: by the dominant body coordinate
        order = np.argsort(np.argmax(np.abs(U[d:2 * d]), axis=0), kind="stable")
        right[:, group] = U[:, order]
        left[:, group] = V[:, order]
    return right, left


class ModalSolution(NamedTuple):
    """The complex eigensolution of N first-order systems (Eqs. 31-32), as arrays.

    Attributes
    ----------
    eigenvalues : ndarray, shape (N, n)
        Every eigenvalue, sorted by modulus, then imaginary part.
    right, left : ndarray, shape (N, n, n) or None
        Right and left eigenvectors (columns), ``left^T A right = I``;
        ``None`` when only the eigenvalues were asked for.
    picked : ndarray of int, shape (N, W)
        Index of each mode (one per conjugate pair or real eigenvalue) into
        ``eigenvalues``, modes in order, padded where ``valid`` is False.
    valid : ndarray of bool, shape (N, W)
    is_body : ndarray of bool, shape (N, W)
        The body modes: those with the largest body participation that
        together hold the ``2 d`` eigenvalues of the coordinates, less the
        receiver modes.
    participation : ndarray, shape (N, W)
        Body participation of each mode (share of ``V_r^T A U_r = 1`` in the body rows).
    shapes, left_shapes : ndarray, complex, shape (N, W, d) or None
        Coordinates of the right and left vectors.
    kinetic_energy : ndarray, shape (N, W, d) or None
        Kinetic-energy fractions (NaN where not valid).
    is_receiver : ndarray of bool, shape (N, W) or None
        The structural modes whose kinetic energy is mostly in a receiver's
        modal coordinates (those after the ``rigid`` ones).
    mass_shapes : ndarray, complex, shape (N, W, d) or None
        ``M u`` of the shapes (the mass matrix given), for further mass-weighted
        measures such as `roll_alignment`.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> form = pam.core.first_order_form(pam.example("park-singh-active"))
    >>> solution = pam.core.solve_modes(form.A[None], form.B[None], form.A[None, :6, :6])
    >>> solution.valid.shape, int(solution.is_body.sum())
    ((1, 7), 6)
    """

    eigenvalues: np.ndarray
    right: np.ndarray | None
    left: np.ndarray | None
    picked: np.ndarray
    valid: np.ndarray
    is_body: np.ndarray
    participation: np.ndarray | None
    shapes: np.ndarray | None
    left_shapes: np.ndarray | None
    kinetic_energy: np.ndarray | None
    is_receiver: np.ndarray | None = None
    mass_shapes: np.ndarray | None = None

    @property
    def modal_eigenvalues(self) -> np.ndarray:
        """One eigenvalue per mode (``Im >= 0``), shape (N, W), ``nan`` padded."""
        values = np.take_along_axis(self.eigenvalues, self.picked, axis=1)
        return np.where(self.valid, values, np.nan)

    @property
    def frequencies_hz(self) -> np.ndarray:
        """Natural frequencies ``|lambda| / 2 pi``, Hz, shape (N, W), NaN padded."""
        return np.abs(self.modal_eigenvalues) / (2 * np.pi)

    @property
    def damping_ratios(self) -> np.ndarray:
        """``-Re(lambda) / |lambda|``, shape (N, W), NaN padded."""
        lam = self.modal_eigenvalues
        return -lam.real / np.maximum(np.abs(lam), 1e-300)


def _modes_of(values):
    """One entry per conjugate pair or real eigenvalue: (picked, valid, weights)."""
    real = np.abs(values.imag) <= 1e-12 * np.maximum(np.abs(values), 1e-300)
    keep = real | (values.imag > 0)
    counts = keep.sum(axis=1)
    width = int(counts.max())
    # eigenvalues are sorted; keep their order, the kept ones first
    picked = np.argsort(~keep, axis=1, kind="stable")[:, :width]
    valid = np.arange(width)[None, :] < counts[:, None]
    weights = np.where(np.take_along_axis(real, picked, axis=1), 1, 2) * valid
    return picked, valid, weights


def _body_modes(participation, valid, weights, d):
    """The modes with the largest body participation holding 2 d eigenvalues (the coordinates')."""
    by_body = np.argsort(-np.where(valid, participation, -np.inf), axis=1, kind="stable")
    ordered = np.take_along_axis(weights, by_body, axis=1)
    before = np.cumsum(ordered, axis=1) - ordered
    is_body_sorted = (before < 2 * d) & np.take_along_axis(valid, by_body, axis=1)
    is_body = np.zeros_like(is_body_sorted)
    np.put_along_axis(is_body, by_body, is_body_sorted, axis=1)
    return is_body


def _repeated(values, picked, valid) -> np.ndarray:
    """Variants with (numerically) repeated eigenvalues, shape (N,).

    Conjugates are not repeats, so comparing the modes' eigenvalues (``Im >= 0``)
    is enough.
    """
    lam = np.where(valid, np.take_along_axis(values, picked, axis=1), np.nan)
    gaps = np.abs(lam[:, :, None] - lam[:, None, :])
    size = np.maximum(np.abs(lam), 1.0)
    close = gaps <= _REPEATED * np.maximum(size[:, :, None], size[:, None, :])
    return close.sum(axis=(1, 2)) > valid.sum(axis=1)


def _check_defective(right, inverse) -> None:
    """Refuse (numerically) dependent eigenvectors: the 1-norm condition number of U."""
    _raise_defective(np.abs(right).sum(axis=1).max(axis=1)
                     * np.abs(inverse).sum(axis=1).max(axis=1))


def _raise_defective(condition) -> None:
    """Refuse a variant whose 1-norm condition number of ``U`` is above 1e14 (or not finite)."""
    if np.any(~np.isfinite(condition) | (condition > 1e14)):
        k = int(np.argmax(np.where(np.isfinite(condition), condition, np.inf)))
        raise ModelError(f"the eigenvectors of variant {k} are (numerically) dependent "
                         f"(condition number {condition[k]:.3g}): a defective eigenvalue, the "
                         "modal expansion does not exist there")


def _solve_inertia(inertia, rhs, transpose: bool = False) -> np.ndarray:
    """``inertia^-1 rhs`` (or ``inertia^-T rhs``) for stacks; one inverse when all are equal."""
    if np.all(inertia == inertia[:1]):
        inverse = np.linalg.inv(inertia[0].T if transpose else inertia[0])
        return np.moveaxis(np.tensordot(inverse, rhs, axes=(1, 1)), 0, 1)
    return np.linalg.solve(np.swapaxes(inertia, 1, 2) if transpose else inertia, rhs)


def solve_modes(A, B, mass, vectors: bool = True, adjoint: bool = True,
                rigid: int | None = None) -> ModalSolution:
    """The complex eigensolution of ``lambda A U + B U = 0`` and its adjoint, for N systems at once.

    The one implementation of Eqs. (31)-(32) and of the classification of the
    modes: `complex_modes` is its single-system case and `sweep` calls it on
    stacks of variants.  ``A`` is block diagonal and well conditioned, so the
    standard problem for ``S = -A^-1 B`` is solved (LAPACK balances it: body
    states in m, mount states in N); its left vectors follow from
    ``W^T = U^-1`` as ``V = A^-T W``, so that ``V^T A U = I`` exactly.  Within
    repeated eigenvalues the purest body basis is chosen.

    Parameters
    ----------
    A, B : ndarray, shape (N, n, n)
        The first-order matrices (`first_order_matrices`).
    mass : ndarray, shape (N, d, d)
        Mass matrices of the coordinates, for the kinetic energies; ``d``
        (6 for the body alone) tells the coordinates from the element states.
    vectors : bool
        ``False``: eigenvalues and the modes' frequencies and damping only
        (no vectors, no kinds, no energies: the fastest path).
    adjoint : bool
        ``False``: no full adjoint vectors ``left`` (the participation
        factors, kinds, shapes and energies are computed all the same).
    rigid : int, optional
        How many of the ``d`` coordinates are rigid-body ones (the rest are a
        receiver's modal coordinates, `Assembly.rigid_coordinates`); default all.

    Returns
    -------
    ModalSolution

    See Also
    --------
    complex_modes : the modes of one system
    kinetic_energy_fractions : the energies of the shapes

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> form = pam.core.first_order_form(pam.example("park-singh-passive"))
    >>> solution = pam.core.solve_modes(form.A[None], form.B[None], form.A[None, :6, :6])
    >>> solution.frequencies_hz.shape, int(solution.is_body.sum())
    ((1, 6), 6)
    """
    A, B, mass = np.asarray(A), np.asarray(B), np.asarray(mass)
    d = mass.shape[-1]
    # A = diag(M + M_added, I): only the first d rows of S = -A^-1 B need a solve
    inertia = A[:, :d, :d]
    S = -B
    S[:, :d] = -_solve_inertia(inertia, B[:, :d])
    if not vectors:
        values = np.linalg.eigvals(S)
        order = np.lexsort((values.imag, np.abs(values)), axis=-1)
        values = np.take_along_axis(values, order, axis=1)
        picked, valid, _ = _modes_of(values)
        return ModalSolution(values, None, None, picked, valid, np.zeros_like(valid), None,
                             None, None, None)
    values, right = np.linalg.eig(S)
    order = np.lexsort((values.imag, np.abs(values)), axis=-1)
    values = np.take_along_axis(values, order, axis=1)
    picked, valid, weights = _modes_of(values)
    repeated = _repeated(values, picked, valid)
    if adjoint:
        return _with_adjoint(values, np.take_along_axis(right, order[:, None, :], axis=2),
                             picked, valid, weights, np.flatnonzero(repeated), A, mass, d,
                             rigid, adjoint=True)
    # each mode from its own right vector (no U^-1): the columns of the modes only
    columns = np.take_along_axis(order, picked, axis=1)
    picked_right = np.take_along_axis(right, columns[:, None, :], axis=2)       # (N, n, W)
    lam = np.take_along_axis(values, picked, axis=1)
    participation, condition, exact, Mx = _own_participation(lam, picked_right, weights, A, B,
                                                             d)
    _raise_defective(np.where(exact, condition, 0.0))
    # variants this cannot serve (repeated eigenvalues, an uncoupled element state,
    # non-symmetric matrices) take the full inverse, as complex_modes does
    redo = np.flatnonzero(repeated | ~exact)
    if redo.size:
        full = np.take_along_axis(right[redo], order[redo][:, None, :], axis=2)
        again = _with_adjoint(values[redo], full, picked[redo], valid[redo], weights[redo],
                              np.flatnonzero(repeated[redo]), A[redo], mass[redo], d, rigid,
                              adjoint=False)
        participation[redo] = again.participation
        picked_right[redo] = np.take_along_axis(again.right, picked[redo][:, None, :], axis=2)
    shapes = np.swapaxes(picked_right[:, d:2 * d], 1, 2)
    # the energies need M u: the same product when no element adds mass (and nothing was redone)
    shared = Mx if not redo.size and np.array_equal(A[:, :d, :d], mass) else None
    return _classified(values, None, None, picked, valid, weights, participation, shapes,
                       None, mass, d, rigid, shared)


def _own_participation(lam, right, weights, A, B, d):
    """Body participation of each mode, and the defectiveness check, from its right vector alone.

    The reduced dynamic stiffness ``D(lambda)`` of the coordinates is complex
    symmetric (``M``, ``C``, ``K`` symmetric; each element acts through
    ``G_j^T k_j(s) G_j``), so the coordinate rows ``x`` of a right vector are
    also a left null vector of ``D``, and the left vector of the pencil
    follows without ``U^-1``: ``v = [x, (lambda M + C) x, v_xi]`` with
    ``(lambda I + B_xi^T) v_xi = -B_q,xi^T x`` for the element states (block
    diagonal, one small block per element).  With ``w = A^T v`` the mode's
    ``w^T u = x^T D'(lambda) x``; its body rows give the participation.  The
    same ``w`` are the rows of ``U^-1`` up to scale, so the 1-norm condition
    number of ``U`` is exact too.

    ``right`` holds the modes' columns, (N, n, W).  Returns ``(participation
    (N, W), condition (N,), exact (N,), Mx (N, W, d))``: the 1-norm condition
    number of ``U``; ``exact`` False marks variants the construction cannot
    serve (their values are then unused); ``M x`` with the mass block of
    ``A`` (the kinetic energies reuse it when no element adds mass).
    """
    mass, damping, stiffness = A[:, :d, :d], B[:, :d, :d], B[:, :d, d:2 * d]
    symmetric = _symmetric(mass) & _symmetric(damping) & _symmetric(stiffness)
    # the coordinates x and the element states of each mode; the rates rows are lambda x
    x = np.ascontiguousarray(np.swapaxes(right[:, d:2 * d], 1, 2))        # (N, W, d)
    states = np.swapaxes(right[:, 2 * d:], 1, 2)                            # (N, W, m)
    Mx = _times(mass, x)
    w_rates = lam[..., None] * Mx + _times(damping, x)
    xMx = (x * Mx).sum(axis=-1)
    body = lam * xMx + (w_rates * x).sum(axis=-1)            # w^T u over the body rows
    w_states = _element_left(lam, B[:, 2 * d:, 2 * d:],
                             _times(np.swapaxes(B[:, :d, 2 * d:], 1, 2), x))
    # an element state the coordinates do not drive (an actuator's own lag: its row of B
    # on q is zero) is a mode of its own, eigenvalue -B_jj, whose left vector is e_j
    own_modes = None
    states_matrix = B[:, 2 * d:, 2 * d:] != 0
    for j in np.flatnonzero(~(B[:, 2 * d:, d:2 * d] != 0).any(axis=(0, 2))):
        if states_matrix[:, j].sum(axis=1).max() > 1 \
                or states_matrix[:, :, j].sum(axis=1).max() > 1:
            continue  # part of a larger block: left to the full inverse
        pole = -B[:, 2 * d + j, 2 * d + j]
        gap = np.where(weights > 0, np.abs(lam - pole[:, None]), np.inf)
        r = np.argmin(gap, axis=1)
        k = np.flatnonzero(gap[np.arange(len(r)), r] <= 1e-9 * np.abs(pole))
        r = r[k]
        if own_modes is None:
            own_modes = np.zeros(lam.shape, bool)
        own_modes[k, r] = True
        body[k, r] = w_states[k, r] = 0.0
        w_states[k, r, j] = 1.0
    total = body + (w_states * states).sum(axis=-1)
    counted = weights > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        participation = np.real(body / total)
        # the rows of U^-1 are w^T / (w^T u): the 1-norm of U^-1 is its largest column sum
        share = np.where(counted, weights / np.abs(total), 0.0)
        body_share = (share if own_modes is None else np.where(own_modes, 0.0, share))[:, None]
        inverse_norm = np.maximum.reduce(
            [(body_share @ np.abs(Mx))[:, 0].max(axis=1),
             (body_share @ np.abs(w_rates))[:, 0].max(axis=1)]
            + ([(share[:, None] @ np.abs(w_states))[:, 0].max(axis=1)]
               if w_states.size else []))
    # the 1-norm of U: its largest column sum (the rates rows are lambda x)
    column = (1.0 + np.abs(lam)) * np.abs(x).sum(axis=-1) + np.abs(states).sum(axis=-1)
    norm = np.where(counted, column, 0.0).max(axis=1)
    usable = symmetric & np.all(~counted | (np.isfinite(total) & (total != 0)), axis=1) \
        & np.isfinite(inverse_norm)
    return participation, norm * inverse_norm, usable, Mx


def _symmetric(matrices) -> np.ndarray:
    """Which of a stack of matrices (N, k, k) are symmetric (to 1e-12 of their largest entry)."""
    transposed = np.swapaxes(matrices, 1, 2)
    if np.array_equal(matrices, transposed):  # as assembled: exactly symmetric
        return np.ones(len(matrices), bool)
    scale = np.abs(matrices).max(axis=(1, 2))
    return np.abs(matrices - transposed).max(axis=(1, 2)) <= 1e-12 * scale


def _times(matrices, vectors) -> np.ndarray:
    """``matrices[n] @ vectors[n, w]`` for stacks (N, a, b) and (N, W, b) -> (N, W, a).

    One matrix product when every matrix of the stack is the same (a sweep
    that leaves the body alone).
    """
    if len(matrices) > 1 and np.all(matrices == matrices[:1]):
        flat = vectors.reshape(-1, vectors.shape[-1]) @ matrices[0].T
        return flat.reshape(vectors.shape[:-1] + (matrices.shape[1],))
    return vectors @ np.swapaxes(matrices, 1, 2)


def _element_left(lam, B_states, forcing):
    """``v`` of ``(lambda I + B_states^T) v = -forcing`` for each mode, block by block.

    ``B_states`` (N, m, m) is block diagonal (one block per element's states,
    found from its pattern over all variants); 1x1 and 2x2 blocks in closed
    form, larger ones solved.  ``forcing`` and the result: (N, W, m).
    """
    m = B_states.shape[-1]
    out = np.empty(forcing.shape, dtype=complex)
    coupled = (B_states != 0).any(axis=0)
    coupled |= coupled.T
    start = 0
    with np.errstate(divide="ignore", invalid="ignore"):
        while start < m:
            stop = start + 1
            while stop < m and coupled[start:stop, stop:].any():
                stop += 1
            if stop - start == 1:
                out[..., start] = -forcing[..., start] / (lam + B_states[:, start, start, None])
            elif stop - start == 2:  # Cramer's rule: most elements have two states
                b = B_states[:, start:stop, start:stop, None]
                m00, m11 = b[:, 0, 0] + lam, b[:, 1, 1] + lam
                m01, m10 = b[:, 1, 0], b[:, 0, 1]
                f0, f1 = forcing[..., start], forcing[..., start + 1]
                det = m00 * m11 - m01 * m10
                out[..., start] = (m01 * f1 - m11 * f0) / det
                out[..., start + 1] = (m10 * f0 - m00 * f1) / det
            else:
                size = stop - start
                matrix = np.swapaxes(B_states[:, start:stop, start:stop], 1, 2)[:, None] \
                    + lam[:, :, None, None] * np.eye(size)
                try:
                    out[..., start:stop] = np.linalg.solve(
                        matrix, -forcing[..., start:stop, None])[..., 0]
                except np.linalg.LinAlgError:
                    out[..., start:stop] = np.nan
            start = stop
    return out


def _with_adjoint(values, right, picked, valid, weights, repeated, A, mass, d, rigid,
                  adjoint):
    """The classical route: ``U^-1`` for the left vectors (``right`` sorted like ``values``)."""
    inverse = np.linalg.inv(right)                                     # rows: W^T, W^T U = I
    _check_defective(right, inverse)
    left = None
    if adjoint or repeated.size:
        # V = A^-T W (Eq. 32 with V^T A U = I); A^-T is M^-T on the velocity rows only
        inertia = A[:, :d, :d]
        left = np.swapaxes(inverse, 1, 2).copy()
        left[:, :d] = _solve_inertia(inertia, left[:, :d], transpose=True)
        for k in repeated:
            right[k], left[k] = _purest_basis(values[k], right[k], left[k], A[k], d)
            inverse[k] = (np.swapaxes(A[k], 0, 1) @ left[k]).T
        if not adjoint:
            left = None
    rows = np.take_along_axis(inverse, picked[:, :, None], axis=1)      # (N, W, n)
    # participation V_r^T A U_r over the body rows = sum_k<2d W_kr U_kr (A is diag(M, I))
    picked_right = np.take_along_axis(right, picked[:, None, :], axis=2)  # (N, n, W)
    participation = np.real(np.einsum("nwk,nkw->nw", rows[:, :, :2 * d],
                                      picked_right[:, :2 * d]))
    shapes = np.swapaxes(picked_right[:, d:2 * d], 1, 2)
    # the coordinate rows of V equal those of W (A is the identity there)
    left_shapes = rows[:, :, d:2 * d]
    return _classified(values, right, left, picked, valid, weights, participation, shapes,
                       left_shapes, mass, d, rigid)


def _classified(values, right, left, picked, valid, weights, participation, shapes,
                left_shapes, mass, d, rigid, mass_shapes=None):
    is_body = _body_modes(participation, valid, weights, d)
    mass_shapes = _times(mass, shapes) if mass_shapes is None else mass_shapes
    energy = _energy_fractions(shapes, mass_shapes)
    rigid = d if rigid is None else rigid
    receiver = is_body & valid & (energy[..., rigid:].sum(axis=-1)
                                  > energy[..., :rigid].sum(axis=-1))
    energy = np.where(valid[:, :, None], energy, np.nan)
    return ModalSolution(values, right, left, picked, valid, is_body & valid & ~receiver,
                         participation, shapes, left_shapes, energy, receiver, mass_shapes)


def complex_modes(system) -> ModeSet:
    """The complex eigensolution of the whole system (Eqs. 31 and 32), computed once per system.

    Solves ``lambda A U + B U = 0`` and its adjoint ``lambda A^T V + B^T V = 0``
    on `first_order_form`, bi-orthonormalises ``V^T A U = I``
    and returns one `Mode` per complex-conjugate pair (or real eigenvalue),
    sorted by natural frequency (`solve_modes` with N = 1).

    Each mode's *body participation* is the part of ``V_r^T A U_r = 1`` carried
    by the body rows (participation factors, independent of how the states
    are scaled).  The body has 12 states (with a receiver, ``2 d`` for its
    ``d`` coordinates), so the modes with the largest body participation that
    together hold that many eigenvalues are ``kind="body"`` (``"receiver"``
    where most of their kinetic energy is in a receiver's modal coordinates);
    the others are the ``"mount"`` modes that the mounts' internal dynamics add.

    Parameters
    ----------
    system : MountingSystem
        With transfer-function elements only.

    Returns
    -------
    ModeSet
        The modes (eigenvalues, shapes, damping, kinetic energies), lowest frequency first;
        cached: the same read-only result for every call on this system.

    Warns
    -----
    PlausibilityWarning
        Once per system, when a body mode is damped less than 1 %.

    See Also
    --------
    real_modes : the undamped modes at one stiffness
    plot_mode_sheet : every mode drawn
    decoupling_report : the roll mode's purity

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> modes = pam.complex_modes(pam.example("park-singh-active"))
    >>> len(modes), sorted({m.kind for m in modes})
    (7, ['body', 'mount'])
    >>> round(float(sum(modes[0].kinetic_energy)), 12)
    1.0
    """
    require_system(system)
    return system.cached("complex_modes", _complex_modes)


def _complex_modes(system) -> ModeSet:
    form = first_order_form(system)
    assembly = system.assembly()
    solution = solve_modes(form.A[None], form.B[None], assembly.mass,
                           rigid=assembly.rigid_coordinates)
    names = assembly.coordinates
    modes = []
    for k in range(int(solution.valid[0].sum())):
        i = solution.picked[0, k]
        lam = complex(solution.eigenvalues[0, i])
        energy = solution.kinetic_energy[0, k]
        modes.append(Mode(lam, abs(lam) / (2 * np.pi), -lam.real / abs(lam),
                          "body" if solution.is_body[0, k] else "receiver"
                          if solution.is_receiver[0, k] else "mount", energy,
                          _dominant(energy, names), _scaled(solution.shapes[0, k]),
                          _scaled(solution.left_shapes[0, k]),
                          float(solution.participation[0, k]), names))
    values, right, left = solution.eigenvalues[0], solution.right[0], solution.left[0]
    for array in (values, right, left):
        array.setflags(write=False)  # shared by every caller of the cached modes
    picked = solution.picked[0, :len(modes)].copy()
    picked.setflags(write=False)
    result = ModeSet(modes, method="complex", eigenvalues=values, right=right, left=left,
                     picked=picked, first_order_form=form, stiffness="spectrally varying K(s)",
                     system=system)
    # once per system, where the modes are computed (complex_modes -> cached -> here)
    warn(system.name, damping_judgements(result), stacklevel=5)
    return result


def real_modes(system, frequency_hz: float | None = None) -> ModeSet:
    """The classical undamped real eigensolution, ``K phi = omega^2 M phi``.

    Parameters
    ----------
    system : MountingSystem
    frequency_hz : float, optional
        ``None`` (default) uses the static stiffness ``K(0)`` of every element;
        a frequency uses the storage stiffness ``Re K(j 2 pi f)`` at that
        frequency.  Damping is ignored either way.

    Returns
    -------
    ModeSet
        Six body modes sorted by frequency; ``shape`` is mass-normalised
        (``phi^T M phi = 1``, with any mount added mass in M).

    See Also
    --------
    complex_modes : the modes with frequency-dependent mounts
    plot_mode_shape : one mode drawn

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> modes = pam.real_modes(pam.example("park-singh-passive"))
    >>> modes.stiffness
    'static K(0)'
    """
    require_system(system)
    system.require_coordinates("real_modes()")
    if frequency_hz is None:
        stiffness, label = system.assembly().static_stiffness()[0], "static K(0)"
    else:
        frequency_hz = real_number("frequency_hz", frequency_hz, minimum=0.0)
        stiffness = system.assembly().stiffness_matrix(2j * np.pi * frequency_hz)[0, 0].real
        label = f"storage stiffness Re K(j w) at {frequency_hz:g} Hz"
    assembly = system.assembly()
    mass = assembly.mass[0] + assembly.added_mass()[0]
    omega2, shapes = scipy.linalg.eigh(stiffness, mass)
    if omega2[0] <= 0.0:
        raise ModelError(f"real modes with the {label}: the stiffness is not positive "
                         f"definite (smallest eigenvalue {omega2[0]:.3g})")
    modes = []
    names = assembly.coordinates
    for r in range(len(omega2)):
        energy = kinetic_energy_fractions(shapes[:, r], assembly.mass[0])
        omega = np.sqrt(omega2[r])
        rigid = assembly.rigid_coordinates
        kind = "receiver" if energy[rigid:].sum() > energy[:rigid].sum() else "body"
        modes.append(Mode(complex(0.0, omega), omega / (2 * np.pi), 0.0, kind, energy,
                          _dominant(energy, names), shapes[:, r], shapes[:, r], 1.0, names))
    return ModeSet(modes, method="real", eigenvalues=np.sqrt(omega2.astype(complex)) * 1j,
                   right=shapes, left=shapes, stiffness=label, system=system)
