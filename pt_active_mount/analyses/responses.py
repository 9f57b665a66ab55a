"""Frequency responses three ways, harmonic excitation, transmitted forces (Eqs. 1, 3, 33).

- ``"direct"`` (Method I): at every frequency solve ``[-w^2 M + K(j w)] q = f``
  with each element's complex dynamic stiffness; the only method that accepts
  measured tables and structural damping.
- ``"modal"`` (Method II): the modal expansion of Eq. (33) with the right and
  left eigenvectors of the first-order form, ``p = U (j w I - Lambda)^-1 V^T g``.
- ``"state-space"``: `control.frequency_response` on `MountingSystem.state_space`.

All three are vectorised over frequency.  Frequencies are in Hz at the
interface; ``omega = 2 pi f`` inside.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import control
import numpy as np

from ..errors import ModelError, ModelTypeError
from ..formulations.first_order import proper_base_inputs
from ..formulations.statespace import base_ports, state_space
from ..model.assembly import Assembly
from ..model.body import DOF_NAMES
from ..model.mounts import AXES
from ..model.system import require_system
from ..results import ZERO_TEXT, Result, magnitude_text
from ..validation import frequency_grid, identifier, real_number
from .modes import complex_modes
from .substructuring import substructured_response

__all__ = ["frequency_response", "harmonic_response", "transmissibility",
           "base_transmissibility", "HarmonicResponse",
           "METHODS", "BASE_LOAD_NAMES", "GROUND_INPUTS", "ACCELERATION_REFERENCE",
           "input_loads", "receptance", "direct_motions", "symmetric_solve",
           "symmetric_inverse", "phase_deg",
           "signal_unit", "ROUNDOFF",
           "without_roundoff", "roundoff_scale", "check_frequencies", "require_stable"]

#: The frequency-response methods.
METHODS = ("modal", "direct", "state-space")

#: Reference of acceleration levels, m/s^2 (``dB re 1e-6 m/s^2``).
ACCELERATION_REFERENCE = 1e-6

#: The whole ground translating along a global axis (m): every mount's base moves alike.
GROUND_INPUTS = ("xb_x", "xb_y", "xb_z")

#: Names of the total load into the base: force (N) and moment about the CG (N m), global frame.
BASE_LOAD_NAMES = ("base_Fx", "base_Fy", "base_Fz", "base_Mx", "base_My", "base_Mz")

# frequencies per block of the modal evaluation (bounds the memory, not a per-point loop)
_CHUNK = 32768


def select_signals(kind: str, requested, available) -> list:
    if requested is None:
        return list(available)
    if isinstance(requested, str):
        requested = [requested]
    requested = list(requested)
    unknown = [name for name in requested if name not in available]
    if unknown:
        raise ModelError(f"{kind} {unknown}: unknown; this system has {kind} {list(available)}")
    if not requested:
        raise ModelError(f"{kind} = []: choose at least one")
    return requested


#: A response below this fraction of the largest response of the same unit is round-off
#: (the arithmetic, not the physics): reports and figures show it as zero.
ROUNDOFF = 1e-12


def without_roundoff(values, scale) -> np.ndarray:
    """``values`` with the entries below ``ROUNDOFF * scale`` set to exactly 0.

    Parameters
    ----------
    values : array_like
        Complex or real responses.
    scale : float
        The largest response of the same kind (same unit).

    Examples
    --------
    >>> from pt_active_mount import without_roundoff
    >>> without_roundoff([1e-3, 2e-19], 1e-3).tolist()
    [0.001, 0.0]
    """
    values = np.asarray(values)
    return np.where(np.abs(values) > ROUNDOFF * scale, values, 0.0)


def signal_unit(name: str) -> str:
    """The SI unit of a signal: ``m`` for translations and points, ``rad``, ``N``, ``N m``.

    Parameters
    ----------
    name : str
        An input or output name (``"rx"``, ``"F_m1_z"``, ``"base_Mx"``, ``"xa_m1"``, ``"T"``).

    Examples
    --------
    >>> from pt_active_mount import signal_unit
    >>> signal_unit("rx"), signal_unit("F_m1_z"), signal_unit("base_My"), signal_unit("T")
    ('rad', 'N', 'N m', 'N m')
    """
    if name in ("rx", "ry", "rz"):
        return "rad"
    if name.startswith(("F_", "base_F")) or name in ("Fx", "Fy", "Fz"):
        return "N"
    if name.startswith("base_M") or name in ("T", "Mx", "My", "Mz"):
        return "N m"
    return "m"


def roundoff_scale(outputs, amplitudes, output: str) -> float:
    """The magnitude that round-off of ``output`` is measured against (see `without_roundoff`).

    The largest magnitude, over all ``outputs``, of the signals of the same
    kind: motions (m, and rad on a 1 m arm) or loads (N, and N m on a 1 m arm).
    A unit alone is not enough: in a symmetric layout every translation can be
    round-off (1e-17 m) next to a roll of 0.1 rad.

    Parameters
    ----------
    outputs : sequence of str
        Signal names, one per row of ``amplitudes``.
    amplitudes : array_like, shape (len(outputs), ...)
    output : str
        The signal whose scale is wanted.

    Examples
    --------
    >>> import numpy as np
    >>> from pt_active_mount import roundoff_scale
    >>> float(roundoff_scale(["y", "rx", "F_m1_z"], np.array([[2e-17], [0.09], [9e3]]), "y"))
    0.09
    """
    motion = ("m", "rad")
    kind = motion if signal_unit(output) in motion else ("N", "N m")
    magnitudes = np.abs(np.asarray(amplitudes))
    return float(max((magnitudes[i].max(initial=0.0) for i, name in enumerate(outputs)
                      if signal_unit(name) in kind), default=0.0))


def phase_deg(values) -> np.ndarray:
    """The phase of complex amplitudes in degrees, in [0, 360): the package's one phase range.

    Phases are relative to the torque (``arg(Y / T)``); 180 means in anti-phase.

    Parameters
    ----------
    values : complex or array_like

    Examples
    --------
    >>> from pt_active_mount import phase_deg
    >>> phase_deg([1.0, -1.0, -1j]).tolist()
    [0.0, 180.0, 270.0]
    """
    return np.mod(np.degrees(np.angle(values)), 360.0)


def input_loads(assembly: Assembly, s, inputs) -> np.ndarray:
    """Generalised force per unit of each input, for N variants: (N, f, d, inputs).

    ``T`` acts about the crank axis, ``Fx..Mz`` at the CG, and ``xa_<mount>``
    through the active element as ``G_j^T K_TA(s)`` (Eqs. 4-5, 19).

    Parameters
    ----------
    assembly : Assembly
    s : ndarray, shape (f,)
        Complex frequencies, 1/s.
    inputs : sequence of str
        Input names.

    Examples
    --------
    >>> import numpy as np
    >>> import pt_active_mount as pam
    >>> loads = pam.input_loads(pam.example("park-singh-active").assembly(), np.array([1j]), ["T"])
    >>> loads.shape, complex(loads[0, 0, 3, 0])
    ((1, 1, 6, 1), (1+0j))
    """
    loads = np.zeros((assembly.count, len(s), assembly.dof, len(inputs)), dtype=complex)
    for k, name in enumerate(inputs):
        if name in assembly.load_names:
            loads[:, :, :, k] = assembly.load_matrix[:, assembly.load_names.index(name)]
    for slot in assembly.slots:
        if slot.active and f"xa_{slot.mount}" in inputs:
            loads[:, :, :, list(inputs).index(f"xa_{slot.mount}")] = \
                slot.actuator_stiffness(s)[:, :, None] * slot.kinematics[:, None, :]
    return loads


def _ldl(Z) -> tuple:
    """``Z = L D L^T`` of a stack of complex symmetric matrices, frequencies last, unpivoted.

    Returns the strictly lower entries ``L[i][j]`` (i > j), the pivots ``D[j]``
    and the indices of the matrices where the elimination is not safe (a pivot
    below 1e-12 of the matrix or a multiplier above 1e6; there ``D`` is 1 and
    the callers solve with LAPACK instead).
    """
    n = Z.shape[0]
    L = [[None] * n for _ in range(n)]
    W = [[None] * n for _ in range(n)]
    D = []
    scale = np.max(np.abs(Z), axis=(0, 1))
    unsafe = np.zeros(Z.shape[2:], dtype=bool)
    for j in range(n):
        d = np.array(Z[j, j], dtype=complex)
        for k in range(j):
            d -= L[j][k] * W[j][k]
        unsafe |= np.abs(d) <= 1e-12 * scale
        D.append(np.where(unsafe, 1.0, d))
        inverse = 1.0 / D[j]
        for i in range(j + 1, n):
            v = np.array(Z[i, j], dtype=complex)
            for k in range(j):
                v -= L[i][k] * W[j][k]
            W[i][j] = v                                                 # L_ij D_j
            L[i][j] = v * inverse
            unsafe |= np.abs(L[i][j]) > 1e6
    return L, D, np.flatnonzero(unsafe)


def symmetric_inverse(Z) -> np.ndarray:
    """``Z^-1`` for stacks of complex symmetric matrices, frequencies last (`symmetric_solve`'s
    factorisation): ``Z^-1 = L^-T D^-1 L^-1``, 21 entries of a 6x6 computed, mirrored.

    Cheaper than `symmetric_solve` when there are more right-hand sides than
    rows: every operation is on one entry over the stack, not on all the
    right-hand sides.  Where the elimination is not safe, LAPACK's inverse.

    Parameters
    ----------
    Z : ndarray, complex, shape (n, n, P)
        Symmetric matrices (only the lower triangle is read).

    Returns
    -------
    ndarray, complex, shape (n, n, P)

    Examples
    --------
    >>> import numpy as np
    >>> from pt_active_mount import symmetric_inverse
    >>> Z = np.broadcast_to((np.eye(6) * 2.0 + 1.0 + 0.5j)[:, :, None], (6, 6, 3))
    >>> bool(np.allclose(symmetric_inverse(Z)[:, :, 0], np.linalg.inv(Z[:, :, 0])))
    True
    """
    n = Z.shape[0]
    L, D, index = _ldl(Z)
    # Y = L^-1 (unit lower triangular), by columns
    Y = [[None] * n for _ in range(n)]
    for j in range(n):
        for i in range(j + 1, n):
            y = -L[i][j]
            for k in range(j + 1, i):
                y = y - L[i][k] * Y[k][j]
            Y[i][j] = y
    inverse_D = [1.0 / d for d in D]
    H = np.empty((n, n) + Z.shape[2:], dtype=complex)
    for i in range(n):                 # H_ij = sum_{k >= i} Y_ki Y_kj / D_k, i >= j
        for j in range(i + 1):
            h = (Y[i][j] if i > j else 1.0) * inverse_D[i]
            for k in range(i + 1, n):
                h = h + Y[k][i] * Y[k][j] * inverse_D[k]
            H[i, j] = h
            if i != j:
                H[j, i] = h
    if index.size:  # LAPACK (pivoting); the inverse of a symmetric matrix is symmetric
        inverse = np.moveaxis(np.linalg.inv(np.moveaxis(Z[:, :, index], 2, 0)), 0, 2)
        H[:, :, index] = 0.5 * (inverse + np.swapaxes(inverse, 0, 1))
    return H


def symmetric_solve(Z, B, out=None) -> np.ndarray:
    """``x = Z^-1 B`` for stacks of complex symmetric 6x6 matrices, frequencies last.

    A dynamic stiffness ``s^2 M + sum G_j^T K_j(s) G_j`` is complex symmetric,
    so ``Z = L D L^T``; the factorisation and the two triangular solves run
    as whole-array operations over the stack (the stack is the last axis),
    which is faster than one LAPACK call per matrix.  Where the elimination
    without pivoting is not safe (a pivot below 1e-12 of the matrix or a
    multiplier above 1e6), those matrices are solved again by LAPACK with
    partial pivoting.

    Parameters
    ----------
    Z : ndarray, complex, shape (6, 6, P)
        Symmetric matrices (only the lower triangle is read).
    B : ndarray, shape (6, m, P)
        Right-hand sides.
    out : ndarray, complex, shape (6, m, P), optional
        Where to write the solution; it may be ``B`` itself (solved in place).

    Returns
    -------
    ndarray, complex, shape (6, m, P)

    Examples
    --------
    >>> import numpy as np
    >>> from pt_active_mount import symmetric_solve
    >>> Z = np.broadcast_to((np.eye(6) * 2.0 + 1.0 + 0.5j)[:, :, None], (6, 6, 3))
    >>> b = np.ones((6, 1, 3))
    >>> x = symmetric_solve(Z, b)
    >>> bool(np.allclose(np.einsum("ijp,jmp->imp", Z, x), b))
    True
    """
    n = Z.shape[0]
    L, D, index = _ldl(Z)
    saved = np.array(np.asarray(B)[:, :, index]) if index.size else None
    x = np.empty((n,) + np.shape(B)[1:], dtype=complex) if out is None else out
    if x is not B:
        x[:] = B
    product = np.empty(x.shape[1:], dtype=complex)
    for i in range(1, n):  # L y = b
        for k in range(i):
            np.multiply(L[i][k], x[k], out=product)
            x[i] -= product
    for i in range(n):
        x[i] /= D[i]
    for i in range(n - 2, -1, -1):  # D L^T x = y
        for k in range(i + 1, n):
            np.multiply(L[k][i], x[k], out=product)
            x[i] -= product
    if index.size:
        x[:, :, index] = np.moveaxis(np.linalg.solve(
            np.moveaxis(Z[:, :, index], 2, 0), np.moveaxis(saved, 2, 0)), 0, 2)
    return x


def _impedance(assembly: Assembly, s, stiffness=None) -> np.ndarray:
    """``Z = s^2 M + K(s)`` of every variant, frequencies last: shape (d, d, N f)."""
    stiffness = assembly.stiffness_values(s) if stiffness is None else stiffness
    d = assembly.dof
    K = np.swapaxes(assembly.outer_products, 1, 2) @ stiffness                     # (N, d^2, f)
    Z = K.reshape(assembly.count, d, d, len(s)) + \
        assembly.mass[:, :, :, None] * (s ** 2)[None, None, None, :]
    if assembly.structural_stiffness is not None:
        structural_stiffness, structural_damping = assembly.structural()
        Z += structural_stiffness[..., None] + structural_damping[..., None] * s
    return np.moveaxis(Z, 0, 2).reshape(d, d, -1)


def receptance(assembly: Assembly, s) -> np.ndarray:
    """Method I for N variants: the receptance ``H(s) = [s^2 M + K(s)]^-1`` (Eq. 3), batched.

    Every element enters with its own complex K(s) (tables and structural
    damping included); ``q = H f`` for any generalised load ``f``.

    Parameters
    ----------
    assembly : Assembly
    s : ndarray, shape (f,)
        Complex frequencies, 1/s.

    Returns
    -------
    ndarray, shape (N, f, d, d)

    Examples
    --------
    >>> import numpy as np
    >>> import pt_active_mount as pam
    >>> assembly = pam.example("park-singh-passive").assembly()
    >>> H = pam.receptance(assembly, np.array([0.0 + 0j]))
    >>> bool(np.allclose(H[0, 0], np.linalg.inv(assembly.static_stiffness()[0])))
    True
    """
    d = assembly.dof
    identity = np.broadcast_to(np.eye(d)[:, :, None], (d, d, assembly.count * len(s)))
    H = symmetric_solve(_impedance(assembly, s), identity)             # (d, d, N f)
    return np.moveaxis(H.reshape(d, d, assembly.count, len(s)), (2, 3), (0, 1))


def direct_motions(assembly: Assembly, s, loads) -> np.ndarray:
    """Method I for N variants: ``q = [s^2 M + K(s)]^-1 f`` (Eq. 3) for given loads.

    Parameters
    ----------
    assembly : Assembly
    s : ndarray, shape (f,)
    loads : ndarray, shape (N, f, d, m)
        Generalised forces (`input_loads`).

    Returns
    -------
    ndarray, shape (N, f, d, m)

    Examples
    --------
    >>> import numpy as np
    >>> import pt_active_mount as pam
    >>> assembly = pam.example("park-singh-passive").assembly()
    >>> s = np.array([0.0 + 0j])
    >>> q = pam.direct_motions(assembly, s, pam.input_loads(assembly, s, ["Fz"]))
    >>> static = np.linalg.solve(assembly.static_stiffness()[0], [0, 0, 1, 0, 0, 0])
    >>> bool(np.allclose(q[0, 0, :, 0], static))
    True
    """
    n, f, d, m = loads.shape
    rhs = np.moveaxis(loads.reshape(n * f, d, m), 0, 2)                # (d, m, N f)
    q = symmetric_solve(_impedance(assembly, s), rhs)
    return np.moveaxis(q, 2, 0).reshape(n, f, d, m)


def _direct(system, s, inputs, outputs, mix):
    """Method I: ``[s^2 M + K(s)] q = f`` at every s at once, then the element forces.

    The loads of ``T, Fx..Mz`` do not depend on frequency and an actuator's is
    ``G_j^T K_TA(s)``; the motions are solved for all of them at once and
    written directly in the (outputs, inputs, frequencies) layout.
    """
    assembly = system.assembly()
    inputs = list(inputs)
    n_f = len(s)
    weights = np.eye(len(inputs)) if mix is None else np.asarray(mix)
    d = assembly.dof
    constant = np.zeros((d, len(inputs)))
    for k, name in enumerate(inputs):
        if name in assembly.load_names:
            constant[:, k] = assembly.load_matrix[:, assembly.load_names.index(name)]
    slots = assembly.slots
    actuated = [(slot, inputs.index(f"xa_{slot.mount}")) for slot in slots
                if slot.active and f"xa_{slot.mount}" in inputs]
    gains = {slot.label: slot.actuator_stiffness(s)[0] for slot, _ in actuated}
    e, points = len(slots), assembly.point_matrix
    full = np.empty((6 + e + len(points), weights.shape[1], n_f), dtype=complex)
    # the coordinates: the body's are the first outputs; a receiver's need a buffer of their own
    m = weights.shape[1]
    q = full[:6] if d == 6 else np.empty((d, m, n_f), dtype=complex)
    loads = constant @ weights                                          # (d, k), constant
    varying = {}                                                        # k -> (d, f)
    for slot, column in actuated:  # G_j^T K_TA(s) x_A (Eqs. 4-5, 19)
        for k in np.flatnonzero(weights[column]):
            term = slot.kinematics[0][:, None] * (weights[column, k] * gains[slot.label])
            varying[k] = varying[k] + term if k in varying else term
    stiffness = assembly.stiffness_values(s)                            # (1, slots, f)
    # base motion compresses element j by w_j = e_j . x_b: a load G_j^T K_j(s) w_j on the body
    base = assembly.base_weights(inputs)[0] @ weights                  # (slots, k)
    moved = np.flatnonzero(np.any(base != 0.0, axis=1))
    if moved.size:
        base_forces = base[moved, :, None] * stiffness[0][moved, None, :]     # (moved, k, f)
        through = np.tensordot(assembly.kinematics[0][moved].T, base_forces, axes=(1, 0))
        for k in np.flatnonzero(np.any(base[moved] != 0.0, axis=0)):
            varying[k] = varying[k] + through[:, k] if k in varying else through[:, k]
    impedance = _impedance(assembly, s, stiffness)
    if m > d:  # more load columns than coordinates: one inverse serves them all
        _inverse_times(symmetric_inverse(impedance), loads, varying, q)
    else:
        q[:] = loads[:, :, None]
        for k, term in varying.items():
            q[:, k] += term
        symmetric_solve(impedance, q, out=q)
    # F_T = K_TP c + K_TA x_A with c = -G q + e . x_b (Eq. 5)
    forces = full[6:6 + e]
    np.matmul(assembly.kinematics[0], q.reshape(d, -1), out=forces.reshape(e, -1))
    forces *= -stiffness[0][:, None, :]
    for slot, column in actuated:
        forces[slots.index(slot)] += weights[column][:, None] * gains[slot.label][None, :]
    if moved.size:
        forces[moved] += base_forces
    if len(points):
        np.matmul(points, q.reshape(d, -1), out=full[6 + e:].reshape(len(points), -1))
    if d != 6:
        full[:6] = q[:6]
    natural = list(DOF_NAMES) + [f"F_{slot.label}" for slot in slots] + \
        list(system.displacement_output_names)
    if list(outputs) == natural:
        return full
    return full[[natural.index(o) for o in outputs]]


def _inverse_times(H, loads, varying, q) -> None:
    """``q[:, k] = H (loads[:, k] + varying[k])`` for every column k, in place, entry by entry."""
    for k in range(loads.shape[1]):
        target = q[:, k]                                                # (d, f)
        nonzero = np.flatnonzero(loads[:, k])
        if nonzero.size:
            np.multiply(H[:, nonzero[0]], loads[nonzero[0], k], out=target)
            for j in nonzero[1:]:
                target += H[:, j] * loads[j, k]
        else:
            target[...] = 0.0
        if k in varying:
            term = varying[k]
            for j in range(len(term)):
                target += H[:, j] * term[j]


def _modal(system, s, inputs, outputs, mix):
    """Method II, Eq. (33): y = (C + s E) U (sI - Lambda)^-1 V^T g u + D u, pairs folded.

    A conjugate pair contributes ``R / (s - lam) + conj(R) / (s - conj(lam)) =
    (P + s Q) / D`` with ``D = s^2 - 2 Re(lam) s + |lam|^2`` and real ``P, Q``,
    so the whole response is one real matrix product of the real coefficients
    with the complex weights ``s^k / D`` (viewed as real), written directly in
    the (outputs * inputs, frequencies) layout of the result.  A complex
    ``mix`` column ``u = u_r + j u_i`` (a harmonic response's commands) makes
    the coefficients of ``u_r`` and ``u_i`` one complex matrix ``C_r + j C_i``:
    one complex product with the same weights, the same cost as the real one,
    and no pass to add the two.
    """
    modes = complex_modes(system)
    form = modes.first_order_form
    out_rows = [system.output_names.index(o) for o in outputs]
    g, feedthrough = _modal_inputs(system, form, inputs, out_rows)
    combined = mix is not None and np.iscomplexobj(mix)
    if combined:
        feedthrough = feedthrough @ mix
        mix = np.hstack([mix.real, mix.imag])
        g = g @ mix
    elif mix is not None:
        g, feedthrough = g @ mix, feedthrough @ mix
    picked = modes.picked
    lam = modes.eigenvalues[picked]
    U, V = modes.right[:, picked], modes.left[:, picked]
    projected = V.T @ g                                              # (r, m)
    residues = np.einsum("pr,rm->rpm", form.output_matrix[out_rows] @ U, projected)
    residues = residues.reshape(len(lam), -1)
    rate = np.einsum("pr,rm->rpm", form.output_rate_matrix[out_rows] @ U, projected)
    rate = rate.reshape(len(lam), -1)
    has_rate = bool(np.any(rate))
    real = np.abs(lam.imag) <= 1e-12 * np.maximum(np.abs(lam), 1e-300)
    pair = ~real
    # coefficients of s^0, s^1 (and s^2) over the modal denominators
    P = -2.0 * (residues[pair].real * lam[pair].real[:, None]
                + residues[pair].imag * lam[pair].imag[:, None])
    Q = 2.0 * residues[pair].real
    terms = [P, Q, residues[real].real]
    powers = [0, 1, 0]
    if has_rate:
        terms += [-2.0 * (rate[pair].real * lam[pair].real[:, None]
                          + rate[pair].imag * lam[pair].imag[:, None]),
                  2.0 * rate[pair].real, rate[real].real]
        powers += [1, 2, 1]
    coefficients = np.ascontiguousarray(np.concatenate(terms).T)     # (channels, K)
    bounds = np.concatenate([[0], np.cumsum([len(term) for term in terms])])
    K = bounds[-1]
    if combined:  # C_r + j C_i, (outputs, K)
        pairs = coefficients.reshape(len(outputs), 2, K)
        coefficients = pairs[:, 0] + 1j * pairs[:, 1]
    channels = coefficients.shape[0]
    result = np.empty((channels, len(s)), dtype=complex)
    a, b = -2.0 * lam[pair].real, np.abs(lam[pair]) ** 2
    stacked = np.empty((K, min(len(s), _CHUNK)), dtype=complex)
    for start in range(0, len(s), _CHUNK):
        block = s[start:start + _CHUNK]
        width = len(block)
        weights = stacked[:, :width]
        # 1 / D, s / D (and s^2 / D) written straight into their rows, with few passes
        denominator = np.add(block, a[:, None])
        denominator *= block
        denominator += b[:, None]
        rows = [weights[bounds[k]:bounds[k + 1]] for k in range(len(powers))]
        np.divide(1.0, denominator, out=rows[0])
        np.divide(1.0, block - lam[real].real[:, None], out=rows[2])
        # rows: pair 1/D, pair s/D, real 1/(s - lam) [, pair s/D, pair s^2/D, real s/(s - lam)]
        for k, base in ((1, 0), (3, 0), (4, 1), (5, 2))[:len(powers) - 2]:
            np.multiply(rows[base], block, out=rows[k])
        if width < stacked.shape[1]:
            weights = np.ascontiguousarray(weights)
        if combined:
            np.matmul(coefficients, weights, out=result[:, start:start + width])
        else:   # real coefficients times complex weights viewed as real: (K, 2 f)
            np.matmul(coefficients, weights.view(float),
                      out=result[:, start:start + width].view(float))
    response = result                                                # (channels, f)
    for power, term in enumerate(feedthrough):   # D_0 + s D_1 + s^2 D_2, where non-zero
        nonzero = np.flatnonzero(term.ravel())
        if nonzero.size:
            response[nonzero] += term.ravel()[nonzero, None] * (s ** power)[None, :]
    return response.reshape(len(outputs), -1, len(s))


def _modal_inputs(system, form, inputs, out_rows) -> tuple[np.ndarray, np.ndarray]:
    """The modal method's constant input matrix (n, m) and polynomial feedthrough (3, p, m).

    Loads and actuators come from the first-order form as they are; base
    motion as `proper_base_inputs` writes it.
    """
    names, base_names = system.input_names, system.base_input_names
    g = np.zeros((form.A.shape[0], len(inputs)))
    feedthrough = np.zeros((3, len(out_rows), len(inputs)))
    ordinary = [k for k, u in enumerate(inputs) if u in names]
    columns = [names.index(inputs[k]) for k in ordinary]
    g[:, ordinary] = form.input_matrix[:, columns]
    feedthrough[0][:, ordinary] = form.feedthrough[np.ix_(out_rows, columns)]
    moved = [k for k, u in enumerate(inputs) if u in base_names]
    if moved:
        h, d = system.cached("proper_base_inputs", lambda s: proper_base_inputs(form))
        columns = [base_names.index(inputs[k]) for k in moved]
        g[:, moved] = h[:, columns]
        feedthrough[:, :, moved] = d[:, out_rows][:, :, columns]
    return g, feedthrough


def _state_space(system, s, inputs, outputs, mix):
    moved = any(u in system.base_input_names for u in inputs)
    ss = state_space(system, base_motion=moved)
    omega = np.asarray(s.imag, dtype=float)
    # python-control sorts the frequencies: evaluate on the sorted grid, give them back in order
    distinct, back = np.unique(omega, return_inverse=True)
    data = control.frequency_response(ss, distinct).frdata  # (outputs, inputs, f), unsqueezed
    rows = [ss.output_labels.index(o) for o in outputs]
    data = data[rows][:, :, np.ravel(back)]
    # a base input is its displacement port plus s times its velocity port (s^2 acceleration)
    ports = base_ports(system) if moved else ()
    result = np.zeros((len(outputs), len(inputs), len(s)), dtype=complex)
    for k, name in enumerate(inputs):
        if name not in system.base_input_names:
            result[:, k] = data[:, ss.input_labels.index(name)]
            continue
        for power, port in enumerate(ports):
            column = ss.input_labels.index(name.replace("xb_", f"{port}_", 1))
            result[:, k] += data[:, column] * s ** power
    return result if mix is None else np.einsum("pmf,mk->pkf", result, mix)


def _substructured(system, s, inputs, outputs, mix):
    """Method I on a receiver known by its receptance (`substructured_response`)."""
    data = substructured_response(system, s, list(inputs), list(outputs),
                                  lambda held, s, i, o: _direct(held, s, i, o, None))
    return data if mix is None else np.einsum("pmf,mk->pkf", data, mix)


_IMPLEMENTATIONS = {"modal": _modal, "direct": _direct, "state-space": _state_space}


def _implementation(system, method: str):
    """The function of ``method``; Method I on an LTI or measured receiver substructures."""
    if _has_modes(system):
        return _IMPLEMENTATIONS[method]
    if method == "modal":
        system.require_coordinates("method='modal'")
    return _substructured if method == "direct" else _IMPLEMENTATIONS[method]


def base_load(system, forces) -> np.ndarray:
    """Load into the base from the element forces (axis 0 of ``forces``): ``-sum_j G_j^T F_j``."""
    G = system.base_kinematics()
    return -np.tensordot(G.T, forces, axes=(1, 0))


def check_frequencies(system, f_hz) -> None:
    """Refuse a frequency at an undamped resonance: the response is infinite there.

    Parameters
    ----------
    system : MountingSystem
    f_hz : ndarray
        Frequencies, Hz.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> pam.check_frequencies(pam.example("park-singh-active"), [10.0, 20.0])
    """
    require_system(system)
    if not system.assembly().has_transfer_functions or not _has_modes(system):
        return
    f = np.asarray(f_hz, dtype=float)
    for number, mode in enumerate(complex_modes(system), 1):
        lam = mode.eigenvalue
        if abs(lam.real) <= 1e-12 * abs(lam) and lam.imag > 0:
            hit = np.abs(f - mode.frequency_hz) <= 1e-9 * mode.frequency_hz
            if np.any(hit):
                raise ModelError(f"f_hz contains {float(f[hit][0])!r} Hz: mode {number} "
                                 f"({mode.frequency_hz:.6g} Hz, {mode.kind}, dominant "
                                 f"{','.join(mode.dominant)}) is undamped, its response is "
                                 "infinite at that frequency; leave it out or add damping")


def _has_modes(system) -> bool:
    """Whether the system's modes exist in the model (no receiver known by receptance only)."""
    return system.receiver is None or system.modal_receiver is not None


def _require_stable_poles(system, what: str) -> None:
    """On an `LTIReceiver`, the coupled state space's poles; a measured receptance has none."""
    if not hasattr(system.receiver, "velocity_system"):
        return
    poles = state_space(system).poles()
    growing = poles[poles.real > 1e-12 * np.abs(poles)]
    if growing.size:
        raise ModelError(f"{what}: system {system.name!r} on receiver {system.receiver.name!r} "
                         f"is unstable: poles {np.round(growing, 6).tolist()} grow "
                         "(Re lambda > 0), so no steady state exists; pass allow_unstable=True "
                         "for the formal response")


def require_stable(system, what: str) -> None:
    """Refuse a steady state of a system with growing modes (``Re lambda > 0``).

    Parameters
    ----------
    system : MountingSystem
    what : str
        The operation, for the message.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> pam.require_stable(pam.example("park-singh-active"), "harmonic_response")
    """
    require_system(system)
    if not system.assembly().has_transfer_functions:
        return
    if not _has_modes(system):
        _require_stable_poles(system, what)
        return
    growing = [(k, m) for k, m in enumerate(complex_modes(system), 1)
               if m.eigenvalue.real > 1e-12 * abs(m.eigenvalue)]
    if growing:
        listed = ", ".join(f"mode {k} ({m.frequency_hz:.4g} Hz, damping ratio "
                           f"{m.damping_ratio:.3g})" for k, m in growing)
        raise ModelError(f"{what}: system {system.name!r} is unstable: {listed} grow "
                         "(Re lambda > 0), so no steady state exists (an element with negative "
                         "damping?); pass allow_unstable=True for the formal response")


def _ground_motion(system, inputs, mix):
    """Inputs to compute and the mix that gives ``inputs``: `GROUND_INPUTS` move every base."""
    if not any(u in GROUND_INPUTS for u in inputs):
        return list(inputs), mix
    computed = [u for u in inputs if u not in GROUND_INPUTS]
    for u in inputs:
        if u in GROUND_INPUTS:
            computed += [b for b in system.base_input_names
                         if b.endswith(u[2:]) and b not in computed]
    combine = np.zeros((len(computed), len(inputs)))
    for k, u in enumerate(inputs):
        moved = [b for b in system.base_input_names if b.endswith(u[2:])] \
            if u in GROUND_INPUTS else [u]
        combine[[computed.index(b) for b in moved], k] = 1.0
    return computed, combine if mix is None else combine @ np.asarray(mix)


def evaluate_response(system, f_hz, inputs, outputs, method, mix=None):
    """(f, inputs, outputs, data[output, input, frequency]); the base load comes from the forces.

    ``mix`` (inputs x k), if given, combines the inputs: the data then has ``k``
    columns, ``data[:, j] = sum_i H[:, i] mix[i, j]`` (e.g. the torque and the
    actuator commands of a harmonic response in one column).
    """
    if method not in METHODS:
        raise ModelError(f"method = {method!r}: must be one of {METHODS}")
    f = frequency_grid(f_hz)
    if inputs is None:
        inputs = system.input_names
    inputs = select_signals("inputs", inputs, system.input_names + system.base_input_names
                            + GROUND_INPUTS)
    computed, mix = _ground_motion(system, inputs, mix)
    if outputs is None:
        outputs = list(system.output_names)
    outputs = select_signals("outputs", outputs, system.output_names + BASE_LOAD_NAMES)
    if method != "direct":
        system.require_transfer_functions(f"method={method!r}")
    check_frequencies(system, f)
    needed = [o for o in outputs if o not in BASE_LOAD_NAMES]
    wants_base = len(needed) < len(outputs)
    if wants_base:
        needed += [n for n in system.force_output_names if n not in needed]
    data = _implementation(system, method)(system, 2j * np.pi * f, computed, needed, mix)
    if wants_base:
        rows = dict(zip(needed, data))
        forces = np.stack([rows[n] for n in system.force_output_names])
        rows.update(zip(BASE_LOAD_NAMES, base_load(system, forces)))
        data = np.stack([rows[o] for o in outputs])
    return f, inputs, outputs, data


def frequency_response(system, f_hz, inputs=None, outputs=None,
                       method: str = "modal") -> control.FrequencyResponseData:
    """Frequency response of a mounting system, by any of three methods.

    Parameters
    ----------
    system : MountingSystem
    f_hz : array_like
        Frequencies in Hz (finite, >= 0).
    inputs, outputs : list of str, optional
        Signal names (default all): inputs ``T``, ``Fx``..``Mz``, ``xa_<mount>``
        (default), and on request base motion: ``xb_<mount>_<x|y|z>`` and
        `GROUND_INPUTS` (m, see ``docs/ports.md``); outputs ``x``..``rz``,
        ``F_<mount>_<axis>``, ``x_<point>``... (default), and on request the
        load into the base, `BASE_LOAD_NAMES`.
    method : {"modal", "direct", "state-space"}
        Method II (modal expansion, Eq. 33), Method I (direct inversion with
        the elements' K(j w), the only one that takes measured tables and
        structural damping), or python-control's own evaluation (base motion
        through the displacement and rate ports of
        ``state_space(system, base_motion=True)``).

    Returns
    -------
    control.FrequencyResponseData
        Shape (outputs, inputs, frequencies), with the signal names, so that
        `control.bode_plot` and the rest of python-control work on it; its
        ``omega`` is in rad/s.

    Examples
    --------
    >>> import numpy as np
    >>> import pt_active_mount as pam
    >>> system = pam.example("park-singh-active")
    >>> frd = pam.frequency_response(system, [5.0, 20.0], inputs=["T"], outputs=["rx"])
    >>> frd.frdata.shape, frd.input_labels, frd.output_labels
    ((1, 1, 2), ['T'], ['rx'])
    >>> direct = pam.frequency_response(system, [5.0, 20.0], ["T"], ["rx"], method="direct")
    >>> bool(np.allclose(frd.frdata, direct.frdata, rtol=1e-9))
    True
    """
    require_system(system)
    f, inputs, outputs, data = evaluate_response(system, f_hz, inputs, outputs, method)
    return _frequency_response_data(data, 2 * np.pi * f, inputs, outputs, system.name)


def _frequency_response_data(data, omega, inputs, outputs, name):
    """A named FRD that holds ``data`` itself: python-control's constructor would copy it.

    The FRD is built on a one-frequency placeholder, then given the array and
    the frequencies (as its copy constructor does with another FRD's arrays).
    """
    frd = control.FrequencyResponseData(np.zeros(data.shape[:2] + (1,), dtype=complex),
                                         omega[:1], inputs=inputs, outputs=outputs, name=name)
    frd.frdata, frd.omega = data, omega
    return frd


def _commands(system, commands, count: int) -> dict:
    """``{mount: (amplitude_m, phase_deg)}``, each a number or one per frequency (``count``).

    Accepted: ``(amplitude_m, phase_deg)`` pairs; complex phasors ``X_A e^{j phi_A}``
    (m), one number or one per frequency; an `ActuatorDesign` (its ``as_commands()``).
    """
    if commands is None:
        return {}
    if callable(getattr(commands, "as_commands", None)):    # a design: its own commands
        commands = commands.as_commands()
    if not isinstance(commands, dict):
        raise ModelTypeError(f"commands = {commands!r:.80}: must be a dict mount -> "
                             "(amplitude_m, phase_deg) or -> complex phasors (m), or an "
                             "ActuatorDesign")
    checked = {}
    for mount, command in commands.items():
        identifier("actuator mount", mount)
        where = f"commands[{mount!r}]"
        if mount not in [m.name for m in system.mounts]:
            raise ModelError(f"{where}: unknown mount; {system.name!r} has mounts "
                             f"{[m.name for m in system.mounts]}")
        if mount not in system.active_mounts:
            raise ModelError(f"{where}: not an active mount of {system.name!r}; "
                             f"active mounts are {list(system.active_mounts)}")
        checked[mount] = _command(where, command, count)
    return checked


def _command(where: str, command, count: int) -> tuple:
    """One actuator's command as (amplitude, phase): floats, or arrays of ``count``."""
    if isinstance(command, (str, bytes)):
        raise ModelTypeError(f"{where} = {command!r:.80}: must be (amplitude_m, phase_deg) or "
                             "a complex phasor (m)")
    # (amplitude, phase), each a number or an array; complex values are phasors instead
    pair = isinstance(command, (tuple, list)) and len(command) == 2 and not any(
        np.iscomplexobj(v) for v in command)
    values = None if pair else np.asarray(command)
    if values is not None and np.iscomplexobj(values) and values.ndim <= 1:   # phasors
        if values.ndim == 1 and values.size != count:
            raise ModelError(f"{where}: {values.size} phasors for {count} frequencies; give "
                             "one phasor, or one per frequency")
        if not np.all(np.isfinite(values)):
            raise ModelError(f"{where}: phasors must be finite")
        if values.ndim == 0:
            return float(abs(values)), float(np.degrees(np.angle(values)))
        return np.abs(values), np.degrees(np.angle(values))
    if pair:
        amplitude, phase = (np.asarray(v, dtype=float) if np.ndim(v) else v for v in command)
        if np.ndim(amplitude) == 0 and np.ndim(phase) == 0:
            return (real_number(f"{where} amplitude", amplitude, minimum=0.0),
                    real_number(f"{where} phase_deg", phase))
        for name, part in (("amplitude", amplitude), ("phase_deg", phase)):
            if np.ndim(part) not in (0, 1) or (np.ndim(part) == 1 and len(part) != count):
                raise ModelError(f"{where} {name}: one number or one per frequency ({count}), "
                                 f"not shape {np.shape(part)}")
            if not np.all(np.isfinite(part)):
                raise ModelError(f"{where} {name}: must be finite")
        if np.any(np.asarray(amplitude) < 0):
            raise ModelError(f"{where} amplitude: must be >= 0 m")
        return (np.broadcast_to(amplitude, (count,)).astype(float),
                np.broadcast_to(phase, (count,)).astype(float))
    raise ModelError(f"{where} = {command!r:.80}: must be (amplitude_m, phase_deg), each a "
                     "number or one per frequency, or complex phasors X_A e^(j phi_A) in m")


@dataclass(frozen=True)
class HarmonicResponse(Result):
    """Complex amplitudes of every output under a harmonic torque and actuator commands.

    ``y(t) = Re(Y e^{j w t})`` for ``T(t) = T_eng e^{j w t}`` and
    ``x_A(t) = X_A e^{j (w t + phi_A)}``; phases are relative to the torque.

    Attributes
    ----------
    system_name : str
    f_hz : ndarray
    outputs : tuple of str
    amplitudes : ndarray, complex, shape (outputs, frequencies)
    torque : float
        T_eng, N m.
    commands : dict
        Actuator commands: mount -> (amplitude m, phase deg), each a number or
        one per frequency.
    method : str
    base : dict
        Base motion: input (``xb_<mount>_<axis>`` or `GROUND_INPUTS`) ->
        (amplitude m, phase deg); empty on the fixed ground.
    system : MountingSystem
        The system it came from (`mount_forces`, `base_load` and the plots take
        its geometry from it).

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> response = pam.harmonic_response(pam.example("park-singh-active"), [10.0, 20.0])
    >>> response.amplitudes.shape, response.outputs[3]
    ((18, 2), 'rx')
    """

    system_name: str
    f_hz: np.ndarray
    outputs: tuple
    amplitudes: np.ndarray
    torque: float
    commands: dict
    method: str
    base: dict = field(default_factory=dict)
    system: Any = field(default=None, repr=False, compare=False)

    def __getitem__(self, output: str) -> np.ndarray:
        """The complex amplitude of one output over frequency."""
        if output not in self.outputs:
            raise ModelError(f"output {output!r}: unknown; the outputs are {list(self.outputs)}")
        return self.amplitudes[self.outputs.index(output)]

    def magnitude(self, output: str) -> np.ndarray:
        """``|Y|`` of one output."""
        return np.abs(self[output])

    def significant_magnitude(self, output: str) -> np.ndarray:
        """``|Y|`` with round-off as 0: below `ROUNDOFF` of the largest output of its kind.

        The kind is motion or load (`roundoff_scale`).

        Parameters
        ----------
        output : str
        """
        return np.abs(self.significant(output))

    def significant(self, output: str) -> np.ndarray:
        """The complex amplitude with round-off as exactly 0 (see `significant_magnitude`).

        Parameters
        ----------
        output : str
        """
        return without_roundoff(self[output], roundoff_scale(self.outputs, self.amplitudes,
                                                             output))

    def zero_outputs(self) -> tuple:
        """The outputs that are 0 at every frequency, to round-off: still by symmetry."""
        return tuple(name for name in self.outputs if not self.significant(name).any())

    def phase_deg(self, output: str) -> np.ndarray:
        """Phase of one output relative to the torque, degrees in [0, 360) (`phase_deg`)."""
        return phase_deg(self[output])

    def acceleration(self, output: str) -> np.ndarray:
        """Complex acceleration ``-w^2 Y`` of a motion output: m/s^2 (rad/s^2 for a rotation).

        Parameters
        ----------
        output : str
            A displacement or rotation output (``z``, ``b_seat_rail_z``, ...).
        """
        if signal_unit(output) not in ("m", "rad"):
            raise ModelError(f"output {output!r}: is a {signal_unit(output)} signal; an "
                             "acceleration exists for motions (m, rad) only")
        return -(2 * np.pi * self.f_hz) ** 2 * self[output]

    def acceleration_db(self, output: str) -> np.ndarray:
        """The acceleration level ``20 log10(|a| / 1e-6 m/s^2)``, dB re 1e-6 m/s^2.

        Round-off (`significant`) and 0 Hz are ``-inf`` dB: no acceleration.

        Parameters
        ----------
        output : str
            A translation output (m).
        """
        if signal_unit(output) != "m":
            raise ModelError(f"output {output!r}: acceleration levels in dB re 1e-6 m/s^2 are "
                             "for translations (m)")
        magnitude = np.abs(-(2 * np.pi * self.f_hz) ** 2 * self.significant(output))
        with np.errstate(divide="ignore"):
            return 20.0 * np.log10(magnitude / ACCELERATION_REFERENCE)

    def _system(self):
        if self.system is None:
            raise ModelError(f"this response of {self.system_name!r} keeps no system (it was "
                             "built by hand); use harmonic_response()")
        return self.system

    def base_load(self) -> np.ndarray:
        """Total force (N) and moment about the CG (N m) into the base, global frame.

        Each element pushes the base with ``-w F_T`` at its mount point, so the
        load is ``-sum_j G_j^T F_T,j``; shape (6, frequencies), ordered as
        `BASE_LOAD_NAMES`; from the geometry of the system the response came from.
        """
        system = self._system()
        forces = np.array([self[name] for name in system.force_output_names])
        return base_load(system, forces)

    def mount_forces(self, frame: str = "principal") -> dict:
        """Transmitted force of every mount: mount -> (3, frequencies) complex, N.

        ``frame="principal"``: along the mount's local x, y, z (compression
        positive, as the outputs); ``"global"``: the force the mount exerts on
        the body, ``Theta @ F_principal``, in global X, Y, Z (the mounts of the
        system the response came from).
        """
        if frame not in ("principal", "global"):
            raise ModelError(f"frame = {frame!r}: must be 'principal' or 'global'")
        result = {}
        for mount in self._system().mounts:
            local = np.zeros((3, len(self.f_hz)), dtype=complex)
            for j, axis in enumerate(AXES):
                name = f"F_{mount.name}_{axis}"
                if name in self.outputs:
                    local[j] = self[name]
            result[mount.name] = local if frame == "principal" else mount.rotation @ local
        return result

    def table(self) -> str:
        """Peak magnitude of every output, its unit and the frequency where it occurs."""
        lines = [f"{'output':<10} {'peak':>15} {'unit':<4} {'at [Hz]':>8}"]
        for name in self.outputs:
            magnitude = self.significant_magnitude(name)
            k = int(np.argmax(magnitude))
            at = f"{self.f_hz[k]:8.2f}" if magnitude[k] else f"{'-':>8}"
            lines.append(f"{name:<10} {magnitude_text(magnitude[k]):>15} {signal_unit(name):<4} "
                         f"{at}")
        if self.zero_outputs():
            lines.append(f"{ZERO_TEXT}: below {ROUNDOFF:g} of the largest motion (or load) at "
                         "every frequency")
        return "\n".join(lines)

    def plot(self, **options):
        """The CG motions over frequency: `plot_motions` (its keywords are accepted)."""
        from ..presentation.plots import plot_motions
        return plot_motions(self, **options)

    def as_dict(self) -> dict:
        """The JSON form of the command line's ``frf --json``.

        Amplitudes below `ROUNDOFF` of the largest output of their unit are
        written as exact zeros; ``zero_by_symmetry`` lists the outputs that are
        zero at every frequency.
        """
        moved = {"base": {name: {"amplitude": a, "phase_deg": p}
                          for name, (a, p) in self.base.items()}} if self.base else {}
        return {"system": self.system_name, "method": self.method, "torque": self.torque,
                "actuators": {m: {"amplitude": np.asarray(a).tolist(),
                                  "phase_deg": np.asarray(p).tolist()}
                              for m, (a, p) in self.commands.items()}, **moved,
                "frequency_hz": self.f_hz.tolist(),
                "response": {name: {"real": values.real.tolist(), "imag": values.imag.tolist()}
                             for name, values in ((n, self.significant(n))
                                                  for n in self.outputs)},
                "zero_by_symmetry": list(self.zero_outputs()), "roundoff": ROUNDOFF}


def _base_motion(system, base) -> dict:
    if base is None:
        return {}
    if not isinstance(base, dict):
        raise ModelTypeError(f"base = {base!r:.80}: must be a dict input -> (amplitude_m, "
                             "phase_deg), e.g. {'xb_z': (1e-3, 0.0)}")
    names = system.base_input_names + GROUND_INPUTS
    checked = {}
    for name, motion in base.items():
        if name not in names:
            mounts = list(dict.fromkeys(slot.mount.name for slot in system.element_slots()))
            raise ModelError(f"base[{name!r}]: unknown base input; {system.name!r} has "
                             f"{list(GROUND_INPUTS)} (the whole ground) and "
                             f"xb_<mount>_<x|y|z> for the mounts {mounts}")
        if isinstance(motion, (str, bytes)) or np.ndim(motion) != 1 or len(motion) != 2:
            raise ModelError(f"base[{name!r}] = {motion!r}: must be (amplitude_m, phase_deg)")
        checked[name] = (real_number(f"base[{name!r}] amplitude", motion[0], minimum=0.0),
                         real_number(f"base[{name!r}] phase_deg", motion[1]))
    return checked


def harmonic_response(system, f_hz, torque: float = 100.0, commands=None,
                      method: str = "modal", outputs=None,
                      allow_unstable: bool = False, base=None) -> HarmonicResponse:
    """Response to ``T_eng e^{j w t}``, actuator commands and base motion, by superposition.

    Each active mount may be driven with ``X_A e^{j (w t + phi_A)}`` and each
    base attachment moved with ``X_b e^{j (w t + phi_b)}`` (global axes; see
    ``docs/ports.md``); phases are relative to the torque.

    Parameters
    ----------
    system : MountingSystem
    f_hz : array_like
        Frequencies, Hz.
    torque : float
        ``T_eng``, N m (default 100 N m, as in the paper's Figs. 8-12).
    commands : dict or ActuatorDesign, optional
        ``{mount: (amplitude_m, phase_deg)}`` (each a number or one per
        frequency), ``{mount: phasor}`` with complex ``X_A e^{j phi_A}`` in m (one,
        or one per frequency), or an `ActuatorDesign` on the same frequencies
        (its optimal commands); phases relative to the torque.
    method : {"modal", "direct", "state-space"}
    outputs : list of str, optional
        Default: every output of the system; `BASE_LOAD_NAMES` may be added.
    allow_unstable : bool
        A system with growing modes has no steady state and is refused
        (`require_stable`); ``True`` returns the formal response all the same.
    base : dict, optional
        ``{input: (amplitude_m, phase_deg)}`` with inputs
        ``xb_<mount>_<x|y|z>`` (`MountingSystem.base_input_names`) or
        `GROUND_INPUTS` (``"xb_z"``: the whole ground, a uniform road input).

    Returns
    -------
    HarmonicResponse
        The complex amplitudes of every output, by superposition.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> system = pam.example("park-singh-active")
    >>> off = pam.harmonic_response(system, [20.0])
    >>> on = pam.harmonic_response(system, [20.0], commands={"m1": (1.5e-3, 180.0)})
    >>> bool(on.magnitude("rx")[0] < off.magnitude("rx")[0])
    True
    >>> road = pam.harmonic_response(system, [8.0], torque=0.0, base={"xb_z": (1e-3, 0.0)})
    >>> round(float(road.magnitude("z")[0] * 1e3), 3)   # mm of bounce per mm of road
    1.124
    """
    require_system(system)
    torque = real_number("torque", torque)
    f = frequency_grid(f_hz)
    commands = _commands(system, commands, len(f))
    base = _base_motion(system, base)
    if not allow_unstable:
        require_stable(system, "harmonic_response()")
    inputs = ["T"] + [f"xa_{m}" for m in commands] + list(base)
    phasors = [np.asarray(a) * np.exp(1j * np.radians(p))
               for a, p in list(commands.values()) + list(base.values())]
    if all(np.ndim(v) == 0 for v in phasors):
        # the amplitudes fold into the residues: one complex input combination, not one
        # response per input
        amplitude = np.array([torque] + phasors)
        f, _, outputs, data = evaluate_response(system, f, inputs, outputs, method,
                                                amplitude[:, None])
        amplitudes = data[:, 0, :]
    else:   # commands per frequency (a design's): each input's response, weighted per f
        weights = np.array([np.broadcast_to(v, f.shape) for v in [torque] + phasors])
        f, _, outputs, data = evaluate_response(system, f, inputs, outputs, method)
        amplitudes = np.einsum("oif,if->of", data, weights)
    return HarmonicResponse(system.name, f, tuple(outputs), amplitudes, torque, commands, method,
                            base, system)


def transmissibility(system, f_hz, inputs=None, method: str = "modal") \
        -> control.FrequencyResponseData:
    """Load into the base per unit input: force and moment (`BASE_LOAD_NAMES`) over each input.

    For a force input the force rows are the classical (dimensionless) force
    transmissibility; for the torque ``T`` the moment rows are the torque
    transmissibility and the force rows are in N per N m.

    Parameters
    ----------
    system : MountingSystem
        The mounting system.
    f_hz : array_like
        Frequencies, Hz.
    inputs : list of str, optional
        Input names (default all).
    method : {"modal", "direct", "state-space"}
        Frequency-response method (see `frequency_response`).

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> frd = pam.transmissibility(pam.example("park-singh-passive"), [0.0], inputs=["Fz"])
    >>> round(float(abs(frd.frdata[2, 0, 0])), 9)   # static: the base carries the whole load
    1.0
    """
    require_system(system)
    return frequency_response(system, f_hz, inputs, list(BASE_LOAD_NAMES), method)


def base_transmissibility(system, f_hz, inputs=GROUND_INPUTS, outputs=None,
                          method: str = "modal") -> control.FrequencyResponseData:
    """Response per unit base displacement: motion transmissibility (m/m, rad/m) and forces (N/m).

    With the default inputs the whole ground translates (a uniform road
    input along x, y, z); ``xb_<mount>_<axis>`` moves one attachment.  At
    0 Hz a uniform translation carries the body along rigidly (``x/xb_x = 1``)
    and compresses no element.

    Parameters
    ----------
    system : MountingSystem
    f_hz : array_like
        Frequencies, Hz.
    inputs : list of str
        `GROUND_INPUTS` and/or `MountingSystem.base_input_names`.
    outputs : list of str, optional
        Default every output; `BASE_LOAD_NAMES` may be added.
    method : {"modal", "direct", "state-space"}

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> frd = pam.base_transmissibility(pam.example("park-singh-passive"), [0.0], ["xb_z"], ["z"])
    >>> round(float(abs(frd.frdata[0, 0, 0])), 9)
    1.0
    """
    require_system(system)
    if isinstance(inputs, str):
        inputs = [inputs]
    inputs = list(inputs)
    moving = system.base_input_names + GROUND_INPUTS
    others = [u for u in inputs if u not in moving]
    if others:
        raise ModelError(f"inputs {others}: not base motion; base_transmissibility() takes "
                         f"{list(GROUND_INPUTS)} and xb_<mount>_<x|y|z> (use "
                         "frequency_response() for loads and actuators)")
    return frequency_response(system, f_hz, inputs, outputs, method)
