"""Channel CSVs from a test rig or a data logger: a time column and measured channels.

The first non-comment line names the columns, each with its unit in brackets or
parentheses: ``time [s], F_shaker [N], 101:+Z [m/s^2], tacho [V], engine [rpm]``.  The
separator is found (comma, semicolon or tab); ``#`` starts a comment line.  The time column
is the one named ``t`` or ``time`` (any case), or the one given; its unit must be a time
(``s``, ``ms``, ``min``) or none (seconds), and a logger's Unix time stamps are a uniform
grid to what their floats hold (as `time_grid`).  Every value is converted
to SI on reading (``mm`` to m, ``g`` to m/s^2 as standard gravity, ``kN`` to N); a unit
of speed (``rpm``, ``U/min``, ``1/min``) stays in rpm, the package's unit of engine speed;
a channel without a unit, or in a unit outside mechanics (``V``, ``A``), is kept as given.
Prefixed moments (``mNm``, ``kN m``, ``Nmm``) and superscript powers (``m/s²``) are read;
``%`` is no unit of a channel.  A column name may appear once.
"""

from __future__ import annotations

import csv
import io
import os
import re
from dataclasses import dataclass, field

import numpy as np

from ..errors import ModelError, ModelTypeError, SystemFileError
from ..io.files import read_text
from ..results import Result, Table
from ..units import unit_factor
from ..validation import uniform_steps

__all__ = ["ChannelData", "read_channels", "parse_channels"]

_HEADER = re.compile(r"^\s*(?P<name>.*?)\s*(?:[\[(](?P<unit>[^\])]*)[\])])?\s*$")
#: The SI unit each kind of channel is converted to, tried in order.
_TARGETS = ("m", "m/s", "m/s^2", "N", "N*m", "rad", "rad/s", "Pa", "s", "kg")
_SPEEDS = ("rpm", "U/min", "1/min")
_KEPT = ("V", "mV", "A", "mA", "", "-", "1")


@dataclass(frozen=True)
class ChannelData(Result):
    """Measured time histories on one uniform time grid, by channel name, in SI units.

    Parameters
    ----------
    t : array_like
        Uniform, increasing times, s.
    channels : dict
        Channel name -> samples (one per time), SI.
    units : dict, optional
        Channel name -> its SI unit text (``"m/s^2"``), for tables and plots.
    name : str
        Where the data came from.

    Examples
    --------
    >>> import numpy as np, pt_active_mount as pam
    >>> from pt_active_mount import rig
    >>> data = rig.ChannelData(np.arange(4) * 1e-3, {"F": [0.0, 1.0, 0.0, -1.0]}, {"F": "N"})
    >>> data.fs, data["F"].tolist()
    (1000.0, [0.0, 1.0, 0.0, -1.0])
    """

    t: np.ndarray
    channels: dict
    units: dict = field(default_factory=dict)
    name: str = "data"

    def __post_init__(self):
        t = np.array(self.t, dtype=float)
        if t.ndim != 1 or t.size < 2 or not np.all(np.isfinite(t)):
            raise ModelError(f"{self.name}: t must be at least two finite times")
        step = np.diff(t)
        if not np.all(step > 0) or not uniform_steps(t):
            raise ModelError(f"{self.name}: t must be uniform and increasing (steps from "
                             f"{step.min():.6g} to {step.max():.6g} s); resample first")
        if not isinstance(self.channels, dict) or not self.channels:
            raise ModelTypeError(f"{self.name}: channels must be a non-empty dict name -> "
                                 "samples")
        channels = {}
        for key, values in self.channels.items():
            values = np.array(values, dtype=float)
            if values.shape != t.shape:
                raise ModelError(f"{self.name}: channel {key!r} has {values.size} samples for "
                                 f"{t.size} times")
            if not np.all(np.isfinite(values)):
                raise ModelError(f"{self.name}: channel {key!r} holds NaN or infinite samples "
                                 f"(first at t = {t[~np.isfinite(values)][0]:.6g} s)")
            values.flags.writeable = False
            channels[str(key)] = values
        t.flags.writeable = False
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "channels", channels)
        object.__setattr__(self, "units", {str(k): str(v) for k, v in dict(self.units).items()})

    @property
    def fs(self) -> float:
        """The sampling rate, Hz."""
        return float((self.t.size - 1) / (self.t[-1] - self.t[0]))

    @property
    def names(self) -> tuple:
        """The channel names, in order."""
        return tuple(self.channels)

    def __getitem__(self, name: str) -> np.ndarray:
        if name not in self.channels:
            raise ModelError(f"channel {name!r}: not in {self.name} (channels: "
                             f"{', '.join(self.channels)})")
        return self.channels[name]

    def tables(self) -> tuple:
        return (Table(f"{self.name}: {self.t.size} samples at {self.fs:.6g} Hz, "
                      f"{self.t[-1] - self.t[0]:.6g} s",
                      ("channel", "unit", "RMS", "peak"),
                      tuple((k, self.units.get(k, ""), float(np.sqrt(np.mean(v ** 2))),
                             float(np.abs(v).max())) for k, v in self.channels.items()),
                      ("", "", ".4g", ".4g")),)

    def table(self) -> str:
        return self.tables()[0].text()


def _heading(source, heading) -> tuple:
    match = _HEADER.match(heading)
    name, unit = match["name"], (match["unit"] or "").strip()
    if not name:
        raise SystemFileError(f"{source}: a column has no name (header {heading!r})")
    return name, unit


def _time_column(source, name, unit) -> tuple:
    """The time column's ``(name, factor to s, "s")``: a time, or no unit (seconds)."""
    if unit in ("", "-"):
        return name, 1.0, "s"
    try:
        return name, unit_factor(f"{source}: time column {name!r}", unit, "s"), "s"
    except SystemFileError as error:
        raise SystemFileError(f"{error}; the time column holds times (s, ms, min)") from None


def _column(source, name, unit) -> tuple:
    if unit in _KEPT:
        return name, 1.0, unit
    if unit.replace(" ", "") in _SPEEDS:
        return name, 1.0, "rpm"
    spelled = "g_n" if unit == "g" else unit
    for target in _TARGETS:
        try:
            return name, unit_factor(f"{source}: column {name!r}", spelled, target), target
        except SystemFileError:
            continue
    raise SystemFileError(f"{source}: column {name!r}: unit {unit!r} is not one of length, "
                          "velocity, acceleration, force, moment, angle, pressure (nor rpm, V, "
                          "A); write e.g. 'm/s^2', 'g', 'mm', 'N'")


def parse_channels(text: str, source: str = "<string>", time: str | None = None) -> ChannelData:
    """Channels from CSV text (see the module docstring), converted to SI.

    Parameters
    ----------
    text : str
        The CSV text.
    source : str
        Where it came from, for messages.
    time : str, optional
        The name of the time column; default the column named ``t`` or ``time``.

    Returns
    -------
    ChannelData
        The channels on the time grid (which must be uniform).

    Raises
    ------
    SystemFileError
        For a missing time column, a value that is not a number (naming its line and
        column), or a unit that cannot be read.

    See Also
    --------
    read_channels : the same from a file
    estimate_frf : FRFs from the channels
    rpm_from_tacho : the speed from a tacho channel

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> from pt_active_mount import rig
    >>> data = rig.parse_channels("time [s];a [g];x [mm]\\n0;1;2\\n0.001;0;3\\n")
    >>> data["a"].tolist(), data["x"].tolist(), data.units["a"]
    ([9.80665, 0.0], [0.002, 0.003], 'm/s^2')
    """
    if not isinstance(text, str):
        raise ModelTypeError(f"text = {text!r:.60}: must be str (the CSV text; a file's "
                             "path goes to read_channels, bytes are decoded first)")
    if not isinstance(source, str):
        raise ModelTypeError(f"source = {source!r:.60}: must be str")
    if time is not None and not isinstance(time, str):
        raise ModelTypeError(f"time = {time!r:.60}: must be a column name (str) or None")
    lines = [line for line in text.splitlines() if line.strip() and
             not line.lstrip().startswith("#")]
    if len(lines) < 3:
        raise SystemFileError(f"{source}: needs a header line and at least two rows of samples")
    try:
        dialect = csv.Sniffer().sniff(lines[0], delimiters=",;\t")
        delimiter = dialect.delimiter
    except csv.Error:
        delimiter = ","
    rows = list(csv.reader(io.StringIO("\n".join(lines)), delimiter=delimiter))
    headings = [_heading(source, h) for h in rows[0]]
    names = [name for name, _ in headings]
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise SystemFileError(f"{source}: columns {repeated} appear more than once; each "
                              "channel once")
    if time is None:
        found = [n for n in names if n.lower() in ("t", "time")]
        if not found:
            raise SystemFileError(f"{source}: no time column (named 't' or 'time'; columns "
                                  f"{names}); name it, or pass time=")
        time = found[0]
    elif time not in names:
        raise SystemFileError(f"{source}: time = {time!r}: no such column (columns {names})")
    columns = [_time_column(source, *h) if h[0] == time else _column(source, *h)
               for h in headings]
    values = np.empty((len(rows) - 1, len(names)))
    for i, row in enumerate(rows[1:]):
        if len(row) != len(names):
            raise SystemFileError(f"{source}: line {i + 2}: {len(row)} values for "
                                  f"{len(names)} columns")
        for j, cell in enumerate(row):
            try:
                values[i, j] = float(cell)
            except ValueError:
                raise SystemFileError(f"{source}: line {i + 2}, column {names[j]!r}: "
                                      f"{cell!r} is not a number") from None
    k = names.index(time)
    t = values[:, k] * columns[k][1]
    channels = {n: values[:, j] * columns[j][1] for j, n in enumerate(names) if j != k}
    units = {n: columns[j][2] for j, n in enumerate(names) if j != k}
    try:
        return ChannelData(t, channels, units, name=source)
    except Exception as error:
        raise SystemFileError(f"{source}: {error}") from None


def read_channels(path, time: str | None = None, encoding: str = "auto") -> ChannelData:
    """Channels from a CSV file with a time column (see the module docstring), in SI.

    Parameters
    ----------
    path : str or os.PathLike
    time : str, optional
        The time column's name; default ``t`` or ``time``.
    encoding : str
        A codec name, or ``"auto"`` (a byte-order mark, else UTF-8, else cp1252).

    Returns
    -------
    ChannelData

    See Also
    --------
    parse_channels : the same from text
    read_uff : time histories from a UFF file

    Examples
    --------
    >>> import os, tempfile, pt_active_mount as pam
    >>> from pt_active_mount import rig
    >>> path = os.path.join(tempfile.mkdtemp(), "run.csv")
    >>> _ = open(path, "w").write("t [s],F [kN]\\n0,1\\n0.5,2\\n1.0,3\\n")
    >>> rig.read_channels(path)["F"].tolist()
    [1000.0, 2000.0, 3000.0]
    """
    return parse_channels(read_text(path, "channel file", encoding), os.fspath(path), time)
