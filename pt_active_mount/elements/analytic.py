"""Analytic elements: Voigt rubber ``k + c s``, any rational K(s) (Eq. 2), and any passive
path in parallel with any actuator path."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import control
import numpy as np

from ..errors import ModelError, ModelTypeError
from ..validation import flag, real_number
from .base import ActiveElement, Element, check_transfer_function
from .tables import FrequencyDomainElement

__all__ = ["Rubber", "Rational", "ParallelActive", "as_element"]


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
    >>> complex(Rubber(k=280e3, c=30.0).laplace_stiffness(1j * 10.0))    # at s = 10j rad/s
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
        self._set_path(Rubber.coefficients(k, c), [1.0])

    @staticmethod
    def coefficients(k, c, name: str = "rubber") -> np.ndarray:
        """Numerator ``[c, k]`` of ``K(s) = k + c s`` for scalars or arrays of ``k`` and ``c``.

        The one place the Voigt law is written: the element and the batched
        sweeps both use it.

        Parameters
        ----------
        k, c : float or array_like
            Stiffness (N/m) and damping (N s/m), finite, >= 0, not both 0.
        name : str
            The element's label, for the message.

        Examples
        --------
        >>> from pt_active_mount import Rubber
        >>> Rubber.coefficients([1e5, 2e5], [10.0, 20.0]).tolist()
        [[10.0, 100000.0], [20.0, 200000.0]]
        """
        k, c = np.asarray(k, dtype=float), np.asarray(c, dtype=float)
        bad = ~np.isfinite(k) | ~np.isfinite(c) | (k < 0) | (c < 0) | ((k == 0) & (c == 0))
        if np.any(bad):
            first = np.flatnonzero(np.ravel(bad))[0]
            raise ModelError(f"element {name}: k = {float(np.ravel(k)[first])!r}, c = "
                             f"{float(np.ravel(c)[first])!r}: k and c must be finite, >= 0 and "
                             "not both 0")
        return np.stack(np.broadcast_arrays(c, k), axis=-1)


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
    allow_active : bool
        Accept a K(s) whose damping ``Im K(j w) / w`` is negative somewhere
        (it generates energy); without it such an element warns
        (`NonPassiveWarning`).

    Examples
    --------
    >>> from pt_active_mount import Rational
    >>> element = Rational([1.0, 3.0e3, 1.0e6], [1.0e-3, 1.0])
    >>> round(element.static_stiffness)
    1000000
    """

    kind: ClassVar[str] = "rational"
    units: ClassVar[dict] = {"numerator": None, "denominator": None, "allow_active": "bool"}

    numerator: tuple
    denominator: tuple
    allow_active: bool = False

    def __post_init__(self):
        object.__setattr__(self, "allow_active", flag("allow_active", self.allow_active))
        self._set_path(self.numerator, self.denominator, given=True)

    @classmethod
    def from_tf(cls, tf, allow_active: bool = False) -> "Rational":
        """Wrap a SISO `control.TransferFunction` (continuous time) as an element."""
        if not isinstance(tf, control.TransferFunction):
            raise ModelTypeError(f"tf = {tf!r}: must be a control.TransferFunction")
        if tf.ninputs != 1 or tf.noutputs != 1 or not tf.isctime():
            raise ModelError(f"tf = {tf!r}: must be a SISO continuous-time transfer function")
        return cls(tuple(np.asarray(tf.num[0][0], float)), tuple(np.asarray(tf.den[0][0], float)),
                   allow_active)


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
    >>> float(m.laplace_actuator_stiffness(0.0).real)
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
        if not passive.has_transfer_function:
            raise ModelTypeError(f"passive = {passive!r}: must be a transfer-function element "
                                 "(Rubber, Rational, Hydraulic, ...); a measured table or "
                                 "structural damping has no K(s) for the state space")
        if passive.is_active:
            raise ModelError(f"passive = {passive!r}: must be a passive element")
        object.__setattr__(self, "passive", passive)
        self._set_path(passive.numerator, passive.denominator, checked=True)
        num, den = check_transfer_function("ParallelActive K_TA(s)", self.actuator_numerator,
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

    Parameters
    ----------
    value : Element, FrequencyDomainElement or control.TransferFunction
        The element, or a SISO transfer function K(s) (N/m) to wrap in `Rational`.
    name : str
        The parameter's name, for the message.

    Returns
    -------
    Element
        ``value`` if it is an element already, else a `Rational` wrapping the transfer
        function.

    See Also
    --------
    Rational : the element of any rational ``K(s)``
    Mount : takes elements or transfer functions

    Examples
    --------
    >>> import control
    >>> import pt_active_mount as pam
    >>> pam.core.as_element(control.tf([30.0, 280e3], [1.0]))
    Rational(numerator=(30.0, 280000.0), denominator=(1.0,), allow_active=False)
    """
    if isinstance(value, (Element, FrequencyDomainElement)):
        return value
    if isinstance(value, control.TransferFunction):
        return Rational.from_tf(value)
    raise ModelTypeError(f"{name} = {value!r}: must be a mount element (Rubber, Rational, "
                         "Hydraulic, MeasuredStiffness, ...) or a control.TransferFunction")
