"""Experimental modal analysis: modes from a measured FRF matrix.

**Poles** come from the least-squares complex-frequency estimator (LSCF, Guillaume et al.,
IMAC 2003) in its common-denominator form: every receptance ``H_c`` (a channel: one
response over one reference) is ``N_c(z) / D(z)`` with ``z = exp(-j w dt)``,
``dt = pi / w_max`` and real polynomial coefficients, ``D`` of degree ``n`` (the model order)
with its leading coefficient 1.  The linearised error ``w_c (N_c - H_c D)`` (``w_c`` one over
the channel's RMS, so each channel counts alike) is least squares in the coefficients; the
numerators drop out of the normal equations, ``sum_c (T_c - S_c^T R^-1 S_c) a = 0``, so one
small solve per order gives ``D``, its roots ``z_r`` the poles ``lambda_r = -ln(z_r) / dt``.
The numerators follow as ``N_c = -R^-1 S_c a`` and each pole's residues as
``N_c(z_r) / (D'(z_r) (-dt z_r))``.

**Stabilisation**: the orders ``2, 4, ..., max_order`` are solved; each pole is compared with
the nearest pole of the order before: *stable* when its frequency moved less than
``tolerances["frequency"]`` (relative), its damping ratio less than
``tolerances["damping"]`` (relative) and the MAC of its residue vectors (every channel) is at
least ``tolerances["mac"]``.  **Selection** (no hand-picking): stable poles within the band
with damping below ``zeta_max`` are grouped by frequency (within the frequency tolerance of
the group's median); a group stable at ``min_stable`` orders or more is a physical mode, its
pole the median frequency and damping of the group.

**Refinement**: the selected poles are refined by least squares over their frequencies and
damping ratios with the residues eliminated (variable projection, each channel weighted by
its RMS): the LSCF's linearised error biases damping where modes lie close, the FRFs'
own error does not.

**Residues** (LSFD): with the selected poles fixed, every channel is fitted in least squares
as ``sum_r [A_r / (j w - lambda_r) + conj(A_r) / (j w - conj(lambda_r))] + U + L / (j w)^2``
(``U`` the upper residual, the modes above the band; ``L`` the lower one, those below).
**Scaling**: where a reference was also measured as a response (a driving point, same node
and axis), the shapes are scaled to unit modal mass, ``phi_p^2 = 2 j w_d A_pp`` at the
driving point and ``phi_o = 2 j w_d A_op / phi_p`` elsewhere (``w_d = Im lambda``, the
proportional-damping relation; with mounts whose damping is not proportional the shapes are
complex and the scaling the usual measured one).  Without a driving point each shape is the
dominant singular vector of its residue matrix, its largest entry 1.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import control
import numpy as np
from scipy.optimize import least_squares

from ..errors import ModelError, ModelTypeError
from ..results import Result, Table
from ..validation import frequency_band, real_number
from .correlation import MeasuredModes, _DIRECTIONS, _coordinates, mac
from .uff import UffData, _parse_dof

__all__ = ["identify_modes", "ModalIdentification", "STABILISATION_TOLERANCES"]

#: The default stabilisation tolerances: frequency and damping relative, MAC the least.
STABILISATION_TOLERANCES = {"frequency": 0.01, "damping": 0.05, "mac": 0.98}

#: How each measured kind becomes a receptance: the power of ``j w`` to divide by.
_POWERS = {"receptance": 0, "mobility": 1, "accelerance": 2}

#: Stabilisation codes: new, frequency, frequency + damping, frequency + shape, all stable.
_CODES = ("new", "frequency", "damping", "shape", "stable")


def _measured(frf, coordinates, kind):
    """(receptance FRD, coordinates, kind): from a `UffData` or a named FRD of ``kind``."""
    if isinstance(frf, UffData):
        if coordinates is not None or kind is not None:
            raise ModelError("identify_modes: a UffData brings its nodes and FRF kind; give "
                             "coordinates and kind only with a FrequencyResponseData")
        return frf.frf("receptance"), _coordinates(frf.nodes), frf.frf_kind
    if not isinstance(frf, control.FrequencyResponseData):
        raise ModelTypeError(f"frf = {frf!r:.80}: must be UffData (read_uff) or a "
                             "control.FrequencyResponseData named '<node>:<direction>'")
    if kind not in _POWERS:
        raise ModelError(f"kind = {kind!r}: say what the FRFs are: 'receptance' (m/N), "
                         "'mobility' (m/s/N) or 'accelerance' (m/s^2/N)")
    if coordinates is None:
        raise ModelError("coordinates = None: give the nodes' coordinates (node -> (x, y, z), "
                         "m), as UffData.nodes")
    w = np.asarray(frf.omega, dtype=float)
    if np.any(w <= 0):
        raise ModelError(f"frf: frequency {w.min() / 2 / np.pi:g} Hz: the FRFs must start "
                         "above 0 Hz (a receptance is not defined from an accelerance there)")
    data = np.asarray(frf.frdata, dtype=complex) / (1j * w) ** _POWERS[kind]
    receptance = control.frd(data, w, inputs=frf.input_labels, outputs=frf.output_labels)
    return receptance, _coordinates(coordinates), kind


def _dofs_of(labels, what):
    return tuple(_parse_dof(f"{what} {label!r}", label) for label in labels)


def _lscf(w, data, orders):
    """Poles and residues of every order: one tuple (poles, residues) per order.

    ``data`` is (channels, frequencies) of receptances; ``poles`` those with positive
    frequency and negative real part, ``residues`` (channels, poles).
    """
    dt = np.pi / w.max()
    n_max = max(orders)
    basis = np.exp(-1j * np.outer(w, dt) * np.arange(n_max + 1))           # (K, n+1)
    weights = 1.0 / np.sqrt(np.mean(np.abs(data) ** 2, axis=1))             # (C,)
    h = data * weights[:, None]
    R = (basis.conj().T @ basis).real
    S = -np.einsum("kj,ck,kl->cjl", basis.conj(), h, basis).real
    T = np.einsum("kj,ck,kl->jl", basis.conj(), np.abs(h) ** 2, basis).real
    found = []
    for n in orders:
        Rn, Sn = R[:n + 1, :n + 1], S[:, :n + 1, :n + 1]
        RS = np.linalg.solve(Rn, Sn)                                        # (C, n+1, n+1)
        M = T[:n + 1, :n + 1] - np.einsum("cji,cjl->il", Sn, RS)
        a = np.append(np.linalg.solve(M[:n, :n], -M[:n, n]), 1.0)
        z = np.roots(a[::-1])
        lam = -np.log(z) / dt
        keep = (lam.imag > 0) & (lam.real < 0) & (lam.imag < w.max())
        z, lam = z[keep], lam[keep]
        numerators = -RS @ a                                               # (C, n+1)
        powers = z[None, :] ** np.arange(n + 1)[:, None]                   # (n+1, P)
        derivative = (np.arange(1, n + 1) * a[1:]) @ (z[None, :] ** np.arange(n)[:, None])
        residues = (numerators @ powers) / (derivative * (-dt * z)) / weights[:, None]
        order = np.argsort(lam.imag)
        found.append((lam[order], residues[:, order]))
    return found


def _stability(found, tolerances):
    """Each order's stabilisation code index per pole (see ``_CODES``)."""
    codes = [np.zeros(found[0][0].size, dtype=int)]
    for (lam, res), (prev, prev_res) in zip(found[1:], found[:-1]):
        code = np.zeros(lam.size, dtype=int)
        if prev.size:
            f, f0 = np.abs(lam), np.abs(prev)
            nearest = np.argmin(np.abs(f[:, None] - f0[None, :]), axis=1)
            df = np.abs(f - f0[nearest]) / f
            zeta, zeta0 = -lam.real / f, -prev.real / f0
            dz = np.abs(zeta - zeta0[nearest]) / np.maximum(zeta, 1e-12)
            shapes = mac(res, prev_res)[np.arange(lam.size), nearest] if lam.size else df
            freq = df <= tolerances["frequency"]
            damp = dz <= tolerances["damping"]
            shape = shapes >= tolerances["mac"]
            code = np.where(freq, 1, 0)
            code = np.where(freq & damp, 2, code)
            code = np.where(freq & shape, 3, code)
            code = np.where(freq & damp & shape, 4, code)
        codes.append(code)
    return codes


def _select(found, codes, orders, band, zeta_max, min_stable, tolerance):
    """The physical poles: groups of stable poles, each its median frequency and damping."""
    rows = []
    for order, (lam, _), code in zip(orders, found, codes):
        f = np.abs(lam) / (2 * np.pi)
        zeta = -lam.real / np.abs(lam)
        for k in np.flatnonzero((code == 4) & (f >= band[0]) & (f <= band[1]) &
                                (zeta > 0) & (zeta < zeta_max)):
            rows.append((f[k], zeta[k], order))
    groups = []
    for f, zeta, order in sorted(rows):
        if groups and abs(f - np.median(groups[-1][0])) <= tolerance * f:
            groups[-1][0].append(f)
            groups[-1][1].append(zeta)
            groups[-1][2].add(order)
        else:
            groups.append(([f], [zeta], {order}))
    chosen = [(float(np.median(fs)), float(np.median(zs)), len(os_)) for fs, zs, os_ in groups
              if len(os_) >= min_stable]
    return chosen


def _poles(f_hz, zeta):
    w_n = 2 * np.pi * f_hz
    return -zeta * w_n + 1j * w_n * np.sqrt(1 - zeta ** 2)


def _columns(w, poles):
    """The LSFD basis at ``w``: (frequencies, 2 modes + 2), complex."""
    s = 1j * w[:, None]
    first, second = 1.0 / (s - poles[None, :]), 1.0 / (s - poles.conj()[None, :])
    return np.hstack([first + second, 1j * (first - second), np.ones((w.size, 1)),
                      1.0 / s ** 2])


def _refine(w, data, f_hz, zeta):
    """The selected poles refined: least squares over frequency and damping, residues and
    residuals eliminated (variable projection), each channel weighted by its RMS."""
    h = data / np.sqrt(np.mean(np.abs(data) ** 2, axis=1))[:, None]
    B = np.vstack([h.T.real, h.T.imag])
    m = f_hz.size

    def misfit(p):
        columns = _columns(w, _poles(f_hz * np.exp(p[:m]), zeta * np.exp(p[m:])))
        A = np.vstack([columns.real, columns.imag])
        x, *_ = np.linalg.lstsq(A, B, rcond=None)
        return (A @ x - B).ravel()

    p = least_squares(misfit, np.zeros(2 * m), method="lm").x
    f_new, zeta_new = f_hz * np.exp(p[:m]), zeta * np.exp(p[m:])
    # a pole the data cannot hold (pushed beyond critical damping) keeps its LSCF value
    keep = (zeta_new < 1) & np.isfinite(f_new) & np.isfinite(zeta_new)
    return np.where(keep, f_new, f_hz), np.where(keep, zeta_new, zeta)


def _lsfd(w, data, poles):
    """Residues (channels, modes) and the upper and lower residuals (channels,)."""
    columns = _columns(w, poles)
    A = np.vstack([columns.real, columns.imag])
    B = np.vstack([data.T.real, data.T.imag])
    x, *_ = np.linalg.lstsq(A, B, rcond=None)
    m = poles.size
    residues = (x[:m] + 1j * x[m:2 * m]).T
    fitted = (columns @ x).T
    return residues, x[2 * m], x[2 * m + 1], fitted


def identify_modes(frf, coordinates=None, *, kind: str | None = None, band_hz=None,
                   max_order: int = 48, tolerances=None, zeta_max: float = 0.3,
                   min_stable: int | None = None,
                   name: str = "EMA") -> "ModalIdentification":
    """Modal parameters of a measured FRF matrix: poles, stabilisation, shapes (LSCF + LSFD).

    Parameters
    ----------
    frf : UffData or control.FrequencyResponseData
        The measured FRFs: a UFF file as read (`read_uff`: its nodes and FRF kind are used),
        or a matrix with inputs and outputs named ``"<node>:<direction>"`` (`dof_name`).
    coordinates : dict, optional
        With a FrequencyResponseData: node -> ``(x, y, z)``, m.
    kind : {"receptance", "mobility", "accelerance"}, optional
        With a FrequencyResponseData: what its FRFs are (SI: m/N, m/s/N, m/s^2/N).
    band_hz : (float, float), optional
        The band to fit, Hz; default the measured one.
    max_order : int
        The highest model order of the stabilisation (even, >= 4); default 48.
    tolerances : dict, optional
        ``"frequency"``, ``"damping"`` (relative) and ``"mac"`` (the least); default
        `STABILISATION_TOLERANCES`.
    zeta_max : float
        The largest damping ratio of a physical mode (default 0.3).
    min_stable : int, optional
        The orders at which a mode must be stable; default a fifth of the orders, at least 3.
    name : str
        The modes' name.

    Returns
    -------
    ModalIdentification
        Its ``modes`` (`MeasuredModes`) go to `correlate_modes`, `update_model` and `write_uff`.

    See Also
    --------
    plot_stabilisation : the stabilisation diagram
    correlate_modes : the identified modes against the model's

    Examples
    --------
    >>> from pt_active_mount import rig
    >>> ema = rig.identify_modes(rig.read_uff(rig.sample_campaign()["uff"]), band_hz=(3, 60))
    >>> ema.modes.frequencies_hz.round(2).tolist()
    [6.22, 10.24, 10.5, 18.2, 25.04, 28.87, 38.61]
    """
    measured, coordinates, kind = _measured(frf, coordinates, kind)
    outputs = _dofs_of(measured.output_labels, "output")
    inputs = _dofs_of(measured.input_labels, "input")
    if not isinstance(max_order, (int, np.integer)) or isinstance(max_order, bool) \
            or max_order < 4 or max_order % 2:
        raise ModelError(f"max_order = {max_order!r}: must be an even whole number >= 4")
    tolerances = {**STABILISATION_TOLERANCES, **(tolerances or {})}
    unknown = sorted(set(tolerances) - set(STABILISATION_TOLERANCES))
    if unknown:
        raise ModelError(f"tolerances: {unknown} not known; give 'frequency', 'damping', 'mac'")
    for key, value in tolerances.items():
        value = real_number(f"tolerances['{key}']", value)
        if not 0 < value < 1:
            raise ModelError(f"tolerances['{key}'] = {value:g}: must be in (0, 1)")
        tolerances[key] = value
    zeta_max = real_number("zeta_max", zeta_max)
    if not 0 < zeta_max < 1:
        raise ModelError(f"zeta_max = {zeta_max:g}: must be in (0, 1)")
    w_all = np.asarray(measured.omega, dtype=float)
    f_all = w_all / (2 * np.pi)
    band = (f_all.min(), f_all.max()) if band_hz is None else frequency_band("band_hz", band_hz)
    inside = (f_all >= band[0] - 1e-9) & (f_all <= band[1] + 1e-9)
    orders = tuple(range(2, max_order + 1, 2))
    if inside.sum() < max_order + 2:
        raise ModelError(f"band_hz = ({band[0]:g}, {band[1]:g}): {int(inside.sum())} "
                         f"frequencies inside, fewer than max_order + 2 = {max_order + 2}; "
                         "widen the band or lower max_order")
    min_stable = max(3, len(orders) // 5) if min_stable is None else min_stable
    if not isinstance(min_stable, (int, np.integer)) or not 1 <= min_stable <= len(orders):
        raise ModelError(f"min_stable = {min_stable!r}: must be a whole number in 1.."
                         f"{len(orders)} (the orders solved)")
    w = w_all[inside]
    data = np.asarray(measured.frdata, dtype=complex)[:, :, inside]
    if not np.all(np.isfinite(data)):
        raise ModelError("frf: NaN or inf in the FRFs within the band; nothing can be fitted")
    channels = data.reshape(-1, w.size)
    if np.any(np.all(channels == 0, axis=1)):
        k = int(np.flatnonzero(np.all(channels == 0, axis=1))[0])
        o, i = divmod(k, len(inputs))
        raise ModelError(f"frf: the FRF of {measured.output_labels[o]} over "
                         f"{measured.input_labels[i]} is zero throughout the band")
    found = _lscf(w, channels, orders)
    codes = _stability(found, tolerances)
    chosen = _select(found, codes, orders, band, zeta_max, min_stable, tolerances["frequency"])
    if not chosen:
        raise ModelError(f"identify_modes: no pole is stable at {min_stable} or more of the "
                         f"orders 2..{max_order} within {band[0]:g}-{band[1]:g} Hz; raise "
                         "max_order, loosen the tolerances or check the FRFs")
    f_r, zeta_r = _refine(w, channels, np.array([c[0] for c in chosen]),
                          np.array([c[1] for c in chosen]))
    poles = _poles(f_r, zeta_r)
    residues, upper, lower, fitted = _lsfd(w, channels, poles)
    error = float(np.sqrt(np.sum(np.abs(fitted - channels) ** 2) /
                          np.sum(np.abs(channels) ** 2)))
    matrices = residues.T.reshape(poles.size, len(outputs), len(inputs))
    shapes, drives = _shapes(matrices, poles, outputs, inputs)
    modes = MeasuredModes(f_r, zeta_r, shapes, outputs, coordinates, name=name)
    return ModalIdentification(
        modes, measured, band, orders, tuple(lam for lam, _ in found),
        tuple(np.asarray(c) for c in codes), tolerances, min_stable,
        tuple(c[2] for c in chosen), matrices, upper.reshape(len(outputs), len(inputs)),
        lower.reshape(len(outputs), len(inputs)), error, drives, kind)


def _shapes(matrices, poles, outputs, inputs):
    """Mode shapes (outputs, modes) and each mode's driving point (``None`` without one)."""
    drives = []
    for i, (node, direction) in enumerate(inputs):
        for o, (n, d) in enumerate(outputs):
            if n == node and abs(d) == abs(direction):
                drives.append((o, i, np.sign(d) * np.sign(direction)))
    shapes, used = [], []
    for r, A in enumerate(matrices):
        scale = 2j * poles[r].imag
        if drives:
            o, i, sign = max(drives, key=lambda d: abs(matrices[r][d[0], d[1]]))
            square = sign * scale * A[o, i]
            phi_ref = np.sqrt(square)
            if phi_ref.real < 0:
                phi_ref = -phi_ref
            shapes.append(scale * A[:, i] / phi_ref)
            used.append(inputs[i])
        else:
            u, _, _ = np.linalg.svd(A)
            shape = u[:, 0]
            shapes.append(shape / shape[np.argmax(np.abs(shape))])
            used.append(None)
    return np.column_stack(shapes), tuple(used)


@dataclass(frozen=True)
class ModalIdentification(Result):
    """Modes identified from measured FRFs (`identify_modes`), with their stabilisation.

    Attributes
    ----------
    modes : MeasuredModes
        The selected modes at the response DOFs (unit modal mass where ``driving_points``
        names a reference, else the largest entry 1).
    frf : control.FrequencyResponseData
        The measured receptances fitted (m/N).
    band_hz : tuple
    orders : tuple of int
        The model orders of the stabilisation.
    poles : tuple of ndarray
        Each order's poles (rad/s, positive frequency, stable).
    codes : tuple of ndarray
        Each pole's stabilisation: 0 new, 1 frequency, 2 + damping, 3 + shape (not damping),
        4 stable in all three.
    tolerances : dict
    min_stable : int
    stable_orders : tuple of int
        Per mode, the orders at which it was stable.
    residues : ndarray
        ``(modes, outputs, inputs)``: the LSFD residues, m/N/s.
    upper, lower : ndarray
        ``(outputs, inputs)``: the upper (m/N) and lower (m/N s^2 ... per (j w)^2) residuals.
    error : float
        The relative RMS error of the fitted FRFs in the band.
    driving_points : tuple
        Per mode, the reference ``(node, direction)`` that scaled it, or ``None``.
    kind : str
        What the FRFs given were.

    Examples
    --------
    >>> from pt_active_mount import rig
    >>> ema = rig.identify_modes(rig.read_uff(rig.sample_campaign()["uff"]), band_hz=(3, 60))
    >>> ema.scaled, ema.frf.noutputs, ema.frf.ninputs, ema.residues.shape
    (False, 12, 2, (7, 12, 2))
    """

    modes: MeasuredModes
    frf: object
    band_hz: tuple
    orders: tuple
    poles: tuple
    codes: tuple
    tolerances: dict
    min_stable: int
    stable_orders: tuple
    residues: np.ndarray
    upper: np.ndarray
    lower: np.ndarray
    error: float
    driving_points: tuple
    kind: str = field(default="receptance")

    def __post_init__(self):
        for name in ("residues", "upper", "lower"):
            value = np.array(getattr(self, name))
            value.flags.writeable = False
            object.__setattr__(self, name, value)
        object.__setattr__(self, "tolerances", dict(self.tolerances))

    @property
    def scaled(self) -> bool:
        """Whether every shape is scaled to unit modal mass (a driving point for each)."""
        return all(d is not None for d in self.driving_points)

    def mpc(self) -> np.ndarray:
        """The modal phase collinearity of each shape (1: a real, normal mode; 0: none)."""
        shapes = self.modes.shapes
        values = []
        for phi in shapes.T:
            centred = np.column_stack([phi.real, phi.imag])
            sv = np.linalg.svd(centred, compute_uv=False)
            values.append(((sv[0] ** 2 - sv[1] ** 2) / (sv[0] ** 2 + sv[1] ** 2)) ** 2
                          if sv[0] > 0 else 0.0)
        return np.array(values)

    def synthesized(self):
        """The fitted FRFs (receptance, m/N) on the band's frequencies, named as measured."""
        w_all = np.asarray(self.frf.omega, dtype=float)
        f_all = w_all / (2 * np.pi)
        w = w_all[(f_all >= self.band_hz[0] - 1e-9) & (f_all <= self.band_hz[1] + 1e-9)]
        columns = _columns(w, _poles(self.modes.frequencies_hz, self.modes.damping_ratios))
        m = self.residues.shape[0]
        data = (np.einsum("km,moi->oik", columns[:, :m], self.residues.real) +
                np.einsum("km,moi->oik", columns[:, m:2 * m], self.residues.imag) +
                columns[None, None, :, 2 * m] * self.upper[:, :, None] +
                columns[None, None, :, 2 * m + 1] * self.lower[:, :, None])
        return control.frd(data, w, inputs=self.frf.input_labels,
                           outputs=self.frf.output_labels)

    def tables(self) -> tuple:
        mpc = self.mpc()
        scale = {None: "largest entry 1"}
        rows = tuple((k + 1, float(f), 100 * float(z), int(n), float(p),
                      scale.get(d, "unit modal mass" if d is None else
                                f"unit modal mass ({d[0]}:{_DIRECTIONS[d[1]]})"))
                     for k, (f, z, n, p, d) in enumerate(zip(
                         self.modes.frequencies_hz, self.modes.damping_ratios,
                         self.stable_orders, mpc, self.driving_points)))
        return (Table(f"{self.modes.name}: {len(rows)} modes from {self.frf.noutputs} x "
                      f"{self.frf.ninputs} FRFs, {self.band_hz[0]:g}-{self.band_hz[1]:g} Hz "
                      f"(LSCF orders 2-{self.orders[-1]}, fit error {100 * self.error:.2f} %)",
                      ("#", "f [Hz]", "zeta [%]", "stable orders", "MPC", "shapes scaled to"),
                      rows, ("d", ".3f", ".3f", "d", ".3f", "s")),)

    def table(self) -> str:
        return self.tables()[0].text()

    def as_dict(self) -> dict:
        return {"frequencies_hz": self.modes.frequencies_hz.tolist(),
                "damping_ratios": self.modes.damping_ratios.tolist(),
                "stable_orders": list(self.stable_orders), "mpc": self.mpc().tolist(),
                "scaled": self.scaled, "error": self.error, "band_hz": list(self.band_hz),
                "max_order": self.orders[-1]}

    def plot(self, **kwargs):
        """The stabilisation diagram (`plot_stabilisation`)."""
        from ..presentation.rig_plots import plot_stabilisation
        return plot_stabilisation(self, **kwargs)
