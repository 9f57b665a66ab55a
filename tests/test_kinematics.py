"""Kinematics of Eqs. (16)-(22) and the Euler-angle convention."""

import numpy as np
import pytest

import pt_active_mount as pam


@pytest.mark.parametrize("angles", [(0, 0, 0), (15, 0, 0), (10, -20, 30), (-170, 60, 95)])
def test_rotation_is_z_after_y_after_x_and_inverts(angles):
    a, b, c = np.radians(angles)
    rx = np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])
    ry = np.array([[np.cos(b), 0, np.sin(b)], [0, 1, 0], [-np.sin(b), 0, np.cos(b)]])
    rz = np.array([[np.cos(c), -np.sin(c), 0], [np.sin(c), np.cos(c), 0], [0, 0, 1]])
    R = pam.core.rotation_matrix(angles)
    np.testing.assert_allclose(R, rz @ ry @ rx, atol=1e-15)
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-15)
    np.testing.assert_allclose(pam.core.rotation_matrix(pam.core.euler_angles(R)), R, atol=1e-13)


def test_fifteen_degrees_about_x_tilts_local_z_towards_minus_y():
    w = pam.core.rotation_matrix((15, 0, 0))[:, 2]
    np.testing.assert_allclose(w, [0, -np.sin(np.radians(15)), np.cos(np.radians(15))])


def test_point_displacement_is_translation_plus_rotation_cross_r():
    rng = np.random.default_rng(1)
    r, q = rng.normal(size=3), rng.normal(size=6)
    np.testing.assert_allclose(pam.core.point_displacement_matrix(r) @ q,
                               q[:3] + np.cross(q[3:], r), atol=1e-15)
    # Eq. (17): L = [[0, rz, -ry], [-rz, 0, rx], [ry, -rx, 0]]
    L = np.array([[0, r[2], -r[1]], [-r[2], 0, r[0]], [r[1], -r[0], 0]])
    np.testing.assert_allclose(pam.core.point_displacement_matrix(r)[:, 3:], L)


def test_force_mapping_is_the_transpose_of_the_displacement_mapping():
    """Eq. (18): [f; r x f] = [I; L^T] f, the virtual-work dual of Eq. (16)."""
    rng = np.random.default_rng(2)
    r, f = rng.normal(size=3), rng.normal(size=3)
    np.testing.assert_allclose(pam.core.point_displacement_matrix(r).T @ f,
                               np.concatenate([f, np.cross(r, f)]), atol=1e-15)


def test_principal_kinematics_projects_on_the_principal_axes():
    rng = np.random.default_rng(3)
    r, angles, q = rng.normal(size=3), rng.uniform(-90, 90, 3), rng.normal(size=6)
    G = pam.core.principal_kinematics(r, angles)
    d = pam.core.point_displacement_matrix(r) @ q
    np.testing.assert_allclose(G @ q, pam.core.rotation_matrix(angles).T @ d, atol=1e-14)


def test_bad_angles_are_rejected():
    with pytest.raises(pam.ModelError, match=r"angles_deg = \(1.0, 2.0\): must have 3 items"):
        pam.core.rotation_matrix((1.0, 2.0))
