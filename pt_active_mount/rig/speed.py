"""The engine speed from a tacho, and a channel's spectrum over that speed (rpm x frequency).

A tacho gives pulses at fixed crank angles (`tacho_pulses`): a Schmitt trigger finds them,
a line through each rise times it, implausibly close pulses and glitches are rejected and a
lost pulse is counted.  The crank angle is interpolated between the pulses (order cuts
locked to the crank: ``track_orders(..., angle=pulses.angle(t))``), and the speed is the
slope of a quadratic through it over a window of pulses.  The colour map is the short-time
spectrum of a channel (`scipy.signal.stft`), each segment placed at its mean speed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import signal

from ..errors import ModelError, ModelTypeError
from ..results import Result, Table
from ..validation import float_array, real_number
from .channels import ChannelData
from .estimation import _check_window, _segment_length

__all__ = ["rpm_from_tacho", "tacho_pulses", "TachoPulses", "rpm_frequency_map",
           "RpmFrequencyMap"]


#: The highest engine speed a tacho is taken to show, rpm: pulses closer than one
#: pulse interval at this speed are noise, not pulses.
_MAX_RPM = 15000.0
#: Hysteresis of the trigger, as a fraction of the signal's swing (1st to 99th percentile):
#: a pulse counts when the signal rises from below ``level - h`` to above ``level + h``.
_HYSTERESIS = 0.2
#: An interval further than this from the local median interval is an outlier (a missed
#: or an extra pulse, a glitch): left out of the speed, counted, and the pulse count kept.
_OUTLIER = 0.3


@dataclass(frozen=True)
class TachoPulses:
    """The pulses of a tacho: their times and their crank angles, and what was rejected.

    Attributes
    ----------
    times : ndarray
        The accepted pulse times, s (each where a line through its rise crosses the level).
    angles : ndarray
        The crank angle of each pulse, rad (0 at the first; ``2 pi / pulses`` apart, with
        the pulses a missed one left out counted in).
    pulses_per_revolution : int
    rejected : int
        Crossings rejected: closer than the minimum interval, or intervals that were
        outliers against their neighbours.
    level, hysteresis : float
        The trigger level and half-width of its band, in the signal's units.

    Examples
    --------
    >>> import numpy as np
    >>> from pt_active_mount import rig
    >>> t = np.arange(0, 1, 1e-4)
    >>> pulses = rig.tacho_pulses(t, np.sin(2 * np.pi * 20.0 * t), 1)
    >>> round(float(np.median(pulses.rpm(t))))
    1200
    """

    times: np.ndarray
    angles: np.ndarray
    pulses_per_revolution: int
    rejected: int
    level: float
    hysteresis: float

    def rpm(self, t) -> np.ndarray:
        """The speed at the times ``t``, rpm.

        The slope of a quadratic through the crank angle over a window of pulses (one
        revolution, and at least 4 intervals), at the window's mean time: exact at any
        constant acceleration, and it averages a pickup's timing jitter and a wheel's
        tooth spacing out (five pulses give a fifth of a two-pulse difference's spread).
        Interpolated linearly onto ``t``; the first and last windows' quadratics reach out
        to the first and last pulse, and the speed is held beyond them.
        """
        shape = np.shape(t)
        t = np.atleast_1d(np.asarray(t, dtype=float)).ravel()
        width = min(max(self.pulses_per_revolution, 4), self.times.size - 1) + 1
        times = np.lib.stride_tricks.sliding_window_view(self.times, width)
        angles = np.lib.stride_tricks.sliding_window_view(self.angles, width)
        centre = times.mean(axis=1)
        tau = (times - centre[:, None]) / (times[:, -1] - times[:, 0])[:, None]  # scaled
        powers = np.stack([np.ones_like(tau), tau, tau ** 2], axis=2)          # (k, m, 3)
        coefficients = np.linalg.solve(np.einsum("kmi,kmj->kij", powers, powers),
                                       np.einsum("kmi,km->ki", powers, angles)[..., None])[..., 0]
        span = times[:, -1] - times[:, 0]
        omega = coefficients[:, 1] / span                                      # rad/s at centre
        rpm = np.interp(t, centre, 60.0 * omega / (2 * np.pi))
        # before the first window's centre and after the last's, that window's own quadratic
        # (its slope out to the first and last pulse, held beyond them)
        for k, outside in ((0, t < centre[0]), (-1, t > centre[-1])):
            tau = (np.clip(t[outside], self.times[0], self.times[-1]) - centre[k]) / span[k]
            rpm[outside] = 60.0 * (coefficients[k, 1] + 2 * coefficients[k, 2] * tau) \
                / span[k] / (2 * np.pi)
        return rpm.reshape(shape)

    def angle(self, t) -> np.ndarray:
        """The crank angle at the times ``t``, rad: the pulses' angles interpolated linearly
        between pulse times (locked to the crank, so no drift builds up), and continued at
        the first and last interval's speed outside them."""
        t = np.asarray(t, dtype=float)
        theta = np.interp(t, self.times, self.angles)
        first = (self.angles[1] - self.angles[0]) / (self.times[1] - self.times[0])
        last = (self.angles[-1] - self.angles[-2]) / (self.times[-1] - self.times[-2])
        theta = np.where(t < self.times[0], self.angles[0] + first * (t - self.times[0]), theta)
        return np.where(t > self.times[-1], self.angles[-1] + last * (t - self.times[-1]),
                        theta)


def _crossing_times(t, x, first, last, level) -> np.ndarray:
    """Where the least-squares line through samples ``first[k]..last[k]`` crosses ``level``."""
    lengths = last - first + 1
    index = np.repeat(first, lengths) + (np.arange(lengths.sum())
                                         - np.repeat(np.cumsum(lengths) - lengths, lengths))
    tau = t[index] - np.repeat(t[first], lengths)                # relative: epoch times too
    y = x[index]
    starts = np.cumsum(lengths) - lengths
    n = lengths.astype(float)
    st, sy = np.add.reduceat(tau, starts), np.add.reduceat(y, starts)
    stt, sty = np.add.reduceat(tau * tau, starts), np.add.reduceat(tau * y, starts)
    slope = (n * sty - st * sy) / (n * stt - st * st)
    intercept = (sy - slope * st) / n
    return t[first] + (level - intercept) / slope


def _running_median(intervals: np.ndarray, width: int = 9) -> np.ndarray:
    """The median of each interval's neighbourhood (``width`` intervals, held at the ends)."""
    width = min(width, intervals.size) | 1
    padded = np.pad(intervals, width // 2, mode="edge")
    return np.median(np.lib.stride_tricks.sliding_window_view(padded, width), axis=1)


def tacho_pulses(t, tacho, pulses_per_revolution: int, level: float | None = None,
                 max_rpm: float = _MAX_RPM) -> TachoPulses:
    """The pulses of a tacho signal, robust to a real pickup's noise.

    A pulse is a rise from below ``level - h`` to above ``level + h`` (a Schmitt trigger,
    ``h`` a fifth of the signal's swing between its 1st and 99th percentiles), timed where
    a least-squares line through the samples of the rise (the last below the band to the
    first above it) crosses ``level``: between two samples, their interpolation.
    A pulse closer to the previous one than one interval at ``max_rpm`` is rejected; so is
    an interval more than 30 % from the median of its neighbours (a glitch), while an
    interval about k times the median counts k pulses (a missed one).

    Parameters
    ----------
    t : array_like
        Sample times, s (finite, increasing).
    tacho : array_like
        The tacho signal (any units), one value per time.
    pulses_per_revolution : int
        Pulses per crank revolution (>= 1).
    level : float, optional
        The trigger level; default halfway between the signal's 1st and 99th percentiles.
    max_rpm : float
        The highest speed the tacho can show, rpm (default 15000).

    Returns
    -------
    TachoPulses
        Pulse times and crank angles; ``.rpm(t)`` and ``.angle(t)``.

    See Also
    --------
    rpm_from_tacho : the speed alone
    track_orders : order cuts, with ``angle=`` locked to these pulses

    Examples
    --------
    >>> import numpy as np
    >>> from pt_active_mount import rig
    >>> t = np.arange(0, 2, 1e-4)
    >>> noisy = np.sin(2 * np.pi * 20 * t) + 0.05 * np.random.default_rng(1).standard_normal(t.size)
    >>> pulses = rig.tacho_pulses(t, noisy, 1)                       # 40 turns, the first at t = 0
    >>> len(pulses.times), round(float(np.median(pulses.rpm(t))))
    (39, 1200)
    """
    t = float_array("t", t, "must be the sample times, s")
    tacho = float_array("tacho", tacho, "must be the tacho signal's samples")
    if t.ndim != 1 or tacho.shape != t.shape or t.size < 3:
        raise ModelError(f"t and tacho: must be 1-D of the same length (got {t.shape} and "
                         f"{tacho.shape})")
    if not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        k = int(np.flatnonzero(~np.isfinite(t) | np.r_[False, np.diff(t) <= 0])[0])
        raise ModelError(f"t[{k}] = {t[k]:g}: sample times must be finite and increasing")
    if not np.all(np.isfinite(tacho)):
        k = int(np.flatnonzero(~np.isfinite(tacho))[0])
        raise ModelError(f"tacho[{k}] = {tacho[k]:g}: the tacho signal must be finite")
    if isinstance(pulses_per_revolution, bool) or not isinstance(
            pulses_per_revolution, (int, np.integer)) or pulses_per_revolution < 1:
        raise ModelError(f"pulses_per_revolution = {pulses_per_revolution!r}: must be an "
                         "integer >= 1")
    max_rpm = real_number("max_rpm", max_rpm, minimum=0.0, strict=True)
    low, high = np.percentile(tacho, [1, 99])
    level = 0.5 * (low + high) if level is None else real_number("level", level)
    h = _HYSTERESIS * (high - low)
    # the Schmitt trigger, vectorised: the samples beyond the band, -1 below and +1 above;
    # a pulse is a +1 that follows a -1 among them
    beyond = np.flatnonzero((tacho < level - h) | (tacho > level + h))
    state = np.where(tacho[beyond] > level + h, 1, -1)
    fired = beyond[1:][(state[1:] == 1) & (state[:-1] == -1)]
    # timed where a straight line through the rise (the last sample below the band to the
    # first above it, every sample between lying in the band) crosses the level: with two
    # samples the interpolation between them, with many a least-squares line that averages
    # the pickup's noise out
    armed = beyond[:-1][(state[1:] == 1) & (state[:-1] == -1)]
    times = _crossing_times(t, tacho, armed, fired, level)
    shortest = 60.0 / (pulses_per_revolution * max_rpm)
    keep = np.r_[True, np.diff(times) >= shortest][:times.size]
    rejected = int(np.sum(~keep))
    times = times[keep]
    if times.size < 3:
        raise ModelError(f"tacho: {times.size} pulses through level {level:.6g} (band "
                         f"+-{h:.3g}); need at least 3 pulses (check the level and the channel)")
    # an interval far from a whole number of its neighbours' median ends in a glitch: that
    # pulse is dropped (its interval joins the next) until none is left
    for _ in range(times.size):
        intervals = np.diff(times)
        typical = _running_median(intervals)
        count = np.maximum(np.rint(intervals / typical), 1.0)    # pulses each interval spans
        off = np.flatnonzero(np.abs(intervals / (count * typical) - 1.0) > _OUTLIER)
        if off.size == 0 or times.size <= 3:
            break
        times = np.delete(times, off[:1] + 1)    # one at a time: a glitch skews its window
        rejected += 1
    angles = 2 * np.pi / pulses_per_revolution * np.r_[0.0, np.cumsum(count)]
    for array in (times, angles):
        array.setflags(write=False)
    return TachoPulses(times, angles, int(pulses_per_revolution), rejected, float(level),
                       float(h))


def rpm_from_tacho(t, tacho, pulses_per_revolution: int, level: float | None = None,
                   max_rpm: float = _MAX_RPM):
    """The engine speed from a tacho: its pulses (`tacho_pulses`), then rpm over time.

    The speed between two pulses is ``60 / (pulses_per_revolution * interval)``, placed at
    the interval's middle and interpolated (linearly, held at the ends) onto ``t``; a
    pickup's noise is rejected by the trigger's hysteresis, the minimum interval and the
    outlier test of `tacho_pulses`.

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
    max_rpm : float
        The highest speed the tacho can show, rpm.

    Returns
    -------
    ndarray
        The speed at each time, rpm.

    See Also
    --------
    tacho_pulses : the pulses, their crank angles and what was rejected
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
    return tacho_pulses(t, tacho, pulses_per_revolution, level, max_rpm).rpm(t)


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
    if not isinstance(channel, str):
        raise ModelTypeError(f"channel = {channel!r:.60}: must be a channel name (str)")
    values = data[channel]
    rpm = float_array("rpm", rpm, "must be the engine speed at each sample, rpm")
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
    _check_window(window, nperseg)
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
