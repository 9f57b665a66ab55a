"""Named numeric parameters of a system, to read, change and scale (optimisation, tolerances).

Names:

- ``body.mass``, ``body.Ixx`` .. ``body.Izz``, ``body.Ixy``, ``body.Ixz``, ``body.Iyz``
  (inertia-tensor entries, kg m^2);
- ``<mount>.location.x|y|z`` (m) and ``<mount>.angles.x|y|z`` (degrees);
- ``<mount>.<axis>.<field>`` for a scalar field of the element on that axis
  (``m1.z.k``, ``m1.z.k_r``, ...) and ``<mount>.<axis>.<field>[i]`` for a
  coefficient (``m1.z.alpha[2]``);
- ``<mount>.<axis>.scale``: a factor on that element's dynamic stiffness
  (storage and loss together, `scale_element`), relative to the element as it
  is: it reads 1 and setting it scales the element (tolerance studies);
- ``<mount>.L_k``: the compressive-to-shear stiffness ratio ``k_z / k_x`` of a
  mount with rubber elements on x, y and z (setting it sets ``k_x = k_y = k_z / L_k``).

Systems are immutable: `with_parameters` returns a new one.
"""

from __future__ import annotations

import dataclasses
import re

import numpy as np

from .body import RigidBody
from .elements import ParallelActive, Rational, Rubber
from .errors import ModelError
from .measured import MeasuredStiffness, StructuralDamping
from .mounts import AXES

__all__ = ["parameter_names", "get_parameter", "with_parameters", "scale_element"]

_INERTIA = {"Ixx": (0, 0), "Iyy": (1, 1), "Izz": (2, 2), "Ixy": (0, 1), "Ixz": (0, 2),
            "Iyz": (1, 2)}
_NAME = re.compile(r"^(?P<owner>[A-Za-z][A-Za-z0-9_]*)\.(?P<part>[A-Za-z_][A-Za-z0-9_]*)"
                   r"(?:\.(?P<field>[A-Za-z_][A-Za-z0-9_]*)(?:\[(?P<index>\d+)\])?)?$")


def parameter_names(system) -> list:
    """Every name `get_parameter` and `with_parameters` accept for this system.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> names = pam.parameter_names(pam.example("park-singh-passive"))
    >>> names[:3], "m1.z.k" in names, "m1.L_k" in names
    (['body.mass', 'body.Ixx', 'body.Iyy'], True, True)
    """
    names = ["body.mass"] + [f"body.{k}" for k in _INERTIA]
    for mount in system.mounts:
        names += [f"{mount.name}.location.{a}" for a in "xyz"]
        names += [f"{mount.name}.angles.{a}" for a in "xyz"]
        for axis, element in zip(AXES, mount.elements):
            if element is None:
                continue
            names.append(f"{mount.name}.{axis}.scale")
            for field, value in element.parameters().items():
                if isinstance(value, bool) or value is None:
                    continue
                if isinstance(value, (int, float)):
                    names.append(f"{mount.name}.{axis}.{field}")
                elif isinstance(value, tuple):
                    names += [f"{mount.name}.{axis}.{field}[{i}]" for i in range(len(value))]
        if _shear_ratio_applies(mount):
            names.append(f"{mount.name}.L_k")
    return names


def _shear_ratio_applies(mount) -> bool:
    return all(isinstance(e, Rubber) for e in mount.elements) and mount.x.k == mount.y.k > 0


def _parse(system, name):
    match = _NAME.match(name) if isinstance(name, str) else None
    if not match:
        raise ModelError(f"parameter {name!r}: not a parameter name; see "
                         "parameter_names(system)")
    owner, part, field, index = match["owner"], match["part"], match["field"], match["index"]
    if owner != "body":
        mounts = {m.name: m for m in system.mounts}
        if owner not in mounts:
            raise ModelError(f"parameter {name!r}: no mount {owner!r}; mounts are "
                             f"{list(mounts)}")
    if name not in parameter_names(system):
        raise ModelError(f"parameter {name!r}: this system has no such parameter; see "
                         "parameter_names(system)")
    return owner, part, field, None if index is None else int(index)


def get_parameter(system, name: str) -> float:
    """The value of one named parameter (SI; angles in degrees).

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> pam.get_parameter(pam.example("park-singh-coupled"), "m1.angles.x")
    15.0
    """
    owner, part, field, index = _parse(system, name)
    if owner == "body":
        if part == "mass":
            return system.body.mass
        i, j = _INERTIA[part]
        return system.body.inertia[i][j]
    mount = next(m for m in system.mounts if m.name == owner)
    if part == "L_k":
        return mount.z.k / mount.x.k
    if part in ("location", "angles"):
        return getattr(mount, part if part == "location" else "angles_deg")["xyz".index(field)]
    if field == "scale":
        return 1.0
    value = getattr(getattr(mount, part), field)
    return float(value if index is None else value[index])


def with_parameters(system, values: dict):
    """A new system with the named parameters set (every other parameter unchanged).

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> system = pam.with_parameters(pam.example("park-singh-coupled"),
    ...                              {"m1.angles.x": 0.0, "m1.location.z": 0.0})
    >>> round(pam.roll_purity(system)[1], 9)
    1.0
    """
    if not isinstance(values, dict):
        raise ModelError(f"values = {values!r}: must be a dict name -> value")
    body = system.body
    mounts = {m.name: m for m in system.mounts}
    for name, value in values.items():
        owner, part, field, index = _parse(system, name)
        if owner == "body":
            inertia = [list(row) for row in body.inertia]
            mass = body.mass
            if part == "mass":
                mass = value
            else:
                i, j = _INERTIA[part]
                inertia[i][j] = inertia[j][i] = value
            body = RigidBody(mass, inertia)
            continue
        mount = mounts[owner]
        if part == "L_k":
            k = mount.z.k / value
            mounts[owner] = dataclasses.replace(mount, x=dataclasses.replace(mount.x, k=k),
                                                y=dataclasses.replace(mount.y, k=k))
        elif part in ("location", "angles"):
            key = "location" if part == "location" else "angles_deg"
            vector = list(getattr(mount, key))
            vector["xyz".index(field)] = value
            mounts[owner] = dataclasses.replace(mount, **{key: tuple(vector)})
        elif field == "scale":
            mounts[owner] = dataclasses.replace(mount, **{part: scale_element(getattr(mount, part),
                                                                              value)})
        else:
            changed = element_with(getattr(mount, part), {(field, index): value})
            mounts[owner] = dataclasses.replace(mount, **{part: changed})
    return system.replace(body=body, mounts=[mounts[m.name] for m in system.mounts])


def element_with(element, changes: dict):
    """The element with fields changed: ``{(field, index or None): value}``."""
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
    passive = Rational(tuple(np.multiply(element.numerator, factor)), element.denominator)
    if element.is_active:
        return ParallelActive(passive, element.actuator_numerator, element.actuator_denominator)
    return passive
