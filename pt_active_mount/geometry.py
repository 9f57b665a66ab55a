"""Rigid-body kinematics of the mount points (paper Eqs. 16-22).

Conventions (see ``docs/conventions.md``): the global frame has its origin at
the centre of gravity, X along the crankshaft, Z up, right-handed; the body
coordinates are ``q = [x, y, z, rx, ry, rz]`` (translations in m, small
rotations in rad).  A mount's principal frame is the global frame rotated
about global X by ``angles_deg[0]``, then about global Y by ``angles_deg[1]``,
then about global Z by ``angles_deg[2]``: ``Theta = Rz @ Ry @ Rx``; the
columns of ``Theta`` are the mount's principal axes in global coordinates.
"""

from __future__ import annotations

import numpy as np

from ._validate import real_vector

__all__ = ["rotation_matrix", "euler_angles", "skew", "point_displacement_matrix",
           "principal_kinematics"]


def rotation_matrix(angles_deg) -> np.ndarray:
    """Rotation ``Theta = Rz(c) Ry(b) Rx(a)`` from Euler angles ``(a, b, c)`` in degrees.

    Parameters
    ----------
    angles_deg : sequence of 3 floats
        Rotations about global X, then global Y, then global Z, in degrees.

    Returns
    -------
    ndarray, shape (3, 3)
        Columns are the rotated frame's axes in global coordinates.

    Examples
    --------
    >>> import numpy as np
    >>> from pt_active_mount import rotation_matrix
    >>> np.round(rotation_matrix([90, 0, 0]) @ [0, 0, 1], 12)  # local z after 90 deg about X
    array([ 0., -1.,  0.])
    """
    a, b, c = np.radians(real_vector("angles_deg", angles_deg, 3))
    rx = np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])
    ry = np.array([[np.cos(b), 0, np.sin(b)], [0, 1, 0], [-np.sin(b), 0, np.cos(b)]])
    rz = np.array([[np.cos(c), -np.sin(c), 0], [np.sin(c), np.cos(c), 0], [0, 0, 1]])
    return rz @ ry @ rx


def euler_angles(rotation) -> tuple[float, float, float]:
    """Euler angles in degrees (X, then Y, then Z) of a rotation matrix; inverse of `rotation_matrix`.

    The middle angle is returned in [-90, 90] degrees.

    Examples
    --------
    >>> from pt_active_mount import euler_angles, rotation_matrix
    >>> [round(a, 9) for a in euler_angles(rotation_matrix([10, -20, 30]))]
    [10.0, -20.0, 30.0]
    """
    r = np.asarray(rotation, dtype=float)
    b = np.arcsin(np.clip(-r[2, 0], -1.0, 1.0))
    if abs(r[2, 0]) < 1 - 1e-12:
        a = np.arctan2(r[2, 1], r[2, 2])
        c = np.arctan2(r[1, 0], r[0, 0])
    else:  # gimbal lock: only a - c (or a + c) is defined, put it all in a
        a = np.arctan2(-r[1, 2], r[1, 1])
        c = 0.0
    return tuple(float(v) for v in np.degrees([a, b, c]))


def skew(vector) -> np.ndarray:
    """The cross-product matrix: ``skew(r) @ v == np.cross(r, v)``.

    Examples
    --------
    >>> import numpy as np
    >>> from pt_active_mount import skew
    >>> bool(np.allclose(skew([1, 2, 3]) @ [4, 5, 6], np.cross([1, 2, 3], [4, 5, 6])))
    True
    """
    x, y, z = vector
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def point_displacement_matrix(location) -> np.ndarray:
    """The 3x6 matrix ``[I, L]`` of Eq. (16): displacement of the body point at ``location``.

    ``L`` of Eq. (17) equals ``-skew(r)``, so that ``d = u + theta x r``.  Its
    transpose maps a force at the point to the force and moment at the CG
    (Eq. 18): ``[f; r x f]``.

    Examples
    --------
    >>> from pt_active_mount import point_displacement_matrix
    >>> point_displacement_matrix([0.3, 0.0, 0.0]) @ [0, 0, 0, 0, 0, 0.01]  # yaw moves +Y
    array([0.   , 0.003, 0.   ])
    """
    return np.hstack([np.eye(3), -skew(location)])


def principal_kinematics(location, angles_deg) -> np.ndarray:
    """The 3x6 matrix ``G = Theta^T [I, L]`` (Eqs. 21-22).

    Row ``j`` gives the displacement of the mount point along the mount's
    principal axis ``j`` (local x, y, z) for body motion ``q``; ``G.T`` maps
    forces along the principal axes to the generalised force on the body
    (Eq. 19).

    Examples
    --------
    >>> from pt_active_mount import principal_kinematics
    >>> principal_kinematics([0.3, 0.0, 0.0], [0, 0, 0])[2].tolist()   # local z at (0.3, 0, 0)
    [0.0, 0.0, 1.0, 0.0, -0.3, 0.0]
    """
    return rotation_matrix(angles_deg).T @ point_displacement_matrix(location)
