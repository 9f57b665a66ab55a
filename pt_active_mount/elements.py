"""Mount elements: the dynamic stiffness K(s) = force / compression along one axis.

Every element is an immutable, validated object whose ``tf`` is a SISO
`control.TransferFunction` (input ``compression``, output ``force``).  Active
elements also carry the actuator path ``actuator_tf`` = K_TA(s) from the
actuator displacement ``x_A`` to the transmitted force, so that the force the
element transmits to the base is ``F_T = K_TP(s) c + K_TA(s) x_A`` (Eqs. 4-5).

Polynomials are given highest power first, as in `control.tf`.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import ClassVar, NamedTuple

import control
import numpy as np
import scipy.linalg

from ._validate import real_number, real_vector
from .errors import ModelError, ModelTypeError

__all__ = ["Element", "ActiveElement", "Rubber", "Rational", "Hydraulic",
           "HydraulicCoefficients", "ActiveHydraulic", "ActiveHydraulicCoefficients",
           "ParallelActive", "as_element"]


def _trim(poly) -> np.ndarray:
    """Drop the exact leading zeros of a polynomial we built ourselves."""
    poly = np.atleast_1d(np.asarray(poly, dtype=float))
    nonzero = np.flatnonzero(poly)
    return poly[nonzero[0]:] if nonzero.size else np.zeros(1)


def _check_polynomial(name: str, poly) -> tuple[float, ...]:
    coefficients = real_vector(name, poly)
    if coefficients[0] == 0.0 and len(coefficients) > 1:
        raise ModelError(f"{name} = {list(coefficients)!r}: the leading coefficient is 0; "
                         "give the polynomial without leading zeros (highest power first)")
    if all(c == 0.0 for c in coefficients):
        raise ModelError(f"{name} = {list(coefficients)!r}: must not be the zero polynomial")
    return coefficients


def _check_transfer_function(label: str, numerator, denominator, *, passive: bool):
    """Validate K(s) = numerator / denominator for use as a mount element path.

    Rejected: non-finite coefficients, leading zeros, a zero numerator or
    denominator, a denominator with a root in the closed right half plane
    (a mount whose force grows without bound), a numerator and denominator that
    share a root (it must be cancelled so that the model stays minimal), more
    than two powers of s of excess in the numerator (only stiffness, damping
    and mass terms exist), and for the passive path a negative static stiffness
    or a negative mass-like term.
    """
    num = _check_polynomial(f"{label} numerator", numerator)
    den = _check_polynomial(f"{label} denominator", denominator)
    excess = len(num) - len(den)
    limit = 2 if passive else 0
    if excess > limit:
        rule = ("at most 2 more powers of s in the numerator than in the denominator "
                "(stiffness + damping s + mass s^2)" if passive else
                "a proper transfer function (the state space cannot differentiate the "
                "actuator input)")
        raise ModelError(f"{label} = ({list(num)!r}) / ({list(den)!r}): must be {rule}")
    poles = np.roots(den) if len(den) > 1 else np.zeros(0)
    if np.any(poles.real >= 0.0):
        raise ModelError(f"{label} denominator = {list(den)!r}: has roots {poles.tolist()} with "
                         "real part >= 0; the denominator must be stable (all roots Re < 0)")
    for pole in poles:
        size = np.polyval(np.abs(num), abs(pole))
        if abs(np.polyval(num, pole)) <= 1e-10 * size:
            raise ModelError(f"{label} = ({list(num)!r}) / ({list(den)!r}): numerator and "
                             f"denominator share the root s = {pole:.6g}; cancel it")
    if passive:
        static = num[-1] / den[-1]
        if static < 0.0:
            raise ModelError(f"{label}: static stiffness K(0) = {static:g} N/m must be >= 0")
        if excess == 2 and num[0] / den[0] < 0.0:
            raise ModelError(f"{label}: the mass-like s^2 term {num[0] / den[0]:g} kg must be >= 0")
    return num, den


class Realization(NamedTuple):
    """A minimal state-space form of one element, split as the system needs it.

    The force is ``F = p0 c + p1 dc/dt + p2 d2c/dt2 + C xi + d_a x_A`` with
    ``dxi/dt = A xi + B[:, 0] c + B[:, 1] x_A`` (the second column exists for
    active elements only).  ``p0 + p1 s + p2 s^2`` is the polynomial part of
    K_TP(s); the rest is strictly proper, so that `control.interconnect` can
    take it.
    """

    polynomial: tuple[float, float, float]
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    d_a: float


def _observable_form(remainders, den):
    """Observable canonical form of strictly proper ``[r_k(s) / den(s)]``, shared denominator, scaled.

    The canonical states have units of force times powers of frequency and
    span many decades (a poorly conditioned model for frequency evaluation);
    the state ``k`` is therefore scaled by ``kappa * omega_0**k`` with
    ``omega_0`` the geometric mean of the pole magnitudes and ``kappa`` a
    stiffness, so that the entries of A and B are of the order of
    ``omega_0`` and the states are displacement-like.
    """
    den = np.asarray(den, dtype=float)
    n = len(den) - 1
    monic = den / den[0]
    A = np.zeros((n, n))
    B = np.zeros((n, len(remainders)))
    C = np.zeros((1, n))
    if not n:
        return A, B, C
    A[:, 0] = -monic[1:]
    A[np.arange(n - 1), np.arange(1, n)] = 1.0
    for k, r in enumerate(remainders):
        r = np.asarray(r, dtype=float) / den[0]
        B[n - len(r):, k] = r
    C[0, 0] = 1.0
    omega = abs(monic[-1]) ** (1.0 / n)
    powers = omega ** np.arange(n)
    kappa = np.abs(B / powers[:, None]).max() / omega if B.any() else 1.0
    scale = kappa * powers
    return A * scale[None, :] / scale[:, None], B / scale[:, None], C * scale[None, :]


def _split(num, den):
    """Polynomial part (p0, p1, p2) and strictly proper remainder of num / den."""
    quotient, remainder = np.polydiv(np.asarray(num, float), np.asarray(den, float))
    quotient = np.atleast_1d(quotient)
    padded = np.zeros(3)
    padded[3 - len(quotient):] = quotient
    remainder = np.atleast_1d(remainder)
    if len(den) == 1:
        remainder = np.zeros(0)
    return (float(padded[2]), float(padded[1]), float(padded[0])), remainder


@dataclass(frozen=True)
class Element:
    """Base class of all mount elements (passive); subclasses fill `numerator` / `denominator`.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> isinstance(pam.Rubber(1e5, 10.0), pam.Element)
    True
    """

    kind: ClassVar[str] = ""
    #: SI unit of each scalar parameter, used by system files; ``None`` marks a coefficient list.
    units: ClassVar[dict] = {}

    is_active: ClassVar[bool] = False
    has_transfer_function: ClassVar[bool] = True

    # ``numerator`` / ``denominator`` (and ``actuator_numerator`` /
    # ``actuator_denominator`` for active elements) are set by each subclass's
    # ``__post_init__``: the coefficients of K_TP(s) and K_TA(s), highest power first.

    def _set_path(self, numerator, denominator):
        num, den = _check_transfer_function(f"{type(self).__name__} K(s)", _trim(numerator),
                                            _trim(denominator), passive=True)
        object.__setattr__(self, "numerator", num)
        object.__setattr__(self, "denominator", den)

    @property
    def tf(self) -> control.TransferFunction:
        """K(s) (K_TP(s) for an active element) as a named SISO `control.TransferFunction`."""
        return control.tf(list(self.numerator), list(self.denominator), name=self.kind,
                          inputs="compression", outputs="force")

    @property
    def static_stiffness(self) -> float:
        """K(0) in N/m."""
        return self.numerator[-1] / self.denominator[-1]

    def dynamic_stiffness(self, s) -> np.ndarray:
        """K(s) evaluated at the complex frequencies ``s`` (any shape), vectorised."""
        s = np.asarray(s, dtype=complex)
        return np.polyval(self.numerator, s) / np.polyval(self.denominator, s)

    def parameters(self) -> dict:
        """The constructor arguments, as saved in system files."""
        return {f.name: getattr(self, f.name) for f in fields(self) if f.init}

    def realization(self) -> Realization:
        """Split K(s) into its polynomial part and a minimal realisation of the rest."""
        polynomial, remainder = _split(self.numerator, self.denominator)
        A, B, C = _observable_form([remainder], self.denominator)
        return Realization(polynomial, A, B, C, 0.0)


@dataclass(frozen=True)
class ActiveElement(Element):
    """Base class of active elements: a passive path K_TP and an actuator path K_TA.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> element = pam.ActiveHydraulicCoefficients((16.2, 103, 2590), (2.12e-7, 1.36e-6, 8.18e-4),
    ...                                         A_r=4123e-6, A_A=1662e-6, k_r=127.4e3)
    >>> isinstance(element, pam.ActiveElement), element.actuator_tf.input_labels
    (True, ['x_A'])
    """

    is_active: ClassVar[bool] = True

    def _set_actuator_path(self, numerator, denominator):
        num, den = _check_transfer_function(f"{type(self).__name__} K_TA(s)", _trim(numerator),
                                            _trim(denominator), passive=False)
        object.__setattr__(self, "actuator_numerator", num)
        object.__setattr__(self, "actuator_denominator", den)

    @property
    def actuator_tf(self) -> control.TransferFunction:
        """K_TA(s) = transmitted force / actuator displacement, a named `control.TransferFunction`."""
        return control.tf(list(self.actuator_numerator), list(self.actuator_denominator),
                          name=self.kind + "-actuator", inputs="x_A", outputs="force")

    def actuator_stiffness(self, s) -> np.ndarray:
        """K_TA(s) evaluated at the complex frequencies ``s``, vectorised."""
        s = np.asarray(s, dtype=complex)
        return np.polyval(self.actuator_numerator, s) / np.polyval(self.actuator_denominator, s)

    def realization(self) -> Realization:
        """Joint minimal realisation of [K_TP remainder, K_TA] (shared states when possible).

        A hydraulic active mount has one set of internal states (the chamber
        pressures) driven by both the compression and the actuator; realising
        the two paths separately would duplicate them and add non-physical
        poles, so the paths share states whenever their denominators are equal.
        """
        polynomial, remainder = _split(self.numerator, self.denominator)
        (d_a, _, _), actuator_rem = _split(self.actuator_numerator, self.actuator_denominator)
        den_p, den_a = np.asarray(self.denominator), np.asarray(self.actuator_denominator)
        if len(den_p) == len(den_a) and np.allclose(den_p / den_p[0], den_a / den_a[0],
                                                     rtol=1e-12, atol=0.0):
            A, B, C = _observable_form([remainder, actuator_rem * den_p[0] / den_a[0]], den_p)
            return Realization(polynomial, A, B, C, d_a)
        Ap, Bp, Cp = _observable_form([remainder], den_p)
        Aa, Ba, Ca = _observable_form([actuator_rem], den_a)
        A = scipy.linalg.block_diag(Ap, Aa)
        B = np.vstack([np.hstack([Bp, np.zeros((len(Ap), 1))]),
                       np.hstack([np.zeros((len(Aa), 1)), Ba])])
        C = np.hstack([Cp, Ca])
        if len(A) and np.linalg.matrix_rank(control.ctrb(A, B)) < len(A):
            # the two denominators share some roots: remove the duplicated states
            reduced = control.minreal(control.ss(A, B, C, np.zeros((1, 2))), verbose=False)
            A, B, C = reduced.A, reduced.B, reduced.C
        return Realization(polynomial, A, B, C, d_a)


@dataclass(frozen=True)
class Rubber(Element):
    """A Voigt rubber element ``K(s) = k + c s``.

    Parameters
    ----------
    k : float
        Stiffness, N/m, >= 0.
    c : float
        Viscous damping, N s/m, >= 0.

    Examples
    --------
    >>> from pt_active_mount import Rubber
    >>> complex(Rubber(k=280e3, c=30.0).dynamic_stiffness(1j * 10.0))
    (280000+300j)
    """

    kind: ClassVar[str] = "rubber"
    units: ClassVar[dict] = {"k": "N/m", "c": "N*s/m"}

    k: float
    c: float = 0.0

    def __post_init__(self):
        k = real_number("k", self.k, minimum=0.0)
        c = real_number("c", self.c, minimum=0.0)
        if k == 0.0 and c == 0.0:
            raise ModelError("k = 0 and c = 0: a rubber element needs k > 0 or c > 0; "
                             "leave the axis empty (None) for no element")
        object.__setattr__(self, "k", k)
        object.__setattr__(self, "c", c)
        self._set_path([c, k], [1.0])


@dataclass(frozen=True)
class Rational(Element):
    """A general rational dynamic stiffness, paper Eq. (2).

    ``K(s) = (alpha_b s^b + ... + alpha_0) / (beta_a s^a + ... + beta_0)``.

    Parameters
    ----------
    numerator, denominator : sequence of float
        Coefficients, highest power of s first, in SI units (K in N/m).  See
        `Element` for the rules they must satisfy (stable denominator, no
        common roots, at most two more powers in the numerator, K(0) >= 0).

    Examples
    --------
    >>> from pt_active_mount import Rational
    >>> element = Rational([1.0, 3.0e3, 1.0e6], [1.0e-3, 1.0])
    >>> round(element.static_stiffness)
    1000000
    """

    kind: ClassVar[str] = "rational"
    units: ClassVar[dict] = {"numerator": None, "denominator": None}

    numerator: tuple
    denominator: tuple

    def __post_init__(self):
        num, den = _check_transfer_function("Rational K(s)", self.numerator, self.denominator,
                                            passive=True)
        object.__setattr__(self, "numerator", num)
        object.__setattr__(self, "denominator", den)

    @classmethod
    def from_tf(cls, tf) -> "Rational":
        """Wrap a SISO `control.TransferFunction` (continuous time) as an element."""
        if not isinstance(tf, control.TransferFunction):
            raise ModelTypeError(f"tf = {tf!r}: must be a control.TransferFunction")
        if tf.ninputs != 1 or tf.noutputs != 1 or not tf.isctime():
            raise ModelError(f"tf = {tf!r}: must be a SISO continuous-time transfer function")
        return cls(tuple(np.asarray(tf.num[0][0], float)), tuple(np.asarray(tf.den[0][0], float)))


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
        alpha = _check_polynomial("alpha", self.alpha)
        beta = _check_polynomial("beta", self.beta)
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
            self._set_actuator_path(-np.asarray(alpha, float) * self.A_A, den)

    @property
    def alpha_beta(self):
        """(alpha, beta) of the corrected Eq. (11), with ``K_TP = ... + A_r alpha(s) / beta(s)``."""
        return self._fluid()


_PHYSICAL_UNITS = {"k_r": "N/m", "c_r": "N*s/m", "m_r": "kg", "A_r": "m^2",
                   "C_1": "m^5/N", "C_2": "m^5/N", "I_i": "kg/m^4", "R_i": "N*s/m^5"}
_COEFFICIENT_UNITS = {"alpha": None, "beta": None, "A_r": "m^2", "k_r": "N/m",
                      "c_r": "N*s/m", "m_r": "kg"}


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

    def __post_init__(self):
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

    Other parameters are those of `Hydraulic`.

    Examples
    --------
    >>> from pt_active_mount import ActiveHydraulic
    >>> m = ActiveHydraulic(k_r=2e5, A_r=5e-3, A_A=2e-3, C_1=2e-11, C_2=5e-10, I_i=3e6, R_i=1e8)
    >>> bool(m.actuator_stiffness(0.0) < 0)   # a positive stroke relieves the chamber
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

    Examples
    --------
    >>> from pt_active_mount import ActiveHydraulicCoefficients
    >>> m = ActiveHydraulicCoefficients(alpha=(16.2, 103, 2590), beta=(2.12e-7, 1.36e-6, 8.18e-4),
    ...                                 A_r=4123e-6, A_A=1662e-6, k_r=127.4e3)
    >>> round(float(m.actuator_stiffness(0.0).real))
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

    def __post_init__(self):
        self._check_coefficients()
        self._check_rubber()
        self._check_positive("A_r", "A_A")
        self._set_hydraulic_paths()


@dataclass(frozen=True)
class ParallelActive(ActiveElement):
    """A generic active mount: any passive path in parallel with any actuator path.

    Fits electromagnetic, piezo or other actuators: ``F_T = K_TP(s) c + K_TA(s) x_A``.

    Parameters
    ----------
    passive : Element or control.TransferFunction
        The passive path K_TP(s) (a passive element).
    actuator_numerator, actuator_denominator : sequence of float
        K_TA(s), force per actuator displacement (N/m), highest power first;
        proper and stable.  `from_tf` takes a `control.TransferFunction`.

    Examples
    --------
    >>> import control
    >>> from pt_active_mount import ParallelActive, Rubber
    >>> m = ParallelActive.from_tf(Rubber(2e5, 50.0), control.tf([3e5], [1 / 600.0, 1]))
    >>> float(m.actuator_stiffness(0.0).real)
    300000.0
    """

    kind: ClassVar[str] = "parallel-active"
    units: ClassVar[dict] = {"passive": "element", "actuator_numerator": None,
                             "actuator_denominator": None}

    passive: Element
    actuator_numerator: tuple
    actuator_denominator: tuple

    def __post_init__(self):
        passive = as_element(self.passive, "passive")
        if passive.is_active:
            raise ModelError(f"passive = {passive!r}: must be a passive element")
        object.__setattr__(self, "passive", passive)
        self._set_path(passive.numerator, passive.denominator)
        num, den = _check_transfer_function("ParallelActive K_TA(s)", self.actuator_numerator,
                                            self.actuator_denominator, passive=False)
        object.__setattr__(self, "actuator_numerator", num)
        object.__setattr__(self, "actuator_denominator", den)

    @classmethod
    def from_tf(cls, passive, actuator) -> "ParallelActive":
        """Build from a passive element (or TF) and the actuator path as a SISO TF."""
        if not isinstance(actuator, control.TransferFunction):
            raise ModelTypeError(f"actuator = {actuator!r}: must be a control.TransferFunction")
        if actuator.ninputs != 1 or actuator.noutputs != 1 or not actuator.isctime():
            raise ModelError(f"actuator = {actuator!r}: must be a SISO continuous-time "
                             "transfer function")
        return cls(passive, tuple(np.asarray(actuator.num[0][0], float)),
                   tuple(np.asarray(actuator.den[0][0], float)))


def as_element(value, name: str = "element"):
    """Return ``value`` as a mount element; a `control.TransferFunction` is wrapped in `Rational`.

    Accepted: any `Element`, a `FrequencyDomainElement` (measured table,
    structural damping) or a SISO `control.TransferFunction`.

    Examples
    --------
    >>> import control
    >>> import pt_active_mount as pam
    >>> pam.as_element(control.tf([30.0, 280e3], [1.0]))
    Rational(numerator=(30.0, 280000.0), denominator=(1.0,))
    """
    from .measured import FrequencyDomainElement
    if isinstance(value, (Element, FrequencyDomainElement)):
        return value
    if isinstance(value, control.TransferFunction):
        return Rational.from_tf(value)
    raise ModelTypeError(f"{name} = {value!r}: must be a mount element (Rubber, Rational, "
                         "Hydraulic, MeasuredStiffness, ...) or a control.TransferFunction")
