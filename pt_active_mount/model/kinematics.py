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

from ..validation import real_vector

__all__ = ["rotation_matrix", "rotation_matrices", "euler_angles", "skew",
           "point_displacement_matrix", "principal_kinematics", "mount_kinematics"]


def rotation_matrices(angles_deg) -> np.ndarray:
    """``Theta = Rz Ry Rx`` for a stack of Euler-angle triples (the batched `rotation_matrix`).

    Parameters
    ----------
    angles_deg : array_like, shape (n, 3)
        Rotations about global X, then Y, then Z, degrees, one row per frame.

    Returns
    -------
    ndarray, shape (n, 3, 3)

    See Also
    --------
    rotation_matrix : one rotation

    Examples
    --------
    >>> import numpy as np
    >>> from pt_active_mount.core import rotation_matrices
    >>> rotation_matrices(np.zeros((2, 3))).shape
    (2, 3, 3)
    """
    a, b, c = np.radians(np.asarray(angles_deg, dtype=float)).T
    ca, sa, cb, sb, cc, sc = np.cos(a), np.sin(a), np.cos(b), np.sin(b), np.cos(c), np.sin(c)
    one, zero = np.ones_like(a), np.zeros_like(a)
    rx = np.stack([one, zero, zero, zero, ca, -sa, zero, sa, ca], -1).reshape(-1, 3, 3)
    ry = np.stack([cb, zero, sb, zero, one, zero, -sb, zero, cb], -1).reshape(-1, 3, 3)
    rz = np.stack([cc, -sc, zero, sc, cc, zero, zero, zero, one], -1).reshape(-1, 3, 3)
    return rz @ ry @ rx


def mount_kinematics(locations, angles_deg) -> np.ndarray:
    """``G = Theta^T [I, L]`` (Eqs. 16-22) for a stack of mount locations and orientations.

    The one implementation of the mount kinematics: `principal_kinematics` is
    its single-mount case.

    Parameters
    ----------
    locations : array_like, shape (n, 3)
        Mount points from the CG, global frame, m.
    angles_deg : array_like, shape (n, 3)
        Orientations of the principal frames (see `rotation_matrix`), degrees.

    Returns
    -------
    ndarray, shape (n, 3, 6)
        Row ``j`` of each block maps the body motion ``q`` to the displacement
        of the mount point along the principal axis ``j``.

    See Also
    --------
    principal_kinematics : one mount

    Examples
    --------
    >>> from pt_active_mount.core import mount_kinematics
    >>> mount_kinematics([[0.3, 0.0, 0.0]], [[0.0, 0.0, 0.0]])[0, 2].tolist()
    [0.0, 0.0, 1.0, 0.0, -0.3, 0.0]
    """
    x, y, z = np.asarray(locations, dtype=float).reshape(-1, 3).T
    zero = np.zeros_like(x)
    # L = -skew(r) (Eq. 17)
    minus_skew = np.stack([zero, z, -y, -z, zero, x, y, -x, zero], -1).reshape(-1, 3, 3)
    T = np.concatenate([np.broadcast_to(np.eye(3), minus_skew.shape), minus_skew], axis=2)
    return np.swapaxes(rotation_matrices(np.reshape(angles_deg, (-1, 3))), 1, 2) @ T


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

    See Also
    --------
    euler_angles : the inverse
    rotation_matrices : batched

    Examples
    --------
    >>> import numpy as np
    >>> from pt_active_mount.core import rotation_matrix
    >>> np.round(rotation_matrix([90, 0, 0]) @ [0, 0, 1], 12)  # local z after 90 deg about X
    array([ 0., -1.,  0.])
    """
    return rotation_matrices([real_vector("angles_deg", angles_deg, 3)])[0]


def euler_angles(rotation) -> tuple[float, float, float]:
    """Euler angles in degrees (X, then Y, then Z) of a rotation matrix; inverse of `rotation_matrix`.

    The middle angle is returned in [-90, 90] degrees.

    Parameters
    ----------
    rotation : array_like, shape (3, 3)
        A rotation matrix (columns: the rotated axes in global coordinates).

    Returns
    -------
    tuple of float
        The angles about X, Y and Z, degrees.

    See Also
    --------
    rotation_matrix : the inverse

    Examples
    --------
    >>> from pt_active_mount.core import euler_angles, rotation_matrix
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

    Parameters
    ----------
    vector : sequence of 3 floats

    Returns
    -------
    ndarray
        The 3x3 antisymmetric matrix of ``vector``.

    See Also
    --------
    point_displacement_matrix : uses it for ``L``

    Examples
    --------
    >>> import numpy as np
    >>> from pt_active_mount.core import skew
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

    Parameters
    ----------
    location : sequence of 3 floats
        The body point from the CG, global frame, m.

    Returns
    -------
    ndarray
        Shape (3, 6): the displacement of the point per CG motion.

    See Also
    --------
    principal_kinematics : the same in a mount's principal frame

    Examples
    --------
    >>> from pt_active_mount.core import point_displacement_matrix
    >>> point_displacement_matrix([0.3, 0.0, 0.0]) @ [0, 0, 0, 0, 0, 0.01]  # yaw moves +Y
    array([0.   , 0.003, 0.   ])
    """
    return mount_kinematics([real_vector("location", location, 3)], [[0.0, 0.0, 0.0]])[0]


def principal_kinematics(location, angles_deg) -> np.ndarray:
    """The 3x6 matrix ``G = Theta^T [I, L]`` (Eqs. 21-22).

    Row ``j`` gives the displacement of the mount point along the mount's
    principal axis ``j`` (local x, y, z) for body motion ``q``; ``G.T`` maps
    forces along the principal axes to the generalised force on the body
    (Eq. 19).

    Parameters
    ----------
    location : sequence of 3 floats
        The mount point from the CG, global frame, m.
    angles_deg : sequence of 3 floats
        Orientation of the principal frame (see `rotation_matrix`), degrees.

    Returns
    -------
    ndarray
        Shape (3, 6): the principal-frame displacement per CG motion.

    See Also
    --------
    mount_kinematics : batched
    point_displacement_matrix : in the global frame

    Examples
    --------
    >>> from pt_active_mount.core import principal_kinematics
    >>> principal_kinematics([0.3, 0.0, 0.0], [0, 0, 0])[2].tolist()   # local z at (0.3, 0, 0)
    [0.0, 0.0, 1.0, 0.0, -0.3, 0.0]
    """
    return mount_kinematics([real_vector("location", location, 3)],
                            [real_vector("angles_deg", angles_deg, 3)])[0]
