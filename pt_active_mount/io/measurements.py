"""Reading dynamic-stiffness measurements (CSV, as test rigs write them) and the sample data.

What is read (see ``docs/fitting.md``):

- one header row whose column names carry their units in square brackets or
  parentheses (``Freq [Hz]``, ``Kdyn (N/mm)``), then one row per frequency;
- the delimiter is sniffed (``,`` ``;`` tab or spaces), and with ``;``, tab or
  spaces a decimal comma (``280,5``) is read as a decimal point;
- lines starting with ``#``, ``!``, ``%`` or ``//`` are comments;
- the columns are found by name, with the usual synonyms (``COLUMN_NAMES``):
  a frequency and one pair of (k, c), (|K|, loss angle), (|K|, tan delta) or
  (K', K''), in any units of the right dimension, in any order;
- several amplitude or preload blocks in one file: an ``amplitude`` or
  ``preload`` column, or block-header comment lines ``# amplitude = 0.5 mm``
  (``# preload: 800 N``) before each block's rows;
- ``columns=`` maps a role to a column name (or 0-based index) for anything else.

A bad cell is named by its line in the file and its column.
"""

from __future__ import annotations

import csv
import importlib.resources
import os
import re

import numpy as np

from ..elements.analytic import Rubber
from ..elements.hydraulic import Hydraulic
from ..elements.tables import AmplitudeDependentStiffness, MeasuredStiffness
from ..errors import ModelError, ModelTypeError, SystemFileError
from .files import read_text
from ..units import unit_factor

__all__ = ["read_measurement", "parse_measurement", "read_amplitude_tables",
           "parse_amplitude_tables", "sample_data", "SAMPLE_NAMES", "COLUMN_NAMES"]

#: Shipped sample measurements (synthetic, see `sample_data`).
SAMPLE_NAMES = ("rubber", "hydraulic", "template", "rig-semicolon", "rig-polar", "rig-amplitudes")

#: The names each column role is recognised by (compared without case, spaces, ``_``, ``-``
#: and ``.``).  A bare ``K`` is the storage stiffness next to ``c`` and the magnitude next to
#: a loss angle or tan delta.
COLUMN_NAMES = {
    "frequency": ("frequency", "freq", "f", "frequenz", "frequencyhz", "fréquence",
                  "frequence"),
    "k": ("k", "stiffness", "kstorage", "steifigkeit", "raideur", "rigidité", "rigidite"),
    "c": ("c", "damping", "viscousdamping", "cvisc", "dämpfung", "daempfung", "amortissement"),
    "magnitude": ("|k|", "|k*|", "kdyn", "|kdyn|", "kd", "dynamicstiffness", "k*", "absk",
                  "dynstiffness", "dynamischesteifigkeit", "dynsteifigkeit", "raideurdynamique",
                  "rigiditédynamique", "rigiditedynamique"),
    "loss angle": ("lossangle", "phase", "delta", "\u03b4", "phi", "phaseangle",
                   "verlustwinkel", "phasenwinkel", "phasenverschiebung", "angledeperte",
                   "déphasage", "dephasage"),
    "tan delta": ("tandelta", "tan\u03b4", "tan(delta)", "tan(\u03b4)", "lossfactor", "eta",
                  "verlustfaktor", "facteurdeperte"),
    "storage": ("k'", "storagestiffness", "kreal", "re(k)", "rek", "speichersteifigkeit",
                "raideurdestockage"),
    "loss": ("k''", "k\"", "lossstiffness", "kimag", "im(k)", "imk", "verluststeifigkeit",
             "raideurdeperte"),
    "amplitude": ("amplitude", "amp", "displacementamplitude", "x0", "excitationamplitude",
                  "wegamplitude"),
    "preload": ("preload", "staticload", "preloadforce", "f0", "vorlast", "précharge",
                "precharge"),
}
_UNITS = {"frequency": "Hz", "k": "N/m", "c": "N*s/m", "magnitude": "N/m", "loss angle": "deg",
          "tan delta": "", "storage": "N/m", "loss": "N/m", "amplitude": "m", "preload": "N"}
_PAIRS = (("k", "c"), ("magnitude", "loss angle"), ("magnitude", "tan delta"),
          ("storage", "loss"))
_COMMENT = ("#", "!", "%", "//")
_HEADER = re.compile(r"^\s*(?P<name>.*?)\s*(?:\[(?P<unit>[^\]]*)\]|\((?P<paren>[^()]*)\))?"
                     r"\s*$")
_NUMBER = re.compile(r"^\s*[+-]?(?:\d+(?:[.,]\d*)?|[.,]\d+)(?:[eE][+-]?\d+)?")
_BLOCK = re.compile(r"^\s*(?:#|!|%|//)?\s*\[?\s*(?P<role>amplitude|preload)\s*[=:]\s*"
                    r"(?P<value>[^\]]+?)\s*\]?\s*$", re.IGNORECASE)


def _key(name: str) -> str:
    return re.sub(r"[\s_\-.]", "", name).lower()


_ROLE_OF = {_key(name): role for role, names in COLUMN_NAMES.items() for name in names}


def _delimiter(header: str) -> str | None:
    for delimiter in (";", "\t", ","):
        if delimiter in header:
            return delimiter
    return None  # runs of spaces


def _split(line: str, delimiter: str | None) -> list:
    if delimiter is None:
        return line.split()
    return next(csv.reader([line], delimiter=delimiter))


def _roles(source, header, columns):
    """Column index of each role found in the header (or given by ``columns``)."""
    names = [(_HEADER.match(cell)["name"] or "").strip() for cell in header]
    found = {}
    if columns is not None:
        if not isinstance(columns, dict):
            raise ModelTypeError(f"columns = {columns!r}: must be a dict role -> column name "
                                 "or index")
        for role, column in columns.items():
            if role not in COLUMN_NAMES:
                raise ModelError(f"columns: role {role!r} is unknown; the roles are "
                                 f"{list(COLUMN_NAMES)}")
            if isinstance(column, int) and not isinstance(column, bool):
                if not 0 <= column < len(header):
                    raise SystemFileError(f"{source}: columns[{role!r}] = {column}: the header "
                                          f"has {len(header)} columns")
                found[role] = column
            elif column in names:
                found[role] = names.index(column)
            else:
                raise SystemFileError(f"{source}: columns[{role!r}] = {column!r}: no such "
                                      f"column; the header has {names}")
    for i, name in enumerate(names):
        role = _ROLE_OF.get(_key(name))
        if role is not None and i not in found.values() and role not in found:
            found[role] = i
    if "k" in found and "c" not in found and ("loss angle" in found or "tan delta" in found) \
            and "magnitude" not in found:
        found["magnitude"] = found.pop("k")
    if "frequency" not in found:
        raise SystemFileError(f"{source}: no frequency column in {names}; name it e.g. "
                              "'frequency [Hz]' or 'Freq (Hz)', or pass columns= (--columns)")
    pair = next((p for p in _PAIRS if p[0] in found and p[1] in found), None)
    if pair is None:
        raise SystemFileError(f"{source}: columns {names}: expected one pair of "
                              f"{[list(p) for p in _PAIRS]} (see COLUMN_NAMES) or columns= "
                              "(--columns role=name on the command line)")
    used = ["frequency", *pair] + [r for r in ("amplitude", "preload") if r in found]
    return names, {role: found[role] for role in used}, pair


def _number_block(source, rows, lines, names, roles, decimal_comma):
    """The table of numbers of the used columns, one conversion; a bad cell is named."""
    indices = list(roles.values())
    cells = np.array(rows, dtype=str)[:, indices] if rows else np.zeros((0, len(indices)), str)
    if decimal_comma:
        cells = np.char.replace(cells, ",", ".")
    try:
        values = cells.astype(float)
    except ValueError:
        values = None
    if values is None or not np.all(np.isfinite(values)):
        for line, row in zip(lines, cells):
            for cell, i in zip(row, indices):
                try:
                    number = float(cell)
                except ValueError:
                    raise SystemFileError(f"{source}: line {line}, column {names[i]!r}: "
                                          f"{cell.strip()!r} is not a number") from None
                if not np.isfinite(number):
                    raise SystemFileError(f"{source}: line {line}, column {names[i]!r}: "
                                          f"{cell.strip()!r} is not finite")
    return values


#: The first characters of a data row (a number); any other line is looked at one by one.
_DATA_START = frozenset("0123456789+-.,")


def _is_header(raw: str, columns) -> bool:
    """Whether a line names a frequency column (or the columns given): the header row.

    Lines before it (a title, the rig's name, a date) are a preamble and skipped.
    """
    cells = [(_HEADER.match(c.strip())["name"] or "").strip()
             for c in _split(raw, _delimiter(raw))]
    if columns and isinstance(columns, dict) and "frequency" in columns:
        wanted = columns["frequency"]
        return isinstance(wanted, int) or wanted in cells
    return any(_ROLE_OF.get(_key(c)) == "frequency" for c in cells)


def _read(text, source, columns, skip_rows=0):
    """Rows of (f_hz, K complex, amplitude, preload) in SI, with their line numbers.

    Data rows (lines that start with a number) are split in one pass; only the
    other lines (header, comments, block headers) are looked at one by one.
    The first ``skip_rows`` lines are passed over, and so is every line before
    the header row (`_is_header`).
    """
    if not isinstance(text, str):
        raise ModelTypeError(f"text = {text!r}: must be the text of a CSV file")
    if isinstance(skip_rows, bool) or not isinstance(skip_rows, (int, np.integer)) or \
            skip_rows < 0:
        raise ModelError(f"skip_rows = {skip_rows!r}: must be a whole number >= 0")
    header, header_line, delimiter = None, 0, None
    data, lines, events = [], [], []  # events: (data rows before it, role, value)
    preamble = []
    for number, raw in enumerate(text.splitlines(), 1):
        if number <= skip_rows:
            continue
        first = raw.lstrip()[:1]
        if header is not None and first and first in _DATA_START:
            data.append(raw)
            lines.append(number)
            continue
        stripped = raw.strip()
        match = _BLOCK.match(stripped)
        if match and (header is None or stripped.startswith(_COMMENT) or stripped[0] == "["):
            role = match["role"].lower()
            value = match["value"].strip()
            number_text = _NUMBER.match(value)
            if number_text is None or not value[number_text.end():].strip():
                raise SystemFileError(f"{source}: line {number}: {role} = {value!r}: must be a "
                                      "number with a unit, e.g. '0.5 mm' or '800 N'")
            events.append((len(data), role, float(number_text[0].replace(",", ".")) *
                           unit_factor(f"{source}: line {number}: {role}",
                                       value[number_text.end():].strip(), _UNITS[role])))
            continue
        if not stripped.strip(",;\t ") or stripped.startswith(_COMMENT):
            continue
        if header is None:
            if not _is_header(raw, columns):
                preamble.append(number)
                continue
            delimiter = _delimiter(raw)
            header, header_line = [c.strip() for c in _split(raw, delimiter)], number
            continue
        if [c.strip() for c in _split(raw, delimiter)] == header:  # repeated before a block
            continue
        data.append(raw)  # a row that does not start with a number: its bad cell is named below
        lines.append(number)
    if header is None:
        all_lines = text.splitlines()
        for number in preamble:  # a line of known column names, but none a frequency
            cells = [(_HEADER.match(c.strip())["name"] or "").strip()
                     for c in _split(all_lines[number - 1], _delimiter(all_lines[number - 1]))]
            if any(_key(c) in _ROLE_OF for c in cells):
                raise SystemFileError(f"{source}: no frequency column in {cells} (line "
                                      f"{number}); name it e.g. 'frequency [Hz]' or 'Freq "
                                      "(Hz)', or pass columns= (--columns)")
        raise SystemFileError(f"{source}: no header row; expected e.g. "
                              "'frequency [Hz], k [N/mm], c [N*s/m]', or name the columns "
                              "(columns= in Python, --columns on the command line)")
    rows = [line.split() for line in data] if delimiter is None else \
        list(csv.reader(data, delimiter=delimiter))
    lengths = np.fromiter(map(len, rows), dtype=int, count=len(rows))
    if np.any(lengths != len(header)):
        k = int(np.flatnonzero(lengths != len(header))[0])
        raise SystemFileError(f"{source}: line {lines[k]}: has {lengths[k]} values, "
                              f"expected {len(header)} (as the header on line {header_line})")
    names, roles, pair = _roles(source, header, columns)
    for role, index in roles.items():
        match = _HEADER.match(header[index])
        unit = (match["unit"] if match["unit"] is not None else match["paren"]) or ""
        if not unit.strip() and _UNITS[role] not in ("", "deg"):
            raise SystemFileError(f"{source}: column {names[index]!r} has no unit; give it in "
                                  f"brackets or parentheses, e.g. '{names[index]} "
                                  f"[{_UNITS[role]}]'")
        roles[role] = (index, unit.strip())
    decimal_comma = delimiter != "," and any("," in row[i] for row in rows
                                             for i, _ in roles.values())
    values = _number_block(source, rows, lines, names, {r: i for r, (i, _) in roles.items()},
                           decimal_comma)
    scaled = {}
    for k, (role, (index, unit)) in enumerate(roles.items()):
        if role == "tan delta" and unit not in ("", "-", "1", "%"):
            # pint would take "deg" as the number pi/180: a loss factor has no unit
            raise SystemFileError(f"{source}: column {names[index]!r}: a loss factor tan delta "
                                  f"has no unit (give '-'), not {unit!r}; a loss angle goes in "
                                  "a 'loss angle [deg]' column")
        if unit == "%" and role != "tan delta":
            raise SystemFileError(f"{source}: column {names[index]!r}: '%' is the unit of a "
                                  f"ratio (a loss factor); give {role} in {_UNITS[role]!r}")
        factor = 0.01 if unit == "%" else unit_factor(
            f"{source}: column {names[index]!r}", unit, _UNITS[role]) \
            if unit and unit not in ("-", "1") else 1.0
        scaled[role] = values[:, k] * factor
    f = scaled["frequency"]
    first, second = scaled[pair[0]], scaled[pair[1]]
    if pair[0] == "magnitude" and np.any(first < 0):
        row = int(np.flatnonzero(first < 0)[0])
        raise SystemFileError(f"{source}: line {lines[row]}, column {names[roles[pair[0]][0]]!r}: "
                              f"|K| = {first[row]:g} N/m must be >= 0")
    if pair[1] == "loss angle" and np.any((second <= -180.0) | (second > 180.0)):
        row = int(np.flatnonzero((second <= -180.0) | (second > 180.0))[0])
        raise SystemFileError(f"{source}: line {lines[row]}, column {names[roles[pair[1]][0]]!r}: "
                              f"loss angle {second[row]:g} deg must be in (-180, 180] (as the "
                              "element's loss_angle_deg)")
    omega = 2 * np.pi * f
    if pair == ("k", "c"):
        K = first + 1j * omega * second
    elif pair == ("storage", "loss"):
        K = first + 1j * second
    else:
        angle = np.radians(second) if pair[1] == "loss angle" else np.arctan(second)
        K = first * np.exp(1j * angle)
    from_headers = {}
    for role in ("amplitude", "preload"):
        changes = [(row, value) for row, r, value in events if r == role]
        if changes:  # each block header holds until the next one
            column = np.full(len(f), np.nan)
            for (row, value), end in zip(changes, [c[0] for c in changes[1:]] + [len(f)]):
                column[row:end] = value
            from_headers[role] = column
    amplitude = scaled.get("amplitude", from_headers.get("amplitude"))
    preload = scaled.get("preload", from_headers.get("preload"))
    for name, column in (("amplitude", amplitude), ("preload", preload)):
        if column is not None and np.any(np.isnan(column)):
            row = int(np.flatnonzero(np.isnan(column))[0])
            raise SystemFileError(f"{source}: line {lines[row]}: no {name} for this row (the "
                                  f"other blocks have one)")
    return f, K, amplitude, preload, np.array(lines), pair


def _table(source, f, K, lines, pair, extrapolate, static_stiffness, allow_active):
    """One block's `MeasuredStiffness` (k and c), with the frequency checks."""
    if len(f) < 2:
        raise SystemFileError(f"{source}: needs at least two data rows")
    steps = np.diff(f)
    if np.any(steps == 0):
        raise SystemFileError(f"{source}: duplicate frequency {f[1:][steps == 0][0]:g} Hz "
                              f"(line {lines[1:][steps == 0][0]})")
    if np.any(steps < 0):
        raise SystemFileError(f"{source}: frequencies must increase (line "
                              f"{lines[1:][steps < 0][0]} goes down after "
                              f"{f[:-1][steps < 0][0]:g} Hz)")
    if f[0] < 0:
        raise SystemFileError(f"{source}: frequency {f[0]:g} Hz is negative (line {lines[0]})")
    if f[0] == 0 and K[0].imag != 0:
        name = "K''" if pair == ("storage", "loss") else "the loss part"
        raise SystemFileError(f"{source}: {name} = {K[0].imag:g} N/m at 0 Hz (line "
                              f"{lines[0]}); the loss stiffness of a static test is 0")
    omega = 2 * np.pi * f
    c = np.divide(K.imag, omega, out=np.zeros_like(f), where=omega > 0)
    try:
        return MeasuredStiffness(tuple(f.tolist()), k=tuple(K.real.tolist()), c=tuple(c.tolist()),
                                 extrapolate=extrapolate, static_stiffness=static_stiffness,
                                 allow_active=allow_active)
    except (ModelError, ModelTypeError) as error:
        raise SystemFileError(f"{source}: {error}") from None


def _blocks(f, amplitude, preload):
    """Row indices of each (amplitude, preload) block, in the order they appear."""
    if amplitude is None and preload is None:
        return {(None, None): np.arange(len(f))}
    keys = np.column_stack([c if c is not None else np.zeros(len(f))
                            for c in (amplitude, preload)])
    unique, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    inverse = np.asarray(inverse).ravel()
    return {(None if amplitude is None else float(unique[k, 0]),
             None if preload is None else float(unique[k, 1])): np.flatnonzero(inverse == k)
            for k in np.argsort(first)}


def parse_measurement(text: str, source: str = "<string>", extrapolate: bool = False,
                      static_stiffness=None, columns=None, amplitude=None, preload=None,
                      allow_active: bool = False, skip_rows: int = 0) -> MeasuredStiffness:
    """Read a measurement from CSV text into a `MeasuredStiffness` table (SI inside).

    Parameters
    ----------
    text : str
        CSV text (see the module docstring): a header such as
        ``frequency [Hz], k [N/mm], c [N*s/m]`` or ``Freq [Hz];Kdyn [N/mm];Loss angle [deg]``,
        then one row per frequency.
    source : str
        Where it came from, for messages.
    extrapolate : bool
        Allow evaluations outside the measured band.
    static_stiffness : float, optional
        K(0), N/m, when known (the table's first point is not K(0)).
    columns : dict, optional
        ``{role: column name or 0-based index}`` for headers the synonyms do not
        cover; roles are the keys of ``COLUMN_NAMES``.
    amplitude, preload : float, optional
        The block to read from a file with several amplitude (preload) blocks;
        `parse_amplitude_tables` reads them all.
    allow_active : bool
        Keep negative damping without a `NonPassiveWarning`.
    skip_rows : int
        Lines to pass over at the top; lines before the header row (the first
        that names a frequency column) are passed over anyway.

    Returns
    -------
    MeasuredStiffness
        The table of ``K(j w)``, SI.

    See Also
    --------
    read_measurement : the same from a file
    parse_amplitude_tables : several amplitudes in one file

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> table = pam.parse_measurement("Freq [Hz];Kdyn [N/mm];Loss angle [deg]\\n"
    ...                               "1;280,5;3,5\\n10;285;4\\n")
    >>> round(table.laplace_stiffness(2j * 3.141592653589793).real)
    279977
    """
    f, K, amplitudes, preloads, lines, pair = _read(text, source, columns, skip_rows)
    blocks = _blocks(f, amplitudes, preloads)
    if len(blocks) > 1 or amplitude is not None or preload is not None:
        wanted = (amplitude, preload)
        def same(value, wanted):  # block values come through a unit factor: 1e-12 tolerance
            return wanted is None or (value is not None and np.isclose(value, wanted,
                                                                       rtol=1e-12, atol=0.0))
        chosen = [rows for key, rows in blocks.items()
                  if same(key[0], amplitude) and same(key[1], preload)]
        if len(chosen) != 1:
            raise SystemFileError(f"{source}: {len(blocks)} blocks at (amplitude m, preload N) "
                                  f"{list(blocks)}; choose one with amplitude= / preload= "
                                  f"(asked {wanted}) or read them all with "
                                  "parse_amplitude_tables")
        rows = chosen[0]
    else:
        rows = list(range(len(f)))
    return _table(source, f[rows], K[rows], lines[rows], pair, extrapolate, static_stiffness,
                  allow_active)


def parse_amplitude_tables(text: str, source: str = "<string>", extrapolate: bool = False,
                           columns=None, amplitude=None, preload=None,
                           allow_active: bool = False, skip_rows: int = 0
                           ) -> AmplitudeDependentStiffness:
    """Read every amplitude (and preload) block of a file into an `AmplitudeDependentStiffness`.

    Parameters
    ----------
    text, source, columns, allow_active, skip_rows
        As for `parse_measurement`.
    extrapolate : bool
        Allow evaluations outside the measured band and the measured amplitudes.
    amplitude, preload : float, optional
        The operating point the element starts at.

    Returns
    -------
    AmplitudeDependentStiffness
        One table per amplitude (and preload).

    See Also
    --------
    read_amplitude_tables : the same from a file
    parse_measurement : a single table

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> element = pam.read_amplitude_tables(pam.sample_data("rig-amplitudes"), amplitude=5e-4)
    >>> element.amplitudes
    (0.0001, 0.0005, 0.001)
    """
    f, K, amplitudes, preloads, lines, pair = _read(text, source, columns, skip_rows)
    if amplitudes is None:
        raise SystemFileError(f"{source}: no amplitude column and no '# amplitude = ...' block "
                              "headers; read a single table with parse_measurement")
    blocks = _blocks(f, amplitudes, preloads)
    tables = [_table(source, f[rows], K[rows], lines[rows], pair, extrapolate, None,
                     allow_active) for rows in blocks.values()]
    keys = list(blocks)
    try:
        return AmplitudeDependentStiffness(
            tuple(tables), tuple(float(a) for a, _ in keys),
            None if preloads is None else tuple(float(p) for _, p in keys),
            amplitude=amplitude, preload=preload, extrapolate=extrapolate)
    except (ModelError, ModelTypeError) as error:
        raise SystemFileError(f"{source}: {error}") from None


def read_amplitude_tables(path, extrapolate: bool = False, columns=None, amplitude=None,
                          preload=None, allow_active: bool = False, skip_rows: int = 0,
                          encoding: str = "auto") -> AmplitudeDependentStiffness:
    """`parse_amplitude_tables` of a file.

    Parameters
    ----------
    path : str or os.PathLike
    extrapolate, columns, amplitude, preload, allow_active, skip_rows
        As for `parse_amplitude_tables`.
    encoding : str
        As for `read_measurement`.

    Returns
    -------
    AmplitudeDependentStiffness
        One table per amplitude (and preload).

    See Also
    --------
    parse_amplitude_tables : the same from text
    fit_amplitude_tables : a fit of each

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> len(pam.read_amplitude_tables(pam.sample_data("rig-amplitudes")).tables)
    3
    """
    return parse_amplitude_tables(read_text(path, "measurement file", encoding),
                                  os.fspath(path), extrapolate, columns, amplitude, preload,
                                  allow_active, skip_rows)


def read_measurement(path, extrapolate: bool = False, static_stiffness=None, columns=None,
                     amplitude=None, preload=None, allow_active: bool = False,
                     skip_rows: int = 0, encoding: str = "auto") -> MeasuredStiffness:
    """Read a measurement CSV file (see the module docstring) into a `MeasuredStiffness`.

    The result is a Method I element as it stands (``frf(...,
    method="direct")``), and the input of `fit_dynamic_stiffness`.

    Parameters
    ----------
    path : str or os.PathLike
        A CSV file (see the module docstring).
    extrapolate, static_stiffness, columns, amplitude, preload, allow_active, skip_rows
        As for `parse_measurement`.
    encoding : str
        ``"auto"`` (default): a byte-order mark's UTF-8 or UTF-16, else UTF-8,
        else cp1252 (Excel's export in Western Europe); or a codec name.

    Returns
    -------
    MeasuredStiffness
        The table of ``K(j w)``, SI.

    See Also
    --------
    parse_measurement : the same from text
    fit_dynamic_stiffness : a rational fit of it
    sample_data : shipped samples

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> table = pam.read_measurement(pam.sample_data("hydraulic"))
    >>> len(table.f_hz)
    40
    """
    return parse_measurement(read_text(path, "measurement file", encoding), os.fspath(path),
                             extrapolate, static_stiffness, columns, amplitude, preload,
                             allow_active, skip_rows)


def sample_data(name: str):
    """Path of a shipped sample measurement.

    All are **synthetic**, generated from the paper's models with 1 % complex
    Gaussian noise (seed 2009) at 40 log-spaced frequencies, 1-50 Hz:

    - ``"rubber"``: rubber ``k = 280 N/mm``, ``c = 300 N s/m`` (Fig. 2);
    - ``"hydraulic"``: a hydraulic inertia-track mount with rubber damping
      (orders 3/2), ``frequency [Hz], k [N/mm], c [N*s/m]``;
    - ``"rig-semicolon"`` and ``"rig-polar"``: the same hydraulic data as a test
      rig writes them, ``Freq [Hz];Kdyn [N/mm];Loss angle [deg]`` with decimal
      commas, and tab-separated ``f (Hz)``, ``|K*| (kN/m)``, ``tan delta (-)``
      with comments; they load to the numbers of ``"hydraulic"``;
    - ``"rig-amplitudes"``: the hydraulic mount at 0.1, 0.5 and 1 mm amplitude
      (rubber rate -10 % and damping +30 % per step), one block per amplitude
      under ``# amplitude = ... mm`` lines;
    - ``"template"``: an empty file with the header.

    Parameters
    ----------
    name : str
        Which sample: one of those listed above.

    Returns
    -------
    importlib.resources.abc.Traversable
        The shipped file, readable with `read_measurement`.

    See Also
    --------
    read_measurement : read it
    fit_dynamic_stiffness : fit it

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> pam.read_measurement(pam.sample_data("rubber")).f_hz[0]
    1.0
    """
    if name not in SAMPLE_NAMES:
        raise SystemFileError(f"sample {name!r}: unknown; the samples are {list(SAMPLE_NAMES)}")
    return importlib.resources.files("pt_active_mount.io") / "data" / f"{name}_mount.csv"


_HYDRAULIC = dict(k_r=150e3, A_r=4.5e-3, C_1=3e-11, C_2=6e-10, I_i=2.5e6, R_i=2e8, c_r=150.0)


def _noisy(element, seed: int = 2009):
    f = np.geomspace(1.0, 50.0, 40)
    rng = np.random.default_rng(seed)
    noise = 1.0 + 0.01 * (rng.normal(size=f.size) + 1j * rng.normal(size=f.size)) / np.sqrt(2)
    return f, element.laplace_stiffness(2j * np.pi * f) * noise


def _kc_lines(f, K) -> list:
    return [f"{fi:.6g}, {Ki.real / 1e3:.8g}, {Ki.imag / (2 * np.pi * fi):.8g}"
            for fi, Ki in zip(f, K)]


def _synthetic_measurement(name: str) -> str:
    """The text of the shipped synthetic sample files (regenerated by the tests)."""
    if name == "template":
        return ("# dynamic stiffness measurement: frequency and one of (k, c), (|K|, loss "
                "angle), (K', K'')\nfrequency [Hz], k [N/mm], c [N*s/m]\n")
    if name == "rig-amplitudes":
        lines = ["# SYNTHETIC data: pt_active_mount Hydraulic at three amplitudes (k_r -10 %, "
                 "c_r +30 % per step), 1 % complex noise, seed 2009",
                 "frequency [Hz], k [N/mm], c [N*s/m]"]
        for step, amplitude in enumerate(("0.1", "0.5", "1")):
            element = Hydraulic(**{**_HYDRAULIC, "k_r": 150e3 * (1 - 0.1 * step),
                                   "c_r": 150.0 * (1 + 0.3 * step)})
            lines.append(f"# amplitude = {amplitude} mm")
            lines += _kc_lines(*_noisy(element, 2009 + step))
        return "\n".join(lines) + "\n"
    element = Rubber(280e3, 300.0) if name == "rubber" else Hydraulic(**_HYDRAULIC)
    f, K = _noisy(element)
    if name in ("rubber", "hydraulic"):
        lines = [f"# SYNTHETIC data: pt_active_mount {element!r} with 1 % complex noise, "
                 "seed 2009", "frequency [Hz], k [N/mm], c [N*s/m]"] + _kc_lines(f, K)
        return "\n".join(lines) + "\n"
    # the "hydraulic" file's own numbers, in a test rig's layout
    table = parse_measurement(_synthetic_measurement("hydraulic"))
    f = np.array(table.f_hz)
    K = table.laplace_stiffness(2j * np.pi * f)
    if name == "rig-semicolon":
        lines = ["// rig export, channel 3 (SYNTHETIC: the 'hydraulic' sample)",
                 "Freq [Hz];Kdyn [N/mm];Loss angle [deg]"]
        lines += [f"{fi!r};{float(abs(Ki)) / 1e3!r};{float(np.degrees(np.angle(Ki)))!r}"
                  .replace(".", ",") for fi, Ki in zip(f.tolist(), K)]
        return "\n".join(lines) + "\n"
    lines = ["% SYNTHETIC: the 'hydraulic' sample as magnitude and loss factor",
             "f (Hz)\t|K*| (kN/m)\ttan delta (-)"]
    lines += [f"{fi!r}\t{float(abs(Ki)) / 1e3!r}\t{float(Ki.imag / Ki.real)!r}"
              for fi, Ki in zip(f.tolist(), K)]
    return "\n".join(lines) + "\n"
