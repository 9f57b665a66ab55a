"""Tri-axial mounts: a named location, an orientation and one element per principal axis."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..elements.analytic import Rubber, as_element
from ..elements.base import Element
from ..errors import ModelError, ModelTypeError
from ..results import Table
from ..units import with_units
from ..validation import identifier, real_number, real_vector
from .body import AXES, BASE, MAIN_BODY
from .kinematics import principal_kinematics, rotation_matrix

__all__ = ["Mount", "rubber_mount", "MAX_ANGLE_DEG"]

#: The largest orientation angle taken, degrees (two turns; a larger one is a typo or
#: radians given as degrees many times over).
MAX_ANGLE_DEG = 720.0


#: The columns of a mount in a table (`_mount_row`).
_MOUNT_HEADER = ("mount", "kind", "location [mm]", "angles [deg]", "local x", "local y",
                "local z")


def _element_text(element) -> str:
    """An element in a table cell: a rubber's rates, else its kind and K(0)."""
    if element is None:
        return "-"
    if isinstance(element, Rubber):
        return f"rubber {element.k / 1e3:.4g} N/mm, {element.c:.4g} N s/m"
    label = element.kind
    if getattr(element, "has_transfer_function", False):
        label += f", K(0) = {element.static_stiffness / 1e3:.4g} N/mm"
    return label


def _mount_row(mount) -> tuple:
    """A mount as a row of `_MOUNT_HEADER`: name, kind, location (mm), angles, elements."""
    return ((mount.name, "torque rod" if mount.is_rod else "mount",
             ", ".join(f"{1e3 * v:.1f}" for v in mount.location),
             ", ".join(f"{v:g}" for v in mount.angles_deg))
            + tuple(_element_text(e) for e in mount.elements))


@dataclass(frozen=True)
class Mount:
    """A tri-axial mount between the powertrain and the rigid base.

    Parameters
    ----------
    name : str
        Letters, digits and ``_``; it appears in signal names (``xa_<name>``,
        ``F_<name>_<axis>``).
    location : sequence of 3 floats
        Position of the elastic centre of the mount from the powertrain CG, in
        the global frame, m.
    x, y, z : Element, control.TransferFunction or None
        The element along each principal (local) axis; ``None`` for no
        stiffness along that axis.  At most one element may be active; its
        transfer functions act along that axis.
    angles_deg : sequence of 3 floats, optional
        Orientation of the principal frame: rotations about global X, then Y,
        then Z, in degrees (``Theta = Rz Ry Rx``).  Zero angles put the
        principal axes along the global axes.
    between : pair of str, optional
        What the mount joins: the body at ``location`` (``"powertrain"``, the
        default, or a `PlacedBody`'s name) and the far end: ``"base"`` (the
        default: the rigid ground, or the receiver if it names this mount) or
        another body.  Its element compresses when the first end moves
        against the principal axis relative to the second.
    base_location : sequence of 3 floats, optional
        The far end's attachment point from the powertrain CG (global frame,
        m); default ``location`` (a mount of zero length).  The spring acts
        at ``location``: both ends' motions are taken there (a rigid link to
        the far end), so the far point places the attachment in CAE exports
        but does not change the dynamics.

    Examples
    --------
    >>> from pt_active_mount import Mount, Rubber
    >>> shear = Rubber(112e3, 12.0)
    >>> mount = Mount("m1", (0.318, -0.198, -0.094), x=shear, y=shear, z=Rubber(280e3, 30.0))
    >>> mount.active_axis is None
    True
    """

    name: str
    location: tuple
    x: Element | None = None
    y: Element | None = None
    z: Element | None = None
    angles_deg: tuple = (0.0, 0.0, 0.0)
    between: tuple = (MAIN_BODY, BASE)
    base_location: tuple | None = None

    def __post_init__(self):
        identifier("mount name", self.name)
        if isinstance(self.between, (str, bytes)) or np.ndim(self.between) != 1 or \
                len(self.between) != 2:
            raise ModelTypeError(f"mount {self.name}: between = {self.between!r}: must be a pair "
                                 "(body, body or 'base')")
        near, far = (identifier(f"mount {self.name}: between", v) for v in self.between)
        if near == BASE or near == far:
            raise ModelError(f"mount {self.name}: between = {(near, far)!r}: the first end must "
                             f"be a body ('{MAIN_BODY}' or a placed body's name), different from "
                             f"the second (a body or '{BASE}')")
        object.__setattr__(self, "between", (near, far))
        # lengths and angles may be given with units: ("318 mm", ...), ("0.26 rad", ...)
        quantity = lambda key, unit: with_units(  # noqa: E731
            f"mount {self.name}: {key}", getattr(self, key), unit) \
            if not isinstance(getattr(self, key), str) else getattr(self, key)
        if self.base_location is not None:
            object.__setattr__(self, "base_location", real_vector(
                f"mount {self.name}: base_location", quantity("base_location", "m"), 3))
        object.__setattr__(self, "location", real_vector(f"mount {self.name}: location",
                                                         quantity("location", "m"), 3))
        angles = real_vector(f"mount {self.name}: angles_deg", quantity("angles_deg", "deg"), 3)
        if max(map(abs, angles)) > MAX_ANGLE_DEG:
            raise ModelError(f"mount {self.name}: angles_deg = {list(angles)!r}: each angle must "
                             f"be within +-{MAX_ANGLE_DEG:g} degrees")
        object.__setattr__(self, "angles_deg", angles)
        for axis in AXES:
            value = getattr(self, axis)
            if value is not None:
                object.__setattr__(self, axis, as_element(value, f"mount {self.name}: {axis}"))
        if all(getattr(self, axis) is None for axis in AXES):
            raise ModelError(f"mount {self.name}: x = y = z = None; a mount needs at least one "
                             "element")
        active = [axis for axis in AXES if getattr(self, axis) is not None
                  and getattr(self, axis).is_active]
        if len(active) > 1:
            raise ModelError(f"mount {self.name}: active elements on axes {active}; a mount has "
                             "at most one actuator (one input xa_<mount>)")

    @property
    def elements(self) -> tuple:
        """The elements along local (x, y, z); ``None`` where there is none."""
        return (self.x, self.y, self.z)

    def tables(self) -> tuple:
        """The mount as a one-row `Table` (location, angles, each element), as in reports."""
        return (Table(f"mount {self.name}", _MOUNT_HEADER, (_mount_row(self),)),)

    def _repr_html_(self) -> str:
        return self.tables()[0].html()

    @property
    def is_rod(self) -> bool:
        """A link (a torque rod): one element along one axis, no stiffness across it.

        Pulled as often as pushed: a rod in tension is normal, a rubber mount
        whose compressive element is pulled is not.
        """
        return sum(element is not None for element in self.elements) == 1

    @property
    def active_axis(self) -> str | None:
        """The axis carrying the active element, or ``None`` for a passive mount."""
        for axis, element in zip(AXES, self.elements):
            if element is not None and element.is_active:
                return axis
        return None

    @property
    def rotation(self) -> np.ndarray:
        """``Theta``: the principal axes (columns) in global coordinates."""
        return rotation_matrix(self.angles_deg)

    def kinematics(self) -> np.ndarray:
        """``G`` (3x6): principal-axis displacement of the mount point for body motion q.

        For the body the mount's first end sits on, relative to the powertrain
        CG (a placed body's own CG offset is applied by the system).
        """
        return principal_kinematics(self.location, self.angles_deg)

    @property
    def far_location(self) -> tuple:
        """The far end's attachment point: ``base_location``, or ``location``."""
        return self.location if self.base_location is None else self.base_location


def rubber_mount(name: str, location, k_a: float, c_a: float, L_k: float = 2.5,
                 L_c: float = 2.5, angles_deg=(0.0, 0.0, 0.0)) -> Mount:
    """The paper's tri-axial rubber mount (Fig. 6).

    Compressive stiffness ``k_a`` and damping ``c_a`` on local z, shear
    ``k_b = k_a / L_k`` and ``c_b = c_a / L_c`` on local x and y.

    Parameters
    ----------
    name : str
        The mount's name (letters, digits, ``_``).
    location : sequence of 3 floats
        Elastic centre from the CG, global frame, m.
    k_a, c_a : float or str
        Compressive stiffness (N/m, > 0) and damping (N s/m, >= 0) on local z; unit
        strings such as ``"280 N/mm"`` are read.
    L_k, L_c : float
        Compressive-to-shear ratios of stiffness and damping (> 0).
    angles_deg : sequence of 3 floats
        Orientation of the principal frame, degrees.

    Returns
    -------
    Mount
        The mount, with `Rubber` elements on its local x, y and z.

    See Also
    --------
    Mount : a mount with any elements
    Rubber : one rubber element

    Examples
    --------
    >>> from pt_active_mount import rubber_mount
    >>> rubber_mount("m3", (-0.318, -0.198, -0.094), k_a=280e3, c_a=30.0).x
    Rubber(k=112000.0, c=12.0)
    >>> rubber_mount("m3", ("-318 mm", "-198 mm", "-94 mm"), "280 N/mm", "30 N s/m").z
    Rubber(k=280000.0, c=30.0)
    """
    k_a = real_number("k_a", with_units("k_a", k_a, "N/m"), minimum=0.0, strict=True)
    c_a = real_number("c_a", with_units("c_a", c_a, "N*s/m"), minimum=0.0)
    L_k = real_number("L_k", L_k, minimum=0.0, strict=True)
    L_c = real_number("L_c", L_c, minimum=0.0, strict=True)
    shear = Rubber(k_a / L_k, c_a / L_c)
    return Mount(name, location, x=shear, y=shear, z=Rubber(k_a, c_a), angles_deg=angles_deg)
