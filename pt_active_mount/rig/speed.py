"""The engine speed from a tacho, and a channel's spectrum over that speed (rpm x frequency).

A tacho gives pulses at fixed crank angles; each rising crossing of a trigger level is
timed by linear interpolation between samples, and the speed between two pulses is
``60 / (pulses per revolution * interval)`` rpm.  The colour map is the short-time
spectrum of a channel (`scipy.signal.stft`), each segment placed at its mean speed; exact
order cuts are `track_orders` at the speed found here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import signal

from ..errors import ModelError, ModelTypeError
from ..results import Result, Table
from ..validation import real_number
from .channels import ChannelData
from .estimation import _segment_length

__all__ = ["rpm_from_tacho", "rpm_frequency_map", "RpmFrequencyMap"]


def rpm_from_tacho(t, tacho, pulses_per_revolution: int, level: float | None = None):
    """The engine speed from a tacho: pulse times by level crossing, then rpm over time.

    Each rising crossing of ``level`` is timed by linear interpolation between samples;
    one revolution takes ``pulses_per_revolution`` intervals, so the speed between two
    pulses is ``60 / (pulses_per_revolution * interval)``, placed at the interval's middle
    and interpolated (linearly, held at the ends) onto ``t``.

    Parameters
    ----------
    t : array_like
        Sample times, s.
    tacho : array_like
        The tacho signal (any units).
    pulses_per_revolution : int
        Pulses per crank revolution (>= 1).
    level : float, optional
        The trigger level; default halfway between the signal's 1st and 99th percentiles.

    Returns
    -------
    ndarray
        The speed at each time, rpm.

    See Also
    --------
    track_orders : order cuts at this speed
    rpm_frequency_map : a colour map over rpm and frequency

    Examples
    --------
    >>> import numpy as np, pt_active_mount as pam
    >>> from pt_active_mount import rig
    >>> t = np.arange(0, 1, 1e-4)
    >>> tacho = (np.sin(2 * np.pi * 25.0 * 2 * t) > 0).astype(float)   # 2 pulses per rev
    >>> rpm = rig.rpm_from_tacho(t, tacho, 2)
    >>> float(np.round(np.median(rpm)))
    1500.0
    """
    t = np.asarray(t, dtype=float)
    tacho = np.asarray(tacho, dtype=float)
    if t.ndim != 1 or tacho.shape != t.shape or t.size < 3:
        raise ModelError(f"t and tacho: must be 1-D of the same length (got {t.shape} and "
                         f"{tacho.shape})")
    if isinstance(pulses_per_revolution, bool) or not isinstance(
            pulses_per_revolution, (int, np.integer)) or pulses_per_revolution < 1:
        raise ModelError(f"pulses_per_revolution = {pulses_per_revolution!r}: must be an "
                         "integer >= 1")
    if level is None:
        low, high = np.percentile(tacho, [1, 99])
        level = 0.5 * (low + high)
    level = real_number("level", level)
    above = tacho >= level
    rising = np.flatnonzero(~above[:-1] & above[1:])
    if rising.size < 3:
        raise ModelError(f"tacho: {rising.size} rising crossings of level {level:.6g}; "
                         "need at least 3 pulses (check the level and the channel)")
    fraction = (level - tacho[rising]) / (tacho[rising + 1] - tacho[rising])
    times = t[rising] + fraction * (t[rising + 1] - t[rising])
    intervals = np.diff(times)
    rpm = 60.0 / (pulses_per_revolution * intervals)
    middles = 0.5 * (times[1:] + times[:-1])
    return np.interp(t, middles, rpm)


@dataclass(frozen=True)
class RpmFrequencyMap(Result):
    """A channel's spectrum over engine speed: rpm x frequency, amplitude per line.

    Attributes
    ----------
    rpm : ndarray
        The mean speed of each segment, rpm.
    f_hz : ndarray
        The frequency lines, Hz.
    amplitude : ndarray
        Shape ``(segments, frequencies)``: the amplitude spectrum of each segment (a sine
        of amplitude A on a line reads A), in the channel's unit.
    channel, unit : str

    Examples
    --------
    >>> from pt_active_mount import rig
    >>> data = rig.read_channels(rig.sample_campaign()["runup"])
    >>> speed = rig.rpm_from_tacho(data.t, data["tacho"], 1)
    >>> rig.rpm_frequency_map(data, "rx", speed).amplitude.shape[1]
    65
    """

    rpm: np.ndarray
    f_hz: np.ndarray
    amplitude: np.ndarray
    channel: str
    unit: str

    def tables(self) -> tuple:
        peak = np.unravel_index(np.argmax(self.amplitude), self.amplitude.shape)
        return (Table(f"{self.channel}: rpm x frequency map", ("quantity", "value"),
                      (("segments", len(self.rpm)),
                       ("speeds [rpm]", f"{self.rpm.min():.0f}-{self.rpm.max():.0f}"),
                       ("frequency resolution [Hz]", f"{self.f_hz[1] - self.f_hz[0]:.4g}"),
                       ("peak", f"{self.amplitude[peak]:.4g} {self.unit} at "
                                f"{self.f_hz[peak[1]]:.4g} Hz, {self.rpm[peak[0]]:.0f} rpm"))),)

    def table(self) -> str:
        return self.tables()[0].text()

    def plot(self, **options):
        """The map as a colour image in dB (`plot_rpm_frequency_map`)."""
        from ..presentation.rig_plots import plot_rpm_frequency_map
        return plot_rpm_frequency_map(self, **options)


def rpm_frequency_map(data: ChannelData, channel: str, rpm, nperseg: int | None = None,
                      overlap: float = 0.5, window: str = "hann") -> RpmFrequencyMap:
    """The spectrum of a channel per time segment, against the speed of that segment.

    Parameters
    ----------
    data : ChannelData
    channel : str
        The channel to map.
    rpm : array_like
        Speed at each sample (`rpm_from_tacho`, or a measured rpm channel).
    nperseg : int, optional
        Samples per segment; default a power of 2 near 1/32 of the record.
    overlap : float
        Overlap of neighbouring segments, 0 <= overlap < 1.
    window : str
        A window `scipy.signal.get_window` knows.

    Returns
    -------
    RpmFrequencyMap
        The amplitude per segment and line, with each segment's mean speed.

    See Also
    --------
    rpm_from_tacho : the speed from a tacho channel
    track_orders : exact order cuts

    Examples
    --------
    >>> import numpy as np, pt_active_mount as pam
    >>> from pt_active_mount import rig
    >>> t = np.arange(0, 4, 1e-3)
    >>> rpm = 900 + 450 * t
    >>> theta = 2 * np.pi * np.cumsum(rpm / 60) * 1e-3
    >>> data = rig.ChannelData(t, {"a": 2.0 * np.cos(2 * theta)})
    >>> m = rig.rpm_frequency_map(data, "a", rpm, nperseg=512)
    >>> bool(1.5 < m.amplitude.max() < 2.1)
    True
    """
    if not isinstance(data, ChannelData):
        raise ModelTypeError(f"data = {data!r:.80}: must be ChannelData")
    values = data[channel]
    rpm = np.asarray(rpm, dtype=float)
    if rpm.shape != values.shape or not np.all(np.isfinite(rpm)):
        raise ModelError(f"rpm: must give a finite speed per sample ({values.size}), got shape "
                         f"{rpm.shape}")
    overlap = real_number("overlap", overlap, minimum=0.0)
    if overlap >= 1.0:
        raise ModelError(f"overlap = {overlap!r}: must be < 1")
    size = values.size
    if nperseg is None:
        nperseg = int(min(size, 2 ** int(np.floor(np.log2(max(size // 32, 16))))))
    nperseg = _segment_length(nperseg, size, data.fs)
    step = max(nperseg - int(round(overlap * nperseg)), 1)
    f, times, Z = signal.stft(values, fs=data.fs, window=window, nperseg=nperseg,
                              noverlap=nperseg - step, boundary=None, padded=False,
                              detrend=False, scaling="spectrum")
    # scaling="spectrum": |Z| of a sine of amplitude A on a line is A / 2
    amplitude = 2.0 * np.abs(Z).T
    starts = np.arange(amplitude.shape[0]) * step
    running = np.concatenate([[0.0], np.cumsum(rpm)])
    speeds = (running[starts + nperseg] - running[starts]) / nperseg   # each segment's mean
    arrays = dict(rpm=speeds, f_hz=f, amplitude=amplitude)
    for value in arrays.values():
        value.flags.writeable = False
    return RpmFrequencyMap(channel=channel, unit=data.units.get(channel, ""), **arrays)
