"""Which mount to make active: every candidate (mount, axis), and pairs, ranked by what an
optimal, stroke-limited actuator there buys against the targets over an engine run.

A candidate actuator at element ``j`` adds ``K_TA(s) x_A`` to that element's force
(``F_T = K_TP c + K_TA x_A``, Eq. 4).  By default ``K_TA = K_TP``: the actuator moves the
element's far end along its axis by ``x_A`` (a displacement actuator in series with the
element at its base), which is exactly base motion ``x_b = e_j x_A`` of that mount (the
other elements of the mount are orthogonal to ``e_j`` and feel nothing).  So one
frequency response with the base inputs ``xb_<mount>_<x|y|z>`` of every candidate mount
gives the actuator's effect for all candidates at once, ``H_j = sum_g e_j,g H_xb,g``,
scaled by ``K_TA / K_TP`` for another actuator.  The optimal commands under the stroke
limit are then solved for every candidate and speed in one batched call: in closed form for
one target (the actuators reach a disk around 0), by `pt_active_mount.core.disk_least_squares`
for several (exact).

Over the run the targets' energy with the actuator against without it is the reduction
(dB, capped at 120 dB: a cancellation); the *coupling* is the level of the most moving other
CG motion with the actuator, dB re the largest motion of its kind without it (a symmetric
layout's passive bounce is round-off, and a ratio to it would be too).  Candidates sit on the rigid ground (base ports exist
for grounded mounts only).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field

import control
import numpy as np

from ..analyses.actuator import REDUCTION_CAP_DB
from ..analyses.engine import engine_order
from ..analyses.frequency import frf
from ..core.least_squares import disk_least_squares
from ..errors import ModelError, ModelTypeError
from ..model.body import AXES
from ..model.system import require_system
from ..results import Result, Table
from ..validation import engine_speeds, name_selection, real_number

__all__ = ["place_actuators", "ActuatorPlacement"]

#: The CG motions the coupling is judged on.
_MOTIONS = ("x", "y", "z", "rx", "ry", "rz")


@dataclass(frozen=True)
class ActuatorPlacement(Result):
    """Candidate actuator locations ranked by the reduction they achieve over an engine run.

    Attributes
    ----------
    candidates : tuple of tuple of str
        Each candidate: one element label (``"m2_z"``), or two for a pair.
    reduction_db : ndarray
        Per candidate: the targets' energy over the run without against with the optimal
        stroke-limited actuator, dB (positive: quieter), at most ``REDUCTION_CAP_DB``
        (cancelled: beyond it the number is round-off).
    coupling_db : ndarray
        Per candidate: the level of the most moving other CG motion over the run with the
        actuator, dB re the largest motion of its kind (translation, rotation) without it
        (0 dB: it moves as much as the largest passive one); ``coupled`` names it.
    coupled : tuple of str
    peak_stroke : ndarray
        Per candidate: the largest command over the run, m (the largest actuator's for a pair).
    at_limit : ndarray
        Per candidate: the fraction of speeds and orders where a command is at the limit.
    rpm : ndarray
    orders : dict
        Order -> torque amplitude, N m.
    targets : tuple of str
    stroke_limit : float
        m.
    commands : ndarray
        ``(candidates, points, actuators)``: the optimal commands, m (complex, phase against
        the torque), points ordered order by order, then rpm.
    others : tuple of str
        The CG motions that are not targets.
    other_levels_db : ndarray
        ``(candidates, others)``: each one's level over the run with the actuator, dB re the
        largest passive motion of its kind (``coupling_db`` is the largest).
    system : MountingSystem

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> ranking = pam.place_actuators(pam.example("park-singh-passive"), [900, 1800, 3000])
    >>> ranking.best()
    ('m1_z',)
    """

    candidates: tuple
    reduction_db: np.ndarray
    coupling_db: np.ndarray
    coupled: tuple
    peak_stroke: np.ndarray
    at_limit: np.ndarray
    rpm: np.ndarray
    orders: dict
    targets: tuple
    stroke_limit: float
    commands: np.ndarray
    others: tuple = ()
    other_levels_db: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    actuator: str = "base motion (K_TA = K_TP)"
    system: object = field(default=None, repr=False, compare=False)

    def __post_init__(self):
        for name in ("reduction_db", "coupling_db", "peak_stroke", "at_limit", "rpm",
                     "commands", "other_levels_db"):
            value = np.array(getattr(self, name))
            value.flags.writeable = False
            object.__setattr__(self, name, value)
        object.__setattr__(self, "orders", dict(self.orders))

    def order(self) -> np.ndarray:
        """Candidate indices best first: by reduction, then by the smaller peak stroke."""
        return np.lexsort((self.peak_stroke, -self.reduction_db))

    def best(self) -> tuple:
        """The best candidate (`order`)."""
        return self.candidates[int(self.order()[0])]

    def tables(self) -> tuple:
        order = self.order()
        rows = tuple((k + 1, " + ".join(self.candidates[i]),
                      "cancelled" if self.reduction_db[i] >= REDUCTION_CAP_DB else
                      f"{self.reduction_db[i]:.2f}",
                      f"{self.coupled[i]} {self.coupling_db[i]:+.1f}",
                      1e3 * float(self.peak_stroke[i]), 100 * float(self.at_limit[i]))
                     for k, i in enumerate(order))
        orders = ", ".join(f"{o:g} ({t:g} N m)" for o, t in self.orders.items())
        return (Table(f"actuator placement against {', '.join(self.targets)}: "
                      f"{self.rpm.min():.0f}-{self.rpm.max():.0f} rpm, orders {orders}, "
                      f"stroke limit {1e3 * self.stroke_limit:g} mm, actuator: {self.actuator}",
                      ("rank", "candidate", "reduction [dB]",
                       "worst other motion [dB re largest passive of its kind]",
                       "peak stroke [mm]", "at limit [%]"),
                      rows, ("d", "s", "s", "s", ".3f", ".0f")),)

    def table(self) -> str:
        return self.tables()[0].text()

    def as_dict(self) -> dict:
        return {"targets": list(self.targets), "rpm": self.rpm.tolist(),
                "orders": {f"{o:g}": t for o, t in self.orders.items()},
                "stroke_limit": self.stroke_limit,
                "ranking": [{"candidate": list(self.candidates[i]),
                             "reduction_db": float(self.reduction_db[i]),
                             "coupling_db": float(self.coupling_db[i]),
                             "coupled": self.coupled[i],
                             "peak_stroke": float(self.peak_stroke[i]),
                             "at_limit": float(self.at_limit[i])}
                            for i in self.order()]}

    def plot(self, **options):
        """Reduction and coupling per candidate (`plot_placement`)."""
        from ..presentation.tpa_plots import plot_placement
        return plot_placement(self, **options)


def _orders(orders, cylinders, strokes) -> dict:
    if orders is None:
        return {engine_order(cylinders, strokes): 100.0}
    if not isinstance(orders, dict) or not orders:
        raise ModelTypeError(f"orders = {orders!r:.60}: must be a dict order -> torque "
                             "amplitude, N m ({2.0: 100.0})")
    return {real_number("orders key", o, minimum=0.0, strict=True):
            real_number(f"orders[{o!r}]", t, minimum=0.0, strict=True, unit="N*m")
            for o, t in orders.items()}


def _candidates(system, candidates) -> tuple:
    grounded = set(system.grounded_mounts)
    slots = {slot.label: slot for slot in system.element_slots()}
    usable = [label for label, slot in slots.items() if slot.mount.name in grounded
              and slot.element.has_transfer_function]
    chosen = name_selection("candidates", candidates, tuple(slots), tuple(usable), "elements")
    for label in chosen:
        if slots[label].mount.name not in grounded:
            raise ModelError(f"candidates: {label!r} sits on {system.receiver.name!r}, not on "
                             "the ground; a placement candidate must be on a grounded mount")
        if not slots[label].element.has_transfer_function:
            raise ModelError(f"candidates: {label!r} is a measured table without K(s); give "
                             "its mount a transfer-function element")
    return tuple(slots[label] for label in chosen)


def _one_target(a, b, limit):
    """The stroke-limited optimum for one target, exactly: ``min |b + a . x|``, ``|x_i| <= R``.

    The actuators reach the disk of radius ``R sum |a_i|`` (a Minkowski sum of disks), so the
    target's residual is ``b`` moved towards 0 by at most that; where it can be cancelled in
    many ways (two actuators, one target) the commands are the least-norm split, or every
    actuator at the same fraction of its limit where the least-norm split passes one.
    """
    size = np.abs(a)                                                   # (n, k)
    reach = limit * size.sum(axis=1)
    magnitude = np.abs(b)
    moved = np.minimum(magnitude, reach)                               # |a . x| used
    with np.errstate(invalid="ignore", divide="ignore"):
        direction = np.where(magnitude > 0, -b / magnitude, 0.0)       # the phase of a . x
        phase = np.where(size > 0, a.conj() / size, 0.0)
        least = moved[:, None] * size / np.sum(size ** 2, axis=1, keepdims=True)
        share = np.where(reach[:, None] > 0, limit * moved[:, None] / reach[:, None], 0.0)
    least = np.nan_to_num(least)
    s = np.where(np.all(least <= limit * (1 + 1e-12), axis=1, keepdims=True), least, share)
    X = phase * direction[:, None] * s
    return X, np.isclose(np.abs(X), limit, rtol=1e-9) & (magnitude >= reach)[:, None]


def place_actuators(system, rpm, *, orders=None, cylinders: int = 4, strokes: int = 4,
                    targets=None, weights=None, stroke_limit: float = 1e-3, candidates=None,
                    pairs: bool = False, actuator=None,
                    method: str = "direct") -> ActuatorPlacement:
    """Rank every candidate actuator location by the reduction it achieves over an engine run.

    Parameters
    ----------
    system : MountingSystem
    rpm : array_like
        Engine speeds, rev/min (> 0).
    orders : dict, optional
        Order -> torque amplitude, N m; default the firing order of ``cylinders`` and
        ``strokes`` at 100 N m.
    cylinders, strokes : int
        The engine (for the default order).
    targets : sequence of str, optional
        Outputs to quieten (default the roll, `MountingSystem.roll_dof`).
    weights : sequence of float, optional
        Per target (default 1).
    stroke_limit : float
        The actuator's stroke limit, m (default 1e-3).
    candidates : sequence of str, optional
        Element labels (``"m2_z"``); default every element of a grounded mount with K(s).
    pairs : bool
        Rank every pair of candidates too (two actuators, each within the limit).
    actuator : control.TransferFunction, optional
        ``K_TA(s)``, force per actuator displacement (N/m), the same for every candidate;
        default the element's own ``K_TP(s)`` (the actuator moves the element's base).
    method : {"direct", "modal", "state-space"}
        The frequency-response method.

    Returns
    -------
    ActuatorPlacement

    See Also
    --------
    design_actuator : the commands of one chosen actuator
    path_contributions : which path carries the vibration

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> ranking = pam.place_actuators(pam.example("park-singh-passive"), [900, 3000],
    ...                               pairs=True)
    >>> len(ranking.candidates), ranking.best()
    (78, ('m1_z', 'm2_z'))
    """
    system = require_system(system)
    speeds = engine_speeds(rpm)
    orders = _orders(orders, cylinders, strokes)
    targets = name_selection("targets", targets, system.output_names, (system.roll_dof,),
                             "outputs")
    w = np.ones(len(targets)) if weights is None else np.asarray(
        [real_number(f"weights[{k}]", v, minimum=0.0) for k, v in enumerate(weights)])
    if w.shape != (len(targets),):
        raise ModelError(f"weights: {w.size} values for {len(targets)} targets")
    limit = real_number("stroke_limit", stroke_limit, minimum=0.0, strict=True, unit="m")
    slots = _candidates(system, candidates)
    if actuator is not None and not (isinstance(actuator, control.TransferFunction) and
                                     actuator.ninputs == actuator.noutputs == 1):
        raise ModelTypeError(f"actuator = {actuator!r:.60}: must be a SISO "
                             "control.TransferFunction K_TA(s), N/m")
    f = np.concatenate([o * speeds / 60.0 for o in orders])
    T = np.concatenate([np.full(speeds.size, t) for t in orders.values()])
    mounts = list(dict.fromkeys(slot.mount.name for slot in slots))
    inputs = ["T"] + [f"xb_{m}_{a}" for m in mounts for a in AXES]
    outputs = list(dict.fromkeys(list(targets) + list(_MOTIONS)))
    H = np.moveaxis(np.asarray(frf(system, f, inputs, outputs, method).frdata), 2, 0)
    s = 2j * np.pi * f
    columns = []                                                 # per candidate: (F, outputs)
    for slot in slots:
        k = 1 + 3 * mounts.index(slot.mount.name)
        e = np.asarray(slot.mount.rotation)[:, AXES.index(slot.axis)]
        effect = H[:, :, k:k + 3] @ e
        if actuator is not None:
            effect = effect * (np.asarray(actuator(s)).ravel() /
                               slot.element.laplace_stiffness(s))[:, None]
        columns.append(effect)
    effect = np.stack(columns, axis=2)                          # (F, outputs, candidates)
    sets = [(j,) for j in range(len(slots))]
    if pairs:
        sets += list(itertools.combinations(range(len(slots)), 2))
    rows = [outputs.index(t) for t in targets]
    root = np.sqrt(w)
    passive = T[:, None] * H[:, :, 0]                            # (F, outputs)
    reduction, coupling, coupled, peak, at_limit, commands = [], [], [], [], [], []
    levels = []
    for size in (1, 2):
        chosen = [c for c in sets if len(c) == size]
        if not chosen:
            continue
        A = effect[:, :, chosen]                                 # (F, outputs, C, size)
        A = np.moveaxis(A, 2, 0)                                 # (C, F, outputs, size)
        n, F = len(chosen), f.size
        M = (root[None, None, :, None] * A[:, :, rows]).reshape(n * F, len(rows), size)
        b = np.broadcast_to(root * passive[:, rows], (n, F, len(rows))).reshape(n * F, -1)
        if len(rows) == 1:
            X, limited = _one_target(M[:, 0], b[:, 0], limit)
        else:
            X, limited = disk_least_squares(M, b, np.full(size, limit))
        X, limited = X.reshape(n, F, size), limited.reshape(n, F, size)
        residual = passive[None] + np.einsum("cfoa,cfa->cfo", A, X)
        before = np.sum(np.abs(passive[:, rows]) ** 2 * w)
        after = np.sum(np.abs(residual[:, :, rows]) ** 2 * w, axis=(1, 2))
        with np.errstate(divide="ignore"):
            reduction += list(np.minimum(10 * np.log10(before / after), REDUCTION_CAP_DB))
        others = [outputs.index(m) for m in _MOTIONS if m not in targets]
        if others:
            # each other motion's level over the run against the largest passive motion of
            # its kind (translation, rotation): a motion at round-off without the actuator
            # gives no ratio to itself
            energy = np.sum(np.abs(passive) ** 2, axis=0)
            kinds = [[outputs.index(m) for m in _MOTIONS[:3]],
                     [outputs.index(m) for m in _MOTIONS[3:]]]
            reference = np.array([energy[kinds[0]].max() if k in kinds[0] else
                                  energy[kinds[1]].max() for k in others])
            with np.errstate(divide="ignore"):
                level = 10 * np.log10(np.sum(np.abs(residual[:, :, others]) ** 2, axis=1) /
                                      reference)
            levels.append(np.maximum(level, -REDUCTION_CAP_DB))
            worst = np.argmax(level, axis=1)                    # (C,)
            coupling += list(np.maximum(level[np.arange(n), worst], -REDUCTION_CAP_DB))
            coupled += [outputs[others[k]] for k in worst]
        else:
            levels.append(np.zeros((n, 0)))
            coupling += [float("nan")] * n
            coupled += ["-"] * n
        peak += list(np.abs(X).max(axis=(1, 2)))
        at_limit += list(limited.any(axis=2).mean(axis=1))
        commands += [np.pad(X[c], ((0, 0), (0, 2 - size))) for c in range(n)]
    labels = tuple(tuple(slots[j].label for j in c) for c in
                   [c for c in sets if len(c) == 1] + [c for c in sets if len(c) == 2])
    others = tuple(m for m in _MOTIONS if m not in targets)
    return ActuatorPlacement(labels, np.array(reduction), np.array(coupling), tuple(coupled),
                             np.array(peak), np.array(at_limit), speeds, orders, targets,
                             limit, np.array(commands), others, np.concatenate(levels),
                             "base motion (K_TA = K_TP)" if actuator is None else
                             "K_TA(s) given", system)
