"""Test data as Universal File Format (UFF) files, read and written with pyuff.

The datasets, as a test lab writes them:

- **151** header (model name, description, program), **164** units: the factors that take
  the file's units to SI (``SI = value / factor``; a length factor of 1000 is a file in
  mm).  Without a 164 the file is taken as SI, and `UffData.units` says so;
- **15** and **2411** nodes: coordinates of each measured point, in the model's frame (CG at
  the origin, ``docs/conventions.md``);
- **58** functions at nodal DOFs: FRFs (function type 4: receptance, mobility or
  accelerance by the ordinate's data type 8, 11 or 12 over a force, 13) and time histories
  (function type 1).  Directions are UFF's: 1..6 = +X, +Y, +Z, +RX, +RY, +RZ, negative
  for the opposite sense;
- **55** modes at the nodes: normal modes (analysis type 2: frequency and viscous damping)
  or complex modes (type 3: the eigenvalue).

Everything read is converted to SI; a measured FRF is converted to receptance (m/N) when
asked (mobility divided by ``j w``, accelerance by ``-w^2``).  Signal names come from the
DOF: ``"<node>:<direction>"``, e.g. ``"101:+Z"``.  pyuff is the optional extra
``pip install "pt_active_mount[test-data]"``.
"""

from __future__ import annotations

import os
import pathlib
import re
import tempfile
import warnings
from dataclasses import dataclass, field

import control
import numpy as np

from ..errors import (ModelError, ModelTypeError, OutputError, PartialFileWarning,
                      SystemFileError)
from ..io.files import output_path, write_atomic
from ..model.receivers import ReceptanceReceiver
from ..results import Result, Table
from .channels import ChannelData
from .correlation import _DIRECTIONS, MeasuredModes, _dof_label, _whole

__all__ = ["read_uff", "write_uff", "UffData", "UffFunction", "dof_name"]

#: Dataset 58's ordinate (and denominator) data types: what each measures, its SI unit,
#: and its dimension as exponents of dataset 164's (length, force, temperature) factors
#: (``SI = value / (L^a F^b T^c)``; time is always seconds).  A type not listed is refused
#: by name, never relabelled.
_ORDINATES = {
    1: ("general", "", (0, 0, 0)),
    2: ("stress", "Pa", (-2, 1, 0)),
    3: ("strain", "", (0, 0, 0)),
    5: ("temperature", "K", (0, 0, 1)),
    6: ("heat flux", "W/m^2", (-1, 1, 0)),
    8: ("displacement", "m", (1, 0, 0)),
    9: ("force", "N", (0, 1, 0)),
    11: ("velocity", "m/s", (1, 0, 0)),
    12: ("acceleration", "m/s^2", (1, 0, 0)),
    13: ("force", "N", (0, 1, 0)),
    15: ("pressure", "Pa", (-2, 1, 0)),
    16: ("mass", "kg", (-1, 1, 0)),
    17: ("time", "s", (0, 0, 0)),
    19: ("rpm", "rpm", (0, 0, 0)),
    21: ("sound pressure", "Pa", (-2, 1, 0)),
    22: ("sound intensity", "W/m^2", (-1, 1, 0)),
    23: ("sound power", "W", (1, 1, 0)),
}
#: A general (type 1) ordinate whose units label says volts: a voltage.
_VOLT_LABELS = ("v", "volt", "volts")
#: The data type written for a time channel of each SI unit.
_TYPE_OF_UNIT = {"m": 8, "rad": 8, "m/s": 11, "rad/s": 11, "m/s^2": 12, "rad/s^2": 12,
                 "N": 13, "N m": 13, "Pa": 15, "V": 1, "K": 5, "": 3, "kg": 16}
_ROTATIONAL = {"displacement": "rad", "velocity": "rad/s", "acceleration": "rad/s^2",
               "force": "N m"}
_FRF_KIND = {"displacement": "receptance", "velocity": "mobility",
             "acceleration": "accelerance"}
_PER_TIME = {"receptance": "", "mobility": "/s", "accelerance": "/s^2"}
#: The datasets read; any other is listed in `UffData.skipped`.
_READ_TYPES = (151, 164, 15, 2411, 55, 58)
#: Dataset 58 function types not read, by name (for `UffData.skipped`).
_FUNCTION_TYPES = {0: "general", 2: "auto spectrum", 3: "cross spectrum", 5: "transmissibility",
                   6: "coherence", 7: "auto correlation", 8: "cross correlation",
                   9: "power spectral density", 10: "energy spectral density",
                   11: "probability density function", 13: "probability density function",
                   14: "cumulative distribution function", 15: "cumulative distribution function"}
#: The kinds of function that are FRFs (the others: "time", "spectrum").
_FRF_KINDS = tuple(_FRF_KIND.values())


def _frf_unit(kind: str, response: int, reference: int) -> str:
    """The SI unit of an FRF of ``kind`` between UFF directions: m or rad (a rotation,
    4..6) per N or per N m (a moment)."""
    top = ("rad" if abs(response) > 3 else "m") + _PER_TIME[kind]
    return f"{top}/(N m)" if abs(reference) > 3 else f"{top}/N"
#: UFF directions of a channel: a DOF's, or 0 for a scalar (a microphone, a voltage).
_CHANNEL_DIRECTIONS = {**_DIRECTIONS, 0: "S"}


def dof_name(node: int, direction: int) -> str:
    """The signal name of a measured DOF: ``"<node>:<direction>"``.

    Parameters
    ----------
    node : int
    direction : int
        UFF direction code, 1..6 or its negative; 0 for a scalar channel (``"101:S"``).

    Returns
    -------
    str
        E.g. ``"101:+Z"``.

    See Also
    --------
    read_uff : names its FRFs so

    Examples
    --------
    >>> from pt_active_mount.rig import dof_name
    >>> dof_name(101, 3), dof_name(7, -4)
    ('101:+Z', '7:-RX')
    """
    if not (_whole(node) and _whole(direction)):
        raise ModelTypeError(f"dof_name({node!r}, {direction!r}): node and direction must be "
                             "whole numbers")
    if int(direction) not in _CHANNEL_DIRECTIONS:
        raise ModelError(f"direction = {direction!r}: must be 1..6, its negative, or 0 (scalar)")
    return f"{int(node)}:{_CHANNEL_DIRECTIONS[int(direction)]}"


def _pyuff():
    try:
        import pyuff
    except ImportError:
        raise ImportError("UFF files need pyuff, which is not installed: pip install "
                          "\"pt_active_mount[test-data]\" (or pip install pyuff)") from None
    return pyuff


@dataclass(frozen=True)
class UffFunction:
    """One dataset 58 of a UFF file: a function at a response DOF (over a reference DOF).

    Attributes
    ----------
    kind : str
        ``"receptance"``, ``"mobility"``, ``"accelerance"`` (FRFs), ``"time"`` or
        ``"spectrum"`` (complex amplitudes at frequencies: operational responses).
    quantity : str
        What the ordinate measures (``"acceleration"``, ``"force"``, ...).
    response, reference : tuple of (int, int)
        ``(node, direction)``; the reference is ``(0, 0)`` for a time history or spectrum.
    x : ndarray
        Frequencies (Hz) of an FRF or spectrum, times (s) of a time history.
    data : ndarray
        The values, SI (complex for an FRF).
    unit : str
        The SI unit of ``data``.
    dataset : int
        The dataset's position in the file (0-based), for messages.

    Examples
    --------
    >>> from pt_active_mount import rig
    >>> function = rig.read_uff(rig.sample_campaign()["uff"]).functions[0]
    >>> function.kind, function.response, function.reference, function.unit
    ('accelerance', (1, 1), (5, 3), 'm/s^2/N')
    """

    kind: str
    quantity: str
    response: tuple
    reference: tuple
    x: np.ndarray
    data: np.ndarray
    unit: str
    dataset: int


@dataclass(frozen=True)
class UffData(Result):
    """What a UFF file holds, in SI: header, units, nodes, functions and modes.

    Attributes
    ----------
    source : str
        The file.
    header : dict
        Dataset 151 (``model_name``, ``description``, ``program``), empty without one.
    units : dict
        ``{"length": factor, "force": factor, "description": text, "given": bool}``; the
        file's values divided by the factors are SI.
    nodes : dict
        Node -> ``(x, y, z)``, m.
    functions : tuple of UffFunction
    modes : MeasuredModes or None
        The dataset 55 modes, with the coordinates of their nodes.
    skipped : tuple of (int, str)
        The datasets the file holds that are not read (their position and what they are:
        elements, coherence, auto spectra, ...); the table lists them.

    Examples
    --------
    >>> from pt_active_mount import rig
    >>> data = rig.read_uff(rig.sample_campaign()["uff"])
    >>> len(data.nodes), data.units["length"], data.frf().frdata.shape
    (5, 1000.0, (12, 2, 291))
    """

    source: str
    header: dict
    units: dict
    nodes: dict
    functions: tuple
    modes: object = field(default=None)
    skipped: tuple = ()

    @property
    def frf_kind(self) -> str | None:
        """The kind of the file's FRFs: as measured when they share one, else
        ``"receptance"``; ``None`` without FRFs."""
        kinds = {f.kind for f in self.functions if f.kind in _FRF_KINDS}
        return None if not kinds else kinds.pop() if len(kinds) == 1 else "receptance"

    @property
    def frf_unit(self) -> str:
        """The SI unit of `frf` with `frf_kind` (``"m/s^2/N"``), ``""`` without FRFs; for
        FRFs of rotations or over moments, the unit when they share one, else ``"SI"``."""
        kind = self.frf_kind
        units = {_frf_unit(kind, f.response[1], f.reference[1]) for f in self.functions
                 if f.kind in _FRF_KINDS}
        return "" if kind is None else units.pop() if len(units) == 1 else "SI"

    def frf(self, kind: str = "receptance", outputs=None, inputs=None):
        """The FRFs as one named ``control.FrequencyResponseData`` matrix.

        Parameters
        ----------
        kind : {"receptance", "mobility", "accelerance", "as measured"}
            Convert every FRF to this kind (``"as measured"``: keep each, all must agree).
        outputs, inputs : sequence of str, optional
            The response and reference DOF names (`dof_name`) to take; default all.

        Returns
        -------
        control.FrequencyResponseData
            Outputs and inputs named ``"<node>:<direction>"``.
        """
        frfs = [f for f in self.functions if f.kind in _FRF_KINDS]
        if not frfs:
            raise SystemFileError(f"{self.source}: holds no FRF (dataset 58 of function type 4)")
        if kind not in ("receptance", "mobility", "accelerance", "as measured"):
            raise ModelError(f"kind = {kind!r}: must be 'receptance', 'mobility', "
                             "'accelerance' or 'as measured'")
        if kind == "as measured" and len({f.kind for f in frfs}) > 1:
            raise ModelError(f"kind = 'as measured': {self.source} mixes "
                             f"{sorted({f.kind for f in frfs})}; choose one to convert to")
        grid = frfs[0].x
        for f in frfs[1:]:
            if f.x.shape != grid.shape or not np.allclose(f.x, grid, rtol=1e-9):
                raise SystemFileError(f"{self.source}: dataset {f.dataset} (58): its frequencies "
                                      f"differ from dataset {frfs[0].dataset}'s; an FRF matrix "
                                      "needs one grid")
        all_outputs = list(dict.fromkeys(dof_name(*f.response) for f in frfs))
        all_inputs = list(dict.fromkeys(dof_name(*f.reference) for f in frfs))
        outputs = all_outputs if outputs is None else list(outputs)
        inputs = all_inputs if inputs is None else list(inputs)
        for name, known, what in ((outputs, all_outputs, "response"),
                                  (inputs, all_inputs, "reference")):
            unknown = [n for n in name if n not in known]
            if unknown:
                raise ModelError(f"{what} DOFs {unknown}: not in {self.source} (it has "
                                 f"{known[:12]})")
        table = {(dof_name(*f.response), dof_name(*f.reference)): f for f in frfs}
        missing = [(o, i) for o in outputs for i in inputs if (o, i) not in table]
        if missing:
            raise SystemFileError(f"{self.source}: no FRF of response {missing[0][0]} over "
                                  f"reference {missing[0][1]} ({len(missing)} pairs missing); "
                                  "choose outputs and inputs that were measured")
        w = 2 * np.pi * grid
        data = np.zeros((len(outputs), len(inputs), grid.size), dtype=complex)
        for a, o in enumerate(outputs):
            for b, i in enumerate(inputs):
                f = table[(o, i)]
                data[a, b] = _converted(f.data, f.kind, kind, w,
                                        f"{self.source}: dataset {f.dataset} (58): ")
        return control.frd(data, w, inputs=inputs, outputs=outputs)

    def time(self) -> ChannelData:
        """The time histories (dataset 58, function type 1) as `ChannelData`.

        Returns
        -------
        ChannelData
            Channels named by their DOF, on the common time grid.
        """
        series = [f for f in self.functions if f.kind == "time"]
        if not series:
            raise SystemFileError(f"{self.source}: holds no time history (dataset 58 of "
                                  "function type 1)")
        t = series[0].x
        for f in series[1:]:
            if f.x.shape != t.shape or not np.allclose(f.x, t, rtol=1e-9, atol=1e-12):
                raise SystemFileError(f"{self.source}: dataset {f.dataset} (58): its time grid "
                                      f"differs from dataset {series[0].dataset}'s")
        return ChannelData(t, {dof_name(*f.response): f.data.real for f in series},
                           {dof_name(*f.response): f.unit for f in series}, name=self.source)

    def spectra(self, outputs=None):
        """The spectra (dataset 58, function type 12) as one named
        ``control.FrequencyResponseData``: operational responses, one input ``"operation"``.

        Parameters
        ----------
        outputs : sequence of str, optional
            The response DOF names (`dof_name`) to take; default all.

        Returns
        -------
        control.FrequencyResponseData
            Outputs named ``"<node>:<direction>"``, complex amplitudes in SI (`spectrum_units`).
        """
        series = [f for f in self.functions if f.kind == "spectrum"]
        if not series:
            raise SystemFileError(f"{self.source}: holds no spectrum (dataset 58 of function "
                                  "type 12)")
        grid = series[0].x
        for f in series[1:]:
            if f.x.shape != grid.shape or not np.allclose(f.x, grid, rtol=1e-9):
                raise SystemFileError(f"{self.source}: dataset {f.dataset} (58): its frequencies "
                                      f"differ from dataset {series[0].dataset}'s; spectra "
                                      "taken together need one grid")
        table = {dof_name(*f.response): f for f in series}
        outputs = list(table) if outputs is None else list(outputs)
        unknown = [o for o in outputs if o not in table]
        if unknown:
            raise ModelError(f"spectra {unknown}: not in {self.source} (it has "
                             f"{list(table)[:12]})")
        data = np.array([table[o].data for o in outputs])[:, None, :]
        return control.frd(data, 2 * np.pi * grid, inputs=["operation"], outputs=outputs)

    @property
    def spectrum_units(self) -> dict:
        """Response DOF name -> the SI unit of its spectrum."""
        return {dof_name(*f.response): f.unit for f in self.functions if f.kind == "spectrum"}

    def receptance_receiver(self, names: dict, name: str = "receiver") -> ReceptanceReceiver:
        """A measured body receptance (translations, m/N) as a `ReceptanceReceiver`.

        Parameters
        ----------
        names : dict
            Node -> the receiver's name for it (a mount of the system for an attachment,
            any other name for a response point).
        name : str
            The receiver's name.

        Returns
        -------
        ReceptanceReceiver
            ``H[k, 3 i + a, 3 j + b]`` from the FRFs of node ``i`` along ``a`` over node ``j``
            along ``b`` (all nine directions of every pair must be measured).
        """
        if not isinstance(names, dict) or not names:
            raise ModelTypeError(f"names = {names!r:.80}: must be a dict node -> name")
        frd = self.frf("receptance")
        nodes = list(names)
        labels = [dof_name(n, d) for n in nodes for d in (1, 2, 3)]
        out, inp = list(frd.output_labels), list(frd.input_labels)
        missing = [lab for lab in labels if lab not in out or lab not in inp]
        if missing:
            raise SystemFileError(f"{self.source}: a receptance receiver needs x, y and z "
                                  f"responses and references at every node; missing "
                                  f"{missing[:6]}")
        data = np.asarray(frd.frdata)
        H = data[np.ix_([out.index(lab) for lab in labels], [inp.index(lab) for lab in labels])]
        return ReceptanceReceiver(frd.omega / (2 * np.pi), np.moveaxis(H, 2, 0),
                                  [names[n] for n in nodes], name=name)

    def tables(self) -> tuple:
        kinds = {}
        for f in self.functions:
            kinds[f.kind] = kinds.get(f.kind, 0) + 1
        rows = [("file", self.source), ("nodes", len(self.nodes)),
                ("units", self.units["description"] + ("" if self.units["given"] else
                                                        " (no dataset 164: taken as SI)"))]
        rows += [(f"{k} functions (58)", v) for k, v in kinds.items()]
        if self.modes is not None:
            rows.append(("modes (55)", f"{len(self.modes.frequencies_hz)} at "
                                       f"{len(self.modes.dofs)} DOFs, "
                                       f"{self.modes.frequencies_hz.min():.3g}-"
                                       f"{self.modes.frequencies_hz.max():.3g} Hz"))
        if self.skipped:
            counts = {}
            for _, what in self.skipped:
                counts[what] = counts.get(what, 0) + 1
            rows += [(f"not read: {what}", count) for what, count in counts.items()]
        return (Table(f"UFF {self.header.get('model_name', '') or self.source}",
                      ("content", "value"), tuple(rows)),)

    def table(self) -> str:
        return self.tables()[0].text()


def _converted(data, have: str, want: str, w, where: str = "") -> np.ndarray:
    if want in ("as measured", have):
        return np.array(data, dtype=complex)
    power = {"receptance": 0, "mobility": 1, "accelerance": 2}
    change = power[want] - power[have]
    if change < 0 and np.any(w == 0):
        raise ModelError(f"kind = {want!r}: {where}the {have} at 0 Hz has no {want} (it is "
                         f"divided by (j w)^{-change}); read it 'as measured', or drop the "
                         "0 Hz line")
    return np.array(data, dtype=complex) * (1j * w) ** change


def _field(where, record, key, default=None):
    value = record.get(key, default)
    if value is None:
        raise SystemFileError(f"{where}: field {key!r} is missing")
    return value


def _ordinate(where, record, prefix, direction, units) -> tuple:
    """``(quantity, SI unit, factor, offset)`` of dataset 58's ordinate (``prefix``
    ``"ordinate"``) or denominator (``"orddenom"``): ``SI = value * factor + offset``."""
    key = f"{prefix}_spec_data_type"
    code = int(record.get(key, 0) or 0)
    if code not in _ORDINATES:
        known = ", ".join(f"{k} {v[0]}" for k, v in _ORDINATES.items())
        raise SystemFileError(f"{where}: field {key!r} = {code}"
                              f"{' (unknown)' if code == 0 else ''}: not a quantity "
                              f"pt_active_mount converts to SI; it reads {known}")
    quantity, unit, (a, b, c) = _ORDINATES[code]
    label = str(record.get(f"{prefix}_axis_units_lab", "") or "").strip()
    if code == 1 and label.lower() in _VOLT_LABELS:
        quantity, unit = "voltage", "V"
    elif code == 1:
        unit = label                                    # general: as the file says
    given = tuple(int(record.get(f"{prefix}_{k}_unit_exp", 0) or 0)
                  for k in ("len", "force", "temp"))
    if abs(direction) > 3 and quantity in _ROTATIONAL:  # a rotational DOF: radians, N m
        unit = _ROTATIONAL[quantity]
        a = a - 1 if quantity != "force" else a + 1
    if any(given):                  # the file's own dimension, the rotation's already in it
        a, b, c = given
    factor = 1.0 / (units["length"] ** a * units["force"] ** b * units["temperature"] ** c)
    offset = units["temperature_offset"] if quantity == "temperature" else 0.0
    return quantity, unit, factor, offset


def _function(source, index, record, units) -> UffFunction | None:
    where = f"{source}: dataset {index} (58)"
    func_type = int(_field(where, record, "func_type"))
    if func_type not in (1, 4, 12):
        return None                                 # auto/cross spectra, coherence: not read
    x = np.asarray(_field(where, record, "x"), dtype=float)
    data = np.asarray(_field(where, record, "data"))
    if x.shape != data.shape or x.ndim != 1 or x.size < 2:
        raise SystemFileError(f"{where}: {x.size} abscissae for {data.size} values")
    announced = record.get("num_pts")
    if announced is not None and int(announced) != x.size:
        raise SystemFileError(f"{where}: holds {x.size} values where its header announces "
                              f"{int(announced)} (field 'num_pts')")
    if not np.all(np.isfinite(x)) or not np.all(np.isfinite(data)):
        raise SystemFileError(f"{where}: field 'data' holds NaN or infinite values")
    response = (int(_field(where, record, "rsp_node")), int(_field(where, record, "rsp_dir")))
    if response[1] not in _CHANNEL_DIRECTIONS:
        raise SystemFileError(f"{where}: field 'rsp_dir' = {response[1]}: must be 1..6, its "
                              "negative, or 0 (a scalar channel)")
    quantity, unit, factor, offset = _ordinate(where, record, "ordinate", response[1], units)
    if func_type == 1:
        return UffFunction("time", quantity, response, (0, 0), x,
                           data.real * factor + offset, unit, index)
    if func_type == 12:
        # a spectrum: complex amplitudes at frequencies (an offset has no meaning there)
        return UffFunction("spectrum", quantity, response, (0, 0), x,
                           np.asarray(data, dtype=complex) * factor, unit, index)
    reference = (int(_field(where, record, "ref_node")), int(_field(where, record, "ref_dir")))
    if reference[1] not in _CHANNEL_DIRECTIONS:
        raise SystemFileError(f"{where}: field 'ref_dir' = {reference[1]}: must be 1..6, its "
                              "negative, or 0 (a scalar channel)")
    if not int(record.get("orddenom_spec_data_type", 0) or 0):
        # an FRF whose denominator says "unknown" (0), as many exporters leave it: its
        # reference is the excitation force that defines an FRF (read as such since 0.2)
        record = {**record, "orddenom_spec_data_type": 13}
    denominator, _, over, _ = _ordinate(where, record, "orddenom", reference[1], units)
    if quantity not in _FRF_KIND or denominator != "force" or 0 in (reference[1], response[1]):
        raise SystemFileError(f"{where}: field 'ordinate_spec_data_type' = "
                              f"{record.get('ordinate_spec_data_type')} ({quantity}, direction "
                              f"{response[1]}) over 'orddenom_spec_data_type' = "
                              f"{record.get('orddenom_spec_data_type')} ({denominator}, "
                              f"direction {reference[1]}): the FRFs read are displacement (8), "
                              "velocity (11) or acceleration (12) over force (13) at DOFs (a "
                              "scalar channel's FRF is not a structural one)")
    kind = _FRF_KIND[quantity]
    return UffFunction(kind, quantity, response, reference, x,
                       np.asarray(data, dtype=complex) * factor / over,
                       _frf_unit(kind, response[1], reference[1]), index)


def _modes(source, records, nodes) -> MeasuredModes | None:
    if not records:
        return None
    frequencies, damping, columns, dofs = [], [], [], None
    for index, record, units in records:
        length = units["length"]
        where = f"{source}: dataset {index} (55)"
        analysis = int(_field(where, record, "analysis_type"))
        numbers = [int(n) for n in _field(where, record, "node_nums")]
        unknown = [n for n in numbers if n not in nodes]
        if unknown:
            raise SystemFileError(f"{where}: nodes {unknown[:6]} have no coordinates (no "
                                  "dataset 15 or 2411 gives them; for a geometry in another "
                                  "file, read_uff(path, geometry=that_file))")
        components = [k for k in range(1, 7) if f"r{k}" in record]
        here = [(n, k) for n in numbers for k in components]
        if dofs is None:
            dofs = here
        elif here != dofs:
            raise SystemFileError(f"{where}: its nodes or directions differ from the first "
                                  "mode's; every mode must be given at the same DOFs")
        values = np.array([np.asarray(record[f"r{k}"], dtype=complex) *
                           (1.0 / length if k <= 3 else 1.0) for k in components]).T.ravel()
        if analysis == 2:
            frequencies.append(float(_field(where, record, "freq")))
            damping.append(float(record.get("modal_damp_vis", 0.0) or 0.0))
        elif analysis in (3, 7):
            eig = complex(_field(where, record, "eig"))
            frequencies.append(abs(eig) / (2 * np.pi))
            damping.append(-eig.real / abs(eig))
        else:
            raise SystemFileError(f"{where}: field 'analysis_type' = {analysis}: modes must be "
                                  "normal (2) or complex (3)")
        columns.append(values)
    used = {n for n, _ in dofs}
    return MeasuredModes(frequencies, damping, np.column_stack(columns), dofs,
                         {n: nodes[n] for n in used}, name=os.path.basename(source))


def read_uff(path, geometry=None, partial: bool = False) -> UffData:
    """Read a UFF file (datasets 151, 164, 15, 2411, 55, 58) into SI arrays, with pyuff.

    The whole file is read or none of it: the datasets pyuff returns are compared with the
    ``    -1`` delimited blocks the file holds, so a truncated file, a dataset pyuff cannot
    read, or text outside any dataset is an error naming the first dataset lost.

    Parameters
    ----------
    path : str or os.PathLike
    geometry : str or os.PathLike, optional
        Another UFF file with the nodes (15 or 2411, under its own 164 units) when the
        modes' or functions' nodes are not in ``path`` (a mode file exported apart from
        its geometry).  Nodes in ``path`` itself take precedence.
    partial : bool
        Read what can be read of a damaged file: each dataset lost is skipped and named in
        one `PartialFileWarning`.

    Returns
    -------
    UffData
        Header, units, nodes (m), FRFs and time histories (`UffData.frf`,
        `UffData.time`) and the modes (`MeasuredModes`).  A dataset 164 applies to the
        datasets after it (until the next 164); before any 164 the file is SI.

    Raises
    ------
    SystemFileError
        For a file pyuff cannot read whole, naming the dataset and the field at fault; for a
        node, an FRF (response and reference DOF) or a time channel given twice.

    See Also
    --------
    write_uff : the inverse, for model results
    correlate_modes : the modes against the model
    identify_path : a model of the measured FRFs

    Examples
    --------
    >>> import numpy as np, tempfile, os, pt_active_mount as pam
    >>> from pt_active_mount import rig
    >>> modes = rig.MeasuredModes([10.0, 20.0], [0.01, 0.02], [[1.0, 0.2], [0.1, 1.0]],
    ...                           [(1, 3), (2, 3)], {1: (0.3, 0.0, 0.0), 2: (-0.3, 0.0, 0.0)})
    >>> path = os.path.join(tempfile.mkdtemp(), "test.uff")
    >>> _ = rig.write_uff(path, modes=modes)
    >>> rig.read_uff(path).modes.frequencies_hz.round(3).tolist()   # 55 keeps 6 digits
    [10.0, 20.0]
    """
    source = os.fspath(path) if isinstance(path, (str, os.PathLike)) else None
    if source is None:
        raise ModelTypeError(f"path = {path!r:.80}: must be a file path (str or os.PathLike)")
    if not isinstance(partial, bool):
        raise ModelTypeError(f"partial = {partial!r:.40}: must be True or False")
    records = _records(source, partial)
    header, units, scopes = _header_and_units(source, records)
    nodes = _nodes(source, records, scopes)
    if geometry is not None:
        other = os.fspath(geometry) if isinstance(geometry, (str, os.PathLike)) else None
        if other is None:
            raise ModelTypeError(f"geometry = {geometry!r:.80}: must be a file path")
        more = _records(other, partial)
        nodes = {**_nodes(other, more, _header_and_units(other, more)[2]), **nodes}
        if not nodes:
            raise SystemFileError(f"{other}: geometry = this file, but it holds no nodes "
                                  "(dataset 15 or 2411)")
    functions, seen = [], {}
    skipped = [(index, f"dataset {record.get('type')}") for index, record in records
               if record.get("type") not in _READ_TYPES]
    for (index, record), scope in zip(records, scopes):
        if record.get("type") == 58:
            function = _function(source, index, record, scope)
            if function is None:
                kind = int(record.get("func_type", -1))
                skipped.append((index, f"dataset 58 of function type {kind}"
                                + (f" ({_FUNCTION_TYPES[kind]})" if kind in _FUNCTION_TYPES
                                   else "")))
                continue
            group = function.kind if function.kind in ("time", "spectrum") else "frf"
            key = (group, function.response, function.reference)
            if key in seen:
                what = (f"{'time channel' if group == 'time' else 'spectrum'} "
                        f"{dof_name(*function.response)}" if group != "frf" else
                        f"FRF of {dof_name(*function.response)} over "
                        f"{dof_name(*function.reference)}")
                raise SystemFileError(f"{source}: dataset {index} (58): the {what} is also "
                                      f"dataset {seen[key]}; each is measured once (average "
                                      "repeated runs before export)")
            seen[key] = index
            functions.append(function)
    modes = _modes(source, [(i, r, u) for (i, r), u in zip(records, scopes)
                            if r.get("type") == 55], nodes)
    return UffData(source, header, units, nodes, tuple(functions), modes,
                   tuple(sorted(skipped)))


#: A UFF dataset's delimiter: ``    -1`` at the end of a line (a binary 58b's data run into
#: it) or padded with blanks to 80 columns.
_DELIMITER = re.compile(rb"    -1(?=\r|\n|$| {74})")


def _dataset_type(data: bytes, start: int, end: int | None = None) -> int | None:
    """The dataset number on the line after a ``    -1`` (``58b``: 58), None if unreadable."""
    line = data[start:end].lstrip(b"\r\n").split(b"\n", 1)[0][:6].strip().rstrip(b"bB")
    return int(line) if line.isdigit() else None


def _blocks(data: bytes) -> tuple:
    """``(blocks, lost)`` of a UFF file's bytes, read apart from pyuff: the type of each
    ``    -1`` delimited dataset, and ``(index, reason)`` of what belongs to none."""
    marks = [(m.start(), m.end()) for m in _DELIMITER.finditer(data)]
    blocks, lost = [], []
    for k in range(0, len(marks) - 1, 2):
        blocks.append(_dataset_type(data, marks[k][1], marks[k + 1][0]))
        following = marks[k + 2][0] if k + 2 < len(marks) else len(data)
        if data[marks[k + 1][1]:following].strip(b" \t\r\n\x1a"):
            lost.append((len(blocks), f"text outside any dataset follows dataset "
                                      f"{len(blocks) - 1} ({blocks[-1]})"))
    if len(marks) % 2:
        code = _dataset_type(data, marks[-1][1])
        lost.append((len(blocks), f"dataset {len(blocks)}"
                     f"{'' if code is None else f' ({code})'} has no closing '    -1' line: "
                     "the file ends inside it (truncated?)"))
    return blocks, lost


def _records(source: str, partial: bool = False) -> list:
    """``(index, record)`` of every dataset of a UFF file, as pyuff reads them, checked
    against the datasets the file holds (`_blocks`)."""
    pyuff = _pyuff()
    if not os.path.isfile(source):
        raise SystemFileError(f"{source}: no such file")
    try:
        data = pathlib.Path(source).read_bytes()
        reader = pyuff.UFF(source)
        count = int(reader.get_n_sets())
    except OSError as error:
        raise SystemFileError(f"{source}: cannot be read ({error.strerror})") from None
    except Exception as error:                      # pyuff raises bare Exceptions
        raise SystemFileError(f"{source}: not a UFF file pyuff can read ({error})") from None
    blocks, lost = _blocks(data)
    if not blocks and not lost:
        raise SystemFileError(f"{source}: holds no UFF dataset (each starts and ends with a "
                              "line '    -1'); is it a UFF file?")
    if count != len(blocks):
        lost.append((min(count, len(blocks)), f"pyuff finds {count} datasets where the file's "
                     f"'    -1' lines delimit {len(blocks)}"))
    records = []
    for index in range(min(count, len(blocks))):
        try:
            record = reader.read_sets(index)
        except Exception as error:                  # pyuff raises bare Exceptions
            lost.append((index, f"dataset {index} ({blocks[index]}) cannot be read by "
                         f"pyuff ({error})"))
            continue
        if not isinstance(record, dict):
            lost.append((index, f"dataset {index} ({blocks[index]}) is not a dataset"))
            continue
        records.append((index, record))
    if lost:
        lost.sort(key=lambda item: item[0])
        if not partial:
            raise SystemFileError(f"{source}: {lost[0][1]}; {len(lost)} problem(s), nothing "
                                  "read (read_uff(..., partial=True) reads the rest, warned)")
        warnings.warn(f"{source}: read in part, {len(lost)} problem(s): "
                      + "; ".join(reason for _, reason in lost), PartialFileWarning,
                      stacklevel=3)
    if not records:
        raise SystemFileError(f"{source}: no dataset could be read")
    return records


def _header_and_units(source: str, records) -> tuple:
    """Dataset 151's header, the units of the file's first 164 (SI without one), and the
    units in force at each record: a 164 applies to what follows it."""
    header = {}
    current = {"length": 1.0, "force": 1.0, "temperature": 1.0, "temperature_offset": 0.0,
               "description": "SI", "given": False}
    first, scopes = None, []
    for index, record in records:
        kind = record.get("type")
        if kind == 151:
            header = {k: record.get(k, "") for k in ("model_name", "description", "program")}
        elif kind == 164:
            where = f"{source}: dataset {index} (164)"
            try:
                current = {"length": float(_field(where, record, "length")),
                           "force": float(_field(where, record, "force")),
                           "temperature": float(record.get("temp", 1.0) or 1.0),
                           "temperature_offset": float(record.get("temp_offset", 0.0) or 0.0),
                           "description": str(record.get("units_description", "")).strip() or
                           f"code {record.get('units_code')}", "given": True}
            except (TypeError, ValueError):
                raise SystemFileError(f"{where}: unit factors must be numbers") from None
            factors = [current[k] for k in ("length", "force", "temperature")]
            if not all(np.isfinite(v) and 1e-30 < v < 1e30 for v in factors) or \
                    not np.isfinite(current["temperature_offset"]):
                raise SystemFileError(f"{where}: unit factors must be finite and > 0 (length "
                                      f"{current['length']}, force {current['force']}, "
                                      f"temperature {current['temperature']}, offset "
                                      f"{current['temperature_offset']})")
            if first is None:
                first = current
        scopes.append(current)
    units = dict(first or current)
    later = sum(1 for _, r in records if r.get("type") == 164) - 1
    if later > 0:
        units["description"] += f" (and {later} later 164, each for the datasets after it)"
    return header, units, scopes


def _nodes(source: str, records, scopes) -> dict:
    """Node -> (x, y, z) in m from the datasets 15 and 2411, each under its 164."""
    nodes, where_from = {}, {}
    for (index, record), units in zip(records, scopes):
        if record.get("type") in (15, 2411):
            where = f"{source}: dataset {index} ({record['type']})"
            numbers = np.atleast_1d(_field(where, record, "node_nums"))
            xyz = [np.atleast_1d(np.asarray(_field(where, record, k), dtype=float))
                   for k in ("x", "y", "z")]
            for k, n in enumerate(numbers):
                point = tuple(float(c[k]) / units["length"] for c in xyz)
                if not all(np.isfinite(point)):
                    raise SystemFileError(f"{where}: node {int(n)} has coordinates {point}; "
                                          "they must be finite")
                if int(n) in nodes:
                    raise SystemFileError(f"{where}: node {int(n)} is given twice (also in "
                                          f"dataset {where_from[int(n)]}, at "
                                          f"{nodes[int(n)]} m, here {point} m)")
                nodes[int(n)], where_from[int(n)] = point, index
    return nodes


def write_uff(path, *, modes=None, frf=None, nodes=None, time=None, spectra=None,
              spectra_unit: str = "m", name: str = "pt_active_mount") -> pathlib.Path:
    """Write model results (or test data) as a UFF file, SI units, with pyuff.

    Parameters
    ----------
    path : str or os.PathLike
        The file, written whole or not at all.
    modes : MeasuredModes, optional
        Modes at translational DOFs (e.g. the model's, `model_shapes`): datasets 55
        (complex modes with their eigenvalues, x, y and z at each node; a DOF not given is
        written 0) and the nodes they use (2411).
    frf : control.FrequencyResponseData, optional
        Receptances with inputs and outputs named ``"<node>:<direction>"`` (`dof_name`):
        datasets 58 (displacement over force).
    nodes : dict, optional
        Node -> ``(x, y, z)``, m, written as 2411 (with those of ``modes``).
    time : ChannelData, optional
        Time histories with channels named ``"<node>:<direction>"``: datasets 58 of function
        type 1 (displacement in m, or the unit of the channel).
    spectra : control.FrequencyResponseData, optional
        Operational responses (one input, outputs named ``"<node>:<direction>"``): datasets
        58 of function type 12 (spectrum), complex, in ``spectra_unit``.
    spectra_unit : str
        The SI unit of ``spectra`` (``"m"``, ``"m/s"``, ``"m/s^2"``, ``"N"``, ``"Pa"``...).
    name : str
        The model name in the header (151).

    Returns
    -------
    pathlib.Path
        The path written.

    See Also
    --------
    read_uff : the inverse

    Examples
    --------
    >>> import numpy as np, control, tempfile, os, pt_active_mount as pam
    >>> from pt_active_mount import rig
    >>> f = np.linspace(1.0, 10.0, 10)
    >>> frd = control.frd(np.ones((1, 1, 10)) * 1e-6, 2 * np.pi * f, inputs=["1:+Z"],
    ...                   outputs=["2:+Z"])
    >>> path = rig.write_uff(os.path.join(tempfile.mkdtemp(), "frf.uff"), frf=frd)
    >>> rig.read_uff(path).frf().frdata.real.max()
    np.float64(1e-06)
    """
    pyuff = _pyuff()
    if not isinstance(name, str):
        raise ModelTypeError(f"name = {name!r:.60}: must be str")
    # dataset 151's model name is one line of 80 characters: a line break ends the dataset
    name = " ".join(name.split())[:80] or "pt_active_mount"
    sets = [pyuff.prepare_151(model_name=name, description="written by pt_active_mount",
                              db_app="pt_active_mount", program="pt_active_mount"),
            pyuff.prepare_164(units_code=1, units_description="SI", temp_mode=1, length=1.0,
                              force=1.0, temp=1.0, temp_offset=273.15)]
    points = _points(nodes)
    if modes is not None:
        if not isinstance(modes, MeasuredModes):
            raise ModelTypeError(f"modes = {modes!r:.80}: must be MeasuredModes")
        points.update(modes.coordinates)
    if points:
        numbers = sorted(points)
        sets.append(pyuff.prepare_2411(node_nums=np.array(numbers, dtype=int),
                                       def_cs=np.ones(len(numbers), dtype=int),
                                       disp_cs=np.ones(len(numbers), dtype=int),
                                       color=np.ones(len(numbers), dtype=int),
                                       x=np.array([points[n][0] for n in numbers]),
                                       y=np.array([points[n][1] for n in numbers]),
                                       z=np.array([points[n][2] for n in numbers])))
    if modes is not None:
        numbers = list(dict.fromkeys(n for n, _ in modes.dofs))
        rotations = [d for d in modes.dofs if abs(d[1]) > 3]
        if rotations:
            raise ModelError(f"modes: DOFs {rotations[:4]} are rotations; UFF 55 complex modes "
                             "are written with the three translations per node (what pyuff "
                             "reads back), so give translational DOFs")
        for k, (f, zeta) in enumerate(zip(modes.frequencies_hz, modes.damping_ratios)):
            components = {c: np.zeros(len(numbers), dtype=complex) for c in range(1, 4)}
            for row, (node, direction) in enumerate(modes.dofs):
                components[abs(direction)][numbers.index(node)] += \
                    np.sign(direction) * modes.shapes[row, k]
            w = 2 * np.pi * f
            eig = complex(-zeta * w, w * np.sqrt(max(1 - zeta ** 2, 0.0)))
            sets.append(pyuff.prepare_55(
                model_type=1, id1=f"mode {k + 1}", analysis_type=3, data_ch=2,
                spec_data_type=8, data_type=5, n_data_per_node=3,
                node_nums=np.array(numbers, dtype=int), load_case=1, mode_n=k + 1,
                eig=eig, modal_a=1.0 + 0j, modal_b=0.0 + 0j,
                **{f"r{c}": components[c] for c in range(1, 4)}))
    if frf is not None:
        sets += _frf_sets(pyuff, frf)
    if spectra is not None:
        sets += _spectrum_sets(pyuff, spectra, spectra_unit)
    if time is not None:
        if not isinstance(time, ChannelData):
            raise ModelTypeError(f"time = {time!r:.80}: must be ChannelData")
        for channel, values in time.channels.items():
            node, direction = _parse_dof("time", channel)
            unit = time.units.get(channel, "m")
            if unit not in _TYPE_OF_UNIT:
                raise ModelError(f"time: channel {channel!r} is in {unit!r}, which dataset 58 "
                                 f"has no data type for; the units written are "
                                 f"{sorted(u for u in _TYPE_OF_UNIT if u)} and '' (strain)")
            sets.append(pyuff.prepare_58(
                binary=0, func_type=1, id1=channel, rsp_node=node, rsp_dir=direction,
                ref_node=0, ref_dir=0, abscissa_spacing=1, abscissa_spec_data_type=17,
                ordinate_spec_data_type=_TYPE_OF_UNIT[unit], orddenom_spec_data_type=0,
                ordinate_axis_units_lab=unit, data=np.asarray(values, dtype=float),
                x=np.asarray(time.t)))
    target = output_path(path, "path")
    try:
        with tempfile.TemporaryDirectory(dir=target.parent) as scratch:
            scratch_file = os.path.join(scratch, "written.uff")
            pyuff.UFF(scratch_file).write_sets(sets, mode="overwrite")
            data = pathlib.Path(scratch_file).read_bytes()
            if spectra is not None:
                data = _spectrum_types(data)
    except OSError as error:
        raise OutputError(f"path = {str(target)!r}: cannot be written "
                          f"({error.strerror or error})") from None
    return write_atomic(target, data, "path")


def _points(nodes) -> dict:
    """``nodes`` checked: whole node numbers to three finite coordinates, m."""
    if nodes is None:
        return {}
    if not isinstance(nodes, dict):
        raise ModelTypeError(f"nodes = {nodes!r:.80}: must be a dict node -> (x, y, z)")
    points = {}
    for node, xyz in nodes.items():
        if not _whole(node) or node < 1:
            raise ModelError(f"nodes: node {node!r}: must be a whole number >= 1")
        try:
            point = tuple(float(c) for c in xyz)
        except (TypeError, ValueError):
            point = ()
        if len(point) != 3 or not all(np.isfinite(point)):
            raise ModelError(f"nodes: node {node} at {xyz!r:.60}: must be three finite "
                             "coordinates (m)")
        points[int(node)] = point
    return points


def _parse_dof(where, label) -> tuple:
    node, _, direction = str(label).partition(":")
    if direction == _CHANNEL_DIRECTIONS[0] and node.isdigit():
        return int(node), 0                         # a scalar channel: "101:S"
    try:
        return _dof_label(label)
    except ModelError as error:
        raise ModelError(f"{where}: {error}") from None


#: The first word of a spectrum's record 1 as written (what `_spectrum_types` looks for).
_SPECTRUM_ID = "spectrum"


def _spectrum_types(data: bytes) -> bytes:
    """Each written spectrum's function type (record 6, columns 1-5) set from 0 to 12."""
    lines = data.split(b"\n")
    for k, line in enumerate(lines[:-6]):
        if lines[k - 1].strip() == b"58" and line.startswith(_SPECTRUM_ID.encode() + b" "):
            record = lines[k + 5]
            if record[:5].strip() != b"0":
                raise OutputError(f"a spectrum's record 6 reads {record[:20]!r}: not the "
                                  "function type 0 written; nothing was written")
            lines[k + 5] = b"%5d" % 12 + record[5:]
    return b"\n".join(lines)


def _spectrum_sets(pyuff, spectra, unit) -> list:
    if not isinstance(spectra, control.FrequencyResponseData) or spectra.ninputs != 1:
        raise ModelTypeError(f"spectra = {spectra!r:.80}: must be a "
                             "control.FrequencyResponseData with one input (the operation)")
    if unit not in _TYPE_OF_UNIT:
        raise ModelError(f"spectra_unit = {unit!r}: dataset 58 has no data type for it; the "
                         f"units written are {sorted(u for u in _TYPE_OF_UNIT if u)}")
    f = np.asarray(spectra.omega) / (2 * np.pi)
    data = np.asarray(spectra.frdata)[:, 0]
    if not np.all(np.isfinite(data)):
        a, k = (int(i[0]) for i in np.nonzero(~np.isfinite(data)))
        raise ModelError(f"spectra: {spectra.output_labels[a]} is {data[a, k]} at {f[k]:.6g} "
                         "Hz; UFF 58 holds finite numbers")
    sets = []
    for a, out in enumerate(spectra.output_labels):
        node, direction = _parse_dof("spectra output", out)
        # pyuff writes function types 0-4, 6 and 9 only: written as 0 ("general") and
        # turned into 12 ("spectrum") in the file by `_spectrum_types` (pyuff reads it back)
        sets.append(pyuff.prepare_58(
            binary=0, func_type=0, id1=f"{_SPECTRUM_ID} {out}", rsp_node=node,
            rsp_dir=direction,
            ref_node=0, ref_dir=0,
            abscissa_spacing=0 if f.size < 2 or np.ptp(np.diff(f)) > 1e-9 * f[-1] else 1,
            abscissa_spec_data_type=18, ordinate_spec_data_type=_TYPE_OF_UNIT[unit],
            orddenom_spec_data_type=0, ordinate_axis_units_lab=unit,
            data=data[a].astype(complex), x=f))
    return sets


def _frf_sets(pyuff, frf) -> list:
    if not isinstance(frf, control.FrequencyResponseData):
        raise ModelTypeError(f"frf = {frf!r:.80}: must be a control.FrequencyResponseData")
    f = np.asarray(frf.omega) / (2 * np.pi)
    data = np.asarray(frf.frdata)
    bad = ~np.isfinite(data)
    if bad.any():
        a, b, k = (int(i[0]) for i in np.nonzero(bad))
        raise ModelError(f"frf: {frf.output_labels[a]} over {frf.input_labels[b]} is "
                         f"{data[a, b, k]} at {f[k]:.6g} Hz; UFF 58 holds finite numbers (a "
                         "NaN was once written as 0.0)")
    sets = []
    for a, out in enumerate(frf.output_labels):
        response = _parse_dof("frf output", out)
        for b, inp in enumerate(frf.input_labels):
            reference = _parse_dof("frf input", inp)
            sets.append(pyuff.prepare_58(
                binary=0, func_type=4, id1=f"{out}/{inp}", rsp_node=response[0],
                rsp_dir=response[1], ref_node=reference[0], ref_dir=reference[1],
                abscissa_spacing=0 if f.size < 2 or np.ptp(np.diff(f)) > 1e-9 * f[-1] else 1,
                abscissa_spec_data_type=18, ordinate_spec_data_type=8,
                ordinate_len_unit_exp=1, orddenom_spec_data_type=13,
                orddenom_force_unit_exp=1, data=data[a, b].astype(complex), x=f))
    return sets
