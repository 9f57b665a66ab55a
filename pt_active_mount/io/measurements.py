"""Reading dynamic-stiffness measurements (CSV) and the sample data shipped with the package.

File format (see ``docs/fitting.md``): comma-separated, one header row whose
column names carry their units in square brackets, then one row per
frequency.  The first column is the frequency; the other two are one of

- ``k [N/mm]`` and ``c [N*s/m]`` (stiffness and viscous damping),
- ``|K| [N/mm]`` and ``loss angle [deg]`` (magnitude and loss angle),
- ``K' [N/mm]`` and ``K'' [N/mm]`` (storage and loss stiffness),

in any units of the right dimension.  Lines starting with ``#`` are comments.
"""

from __future__ import annotations

import csv
import importlib.resources
import os
import re

import numpy as np

from ..elements.analytic import Rubber
from ..elements.hydraulic import Hydraulic
from ..elements.tables import MeasuredStiffness
from ..errors import ModelTypeError, SystemFileError
from .units import unit_factor

__all__ = ["read_measurement", "parse_measurement", "sample_data", "SAMPLES"]

#: Shipped sample measurements (synthetic, see `sample_data`).
SAMPLES = ("rubber", "hydraulic", "template")

_HEADER = re.compile(r"^\s*(?P<name>[^\[\]]+?)\s*\[(?P<unit>[^\]]*)\]\s*$")
_FORMS = {("k", "c"): ("N/m", "N*s/m"), ("|K|", "loss angle"): ("N/m", "deg"),
          ("K'", "K''"): ("N/m", "N/m")}
_FREQUENCY = ("frequency", "f")


def parse_measurement(text: str, source: str = "<string>", extrapolate: bool = False,
                      static_stiffness=None) -> MeasuredStiffness:
    """Read a measurement from CSV text into a `MeasuredStiffness` table (SI inside).

    Parameters
    ----------
    text : str
        CSV text: a header ``frequency [Hz], k [N/mm], c [N*s/m]`` (or ``|K|`` and loss
        angle, or ``K'`` and ``K''``), then one row per frequency.
    source : str
        Where it came from, for messages.
    extrapolate : bool
        Allow evaluations outside the measured band.
    static_stiffness : float, optional
        K(0), N/m, when known (the table's first point is not K(0)).

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> table = pam.parse_measurement("frequency [Hz], k [N/mm], c [N*s/m]\\n1, 280, 300\\n"
    ...                               "10, 285, 290\\n")
    >>> table.k, table.c
    ((280000.0, 285000.0), (300.0, 290.0))
    """
    lines = [line for line in text.splitlines()
             if line.strip(", \t") and not line.lstrip().startswith("#")]
    rows = list(csv.reader(lines))
    if not rows:
        raise SystemFileError(f"{source}: no header row; expected e.g. "
                              "'frequency [Hz], k [N/mm], c [N*s/m]'")
    header = []
    for i, cell in enumerate(rows[0]):
        match = _HEADER.match(cell)
        if not match:
            raise SystemFileError(f"{source}: header column {i + 1} = {cell.strip()!r}: must be "
                                  "a name with its unit in brackets, e.g. 'k [N/mm]'")
        header.append((match["name"].strip(), match["unit"].strip()))
    if len(header) != 3:
        raise SystemFileError(f"{source}: header has {len(header)} columns; expected 3: "
                              "frequency and one of (k, c), (|K|, loss angle), (K', K'')")
    names = tuple(n for n, _ in header)
    if names[0].lower() not in _FREQUENCY:
        raise SystemFileError(f"{source}: the first column is {names[0]!r}; it must be "
                              "'frequency [Hz]'")
    form = next((f for f in _FORMS if tuple(n.lower() for n in names[1:]) ==
                 tuple(x.lower() for x in f)), None)
    if form is None:
        raise SystemFileError(f"{source}: columns {list(names[1:])}: expected one of "
                              f"{[list(f) for f in _FORMS]}")
    units = ("Hz",) + _FORMS[form]
    data = rows[1:]
    lengths = np.fromiter((len(row) for row in data), dtype=int, count=len(data))
    if np.any(lengths != 3):
        line = int(np.flatnonzero(lengths != 3)[0])
        raise SystemFileError(f"{source}: data row {line + 2}: has {lengths[line]} values, "
                              "expected 3")
    try:  # one conversion for the whole table; the loop below runs only to name a bad cell
        values = np.array(data, dtype=str).astype(float) if data else np.zeros((0, 3))
    except ValueError:
        values = None
    if values is None or not np.all(np.isfinite(values)):
        for line, row in enumerate(data, start=2):
            for cell, (name, _) in zip(row, header):
                try:
                    number = float(cell)
                except ValueError:
                    raise SystemFileError(f"{source}: data row {line}, column {name!r}: "
                                          f"{cell.strip()!r} is not a number") from None
                if not np.isfinite(number):
                    raise SystemFileError(f"{source}: data row {line}, column {name!r}: "
                                          f"{cell.strip()!r} is not finite")
    factors = [unit_factor(f"{source}: column {name!r}", unit, target) if unit else 1.0
               for (name, unit), target in zip(header, units)]
    columns = (values * np.array(factors)).T
    if len(data) < 2:
        raise SystemFileError(f"{source}: needs at least two data rows")
    f, a, b = columns
    steps = np.diff(f)
    if np.any(steps == 0):
        raise SystemFileError(f"{source}: duplicate frequency {f[1:][steps == 0][0]:g} Hz")
    if np.any(steps < 0):
        raise SystemFileError(f"{source}: frequencies must increase (row after "
                              f"{f[:-1][steps < 0][0]:g} Hz goes down)")
    if f[0] < 0:
        raise SystemFileError(f"{source}: frequency {f[0]:g} Hz is negative")
    try:
        if form == ("k", "c"):
            return MeasuredStiffness(tuple(f), k=tuple(a), c=tuple(b), extrapolate=extrapolate,
                                     static_stiffness=static_stiffness)
        if form == ("|K|", "loss angle"):
            return MeasuredStiffness(tuple(f), magnitude=tuple(a), loss_angle_deg=tuple(b),
                                     extrapolate=extrapolate, static_stiffness=static_stiffness)
        if f[0] == 0 and b[0] != 0:
            raise SystemFileError(f"{source}: K'' = {b[0]:g} N/m at 0 Hz; the loss stiffness "
                                  "of a static test is 0")
        omega = 2 * np.pi * f
        c = np.divide(b, omega, out=np.zeros_like(b), where=omega > 0)
        return MeasuredStiffness(tuple(f), k=tuple(a), c=tuple(c), extrapolate=extrapolate,
                                 static_stiffness=static_stiffness)
    except SystemFileError:
        raise
    except ValueError as error:  # the table's own checks (negative damping, ...)
        raise SystemFileError(f"{source}: {error}") from None


def read_measurement(path, extrapolate: bool = False, static_stiffness=None
                     ) -> MeasuredStiffness:
    """Read a measurement CSV file (see the module docstring) into a `MeasuredStiffness`.

    The result is a Method I element as it stands (``frequency_response(...,
    method="direct")``), and the input of `fit_dynamic_stiffness`.

    Parameters
    ----------
    path : str or os.PathLike
        A CSV file (see the module docstring).
    extrapolate : bool
        Allow evaluations outside the measured band.
    static_stiffness : float, optional
        K(0), N/m, when known (the table's first point is not K(0)).

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> table = pam.read_measurement(pam.sample_data("hydraulic"))
    >>> len(table.f_hz)
    40
    """
    if isinstance(path, bool) or not isinstance(path, (str, os.PathLike)) or path == "":
        raise ModelTypeError(f"path = {path!r}: must be a file path (str or os.PathLike)")
    try:
        with open(path, encoding="utf-8") as handle:
            text = handle.read()
    except IsADirectoryError:
        raise SystemFileError(f"{os.fspath(path)}: is a folder, not a measurement file") \
            from None
    except OSError as error:
        raise SystemFileError(f"{os.fspath(path)}: cannot be read ({error.strerror})") from None
    except UnicodeDecodeError as error:
        raise SystemFileError(f"{os.fspath(path)}: not UTF-8 text ({error})") from None
    return parse_measurement(text, os.fspath(path), extrapolate, static_stiffness)


def sample_data(name: str):
    """Path of a shipped sample measurement: ``"rubber"``, ``"hydraulic"`` or ``"template"``.

    The rubber and hydraulic files are **synthetic**: generated by
    a synthesis from the paper's models (rubber ``k = 280 N/mm``,
    ``c = 300 N s/m``, Fig. 2; a hydraulic inertia-track mount with rubber
    damping, orders 3/2) at 40 log-spaced frequencies, 1-50 Hz, with 1 %
    complex Gaussian noise (seed 2009).  The template is an empty file with
    the header.

    Parameters
    ----------
    name : {"rubber", "hydraulic", "template"}
        Which sample (`SAMPLES`).

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> pam.read_measurement(pam.sample_data("rubber")).f_hz[0]
    1.0
    """
    if name not in SAMPLES:
        raise SystemFileError(f"sample {name!r}: unknown; the samples are {list(SAMPLES)}")
    return importlib.resources.files("pt_active_mount.io") / "data" / f"{name}_mount.csv"


def _synthetic_measurement(name: str) -> str:
    """The text of the shipped synthetic sample files (regenerated by the tests)."""

    if name == "template":
        return ("# dynamic stiffness measurement: frequency and one of (k, c), (|K|, loss "
                "angle), (K', K'')\nfrequency [Hz], k [N/mm], c [N*s/m]\n")
    element = Rubber(280e3, 300.0) if name == "rubber" else \
        Hydraulic(k_r=150e3, A_r=4.5e-3, C_1=3e-11, C_2=6e-10, I_i=2.5e6, R_i=2e8, c_r=150.0)
    f = np.geomspace(1.0, 50.0, 40)
    omega = 2 * np.pi * f
    rng = np.random.default_rng(2009)
    noise = 1.0 + 0.01 * (rng.normal(size=f.size) + 1j * rng.normal(size=f.size)) / np.sqrt(2)
    K = element.dynamic_stiffness(1j * omega) * noise
    lines = [f"# SYNTHETIC data: pt_active_mount {element!r} with 1 % complex noise, seed 2009",
             "frequency [Hz], k [N/mm], c [N*s/m]"]
    lines += [f"{fi:.6g}, {Ki.real / 1e3:.8g}, {Ki.imag / wi:.8g}"
              for fi, Ki, wi in zip(f, K, omega)]
    return "\n".join(lines) + "\n"
