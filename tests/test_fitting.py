"""Measured data: reading CSV files, fitting Eq. (2), passivity and stability, sample data."""

import re

import numpy as np
import pytest
from conftest import expect_error

import pt_active_mount as pam
from pt_active_mount.io.measurements import SAMPLE_NAMES
from pt_active_mount.io.measurements import _synthetic_measurement

F = np.geomspace(0.5, 60.0, 60)


def table_of(element, f=F, noise=0.0, seed=0):
    K = element.laplace_stiffness(2j * np.pi * f)
    if noise:
        rng = np.random.default_rng(seed)
        K = K * (1 + noise * (rng.normal(size=f.size) + 1j * rng.normal(size=f.size)) / np.sqrt(2))
    return pam.MeasuredStiffness(tuple(f), k=tuple(K.real), c=tuple(K.imag / (2 * np.pi * f)),
                                 allow_active=True)  # noise may make the damping negative


KNOWN = {
    (1, 0): pam.Rubber(280e3, 300.0),
    (2, 2): pam.HydraulicCoefficients((16.2, 103.0, 2590.0), (2.12e-7, 1.36e-6, 8.18e-4),
                                      A_r=4123e-6, k_r=127.4e3),
    (3, 2): pam.Hydraulic(k_r=150e3, A_r=4.5e-3, C_1=3e-11, C_2=6e-10, I_i=2.5e6, R_i=2e8,
                          c_r=150.0),
}


@pytest.mark.parametrize("orders", list(KNOWN))
def test_noise_free_data_are_recovered(orders):
    element = KNOWN[orders]
    fit = pam.fit_dynamic_stiffness(table_of(element), orders)
    assert fit.orders == orders and fit.rms_k < 1e-8 and fit.rms_c < 1e-8
    # the same transfer function: coefficients normalised by the denominator's constant term
    expected_num = np.array(element.numerator) / element.denominator[-1]
    expected_den = np.array(element.denominator) / element.denominator[-1]
    np.testing.assert_allclose(fit.element.numerator, expected_num, rtol=1e-6)
    np.testing.assert_allclose(fit.element.denominator, expected_den, rtol=1e-6)
    dense = 2j * np.pi * np.geomspace(0.5, 60.0, 500)
    np.testing.assert_allclose(fit.element.laplace_stiffness(dense), element.laplace_stiffness(dense),
                               rtol=1e-7)


@pytest.mark.parametrize("orders", [(1, 0), (3, 2)])
def test_noisy_data_give_errors_at_the_noise_level(orders):
    fit = pam.fit_dynamic_stiffness(table_of(KNOWN[orders], noise=0.01, seed=4), orders)
    # 1 % complex noise is 0.71 % RMS on each of k and w c relative to |K|
    for value in (fit.rms_k, fit.rms_c):
        assert 0.004 < value < 0.011
    assert fit.passive


_NUMBER = re.compile(r"[-+]?\d+(?:[.,]\d+)?(?:[eE][-+]?\d+)?")


def _numbers_and_text(line):
    """A line's numbers (decimal point or comma) and the text around them, apart."""
    numbers = _NUMBER.findall(line)
    return numbers, _NUMBER.sub("#", line)


def _printed_resolution(token):
    """One unit in the last printed digit of ``token`` (``182.60529`` -> 1e-5, ``1.5e3`` -> 100)."""
    mantissa, _, exponent = token.lower().partition("e")
    decimals = len(mantissa.replace(",", ".").partition(".")[2])
    return 10.0 ** (int(exponent or 0) - decimals)


@pytest.mark.parametrize("token, resolution", [("182.60529", 1e-5), ("1", 1.0), ("1,22216", 1e-5),
                                                ("1.5e3", 100.0), ("2.5E-7", 1e-8)])
def test_printed_resolution_is_one_unit_in_the_last_digit(token, resolution):
    np.testing.assert_allclose(_printed_resolution(token), resolution, rtol=1e-12)


def test_shipped_samples_are_the_documented_synthetic_data():
    """The shipped files hold the regenerated data to the precision they print.

    The text around the numbers must be identical; each number may differ from
    the regenerated one by one unit in its last printed digit (the rounding of
    ``%.8g`` can flip at a half when numpy's arithmetic changes by an ulp), or
    by 1e-12 relative for numbers printed with all 17 digits (``abs``/``angle``
    from libm differ by a few ulp between builds).
    """
    for name in SAMPLE_NAMES:
        shipped = pam.sample_data(name).read_text().splitlines()
        regenerated = _synthetic_measurement(name).splitlines()
        assert len(shipped) == len(regenerated), name
        for number, (ours, theirs) in enumerate(zip(shipped, regenerated), 1):
            (a, text_a), (b, text_b) = _numbers_and_text(ours), _numbers_and_text(theirs)
            assert text_a == text_b and len(a) == len(b), (name, number, ours, theirs)
            for x, y in zip(a, b):
                value_x, value_y = (float(t.replace(",", ".")) for t in (x, y))
                tolerance = max(_printed_resolution(x), _printed_resolution(y),
                                1e-12 * abs(value_y))
                assert abs(value_x - value_y) <= tolerance * (1 + 1e-9), (name, number, x, y)
    rubber = pam.fit_dynamic_stiffness(pam.read_measurement(pam.sample_data("rubber")), "auto")
    hydraulic = pam.fit_dynamic_stiffness(pam.read_measurement(pam.sample_data("hydraulic")),
                                          "auto")
    assert rubber.orders == (1, 0) and hydraulic.orders == (3, 2)
    np.testing.assert_allclose(rubber.element.numerator, [300.0, 280e3], rtol=0.02)


def test_unstable_poles_are_reflected():
    # data from a stable element seen through a fit that has to place a pole where the data
    # say "unstable": K = k (s - p) / (s + p) measured -> refit with (1, 1) mirrors the zero
    f = np.geomspace(1, 50, 40)
    s = 2j * np.pi * f
    K = 1e5 * (1 + s / 80.0) / (1 - s / 150.0)  # an unstable pole at +150 rad/s
    data = pam.MeasuredStiffness(tuple(f), k=tuple(K.real), c=tuple(np.abs(K.imag) / (2 * np.pi * f)))
    fit = pam.fit_dynamic_stiffness(data, (1, 1))
    assert fit.reflected_poles == 1
    assert np.all(np.roots(fit.element.denominator).real < 0)


def phase_lag_data():
    """A phase-lag element: negative damping, so no passive mount has it."""
    f = np.geomspace(1, 50, 40)
    s = 2j * np.pi * f
    K = 2e5 * (1 + s / 400.0) / (1 + s / 60.0)
    return pam.MeasuredStiffness(tuple(f), k=tuple(K.real), c=tuple(K.imag / (2 * np.pi * f)),
                                 allow_active=True)


def test_non_passive_fits_are_reported_or_constrained():
    free = pam.fit_dynamic_stiffness(phase_lag_data(), (1, 1))
    assert not free.passive and free.min_damping < 0 and free.rms_k < 1e-8
    constrained = pam.fit_dynamic_stiffness(phase_lag_data(), (1, 1), passive=True)
    assert constrained.passive and constrained.min_damping >= -1e-9 * 2e5
    # the best passive (1, 1) fit puts its zero on its pole: a constant stiffness remains
    assert constrained.orders == (0, 0)
    assert constrained.rms_k + constrained.rms_c > free.rms_k + free.rms_c  # it costs accuracy


def test_impossible_passive_fit_is_refused():
    with pytest.raises(pam.ModelError, match="no passive fit"):
        pam.fit_dynamic_stiffness(phase_lag_data(), (0, 1), passive=True)


def test_measured_file_is_a_method_i_element(tmp_path):
    table = pam.read_measurement(pam.sample_data("rubber"), extrapolate=True,
                                 static_stiffness=280e3)
    base = pam.example("park-singh-passive")
    mounts = [pam.Mount(m.name, m.location, x=m.x, y=m.y, z=table) for m in base.mounts]
    measured = base.replace(mounts=mounts)
    f = np.linspace(2, 45, 10)
    a = pam.frf(measured, f, inputs=["Fz"], outputs=["z"], method="direct").frdata
    b = pam.frf(base.replace(mounts=[pam.Mount(m.name, m.location, x=m.x, y=m.y,
                                                              z=pam.Rubber(280e3, 300.0))
                                                    for m in base.mounts]), f, inputs=["Fz"],
                               outputs=["z"], method="direct").frdata
    np.testing.assert_allclose(np.abs(a), np.abs(b), rtol=0.05)


@pytest.mark.parametrize("text, message", [
    ("", "no header row"),
    ("frequency, k, c\n1, 2, 3\n", "column 'frequency' has no unit"),
    ("frequency [Hz], k [N/mm]\n1, 2\n", "expected one pair of"),
    ("speed [rpm], k [N/mm], c [N*s/m]\n1, 2, 3\n", "no frequency column in ['speed', 'k', 'c']"),
    ("frequency [Hz], k [N/mm], colour [-]\n1, 2, 3\n", "expected one pair of"),
    ("frequency [Hz], k [N/mm], c [N*s/m]\n1, 2, 3\n", "needs at least two data rows"),
    ("frequency [Hz], k [N/mm], c [N*s/m]\n1, 2, 3\n1, 2, 3\n", "duplicate frequency 1 Hz"),
    ("frequency [Hz], k [N/mm], c [N*s/m]\n2, 2, 3\n1, 2, 3\n", "frequencies must increase"),
    ("frequency [Hz], k [N/mm], c [N*s/m]\n1, 2, 3\n2, nan, 3\n", "'nan' is not finite"),
    ("frequency [Hz], k [N/mm], c [N*s/m]\n1, 2, 3\n2, two, 3\n", "'two' is not a number"),
    ("frequency [Hz], k [N], c [N*s/m]\n1, 2, 3\n2, 2, 3\n", "expected that of N/m"),
    ("frequency [s], k [N/mm], c [N*s/m]\n1, 2, 3\n2, 2, 3\n", "expected that of Hz"),
    ("frequency [Hz], k [N/mm], c [N*s/m]\n1, 2, 3\n2, 2\n", "has 2 values, expected 3"),
    ("frequency [Hz], |K| [N/mm], loss angle [deg]\n1, 2, -3\n2, -2, 3\n", "must be >= 0"),
    ("frequency [Hz], K' [N/mm], K'' [N/mm]\n0, 2, 3\n2, 2, 3\n", "K'' = 3000 N/m at 0 Hz"),
])
def test_bad_measurement_files(text, message):
    with pytest.raises(pam.SystemFileError, match=re.escape(message)):
        pam.parse_measurement(text, "bad.csv")


def test_the_three_column_forms_agree():
    f = np.array([2.0, 10.0, 30.0])
    K = KNOWN[(3, 2)].laplace_stiffness(2j * np.pi * f)
    f, K = f.tolist(), K.tolist()
    kc = "frequency [Hz], k [N/m], c [N*s/m]\n" + "".join(
        f"{a!r}, {b.real!r}, {b.imag / (2 * np.pi * a)!r}\n" for a, b in zip(f, K))
    polar = "frequency [Hz], |K| [kN/m], loss angle [deg]\n" + "".join(
        f"{a!r}, {abs(b) / 1e3!r}, {float(np.degrees(np.angle(b)))!r}\n" for a, b in zip(f, K))
    storage = "frequency [Hz], K' [N/mm], K'' [N/mm]\n" + "".join(
        f"{a!r}, {b.real / 1e3!r}, {b.imag / 1e3!r}\n" for a, b in zip(f, K))
    f, K = np.array(f), np.array(K)
    for text in (kc, polar, storage):
        table = pam.parse_measurement(text)
        np.testing.assert_allclose(table.laplace_stiffness(2j * np.pi * f), K, rtol=1e-12)


@pytest.mark.parametrize("kwargs, message", [
    (dict(orders=(3, 0)), "at most two more powers of s"),
    (dict(orders=(1, -1)), "must be two whole numbers >= 0"),
    (dict(orders="best"), "must be (b, a) or 'auto'"),
    (dict(orders=(60, 60)), "is not determined"),
    (dict(weights=[1.0]), "weights: must be 60 finite numbers"),
])
def test_bad_fit_requests(kwargs, message):
    with expect_error(message):
        pam.fit_dynamic_stiffness(table_of(KNOWN[(1, 0)]), **kwargs)


def test_the_reported_damping_equals_the_known_damping_of_exact_data():
    """Exact rubber data k + c s with c = 45 N s/m: the fit reports c = 45, not w c or c / w."""
    f = np.linspace(1.0, 60.0, 40)
    table = pam.MeasuredStiffness(tuple(f), k=tuple(np.full(40, 2.5e5)), c=tuple(np.full(40, 45.0)))
    fit = pam.fit_dynamic_stiffness(table, (1, 0))
    np.testing.assert_allclose(fit.min_damping, 45.0, rtol=1e-8)
    np.testing.assert_allclose(fit.element.numerator, [45.0, 2.5e5], rtol=1e-8)
    assert "min c = 45 N s/m" in fit.table()


@pytest.mark.parametrize("orders", [(4, 3), (3, 3), (3, 2), (2, 2)])
def test_a_passive_fit_is_passive_at_all_frequencies(orders):
    """Not only over the band: the 4/3 fit once had -580 N s/m above 657 Hz."""
    data = pam.read_measurement(pam.sample_data("hydraulic"))
    fit = pam.fit_dynamic_stiffness(data, orders, passive=True)
    f = np.geomspace(1e-4, 1e8, 200_000)
    K = fit.element.laplace_stiffness(2j * np.pi * f)
    assert np.all(K.imag >= -1e-9 * np.abs(K))  # a brute-force witness of the exact check
    assert fit.passive and fit.element.passivity().passive
    assert "passive at all frequencies: yes" in fit.table()


def test_the_unconstrained_hydraulic_fit_is_reported_non_passive_beyond_the_band():
    data = pam.read_measurement(pam.sample_data("hydraulic"))
    fit = pam.fit_dynamic_stiffness(data, (4, 3))
    f = np.geomspace(1e-4, 1e8, 200_000)
    damping = fit.element.laplace_stiffness(2j * np.pi * f).imag / (2 * np.pi * f)
    assert not fit.passive and fit.element.allow_active
    np.testing.assert_allclose(fit.min_damping, damping.min(), rtol=1e-6)
    low, high = fit.element.passivity().negative_bands_hz[0]
    assert low > data.f_hz[-1] and high == np.inf  # passive inside the measured band
    assert "passive at all frequencies: NO" in fit.table()
