"""The ``pt-active-mount`` command line: a thin layer over the public API.

Bad input prints one line on stderr and exits with status 2."""

from __future__ import annotations

import argparse
import difflib
import gc
import os
import re
import sys
import warnings

from .. import __version__
from ..errors import ModelError, ModelTypeError, OutputError, SystemFileError
from ..units import to_si

__all__ = ["main"]


PROG = "pt-active-mount"

# What the parser offers, written out so that ``--help`` imports neither python-control nor
# scipy (a test keeps each equal to the API's: METHODS, UNIT_SYSTEMS, DEFAULT_STROKE,
# MAX_FREQUENCIES).
_METHODS = ("modal", "direct", "state-space")
_UNIT_SYSTEMS = ("SI", "mm-t-s")
_DEFAULT_STROKE = 1e-3
_MAX_POINTS = 1_000_000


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
                        help=f"number of frequencies, ends included, at most {_MAX_POINTS:,} "
                             "(default 491)")


_SYSTEM_HELP = "a built-in name (see 'examples'), a system file (TOML), or - for standard input"


_UNITS_NOTE = ("Dimensional values are plain SI numbers (degrees for angles, rpm for speeds) or "
               "a number with a unit: '1 mm', '600 rpm', '0.3 N*s/mm'. FILE - is standard "
               "output (standard input for a file read).")


#: ``(subcommand, help, examples)``: the examples become each subcommand's epilog.
_EPILOGS = {
    "examples": ["examples", "examples --json"],
    "example": ["example park-singh-active > my_system.toml"],
    "samples": ["samples --out .", "samples --out data --json"],
    "modes": ["modes park-singh-active", "modes my_system.toml --real --frequency '20 Hz'",
              "example park-singh-active | pt-active-mount modes - --json"],
    "frf": ["frf park-singh-active --fmin 5 --fmax 40 --plot frf.png",
            "frf park-singh-active --xa m1=1.5mm@180deg --torque '120 N*m' --csv frf.csv",
            "frf park-singh-active --csv - | head",
            "frf park-singh-passive --torque 0 --xb xb_z=1mm@0 --fmax 30"],
    "actuator": ["actuator park-singh-active --target rx",
                 ("actuator park-singh-active --target rx --target F_m1_z --stroke-limit '1 mm' "
                  "--plot design.png")],
    "tpa": ["tpa car.toml --target b_seat_z --fmin 5 --fmax 60 --points 111",
            "tpa car.toml --target b_seat_z --rpm 900 3000 --order 2 --plot paths.png --json",
            "tpa car.toml --target b_seat_z --plot paths.png --at '30 Hz'",
            ("tpa park-singh-active --test vehicle.uff --mount m1=11,101 --mount m2=12,102 "
             "--mount m3=13,103 --mount m4=14,104 --target 301:+Z --noise 0.01 "
             "--frf-noise 0.01")],
    "place": ["place park-singh-passive --rpm 900 6000",
              ("place park-singh-active --rpm 900 6000 --order 2=100 --order '4=30 N*m' "
               "--stroke-limit '0.5 mm' --pairs --plot placement.png --json")],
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
                "control park-singh-active --rpm 1500 --path-model path.npz --json",
                "control park-singh-active --rpm 1400 1600 --stroke-limit '2 mm' --json",
                "control park-singh-active --rpm 1500 --voice-coil m1=0.05,2e5,20,50,8 --json"],
    "correlate": ["correlate park-singh-active test.uff",
                  "correlate my_system.toml test.uff --threshold 0.8 --plot mac.png --json"],
    "update": [("update park-singh-active test.uff --vary m2_z.k=0.5:2 --vary m3_z.k=0.5:2 "
                "--vary m4_z.k=0.5:2 --out updated.toml"),
               ("update my_system.toml test.uff --vary 'm1.location.z=-120 mm:-60 mm' "
                "--frequency-noise 0.002 --out updated.toml --json"),
               ("update park-singh-active test.uff --vary m2_z.k=0.5:2 --modes no "
                "--level-noise 0.5 --band 5:45 --out updated.toml")],
    "identify": [("identify path.csv --input xa_m1 --output rx --nperseg 2048 --band 2:60 "
                  "--tolerance 0.05 "
                  "--out path.npz --plot path.png"),
                 "identify test.uff --band 2:60 --tolerance 0.05 --out path.npz --json"],
    "modes-from-test": ["modes-from-test test.uff --band 3:60 --out modes.uff",
                        ("modes-from-test test.uff --band 3:60 --max-order 60 --plot "
                         "stabilisation.png --out modes.uff --json")],
    "orders": ["orders runup.csv --tacho tacho --pulses 1 --channel rx --order 2 --order 4",
               "orders runup.csv --tacho tacho --channel rx --plot map.png --csv cuts.csv --json"],
    "export": ["export park-singh-active --nastran mounts.bdf --adams mounts.adm",
               "export my_system.toml --nastran mounts.inc --units mm-t-s --first-id 9000000"],
    "report": ["report park-singh-active --out report",
               "report park-singh-active --test test.uff --out tested",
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
    sub = _command(commands, "example", "print a built-in system as TOML")
    sub.add_argument("name")
    sub = _command(commands, "samples", "copy the shipped sample data (the test campaign, "
                   "mount measurements) into a folder")
    sub.add_argument("--out", required=True, metavar="FOLDER",
                     help="the folder (made if absent); a file already there is kept and "
                          "the command refused, unless --force")
    sub.add_argument("--force", action="store_true", help="replace files of the same names")
    sub.add_argument("--json", action="store_true", help="print the files written as JSON")
    sub = _command(commands, "modes", "natural frequencies, damping and kinetic energies")
    sub.add_argument("system", help=_SYSTEM_HELP)
    sub.add_argument("--real", action="store_true",
                     help="the undamped real eigensolution instead of the complex one")
    sub.add_argument("--frequency", type=quantity("Hz"), metavar="HZ",
                     help="with --real: use Re K(j 2 pi HZ) instead of the static stiffness")
    sub.add_argument("--json", action="store_true", help="print JSON")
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
    sub.add_argument("--method", choices=_METHODS, default="modal")
    formats = sub.add_mutually_exclusive_group()
    formats.add_argument("--json", action="store_true", help="print JSON")
    formats.add_argument("--csv", metavar="FILE", help="write complex amplitudes as CSV")
    sub.add_argument("--plot", metavar="FILE.png", help="save the six motions as a figure")
    sub = _command(commands, "actuator", "optimal actuator amplitude and phase against the "
                   "torque")
    sub.add_argument("system", help=_SYSTEM_HELP)
    sub.add_argument("--target", action="append", required=True, metavar="OUTPUT",
                     help="output to minimise (x..rz, F_<mount>_<axis>, base_Fx..base_Mz, "
                          "x_<point>...); repeat for several")
    sub.add_argument("--stroke-limit", type=quantity("m"), metavar="M",
                     help="largest actuator displacement amplitude, m or with a unit")
    _add_grid_options(sub)
    sub.add_argument("--method", choices=_METHODS, default="modal")
    sub.add_argument("--json", action="store_true", help="print JSON")
    sub.add_argument("--plot", metavar="FILE.png", help="save commands and targets as a figure")
    sub = _command(commands, "tpa", "transfer path analysis: each mount's contribution to a "
                   "receiver's target, over frequency or an engine order over rpm")
    sub.add_argument("system", help=_SYSTEM_HELP + " (with a receiver, or with --test the "
                                                   "powertrain whose K(j w) is used)")
    sub.add_argument("--target", required=True, metavar="OUTPUT",
                     help="the receiver's displacement b_<name>_<axis> (b_seat_z); with --test "
                          "a measured DOF, <node>:<direction> (301:+Z)")
    sub.add_argument("--test", metavar="TEST.uff",
                     help="operational spectra (58, type 12) and the body's FRFs (58) of a "
                          "test: path forces by the mount-stiffness method and by matrix "
                          "inversion, and their contributions to --target")
    sub.add_argument("--mount", action="append", default=[], metavar="MOUNT=ACTIVE,PASSIVE",
                     help="with --test: a mount's powertrain-side and body-side nodes "
                          "(m1=11,101); repeatable")
    sub.add_argument("--noise", type=float, metavar="REL",
                     help="with --test: the spectra's relative standard deviation")
    sub.add_argument("--frf-noise", type=float, metavar="REL",
                     help="with --test: the FRFs' relative standard deviation")
    _add_grid_options(sub)
    sub.add_argument("--rpm", type=float, nargs=2, metavar=("FROM", "TO"),
                     help="an engine order over this speed range instead of --fmin/--fmax "
                          "(--points speeds)")
    sub.add_argument("--order", type=float, default=2.0,
                     help="with --rpm: the torque order (default 2)")
    sub.add_argument("--at", type=quantity("Hz"), metavar="HZ",
                     help="with --plot: bars per path at this frequency, Hz or with a unit")
    sub.add_argument("--method", choices=_METHODS, default="direct")
    sub.add_argument("--json", action="store_true", help="print JSON")
    sub.add_argument("--plot", metavar="FILE.png", help="save the contributions")
    sub = _command(commands, "place", "rank candidate actuator locations (mount, axis) by "
                   "what an optimal stroke-limited actuator buys over an engine run")
    sub.add_argument("system", help=_SYSTEM_HELP)
    sub.add_argument("--rpm", type=float, nargs=2, required=True, metavar=("FROM", "TO"),
                     help="the engine speed range, rev/min")
    sub.add_argument("--rpm-points", type=int, default=52, metavar="N",
                     help="speeds in the range, ends included (default 52)")
    sub.add_argument("--order", action="append", default=[], metavar="ORDER=NM",
                     help="an engine order and its torque amplitude, N m or with a unit "
                          "(2=100); repeatable; default the firing order at 100 N m")
    sub.add_argument("--target", action="append", metavar="OUTPUT",
                     help="output to quieten (default the roll); repeatable")
    sub.add_argument("--stroke-limit", type=quantity("m"), default=1e-3, metavar="M",
                     help="the actuator's stroke limit, m or with a unit (default 1 mm)")
    sub.add_argument("--candidate", action="append", metavar="ELEMENT",
                     help="an element label such as m2_z; repeatable (default every element "
                          "of a grounded mount)")
    sub.add_argument("--pairs", action="store_true", help="rank every pair of candidates too")
    sub.add_argument("--json", action="store_true", help="print JSON")
    sub.add_argument("--plot", metavar="FILE.png", help="save the ranking")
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
    sub.add_argument("--path-model", metavar="PATH.npz",
                     help="the secondary-path model the filter uses: an identified path "
                          "(pt-active-mount identify --out); default the plant's own")
    sub.add_argument("--json", action="store_true", help="print a JSON summary")
    sub.add_argument("--plot", metavar="FILE.png",
                     help="save the error spectra and the convergence of each order")
    sub = _command(commands, "correlate", "compare the model with a test (UFF): modes by MAC, "
                   "and FRFs")
    sub.add_argument("system", help=_SYSTEM_HELP)
    sub.add_argument("test", help="the test's UFF file (nodes 15/2411, modes 55, FRFs 58)")
    sub.add_argument("--threshold", type=float, default=0.6,
                     help="the least MAC of a mode pair (default 0.6)")
    sub.add_argument("--band", metavar="FLOW:FHIGH", help="compare FRFs within this band, Hz")
    sub.add_argument("--json", action="store_true", help="print JSON")
    sub.add_argument("--plot", metavar="FILE.png", help="save the MAC matrix")
    sub = _command(commands, "update", "update chosen parameters so that the model's modes "
                   "match a test's")
    sub.add_argument("system", help=_SYSTEM_HELP)
    sub.add_argument("test", help="the test's UFF file with its modes (55) and nodes")
    sub.add_argument("--vary", action="append", required=True, metavar="NAME=LOW:HIGH",
                     help="a parameter and its bounds: plain numbers are factors of the model's "
                          "value (m1_z.k=0.5:2), numbers with units absolute "
                          "(m1.location.z=-120mm:-60mm); repeatable")
    sub.add_argument("--frequency-noise", type=float, default=0.005,
                     help="standard deviation of a measured frequency, relative (default "
                          "0.005)")
    sub.add_argument("--shape-noise", type=float, default=0.05,
                     help="standard deviation of a shape entry relative to the shape's norm "
                          "(default 0.05); 0 fits the frequencies only")
    sub.add_argument("--level-noise", type=float, metavar="DB",
                     help="standard deviation of a measured FRF level, dB: fit the test's FRFs "
                          "too (default: its modes only)")
    sub.add_argument("--modes", choices=("yes", "no"), default="yes",
                     help="fit the test's modes (default yes; no with --level-noise fits the "
                          "FRFs only)")
    sub.add_argument("--band", metavar="FLOW:FHIGH", help="the FRFs' band, Hz")
    sub.add_argument("--out", required=True, metavar="NEW.toml",
                     help="the updated system (not the input file; - for standard output)")
    sub.add_argument("--json", action="store_true", help="print JSON")
    sub = _command(commands, "identify", "identify a stable state-space model of a measured "
                   "secondary path")
    sub.add_argument("data", help="a UFF file with FRFs (58), or a channel CSV with a time "
                                  "column (then --input and --output)")
    sub.add_argument("--input", action="append", metavar="CHANNEL",
                     help="with a CSV: an excitation channel (the actuator command); repeatable")
    sub.add_argument("--output", action="append", metavar="CHANNEL",
                     help="with a CSV: a response channel (an error sensor); repeatable")
    sub.add_argument("--nperseg", type=int, metavar="N",
                     help="with a CSV: samples per Welch segment (default about 1/8 of the "
                          "record)")
    sub.add_argument("--order", type=int, metavar="N",
                     help="poles per input (default: the least that reaches --tolerance)")
    sub.add_argument("--tolerance", type=float, default=1e-3,
                     help="relative RMS error the chosen order must reach (default 1e-3)")
    sub.add_argument("--band", metavar="FLOW:FHIGH", help="fit within this band, Hz")
    sub.add_argument("--out", required=True, metavar="PATH.npz",
                     help="the identified model (A, B, C, D and signal names)")
    sub.add_argument("--json", action="store_true", help="print JSON")
    sub.add_argument("--plot", metavar="FILE.png", help="save measured against identified")
    sub = _command(commands, "modes-from-test", "identify modes from a test's FRFs (UFF): "
                   "LSCF poles, stabilisation, LSFD shapes")
    sub.add_argument("test", help="the test's UFF file with FRFs (58) and nodes (15/2411)")
    sub.add_argument("--band", metavar="FLOW:FHIGH", help="fit within this band, Hz (default "
                                                         "the measured one)")
    sub.add_argument("--max-order", type=int, default=48, metavar="N",
                     help="the highest model order of the stabilisation, even (default 48)")
    sub.add_argument("--out", required=True, metavar="MODES.uff",
                     help="the identified modes (55) with their nodes (2411), SI")
    sub.add_argument("--json", action="store_true", help="print JSON")
    sub.add_argument("--plot", metavar="FILE.png", help="save the stabilisation diagram")
    sub = _command(commands, "orders", "engine speed from a tacho, order cuts and an rpm x "
                   "frequency map of a channel CSV")
    sub.add_argument("data", help="a channel CSV with a time column")
    sub.add_argument("--channel", required=True, help="the channel to analyse")
    speed = sub.add_mutually_exclusive_group(required=True)
    speed.add_argument("--tacho", metavar="CHANNEL", help="the tacho channel (with --pulses)")
    speed.add_argument("--rpm-channel", metavar="CHANNEL", help="a channel holding the rpm")
    sub.add_argument("--pulses", type=int, default=1,
                     help="tacho pulses per revolution (default 1)")
    sub.add_argument("--order", type=float, action="append",
                     help="an order to cut; repeatable (default 1, 2, 4)")
    sub.add_argument("--revolutions", type=float, default=8.0,
                     help="crank revolutions per order-cut window (default 8)")
    sub.add_argument("--json", action="store_true", help="print JSON")
    sub.add_argument("--plot", metavar="FILE.png", help="save the rpm x frequency map")
    sub.add_argument("--csv", metavar="FILE.csv", help="save the order cuts")
    sub = _command(commands, "export", "write the system as a Nastran deck and/or an Adams "
                   "dataset")
    sub.add_argument("system", help=_SYSTEM_HELP)
    sub.add_argument("--nastran", metavar="FILE.bdf",
                     help="bulk-data INCLUDE file: GRID, CONM2, RBE2, CBUSH/PBUSH(T), TABLED1")
    sub.add_argument("--adams", metavar="FILE.adm", help="Adams/Solver dataset with BUSHINGs")
    sub.add_argument("--units", choices=_UNIT_SYSTEMS, default="SI",
                     help="unit system of the numbers written (default SI)")
    sub.add_argument("--first-id", type=int, default=1, metavar="N",
                     help="first Nastran id of each kind (default 1)")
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
    sub.add_argument("--stroke-limit", type=quantity("m"), default=_DEFAULT_STROKE, metavar="M",
                     help="actuator stroke limit of the actuator section, m or with a unit "
                          f"(default {_DEFAULT_STROKE:g})")
    sub.add_argument("--force", action="store_true",
                     help="write into a non-empty folder that is not an earlier report")
    sub.add_argument("--cases", metavar="CASES.toml",
                     help="a load-case file: a section with each case's equilibrium and modes")
    sub.add_argument("--test", metavar="TEST.uff",
                     help="a test's UFF file: a section comparing the model with it (modes by "
                          "MAC, FRFs)")
    sub.add_argument("--json", action="store_true", help="print the files written as JSON")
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
            from . import _commands       # the API, imported once a command is to run
            getattr(_commands, "_" + arguments.command.replace("-", "_"))(arguments, out)
    except (_UsageError, ModelError, ModelTypeError, OutputError) as error:
        message = " ".join(str(error).split())
        print(f"{PROG}: error: {message}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        # every writer is atomic and a report is swapped in whole: nothing partial is left
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130
    return 0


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
