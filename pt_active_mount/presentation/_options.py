"""The command line's option syntaxes and outputs: systems by name, file or standard input,
``MOUNT=AMPLITUDE@PHASE``, ``NAME=LOW:HIGH``, frequency and time grids, JSON, CSV and figures
written atomically or to standard output."""

from __future__ import annotations

import argparse
import csv
import io
import json
import os
import re
import sys

import numpy as np

from .cli import quantity
from ..analyses.engine import rpm_ramp
from ..errors import ModelError, OutputError
from ..io.examples import example, example_names
from ..io.files import decode_text, write_atomic
from ..io.measurements import COLUMN_NAMES
from ..io.system_file import format_system, parse_system, read_system, write_system
from ..validation import MAX_FREQUENCIES, MAX_TIME_STEPS
from ._figures import _figure_bytes, _save_figure


#: Upper bounds of the sizes the command line takes: those of the API (a typo should not
#: run for an hour).
MAX_POINTS = MAX_FREQUENCIES


MAX_STEPS = MAX_TIME_STEPS


#: The file name that means standard input (for a file read) or standard output (written).
STDIO = "-"


def _stdin_text(encoding: str = "utf-8") -> str:
    """Standard input as text, decoded as a file is (a clear error for bytes that are not)."""
    stream = getattr(sys.stdin, "buffer", None)
    if stream is None:  # already text (a StringIO in tests, a notebook)
        return sys.stdin.read()
    return decode_text(stream.read(), "<stdin>", encoding)


def resolve_system(spec: str):
    """A built-in example by name, a system file (TOML) by path, or ``-`` for standard input."""
    if spec == STDIO:
        return parse_system(_stdin_text(), "<stdin>")
    if spec in example_names():
        return example(spec)
    if os.path.exists(spec):
        return read_system(spec)
    raise ModelError(f"SYSTEM = {spec!r}: neither a built-in example ({', '.join(example_names())})"
                     " nor an existing file (nor - for standard input)")


def _same_file(path, spec) -> bool:
    """Whether writing ``path`` would overwrite the system file ``spec`` it was read from."""
    if path == STDIO or spec == STDIO or spec in example_names():
        return False
    try:
        return os.path.exists(path) and os.path.samefile(path, spec)
    except OSError:
        return False


def _write_system(system, path, option, spec, out):
    """Save a system file atomically, or print it for ``-``; never over its own input."""
    if _same_file(path, spec):
        raise OutputError(f"{option} {path!r}: is the input system file {spec!r}; write the "
                          "result to another file (the input stays as it is)")
    if path == STDIO:
        out.write(format_system(system))
    else:
        write_system(system, path)


def _json_ready(value):
    """``value`` with every NaN or infinity as ``null``: JSON has no such numbers."""
    if isinstance(value, float):
        return value if np.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_ready(v) for v in value]
    return value


def _print_json(document, out):
    json.dump(_json_ready(document), out, allow_nan=False)
    out.write("\n")


_XA = re.compile(r"^(?P<mount>[^=@]+)=(?P<amplitude>[^=@]+)@(?P<phase>[^=@]+)$")


def parse_actuator(text: str, option: str = "--xa", name: str = "MOUNT",
                   example: str = "m1") -> tuple:
    """``MOUNT=AMPLITUDE@PHASE`` -> (mount, amplitude in m, phase in degrees).

    Plain numbers are m and degrees; either may carry a unit (``m1=1.5mm@180deg``).
    ``name`` and ``example`` say what stands left of ``=`` (``--xb`` takes an input).
    """
    match = _XA.match(text)
    if not match:
        raise ModelError(f"{option} {text!r}: must be {name}=AMPLITUDE@PHASE (m and degrees, "
                         f"or with units), e.g. {example}=1.5e-3@180 or {example}=1.5mm@180deg")
    try:
        amplitude = quantity("m")(match["amplitude"].strip())
        phase = quantity("deg")(match["phase"].strip())
    except argparse.ArgumentTypeError as error:
        raise ModelError(f"{option} {text!r}: {error}") from None
    if not (np.isfinite(amplitude) and np.isfinite(phase)):
        raise ModelError(f"{option} {text!r}: amplitude and phase must be finite")
    return match["mount"].strip(), amplitude, phase


def frequency_grid(arguments) -> np.ndarray:
    """The ``--fmin``/``--fmax``/``--points`` grid: numpy.linspace with both ends."""
    if not (np.isfinite(arguments.fmin) and np.isfinite(arguments.fmax)):
        raise ModelError(f"--fmin {arguments.fmin} --fmax {arguments.fmax}: must be finite")
    if arguments.fmin < 0.0:
        raise ModelError(f"--fmin {arguments.fmin}: must be >= 0 Hz")
    if arguments.fmin >= arguments.fmax:
        raise ModelError(f"--fmin {arguments.fmin} --fmax {arguments.fmax}: fmin must be < fmax")
    if not 1 <= arguments.points <= MAX_POINTS:
        raise ModelError(f"--points {arguments.points}: must be a whole number from 1 to "
                         f"{MAX_POINTS:,}")
    if getattr(arguments, "torque", None) is not None and not np.isfinite(arguments.torque):
        raise ModelError(f"--torque {arguments.torque}: must be a finite torque, N m")
    return np.linspace(arguments.fmin, arguments.fmax, arguments.points)


def run_grid(arguments) -> tuple:
    """The ``--rpm``/``--duration``/``--dt`` run: a uniform time grid and the rpm on it."""
    speeds = " ".join(map(str, arguments.rpm))
    if len(arguments.rpm) > 2:
        raise ModelError(f"--rpm {speeds}: give one speed, or a start and an end speed for a "
                         "run-up")
    if min(arguments.rpm) <= 0 or not all(np.isfinite(arguments.rpm)):
        raise ModelError(f"--rpm {speeds}: speeds must be > 0 (and finite)")
    for option, value in (("--duration", arguments.duration), ("--dt", arguments.dt),
                          ("--torque", arguments.torque)):
        if not np.isfinite(value):
            raise ModelError(f"{option} {value}: must be finite")
    if arguments.dt > 0 and arguments.duration / arguments.dt > MAX_STEPS:
        raise ModelError(f"--duration {arguments.duration} --dt {arguments.dt}: "
                         f"{arguments.duration / arguments.dt:.3g} time steps is more than "
                         f"{MAX_STEPS:,}; use a longer --dt or a shorter --duration")
    if not arguments.duration > 0 or not arguments.dt > 0 or arguments.dt >= arguments.duration:
        raise ModelError(f"--duration {arguments.duration} --dt {arguments.dt}: both must be > 0 "
                         "and dt < duration")
    steps = int(round(arguments.duration / arguments.dt))
    t = np.linspace(0.0, steps * arguments.dt, steps + 1)
    return t, rpm_ramp(t, arguments.rpm[0], arguments.rpm[-1])


def _write_rows(path, header, rows, out):
    """A CSV file written atomically (``--csv``), or to ``out`` for ``-``."""
    text = io.StringIO()
    writer = csv.writer(text, lineterminator="\n")
    writer.writerow(header)
    writer.writerows(rows)
    if path == STDIO:
        out.write(text.getvalue())
    else:
        write_atomic(path, text.getvalue(), "--csv")


def _write_time_csv(response, rpm, path, out):
    columns = np.vstack([response.time, rpm, response.inputs, response.outputs])
    _write_rows(path, ["time", "rpm"] + list(response.input_labels)
                + list(response.output_labels),
                ([repr(float(v)) for v in column] for column in columns.T), out)


_RANGE = re.compile(r"^(?P<name>[^=]+)=(?P<low>[^:]+):(?P<high>[^:]+)$")


def _bounds(text, option, unit_of):
    """``NAME=LOW:HIGH`` -> (name, (low, high)); ``unit_of(name)`` is the unit of plain numbers."""
    match = _RANGE.match(text)
    if not match:
        raise ModelError(f"{option} {text!r}: must be NAME=LOW:HIGH, e.g. m1.location.z=-0.1:0.05 "
                         "or m1.location.z=-100mm:50mm")
    name = match["name"].strip()
    unit = unit_of(name)
    try:
        low, high = (float(match[k]) if unit is None else quantity(unit)(match[k].strip())
                     for k in ("low", "high"))
    except (ValueError, argparse.ArgumentTypeError) as error:
        raise ModelError(f"{option} {text!r}: LOW and HIGH must be numbers (SI, degrees for "
                         f"angles) or numbers with units ({error})") from None
    return name, (low, high)


#: The arguments that name files a command reads.
_INPUTS = ("system", "data", "cases", "into", "test")


def _stdout_outputs(arguments, out, *options):
    """The stream for the human-readable text: ``out``, or stderr when a file goes to stdout.

    At most one output can go to standard output (``--json`` or one ``-`` path).  Before
    anything is computed, no output may be a file the command reads, nor another output.
    """
    def where(path):
        return os.path.realpath(os.fspath(path))
    read = {where(getattr(arguments, name)): name.upper() for name in _INPUTS
            if isinstance(getattr(arguments, name, None), str)
            and getattr(arguments, name) != STDIO and os.path.exists(getattr(arguments, name))}
    written = {}
    for name in options:
        path = getattr(arguments, name, None)
        if not isinstance(path, str) or path == STDIO:
            continue
        flag = f"--{name.replace('_', '-')}"
        if where(path) in read:
            raise OutputError(f"{flag} {path}: is the {read[where(path)]} file this command "
                              "reads; write the output to another file")
        if where(path) in written:
            raise OutputError(f"{flag} {path}: {written[where(path)]} writes that file too; "
                              "give each output its own file")
        written[where(path)] = flag
    to_stdout = [f"--{name.replace('_', '-')} -" for name in options
                 if getattr(arguments, name, None) == STDIO]
    if getattr(arguments, "json", False) and to_stdout:
        to_stdout.append("--json")
    if len(to_stdout) > 1:
        raise ModelError(f"{' and '.join(to_stdout)}: only one output can go to standard output")
    return sys.stderr if to_stdout and "--json" not in to_stdout else out


def _columns(texts):
    """``--columns ROLE=NAME`` (repeated, or comma-separated) as ``columns=``; an index too."""
    if not texts:
        return None
    columns = {}
    for text in texts:
        for item in text.split(","):
            role, _, name = item.partition("=")
            if not role.strip() or not name.strip():
                raise ModelError(f"--columns {text!r}: must be ROLE=NAME (e.g. "
                                 "frequency=Freq,magnitude=Kdyn); the roles are "
                                 f"{list(COLUMN_NAMES)}")
            name = name.strip()
            columns[role.strip().replace("_", " ")] = int(name) if name.isdigit() else name
    return columns


def _write_csv(response, path, out):
    parts = np.stack([response.amplitudes.real, response.amplitudes.imag], axis=1)
    columns = np.vstack([response.f_hz[None], parts.reshape(-1, len(response.f_hz))])
    _write_rows(path, ["frequency_hz"] + [f"{o}_{part}" for o in response.outputs
                                          for part in ("real", "imag")],
                ([repr(float(v)) for v in column] for column in columns.T), out)


def _save_plot(draw, path, option="--plot", out=None):
    """Draw headless (``draw()`` returns a ControlPlot), write the figure atomically, close it.

    ``-`` writes the PNG bytes to standard output (``out``'s binary buffer).
    """
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plot = draw()
    try:
        if path == STDIO:
            stream = out if out is not None else sys.stdout
            data = _figure_bytes(plot.figure, "png")
            buffer = getattr(stream, "buffer", None)
            if buffer is None:
                raise OutputError(f"{option} -: standard output does not take binary data here")
            stream.flush()
            buffer.write(data)
            buffer.flush()
        else:
            _save_figure(plot.figure, path, name=option)
    finally:
        plt.close(plot.figure)
