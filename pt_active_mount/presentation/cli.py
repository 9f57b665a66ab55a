"""The ``pt-active-mount`` command line: a thin layer over the public API.

Bad input prints one line on stderr and exits with status 2.
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import difflib
import gc
import io
import json
import os
import re
import sys
import warnings

import numpy as np

from .. import __version__
from ..analyses.actuator import design_actuator
from ..analyses.adaptive import fxlms
from ..analyses.decoupling import decoupling_report
from ..analyses.engine import engine_order, engine_torque, rpm_ramp
from ..analyses.load_cases import solve_load_cases
from ..analyses.modes import complex_modes, real_modes
from ..analyses.harmonic import harmonic_response
from ..analyses.methods import METHODS
from ..analyses.statics import static_analysis
from ..analyses.settings import DEFAULT_STROKE, analysis_settings
from ..analyses.timedomain import (
    harmonic_command,
    rpm_order_map,
    simulate,
    track_orders,
)
from ..elements.actuators import VoiceCoilActuator
from ..elements.fitting import fit_amplitude_tables, fit_dynamic_stiffness
from ..errors import ModelError, ModelTypeError, OutputError, SystemFileError
from ..io.adams import format_adams
from ..io.examples import example, example_names
from ..io.files import decode_text, write_atomic
from ..io.load_case_file import read_load_cases
from ..io.measurements import (
    COLUMN_NAMES,
    parse_amplitude_tables,
    parse_measurement,
    read_amplitude_tables,
    read_measurement,
)
from ..io.nastran import UNIT_SYSTEMS, format_nastran
from ..io.system_file import format_system, parse_system, read_system, write_system
from ..units import to_si
from ..model.parameters import parameter_unit
from ..studies.optimisation import optimise_layout
from ..validation import MAX_FREQUENCIES, MAX_TIME_STEPS
from .plots import plot_rpm_order_map

__all__ = ["main"]

PROG = "pt-active-mount"

#: Upper bounds of the sizes the command line takes: those of the API (a typo should not
#: run for an hour).
MAX_POINTS = MAX_FREQUENCIES
MAX_STEPS = MAX_TIME_STEPS


class _Parser(argparse.ArgumentParser):
    #: Every option any parser of the command line takes (the subcommands' too).
    options: set = set()

    def add_argument(self, *names, **kwargs):
        _Parser.options.update(name for name in names if name.startswith("-"))
        return super().add_argument(*names, **kwargs)

    def error(self, message):  # one line, no usage block, and the nearest spelling
        raise _UsageError(message + self._did_you_mean(message))

    def _did_you_mean(self, message: str) -> str:
        """A subcommand or an option one typo away: ``; did you mean 'report'?``."""
        choice = re.search(r"invalid choice: '([^']*)' \(choose from (.*)\)", message)
        if choice:
            given, known = choice[1], re.findall(r"'([^']*)'", choice[2])
        else:
            unknown = re.search(r"unrecognized arguments: (\S+)", message)
            if not unknown:
                return ""
            given, known = unknown[1].split("=")[0], sorted(_Parser.options)
        close = difflib.get_close_matches(given, known, n=2, cutoff=0.7)
        return "; did you mean " + " or ".join(repr(c) for c in close) + "?" if close else ""


class _UsageError(Exception):
    pass


#: The file name that means standard input (for a file read) or standard output (written).
STDIO = "-"


def quantity(unit: str):
    """An argparse ``type``: a plain number in ``unit``, or a number with a unit ("1 mm").

    ``unit`` is the SI unit of the flag (``"deg"`` for angles, ``"rpm"`` for
    engine speeds, read through Hz so that no 2 pi is lost).
    """
    target = "Hz" if unit == "rpm" else unit

    def parse(text: str) -> float:
        try:
            return float(text)
        except ValueError:
            pass
        try:
            value = to_si("value", text, target)
        except SystemFileError as error:
            raise argparse.ArgumentTypeError(str(error).removeprefix("value = ")) from None
        return 60.0 * value if unit == "rpm" else value

    parse.__name__ = f"quantity in {unit}"
    return parse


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


def _examples(arguments, out):
    if arguments.json:
        _print_json({name: example(name).description for name in example_names()}, out)
        return
    for name in example_names():
        print(f"{name:<22} {example(name).description}", file=out)


def _example(arguments, out):
    if arguments.name not in example_names():
        raise ModelError(f"NAME = {arguments.name!r}: unknown; the built-ins are "
                         f"{', '.join(example_names())}")
    out.write(format_system(example(arguments.name)))


def _modes(arguments, out):
    if arguments.frequency is not None and not arguments.real:
        raise ModelError("--frequency sets the stiffness of the real eigensolution; use it with "
                         "--real")
    system = resolve_system(arguments.system)
    modes = real_modes(system, arguments.frequency) if arguments.real else complex_modes(system)
    if arguments.json:
        _print_json({"system": system.name, "modes": [m.as_dict() for m in modes]}, out)
        return
    kind = ("real eigensolution, " + modes.stiffness) if arguments.real else \
        "complex eigensolution, spectrally-varying mounts"
    print(f"{system.name}: {len(modes)} modes ({kind})", file=out)
    print(modes.table(), file=out)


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


def _add_run_options(parser, duration: float, dt: float, torque_help: str):
    """The engine-run flags of ``simulate`` and ``control``."""
    parser.add_argument("--rpm", type=quantity("rpm"), nargs="+", required=True, metavar="RPM",
                        help="engine speed, or START END for a linear run-up over the duration")
    parser.add_argument("--duration", type=quantity("s"), default=duration, metavar="S",
                        help=f"simulated time, s (default {duration:g})")
    parser.add_argument("--dt", type=quantity("s"), default=dt, metavar="S",
                        help=f"time step, s (default {dt:g})")
    parser.add_argument("--cylinders", type=int, default=4, help="cylinders (default 4)")
    parser.add_argument("--strokes", type=int, default=4, choices=(2, 4))
    parser.add_argument("--torque", type=quantity("N*m"), default=100.0, metavar="NM",
                        help=f"{torque_help}, N m (default 100)")


def _add_grid_options(parser):
    parser.add_argument("--torque", type=quantity("N*m"), default=100.0, metavar="NM",
                        help="engine torque amplitude, N m or with a unit (default 100)")
    parser.add_argument("--fmin", type=quantity("Hz"), default=1.0, metavar="HZ",
                        help="lowest frequency, Hz or with a unit, e.g. '600 rpm' (default 1)")
    parser.add_argument("--fmax", type=quantity("Hz"), default=50.0, metavar="HZ",
                        help="highest frequency, Hz or with a unit (default 50)")
    parser.add_argument("--points", type=int, default=491, metavar="N",
                        help=f"number of frequencies, ends included, at most {MAX_POINTS:,} "
                             "(default 491)")


def _frf(arguments, out):
    text_out = _stdout_outputs(arguments, out, "csv", "plot")
    system = resolve_system(arguments.system)
    f = frequency_grid(arguments)
    actuators = {}
    for text in arguments.xa:
        mount, amplitude, phase = parse_actuator(text)
        if mount in actuators:
            raise ModelError(f"--xa {text!r}: mount {mount!r} is given twice")
        actuators[mount] = (amplitude, phase)
    base = {}
    for text in arguments.xb:
        name, amplitude, phase = parse_actuator(text, "--xb", "INPUT", "xb_z")
        if name in base:
            raise ModelError(f"--xb {text!r}: base input {name!r} is given twice")
        base[name] = (amplitude, phase)
    response = harmonic_response(system, f, torque=arguments.torque, commands=actuators,
                                 method=arguments.method, base=base)
    if arguments.plot:
        _save_plot(response.plot, arguments.plot, out=out)
    if arguments.json:
        _print_json(response.as_dict(), out)
        return
    if arguments.csv:
        _write_csv(response, arguments.csv, out)
    commands = ", ".join(f"{m}: {a:g} m at {p:g} deg" for m, (a, p) in
                         list(actuators.items()) + list(base.items()))
    print(f"{system.name}: response to T = {arguments.torque:g} N m"
          f"{' with ' + commands if commands else ''}, {f[0]:g}-{f[-1]:g} Hz, "
          f"{len(f)} points, method {arguments.method}", file=text_out)
    print(response.table(), file=text_out)


def _actuator(arguments, out):
    text_out = _stdout_outputs(arguments, out, "plot")
    if arguments.stroke_limit is not None and not arguments.stroke_limit > 0:
        raise ModelError(f"--stroke-limit {arguments.stroke_limit}: must be > 0 m")
    system = resolve_system(arguments.system)
    f = frequency_grid(arguments)
    design = design_actuator(system, f, torque=arguments.torque, targets=arguments.target,
                             stroke_limit=arguments.stroke_limit, method=arguments.method)
    if arguments.plot:
        _save_plot(design.plot, arguments.plot, out=out)
    if arguments.json:
        _print_json(design.as_dict(), out)
        return
    limit = "none" if arguments.stroke_limit is None else f"{arguments.stroke_limit:g} m"
    print(f"{system.name}: optimal actuator commands minimising {', '.join(design.targets)} "
          f"under T = {arguments.torque:g} N m, stroke limit {limit}, method {arguments.method}",
          file=text_out)
    print(design.table(), file=text_out)
    print("reduction in dB against the actuators off; what the optimum does elsewhere:",
          file=text_out)
    print(design.coupling_table(), file=text_out)


def _static(arguments, out):
    system = resolve_system(arguments.system)
    if arguments.cases is not None:
        given = [flag for flag, value, default in (
            ("--torque", arguments.torque, 0.0), ("--gear-ratio", arguments.gear_ratio, None),
            ("--g", arguments.g, 9.80665), ("--no-gravity", arguments.no_gravity, False))
            if value != default]
        if given:
            raise ModelError(f"--cases with {', '.join(given)}: the load-case file gives every "
                             "load; put them in its [[case]] tables")
        file = read_load_cases(arguments.cases)
        study = solve_load_cases(system, file.cases, file.curves)
        if arguments.json:
            _print_json(study.as_dict(), out)
            return
        print(f"{system.name}: {len(file.cases)} load cases from {arguments.cases} (nonlinear "
              f"statics on {len(file.curves)} curves, K(0) elsewhere)", file=out)
        print(study.table(), file=out)
        return
    result = static_analysis(system, torque=arguments.torque, gear_ratio=arguments.gear_ratio,
                             deflection_limit=arguments.deflection_limit,
                             gravity=None if arguments.no_gravity else
                             (0.0, 0.0, -arguments.g))
    if arguments.json:
        _print_json(result.as_dict(), out)
        return
    gravity = "no gravity" if arguments.no_gravity else f"g = {arguments.g:g} m/s^2 along -Z"
    print(f"{system.name}: static equilibrium under {gravity} (static stiffness K(0) of every "
          "element)", file=out)
    print(result.table(), file=out)


def _simulate(arguments, out):
    text_out = _stdout_outputs(arguments, out, "csv", "plot", "order_map")
    system = resolve_system(arguments.system)
    if not np.isfinite(arguments.mean_torque):
        raise ModelError(f"--mean-torque {arguments.mean_torque}: must be finite")
    t, rpm = run_grid(arguments)
    order = arguments.order if arguments.order is not None else \
        engine_order(arguments.cylinders, arguments.strokes)
    torque = engine_torque(t, rpm, {order: (arguments.torque, 0.0)}, mean=arguments.mean_torque)
    actuators = {}
    for text in arguments.actuator:
        mount, amplitude, phase = parse_actuator(text, "--actuator")
        actuators[mount] = harmonic_command(t, rpm, order, amplitude, phase)
    if arguments.order_map and len(arguments.rpm) != 2:
        raise ModelError("--order-map needs a run-up: --rpm START END")
    response = simulate(system, t, torque=torque, commands=actuators)
    if arguments.plot:
        _save_plot(response.plot, arguments.plot, out=out)
    if arguments.order_map:
        roll = system.roll_dof
        _save_plot(lambda: plot_rpm_order_map(*rpm_order_map(response, rpm, roll), output=roll),
                   arguments.order_map, "--order-map", out=out)
    if arguments.csv:
        _write_time_csv(response, rpm, arguments.csv, out)
    speed = f"{arguments.rpm[0]:g} rpm" if len(arguments.rpm) == 1 else \
        f"run-up {arguments.rpm[0]:g} -> {arguments.rpm[-1]:g} rpm"
    heading = (f"{system.name}: {speed}, order {order:g} of {arguments.torque:g} N m (mean "
               f"{arguments.mean_torque:g} N m), {t[-1]:g} s in steps of {arguments.dt:g} s")
    if arguments.json:
        _print_json({"system": system.name, "description": heading, "rpm": arguments.rpm,
                     "order": order, "torque_nm": arguments.torque,
                     "mean_torque_nm": arguments.mean_torque, "dt_s": arguments.dt,
                     "duration_s": float(t[-1]), **response.as_dict()}, out)
        return
    print(heading, file=text_out)
    print(response.table(), file=text_out)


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
    _write_rows(path, ["time_s", "rpm"] + list(response.input_labels)
                + list(response.output_labels),
                ([repr(float(v)) for v in column] for column in columns.T), out)


def _tra(arguments, out):
    text_out = _stdout_outputs(arguments, out, "plot")
    system = resolve_system(arguments.system)
    band = None
    if arguments.band:
        low, high = arguments.band
        if not 0 <= low < high:
            raise ModelError(f"--band {low:g} {high:g}: must be 0 <= FMIN < FMAX")
        if not 2 <= arguments.points <= MAX_POINTS:
            raise ModelError(f"--points {arguments.points}: must be from 2 to {MAX_POINTS:,}")
        band = np.linspace(low, high, arguments.points)
    report = decoupling_report(system, threshold=arguments.threshold, band_hz=band,
                               f_hz=arguments.check_frequency or (),
                               tolerance=arguments.tolerance,
                               stiffness_frequency_hz=arguments.stiffness_frequency)
    if arguments.plot:
        _save_plot(report.plot, arguments.plot, out=out)
    if arguments.json:
        _print_json(report.as_dict(), out)
        return
    print(report.table(), file=text_out)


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
_INPUTS = ("system", "data", "cases", "into")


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


def _optimise(arguments, out):
    text_out = _stdout_outputs(arguments, out, "out", "plot")
    system = resolve_system(arguments.system)
    variables = dict(_bounds(text, "--vary", lambda name: parameter_unit(system, name))
                     for text in arguments.vary)
    window = None
    if arguments.window:
        _, window = _bounds(f"window={arguments.window}", "--window", lambda name: "Hz")
    result = optimise_layout(system, variables, band_hz=window,
                             min_separation_hz=arguments.separation, method=arguments.method,
                             maxiter=arguments.maxiter)
    _write_system(result.system, arguments.out, "--out", arguments.system, out)
    if arguments.plot:
        _save_plot(result.plot, arguments.plot, out=out)
    if arguments.json:
        _print_json(result.as_dict(), out)
        return
    print(result.table(), file=text_out)
    if arguments.out != STDIO:
        print(f"wrote {arguments.out}", file=text_out)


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


def _fit(arguments, out):
    if arguments.orders == "auto":
        orders = "auto"
    else:
        match = re.match(r"^(\d+)/(\d+)$", arguments.orders)
        if not match:
            raise ModelError(f"--orders {arguments.orders!r}: must be B/A (numerator/denominator "
                             "orders, e.g. 3/2) or auto")
        orders = (int(match[1]), int(match[2]))
    into = (arguments.into, arguments.mount, arguments.axis, arguments.out)
    if any(v is not None for v in into) and not all(v is not None for v in into):
        raise ModelError("--into, --mount, --axis and --out go together: the system, the mount "
                         "and axis to replace, and the new system file")
    if arguments.data == STDIO and arguments.into == STDIO:
        raise ModelError("DATA - and --into -: only one of them can be read from standard input")
    text_out = _stdout_outputs(arguments, out, "out", "plot")
    system = None
    if arguments.into:
        system = resolve_system(arguments.into)
        mounts = {m.name: m for m in system.mounts}
        if arguments.mount not in mounts:
            raise ModelError(f"--mount {arguments.mount!r}: {system.name!r} has mounts "
                             f"{list(mounts)}")
        present = getattr(mounts[arguments.mount], arguments.axis)
        if present is not None and present.is_active and not arguments.replace_actuator:
            raise ModelError(f"--mount {arguments.mount} --axis {arguments.axis}: that element is "
                             f"active ({type(present).__name__}); the fit is passive, so the "
                             f"actuator input xa_{arguments.mount} would disappear; pass "
                             "--replace-actuator to replace it anyway")
    text, source = (_stdin_text(arguments.encoding), "<stdin>") if arguments.data == STDIO \
        else (None, arguments.data)
    columns = _columns(arguments.columns)
    reading = dict(columns=columns, skip_rows=arguments.skip_rows)
    if arguments.per_amplitude:
        if system is not None or arguments.plot or arguments.amplitude is not None:
            raise ModelError("--per-amplitude fits every block: not with --into, --plot or "
                             "--amplitude")
        tables = parse_amplitude_tables(text, source, **reading) if text is not None else \
            read_amplitude_tables(source, encoding=arguments.encoding, **reading)
        fits = fit_amplitude_tables(tables, orders, passive=arguments.passive)
        if arguments.json:
            _print_json({"fits": [{"amplitude_m": key if tables.preloads_n is None else key[0],
                                   "preload_n": None if tables.preloads_n is None else key[1],
                                   **fit.as_dict()} for key, fit in fits.items()]}, out)
            return
        for key, fit in fits.items():
            print(f"{source}: amplitude {key if tables.preloads_n is None else key[0]:g} m"
                  + ("" if tables.preloads_n is None else f", preload {key[1]:g} N")
                  + f", {len(fit.f_hz)} points", file=text_out)
            print(fit.table(), file=text_out)
        return
    data = parse_measurement(text, source, amplitude_m=arguments.amplitude, **reading) \
        if text is not None else read_measurement(source, amplitude_m=arguments.amplitude,
                                                  encoding=arguments.encoding, **reading)
    fit = fit_dynamic_stiffness(data, orders, passive=arguments.passive)
    if arguments.plot:
        _save_plot(fit.plot, arguments.plot, out=out)
    if system is not None:
        mounts[arguments.mount] = dataclasses.replace(mounts[arguments.mount],
                                                      **{arguments.axis: fit.element})
        _write_system(system.replace(mounts=[mounts[m.name] for m in system.mounts]),
                      arguments.out, "--out", arguments.into, out)
    if arguments.json:
        _print_json(fit.as_dict(), out)
        return
    print(f"{arguments.data}: {len(fit.f_hz)} points, {fit.f_hz[0]:g}-"
          f"{fit.f_hz[-1]:g} Hz", file=text_out)
    print(fit.table(), file=text_out)
    if system is not None and arguments.out != STDIO:
        print(f"wrote {arguments.out}: {arguments.mount}.{arguments.axis} is the fit",
              file=text_out)


def _reduction_db(first, last):
    """``20 log10(|first| / |last|)``, dB; None where either is zero (nothing to compare)."""
    if abs(first) == 0.0 or abs(last) == 0.0:
        return None
    return float(20 * np.log10(abs(first) / abs(last)))


def _control(arguments, out):
    text_out = _stdout_outputs(arguments, out, "plot")
    system = resolve_system(arguments.system)
    t, rpm = run_grid(arguments)
    models = {}
    for text in arguments.voice_coil:
        mount, _, values = text.partition("=")
        try:
            numbers = [float(v) for v in values.split(",")]
        except ValueError:
            numbers = []
        if len(numbers) not in (4, 5) or not mount.strip():
            raise ModelError(f"--voice-coil {text!r}: must be MOUNT=MASS,K,C,BL[,CURRENT_LIMIT] "
                             "(kg, N/m, N s/m, N/A, A), e.g. m1=0.05,2e5,20,50,8")
        models[mount.strip()] = VoiceCoilActuator(*numbers[:4], current_limit=numbers[4]
                                                  if len(numbers) == 5 else None)
    orders = arguments.order or [engine_order(arguments.cylinders, arguments.strokes)]
    torque = {order: (arguments.torque, 0.0) for order in orders}
    run = fxlms(system, t, rpm, torque, targets=arguments.target or None, step=arguments.step,
                stroke_limit=arguments.stroke_limit, leak=arguments.leak,
                actuator_models=models or None)
    tracks = [track_orders(run.t, e, rpm[:len(run.t)], orders, name=name)
              for name, e in zip(run.targets, run.errors)] if not run.diverged and \
        run.t[-1] - run.t[0] > 16 * 60.0 / min(arguments.rpm) else []
    summary = {"system": system.name, "orders": list(orders), "targets": list(run.targets),
               "actuators": list(run.actuators), "step": run.step, "step_bound": run.step_bound,
               "diverged": run.diverged, "message": run.message,
               "peak_stroke_m": {a: float(np.abs(c).max())
                                 for a, c in zip(run.actuators, run.commands)},
               "actuator_limits": run.limits,
               # null where there was no error to reduce (a zero torque): 0 / 0 is no number
               "reduction_db": {name: {f"{o:g}": _reduction_db(track.phasors[k, 0],
                                                               track.phasors[k, -1])
                                       for k, o in enumerate(orders)}
                                for name, track in zip(run.targets, tracks)}}
    if arguments.plot:
        _save_plot(run.plot, arguments.plot, out=out)
    if arguments.json:
        _print_json(summary, out)
        return
    print(f"{system.name}: filtered-x LMS on orders {', '.join(f'{o:g}' for o in orders)}, "
          f"{run.t[-1]:g} s", file=text_out)
    print(run.table(), file=text_out)
    for name, per_order in summary["reduction_db"].items():
        print(f"{name}: reduction first -> last window " + ", ".join(
            f"order {o} " + ("- (no error to reduce)" if db is None else f"{db:.1f} dB")
            for o, db in per_order.items()), file=text_out)


def _export(arguments, out):
    if not arguments.nastran and not arguments.adams:
        raise ModelError("export: give --nastran FILE.bdf and/or --adams FILE.adm")
    text_out = _stdout_outputs(arguments, out, "nastran", "adams")
    system = resolve_system(arguments.system)
    written = []
    for option, path, build in (("--nastran", arguments.nastran,
                                 lambda: format_nastran(system, arguments.units, arguments.first_id)),
                                ("--adams", arguments.adams,
                                 lambda: format_adams(system, arguments.units))):
        if path is None:
            continue
        text = build()
        if path == STDIO:
            out.write(text)
        else:
            write_atomic(path, text, option)
            written.append(path)
    if written:
        units = UNIT_SYSTEMS[arguments.units]["names"]
        print(f"{system.name}: wrote {' and '.join(written)} ({units})", file=text_out)


def _report(arguments, out):
    from .report import write_report
    system = resolve_system(arguments.system)
    if arguments.stroke_limit is not None and not arguments.stroke_limit > 0:
        raise ModelError(f"--stroke-limit {arguments.stroke_limit}: must be > 0")
    cases = read_load_cases(arguments.cases) if arguments.cases is not None else None
    f = None
    if (arguments.fmin, arguments.fmax, arguments.points) != (None, None, None):
        # what is not given comes from the system's own band
        band = analysis_settings(system).f_hz
        for name, value in (("fmin", band[0]), ("fmax", band[-1]), ("points", band.size)):
            if getattr(arguments, name) is None:
                setattr(arguments, name, value)
        f = frequency_grid(arguments)
    if arguments.torque is not None and not np.isfinite(arguments.torque):
        raise ModelError(f"--torque {arguments.torque}: must be a finite torque, N m")
    # the command line's own process: the figures are drawn on both cores
    path = write_report(system, arguments.out, f_hz=f, torque=arguments.torque,
                        stroke_limit=arguments.stroke_limit, overwrite=arguments.force,
                        load_cases=cases, processes=2)
    if arguments.json:
        figures = sorted(p.name for p in path.parent.glob("*.png"))
        _print_json({"system": system.name, "html": str(path),
                     "markdown": str(path.with_suffix(".md")), "figures": figures}, out)
        return
    print(f"wrote {path} and {path.with_suffix('.md')} (figures beside them)", file=out)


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

    from .plots import _figure_bytes, _save_figure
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


_SYSTEM_HELP = "a built-in name (see 'examples'), a system file (TOML), or - for standard input"
_UNITS_NOTE = ("Dimensional values are plain SI numbers (degrees for angles, rpm for speeds) or "
               "a number with a unit: '1 mm', '600 rpm', '0.3 N*s/mm'. FILE - is standard "
               "output (standard input for a file read).")

#: ``(subcommand, help, examples)``: the examples become each subcommand's epilog.
_EPILOGS = {
    "examples": ["examples", "examples --json"],
    "example": ["example park-singh-active > my_system.toml"],
    "modes": ["modes park-singh-active", "modes my_system.toml --real --frequency '20 Hz'",
              "example park-singh-active | pt-active-mount modes - --json"],
    "frf": ["frf park-singh-active --fmin 5 --fmax 40 --plot frf.png",
            "frf park-singh-active --xa m1=1.5mm@180deg --torque '120 N*m' --csv frf.csv",
            "frf park-singh-active --csv - | head",
            "frf park-singh-passive --torque 0 --xb xb_z=1mm@0 --fmax 30"],
    "actuator": ["actuator park-singh-active --target rx",
                 ("actuator park-singh-active --target rx --target F_m1_z --stroke-limit '1 mm' "
                  "--plot design.png")],
    "static": ["static park-singh-active --torque '150 N*m' --gear-ratio 3.5",
               "static my_system.toml --deflection-limit '5 mm' --json",
               "static my_system.toml --cases cases.toml"],
    "simulate": ["simulate park-singh-active --rpm 900 --duration '1 s'",
                 "simulate park-singh-active --rpm 900 3000 --duration 4 --order-map map.png",
                 "simulate park-singh-active --rpm 1200 --actuator m1=1mm@90 --csv - > run.csv"],
    "tra": ["tra park-singh-active", "tra park-singh-coupled --band 5 30 --plot energy.png"],
    "optimise": [("optimise park-singh-coupled --vary m1.angles.x=-30:30 --vary "
                  "m1.location.z=-100mm:50mm --out optimised.toml")],
    "fit": ["fit my_mount.csv --orders 3/2 --passive --plot fit.png",
            "fit my_mount.csv --into park-singh-passive --mount m2 --axis z --out with_fit.toml",
            "cat my_mount.csv | pt-active-mount fit - --json",
            "fit rig.csv --per-amplitude --orders 3/2 --passive"],
    "control": ["control park-singh-active --rpm 1500 --duration 10 --plot control.png",
                "control park-singh-active --rpm 1400 1600 --stroke-limit '2 mm' --json",
                "control park-singh-active --rpm 1500 --voice-coil m1=0.05,2e5,20,50,8 --json"],
    "export": ["export park-singh-active --nastran mounts.bdf --adams mounts.adm",
               "export my_system.toml --nastran mounts.inc --units mm-t-s --first-id 9000000"],
    "report": ["report park-singh-active --out report",
               ("report my_system.toml --out my_report --fmax '3000 rpm' --stroke-limit '0.8 mm' "
                "--json")],
}


def _command(commands, name, help):
    epilog = "examples:\n" + "\n".join(f"  {PROG} {line}" for line in _EPILOGS[name]) + \
        "\n\n" + _UNITS_NOTE
    return commands.add_parser(name, help=help, description=help[0].upper() + help[1:] + ".",
                               epilog=epilog, formatter_class=argparse.RawDescriptionHelpFormatter)


def _parser() -> _Parser:
    parser = _Parser(prog=PROG, description="Powertrain mounting systems with active and "
                     "passive mounts (Park & Singh 2009). " + _UNITS_NOTE,
                     epilog=f"'{PROG} COMMAND --help' shows each command's options and examples.")
    parser.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    sub = _command(commands, "examples", "list the built-in systems")
    sub.add_argument("--json", action="store_true", help="print JSON")
    sub.set_defaults(run=_examples)
    sub = _command(commands, "example", "print a built-in system as TOML")
    sub.add_argument("name")
    sub.set_defaults(run=_example)
    sub = _command(commands, "modes", "natural frequencies, damping and kinetic energies")
    sub.add_argument("system", help=_SYSTEM_HELP)
    sub.add_argument("--real", action="store_true",
                     help="the undamped real eigensolution instead of the complex one")
    sub.add_argument("--frequency", type=quantity("Hz"), metavar="HZ",
                     help="with --real: use Re K(j 2 pi HZ) instead of the static stiffness")
    sub.add_argument("--json", action="store_true", help="print JSON")
    sub.set_defaults(run=_modes)
    sub = _command(commands, "frf", "response to a harmonic torque, actuator commands and "
                   "base motion")
    sub.add_argument("system", help=_SYSTEM_HELP)
    _add_grid_options(sub)
    sub.add_argument("--xa", action="append", default=[], metavar="MOUNT=AMPLITUDE@PHASE",
                     help="actuator displacement amplitude (m) and phase against the torque "
                          "(deg), e.g. m1=1.5mm@180; repeat for several active mounts")
    sub.add_argument("--xb", action="append", default=[], metavar="INPUT=AMPLITUDE@PHASE",
                     help="base motion (m) and its phase against the torque (deg): xb_z=1mm@0 "
                          "moves the whole ground (xb_x, xb_y, xb_z), xb_m1_z=1mm@0 one mount's "
                          "base (global axes); repeat for several; see docs/ports.md")
    sub.add_argument("--method", choices=METHODS, default="modal")
    formats = sub.add_mutually_exclusive_group()
    formats.add_argument("--json", action="store_true", help="print JSON")
    formats.add_argument("--csv", metavar="FILE", help="write complex amplitudes as CSV")
    sub.add_argument("--plot", metavar="FILE.png", help="save the six motions as a figure")
    sub.set_defaults(run=_frf)
    sub = _command(commands, "actuator", "optimal actuator amplitude and phase against the "
                   "torque")
    sub.add_argument("system", help=_SYSTEM_HELP)
    sub.add_argument("--target", action="append", required=True, metavar="OUTPUT",
                     help="output to minimise (x..rz, F_<mount>_<axis>, base_Fx..base_Mz, "
                          "x_<point>...); repeat for several")
    sub.add_argument("--stroke-limit", type=quantity("m"), metavar="M",
                     help="largest actuator displacement amplitude, m or with a unit")
    _add_grid_options(sub)
    sub.add_argument("--method", choices=METHODS, default="modal")
    sub.add_argument("--json", action="store_true", help="print JSON")
    sub.add_argument("--plot", metavar="FILE.png", help="save commands and targets as a figure")
    sub.set_defaults(run=_actuator)
    sub = _command(commands, "static", "static sag and mount loads (K(0))")
    sub.add_argument("system", help=_SYSTEM_HELP)
    sub.add_argument("--torque", type=quantity("N*m"), default=0.0, metavar="NM",
                     help="mean engine torque about the crank axis, N m (default 0)")
    sub.add_argument("--gear-ratio", type=float, metavar="I",
                     help="the powertrain carries I times the torque (gearbox reaction)")
    sub.add_argument("--g", type=quantity("m/s^2"), default=9.80665, metavar="M/S2",
                     help="gravitational acceleration along -Z (default 9.80665)")
    sub.add_argument("--no-gravity", action="store_true", help="leave the weight out")
    sub.add_argument("--deflection-limit", type=quantity("m"), metavar="M",
                     help="flag elements deflected more than this, m or with a unit")
    sub.add_argument("--cases", metavar="CASES.toml",
                     help="a load-case file: nonlinear statics on its curves, one result and "
                          "linearised modes per case")
    sub.add_argument("--json", action="store_true", help="print JSON")
    sub.set_defaults(run=_static)
    sub = _command(commands, "simulate", "time response to the engine torque pulsation")
    sub.add_argument("system", help=_SYSTEM_HELP)
    _add_run_options(sub, 2.0, 2.5e-4, "amplitude of the torque order")
    sub.add_argument("--order", type=float, help="torque order (default: the firing order)")
    sub.add_argument("--mean-torque", type=quantity("N*m"), default=0.0, metavar="NM",
                     help="mean engine torque, N m (default 0)")
    sub.add_argument("--actuator", action="append", default=[],
                     metavar="MOUNT=AMPLITUDE@PHASE",
                     help="actuator displacement locked to the torque order (m, deg); "
                          "repeatable")
    formats = sub.add_mutually_exclusive_group()
    formats.add_argument("--json", action="store_true", help="print peaks and RMS as JSON")
    formats.add_argument("--csv", metavar="FILE",
                         help="write time, rpm, inputs and outputs as CSV")
    sub.add_argument("--plot", metavar="FILE.png", help="save the six motions over time")
    sub.add_argument("--order-map", metavar="FILE.png",
                     help="with a run-up: save the rpm-order map of the roll")
    sub.set_defaults(run=_simulate)
    sub = _command(commands, "tra", "torque roll axis, elastic axes, decoupling verdict")
    sub.add_argument("system", help=_SYSTEM_HELP)
    sub.add_argument("--threshold", type=float, default=0.95,
                     help="roll-mode purity needed for 'decoupled' (default 0.95)")
    sub.add_argument("--band", type=quantity("Hz"), nargs=2, metavar=("FMIN", "FMAX"),
                     help="band for the response-based index, Hz")
    sub.add_argument("--points", type=int, default=99, help="points in the band (default 99)")
    sub.add_argument("--check-frequency", type=quantity("Hz"), action="append", metavar="HZ",
                     help="also check the conditions with K(j w) at this frequency; repeatable")
    sub.add_argument("--tolerance", type=float, default=1e-6,
                     help="relative tolerance of the decoupling conditions (default 1e-6)")
    sub.add_argument("--stiffness-frequency", type=quantity("Hz"), metavar="HZ",
                     help="elastic axes from Re K(j w) at this frequency (default K(0))")
    sub.add_argument("--json", action="store_true", help="print JSON")
    sub.add_argument("--plot", metavar="FILE.png", help="save the kinetic-energy matrix")
    sub.set_defaults(run=_tra)
    sub = _command(commands, "optimise", "optimise the layout for TRA decoupling")
    sub.add_argument("system", help=_SYSTEM_HELP)
    sub.add_argument("--vary", action="append", required=True, metavar="NAME=LOW:HIGH",
                     help="a parameter and its bounds (SI, degrees for angles, or with units), "
                          "e.g. m1.angles.x=-30:30 or m1.location.z=-100mm:50mm; repeatable")
    sub.add_argument("--window", metavar="FLOW:FHIGH", help="body modes within this band, Hz")
    sub.add_argument("--separation", type=quantity("Hz"), metavar="HZ",
                     help="least gap between neighbouring body modes, Hz")
    sub.add_argument("--method", default="L-BFGS-B",
                     choices=("L-BFGS-B", "Powell", "Nelder-Mead", "differential_evolution"))
    sub.add_argument("--maxiter", type=int, default=200)
    sub.add_argument("--out", required=True, metavar="NEW.toml",
                     help="the optimised system (not the input file; - for standard output)")
    sub.add_argument("--json", action="store_true", help="print JSON")
    sub.add_argument("--plot", metavar="FILE.png", help="save before/after figures")
    sub.set_defaults(run=_optimise)
    sub = _command(commands, "fit", "fit a transfer function to a measured dynamic stiffness "
                   "(CSV)")
    sub.add_argument("data", help="measurement CSV: frequency [Hz] and k, c or |K|, loss angle "
                                  "or K', K'' with units; - for standard input")
    sub.add_argument("--orders", default="auto", metavar="B/A",
                     help="numerator/denominator orders, e.g. 1/0 (rubber) or 3/2; default auto")
    sub.add_argument("--passive", action="store_true",
                     help="constrain c(w) >= 0 at all frequencies")
    sub.add_argument("--json", action="store_true", help="print JSON")
    sub.add_argument("--plot", metavar="FILE.png", help="save measured vs fitted k and c")
    sub.add_argument("--into", metavar="SYSTEM", help="a system to put the fitted element in")
    sub.add_argument("--mount", help="with --into: the mount")
    sub.add_argument("--axis", choices=("x", "y", "z"), help="with --into: the axis")
    sub.add_argument("--out", metavar="NEW.toml",
                     help="with --into: the new system file (not the --into file; - for "
                          "standard output)")
    sub.add_argument("--replace-actuator", action="store_true",
                     help="with --into: replace an active element (its actuator input goes)")
    sub.add_argument("--amplitude", type=quantity("m"), metavar="M",
                     help="the block to fit in a file with several amplitude blocks")
    sub.add_argument("--per-amplitude", action="store_true",
                     help="fit every amplitude (preload) block of the file")
    sub.add_argument("--encoding", default="auto",
                     help="the file's encoding: auto (a byte-order mark, else UTF-8, else "
                          "cp1252), or e.g. utf-8, utf-16, cp1252")
    sub.add_argument("--skip-rows", type=int, default=0, metavar="N",
                     help="lines to pass over at the top (a preamble before the header row "
                          "is passed over anyway)")
    sub.add_argument("--columns", action="append", metavar="ROLE=NAME",
                     help="name a column's role where the header's names are not known, e.g. "
                          "frequency=Freq,magnitude=Kdyn,loss_angle=Phi (roles: "
                          "frequency, k, c, magnitude, loss angle, tan delta, storage, loss, "
                          "amplitude, preload; a 0-based index also works)")
    sub.set_defaults(run=_fit)
    sub = _command(commands, "control", "run a filtered-x LMS controller against the plant")
    sub.add_argument("system", help=_SYSTEM_HELP)
    _add_run_options(sub, 10.0, 5e-4, "amplitude of each torque order")
    sub.add_argument("--order", type=float, action="append",
                     help="a torque order to cancel; repeatable (default the firing order)")
    sub.add_argument("--target", action="append", metavar="OUTPUT",
                     help="an error sensor; repeatable (default the roll)")
    sub.add_argument("--step", type=float, help="normalised step (default a quarter of the "
                                                "exact stability bound)")
    sub.add_argument("--leak", type=float, default=0.0, help="leakage per sample (default 0)")
    sub.add_argument("--stroke-limit", type=quantity("m"), metavar="M",
                     help="actuator stroke limit, m or with a unit")
    sub.add_argument("--voice-coil", action="append", default=[],
                     metavar="MOUNT=MASS,K,C,BL[,IMAX]",
                     help="drive the mount through a voice-coil actuator (current in): its "
                          "peak current and force go into the summary; repeatable")
    sub.add_argument("--json", action="store_true", help="print a JSON summary")
    sub.add_argument("--plot", metavar="FILE.png",
                     help="save the error spectra and the convergence of each order")
    sub.set_defaults(run=_control)
    sub = _command(commands, "export", "write the system as a Nastran deck and/or an Adams "
                   "dataset")
    sub.add_argument("system", help=_SYSTEM_HELP)
    sub.add_argument("--nastran", metavar="FILE.bdf",
                     help="bulk-data INCLUDE file: GRID, CONM2, RBE2, CBUSH/PBUSH(T), TABLED1")
    sub.add_argument("--adams", metavar="FILE.adm", help="Adams/Solver dataset with BUSHINGs")
    sub.add_argument("--units", choices=tuple(UNIT_SYSTEMS), default="SI",
                     help="unit system of the numbers written (default SI)")
    sub.add_argument("--first-id", type=int, default=1, metavar="N",
                     help="first Nastran id of each kind (default 1)")
    sub.set_defaults(run=_export)
    sub = _command(commands, "report", "write an HTML (and Markdown) report of a system")
    sub.add_argument("system", nargs="?", default="park-singh-active",
                     help=_SYSTEM_HELP + " (default park-singh-active)")
    sub.add_argument("--out", default="report", metavar="DIR",
                     help="folder for report.html, report.md and the figures (default report)")
    sub.add_argument("--torque", type=quantity("N*m"), metavar="NM",
                     help="harmonic torque amplitude, N m or with a unit (default: the "
                          "engine's firing-order torque, else 100)")
    sub.add_argument("--fmin", type=quantity("Hz"), metavar="HZ",
                     help="lowest frequency, Hz or with a unit (default: from the modes)")
    sub.add_argument("--fmax", type=quantity("Hz"), metavar="HZ",
                     help="highest frequency, Hz or with a unit (default: 1.3 x the highest "
                          "mode and the engine's firing order at its top speed, rounded up)")
    sub.add_argument("--points", type=int, metavar="N",
                     help="number of frequencies, ends included (default: 0.1 Hz steps)")
    sub.add_argument("--stroke-limit", type=quantity("m"), default=DEFAULT_STROKE, metavar="M",
                     help="actuator stroke limit of the actuator section, m or with a unit "
                          f"(default {DEFAULT_STROKE:g})")
    sub.add_argument("--force", action="store_true",
                     help="write into a non-empty folder that is not an earlier report")
    sub.add_argument("--cases", metavar="CASES.toml",
                     help="a load-case file: a section with each case's equilibrium and modes")
    sub.add_argument("--json", action="store_true", help="print the files written as JSON")
    sub.set_defaults(run=_report)
    return parser


def main(argv=None, out=None) -> int:
    """Run the command line; returns the exit status (0, or 2 for bad input)."""
    out = sys.stdout if out is None else out

    def show(message, category, filename, lineno, file=None, line=None):
        # a warning of the API (a loop that will not converge in time, a non-passive element)
        # is one line of the command's own, as its errors are
        print(f"{PROG}: warning: {' '.join(str(message).split())}", file=sys.stderr)
    try:
        with warnings.catch_warnings():
            warnings.showwarning = show
            arguments = _parser().parse_args(argv)
            arguments.run(arguments, out)
    except (_UsageError, ModelError, ModelTypeError, OutputError) as error:
        message = " ".join(str(error).split())
        print(f"{PROG}: error: {message}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())


def main_entry() -> None:
    """Console-script entry point: exits with `main`'s status; quietly when the pipe closes."""
    try:
        status = main()
        sys.stdout.flush()
    except BrokenPipeError:  # e.g. `pt-active-mount modes x | head -3`
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        status = 1
    # the work is done and written: no final collection over the ~10^6 objects that numpy,
    # scipy, matplotlib and python-control hold (it took 0.3-0.4 s of every run's exit)
    gc.freeze()
    sys.exit(status)
