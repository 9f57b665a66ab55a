"""The rigid body: validation and the products-of-inertia convention."""


import numpy as np
import pytest
from conftest import expect_error

import pt_active_mount as pam


def test_mass_matrix_uses_the_full_tensor():
    J = [[1.65, -0.1, 0.05], [-0.1, 2.43, 0.0], [0.05, 0.0, 2.54]]
    M = pam.RigidBody(100.5, J).mass_matrix()
    np.testing.assert_allclose(M[:3, :3], 100.5 * np.eye(3))
    np.testing.assert_allclose(M[3:, 3:], J)


@pytest.mark.parametrize("products, sign", [("tensor", 1.0), ("integral", -1.0)])
def test_cad_constructor_applies_the_named_convention(products, sign):
    body = pam.RigidBody.from_cad(50.0, 1.0, 2.0, 2.5, 0.1, -0.05, 0.02, products=products)
    np.testing.assert_allclose(body.inertia_tensor[0, 1], sign * 0.1)
    np.testing.assert_allclose(body.inertia_tensor[0, 2], sign * -0.05)
    np.testing.assert_allclose(body.inertia_tensor[1, 2], sign * 0.02)


def test_point_mass_tensor_convention():
    """A point mass at (a, a, 0) has J_xy = -m a^2 (tensor) and P_xy = +m a^2 (integral)."""
    m, a = 2.0, 0.3
    p = np.array([a, a, 0.0])
    J = m * (p @ p * np.eye(3) - np.outer(p, p)) + 1e-3 * np.eye(3)
    assert J[0, 1] == pytest.approx(-m * a * a)
    body = pam.RigidBody.from_cad(m, J[0, 0], J[1, 1], J[2, 2], m * a * a, 0, 0,
                                  products="integral")
    np.testing.assert_allclose(body.inertia_tensor, J)


@pytest.mark.parametrize("mass, inertia, message", [
    (0.0, np.eye(3), "mass = 0.0: must be > 0"),
    (-1.0, np.eye(3), "mass = -1.0: must be > 0"),
    (1.0, np.eye(2), "must be a 3x3 array"),
    (1.0, [[1, 0.1, 0], [0, 1, 0], [0, 0, 1]], "must be symmetric"),
    (1.0, np.diag([1.0, 1.0, -1.0]), "must be positive definite"),
    (1.0, np.diag([1.0, 1.0, 3.0]), "triangle inequality"),
    (1.0, [[1, 0, 0], [0, float("nan"), 0], [0, 0, 1]], "inertia[1][1] = nan: must be finite"),
    ("heavy", np.eye(3), "mass = 'heavy': must be a real number"),
])
def test_bad_bodies_are_rejected(mass, inertia, message):
    with expect_error(message):
        pam.RigidBody(mass, inertia)


def test_unknown_convention_is_rejected():
    with pytest.raises(pam.ModelError, match="products = 'solidworks'"):
        pam.RigidBody.from_cad(1, 1, 1, 1, 0, 0, 0, products="solidworks")
