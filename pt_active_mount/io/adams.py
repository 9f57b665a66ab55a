"""The mounting system as an Adams/Solver dataset (``.adm``): a part on BUSHINGs to ground.

Statements written (see ``docs/cae-export.md``):

- ``UNITS`` (SI, or mm-t-s: millimetre, tonne... written as MM, MEGAGRAM);
- ``PART/1, GROUND`` and the powertrain ``PART/2`` with its mass and ``IP``
  (``Ixy, Ixz, Iyz`` are Adams' positive integrals ``+integral(x y dm)``, i.e.
  minus the tensor's off-diagonal entries) about its CM marker at the origin;
- per mount ``i`` (1, 2, ...) an ``I`` marker ``10 + 2 i`` on the powertrain and
  a ``J`` marker ``11 + 2 i`` on ground at the mount point, oriented by ``ZP``/``XP`` (points on the local z axis and in
  the local x-z plane) to the mount's principal axes, and a ``BUSHING`` with
  ``K`` the static rates K(0) and ``C`` the viscous damping along local x, y,
  z (as the Nastran PBUSH; rotational terms 0).

A BUSHING is linear and frequency-independent: frequency-dependent elements
enter with K(0) and ``Im K / w`` at 1 Hz; the Nastran deck carries their
tables.  Only the passive path of an active element is written.
"""

from __future__ import annotations

import numpy as np

from ..errors import ModelError
from ..model.system import require_system
from .files import write_atomic
from .nastran import UNIT_SYSTEMS, element_rates

__all__ = ["adams_dataset", "write_adams"]

_UNITS = {"SI": "FORCE = NEWTON, MASS = KILOGRAM, LENGTH = METER, TIME = SECOND",
          "mm-t-s": "FORCE = NEWTON, MASS = MEGAGRAM, LENGTH = MILLIMETER, TIME = SECOND"}


def _numbers(values) -> str:
    return ", ".join(f"{float(v) + 0.0:.10g}" for v in values)  # + 0.0: no "-0"


def adams_dataset(system, units: str = "SI") -> str:
    """The ``.adm`` text of a system: the powertrain part on one BUSHING per mount.

    Parameters
    ----------
    system : MountingSystem
    units : {"SI", "mm-t-s"}

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> text = pam.adams_dataset(pam.example("park-singh-passive"))
    >>> [line for line in text.splitlines() if line.startswith("BUSHING/")][0]
    'BUSHING/1, I = 12, J = 13, K = 112000, 112000, 280000, C = 12, 12, 30, KT = 0, 0, 0, CT = 0, 0, 0'
    """
    require_system(system)
    if units not in UNIT_SYSTEMS:
        raise ModelError(f"units = {units!r}: must be one of {list(UNIT_SYSTEMS)}")
    length, mass = UNIT_SYSTEMS[units]["length"], UNIT_SYSTEMS[units]["mass"]
    J = np.asarray(system.body.inertia_tensor) * mass * length ** 2
    lines = [f"pt_active_mount: {system.name}", "!",
             f"UNITS/{_UNITS[units]}", "!", "PART/1, GROUND", "!",
             f"PART/2, MASS = {system.body.mass * mass:.10g}, CM = 2, IP = "
             + _numbers([J[0, 0], J[1, 1], J[2, 2], -J[0, 1], -J[0, 2], -J[1, 2]]),
             "MARKER/2, PART = 2, QP = 0, 0, 0"]
    for i, mount in enumerate(system.mounts, 1):
        origin = np.asarray(mount.location) * length
        axes = mount.rotation
        orientation = (f"QP = {_numbers(origin)}, ZP = {_numbers(origin + length * axes[:, 2])}"
                       f", XP = {_numbers(origin + length * axes[:, 0])}")
        rates = [element_rates(e) for e in mount.elements]
        marker_i, marker_j = 10 + 2 * i, 11 + 2 * i
        lines += ["!", f"! mount {mount.name}",
                  f"MARKER/{marker_i}, PART = 2, {orientation}",
                  f"MARKER/{marker_j}, PART = 1, {orientation}",
                  f"BUSHING/{i}, I = {marker_i}, J = {marker_j}, "
                  f"K = {_numbers(r[0] / length for r in rates)}, "
                  f"C = {_numbers(r[1] / length for r in rates)}, KT = 0, 0, 0, CT = 0, 0, 0"]
    lines += ["!", "END"]
    return "\n".join(lines) + "\n"


def write_adams(system, path, units: str = "SI"):
    """Write `adams_dataset` to ``path`` atomically; returns the path.

    Parameters
    ----------
    system : MountingSystem
    path : str or os.PathLike
        The dataset (``.adm``); its folder must exist.
    units : {"SI", "mm-t-s"}

    Examples
    --------
    >>> import tempfile, pathlib
    >>> import pt_active_mount as pam
    >>> path = pam.write_adams(pam.example("park-singh-active"),
    ...                        pathlib.Path(tempfile.mkdtemp()) / "mounts.adm")
    >>> path.read_text().count("BUSHING/")
    4
    """
    return write_atomic(path, adams_dataset(system, units), "path")
