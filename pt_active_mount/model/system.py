"""The model: a rigid powertrain on tri-axial mounts, its element slots, names and matrices.

`MountingSystem` describes the physical system and nothing else: the body, the
mounts, the crank axis and named points, the element slots (one per mount
axis that carries an element), the signal names, and the matrices that follow
directly from them (mass, K(s), K(0), the load and point matrices).  The
first-order and extended forms (`pt_active_mount.formulations`) and every
analysis are functions of a system; they compute from `MountingSystem.assembly`,
the same arrays the batched sweeps use.
"""

from __future__ import annotations

import dataclasses
import html
from typing import Any, Callable, NamedTuple

import numpy as np

from ..errors import ModelError, ModelTypeError
from ..results import Table
from ..validation import identifier, real_vector
from ._arrays import _SystemArrays
from ._signals import _SignalNames
from .assembly import _EXTERNAL_INPUTS, Assembly, SlotStack
from .body import BASE, DOF_NAMES, MAIN_BODY, PlacedBody, RigidBody
from .engine import Engine
from .kinematics import mount_kinematics
from .body import AXES
from .mounts import _MOUNT_HEADER, Mount, _mount_row
from .receivers import _Receiver

__all__ = ["MountingSystem", "ElementSlot", "require_system"]


class ElementSlot(NamedTuple):
    """One element of a system: a mount's principal axis that carries an element.

    Attributes
    ----------
    mount : Mount
    axis : str
        ``"x"``, ``"y"`` or ``"z"`` (the mount's local axes).
    element : Element or FrequencyDomainElement
    kinematics : ndarray, shape (6,)
        Displacement of the mount point along this axis per unit body motion
        ``q`` (row of Eq. 22); ``compression = -kinematics @ q``.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> slot = pam.example("park-singh-active").element_slots()[2]
    >>> slot.label, slot.element.is_active
    ('m1_z', True)
    """

    mount: Mount
    axis: str
    element: Any
    kinematics: np.ndarray

    @property
    def label(self) -> str:
        """``<mount>_<axis>``: the element's name in signals (``F_m1_z``) and parameters (``m1_z.k``)."""
        return f"{self.mount.name}_{self.axis}"


def _read_only(value, _depth: int = 0):
    """``value`` with every numpy array in it made read-only, and returned.

    Walks arrays, tuples, lists, dicts, dataclasses and objects with a
    ``__dict__`` (a `control.StateSpace`: ``A``, ``B``, ``C``, ``D``) a few levels
    deep; a `MountingSystem` inside is left as it is (it keeps its own cache).

    Parameters
    ----------
    value : object
        A result to be shared.

    Returns
    -------
    object
        ``value`` itself.
    """
    if isinstance(value, np.ndarray):
        value.flags.writeable = False
    elif _depth > 4 or isinstance(value, (MountingSystem, str, bytes, int, float, complex)):
        pass
    elif isinstance(value, (tuple, list)):
        # a tuple with attributes (a ModeSet: its modes and its eigensolution) gives both
        for item in [*value, *getattr(value, "__dict__", {}).values()]:
            _read_only(item, _depth + 1)
    elif isinstance(value, dict):
        for item in value.values():
            _read_only(item, _depth + 1)
    elif dataclasses.is_dataclass(value) and not isinstance(value, type):
        for field in dataclasses.fields(value):
            _read_only(getattr(value, field.name), _depth + 1)
    elif hasattr(value, "__dict__") and not isinstance(value, type):
        for item in vars(value).values():
            _read_only(item, _depth + 1)
    return value


class MountingSystem(_SignalNames, _SystemArrays):
    """A 6-DOF rigid powertrain on tri-axial passive and active mounts.

    Parameters
    ----------
    body : RigidBody
        Mass and inertia at the CG.
    mounts : sequence of Mount
        The mounts, with unique names.
    crank_axis : sequence of 3 floats, optional
        Unit vector of the crankshaft in the global frame (default +X); the
        input ``T`` is the engine torque about it.
    points : dict, optional
        Named body points, ``{name: (x, y, z)}`` from the CG in m, whose
        displacements (Eq. 16) become outputs ``x_<name>``, ``y_<name>``,
        ``z_<name>`` (global frame).
    name : str, optional
        A label used in reports.
    description : str, optional
        Free text.
    receiver : ModalReceiver, LTIReceiver or ReceptanceReceiver, optional
        What the mounts it names sit on (a flexible body or subframe); the
        other mounts stay on the rigid ground, the default (``docs/ports.md``).
    bodies : dict, optional
        Further rigid bodies ``{name: PlacedBody}`` (a subframe, a
        transmission), joined to the powertrain, to each other and to the base
        by mounts with ``between=(...)``; their coordinates ``<name>_x`` ..
        ``<name>_rz`` follow the powertrain's and are outputs too.
    engine : Engine, optional
        The engine the powertrain carries (cylinders, speed range, torques):
        the report takes its band, harmonic torque and static torque from it.

    Notes
    -----
    The model is immutable.  Its formulations and analyses are functions of it
    (`state_space`, `first_order_form`, `complex_modes`, `frf`, ...);
    the expensive ones are computed once per system (`cached`).

    Signals of `state_space` (see ``docs/conventions.md``):

    - inputs ``T`` (N m), ``Fx Fy Fz`` (N), ``Mx My Mz`` (N m), then
      ``xa_<mount>`` (m) for each active mount, in mount order;
    - outputs ``x y z`` (m), ``rx ry rz`` (rad), then ``F_<mount>_<axis>`` (N)
      for every element: the force the mount transmits to the base along that
      principal axis, ``F_T = K_TP(s) c + K_TA(s) x_A``, positive in
      compression; then ``x_<point> y_<point> z_<point>`` (m) for each point;
      with a receiver then ``b_<name>_<axis>`` (m), its displacement at each
      attachment and named point (global frame).

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> system = pam.example("park-singh-passive")
    >>> pam.state_space(system).nstates
    12
    >>> system.input_names[:2], system.output_names[6]
    (('T', 'Fx'), 'F_m1_x')
    """

    def __init__(self, body: RigidBody, mounts, *, crank_axis=(1.0, 0.0, 0.0),
                 points=None, name: str = "system", description: str = "",
                 receiver=None, bodies=None, engine=None):
        if not isinstance(body, RigidBody):
            raise ModelTypeError(f"body = {body!r}: must be a RigidBody")
        if isinstance(mounts, Mount) or not hasattr(mounts, "__iter__"):
            raise ModelTypeError(f"mounts = {mounts!r}: must be a sequence of Mount")
        mounts = tuple(mounts)
        for i, mount in enumerate(mounts):
            if not isinstance(mount, Mount):
                raise ModelTypeError(f"mounts[{i}] = {mount!r}: must be a Mount")
        if not mounts:
            raise ModelError("mounts = (): a system needs at least one mount")
        names = [m.name for m in mounts]
        duplicated = sorted({n for n in names if names.count(n) > 1})
        if duplicated:
            raise ModelError(f"mount names {duplicated}: must be unique")
        axis = real_vector("crank_axis", crank_axis, 3)
        if abs(np.linalg.norm(axis) - 1.0) > 1e-9:
            raise ModelError(f"crank_axis = {axis!r}: must be a unit vector "
                             f"(its norm is {np.linalg.norm(axis):.12g})")
        if not isinstance(name, str) or not name:
            raise ModelTypeError(f"name = {name!r}: must be a non-empty string")
        if not isinstance(description, str):
            raise ModelTypeError(f"description = {description!r}: must be a string")
        for label, text in (("name", name), ("description", description)):
            try:
                text.encode("utf-8")
            except UnicodeEncodeError:
                raise ModelError(f"{label} = {text!r}: holds a lone surrogate, which no file "
                                 "can store (UTF-8); give whole characters") from None
        object.__setattr__(self, "_body", body)
        object.__setattr__(self, "_mounts", mounts)
        object.__setattr__(self, "_crank_axis", tuple(float(v) for v in axis))
        object.__setattr__(self, "_points", self._check_points(points))
        object.__setattr__(self, "_name", name)
        object.__setattr__(self, "_description", description)
        if engine is not None and not isinstance(engine, Engine):
            raise ModelTypeError(f"engine = {engine!r:.80}: must be an Engine (or None)")
        object.__setattr__(self, "_engine", engine)
        object.__setattr__(self, "_bodies", self._check_bodies(bodies, mounts))
        object.__setattr__(self, "_receiver", self._check_receiver(receiver, mounts))
        object.__setattr__(self, "_cache", {})
        self._check_signal_names()
        self._check_restrained()

    def _check_signal_names(self):
        """Every input, output and base input once: names of bodies, points, mounts and a
        receiver's points must not build the same signal (a body ``F_m1`` and mount ``m1``)."""
        for kind, names in (("output", self.output_names), ("input", self.input_names),
                            ("base input", self.base_input_names)):
            twice = sorted({n for n in names if names.count(n) > 1})
            if twice:
                raise ModelError(f"system {self._name!r}: the {kind} names {twice[:6]} come out "
                                 "twice (from the names of bodies, points, mounts or receiver "
                                 "points); rename one so that every signal is one")

    @staticmethod
    def _check_bodies(bodies, mounts) -> tuple:
        if bodies is None:
            bodies = {}
        if not isinstance(bodies, dict):
            raise ModelTypeError(f"bodies = {bodies!r:.80}: must be a dict name -> PlacedBody")
        checked = []
        for body_name, placed in bodies.items():
            identifier("body name", body_name)
            if body_name in (MAIN_BODY, BASE, "receiver"):
                raise ModelError(f"bodies[{body_name!r}]: the name is reserved; call it otherwise")
            if body_name in [m.name for m in mounts]:
                raise ModelError(f"bodies[{body_name!r}]: a mount has that name")
            if not isinstance(placed, PlacedBody):
                raise ModelTypeError(f"bodies[{body_name!r}] = {placed!r:.80}: must be a "
                                     "PlacedBody(RigidBody, cg)")
            checked.append((body_name, placed))
        known = {MAIN_BODY, BASE} | {n for n, _ in checked}
        for mount in mounts:
            unknown = [end for end in mount.between if end not in known]
            if unknown:
                raise ModelError(f"mount {mount.name}: between = {mount.between!r}: no body "
                                 f"{unknown[0]!r}; the bodies are {sorted(known - {BASE})} "
                                 f"(and '{BASE}')")
        joined = {end for m in mounts for end in m.between}
        loose = [n for n, _ in checked if n not in joined]
        if loose:
            raise ModelError(f"bodies {loose}: no mount holds them (give a mount "
                             "between=(..., name))")
        return tuple(checked)

    @staticmethod
    def _check_receiver(receiver, mounts):
        if receiver is None:
            return None
        if not isinstance(receiver, _Receiver):
            raise ModelTypeError(f"receiver = {receiver!r:.80}: must be a ModalReceiver, "
                                 "LTIReceiver or ReceptanceReceiver (or None for the rigid "
                                 "ground)")
        attached, _ = receiver.split([m.name for m in mounts])
        between = [m.name for m in mounts if m.name in attached and m.between[1] != BASE]
        if between:
            raise ModelError(f"receiver {receiver.name!r}: mounts {between} join two bodies; "
                             f"only a mount whose far end is '{BASE}' can sit on the receiver")
        return receiver

    @staticmethod
    def _check_points(points) -> tuple:
        if points is None:
            return ()
        if not isinstance(points, dict):
            raise ModelTypeError(f"points = {points!r}: must be a dict of name -> location (m)")
        checked = []
        for point_name, location in points.items():
            identifier("point name", point_name)
            checked.append((point_name, real_vector(f"points[{point_name!r}]", location, 3)))
        return tuple(checked)

    def _check_restrained(self):
        # static K(0) for transfer-function elements, a representative storage
        # stiffness for measured tables (only the rank matters here)
        weights = np.array([[s.element.static_stiffness if s.element.has_transfer_function
                             else s.element.reference_stiffness for s in self.element_slots()]])
        rigid = 6 * len(self.body_names)                                # the bodies, base held
        stiffness = self.assembly().weighted_sum(weights)[0][:rigid, :rigid]
        values, vectors = np.linalg.eigh(stiffness)
        if values[0] <= 1e-12 * max(values[-1], 0.0) or values[-1] <= 0.0:
            rates = weights[0]
            labels = [s.label for s in self.element_slots()]
            positive = rates > 0
            if positive.any() and rates.max() > 1e10 * rates[positive].min():
                stiff, soft = int(np.argmax(rates)), int(np.argmin(np.where(positive, rates,
                                                                              np.inf)))
                raise ModelError(f"element {labels[stiff]}: K(0) = {rates[stiff]:.3g} N/m is "
                                 f"{rates[stiff] / rates[soft]:.2g} times that of {labels[soft]} "
                                 f"({rates[soft]:.3g} N/m): numerically rigid, double precision "
                                 "cannot resolve the other directions; use a finite rate (or "
                                 "model the joint as rigid)")
            motion = vectors[:, 0]
            dofs = [self.coordinate_names[i] for i in np.argsort(-np.abs(motion))
                    if abs(motion[i]) > 0.1]
            raise ModelError(f"mounts of system {self._name!r}: the static stiffness matrix is "
                             f"singular (smallest eigenvalue {values[0]:.3g}); the mounts do not "
                             f"restrain the bodies in the direction mostly along {dofs}")

    # -- description -----------------------------------------------------------------
    body = property(lambda self: self._body, doc="The `RigidBody`.")
    mounts = property(lambda self: self._mounts, doc="The mounts, a tuple of `Mount`.")
    crank_axis = property(lambda self: self._crank_axis, doc="Unit vector of the crank axis.")
    name = property(lambda self: self._name, doc="The system's label.")
    description = property(lambda self: self._description, doc="Free-text description.")
    receiver = property(lambda self: self._receiver,
                        doc="The `ModalReceiver` the mounts sit on, or ``None`` (rigid ground).")
    engine = property(lambda self: self._engine,
                      doc="The `Engine` the powertrain carries, or ``None`` (not named).")

    @property
    def modal_receiver(self):
        """The receiver if its coordinates join the model (a `ModalReceiver`), else ``None``."""
        return self._receiver if self._receiver is not None and self._receiver.in_coordinates \
            else None

    @property
    def bodies(self) -> dict:
        """The further rigid bodies, ``{name: PlacedBody}`` (empty for one body)."""
        return dict(self._bodies)

    @property
    def body_names(self) -> tuple:
        """``"powertrain"``, then the placed bodies, in coordinate order."""
        return (MAIN_BODY,) + tuple(n for n, _ in self._bodies)

    @property
    def body_output_names(self) -> tuple:
        """``<body>_x`` .. ``<body>_rz`` of every placed body: their coordinates as outputs."""
        return tuple(f"{n}_{d}" for n, _ in self._bodies for d in DOF_NAMES)

    @property
    def coordinate_names(self) -> tuple:
        """The model's coordinates: ``x y z rx ry rz``, the placed bodies' (`body_output_names`),
        then a `ModalReceiver`'s modal coordinates."""
        return DOF_NAMES + self.body_output_names + (
            self.modal_receiver.coordinates if self.modal_receiver else ())

    def held(self) -> "MountingSystem":
        """The same system with every base held: without its receiver (computed once).

        Examples
        --------
        >>> import numpy as np
        >>> import pt_active_mount as pam
        >>> system = pam.example("park-singh-passive")
        >>> body = pam.ModalReceiver([30.0], [0.02], {"m1": np.full((3, 1), 0.01)})
        >>> system.replace(receiver=body).held() == system
        True
        """
        return self.cached("held", lambda s: s.replace(receiver=None))

    @property
    def attached_mounts(self) -> tuple:
        """The mounts on the receiver (none without one)."""
        return self._receiver.split([m.name for m in self._mounts])[0] if self._receiver else ()

    @property
    def receiver_points(self) -> tuple:
        """The receiver's named response (and force) points."""
        return self._receiver.split([m.name for m in self._mounts])[1] if self._receiver else ()

    def require_coordinates(self, what: str) -> None:
        """Refuse an analysis that needs the receiver's coordinates in the model.

        An `LTIReceiver` couples in the state space and by its receptance, a
        `ReceptanceReceiver` by its receptance only: the first-order and
        extended forms, the modes and the statics need a `ModalReceiver`.

        Parameters
        ----------
        what : str
            The operation, for the message.
        """
        if self._receiver is not None and not self._receiver.in_coordinates:
            kind = type(self._receiver).__name__
            allowed = ("frf(..., method='direct'), harmonic_response and "
                       "state_space() (whose poles are the coupled eigenvalues)"
                       if self._receiver.kind == "lti" else
                       "frf(..., method='direct') and harmonic_response(..., "
                       "method='direct') (frequency-based substructuring)")
            raise ModelError(f"{what}: system {self._name!r} sits on {kind} "
                             f"{self._receiver.name!r}, whose coordinates are not in the model; "
                             f"use {allowed}, or a ModalReceiver")

    @property
    def points(self) -> dict:
        """Named body points (name -> location from the CG, m) whose displacement is an output."""
        return dict(self._points)

    def __eq__(self, other):
        if not isinstance(other, MountingSystem):
            return NotImplemented
        return (self._name, self._description, self._body, self._mounts, self._crank_axis,
                self._points, self._receiver, self._bodies, self._engine) == (
                    other._name, other._description, other._body, other._mounts,
                    other._crank_axis, other._points, other._receiver, other._bodies,
                    other._engine)

    def __getstate__(self):
        # pickle only the model (for process pools); caches are rebuilt on demand
        return {k: v for k, v in self.__dict__.items() if k in
                ("_body", "_mounts", "_crank_axis", "_points", "_name", "_description",
                 "_receiver", "_bodies", "_engine")}

    def __setstate__(self, state):
        self.__dict__.update(state)
        object.__setattr__(self, "_cache", {})

    # immutable: a system is shared by its results, its cache and every variant made of it
    def __setattr__(self, name, value):
        raise AttributeError(f"MountingSystem is immutable: cannot set {name!r}; make a "
                             "changed copy with replace(), with_element() or with_parameters()")

    def __delattr__(self, name):
        raise AttributeError(f"MountingSystem is immutable: cannot delete {name!r}")

    def __hash__(self):
        return hash((self._name, self._body, self._mounts, self._crank_axis))

    def __repr__(self):
        return (f"MountingSystem(name={self._name!r}, mounts={[m.name for m in self._mounts]}, "
                f"active={list(self.active_mounts)})")

    def tables(self) -> tuple:
        """The system as `Table` objects: the powertrain, any placed bodies, the mounts."""
        body = self._body.tables()[0]
        rows = body.rows + (("crank axis (global X, Y, Z)",
                             ", ".join(f"{v:g}" for v in self._crank_axis)),)
        if self._engine is not None:
            rows += (("engine", self._engine.describe()),)
        tables = [Table(f"{self._name}: the powertrain", body.header, rows)]
        if self._bodies:
            tables.append(Table("placed bodies", ("body", "mass [kg]", "inertia diag [kg m^2]",
                                                  "CG from the powertrain CG [mm]"),
                                tuple((name, f"{p.body.mass:g}", ", ".join(
                                    f"{v:g}" for v in np.diag(p.body.inertia_tensor)),
                                       ", ".join(f"{1e3 * v + 0.0:.4g}" for v in p.cg))
                                      for name, p in self._bodies)))
        between = bool(self._bodies)
        header = _MOUNT_HEADER[:4] + (("between",) if between else ()) + _MOUNT_HEADER[4:]
        tables.append(Table("mounts (elements along each mount's local axes)", header, tuple(
            _mount_row(m)[:4] + ((" - ".join(m.between),) if between else ()) + _mount_row(m)[4:]
            for m in self._mounts)))
        return tuple(tables)

    def _repr_html_(self) -> str:
        return (f"<p>{html.escape(self._description)}</p>" if self._description else "") + \
            "".join(table.html() for table in self.tables())

    def replace(self, **changes) -> "MountingSystem":
        """A copy with some of ``body``, ``mounts``, ``crank_axis``, ``points``, ``name``,
        ``description``, ``receiver``, ``bodies``, ``engine`` changed."""
        arguments = dict(body=self._body, mounts=self._mounts, crank_axis=self._crank_axis,
                         points=self.points or None, name=self._name,
                         description=self._description, receiver=self._receiver,
                         bodies=self.bodies or None, engine=self._engine)
        unknown = set(changes) - set(arguments)
        if unknown:
            raise ModelTypeError(f"replace({sorted(unknown)}): unknown arguments; allowed are "
                                 f"{sorted(arguments)}")
        arguments.update(changes)
        body, mounts = arguments.pop("body"), arguments.pop("mounts")
        return MountingSystem(body, mounts, **arguments)

    def with_element(self, mount: str, axis: str, element,
                     replace_actuator: bool = False) -> "MountingSystem":
        """A copy with one element of one mount replaced (a fit, a measured table...).

        Parameters
        ----------
        mount : str
            The mount's name.
        axis : {"x", "y", "z"}
            The mount's local axis.
        element : Element or control.TransferFunction
            The new element, K(s) = force / compression along that axis.
        replace_actuator : bool
            An active element is replaced only when asked: a passive element in its place
            removes the actuator input ``xa_<mount>``.

        Returns
        -------
        MountingSystem
            The system with that element; this one is unchanged.

        See Also
        --------
        with_parameters : change numbers (rates, locations, angles) by name.
        replace : change the body, mounts or other parts whole.

        Examples
        --------
        >>> import pt_active_mount as pam
        >>> system = pam.example("park-singh-passive")
        >>> stiffer = system.with_element("m2", "z", pam.Rubber("400 N/mm", "0.2 N*s/mm"))
        >>> round(stiffer.mounts[1].z.k / system.mounts[1].z.k, 3)
        1.429
        """
        mounts = {m.name: m for m in self._mounts}
        if mount not in mounts:
            raise ModelError(f"mount = {mount!r}: {self._name!r} has mounts {list(mounts)}")
        if axis not in AXES:
            raise ModelError(f"axis = {axis!r}: must be one of {list(AXES)}")
        present = getattr(mounts[mount], axis)
        active = getattr(element, "is_active", False)
        if present is not None and present.is_active and not active and not replace_actuator:
            raise ModelError(f"mount {mount!r} axis {axis!r}: that element is active "
                             f"({type(present).__name__}); a passive element in its place "
                             f"removes the actuator input xa_{mount}; pass "
                             "replace_actuator=True to replace it anyway")
        mounts[mount] = dataclasses.replace(mounts[mount], **{axis: element})
        return self.replace(mounts=[mounts[m.name] for m in self._mounts])

    @property
    def roll_dof(self) -> str:
        """The body rotation closest to the crank axis: the roll (``"rx"`` for a crank along X).

        A transverse engine (``crank_axis = (0, 1, 0)``) rolls in ``"ry"``; it is the
        default target of the actuator design, the phase maps and the order maps.
        """
        return DOF_NAMES[3 + int(np.argmax(np.abs(self._crank_axis)))]

    @property
    def active_mounts(self) -> tuple:
        """Names of the mounts with an actuator, in mount order."""
        return tuple(m.name for m in self._mounts if m.active_axis is not None)

    def element_slots(self) -> tuple:
        """Every element with its mount, axis and kinematics, in mount then axis order.

        Returns
        -------
        tuple of ElementSlot

        Examples
        --------
        >>> import pt_active_mount as pam
        >>> [slot.label for slot in pam.example("park-singh-active").element_slots()][:4]
        ['m1_x', 'm1_y', 'm1_z', 'm2_x']
        """
        slots = self._cache.get("element_slots")
        if slots is None:
            slots = []
            for mount in self._mounts:
                G = np.array(mount.kinematics())
                G.setflags(write=False)        # its rows are views: shared read-only with it
                for j, (axis, element) in enumerate(zip(AXES, mount.elements)):
                    if element is not None:
                        slots.append(ElementSlot(mount, axis, element, G[j]))
            slots = self._cache["element_slots"] = tuple(slots)
        return slots

    def slot(self, label: str) -> ElementSlot:
        """The element slot named ``<mount>_<axis>``.

        Parameters
        ----------
        label : str

        Examples
        --------
        >>> import pt_active_mount as pam
        >>> pam.example("park-singh-active").slot("m1_z").element.kind
        'active-hydraulic-coefficients'
        """
        for slot in self.element_slots():
            if slot.label == label:
                return slot
        raise ModelError(f"element {label!r}: unknown; {self._name!r} has elements "
                         f"{[s.label for s in self.element_slots()]}")

    def cached(self, key: str, compute: Callable[["MountingSystem"], Any]) -> Any:
        """``compute(self)``, computed once per system and kept (the system is immutable).

        The formulations and analyses keep their expensive results here (the
        state space, the assembly, the modes).  Every array of a kept result is
        made read-only, so a caller's ``ss.B[:] *= 2`` raises instead
        of changing every later result of the system.

        Parameters
        ----------
        key : str
            Name of the result.
        compute : callable
            Called with the system the first time ``key`` is asked for.

        Examples
        --------
        >>> import pt_active_mount as pam
        >>> system = pam.example("park-singh-passive")
        >>> system.cached("count", lambda s: len(s.mounts))
        4
        """
        if key not in self._cache:
            self._cache[key] = _read_only(compute(self))
        return self._cache[key]

    def assembly(self) -> Assembly:
        """The system as arrays (N = 1): what the formulations and analyses compute from.

        Examples
        --------
        >>> import pt_active_mount as pam
        >>> pam.example("park-singh-active").assembly().actuators
        ('m1',)
        """
        def build(system):
            rows = {m.name: system.slot_kinematics(m) for m in system.mounts}
            slots = tuple(SlotStack.from_elements(
                s.label, s.mount.name, s.axis, rows[s.mount.name][0][:, AXES.index(s.axis)],
                rows[s.mount.name][1][:, AXES.index(s.axis)], [s.element])
                for s in system.element_slots())
            return system.assembly_for(system.mass_matrix()[None], slots)
        return self.cached("assembly", build)

    def assembly_for(self, mass, slots, frequencies_hz=None, damping_ratios=None) -> Assembly:
        """The `Assembly` of N variants of this system: body masses and slots given.

        The one place where the loads, outputs, receiver and signal names of a
        system become arrays; `assembly` (N = 1) and the sweeps call it.

        Parameters
        ----------
        mass : ndarray, shape (N, 6, 6)
            Body mass matrices.
        slots : tuple of SlotStack
            With kinematics over every coordinate (`slot_kinematics`).
        frequencies_hz, damping_ratios : ndarray, shape (N, modes), optional
            Per-variant modal frequencies and damping of the `ModalReceiver`
            (default its own); its shapes are the same for all N.
        """
        loads = self.coupled_rows(self.input_matrix().T).T
        modal = self.modal_receiver
        if modal is not None and modal.points:
            # a force F at a receiver point does the work eta^T Phi_p^T F
            shapes = np.vstack(list(modal.points.values()))                    # (3 P, r)
            loads = np.hstack([loads, np.vstack([np.zeros((self._receiver_offset, len(shapes))),
                                                 shapes.T])])
        stiffness, damping = self.receiver_matrices(frequencies_hz, damping_ratios)
        if stiffness is not None:
            stiffness = np.broadcast_to(stiffness, (len(mass),) + stiffness.shape[1:])
            damping = np.broadcast_to(damping, stiffness.shape)
        return Assembly(self.coupled_mass(mass), tuple(slots), loads,
                        self.output_rows(self.point_matrix()), self.active_mounts,
                        stiffness, damping, self.coordinate_names, self.grounded_mounts,
                        _EXTERNAL_INPUTS + (self.receiver_load_names if modal else ()),
                        self._receiver_offset)

    # -- coupling to the receiver (the one place that extends body arrays to all coordinates)
    @property
    def grounded_mounts(self) -> tuple:
        """The mounts on the rigid ground: far end ``"base"`` and not on the receiver."""
        attached = self.attached_mounts
        return tuple(m.name for m in self._mounts if m.between[1] == BASE
                     and m.name not in attached)

    def _offset(self, body: str) -> int:
        return 6 * self.body_names.index(body)

    def slot_kinematics(self, mount, location=None, angles_deg=None) -> tuple:
        """A mount's kinematics over every coordinate, and its axes: (N, 3, d) and (N, 3, 3).

        Row ``j`` is local axis ``j``: ``G = Theta^T [I, L]`` (Eq. 22) at the
        near end on its body, minus the same at the far end on its body (a
        second body) or ``e_j^T Phi_m`` on a `ModalReceiver`, so that the
        compression is ``c_j = -G_j q``; the axes ``e_j`` (rows of
        ``Theta^T``) drive base motion.  ``location`` and ``angles_deg``
        (N, 3) replace the mount's own for N variants (a sweep).  Both bodies'
        motions are taken at ``location`` (the spring point; ``base_location``
        only places the far attachment), so a rigid motion of both bodies
        strains no element.

        Parameters
        ----------
        mount : Mount
        location, angles_deg : array_like, shape (N, 3), optional
        """
        near, far = mount.between
        location = np.atleast_2d(mount.location if location is None else location)
        angles = np.atleast_2d(mount.angles_deg if angles_deg is None else angles_deg)
        n = max(len(location), len(angles))
        location, angles = np.broadcast_to(location, (n, 3)), np.broadcast_to(angles, (n, 3))
        cg = {name: np.array(placed.cg) for name, placed in self._bodies}
        cg[MAIN_BODY] = np.zeros(3)
        rows = np.zeros((n, 3, len(self.coordinate_names)))
        G = mount_kinematics(location - cg[near], angles)                  # (n, 3, 6)
        rows[:, :, self._offset(near):self._offset(near) + 6] = G
        axes = G[:, :, :3]
        if far != BASE:
            k = self._offset(far)
            # the far body's motion taken at the same point as the near body's (the spring
            # point, at the near end): a rigid motion of both bodies strains nothing
            rows[:, :, k:k + 6] -= mount_kinematics(location - cg[far], angles)
        elif self.modal_receiver is not None and mount.name in self.modal_receiver.shapes:
            rows[:, :, self._receiver_offset:] -= axes @ self.modal_receiver.shapes[mount.name]
        return rows, axes

    @property
    def _receiver_offset(self) -> int:
        return 6 * len(self.body_names)

    def coupled_mass(self, mass) -> np.ndarray:
        """The powertrain mass (N, 6, 6) with the placed bodies' and unit modal masses: (N, d, d).

        Parameters
        ----------
        mass : ndarray, shape (N, 6, 6)
        """
        mass = np.atleast_3d(np.asarray(mass, dtype=float))
        d = len(self.coordinate_names)
        if d == 6:
            return mass
        full = np.zeros(mass.shape[:-2] + (d, d))
        full[..., :6, :6] = mass
        for name, placed in self._bodies:
            k = self._offset(name)
            full[..., k:k + 6, k:k + 6] = placed.body.mass_matrix()
        r0 = self._receiver_offset
        full[..., range(r0, d), range(r0, d)] = 1.0
        return full

    def coupled_rows(self, rows) -> np.ndarray:
        """Rows over the powertrain coordinates (..., 6) padded with zeros to all of them (..., d).

        Parameters
        ----------
        rows : ndarray, shape (..., 6)
        """
        rows = np.asarray(rows, dtype=float)
        d = len(self.coordinate_names)
        if d == 6:
            return rows
        return np.concatenate([rows, np.zeros(rows.shape[:-1] + (d - 6,))], -1)

    def output_rows(self, point_rows) -> np.ndarray:
        """Rows of `displacement_output_names` per unit coordinate, (P, d).

        Parameters
        ----------
        point_rows : ndarray, shape (P_body, 6)
            The powertrain's named points.
        """
        rows = [self.coupled_rows(point_rows)]
        d = len(self.coordinate_names)
        if self._bodies:
            rows.append(np.eye(d)[6:self._receiver_offset])
        if self.modal_receiver is not None:
            receiver = self.modal_receiver.output_matrix()
            rows.append(np.hstack([np.zeros((len(receiver), self._receiver_offset)), receiver]))
        return np.vstack(rows)

    def receiver_matrices(self, frequencies_hz=None, damping_ratios=None) -> tuple:
        """The receiver's modal stiffness and damping over all coordinates, (N, d, d) each.

        ``(None, None)`` without a `ModalReceiver`.

        Parameters
        ----------
        frequencies_hz, damping_ratios : ndarray, shape (N, modes), optional
            Per-variant values (a sweep); default the receiver's own (N = 1).
        """
        modal = self.modal_receiver
        if modal is None:
            return None, None
        f = np.atleast_2d(modal.frequencies_hz if frequencies_hz is None else frequencies_hz)
        zeta = np.atleast_2d(modal.damping_ratios if damping_ratios is None else damping_ratios)
        n, d, r0 = max(len(f), len(zeta)), len(self.coordinate_names), self._receiver_offset
        omega = 2 * np.pi * np.broadcast_to(f, (n, modal.modes))
        stiffness, damping = np.zeros((n, d, d)), np.zeros((n, d, d))
        stiffness[:, range(r0, d), range(r0, d)] = omega ** 2
        damping[:, range(r0, d), range(r0, d)] = 2 * np.broadcast_to(zeta, omega.shape) * omega
        return stiffness, damping


def require_system(value, name: str = "system") -> MountingSystem:
    """``value`` if it is a `MountingSystem`; otherwise a `ModelTypeError` that says what it is.

    Every function that takes a system checks it first, so that a name or a
    path given by mistake is refused in one line, not deep inside.

    Parameters
    ----------
    value : object
        What was given.
    name : str
        The parameter's name, for the message.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> try:
    ...     pam.complex_modes("park-singh-active")
    ... except pam.ModelTypeError as error:
    ...     print(error)
    system = 'park-singh-active': must be a MountingSystem (pam.example(name) or pam.read_system(path) gives one), not str
    """
    if not isinstance(value, MountingSystem):
        raise ModelTypeError(f"{name} = {value!r:.80}: must be a MountingSystem "
                             "(pam.example(name) or pam.read_system(path) gives one), not "
                             f"{type(value).__name__}")
    return value
