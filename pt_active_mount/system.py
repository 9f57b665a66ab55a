"""The powertrain on its mounts: MIMO state space, first-order and extended forms."""

from __future__ import annotations

from functools import cached_property
from typing import NamedTuple

import control
import numpy as np
import scipy.linalg

from ._validate import identifier, real_vector
from .body import DOF_NAMES, RigidBody
from .errors import ModelError, ModelTypeError
from .geometry import point_displacement_matrix
from .mounts import AXES, Mount

__all__ = ["MountingSystem", "FirstOrderForm", "ExtendedMatrices", "EXTERNAL_INPUTS"]

#: Inputs every system has: the engine torque about the crank axis, then the
#: force and moment at the CG in the global frame.
EXTERNAL_INPUTS = ("T", "Fx", "Fy", "Fz", "Mx", "My", "Mz")


class FirstOrderForm(NamedTuple):
    """``A dp/dt + B p = input_matrix @ u`` (Eq. 28), for every element order.

    The state is ``p = [dq/dt, q, xi]``: body velocities, body coordinates
    and the internal states of the mount elements (``state_names``); ``u`` is
    ordered as `MountingSystem.input_names`.  The outputs of
    `MountingSystem.output_names` are
    ``y = output_matrix @ p + output_rate_matrix @ dp/dt + feedthrough @ u``
    (the rate term carries the force of mass-like ``s^2`` element terms).

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> form = pam.example("park-singh-active").first_order_form()
    >>> form.A.shape, form.state_names[:2]
    ((14, 14), ('vx', 'vy'))
    """

    A: np.ndarray
    B: np.ndarray
    input_matrix: np.ndarray
    state_names: tuple
    output_matrix: np.ndarray
    output_rate_matrix: np.ndarray
    feedthrough: np.ndarray


class ExtendedMatrices(NamedTuple):
    """The extended second-order system of Eq. (27): ``M_e q_e'' + C_e q_e' + K_e q_e = f_e``.

    ``q_e = [q, f_1, ..., f_n]`` where ``f_j`` is the force (N) of each element
    whose K_TP(s) has a non-constant denominator (``coordinates`` names them
    ``f_<mount>_<axis>``).

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> extended = pam.example("park-singh-active").extended_matrices()
    >>> extended.M.shape, extended.coordinates[-1]
    ((7, 7), 'f_m1_z')
    """

    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    coordinates: tuple

    def duncan_form(self) -> tuple[np.ndarray, np.ndarray]:
        """The symmetric-structure first-order matrices of Eq. (30): ``A``, ``B``."""
        n = len(self.M)
        zero = np.zeros((n, n))
        return np.block([[self.M, zero], [zero, -self.K]]), np.block([[self.C, self.K],
                                                                      [self.K, zero]])

    def eigenvalues(self) -> np.ndarray:
        """Finite eigenvalues of ``lambda A U + B U = 0`` (Eq. 31) with the Duncan form, by modulus.

        Before the QZ step the problem is balanced, which leaves the eigenvalues
        unchanged: time is scaled by the body's stiffness-to-mass frequency, the
        force coordinates by the body stiffness, and each element row by its
        largest entry.
        """
        omega = np.sqrt(np.abs(np.diag(self.K)[:6]).max() / np.abs(np.diag(self.M)[:6]).max())
        M, C, K = self.M * omega**2, self.C * omega, self.K.copy()
        force_scale = np.abs(K[:6, :6]).max()
        for j in range(6, len(M)):
            for matrix in (M, C, K):
                matrix[:, j] *= force_scale
            row = max(np.abs(matrix[j]).max() for matrix in (M, C, K))
            for matrix in (M, C, K):
                matrix[j] /= row
        A, B = ExtendedMatrices(M, C, K, self.coordinates).duncan_form()
        values = scipy.linalg.eigvals(-B, A) * omega
        finite = values[np.isfinite(values)]
        # det(lambda^2 M_e + lambda C_e + K_e) has degree 12 + sum of the element
        # denominator orders; a singular M_e (first-order denominators) adds infinite
        # eigenvalues that can come out as huge finite numbers, so keep that many
        orders = sum(2 if self.M[j, j] != 0.0 else 1 for j in range(6, len(self.M)))
        return finite[np.argsort(np.abs(finite))][:12 + orders]


class _Slot(NamedTuple):
    mount: Mount
    axis: str
    element: object
    kinematics: np.ndarray  # (6,): principal-axis displacement per unit q

    @property
    def label(self) -> str:
        return f"{self.mount.name}_{self.axis}"


class MountingSystem:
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

    Notes
    -----
    Signals of `state_space` (see ``docs/conventions.md``):

    - inputs ``T`` (N m), ``Fx Fy Fz`` (N), ``Mx My Mz`` (N m), then
      ``xa_<mount>`` (m) for each active mount, in mount order;
    - outputs ``x y z`` (m), ``rx ry rz`` (rad), then ``F_<mount>_<axis>`` (N)
      for every element: the force the mount transmits to the base along that
      principal axis, ``F_T = K_TP(s) c + K_TA(s) x_A``, positive in
      compression; then ``x_<point> y_<point> z_<point>`` (m) for each point.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> system = pam.example("park-singh-passive")
    >>> system.state_space().nstates
    12
    >>> system.input_names[:2], system.output_names[6]
    (('T', 'Fx'), 'F_m1_x')
    """

    def __init__(self, body: RigidBody, mounts, *, crank_axis=(1.0, 0.0, 0.0),
                 points=None, name: str = "system", description: str = ""):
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
        self._body = body
        self._mounts = mounts
        self._crank_axis = tuple(float(v) for v in axis)
        self._points = self._check_points(points)
        self._name = name
        self._description = description
        self._check_restrained()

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
        stiffness = sum(np.outer(s.kinematics, s.kinematics) * (
            s.element.static_stiffness if s.element.has_transfer_function
            else s.element.reference_stiffness) for s in self._slots)
        values, vectors = np.linalg.eigh(stiffness)
        if values[0] <= 1e-12 * max(values[-1], 0.0) or values[-1] <= 0.0:
            motion = vectors[:, 0]
            dofs = [DOF_NAMES[i] for i in np.argsort(-np.abs(motion)) if abs(motion[i]) > 0.1]
            raise ModelError(f"mounts of system {self._name!r}: the static stiffness matrix is "
                             f"singular (smallest eigenvalue {values[0]:.3g}); the mounts do not "
                             f"restrain the body in the direction mostly along {dofs}")

    # -- description -----------------------------------------------------------------
    body = property(lambda self: self._body, doc="The `RigidBody`.")
    mounts = property(lambda self: self._mounts, doc="The mounts, a tuple of `Mount`.")
    crank_axis = property(lambda self: self._crank_axis, doc="Unit vector of the crank axis.")
    name = property(lambda self: self._name, doc="The system's label.")
    description = property(lambda self: self._description, doc="Free-text description.")

    @property
    def points(self) -> dict:
        """Named body points (name -> location from the CG, m) whose displacement is an output."""
        return dict(self._points)

    def __eq__(self, other):
        if not isinstance(other, MountingSystem):
            return NotImplemented
        return (self._name, self._description, self._body, self._mounts, self._crank_axis,
                self._points) == (other._name, other._description, other._body, other._mounts,
                                  other._crank_axis, other._points)

    def __getstate__(self):
        # pickle only the model (for process pools); caches are rebuilt on demand
        return {k: v for k, v in self.__dict__.items() if k in
                ("_body", "_mounts", "_crank_axis", "_points", "_name", "_description")}

    def __setstate__(self, state):
        self.__dict__.update(state)

    def __hash__(self):
        return hash((self._name, self._body, self._mounts, self._crank_axis))

    def __repr__(self):
        return (f"MountingSystem(name={self._name!r}, mounts={[m.name for m in self._mounts]}, "
                f"active={list(self.active_mounts)})")

    def replace(self, **changes) -> "MountingSystem":
        """A copy with some of ``body``, ``mounts``, ``crank_axis``, ``name``, ``description`` changed."""
        arguments = dict(body=self._body, mounts=self._mounts, crank_axis=self._crank_axis,
                         points=self.points or None, name=self._name,
                         description=self._description)
        unknown = set(changes) - set(arguments)
        if unknown:
            raise ModelTypeError(f"replace({sorted(unknown)}): unknown arguments; allowed are "
                                 f"{sorted(arguments)}")
        arguments.update(changes)
        body, mounts = arguments.pop("body"), arguments.pop("mounts")
        return MountingSystem(body, mounts, **arguments)

    @property
    def active_mounts(self) -> tuple:
        """Names of the mounts with an actuator, in mount order."""
        return tuple(m.name for m in self._mounts if m.active_axis is not None)

    @cached_property
    def _slots(self) -> tuple:
        slots = []
        for mount in self._mounts:
            G = mount.kinematics()
            for j, (axis, element) in enumerate(zip(AXES, mount.elements)):
                if element is not None:
                    slots.append(_Slot(mount, axis, element, G[j]))
        return tuple(slots)

    @property
    def input_names(self) -> tuple:
        """``('T', 'Fx', 'Fy', 'Fz', 'Mx', 'My', 'Mz', 'xa_<mount>', ...)``."""
        return EXTERNAL_INPUTS + tuple(f"xa_{name}" for name in self.active_mounts)

    @property
    def force_output_names(self) -> tuple:
        """``F_<mount>_<axis>`` for every element, in mount then axis order."""
        return tuple(f"F_{slot.label}" for slot in self._slots)

    @property
    def point_output_names(self) -> tuple:
        """``x_<point>``, ``y_<point>``, ``z_<point>`` for every named point (global frame, m)."""
        return tuple(f"{axis}_{name}" for name, _ in self._points for axis in "xyz")

    @property
    def output_names(self) -> tuple:
        """``x y z rx ry rz``, then `force_output_names`, then `point_output_names`."""
        return DOF_NAMES + self.force_output_names + self.point_output_names

    def point_matrix(self) -> np.ndarray:
        """Rows of `point_output_names`: displacement of each named point per unit q (Eq. 16)."""
        rows = [point_displacement_matrix(location) for _, location in self._points]
        return np.vstack(rows) if rows else np.zeros((0, 6))

    def element_kinematics(self) -> np.ndarray:
        """Rows of `force_output_names`: each element's principal-axis displacement per unit q."""
        return np.array([s.kinematics for s in self._slots])

    # -- matrices --------------------------------------------------------------------
    def mass_matrix(self) -> np.ndarray:
        """The body's 6x6 mass matrix (without mount added mass)."""
        return self._body.mass_matrix()

    def _require_transfer_functions(self, what: str):
        others = [s.label for s in self._slots if not s.element.has_transfer_function]
        if others:
            raise ModelError(f"{what} needs transfer-function elements, but {others} are "
                             "frequency-domain only (measured tables, structural damping); use "
                             "frequency_response(..., method='direct')")

    def added_mass_matrix(self) -> np.ndarray:
        """6x6 mass added by the s^2 terms of the elements (``m_r`` of hydraulic mounts)."""
        added = np.zeros((6, 6))
        for slot in self._slots:
            if not slot.element.has_transfer_function:
                continue
            p2 = slot.element.realization().polynomial[2]
            added += p2 * np.outer(slot.kinematics, slot.kinematics)
        return added

    def stiffness_matrix(self, s) -> np.ndarray:
        """The 6x6 dynamic stiffness ``K(s)`` of all mounts (passive paths), vectorised over ``s``.

        Returns shape ``np.shape(s) + (6, 6)``; ``[s^2 M + K(s)] q = f`` (Eq. 3).
        """
        return sum(m.stiffness_matrix(s) for m in self._mounts)

    def static_stiffness(self) -> np.ndarray:
        """``K(0)``, the static stiffness of all mounts (N/m, N m/rad), real 6x6.

        A measured table contributes its ``static_stiffness`` and must have one.
        """
        matrix = np.zeros((6, 6))
        for slot in self._slots:
            static = slot.element.static_stiffness
            if static is None:
                raise ModelError(f"element {slot.label} is a measured table without "
                                 "static_stiffness; its lowest point is not K(0), so give the "
                                 "static rate")
            matrix += static * np.outer(slot.kinematics, slot.kinematics)
        return matrix

    def input_matrix(self) -> np.ndarray:
        """6x7 generalised force per unit ``T, Fx, Fy, Fz, Mx, My, Mz``."""
        matrix = np.zeros((6, len(EXTERNAL_INPUTS)))
        matrix[3:, 0] = self._crank_axis
        matrix[:, 1:] = np.eye(6)
        return matrix

    # -- state space -----------------------------------------------------------------
    def state_space(self) -> control.StateSpace:
        """The MIMO state space, built with `control.interconnect` (cached).

        Blocks: ``body`` (states ``x..rz`` and ``vx..vrz``; inputs the external
        forces and one force per element; outputs ``q``, each element's
        compression ``c`` and its rate) and one block ``<mount>_<axis>`` per
        element (inputs ``c``, ``cdot`` and ``xa`` if active; output ``F``).  An
        element block is the polynomial part ``p0 c + p1 dc/dt`` of K_TP(s) plus
        a minimal realisation of the strictly proper rest, with K_TA(s) sharing
        its states; an ``s^2`` (mass) term goes into the body's mass matrix and
        its force into the output.  So no block is improper, no loop is static,
        and the realisation is minimal: ``poles()`` are the system eigenvalues.
        States are named ``body_<dof>``, ``body_v<dof>`` and ``<mount>_<axis>_xi<k>``.
        """
        return self._state_space

    @cached_property
    def _state_space(self):
        self._require_transfer_functions("state_space()")
        mass = self.mass_matrix() + self.added_mass_matrix()
        inverse_mass = np.linalg.inv(mass)
        slots = self._slots
        labels = [slot.label for slot in slots]
        force_map = np.column_stack([self.input_matrix()] + [s.kinematics for s in slots])
        n_in = force_map.shape[1]
        realizations = [slot.element.realization() for slot in slots]

        A = np.block([[np.zeros((6, 6)), np.eye(6)], [np.zeros((6, 12))]])
        B = np.vstack([np.zeros((6, n_in)), inverse_mass @ force_map])
        C_rows, D_rows, outputs = [np.hstack([np.eye(6), np.zeros((6, 6))])], \
            [np.zeros((6, n_in))], list(DOF_NAMES)
        G = np.array([s.kinematics for s in slots])
        C_rows += [np.hstack([-G, np.zeros_like(G)]), np.hstack([np.zeros_like(G), -G])]
        D_rows += [np.zeros((2 * len(slots), n_in))]
        outputs += [f"c_{l}" for l in labels] + [f"cdot_{l}" for l in labels]
        massive = [i for i, r in enumerate(realizations) if r.polynomial[2] != 0.0]
        P = self.point_matrix()
        C_rows.append(np.hstack([P, np.zeros_like(P)]))
        D_rows.append(np.zeros((len(P), n_in)))
        outputs += list(self.point_output_names)
        for i in massive:  # p2 * d2c/dt2 = -p2 G q'' = -p2 G M^-1 (force inputs)
            C_rows.append(np.zeros((1, 12)))
            D_rows.append(-realizations[i].polynomial[2] * (G[i] @ inverse_mass @ force_map)[None])
            outputs.append(f"a_{labels[i]}")
        body = control.ss(A, B, np.vstack(C_rows), np.vstack(D_rows), name="body",
                          inputs=list(EXTERNAL_INPUTS) + [f"f_{l}" for l in labels],
                          outputs=outputs,
                          states=list(DOF_NAMES) + [f"v{d}" for d in DOF_NAMES])

        blocks, connections, inplist, outlist = [body], [], [f"body.{u}" for u in EXTERNAL_INPUTS], \
            [f"body.{d}" for d in DOF_NAMES]
        for i, (slot, r) in enumerate(zip(slots, realizations)):
            p0, p1, _ = r.polynomial
            n = len(r.A)
            inputs = ["c", "cdot"]
            Bb = np.hstack([r.B[:, :1], np.zeros((n, 1))])
            Db = [[p0, p1]]
            if slot.element.is_active:
                inputs.append("xa")
                Bb = np.hstack([Bb, r.B[:, 1:2]])
                Db = [[p0, p1, r.d_a]]
                inplist.append(f"{slot.label}.xa")
            blocks.append(control.ss(r.A, Bb, r.C, Db, name=slot.label, inputs=inputs,
                                     outputs=["F"], states=[f"xi{k}" for k in range(n)]))
            connections += [[f"{slot.label}.c", f"body.c_{slot.label}"],
                            [f"{slot.label}.cdot", f"body.cdot_{slot.label}"],
                            [f"body.f_{slot.label}", f"{slot.label}.F"]]
            outlist.append([f"{slot.label}.F", f"body.a_{slot.label}"] if i in massive
                           else f"{slot.label}.F")
        outlist += [f"body.{name}" for name in self.point_output_names]
        return control.interconnect(blocks, connections=connections, inplist=inplist,
                                    outlist=outlist, inputs=list(self.input_names),
                                    outputs=list(self.output_names), name=self._name)

    # -- the paper's formulations ----------------------------------------------------
    def first_order_form(self) -> FirstOrderForm:
        """The first-order form ``A p' + B p = g`` (Eq. 28) for elements of any order.

        ``A = diag(M + M_added, I, I)`` and ``p = [q', q, xi]`` with the element
        states of `state_space`; ``g = input_matrix @ u``.
        """
        self._require_transfer_functions("first_order_form()")
        mass = self.mass_matrix() + self.added_mass_matrix()
        slots = self._slots
        realizations = [s.element.realization() for s in slots]
        sizes = [len(r.A) for r in realizations]
        n_xi = sum(sizes)
        n = 12 + n_xi
        damping = sum(r.polynomial[1] * np.outer(s.kinematics, s.kinematics)
                      for s, r in zip(slots, realizations))
        stiffness = sum(r.polynomial[0] * np.outer(s.kinematics, s.kinematics)
                        for s, r in zip(slots, realizations))
        A = scipy.linalg.block_diag(mass, np.eye(6 + n_xi))
        B = np.zeros((n, n))
        B[:6, :6] = damping
        B[:6, 6:12] = stiffness
        B[6:12, :6] = -np.eye(6)
        inputs = self.input_names
        n_slots = len(slots)
        C = np.zeros((6 + n_slots, n))
        C[:6, 6:12] = np.eye(6)
        E = np.zeros((6 + n_slots, n))
        D = np.zeros((6 + n_slots, len(inputs)))
        g = np.zeros((n, len(inputs)))
        g[:6, :len(EXTERNAL_INPUTS)] = self.input_matrix()
        names = [f"v{d}" for d in DOF_NAMES] + list(DOF_NAMES)
        start = 12
        for j, (slot, r, size) in enumerate(zip(slots, realizations, sizes)):
            block = slice(start, start + size)
            p0, p1, p2 = r.polynomial
            # F_T = p0 c + p1 c' + p2 c'' + C xi + d_a x_A with c = -G q
            C[6 + j, :6] = -p1 * slot.kinematics
            C[6 + j, 6:12] = -p0 * slot.kinematics
            C[6 + j, block] = r.C[0]
            E[6 + j, :6] = -p2 * slot.kinematics
            B[:6, block] = -np.outer(slot.kinematics, r.C[0]) if size else 0.0
            B[block, 6:12] = np.outer(r.B[:, 0], slot.kinematics)
            B[block, block] = -r.A
            if slot.element.is_active:
                column = inputs.index(f"xa_{slot.mount.name}")
                g[:6, column] = slot.kinematics * r.d_a
                g[block, column] = r.B[:, 1]
                D[6 + j, column] = r.d_a
            names += [f"{slot.label}_xi{k}" for k in range(size)]
            start += size
        P = self.point_matrix()
        C = np.vstack([C, np.hstack([np.zeros_like(P), P, np.zeros((len(P), n_xi))])])
        E = np.vstack([E, np.zeros((len(P), n))])
        D = np.vstack([D, np.zeros((len(P), len(inputs)))])
        return FirstOrderForm(A, B, g, tuple(names), C, E, D)

    def extended_matrices(self) -> ExtendedMatrices:
        """The extended matrices ``M_e, C_e, K_e`` of Eq. (27).

        Elements with a constant denominator go straight into ``M, C, K``; every
        other element adds its force as a coordinate.  Requires every K_TP(s) to
        be at most second order over second order (else use `first_order_form`).
        """
        self._require_transfer_functions("extended_matrices()")
        dynamic = [s for s in self._slots if len(s.element.denominator) > 1]
        for slot in self._slots:
            num, den = slot.element.numerator, slot.element.denominator
            if len(num) > 3 or len(den) > 3:
                raise ModelError(f"element {slot.label}: K_TP(s) has numerator order "
                                 f"{len(num) - 1} and denominator order {len(den) - 1}; the "
                                 "extended form of Eq. (27) needs at most 2 over 2 (use "
                                 "first_order_form() or state_space())")
        n = 6 + len(dynamic)
        M, C, K = np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, n))
        M[:6, :6] = self.mass_matrix()
        for slot in self._slots:
            num = np.zeros(3)
            num[3 - len(slot.element.numerator):] = slot.element.numerator
            den = np.zeros(3)
            den[3 - len(slot.element.denominator):] = slot.element.denominator
            G = slot.kinematics
            if len(slot.element.denominator) == 1:
                outer = np.outer(G, G) / den[2]
                M[:6, :6] += num[0] * outer
                C[:6, :6] += num[1] * outer
                K[:6, :6] += num[2] * outer
                continue
            j = 6 + dynamic.index(slot)
            # body: -G^T f_j; element: beta(s) f_j + alpha(s) G q = 0 since c = -G q
            K[:6, j] = -G
            for matrix, a, b in ((M, num[0], den[0]), (C, num[1], den[1]), (K, num[2], den[2])):
                matrix[j, :6] = a * G
                matrix[j, j] = b
        return ExtendedMatrices(M, C, K, DOF_NAMES + tuple(f"f_{s.label}" for s in dynamic))

    # -- modes -----------------------------------------------------------------------
    def modes(self):
        """The complex eigensolution (Eqs. 31-32), cached; see `pt_active_mount.complex_modes`."""
        return self._modes

    @cached_property
    def _modes(self):
        from .modal import complex_modes
        return complex_modes(self)

    def real_modes(self, frequency_hz: float | None = None):
        """The undamped real eigensolution; see `pt_active_mount.real_modes`."""
        from .modal import real_modes
        return real_modes(self, frequency_hz)
