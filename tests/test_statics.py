"""Static sag, mount loads, load shares, flags."""


import numpy as np
import pytest
from conftest import expect_error, random_system

import pt_active_mount as pam


def symmetric(k_z=2.5e5):
    mounts = [pam.rubber_mount(f"m{i}", (x, y, -0.1), k_a=k_z, c_a=20.0)
              for i, (x, y) in enumerate([(0.3, 0.2), (0.3, -0.2), (-0.3, 0.2), (-0.3, -0.2)])]
    return pam.MountingSystem(pam.RigidBody(120.0, np.diag([2.0, 3.0, 3.4])), mounts)


def test_symmetric_sag_is_mg_over_4k_without_rotation():
    result = pam.static_analysis(symmetric())
    weight = 120.0 * pam.STANDARD_GRAVITY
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
    expected_load = np.concatenate([system.body.mass * np.array([0, 0, -pam.STANDARD_GRAVITY])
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


def test_static_needs_static_rates_of_tables():
    base = pam.example("park-singh-passive")
    table = pam.MeasuredStiffness((1.0, 50.0), k=(2.8e5, 3e5), c=(30.0, 30.0))
    mounts = [pam.Mount("m1", base.mounts[0].location, x=base.mounts[0].x, y=base.mounts[0].y,
                        z=table)] + list(base.mounts[1:])
    with pytest.raises(pam.ModelError, match="without static_stiffness"):
        pam.static_analysis(base.replace(mounts=mounts))


@pytest.mark.parametrize("kwargs, message", [
    (dict(gravity=(0.0, -9.8)), "gravity = (0.0, -9.8): must have 3 items"),
    (dict(torque="100"), "torque = '100': must be a real number"),
    (dict(gear_ratio=0.0), "gear_ratio = 0.0: must be > 0"),
    (dict(deflection_limit=-1.0), "deflection_limit = -1.0: must be > 0"),
    (dict(force=(1.0, float("nan"), 0.0)), "force[1] = nan: must be finite"),
])
def test_bad_static_requests(kwargs, message):
    with expect_error(message):
        pam.static_analysis(pam.example("park-singh-active"), **kwargs)
