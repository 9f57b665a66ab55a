"""The ``pt-active-mount`` command line: a thin layer over the public API.

Bad input prints one line on stderr and exits with status 2.
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import io
import json
import os
import re
import sys

import numpy as np

from .. import __version__
from ..analyses.actuator import design_actuator
from ..analyses.decoupling import decoupling_report
from ..analyses.engine import engine_order, engine_torque, rpm_ramp
from ..analyses.modes import complex_modes, real_modes
from ..analyses.responses import METHODS, harmonic_response
from ..analyses.statics import static_analysis
from ..analyses.timedomain import harmonic_command, rpm_order_map, simulate
from ..elements.fitting import fit_dynamic_stiffness
from ..errors import ModelError, ModelTypeError, OutputError
from ..io.examples import example, example_names
from ..io.files import write_atomic
from ..io.measurements import read_measurement
from ..io.system_file import dumps, load, save
from ..studies.optimisation import optimise_layout
from .plots import plot_rpm_order_map

__all__ = ["main"]

PROG = "pt-active-mount"

#: Upper bounds of the sizes the command line takes (a typo should not run for an hour).
MAX_POINTS = 1_000_000
MAX_STEPS = 10_000_000


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, no usage block
        raise _UsageError(message)


class _UsageError(Exception):
    pass


def resolve_system(spec: str):
    """A built-in example by name, or a system file (TOML) by path."""
    if spec in example_names():
        return example(spec)
    if os.path.exists(spec):
        return load(spec)
    raise ModelError(f"SYSTEM = {spec!r}: neither a built-in example ({', '.join(example_names())})"
                     " nor an existing file")


def _print_json(document, out):
    json.dump(document, out)
    out.write("\n")


def _examples(arguments, out):
    for name in example_names():
        print(f"{name:<22} {example(name).description}", file=out)


def _example(arguments, out):
    if arguments.name not in example_names():
        raise ModelError(f"NAME = {arguments.name!r}: unknown; the built-ins are "
                         f"{', '.join(example_names())}")
    out.write(dumps(example(arguments.name)))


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


def parse_actuator(text: str) -> tuple:
    """``MOUNT=AMPLITUDE_M@PHASE_DEG`` -> (mount, amplitude in m, phase in degrees)."""
    match = _XA.match(text)
    if not match:
        raise ModelError(f"--xa {text!r}: must be MOUNT=AMPLITUDE_M@PHASE_DEG, e.g. m1=1.5e-3@180")
    try:
        amplitude, phase = float(match["amplitude"]), float(match["phase"])
    except ValueError:
        raise ModelError(f"--xa {text!r}: amplitude and phase must be numbers (m and degrees)") \
            from None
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
    if hasattr(arguments, "torque") and not np.isfinite(arguments.torque):
        raise ModelError(f"--torque {arguments.torque}: must be a finite torque, N m")
    return np.linspace(arguments.fmin, arguments.fmax, arguments.points)


def _add_grid_options(parser):
    parser.add_argument("--torque", type=float, default=100.0, metavar="NM",
                        help="engine torque amplitude, N m (default 100)")
    parser.add_argument("--fmin", type=float, default=1.0, metavar="HZ",
                        help="lowest frequency, Hz (default 1)")
    parser.add_argument("--fmax", type=float, default=50.0, metavar="HZ",
                        help="highest frequency, Hz (default 50)")
    parser.add_argument("--points", type=int, default=491, metavar="N",
                        help="number of frequencies, ends included (default 491)")


def _frf(arguments, out):
    system = resolve_system(arguments.system)
    f = frequency_grid(arguments)
    actuators = {}
    for text in arguments.xa:
        mount, amplitude, phase = parse_actuator(text)
        if mount in actuators:
            raise ModelError(f"--xa {text!r}: mount {mount!r} is given twice")
        actuators[mount] = (amplitude, phase)
    response = harmonic_response(system, f, torque=arguments.torque, commands=actuators,
                                 method=arguments.method)
    if arguments.plot:
        _save_plot(response.plot, arguments.plot)
    if arguments.json:
        _print_json(response.as_dict(), out)
        return
    if arguments.csv:
        _write_csv(response, arguments.csv)
    commands = ", ".join(f"{m}: {a:g} m at {p:g} deg" for m, (a, p) in actuators.items())
    print(f"{system.name}: response to T = {arguments.torque:g} N m"
          f"{' with ' + commands if commands else ''}, {f[0]:g}-{f[-1]:g} Hz, "
          f"{len(f)} points, method {arguments.method}", file=out)
    print(response.table(), file=out)


def _actuator(arguments, out):
    system = resolve_system(arguments.system)
    f = frequency_grid(arguments)
    design = design_actuator(system, f, torque=arguments.torque, targets=arguments.target,
                             stroke_limit=arguments.stroke_limit, method=arguments.method)
    if arguments.plot:
        _save_plot(design.plot, arguments.plot)
    if arguments.json:
        _print_json(design.as_dict(), out)
        return
    limit = "none" if arguments.stroke_limit is None else f"{arguments.stroke_limit:g} m"
    print(f"{system.name}: optimal actuator commands minimising {', '.join(design.targets)} "
          f"under T = {arguments.torque:g} N m, stroke limit {limit}, method {arguments.method}",
          file=out)
    print(design.table(), file=out)
    print("reduction in dB against the actuators off; what the optimum does elsewhere:", file=out)
    print(design.coupling_table(), file=out)


def _static(arguments, out):
    system = resolve_system(arguments.system)
    result = static_analysis(system, torque=arguments.torque, gear_ratio=arguments.gear_ratio,
                             deflection_limit=arguments.deflection_limit,
                             gravity=None if arguments.no_gravity else
                             (0.0, 0.0, -arguments.g))
    if arguments.json:
        _print_json(result.as_dict(), out)
        return
    gravity = "no gravity" if arguments.no_gravity else f"g = {arguments.g:g} m/s^2 along -Z"
    print(f"{system.name}: static equilibrium under {gravity}, mean torque "
          f"{arguments.torque:g} N m (static stiffness K(0) of every element)", file=out)
    print(result.table(), file=out)


def _simulate(arguments, out):
    system = resolve_system(arguments.system)
    if len(arguments.rpm) > 2:
        raise ModelError(f"--rpm {' '.join(map(str, arguments.rpm))}: give one speed, or a start "
                         "and an end speed for a run-up")
    if min(arguments.rpm) <= 0:
        raise ModelError(f"--rpm {' '.join(map(str, arguments.rpm))}: speeds must be > 0")
    for option, value in (("--duration", arguments.duration), ("--dt", arguments.dt),
                          ("--torque", arguments.torque), ("--mean-torque", arguments.mean_torque)):
        if not np.isfinite(value):
            raise ModelError(f"{option} {value}: must be finite")
    if arguments.dt > 0 and arguments.duration / arguments.dt > MAX_STEPS:
        raise ModelError(f"--duration {arguments.duration} --dt {arguments.dt}: "
                         f"{arguments.duration / arguments.dt:.3g} time steps is more than "
                         f"{MAX_STEPS:,}; use a longer --dt or a shorter --duration")
    if not arguments.duration > 0 or not arguments.dt > 0 or arguments.dt >= arguments.duration:
        raise ModelError(f"--duration {arguments.duration} --dt {arguments.dt}: both must be > 0 "
                         "and dt < duration")
    order = arguments.order if arguments.order is not None else \
        engine_order(arguments.cylinders, arguments.strokes)
    steps = int(round(arguments.duration / arguments.dt))
    t = np.linspace(0.0, steps * arguments.dt, steps + 1)
    rpm = rpm_ramp(t, arguments.rpm[0], arguments.rpm[-1])
    torque = engine_torque(t, rpm, {order: (arguments.torque, 0.0)}, mean=arguments.mean_torque)
    actuators = {}
    for text in arguments.actuator:
        mount, amplitude, phase = parse_actuator(text)
        actuators[mount] = harmonic_command(t, rpm, order, amplitude, phase)
    response = simulate(system, t, torque=torque, commands=actuators)
    if arguments.plot:
        _save_plot(response.plot, arguments.plot)
    if arguments.order_map:
        if len(arguments.rpm) != 2:
            raise ModelError("--order-map needs a run-up: --rpm START END")
        roll = system.roll_dof
        _save_plot(lambda: plot_rpm_order_map(*rpm_order_map(response, rpm, roll), output=roll),
                   arguments.order_map, "--order-map")
    if arguments.csv:
        _write_time_csv(response, rpm, arguments.csv)
    speed = f"{arguments.rpm[0]:g} rpm" if len(arguments.rpm) == 1 else \
        f"run-up {arguments.rpm[0]:g} -> {arguments.rpm[-1]:g} rpm"
    print(f"{system.name}: {speed}, order {order:g} of {arguments.torque:g} N m (mean "
          f"{arguments.mean_torque:g} N m), {t[-1]:g} s in steps of {arguments.dt:g} s", file=out)
    print(response.table(), file=out)


def _write_rows(path, header, rows):
    """A CSV file written atomically (``--csv``)."""
    text = io.StringIO()
    writer = csv.writer(text)
    writer.writerow(header)
    writer.writerows(rows)
    write_atomic(path, text.getvalue(), "--csv")


def _write_time_csv(response, rpm, path):
    columns = np.vstack([response.time, rpm, response.inputs, response.outputs])
    _write_rows(path, ["time_s", "rpm"] + list(response.input_labels)
                + list(response.output_labels),
                ([repr(float(v)) for v in column] for column in columns.T))


def _tra(arguments, out):
    system = resolve_system(arguments.system)
    band = None
    if arguments.band:
        low, high = arguments.band
        if not 0 <= low < high:
            raise ModelError(f"--band {low:g} {high:g}: must be 0 <= FMIN < FMAX")
        band = np.linspace(low, high, arguments.points)
    report = decoupling_report(system, threshold=arguments.threshold, band_hz=band,
                               f_hz=arguments.check_frequency or (),
                               tolerance=arguments.tolerance,
                               stiffness_frequency_hz=arguments.stiffness_frequency)
    if arguments.plot:
        _save_plot(report.plot, arguments.plot)
    if arguments.json:
        _print_json(report.as_dict(), out)
        return
    print(report.table(), file=out)


_RANGE = re.compile(r"^(?P<name>[^=]+)=(?P<low>[^:]+):(?P<high>[^:]+)$")


def _bounds(text, option):
    match = _RANGE.match(text)
    if not match:
        raise ModelError(f"{option} {text!r}: must be NAME=LOW:HIGH, e.g. m1.location.z=-0.1:0.05")
    try:
        return match["name"].strip(), (float(match["low"]), float(match["high"]))
    except ValueError:
        raise ModelError(f"{option} {text!r}: LOW and HIGH must be numbers (SI, degrees for "
                         "angles)") from None


def _optimise(arguments, out):
    system = resolve_system(arguments.system)
    variables = dict(_bounds(text, "--vary") for text in arguments.vary)
    window = None
    if arguments.window:
        _, window = _bounds(f"window={arguments.window}", "--window")
    result = optimise_layout(system, variables, band_hz=window,
                             min_separation_hz=arguments.separation, method=arguments.method,
                             maxiter=arguments.maxiter)
    save(result.system, arguments.out)
    if arguments.plot:
        _save_plot(result.plot, arguments.plot)
    if arguments.json:
        _print_json(result.as_dict(), out)
        return
    print(result.table(), file=out)
    print(f"wrote {arguments.out}", file=out)


def _fit(arguments, out):
    if arguments.orders == "auto":
        orders = "auto"
    else:
        match = re.match(r"^(\d+)/(\d+)$", arguments.orders)
        if not match:
            raise ModelError(f"--orders {arguments.orders!r}: must be B/A (numerator/denominator "
                             "orders, e.g. 3/2) or auto")
        orders = (int(match[1]), int(match[2]))
    if any(v is not None for v in (arguments.into, arguments.mount, arguments.axis,
                                   arguments.out)) and \
            not all(v is not None for v in (arguments.into, arguments.mount, arguments.axis,
                                            arguments.out)):
        raise ModelError("--into, --mount, --axis and --out go together: the system, the mount "
                         "and axis to replace, and the new system file")
    fit = fit_dynamic_stiffness(read_measurement(arguments.data), orders,
                                passive=arguments.passive)
    if arguments.plot:
        _save_plot(fit.plot, arguments.plot)
    if arguments.into:
        system = resolve_system(arguments.into)
        mounts = {m.name: m for m in system.mounts}
        if arguments.mount not in mounts:
            raise ModelError(f"--mount {arguments.mount!r}: {system.name!r} has mounts "
                             f"{list(mounts)}")
        mounts[arguments.mount] = dataclasses.replace(mounts[arguments.mount],
                                                      **{arguments.axis: fit.element})
        save(system.replace(mounts=[mounts[m.name] for m in system.mounts]), arguments.out)
    if arguments.json:
        _print_json(fit.as_dict(), out)
        return
    print(f"{arguments.data}: {len(fit.f_hz)} points, {fit.f_hz[0]:g}-"
          f"{fit.f_hz[-1]:g} Hz", file=out)
    print(fit.table(), file=out)
    if arguments.into:
        print(f"wrote {arguments.out}: {arguments.mount}.{arguments.axis} is the fit", file=out)


def _report(arguments, out):
    from .report import write_report
    system = resolve_system(arguments.system)
    if arguments.stroke_limit is not None and not arguments.stroke_limit > 0:
        raise ModelError(f"--stroke-limit {arguments.stroke_limit}: must be > 0")
    path = write_report(system, arguments.out, f_hz=frequency_grid(arguments),
                        torque=arguments.torque, stroke_limit=arguments.stroke_limit,
                        overwrite=arguments.force)
    print(f"wrote {path} and {path.with_suffix('.md')} (figures beside them)", file=out)


def _write_csv(response, path):
    parts = np.stack([response.amplitudes.real, response.amplitudes.imag], axis=1)
    columns = np.vstack([response.f_hz[None], parts.reshape(-1, len(response.f_hz))])
    _write_rows(path, ["frequency_hz"] + [f"{o}_{part}" for o in response.outputs
                                          for part in ("real", "imag")],
                ([repr(float(v)) for v in column] for column in columns.T))


def _save_plot(draw, path, option="--plot"):
    """Draw headless (``draw()`` returns a ControlPlot), write the figure atomically, close it."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .plots import save_figure
    plot = draw()
    try:
        save_figure(plot.figure, path, name=option)
    finally:
        plt.close(plot.figure)


def _parser() -> _Parser:
    parser = _Parser(prog=PROG, description="Powertrain mounting systems with active and "
                     "passive mounts (Park & Singh 2009).")
    parser.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    sub = commands.add_parser("examples", help="list the built-in systems")
    sub.set_defaults(run=_examples)
    sub = commands.add_parser("example", help="print a built-in system as TOML")
    sub.add_argument("name")
    sub.set_defaults(run=_example)
    sub = commands.add_parser("modes", help="natural frequencies, damping and kinetic energies")
    sub.add_argument("system", help="a built-in name or a system file (TOML)")
    sub.add_argument("--real", action="store_true",
                     help="the undamped real eigensolution instead of the complex one")
    sub.add_argument("--frequency", type=float, metavar="HZ",
                     help="with --real: use Re K(j 2 pi HZ) instead of the static stiffness")
    sub.add_argument("--json", action="store_true", help="print JSON")
    sub.set_defaults(run=_modes)
    sub = commands.add_parser("frf", help="response to a harmonic torque and actuator commands")
    sub.add_argument("system", help="a built-in name or a system file (TOML)")
    _add_grid_options(sub)
    sub.add_argument("--xa", action="append", default=[], metavar="MOUNT=AMPLITUDE_M@PHASE_DEG",
                     help="actuator displacement amplitude (m) and phase against the torque "
                          "(deg); repeat for several active mounts")
    sub.add_argument("--method", choices=METHODS, default="modal")
    formats = sub.add_mutually_exclusive_group()
    formats.add_argument("--json", action="store_true", help="print JSON")
    formats.add_argument("--csv", metavar="FILE", help="write complex amplitudes as CSV")
    sub.add_argument("--plot", metavar="FILE.png", help="save the six motions as a figure")
    sub.set_defaults(run=_frf)
    sub = commands.add_parser("actuator", help="optimal actuator amplitude and phase against "
                              "the torque")
    sub.add_argument("system", help="a built-in name or a system file (TOML)")
    sub.add_argument("--target", action="append", required=True, metavar="OUTPUT",
                     help="output to minimise (x..rz, F_<mount>_<axis>, base_Fx..base_Mz, "
                          "x_<point>...); repeat for several")
    sub.add_argument("--stroke-limit", type=float, metavar="M",
                     help="largest actuator displacement amplitude, m")
    _add_grid_options(sub)
    sub.add_argument("--method", choices=METHODS, default="modal")
    sub.add_argument("--json", action="store_true", help="print JSON")
    sub.add_argument("--plot", metavar="FILE.png", help="save commands and targets as a figure")
    sub.set_defaults(run=_actuator)
    sub = commands.add_parser("static", help="static sag and mount loads (K(0))")
    sub.add_argument("system", help="a built-in name or a system file (TOML)")
    sub.add_argument("--torque", type=float, default=0.0, metavar="NM",
                     help="mean engine torque about the crank axis, N m (default 0)")
    sub.add_argument("--gear-ratio", type=float, metavar="I",
                     help="the powertrain carries I times the torque (gearbox reaction)")
    sub.add_argument("--g", type=float, default=9.80665, metavar="M/S2",
                     help="gravitational acceleration along -Z (default 9.80665)")
    sub.add_argument("--no-gravity", action="store_true", help="leave the weight out")
    sub.add_argument("--deflection-limit", type=float, metavar="M",
                     help="flag elements deflected more than this, m")
    sub.add_argument("--json", action="store_true", help="print JSON")
    sub.set_defaults(run=_static)
    sub = commands.add_parser("simulate", help="time response to the engine torque pulsation")
    sub.add_argument("system", help="a built-in name or a system file (TOML)")
    sub.add_argument("--rpm", type=float, nargs="+", required=True, metavar="RPM",
                     help="engine speed, or START END for a linear run-up over the duration")
    sub.add_argument("--duration", type=float, default=2.0, metavar="S",
                     help="simulated time, s (default 2)")
    sub.add_argument("--dt", type=float, default=2.5e-4, metavar="S",
                     help="time step, s (default 2.5e-4)")
    sub.add_argument("--cylinders", type=int, default=4, help="cylinders (default 4)")
    sub.add_argument("--strokes", type=int, default=4, choices=(2, 4))
    sub.add_argument("--order", type=float, help="torque order (default: the firing order)")
    sub.add_argument("--torque", type=float, default=100.0, metavar="NM",
                     help="amplitude of the torque order, N m (default 100)")
    sub.add_argument("--mean-torque", type=float, default=0.0, metavar="NM",
                     help="mean engine torque, N m (default 0)")
    sub.add_argument("--actuator", action="append", default=[],
                     metavar="MOUNT=AMPLITUDE_M@PHASE_DEG",
                     help="actuator displacement locked to the torque order; repeatable")
    sub.add_argument("--csv", metavar="FILE", help="write time, rpm, inputs and outputs as CSV")
    sub.add_argument("--plot", metavar="FILE.png", help="save the six motions over time")
    sub.add_argument("--order-map", metavar="FILE.png",
                     help="with a run-up: save the rpm-order map of the roll")
    sub.set_defaults(run=_simulate)
    sub = commands.add_parser("tra", help="torque roll axis, elastic axes, decoupling verdict")
    sub.add_argument("system", help="a built-in name or a system file (TOML)")
    sub.add_argument("--threshold", type=float, default=0.95,
                     help="roll-mode purity needed for 'decoupled' (default 0.95)")
    sub.add_argument("--band", type=float, nargs=2, metavar=("FMIN", "FMAX"),
                     help="band for the response-based index, Hz")
    sub.add_argument("--points", type=int, default=99, help="points in the band (default 99)")
    sub.add_argument("--check-frequency", type=float, action="append", metavar="HZ",
                     help="also check the conditions with K(j w) at this frequency; repeatable")
    sub.add_argument("--tolerance", type=float, default=1e-6,
                     help="relative tolerance of the decoupling conditions (default 1e-6)")
    sub.add_argument("--stiffness-frequency", type=float, metavar="HZ",
                     help="elastic axes from Re K(j w) at this frequency (default K(0))")
    sub.add_argument("--json", action="store_true", help="print JSON")
    sub.add_argument("--plot", metavar="FILE.png", help="save the kinetic-energy matrix")
    sub.set_defaults(run=_tra)
    sub = commands.add_parser("optimise", help="optimise the layout for TRA decoupling")
    sub.add_argument("system", help="a built-in name or a system file (TOML)")
    sub.add_argument("--vary", action="append", required=True, metavar="NAME=LOW:HIGH",
                     help="a parameter and its bounds (SI; degrees for angles), e.g. "
                          "m1.angles.x=-30:30; repeatable")
    sub.add_argument("--window", metavar="FLOW:FHIGH", help="body modes within this band, Hz")
    sub.add_argument("--separation", type=float, metavar="HZ",
                     help="least gap between neighbouring body modes, Hz")
    sub.add_argument("--method", default="L-BFGS-B",
                     choices=("L-BFGS-B", "Powell", "Nelder-Mead", "differential_evolution"))
    sub.add_argument("--maxiter", type=int, default=200)
    sub.add_argument("--out", required=True, metavar="NEW.toml", help="the optimised system")
    sub.add_argument("--json", action="store_true", help="print JSON")
    sub.add_argument("--plot", metavar="FILE.png", help="save before/after figures")
    sub.set_defaults(run=_optimise)
    sub = commands.add_parser("fit", help="fit a transfer function to a measured dynamic "
                              "stiffness (CSV)")
    sub.add_argument("data", help="measurement CSV: frequency [Hz] and k, c or |K|, loss angle "
                                  "or K', K'' with units")
    sub.add_argument("--orders", default="auto", metavar="B/A",
                     help="numerator/denominator orders, e.g. 1/0 (rubber) or 3/2; default auto")
    sub.add_argument("--passive", action="store_true", help="constrain c(w) >= 0 at all frequencies")
    sub.add_argument("--json", action="store_true", help="print JSON")
    sub.add_argument("--plot", metavar="FILE.png", help="save measured vs fitted k and c")
    sub.add_argument("--into", metavar="SYSTEM", help="a system to put the fitted element in")
    sub.add_argument("--mount", help="with --into: the mount")
    sub.add_argument("--axis", choices=("x", "y", "z"), help="with --into: the axis")
    sub.add_argument("--out", metavar="NEW.toml", help="with --into: the new system file")
    sub.set_defaults(run=_fit)
    sub = commands.add_parser("report", help="write an HTML (and Markdown) report of a system")
    sub.add_argument("system", nargs="?", default="park-singh-active",
                     help="a built-in name or a system file (default park-singh-active)")
    sub.add_argument("--out", default="report", metavar="DIR",
                     help="folder for report.html, report.md and the figures (default report)")
    _add_grid_options(sub)
    sub.add_argument("--stroke-limit", type=float, default=1e-3, metavar="M",
                     help="actuator stroke limit of the actuator section, m (default 1e-3)")
    sub.add_argument("--force", action="store_true",
                     help="write into a non-empty folder that is not an earlier report")
    sub.set_defaults(run=_report)
    return parser


def main(argv=None, out=None) -> int:
    """Run the command line; returns the exit status (0, or 2 for bad input)."""
    out = sys.stdout if out is None else out
    try:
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
    sys.exit(status)
