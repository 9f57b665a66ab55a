"""A measured FRF matrix as a stable state space: the identified model of a known LTI."""

import re
import warnings

import control
import numpy as np
import pytest
from conftest import expect_error

import pt_active_mount as pam
from pt_active_mount import rig

SYSTEM = pam.example("park-singh-active")
F = np.linspace(1.0, 60.0, 590)


def _measured(path, f=F):
    data = np.asarray(path(2j * np.pi * f)).reshape(path.noutputs, path.ninputs, -1)
    return control.frd(data, 2 * np.pi * f, inputs=list(path.input_labels),
                       outputs=list(path.output_labels))


def test_the_identified_secondary_path_has_the_paths_poles_and_frf():
    path = pam.secondary_path(SYSTEM, sensors=["rx", "z"])
    fit = rig.identify_path(_measured(path), tolerance=1e-8)
    # the poles the channels see: the minimal realisation's (the rz mode is unobservable)
    seen = control.minreal(path, verbose=False).poles()
    seen = np.sort_complex(seen[seen.imag > 0])
    np.testing.assert_allclose(np.sort_complex(fit.poles), seen, rtol=1e-6)
    assert np.all(fit.poles.real < 0)
    check = np.linspace(1.5, 59.5, 97)                          # between the fitted lines
    np.testing.assert_allclose(np.asarray(fit.system(2j * np.pi * check)),
                               np.asarray(path(2j * np.pi * check)), rtol=1e-6, atol=1e-12)
    assert fit.system.input_labels == ["xa_m1"] and fit.system.output_labels == ["rx", "z"]
    assert fit.order == 12 and fit.tried[-1] == (12, fit.error)


def test_the_identified_path_gives_fxlms_the_exact_step_bound():
    fit = rig.identify_path(_measured(pam.secondary_path(SYSTEM)), tolerance=1e-8)
    exact = pam.step_bound(SYSTEM, 1500.0, [2.0])
    np.testing.assert_allclose(pam.step_bound(SYSTEM, 1500.0, [2.0], model=fit.system), exact,
                               rtol=1e-6)
    t = np.arange(0.0, 0.5, 2e-4)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        run = pam.fxlms(SYSTEM, t, 1500.0, {2.0: (100.0, 0.0)}, model=fit.system)
        reference = pam.fxlms(SYSTEM, t, 1500.0, {2.0: (100.0, 0.0)})
    np.testing.assert_allclose(run.errors, reference.errors, rtol=1e-5,
                               atol=1e-9 * np.abs(reference.errors).max())


def test_an_unstable_fit_is_reflected_into_a_stable_model():
    unstable = control.ss(control.tf([1.0], [1.0, -0.4, 100.0]), inputs=["u"], outputs=["y"])
    fit = rig.identify_path(_measured(unstable, np.linspace(0.1, 5.0, 200)), order=2)
    assert np.all(fit.poles.real < 0)
    np.testing.assert_allclose(np.abs(fit.poles), 10.0, rtol=1e-6)    # |p| kept, sign flipped


def test_a_phase_error_beyond_90_degrees_is_warned_about():
    delayed = pam.secondary_path(SYSTEM)
    measured = _measured(delayed)
    shifted = control.frd(np.asarray(measured.frdata) *
                          np.exp(-2j * np.pi * F * 0.02), measured.omega,
                          inputs=["xa_m1"], outputs=["rx"])        # a 20 ms delay
    with pytest.warns(pam.PlausibilityWarning) as caught:
        fit = rig.identify_path(shifted, max_order=6)
    assert any("phase error beyond 90 deg" in str(w.message) for w in caught)
    assert fit.phase_warnings


@pytest.mark.parametrize("call, message", [
    (lambda m: rig.identify_path(control.frd(np.asarray(m.frdata), np.r_[0.0, m.omega[1:]],
                                             inputs=m.input_labels, outputs=m.output_labels)),
     "give at least 4 positive frequencies"),
    (lambda m: rig.identify_path(m, order=0), "order = 0: must be an integer >= 1"),
    (lambda m: rig.identify_path(m, tolerance=0.0), "tolerance = 0.0: must be > 0"),
    (lambda m: rig.identify_path(m, weighting="log"), "weighting = 'log'"),
])
def test_bad_identification_requests(call, message):
    with expect_error(message):
        call(_measured(pam.secondary_path(SYSTEM), F[:20]))


def test_a_path_file_is_numpys_npz_and_reads_back(tmp_path):
    fit = rig.identify_path(_measured(pam.secondary_path(SYSTEM)), tolerance=1e-8)
    path = rig.write_path(tmp_path / "path.npz", fit)
    with np.load(path) as archive:                        # the independent reader
        np.testing.assert_array_equal(archive["A"], fit.system.A)
        assert list(archive["inputs"]) == ["xa_m1"] and list(archive["outputs"]) == ["rx"]
    back = rig.read_path(path)
    np.testing.assert_array_equal(back.C, fit.system.C)
    assert back.input_labels == ["xa_m1"]


@pytest.mark.parametrize("content, message", [
    (b"PK\x03\x04 not really a zip", "not a path file numpy can read (BadZipFile"),
    (b"", "not a path file numpy can read"),
    (b"\x93NUMPY garbage", "not a path file numpy can read"),
])
def test_a_damaged_path_file_is_one_line(tmp_path, content, message):
    path = tmp_path / "path.npz"
    path.write_bytes(content)
    with pytest.raises(pam.SystemFileError, match=re.escape(message)):
        rig.read_path(path)


@pytest.mark.parametrize("field, value, message", [
    ("A", np.array([[np.nan]]), "field 'A' must be a 2-D array of finite numbers"),
    ("D", np.array([[np.inf]]), "field 'D' must be a 2-D array of finite numbers"),
    ("A", np.array(1.0), "field 'A' must be a 2-D array"),
    ("format", np.array("1"), "field 'format' = array('1'"),
])
def test_a_path_file_with_bad_fields_is_refused(tmp_path, field, value, message):
    fields = dict(A=np.array([[-1.0]]), B=np.array([[1.0]]), C=np.array([[2.0]]),
                  D=np.array([[0.0]]), inputs=np.array(["xa_m1"]), outputs=np.array(["rx"]),
                  format=np.array(1))
    fields[field] = value
    np.savez(tmp_path / "path.npz", **fields)
    with pytest.raises(pam.SystemFileError, match=re.escape(message)):
        rig.read_path(tmp_path / "path.npz")
    with pytest.raises(pam.ModelTypeError, match="path = None: must be a file path"):
        rig.read_path(None)


def test_more_poles_than_the_data_support_are_refused_and_the_search_capped():
    measured = _measured(pam.secondary_path(SYSTEM), F[:50:2])       # 25 frequencies
    with expect_error("order = 76: more poles than 25 measured frequencies support (at "
                      "most 12"):
        rig.identify_path(measured, order=76)
    with pytest.warns(pam.PlausibilityWarning, match="max_order = 40 capped at 12 by the 25"):
        fit = rig.identify_path(measured, tolerance=1e-14)
    assert max(n for n, _ in fit.tried) <= 12
    with expect_error("support no pole pair"):
        rig.identify_path(_measured(pam.secondary_path(SYSTEM), F[:4]))


def test_a_measured_zero_is_refused_not_an_infinite_db_error():
    measured = _measured(pam.secondary_path(SYSTEM), F[:40])
    data = np.array(measured.frdata)
    data[0, 0, 7] = 0.0
    with expect_error(f"measured: rx/xa_m1 is exactly 0 at {F[7]:.6g} Hz"):
        rig.identify_path(control.frd(data, measured.omega, inputs=["xa_m1"],
                                      outputs=["rx"]))


def test_a_band_that_is_not_a_pair_is_a_type_error():
    with pytest.raises(pam.ModelTypeError, match=r"band_hz = 5.0: must be a pair"):
        rig.identify_path(_measured(pam.secondary_path(SYSTEM), F[:40]), band_hz=5.0)


def test_a_path_with_a_direct_term_is_fitted_with_it():
    """H(s) = 0.5 + (s + 2) / (s^2 + 0.4 s + 100): a direct term of 0.5 in closed form."""
    true = control.ss(control.tf([0.5, 1.2, 52.0], [1.0, 0.4, 100.0]), inputs=["u"],
                      outputs=["y"])
    fit = rig.identify_path(_measured(true, np.linspace(0.1, 5.0, 200)), tolerance=1e-10)
    np.testing.assert_allclose(fit.system.D, [[0.5]], rtol=1e-8)
    np.testing.assert_allclose(fit.poles, [complex(-0.2, np.sqrt(100 - 0.04))], rtol=1e-8)
    f = np.array([0.0, 0.37, 50.0, 1e4])                             # outside the fit too
    np.testing.assert_allclose(np.asarray(fit.system(2j * np.pi * f)).ravel(),
                               np.asarray(true(2j * np.pi * f)).ravel(), rtol=1e-7)


def test_the_stated_errors_are_the_models_own_against_the_data():
    """The fit error, and the magnitude and phase errors with their signs, recomputed from
    the state space handed out (python-control's response) against the measured data."""
    delayed = pam.secondary_path(SYSTEM)
    measured = _measured(delayed, F[:300])
    data = np.asarray(measured.frdata) * np.exp(-2j * np.pi * F[:300] * 0.004)   # 4 ms late
    shifted = control.frd(data, measured.omega, inputs=["xa_m1"], outputs=["rx"])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fit = rig.identify_path(shifted, order=8)
    model = np.asarray(control.frequency_response(fit.system, measured.omega).complex)
    model = model.reshape(data.shape)
    np.testing.assert_allclose(fit.error, np.sqrt(np.sum(np.abs(model - data) ** 2) /
                                                  np.sum(np.abs(data) ** 2)), rtol=1e-8)
    ratio = model[0, 0] / data[0, 0]
    np.testing.assert_allclose(fit.phase_error_deg[0], np.degrees(np.angle(ratio)), atol=1e-8)
    np.testing.assert_allclose(fit.magnitude_error_db[0], 20 * np.log10(np.abs(ratio)),
                               atol=1e-8)
    assert np.abs(fit.phase_error_deg).max() > 1.0        # a delay the poles do not follow


def test_a_mode_seen_in_one_channel_only_is_found():
    """Two outputs sharing the fit's poles: y1 sees a 1.6 Hz mode, y2 a 3.2 Hz mode only
    (closed form); the fit has both pole pairs and each channel's own FRF."""
    w1, w2 = 2 * np.pi * 1.6, 2 * np.pi * 3.2
    true = control.ss(control.tf([[[w1 ** 2]], [[0.3, 0.0]]],
                                 [[[1.0, 0.02 * w1, w1 ** 2]], [[1.0, 0.04 * w2, w2 ** 2]]]),
                      inputs=["u"], outputs=["y1", "y2"])
    f = np.linspace(0.1, 6.0, 300)
    fit = rig.identify_path(_measured(true, f), tolerance=1e-9)
    expected = np.sort_complex(np.array([p for p in true.poles() if p.imag > 0]))
    np.testing.assert_allclose(np.sort_complex(fit.poles), expected, rtol=1e-7)
    check = np.linspace(0.15, 5.9, 77)
    np.testing.assert_allclose(np.asarray(fit.system(2j * np.pi * check)),
                               np.asarray(true(2j * np.pi * check)), rtol=1e-6, atol=1e-9)
