"""Tri-axial mounts."""


import numpy as np
import pytest
from conftest import expect_error

import pt_active_mount as pam

ACTIVE = pam.ActiveHydraulicCoefficients((16.2, 103.0, 2590.0), (2.12e-7, 1.36e-6, 8.18e-4),
                                         A_r=4123e-6, A_A=1662e-6, k_r=127.4e3)


def test_paper_rubber_mount_ratios():
    mount = pam.rubber_mount("m1", (0.318, -0.198, -0.094), k_a=280e3, c_a=30.0, L_k=2.5, L_c=2.5)
    assert mount.z == pam.Rubber(280e3, 30.0)
    assert mount.x == mount.y == pam.Rubber(112e3, 12.0)


def test_system_stiffness_matrix_is_the_sum_of_projected_element_stiffnesses():
    """K(s) of the model (batched Assembly) against a hand sum of G_j^T K_j(s) G_j (Eq. 3)."""
    mount = pam.Mount("a", (0.2, -0.1, 0.05), x=pam.Rubber(1e5, 10.0), z=ACTIVE,
                      angles_deg=(15, -5, 30))
    others = [pam.rubber_mount(f"m{i}", location, 2e5, 20.0, angles_deg=(10 * i, 0, 5 * i))
              for i, location in enumerate([(-0.3, 0.2, -0.1), (0.3, 0.25, -0.05),
                                            (-0.25, -0.2, 0.0)], 1)]
    body = pam.RigidBody(120.0, [[3.0, 0.1, 0.0], [0.1, 4.0, 0.2], [0.0, 0.2, 5.0]])
    system = pam.MountingSystem(body, [mount] + others)
    s = np.array([0.0, 2j * np.pi * 10.0, 2j * np.pi * 40.0])
    K = system.stiffness_matrix(np.array([0.0, 10.0, 40.0]))            # f_hz
    for i, z in enumerate(s):
        expected = np.zeros((6, 6), dtype=complex)
        for m in system.mounts:
            G = pam.core.principal_kinematics(m.location, m.angles_deg)
            for j, element in enumerate((m.x, m.y, m.z)):
                if element is not None:
                    expected += np.outer(G[j], G[j]) * complex(element.laplace_stiffness(z))
        np.testing.assert_allclose(K[i], expected, rtol=1e-13, atol=1e-9)
    assert mount.active_axis == "z"


@pytest.mark.parametrize("kwargs, message", [
    (dict(name="m 1", location=(0, 0, 0), z=pam.Rubber(1.0)), "must start with a letter"),
    (dict(name="m1.z", location=(0, 0, 0), z=pam.Rubber(1.0)), "letters, digits and '_'"),
    (dict(name="m1", location=(0, 0), z=pam.Rubber(1.0)), "location = (0, 0): must have 3 items"),
    (dict(name="m1", location=(0, 0, 0)), "a mount needs at least one element"),
    (dict(name="m1", location=(0, 0, 0), x=ACTIVE, z=ACTIVE), "at most one actuator"),
    (dict(name="m1", location=(0, 0, 0), z=280e3), "must be a mount element"),
    (dict(name="m1", location=(0, 0, float("inf")), z=pam.Rubber(1.0)), "must be finite"),
])
def test_bad_mounts_are_rejected(kwargs, message):
    with expect_error(message):
        pam.Mount(**kwargs)


def test_distinct_stiffness_and_damping_ratios_reach_the_shear_elements():
    """L_k and L_c act on k and c separately (a swapped ratio would pass equal-ratio tests)."""
    mount = pam.rubber_mount("m", (0.3, 0.2, -0.1), k_a=280e3, c_a=30.0, L_k=2.5, L_c=4.0)
    assert mount.x == mount.y == pam.Rubber(280e3 / 2.5, 30.0 / 4.0)
    np.testing.assert_allclose(mount.x.laplace_stiffness(1j * 100.0), 112e3 + 7.5j * 100.0)
