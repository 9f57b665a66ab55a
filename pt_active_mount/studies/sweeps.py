"""Batched evaluation of many design variants: modes (and frequency responses) at once.

`sweep` varies named parameters (`parameter_names`) over a grid or a list of
samples.  It does not build a system or a python-control object per variant:
element realisations are computed once per distinct parameter set, the
first-order matrices of all variants are assembled with numpy broadcasting and
the eigenproblems are solved as one stacked ``numpy.linalg.eig``.  The physics
is the package's one core: the variants form an `Assembly`, and
`first_order_matrices`, `solve_modes`, `roll_alignment` and `direct_motions`
are the same functions a single system uses.  This module only builds the
variants, chunks them (bounded memory) and hands the chunks to any
`concurrent.futures.Executor`.
"""

from __future__ import annotations

import itertools
import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, replace

import numpy as np
from tqdm import tqdm

from ..analyses.decoupling import roll_alignment
from ..analyses.modes import solve_modes
from ..analyses.methods import direct_motions, input_loads
from ..elements.analytic import Rubber
from ..errors import ExecutorError, ModelError, ModelTypeError
from ..formulations.first_order import first_order_matrices
from ..model.assembly import Assembly, SlotStack
from ..model.body import AXES
from ..model.mounts import MAX_ANGLE_DEG
from ..model.parameters import (
    application_order,
    element_with,
    get_parameter,
    parameter_names,
    parse_parameter,
    with_parameters,
)
from ..model.system import require_system
from ..results import Result
from ..validation import float_array, frequency_grid

__all__ = ["sweep", "SweepResult", "assemble_variants"]

#: The most variants one sweep takes (a grid beyond it is refused before it is built).
_MAX_VARIANTS = 10_000_000



@dataclass(frozen=True)
class SweepResult(Result):
    """Modes (and optionally responses) of every variant, as arrays with named axes.

    Attributes
    ----------
    names : tuple of str
        The varied parameters.
    values : ndarray, shape (variants, parameters)
        Their values per variant (columns in the order of ``names``).
    grid_shape : tuple or None
        For a grid sweep, the shape to reshape the variant axis into (one axis
        per parameter, in order); ``None`` for samples.
    frequencies_hz, damping_ratios : ndarray, shape (variants, modes)
        Sorted by frequency within each variant, one entry per
        complex-conjugate pair or real eigenvalue; NaN pads a variant with
        fewer modes than the others (a mode turned overdamped).
    is_body : ndarray of bool, shape (variants, modes), or None
        ``kind == "body"`` (as in `complex_modes`); ``None`` with ``vectors=False``.
    kinetic_energy : ndarray, shape (variants, modes, d), or None
        Kinetic-energy fractions over the coordinates (x..rz, then a
        `ModalReceiver`'s modes; full mass matrix).
    roll_purity : ndarray, shape (variants,), or None
        Roll-mode purity (`roll_purity`) of every variant.
    response : ndarray or None, shape (variants, frequencies, 6, inputs)
        Frequency response of the CG motions (direct method), if requested.
    response_f_hz : ndarray or None
    response_inputs : tuple of str
    failures : tuple of str
        With ``on_error="mask"``: each failed variant, its index, parameter
        values and the reason (its rows are NaN; see `failed`).
    failed_variants : tuple of int
        Their indices.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> result = pam.sweep(pam.example("park-singh-passive"), {"m1_z.k": [2.5e5, 3e5]})
    >>> result.names, result.body_frequencies_hz().shape
    (('m1_z.k',), (2, 6))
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
    response_f_hz: np.ndarray | None
    response_inputs: tuple
    failures: tuple = ()
    failed_variants: tuple = ()

    @property
    def failed(self) -> np.ndarray:
        """Per variant: whether it failed (``on_error="mask"``; its rows are NaN)."""
        mask = np.zeros(len(self.values), bool)
        mask[list(self.failed_variants)] = True
        return mask

    def body_frequencies_hz(self) -> np.ndarray:
        """The six body-mode frequencies of every variant, ascending, shape (variants, 6)."""
        if self.is_body is None:
            raise ModelError("body_frequencies_hz(): this sweep ran with vectors=False, so the "
                             "modes are not classified; use frequencies_hz (every mode)")
        masked = np.where(self.is_body, self.frequencies_hz, np.inf)
        result = np.sort(masked, axis=1)[:, :6]
        result[self.failed] = np.nan
        return result

    def table(self) -> str:
        """Range of each varied parameter, then of each body-mode frequency and the roll purity."""
        lines = [f"{len(self.values)} variants"
                 + (f" on a {' x '.join(map(str, self.grid_shape))} grid" if self.grid_shape
                    else " (samples)")]
        for k, name in enumerate(self.names):
            lines.append(f"  {name}: {self.values[:, k].min():.6g} .. {self.values[:, k].max():.6g}")
        classified = self.is_body is not None
        frequencies = self.body_frequencies_hz() if classified else self.frequencies_hz
        lines.append(f"{'body mode' if classified else 'mode':>9} {'min [Hz]':>10} "
                     f"{'max [Hz]':>10}")
        for k in range(frequencies.shape[1]):
            lines.append(f"{k + 1:>9} {np.nanmin(frequencies[:, k]):10.3f} "
                         f"{np.nanmax(frequencies[:, k]):10.3f}")
        if classified:
            lines.append(f"roll purity {np.nanmin(self.roll_purity):.6f} .. "
                         f"{np.nanmax(self.roll_purity):.6f}")
        if self.failures:
            lines.append(f"{len(self.failures)} variants failed and are NaN; the first: "
                         f"{self.failures[0]}")
        return "\n".join(lines)

    def plot(self, **options):
        """Body-mode frequencies and roll purity over the first varied parameter: `plot_sweep`."""
        from ..presentation.study_plots import plot_sweep
        return plot_sweep(self, **options)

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
        array = float_array(f"parameters[{name!r}]", values, "must be numbers")
        if array.ndim != 1 or array.size == 0:
            raise ModelError(f"parameters[{name!r}]: must be a non-empty 1-D array of finite "
                             f"numbers, has shape {array.shape}")
        angle = ".angles." in name
        bad = ~np.isfinite(array) | ((array <= 0) if name.endswith(".scale") else False) | \
            ((np.abs(array) > MAX_ANGLE_DEG) if angle else False)
        if np.any(bad):
            k = int(np.flatnonzero(bad)[0])
            rule = "a stiffness scale must be finite and > 0" if name.endswith(".scale") else \
                f"an angle must be within +-{MAX_ANGLE_DEG:g} degrees" if angle and \
                np.isfinite(array[k]) else "values must be finite numbers"
            raise ModelError(f"parameters[{name!r}][{k}] = {float(array[k])!r}: {rule}")
        names.append(name)
        columns.append(array)
    application_order(system, names)       # a set that gives one quantity twice is refused
    if grid is None:
        if len(columns) > 1:
            product = int(np.prod([len(c) for c in columns], dtype=float))
            raise ModelError(f"parameters: {len(columns)} arrays {dict(zip(names, map(len, columns)))}"
                             f"; say how they combine: grid=True (every combination, {product:,} "
                             "variants) or grid=False (the i-th values together, equal lengths)")
        grid = True
    if not isinstance(grid, bool):
        raise ModelTypeError(f"grid = {grid!r}: must be True, False or None")
    if grid:
        shape = tuple(len(c) for c in columns)
        count = int(np.prod(shape, dtype=float))
        if count > _MAX_VARIANTS:
            raise ModelError(f"parameters: a grid of {' x '.join(map(str, shape))} = {count:,} "
                             f"variants is more than the {_MAX_VARIANTS:,} a sweep holds; use fewer "
                             "values, or grid=False for samples")
        values = np.array(list(itertools.product(*columns))) if len(columns) > 1 else \
            columns[0][:, None]
        return tuple(names), values.reshape(-1, len(columns)), shape
    lengths = {len(c) for c in columns}
    if len(lengths) != 1:
        raise ModelError(f"parameters: samples need equal lengths, got "
                         f"{dict(zip(names, map(len, columns)))} (use grid=True for a grid)")
    return tuple(names), np.column_stack(columns), None


def _per_variant(values, function):
    """Evaluate ``function(row)`` once per distinct row of ``values``; returns (results, index)."""
    unique, inverse = np.unique(values, axis=0, return_inverse=True)
    return [function(row) for row in unique], np.asarray(inverse).ravel()


def assemble_variants(system, names, values) -> Assembly:
    """The `Assembly` of every variant: parameters read once, elements built once per distinct set."""
    n = len(values)
    column = {name: values[:, k] for k, name in enumerate(names)}
    nominal = {}

    def current(name):
        if name in column:
            return column[name]
        if name not in nominal:
            nominal[name] = get_parameter(system, name)
        return np.full(n, nominal[name])

    body_names = [nm for nm in names if nm.startswith("body.")]
    if body_names:
        bodies, index = _per_variant(values[:, [names.index(nm) for nm in body_names]],
                                     lambda row: with_parameters(system, dict(zip(
                                         body_names, map(float, row)))).body.mass_matrix())
        mass = np.stack(bodies)[index]
    else:
        mass = np.broadcast_to(system.mass_matrix(), (n, 6, 6))
    by_owner = {}
    for name in names:
        by_owner.setdefault(name.partition(".")[0], []).append(name)
    kinematics = {}
    for mount in system.mounts:
        moved = any(nm in column for nm in (f"{mount.name}.{part}.{a}" for part in
                                             ("location", "angles") for a in "xyz"))
        if moved:
            location = np.column_stack([current(f"{mount.name}.location.{a}") for a in "xyz"])
            angles = np.column_stack([current(f"{mount.name}.angles.{a}") for a in "xyz"])
            kinematics[mount.name] = system.slot_kinematics(mount, location, angles)
        else:
            rows, axes = system.slot_kinematics(mount)
            kinematics[mount.name] = (np.broadcast_to(rows, (n,) + rows.shape[1:]),
                                      np.broadcast_to(axes, (n, 3, 3)))
    slots = []
    for slot in system.element_slots():
        mount, axis, element, label = slot.mount, slot.axis, slot.element, slot.label
        G = kinematics[mount.name][0][:, AXES.index(axis), :]
        direction = kinematics[mount.name][1][:, AXES.index(axis), :]
        shear_ratio = column.get(f"{mount.name}.L_k")
        own = [nm for nm in by_owner.get(label, []) if nm != f"{label}.scale"]
        factor = column.get(f"{label}.scale", np.ones(n))
        if shear_ratio is not None and axis != "z":
            own.append(f"{mount.name}.L_k")
        if isinstance(element, Rubber) and all(
                nm.endswith((".k", ".c", ".L_k")) for nm in own):
            # a rubber element k + c s: its coefficients vectorised over the variants
            k = current(f"{label}.k")
            if axis != "z" and shear_ratio is not None:
                k = current(f"{mount.name}_z.k") / shear_ratio
            c = current(f"{label}.c")
            numerator = Rubber.coefficients(k * factor, c * factor, name=label)
            slots.append(SlotStack.from_polynomials(
                label, mount.name, axis, G, direction,
                np.column_stack([np.zeros(n), numerator])))
            continue
        if own:
            fields = [parse_parameter(system, nm) for nm in own]

            def build(row, element=element, fields=fields):
                return element_with(element, {(p.field, p.index): float(v)
                                              for p, v in zip(fields, row)})
            elements, index = _per_variant(
                np.column_stack([current(nm) for nm in own]), build)
        else:
            elements, index = [element], np.zeros(n, int)
        if not all(e.has_transfer_function for e in elements):
            raise ModelError(f"element {label}: sweeps need transfer-function elements "
                             "(measured tables have no modes)")
        slots.append(SlotStack.from_elements(label, mount.name, axis, G, direction, elements,
                                             index, factor))
    modal = system.modal_receiver
    frequencies = damping = None
    if modal is not None and any(nm.startswith("receiver.") for nm in names):
        frequencies = np.column_stack([current(f"receiver.frequencies_hz[{k}]")
                                       for k in range(modal.modes)])
        damping = np.column_stack([current(f"receiver.damping_ratios[{k}]")
                                   for k in range(modal.modes)])
        bad = ~np.all(frequencies > 0.0, axis=1) | ~np.all((damping >= 0.0) & (damping < 1.0),
                                                              axis=1)
        if bad.any():  # the receiver's own checks, with its message, for the first such variant
            k = int(np.flatnonzero(bad)[0])
            replace(modal, frequencies_hz=tuple(frequencies[k]),
                                damping_ratios=tuple(damping[k]))
    return system.assembly_for(np.asarray(mass), tuple(slots), frequencies, damping)


#: Variants per eigenproblem block within a chunk: the eigenvectors of a block and their
#: temporaries (a few MB) are reused from block to block instead of mapped anew.
_EIGEN_BLOCK = 500


def _evaluate(system, names, values, f_hz, inputs, vectors):
    """Modes (and responses) of a chunk of variants: the arrays `SweepResult` joins.

    The chunk is assembled once; its eigenproblems are solved in blocks of
    `_EIGEN_BLOCK` variants.
    """
    assembly = assemble_variants(system, names, values)
    A, B = first_order_matrices(assembly)
    response = None
    if f_hz is not None:
        s = 2j * np.pi * f_hz
        response = direct_motions(assembly, s, input_loads(assembly, s, inputs))[:, :, :6]
    collected = _Collected(len(values), vectors, None, (), assembly.dof)
    for start in range(0, len(values), _EIGEN_BLOCK):
        block = slice(start, start + _EIGEN_BLOCK)
        solution = solve_modes(A[block], B[block], assembly.mass[block], vectors=vectors,
                               adjoint=False, rigid=assembly.rigid_coordinates)
        if not vectors:
            collected.add(start, len(solution.valid), (solution.frequencies_hz,
                                                       solution.damping_ratios, None, None,
                                                       None, None))
            continue
        valid = solution.valid[:, :, None]   # padding: shapes of ones (M times ones)
        shared = None if assembly.dof != 6 else np.where(
            valid, solution.mass_shapes, assembly.mass[block].sum(axis=2)[:, None, :])
        alignment = roll_alignment(np.where(valid, solution.shapes[:, :, :6], 1.0),
                                   assembly.mass[block, :6, :6], system.crank_axis,
                                   mass_shapes=shared)
        purity = np.max(np.where(solution.is_body, alignment, -np.inf), axis=1)
        collected.add(start, len(solution.valid), (solution.frequencies_hz,
                                                   solution.damping_ratios, solution.is_body,
                                                   solution.kinetic_energy, purity, None))
    return (*collected.arrays()[:5], response)


#: What a variant that cannot be evaluated raises (a parameter value the model refuses).
_VARIANT_ERRORS = (ModelError, np.linalg.LinAlgError)
#: The fill of each returned array for a failed variant.
_FILLS = (np.nan, np.nan, False, np.nan, np.nan, np.nan)


def _chunk(system, names, values, f_hz, inputs, vectors=True, start=0):
    """One chunk of variants (top level, so that process pools can run it).

    Returns ``(arrays, failures)``.  When the chunk fails as a whole, each
    variant is tried alone to find the failing ones (``failures``: their
    indices, from ``start``, and messages); the others are evaluated together
    and the failed rows filled with NaN (False for ``is_body``).
    """
    try:
        return _evaluate(system, names, values, f_hz, inputs, vectors), ()
    except _VARIANT_ERRORS:
        pass
    failures, good = [], []
    for i, row in enumerate(values):
        try:
            _evaluate(system, names, row[None], f_hz, inputs, vectors)
            good.append(i)
        except _VARIANT_ERRORS as error:
            failures.append((start + i, " ".join(str(error).split())))
    if not good:
        return None, tuple(failures)
    arrays = _evaluate(system, names, values[good], f_hz, inputs, vectors)
    filled = []
    for array, fill in zip(arrays, _FILLS):
        if array is None:
            filled.append(None)
            continue
        full = np.full((len(values),) + array.shape[1:], fill, dtype=array.dtype)
        full[good] = array
        filled.append(full)
    return tuple(filled), tuple(failures)


def _failure_text(names, values, index, message) -> str:
    settings = ", ".join(f"{name} = {float(v)!r}" for name, v in zip(names, values[index]))
    return f"variant {index} ({settings}): {message}"


def sweep(system, parameters: dict, grid: bool | None = None, f_hz=None, inputs=("T",),
          chunk_size: int = 2000, executor=None, progress=None,
          vectors: bool = True, on_error: str = "raise") -> SweepResult:
    """Modes of many variants of a system at once; frequency responses on request.

    Parameters
    ----------
    system : MountingSystem
        The nominal system; parameters not varied keep its values.
    parameters : dict
        ``{parameter name: values}`` (names from `parameter_names`, SI, angles
        in degrees).
    grid : bool, optional
        ``True``: every combination (the variant axis reshapes to
        ``SweepResult.grid_shape``); ``False``: the i-th values of all
        parameters make variant i (equal lengths; e.g. Monte Carlo samples).
        Required when more than one parameter varies (two 2000-sample arrays
        are 4 million grid points); at most 10,000,000 variants.
    f_hz : array_like, optional
        Also compute the CG-motion response (direct method) at these frequencies.
    inputs : sequence of str
        Inputs of that response (default the torque ``T``).
    chunk_size : int
        Variants per chunk: memory is bounded by one chunk's matrices.
    executor : concurrent.futures.Executor or "serial", optional
        Run the chunks on it (e.g. a ``ProcessPoolExecutor`` or a
        ``dask.distributed`` client's ``get_executor()``).  Default: a thread
        pool with one thread per core (numpy's linear algebra releases the
        GIL, so the stacked eigenproblems run in parallel), the chunks
        balanced over the threads; ``"serial"``: in this thread.
    progress : bool, optional
        tqdm progress over chunks (default: when there are more than 4 chunks).
    vectors : bool
        ``False``: natural frequencies and damping ratios only, from the
        eigenvalues (the fastest path); ``is_body``, ``kinetic_energy`` and
        ``roll_purity`` are then ``None`` and every mode is listed.
    on_error : {"raise", "mask"}
        A variant the model refuses (a parameter value `with_parameters` would
        refuse, e.g. a negative stiffness or a zero mass): ``"raise"`` stops
        the sweep with a `ModelError` naming the first such variant (index and
        parameter values) and the rule; ``"mask"`` fills its rows with NaN and
        lists it in ``SweepResult.failures``.

    Returns
    -------
    SweepResult

    See Also
    --------
    with_parameters : one variant as a system
    tolerance_study : sweeps of tolerances
    optimise_layout : a search over variants

    Examples
    --------
    >>> import numpy as np
    >>> import pt_active_mount as pam
    >>> result = pam.sweep(pam.example("park-singh-coupled"),
    ...                    {"m1.angles.x": np.linspace(0, 30, 4), "m1.location.z": [-0.068, 0.0]},
    ...                    grid=True)
    >>> result.grid_shape, result.frequencies_hz.shape
    ((4, 2), (8, 8))
    """
    require_system(system)
    system.require_coordinates("sweep()")
    if on_error not in ("raise", "mask"):
        raise ModelError(f"on_error = {on_error!r}: must be 'raise' or 'mask'")
    names, values, shape = _variants(system, parameters, grid)
    if f_hz is not None:
        f_hz = frequency_grid(f_hz)
        inputs = [inputs] if isinstance(inputs, str) else list(inputs)
        unknown = [u for u in inputs if u not in system.input_names]
        if unknown or not inputs:
            raise ModelError(f"inputs {inputs}: must be inputs of {system.name!r}: "
                             f"{list(system.input_names)}")
    if isinstance(chunk_size, bool) or not isinstance(chunk_size, int) or chunk_size < 1:
        raise ModelError(f"chunk_size = {chunk_size!r}: must be a whole number >= 1")
    pool = None
    if executor is None:
        workers = os.cpu_count() or 1
        count = -(-len(values) // chunk_size)
        if workers > 1 and len(values) >= 2 * workers:
            count = -(-max(count, workers) // workers) * workers  # a multiple of the threads
            chunk_size = -(-len(values) // count)
            executor = pool = ThreadPoolExecutor(workers)
    starts = list(range(0, len(values), chunk_size))
    chunks = [values[k:k + chunk_size] for k in starts]
    external = executor is not None and executor != "serial" and pool is None
    if external and not hasattr(executor, "map"):
        raise ModelTypeError(f"executor = {executor!r}: must be a concurrent.futures.Executor")
    collected = _Collected(len(values), vectors, f_hz, inputs, len(system.coordinate_names))
    failures = []
    done = 0
    try:
        if executor is None or executor == "serial":
            results = (_chunk(system, names, c, f_hz, inputs, vectors, k)
                       for c, k in zip(chunks, starts))
        else:
            count = len(chunks)
            results = executor.map(_chunk, [system] * count, [names] * count, chunks,
                                   [f_hz] * count, [inputs] * count, [vectors] * count, starts)
        if progress or (progress is None and len(chunks) > 4):
            results = tqdm(results, total=len(chunks), desc="sweep", unit="chunk")
        for arrays, chunk_failures in results:   # streamed: each chunk written, then dropped
            collected.add(starts[done], len(chunks[done]), arrays)
            failures += chunk_failures
            done += 1
    except Exception as error:
        if not external or isinstance(error, _VARIANT_ERRORS):
            raise
        # the executor lost the chunk (a worker died past its retries)
        first = starts[done]
        raise ExecutorError(f"sweep: chunk {done} of {len(chunks)} (variants {first} to "
                            f"{first + len(chunks[done]) - 1}) failed on the executor "
                            f"{type(executor).__name__}: {type(error).__name__}: {error}; "
                            f"{done} chunks had finished, no partial result is returned") \
            from error
    finally:
        if pool is not None:
            # an interrupt or an error: queued chunks are cancelled, not run to the end
            pool.shutdown(cancel_futures=True)
    failures = tuple(failures)
    if failures and (on_error == "raise" or len(failures) == len(values)):
        index, message = failures[0]
        more = f" ({len(failures)} of {len(values)} variants fail)" if len(failures) > 1 else ""
        hint = "; pass on_error='mask' to skip failing variants" if on_error == "raise" else ""
        raise ModelError(f"sweep {_failure_text(names, values, index, message)}{more}{hint}")
    arrays = collected.arrays()
    return SweepResult(names, values, shape, *arrays[:5], arrays[5], f_hz,
                       tuple(inputs) if f_hz is not None else (),
                       tuple(_failure_text(names, values, i, m) for i, m in failures),
                       tuple(i for i, _ in failures))


class _Collected:
    """The sweep's result arrays, filled chunk by chunk as the chunks arrive.

    The mode axis is as wide as the widest chunk (NaN pads the others; False
    for ``is_body``): it starts at the first chunk's width and widens, once
    per wider chunk, when one arrives.
    """

    def __init__(self, count, vectors, f_hz, inputs, coordinates):
        self.count, self.vectors = count, vectors
        self.width = 0
        self.modal = None                    # frequencies, damping, is_body, kinetic_energy
        self.purity = np.full(count, np.nan) if vectors else None
        self.response = None if f_hz is None else \
            np.full((count, len(f_hz), 6, len(inputs)), np.nan + 0j)
        self.coordinates = coordinates

    def add(self, start, length, arrays):
        if arrays is None:                   # every variant of the chunk failed
            return
        frequencies, damping, is_body, energy, purity, response = arrays
        width = frequencies.shape[1]
        if self.modal is None or width > self.width:
            self._widen(width, [frequencies, damping, is_body, energy])
        rows = slice(start, start + length)
        for target, part in zip(self.modal, (frequencies, damping, is_body, energy)):
            if target is not None:
                target[rows, :width] = part
        if self.purity is not None:
            self.purity[rows] = purity
        if self.response is not None:
            self.response[rows] = response

    def _widen(self, width, like):
        fills = (np.nan, np.nan, False, np.nan)
        modal = []
        for k, (part, fill) in enumerate(zip(like, fills)):
            if part is None:
                modal.append(None)
                continue
            array = np.full((self.count, width) + part.shape[2:], fill, dtype=part.dtype)
            if self.modal is not None:
                array[:, :self.width] = self.modal[k]
            modal.append(array)
        self.modal, self.width = modal, width

    def arrays(self):
        if self.modal is None:               # nothing arrived: one NaN mode
            self._widen(1, [np.empty((0, 1)), np.empty((0, 1)),
                            None if not self.vectors else np.empty((0, 1), bool),
                            None if not self.vectors else np.empty((0, 1, self.coordinates))])
        return (*self.modal, self.purity, self.response)
