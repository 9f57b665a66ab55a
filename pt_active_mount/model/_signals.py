"""The signal catalogue of a system: the names of its inputs and outputs.

Inputs: the torque ``T``, the loads ``Fx``..``Mz``, receiver loads ``Fb_<point>_<axis>``,
actuator displacements ``xa_<mount>``, base motion ``xb_<mount>_<axis>``; outputs: the body
coordinates, element forces ``F_<mount>_<axis>``, points, the other bodies, the receiver.
`MountingSystem` has them as properties (this is its base class).
"""

from __future__ import annotations

from .assembly import _EXTERNAL_INPUTS
from .body import DOF_NAMES
from .receivers import receiver_signal


class _SignalNames:
    """The input and output names of a `MountingSystem` (a base class of it)."""

    @property
    def input_names(self) -> tuple:
        """``('T', 'Fx', 'Fy', 'Fz', 'Mx', 'My', 'Mz', 'xa_<mount>', ...)``."""
        return self.cached("input_names", lambda s: _EXTERNAL_INPUTS + s.receiver_load_names
                           + tuple(f"xa_{name}" for name in s.active_mounts))

    @property
    def receiver_load_names(self) -> tuple:
        """``Fb_<point>_<axis>``: a force (N, global) at each named point of the receiver."""
        return tuple(receiver_signal("Fb", self.receiver_points))

    @property
    def base_input_names(self) -> tuple:
        """``xb_<mount>_x``, ``xb_<mount>_y``, ``xb_<mount>_z`` of every mount (m, global axes).

        The displacement of each mount's base attachment: zero on the rigid
        ground (the default), an input of `frf`,
        `harmonic_response` (``base=``), `simulate` and
        ``state_space(system, base_motion=True)``.  They are not among
        `input_names`, so the default responses are those of the fixed ground.

        Examples
        --------
        >>> import pt_active_mount as pam
        >>> pam.example("park-singh-active").base_input_names[:3]
        ('xb_m1_x', 'xb_m1_y', 'xb_m1_z')
        """
        return self.assembly().base_inputs

    @property
    def force_output_names(self) -> tuple:
        """``F_<mount>_<axis>`` for every element, in mount then axis order."""
        return self.cached("force_output_names", lambda s: tuple(
            f"F_{slot.label}" for slot in s.element_slots()))

    @property
    def point_output_names(self) -> tuple:
        """``x_<point>``, ``y_<point>``, ``z_<point>`` for every named point (global frame, m)."""
        return tuple(f"{axis}_{name}" for name, _ in self._points for axis in "xyz")

    @property
    def receiver_output_names(self) -> tuple:
        """``b_<name>_<axis>``: the receiver's displacement at each attachment and point (m)."""
        return tuple(receiver_signal("b", self.attached_mounts + self.receiver_points))

    @property
    def displacement_output_names(self) -> tuple:
        """The outputs after the forces: `point_output_names`, `body_output_names`,
        `receiver_output_names` (the rows of ``Assembly.point_matrix``)."""
        return self.point_output_names + self.body_output_names + self.receiver_output_names

    @property
    def output_names(self) -> tuple:
        """``x y z rx ry rz``, then `force_output_names`, then `displacement_output_names`."""
        return self.cached("output_names", lambda s: DOF_NAMES + s.force_output_names
                           + s.displacement_output_names)
