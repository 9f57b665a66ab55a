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


def test_mount_stiffness_matrix_is_the_projected_element_stiffness():
    mount = pam.Mount("a", (0.2, -0.1, 0.05), x=pam.Rubber(1e5, 10.0), z=ACTIVE,
                      angles_deg=(15, -5, 30))
    s = np.array([0.0, 2j * np.pi * 10.0])
    K = mount.stiffness_matrix(s)
    G = mount.kinematics()
    for i, z in enumerate(s):
        expected = (np.outer(G[0], G[0]) * pam.Rubber(1e5, 10.0).dynamic_stiffness(z)
                    + np.outer(G[2], G[2]) * ACTIVE.dynamic_stiffness(z))
        np.testing.assert_allclose(K[i], expected, atol=1e-9)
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
