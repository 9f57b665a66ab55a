"""Built-in systems: the paper's focalized four-mount powertrain (Fig. 6), its variants, and a
transverse engine with a torque rod.

Mounts ``m1``..``m4`` are the paper's locations #1..#4.  Mass 100.5 kg,
inertia diag(1.65, 2.43, 2.54) kg m^2; rubber k_a = 280 N/mm, L_k = 2.5,
c_a = 30 N s/m, L_c = 2.5; the active mount's coefficients as printed, with
m_r = c_r = 0 (the paper's A_d is A_A).
"""

from __future__ import annotations

from ..elements.analytic import Rubber
from ..elements.hydraulic import ActiveHydraulicCoefficients, HydraulicCoefficients
from ..errors import ModelError
from ..model.body import RigidBody
from ..model.engine import Engine
from ..model.mounts import Mount, rubber_mount
from ..model.system import MountingSystem

__all__ = ["example", "example_names"]

_MM = 1e-3
_K_A, _C_A, _L_K, _L_C = 280e3, 30.0, 2.5, 2.5
_ALPHA = (16.2, 103.0, 2590.0)
_BETA = (2.12e-7, 1.36e-6, 8.18e-4)
_A_R, _A_A, _K_R = 4123e-6, 1662e-6, 127.4e3
_XY = ((318, -198), (318, 198), (-318, -198), (-318, 198))


def _body() -> RigidBody:
    return RigidBody(100.5, [[1.65, 0.0, 0.0], [0.0, 2.43, 0.0], [0.0, 0.0, 2.54]])


def _location(i: int, z_mm: float) -> tuple:
    x, y = _XY[i]
    return (x * _MM, y * _MM, z_mm * _MM)


def _fluid_mount(name, location, active: bool, angles_deg=(0.0, 0.0, 0.0)) -> Mount:
    """A hydraulic mount on local z with the paper's K_TP, rubber shear on x and y."""
    shear = Rubber(_K_A / _L_K, _C_A / _L_C)
    if active:
        z = ActiveHydraulicCoefficients(_ALPHA, _BETA, A_r=_A_R, A_A=_A_A, k_r=_K_R)
    else:
        z = HydraulicCoefficients(_ALPHA, _BETA, A_r=_A_R, k_r=_K_R)
    return Mount(name, location, x=shear, y=shear, z=z, angles_deg=angles_deg)


def _rubber(i: int, z_mm: float) -> Mount:
    return rubber_mount(f"m{i + 1}", _location(i, z_mm), _K_A, _C_A, _L_K, _L_C)


def _passive():
    return [_rubber(i, -94) for i in range(4)]


def _active():
    return [_fluid_mount("m1", _location(0, -94), True)] + [_rubber(i, -94) for i in (1, 2, 3)]


def _decoupled(m1_z_mm=0.0, m1_angles=(0.0, 0.0, 0.0)):
    return [_fluid_mount("m1", _location(0, m1_z_mm), True, m1_angles),
            _fluid_mount("m2", _location(1, 0.0), False), _rubber(2, 0.0), _rubber(3, 0.0)]


def _paper(mounts):
    """A builder of a system on the paper's body from a builder of its mounts."""
    return lambda name, description: MountingSystem(_body(), mounts(), name=name,
                                                    description=description)


def _transverse(name, description) -> MountingSystem:
    """A transverse four-cylinder on a pendulum layout: two mounts high on the crank axis's
    ends and a torque rod low at the rear that takes the roll (crank along global Y)."""
    body = RigidBody(160.0, [[7.5, 0.0, 0.0], [0.0, 5.0, 0.0], [0.0, 0.0, 6.5]])
    active = ActiveHydraulicCoefficients(_ALPHA, _BETA, A_r=_A_R, A_A=_A_A, k_r=_K_R)
    shear = Rubber(250e3, 60.0)
    mounts = [Mount("engine", (0.05, -0.35, 0.15), x=shear, y=Rubber(200e3, 50.0), z=active),
              Mount("gearbox", (0.0, 0.40, 0.12), x=shear, y=Rubber(200e3, 50.0),
                    z=Rubber(400e3, 80.0)),
              # a link: one element along its axis, pulled or pushed by the torque
              Mount("rod", (-0.25, 0.0, -0.20), x=Rubber(700e3, 150.0),
                    base_location=(-0.40, 0.0, -0.20))]
    engine = Engine(cylinders=4, strokes=4, rpm=(800.0, 6000.0), torque=60.0,
                    mean_torque=180.0, gear_ratio=3.9)
    return MountingSystem(body, mounts, crank_axis=(0.0, 1.0, 0.0), engine=engine, name=name,
                          description=description)


_EXAMPLES = {
    "park-singh-passive": (_paper(_passive), "Focalized system (Park & Singh 2009, Fig. 6) on "
                           "four rubber mounts at r_z = -94 mm."),
    "park-singh-active": (_paper(_active), "Focalized system with the active hydraulic mount "
                          "(Fig. 5) at #1 and rubber mounts at #2-#4, r_z = -94 mm."),
    "park-singh-decoupled": (_paper(_decoupled), "TRA-decoupled layout (Fig. 11): all mounts "
                             "at r_z = 0; active mount at #1, passive hydraulic with the same "
                             "K_TP at #2, rubber at #3 and #4."),
    "park-singh-coupled": (_paper(lambda: _decoupled(-68.0, (15.0, 0.0, 0.0))),
                           "Coupled layout (Fig. 11): as decoupled, but mount #1 inclined "
                           "15 deg about X and at r_z = -68 mm."),
    "transverse-rod": (_transverse, "Transverse four-cylinder (crank along Y, 160 kg) on a "
                       "pendulum layout: the active hydraulic mount on the engine side, a "
                       "rubber mount on the gearbox side, a torque rod low at the rear; "
                       "800-6000 rpm, firing-order torque 60 N m, 180 N m mean through a 3.9 "
                       "gear."),
}


def example_names() -> tuple:
    """Names of the built-in systems.

    Returns
    -------
    tuple of str
        The names `example` takes.

    See Also
    --------
    example : a built-in by name

    Examples
    --------
    >>> from pt_active_mount import example_names
    >>> example_names()[0]
    'park-singh-passive'
    """
    return tuple(_EXAMPLES)


def example(name: str) -> MountingSystem:
    """A built-in `MountingSystem` by name (see `example_names`).

    Parameters
    ----------
    name : str
        A built-in system (`example_names`).

    Returns
    -------
    MountingSystem
        A new system each call.

    See Also
    --------
    example_names : the names
    read_system : a system from a file

    Examples
    --------
    >>> from pt_active_mount import example
    >>> example("park-singh-active").active_mounts
    ('m1',)
    """
    if name not in _EXAMPLES:
        raise ModelError(f"example name = {name!r}: unknown; the built-ins are "
                         f"{', '.join(_EXAMPLES)}")
    build, description = _EXAMPLES[name]
    return build(name, description)
