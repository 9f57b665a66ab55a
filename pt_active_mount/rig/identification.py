"""A measured FRF matrix as a stable LTI block: vector fitting of the secondary path.

Every channel ``H_oi(s)`` of the measured matrix is fitted with one set of poles shared by
all channels (Gustavsen & Semlyen's vector fitting, 1999):
``H_oi(s) ~ sum_k r_oik / (s - a_k) + d_oi``.  Each relocation solves, in real arithmetic,
``sum_k c_oik phi_k + d_oi - H_oi sum_k c~_k phi_k = H_oi`` for all channels at once (the
shared ``c~`` from the stacked QR of each channel, "fast" VF), and moves the poles to the
zeros of ``sigma(s) = 1 + sum_k c~_k phi_k`` (the eigenvalues of ``A - b c~^T``); a pole
in the right half-plane is reflected into the left one, so the model is stable by
construction.  Minimum phase is not imposed: the zeros are free, as a secondary path's are.

The order (poles per input) is the smallest even number of poles whose relative RMS error
``sqrt(sum |H^ - H|^2 / sum |H|^2)`` over all channels and frequencies is at most
``tolerance``; the report gives every order tried.  The state space realises each input's
column with its own copy of the poles (real 2x2 blocks for complex pairs), named as the
measurement.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import control
import numpy as np

from ..errors import ModelError, ModelTypeError, PlausibilityWarning
from ..results import Result, Table
from ..validation import frequency_band, real_number

__all__ = ["identify_path", "PathIdentification", "LMS_PHASE_LIMIT_DEG"]

#: The phase error of a secondary-path model beyond which filtered-x LMS diverges, deg.
LMS_PHASE_LIMIT_DEG = 90.0


def _split(poles):
    """Poles as (real ones, complex ones with positive imaginary part)."""
    poles = np.asarray(poles, dtype=complex)
    scale = np.maximum(np.abs(poles), 1e-300)
    real = poles[np.abs(poles.imag) <= 1e-9 * scale].real
    upper = poles[poles.imag > 1e-9 * scale]
    return np.sort(real), upper[np.argsort(upper.imag)]


def _basis(s, real, upper) -> np.ndarray:
    """The real-coefficient partial fractions at ``s``: (K, n)."""
    columns = [1.0 / (s - a) for a in real]
    for a in upper:
        first, second = 1.0 / (s - a), 1.0 / (s - np.conj(a))
        columns += [first + second, 1j * first - 1j * second]
    return np.column_stack(columns)


def _pole_block(real, upper) -> tuple:
    """``(A, b)``: the poles in real block form, ``(sI - A)^-1 b`` giving the basis of
    `_basis` (a 2x2 block ``[[s, w], [-w, s]]`` with ``b = [2, 0]`` per complex pair)."""
    n = real.size + 2 * upper.size
    A, b = np.zeros((n, n)), np.zeros(n)
    k = 0
    for a in real:
        A[k, k], b[k] = a, 1.0
        k += 1
    for a in upper:
        A[k:k + 2, k:k + 2] = [[a.real, a.imag], [-a.imag, a.real]]
        b[k] = 2.0
        k += 2
    return A, b


def _real_rows(matrix) -> np.ndarray:
    return np.concatenate([matrix.real, matrix.imag], axis=0)


def _relocate(s, data, weights, real, upper):
    """One pole relocation of fast vector fitting, all channels sharing the poles."""
    phi = _basis(s, real, upper)                      # (K, n)
    K, n = phi.shape
    blocks, rhs = [], []
    for h, w in zip(data, weights):                   # each channel: (K,)
        A = np.hstack([phi, np.ones((K, 1)), -h[:, None] * phi]) * w
        Q, R = np.linalg.qr(_real_rows(A))
        b = _real_rows((h * w)[:, None])[:, 0]
        blocks.append(R[n + 1:, n + 1:])
        rhs.append((Q.T @ b)[n + 1:])
    tilde, *_ = np.linalg.lstsq(np.vstack(blocks), np.concatenate(rhs), rcond=None)
    # zeros of sigma: eigenvalues of A - b c~^T in the real block form
    A, b = _pole_block(real, upper)
    zeros = np.linalg.eigvals(A - np.outer(b, tilde))
    zeros = np.where(zeros.real > 0, -zeros.real + 1j * zeros.imag, zeros)   # reflect
    zeros = np.where(zeros.real == 0, zeros - 1e-6 * np.abs(zeros), zeros)
    return _split(zeros)


def _residues(s, data, real, upper):
    """Residues and direct terms of every channel for fixed poles: (channels, n), (channels,)."""
    phi = _basis(s, real, upper)
    A = _real_rows(np.hstack([phi, np.ones((phi.shape[0], 1))]))
    B = _real_rows(data.T)
    x, *_ = np.linalg.lstsq(A, B, rcond=None)
    return x[:-1].T, x[-1]


def _evaluate(s, real, upper, residues, direct):
    return (_basis(s, real, upper) @ residues.T).T + direct[:, None]


def _fit(s, data, weights, poles, iterations):
    f_abs = np.abs(s.imag)
    low, high = max(f_abs.min(), 1e-3 * f_abs.max()), f_abs.max()
    pairs = poles // 2
    imag = np.linspace(low, high, pairs) if pairs else np.array([])
    upper = -imag / 100.0 + 1j * imag
    real = np.array([-0.5 * (low + high)]) if poles % 2 else np.array([])
    for _ in range(iterations):
        real, upper = _relocate(s, data, weights, real, upper)
    residues, direct = _residues(s, data, real, upper)
    fitted = _evaluate(s, real, upper, residues, direct)
    error = float(np.sqrt(np.sum(np.abs(fitted - data) ** 2) / np.sum(np.abs(data) ** 2)))
    return real, upper, residues, direct, error


def _state_space(real, upper, residues, direct, outputs, inputs, name):
    """Each input's column realised with its own copy of the poles, named."""
    block, column = _pole_block(real, upper)
    n = column.size
    p, q = len(outputs), len(inputs)
    A = np.kron(np.eye(q), block)
    B = np.kron(np.eye(q), column[:, None])
    C = np.zeros((p, n * q))
    D = np.zeros((p, q))
    for i in range(p):
        for j in range(q):
            C[i, j * n:(j + 1) * n] = residues[i * q + j]
            D[i, j] = direct[i * q + j]
    states = [f"{inputs[j]}_p{k}" for j in range(q) for k in range(n)]
    return control.ss(A, B, C, D, inputs=list(inputs), outputs=list(outputs), states=states,
                      name=name)


@dataclass(frozen=True)
class PathIdentification(Result):
    """A rational, stable model of a measured FRF matrix, and how well it fits.

    Attributes
    ----------
    system : control.StateSpace
        The model, inputs and outputs named as the measurement; ready for `fxlms`,
        `step_bound` (``model=``) and `close_loop`.
    poles : ndarray
        The shared poles (one of each conjugate pair), rad/s; all in the left half-plane.
    order : int
        Poles per input.
    error : float
        Relative RMS error over all channels and frequencies.
    tried : tuple of (int, float)
        Every order tried and its error.
    tolerance : float
    f_hz : ndarray
    channels : tuple of str
        ``output/input`` of each channel.
    magnitude_error_db : ndarray
        ``20 log10(|H^| / |H|)`` per channel and frequency.
    phase_error_deg : ndarray
        ``angle(H^ / H)`` per channel and frequency, deg in (-180, 180].
    measured, fitted : ndarray
        Shape ``(channels, frequencies)``.
    unit : str
        The FRFs' unit, ``""`` when not known.
    phase_warnings : tuple of str
        Channels and bands where the phase error exceeds 90 deg (``LMS_PHASE_LIMIT_DEG``) while the
        channel carries more than 1 % of its largest magnitude.

    Examples
    --------
    >>> import numpy as np, control
    >>> from pt_active_mount import rig
    >>> true = control.ss(control.tf([1.0], [1.0, 0.4, 100.0]), inputs=["u"], outputs=["y"])
    >>> f = np.linspace(0.1, 5.0, 100)
    >>> measured = control.frd(true(2j * np.pi * f).reshape(1, 1, -1), 2 * np.pi * f,
    ...                        inputs=["u"], outputs=["y"])
    >>> fit = rig.identify_path(measured, tolerance=1e-6)
    >>> fit.system.input_labels, fit.order
    (['u'], 2)
    """

    system: object = field(repr=False)
    poles: np.ndarray
    order: int
    error: float
    tried: tuple
    tolerance: float
    f_hz: np.ndarray
    channels: tuple
    magnitude_error_db: np.ndarray
    phase_error_deg: np.ndarray
    measured: np.ndarray
    fitted: np.ndarray
    phase_warnings: tuple
    unit: str = ""

    def phase_error_at(self, f_hz) -> np.ndarray:
        """The phase error of each channel at given frequencies (linear interpolation), deg.

        Parameters
        ----------
        f_hz : array_like
            Frequencies within the measured band, e.g. an order's ``order * rpm / 60``.

        Returns
        -------
        ndarray
            Shape ``(channels, len(f_hz))``.
        """
        f = np.atleast_1d(np.asarray(f_hz, dtype=float))
        if np.any(f < self.f_hz[0]) or np.any(f > self.f_hz[-1]):
            raise ModelError(f"f_hz = {f_hz!r:.80}: outside the measured band "
                             f"{self.f_hz[0]:.4g}-{self.f_hz[-1]:.4g} Hz")
        ratio = self.fitted / self.measured
        return np.degrees(np.angle(np.array([np.interp(f, self.f_hz, r.real)
                                             + 1j * np.interp(f, self.f_hz, r.imag)
                                             for r in ratio])))

    def tables(self) -> tuple:
        summary = Table(f"identified path: {self.order} poles per input, relative RMS error "
                        f"{self.error:.3g} (tolerance {self.tolerance:g})",
                        ("channel", "largest |magnitude error| [dB]",
                         "largest |phase error| [deg]", "median |phase error| [deg]"),
                        tuple((c, float(np.abs(m).max()), float(np.abs(p).max()),
                               float(np.median(np.abs(p))))
                              for c, m, p in zip(self.channels, self.magnitude_error_db,
                                                 self.phase_error_deg)),
                        ("", ".3f", ".2f", ".3f"))
        orders = Table("orders tried (poles per input)", ("poles", "relative RMS error"),
                       tuple((n, e) for n, e in self.tried), ("d", ".3e"))
        return summary, orders

    def table(self) -> str:
        summary, orders = self.tables()
        lines = [summary.text()]
        lines += [f"warning: {w}" for w in self.phase_warnings]
        lines += ["", orders.text()]
        return "\n".join(lines)

    def as_dict(self) -> dict:
        return {"order": self.order, "error": self.error, "tolerance": self.tolerance,
                "tried": [list(t) for t in self.tried],
                "poles": [[p.real, p.imag] for p in self.poles],
                "channels": list(self.channels),
                "max_phase_error_deg": np.abs(self.phase_error_deg).max(axis=1).tolist(),
                "max_magnitude_error_db": np.abs(self.magnitude_error_db).max(axis=1).tolist(),
                "phase_warnings": list(self.phase_warnings)}

    def plot(self, **options):
        """Measured and fitted FRFs with their errors (`plot_identification`)."""
        from ..presentation.rig_plots import plot_identification
        return plot_identification(self, **options)


def _bands(f, mask) -> list:
    """Contiguous runs of ``mask`` as (low, high) frequencies."""
    runs, start = [], None
    for k, flag in enumerate(mask):
        if flag and start is None:
            start = k
        if start is not None and (not flag or k == len(mask) - 1):
            end = k if flag else k - 1
            runs.append((f[start], f[end]))
            start = None
    return runs


def identify_path(measured, order: int | None = None, max_order: int = 40,
                  tolerance: float = 1e-3, iterations: int = 20,
                  weighting: str = "channel", band_hz=None,
                  unit: str = "") -> PathIdentification:
    """A stable rational state-space model of a measured FRF matrix (vector fitting).

    Parameters
    ----------
    measured : control.FrequencyResponseData
        The measured matrix (e.g. `FrfEstimate.frd`, or ``read_uff(...).frf()``), inputs
        and outputs named.
    order : int, optional
        Poles per input (>= 1); default: chosen as the smallest even order whose relative
        RMS error is at most ``tolerance``, trying 2, 4, ... up to ``max_order``.
    max_order : int
        The largest order tried when ``order`` is not given.
    tolerance : float
        The relative RMS error an order must reach to be chosen (> 0).
    iterations : int
        Pole relocations per order (>= 1).
    weighting : {"channel", "none"}
        ``"channel"`` scales each channel by its RMS magnitude, so that small channels are
        fitted as well as large ones; ``"none"`` fits absolute errors.
    band_hz : (float, float), optional
        Fit only the measured frequencies within this band, Hz (leave out what the
        excitation did not reach); default all.
    unit : str
        The FRFs' unit, for tables and figures (``FrfEstimate.unit``).

    Returns
    -------
    PathIdentification
        The named ``control.StateSpace`` (``.system``), its poles, the error per channel and
        frequency (magnitude in dB, phase in deg) and every order tried.

    Warns
    -----
    PlausibilityWarning
        Where no order tried reaches ``tolerance``, and where the phase error of a channel
        exceeds 90 deg (LMS diverges there) while it carries more than 1 % of its largest
        magnitude.

    See Also
    --------
    estimate_frf : the FRFs from time data
    fxlms : takes ``model=identification.system``
    step_bound : the step bound with the identified model
    secondary_path : the model's own path, to compare

    Examples
    --------
    >>> import numpy as np, control, pt_active_mount as pam
    >>> from pt_active_mount import rig
    >>> true = control.ss(control.tf([1.0, 2.0], [1.0, 0.4, 100.0]), inputs=["u"],
    ...                   outputs=["y"])
    >>> f = np.linspace(0.1, 5.0, 200)
    >>> measured = control.frd(true(2j * np.pi * f).reshape(1, 1, -1), 2 * np.pi * f,
    ...                        inputs=["u"], outputs=["y"])
    >>> fit = rig.identify_path(measured, tolerance=1e-8)
    >>> fit.order, bool(np.allclose(fit.poles, true.poles()[true.poles().imag > 0]))
    (2, True)
    """
    if not isinstance(measured, control.FrequencyResponseData):
        raise ModelTypeError(f"measured = {measured!r:.80}: must be a "
                             "control.FrequencyResponseData (FrfEstimate.frd(), "
                             "read_uff(...).frf())")
    omega = np.asarray(measured.omega, dtype=float)
    data3 = np.asarray(measured.frdata)
    if band_hz is not None:
        low, high = frequency_band("band_hz", band_hz)
        keep = (omega >= 2 * np.pi * low) & (omega <= 2 * np.pi * high)
        if keep.sum() < 4:
            raise ModelError(f"band_hz = {band_hz!r}: must be (low, high) holding at least 4 "
                             f"measured frequencies (it holds {int(keep.sum())})")
        omega, data3 = omega[keep], data3[:, :, keep]
    if omega.size < 4 or np.any(omega <= 0):
        raise ModelError(f"measured: {omega.size} frequencies, the lowest {omega.min():.4g} "
                         "rad/s; give at least 4 positive frequencies")
    if not np.all(np.isfinite(data3)):
        raise ModelError("measured: holds NaN or infinite values")
    if np.any(data3 == 0):
        a, b, k = (int(i[0]) for i in np.nonzero(data3 == 0))
        raise ModelError(f"measured: {measured.output_labels[a]}/{measured.input_labels[b]} is "
                         f"exactly 0 at {omega[k] / (2 * np.pi):.6g} Hz; a measured FRF never is "
                         "(a line left empty?): leave that frequency out (band_hz)")
    tolerance = real_number("tolerance", tolerance, minimum=0.0, strict=True)
    for key, value, least in (("max_order", max_order, 1), ("iterations", iterations, 1)):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < least:
            raise ModelError(f"{key} = {value!r}: must be an integer >= {least}")
    if order is not None and (isinstance(order, bool) or not isinstance(order, (int, np.integer))
                              or order < 1):
        raise ModelError(f"order = {order!r}: must be an integer >= 1 (poles per input)")
    # a relocation solves 2 n + 1 real unknowns per channel from 2 K real equations; with
    # fewer than twice as many equations as unknowns the poles interpolate the data
    most = (omega.size - 1) // 2
    if order is not None and order > most:
        raise ModelError(f"order = {order}: more poles than {omega.size} measured frequencies "
                         f"support (at most {most}: 2 n + 1 unknowns per channel against "
                         "2 K real values, at least twice as many)")
    if weighting not in ("channel", "none"):
        raise ModelError(f"weighting = {weighting!r}: must be 'channel' or 'none'")
    outputs, inputs = list(measured.output_labels), list(measured.input_labels)
    p, q = len(outputs), len(inputs)
    data = data3.reshape(p * q, -1)
    s = 1j * omega
    rms = np.sqrt(np.mean(np.abs(data) ** 2, axis=1))
    if np.any(rms == 0):
        raise ModelError("measured: a channel is zero at every frequency; leave it out")
    weights = 1.0 / rms if weighting == "channel" else np.ones(p * q)
    candidates = [order] if order is not None else list(range(2, min(max_order, most) + 1, 2))
    if not candidates:
        raise ModelError(f"measured: {omega.size} frequencies support no pole pair (2 poles "
                         "need at least 5); measure more lines")
    tried, best = [], None
    with np.errstate(all="ignore"):
        for n in candidates:
            fit = _fit(s, data, weights, n, iterations)
            tried.append((n, fit[-1]))
            if best is None or fit[-1] < best[1][-1]:
                best = (n, fit)
            if fit[-1] <= tolerance:
                best = (n, fit)
                break
    n, (real, upper, residues, direct, error) = best
    if error > tolerance:
        capped = (f" (max_order = {max_order} capped at {most} by the {omega.size} "
                  "frequencies)" if order is None and max_order > most else "")
        warnings.warn(f"identify_path: no order up to {candidates[-1]} poles{capped} reaches "
                      f"the tolerance {tolerance:g}; the best, {n} poles, leaves {error:.3g} "
                      "(noisy data, or a delay the poles cannot follow)", PlausibilityWarning,
                      stacklevel=2)
    fitted = _evaluate(s, real, upper, residues, direct)
    ratio = fitted / data
    magnitude_db = 20 * np.log10(np.abs(ratio))
    phase = np.degrees(np.angle(ratio))
    f = omega / (2 * np.pi)
    channels = tuple(f"{o}/{i}" for o in outputs for i in inputs)
    notes = []
    for c, name in enumerate(channels):
        strong = np.abs(data[c]) > 0.01 * np.abs(data[c]).max()
        bad = strong & (np.abs(phase[c]) > LMS_PHASE_LIMIT_DEG)
        if bad.any():
            bands = ", ".join(f"{lo:.4g}-{hi:.4g} Hz" for lo, hi in _bands(f, bad))
            notes.append(f"{name}: phase error beyond {LMS_PHASE_LIMIT_DEG:g} deg over {bands} "
                         "(FxLMS diverges at an order there)")
    for note in notes:
        warnings.warn(f"identify_path: {note}", PlausibilityWarning, stacklevel=2)
    system = _state_space(real, upper, residues, direct, outputs, inputs,
                          f"identified_{'_'.join(inputs)}")
    poles = np.concatenate([real.astype(complex), upper])
    arrays = dict(poles=poles, f_hz=f, magnitude_error_db=magnitude_db, phase_error_deg=phase,
                  measured=data.copy(), fitted=fitted)
    for value in arrays.values():
        value.flags.writeable = False
    return PathIdentification(system=system, order=int(n), error=float(error),
                              tried=tuple((int(a), float(b)) for a, b in tried),
                              tolerance=tolerance, channels=channels,
                              phase_warnings=tuple(notes), unit=str(unit), **arrays)
