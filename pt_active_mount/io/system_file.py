"""System files: a whole `MountingSystem` in TOML (see ``docs/system-file.md``).

Quantities are plain numbers in SI units or strings with units (``"280 N/mm"``),
converted with pint; angles are in degrees.  `save` writes plain SI numbers, so
that ``load(save(system))`` gives back an identical system.
"""

from __future__ import annotations

import dataclasses
import os
import tomllib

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
from ..errors import ModelError, ModelTypeError, SystemFileError
from ..model.body import RigidBody
from ..model.mounts import AXES, Mount
from ..model.system import MountingSystem
from .files import read_text, write_atomic
from .units import to_si

__all__ = ["load", "loads", "save", "dumps", "FORMAT_VERSION", "ELEMENT_TYPES"]

#: The version written in (and required of) the ``format`` key.
FORMAT_VERSION = 1

#: Element classes by their ``type`` in system files.
ELEMENT_TYPES = {cls.kind: cls for cls in (Rubber, Rational, Hydraulic, HydraulicCoefficients,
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
                              f"{sorted(ELEMENT_TYPES)}")
    kind = table["type"]
    if kind not in ELEMENT_TYPES:
        raise SystemFileError(f"{where}.type = {kind!r}: unknown; known types are "
                              f"{sorted(ELEMENT_TYPES)}")
    cls = ELEMENT_TYPES[kind]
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


def _body(table) -> RigidBody:
    keys = ("mass",) + _INERTIA_KEYS + ("products_of_inertia",)
    _check_keys("body", table, keys, ("mass", "Ixx", "Iyy", "Izz"))
    mass = to_si("body.mass", table["mass"], "kg")
    moments = {k: to_si(f"body.{k}", table.get(k, 0.0), "kg*m^2") for k in _INERTIA_KEYS}
    convention = table.get("products_of_inertia")
    if convention is None and any(moments[k] != 0.0 for k in _INERTIA_KEYS[3:]):
        raise SystemFileError("body: products of inertia are given but products_of_inertia "
                              "is missing; set it to \"tensor\" (Ixy = -integral(x y dm)) or "
                              "\"integral\" (Pxy = +integral(x y dm))")
    try:
        return RigidBody.from_cad(mass, *(moments[k] for k in _INERTIA_KEYS),
                                  products=convention or "tensor")
    except (ModelError, ModelTypeError) as error:
        raise SystemFileError(f"body: {error}") from None


def _mount(index: int, table) -> Mount:
    where = f"mount[{index}]"
    if isinstance(table, dict) and isinstance(table.get("name"), str):
        where = f"mount[{index}] ({table['name']})"
    _check_keys(where, table, ("name", "location", "angles_deg") + AXES, ("name", "location"))
    elements = {axis: _element(f"{where}.{axis}", table[axis]) for axis in AXES if axis in table}
    location = _numbers(f"{where}.location", table["location"], "m", 3)
    angles = _numbers(f"{where}.angles_deg", table.get("angles_deg", [0.0, 0.0, 0.0]), "deg", 3)
    try:
        return Mount(table["name"], location, angles_deg=angles, **elements)
    except (ModelError, ModelTypeError) as error:
        raise SystemFileError(f"{where}: {error}") from None


def loads(text: str, source: str = "<string>") -> MountingSystem:
    """Read a system from TOML text.

    Parameters
    ----------
    text : str
        The TOML text of a system file.
    source : str
        Where it came from, for messages.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> text = pam.dumps(pam.example("park-singh-passive"))
    >>> pam.loads(text) == pam.example("park-singh-passive")
    True
    """
    try:
        document = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise SystemFileError(f"{source}: not valid TOML: {error}") from None
    try:
        _check_keys("file", document, ("format", "name", "description", "crank_axis", "points",
                                       "body", "mount"), ("format", "name", "body", "mount"))
        if document["format"] != FORMAT_VERSION:
            raise SystemFileError(f"format = {document['format']!r}: this version reads "
                                  f"format = {FORMAT_VERSION}")
        mounts = document["mount"]
        if not isinstance(mounts, list) or not mounts:
            raise SystemFileError("mount: must be one or more [[mount]] tables")
        body = _body(document["body"])
        mounts = [_mount(i, table) for i, table in enumerate(mounts)]
        crank_axis = _numbers("crank_axis", document.get("crank_axis", [1.0, 0.0, 0.0]), None, 3)
        try:
            return MountingSystem(body, mounts, crank_axis=crank_axis,
                                  points=_points(document.get("points", {})) or None,
                                  name=document["name"],
                                  description=document.get("description", ""))
        except (ModelError, ModelTypeError) as error:
            raise SystemFileError(str(error)) from None
    except SystemFileError as error:
        raise SystemFileError(f"{source}: {error}") from None


def load(path) -> MountingSystem:
    """Read a system file (TOML).

    Parameters
    ----------
    path : str or os.PathLike

    Raises
    ------
    SystemFileError
        With the file name, the key, the value and the rule it breaks.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> import pt_active_mount as pam
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "system.toml"
    >>> pam.save(pam.example("park-singh-coupled"), path)
    >>> pam.load(path) == pam.example("park-singh-coupled")
    True
    """
    text = read_text(path, "system file")
    return loads(text, os.fspath(path))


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


def dumps(system: MountingSystem) -> str:
    """The TOML text of a system, in plain SI numbers (angles in degrees).

    Parameters
    ----------
    system : MountingSystem
        The mounting system.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> print(pam.dumps(pam.example("park-singh-passive")).splitlines()[1])
    format = 1
    """
    if not isinstance(system, MountingSystem):
        raise ModelTypeError(f"system = {system!r}: must be a MountingSystem")
    body = system.body
    J = body.inertia
    lines = ["# pt_active_mount system file: SI units (m, kg, N, s), angles in degrees",
             f"format = {FORMAT_VERSION}", f"name = {_value(system.name)}",
             f"description = {_value(system.description)}",
             f"crank_axis = {_value(system.crank_axis)}", ""]
    if system.points:
        lines += ["[points]  # m, from the CG"]
        lines += [f"{name} = {_value(location)}" for name, location in system.points.items()]
        lines += [""]
    lines += ["[body]", f"mass = {_value(body.mass)}  # kg",
              f"Ixx = {_value(J[0][0])}  # kg m^2", f"Iyy = {_value(J[1][1])}",
              f"Izz = {_value(J[2][2])}", f"Ixy = {_value(J[0][1])}", f"Ixz = {_value(J[0][2])}",
              f"Iyz = {_value(J[1][2])}",
              'products_of_inertia = "tensor"  # Ixy = -integral(x y dm)']
    for mount in system.mounts:
        lines += ["", "[[mount]]", f"name = {_value(mount.name)}",
                  f"location = {_value(mount.location)}  # m",
                  f"angles_deg = {_value(mount.angles_deg)}"]
        for axis, element in zip(AXES, mount.elements):
            if element is not None:
                lines += ["", f"[mount.{axis}]"] + _element_lines(element)
    return "\n".join(lines) + "\n"


def save(system: MountingSystem, path) -> None:
    """Write a system file (TOML) that `load` reads back to an identical system.

    The write is atomic: a file that was there stays whole until the new one is
    complete.

    Parameters
    ----------
    system : MountingSystem
    path : str or os.PathLike
        The file to write (its folder must exist).

    Raises
    ------
    OutputError
        The file cannot be written (nothing changed).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> import pt_active_mount as pam
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "system.toml"
    >>> pam.save(pam.example("park-singh-passive"), path)
    >>> path.read_text().splitlines()[1]
    'format = 1'
    """
    write_atomic(path, dumps(system))
