"""Frequency-domain-only mount elements: measured tables and structural damping.

These elements have a complex dynamic stiffness K(j w) but no transfer
function, so only the direct method (Method I) of `frf` can use
them; the state space, the modal method and the eigensolutions refuse them
with a clear message.
"""

from __future__ import annotations

import dataclasses
import warnings
from dataclasses import dataclass, fields
from typing import ClassVar

import numpy as np
from scipy.interpolate import PchipInterpolator

from ..errors import ModelError, ModelTypeError, NonPassiveWarning
from ..validation import flag, frequencies_hz, real_number, real_vector
from .base import PASSIVITY_TOLERANCE

__all__ = ["FrequencyDomainElement", "MeasuredStiffness", "StructuralDamping",
           "AmplitudeDependentStiffness"]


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

    def dynamic_stiffness(self, f_hz) -> np.ndarray:
        """The dynamic stiffness ``K(j 2 pi f)`` at the frequencies ``f_hz`` (Hz), N/m.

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
        laplace_stiffness : the same at ``s = j w`` (the kernels' convention)
        """
        return self.laplace_stiffness(2j * np.pi * frequencies_hz("f_hz", f_hz))

    def laplace_stiffness(self, s) -> np.ndarray:
        """K(j w) at ``s = j w`` (1/s, any shape, ``w >= 0``), vectorised."""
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
    >>> complex(StructuralDamping(2e5, 0.1).dynamic_stiffness(1.0))
    (200000+20000j)
    """

    kind: ClassVar[str] = "structural"
    units: ClassVar[dict] = {"k": "N/m", "eta": ""}

    k: float
    eta: float

    def __post_init__(self):
        object.__setattr__(self, "k", real_number("k", self.k, minimum=0.0, strict=True))
        object.__setattr__(self, "eta", real_number("eta", self.eta, minimum=0.0))

    def laplace_stiffness(self, s) -> np.ndarray:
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
    >>> round(table.laplace_stiffness(2j * 3.141592653589793 * 10.0).real)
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

    def laplace_stiffness(self, s) -> np.ndarray:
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


def _grid_weights(nodes: np.ndarray, value: float, name: str, extrapolate: bool):
    """Indices and weights of linear interpolation at ``value`` between sorted ``nodes``."""
    if len(nodes) == 1:
        if value != nodes[0] and not extrapolate:
            raise ModelError(f"{name} = {value:g}: the tables are measured at {nodes[0]:g} only; "
                             "choose that value or set extrapolate=True")
        return (0, 0), (1.0, 0.0)
    if not nodes[0] <= value <= nodes[-1]:
        if not extrapolate:
            raise ModelError(f"{name} = {value:g}: outside the measured range "
                             f"[{nodes[0]:g}, {nodes[-1]:g}]; set extrapolate=True to hold the "
                             "nearest table")
        value = min(max(value, nodes[0]), nodes[-1])
    k = int(np.clip(np.searchsorted(nodes, value) - 1, 0, len(nodes) - 2))
    t = (value - nodes[k]) / (nodes[k + 1] - nodes[k])
    return (k, k + 1), (1.0 - t, t)


@dataclass(frozen=True)
class AmplitudeDependentStiffness(FrequencyDomainElement):
    """Measured K(f) at several excitation amplitudes (and preloads), at one operating point.

    Each table is a `MeasuredStiffness`; between the measured amplitudes (and
    preloads) K' and K'' are interpolated linearly, so the result is monotone
    between the nodes and equals each table at its node.  The element is
    evaluated at its operating point ``amplitude`` (and ``preload``), which
    `with_operating_point` changes (per load case, for instance).  Method I only.

    Parameters
    ----------
    tables : sequence of MeasuredStiffness
        One table per measured amplitude (and preload); with preloads they must
        form a full grid (every amplitude at every preload).
    amplitudes : sequence of float
        The displacement amplitude of each table, m (> 0).
    preloads : sequence of float, optional
        The static preload of each table, N.
    amplitude : float, optional
        The operating amplitude, m; required before evaluating.
    preload : float, optional
        The operating preload, N (required when the tables have preloads).
    extrapolate : bool
        Outside the measured amplitudes (preloads) hold the nearest table
        instead of refusing.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> low = pam.MeasuredStiffness([1.0, 50.0], k=[2.8e5, 3.0e5], c=[300.0, 250.0])
    >>> high = pam.MeasuredStiffness([1.0, 50.0], k=[2.4e5, 2.6e5], c=[400.0, 350.0])
    >>> element = pam.AmplitudeDependentStiffness((low, high), (0.1e-3, 1.0e-3),
    ...                                           amplitude=0.55e-3)
    >>> round(float(element.laplace_stiffness(2j * 3.141592653589793 * 1.0).real))
    260000
    """

    kind: ClassVar[str] = "amplitude-tables"
    units: ClassVar[dict] = {"tables": "elements", "amplitudes": "m", "preloads": "N",
                             "amplitude": "m", "preload": "N", "extrapolate": "bool"}

    tables: tuple
    amplitudes: tuple
    preloads: tuple | None = None
    amplitude: float | None = None
    preload: float | None = None
    extrapolate: bool = False

    def __post_init__(self):
        tables = tuple(self.tables) if isinstance(self.tables, (list, tuple)) else None
        if not tables or not all(isinstance(t, MeasuredStiffness) for t in tables):
            raise ModelTypeError(f"tables = {self.tables!r}: must be a sequence of "
                                 "MeasuredStiffness")
        object.__setattr__(self, "tables", tables)
        amplitudes = real_vector("amplitudes", self.amplitudes, len(tables))
        if min(amplitudes) <= 0:
            raise ModelError(f"amplitudes = {list(amplitudes)!r}: must be > 0")
        object.__setattr__(self, "amplitudes", amplitudes)
        keys = list(amplitudes)
        if self.preloads is not None:
            preloads = real_vector("preloads", self.preloads, len(tables))
            object.__setattr__(self, "preloads", preloads)
            keys = list(zip(amplitudes, preloads))
        if len(set(keys)) != len(keys):
            raise ModelError("tables: two tables at the same amplitude (and preload)")
        a_nodes = np.unique(amplitudes)
        p_nodes = np.unique(self.preloads) if self.preloads is not None else np.zeros(1)
        if len(a_nodes) * len(p_nodes) != len(tables):
            raise ModelError(f"tables: {len(tables)} tables do not form a full grid of "
                             f"{len(a_nodes)} amplitudes x {len(p_nodes)} preloads")
        object.__setattr__(self, "extrapolate", flag("extrapolate", self.extrapolate))
        for name in ("amplitude", "preload"):
            value = getattr(self, name)
            if value is not None:
                object.__setattr__(self, name, real_number(name, value,
                                                           minimum=0.0 if name == "amplitude"
                                                           else None))
        if self.preloads is None and self.preload is not None:
            raise ModelError(f"preload = {self.preload!r}: the tables have no preloads")
        index = {key: k for k, key in enumerate(keys)}
        grid = [[index[(a, p) if self.preloads is not None else a] for p in p_nodes]
                for a in a_nodes]
        object.__setattr__(self, "_grid", (a_nodes, p_nodes, np.array(grid)))

    def with_operating_point(self, amplitude=None, preload=None):
        """The same tables at another operating amplitude (m) and preload (N)."""
        return dataclasses.replace(
            self, amplitude=self.amplitude if amplitude is None else amplitude,
            preload=self.preload if preload is None else preload)

    def table_at(self, amplitude: float, preload: float | None = None) -> MeasuredStiffness:
        """The measured table at a node (for fitting per amplitude): exactly that table."""
        keys = list(self.amplitudes) if self.preloads is None else \
            list(zip(self.amplitudes, self.preloads))
        for k, key in enumerate(keys):
            a, p = (key, None) if self.preloads is None else key
            if np.isclose(a, amplitude, rtol=1e-12, atol=0.0) and (
                    p is None or (preload is not None and np.isclose(p, preload, rtol=1e-12,
                                                                       atol=1e-12))):
                return self.tables[k]
        raise ModelError(f"amplitude = {amplitude!r}, preload = {preload!r}: not a "
                         f"measured node; the nodes are {keys}")

    def _weights(self):
        a_nodes, p_nodes, grid = self._grid
        if self.amplitude is None:
            raise ModelError("AmplitudeDependentStiffness: no operating amplitude; use "
                             "with_operating_point(amplitude=...)")
        if self.preloads is not None and self.preload is None:
            raise ModelError("AmplitudeDependentStiffness: no operating preload; use "
                             "with_operating_point(preload=...)")
        ia, wa = _grid_weights(a_nodes, self.amplitude, "amplitude", self.extrapolate)
        ip, wp = _grid_weights(p_nodes, self.preload if self.preloads is not None else 0.0,
                               "preload", self.extrapolate)
        return [(grid[i, j], u * v) for i, u in zip(ia, wa) for j, v in zip(ip, wp) if u * v]

    def laplace_stiffness(self, s) -> np.ndarray:
        return sum(w * self.tables[k].laplace_stiffness(s) for k, w in self._weights())

    @property
    def static_stiffness(self):
        """K(0) at the operating point: interpolated from the tables' ``static_stiffness``."""
        statics = [self.tables[k].static_stiffness for k, _ in self._weights()]
        if any(v is None for v in statics):
            return None
        return float(sum(w * v for (_, w), v in zip(self._weights(), statics)))

    @property
    def reference_stiffness(self) -> float:
        return float(sum(w * self.tables[k].reference_stiffness for k, w in self._weights()))
