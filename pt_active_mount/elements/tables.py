"""Frequency-domain-only mount elements: measured tables and structural damping.

These elements have a complex dynamic stiffness K(j w) but no transfer
function, so only the direct method (Method I) of `frequency_response` can use
them; the state space, the modal method and the eigensolutions refuse them
with a clear message.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, fields
from typing import ClassVar

import numpy as np
from scipy.interpolate import PchipInterpolator

from ..errors import ModelError, NonPassiveWarning
from ..validation import flag, real_number, real_vector
from .base import PASSIVITY_TOLERANCE

__all__ = ["FrequencyDomainElement", "MeasuredStiffness", "StructuralDamping"]


@dataclass(frozen=True)
class FrequencyDomainElement:
    """Base class of elements known only on the imaginary axis ``s = j w``.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> isinstance(pam.StructuralDamping(1e5, 0.1), pam.FrequencyDomainElement)
    True
    """

    kind: ClassVar[str] = ""
    units: ClassVar[dict] = {}
    file_keys: ClassVar[dict] = {}
    is_active: ClassVar[bool] = False
    has_transfer_function: ClassVar[bool] = False

    def parameters(self) -> dict:
        """The constructor arguments, as saved in system files."""
        return {f.name: getattr(self, f.name) for f in fields(self) if f.init}

    @staticmethod
    def _omega(s) -> np.ndarray:
        s = np.asarray(s, dtype=complex)
        if np.any(s.real != 0.0) or np.any(s.imag < 0.0):
            raise ModelError("frequency-domain elements are defined at s = j w with w >= 0 "
                             "only (measured data and structural damping have no Laplace-"
                             "domain form)")
        return s.imag

    def dynamic_stiffness(self, s) -> np.ndarray:
        """K(j w) at ``s = j w`` (any shape, ``w >= 0``), vectorised."""
        raise NotImplementedError

    @property
    def reference_stiffness(self) -> float:
        """A stiffness used only to check that the mounts restrain the body (N/m)."""
        raise NotImplementedError


@dataclass(frozen=True)
class StructuralDamping(FrequencyDomainElement):
    """A hysteretic element ``K(j w) = k (1 + j eta)`` for ``w > 0``, ``K(0) = k``.

    Parameters
    ----------
    k : float
        Storage stiffness, N/m, > 0.
    eta : float
        Loss factor (dimensionless), >= 0.

    Examples
    --------
    >>> from pt_active_mount import StructuralDamping
    >>> complex(StructuralDamping(2e5, 0.1).dynamic_stiffness(10j))
    (200000+20000j)
    """

    kind: ClassVar[str] = "structural"
    units: ClassVar[dict] = {"k": "N/m", "eta": ""}

    k: float
    eta: float

    def __post_init__(self):
        object.__setattr__(self, "k", real_number("k", self.k, minimum=0.0, strict=True))
        object.__setattr__(self, "eta", real_number("eta", self.eta, minimum=0.0))

    def dynamic_stiffness(self, s) -> np.ndarray:
        omega = self._omega(s)
        return self.k * (1.0 + 1j * self.eta * (omega > 0.0))

    @property
    def static_stiffness(self) -> float:
        """``k`` (N/m)."""
        return self.k

    @property
    def reference_stiffness(self) -> float:
        return self.k


def _omega_or_one(omega: np.ndarray) -> np.ndarray:
    """``omega`` with 0 replaced by 1 (a damping ``Im K / w`` at 0 Hz reads as ``Im K``)."""
    return np.where(omega > 0, omega, 1.0)


@dataclass(frozen=True)
class MeasuredStiffness(FrequencyDomainElement):
    """A measured dynamic stiffness table, interpolated smoothly (Method I only).

    Give the frequencies and either ``k`` and ``c`` (``K = k + j w c``) or
    ``magnitude`` and ``loss_angle_deg`` (``K = |K| e^{j phi}``).  The storage
    stiffness ``K' = Re K`` and the loss stiffness ``K'' = Im K`` are
    interpolated with monotone piecewise-cubic (PCHIP) interpolation, which is
    smooth and never overshoots the data.

    Parameters
    ----------
    f_hz : sequence of float
        Strictly increasing, >= 0, at least two points.
    k, c : sequence of float, optional
        Stiffness (N/m; it may be negative in a band, as a hydraulic mount's
        storage stiffness near its fluid resonance) and viscous damping
        (N s/m) at each point.  Measured values are taken as they are: a
        slightly negative damping from noise is kept, with a
        `NonPassiveWarning` (a passive mount has ``c >= 0``;
        `fit_dynamic_stiffness` can enforce that on its fit) unless
        ``allow_active=True``.
    magnitude, loss_angle_deg : sequence of float, optional
        ``|K|`` (N/m, >= 0) and the loss angle in degrees, in (-180, 180].
    extrapolate : bool, optional
        ``False`` (default): a frequency outside the table is an error.
        ``True``: outside the table K' and K'' keep their end values.
    static_stiffness : float, optional
        K(0) in N/m for static analyses; the lowest table point is not K(0),
        so without it the element has no static stiffness.
    allow_active : bool, optional
        Keep negative damping (an active path, or noise) without a warning.

    Examples
    --------
    >>> from pt_active_mount import MeasuredStiffness
    >>> table = MeasuredStiffness([1.0, 10.0, 50.0], k=[2.8e5, 2.9e5, 3.1e5], c=[300, 250, 200])
    >>> round(table.dynamic_stiffness(2j * 3.141592653589793 * 10.0).real)
    290000
    """

    kind: ClassVar[str] = "table"
    #: Keys of the system file that differ from the field names (the file keeps ``frequency_hz``).
    file_keys: ClassVar[dict] = {"f_hz": "frequency_hz"}
    units: ClassVar[dict] = {"f_hz": "Hz", "k": "N/m", "c": "N*s/m", "magnitude": "N/m",
                             "loss_angle_deg": "deg", "extrapolate": "bool",
                             "static_stiffness": "N/m", "allow_active": "bool"}

    f_hz: tuple
    k: tuple | None = None
    c: tuple | None = None
    magnitude: tuple | None = None
    loss_angle_deg: tuple | None = None
    extrapolate: bool = False
    static_stiffness: float | None = None
    allow_active: bool = False

    def __post_init__(self):
        f = real_vector("f_hz", self.f_hz)
        if len(f) < 2:
            raise ModelError(f"f_hz = {list(f)!r}: a table needs at least two points")
        if f[0] < 0.0 or np.any(np.diff(f) <= 0.0):
            raise ModelError(f"f_hz = {list(f)!r}: must be >= 0 and strictly increasing "
                             "(no duplicates)")
        object.__setattr__(self, "f_hz", f)
        pair_kc = self.k is not None or self.c is not None
        pair_ml = self.magnitude is not None or self.loss_angle_deg is not None
        if pair_kc == pair_ml:
            raise ModelError("MeasuredStiffness: give either k and c, or magnitude and "
                             "loss_angle_deg (exactly one of the two forms)")
        names = ("k", "c") if pair_kc else ("magnitude", "loss_angle_deg")
        values = []
        for name in names:
            if getattr(self, name) is None:
                raise ModelError(f"MeasuredStiffness: {names[0]} and {names[1]} go together; "
                                 f"{name} is missing")
            column = real_vector(name, getattr(self, name))
            if len(column) != len(f):
                raise ModelError(f"{name}: has {len(column)} values for {len(f)} frequencies")
            if name == "magnitude" and min(column) < 0.0:
                raise ModelError(f"magnitude = {list(column)!r}: |K| must be >= 0")
            object.__setattr__(self, name, column)
            values.append(np.array(column))
        omega = 2 * np.pi * np.array(f)
        if pair_kc:
            storage, loss = values[0], omega * values[1]
        else:
            if min(values[1]) <= -180.0 or max(values[1]) > 180.0:
                raise ModelError(f"loss_angle_deg = {list(values[1])!r}: must be in (-180, 180]")
            phi = np.radians(values[1])
            storage, loss = values[0] * np.cos(phi), values[0] * np.sin(phi)
        if not isinstance(self.extrapolate, bool):
            raise ModelError(f"extrapolate = {self.extrapolate!r}: must be true or false")
        if self.static_stiffness is not None:
            object.__setattr__(self, "static_stiffness", real_number(
                "static_stiffness", self.static_stiffness, minimum=0.0, strict=True))
        object.__setattr__(self, "allow_active", flag("allow_active", self.allow_active))
        negative = loss < -PASSIVITY_TOLERANCE * np.hypot(storage, loss)
        if np.any(negative) and not self.allow_active:
            k = int(np.argmin(loss / _omega_or_one(omega)))
            warnings.warn(f"MeasuredStiffness: the damping is negative at {int(negative.sum())} "
                          f"of {len(f)} points (down to {loss[k] / _omega_or_one(omega)[k]:.4g} "
                          f"N s/m at {f[k]:g} Hz): not passive (noise?); pass "
                          "allow_active=True to keep it without this warning",
                          NonPassiveWarning, stacklevel=3)
        object.__setattr__(self, "_storage", PchipInterpolator(f, storage, extrapolate=False))
        object.__setattr__(self, "_loss", PchipInterpolator(f, loss, extrapolate=False))
        object.__setattr__(self, "_ends", (storage[[0, -1]], loss[[0, -1]]))

    def dynamic_stiffness(self, s) -> np.ndarray:
        f = self._omega(s) / (2 * np.pi)
        low, high = self.f_hz[0], self.f_hz[-1]
        outside = (f < low * (1 - 1e-12)) | (f > high * (1 + 1e-12))
        if np.any(outside) and not self.extrapolate:
            bad = f[outside]
            raise ModelError(f"frequency {bad.flat[0]:g} Hz is outside the measured table "
                             f"[{low:g}, {high:g}] Hz; extend the data or set extrapolate=True")
        clipped = np.clip(f, low, high)
        return self._storage(clipped) + 1j * self._loss(clipped)

    @property
    def reference_stiffness(self) -> float:
        return self.static_stiffness if self.static_stiffness is not None else \
            float(self._storage(self.f_hz[0]))
