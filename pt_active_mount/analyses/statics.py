"""Static sag and mount loads under gravity, a mean engine torque and extra loads.

Uses each element's static stiffness K(0); a measured table must carry a
static rate (``static_stiffness``), its lowest point is not K(0).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import ModelError
from ..model.body import DOF_NAMES
from ..model.body import AXES
from ..model.system import require_system
from ..results import Result, Table
from ..validation import real_number, real_vector
from ..core.signals import ROUNDOFF

__all__ = ["static_analysis", "StaticResult"]

#: Standard gravity, m/s^2.
_STANDARD_GRAVITY = 9.80665


def _shown(q) -> np.ndarray:
    """A CG displacement with its round-off (below ``ROUNDOFF`` = 1e-9 of the largest entry) as 0."""
    q = np.asarray(q, dtype=float)
    return np.where(np.abs(q) > ROUNDOFF * np.abs(q).max(), q, 0.0)


def _displacement_text(q) -> str:
    """A CG displacement for a table: mm and rad, round-off as 0.

    Entries below 1e-9 of the largest motion (rotations on a 1 m arm) are
    round-off of the solve, not a displacement.

    Parameters
    ----------
    q : array_like, shape (6,)
        CG translations (m) and rotations (rad).

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> _displacement_text([1.6e-35, 0.0, -9.856e-4, 5.9e-20, 0.0, 0.0])
    'x = 0 mm, y = 0 mm, z = -0.9856 mm, rx = 0 rad, ry = 0 rad, rz = 0 rad'
    """
    shown = _shown(q)
    return ", ".join(f"{d} = {v * (1e3 if i < 3 else 1.0) + 0.0:.4g} {'mm' if i < 3 else 'rad'}"
                     for i, (d, v) in enumerate(zip(DOF_NAMES, shown)))


@dataclass(frozen=True)
class StaticResult(Result):
    """The static equilibrium of the powertrain on its mounts.

    Attributes
    ----------
    system_name : str
    displacement : ndarray, shape (6,)
        ``q = K(0)^-1 f``: CG translations (m) and rotations (rad).
    load : ndarray, shape (6,)
        The generalised static load ``f`` at the CG (N, N m).
    elements : tuple of str
        ``<mount>_<axis>`` of every element, the order of the per-element arrays.
    deflection : ndarray
        Compression of every element along its principal axis, m (``c = -G q``).
    force : ndarray
        Static force of every element, ``K(0) c`` (N, compression positive).
    mount_forces : dict
        mount -> force the mount exerts on the body, global X, Y, Z (N).
    load_share : dict
        mount -> the share of the total load along gravity that the mount
        carries (the shares sum to 1); empty without gravity.
    in_tension : tuple of str
        Mounts (not rods) whose compressive (local z) element is pulled
        (force < 0): a rubber mount pulled off its seat.
    rods : dict
        Torque rod (`Mount.is_rod`) -> its axial force, N (positive in
        compression; a rod in tension is normal).
    over_limit : tuple of str
        Elements whose ``|deflection|`` exceeds the deflection limit.
    bodies : dict
        placed body -> its displacement (6,), like ``displacement``; empty for one body.
    torque : float
        The mean torque carried about the crank axis, N m (``gear_ratio`` times
        the crank torque).
    gear_ratio : float or None
        The gear ratio it was carried through.
    system : MountingSystem
        The system it is the equilibrium of.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> result = pam.static_analysis(pam.example("park-singh-passive"))
    >>> result.elements[:3]
    ('m1_x', 'm1_y', 'm1_z')
    """

    system_name: str
    displacement: np.ndarray
    load: np.ndarray
    elements: tuple
    deflection: np.ndarray
    force: np.ndarray
    mount_forces: dict
    load_share: dict
    in_tension: tuple
    over_limit: tuple
    bodies: dict = field(default_factory=dict)
    rods: dict = field(default_factory=dict)
    torque: float = 0.0
    gear_ratio: float | None = None
    system: Any = field(default=None, repr=False, compare=False)

    def plot(self, **options):
        """Deflection and force of every element: `plot_static`."""
        from ..presentation.model_plots import plot_static
        return plot_static(self, **options)

    def table(self) -> str:
        """A readable report: CG displacement, then every element's deflection and force."""
        lines = [self.torque_text(), "CG displacement: " + _displacement_text(self.displacement)]
        lines += [f"{name} displacement: " + _displacement_text(q) for name, q in
                  self.bodies.items()]
        lines.append(f"{'element':<10} {'deflection [mm]':>16} {'force [N]':>11}")
        for name, c, F in zip(self.elements, self.deflection, self.force):
            lines.append(f"{name:<10} {round(1e3 * c, 4) + 0.0:16.4f} {round(F, 2) + 0.0:11.2f}")
        if self.load_share:
            lines.append("load share along gravity: " + ", ".join(
                f"{m} {100 * s:.1f} %" for m, s in self.load_share.items()))
        lines.append("mounts in tension: " + (", ".join(self.in_tension) or "none"))
        if self.rods:
            lines.append("torque rods: " + ", ".join(self.rod_text(name) for name in self.rods))
        lines.append("beyond the deflection limit: " + (", ".join(self.over_limit) or "none"))
        return "\n".join(lines)

    def tables(self) -> tuple:
        """Two `Table` objects: the CG displacement of each body, and every element's
        deflection, force and state (a rod in tension is normal) with the load shares."""
        displacement = Table(
            f"CG displacement under gravity and the {self.torque_text()}",
            ("body", "x [mm]", "y [mm]", "z [mm]", "rx [mrad]", "ry [mrad]", "rz [mrad]"),
            tuple((name, *(1e3 * _shown(q))) for name, q in
                  [("powertrain", self.displacement)] + list(self.bodies.items())),
            ("",) + (".4g",) * 6)
        mounts = [label.rsplit("_", 1)[0] for label in self.elements]
        states = []
        for label, mount, force in zip(self.elements, mounts, self.force):
            if mount in self.rods:
                states.append("rod in tension (normal)" if force < 0 else "rod in compression")
            else:
                states.append("IN TENSION" if mount in self.in_tension
                              and label.endswith("_z") else "")
        shares = [100 * self.load_share[m] if m in self.load_share and label.endswith("_z")
                  else None for label, m in zip(self.elements, mounts)]
        elements = Table("every element: compression positive, static stiffness K(0)",
                         ("element", "deflection [mm]", "force [N]", "state",
                          "mount's load share [%]"),
                         tuple(zip(self.elements, (round(1e3 * c, 4) for c in self.deflection),
                                   (round(F, 2) for F in self.force), states, shares)),
                         ("", ".4f", ".2f", "", ".1f"))
        return displacement, elements

    def torque_text(self) -> str:
        """The torque carried, with the gear ratio it came through."""
        if self.gear_ratio is None:
            return f"mean torque carried: {self.torque + 0.0:g} N m about the crank axis"
        return (f"mean torque carried: {self.torque + 0.0:g} N m about the crank axis "
                f"({self.torque / self.gear_ratio + 0.0:g} N m at the crank x gear ratio "
                f"{self.gear_ratio:g})")

    def rod_text(self, name: str) -> str:
        """A rod's axial force and its state: tension is normal for a rod."""
        force = self.rods[name]
        state = "compression" if force > 0 else "tension (normal for a rod)" if force < 0 \
            else "unloaded"
        return f"{name} {abs(force):.1f} N {state}"

    def as_dict(self) -> dict:
        """The JSON form of ``pt-active-mount static --json``."""
        bodies = {"bodies": {name: dict(zip(DOF_NAMES, map(float, q)))
                             for name, q in self.bodies.items()}} if self.bodies else {}
        return {"system": self.system_name,
                "displacement": dict(zip(DOF_NAMES, map(float, self.displacement))), **bodies,
                "elements": {name: {"deflection": float(c), "force": float(F)}
                             for name, c, F in zip(self.elements, self.deflection, self.force)},
                "mount_forces": {m: list(map(float, v)) for m, v in self.mount_forces.items()},
                "load_share": {m: float(v) for m, v in self.load_share.items()},
                "in_tension": list(self.in_tension), "over_limit": list(self.over_limit),
                "rods": {m: float(v) for m, v in self.rods.items()},
                "torque": float(self.torque), "gear_ratio": self.gear_ratio}


def static_analysis(system, gravity=(0.0, 0.0, -_STANDARD_GRAVITY), torque: float = 0.0,
                    gear_ratio: float | None = None, force=(0.0, 0.0, 0.0),
                    moment=(0.0, 0.0, 0.0), deflection_limit: float | None = None
                    ) -> StaticResult:
    """Static displacement and mount loads, ``K(0) q = f``.

    Parameters
    ----------
    system : MountingSystem
    gravity : sequence of 3 floats or None
        Gravitational acceleration in the global frame, m/s^2 (default
        9.80665 m/s^2 along -Z); ``None`` for no weight.
    torque : float
        Mean engine torque about the crank axis, N m (the same sign as the
        input ``T``).
    gear_ratio : float, optional
        With a gear ratio ``i``, the powertrain carries the reaction of the
        gearbox output torque, ``i * torque``, about the crank axis (a
        longitudinal powertrain); without it, ``torque`` itself.
    force, moment : sequence of 3 floats
        Extra static force (N) and moment (N m) at the CG, global frame.
    deflection_limit : float, optional
        Flag elements whose deflection magnitude exceeds it (m).

    Returns
    -------
    StaticResult

    See Also
    --------
    solve_load_cases : nonlinear statics per load case
    plot_static : the sag and mount loads drawn

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> result = pam.static_analysis(pam.example("park-singh-passive"))
    >>> round(float(1e3 * result.displacement[2]), 4)   # mm of sag: m g / (4 k_a)
    -0.88
    >>> round(sum(result.load_share.values()), 12)
    1.0
    """
    require_system(system)
    system.require_coordinates("static_analysis()")
    load = np.zeros(6)
    weight = None
    if gravity is not None:
        weight = system.body.mass * np.array(real_vector("gravity", gravity, 3))
        load[:3] += weight
    torque = real_number("torque", torque, unit="N*m")
    if gear_ratio is not None:
        gear_ratio = real_number("gear_ratio", gear_ratio, minimum=0.0, strict=True)
        torque *= gear_ratio
    load[3:] += torque * np.array(system.crank_axis)
    load[:3] += real_vector("force", force, 3)
    load[3:] += real_vector("moment", moment, 3)
    if deflection_limit is not None:
        deflection_limit = real_number("deflection_limit", deflection_limit, minimum=0.0,
                                       strict=True)
    assembly = system.assembly()
    # every coordinate: a receiver deflects under the mount forces too
    full = system.coupled_rows(load)
    for name, placed in system.bodies.items():   # gravity on the placed bodies too
        k = 6 * system.body_names.index(name)
        if gravity is not None:
            full[k:k + 3] += placed.body.mass * np.array(gravity, dtype=float)
    coordinates = np.linalg.solve(assembly.static_stiffness()[0], full)
    q = coordinates[:6]
    slots = system.element_slots()
    names = tuple(slot.label for slot in slots)
    deflections = -assembly.kinematics[0] @ coordinates  # compression c = -G q
    forces = np.array([s.static_stiffness()[0] for s in assembly.slots]) * deflections
    local = {m.name: np.zeros(3) for m in system.mounts}
    for slot, force in zip(slots, forces):
        local[slot.mount.name][AXES.index(slot.axis)] = force
    mount_forces = {m.name: m.rotation @ local[m.name] for m in system.mounts}
    tension = [slot.mount.name for slot, force in zip(slots, forces)
               if slot.axis == "z" and force < 0.0 and not slot.mount.is_rod]
    rods = {slot.mount.name: float(force) for slot, force in zip(slots, forces)
            if slot.mount.is_rod}
    over = [] if deflection_limit is None else [
        label for label, c in zip(names, deflections) if abs(c) > deflection_limit]
    share = {}
    if weight is not None and np.any(weight):
        up = -weight / np.linalg.norm(weight)
        # the mounts on the base carry every body's weight; those between bodies pass it on
        carried = {m.name: float(mount_forces[m.name] @ up) for m in system.mounts
                   if m.between[1] == "base"}
        total = sum(carried.values())
        if total == 0.0:
            raise ModelError("gravity: the mounts carry no load along gravity")
        share = {m: v / total for m, v in carried.items()}
    bodies = {name: coordinates[6 * k:6 * k + 6]
              for k, name in enumerate(system.body_names[1:], 1)}
    return StaticResult(system.name, q, load, names, deflections, forces, mount_forces, share,
                        tuple(tension), tuple(over), bodies, rods, torque, gear_ratio, system)
