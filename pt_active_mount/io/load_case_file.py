"""Load-case files (TOML): static curves per element and a list of load cases.

```toml
[curves.m1_z]                 # the element m1_z: a rate with snubbers
type = "snubber"
rate = "280 N/mm"
gap_compression = "0.5 mm"    # optional (no snubber without it)
gap_rebound = "3 mm"
snubber_rate = "2000 N/mm"

[curves.m2_z]                 # a measured force-deflection curve
type = "table"
deflection = ["-4 mm", "0 mm", "4 mm"]
force = ["-1.2 kN", "0 N", "1.2 kN"]

[[case]]
name = "curb"                 # gravity only (default gravity_g = [0, 0, -1])

[[case]]
name = "1st gear WOT"
torque = "300 N*m"
gear_ratio = 3.5
acceleration_g = [0.3, 0, 0]  # also: gravity_g, force (N), moment (N m)
amplitude = "0.5 mm"          # operating amplitude of amplitude-dependent tables
```
"""

from __future__ import annotations

import os
import tomllib
from typing import NamedTuple

from ..analyses.load_cases import LoadCase
from ..elements.static_curves import ForceDeflectionTable, SnubberCurve
from ..errors import ModelError, ModelTypeError, SystemFileError
from .files import read_text
from ..units import to_si

__all__ = ["LoadCaseFile", "parse_load_cases", "read_load_cases"]

_CURVE_KEYS = {"snubber": {"rate": "N/m", "gap_compression": "m", "gap_rebound": "m",
                           "snubber_rate": "N/m"},
               "table": {"deflection": "m", "force": "N"}}
_CASE_KEYS = {"name": None, "gravity_g": "", "torque": "N*m", "gear_ratio": "",
              "acceleration_g": "", "force": "N", "moment": "N*m", "amplitude": "m"}


class LoadCaseFile(NamedTuple):
    """What a load-case file holds: the cases, and the curves by element label.

    Attributes
    ----------
    cases : tuple of LoadCase
        The ``[[case]]`` tables, in the file's order.
    curves : dict
        Element label (``"m1_z"``) -> its static force-deflection curve
        (`SnubberCurve` or `ForceDeflectionTable`).

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> file = pam.parse_load_cases('[[case]]\\nname = "curb"\\n')
    >>> file.cases[0].name, file.curves
    ('curb', {})
    """

    cases: tuple
    curves: dict


def _quantity(key, value, unit):
    if unit == "":
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise SystemFileError(f"{key} = {value!r}: must be a plain number")
        return float(value)
    return to_si(key, value, unit)


def _vector(key, value, unit):
    if not isinstance(value, list) or len(value) != 3:
        raise SystemFileError(f"{key} = {value!r}: must be a list of 3 values")
    return tuple(_quantity(f"{key}[{i}]", v, unit) for i, v in enumerate(value))


def _check_keys(where, table, allowed, required=()):
    if not isinstance(table, dict):
        raise SystemFileError(f"{where} = {table!r}: must be a table")
    unknown = sorted(set(table) - set(allowed))
    if unknown:
        raise SystemFileError(f"{where}: unknown key(s) {unknown}; allowed are {sorted(allowed)}")
    missing = [k for k in required if k not in table]
    if missing:
        raise SystemFileError(f"{where}: missing key(s) {missing}")


def _curve(where, table):
    if not isinstance(table, dict) or table.get("type") not in _CURVE_KEYS:
        raise SystemFileError(f"{where}: must be a table with type = \"snubber\" or \"table\"")
    kind = table["type"]
    keys = _CURVE_KEYS[kind]
    required = ["rate"] if kind == "snubber" else ["deflection", "force"]
    _check_keys(where, table, ["type", *keys], required)
    try:
        if kind == "snubber":
            values = {k: to_si(f"{where}.{k}", table[k], unit) for k, unit in keys.items()
                      if k in table}
            return SnubberCurve(values["rate"], values.get("gap_compression", float("inf")),
                                values.get("gap_rebound", float("inf")),
                                values.get("snubber_rate", 0.0))
        columns = {}
        for k, unit in keys.items():
            if not isinstance(table[k], list):
                raise SystemFileError(f"{where}.{k} = {table[k]!r}: must be a list")
            columns[k] = tuple(to_si(f"{where}.{k}[{i}]", v, unit)
                               for i, v in enumerate(table[k]))
        return ForceDeflectionTable(columns["deflection"], columns["force"])
    except (ModelError, ModelTypeError) as error:
        if isinstance(error, SystemFileError):
            raise
        raise SystemFileError(f"{where}: {error}") from None


def _case(where, table):
    _check_keys(where, table, _CASE_KEYS, ["name"])
    arguments = {"name": table["name"]}
    names = {"gravity_g": "gravity_g", "torque": "torque", "gear_ratio": "gear_ratio",
             "acceleration_g": "acceleration_g", "force": "force", "moment": "moment",
             "amplitude": "amplitude"}
    for key, unit in _CASE_KEYS.items():
        if key == "name" or key not in table:
            continue
        value = table[key]
        arguments[names[key]] = _vector(f"{where}.{key}", value, unit) if \
            key in ("gravity_g", "acceleration_g", "force", "moment") else \
            _quantity(f"{where}.{key}", value, unit)
    try:
        return LoadCase(**arguments)
    except (ModelError, ModelTypeError) as error:
        raise SystemFileError(f"{where}: {error}") from None


def parse_load_cases(text: str, source: str = "<string>") -> LoadCaseFile:
    """Read a load-case file's text (see the module docstring).

    Parameters
    ----------
    text : str
    source : str
        Where it came from, for messages.

    Returns
    -------
    LoadCaseFile
        The cases and the curves by element label.

    See Also
    --------
    read_load_cases : the same from a file
    solve_load_cases : solve them

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> file = pam.parse_load_cases('[curves.m1_z]\\ntype = "snubber"\\nrate = "280 N/mm"\\n'
    ...                             '[[case]]\\nname = "bump"\\ngravity_g = [0, 0, -3]\\n')
    >>> file.curves["m1_z"].linear_rate, file.cases[0].gravity_g
    (280000.0, (0.0, 0.0, -3.0))
    """
    try:
        document = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise SystemFileError(f"{source}: not valid TOML: {error}") from None
    _check_keys(source, document, ["curves", "case"], ["case"])
    curves = document.get("curves", {})
    if not isinstance(curves, dict):
        raise SystemFileError(f"{source}: curves must be a table of element labels")
    cases = document["case"]
    if not isinstance(cases, list) or not cases:
        raise SystemFileError(f"{source}: case must be a non-empty array of tables ([[case]])")
    return LoadCaseFile(tuple(_case(f"{source}: case[{i}]", c) for i, c in enumerate(cases)),
                        {label: _curve(f"{source}: curves.{label}", table)
                         for label, table in curves.items()})


def read_load_cases(path) -> LoadCaseFile:
    """Read a load-case file (TOML).

    Parameters
    ----------
    path : str or os.PathLike

    Returns
    -------
    LoadCaseFile
        The cases and the curves by element label.

    See Also
    --------
    parse_load_cases : the same from text
    solve_load_cases : solve them

    Examples
    --------
    >>> import tempfile, pathlib
    >>> import pt_active_mount as pam
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "cases.toml"
    >>> _ = path.write_text('[[case]]\\nname = "curb"\\n')
    >>> len(pam.read_load_cases(path).cases)
    1
    """
    text = read_text(path, "load-case file")
    return parse_load_cases(text, os.fspath(path))
