"""Mount element base classes: the dynamic stiffness K(s) = force / compression along one axis.

Every element is an immutable, validated object whose ``tf`` is a SISO
`control.TransferFunction` (input ``compression``, output ``force``).  Active
elements also carry the actuator path ``actuator_tf`` = K_TA(s) from the
actuator displacement ``x_A`` to the transmitted force, so that the force the
element transmits to the base is ``F_T = K_TP(s) c + K_TA(s) x_A`` (Eqs. 4-5).

Polynomials are given highest power first, as in `control.tf`.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, fields
from typing import ClassVar, NamedTuple

import control
import numpy as np
import scipy.linalg
import scipy.optimize

from ..errors import ModelError, NonPassiveWarning
from ..units import with_units
from ..validation import frequencies_hz, real_vector

__all__ = ["Element", "ActiveElement", "Realisation", "Passivity", "passivity"]


def _trim(poly) -> np.ndarray:
    """Drop the exact leading zeros of a polynomial we built ourselves."""
    poly = np.atleast_1d(np.asarray(poly, dtype=float))
    nonzero = np.flatnonzero(poly)
    return poly[nonzero[0]:] if nonzero.size else np.zeros(1)


def check_polynomial(name: str, poly) -> tuple[float, ...]:
    coefficients = real_vector(name, poly)
    if coefficients[0] == 0.0 and len(coefficients) > 1:
        raise ModelError(f"{name} = {list(coefficients)!r}: the leading coefficient is 0; "
                         "give the polynomial without leading zeros (highest power first)")
    if all(c == 0.0 for c in coefficients):
        raise ModelError(f"{name} = {list(coefficients)!r}: must not be the zero polynomial")
    return coefficients


def check_transfer_function(label: str, numerator, denominator, *, passive: bool):
    """Validate K(s) = numerator / denominator for use as a mount element path.

    Rejected: non-finite coefficients, leading zeros, a zero numerator or
    denominator, a denominator with a root in the closed right half plane
    (a mount whose force grows without bound), a numerator and denominator that
    share a root (it must be cancelled so that the model stays minimal), more
    than two powers of s of excess in the numerator (only stiffness, damping
    and mass terms exist), and for the passive path a negative static stiffness
    or a negative mass-like term.
    """
    num = check_polynomial(f"{label} numerator", numerator)
    den = check_polynomial(f"{label} denominator", denominator)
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


#: Smallest loss factor ``Im K / |K|`` still counted as passive (round-off of the roots).
PASSIVITY_TOLERANCE = 1e-9


class Passivity(NamedTuple):
    """Where a dynamic stiffness dissipates energy: the sign of its damping ``c(w) = Im K(j w) / w``.

    Attributes
    ----------
    passive : bool
        ``c(w) >= 0`` at every frequency, 0 and infinity included.
    negative_bands_hz : tuple of (float, float)
        The frequency bands (Hz) where ``c(w) < 0``; the upper end may be ``inf``.
    min_damping : float
        The smallest ``c(w)`` found (N s/m), at ``f_min_damping_hz``.
    f_min_damping_hz : float
        Where (Hz); ``inf`` for the high-frequency limit.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> pam.Rubber(280e3, 30.0).passivity()
    Passivity(passive=True, negative_bands_hz=(), min_damping=30.0, f_min_damping_hz=0.0)
    """

    passive: bool
    negative_bands_hz: tuple
    min_damping: float
    f_min_damping_hz: float


def _loss_polynomial(numerator, denominator) -> np.ndarray:
    """``Q(u)``, ascending in ``u = w^2``, with ``Im K(j w) |D(j w)|^2 = w Q(w^2)``.

    ``Im[N(j w) D(-j w)]`` keeps the odd powers ``p_(2m+1)`` of ``P(s) = N(s) D(-s)``,
    each times ``(-1)^m w^(2m+1)``.
    """
    den = np.asarray(denominator, float)
    n = len(den) - 1
    P = np.polymul(np.asarray(numerator, float), den * (-1.0) ** (n - np.arange(n + 1)))[::-1]
    odd = P[1::2]
    return odd * (-1.0) ** np.arange(len(odd))


def _negative_bands(numerator, denominator):
    """The exact sign test of `passivity`: ``(num, den, gain, Q, crossings, tests, bands)``.

    Cheap (a few roots and evaluations): elements run it when they are built;
    the search for the smallest damping is left to `passivity`.
    """
    num, den = np.asarray(numerator, float), np.asarray(denominator, float)
    # K / gain has the sign of K: work with coefficients of order 1 (no overflow at 1e200 N/m)
    gain = np.abs(num).max() / np.abs(den).max()
    num, den = num / np.abs(num).max(), den / np.abs(den).max()
    q = np.trim_zeros(_loss_polynomial(num, den), "b")
    if q.size == 0 or not np.any(q):
        return num, den, gain, np.zeros(0), np.zeros(0), np.ones(1), ()
    roots = np.roots(q[::-1]) if q.size > 1 else np.zeros(0)
    real = roots[(np.abs(roots.imag) <= 1e-9 * np.abs(roots)) & (roots.real > 0)].real
    crossings = np.sqrt(np.unique(real))  # rad/s
    if crossings.size:
        tests = np.concatenate([[crossings[0] / 2], np.sqrt(crossings[1:] * crossings[:-1]),
                                [crossings[-1] * 2]])
    else:
        tests = np.ones(1)
    # the sign is constant between crossings, its size is not: the tolerance (round-off of a
    # zero damping) is judged over each interval, on a log grid spanning the element's own
    # frequencies (its poles, zeros and crossings) three decades beyond, not at one point
    scales = np.concatenate([crossings, *(np.abs(np.roots(p)) for p in (num, den)
                                          if len(p) > 1)])
    scales = scales[(scales > 0) & np.isfinite(scales)]
    low, high = (scales.min() * 1e-3, scales.max() * 1e3) if scales.size else (1e-3, 1e3)
    edges_w = np.concatenate([[min(low, crossings.min() / 2 if crossings.size else low)],
                              crossings, [max(high, crossings.max() * 2 if crossings.size
                                              else high)]])
    grid = np.exp(np.linspace(np.log(edges_w[:-1]), np.log(edges_w[1:]), 33)[1:-1])  # (31, I)
    K = np.polyval(num, 1j * grid) / np.polyval(den, 1j * grid)
    loss = K.imag / np.maximum(np.abs(K), 1e-300)
    negative = (loss < -PASSIVITY_TOLERANCE).any(axis=0)
    edges = np.concatenate([[0.0], crossings, [np.inf]]) / (2 * np.pi)
    bands = tuple((float(edges[i]), float(edges[i + 1])) for i in np.flatnonzero(negative))
    return num, den, gain, q, crossings, tests, bands


def passivity(numerator, denominator) -> Passivity:
    """Check ``c(w) = Im K(j w) / w >= 0`` for ``K = N / D`` at all frequencies, exactly.

    The sign of ``c`` is that of the real polynomial
    ``Q(w^2) = Im[N(j w) D(-j w)] / w``: it can change only at the positive
    real roots of ``Q``, so testing one point inside each
    interval between them (and beyond the last) decides passivity everywhere;
    a loss factor ``Im K / |K|`` above ``-1e-9`` counts as zero.  The smallest
    damping is then searched on a dense log grid over all the roots, poles and
    zeros and at both limits.

    Parameters
    ----------
    numerator, denominator : sequence of float
        K(s), N/m, highest power of s first (denominator stable).

    Returns
    -------
    Passivity
        Whether ``c(w) >= 0`` everywhere, the bands where it is not, the most negative
        ``c(w)`` and where.

    See Also
    --------
    Rational : an element from its polynomials, checked with this
    scale_element : a passive path scaled

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> check = pam.passivity([-30.0, 280e3], [1.0])
    >>> check.passive, check.negative_bands_hz, check.min_damping
    (False, ((0.0, inf),), -30.0)
    """
    num, den, gain, q, crossings, tests, bands = _negative_bands(numerator, denominator)
    if q.size == 0:
        return Passivity(True, (), 0.0, 0.0)
    scales = np.concatenate([crossings, np.abs(np.roots(den)) if len(den) > 1 else [],
                             np.abs(np.roots(num)) if len(num) > 1 else []])
    scales = scales[scales > 0]
    low, high = (scales.min(), scales.max()) if scales.size else (1.0, 1.0)
    # the grid only locates the smallest damping (the sign is decided above); 1e-9 to 1e12
    # rad/s covers every frequency of interest without overflowing w^(2n)
    low, high = np.clip([low, high], 1e-6, 1e9) * [1e-3, 1e3]
    omega = np.concatenate([np.geomspace(low, max(high, low * 10), 2000), tests])
    with np.errstate(over="ignore", invalid="ignore"):
        damping = np.polyval(q[::-1], omega ** 2) / np.abs(np.polyval(den, 1j * omega)) ** 2
    damping = np.where(np.isfinite(damping), damping, np.inf)
    order, poles = q.size - 1, len(den) - 1
    limits = {0.0: q[0] / den[-1] ** 2,  # c(0), then c(w -> inf): a constant, 0 or -inf
              np.inf: q[-1] / den[0] ** 2 if order == poles else
              0.0 if order < poles or q[-1] > 0 else -np.inf}
    limits = {f: value * gain for f, value in limits.items()}
    damping = damping * gain
    worst, where = min((float(value), f) for f, value in limits.items())
    index = int(np.argmin(damping))
    if damping[index] < worst:
        # refine the grid's minimum between its neighbours (in log w)
        grid = np.log(omega[:2000])
        at = min(max(np.searchsorted(grid, np.log(omega[index])), 1), grid.size - 2)
        refined = scipy.optimize.minimize_scalar(
            lambda x: np.polyval(q[::-1], np.exp(2 * x)) / abs(np.polyval(den, 1j * np.exp(x))) ** 2,
            bounds=(grid[at - 1], grid[at + 1]), method="bounded", options={"xatol": 1e-10})
        value, f = min((float(damping[index]), float(omega[index])),
                       (float(refined.fun) * gain, float(np.exp(refined.x))))
        if value < worst:
            worst, where = value, f / (2 * np.pi)
    return Passivity(not bands, bands, worst, where)


class Realisation(NamedTuple):
    """A minimal state-space form of one element, split as the system needs it.

    The force is ``F = p0 c + p1 dc/dt + p2 d2c/dt2 + C xi + d_a x_A`` with
    ``dxi/dt = A xi + B[:, 0] c + B[:, 1] x_A`` (the second column exists for
    active elements only).  ``p0 + p1 s + p2 s^2`` is the polynomial part of
    K_TP(s); the rest is strictly proper, so that `control.interconnect` can
    take it.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> pam.Rubber(280e3, 30.0).realisation().polynomial
    (280000.0, 30.0, 0.0)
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


#: The ``units`` entries that are not units: coefficient lists, flags, nested elements.
_NOT_UNITS = (None, "", "bool", "element", "elements")


def _read_quantities(element) -> None:
    """Each parameter given as a string with units (or a sequence of them) as SI floats."""
    for name, unit in type(element).units.items():
        if unit in _NOT_UNITS or not hasattr(element, name):
            continue
        value = getattr(element, name)
        read = with_units(name, value, unit)
        if read is not value:
            object.__setattr__(element, name, read)


@dataclass(frozen=True)
class Element:
    """Base class of all mount elements (passive); subclasses fill ``numerator`` / ``denominator``.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> isinstance(pam.Rubber(1e5, 10.0), pam.Element)
    True
    """

    kind: ClassVar[str] = ""
    #: SI unit of each scalar parameter, used by system files and by the constructors (a
    #: string such as ``"280 N/mm"`` is read in it); ``None`` marks a coefficient list.
    units: ClassVar[dict] = {}
    #: System-file keys that differ from the field names (none here).
    file_keys: ClassVar[dict] = {}

    is_active: ClassVar[bool] = False
    has_transfer_function: ClassVar[bool] = True

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        check = cls.__dict__.get("__post_init__")
        if check is not None:   # every element reads its quantities before it checks them
            def __post_init__(self, _check=check):
                _read_quantities(self)
                _check(self)
            __post_init__.__doc__ = check.__doc__
            cls.__post_init__ = __post_init__

    # ``numerator`` / ``denominator`` (and ``actuator_numerator`` /
    # ``actuator_denominator`` for active elements) are set by each subclass's
    # ``__post_init__``: the coefficients of K_TP(s) and K_TA(s), highest power first.

    def _set_path(self, numerator, denominator, prefix: str = "", checked: bool = False,
                  given: bool = False):
        """Check and set K_TP(s) (``prefix=""``) or K_TA(s) (``prefix="actuator_"``).

        Polynomials we built are trimmed of exact leading zeros; those the user
        ``given`` are checked as they are.

        A passive path that generates energy somewhere warns (`NonPassiveWarning`)
        unless the element was built with ``allow_active=True`` or the path was
        ``checked`` already (the passive element of a `ParallelActive`).
        """
        label = "K_TA(s)" if prefix else "K(s)"
        trim = (lambda poly: poly) if given else _trim
        num, den = check_transfer_function(f"{type(self).__name__} {label}", trim(numerator),
                                           trim(denominator), passive=not prefix)
        object.__setattr__(self, f"{prefix}numerator", num)
        object.__setattr__(self, f"{prefix}denominator", den)
        if prefix or checked or getattr(self, "allow_active", False):
            return
        if not _negative_bands(num, den)[-1]:  # the cheap exact test: passive
            return
        check = self.passivity()
        if not check.passive:
            low, high = check.negative_bands_hz[0]
            warnings.warn(
                f"{type(self).__name__} K(s) = ({list(num)!r}) / ({list(den)!r}) is not passive: "
                f"its damping Im K(jw)/w is negative from {low:.4g} to {high:.4g} Hz (down to "
                f"{check.min_damping:.4g} N s/m at {check.f_min_damping_hz:.4g} Hz); pass "
                "allow_active=True if the path is meant to be active", NonPassiveWarning,
                stacklevel=4)

    def passivity(self) -> Passivity:
        """Where K(s) (K_TP(s) for an active element) dissipates energy: `passivity`, cached."""
        cached = self.__dict__.get("_passivity")
        if cached is None:
            cached = passivity(self.numerator, self.denominator)
            object.__setattr__(self, "_passivity", cached)
        return cached

    @property
    def is_passive(self) -> bool:
        """``c(w) >= 0`` at all frequencies (see `passivity`)."""
        return self.passivity().passive

    @property
    def tf(self) -> control.TransferFunction:
        """K(s) (K_TP(s) for an active element) as a named SISO `control.TransferFunction`."""
        return control.tf(list(self.numerator), list(self.denominator), name=self.kind,
                          inputs="compression", outputs="force")

    @property
    def static_stiffness(self) -> float:
        """K(0) in N/m."""
        return self.numerator[-1] / self.denominator[-1]

    def dynamic_stiffness(self, f_hz) -> np.ndarray:
        """The dynamic stiffness ``K(j 2 pi f)`` at the frequencies ``f_hz`` (Hz), N/m.

        Parameters
        ----------
        f_hz : float or array_like
            Frequencies in Hz (any shape; finite, >= 0).

        Returns
        -------
        numpy.ndarray
            Complex, the shape of ``f_hz``: ``abs`` is the rate, ``angle`` the loss angle.

        See Also
        --------
        laplace_stiffness : K(s) at complex ``s`` (the kernels' convention)

        Examples
        --------
        >>> import pt_active_mount as pam
        >>> complex(pam.Rubber(280e3, 300.0).dynamic_stiffness(10.0))   # k + j 2 pi f c
        (280000+18849.55592153876j)
        """
        return self.laplace_stiffness(2j * np.pi * frequencies_hz("f_hz", f_hz))

    def laplace_stiffness(self, s) -> np.ndarray:
        """K(s) at the complex frequencies ``s`` (1/s, any shape), vectorised; ``s = j 2 pi f``.

        The Laplace-domain form the formulations use; an engineer's frequency in Hz
        goes to `dynamic_stiffness`.
        """
        s = np.asarray(s, dtype=complex)
        return np.polyval(self.numerator, s) / np.polyval(self.denominator, s)

    def parameters(self) -> dict:
        """The constructor arguments, as saved in system files."""
        return {f.name: getattr(self, f.name) for f in fields(self) if f.init}

    def realisation(self) -> Realisation:
        """K(s) split into its polynomial part and a minimal realisation of the rest.

        Computed once per element (elements are immutable); the arrays are read-only.
        """
        cached = self.__dict__.get("_realisation")
        if cached is None:
            cached = self._realise()
            for array in cached[1:4]:
                array.setflags(write=False)
            object.__setattr__(self, "_realisation", cached)
        return cached

    def _realise(self) -> Realisation:
        polynomial, remainder = _split(self.numerator, self.denominator)
        A, B, C = _observable_form([remainder], self.denominator)
        return Realisation(polynomial, A, B, C, 0.0)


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

    @property
    def actuator_tf(self) -> control.TransferFunction:
        """K_TA(s) = transmitted force / actuator displacement, a named `control.TransferFunction`."""
        return control.tf(list(self.actuator_numerator), list(self.actuator_denominator),
                          name=self.kind + "-actuator", inputs="x_A", outputs="force")

    def actuator_stiffness(self, f_hz) -> np.ndarray:
        """``K_TA(j 2 pi f)``, transmitted force per actuator displacement at ``f_hz`` (Hz), N/m.

        Parameters
        ----------
        f_hz : float or array_like
            Frequencies in Hz (any shape; finite, >= 0).

        Returns
        -------
        numpy.ndarray
            Complex, the shape of ``f_hz``.

        See Also
        --------
        laplace_actuator_stiffness : K_TA(s) at complex ``s``
        """
        return self.laplace_actuator_stiffness(2j * np.pi * frequencies_hz("f_hz", f_hz))

    def laplace_actuator_stiffness(self, s) -> np.ndarray:
        """K_TA(s) at the complex frequencies ``s`` (1/s, any shape), vectorised."""
        s = np.asarray(s, dtype=complex)
        return np.polyval(self.actuator_numerator, s) / np.polyval(self.actuator_denominator, s)

    def _realise(self) -> Realisation:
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
            return Realisation(polynomial, A, B, C, d_a)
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
        return Realisation(polynomial, A, B, C, d_a)


