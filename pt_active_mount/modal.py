"""Complex (Eqs. 31-32) and real eigensolutions, with kinetic-energy distributions."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from .body import DOF_NAMES
from .errors import ModelError

__all__ = ["Mode", "ModeSet", "complex_modes", "real_modes", "kinetic_energy_fractions",
           "DOMINANT_FRACTION"]

#: A DOF is *dominant* in a mode when it holds at least this fraction of the kinetic energy.
DOMINANT_FRACTION = 0.2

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
        ``"body"`` or ``"mount"`` (see `complex_modes`).
    kinetic_energy : ndarray, shape (6,)
        Fractions of the body's kinetic energy in x, y, z, rx, ry, rz; sum 1.
    dominant : tuple of str
        DOFs holding at least `DOMINANT_FRACTION` of the energy, largest first.
    shape : ndarray, shape (6,)
        Right mode shape ``u`` (body coordinates), scaled so that its largest
        component is 1.
    left_shape : ndarray, shape (6,)
        Adjoint (left) mode shape ``v``, scaled likewise.
    body_participation : float
        Share of the body states in the mode (participation factors; 1 for a
        pure body mode, 0 for a pure mount mode).

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> mode = pam.example("park-singh-passive").modes()[2]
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

    def as_dict(self) -> dict:
        """The JSON form used by the command line."""
        return {"frequency_hz": self.frequency_hz, "damping_ratio": self.damping_ratio,
                "kind": self.kind, "dominant": list(self.dominant),
                "kinetic_energy": dict(zip(DOF_NAMES, map(float, self.kinetic_energy)))}


class ModeSet(tuple):
    """A tuple of `Mode`, sorted by frequency, with the full eigensolution attached.

    Attributes
    ----------
    method : str
        ``"complex"`` or ``"real"``.
    eigenvalues : ndarray
        Every eigenvalue (both members of each pair), sorted like `right`.
    right, left : ndarray
        Right and left eigenvectors of the first-order form (columns),
        bi-orthonormal: ``left.T @ A @ right == I`` (complex modes only).
    stiffness : str
        For real modes, which stiffness was used.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> modes = pam.example("park-singh-passive").modes()
    >>> modes.method, modes.kinetic_energy.shape
    ('complex', (6, 6))
    """

    def __new__(cls, modes, **attributes):
        self = super().__new__(cls, modes)
        for key, value in attributes.items():
            setattr(self, key, value)
        return self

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
        """Kinetic-energy distribution matrix: rows modes, columns x, y, z, rx, ry, rz."""
        return np.array([m.kinetic_energy for m in self]).reshape(len(self), 6)

    def table(self) -> str:
        """A readable table: frequency, damping, kind, dominant DOFs, kinetic energy in %."""
        header = (f"{'#':>2} {'f [Hz]':>9} {'zeta [%]':>9}  {'kind':<5} {'dominant':<12}"
                  + "".join(f"{d:>7}" for d in DOF_NAMES))
        lines = [header, "-" * len(header)]
        for i, m in enumerate(self, 1):
            lines.append(f"{i:>2} {m.frequency_hz:9.3f} {100 * m.damping_ratio:9.3f}  "
                         f"{m.kind:<5} {','.join(m.dominant):<12}"
                         + "".join(f"{round(100 * e, 1) + 0.0:7.1f}" for e in m.kinetic_energy))
        return "\n".join(lines)


def kinetic_energy_fractions(shape, mass_matrix) -> np.ndarray:
    """Kinetic-energy fractions of a (complex) mode shape over the six DOFs.

    ``e_i = Re(conj(u_i) (M u)_i) / (u^H M u)``, with the full mass matrix
    (products of inertia included), so the fractions sum to 1.  With products
    of inertia a small fraction can be negative.

    Examples
    --------
    >>> import numpy as np
    >>> from pt_active_mount import kinetic_energy_fractions
    >>> kinetic_energy_fractions([1, 0, 0, 0.5, 0, 0], np.diag([2, 2, 2, 8, 1, 1]))
    array([0.5, 0. , 0. , 0.5, 0. , 0. ])
    """
    u = np.asarray(shape)
    mass = np.asarray(mass_matrix, dtype=float)
    parts = np.real(np.conj(u) * (mass @ u))
    total = parts.sum()
    if total <= 0.0:
        return np.zeros(len(u))
    return parts / total


def _dominant(energy) -> tuple:
    order = np.argsort(-energy, kind="stable")
    chosen = [DOF_NAMES[i] for i in order if energy[i] >= DOMINANT_FRACTION]
    return tuple(chosen) or (DOF_NAMES[order[0]],)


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


def _biorthonormal(values, right, left, A):
    """Scale (and within repeated eigenvalues, rotate) so that ``left.T A right = I``.

    For a repeated eigenvalue the eigenvectors are any basis of its
    eigenspace; the basis is chosen so that each vector is as pure as
    possible in the body coordinates (QR with column pivoting), and the left
    vectors are solved from the cluster's Gram matrix, never by dividing by a
    near-zero diagonal.
    """
    right, left = right.copy(), left.copy()
    for group in _clusters(values):
        U, V = right[:, group], left[:, group]
        if len(group) > 1:
            body = U[6:12]
            if np.linalg.matrix_rank(body) == len(group):
                _, _, pivots = scipy.linalg.qr(body.T, pivoting=True)
                U = U @ np.linalg.inv(body[pivots[:len(group)]])
        gram = V.T @ A @ U
        if np.linalg.cond(gram) > 1e12:
            raise ModelError(f"eigenvalue {values[group[0]]:.6g} is defective (repeated "
                             "without a full set of eigenvectors); the modal expansion does "
                             "not exist for this system")
        right[:, group] = U
        left[:, group] = V @ np.linalg.inv(gram).T
    return right, left


def complex_modes(system) -> ModeSet:
    """The complex eigensolution of the whole system (Eqs. 31 and 32).

    Solves ``lambda A U + B U = 0`` and its adjoint ``lambda A^T V + B^T V = 0``
    on `MountingSystem.first_order_form`, bi-orthonormalises ``V^T A U = I``
    and returns one `Mode` per complex-conjugate pair (or real eigenvalue),
    sorted by natural frequency.

    Each mode's *body participation* is the part of ``V_r^T A U_r = 1`` carried
    by the body rows (participation factors, independent of how the states
    are scaled).  The body has 12 states, so the modes with the largest body
    participation that together hold 12 eigenvalues are ``kind="body"``; the
    others are the ``"mount"`` modes that the mounts' internal dynamics add.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> modes = pam.example("park-singh-active").modes()
    >>> len(modes), sorted({m.kind for m in modes})
    (7, ['body', 'mount'])
    >>> round(float(sum(modes[0].kinetic_energy)), 12)
    1.0
    """
    form = system.first_order_form()
    # A is block diagonal and well conditioned: solve the standard problem for
    # S = -A^-1 B, which LAPACK balances (body states in m, mount states in N;
    # QZ on (-B, A) would not balance them).  Its left eigenvectors w give the
    # adjoint vectors of Eq. (32) as V = A^-T conj(w).
    S = -np.linalg.solve(form.A, form.B)
    values, left, right = scipy.linalg.eig(S, left=True, right=True)
    left = np.linalg.solve(form.A.T, left.conj())
    order = np.lexsort((values.imag, np.abs(values)))
    values, left, right = values[order], left[:, order], right[:, order]
    right, left = _biorthonormal(values, right, left, form.A)
    participation = np.real(np.sum(left[:12] * (form.A[:12] @ right), axis=0))

    scale = np.maximum(np.abs(values), 1e-300)
    real = np.abs(values.imag) <= 1e-12 * scale
    keep = [i for i in range(len(values)) if real[i] or values[i].imag > 0.0]
    weights = [1 if real[i] else 2 for i in keep]
    by_body = sorted(range(len(keep)), key=lambda k: -participation[keep[k]])
    body, count = set(), 0
    for k in by_body:
        if count >= 12:
            break
        body.add(k)
        count += weights[k]

    mass = system.mass_matrix()
    modes = []
    for k, i in enumerate(keep):
        u, v = right[6:12, i], left[6:12, i]
        energy = kinetic_energy_fractions(u, mass)
        lam = complex(values[i])
        modes.append(Mode(lam, abs(lam) / (2 * np.pi), -lam.real / abs(lam),
                          "body" if k in body else "mount", energy, _dominant(energy),
                          _scaled(u), _scaled(v), float(participation[i])))
    for array in (values, right, left, *form[:3], *form[4:]):
        array.setflags(write=False)  # shared by every caller of the cached system.modes()
    return ModeSet(modes, method="complex", eigenvalues=values, right=right, left=left,
                   first_order_form=form, stiffness="spectrally varying K(s)")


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

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> modes = pam.example("park-singh-passive").real_modes()
    >>> modes.stiffness
    'static K(0)'
    """
    if frequency_hz is None:
        stiffness, label = system.static_stiffness(), "static K(0)"
    else:
        from ._validate import real_number
        frequency_hz = real_number("frequency_hz", frequency_hz, minimum=0.0)
        stiffness = system.stiffness_matrix(2j * np.pi * frequency_hz).real
        label = f"storage stiffness Re K(j w) at {frequency_hz:g} Hz"
    mass = system.mass_matrix() + system.added_mass_matrix()
    omega2, shapes = scipy.linalg.eigh(stiffness, mass)
    if omega2[0] <= 0.0:
        raise ModelError(f"real modes with the {label}: the stiffness is not positive "
                         f"definite (smallest eigenvalue {omega2[0]:.3g})")
    modes = []
    for r in range(6):
        energy = kinetic_energy_fractions(shapes[:, r], system.mass_matrix())
        omega = np.sqrt(omega2[r])
        modes.append(Mode(complex(0.0, omega), omega / (2 * np.pi), 0.0, "body", energy,
                          _dominant(energy), shapes[:, r], shapes[:, r], 1.0))
    return ModeSet(modes, method="real", eigenvalues=np.sqrt(omega2.astype(complex)) * 1j,
                   right=shapes, left=shapes, stiffness=label)
