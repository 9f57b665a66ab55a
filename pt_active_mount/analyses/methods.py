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


import control
import numpy as np

from ..core.linalg import symmetric_inverse, symmetric_solve
from ..core.signals import select_signals
from ..errors import ModelError
from ..formulations.first_order import proper_base_inputs
from ..formulations.statespace import base_ports, state_space
from ..model.assembly import Assembly
from ..model.body import DOF_NAMES
from ..model.system import require_system
from ..validation import frequency_grid
from .modes import complex_modes
from .substructuring import substructured_response

__all__ = ["input_loads", "receptance", "direct_motions"]

#: The frequency-response methods.
_METHODS = ("modal", "direct", "state-space")

#: Reference of acceleration levels, m/s^2 (``dB re 1e-6 m/s^2``).
_ACCELERATION_REFERENCE = 1e-6

#: The whole ground translating along a global axis (m): every mount's base moves alike.
_GROUND_INPUTS = ("xb_x", "xb_y", "xb_z")

#: Names of the total load into the base: force (N) and moment about the CG (N m), global frame.
_BASE_LOAD_NAMES = ("base_Fx", "base_Fy", "base_Fz", "base_Mx", "base_My", "base_Mz")

# frequencies per block of the modal evaluation (bounds the memory, not a per-point loop)
_CHUNK = 32768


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

    Returns
    -------
    ndarray
        Complex, shape (N, f, d, inputs).

    See Also
    --------
    receptance : the motions these loads produce
    direct_motions : Method I

    Examples
    --------
    >>> import numpy as np
    >>> import pt_active_mount as pam
    >>> loads = pam.core.input_loads(pam.example("park-singh-active").assembly(), np.array([1j]), ["T"])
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

    See Also
    --------
    direct_motions : Method I
    input_loads : the loads it is applied to

    Examples
    --------
    >>> import numpy as np
    >>> import pt_active_mount as pam
    >>> assembly = pam.example("park-singh-passive").assembly()
    >>> H = pam.core.receptance(assembly, np.array([0.0 + 0j]))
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

    See Also
    --------
    receptance : Method II
    frf : the user-facing result

    Examples
    --------
    >>> import numpy as np
    >>> import pt_active_mount as pam
    >>> assembly = pam.example("park-singh-passive").assembly()
    >>> s = np.array([0.0 + 0j])
    >>> q = pam.core.direct_motions(assembly, s, pam.core.input_loads(assembly, s, ["Fz"]))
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


def _base_load(system, forces) -> np.ndarray:
    """Load into the base from the element forces (axis 0 of ``forces``): ``-sum_j G_j^T F_j``."""
    G = system.base_kinematics()
    return -np.tensordot(G.T, forces, axes=(1, 0))


def _check_frequencies(system, f_hz) -> None:
    """Refuse a frequency at an undamped resonance: the response is infinite there.

    Parameters
    ----------
    system : MountingSystem
    f_hz : ndarray
        Frequencies, Hz.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> from pt_active_mount.analyses.methods import _check_frequencies
    >>> _check_frequencies(pam.example("park-singh-active"), [10.0, 20.0])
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
    return system.receiver is None or system.receiver.in_coordinates


def _require_stable_poles(system, what: str) -> None:
    """On an `LTIReceiver`, the coupled state space's poles; a measured receptance has none."""
    if system.receiver is None or system.receiver.kind != "lti":
        return
    poles = state_space(system).poles()
    growing = poles[poles.real > 1e-12 * np.abs(poles)]
    if growing.size:
        raise ModelError(f"{what}: system {system.name!r} on receiver {system.receiver.name!r} "
                         f"is unstable: poles {np.round(growing, 6).tolist()} grow "
                         "(Re lambda > 0), so no steady state exists; pass allow_unstable=True "
                         "for the formal response")


def _require_stable(system, what: str) -> None:
    """Refuse a steady state of a system with growing modes (``Re lambda > 0``).

    Parameters
    ----------
    system : MountingSystem
    what : str
        The operation, for the message.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> from pt_active_mount.analyses.methods import _require_stable
    >>> _require_stable(pam.example("park-singh-active"), "harmonic_response")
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
    """Inputs to compute and the mix that gives ``inputs``: ``xb_x``, ``xb_y``, ``xb_z`` move every base."""
    if not any(u in _GROUND_INPUTS for u in inputs):
        return list(inputs), mix
    computed = [u for u in inputs if u not in _GROUND_INPUTS]
    for u in inputs:
        if u in _GROUND_INPUTS:
            computed += [b for b in system.base_input_names
                         if b.endswith(u[2:]) and b not in computed]
    combine = np.zeros((len(computed), len(inputs)))
    for k, u in enumerate(inputs):
        moved = [b for b in system.base_input_names if b.endswith(u[2:])] \
            if u in _GROUND_INPUTS else [u]
        combine[[computed.index(b) for b in moved], k] = 1.0
    return computed, combine if mix is None else combine @ np.asarray(mix)


def _evaluate_response(system, f_hz, inputs, outputs, method, mix=None):
    """(f, inputs, outputs, data[output, input, frequency]); the base load comes from the forces.

    ``mix`` (inputs x k), if given, combines the inputs: the data then has ``k``
    columns, ``data[:, j] = sum_i H[:, i] mix[i, j]`` (e.g. the torque and the
    actuator commands of a harmonic response in one column).
    """
    if method not in _METHODS:
        raise ModelError(f"method = {method!r}: must be one of {_METHODS}")
    f = frequency_grid(f_hz)
    if inputs is None:
        inputs = system.input_names
    inputs = select_signals("inputs", inputs, system.input_names + system.base_input_names
                            + _GROUND_INPUTS)
    computed, mix = _ground_motion(system, inputs, mix)
    if outputs is None:
        outputs = list(system.output_names)
    outputs = select_signals("outputs", outputs, system.output_names + _BASE_LOAD_NAMES)
    if method != "direct":
        system.require_transfer_functions(f"method={method!r}")
    _check_frequencies(system, f)
    needed = [o for o in outputs if o not in _BASE_LOAD_NAMES]
    wants_base = len(needed) < len(outputs)
    if wants_base:
        needed += [n for n in system.force_output_names if n not in needed]
    data = _implementation(system, method)(system, 2j * np.pi * f, computed, needed, mix)
    if wants_base:
        rows = dict(zip(needed, data))
        forces = np.stack([rows[n] for n in system.force_output_names])
        rows.update(zip(_BASE_LOAD_NAMES, _base_load(system, forces)))
        data = np.stack([rows[o] for o in outputs])
    return f, inputs, outputs, data
