"""Named numeric parameters of a system, to read, change and scale (optimisation, tolerances).

Names:

- ``body.mass``, ``body.Ixx`` .. ``body.Izz``, ``body.Ixy``, ``body.Ixz``, ``body.Iyz``
  (inertia-tensor entries, kg m^2);
- ``<mount>.location.x|y|z`` (m) and ``<mount>.angles.x|y|z`` (degrees);
- ``<element>.<field>`` for a scalar field of an element, named by its label
  ``<mount>_<axis>`` as in the signals (``m1_z.k``, ``m1_z.k_r``, ...), and
  ``<element>.<field>[i]`` for a coefficient (``m1_z.alpha[2]``);
- ``<element>.scale``: a factor on that element's dynamic stiffness
  (storage and loss together, `scale_element`), relative to the element as it
  is: it reads 1 and setting it scales the element (tolerance studies);
- ``<mount>.L_k``: the compressive-to-shear stiffness ratio ``k_z / k_x`` of a
  mount with rubber elements on x, y and z (setting it sets ``k_x = k_y = k_z / L_k``);
- ``receiver.frequencies_hz[k]`` (Hz) and ``receiver.damping_ratios[k]`` of a
  `ModalReceiver`'s modes.

Systems are immutable: `with_parameters` returns a new one.
"""

from __future__ import annotations

import dataclasses
import difflib
import re
from typing import NamedTuple

import numpy as np

from ..elements.analytic import ParallelActive, Rational, Rubber
from ..elements.tables import (
    AmplitudeDependentStiffness,
    MeasuredStiffness,
    StructuralDamping,
)
from ..errors import ModelError
from .body import RigidBody
from .system import require_system

__all__ = ["parameter_names", "get_parameter", "with_parameters", "scale_element",
           "parse_parameter", "Parameter", "element_with", "parameter_unit",
           "application_order"]

#: The parameters of a `ModalReceiver`, per mode: ``receiver.<field>[k]``.
RECEIVER_FIELDS = ("frequencies_hz", "damping_ratios")

_INERTIA = {"Ixx": (0, 0), "Iyy": (1, 1), "Izz": (2, 2), "Ixy": (0, 1), "Ixz": (0, 2),
            "Iyz": (1, 2)}
_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*(\[\d+\])?){1,2}$")


def parameter_names(system) -> list:
    """Every name `get_parameter` and `with_parameters` accept for this system.

    Parameters
    ----------
    system : MountingSystem

    Returns
    -------
    list of str
        The names, mounts in the system's order (``m1_z.k``, ``m1.location.z``, ...).

    See Also
    --------
    get_parameter : the value of one
    with_parameters : a system with some changed
    sweep : many variants at once

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> names = pam.parameter_names(pam.example("park-singh-passive"))
    >>> names[:3], "m1_z.k" in names, "m1.L_k" in names
    (['body.mass', 'body.Ixx', 'body.Iyy'], True, True)
    """
    require_system(system)
    return list(system.cached("parameter_names", _names))


def _names(system) -> tuple:
    names = ["body.mass"] + [f"body.{k}" for k in _INERTIA]
    for mount in system.mounts:
        names += [f"{mount.name}.location.{a}" for a in "xyz"]
        names += [f"{mount.name}.angles.{a}" for a in "xyz"]
        if _shear_ratio_applies(mount):
            names.append(f"{mount.name}.L_k")
    if system.modal_receiver is not None:
        for field in RECEIVER_FIELDS:
            names += [f"receiver.{field}[{k}]" for k in range(system.modal_receiver.modes)]
    for slot in system.element_slots():
        names.append(f"{slot.label}.scale")
        for field, value in slot.element.parameters().items():
            if isinstance(value, bool) or value is None:
                continue
            if isinstance(value, (int, float)):
                names.append(f"{slot.label}.{field}")
            elif isinstance(value, tuple) and all(isinstance(v, (int, float)) for v in value):
                names += [f"{slot.label}.{field}[{i}]" for i in range(len(value))]
    return tuple(names)


def _shear_ratio_applies(mount) -> bool:
    return all(isinstance(e, Rubber) for e in mount.elements) and mount.x.k == mount.y.k > 0


class Parameter(NamedTuple):
    """A parsed parameter name: what it belongs to and which value it is.

    ``owner`` is ``"body"``, a mount name or an element label; ``mount`` and
    ``axis`` locate it (``None`` for the body); ``field`` is the attribute
    (``"mass"``, ``"location"``, ``"k"``, ``"scale"``, ...), ``component`` the
    coordinate (``"x"``) of a location or angle, ``index`` a coefficient index.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> p = parse_parameter(pam.example("park-singh-passive"), "m1.location.z")
    >>> p.mount, p.field, p.component
    ('m1', 'location', 'z')
    """

    name: str
    owner: str
    mount: str | None
    axis: str | None
    field: str
    component: str | None
    index: int | None


def parse_parameter(system, name: str) -> Parameter:
    """Check ``name`` against `parameter_names` and split it.

    Parameters
    ----------
    system : MountingSystem
    name : str

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> parse_parameter(pam.example("park-singh-active"), "m1_z.alpha[2]").index
    2
    """
    require_system(system)
    known = system.cached("parameter_name_set", lambda s: frozenset(_names(s)))
    if not isinstance(name, str) or name not in known:
        guess = _did_you_mean(name, known)
        if not isinstance(name, str) or not _NAME.match(name):
            raise ModelError(f"parameter {name!r}: not a parameter name (owner.field, e.g. "
                             "'m1_z.k' or 'm1.location.x'; see parameter_names(system))"
                             f"{guess}")
        owner = name.partition(".")[0]
        owners = {"body"} | {m.name for m in system.mounts} | {
            s.label for s in system.element_slots()} | (
            {"receiver"} if system.modal_receiver is not None else set())
        if owner not in owners:
            raise ModelError(f"parameter {name!r}: no mount or element {owner!r}; mounts "
                             f"are {[m.name for m in system.mounts]}, elements "
                             f"{[s.label for s in system.element_slots()]}{guess}")
        raise ModelError(f"parameter {name!r}: this system has no such parameter (see "
                         f"parameter_names(system)){guess}")
    owner, _, rest = name.partition(".")
    if owner == "body":
        return Parameter(name, owner, None, None, rest, None, None)
    if owner == "receiver" and rest.startswith(RECEIVER_FIELDS):
        field, _, index = rest[:-1].partition("[")
        return Parameter(name, owner, None, None, field, None, int(index))
    mounts = {m.name for m in system.mounts}
    part, _, component = rest.partition(".")
    if owner in mounts and part in ("location", "angles", "L_k"):
        return Parameter(name, owner, owner, None, part, component or None, None)
    mount, axis = owner.rsplit("_", 1)
    index = None
    if part.endswith("]"):
        part, index = part[:-1].split("[")
        index = int(index)
    return Parameter(name, owner, mount, axis, part, None, index)


def parameter_unit(system, name: str) -> str | None:
    """The unit of a named parameter's value: SI, ``"deg"`` for angles, ``""`` for ratios.

    ``None`` for a polynomial coefficient (its unit depends on its power of s).

    Parameters
    ----------
    system : MountingSystem
        The mounting system.
    name : str
        A name of `parameter_names`.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> system = pam.example("park-singh-active")
    >>> [parameter_unit(system, n) for n in ("m1.location.z", "m1.angles.x", "m1_z.k_r",
    ...                                           "body.Ixx", "m1_z.scale", "m1_z.alpha[0]")]
    ['m', 'deg', 'N/m', 'kg*m^2', '', None]
    """
    require_system(system)
    p = parse_parameter(system, name)
    if p.owner == "body":
        return "kg" if p.field == "mass" else "kg*m^2"
    if p.owner == "receiver":
        return "Hz" if p.field == "frequencies_hz" else ""
    if p.field in ("location", "angles"):
        return "m" if p.field == "location" else "deg"
    if p.field in ("scale", "L_k"):
        return ""
    unit = type(system.slot(p.owner).element).units[p.field]
    return None if p.index is not None and unit is None else unit


def _did_you_mean(name, known) -> str:
    """``"; did you mean 'rod_x.k'?"`` for the closest parameter names, or ``""``.

    Dots and underscores are compared alike: ``rod.x.k`` is one typo from ``rod_x.k``.
    """
    if not isinstance(name, str):
        return ""
    plain = {k.replace("_", "."): k for k in known}
    close = difflib.get_close_matches(name.replace("_", "."), list(plain), n=2, cutoff=0.75)
    return "; did you mean " + " or ".join(repr(plain[c]) for c in close) + "?" if close else ""


def get_parameter(system, name: str) -> float:
    """The value of one named parameter (SI; angles in degrees).

    Parameters
    ----------
    system : MountingSystem
        The mounting system.
    name : str
        A name of `parameter_names`.

    Returns
    -------
    float
        The value, SI (angles in degrees).

    See Also
    --------
    parameter_names : the names a system has
    with_parameters : a system with values changed

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> pam.get_parameter(pam.example("park-singh-coupled"), "m1.angles.x")
    15.0
    """
    require_system(system)
    p = parse_parameter(system, name)
    if p.owner == "body":
        if p.field == "mass":
            return system.body.mass
        i, j = _INERTIA[p.field]
        return system.body.inertia[i][j]
    if p.owner == "receiver":
        return float(getattr(system.receiver, p.field)[p.index])
    mount = next(m for m in system.mounts if m.name == p.mount)
    if p.field == "L_k":
        return mount.z.k / mount.x.k
    if p.field in ("location", "angles"):
        vector = mount.location if p.field == "location" else mount.angles_deg
        return vector["xyz".index(p.component)]
    if p.field == "scale":
        return 1.0
    value = getattr(getattr(mount, p.axis), p.field)
    return float(value if p.index is None else value[p.index])


def with_parameters(system, values: dict):
    """A new system with the named parameters set (every other parameter unchanged).

    Parameters
    ----------
    system : MountingSystem
        The mounting system.
    values : dict
        ``{parameter name: value}`` (SI, angles in degrees).

    Returns
    -------
    MountingSystem
        A new system; the given one is unchanged.

    See Also
    --------
    get_parameter : read one value
    parameter_names : the names a system has
    sweep : many variants without building each system

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> system = pam.with_parameters(pam.example("park-singh-coupled"),
    ...                              {"m1.angles.x": 0.0, "m1.location.z": 0.0})
    >>> round(pam.core.roll_purity(system)[1], 9)
    1.0
    """
    require_system(system)
    if not isinstance(values, dict):
        raise ModelError(f"values = {values!r}: must be a dict name -> value")
    body, receiver = system.body, system.receiver
    mounts = {m.name: m for m in system.mounts}
    for name, p in application_order(system, values):
        value = values[name]
        if p.owner == "receiver":
            vector = list(getattr(receiver, p.field))
            vector[p.index] = value
            receiver = dataclasses.replace(receiver, **{p.field: tuple(vector)})
            continue
        if p.owner == "body":
            inertia = [list(row) for row in body.inertia]
            mass = body.mass
            if p.field == "mass":
                mass = value
            else:
                i, j = _INERTIA[p.field]
                inertia[i][j] = inertia[j][i] = value
            body = RigidBody(mass, inertia)
            continue
        mount = mounts[p.mount]
        if p.field == "L_k":
            k = mount.z.k / value
            mounts[p.mount] = dataclasses.replace(mount, x=dataclasses.replace(mount.x, k=k),
                                                  y=dataclasses.replace(mount.y, k=k))
        elif p.field in ("location", "angles"):
            key = "location" if p.field == "location" else "angles_deg"
            vector = list(getattr(mount, key))
            vector["xyz".index(p.component)] = value
            mounts[p.mount] = dataclasses.replace(mount, **{key: tuple(vector)})
        elif p.field == "scale":
            mounts[p.mount] = dataclasses.replace(mount, **{p.axis: scale_element(
                getattr(mount, p.axis), value)})
        else:
            changed = element_with(getattr(mount, p.axis), {(p.field, p.index): value})
            mounts[p.mount] = dataclasses.replace(mount, **{p.axis: changed})
    return system.replace(body=body, mounts=[mounts[m.name] for m in system.mounts],
                          receiver=receiver)


#: The order parameters apply in, whatever the order they are given in: the element's own
#: fields first, then the shear ratio (``k_x = k_y = k_z / L_k``, from the new ``k_z``),
#: then the stiffness scale (a factor on the element as the other changes left it).
_APPLICATION_RANK = {"L_k": 1, "scale": 2}


def application_order(system, names) -> list:
    """``[(name, Parameter)]`` in the one order `with_parameters` and `sweep` apply them.

    Independent of the order of ``names``; a set that gives one quantity twice (a shear
    element's ``k`` with its mount's ``L_k``) is refused, since one of the two would be
    lost.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> system = pam.example("park-singh-passive")
    >>> [n for n, _ in application_order(system, ["m1_z.scale", "m1_z.k"])]
    ['m1_z.k', 'm1_z.scale']
    """
    parsed = [(name, parse_parameter(system, name)) for name in names]
    shear = {p.mount for _, p in parsed if p.field == "L_k"}
    for name, p in parsed:
        if p.mount in shear and p.axis in ("x", "y") and p.field == "k":
            raise ModelError(f"parameters {name!r} and '{p.mount}.L_k' both set the shear "
                             f"stiffness of mount {p.mount} (k_x = k_y = k_z / L_k); give "
                             "one of them")
    return sorted(parsed, key=lambda item: _APPLICATION_RANK.get(item[1].field, 0))


def element_with(element, changes: dict):
    """The element with fields changed: ``{(field, index or None): value}``.

    Parameters
    ----------
    element : Element
    changes : dict
        ``{(field, index or None): value}``.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> element_with(pam.Rubber(1e5, 20.0), {("k", None): 2e5})
    Rubber(k=200000.0, c=20.0)
    """
    fields = {}
    for (field, index), value in changes.items():
        if index is None:
            fields[field] = value
        else:
            vector = list(fields.get(field, getattr(element, field)))
            vector[index] = value
            fields[field] = tuple(vector)
    return dataclasses.replace(element, **fields)


def scale_element(element, factor: float):
    """The element with its (passive) dynamic stiffness multiplied by ``factor``.

    A stiffness tolerance scales storage and loss together: a rubber element's
    ``k`` and ``c``, a rational element's numerator, a table's columns; an
    active element keeps its actuator path.

    Parameters
    ----------
    element : Element or FrequencyDomainElement
    factor : float
        The factor on the passive dynamic stiffness (> 0).

    Returns
    -------
    Element
        A new element; an active element keeps its actuator path unscaled.

    See Also
    --------
    with_parameters : change named parameters of a system
    MountingSystem.with_element : put an element into a mount

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> pam.scale_element(pam.Rubber(1e5, 20.0), 1.1)
    Rubber(k=110000.00000000001, c=22.0)
    """
    if isinstance(element, Rubber):
        return Rubber(element.k * factor, element.c * factor)
    if isinstance(element, StructuralDamping):
        return StructuralDamping(element.k * factor, element.eta)
    if isinstance(element, MeasuredStiffness):
        columns = {}
        for name in ("k", "c", "magnitude"):
            if getattr(element, name) is not None:
                columns[name] = tuple(np.multiply(getattr(element, name), factor))
        if element.static_stiffness is not None:
            columns["static_stiffness"] = element.static_stiffness * factor
        return dataclasses.replace(element, **columns)
    if isinstance(element, AmplitudeDependentStiffness):
        return dataclasses.replace(element, tables=tuple(scale_element(t, factor)
                                                         for t in element.tables))
    passive = Rational(tuple(np.multiply(element.numerator, factor)), element.denominator)
    if element.is_active:
        return ParallelActive(passive, element.actuator_numerator, element.actuator_denominator)
    return passive
