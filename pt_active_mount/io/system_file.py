"""System files: a whole `MountingSystem` in TOML (see ``docs/system-file.md``).

Quantities are plain numbers in SI units or strings with units (``"280 N/mm"``),
converted with pint; angles are in degrees.  `write_system` writes plain SI numbers, so
that ``read_system(write_system(system))`` gives back an identical system.
"""

from __future__ import annotations

import dataclasses
import os
import tomllib

import control
import numpy as np

from ..elements.analytic import ParallelActive, Rational, Rubber
from ..elements.base import Element
from ..elements.hydraulic import (
    ActiveHydraulic,
    ActiveHydraulicCoefficients,
    Hydraulic,
    HydraulicCoefficients,
)
from ..elements.tables import (
    AmplitudeDependentStiffness,
    MeasuredStiffness,
    StructuralDamping,
)
from ..errors import ModelError, ModelTypeError, OutputError, SystemFileError
from ..model.body import BASE, MAIN_BODY, PlacedBody, RigidBody
from ..model.engine import Engine
from ..model.body import AXES
from ..model.mounts import Mount
from ..model.receivers import (
    LTIReceiver,
    ModalReceiver,
    ReceptanceReceiver,
    receiver_signal,
)
from ..model.system import MountingSystem
from .files import output_path, read_text, write_atomic
from .receptance_file import read_receptance, write_receptance
from ..units import to_si

__all__ = ["read_system", "parse_system", "write_system", "format_system"]

#: The version written in (and required of) the ``format`` key.
_FORMAT_VERSION = 2

#: Element classes by their ``type`` in system files.
_ELEMENT_TYPES = {cls.kind: cls for cls in (Rubber, Rational, Hydraulic, HydraulicCoefficients,
                                           ActiveHydraulic, ActiveHydraulicCoefficients,
                                           ParallelActive, MeasuredStiffness, StructuralDamping,
                                           AmplitudeDependentStiffness)}

_INERTIA_KEYS = ("Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz")


def _check_keys(where: str, table, allowed, required=()):
    if not isinstance(table, dict):
        raise SystemFileError(f"{where} = {table!r}: must be a table")
    unknown = sorted(set(table) - set(allowed))
    if unknown:
        raise SystemFileError(f"{where}: unknown key(s) {unknown}; allowed keys are "
                              f"{sorted(allowed)}")
    missing = [key for key in required if key not in table]
    if missing:
        raise SystemFileError(f"{where}: missing key(s) {missing}")


def _points(table) -> dict:
    if not isinstance(table, dict):
        raise SystemFileError(f"points = {table!r}: must be a table of name = [x, y, z]")
    return {name: _numbers(f"points.{name}", location, "m", 3) for name, location in table.items()}


def _numbers(where: str, value, unit: str | None, length: int | None = None) -> tuple:
    if not isinstance(value, list):
        raise SystemFileError(f"{where} = {value!r}: must be a list")
    if length is not None and len(value) != length:
        raise SystemFileError(f"{where} = {value!r}: must have {length} items, has {len(value)}")
    if unit is None:
        for i, item in enumerate(value):
            if isinstance(item, bool) or not isinstance(item, (int, float)):
                raise SystemFileError(f"{where}[{i}] = {item!r}: coefficients must be plain "
                                      "numbers (SI)")
        return tuple(float(v) for v in value)
    return tuple(to_si(f"{where}[{i}]", item, unit) for i, item in enumerate(value))


def _element(where: str, table) -> Element:
    if not isinstance(table, dict) or "type" not in table:
        raise SystemFileError(f"{where}: must be a table with a 'type' key, one of "
                              f"{sorted(_ELEMENT_TYPES)}")
    kind = table["type"]
    if kind not in _ELEMENT_TYPES:
        raise SystemFileError(f"{where}.type = {kind!r}: unknown; known types are "
                              f"{sorted(_ELEMENT_TYPES)}")
    cls = _ELEMENT_TYPES[kind]
    fields = {cls.file_keys.get(f.name, f.name): f for f in dataclasses.fields(cls) if f.init}
    required = [key for key, f in fields.items() if f.default is dataclasses.MISSING]
    _check_keys(where, table, ["type"] + list(fields), required)
    arguments = {}
    for file_key, value in table.items():
        if file_key == "type":
            continue
        name = fields[file_key].name
        unit = cls.units[name]
        key = f"{where}.{file_key}"
        if unit == "element":
            arguments[name] = _element(key, value)
        elif unit == "elements":
            if not isinstance(value, list) or not value:
                raise SystemFileError(f"{key}: must be a non-empty list of element tables")
            arguments[name] = tuple(_element(f"{key}[{i}]", v) for i, v in enumerate(value))
        elif unit == "bool":
            if not isinstance(value, bool):
                raise SystemFileError(f"{key} = {value!r}: must be true or false")
            arguments[name] = value
        elif unit is None or isinstance(value, list):
            arguments[name] = _numbers(key, value, unit)
        else:
            arguments[name] = to_si(key, value, unit)
    try:
        return cls(**arguments)
    except (ModelError, ModelTypeError) as error:
        raise SystemFileError(f"{where}: {error}") from None


def _body(table, where: str = "body", extra=()) -> RigidBody:
    keys = ("mass",) + _INERTIA_KEYS + ("products_of_inertia",) + tuple(extra)
    _check_keys(where, table, keys, ("mass", "Ixx", "Iyy", "Izz") + tuple(extra))
    mass = to_si(f"{where}.mass", table["mass"], "kg")
    moments = {k: to_si(f"{where}.{k}", table.get(k, 0.0), "kg*m^2") for k in _INERTIA_KEYS}
    convention = table.get("products_of_inertia")
    if convention is None and any(moments[k] != 0.0 for k in _INERTIA_KEYS[3:]):
        raise SystemFileError(f"{where}: products of inertia are given but products_of_inertia "
                              "is missing; set it to \"tensor\" (Ixy = -integral(x y dm)) or "
                              "\"integral\" (Pxy = +integral(x y dm))")
    try:
        return RigidBody.from_cad(mass, *(moments[k] for k in _INERTIA_KEYS),
                                  products=convention or "tensor")
    except (ModelError, ModelTypeError) as error:
        raise SystemFileError(f"{where}: {error}") from None


_ENGINE_KEYS = ("cylinders", "strokes", "rpm", "torque", "mean_torque", "gear_ratio")


def _engine(table) -> Engine:
    """``[engine]``: speeds in rpm (plain numbers) or with a unit, torques in N m."""
    _check_keys("engine", table, _ENGINE_KEYS)
    arguments = {}
    for key in ("cylinders", "strokes"):
        if key in table:
            value = table[key]
            if isinstance(value, bool) or not isinstance(value, int):
                raise SystemFileError(f"engine.{key} = {value!r}: must be a whole number")
            arguments[key] = value
    if "rpm" in table:
        speeds = table["rpm"]
        if not isinstance(speeds, list) or len(speeds) != 2:
            raise SystemFileError(f"engine.rpm = {speeds!r}: must be [idle, highest], e.g. "
                                  '["800 rpm", "6000 rpm"] or [800, 6000] (rpm)')
        # a plain number is rpm; a string with a unit goes through Hz (turns per second)
        arguments["rpm"] = tuple(to_si(f"engine.rpm[{i}]", v, "Hz") * (60.0 if isinstance(
            v, str) else 1.0) for i, v in enumerate(speeds))
    for key in ("torque", "mean_torque"):
        if key in table:
            arguments[key] = to_si(f"engine.{key}", table[key], "N*m")
    if "gear_ratio" in table:
        ratio = table["gear_ratio"]
        if isinstance(ratio, bool) or not isinstance(ratio, (int, float)):
            raise SystemFileError(f"engine.gear_ratio = {ratio!r}: must be a plain number")
        arguments["gear_ratio"] = float(ratio)
    try:
        return Engine(**arguments)
    except (ModelError, ModelTypeError) as error:
        raise SystemFileError(f"engine: {error}") from None


def _engine_lines(engine: Engine) -> list:
    lines = ["", "[engine]", f"cylinders = {engine.cylinders}", f"strokes = {engine.strokes}",
             f"rpm = {_value(engine.rpm)}  # idle, highest", f"torque = {_value(engine.torque)}"
             "  # N m, firing-order amplitude", f"mean_torque = {_value(engine.mean_torque)}"
             "  # N m"]
    if engine.gear_ratio is not None:
        lines.append(f"gear_ratio = {_value(engine.gear_ratio)}")
    return lines


def _placed_bodies(tables) -> dict:
    if not isinstance(tables, list):
        raise SystemFileError("placed_body: must be [[placed_body]] tables")
    bodies = {}
    for i, table in enumerate(tables):
        where = f"placed_body[{i}]"
        if isinstance(table, dict) and isinstance(table.get("name"), str):
            where = f"placed_body[{i}] ({table['name']})"
        body = _body(table, where, ("name", "cg"))
        cg = _numbers(f"{where}.cg", table["cg"], "m", 3)
        if table["name"] in bodies:
            raise SystemFileError(f"{where}: the name is given twice")
        bodies[table["name"]] = PlacedBody(body, cg)
    return bodies


def _mount(index: int, table) -> Mount:
    where = f"mount[{index}]"
    if isinstance(table, dict) and isinstance(table.get("name"), str):
        where = f"mount[{index}] ({table['name']})"
    _check_keys(where, table, ("name", "location", "angles", "between", "base_location",
                               "rates", "damping") + AXES, ("name", "location"))
    elements = {axis: _element(f"{where}.{axis}", table[axis]) for axis in AXES if axis in table}
    if "rates" in table:      # the compact tri-axial rubber: rates (and damping) along x, y, z
        elements = _rubber_axes(where, table, elements)
    elif "damping" in table:
        raise SystemFileError(f"{where}.damping: goes with rates = [k_x, k_y, k_z] (a rubber "
                              "mount in one line); give the elements' c otherwise")
    location = _numbers(f"{where}.location", table["location"], "m", 3)
    angles = _numbers(f"{where}.angles", table.get("angles", [0.0, 0.0, 0.0]), "deg", 3)
    ends = {}
    if "between" in table:
        between = table["between"]
        if not isinstance(between, list) or len(between) != 2 or \
                not all(isinstance(v, str) for v in between):
            raise SystemFileError(f"{where}.between = {between!r}: must be two names, e.g. "
                                  '["powertrain", "subframe"]')
        ends["between"] = tuple(between)
    if "base_location" in table:
        ends["base_location"] = _numbers(f"{where}.base_location", table["base_location"], "m", 3)
    try:
        return Mount(table["name"], location, angles_deg=angles, **elements, **ends)
    except (ModelError, ModelTypeError) as error:
        raise SystemFileError(f"{where}: {error}") from None


def _rubber_axes(where: str, table, elements: dict) -> dict:
    """``rates = [k_x, k_y, k_z]`` with optional ``damping = [c_x, c_y, c_z]``: rubber on the
    three local axes (``0`` rate and damping: no element on that axis)."""
    given = [axis for axis in AXES if axis in elements]
    if given:
        raise SystemFileError(f"{where}: rates gives every axis's rubber; it cannot go with "
                              f"[mount.{given[0]}] (use one form)")
    rates = _numbers(f"{where}.rates", table["rates"], "N/m", 3)
    damping = _numbers(f"{where}.damping", table.get("damping", [0.0, 0.0, 0.0]), "N*s/m", 3)
    rubber = {}
    for axis, k, c in zip(AXES, rates, damping):
        if k or c:
            try:
                rubber[axis] = Rubber(k, c)
            except (ModelError, ModelTypeError) as error:
                raise SystemFileError(f"{where}.rates ({axis}): {error}") from None
    return rubber


def _matrix(where: str, value, rows: int | None = None, columns: int | None = None):
    if not isinstance(value, list) or not all(isinstance(row, list) for row in value):
        raise SystemFileError(f"{where}: must be a list of rows (lists of numbers)")
    table = [_numbers(f"{where}[{i}]", row, None) for i, row in enumerate(value)]
    widths = {len(row) for row in table}
    if len(widths) > 1:
        raise SystemFileError(f"{where}: rows of different lengths {sorted(widths)}")
    array = np.array(table, dtype=float).reshape(len(table), widths.pop() if widths else 0)
    if (rows is not None and array.shape[0] != rows) or (columns is not None
                                                         and array.shape[1] != columns):
        raise SystemFileError(f"{where}: has shape {array.shape}; must be "
                              f"({rows if rows is not None else 'any'}, "
                              f"{columns if columns is not None else 'any'})")
    return array


def _receiver(table, folder: str):
    kinds = ("modal", "state-space", "receptance")
    if not isinstance(table, dict) or table.get("type") not in kinds:
        given = table.get("type") if isinstance(table, dict) else table
        raise SystemFileError(f"receiver.type = {given!r}: must be one of {list(kinds)}")
    name = table.get("name", "receiver")
    try:
        if table["type"] == "modal":
            _check_keys("receiver", table, ("type", "name", "frequencies_hz", "damping_ratios",
                                            "shapes", "points"),
                        ("frequencies_hz", "damping_ratios", "shapes"))
            modes = len(table["frequencies_hz"]) if isinstance(table["frequencies_hz"], list) \
                else None
            tables = {}
            for key in ("shapes", "points"):
                entries = table.get(key, {})
                if not isinstance(entries, dict):
                    raise SystemFileError(f"receiver.{key}: must be a table name = [[x row], "
                                          "[y row], [z row]]")
                tables[key] = {n: _matrix(f"receiver.{key}.{n}", v, 3, modes)
                               for n, v in entries.items()}
            return ModalReceiver(_numbers("receiver.frequencies_hz", table["frequencies_hz"],
                                          "Hz"),
                                 _numbers("receiver.damping_ratios", table["damping_ratios"],
                                          None),
                                 tables["shapes"], tables["points"], name=name)
        if table["type"] == "state-space":
            _check_keys("receiver", table, ("type", "name", "names", "A", "B", "C"),
                        ("names", "A", "B", "C"))
            names = table["names"]
            if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
                raise SystemFileError("receiver.names: must be a list of names")
            A = _matrix("receiver.A", table["A"])
            B = _matrix("receiver.B", table["B"], len(A), 3 * len(names))
            C = _matrix("receiver.C", table["C"], 3 * len(names), len(A))
            ss = control.ss(A, B, C, np.zeros((len(C), B.shape[1])),
                            inputs=receiver_signal("Fb", names),
                            outputs=receiver_signal("b", names))
            return LTIReceiver(ss, name=name)
        _check_keys("receiver", table, ("type", "name", "file"), ("file",))
        if not isinstance(table["file"], str) or not table["file"]:
            raise SystemFileError(f"receiver.file = {table['file']!r}: must be a file name")
        return read_receptance(os.path.join(folder, table["file"]), name)
    except (ModelError, ModelTypeError) as error:
        if isinstance(error, SystemFileError):
            raise
        raise SystemFileError(f"receiver: {error}") from None


def parse_system(text: str, source: str = "<string>", folder: str = ".") -> MountingSystem:
    """Read a system from TOML text.

    Parameters
    ----------
    text : str
        The TOML text of a system file.
    source : str
        Where it came from, for messages.
    folder : str
        Where a ``[receiver]``'s measured receptance ``file`` is looked for.

    Returns
    -------
    MountingSystem
        The system the text describes.

    See Also
    --------
    read_system : the same from a file
    format_system : the inverse

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> text = pam.format_system(pam.example("park-singh-passive"))
    >>> pam.parse_system(text) == pam.example("park-singh-passive")
    True
    """
    if not isinstance(text, str):
        raise ModelTypeError(f"text = {text!r:.80}: must be the text of a system file (str); "
                             "load(path) reads a file")
    try:
        document = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise SystemFileError(f"{source}: not valid TOML: {error}") from None
    except RecursionError:                   # arrays or tables nested thousands deep
        raise SystemFileError(f"{source}: not a system file: its values are nested too deep "
                              "to read") from None
    try:
        _check_keys("file", document, ("format", "name", "description", "crank_axis", "points",
                                       "body", "mount", "receiver", "placed_body", "engine"),
                    ("format", "name", "body", "mount"))
        if document["format"] != _FORMAT_VERSION:
            # format 1 (pt_active_mount 0.1) named the mount angles angles_deg
            hint = ("; a format 1 file reads as format 2 once each mount's angles_deg is "
                    "renamed angles" if document["format"] == 1 else "")
            raise SystemFileError(f"format = {document['format']!r}: this version reads "
                                  f"format = {_FORMAT_VERSION}{hint}")
        mounts = document["mount"]
        if not isinstance(mounts, list) or not mounts:
            raise SystemFileError("mount: must be one or more [[mount]] tables")
        body = _body(document["body"])
        mounts = [_mount(i, table) for i, table in enumerate(mounts)]
        crank_axis = _numbers("crank_axis", document.get("crank_axis", [1.0, 0.0, 0.0]), None, 3)
        receiver = _receiver(document["receiver"], folder) if "receiver" in document else None
        try:
            return MountingSystem(body, mounts, crank_axis=crank_axis,
                                  points=_points(document.get("points", {})) or None,
                                  name=document["name"],
                                  description=document.get("description", ""),
                                  receiver=receiver,
                                  bodies=_placed_bodies(document.get("placed_body", [])) or None,
                                  engine=_engine(document["engine"]) if "engine" in document
                                  else None)
        except (ModelError, ModelTypeError) as error:
            raise SystemFileError(str(error)) from None
    except SystemFileError as error:
        raise SystemFileError(f"{source}: {error}") from None


def read_system(path) -> MountingSystem:
    """Read a system file (TOML).

    Parameters
    ----------
    path : str or os.PathLike

    Returns
    -------
    MountingSystem
        The system the file describes.

    Raises
    ------
    SystemFileError
        With the file name, the key, the value and the rule it breaks.

    See Also
    --------
    parse_system : the same from text
    write_system : the inverse
    example : the built-in systems

    Examples
    --------
    >>> import tempfile, pathlib
    >>> import pt_active_mount as pam
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "system.toml"
    >>> pam.write_system(pam.example("park-singh-coupled"), path)
    >>> pam.read_system(path) == pam.example("park-singh-coupled")
    True
    """
    text = read_text(path, "system file")
    return parse_system(text, os.fspath(path), os.path.dirname(os.fspath(path)) or ".")


def _value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return _toml_string(value)
    if isinstance(value, (tuple, list)):
        return "[" + ", ".join(_value(v) for v in value) + "]"
    return repr(float(value))


_ESCAPES = {'"': '\\"', "\\": "\\\\", "\b": "\\b", "\t": "\\t", "\n": "\\n",
            "\f": "\\f", "\r": "\\r"}


def _toml_string(value: str) -> str:
    """A TOML basic string holding exactly ``value`` (any Unicode; control characters escaped)."""
    return '"' + "".join(_ESCAPES.get(ch) or (f"\\u{ord(ch):04x}" if ord(ch) < 0x20 or
                                              ord(ch) == 0x7F else ch) for ch in value) + '"'


def _element_lines(element: Element, comments: bool = True) -> list:
    lines = [f"type = {_value(element.kind)}"]
    for name, value in element.parameters().items():
        unit = element.units[name]
        if value is None or (unit == "bool" and value is False):  # an option at its default
            continue
        key = element.file_keys.get(name, name)
        if unit == "element":  # an inline table, where TOML allows no comments
            lines.append(f"{key} = {{ {', '.join(_element_lines(value, False))} }}")
        elif unit == "elements":  # an array of inline tables
            lines.append(f"{key} = [" + ", ".join(
                f"{{ {', '.join(_element_lines(item, False))} }}" for item in value) + "]")
        else:
            comment = f"  # {unit}" if unit and unit != "bool" and comments else ""
            lines.append(f"{key} = {_value(value)}{comment}")
    return lines


def _receiver_lines(receiver, file: str | None) -> list:
    rows = lambda matrix: "[" + ", ".join(_value(list(map(float, row))) for row in matrix) + "]"
    lines = ["", "[receiver]", f"name = {_value(receiver.name)}"]
    if receiver.kind == "modal":
        lines += ['type = "modal"', f"frequencies_hz = {_value(receiver.frequencies_hz)}  # Hz",
                  f"damping_ratios = {_value(receiver.damping_ratios)}"]
        for key, table in (("shapes", receiver.shapes), ("points", receiver.points)):
            if table:
                lines += ["", f"[receiver.{key}]  # global x, y, z rows, one column per mode; "
                          "mass-normalised, m per unit modal coordinate"]
                lines += [f"{n} = {rows(v)}" for n, v in table.items()]
        return lines
    if receiver.kind == "lti":
        ss = receiver.system
        return lines + ['type = "state-space"  # inputs Fb_<name>_<x|y|z> (N), outputs b_... (m)',
                        f"names = {_value(list(receiver.names))}", f"A = {rows(ss.A)}",
                        f"B = {rows(ss.B)}", f"C = {rows(ss.C)}"]
    if file is None:
        raise ModelError(f"receiver {receiver.name!r} is a measured receptance, which is not "
                         "TOML: write_system(system, path) writes it beside the system file")
    return lines + ['type = "receptance"', f"file = {_value(file)}  # m/N, read_receptance()"]


def _body_lines(body: RigidBody) -> list:
    J = body.inertia
    return [f"mass = {_value(body.mass)}  # kg", f"Ixx = {_value(J[0][0])}  # kg m^2",
            f"Iyy = {_value(J[1][1])}", f"Izz = {_value(J[2][2])}", f"Ixy = {_value(J[0][1])}",
            f"Ixz = {_value(J[0][2])}", f"Iyz = {_value(J[1][2])}",
            'products_of_inertia = "tensor"  # Ixy = -integral(x y dm)']


def format_system(system: MountingSystem, receptance_file: str | None = None) -> str:
    """The TOML text of a system, in plain SI numbers (angles in degrees).

    Parameters
    ----------
    system : MountingSystem
        The mounting system.
    receptance_file : str, optional
        For a `ReceptanceReceiver`: the file the ``[receiver]`` refers to
        (`write_system` writes it).

    Returns
    -------
    str
        The TOML text.

    See Also
    --------
    write_system : the text into a file
    parse_system : the inverse

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> print(pam.format_system(pam.example("park-singh-passive")).splitlines()[1])
    format = 2
    """
    if not isinstance(system, MountingSystem):
        raise ModelTypeError(f"system = {system!r}: must be a MountingSystem")
    body = system.body
    lines = ["# pt_active_mount system file: SI units (m, kg, N, s), angles in degrees",
             f"format = {_FORMAT_VERSION}", f"name = {_value(system.name)}",
             f"description = {_value(system.description)}",
             f"crank_axis = {_value(system.crank_axis)}", ""]
    if system.points:
        lines += ["[points]  # m, from the CG"]
        lines += [f"{name} = {_value(location)}" for name, location in system.points.items()]
        lines += [""]
    lines += ["[body]"] + _body_lines(body)
    for body_name, placed in system.bodies.items():
        lines += ["", "[[placed_body]]", f"name = {_value(body_name)}",
                  f"cg = {_value(placed.cg)}  # m, from the powertrain CG"]
        lines += _body_lines(placed.body)
    for mount in system.mounts:
        lines += ["", "[[mount]]", f"name = {_value(mount.name)}",
                  f"location = {_value(mount.location)}  # m",
                  f"angles = {_value(mount.angles_deg)}  # deg"]
        if mount.between != (MAIN_BODY, BASE):
            lines.append(f"between = {_value(list(mount.between))}")
        if mount.base_location is not None:
            lines.append(f"base_location = {_value(mount.base_location)}  # m")
        for axis, element in zip(AXES, mount.elements):
            if element is not None:
                lines += ["", f"[mount.{axis}]"] + _element_lines(element)
    if system.receiver is not None:
        lines += _receiver_lines(system.receiver, receptance_file)
    if system.engine is not None:
        lines += _engine_lines(system.engine)
    return "\n".join(lines) + "\n"


def write_system(system: MountingSystem, path) -> None:
    """Write a system file (TOML) that `read_system` reads back to an identical system.

    The write is atomic: a file that was there stays whole until the new one is
    complete.  A `ReceptanceReceiver` is written beside it as
    ``<stem>.receptance.npz`` (first), which the ``[receiver]`` table names; an
    existing file of that name is kept if it holds the same receptance and
    refused (nothing written) if it holds another.

    Parameters
    ----------
    system : MountingSystem
    path : str or os.PathLike
        The file to write (its folder must exist).

    Returns
    -------
    None
        The file is written whole or not at all.

    Raises
    ------
    OutputError
        The file cannot be written (nothing changed).

    See Also
    --------
    format_system : the text it writes
    read_system : the inverse

    Examples
    --------
    >>> import tempfile, pathlib
    >>> import pt_active_mount as pam
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "system.toml"
    >>> pam.write_system(pam.example("park-singh-passive"), path)
    >>> path.read_text().splitlines()[1]
    'format = 2'
    """
    receptance_file = None
    if not isinstance(getattr(system, "receiver", None), ReceptanceReceiver):
        write_atomic(path, format_system(system))
        return
    target = output_path(path)
    receptance_file = f"{target.stem}.receptance.npz"
    text = format_system(system, receptance_file)        # anything refused, refused before a write
    beside = target.parent / receptance_file
    if beside.exists():
        try:
            same = read_receptance(beside, system.receiver.name) == system.receiver
        except (ModelError, ModelTypeError):     # (SystemFileError is a ModelError)
            same = False
        if not same:
            raise OutputError(f"path = {os.fspath(path)!r}: {beside} exists and holds another "
                              "receptance; the system file's receptance goes there, so remove "
                              "it or save under another name (nothing was written)")
    else:
        write_receptance(system.receiver, beside)
    write_atomic(path, text)
