"""The shipped synthetic campaign: what tests/campaign.py makes, and the loop run on it
recovers what only this test knows (the perturbed rates)."""

import warnings

import numpy as np
import pytest
from campaign import ACCELEROMETERS, NODES, TRUTH, write_campaign

import pt_active_mount as pam
from pt_active_mount import rig

pytest.importorskip("pyuff")
FILES = rig.sample_campaign()


def test_the_shipped_files_are_what_the_generator_makes(tmp_path):
    fresh = write_campaign(tmp_path)
    shipped, made = rig.read_uff(FILES["uff"]), rig.read_uff(fresh / "campaign.uff")
    assert shipped.nodes == made.nodes
    np.testing.assert_allclose(shipped.modes.shapes, made.modes.shapes, rtol=1e-5, atol=1e-12)
    np.testing.assert_allclose(shipped.frf().frdata, made.frf().frdata, rtol=1e-5)
    for name in ("path", "runup"):
        a = rig.read_channels(FILES[name])
        b = rig.read_channels(fresh / f"campaign_{name}.csv")
        for channel in a.names:
            np.testing.assert_allclose(a[channel], b[channel], rtol=1e-8, atol=1e-15)


def test_the_campaign_reads_in_si_at_the_test_points():
    data = rig.read_uff(FILES["uff"])
    assert data.units["length"] == 1000.0                       # written in mm
    assert data.nodes == {n: pytest.approx(xyz) for n, xyz in NODES.items()}
    assert data.modes.dofs == tuple(ACCELEROMETERS) and len(data.modes.frequencies_hz) == 6
    frd = data.frf("accelerance")
    true = pam.with_parameters(pam.example("park-singh-active"), TRUTH)
    exact = np.asarray(rig.model_frfs(true, frd, data.nodes, "accelerance").frdata)
    ratio = np.asarray(frd.frdata) / exact
    assert np.median(np.abs(ratio - 1)) < 0.03                  # 2 % noise


def test_the_update_recovers_the_perturbed_rates_within_their_standard_errors():
    data = rig.read_uff(FILES["uff"])
    base = pam.example("park-singh-active")
    before = rig.correlate_modes(base, data.modes)
    result = rig.update_model(base, data.modes,
                              {n: (0.5 * 280e3, 2 * 280e3) for n in TRUTH},
                              frequency_noise=0.003, shape_noise=0.03)
    truth = np.array(list(TRUTH.values()))
    assert np.all(np.abs(result.values - truth) < 3 * result.standard_errors)
    assert np.all(np.abs(result.values - truth) / truth < 0.03)
    assert np.abs(result.frequency_errors_after).max() < np.abs(before.frequency_error).max()


def test_the_identified_path_runs_fxlms_on_the_true_plant():
    estimate = rig.estimate_frf(rig.read_channels(FILES["path"]), ["xa_m1"], ["rx"],
                                nperseg=2048)
    fit = rig.identify_path(estimate.frd(), tolerance=0.05, band_hz=(2.0, 60.0))
    assert fit.f_hz.min() >= 2.0 and fit.f_hz.max() <= 60.0
    true = pam.with_parameters(pam.example("park-singh-active"), TRUTH)
    exact = pam.secondary_path(true)
    f = np.array([50.0])                                        # the 2nd order at 1500 rpm
    phase = np.degrees(np.angle(fit.system(2j * np.pi * f) / exact(2j * np.pi * f)))
    assert abs(float(np.squeeze(phase))) < 90                   # what filtered-x LMS needs
    t = np.arange(0.0, 2.0, 2e-4)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        run = pam.fxlms(true, t, 1500.0, {2.0: (100.0, 0.0)}, model=fit.system)
    assert not run.diverged
    reduction = run.order_reductions()["rx"][2.0]
    assert reduction > 6.0, reduction


def test_the_run_up_gives_the_speed_and_the_second_order_peak():
    data = rig.read_channels(FILES["runup"])
    rpm = rig.rpm_from_tacho(data.t, data["tacho"], 1)
    inner = (data.t > 0.3) & (data.t < 5.7)
    np.testing.assert_allclose(rpm[inner], 600 + 400 * data.t[inner], rtol=2e-3)
    track = pam.track_orders(data.t, data["rx"], rpm, [2.0, 4.0], revolutions=4.0)
    peak_rpm = track.rpm[np.argmax(np.abs(track.phasors[0]))]
    roll_hz = [m.frequency_hz for m in pam.complex_modes(pam.with_parameters(
        pam.example("park-singh-active"), TRUTH)) if m.dominant == ("rx",)][0]
    assert abs(2 * peak_rpm / 60 - roll_hz) < 2.0          # the 2nd order crosses the roll mode


def test_the_update_against_the_frfs_recovers_the_rates_too():
    test = rig.read_uff(FILES["uff"])
    result = rig.update_model(pam.example("park-singh-active"), test,
                              {n: (0.5 * 280e3, 2 * 280e3) for n in TRUTH},
                              frequency_noise=None, level_noise_db=0.2, band_hz=(5.0, 45.0))
    truth = np.array(list(TRUTH.values()))
    assert np.all(np.abs(result.values - truth) < 3 * result.standard_errors)
    assert result.level_difference_db_after < 0.2 < result.level_difference_db_before
    assert result.mac_before.size == 0 and "FRF levels" in result.table()


# -- the vehicle: transfer path analysis on the shipped operational data ---------------------
def test_the_shipped_vehicle_file_is_what_the_generator_makes(tmp_path):
    from campaign import _write_vehicle
    _write_vehicle(tmp_path / "vehicle.uff", np.random.default_rng(2027))
    shipped, made = rig.read_uff(FILES["vehicle"]), rig.read_uff(tmp_path / "vehicle.uff")
    assert shipped.nodes == made.nodes
    np.testing.assert_allclose(shipped.frf().frdata, made.frf().frdata, rtol=1e-9)
    np.testing.assert_allclose(shipped.spectra().frdata, made.spectra().frdata, rtol=1e-9)


def _vehicle_paths():
    from campaign import ACTIVE_NODES, PASSIVE_NODES, vehicle
    data = rig.read_uff(FILES["vehicle"])
    mounts = {m: (ACTIVE_NODES[m], PASSIVE_NODES[m]) for m in PASSIVE_NODES}
    f, active, passive = rig.mount_motions(data, mounts)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", pam.PlausibilityWarning)
        truth = pam.path_contributions(vehicle(), f, "b_seat_z")
    return data, mounts, f, active, passive, truth


def test_the_mount_stiffness_method_on_the_vehicle_is_as_good_as_the_model_s_rates():
    from campaign import true_system
    _, _, f, active, passive, truth = _vehicle_paths()
    scale = np.abs(truth.forces).max(axis=1, keepdims=True)
    exact = rig.mount_stiffness_forces(true_system(), f, active, passive)
    nominal = rig.mount_stiffness_forces(pam.example("park-singh-active"), f, active, passive)
    # 1 % noise on the motions; the nominal model's vertical rates of m2..m4 are 12, 10 and
    # 5 % off the truth, and so are its vertical forces there
    error = np.abs(exact.forces - truth.forces) / scale
    assert np.median(error) < 0.002 and np.percentile(error, 99) < 0.02
    z = [exact.channels.index(f"{m}_Z") for m in ("m2", "m3", "m4")]
    ratio = np.median(np.abs(nominal.forces[z] / exact.forces[z]), axis=1)
    np.testing.assert_allclose(ratio, [1 / 1.12, 1 / 0.90, 1 / 1.05], rtol=0.02)


def test_matrix_inversion_on_the_vehicle_is_within_its_stated_uncertainty():
    data, mounts, f, _, _, truth = _vehicle_paths()
    indicators = [o for o in data.frf().output_labels if not o.startswith("301:")]
    forces = rig.inverse_forces(rig.path_frf(data, mounts, indicators),
                                data.spectra(indicators), noise=0.01, frf_noise=0.01)
    z = np.abs(forces.forces - truth.forces) / forces.std
    # first order, a complex Gaussian: 95 % within 1.731 sigma, 99 % within 2.146
    assert 0.93 < np.mean(z < 1.731) < 0.98 and np.mean(z < 2.146) > 0.98
    seat = forces.contributions(rig.path_frf(data, mounts, ["301:+Z"]), "301:+Z", "m")
    measured = np.asarray(data.spectra(["301:+Z"]).frdata)[0, 0]
    assert np.median(np.abs(seat.total - measured) / np.abs(measured)) < 0.05


def test_the_vehicle_s_true_paths_and_what_each_method_makes_of_them():
    """The numbers docs/transfer-paths.md states."""
    from campaign import true_system
    data, mounts, f, active, passive, truth = _vehicle_paths()
    seat = rig.path_frf(data, mounts, ["301:+Z"])
    assert [p for p, _ in truth.ranking()] == ["m2", "m3", "m1", "m4"]
    nominal = rig.mount_stiffness_forces(pam.example("park-singh-active"), f, active, passive)
    exact = rig.mount_stiffness_forces(true_system(), f, active, passive)
    assert [p for p, _ in nominal.contributions(seat, "seat").ranking()] == \
        ["m3", "m2", "m1", "m4"]
    assert [p for p, _ in exact.contributions(seat, "seat").ranking()] == \
        ["m2", "m3", "m1", "m4"]
