"""Static sag, mount loads, load shares, flags."""


import numpy as np
import pytest
from conftest import expect_error, random_system

import pt_active_mount as pam
from pt_active_mount.analyses.statics import _STANDARD_GRAVITY


def symmetric(k_z=2.5e5):
    mounts = [pam.rubber_mount(f"m{i}", (x, y, -0.1), k_a=k_z, c_a=20.0)
              for i, (x, y) in enumerate([(0.3, 0.2), (0.3, -0.2), (-0.3, 0.2), (-0.3, -0.2)])]
    return pam.MountingSystem(pam.RigidBody(120.0, np.diag([2.0, 3.0, 3.4])), mounts)


def test_symmetric_sag_is_mg_over_4k_without_rotation():
    result = pam.static_analysis(symmetric())
    weight = 120.0 * _STANDARD_GRAVITY
    np.testing.assert_allclose(result.displacement[2], -weight / (4 * 2.5e5))
    np.testing.assert_allclose(result.displacement[[0, 1, 3, 4, 5]], 0.0, atol=1e-15)
    for mount in ("m0", "m1", "m2", "m3"):
        np.testing.assert_allclose(result.load_share[mount], 0.25)
        np.testing.assert_allclose(result.mount_forces[mount], [0, 0, weight / 4], atol=1e-9)
    assert result.in_tension == () and result.over_limit == ()


@pytest.mark.parametrize("system", [pam.example("park-singh-coupled"), random_system(4)],
                         ids=["coupled", "random"])
def test_loads_balance_the_weight_and_match_k0_inverse(system):
    result = pam.static_analysis(system, torque=150.0, force=(10.0, -20.0, 5.0),
                                 moment=(1.0, 2.0, 3.0))
    expected_load = np.concatenate([system.body.mass * np.array([0, 0, -_STANDARD_GRAVITY])
                                    + [10.0, -20.0, 5.0],
                                    150.0 * np.array(system.crank_axis) + [1.0, 2.0, 3.0]])
    np.testing.assert_allclose(result.load, expected_load)
    np.testing.assert_allclose(result.displacement,
                               np.linalg.solve(system.static_stiffness(), expected_load))
    # equilibrium: the mounts push back the whole load (forces and moments about the CG)
    total = np.zeros(6)
    for mount in system.mounts:
        f = result.mount_forces[mount.name]
        total += np.concatenate([f, np.cross(mount.location, f)])
    np.testing.assert_allclose(total, -expected_load, atol=1e-9 * np.abs(expected_load).max())
    np.testing.assert_allclose(sum(result.load_share.values()), 1.0)
    # and the static force is the zero-frequency mount force of the state space
    gain = pam.state_space(system).dcgain()
    columns = [system.input_names.index(n) for n in ("Fx", "Fy", "Fz", "Mx", "My", "Mz")]
    forces = gain[6:6 + len(result.elements)][:, columns] @ expected_load
    np.testing.assert_allclose(result.force, forces, rtol=1e-8, atol=1e-8 * np.abs(forces).max())


def test_gear_ratio_tension_and_deflection_flags():
    system = pam.example("park-singh-active")
    plain = pam.static_analysis(system, torque=100.0)
    geared = pam.static_analysis(system, torque=50.0, gear_ratio=2.0)
    np.testing.assert_allclose(geared.displacement, plain.displacement)
    heavy = pam.static_analysis(system, torque=400.0, deflection_limit=2e-3)
    assert "m4" in heavy.in_tension or "m2" in heavy.in_tension
    assert all(abs(c) > 2e-3 for n, c in zip(heavy.elements, heavy.deflection)
               if n in heavy.over_limit)
    assert heavy.over_limit
    none = pam.static_analysis(system, gravity=None, torque=100.0)
    assert none.load_share == {}


def pendulum(rod_axis="x"):
    """Two mounts on the crank (Y) axis that take no roll and a rod 0.2 m below the CG: the rod
    alone carries the roll moment, so its axial force is T_carried / 0.2 m by statics alone."""
    soft = pam.Rubber(1e5, 10.0)
    ends = [pam.Mount(name, (0.0, y, 0.0), x=soft, y=soft, z=pam.Rubber(3e5, 30.0))
            for name, y in (("left", 0.4), ("right", -0.4))]
    # the rod's element on its local z turned onto global -X: the same link, another form
    element = dict(x=pam.Rubber(6e5, 50.0)) if rod_axis == "x" else \
        dict(z=pam.Rubber(6e5, 50.0), angles_deg=(0.0, -90.0, 0.0))
    rod = pam.Mount("rod", (0.0, 0.0, -0.2), **element)
    return pam.MountingSystem(pam.RigidBody(150.0, np.diag([6.0, 5.0, 6.0])), ends + [rod],
                              crank_axis=(0.0, 1.0, 0.0))


@pytest.mark.parametrize("rod_axis", ["x", "z"])
@pytest.mark.parametrize("torque", [180.0, -180.0])
def test_a_torque_rod_carries_the_geared_torque_and_its_tension_is_normal(rod_axis, torque):
    system = pendulum(rod_axis)
    assert [m.is_rod for m in system.mounts] == [False, False, True]
    result = pam.static_analysis(system, torque=torque, gear_ratio=3.9)
    assert result.torque == pytest.approx(3.9 * torque) and result.gear_ratio == 3.9
    # the mounts on the Y axis carry no moment about Y: the rod takes 702 N m on a 0.2 m arm
    axial = result.mount_forces["rod"]
    np.testing.assert_allclose(abs(axial[0]), 3.9 * abs(torque) / 0.2, rtol=1e-9)
    np.testing.assert_allclose(abs(result.rods["rod"]), 3.9 * abs(torque) / 0.2, rtol=1e-9)
    # T about +Y turns the rod's end (0.2 m below) towards -X: a +X element is pushed, a -X
    # one (local z turned by -90 deg about Y) pulled
    pulled = result.rods["rod"] < 0
    assert pulled == (rod_axis == "z") ^ (torque < 0)
    assert result.in_tension == ()          # a rod is never "a mount in tension"
    text = result.table()
    assert text.splitlines()[0] == (f"mean torque carried: {3.9 * torque:g} N m about the crank "
                                    f"axis ({torque:g} N m at the crank x gear ratio 3.9)")
    state = "tension (normal for a rod)" if pulled else "compression"
    assert f"torque rods: rod {3.9 * abs(torque) / 0.2:.1f} N {state}" in text
    assert result.as_dict()["rods"] == {"rod": pytest.approx(result.rods["rod"])}


def test_static_needs_static_rates_of_tables():
    base = pam.example("park-singh-passive")
    table = pam.MeasuredStiffness((1.0, 50.0), k=(2.8e5, 3e5), c=(30.0, 30.0))
    mounts = [pam.Mount("m1", base.mounts[0].location, x=base.mounts[0].x, y=base.mounts[0].y,
                        z=table)] + list(base.mounts[1:])
    with pytest.raises(pam.ModelError, match="without static_stiffness"):
        pam.static_analysis(base.replace(mounts=mounts))


@pytest.mark.parametrize("kwargs, message", [
    (dict(gravity=(0.0, -9.8)), "gravity = (0.0, -9.8): must have 3 items"),
    (dict(torque="100"), "torque = '100': has no unit"),
    (dict(gear_ratio=0.0), "gear_ratio = 0.0: must be > 0"),
    (dict(deflection_limit=-1.0), "deflection_limit = -1.0: must be > 0"),
    (dict(force=(1.0, float("nan"), 0.0)), "force[1] = nan: must be finite"),
])
def test_bad_static_requests(kwargs, message):
    with expect_error(message):
        pam.static_analysis(pam.example("park-singh-active"), **kwargs)
