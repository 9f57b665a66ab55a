"""Hydraulic inertia-track mounts, passive and active (Eqs. 7-11), from physical parameters or
the paper's coefficients (with the typos of the printed Eq. 11 corrected)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..errors import ModelError
from ..validation import flag, real_number
from .base import ActiveElement, Element, check_polynomial

__all__ = ["Hydraulic", "HydraulicCoefficients", "ActiveHydraulic", "ActiveHydraulicCoefficients"]


def _hydraulic_polynomials(alpha, beta, A_r):
    """The fluid part of Eq. (11) in the corrected coefficient form: ``A_r N(s) / D(s)``."""
    return np.asarray(alpha, float) * A_r, np.asarray(beta, float)


def _physical_coefficients(A_r, C_1, C_2, I_i, R_i):
    """alpha and beta of Eq. (11c-h), as derived from Eqs. (7)-(10).

    Eliminating p_2, q_i and p_1 from Eqs. (8)-(10) gives
    ``p_1 = (A_r x - A_A x_A) N(s) / D(s)`` with
    ``N = C_2 I_i s^2 + C_2 R_i s + 1`` and
    ``D = C_1 C_2 I_i s^2 + C_1 C_2 R_i s + (C_1 + C_2)``, so with the paper's
    scaling ``alpha = A_r N``: alpha_0 = A_r (printed A_r^2) and
    beta_1 = C_1 C_2 R_i, used once (the printed denominator repeats R_i).
    """
    alpha = (C_2 * A_r * I_i, C_2 * A_r * R_i, A_r)
    beta = (I_i * C_1 * C_2, C_1 * C_2 * R_i, C_1 + C_2)
    return alpha, beta


def _hydraulic_passive_path(k_r, c_r, m_r, fluid_num, den):
    """K_TP(s) = m_r s^2 + c_r s + k_r + fluid_num / den (Eq. 11a) as one fraction."""
    num = np.polyadd(np.polymul([m_r, c_r, k_r], den), fluid_num)
    return num, den


class _HydraulicBase:
    """Validation shared by the four hydraulic element types."""

    _RUBBER = (("k_r", 0.0, False), ("c_r", 0.0, False), ("m_r", 0.0, False))

    def _check_rubber(self):
        for name, minimum, strict in self._RUBBER:
            object.__setattr__(self, name, real_number(name, getattr(self, name),
                                                       minimum=minimum, strict=strict))

    def _check_positive(self, *names):
        for name in names:
            object.__setattr__(self, name, real_number(name, getattr(self, name),
                                                       minimum=0.0, strict=True))

    def _check_coefficients(self):
        alpha = check_polynomial("alpha", self.alpha)
        beta = check_polynomial("beta", self.beta)
        if len(alpha) > 3 or len(beta) > 3:
            raise ModelError(f"alpha = {list(alpha)!r}, beta = {list(beta)!r}: Eq. (11) has at "
                             "most three coefficients each (alpha_2, alpha_1, alpha_0)")
        object.__setattr__(self, "alpha", alpha)
        object.__setattr__(self, "beta", beta)

    def _fluid(self):
        if hasattr(self, "C_1"):
            return _physical_coefficients(self.A_r, self.C_1, self.C_2, self.I_i, self.R_i)
        return self.alpha, self.beta

    def _set_hydraulic_paths(self):
        alpha, beta = self._fluid()
        fluid_num, den = _hydraulic_polynomials(alpha, beta, self.A_r)
        self._set_path(*_hydraulic_passive_path(self.k_r, self.c_r, self.m_r, fluid_num, den))
        if getattr(self, "is_active", False):
            # Eq. (11b): the actuator displaces A_A x_A of chamber volume
            self._set_path(-np.asarray(alpha, float) * self.A_A, den, "actuator_")

    @property
    def alpha_beta(self):
        """(alpha, beta) of the corrected Eq. (11), with ``K_TP = ... + A_r alpha(s) / beta(s)``."""
        return self._fluid()


_PHYSICAL_UNITS = {"k_r": "N/m", "c_r": "N*s/m", "m_r": "kg", "A_r": "m^2",
                   "C_1": "m^5/N", "C_2": "m^5/N", "I_i": "kg/m^4", "R_i": "N*s/m^5"}
_COEFFICIENT_UNITS = {"alpha": None, "beta": None, "A_r": "m^2", "k_r": "N/m",
                      "c_r": "N*s/m", "m_r": "kg", "allow_active": "bool"}


@dataclass(frozen=True)
class Hydraulic(_HydraulicBase, Element):
    """A passive hydraulic inertia-track mount from physical parameters (Eqs. 7-10, no actuator).

    ``K(s) = m_r s^2 + c_r s + k_r + A_r^2 (C_2 I_i s^2 + C_2 R_i s + 1) /
    (C_1 C_2 I_i s^2 + C_1 C_2 R_i s + C_1 + C_2)``.

    Parameters
    ----------
    k_r : float
        Rubber stiffness, N/m.
    A_r : float
        Equivalent piston area of the rubber, m^2.
    C_1, C_2 : float
        Compliances of the upper and lower chambers, m^5/N.
    I_i : float
        Inertance of the inertia track, kg/m^4.
    R_i : float
        Resistance of the inertia track, N s/m^5, > 0 (a lossless track would
        leave the fluid mode undamped).
    c_r : float, optional
        Rubber damping, N s/m (default 0).
    m_r : float, optional
        Rubber mass, kg (default 0); it acts as an added mass on the body.

    Examples
    --------
    >>> from pt_active_mount import Hydraulic
    >>> mount = Hydraulic(k_r=2e5, A_r=5e-3, C_1=2e-11, C_2=5e-10, I_i=3e6, R_i=1e8)
    >>> bool(mount.static_stiffness > 2e5)
    True
    """

    kind: ClassVar[str] = "hydraulic"
    units: ClassVar[dict] = _PHYSICAL_UNITS

    k_r: float
    A_r: float
    C_1: float
    C_2: float
    I_i: float
    R_i: float
    c_r: float = 0.0
    m_r: float = 0.0

    def __post_init__(self):
        self._check_rubber()
        self._check_positive("A_r", "C_1", "C_2", "I_i", "R_i")
        self._set_hydraulic_paths()


@dataclass(frozen=True)
class HydraulicCoefficients(_HydraulicBase, Element):
    """A passive hydraulic mount in the paper's coefficient form.

    ``K(s) = m_r s^2 + c_r s + k_r + A_r (alpha_2 s^2 + alpha_1 s + alpha_0) /
    (beta_2 s^2 + beta_1 s + beta_0)``; ``beta_1`` already contains R_i.

    Parameters
    ----------
    alpha, beta : sequence of float
        ``alpha_2, alpha_1, alpha_0`` and ``beta_2, beta_1, beta_0`` of the corrected Eq. (11), SI.
    A_r : float
        Effective piston area of the rubber, m^2 (> 0).
    k_r, c_r, m_r : float
        Rubber stiffness (N/m), damping (N s/m) and mass (kg) of the passive path, >= 0.
    allow_active : bool
        Accept coefficients whose passive path has negative damping somewhere
        (`NonPassiveWarning` otherwise).

    Examples
    --------
    >>> from pt_active_mount import HydraulicCoefficients
    >>> m = HydraulicCoefficients(alpha=(16.2, 103, 2590), beta=(2.12e-7, 1.36e-6, 8.18e-4),
    ...                           A_r=4123e-6, k_r=127.4e3)
    >>> round(m.static_stiffness)
    140454
    """

    kind: ClassVar[str] = "hydraulic-coefficients"
    units: ClassVar[dict] = _COEFFICIENT_UNITS

    alpha: tuple
    beta: tuple
    A_r: float
    k_r: float
    c_r: float = 0.0
    m_r: float = 0.0
    allow_active: bool = False

    def __post_init__(self):
        object.__setattr__(self, "allow_active", flag("allow_active", self.allow_active))
        self._check_coefficients()
        self._check_rubber()
        self._check_positive("A_r")
        self._set_hydraulic_paths()


@dataclass(frozen=True)
class ActiveHydraulic(_HydraulicBase, ActiveElement):
    """The active hydraulic mount of Fig. 5 from physical parameters (Eqs. 7-10 with A_A).

    K_TP(s) as for `Hydraulic`; the actuator path is
    ``K_TA(s) = -A_r A_A (C_2 I_i s^2 + C_2 R_i s + 1) / (C_1 C_2 I_i s^2 + C_1 C_2 R_i s + C_1 + C_2)``.

    Parameters
    ----------
    A_A : float
        Actuator piston area, m^2 (the paper prints it as A_d).
    k_r, c_r, m_r : float
        Rubber stiffness (N/m), damping (N s/m) and mass (kg), >= 0.
    A_r, A_A : float
        Effective areas of the rubber and of the actuator piston, m^2 (> 0).
    C_1, C_2 : float
        Compliances of the upper and lower chambers, m^5/N (> 0).
    I_i, R_i : float
        Inertance (kg/m^4) and resistance (N s/m^5) of the inertia track (> 0).

    Other parameters are those of `Hydraulic`.

    Examples
    --------
    >>> from pt_active_mount import ActiveHydraulic
    >>> m = ActiveHydraulic(k_r=2e5, A_r=5e-3, A_A=2e-3, C_1=2e-11, C_2=5e-10, I_i=3e6, R_i=1e8)
    >>> bool(m.laplace_actuator_stiffness(0.0) < 0)   # a positive stroke relieves the chamber
    True
    """

    kind: ClassVar[str] = "active-hydraulic"
    units: ClassVar[dict] = {**_PHYSICAL_UNITS, "A_A": "m^2"}

    k_r: float
    A_r: float
    A_A: float
    C_1: float
    C_2: float
    I_i: float
    R_i: float
    c_r: float = 0.0
    m_r: float = 0.0

    def __post_init__(self):
        self._check_rubber()
        self._check_positive("A_r", "A_A", "C_1", "C_2", "I_i", "R_i")
        self._set_hydraulic_paths()


@dataclass(frozen=True)
class ActiveHydraulicCoefficients(_HydraulicBase, ActiveElement):
    """The active hydraulic mount in the paper's coefficient form (corrected Eq. 11).

    ``K_TP(s) = m_r s^2 + c_r s + k_r + A_r alpha(s) / beta(s)`` and
    ``K_TA(s) = -A_A alpha(s) / beta(s)``, with ``alpha(s) = alpha_2 s^2 +
    alpha_1 s + alpha_0`` and ``beta(s) = beta_2 s^2 + beta_1 s + beta_0``
    (``beta_1`` already contains R_i).

    Parameters
    ----------
    alpha, beta : sequence of float
        ``alpha_2, alpha_1, alpha_0`` and ``beta_2, beta_1, beta_0`` of the corrected Eq. (11), SI.
    A_r, A_A : float
        Effective areas of the rubber and of the actuator piston, m^2 (> 0).
    k_r, c_r, m_r : float
        Rubber stiffness (N/m), damping (N s/m) and mass (kg), >= 0.
    allow_active : bool
        Accept coefficients whose passive path has negative damping somewhere
        (`NonPassiveWarning` otherwise).

    Examples
    --------
    >>> from pt_active_mount import ActiveHydraulicCoefficients
    >>> m = ActiveHydraulicCoefficients(alpha=(16.2, 103, 2590), beta=(2.12e-7, 1.36e-6, 8.18e-4),
    ...                                 A_r=4123e-6, A_A=1662e-6, k_r=127.4e3)
    >>> round(float(m.laplace_actuator_stiffness(0.0).real))
    -5262
    """

    kind: ClassVar[str] = "active-hydraulic-coefficients"
    units: ClassVar[dict] = {**_COEFFICIENT_UNITS, "A_A": "m^2"}

    alpha: tuple
    beta: tuple
    A_r: float
    A_A: float
    k_r: float
    c_r: float = 0.0
    m_r: float = 0.0
    allow_active: bool = False

    def __post_init__(self):
        object.__setattr__(self, "allow_active", flag("allow_active", self.allow_active))
        self._check_coefficients()
        self._check_rubber()
        self._check_positive("A_r", "A_A")
        self._set_hydraulic_paths()


