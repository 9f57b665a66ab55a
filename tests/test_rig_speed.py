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
