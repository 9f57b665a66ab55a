"""Batched evaluation of many design variants: modes (and frequency responses) at once.

`sweep` varies named parameters (`parameter_names`) over a grid or a list of
samples.  It does not build a system or a python-control object per variant:
element realisations are computed once per distinct parameter set, the
first-order matrices of all variants are assembled with numpy broadcasting and
the eigenproblems are solved as one stacked ``numpy.linalg.eig``.  Variants go
in chunks (bounded memory), optionally to any `concurrent.futures.Executor`.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from .errors import ModelError, ModelTypeError
from .mounts import AXES
from .elements import Rubber
from .parameters import element_with, get_parameter, parameter_names, with_parameters

__all__ = ["sweep", "SweepResult"]

_REPEATED = 1e-9


@dataclass(frozen=True)
class SweepResult:
    """Modes (and optionally responses) of every variant, as arrays with named axes.

    Attributes
    ----------
    names : tuple of str
        The varied parameters.
    values : ndarray, shape (variants, parameters)
        Their values per variant (columns in the order of `names`).
    grid_shape : tuple or None
        For a grid sweep, the shape to reshape the variant axis into (one axis
        per parameter, in order); ``None`` for samples.
    frequencies_hz, damping_ratios : ndarray, shape (variants, modes)
        Sorted by frequency within each variant, one entry per
        complex-conjugate pair or real eigenvalue; NaN pads a variant with
        fewer modes than the others (a mode turned overdamped).
    is_body : ndarray of bool, shape (variants, modes)
        ``kind == "body"`` (as in `complex_modes`).
    kinetic_energy : ndarray, shape (variants, modes, 6)
        Kinetic-energy fractions over x..rz (full mass matrix).
    roll_purity : ndarray, shape (variants,)
        Roll-mode purity (`roll_purity`) of every variant.
    response : ndarray or None, shape (variants, frequencies, 6, inputs)
        Frequency response of the CG motions (direct method), if requested.
    response_frequency_hz : ndarray or None
    response_inputs : tuple of str

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> result = pam.sweep(pam.example("park-singh-passive"), {"m1.z.k": [2.5e5, 3e5]})
    >>> result.names, result.body_frequencies_hz().shape
    (('m1.z.k',), (2, 6))
    """

    names: tuple
    values: np.ndarray
    grid_shape: tuple | None
    frequencies_hz: np.ndarray
    damping_ratios: np.ndarray
    is_body: np.ndarray
    kinetic_energy: np.ndarray
    roll_purity: np.ndarray
    response: np.ndarray | None
    response_frequency_hz: np.ndarray | None
    response_inputs: tuple

    def body_frequencies_hz(self) -> np.ndarray:
        """The six body-mode frequencies of every variant, ascending, shape (variants, 6)."""
        masked = np.where(self.is_body, self.frequencies_hz, np.inf)
        return np.sort(masked, axis=1)[:, :6]

    def variant(self, system, index: int):
        """The `MountingSystem` of one variant (built on request)."""
        return with_parameters(system, dict(zip(self.names, map(float, self.values[index]))))


def _variants(system, parameters, grid):
    if not isinstance(parameters, dict) or not parameters:
        raise ModelError(f"parameters = {parameters!r}: a dict name -> values, at least one")
    known = parameter_names(system)
    names, columns = [], []
    for name, values in parameters.items():
        if name not in known:
            raise ModelError(f"parameters: {name!r} is not a parameter of {system.name!r}; see "
                             "parameter_names(system)")
        if isinstance(values, (str, bytes)):
            raise ModelTypeError(f"parameters[{name!r}] = {values!r}: must be numbers")
        try:
            array = np.asarray(values, dtype=float)
        except (TypeError, ValueError):
            raise ModelTypeError(f"parameters[{name!r}]: must be numbers") from None
        if array.ndim != 1 or array.size == 0 or not np.all(np.isfinite(array)):
            raise ModelError(f"parameters[{name!r}]: must be a non-empty 1-D array of finite "
                             f"numbers, has shape {array.shape}")
        names.append(name)
        columns.append(array)
    if grid:
        shape = tuple(len(c) for c in columns)
        values = np.array(list(itertools.product(*columns))) if len(columns) > 1 else \
            columns[0][:, None]
        return tuple(names), values.reshape(-1, len(columns)), shape
    lengths = {len(c) for c in columns}
    if len(lengths) != 1:
        raise ModelError(f"parameters: samples need equal lengths, got "
                         f"{dict(zip(names, map(len, columns)))} (use grid=True for a grid)")
    return tuple(names), np.column_stack(columns), None


def _rotations(angles_deg):
    a, b, c = np.radians(angles_deg).T
    ca, sa, cb, sb, cc, sc = np.cos(a), np.sin(a), np.cos(b), np.sin(b), np.cos(c), np.sin(c)
    one, zero = np.ones_like(a), np.zeros_like(a)
    rx = np.stack([one, zero, zero, zero, ca, -sa, zero, sa, ca], -1).reshape(-1, 3, 3)
    ry = np.stack([cb, zero, sb, zero, one, zero, -sb, zero, cb], -1).reshape(-1, 3, 3)
    rz = np.stack([cc, -sc, zero, sc, cc, zero, zero, zero, one], -1).reshape(-1, 3, 3)
    return rz @ ry @ rx


def _kinematics(locations, angles):
    """G = Theta^T [I, -skew(r)] for stacks of locations and angles: (n, 3, 6)."""
    x, y, z = locations.T
    zero = np.zeros_like(x)
    minus_skew = np.stack([zero, z, -y, -z, zero, x, y, -x, zero], -1).reshape(-1, 3, 3)
    T = np.concatenate([np.broadcast_to(np.eye(3), minus_skew.shape), minus_skew], axis=2)
    return np.swapaxes(_rotations(angles), 1, 2) @ T


def _per_variant(values, function):
    """Evaluate ``function(row)`` once per distinct row of ``values``; returns (results, index)."""
    unique, inverse = np.unique(values, axis=0, return_inverse=True)
    return [function(row) for row in unique], np.asarray(inverse).ravel()


def _stack(results, index, attribute):
    return np.stack([np.asarray(getattr(r, attribute) if isinstance(attribute, str)
                                else attribute(r)) for r in results])[index]


def _assemble(system, names, values):
    """Batched first-order matrices: mass (n,6,6), and per-slot arrays for the expansion."""
    n = len(values)
    column = {name: values[:, k] for k, name in enumerate(names)}

    def current(name):
        return column[name] if name in column else np.full(n, get_parameter(system, name))

    # body
    body_names = [nm for nm in names if nm.startswith("body.")]
    if body_names:
        bodies, index = _per_variant(values[:, [names.index(nm) for nm in body_names]],
                                     lambda row: with_parameters(system, dict(zip(
                                         body_names, map(float, row)))).body.mass_matrix())
        mass = np.stack(bodies)[index]
    else:
        mass = np.broadcast_to(system.mass_matrix(), (n, 6, 6))
    slots = []
    for mount in system.mounts:
        location = np.column_stack([current(f"{mount.name}.location.{a}") for a in "xyz"])
        angles = np.column_stack([current(f"{mount.name}.angles.{a}") for a in "xyz"])
        G = _kinematics(location, angles)  # (n, 3, 6)
        mount_names = [nm for nm in names if nm.startswith(f"{mount.name}.")
                       and nm.split(".")[1] not in ("location", "angles")]
        for j, (axis, element) in enumerate(zip(AXES, mount.elements)):
            if element is None:
                continue
            own = [nm for nm in mount_names if nm.split(".")[1] in (axis, "L_k")]
            scale_name = f"{mount.name}.{axis}.scale"
            factor = column.get(scale_name, np.ones(n))
            own = [nm for nm in own if nm != scale_name]
            if isinstance(element, Rubber) and all(
                    nm.split(".")[-1] in ("k", "c", "L_k") for nm in own):
                # rubber k + c s: the realisation is its coefficients, vectorised
                k = current(f"{mount.name}.{axis}.k")
                if axis != "z" and f"{mount.name}.L_k" in column:
                    k = current(f"{mount.name}.z.k") / column[f"{mount.name}.L_k"]
                c = current(f"{mount.name}.{axis}.c")
                k, c = k * factor, c * factor
                if np.any(k < 0) or np.any(c < 0) or np.any((k == 0) & (c == 0)):
                    raise ModelError(f"element {mount.name}_{axis}: the swept k and c must be "
                                     ">= 0 and not both 0")
                polynomial = np.column_stack([k, c, np.zeros(n)])
                slots.append({"label": f"{mount.name}_{axis}", "G": G[:, j, :],
                              "rubber": (k, c), "polynomial": polynomial,
                              "A": np.zeros((n, 0, 0)), "B": np.zeros((n, 0, 1)),
                              "C": np.zeros((n, 1, 0)), "d_a": np.zeros(n), "active": False,
                              "mount": mount.name})
                continue
            if own:
                def build(row, own=own, mount=mount, axis=axis, element=element):
                    changes = {}
                    for name, value in zip(own, row):
                        if name.endswith(".L_k"):
                            changes[("k", None)] = getattr(mount, "z").k / value
                            continue
                        field = name.split(".", 2)[2]
                        index = None
                        if field.endswith("]"):
                            field, index = field[:-1].split("[")
                            index = int(index)
                        changes[(field, index)] = float(value)
                    return element_with(element, changes)
                elements, index = _per_variant(values[:, [names.index(nm) for nm in own]], build)
            else:
                elements, index = [element], np.zeros(n, int)
            if not all(e.has_transfer_function for e in elements):
                raise ModelError(f"element {mount.name}_{axis}: sweeps need transfer-function "
                                 "elements (measured tables have no modes)")
            realizations = [e.realization() for e in elements]
            sizes = {len(r.A) for r in realizations}
            if len(sizes) != 1:
                raise ModelError(f"element {mount.name}_{axis}: its order changes across the "
                                 "variants; sweep within one element order")
            # a stiffness factor scales the passive path: its polynomial part and its input
            B = _stack(realizations, index, "B").copy()
            B[:, :, 0] *= factor[:, None]
            slots.append({
                "label": f"{mount.name}_{axis}", "G": G[:, j, :], "elements": elements,
                "index": index, "factor": factor,
                "polynomial": _stack(realizations, index, "polynomial") * factor[:, None],
                "A": _stack(realizations, index, "A"), "B": B,
                "C": _stack(realizations, index, "C"), "d_a": _stack(realizations, index, "d_a"),
                "active": element.is_active, "mount": mount.name})
    return mass, slots


def _modes(mass, slots, crank_axis):
    """Stacked complex modes of the first-order form (as `complex_modes`, without shapes)."""
    n = len(mass)
    sizes = [s["A"].shape[1] for s in slots]
    order = 12 + sum(sizes)
    total_mass = mass + sum(s["polynomial"][:, 2, None, None] * np.einsum("ni,nj->nij", s["G"],
                                                                          s["G"]) for s in slots)
    damping = sum(s["polynomial"][:, 1, None, None] * np.einsum("ni,nj->nij", s["G"], s["G"])
                  for s in slots)
    stiffness = sum(s["polynomial"][:, 0, None, None] * np.einsum("ni,nj->nij", s["G"], s["G"])
                    for s in slots)
    B = np.zeros((n, order, order))
    B[:, :6, :6] = damping
    B[:, :6, 6:12] = stiffness
    B[:, 6:12, :6] = -np.eye(6)
    start = 12
    for s, size in zip(slots, sizes):
        block = slice(start, start + size)
        B[:, :6, block] = -np.einsum("ni,nj->nij", s["G"], s["C"][:, 0, :])
        B[:, block, 6:12] = np.einsum("ni,nj->nij", s["B"][:, :, 0], s["G"])
        B[:, block, block] = -s["A"]
        start += size
    S = -B
    S[:, :6, :] = -np.linalg.solve(total_mass, B[:, :6, :])
    values, right = np.linalg.eig(S)
    left_t = np.linalg.inv(right)  # rows: left eigenvectors with V^T U = I
    participation = np.real(np.einsum("nrk,nkr->nr", left_t[:, :, :12], right[:, :12, :]))
    scale = np.maximum(np.abs(values), 1e-300)
    real = np.abs(values.imag) <= 1e-12 * scale
    keep = real | (values.imag > 0)
    key = np.where(keep, np.abs(values), np.inf)
    order_index = np.lexsort((values.imag, key), axis=-1)
    counts = keep.sum(axis=1)
    width = counts.max()
    rows = np.arange(n)[:, None]
    picked = order_index[:, :width]
    valid = np.arange(width)[None, :] < counts[:, None]
    lam = values[rows, picked]
    u = right[rows[:, :, None], np.arange(6, 12)[None, None, :], picked[:, :, None]]  # (n,w,6)
    body_mass = mass
    Mu = np.einsum("nij,nwj->nwi", body_mass, u)
    parts = np.real(np.conj(u) * Mu)
    energy = parts / np.maximum(parts.sum(axis=2, keepdims=True), 1e-300)
    weights = np.where(real[rows, picked], 1, 2) * valid
    by_body = np.argsort(-np.where(valid, participation[rows, picked], -np.inf), axis=1,
                         kind="stable")
    before = np.cumsum(np.take_along_axis(weights, by_body, axis=1), axis=1) - \
        np.take_along_axis(weights, by_body, axis=1)
    is_body_sorted = (before < 12) & np.take_along_axis(valid, by_body, axis=1)
    is_body = np.zeros_like(is_body_sorted)
    np.put_along_axis(is_body, by_body, is_body_sorted, axis=1)
    # roll purity: mass-weighted alignment of each body mode with a rotation about the TRA
    tra = np.linalg.solve(mass[:, 3:, 3:], np.broadcast_to(crank_axis, (n, 3))[..., None])[..., 0]
    q_tra = np.concatenate([np.zeros((n, 3)), tra / np.linalg.norm(tra, axis=1, keepdims=True)],
                           axis=1)
    cross = np.einsum("nk,nkl,nwl->nw", q_tra, mass, u)
    own = np.real(np.einsum("nwk,nwk->nw", np.conj(u), Mu))
    alignment = np.abs(cross) ** 2 / (own * np.einsum("nk,nkl,nl->n", q_tra, mass, q_tra)[:, None])
    purity = np.max(np.where(is_body & valid, alignment, -np.inf), axis=1)
    frequency = np.where(valid, np.abs(lam) / (2 * np.pi), np.nan)
    zeta = np.where(valid, -lam.real / np.maximum(np.abs(lam), 1e-300), np.nan)
    energy = np.where(valid[:, :, None], energy, np.nan)
    sorted_lam = np.sort_complex(np.where(valid, lam, np.inf))
    gaps = np.abs(np.diff(sorted_lam, axis=1)) <= _REPEATED * np.maximum(np.abs(sorted_lam[:, 1:]),
                                                                           1.0)
    repeated = np.any(gaps & np.isfinite(sorted_lam[:, 1:]), axis=1)
    return frequency, zeta, is_body & valid, energy, purity, repeated


def _polyval(coefficients, s):
    """Batched Horner: coefficients (n, d+1) highest first, s (f,) -> (n, f)."""
    result = np.zeros((coefficients.shape[0], s.size), dtype=complex)
    for k in range(coefficients.shape[1]):
        result = result * s[None, :] + coefficients[:, k, None]
    return result


def _padded(polynomials):
    width = max(len(p) for p in polynomials)
    return np.array([np.concatenate([np.zeros(width - len(p)), p]) for p in polynomials])


def _responses(system, mass, slots, f_hz, inputs):
    """Batched direct inversion for the CG motions: (n, f, 6, inputs)."""
    s = 2j * np.pi * f_hz
    n = len(mass)
    impedance = s[None, :, None, None] ** 2 * mass[:, None]
    forces = np.zeros((n, s.size, 6, len(inputs)), dtype=complex)
    external = system.input_matrix()
    names = list(system.input_names)
    for k, name in enumerate(inputs):
        if name in names[:7]:
            forces[:, :, :, k] = external[:, names.index(name)]
    for slot in slots:
        if "rubber" in slot:
            k, c = slot["rubber"]
            K = k[:, None] + c[:, None] * s[None, :]
        else:
            num = _padded([e.numerator for e in slot["elements"]])[slot["index"]]
            den = _padded([e.denominator for e in slot["elements"]])[slot["index"]]
            K = slot["factor"][:, None] * _polyval(num, s) / _polyval(den, s)  # (n, f)
        GG = np.einsum("ni,nj->nij", slot["G"], slot["G"])
        impedance = impedance + K[:, :, None, None] * GG[:, None]
        if slot["active"] and f"xa_{slot['mount']}" in inputs:
            a_num = _padded([e.actuator_numerator for e in slot["elements"]])[slot["index"]]
            a_den = _padded([e.actuator_denominator for e in slot["elements"]])[slot["index"]]
            K_a = _polyval(a_num, s) / _polyval(a_den, s)
            forces[:, :, :, inputs.index(f"xa_{slot['mount']}")] = \
                K_a[:, :, None] * slot["G"][:, None, :]
    return np.linalg.solve(impedance, forces)


def _chunk(system, names, values, f_hz, inputs):
    """One chunk of variants (top level, so that process pools can run it)."""
    from .decoupling import roll_purity
    mass, slots = _assemble(system, names, values)
    frequency, zeta, is_body, energy, purity, repeated = _modes(mass, slots,
                                                                np.array(system.crank_axis))
    for k in np.flatnonzero(repeated):  # a repeated eigenvalue: the single path picks the basis
        variant = with_parameters(system, dict(zip(names, map(float, values[k]))))
        modes = variant.modes()
        count = len(modes)
        frequency[k, :count] = modes.frequencies_hz
        zeta[k, :count] = modes.damping_ratios
        energy[k, :count] = modes.kinetic_energy
        is_body[k, :count] = [m.kind == "body" for m in modes]
        purity[k] = roll_purity(variant, modes)[1]
    response = None if f_hz is None else _responses(system, mass, slots, f_hz, inputs)
    return frequency, zeta, is_body, energy, purity, response


def sweep(system, parameters: dict, grid: bool = True, f_hz=None, inputs=("T",),
          chunk_size: int = 2000, executor=None, progress=None) -> SweepResult:
    """Modes of many variants of a system at once; frequency responses on request.

    Parameters
    ----------
    system : MountingSystem
        The nominal system; parameters not varied keep its values.
    parameters : dict
        ``{parameter name: values}`` (names from `parameter_names`, SI, angles
        in degrees).
    grid : bool
        ``True``: every combination (the variant axis reshapes to
        `SweepResult.grid_shape`); ``False``: the i-th values of all
        parameters make variant i (equal lengths; e.g. Monte Carlo samples).
    f_hz : array_like, optional
        Also compute the CG-motion response (direct method) at these frequencies.
    inputs : sequence of str
        Inputs of that response (default the torque ``T``).
    chunk_size : int
        Variants per chunk: memory is bounded by one chunk's matrices.
    executor : concurrent.futures.Executor, optional
        Run the chunks on it (e.g. a ``ProcessPoolExecutor`` or a
        ``dask.distributed`` client's ``get_executor()``); default serial.
    progress : bool, optional
        tqdm progress over chunks (default: when there are more than 4 chunks).

    Returns
    -------
    SweepResult

    Examples
    --------
    >>> import numpy as np
    >>> import pt_active_mount as pam
    >>> result = pam.sweep(pam.example("park-singh-coupled"),
    ...                    {"m1.angles.x": np.linspace(0, 30, 4), "m1.location.z": [-0.068, 0.0]})
    >>> result.grid_shape, result.frequencies_hz.shape
    ((4, 2), (8, 8))
    """
    names, values, shape = _variants(system, parameters, grid)
    if f_hz is not None:
        from .response import _frequencies
        f_hz = _frequencies(f_hz)
        inputs = [inputs] if isinstance(inputs, str) else list(inputs)
        unknown = [u for u in inputs if u not in system.input_names]
        if unknown or not inputs:
            raise ModelError(f"inputs {inputs}: must be inputs of {system.name!r}: "
                             f"{list(system.input_names)}")
    if isinstance(chunk_size, bool) or not isinstance(chunk_size, int) or chunk_size < 1:
        raise ModelError(f"chunk_size = {chunk_size!r}: must be a whole number >= 1")
    chunks = [values[k:k + chunk_size] for k in range(0, len(values), chunk_size)]
    if executor is None:
        results = (_chunk(system, names, c, f_hz, inputs) for c in chunks)
    else:
        if not hasattr(executor, "map"):
            raise ModelTypeError(f"executor = {executor!r}: must be a concurrent.futures.Executor")
        count = len(chunks)
        results = executor.map(_chunk, [system] * count, [names] * count, chunks,
                               [f_hz] * count, [inputs] * count)
    if progress or (progress is None and len(chunks) > 4):
        from tqdm import tqdm
        results = tqdm(results, total=len(chunks), desc="sweep", unit="chunk")
    parts = list(results)
    width = max(p[0].shape[1] for p in parts)

    def joined(k, fill):
        pieces = []
        for p in parts:
            array = p[k]
            pad = width - array.shape[1]
            if pad:
                padding = [(0, 0), (0, pad)] + [(0, 0)] * (array.ndim - 2)
                array = np.pad(array, padding, constant_values=fill)
            pieces.append(array)
        return np.concatenate(pieces)

    response = np.concatenate([p[5] for p in parts]) if f_hz is not None else None
    return SweepResult(names, values, shape, joined(0, np.nan), joined(1, np.nan),
                       joined(2, False), joined(3, np.nan), np.concatenate([p[4] for p in parts]),
                       response, f_hz,
                       tuple(inputs) if f_hz is not None else ())
