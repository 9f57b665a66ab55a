"""Model against test: measured modes and FRFs, the MAC, mode pairing and FRF correlation.

A test measures at *DOFs*: a node (a point with coordinates, m, in the model's frame: CG at
the origin, ``docs/conventions.md``) and a direction, coded as UFF does: 1, 2, 3 = +X, +Y,
+Z translation, 4, 5, 6 = +RX, +RY, +RZ rotation, negative for the opposite sense.  The
model's motion at a DOF follows from the six rigid-body coordinates of the powertrain:
``u = e_d . (t + theta x r)`` for a translation, ``e_d . theta`` for a rotation (Eq. 16),
so model mode shapes and FRFs are compared at exactly the points the test measured.

The modal assurance criterion of two shapes is ``|a^H b|^2 / ((a^H a)(b^H b))`` (complex
shapes, Allemang): 1 for shapes that are scalar multiples of each other, whatever the
scaling, 0 for orthogonal ones.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import control
import numpy as np

from ..analyses.frequency import frf
from ..analyses.modes import ModeSet, complex_modes
from ..errors import ModelError, ModelTypeError
from ..model.system import require_system
from ..results import Result, Table
from ..validation import frequency_band, real_number

__all__ = ["MeasuredModes", "mac", "dof_rows", "model_shapes", "model_frfs", "correlate_modes",
           "ModeCorrelation", "correlate_frfs", "FrfCorrelation"]

#: UFF direction codes and their names.
_DIRECTIONS = {1: "+X", 2: "+Y", 3: "+Z", 4: "+RX", 5: "+RY", 6: "+RZ",
              -1: "-X", -2: "-Y", -3: "-Z", -4: "-RX", -5: "-RY", -6: "-RZ"}


def _dofs(dofs, coordinates) -> tuple:
    """``dofs`` checked: (node, direction) pairs, every node with coordinates."""
    if isinstance(dofs, (str, bytes)) or not hasattr(dofs, "__iter__"):
        raise ModelTypeError(f"dofs = {dofs!r:.80}: must be a sequence of (node, direction) "
                             "pairs")
    checked, axes = [], {}
    for k, dof in enumerate(dofs):
        try:
            node, direction = dof
            if not all(_whole(v) for v in (node, direction)):
                raise TypeError
            node, direction = int(node), int(direction)
        except (TypeError, ValueError):
            raise ModelTypeError(f"dofs[{k}] = {dof!r}: must be a (node, direction) pair of "
                                 "integers") from None
        if direction not in _DIRECTIONS:
            raise ModelError(f"dofs[{k}] = ({node}, {direction}): the direction must be one of "
                             "1..6 (+X, +Y, +Z, +RX, +RY, +RZ) or its negative")
        if node not in coordinates:
            raise ModelError(f"dofs[{k}] = ({node}, {direction}): node {node} has no "
                             f"coordinates (known nodes: {sorted(coordinates)[:12]})")
        if (node, abs(direction)) in axes:
            raise ModelError(f"dofs[{k}] = ({node}, {direction}): the same DOF as dofs"
                             f"[{axes[(node, abs(direction))]}]; each DOF is measured once")
        axes[(node, abs(direction))] = k
        checked.append((node, direction))
    if not checked:
        raise ModelError("dofs = []: give at least one measured DOF")
    return tuple(checked)


def _whole(value) -> bool:
    """Whether ``value`` is a whole number (an int, not a bool or 1.7)."""
    return not isinstance(value, bool) and isinstance(value, (int, np.integer))


def _coordinates(coordinates) -> dict:
    if not isinstance(coordinates, dict):
        raise ModelTypeError(f"coordinates = {coordinates!r:.80}: must be a dict node -> "
                             "(x, y, z) in m")
    checked = {}
    for node, xyz in coordinates.items():
        if not _whole(node):
            raise ModelTypeError(f"coordinates: node {node!r}: must be a whole number")
        try:
            values = np.asarray(xyz, dtype=float)
        except (TypeError, ValueError):
            values = np.empty(0)
        if values.shape != (3,) or not np.all(np.isfinite(values)):
            raise ModelError(f"coordinates[{node!r}] = {xyz!r}: must be three finite numbers (m)")
        checked[int(node)] = tuple(float(v) for v in values)
    return checked


def dof_rows(dofs, coordinates) -> np.ndarray:
    """The rows that map the six CG coordinates onto measured DOFs (Eq. 16 per point).

    Parameters
    ----------
    dofs : sequence of (int, int)
        ``(node, direction)`` pairs; directions as in UFF (1..6, negative for the opposite
        sense).
    coordinates : dict
        Node -> ``(x, y, z)`` from the CG, global frame, m.

    Returns
    -------
    ndarray
        Shape ``(len(dofs), 6)``: the motion at each DOF per unit ``x, y, z, rx, ry, rz``.

    See Also
    --------
    model_shapes : the model's mode shapes at the DOFs
    MeasuredModes : measured shapes at such DOFs

    Examples
    --------
    >>> from pt_active_mount.rig import dof_rows
    >>> dof_rows([(1, 3), (1, -2)], {1: (0.5, 0.0, 0.0)}).round(3).tolist()
    [[0.0, 0.0, 1.0, 0.0, -0.5, 0.0], [0.0, -1.0, 0.0, 0.0, 0.0, -0.5]]
    """
    coordinates = _coordinates(coordinates)
    dofs = _dofs(dofs, coordinates)
    rows = np.zeros((len(dofs), 6))
    for k, (node, direction) in enumerate(dofs):
        axis = abs(direction) - 1
        sign = 1.0 if direction > 0 else -1.0
        if axis < 3:
            e = np.zeros(3)
            e[axis] = 1.0
            r = np.asarray(coordinates[node])
            # u = t + theta x r, so e . u = e . t + (r x e) . theta
            rows[k, :3] = e
            rows[k, 3:] = np.cross(r, e)
        else:
            rows[k, axis] = 1.0
        rows[k] = sign * rows[k] + 0.0          # + 0.0: no -0.0 in the rows
    return rows


def mac(a, b=None) -> np.ndarray:
    """The modal assurance criterion of every pair of columns of ``a`` and ``b``.

    Parameters
    ----------
    a : array_like
        Shapes as columns, shape ``(dofs, modes_a)`` (complex allowed).
    b : array_like, optional
        Shapes as columns, shape ``(dofs, modes_b)``; default ``a`` (the auto-MAC).

    Returns
    -------
    ndarray
        Shape ``(modes_a, modes_b)``, each entry in [0, 1].

    See Also
    --------
    correlate_modes : the MAC of model and test, with the pairing

    Examples
    --------
    >>> import numpy as np
    >>> from pt_active_mount.rig import mac
    >>> mac(np.array([[1.0, 0.0], [0.0, 1.0]]), np.array([[2.0], [2.0]])).round(3).tolist()
    [[0.5], [0.5]]
    """
    try:
        a = np.asarray(a, dtype=complex)
        b = a if b is None else np.asarray(b, dtype=complex)
    except (TypeError, ValueError):
        raise ModelTypeError("mac: shapes must be arrays of numbers") from None
    if a.ndim != 2 or b.ndim != 2 or a.shape[0] != b.shape[0]:
        raise ModelError(f"mac: shapes of {a.shape} and {b.shape}: both must be (dofs, modes) "
                         "with the same DOFs")
    for name, value in (("a", a), ("b", b)):
        if not np.all(np.isfinite(value)):
            row, column = (int(i[0]) for i in np.nonzero(~np.isfinite(value)))
            raise ModelError(f"mac: {name}[{row}, {column}] = {value[row, column]}: shapes must "
                             "be finite")
    norms_a = np.einsum("ij,ij->j", a.conj(), a).real
    norms_b = np.einsum("ij,ij->j", b.conj(), b).real
    if np.any(norms_a == 0) or np.any(norms_b == 0):
        raise ModelError("mac: a shape is zero at every DOF; the test does not see that mode")
    return np.abs(a.conj().T @ b) ** 2 / np.outer(norms_a, norms_b)


@dataclass(frozen=True)
class MeasuredModes(Result):
    """Modes identified from a test: frequencies, damping and shapes at measured DOFs.

    Parameters
    ----------
    frequencies_hz : array_like
        Natural frequencies, Hz, one per mode.
    damping_ratios : array_like
        Viscous damping ratios (0.01 = 1 %), one per mode.
    shapes : array_like
        Mode shapes as columns, shape ``(len(dofs), modes)``; complex allowed, any scaling.
    dofs : sequence of (int, int)
        ``(node, direction)`` of each row (UFF direction codes).
    coordinates : dict
        Node -> ``(x, y, z)`` from the model's CG, global frame, m.
    name : str
        Where they came from (a file, a test).

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> from pt_active_mount import rig
    >>> test = rig.MeasuredModes([10.0], [0.01], [[1.0], [0.5]], [(1, 3), (2, 3)],
    ...                          {1: (0.3, 0.2, 0.0), 2: (-0.3, 0.2, 0.0)})
    >>> test.frequencies_hz.tolist(), test.dofs
    ([10.0], ((1, 3), (2, 3)))
    """

    frequencies_hz: np.ndarray
    damping_ratios: np.ndarray
    shapes: np.ndarray
    dofs: tuple
    coordinates: dict
    name: str = "test"

    def __post_init__(self):
        coordinates = _coordinates(self.coordinates)
        dofs = _dofs(self.dofs, coordinates)
        f = np.array(self.frequencies_hz, dtype=float, ndmin=1)
        zeta = np.array(self.damping_ratios, dtype=float, ndmin=1)
        shapes = np.array(self.shapes, dtype=complex, ndmin=2)
        if f.ndim != 1 or not f.size or not np.all(np.isfinite(f) & (f > 0)):
            raise ModelError(f"frequencies_hz = {self.frequencies_hz!r:.80}: must be positive "
                             "finite numbers, one per mode")
        if zeta.shape != f.shape or not np.all(np.isfinite(zeta)):
            raise ModelError(f"damping_ratios: {zeta.size} values for {f.size} modes; give one "
                             "finite ratio per mode")
        if np.any((zeta < 0) | (zeta >= 1)):
            k = int(np.flatnonzero((zeta < 0) | (zeta >= 1))[0])
            raise ModelError(f"damping_ratios[{k}] = {zeta[k]:g}: must be in [0, 1) (a negative "
                             "ratio is an unstable mode, one of 1 or more no vibration mode)")
        if shapes.shape != (len(dofs), f.size) or not np.all(np.isfinite(shapes)):
            raise ModelError(f"shapes: shape {shapes.shape}, expected (dofs, modes) = "
                             f"({len(dofs)}, {f.size}) of finite numbers")
        for name, value in (("frequencies_hz", f), ("damping_ratios", zeta), ("shapes", shapes)):
            value.flags.writeable = False
            object.__setattr__(self, name, value)
        object.__setattr__(self, "dofs", dofs)
        object.__setattr__(self, "coordinates", coordinates)
        object.__setattr__(self, "name", str(self.name))

    def tables(self) -> tuple:
        return (Table(f"{self.name}: measured modes at {len(self.dofs)} DOFs",
                      ("#", "f [Hz]", "zeta [%]"),
                      tuple((k + 1, float(f), 100 * float(z)) for k, (f, z) in
                            enumerate(zip(self.frequencies_hz, self.damping_ratios))),
                      ("d", ".3f", ".3f")),)

    def table(self) -> str:
        return self.tables()[0].text()


def model_shapes(system, dofs, coordinates, modes=None) -> np.ndarray:
    """The model's complex mode shapes at measured DOFs, as columns.

    Parameters
    ----------
    system : MountingSystem
    dofs : sequence of (int, int)
        ``(node, direction)`` pairs (UFF direction codes).
    coordinates : dict
        Node -> ``(x, y, z)`` from the CG, m.
    modes : ModeSet, optional
        Default ``complex_modes(system)``.

    Returns
    -------
    ndarray
        Complex, shape ``(len(dofs), modes)``: the powertrain's rigid-body shapes seen at
        the DOFs.

    See Also
    --------
    dof_rows : the map from the CG coordinates
    correlate_modes : MAC and pairing against a test

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> from pt_active_mount import rig
    >>> rig.model_shapes(pam.example("park-singh-active"), [(1, 3)], {1: (0.3, 0.2, 0.0)}).shape
    (1, 7)
    """
    system = require_system(system)
    modes = _model_modes(system, modes)
    shapes = np.column_stack([np.asarray(m.shape)[:6] for m in modes])
    return dof_rows(dofs, coordinates) @ shapes


def _model_modes(system, modes):
    """The model's modes: ``complex_modes(system)``, or ``modes`` when they are its own."""
    if modes is None:
        return complex_modes(system)
    if not isinstance(modes, ModeSet):
        raise ModelTypeError(f"modes = {modes!r:.80}: must be a ModeSet (complex_modes(system))")
    if modes.system is not system and modes.system != system:
        raise ModelError(f"modes: they are the modes of {modes.system.name!r}, not of "
                         f"{system.name!r} (the system given); pass that system's modes")
    return modes


def _dof_label(label: str) -> tuple:
    node, _, direction = str(label).partition(":")
    codes = {v: k for k, v in _DIRECTIONS.items()}
    try:
        return int(node), codes[direction]
    except (ValueError, KeyError):
        raise ModelError(f"signal {label!r}: not a DOF name '<node>:<direction>' such as "
                         "'101:+Z'") from None


def model_frfs(system, test, coordinates, kind: str = "receptance"):
    """The model's FRFs at the measured DOFs, named and sampled as the test's.

    A force ``f`` along ``e_d`` at node ``r`` is the generalised load ``[e_d; r x e_d] f`` on
    the CG coordinates, the transpose of the DOF's row (`dof_rows`), so
    ``H_test = R_out H_q R_in^T`` with ``H_q`` the 6 x 6 receptance from ``Fx..Mz`` to
    ``x..rz``.

    Parameters
    ----------
    system : MountingSystem
    test : control.FrequencyResponseData
        The measured FRFs, inputs and outputs named ``"<node>:<direction>"``
        (``read_uff(...).frf()``).
    coordinates : dict
        Node -> ``(x, y, z)`` from the CG, m (``UffData.nodes``).
    kind : {"receptance", "mobility", "accelerance"}
        What the model FRFs are: displacement, velocity or acceleration over force.

    Returns
    -------
    control.FrequencyResponseData
        The model's FRFs, at the test's frequencies, with its signal names.

    See Also
    --------
    correlate_frfs : model and test compared
    frf : the model's FRFs by signal name

    Examples
    --------
    >>> import numpy as np, control, pt_active_mount as pam
    >>> from pt_active_mount import rig
    >>> system = pam.example("park-singh-active")
    >>> nodes = {1: (0.0, 0.0, 0.0)}
    >>> test = control.frd(np.ones((1, 1, 3)), 2 * np.pi * np.array([5.0, 10.0, 20.0]),
    ...                    inputs=["1:+Z"], outputs=["1:+Z"])
    >>> model = rig.model_frfs(system, test, nodes)
    >>> direct = pam.frf(system, [5.0, 10.0, 20.0], ["Fz"], ["z"])
    >>> bool(np.allclose(model.frdata, direct.frdata))
    True
    """
    system = require_system(system)
    if not isinstance(test, control.FrequencyResponseData):
        raise ModelTypeError(f"test = {test!r:.80}: must be a control.FrequencyResponseData")
    if kind not in ("receptance", "mobility", "accelerance"):
        raise ModelError(f"kind = {kind!r}: must be 'receptance', 'mobility' or 'accelerance'")
    omega = np.asarray(test.omega, dtype=float)
    outputs = [_dof_label(o) for o in test.output_labels]
    inputs = [_dof_label(i) for i in test.input_labels]
    R_out, R_in = dof_rows(outputs, coordinates), dof_rows(inputs, coordinates)
    loads = ["Fx", "Fy", "Fz", "Mx", "My", "Mz"]
    motions = ["x", "y", "z", "rx", "ry", "rz"]
    H = np.asarray(frf(system, omega / (2 * np.pi), loads, motions).frdata)
    data = np.einsum("ak,klf,bl->abf", R_out, H, R_in)
    power = {"receptance": 0, "mobility": 1, "accelerance": 2}[kind]
    data = data * (1j * omega) ** power
    return control.frd(data, omega, inputs=list(test.input_labels),
                       outputs=list(test.output_labels))


@dataclass(frozen=True)
class ModeCorrelation(Result):
    """Model modes against measured ones: the MAC, the pairs, their frequency errors.

    Attributes
    ----------
    mac : ndarray
        Shape ``(model modes, test modes)``.
    auto_mac_model, auto_mac_test : ndarray
        The auto-MAC of each set at the test's DOFs (off-diagonal terms near 1 mean the
        DOFs cannot tell those modes apart).
    pairs : tuple of (int, int)
        ``(model index, test index)`` of each pair, by test mode (0-based).
    pair_mac : ndarray
        The MAC of each pair.
    frequency_error : ndarray
        ``(f_model - f_test) / f_test`` of each pair.
    unpaired_model, unpaired_test : tuple of int
        Modes with no partner of MAC >= ``threshold``.
    model_frequencies_hz, test_frequencies_hz : ndarray
    threshold : float
    system : MountingSystem
    test : MeasuredModes

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> from pt_active_mount import rig
    >>> test = rig.read_uff(rig.sample_campaign()["uff"]).modes
    >>> result = rig.correlate_modes(pam.example("park-singh-active"), test)
    >>> len(result.pairs), result.unpaired_model
    (6, (0,))
    """

    mac: np.ndarray
    auto_mac_model: np.ndarray
    auto_mac_test: np.ndarray
    pairs: tuple
    pair_mac: np.ndarray
    frequency_error: np.ndarray
    unpaired_model: tuple
    unpaired_test: tuple
    model_frequencies_hz: np.ndarray
    test_frequencies_hz: np.ndarray
    threshold: float
    system: object = field(repr=False)
    test: MeasuredModes = field(repr=False)

    def tables(self) -> tuple:
        rows = tuple((t + 1, m + 1, float(self.test_frequencies_hz[t]),
                      float(self.model_frequencies_hz[m]), 100 * float(e), float(value))
                     for (m, t), e, value in zip(self.pairs, self.frequency_error,
                                                 self.pair_mac))
        pairs = Table(f"{self.system.name} against {self.test.name}: mode pairs (MAC >= "
                      f"{self.threshold:g})",
                      ("test #", "model #", "test f [Hz]", "model f [Hz]", "f error [%]", "MAC"),
                      rows, ("d", "d", ".3f", ".3f", "+.2f", ".3f"))
        header = ("model \\ test",) + tuple(str(k + 1) for k in range(self.mac.shape[1]))
        matrix = Table("MAC (rows: model modes, columns: test modes)", header,
                       tuple((k + 1,) + tuple(float(v) for v in row)
                             for k, row in enumerate(self.mac)),
                       ("d",) + (".2f",) * self.mac.shape[1])
        return pairs, matrix

    def table(self) -> str:
        pairs, matrix = self.tables()
        lines = [pairs.text()]
        if self.unpaired_test:
            lines.append("test modes without a model partner: "
                         + ", ".join(f"#{k + 1} ({self.test_frequencies_hz[k]:.2f} Hz)"
                                     for k in self.unpaired_test))
        if self.unpaired_model:
            lines.append("model modes not seen in the test: "
                         + ", ".join(f"#{k + 1} ({self.model_frequencies_hz[k]:.2f} Hz)"
                                     for k in self.unpaired_model))
        lines += ["", matrix.text()]
        return "\n".join(lines)

    def as_dict(self) -> dict:
        return {"system": self.system.name, "test": self.test.name,
                "threshold": self.threshold,
                "pairs": [{"model": m + 1, "test": t + 1,
                           "model_frequency_hz": float(self.model_frequencies_hz[m]),
                           "test_frequency_hz": float(self.test_frequencies_hz[t]),
                           "frequency_error": float(e), "mac": float(v)}
                          for (m, t), e, v in zip(self.pairs, self.frequency_error,
                                                  self.pair_mac)],
                "unpaired_model": [k + 1 for k in self.unpaired_model],
                "unpaired_test": [k + 1 for k in self.unpaired_test],
                "mac": self.mac.tolist()}

    def plot(self, **options):
        """The MAC matrix as an image (`plot_mac`)."""
        from ..presentation.rig_plots import plot_mac
        return plot_mac(self, **options)


def _pair(values: np.ndarray, threshold: float) -> list:
    """Pairs (row, column) by the largest MAC first, each mode used once, MAC >= threshold."""
    order = np.dstack(np.unravel_index(np.argsort(-values, axis=None), values.shape))[0]
    rows, columns, pairs = set(), set(), []
    for i, j in order:
        if values[i, j] < threshold:
            break
        if i in rows or j in columns:
            continue
        rows.add(int(i))
        columns.add(int(j))
        pairs.append((int(i), int(j)))
    return sorted(pairs, key=lambda p: p[1])


def correlate_modes(system, test: MeasuredModes, threshold: float = 0.6,
                    modes=None) -> ModeCorrelation:
    """Pair the model's modes with measured ones by MAC, and compare their frequencies.

    Pairs are chosen greedily, the largest MAC first, each mode in at most one pair, and
    only where the MAC reaches ``threshold``; the rest are listed as unpaired.

    Parameters
    ----------
    system : MountingSystem
        The model.
    test : MeasuredModes
        The measured modes, at DOFs with coordinates in the model's frame.
    threshold : float
        The least MAC of a pair (0 < threshold <= 1).
    modes : ModeSet, optional
        The model's modes; default ``complex_modes(system)``.

    Returns
    -------
    ModeCorrelation
        The MAC matrix, auto-MACs, pairs, frequency errors and unpaired modes.

    See Also
    --------
    mac : the criterion itself
    update_model : rates that explain the differences
    correlate_frfs : the FRFs compared

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> from pt_active_mount import rig
    >>> system = pam.example("park-singh-active")
    >>> nodes = {1: (0.3, -0.2, 0.1), 2: (0.3, 0.2, 0.1), 3: (-0.3, 0.0, 0.1)}
    >>> dofs = [(n, d) for n in nodes for d in (1, 2, 3)]
        >>> modes = pam.complex_modes(system)
    >>> test = rig.MeasuredModes(modes.frequencies_hz, modes.damping_ratios,
    ...                          rig.model_shapes(system, dofs, nodes) * 3.0, dofs, nodes)
    >>> result = rig.correlate_modes(system, test)
    >>> len(result.pairs), float(result.pair_mac.min()) > 0.999999
    (7, True)
    """
    system = require_system(system)
    if not isinstance(test, MeasuredModes):
        raise ModelTypeError(f"test = {test!r:.80}: must be MeasuredModes (read_uff(...).modes)")
    threshold = real_number("threshold", threshold, minimum=0.0, strict=True)
    if threshold > 1.0:
        raise ModelError(f"threshold = {threshold!r}: must be <= 1 (a MAC)")
    modes = _model_modes(system, modes)
    model = model_shapes(system, test.dofs, test.coordinates, modes)
    values = mac(model, test.shapes)
    pairs = _pair(values, threshold)
    f_model = np.asarray(modes.frequencies_hz, dtype=float)
    f_test = test.frequencies_hz
    error = np.array([(f_model[m] - f_test[t]) / f_test[t] for m, t in pairs])
    arrays = dict(mac=values, auto_mac_model=mac(model), auto_mac_test=mac(test.shapes),
                  pair_mac=np.array([values[m, t] for m, t in pairs]), frequency_error=error,
                  model_frequencies_hz=f_model.copy(), test_frequencies_hz=np.array(f_test))
    for value in arrays.values():
        value.flags.writeable = False
    return ModeCorrelation(pairs=tuple(pairs),
                           unpaired_model=tuple(k for k in range(values.shape[0])
                                                if k not in {m for m, _ in pairs}),
                           unpaired_test=tuple(k for k in range(values.shape[1])
                                               if k not in {t for _, t in pairs}),
                           threshold=threshold, system=system, test=test, **arrays)


@dataclass(frozen=True)
class FrfCorrelation(Result):
    """Measured FRFs against the model's at the same DOFs, per channel.

    Attributes
    ----------
    f_hz : ndarray
        The frequencies compared (the measured ones within the band).
    channels : tuple of str
        ``output/input`` of each compared FRF.
    frac : ndarray
        The frequency response assurance criterion of each channel,
        ``|h_m^H h_t|^2 / ((h_m^H h_m)(h_t^H h_t))`` over the band: 1 for FRFs equal up to
        a complex factor.
    level_difference_db : ndarray
        ``20 log10(|H_model| / |H_test|)`` per channel and frequency.
    mean_difference_db, max_difference_db : ndarray
        The mean and the largest absolute level difference of each channel, dB.
    model, test : ndarray
        The compared FRFs, shape ``(channels, frequencies)``.
    unit : str
        Their SI unit (``"m/s^2/N"``), for tables and figures; ``""`` when not known.

    Examples
    --------
    >>> import numpy as np, pt_active_mount as pam
    >>> from pt_active_mount import rig
    >>> frd = pam.frf(pam.example("park-singh-active"), np.linspace(2, 40, 50),
    ...                              ["T"], ["rx"])
    >>> rig.correlate_frfs(frd, frd).channels
    ('rx/T',)
    """

    f_hz: np.ndarray
    channels: tuple
    frac: np.ndarray
    level_difference_db: np.ndarray
    mean_difference_db: np.ndarray
    max_difference_db: np.ndarray
    model: np.ndarray
    test: np.ndarray
    unit: str = ""

    def tables(self) -> tuple:
        return (Table(f"FRF correlation over {self.f_hz[0]:.4g}-{self.f_hz[-1]:.4g} Hz",
                      ("channel", "FRAC", "mean dB difference", "largest |dB difference|"),
                      tuple((c, float(a), float(m), float(x)) for c, a, m, x in
                            zip(self.channels, self.frac, self.mean_difference_db,
                                self.max_difference_db)),
                      ("", ".4f", "+.2f", ".2f")),)

    def table(self) -> str:
        return self.tables()[0].text()

    def as_dict(self) -> dict:
        return {"channels": list(self.channels), "frac": self.frac.tolist(),
                "mean_difference_db": self.mean_difference_db.tolist(),
                "max_difference_db": self.max_difference_db.tolist(),
                "band_hz": [float(self.f_hz[0]), float(self.f_hz[-1])]}

    def plot(self, **options):
        """Model and test FRFs of each channel (`plot_frf_correlation`)."""
        from ..presentation.rig_plots import plot_frf_correlation
        return plot_frf_correlation(self, **options)


def correlate_frfs(model, test, band_hz=None, unit: str = "") -> FrfCorrelation:
    """Compare two sets of FRFs channel by channel: FRAC and level difference in dB.

    Parameters
    ----------
    model, test : control.FrequencyResponseData
        The model's and the measured FRFs with the same input and output names (the
        measured frequencies are used; the model is evaluated at them when it is a
        ``control.StateSpace`` or ``TransferFunction``).
    band_hz : (float, float), optional
        Compare only within this band (Hz); default all measured frequencies.
    unit : str
        The FRFs' SI unit, for tables and figures (`UffData.frf_unit`).

    Returns
    -------
    FrfCorrelation
        FRAC, mean and largest dB difference per channel, and the compared arrays.

    See Also
    --------
    correlate_modes : the modes compared
    frf : the model's FRFs

    Examples
    --------
    >>> import numpy as np, control, pt_active_mount as pam
    >>> from pt_active_mount import rig
    >>> system = pam.example("park-singh-active")
    >>> f = np.linspace(2.0, 40.0, 200)
    >>> model = pam.frf(system, f, ["T"], ["rx"])
    >>> rig.correlate_frfs(model, model).frac.round(6).tolist()
    [1.0]
    """
    if not isinstance(test, control.FrequencyResponseData):
        raise ModelTypeError(f"test = {test!r:.80}: must be a control.FrequencyResponseData")
    omega = np.asarray(test.omega, dtype=float)
    f = omega / (2 * np.pi)
    keep = np.ones(f.size, dtype=bool)
    if band_hz is not None:
        low, high = frequency_band("band_hz", band_hz)
        keep = (f >= low) & (f <= high)
        if keep.sum() < 2:
            raise ModelError(f"band_hz = {band_hz!r}: holds {int(keep.sum())} of the measured "
                             f"frequencies ({f[0]:.4g}-{f[-1]:.4g} Hz); give a wider band")
    if isinstance(model, control.FrequencyResponseData):
        if model.omega.shape != omega.shape or not np.allclose(model.omega, omega, rtol=1e-9):
            raise ModelError("model: its frequencies differ from the test's; evaluate the "
                             "model at test.omega (frf(system, f_hz, ...))")
        model_data = np.asarray(model.frdata)
    elif isinstance(model, control.LTI):
        model_data = np.asarray(model(1j * omega)).reshape(model.noutputs, model.ninputs,
                                                           omega.size)
    else:
        raise ModelTypeError(f"model = {model!r:.80}: must be a control.FrequencyResponseData "
                             "or an LTI system")
    test_data = np.asarray(test.frdata)
    channels, pairs_model, pairs_test = [], [], []
    for i, out in enumerate(test.output_labels):
        for j, inp in enumerate(test.input_labels):
            if out not in model.output_labels or inp not in model.input_labels:
                raise ModelError(f"channel {out}/{inp}: the model has no such output and "
                                 f"input (it has outputs {list(model.output_labels)[:8]}, "
                                 f"inputs {list(model.input_labels)[:8]})")
            channels.append(f"{out}/{inp}")
            pairs_model.append(model_data[model.output_labels.index(out),
                                          model.input_labels.index(inp), keep])
            pairs_test.append(test_data[i, j, keep])
    hm, ht = np.array(pairs_model), np.array(pairs_test)
    if np.any(np.all(ht == 0, axis=1)) or np.any(np.all(hm == 0, axis=1)):
        raise ModelError("a channel is zero over the whole band; nothing to correlate")
    if np.any(ht == 0):
        c, k = (int(i[0]) for i in np.nonzero(ht == 0))
        raise ModelError(f"test: {channels[c]} is exactly 0 at {f[keep][k]:.6g} Hz; a measured "
                         "FRF never is (a line left empty?): leave that frequency out "
                         "(band_hz)")
    frac = np.abs(np.einsum("cf,cf->c", hm.conj(), ht)) ** 2 / (
        np.einsum("cf,cf->c", hm.conj(), hm).real * np.einsum("cf,cf->c", ht.conj(), ht).real)
    with np.errstate(divide="ignore"):
        level = 20 * np.log10(np.abs(hm) / np.abs(ht))
    finite = np.where(np.isfinite(level), level, np.nan)
    arrays = dict(f_hz=f[keep], frac=frac, level_difference_db=level,
                  mean_difference_db=np.nanmean(finite, axis=1),
                  max_difference_db=np.nanmax(np.abs(finite), axis=1), model=hm, test=ht)
    for value in arrays.values():
        value.flags.writeable = False
    return FrfCorrelation(channels=tuple(channels), unit=str(unit), **arrays)
