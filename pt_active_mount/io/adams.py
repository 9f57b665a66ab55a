"""The mounting system as an Adams/Solver dataset (``.adm``): rigid parts on BUSHINGs.

Statements written (field by field in ``docs/cae-export.md``, after the Adams
Solver statement reference: TITLE line, UNITS, PART, MARKER, BUSHING, END):

- the title (the first line), then ``UNITS`` (SI: NEWTON, KILOGRAM, METER,
  SECOND; mm-t-s: NEWTON, TONNE, MILLIMETER, SECOND);
- ``PART/1, GROUND``; the powertrain ``PART/2`` and each placed body
  ``PART/3``, ... with its mass and ``IP`` (``Ixy, Ixz, Iyz`` are Adams'
  positive integrals ``+integral(x y dm)``, i.e. minus the tensor's
  off-diagonal entries) about its CM marker (the part's id) at its CG, axes
  global; each part's body coordinate system is the global frame;
- per mount an ``I`` marker on the near body and a ``J`` marker on the far one
  (ground for the base or a receiver), both at the mount point and oriented by
  ``ZP``/``XP`` (points on the local z axis and in the local x-z plane) to the
  mount's principal axes, and a ``BUSHING`` with ``K`` the static rates K(0)
  and ``C`` the viscous damping along local x, y, z (as the Nastran PBUSH;
  rotational terms 0).

A BUSHING is linear and frequency-independent: frequency-dependent elements
enter with K(0) and ``Im K / w`` at 1 Hz; the Nastran deck carries their
tables.  Only the passive path of an active element is written.  Lines stay
within 80 characters; a statement goes on in lines that start with a comma.
"""

from __future__ import annotations

import numpy as np

from ..errors import ModelError
from ..model.body import BASE, MAIN_BODY
from ..model.system import require_system
from .files import one_line, write_atomic
from .nastran import UNIT_SYSTEMS, _element_rates

__all__ = ["format_adams", "write_adams"]

_UNITS = {"SI": ("NEWTON", "KILOGRAM", "METER", "SECOND"),
          "mm-t-s": ("NEWTON", "TONNE", "MILLIMETER", "SECOND")}
#: The longest line written (the FORTRAN solver's 80-column statement lines).
LINE_WIDTH = 80


def _numbers(values) -> str:
    return ", ".join(f"{float(v) + 0.0:.10g}" for v in values)  # + 0.0: no "-0"


def _statement(head: str, *arguments: str) -> list:
    """``head, arg, arg, ...`` in lines of at most 80 characters, ``,`` continuations."""
    lines, line = [], head
    for argument in arguments:
        if len(line) + 2 + len(argument) <= LINE_WIDTH:
            line += ", " + argument
        else:
            lines.append(line)
            line = ", " + argument
    return lines + [line]


def format_adams(system, units: str = "SI") -> str:
    """The ``.adm`` text of a system: each rigid body a part, one BUSHING per mount.

    Parameters
    ----------
    system : MountingSystem
    units : {"SI", "mm-t-s"}

    Returns
    -------
    str
        The dataset: its title line, the statements, ``END``.

    See Also
    --------
    write_adams : the same, written to a file.
    format_nastran : the system as a Nastran bulk-data deck (with frequency tables).

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> lines = pam.format_adams(pam.example("park-singh-passive")).splitlines()
    >>> first = [k for k, line in enumerate(lines) if line.startswith("BUSHING/")][0]
    >>> print("\\n".join(lines[first:first + 2]))
    BUSHING/1, I = 12, J = 13, K = 112000, 112000, 280000, C = 12, 12, 30
    , KT = 0, 0, 0, CT = 0, 0, 0
    """
    require_system(system)
    if units not in UNIT_SYSTEMS:
        raise ModelError(f"units = {units!r}: must be one of {list(UNIT_SYSTEMS)}")
    length, mass = UNIT_SYSTEMS[units]["length"], UNIT_SYSTEMS[units]["mass"]
    force, mass_unit, length_unit, time = _UNITS[units]
    bodies = [(MAIN_BODY, system.body, np.zeros(3))] + [
        (name, placed.body, np.array(placed.cg)) for name, placed in system.bodies.items()]
    part = {name: 2 + b for b, (name, _, _) in enumerate(bodies)}
    part[BASE] = 1
    first_marker = 10 * (1 + (len(bodies) + 1) // 10)  # above every CM marker
    lines = [f"pt_active_mount: {one_line(system.name)}"[:LINE_WIDTH], "!",
             *_statement(f"UNITS/FORCE = {force}", f"MASS = {mass_unit}",
                         f"LENGTH = {length_unit}", f"TIME = {time}"),
             "!", "PART/1, GROUND"]
    for name, body, cg in bodies:
        J = np.asarray(body.inertia_tensor) * mass * length ** 2
        pid = part[name]
        lines += ["!", f"! body {name}",
                  *_statement(f"PART/{pid}", f"MASS = {body.mass * mass:.10g}", f"CM = {pid}",
                              "IP = " + _numbers([J[0, 0], J[1, 1], J[2, 2]]),
                              _numbers([-J[0, 1], -J[0, 2], -J[1, 2]])),
                  f"MARKER/{pid}, PART = {pid}, QP = {_numbers(cg * length)}"]
    for i, mount in enumerate(system.mounts, 1):
        origin = np.asarray(mount.location) * length
        axes = mount.rotation
        orientation = (f"QP = {_numbers(origin)}",
                       f"ZP = {_numbers(origin + length * axes[:, 2])}",
                       f"XP = {_numbers(origin + length * axes[:, 0])}")
        rates = [_element_rates(e) for e in mount.elements]
        near, far = mount.between
        marker_i, marker_j = first_marker + 2 * i, first_marker + 1 + 2 * i
        where = "ground" if far == BASE else far
        if mount.name in system.attached_mounts:
            where = f"ground (held: receiver {one_line(system.receiver.name)} is not written)"
        lines += ["!", f"! mount {mount.name}: {near} to {where}"[:LINE_WIDTH],
                  *_statement(f"MARKER/{marker_i}, PART = {part[near]}", *orientation),
                  *_statement(f"MARKER/{marker_j}, PART = {part[far]}", *orientation),
                  *_statement(f"BUSHING/{i}", f"I = {marker_i}", f"J = {marker_j}",
                              f"K = {_numbers(r[0] / length for r in rates)}",
                              f"C = {_numbers(r[1] / length for r in rates)}",
                              "KT = 0, 0, 0", "CT = 0, 0, 0")]
    lines += ["!", "END"]
    return "\n".join(lines) + "\n"


def write_adams(system, path, units: str = "SI"):
    """Write `format_adams` to ``path`` atomically; returns the path.

    Parameters
    ----------
    system : MountingSystem
    path : str or os.PathLike
        The dataset (``.adm``); its folder must exist.
    units : {"SI", "mm-t-s"}

    Returns
    -------
    pathlib.Path
        The path written (whole or not at all).

    See Also
    --------
    format_adams : the dataset's text
    write_nastran : the Nastran deck

    Examples
    --------
    >>> import tempfile, pathlib
    >>> import pt_active_mount as pam
    >>> path = pam.write_adams(pam.example("park-singh-active"),
    ...                        pathlib.Path(tempfile.mkdtemp()) / "mounts.adm")
    >>> path.read_text().count("BUSHING/")
    4
    """
    return write_atomic(path, format_adams(system, units), "path")
