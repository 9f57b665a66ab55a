"""Rigid bodies: the powertrain (mass and inertia tensor at its CG), and further bodies placed
in its frame (a subframe, a transmission on its own mounts)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ModelError, ModelTypeError
from ..results import Table
from ..units import with_units
from ..validation import real_number

__all__ = ["RigidBody", "PlacedBody", "DOF_NAMES", "AXES", "MAIN_BODY", "BASE"]

#: The name of the main body (the powertrain, whose CG is the origin) in ``Mount.between``.
MAIN_BODY = "powertrain"

#: What a mount's far end is by default: the rigid ground, or the receiver it sits on.
BASE = "base"

#: Names of the six body coordinates, in the order of ``q``.
DOF_NAMES = ("x", "y", "z", "rx", "ry", "rz")

#: The three axes ``x, y, z``: of a mount's principal frame (the order of ``Mount.elements``),
#: of the global frame (base motion ``xb_<mount>_<axis>``) and of a receiver point.
AXES = ("x", "y", "z")

_CONVENTIONS = ("tensor", "integral")


@dataclass(frozen=True)
class RigidBody:
    """A rigid body with mass (kg) and inertia tensor (kg m^2) about its centre of gravity.

    Parameters
    ----------
    mass : float
        Mass in kg, > 0.
    inertia : array_like, shape (3, 3)
        The inertia tensor ``J`` in the global frame, as it appears in the
        rotational rows of the equations of motion (paper Eqs. 26d-f):
        ``J = [[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]]`` with the
        *tensor* products ``Ixy = -integral(x y dm)``.  It must be symmetric,
        positive definite and its principal moments must satisfy the triangle
        inequality.  Use `from_cad` to give CAD products of inertia explicitly.

    Examples
    --------
    >>> from pt_active_mount import RigidBody
    >>> body = RigidBody(100.5, [[1.65, 0, 0], [0, 2.43, 0], [0, 0, 2.54]])
    >>> body.mass_matrix().diagonal()
    array([100.5 , 100.5 , 100.5 ,   1.65,   2.43,   2.54])
    """

    mass: float
    inertia: tuple

    def __post_init__(self):
        mass = with_units("mass", self.mass, "kg")
        object.__setattr__(self, "mass", real_number("mass", mass, minimum=0.0, strict=True))
        if not isinstance(self.inertia, np.ndarray):   # "1.65 kg*m^2" entries read as SI
            object.__setattr__(self, "inertia", with_units("inertia", self.inertia, "kg*m^2"))
        if isinstance(self.inertia, (str, bytes)) or np.shape(self.inertia) != (3, 3):
            shown = np.asarray(self.inertia).tolist() if isinstance(self.inertia, np.ndarray) \
                else self.inertia
            raise ModelTypeError(f"inertia = {shown!r}: must be a 3x3 array (kg m^2)")
        rows = tuple(tuple(real_number(f"inertia[{i}][{j}]", v) for j, v in enumerate(row))
                     for i, row in enumerate(self.inertia))
        tensor = np.array(rows)
        scale = np.abs(tensor).max()
        if not np.allclose(tensor, tensor.T, rtol=0.0, atol=1e-12 * scale):
            raise ModelError(f"inertia = {rows!r}: must be symmetric (J[i][j] == J[j][i])")
        principal = np.linalg.eigvalsh(tensor)
        if principal[0] <= 0.0:
            raise ModelError(f"inertia = {rows!r}: must be positive definite; principal moments "
                             f"are {principal.tolist()} kg m^2")
        if principal[0] + principal[1] < principal[2] * (1.0 - 1e-12):
            raise ModelError(f"inertia = {rows!r}: principal moments {principal.tolist()} break the "
                             "triangle inequality I1 + I2 >= I3 (no real mass distribution has them)")
        object.__setattr__(self, "inertia", rows)

    @classmethod
    def from_cad(cls, mass: float, ixx: float, iyy: float, izz: float, ixy: float, ixz: float,
                 iyz: float, *, products: str) -> "RigidBody":
        """Build a body from the six numbers a CAD program reports, with their sign convention.

        Parameters
        ----------
        mass : float
            Mass in kg.
        ixx, iyy, izz : float
            Moments of inertia about the CG axes, kg m^2.
        ixy, ixz, iyz : float
            Products of inertia, kg m^2, in the convention named by ``products``.
        products : {"tensor", "integral"}
            ``"tensor"``: the numbers are the inertia-tensor entries,
            ``Ixy = -integral(x y dm)`` (CATIA, NX, ADAMS).  ``"integral"``: the
            numbers are the product integrals ``Pxy = +integral(x y dm)``
            (SolidWorks "products of inertia"); they are negated into the tensor.

        Examples
        --------
        >>> from pt_active_mount import RigidBody
        >>> RigidBody.from_cad(10, 1, 2, 2.5, 0.1, 0, 0, products="integral").inertia[0]
        (1.0, -0.1, 0.0)
        """
        if products not in _CONVENTIONS:
            raise ModelError(f"products = {products!r}: must be one of {_CONVENTIONS}")
        p = [real_number(n, v) for n, v in (("ixy", ixy), ("ixz", ixz), ("iyz", iyz))]
        xy, xz, yz = p if products == "tensor" else (0.0 - v for v in p)
        return cls(mass, [[ixx, xy, xz], [xy, iyy, yz], [xz, yz, izz]])

    @property
    def inertia_tensor(self) -> np.ndarray:
        """The inertia tensor as a 3x3 array (a copy)."""
        return np.array(self.inertia)

    def tables(self) -> tuple:
        """The body as a `Table`: mass, the inertia tensor's moments and products."""
        J = self.inertia_tensor
        return (Table("rigid body at its CG", ("quantity", "value"),
                      (("mass [kg]", f"{self.mass:g}"),
                       ("inertia Ixx, Iyy, Izz [kg m^2]",
                        ", ".join(f"{J[i, i]:g}" for i in range(3))),
                       ("products Ixy, Ixz, Iyz [kg m^2] (tensor convention)",
                        ", ".join(f"{J[i, j] + 0.0:g}" for i, j in ((0, 1), (0, 2), (1, 2)))))),)

    def _repr_html_(self) -> str:
        return self.tables()[0].html()

    def equivalent_box(self) -> tuple:
        """Edge lengths (m) and axes of the uniform box with this mass and principal moments.

        For a box with edges ``a, b, c`` along its axes, ``I_1 = m (b^2 + c^2) / 12``
        and so on, so ``a^2 = 6 (I_2 + I_3 - I_1) / m``: the size the mode pictures draw.

        Returns
        -------
        edges : ndarray, shape (3,)
            Along the principal axes, m (0 where the moments allow no box).
        axes : ndarray, shape (3, 3)
            The principal axes of inertia (columns), global frame.

        Examples
        --------
        >>> import pt_active_mount as pam
        >>> edges, axes = pam.example("park-singh-active").body.equivalent_box()
        >>> [round(float(e), 3) for e in edges]
        [0.445, 0.324, 0.303]
        """
        moments, axes = np.linalg.eigh(self.inertia_tensor)
        edges = np.sqrt(np.maximum(6.0 * (moments.sum() - 2.0 * moments) / self.mass, 0.0))
        return edges, axes

    def mass_matrix(self) -> np.ndarray:
        """The 6x6 mass matrix ``M = diag(m, m, m, J)`` for ``q = [x, y, z, rx, ry, rz]``."""
        matrix = np.zeros((6, 6))
        matrix[:3, :3] = self.mass * np.eye(3)
        matrix[3:, 3:] = self.inertia
        return matrix


@dataclass(frozen=True)
class PlacedBody:
    """A further rigid body of the system (subframe, cradle, transmission): body and CG.

    Its coordinates ``<name>_x`` .. ``<name>_rz`` follow the powertrain's: CG
    translations and small rotations in the global frame.

    Parameters
    ----------
    body : RigidBody
        Mass and inertia tensor about its own CG (global frame).
    cg : sequence of 3 floats
        Its CG from the powertrain's CG, global frame, m.

    Examples
    --------
    >>> import numpy as np
    >>> from pt_active_mount import PlacedBody, RigidBody
    >>> subframe = PlacedBody(RigidBody(30.0, np.diag([1.2, 0.8, 1.8])), (0.0, 0.0, -0.35))
    >>> subframe.cg
    (0.0, 0.0, -0.35)
    """

    body: RigidBody
    cg: tuple = (0.0, 0.0, 0.0)

    def __post_init__(self):
        if not isinstance(self.body, RigidBody):
            raise ModelTypeError(f"body = {self.body!r:.80}: must be a RigidBody")
        object.__setattr__(self, "cg", with_units("cg", self.cg, "m")
                           if not isinstance(self.cg, str) else self.cg)
        if isinstance(self.cg, (str, bytes)) or np.ndim(self.cg) != 1 or len(self.cg) != 3:
            raise ModelTypeError(f"cg = {self.cg!r:.80}: must be 3 numbers (m)")
        object.__setattr__(self, "cg", tuple(real_number(f"cg[{i}]", v)
                                             for i, v in enumerate(self.cg)))
