"""A measured FRF matrix as a stable state space: the identified model of a known LTI."""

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
