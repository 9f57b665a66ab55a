"""The engine speed from a tacho and order cuts of a run-up, against the known run-up."""

import numpy as np
import pytest
from conftest import expect_error

import pt_active_mount as pam
from pt_active_mount import rig

T = np.arange(0.0, 6.0, 1e-4)
RPM = 900.0 + 350.0 * T                       # a run-up, 900 -> 3000 rpm


@pytest.mark.parametrize("pulses", [1, 2, 4])
def test_the_speed_from_a_tacho_is_the_run_ups(pulses):
    theta = pam.crank_angle(T, RPM)
    inner = (T > 0.2) & (T < 5.8)
    smooth = 2.5 - 2.5 * np.cos(pulses * theta)         # crossings timed by interpolation
    np.testing.assert_allclose(rig.rpm_from_tacho(T, smooth, pulses)[inner], RPM[inner],
                               rtol=2e-4)
    # a square tacho: each edge is known to half a sample, so an interval to one sample dt
    # of the shortest interval, 60 / (3000 rpm * pulses)
    square = 5.0 * (np.mod(pulses * theta, 2 * np.pi) < np.pi)
    np.testing.assert_allclose(rig.rpm_from_tacho(T, square, pulses)[inner], RPM[inner],
                               rtol=1.1 * 1e-4 * 3000 * pulses / 60)


def test_order_cuts_at_the_tacho_speed_are_the_known_order_amplitudes():
    theta = pam.crank_angle(T, RPM)
    signal = 0.8 * np.cos(2 * theta + 0.3) + 0.2 * np.cos(4 * theta - 1.0)
    rpm = rig.rpm_from_tacho(T, 5.0 * (np.mod(theta, 2 * np.pi) < 0.5), 1)
    track = pam.track_orders(T, signal, rpm, [2.0, 4.0])
    inner = (track.t > 0.5) & (track.t < 5.5)
    np.testing.assert_allclose(np.abs(track.phasors[0, inner]), 0.8, rtol=1e-2)
    np.testing.assert_allclose(np.abs(track.phasors[1, inner]), 0.2, rtol=2e-2)


def test_the_map_finds_an_order_where_it_is():
    t = np.arange(0.0, 6.0, 1e-3)
    rpm = 900.0 + 350.0 * t
    theta = pam.crank_angle(t, rpm)
    data = rig.ChannelData(t, {"a": 1.5 * np.cos(2 * theta)}, {"a": "m/s^2"})
    speed_map = rig.rpm_frequency_map(data, "a", rpm, nperseg=512)
    peaks = speed_map.f_hz[np.argmax(speed_map.amplitude, axis=1)]
    np.testing.assert_allclose(peaks, 2 * speed_map.rpm / 60, atol=2 * 1000 / 512)
    assert 1.2 < speed_map.amplitude.max() < 1.55      # a sine of 1.5 reads 1.5 on its line


def test_bad_tachos():
    with expect_error("need at least 3 pulses"):
        rig.rpm_from_tacho(T, np.zeros(T.size), 1)
    with expect_error("pulses_per_revolution = 0: must be an integer >= 1"):
        rig.rpm_from_tacho(T, np.sin(T), 0)


def test_each_segment_of_the_map_sits_at_its_mean_speed():
    t = np.arange(0.0, 2.0, 1e-3)
    rpm = 900.0 + 900.0 * t ** 2
    data = rig.ChannelData(t, {"a": np.sin(2 * np.pi * 30 * t)})
    speed_map = rig.rpm_frequency_map(data, "a", rpm, nperseg=256, overlap=0.5)
    starts = np.arange(len(speed_map.rpm)) * 128
    np.testing.assert_allclose(speed_map.rpm, [rpm[s:s + 256].mean() for s in starts],
                               rtol=1e-12)


@pytest.mark.parametrize("noise", [0.004, 0.05])
def test_a_noisy_one_pulse_sine_pickup_gives_the_speed(noise):
    """1 pulse/rev sine at 1200 rpm, noise of 0.4 % and 5 % of its swing: every speed within
    0.5 % (measured: 0.02 % and 0.22 % at the worst; without hysteresis, 0.4 % noise gave a
    median of 2390 rpm and peaks of 1e6 rpm)."""
    t = np.arange(0.0, 9.0, 1e-4)
    swing = 2.0
    tacho = np.sin(2 * np.pi * 20.0 * t) + noise * swing * \
        np.random.default_rng(5).standard_normal(t.size)
    pulses = rig.tacho_pulses(t, tacho, 1)
    rpm = pulses.rpm(t)
    assert np.max(np.abs(rpm / 1200.0 - 1.0)) < 0.005
    assert abs(np.median(rpm) / 1200.0 - 1.0) < 2e-4
    assert len(pulses.times) == 179                        # the first rise is at t = 0


def test_a_missed_pulse_and_a_glitch_are_counted_and_the_angle_kept():
    """60 pulses/rev at 1500 rpm, one tooth lost and one spike: the speed holds, the spike is
    rejected, and the crank angle still counts the lost tooth."""
    t = np.arange(0.0, 2.0, 2e-5)
    theta = 2 * np.pi * 25.0 * t
    tacho = (np.sin(60 * theta) > 0).astype(float)
    lost = (t > 0.5004) & (t < 0.5010)                    # one tooth (0.67 ms) missing
    tacho[lost] = 0.0
    spike = np.flatnonzero(t > 1.20031)[0]
    tacho[spike:spike + 3] = 1.0 - tacho[spike:spike + 3]
    pulses = rig.tacho_pulses(t, tacho, 60)
    assert pulses.rejected >= 1
    np.testing.assert_allclose(pulses.rpm(t), 1500.0, rtol=0.01)
    inside = (t > pulses.times[0]) & (t < pulses.times[-1])
    np.testing.assert_allclose(pulses.angle(t[inside]) - pulses.angle(t[inside])[0],
                               theta[inside] - theta[inside][0], atol=2 * np.pi / 60 * 0.1)


@pytest.mark.parametrize("pulses_per_rev, kind", [(60, "square"), (1, "sine")])
def test_order_phases_stay_locked_to_the_crank_over_180_revolutions(pulses_per_rev, kind):
    """Order 2 of known phase 40 deg over 180 revolutions at 1500 rpm, cut with the angle of
    the tacho's pulses: within 2 deg everywhere (the speed integrated drifted by -175 deg)."""
    fs = 50000.0 if kind == "square" else 5000.0          # a 1500 Hz tooth rate: 33 samples
    t = np.arange(0.0, 180 / 25.0, 1 / fs)
    theta = 2 * np.pi * 25.0 * t
    if kind == "square":
        tacho = (np.sin(pulses_per_rev * theta) > 0).astype(float)
    else:
        tacho = np.sin(theta) + 0.02 * np.random.default_rng(2).standard_normal(t.size)
    y = np.cos(2 * theta + np.radians(40.0))
    pulses = rig.tacho_pulses(t, tacho, pulses_per_rev)
    # the reference: angle 0 at the first pulse, which sits at theta = 0 (mod 2 pi / pulses)
    start = np.interp(pulses.times[0], t, theta)
    track = pam.track_orders(t, y, pulses.rpm(t), [2.0], revolutions=4.0,
                             angle=pulses.angle(t) + start)
    phase = np.degrees(np.angle(track.phasors[0]))                 # every window
    assert np.max(np.abs((phase - 40.0 + 180) % 360 - 180)) < 2.0
    np.testing.assert_allclose(np.abs(track.phasors[0]), 1.0, atol=0.02)


def test_times_running_backwards_are_refused():
    t = np.arange(0.0, 1.0, 1e-3)[::-1]
    with pytest.raises(pam.ModelError, match=r"sample times must be finite and increasing"):
        rig.rpm_from_tacho(t, np.sin(2 * np.pi * 20 * t), 1)


def test_an_angle_locked_to_the_crank_holds_the_phase_where_a_speed_error_drifts():
    """A speed 0.11 % off (half a sample of a tooth's timing), integrated over 180
    revolutions, turns order 2 by about -140 deg; the crank angle of the pulses does not."""
    t = np.arange(0.0, 180 / 25.0, 2e-4)
    theta = 2 * np.pi * 25.0 * t
    y = np.cos(2 * theta + np.radians(40.0))
    biased = np.full(t.size, 1500.0 * 1.0011)
    locked = pam.track_orders(t, y, biased, [2.0], revolutions=4.0, angle=theta)
    drifted = pam.track_orders(t, y, biased, [2.0], revolutions=4.0)
    phase = np.degrees(np.angle(locked.phasors[0]))                # every window
    assert np.max(np.abs((phase - 40.0 + 180) % 360 - 180)) < 0.5
    last = np.degrees(np.angle(drifted.phasors[0, -1]))
    assert abs((last - 40.0 + 180) % 360 - 180) > 90.0


@pytest.mark.parametrize("call, error, words", [
    (lambda: rig.tacho_pulses(T, np.sin(2 * np.pi * 20 * T), 1, max_rpm=-1.0), pam.ModelError,
     "max_rpm = -1.0: must be > 0"),
    (lambda: rig.tacho_pulses(T, np.where(T > 1, np.nan, 1.0), 1), pam.ModelError,
     "the tacho signal must be finite"),
    (lambda: pam.track_orders(T, np.ones(T.size), 1500.0, [2.0], angle=-T), pam.ModelError,
     "angle: the crank angle must not decrease with time"),
    (lambda: pam.track_orders(T, np.ones(T.size), 1500.0, [2.0], angle=T[:10]), pam.ModelError,
     "angle: must be a number or one value per time point"),
])
def test_bad_tacho_and_angle_arguments_say_what_is_wrong(call, error, words):
    with pytest.raises(error, match=__import__("re").escape(words)):
        call()


def test_nan_times_are_refused():
    t = np.arange(0.0, 1.0, 1e-3)
    t[5] = np.nan
    t[9] = np.nan
    with pytest.raises(pam.ModelError, match=r"t\[5\] = nan: sample times must be finite and "
                                             r"increasing"):
        rig.rpm_from_tacho(t, np.sin(2 * np.pi * 20 * np.arange(t.size) * 1e-3), 1)


@pytest.mark.parametrize("window", ["boxcar", "hamming", ("tukey", 0.3)])
def test_the_map_uses_the_window_it_is_given_as_scipy_does(window):
    """The map's amplitudes are scipy's STFT with that window ('spectrum' scaling: a sine
    of amplitude A reads A on its line), the witness computed here."""
    from scipy import signal
    t = np.arange(0.0, 2.0, 1e-3)
    y = np.sin(2 * np.pi * 62.5 * t) + 0.3 * np.cos(2 * np.pi * 140.625 * t)   # on lines
    data = rig.ChannelData(t, {"a": y})
    speed_map = rig.rpm_frequency_map(data, "a", np.full(t.size, 1500.0), nperseg=256,
                                      overlap=0.25, window=window)
    _, _, Z = signal.stft(y, fs=1000.0, window=window, nperseg=256, noverlap=64,
                          boundary=None, padded=False, detrend=False, scaling="spectrum")
    np.testing.assert_allclose(speed_map.amplitude, 2 * np.abs(Z).T, rtol=1e-12, atol=1e-15)
    line = int(round(62.5 * 256 / 1000.0))
    if window == "boxcar":                         # on its line, no leakage: exactly 1
        np.testing.assert_allclose(speed_map.amplitude[:, line], 1.0, rtol=1e-9)


def test_a_window_scipy_does_not_know_is_named():
    t = np.arange(0.0, 2.0, 1e-3)
    data = rig.ChannelData(t, {"a": np.sin(t)})
    with expect_error("window = 'bogus': not a window scipy.signal.get_window knows"):
        rig.rpm_frequency_map(data, "a", np.full(t.size, 1500.0), window="bogus")


@pytest.mark.parametrize("orders, amplitudes", [([1.5, 2.0], [0.7, 1.0]),
                                                ([0.5, 2.5, 3.0], [0.2, 0.4, 1.1])])
def test_half_orders_are_cut_at_their_own_order(orders, amplitudes):
    """A four-stroke's half orders: cos(k theta + phi_k) with k = 1.5, 2.5 read back at k,
    amplitude and phase, over an even number of revolutions (the halves cancel)."""
    t = np.arange(0.0, 4.0, 1e-4)
    rpm = np.full(t.size, 1800.0)
    theta = pam.crank_angle(t, rpm)
    phases = np.radians([20.0, -75.0, 130.0][:len(orders)])
    y = sum(a * np.cos(k * theta + p) for k, a, p in zip(orders, amplitudes, phases))
    track = pam.track_orders(t, y, rpm, orders, revolutions=8.0)
    middle = slice(t.size // 3, 2 * t.size // 3)
    for k, (a, p) in enumerate(zip(amplitudes, phases)):
        np.testing.assert_allclose(np.abs(track.phasors[k][middle]), a, rtol=1e-6)
        np.testing.assert_allclose(np.angle(track.phasors[k][middle]), p, atol=1e-6)


def test_the_default_top_speed_is_15000_rpm():
    """Pulses closer than one revolution at max_rpm are glitches: a true 16000 rpm pickup is
    refused by default (15000 rpm) and read with max_rpm=20000."""
    t = np.arange(0.0, 0.2, 1e-5)
    tacho = np.sin(2 * np.pi * 16000.0 / 60.0 * t)
    with pytest.raises(pam.ModelError):
        rig.rpm_from_tacho(t, tacho, 1)
    np.testing.assert_allclose(np.median(rig.rpm_from_tacho(t, tacho, 1, max_rpm=20000.0)),
                               16000.0, rtol=1e-3)


@pytest.mark.parametrize("call, words", [
    (lambda: rig.rpm_from_tacho("x", np.ones(3), 1), "t = 'x': must be the sample times"),
    (lambda: rig.rpm_from_tacho(np.arange(3.0), {}, 1), "tacho = {}: must be the tacho"),
    (lambda: rig.rpm_frequency_map(rig.ChannelData(T[:100], {"a": np.ones(100)}), ["a"],
                                   np.ones(100)), "channel = ['a']: must be a channel name"),
    (lambda: rig.rpm_frequency_map(rig.ChannelData(T[:100], {"a": np.ones(100)}), "a", "x"),
     "rpm = 'x': must be the engine speed"),
    (lambda: rig.rpm_frequency_map(rig.ChannelData(T[:100], {"a": np.ones(100)}), "a",
                                   np.ones(100), window=3.5), "window = 3.5: must be a window"),
])
def test_wrong_types_in_the_speed_tools_are_named(call, words):
    with pytest.raises(pam.ModelTypeError, match=__import__("re").escape(words)):
        call()
