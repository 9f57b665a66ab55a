"""FRF estimates (H1, H2) with coherence, from measured excitation and response channels.

The spectral densities are scipy's Welch estimates (`scipy.signal.csd`, the same window,
segment length and overlap for every pair): ``G_xy = E[conj(X) Y]``.  With excitations
``x`` and responses ``y``, ``H1 = G_yx G_xx^-1`` (unbiased by noise on ``y``) and, for one
excitation, ``H2 = G_yy / G_xy`` (unbiased by noise on ``x``); the ordinary coherence of a
pair is ``|G_xy|^2 / (G_xx G_yy)``.  With ``n_d`` averages and coherence ``g2`` the random
error of ``|H1|`` is ``sqrt((1 - g2) / (2 g2 n_d))`` (Bendat & Piersol).  Two errors
remain with random excitation even without noise: the window's resolution bias, small where
the half-power bandwidth spans many frequency lines, and the leakage of each segment's
start-up transient, of the order of the mode's decay time over the segment length at a
resonance (it lowers the coherence there); longer segments reduce both.
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np
from scipy import signal

from ..errors import ModelError, ModelTypeError
from ..results import Result, Table
from ..validation import real_number
from .channels import ChannelData

__all__ = ["estimate_frf", "FrfEstimate"]


def _segment_length(nperseg, size, fs) -> int:
    """``nperseg`` checked (default: a power of 2 near an eighth of the record)."""
    if nperseg is None:
        return int(min(size, 2 ** int(np.floor(np.log2(max(size // 8, 16))))))
    if isinstance(nperseg, bool) or not isinstance(nperseg, (int, np.integer)) or nperseg < 16:
        raise ModelError(f"nperseg = {nperseg!r}: must be an integer >= 16 (samples per "
                         "segment)")
    if nperseg > size:
        raise ModelError(f"nperseg = {nperseg}: longer than the record ({size} samples, "
                         f"{size / fs:.6g} s)")
    return int(nperseg)


def _check_window(window, nperseg: int) -> None:
    """``window`` checked: a window `scipy.signal.get_window` makes of ``nperseg`` samples."""
    if not isinstance(window, (str, tuple)):
        raise ModelTypeError(f"window = {window!r:.40}: must be a window name (str) or a "
                             "(name, parameter) tuple, e.g. 'hann' or ('tukey', 0.25)")
    try:
        signal.get_window(window, nperseg)
    except (ValueError, TypeError):
        raise ModelError(f"window = {window!r}: not a window scipy.signal.get_window "
                         "knows (e.g. 'hann', 'boxcar', ('tukey', 0.25))") from None


def _channel_names(key: str, value) -> list:
    """``value`` as a list of channel names: one name (str) or a sequence of them."""
    if isinstance(value, str):
        return [value]
    if isinstance(value, bytes) or not hasattr(value, "__iter__"):
        raise ModelTypeError(f"{key} = {value!r:.60}: must be a channel name or a sequence of "
                             "them")
    names = list(value)
    if not all(isinstance(n, str) for n in names):
        raise ModelTypeError(f"{key} = {value!r:.60}: channel names must be str")
    return names


@dataclass(frozen=True)
class FrfEstimate(Result):
    """FRFs estimated from time data, with the coherence of every pair.

    Attributes
    ----------
    f_hz : ndarray
        The frequency lines, Hz (0 excluded).
    H : ndarray
        Complex, shape ``(outputs, inputs, frequencies)``.
    coherence : ndarray
        Ordinary coherence of each output with each input, same shape, in [0, 1].
    inputs, outputs : tuple of str
    estimator : str
        ``"H1"`` or ``"H2"``.
    averages : int
        The number of (overlapping) segments averaged.
    nperseg : int
    window : str
    overlap : float
    random_error : ndarray
        The standard random error of ``|H|`` relative to ``|H|`` (Bendat & Piersol),
        ``sqrt((1 - g2) / (2 g2 n_d))``.
    unit : str
        The unit of ``H`` when every output shares one and every input another
        (``"rad/m"``, from the channels' units), else ``""``.

    Examples
    --------
    >>> from pt_active_mount import rig
    >>> data = rig.read_channels(rig.sample_campaign()["path"])
    >>> estimate = rig.estimate_frf(data, ["xa_m1"], ["rx"], nperseg=2048)
    >>> estimate.H.shape, estimate.averages
    ((1, 1, 1024), 10)
    """

    f_hz: np.ndarray
    H: np.ndarray
    coherence: np.ndarray
    inputs: tuple
    outputs: tuple
    estimator: str
    averages: int
    nperseg: int
    window: str
    overlap: float
    random_error: np.ndarray
    unit: str = ""

    def frd(self):
        """The estimate as a named ``control.FrequencyResponseData``.

        Returns
        -------
        control.FrequencyResponseData
            Inputs and outputs named as the channels.
        """
        return control.frd(np.array(self.H), 2 * np.pi * self.f_hz, inputs=list(self.inputs),
                           outputs=list(self.outputs))

    def plot(self, **options):
        """The result drawn (`plot_frf_estimate`)."""
        from ..presentation.rig_plots import plot_frf_estimate
        return plot_frf_estimate(self, **options)

    def tables(self) -> tuple:
        rows = []
        for i, out in enumerate(self.outputs):
            for j, inp in enumerate(self.inputs):
                g = self.coherence[i, j]
                rows.append((f"{out}/{inp}", float(g.min()), float(np.median(g)),
                             float(np.median(self.random_error[i, j]))))
        return (Table(f"{self.estimator} over {self.f_hz[0]:.4g}-{self.f_hz[-1]:.4g} Hz: "
                      f"{self.averages} averages of {self.nperseg} samples ({self.window}, "
                      f"{100 * self.overlap:.0f} % overlap)",
                      ("channel", "least coherence", "median coherence",
                       "median random error of |H|"), tuple(rows), ("", ".4f", ".4f", ".2e")),)

    def table(self) -> str:
        return self.tables()[0].text()


def estimate_frf(data: ChannelData, inputs, outputs, nperseg: int | None = None,
                 window: str = "hann", overlap: float = 0.5,
                 estimator: str = "H1") -> FrfEstimate:
    """H1 or H2 FRF estimates, with coherence, from excitation and response channels.

    Parameters
    ----------
    data : ChannelData
        The time histories.
    inputs : sequence of str
        The excitation channels (a force, an actuator command).
    outputs : sequence of str
        The response channels.
    nperseg : int, optional
        Samples per segment (frequency resolution ``fs / nperseg``); default a power of 2
        near an eighth of the record.
    window : str
        Any window `scipy.signal.get_window` knows (``"hann"``, ``"boxcar"``, ...).
    overlap : float
        Overlap of neighbouring segments, 0 <= overlap < 1.
    estimator : {"H1", "H2"}
        H1 (noise on the responses) or H2 (noise on the excitation; one input only).

    Returns
    -------
    FrfEstimate
        ``H``, coherence and random error per output, input and frequency.

    See Also
    --------
    identify_path : a rational model fitted to the estimate
    correlate_frfs : the estimate against the model's FRFs
    ChannelData : the time histories

    Examples
    --------
    >>> import numpy as np, pt_active_mount as pam
    >>> from pt_active_mount import rig
    >>> rng = np.random.default_rng(0)
    >>> x = rng.standard_normal(8192)
    >>> y = 2.0 * x                       # a pure gain of 2
    >>> data = rig.ChannelData(np.arange(x.size) / 100.0, {"F": x, "a": y})
    >>> estimate = rig.estimate_frf(data, ["F"], ["a"], nperseg=256)
    >>> bool(np.allclose(estimate.H, 2.0)), float(estimate.coherence.min()) > 0.999
    (True, True)
    """
    if not isinstance(data, ChannelData):
        raise ModelTypeError(f"data = {data!r:.80}: must be ChannelData (read_channels, "
                             "read_uff(...).time)")
    inputs, outputs = (_channel_names(key, value) for key, value in
                       (("inputs", inputs), ("outputs", outputs)))
    if not inputs or not outputs:
        raise ModelError("inputs and outputs: give at least one channel of each")
    for name in inputs + outputs:
        data[name]
    if estimator not in ("H1", "H2"):
        raise ModelError(f"estimator = {estimator!r}: must be 'H1' or 'H2'")
    if estimator == "H2" and len(inputs) != 1:
        raise ModelError(f"estimator = 'H2': needs one input, got {len(inputs)}; use H1 for "
                         "several excitations")
    overlap = real_number("overlap", overlap, minimum=0.0)
    if overlap >= 1.0:
        raise ModelError(f"overlap = {overlap!r}: must be < 1")
    fs = data.fs
    size = data.t.size
    nperseg = _segment_length(nperseg, size, fs)
    noverlap = int(round(overlap * nperseg))
    _check_window(window, nperseg)
    x = np.array([data[n] for n in inputs])
    y = np.array([data[n] for n in outputs])
    options = dict(fs=fs, window=window, nperseg=nperseg, noverlap=noverlap, detrend=False)
    # G[a, b] = E[conj(A) B]: scipy's csd(a, b) is the cross spectral density of a and b
    f, Gxx = signal.csd(x[:, None, :], x[None, :, :], **options)
    _, Gxy = signal.csd(x[:, None, :], y[None, :, :], **options)  # (inputs, outputs, f)
    _, Gyy = signal.csd(y, y, **options)                          # (outputs, f) auto
    keep = f > 0
    f, Gxx, Gxy, Gyy = f[keep], Gxx[..., keep], Gxy[..., keep], Gyy[..., keep].real
    autos = np.real(np.einsum("iif->if", Gxx))
    if np.any(autos <= 0):
        k = int(np.nonzero(autos <= 0)[0][0])
        raise ModelError(f"input channel {inputs[k]!r} has no power at some frequency lines "
                         f"({int(np.sum(autos[k] <= 0))} of {f.size}); it cannot be an "
                         "excitation")
    silent = [n for n, g in zip(outputs, Gyy) if np.all(g <= 0)]
    if silent:
        raise ModelError(f"output channel {silent[0]!r} is zero throughout (a sensor not "
                         "connected?); it has no FRF and no coherence: leave it out")
    if estimator == "H2" and np.any(np.abs(Gxy[0]) == 0):
        raise ModelError("estimator = 'H2': an output has no cross power with the input at "
                         "some lines (G_yx = 0), where H2 = G_yy / G_yx is undefined; use H1")
    if estimator == "H1":
        # y = H x gives G_xy[a, b] = sum_c G_xx[a, c] H[b, c]: G_xx H^T = G_xy per line
        G = np.moveaxis(Gxx, -1, 0)                  # (f, in, in), G[f, a, c] = E[conj(a) c]
        R = np.moveaxis(Gxy, -1, 0)                  # (f, in, out)
        try:
            H = np.linalg.solve(G, R)                # H^T, (f, in, out)
        except np.linalg.LinAlgError:
            raise ModelError("the input channels are linearly dependent at some frequency "
                             "(the same excitation twice?); H1 needs independent inputs") \
                from None
        H = np.moveaxis(H, 0, -1).swapaxes(0, 1)     # (out, in, f)
    else:
        H = (Gyy / np.conj(Gxy[0]))[:, None, :]     # G_yy / G_yx, G_yx = conj(G_xy)
    power = Gyy[:, None, :] * autos[None, :, :]
    # a line where an output has no power holds nothing coherent with the inputs: 0
    coherence = np.abs(np.swapaxes(Gxy, 0, 1)) ** 2 / np.where(power > 0, power, 1.0)
    coherence = np.clip(np.where(power > 0, coherence, 0.0), 0.0, 1.0)
    segments = 1 + (size - nperseg) // max(nperseg - noverlap, 1)
    with np.errstate(divide="ignore", invalid="ignore"):
        error = np.sqrt((1 - coherence) / (2 * coherence * segments))
    arrays = dict(f_hz=f, H=H, coherence=coherence, random_error=error)
    for value in arrays.values():
        value.flags.writeable = False
    out_units = {data.units.get(n, "") for n in outputs}
    in_units = {data.units.get(n, "") for n in inputs}
    unit = f"{out_units.pop()}/{in_units.pop()}" if len(out_units) == len(in_units) == 1 \
        and "" not in out_units | in_units else ""
    return FrfEstimate(inputs=tuple(inputs), outputs=tuple(outputs), estimator=estimator,
                       unit=unit,
                       averages=int(segments), nperseg=nperseg, window=str(window),
                       overlap=overlap, **arrays)
