"""The ``pt-active-mount`` command line: a thin layer over the public API.

Bad input prints one line on stderr and exits with status 2.
"""

from __future__ import annotations

import argparse
import json
import os
import sys

from .catalog import example, example_names
from .errors import ModelError, ModelTypeError
from .sysfile import dumps, load

__all__ = ["main"]

PROG = "pt-active-mount"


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
    modes = system.real_modes(arguments.frequency) if arguments.real else system.modes()
    if arguments.json:
        json.dump({"system": system.name, "modes": [m.as_dict() for m in modes]}, out)
        out.write("\n")
        return
    kind = ("real eigensolution, " + modes.stiffness) if arguments.real else \
        "complex eigensolution, spectrally-varying mounts"
    print(f"{system.name}: {len(modes)} modes ({kind})", file=out)
    print(modes.table(), file=out)


def _parser() -> _Parser:
    parser = _Parser(prog=PROG, description="Powertrain mounting systems with active and "
                     "passive mounts (Park & Singh 2009).")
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
    return parser


def main(argv=None, out=None) -> int:
    """Run the command line; returns the exit status (0, or 2 for bad input)."""
    out = sys.stdout if out is None else out
    try:
        arguments = _parser().parse_args(argv)
        arguments.run(arguments, out)
    except (_UsageError, ModelError, ModelTypeError) as error:
        message = " ".join(str(error).split())
        print(f"{PROG}: error: {message}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())


def main_entry() -> None:
    """Console-script entry point: exits with `main`'s status."""
    sys.exit(main())
