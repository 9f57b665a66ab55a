"""The arrays of one system: mass, stiffness, kinematics rows and input matrices (Eqs. 3,
16-22), as `MountingSystem` methods (this is its base class); the batched arrays of many
variants are `Assembly`'s."""

from __future__ import annotations

import numpy as np

from ..errors import ModelError
from ..validation import frequencies_hz
from .assembly import _EXTERNAL_INPUTS
from .body import AXES, BASE
from .kinematics import mount_kinematics, point_displacement_matrix


class _SystemArrays:
    """The matrices of a `MountingSystem` (a base class of it)."""

    def point_matrix(self) -> np.ndarray:
        """Rows of `point_output_names`: displacement of each named point per unit q (Eq. 16)."""
        rows = [point_displacement_matrix(location) for _, location in self._points]
        return np.vstack(rows) if rows else np.zeros((0, 6))

    def element_kinematics(self) -> np.ndarray:
        """Rows of `force_output_names`: each element's principal-axis displacement per unit q.

        Of the element's near end, for the motion ``q`` of the body it is on.
        """
        return np.array([s.kinematics for s in self.element_slots()])

    def base_kinematics(self) -> np.ndarray:
        """Rows of `force_output_names` for the mounts on the base, about the powertrain CG.

        ``G`` (Eq. 22) of the spring point (the mount's ``location``, where the
        bodies' motions are taken, so the element is in equilibrium) from the
        global origin; zero for a mount between two bodies.  The load into the
        base is ``-sum_j G_j^T F_T,j`` with these rows.
        """
        rows = []
        for slot in self.element_slots():
            mount = slot.mount
            if mount.between[1] != BASE:
                rows.append(np.zeros(6))
                continue
            rows.append(mount_kinematics([mount.location], [mount.angles_deg])[0][
                AXES.index(slot.axis)])
        return np.array(rows)

    # -- matrices --------------------------------------------------------------------
    def mass_matrix(self) -> np.ndarray:
        """The body's 6x6 mass matrix (without mount added mass)."""
        return self._body.mass_matrix()

    def require_transfer_functions(self, what: str) -> None:
        """Raise `ModelError` naming the frequency-domain-only elements, if there are any.

        Parameters
        ----------
        what : str
            The operation that needs transfer functions, for the message.

        Examples
        --------
        >>> import pt_active_mount as pam
        >>> pam.example("park-singh-passive").require_transfer_functions("modes")
        """
        others = [s.label for s in self.element_slots() if not s.element.has_transfer_function]
        if others:
            raise ModelError(f"{what} needs transfer-function elements, but {others} are "
                             "frequency-domain only (measured tables, structural damping); use "
                             "frf(..., method='direct')")

    def added_mass_matrix(self) -> np.ndarray:
        """6x6 mass added by the s^2 terms of the elements (``m_r`` of hydraulic mounts).

        Frequency-domain elements (tables) add none.
        """
        assembly = self.assembly()
        p2 = np.array([[slot.polynomial[0, 2] if slot.has_transfer_function else 0.0
                        for slot in assembly.slots]])
        return assembly.weighted_sum(p2)[0][:6, :6]

    def stiffness_matrix(self, f_hz) -> np.ndarray:
        """The 6x6 dynamic stiffness ``K(j 2 pi f)`` of all mounts (passive paths) at ``f_hz``.

        Returns shape ``np.shape(f_hz) + (6, 6)``; ``[s^2 M + K(s)] q = f`` (Eq. 3) at
        ``s = j 2 pi f``.  With a receiver it is the mounts' stiffness seen by the body
        with the bases held (the body block of `Assembly.stiffness_matrix`, whose kernel
        takes complex ``s``).

        Parameters
        ----------
        f_hz : float or array_like
            Frequencies in Hz (finite, >= 0).
        """
        s = 2j * np.pi * frequencies_hz("f_hz", f_hz)
        return self.assembly().stiffness_matrix(s.ravel())[0][:, :6, :6].reshape(s.shape
                                                                                  + (6, 6))

    def static_stiffness(self) -> np.ndarray:
        """``K(0)``, the static stiffness of all mounts (N/m, N m/rad), real 6x6.

        A measured table contributes its ``static_stiffness`` and must have one.
        With a receiver: the bases held, as `stiffness_matrix`.
        """
        return self.assembly().static_stiffness()[0][:6, :6]

    def input_matrix(self) -> np.ndarray:
        """6x7 generalised force per unit ``T, Fx, Fy, Fz, Mx, My, Mz``."""
        matrix = np.zeros((6, len(_EXTERNAL_INPUTS)))
        matrix[3:, 0] = self._crank_axis
        matrix[:, 1:] = np.eye(6)
        return matrix
