"""Torque roll axis, elastic axes and decoupling: the checks mount engineers make.

Stiffness here is the static K(0), or at a chosen frequency the storage
stiffness ``Re K(j w)`` of the spectrally-varying mounts (the functions say
which in their results).  Damping, for the non-proportional-damping
conditions of Park & Singh (2008), is ``Im K(j w) / w``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ModelError, ModelTypeError
from ..model.body import DOF_NAMES, RigidBody
from ..model.kinematics import skew
from ..model.system import require_system
from ..results import Result, Table
from ..validation import real_number
from .modes import complex_modes
from .frequency import frf

__all__ = ["Axis", "torque_roll_axis", "tra_directions", "roll_alignment", "elastic_centre", "ElasticAxes", "elastic_axes",
           "elastic_roll_axis", "roll_purity", "response_decoupling_index", "Condition",
           "decoupling_conditions", "DecouplingReport", "decoupling_report"]


@dataclass(frozen=True)
class Axis:
    """A line through ``point`` along the unit vector ``direction`` (global frame, m).

    ``angle_deg`` is its angle to the reference axis it was compared with
    (the crank axis, or the TRA), in [0, 90] degrees.

    Parameters
    ----------
    direction : ndarray, shape (3,)
        Unit vector, global frame.
    point : ndarray, shape (3,)
        A point on the axis, m from the CG.
    angle_deg : float
        Angle to the crank axis, degrees.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> axis = pam.torque_roll_axis(pam.example("park-singh-passive"))
    >>> axis.direction.tolist(), axis.angle_deg
    ([1.0, 0.0, 0.0], 0.0)
    """

    direction: np.ndarray
    point: np.ndarray
    angle_deg: float


def _angle(a, b) -> float:
    cosine = abs(float(np.dot(a, b))) / (np.linalg.norm(a) * np.linalg.norm(b))
    return float(np.degrees(np.arccos(min(1.0, cosine))))


def _body_and_axis(system_or_body, crank_axis):
    if isinstance(system_or_body, RigidBody):
        body, axis = system_or_body, (1.0, 0.0, 0.0) if crank_axis is None else crank_axis
    elif hasattr(system_or_body, "body") and hasattr(system_or_body, "crank_axis"):
        body = system_or_body.body
        axis = system_or_body.crank_axis if crank_axis is None else crank_axis
    else:
        raise ModelTypeError(f"system_or_body = {system_or_body!r}: must be a MountingSystem "
                             "or a RigidBody")
    axis = np.asarray(axis, dtype=float)
    if axis.shape != (3,) or not np.all(np.isfinite(axis)) or not np.linalg.norm(axis) > 0:
        raise ModelError(f"crank_axis = {crank_axis!r}: must be a non-zero 3-vector")
    return body, axis / np.linalg.norm(axis)


def torque_roll_axis(system_or_body, crank_axis=None) -> Axis:
    """The torque roll axis: the direction of ``J^-1 e_T`` through the CG.

    A free rigid body under a torque about the crank axis ``e_T`` starts to
    rotate about this axis.  ``angle_deg`` is its angle to the crank axis.

    Parameters
    ----------
    system_or_body : MountingSystem or RigidBody
    crank_axis : sequence of 3 floats, optional
        Default the system's crank axis (or +X for a body).

    Returns
    -------
    Axis
        The TRA through the CG: unit direction, point and angle from the crank axis (deg).

    See Also
    --------
    elastic_roll_axis : the axis the mounts roll the body about
    decoupling_report : all decoupling measures in one go
    tra_directions : the batched kernel

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> tra = pam.torque_roll_axis(pam.RigidBody(100.0, [[2, -0.3, 0], [-0.3, 3, 0], [0, 0, 3.5]]))
    >>> round(tra.angle_deg, 3)
    5.711
    """
    body, axis = _body_and_axis(system_or_body, crank_axis)
    direction = tra_directions(body.mass_matrix()[None], axis)[0]
    return Axis(direction, np.zeros(3), _angle(direction, axis))


def tra_directions(mass, crank_axis) -> np.ndarray:
    """Unit TRA directions ``J^-1 e_T / |J^-1 e_T|`` of N bodies (pointing along ``e_T``).

    The one implementation of the torque roll axis: `torque_roll_axis` is its
    single case and the sweeps call it on stacks of variants.

    Parameters
    ----------
    mass : ndarray, shape (N, 6, 6)
        Mass matrices (the inertia tensor is the lower-right block).
    crank_axis : array_like, shape (3,)
        Unit vector of the crank axis.

    Returns
    -------
    ndarray
        Shape (N, 3), unit vectors.

    See Also
    --------
    torque_roll_axis : one system

    Examples
    --------
    >>> import numpy as np
    >>> import pt_active_mount as pam
    >>> pam.core.tra_directions(np.diag([1, 1, 1, 2, 3, 4.0])[None], [1.0, 0, 0]).tolist()
    [[1.0, 0.0, 0.0]]
    """
    mass = np.asarray(mass)
    axis = np.broadcast_to(np.asarray(crank_axis, dtype=float), (len(mass), 3))
    if np.all(mass[:, 3:, 3:] == mass[:1, 3:, 3:]):  # one body for every variant
        direction = np.broadcast_to(np.linalg.solve(mass[0, 3:, 3:], axis[0]), axis.shape).copy()
    else:
        direction = np.linalg.solve(mass[:, 3:, 3:], axis[..., None])[..., 0]
    direction /= np.linalg.norm(direction, axis=1, keepdims=True)
    return np.where(np.sum(direction * axis, axis=1, keepdims=True) < 0, -direction, direction)


def roll_alignment(shapes, mass, crank_axis, mass_shapes=None) -> np.ndarray:
    """Mass-weighted cos^2 between mode shapes and a unit rotation about the TRA, batched.

    ``|u^H M q_TRA|^2 / ((u^H M u)(q_TRA^T M q_TRA))`` with ``q_TRA = [0, 0, 0, a]``.

    Parameters
    ----------
    shapes : ndarray, shape (N, W, 6)
        Mode shapes (body coordinates).
    mass : ndarray, shape (N, 6, 6)
    crank_axis : array_like, shape (3,)
    mass_shapes : ndarray, shape (N, W, 6), optional
        ``M u`` of the shapes when already at hand (`ModalSolution.mass_shapes`).

    Returns
    -------
    ndarray, shape (N, W)
        The alignment of each mode, from 0 (orthogonal) to 1 (a pure roll about the TRA).

    See Also
    --------
    roll_purity : the roll mode's energy
    torque_roll_axis : the axis aligned with

    Examples
    --------
    >>> import numpy as np
    >>> import pt_active_mount as pam
    >>> shapes = np.array([[[0, 0, 0, 1.0, 0, 0], [1.0, 0, 0, 0, 0, 0]]])
    >>> pam.core.roll_alignment(shapes, np.eye(6)[None], [1.0, 0, 0]).tolist()
    [[1.0, 0.0]]
    """
    mass = np.asarray(mass)
    reference = np.concatenate([np.zeros((len(mass), 3)), tra_directions(mass, crank_axis)],
                               axis=1)
    Mu = shapes @ np.swapaxes(mass, 1, 2) if mass_shapes is None else mass_shapes
    cross = (Mu * reference[:, None, :]).sum(axis=-1)
    own = (shapes.real * Mu.real + shapes.imag * Mu.imag).sum(axis=-1)  # Re(u^H M u)
    norm = np.einsum("nk,nkl,nl->n", reference, mass, reference)
    return np.abs(cross) ** 2 / (own * norm[:, None])


def _stiffness(system, frequency_hz):
    if frequency_hz is None:
        return system.static_stiffness(), "static K(0)"
    frequency_hz = real_number("frequency_hz", frequency_hz, minimum=0.0)
    return (system.stiffness_matrix(frequency_hz).real,
            f"storage stiffness Re K(j w) at {frequency_hz:g} Hz")


def elastic_centre(system, frequency_hz=None) -> np.ndarray:
    """The elastic centre: the point where translation and rotation stiffness decouple best.

    Moving the reference point to ``r`` turns the coupling block of the
    stiffness into ``K_tr + K_tt skew(r)``; the elastic centre minimises its
    Frobenius norm (for a focalised layout it vanishes there).

    Parameters
    ----------
    system : MountingSystem
        The mounting system.
    frequency_hz : float, optional
        ``None``: the static stiffness ``K(0)``; a frequency: the storage stiffness there.

    Returns
    -------
    ndarray
        The point, shape (3,), m from the CG.

    See Also
    --------
    elastic_axes : the axes through it

    Examples
    --------
    >>> import numpy as np
    >>> import pt_active_mount as pam
    >>> (np.round(pam.core.elastic_centre(pam.example("park-singh-passive")), 9) + 0.0).tolist()
    [0.0, 0.0, -0.094]
    """
    require_system(system)
    K, _ = _stiffness(system, frequency_hz)
    Ktt, Ktr = K[:3, :3], K[:3, 3:]
    columns = np.column_stack([(Ktt @ skew(e)).ravel() for e in np.eye(3)])
    point, *_ = np.linalg.lstsq(columns, -Ktr.ravel(), rcond=None)
    return point


@dataclass(frozen=True)
class ElasticAxes:
    """Principal elastic axes at the elastic centre.

    Attributes
    ----------
    centre : ndarray (3,)
    translational_stiffness : ndarray (3,)
        Principal translational stiffnesses, N/m, ascending.
    translational_axes : ndarray (3, 3)
        Their directions (columns).
    rotational_stiffness : ndarray (3,)
        Principal rotational stiffnesses about the centre, N m/rad, ascending.
    rotational_axes : ndarray (3, 3)
        Their directions (columns): the principal elastic (torsion) axes.
    residual_coupling : float
        ``||K_tr + K_tt skew(r)|| / ||K_tt||`` at the centre, m (0 when focalised).
    stiffness : str
        Which stiffness was used.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> axes = pam.elastic_axes(pam.example("park-singh-passive"))
    >>> axes.stiffness
    'static K(0)'
    """

    centre: np.ndarray
    translational_stiffness: np.ndarray
    translational_axes: np.ndarray
    rotational_stiffness: np.ndarray
    rotational_axes: np.ndarray
    residual_coupling: float
    stiffness: str


def elastic_axes(system, frequency_hz=None) -> ElasticAxes:
    """The elastic centre and the principal elastic axes of the mount stiffness.

    Parameters
    ----------
    system : MountingSystem
        The mounting system.
    frequency_hz : float, optional
        ``None``: the static stiffness ``K(0)``; a frequency: the storage stiffness there.

    Returns
    -------
    ElasticAxes
        The elastic centre, the principal translational and rotational rates and their
        directions, and the residual coupling (m).

    See Also
    --------
    elastic_roll_axis : the roll axis of the mounts
    torque_roll_axis : the axis of the free body

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> axes = pam.elastic_axes(pam.example("park-singh-passive"))   # focalised at (0, 0, -94 mm)
    >>> round(axes.residual_coupling, 12)
    0.0
    """
    require_system(system)
    K, label = _stiffness(system, frequency_hz)
    r = elastic_centre(system, frequency_hz)
    T = np.block([[np.eye(3), skew(r)], [np.zeros((3, 3)), np.eye(3)]])
    moved = T.T @ K @ T
    kt, vt = np.linalg.eigh(moved[:3, :3])
    kr, vr = np.linalg.eigh(0.5 * (moved[3:, 3:] + moved[3:, 3:].T))
    coupling = np.linalg.norm(moved[:3, 3:]) / np.linalg.norm(moved[:3, :3])
    return ElasticAxes(r, kt, vt, kr, vr, float(coupling), label)


def elastic_roll_axis(system, frequency_hz=None) -> Axis:
    """The static-deflection (elastic) roll axis under a torque about the crank axis.

    The body's static displacement under the torque is a rotation ``theta``
    about the line through ``p = theta x u / |theta|^2`` (the points that do
    not translate); ``angle_deg`` is its angle to the torque roll axis.

    Parameters
    ----------
    system : MountingSystem
        The mounting system.
    frequency_hz : float, optional
        ``None``: the static stiffness ``K(0)``; a frequency: the storage stiffness there.

    Returns
    -------
    Axis
        The axis through the point of least motion, oriented along the TRA, with its angle
        from the TRA (deg).

    See Also
    --------
    torque_roll_axis : the axis of the free body
    elastic_axes : the principal elastic axes

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> round(pam.elastic_roll_axis(pam.example("park-singh-decoupled")).angle_deg, 9)
    0.0
    """
    require_system(system)
    K, _ = _stiffness(system, frequency_hz)
    load = np.zeros(6)
    load[3:] = system.crank_axis
    q = np.linalg.solve(K, load)
    u, theta = q[:3], q[3:]
    direction = theta / np.linalg.norm(theta)
    point = np.cross(theta, u) / (theta @ theta)
    tra = torque_roll_axis(system)
    return Axis(direction if direction @ tra.direction >= 0 else -direction, point,
                _angle(direction, tra.direction))


def _tra_motion(system) -> np.ndarray:
    """``q_TRA = [0, 0, 0, a]``: a unit rotation about the TRA through the CG."""
    q = np.zeros(6)
    q[3:] = torque_roll_axis(system).direction
    return q


def roll_purity(system, modes=None) -> tuple[int, float]:
    """The roll mode and its purity: the mass-weighted alignment with rotation about the TRA.

    For each body mode with shape ``u``, ``purity = |u^H M q_TRA|^2 /
    ((u^H M u)(q_TRA^T M q_TRA))``; the roll mode is the body mode with the
    largest purity, 1 for a mode that is a pure rotation about the TRA.

    Parameters
    ----------
    system : MountingSystem
        The mounting system.
    modes : ModeSet, optional
        Default `complex_modes` of the system.

    Returns
    -------
    index, purity : int, float
        Index into ``modes`` (default `complex_modes`) and the purity.

    See Also
    --------
    roll_alignment : the angle to the TRA
    decoupling_report : the verdict it feeds

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> index, purity = pam.core.roll_purity(pam.example("park-singh-decoupled"))
    >>> index, round(purity, 12)
    (6, 1.0)
    """
    require_system(system)
    modes = complex_modes(system) if modes is None else modes
    body = [i for i, m in enumerate(modes) if m.kind == "body"]
    shapes = np.array([modes[i].shape[:6] for i in body])
    purity = roll_alignment(shapes[None], system.mass_matrix()[None], system.crank_axis)[0]
    best = int(np.argmax(purity))
    return body[best], float(purity[best])


def response_decoupling_index(system, f_hz, method: str = "direct") -> np.ndarray:
    """Motion outside the TRA rotation relative to the roll, under the torque, per frequency.

    With the response ``q`` to the torque ``T`` split (mass-weighted) into its
    rotation about the TRA and the rest, the index is
    ``||q - P q||_M / ||P q||_M``: 0 for a perfectly decoupled layout.  The
    direct method is the default: a quantity that should vanish is measured
    best without the eigenvector round-off of the modal expansion (about 1e-12
    of the roll for a layout with repeated eigenvalues, against 1e-15).

    Parameters
    ----------
    system : MountingSystem
        The mounting system.
    f_hz : array_like
        Frequencies, Hz.
    method : {"modal", "direct", "state-space"}
        Frequency-response method (see `frf`).

    Returns
    -------
    ndarray
        Per frequency: the energy of the motion outside the TRA rotation over that of the
        roll (``inf`` where the roll is 0).

    See Also
    --------
    decoupling_report : with ``f_hz``, it tabulates this

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> index = pam.core.response_decoupling_index(pam.example("park-singh-decoupled"), [5.0, 20.0])
    >>> bool(index.max() < 1e-12)
    True
    """
    require_system(system)
    frd = frf(system, f_hz, inputs=["T"], outputs=list(DOF_NAMES), method=method)
    q = np.asarray(frd.frdata)[:, 0, :]  # (6, n)
    M = system.mass_matrix()
    reference = _tra_motion(system)
    along = (reference @ M @ q) / (reference @ M @ reference)
    rest = q - np.outer(reference, along)
    energy = lambda v: np.sqrt(np.real(np.einsum("if,ij,jf->f", v.conj(), M, v)))  # noqa: E731
    roll = energy(np.outer(reference, along))
    return np.where(roll > 0, energy(rest) / np.where(roll > 0, roll, 1.0), np.inf)


@dataclass(frozen=True)
class Condition:
    """One decoupling condition: a coupling term that must vanish.

    ``value`` is the coupling (N/rad for a force, N m/rad for a moment; N s/rad
    and N m s/rad for damping), ``relative`` it over the roll stiffness (or
    damping) of the TRA, forces times the mount radius.

    Parameters
    ----------
    name : str
        What the condition requires.
    value : float
        Its residual.
    relative : float
        The residual relative to the size of the terms.
    satisfied : bool
        ``relative`` within the tolerance.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> condition = pam.decoupling_conditions(pam.example("park-singh-decoupled"))[0]
    >>> condition.name, condition.satisfied
    ("static stiffness: force x'", True)
    """

    name: str
    value: float
    relative: float
    satisfied: bool


def _tra_frame(direction):
    """The TRA frame: x' along the TRA, y' the global Y made normal to it, z' = x' x y'.

    (When the TRA is along Y, y' is built from the global Z instead.)
    """
    helper = np.array([0.0, 1.0, 0.0]) if abs(direction[1]) < 0.9 else np.array([0.0, 0.0, 1.0])
    second = helper - (helper @ direction) * direction
    second /= np.linalg.norm(second)
    return np.column_stack([direction, second, np.cross(direction, second)])


def decoupling_conditions(system, f_hz=(), tolerance: float = 1e-6) -> list:
    """The TRA decoupling conditions (Jeong & Singh 2000; Park & Singh 2008) for a layout.

    The roll about the TRA is decoupled when a rotation ``q_TRA`` about it is a
    mode of the undamped system: ``K q_TRA = lambda M q_TRA``, i.e. the
    stiffness produces no force and no moment other than the one that balances
    the roll inertia.  In the TRA frame (x' along the TRA, y' the global Y made
    normal to it, z' = x' x y': for a TRA along X, the global axes) the five coupling
    terms (forces along x', y', z' and moments about y', z') of
    ``K q_TRA - lambda M q_TRA`` must vanish; with non-proportional damping the
    same holds for the damping matrix (Park & Singh 2008), and with
    spectrally-varying mounts for the storage stiffness and the damping at
    every frequency of interest.

    Parameters
    ----------
    system : MountingSystem
        The mounting system.
    f_hz : sequence of float
        Frequencies at which to check ``Re K(j w)`` and ``Im K(j w) / w``
        besides the static stiffness.
    tolerance : float
        A condition is satisfied when its relative value is at most this.

    Returns
    -------
    list of Condition

    See Also
    --------
    decoupling_report : the conditions with the axes and the roll purity
    optimise_layout : a layout that meets them

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> conditions = pam.decoupling_conditions(pam.example("park-singh-coupled"))
    >>> len(conditions), [c.name for c in conditions if not c.satisfied][:2]
    (5, ["static stiffness: force y'", "static stiffness: force z'"])
    """
    require_system(system)
    tolerance = real_number("tolerance", tolerance, minimum=0.0)
    frame = _tra_frame(torque_roll_axis(system).direction)
    q = _tra_motion(system)
    M = system.mass_matrix()
    radius = np.sqrt(np.mean([np.sum(np.square(m.location)) for m in system.mounts]))
    matrices = [("static stiffness", system.static_stiffness())]
    for f in f_hz:
        f = real_number("f_hz", f, minimum=0.0, strict=True)
        K = system.stiffness_matrix(f)
        matrices += [(f"storage stiffness at {f:g} Hz", K.real),
                     (f"damping at {f:g} Hz", K.imag / (2 * np.pi * f))]
    names = ["force x'", "force y'", "force z'", "moment y'", "moment z'"]
    conditions = []
    for label, matrix in matrices:
        roll = q @ matrix @ q
        residual = matrix @ q - roll / (q @ M @ q) * (M @ q)
        force, moment = frame.T @ residual[:3], frame.T @ residual[3:]
        values = [force[0], force[1], force[2], moment[1], moment[2]]
        scale = [radius, radius, radius, 1.0, 1.0]
        for name, value, s in zip(names, values, scale):
            relative = abs(value) * s / abs(roll) if roll != 0 else float(value != 0) * np.inf
            conditions.append(Condition(f"{label}: {name}", float(value), float(relative),
                                        bool(relative <= tolerance)))
    return conditions


@dataclass(frozen=True)
class DecouplingReport(Result):
    """Everything ``pt-active-mount tra`` prints.

    Attributes
    ----------
    system_name : str
    tra : Axis
        Torque roll axis (angle to the crank axis).
    elastic_roll : Axis
        Static-deflection roll axis (angle to the TRA).
    axes : ElasticAxes
    energy : ndarray
        Kinetic-energy matrix of all modes (rows modes, columns x..rz).
    frequencies_hz, damping_ratios : ndarray
    kinds : tuple of str
    roll_mode : int
    purity : float
    threshold : float
    decoupled : bool
        ``purity >= threshold``.
    conditions : list of Condition
    response_index : ndarray or None
        `response_decoupling_index` over the band, if one was given.
    band_hz : ndarray or None
    coordinates : tuple of str
        The columns of ``energy`` (``x`` .. ``rz``, then any placed bodies' and
        receiver's coordinates).

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> report = pam.decoupling_report(pam.example("park-singh-decoupled"))
    >>> report.decoupled, report.kinds.count("body")
    (True, 6)
    """

    system_name: str
    tra: Axis
    elastic_roll: Axis
    axes: ElasticAxes
    energy: np.ndarray
    frequencies_hz: np.ndarray
    damping_ratios: np.ndarray
    kinds: tuple
    roll_mode: int
    purity: float
    threshold: float
    decoupled: bool
    conditions: list
    response_index: np.ndarray | None
    band_hz: np.ndarray | None
    coordinates: tuple = DOF_NAMES

    def as_dict(self) -> dict:
        """The JSON form of ``pt-active-mount tra --json``."""
        axis = lambda a: {"direction": a.direction.tolist(), "point": a.point.tolist(),  # noqa
                          "angle_deg": a.angle_deg}
        return {"system": self.system_name, "tra": axis(self.tra),
                "elastic_roll_axis": axis(self.elastic_roll),
                "elastic_centre": self.axes.centre.tolist(), "stiffness": self.axes.stiffness,
                "principal_elastic_axes": self.axes.rotational_axes.T.tolist(),
                "principal_rotational_stiffness": self.axes.rotational_stiffness.tolist(),
                "modes": [{"frequency_hz": float(f), "damping_ratio": float(z), "kind": k,
                           "kinetic_energy": dict(zip(self.coordinates, map(float, e)))}
                          for f, z, k, e in zip(self.frequencies_hz, self.damping_ratios,
                                                self.kinds, self.energy)],
                "roll_mode": self.roll_mode, "purity": self.purity, "threshold": self.threshold,
                "decoupled": self.decoupled,
                "conditions": [{"name": c.name, "value": c.value, "relative": c.relative,
                                "satisfied": c.satisfied} for c in self.conditions],
                "response_index_max": None if self.response_index is None
                else float(np.max(self.response_index))}

    def tables(self) -> tuple:
        """Three `Table` objects: the axes (crank, TRA, elastic roll axis), the roll mode's
        verdict, and the decoupling conditions with their units."""
        vector = lambda v: ", ".join(f"{x + 0.0:+.4f}" for x in v)  # noqa: E731
        millimetres = lambda v: ", ".join(f"{1e3 * x + 0.0:.4g}" for x in v)  # noqa: E731
        axes = Table("the roll axes (directions in the global frame)",
                     ("axis", "direction (X, Y, Z)", "through [mm]", "angle [deg]",
                      "angle from"),
                     (("torque roll axis (TRA)", vector(self.tra.direction), "0, 0, 0 (the CG)",
                       self.tra.angle_deg, "the crank axis"),
                      ("elastic roll axis", vector(self.elastic_roll.direction),
                       millimetres(self.elastic_roll.point), self.elastic_roll.angle_deg,
                       "the TRA"),
                      (f"elastic centre ({self.axes.stiffness})", "-",
                       millimetres(self.axes.centre), None, "")),
                     ("", "", "", ".3f", ""))
        roll = self.roll_mode
        verdict = Table("the roll mode against the threshold",
                        ("roll mode", "f [Hz]", "roll purity", "threshold", "verdict"),
                        ((roll + 1, float(self.frequencies_hz[roll]), self.purity,
                          self.threshold, "DECOUPLED" if self.decoupled else "COUPLED"),),
                        ("d", ".3f", ".6f", "g", ""))

        def unit(name):
            base = "N m" if "moment" in name else "N"
            return f"{base} s/rad" if name.startswith("damping") else f"{base}/rad"
        conditions = Table("decoupling conditions: coupling terms that must vanish",
                           ("condition", "value", "unit", "relative", "satisfied"),
                           tuple((c.name, c.value, unit(c.name), c.relative,
                                  "yes" if c.satisfied else "no") for c in self.conditions),
                           ("", ".4g", "", ".3g", ""))
        return axes, verdict, conditions

    def plot(self, **options):
        """The kinetic-energy distribution of the modes: `plot_energy_matrix`."""
        from ..presentation.model_plots import plot_energy_matrix
        return plot_energy_matrix(self, **options)

    def table(self) -> str:
        """A readable report."""
        fmt = lambda v: "[" + ", ".join(f"{x:+.4f}" for x in v) + "]"  # noqa: E731
        lines = [f"{self.system_name}: torque roll axis {fmt(self.tra.direction)}, "
                 f"{self.tra.angle_deg:.3f} deg from the crank axis",
                 f"elastic roll axis {fmt(self.elastic_roll.direction)} through "
                 f"{fmt(self.elastic_roll.point)} m, {self.elastic_roll.angle_deg:.3f} deg "
                 "from the TRA",
                 f"elastic centre {fmt(self.axes.centre)} m ({self.axes.stiffness}), residual "
                 f"coupling {self.axes.residual_coupling:.3g} m",
                 f"{'#':>2} {'f [Hz]':>8} {'kind':<8}"
                 + "".join(f"{d:>{max(7, len(d) + 1)}}" for d in self.coordinates)]
        for i, (f, k, e) in enumerate(zip(self.frequencies_hz, self.kinds, self.energy), 1):
            mark = "  <- roll" if i - 1 == self.roll_mode else ""
            lines.append(f"{i:>2} {f:8.3f} {k:<8}"
                         + "".join(f"{round(100 * v, 1) + 0.0:{max(7, len(d) + 1)}.1f}"
                                   for v, d in zip(e, self.coordinates)) + mark)
        verdict = "DECOUPLED" if self.decoupled else "COUPLED"
        lines.append(f"roll-mode purity {self.purity:.6f} (threshold {self.threshold:g}): "
                     f"{verdict}")
        failed = [c for c in self.conditions if not c.satisfied]
        lines.append(f"decoupling conditions: {len(self.conditions) - len(failed)} of "
                     f"{len(self.conditions)} satisfied")
        for c in failed:
            lines.append(f"  violated: {c.name} = {c.value:.4g} (relative {c.relative:.3g})")
        if self.response_index is not None:
            lines.append(f"response index over {self.band_hz[0]:g}-{self.band_hz[-1]:g} Hz: "
                         f"max {np.max(self.response_index):.3g}")
        return "\n".join(lines)


def decoupling_report(system, threshold: float = 0.95, band_hz=None, f_hz=(),
                      tolerance: float = 1e-6, stiffness_frequency_hz=None) -> DecouplingReport:
    """Axes, the energy matrix, roll purity, verdict, conditions and response index in one go.

    Parameters
    ----------
    system : MountingSystem
        The mounting system.
    threshold : float
        The roll mode counts as decoupled when its purity is at least this.
    band_hz : array_like, optional
        Frequencies for the response-based index.
    f_hz, tolerance
        Passed to `decoupling_conditions`.
    stiffness_frequency_hz : float, optional
        Frequency for the elastic axes (default static stiffness).

    Returns
    -------
    DecouplingReport
        The TRA, the elastic roll axis, the energy matrix of the modes, the roll purity and
        verdict against ``threshold``, the conditions and (with ``f_hz``) the response index.

    See Also
    --------
    torque_roll_axis : the TRA alone
    decoupling_conditions : the conditions alone
    optimise_layout : a layout that decouples

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> pam.decoupling_report(pam.example("park-singh-decoupled")).decoupled
    True
    >>> pam.decoupling_report(pam.example("park-singh-coupled"), threshold=0.99).decoupled
    False
    """
    require_system(system)
    threshold = real_number("threshold", threshold, minimum=0.0)
    if threshold > 1.0:
        raise ModelError(f"threshold = {threshold!r}: a purity is at most 1")
    modes = complex_modes(system)
    roll, purity = roll_purity(system, modes)
    index = band = None
    if band_hz is not None:
        band = np.asarray(band_hz, dtype=float)
        index = response_decoupling_index(system, band)
    return DecouplingReport(system.name, torque_roll_axis(system),
                            elastic_roll_axis(system, stiffness_frequency_hz),
                            elastic_axes(system, stiffness_frequency_hz), modes.kinetic_energy,
                            modes.frequencies_hz, modes.damping_ratios,
                            tuple(m.kind for m in modes), roll, purity, threshold,
                            purity >= threshold,
                            decoupling_conditions(system, f_hz, tolerance), index, band,
                            modes.coordinates)
