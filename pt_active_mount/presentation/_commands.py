"""The command line's subcommands: each reads its options, calls the API and prints the answer
first (tables, JSON or files); no analysis is done here."""

from __future__ import annotations

import pathlib
import re

import numpy as np

from ..analyses.actuator import design_actuator
from ..analyses.adaptive import fxlms
from ..analyses.decoupling import decoupling_report
from ..analyses.engine import engine_order, engine_torque
from ..analyses.load_cases import solve_load_cases
from ..analyses.modes import complex_modes, real_modes
from ..analyses.harmonic import harmonic_response
from ..analyses.statics import static_analysis
from ..analyses.settings import analysis_settings
from ..analyses.timedomain import harmonic_command, rpm_order_map, simulate
from ..analyses.transfer_paths import order_path_contributions, path_contributions
from ..elements.actuators import VoiceCoilActuator
from ..elements.fitting import fit_amplitude_tables, fit_dynamic_stiffness
from ..errors import ModelError, OutputError
from ..io.adams import format_adams
from ..io.examples import example, example_names
from ..io.files import write_atomic
from ..io.load_case_file import read_load_cases
from ..io.measurements import (SAMPLE_NAMES, parse_amplitude_tables, parse_measurement,
                               read_amplitude_tables, read_measurement, sample_data)
from ..io.nastran import UNIT_SYSTEMS, format_nastran
from ..io.system_file import format_system
from ..model.parameters import parameter_unit
from ..studies.optimisation import optimise_layout
from ..studies.placement import place_actuators
from ..units import to_si
from ..rig.channels import read_channels
from ..rig.correlation import correlate_frfs, correlate_modes, model_frfs
from ..rig.estimation import estimate_frf
from ..rig.identification import identify_path
from ..rig.modal_analysis import identify_modes
from ..rig.path_file import read_path, write_path
from ..rig.samples import sample_campaign
from ..rig.tpa import inverse_forces, mount_motions, mount_stiffness_forces, path_frf
from ..rig.speed import rpm_frequency_map, tacho_pulses
from ..rig.uff import read_uff, write_uff
from ..rig.updating import update_model
from ..analyses.timedomain import track_orders
from ..model.parameters import get_parameter
from .time_plots import plot_rpm_order_map
from .report import write_report
from ._options import (MAX_POINTS, STDIO, _stdin_text, resolve_system, _write_system, _print_json,
                      parse_actuator, frequency_grid, run_grid, _write_time_csv, _bounds,
                      _stdout_outputs, _columns, _write_csv, _save_plot, _write_rows)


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


def _samples(arguments, out):
    files = {path.name: path for path in sample_campaign().values()}
    files.update({f"{name}_mount.csv": sample_data(name) for name in SAMPLE_NAMES})
    folder = pathlib.Path(arguments.out)
    if folder.exists() and not folder.is_dir():
        raise ModelError(f"--out {arguments.out}: is a file, not a folder")
    there = sorted(name for name in files if (folder / name).exists())
    if there and not arguments.force:
        raise ModelError(f"--out {arguments.out}: holds {', '.join(there)} already; nothing "
                         "was written (--force replaces them)")
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise OutputError(f"--out {arguments.out}: cannot make the folder "
                          f"({error.strerror or error})") from None
    written = [str(write_atomic(folder / name, source.read_bytes(), "--out"))
               for name, source in files.items()]
    if arguments.json:
        _print_json({"folder": str(folder), "files": written}, out)
        return
    for path in written:
        print(f"wrote {path}", file=out)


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


def _tpa_test(arguments, system, out, text_out):
    """``tpa --test``: path forces from a test two ways, and their contributions."""
    mounts = {}
    for text in arguments.mount:
        name, _, nodes = text.partition("=")
        try:
            active, passive = (int(v) for v in nodes.split(","))
        except ValueError:
            raise ModelError(f"--mount {text}: must be MOUNT=ACTIVE,PASSIVE with two node "
                             "numbers (m1=11,101)") from None
        _once(mounts, name, "--mount")
        mounts[name] = (active, passive)
    if not mounts:
        raise ModelError("--test: give the nodes of every mount with --mount m1=11,101")
    test = read_uff(arguments.test)
    measured = test.spectra([arguments.target])
    transfer = path_frf(test, mounts, [arguments.target])
    f, active, passive = mount_motions(test, mounts)
    by_stiffness = mount_stiffness_forces(system, f, active, passive)
    indicators = [o for o in test.frf().output_labels if o != arguments.target]
    by_inversion = inverse_forces(path_frf(test, mounts, indicators), test.spectra(indicators),
                                  noise=arguments.noise, frf_noise=arguments.frf_noise)
    unit = test.spectrum_units[arguments.target]
    results = {"mount stiffness": by_stiffness, "matrix inversion": by_inversion}
    contributions = {k: v.contributions(transfer, arguments.target, unit)
                     for k, v in results.items()}
    target = np.asarray(measured.frdata)[0, 0]
    rms = float(np.sqrt(np.mean(np.abs(target) ** 2)))
    if arguments.plot:
        _save_plot(lambda **options: contributions["mount stiffness"].plot(
            f_hz=arguments.at, **options), arguments.plot, out=out)
    if arguments.json:
        _print_json({"target": arguments.target, "measured_rms": rms,
                     **{k: {"forces": results[k].as_dict(), "paths": c.as_dict()}
                        for k, c in contributions.items()}}, out)
        return
    print(f"{arguments.test}: {arguments.target} measured, RMS {rms:.4g} {unit}", file=text_out)
    for method, result in results.items():
        print("\n" + result.table() + "\n\n" + contributions[method].table(), file=text_out)


def _tpa(arguments, out):
    text_out = _stdout_outputs(arguments, out, "plot")
    system = resolve_system(arguments.system)
    if arguments.test:
        return _tpa_test(arguments, system, out, text_out)
    if arguments.mount or arguments.noise is not None or arguments.frf_noise is not None:
        raise ModelError("--mount, --noise and --frf-noise are for --test")
    if arguments.rpm:
        low, high = arguments.rpm
        if not 0 < low < high:
            raise ModelError(f"--rpm {low:g} {high:g}: must be 0 < FROM < TO")
        frequency_grid(arguments)                 # --points checked as for a frequency grid
        result = order_path_contributions(system, np.linspace(low, high, arguments.points),
                                          arguments.order, arguments.target,
                                          torque=arguments.torque, method=arguments.method)
    else:
        result = path_contributions(system, frequency_grid(arguments), arguments.target,
                                    torque=arguments.torque, method=arguments.method)
    if arguments.plot:
        _save_plot(lambda **options: result.plot(f_hz=arguments.at, **options),
                   arguments.plot, out=out)
    if arguments.json:
        _print_json(result.as_dict(), out)
        return
    print(result.table(), file=text_out)


def _place(arguments, out):
    text_out = _stdout_outputs(arguments, out, "plot")
    system = resolve_system(arguments.system)
    low, high = arguments.rpm
    if not 0 < low < high:
        raise ModelError(f"--rpm {low:g} {high:g}: must be 0 < FROM < TO")
    if not 2 <= arguments.rpm_points <= MAX_POINTS:
        raise ModelError(f"--rpm-points {arguments.rpm_points}: must be from 2 to "
                         f"{MAX_POINTS:,}")
    orders = {}
    for text in arguments.order:
        order, sep, torque = text.partition("=")
        try:
            value = float(order)
        except ValueError:
            value = None
        if not sep or value is None:
            raise ModelError(f"--order {text}: must be ORDER=TORQUE, e.g. 2=100 or '4=30 N*m'")
        _once(orders, value, "--order")
        try:
            orders[value] = float(torque)
        except ValueError:
            orders[value] = to_si(f"--order {text}", torque, "N*m")
    result = place_actuators(system, np.linspace(low, high, arguments.rpm_points),
                             orders=orders or None, targets=arguments.target,
                             stroke_limit=arguments.stroke_limit,
                             candidates=arguments.candidate, pairs=arguments.pairs)
    if arguments.plot:
        _save_plot(result.plot, arguments.plot, out=out)
    if arguments.json:
        _print_json(result.as_dict(), out)
        return
    print(result.table(), file=text_out)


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
        _once(actuators, mount, "--actuator")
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
                     "order": order, "torque": arguments.torque,
                     "mean_torque": arguments.mean_torque, "dt": arguments.dt,
                     "duration": float(t[-1]), **response.as_dict()}, out)
        return
    print(heading, file=text_out)
    print(response.table(), file=text_out)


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


def _system_result(result, arguments, out, text_out):
    """A command whose result is a new system: write it (``--out``), then the answer."""
    _write_system(result.system, arguments.out, "--out", arguments.system, out)
    if getattr(arguments, "plot", None):
        _save_plot(result.plot, arguments.plot, out=out)
    if arguments.json:
        _print_json(result.as_dict(), out)
        return
    print(result.table(), file=text_out)
    if arguments.out != STDIO:
        print(f"wrote {arguments.out}", file=text_out)


def _optimise(arguments, out):
    text_out = _stdout_outputs(arguments, out, "out", "plot")
    system = resolve_system(arguments.system)
    variables = {}
    for text in arguments.vary:
        name, bounds = _bounds(text, "--vary", lambda name: parameter_unit(system, name))
        _once(variables, name, "--vary")
        variables[name] = bounds
    window = None
    if arguments.window:
        _, window = _bounds(f"window={arguments.window}", "--window", lambda name: "Hz")
    result = optimise_layout(system, variables, band_hz=window,
                             min_separation_hz=arguments.separation, method=arguments.method,
                             maxiter=arguments.maxiter)
    _system_result(result, arguments, out, text_out)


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
            _print_json({"fits": [{"amplitude": key if tables.preloads is None else key[0],
                                   "preload": None if tables.preloads is None else key[1],
                                   **fit.as_dict()} for key, fit in fits.items()]}, out)
            return
        for key, fit in fits.items():
            print(f"{source}: amplitude {key if tables.preloads is None else key[0]:g} m"
                  + ("" if tables.preloads is None else f", preload {key[1]:g} N")
                  + f", {len(fit.f_hz)} points", file=text_out)
            print(fit.table(), file=text_out)
        return
    data = parse_measurement(text, source, amplitude=arguments.amplitude, **reading) \
        if text is not None else read_measurement(source, amplitude=arguments.amplitude,
                                                  encoding=arguments.encoding, **reading)
    fit = fit_dynamic_stiffness(data, orders, passive=arguments.passive)
    if arguments.plot:
        _save_plot(fit.plot, arguments.plot, out=out)
    if system is not None:
        try:
            fitted = system.with_element(arguments.mount, arguments.axis, fit.element,
                                         replace_actuator=arguments.replace_actuator)
        except ModelError as error:   # the API's keyword is this command's flag
            raise ModelError(str(error).replace("replace_actuator=True", "--replace-actuator")) \
                from None
        _write_system(fitted, arguments.out, "--out", arguments.into, out)
    if arguments.json:
        _print_json(fit.as_dict(), out)
        return
    print(f"{arguments.data}: {len(fit.f_hz)} points, {fit.f_hz[0]:g}-"
          f"{fit.f_hz[-1]:g} Hz", file=text_out)
    print(fit.table(), file=text_out)
    if system is not None and arguments.out != STDIO:
        print(f"wrote {arguments.out}: {arguments.mount}.{arguments.axis} is the fit",
              file=text_out)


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
        _once(models, mount.strip(), "--voice-coil")
        models[mount.strip()] = VoiceCoilActuator(*numbers[:4], current_limit=numbers[4]
                                                  if len(numbers) == 5 else None)
    orders = arguments.order or [engine_order(arguments.cylinders, arguments.strokes)]
    torque = {order: (arguments.torque, 0.0) for order in orders}
    model = read_path(arguments.path_model) if arguments.path_model else None
    run = fxlms(system, t, rpm, torque, targets=arguments.target or None, step=arguments.step,
                stroke_limit=arguments.stroke_limit, leak=arguments.leak,
                actuator_models=models or None, model=model)
    summary = {"system": system.name, "path_model": arguments.path_model,
               "orders": list(orders), "targets": list(run.targets),
               "actuators": list(run.actuators), "step": run.step, "step_bound": run.step_bound,
               "diverged": run.diverged, "message": run.message,
               "peak_stroke": {a: float(np.abs(c).max())
                                 for a, c in zip(run.actuators, run.commands)},
               "actuator_limits": run.limits,
               # null where there was no error to reduce (a zero torque): 0 / 0 is no number
               "reduction_db": {name: {f"{o:g}": db for o, db in per_order.items()}
                                for name, per_order in run.order_reductions().items()}}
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
    system = resolve_system(arguments.system)
    if arguments.stroke_limit is not None and not arguments.stroke_limit > 0:
        raise ModelError(f"--stroke-limit {arguments.stroke_limit}: must be > 0")
    cases = read_load_cases(arguments.cases) if arguments.cases is not None else None
    test = read_uff(arguments.test) if arguments.test is not None else None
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
                        load_cases=cases, test=test, processes=2)
    if arguments.json:
        figures = sorted(p.name for p in path.parent.glob("*.png"))
        _print_json({"system": system.name, "html": str(path),
                     "markdown": str(path.with_suffix(".md")), "figures": figures}, out)
        return
    print(f"wrote {path} and {path.with_suffix('.md')} (figures beside them)", file=out)


def _band(text, option):
    """``FLOW:FHIGH`` (Hz, or with units) -> (low, high)."""
    return _bounds(f"band={text}", option, lambda name: "Hz")[1]


def _correlate(arguments, out):
    text_out = _stdout_outputs(arguments, out, "plot")
    system = resolve_system(arguments.system)
    test = read_uff(arguments.test)
    if test.modes is None and test.frf_kind is None:
        raise ModelError(f"{arguments.test}: holds neither modes (55) nor FRFs (58); nothing to "
                         "correlate")
    summary, blocks = {"system": system.name, "test": arguments.test}, []
    if test.modes is not None:
        modes = correlate_modes(system, test.modes, arguments.threshold)
        summary["modes"] = modes.as_dict()
        blocks.append(modes.table())
        if arguments.plot:
            _save_plot(modes.plot, arguments.plot, out=out)
    if test.frf_kind is not None:
        measured = test.frf(test.frf_kind)
        model = model_frfs(system, measured, test.nodes, test.frf_kind)
        frfs = correlate_frfs(model, measured,
                              _band(arguments.band, "--band") if arguments.band else None,
                              unit=test.frf_unit)
        summary["frfs"] = frfs.as_dict()
        blocks.append(frfs.table())
    if arguments.json:
        _print_json(summary, out)
        return
    print("\n\n".join(blocks), file=text_out)


def _once(given: dict, name: str, flag: str) -> None:
    """Refuse an option's second value for the same name (the last would win silently)."""
    if name in given:
        raise ModelError(f"{flag} {name}: given twice ({given[name]} and again); give each "
                         "once")


def _update(arguments, out):
    text_out = _stdout_outputs(arguments, out, "out")
    system = resolve_system(arguments.system)
    test = read_uff(arguments.test)
    if test.modes is None and arguments.level_noise is None:
        raise ModelError(f"{arguments.test}: holds no modes (dataset 55); give --level-noise "
                         "to fit its FRFs")
    parameters = {}
    for text in arguments.vary:
        if re.search(r"[A-Za-z]", text.partition("=")[2]):      # with units: absolute
            name, (low, high) = _bounds(text, "--vary", lambda name: parameter_unit(system, name))
        else:                                                  # plain numbers: factors
            name, (low, high) = _bounds(text, "--vary", lambda name: None)
            value = get_parameter(system, name)
            low, high = sorted((low * value, high * value))
        _once(parameters, name, "--vary")
        parameters[name] = (low, high)
    fit_modes = arguments.modes == "yes" and test.modes is not None
    result = update_model(system, test, parameters,
                          frequency_noise=arguments.frequency_noise if fit_modes else None,
                          shape_noise=arguments.shape_noise or None,
                          level_noise_db=arguments.level_noise,
                          band_hz=_band(arguments.band, "--band") if arguments.band else None)
    _system_result(result, arguments, out, text_out)


def _identify(arguments, out):
    text_out = _stdout_outputs(arguments, out, "out", "plot")
    estimate = None
    if arguments.data.lower().endswith((".uff", ".unv")):
        if arguments.input or arguments.output or arguments.nperseg:
            raise ModelError("--input, --output and --nperseg are for a channel CSV; a UFF "
                             "file's FRFs are used as measured")
        test = read_uff(arguments.data)
        measured, unit = test.frf("as measured"), test.frf_unit
    else:
        if not arguments.input or not arguments.output:
            raise ModelError(f"{arguments.data}: a channel CSV needs --input (the actuator "
                             "command) and --output (the error sensors)")
        estimate = estimate_frf(read_channels(arguments.data), arguments.input,
                                arguments.output, nperseg=arguments.nperseg)
        measured, unit = estimate.frd(), estimate.unit
    result = identify_path(measured, order=arguments.order, tolerance=arguments.tolerance,
                           band_hz=_band(arguments.band, "--band") if arguments.band else None,
                           unit=unit)
    write_path(arguments.out, result)
    if arguments.plot:
        _save_plot(result.plot, arguments.plot, out=out)
    if arguments.json:
        _print_json({**result.as_dict(), "out": arguments.out}, out)
        return
    print(result.table(), file=text_out)
    if estimate is not None:
        print("\nfrom the time data:\n" + estimate.table(), file=text_out)
    print(f"wrote {arguments.out}", file=text_out)


def _modes_from_test(arguments, out):
    text_out = _stdout_outputs(arguments, out, "out", "plot")
    test = read_uff(arguments.test)
    result = identify_modes(test, band_hz=_band(arguments.band, "--band") if arguments.band
                            else None, max_order=arguments.max_order,
                            name=pathlib.Path(arguments.test).stem)
    write_uff(arguments.out, modes=result.modes, nodes=test.nodes,
              name=f"modes of {arguments.test}")
    if arguments.plot:
        _save_plot(result.plot, arguments.plot, out=out)
    if arguments.json:
        _print_json({**result.as_dict(), "out": arguments.out}, out)
        return
    print(result.table(), file=text_out)
    print(f"wrote {arguments.out}", file=text_out)


def _orders(arguments, out):
    text_out = _stdout_outputs(arguments, out, "plot", "csv")
    data = read_channels(arguments.data)
    signal = data[arguments.channel]
    angle = None
    if arguments.tacho:
        pulses = tacho_pulses(data.t, data[arguments.tacho], arguments.pulses)
        rpm, angle = pulses.rpm(data.t), pulses.angle(data.t)   # orders locked to the crank
    else:
        rpm = data[arguments.rpm_channel]
    orders = arguments.order or [1.0, 2.0, 4.0]
    track = track_orders(data.t, signal, rpm, orders, revolutions=arguments.revolutions,
                         name=arguments.channel, unit=data.units.get(arguments.channel, ""),
                         angle=angle)
    speed_map = rpm_frequency_map(data, arguments.channel, rpm)
    if arguments.plot:
        _save_plot(speed_map.plot, arguments.plot, out=out)
    if arguments.csv:
        _write_rows(arguments.csv, ["t", "rpm"] + [f"order_{o:g}_{part}" for o in track.orders
                                                   for part in ("amplitude", "phase_deg")],
                    ([repr(float(t)), repr(float(r))] +
                     [v for Y in track.phasors[:, k] for v in
                      (repr(float(abs(Y))), repr(float(np.degrees(np.angle(Y)) % 360)))]
                     for k, (t, r) in enumerate(zip(track.t, track.rpm))), out)
    if arguments.json:
        _print_json({"channel": arguments.channel, "rpm_range": [float(rpm.min()),
                                                                  float(rpm.max())],
                     "orders": {f"{o:g}": {"peak": float(np.abs(Y).max()),
                                           "at_rpm": float(track.rpm[np.argmax(np.abs(Y))])}
                                for o, Y in zip(track.orders, track.phasors)}}, out)
        return
    print(f"{arguments.data}: {arguments.channel}, {rpm.min():.0f}-{rpm.max():.0f} rpm",
          file=text_out)
    print(track.table(), file=text_out)
    print(speed_map.table(), file=text_out)
