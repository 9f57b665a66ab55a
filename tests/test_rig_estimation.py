"""FRF estimates from time data, against the FRF of the system that made the data."""

import control
import numpy as np
import pytest
from conftest import expect_error

import pt_active_mount as pam
from pt_active_mount import rig

DT = 1 / 200.0


def _record(noise=0.0, seconds=200.0, seed=0):
    """A random force through a known discrete system (exactly: piecewise-constant input)."""
    rng = np.random.default_rng(seed)
    plant = control.ss(control.tf([40.0 ** 2], [1.0, 2 * 0.1 * 40.0, 40.0 ** 2]))
    discrete = control.c2d(plant, DT, "zoh")
    t = np.arange(0.0, seconds, DT)
    force = rng.standard_normal(t.size)
    response = control.forced_response(discrete, t, force).outputs
    response = response + noise * np.std(response) * rng.standard_normal(t.size)
    return rig.ChannelData(t, {"F": force, "a": response}, {"F": "N", "a": "m"}), discrete


@pytest.mark.parametrize("estimator", ["H1", "H2"])
def test_the_estimate_of_a_noise_free_record_is_the_systems_frf(estimator):
    data, discrete = _record()
    estimate = rig.estimate_frf(data, ["F"], ["a"], nperseg=4096, estimator=estimator)
    z = np.exp(2j * np.pi * estimate.f_hz * DT)
    exact = np.asarray(discrete(z)).ravel()
    band = (estimate.f_hz > 1.0) & (estimate.f_hz < 60.0)
    # 0.049 Hz lines across the 1.27 Hz half-power band keep the window's bias small; what
    # is left is leakage of each segment's start-up transient, ~ decay time / segment length
    # (0.125 s / 20.5 s) at the resonance, averaged down over the segments
    error = np.abs(estimate.H[0, 0, band] / exact[band] - 1)
    assert error.max() < 0.03 and np.median(error) < 0.002
    assert estimate.coherence[0, 0, band].min() > 0.98
    assert estimate.averages == 1 + (data.t.size - 4096) // 2048


def test_h1_with_output_noise_stays_within_its_stated_random_error():
    data, discrete = _record(noise=0.03, seed=3)
    estimate = rig.estimate_frf(data, ["F"], ["a"], nperseg=512)
    exact = np.asarray(discrete(np.exp(2j * np.pi * estimate.f_hz * DT))).ravel()
    # away from the resonance, where the start-up leakage (not the noise) dominates
    band = (estimate.f_hz > 1.0) & (estimate.f_hz < 60.0) & (np.abs(estimate.f_hz - 6.4) > 2)
    error = np.abs(np.abs(estimate.H[0, 0, band]) / np.abs(exact[band]) - 1)
    sigma = estimate.random_error[0, 0, band]
    assert np.mean(error < 2 * sigma) > 0.9          # ~95 % expected; bias-free under noise
    assert 0.45 < np.median(error / sigma) < 0.9     # that of |N(0, 1)| is 0.674
    assert 0.5 < np.median(estimate.coherence[0, 0, band]) < 0.95


def test_two_inputs_are_separated_by_h1():
    rng = np.random.default_rng(1)
    t = np.arange(0.0, 100.0, DT)
    u1, u2 = rng.standard_normal(t.size), rng.standard_normal(t.size)
    y = 2.0 * u1 - 0.5 * u2
    estimate = rig.estimate_frf(rig.ChannelData(t, {"u1": u1, "u2": u2, "y": y}),
                                ["u1", "u2"], ["y"], nperseg=256)
    np.testing.assert_allclose(estimate.H[0, 0], 2.0, rtol=1e-9)
    np.testing.assert_allclose(estimate.H[0, 1], -0.5, rtol=1e-9)
    frd = estimate.frd()
    assert frd.input_labels == ["u1", "u2"] and frd.output_labels == ["y"]


@pytest.mark.parametrize("call, message", [
    (lambda d: rig.estimate_frf(d, ["F"], ["q"]), "channel 'q': not in data"),
    (lambda d: rig.estimate_frf(d, ["F"], ["a"], estimator="H3"), "estimator = 'H3'"),
    (lambda d: rig.estimate_frf(d, ["F", "a"], ["a"], estimator="H2"), "needs one input"),
    (lambda d: rig.estimate_frf(d, ["F"], ["a"], nperseg=8), "nperseg = 8: must be an integer"),
    (lambda d: rig.estimate_frf(d, ["F"], ["a"], overlap=1.0), "overlap = 1.0: must be < 1"),
    (lambda d: rig.estimate_frf(d, ["F"], ["a"], window="nope"), "window = 'nope'"),
])
def test_bad_estimate_requests(call, message):
    data, _ = _record(seconds=20.0)
    with expect_error(message):
        call(data)


def test_channel_data_refuses_what_is_not_a_record():
    with expect_error("must be uniform and increasing"):
        rig.ChannelData([0.0, 1.0, 3.0], {"a": [1.0, 2.0, 3.0]})
    with expect_error("channel 'a' holds NaN"):
        rig.ChannelData([0.0, 1.0, 2.0], {"a": [1.0, np.nan, 3.0]})
    with expect_error("channel 'a' has 2 samples for 3 times"):
        rig.ChannelData([0.0, 1.0, 2.0], {"a": [1.0, 2.0]})


@pytest.mark.parametrize("estimator", ["H1", "H2"])
def test_a_zero_output_channel_is_named_not_a_nan(estimator):
    data, _ = _record(seconds=20.0)
    dead = rig.ChannelData(data.t, {**data.channels, "b": np.zeros(data.t.size)})
    with expect_error("output channel 'b' is zero throughout"):
        rig.estimate_frf(dead, ["F"], ["a", "b"], estimator=estimator)


@pytest.mark.parametrize("window", ["boxcar", "hamming", ("tukey", 0.25), "blackmanharris"])
@pytest.mark.parametrize("estimator", ["H1", "H2"])
def test_every_welch_window_is_scipys_own(window, estimator):
    """H1 = G_xy / G_xx, H2 = G_yy / G_yx and the coherence from scipy.signal.csd/coherence
    with that window, segment and overlap: the witness computed here with scipy alone."""
    from scipy import signal
    data, _ = _record(noise=0.2, seconds=40.0)
    x, y = data["F"], data["a"]
    estimate = rig.estimate_frf(data, ["F"], ["a"], nperseg=512, window=window, overlap=0.25,
                                estimator=estimator)
    options = dict(fs=data.fs, window=window, nperseg=512, noverlap=128, detrend=False)
    f, Gxy = signal.csd(x, y, **options)
    _, Gxx = signal.welch(x, **options)
    _, Gyy = signal.welch(y, **options)
    _, coherence = signal.coherence(x, y, **options)
    keep = f > 0
    H = Gxy / Gxx if estimator == "H1" else Gyy / np.conj(Gxy)
    np.testing.assert_allclose(estimate.f_hz, f[keep])
    np.testing.assert_allclose(estimate.H[0, 0], H[keep], rtol=1e-9)
    np.testing.assert_allclose(estimate.coherence[0, 0], coherence[keep], rtol=1e-9, atol=1e-12)
    n_d = 1 + (x.size - 512) // (512 - 128)
    segments = signal.spectrogram(x, fs=data.fs, nperseg=512, noverlap=128)[1].size
    assert estimate.averages == n_d == segments             # scipy's own count of segments
    g2 = coherence[keep]
    np.testing.assert_allclose(estimate.random_error[0, 0], np.sqrt((1 - g2) / (2 * g2 * n_d)),
                               rtol=1e-9)


def test_an_input_without_power_is_named_and_the_estimate_is_read_only():
    data, _ = _record(seconds=20.0)
    quiet = rig.ChannelData(data.t, {**data.channels, "G": np.zeros(data.t.size)})
    with expect_error("input channel 'G' has no power at some frequency lines"):
        rig.estimate_frf(quiet, ["F", "G"], ["a"])
    estimate = rig.estimate_frf(data, ["F"], ["a"], nperseg=256)
    for name in ("f_hz", "H", "coherence", "random_error"):
        with pytest.raises(ValueError):
            getattr(estimate, name).flat[0] = 1.0


@pytest.mark.parametrize("kwargs, words", [
    (dict(inputs=None), "inputs = None: must be a channel name or a sequence"),
    (dict(outputs=3.5), "outputs = 3.5: must be a channel name or a sequence"),
    (dict(inputs=[1]), "inputs = [1]: channel names must be str"),
    (dict(window=-1), "window = -1: must be a window name"),
])
def test_wrong_types_in_an_estimate_are_named(kwargs, words):
    import re
    data, _ = _record(seconds=20.0)
    arguments = {"inputs": ["F"], "outputs": ["a"], **kwargs}
    with pytest.raises(pam.ModelTypeError, match=re.escape(words)):
        rig.estimate_frf(data, **arguments)
