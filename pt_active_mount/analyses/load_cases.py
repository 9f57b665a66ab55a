"""Load cases: the nonlinear static equilibrium on force-deflection curves, and the dynamic
model linearised at each operating point.

Each element with a curve (`SnubberCurve`, `ForceDeflectionTable`) carries
``F(c)``; the others carry ``K(0) c``.  With the compression ``c = -G q`` of
every element, the body is in equilibrium when

``r(q) = f + sum_j G_j^T F_j(-G_j q) = 0``,   ``dr/dq = -sum_j G_j^T k_j(c_j) G_j``,

solved from the linear solution by ``scipy.optimize.root`` with that Jacobian
(and a damped Newton iteration if it stalls) to a residual below ``1e-9`` of the
applied load.  At the solution, each element's tangent rate ``k_j`` becomes its
static rate in the case's dynamic model (`LoadCaseResult.system`): a rubber
element's ``k`` is replaced by it, any other element is scaled by
``k_j / K(0)`` (`scale_element`), and an amplitude/preload table gets the
case's amplitude (`LoadCase.amplitude`) and the element's force as its
operating point.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
from scipy import optimize

from ..elements.analytic import Rubber
from ..elements.static_curves import StaticCurve
from ..elements.tables import AmplitudeDependentStiffness
from ..errors import ModelError, ModelTypeError
from ..model.body import DOF_NAMES
from ..model.parameters import scale_element
from ..model.system import require_system
from ..results import Result
from ..validation import real_number, real_vector
from .modes import complex_modes
from .statics import _STANDARD_GRAVITY, _displacement_text

__all__ = ["LoadCase", "LoadCaseResult", "LoadCaseStudy", "solve_load_cases"]

#: The largest equilibrium residual accepted, relative to the applied load.
_RESIDUAL_TOLERANCE = 1e-9


@dataclass(frozen=True)
class LoadCase:
    """One static load case: gravity, mean torque, vehicle accelerations and extra loads.

    Parameters
    ----------
    name : str
    gravity_g : sequence of 3 floats
        Gravity in g along global X, Y, Z (default ``(0, 0, -1)``).
    torque : float
        Mean engine torque about the crank axis, N m.
    gear_ratio : float, optional
        The powertrain carries ``gear_ratio * torque`` (the gearbox reaction).
    acceleration_g : sequence of 3 floats
        Vehicle acceleration in g (braking is negative X): the powertrain feels
        the inertial load ``-m a``.
    force, moment : sequence of 3 floats
        Extra force (N) and moment (N m) at the CG, global frame.
    amplitude : float, optional
        The vibration amplitude of this case (m): the operating amplitude of every
        `AmplitudeDependentStiffness` in the case's dynamic model.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> case = pam.LoadCase("braking", acceleration_g=(-0.8, 0.0, 0.0))
    >>> case.load(pam.example("park-singh-passive"))[:3].round(1).tolist()
    [788.5, 0.0, -985.6]
    """

    name: str
    gravity_g: tuple = (0.0, 0.0, -1.0)
    torque: float = 0.0
    gear_ratio: float | None = None
    acceleration_g: tuple = (0.0, 0.0, 0.0)
    force: tuple = (0.0, 0.0, 0.0)
    moment: tuple = (0.0, 0.0, 0.0)
    amplitude: float | None = None

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name.strip():
            raise ModelTypeError(f"load case name = {self.name!r}: must be a non-empty string")
        for field in ("gravity_g", "acceleration_g", "force", "moment"):
            object.__setattr__(self, field, real_vector(f"{self.name}: {field}",
                                                        getattr(self, field), 3))
        object.__setattr__(self, "torque", real_number(f"{self.name}: torque",
                                                          self.torque))
        if self.gear_ratio is not None:
            object.__setattr__(self, "gear_ratio", real_number(
                f"{self.name}: gear_ratio", self.gear_ratio, minimum=0.0, strict=True))
        if self.amplitude is not None:
            object.__setattr__(self, "amplitude", real_number(
                f"{self.name}: amplitude", self.amplitude, minimum=0.0, strict=True))

    def load(self, system) -> np.ndarray:
        """The generalised static load at the CG (N, N m), global frame."""
        mass = system.body.mass
        f = np.zeros(6)
        f[:3] = mass * _STANDARD_GRAVITY * (np.array(self.gravity_g)
                                           - np.array(self.acceleration_g))
        f[:3] += self.force
        torque = self.torque * (self.gear_ratio if self.gear_ratio is not None else 1.0)
        f[3:] = torque * np.array(system.crank_axis) + np.array(self.moment)
        return f


@dataclass(frozen=True)
class LoadCaseResult(Result):
    """The equilibrium of one load case and the dynamic model at it.

    Attributes
    ----------
    case : LoadCase
    displacement : ndarray, shape (6,)
        CG translations (m) and rotations (rad).
    load : ndarray, shape (6,)
    elements : tuple of str
    deflection, force, tangent_rate : ndarray
        Per element: compression (m), static force (N), ``dF/dc`` (N/m).
    contact : ndarray of bool
        Per element: a snubber (or a table's end) is engaged.
    residual : float
        ``|r(q)| / |f|`` at the solution.
    iterations : int
    tangent_stiffness : ndarray, shape (6, 6)
        ``sum_j G_j^T k_j G_j`` at the operating point.
    system : MountingSystem
        The dynamic model linearised at this operating point.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> study = pam.solve_load_cases(pam.example("park-singh-passive"), [pam.LoadCase("curb")])
    >>> result = study.results[0]
    >>> round(float(1e3 * result.displacement[2]), 4), result.residual < 1e-9
    (-0.88, True)
    """

    case: LoadCase
    displacement: np.ndarray
    load: np.ndarray
    elements: tuple
    deflection: np.ndarray
    force: np.ndarray
    tangent_rate: np.ndarray
    contact: np.ndarray
    residual: float
    iterations: int
    tangent_stiffness: np.ndarray
    system: object

    def table(self) -> str:
        """CG displacement, then each element's deflection, force, rate and contact."""
        lines = [f"load case {self.case.name!r}: CG " + _displacement_text(self.displacement),
            f"{'element':<10} {'deflection [mm]':>16} {'force [N]':>11} {'rate [N/mm]':>12} "
            f"{'contact':>8}"]
        for name, c, F, k, hit in zip(self.elements, self.deflection, self.force,
                                      self.tangent_rate, self.contact):
            lines.append(f"{name:<10} {round(1e3 * c, 4) + 0.0:16.4f} {round(F, 2) + 0.0:11.2f} "
                         f"{k / 1e3:12.2f} {'yes' if hit else '':>8}")
        lines.append(f"equilibrium residual {self.residual:.1e} of the load after "
                     f"{self.iterations} iterations")
        return "\n".join(lines)

    def plot(self, **options):
        """Deflection and force of every element: `plot_static`."""
        from ..presentation.model_plots import plot_static
        return plot_static(self, **options)

    def as_dict(self) -> dict:
        """The JSON form of one case of ``pt-active-mount static --cases``."""
        return {"case": self.case.name,
                "displacement": dict(zip(DOF_NAMES, map(float, self.displacement))),
                "elements": {name: {"deflection": float(c), "force": float(F),
                                    "rate": float(k), "contact": bool(hit)}
                             for name, c, F, k, hit in zip(self.elements, self.deflection,
                                                           self.force, self.tangent_rate,
                                                           self.contact)},
                "residual": self.residual, "iterations": self.iterations,
                "body_modes_hz": [float(f) for f in self.body_modes_hz()]}

    def body_modes_hz(self) -> np.ndarray:
        """Natural frequencies of the body modes of the case's dynamic model, Hz."""
        if not self.system.assembly().has_transfer_functions:
            return np.zeros(0)
        modes = complex_modes(self.system)
        return np.array([m.frequency_hz for m in modes if m.kind == "body"])


@dataclass(frozen=True)
class LoadCaseStudy(Result):
    """Every load case of a system: their results in order.

    Attributes
    ----------
    system_name : str
    results : tuple of LoadCaseResult

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> study = pam.solve_load_cases(pam.example("park-singh-passive"),
    ...                              [pam.LoadCase("curb"), pam.LoadCase("bump", (0, 0, -3))])
    >>> round(float(study["bump"].displacement[2] / study["curb"].displacement[2]), 12)
    3.0
    """

    system_name: str
    results: tuple

    def __getitem__(self, name: str) -> LoadCaseResult:
        for result in self.results:
            if result.case.name == name:
                return result
        raise ModelError(f"load case {name!r}: unknown; the cases are "
                         f"{[r.case.name for r in self.results]}")

    def table(self) -> str:
        """One block per case, then the body modes of each case's linearised model."""
        blocks = [result.table() for result in self.results]
        lines = [f"{'case':<20} {'contacts':>8}  body modes [Hz]"]
        for result in self.results:
            modes = ", ".join(f"{f:.2f}" for f in result.body_modes_hz())
            lines.append(f"{result.case.name[:20]:<20} {int(result.contact.sum()):8d}  {modes}")
        return "\n\n".join(blocks + ["\n".join(lines)])

    def plot(self, **options):
        """The first case's deflections and forces: `plot_static`."""
        return self.results[0].plot(**options)

    def as_dict(self) -> dict:
        """The JSON form of ``pt-active-mount static --cases``."""
        return {"system": self.system_name, "cases": [r.as_dict() for r in self.results]}


def _curves(system, curves) -> list:
    labels = [slot.label for slot in system.element_slots()]
    if curves is None:
        return [None] * len(labels)
    if not isinstance(curves, dict):
        raise ModelTypeError(f"curves = {curves!r}: must be a dict element label -> curve")
    for label, curve in curves.items():
        if label not in labels:
            raise ModelError(f"curves[{label!r}]: no such element; the elements are {labels}")
        if not isinstance(curve, StaticCurve):
            raise ModelTypeError(f"curves[{label!r}] = {curve!r}: must be a SnubberCurve or "
                                 "ForceDeflectionTable")
    return [curves.get(label) for label in labels]


def _equilibrium(G, statics, curves, load):
    """``q`` with ``f + sum G^T F(-G q) = 0``; returns q, deflections, forces, rates, it, res."""
    def parts(q):
        c = -G @ q
        F = statics * c
        k = statics.copy()
        for j, curve in enumerate(curves):
            if curve is not None:
                F[j], k[j] = curve.force(c[j]), curve.rate(c[j])
        return c, F, k

    def residual(q):
        _, F, k = parts(q)
        return load + G.T @ F, -(G.T * k) @ G

    scale = max(np.linalg.norm(load), 1e-300)
    q = np.linalg.solve((G.T * statics) @ G, load)  # the linear solution
    result = optimize.root(residual, q, jac=True, method="hybr", options={"xtol": 1e-14})
    q, iterations = result.x, int(result.nfev)
    r, J = residual(q)
    for _ in range(100):  # a damped Newton finish (kinks of snubber curves can stall hybr)
        if np.linalg.norm(r) <= _RESIDUAL_TOLERANCE * scale:
            break
        step = np.linalg.lstsq(J, -r, rcond=None)[0]
        t = 1.0
        while t > 1e-6:
            trial = residual(q + t * step)
            if np.linalg.norm(trial[0]) < np.linalg.norm(r):
                break
            t /= 2
        q = q + t * step
        r, J = residual(q)
        iterations += 1
    c, F, k = parts(q)
    return q, c, F, k, iterations, float(np.linalg.norm(r) / scale)


def _operating_element(element, rate, force, amplitude=None):
    """The element of the dynamic model at an operating point: its static rate set to ``rate``.

    An amplitude/preload table takes the case's amplitude and its own force as preload.
    """
    if isinstance(element, AmplitudeDependentStiffness):
        element = element.with_operating_point(
            amplitude=amplitude,
            preload=float(force) if element.preloads is not None else None)
    static = element.static_stiffness
    if static is None or static <= 0:
        return element
    if rate <= 0:
        raise ModelError(f"element {element!r}: its tangent rate at the operating point is "
                         f"{rate:g} N/m; a dynamic model needs a positive rate")
    if isinstance(element, Rubber):
        return dataclasses.replace(element, k=float(rate))
    if np.isclose(rate, static, rtol=1e-15, atol=0.0):
        return element
    return scale_element(element, rate / static)


def solve_load_cases(system, cases, curves=None) -> LoadCaseStudy:
    """Nonlinear static equilibrium of each load case, and the dynamic model at each.

    Parameters
    ----------
    system : MountingSystem
    cases : sequence of LoadCase
    curves : dict, optional
        ``{element label: SnubberCurve or ForceDeflectionTable}`` (labels as
        ``m1_z``); elements without a curve are linear with their K(0).

    Returns
    -------
    LoadCaseStudy

    See Also
    --------
    static_analysis : linear statics under gravity
    read_load_cases : cases and curves from a file

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> curves = {f"m{i}_z": pam.SnubberCurve(280e3, gap_compression=0.5e-3, snubber_rate=2e6)
    ...           for i in range(1, 5)}
    >>> study = pam.solve_load_cases(pam.example("park-singh-passive"),
    ...                              [pam.LoadCase("curb"), pam.LoadCase("bump", (0, 0, -3))],
    ...                              curves)
    >>> [int(r.contact.sum()) for r in study.results]
    [4, 4]
    """
    require_system(system)
    if isinstance(cases, LoadCase) or not isinstance(cases, (list, tuple)) or not cases or \
            not all(isinstance(c, LoadCase) for c in cases):
        raise ModelTypeError(f"cases = {cases!r}: must be a non-empty sequence of LoadCase")
    names = [c.name for c in cases]
    if len(set(names)) != len(names):
        raise ModelError(f"cases: names {names} must be unique")
    if len(system.coordinate_names) > 6 or system.receiver is not None:
        raise ModelError(f"solve_load_cases(): system {system.name!r} has "
                         f"{'a receiver' if system.receiver is not None else 'several bodies'}; "
                         "the nonlinear load cases solve one body on the rigid ground (use "
                         "static_analysis() for the linear statics of the whole system)")
    element_curves = _curves(system, curves)
    slots = system.element_slots()
    G = system.element_kinematics()
    statics = np.array([s.static_stiffness()[0] for s in system.assembly().slots], dtype=float)
    results = []
    for case in cases:
        load = case.load(system)
        q, c, F, k, iterations, residual = _equilibrium(G, statics, element_curves, load)
        if residual > _RESIDUAL_TOLERANCE:
            raise ModelError(f"load case {case.name!r}: no equilibrium found (residual "
                             f"{residual:.2e} of the load); the curves may not carry it")
        contact = np.array([bool(curve.in_contact(cj)) if curve is not None else False
                            for curve, cj in zip(element_curves, c)])
        mounts = []
        for mount in system.mounts:
            changes = {}
            for slot, rate, force in zip(slots, k, F):
                if slot.mount.name == mount.name:
                    changes[slot.axis] = _operating_element(slot.element, rate, force,
                                                            case.amplitude)
            mounts.append(dataclasses.replace(mount, **changes))
        linearised = system.replace(mounts=mounts, name=f"{system.name} @ {case.name}")
        results.append(LoadCaseResult(case, q, load, tuple(s.label for s in slots), c, F, k,
                                      contact, residual, iterations, (G.T * k) @ G,
                                      linearised))
    return LoadCaseStudy(system.name, tuple(results))
