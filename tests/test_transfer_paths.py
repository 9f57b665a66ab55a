"""Transfer path analysis on the model and from operational test data: contributions that sum to
the target the coupled model computes, forces recovered by the mount-stiffness method, by
matrix inversion and as in-situ blocked forces (the blocked-force theorem as witness), and
pyFBS's truncated pseudo-inverse on the same data."""

import json
import subprocess
import warnings

import control
import numpy as np
import pytest
from conftest import expect_error

import pt_active_mount as pam
from pt_active_mount import rig

MOUNTS = ("m1", "m2", "m3", "m4")
INDICATORS = ("p1", "p2", "p3", "p4", "p5", "p6")
F_HZ = np.linspace(5.0, 80.0, 76)
AXES = ("x", "y", "z")


def _body(mounts=MOUNTS, seed=7):
    """A made-up body with 16 modes, 14-190 Hz: shapes at the attachments, six indicator
    points, the seat and a point ``a_<mount>`` at each attachment (a force there is a force
    at the attachment: the in-situ blocked-force test needs it)."""
    rng = np.random.default_rng(seed)
    modes = 16
    attachments = {m: 0.02 * rng.standard_normal((3, modes)) for m in mounts}
    points = {p: 0.02 * rng.standard_normal((3, modes)) for p in INDICATORS}
    points["seat"] = 0.02 * rng.standard_normal((3, modes))
    points.update({f"a_{m}": attachments[m] for m in mounts})
    return pam.ModalReceiver(np.geomspace(14.0, 190.0, modes), np.full(modes, 0.03),
                             attachments, points, name="body")


SYSTEM = pam.example("park-singh-active")
CAR = SYSTEM.replace(receiver=_body(), name="car")


def _quiet(call, *args, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", pam.PlausibilityWarning)
        return call(*args, **kwargs)


def _frd(data, inputs, outputs, f=F_HZ):
    return control.frd(np.asarray(data), 2 * np.pi * f, inputs=list(inputs), outputs=list(outputs))


# -- the model -------------------------------------------------------------------------------
@pytest.mark.parametrize("method", ["direct", "modal", "state-space"])
def test_the_contributions_sum_to_the_target_the_coupled_model_computes(method):
    tpa = _quiet(pam.path_contributions, CAR, F_HZ, "b_seat_z", torque=120.0,
                 commands={"m1": (0.2e-3, 150.0)}, method=method)
    assert tpa.channels == tuple(f"{m}_{a}" for m in MOUNTS for a in "XYZ")
    total = tpa.contributions.sum(axis=0)
    np.testing.assert_allclose(total, tpa.total, rtol=1e-10, atol=1e-10 * np.abs(tpa.total).max())
    direct = _quiet(pam.harmonic_response, CAR, F_HZ, 120.0, {"m1": (0.2e-3, 150.0)},
                    method="direct", outputs=["b_seat_z"])["b_seat_z"]
    np.testing.assert_allclose(tpa.total, direct, rtol=1e-9)
    paths = tpa.by_path()
    np.testing.assert_allclose(sum(paths.values()), tpa.total, rtol=1e-10,
                               atol=1e-10 * np.abs(tpa.total).max())
    assert tpa.unit == "m" and tpa.system is CAR


def test_the_forces_are_those_the_mounts_put_into_the_receiver():
    tpa = _quiet(pam.path_contributions, CAR, F_HZ, "b_seat_z")
    response = _quiet(pam.harmonic_response, CAR, F_HZ, method="direct")
    for k, m in enumerate(MOUNTS):
        # -sum_j e_j F_T,j: element forces along their axes, rotated to global, negated
        mount = CAR.mounts[k]
        local = np.array([response[f"F_{m}_{a}"] for a in AXES])
        np.testing.assert_allclose(tpa.forces[3 * k:3 * k + 3], -mount.rotation @ local,
                                   rtol=1e-12)


def test_a_measured_transfer_gives_the_contributions_the_receiver_gives():
    own = _quiet(pam.path_contributions, CAR, F_HZ, "b_seat_z")
    R = CAR.receiver.receptance(F_HZ, ["seat"], list(MOUNTS))[:, 2, :]     # (F, 12)
    transfer = _frd(R.T[None], [f"{m}_{a}" for m in MOUNTS for a in "XYZ"], ["seat_z"])
    given = _quiet(pam.path_contributions, CAR, F_HZ, "seat_z", transfer=transfer, unit="m")
    np.testing.assert_allclose(given.contributions, own.contributions, rtol=1e-12, atol=1e-20)
    assert given.unit == "m" and given.target == "seat_z"
    # on a coarser grid the transfer is interpolated; outside it, refused
    with expect_error("lies outside the transfer's"):
        pam.path_contributions(CAR, [90.0], "seat_z", transfer=transfer)


def test_only_the_mounts_on_the_receiver_are_paths():
    half = SYSTEM.replace(receiver=_body(("m1", "m2")))
    tpa = _quiet(pam.path_contributions, half, F_HZ, "b_seat_z")
    assert tpa.paths == ("m1", "m2")
    np.testing.assert_allclose(tpa.contributions.sum(axis=0), tpa.total, rtol=1e-10,
                               atol=1e-10 * np.abs(tpa.total).max())


def test_an_engine_order_over_speed_is_the_contributions_at_its_frequencies():
    rpm = np.linspace(600.0, 2400.0, 19)
    order = _quiet(pam.order_path_contributions, CAR, rpm, 2.0, "b_seat_z", torque=80.0)
    direct = _quiet(pam.path_contributions, CAR, 2.0 * rpm / 60.0, "b_seat_z", torque=80.0)
    np.testing.assert_allclose(order.f_hz, 2.0 * rpm / 60.0)
    np.testing.assert_allclose(order.contributions, direct.contributions, rtol=1e-12)
    assert order.table().startswith("paths into b_seat_z (model, order 2, 600-2400 rpm)")
    assert order.ranking()[0][0] in MOUNTS


def test_the_ranking_and_the_table_agree():
    tpa = _quiet(pam.path_contributions, CAR, F_HZ, "b_seat_z")
    ranking = tpa.ranking()
    rms = {p: np.sqrt(np.mean(np.abs(v) ** 2)) for p, v in tpa.by_path().items()}
    assert [p for p, _ in ranking] == sorted(rms, key=lambda p: -rms[p])
    rows = tpa.table().splitlines()[3:]
    assert [r.split()[0] for r in rows] == [p for p, _ in ranking]
    at = tpa.ranking(f_hz=20.0)
    k = np.argmin(np.abs(F_HZ - 20.0))
    assert at[0][1] == pytest.approx(max(abs(v[k]) for v in tpa.by_path().values()))


def test_the_plots_draw_the_paths():
    import matplotlib
    matplotlib.use("Agg")
    tpa = _quiet(pam.path_contributions, CAR, F_HZ, "b_seat_z")
    bars = pam.plot_path_contributions(tpa, f_hz=30.0)
    heights = [p.get_height() for p in bars.axes[0, 0].patches]
    k = np.argmin(np.abs(F_HZ - 30.0))
    np.testing.assert_allclose(heights, [abs(v[k]) for v in tpa.by_path().values()] +
                               [abs(tpa.total[k])], rtol=1e-12)
    lines = pam.plot_path_contributions(tpa, label="car").axes[0, 0].get_lines()
    assert [line.get_label() for line in lines] == [f"car: {m}" for m in MOUNTS] + ["car: total"]


@pytest.mark.parametrize("call, message", [
    (lambda: pam.path_contributions(SYSTEM, F_HZ, "b_seat_z"), "the system has no receiver"),
    (lambda: pam.path_contributions(CAR, F_HZ, "rx"), "target = 'rx': a path target"),
    (lambda: pam.path_contributions(CAR, F_HZ, "b_nowhere_z"), "not an output of receiver"),
    (lambda: pam.path_contributions(CAR, F_HZ, "y", transfer=_frd(
        np.ones((1, 1, F_HZ.size)), ["m9_X"], ["y"])), "transfer input 'm9_X'"),
    (lambda: pam.order_path_contributions(CAR, [-1.0], 2.0, "b_seat_z"), "engine speeds must be finite and > 0"),
])
def test_bad_input_is_named(call, message):
    with pytest.raises((pam.ModelError, pam.ModelTypeError)) as raised:
        call()
    assert message in str(raised.value)


# -- operational data synthesised from the model ---------------------------------------------
def _operation():
    """The car's operational responses at the indicators and the truth of its path forces."""
    outputs = [f"b_{p}_{a}" for p in INDICATORS for a in AXES]
    response = _quiet(pam.harmonic_response, CAR, F_HZ, method="direct",
                      outputs=list(CAR.output_names))
    y = np.array([response[o] for o in outputs])
    truth = _quiet(pam.path_contributions, CAR, F_HZ, "b_seat_z")
    return outputs, y, response, truth


def _receiver_frfs(outputs):
    """The body alone (the powertrain removed): indicators per attachment force."""
    R = CAR.receiver.receptance(F_HZ, list(INDICATORS), list(MOUNTS))     # (F, 18, 12)
    return _frd(np.moveaxis(R, 0, 2), [f"{m}_{a}" for m in MOUNTS for a in "XYZ"], outputs)


def test_matrix_inversion_recovers_the_operational_forces():
    outputs, y, _, truth = _operation()
    forces = rig.inverse_forces(_receiver_frfs(outputs), _frd(y[:, None], ["operation"], outputs))
    np.testing.assert_allclose(forces.forces, truth.forces, rtol=1e-6,
                               atol=1e-6 * np.abs(truth.forces).max())
    assert forces.method == "matrix inversion" and np.all(forces.kept == 12)
    assert np.all(forces.condition > 1) and np.all(np.isfinite(forces.condition))
    # contributions to the seat from the body's own FRFs to it: the target, 1e-6
    R = CAR.receiver.receptance(F_HZ, ["seat"], list(MOUNTS))[:, 2, :]
    seat = forces.contributions(_frd(R.T[None], forces.channels, ["seat_z"]), "seat_z", "m")
    np.testing.assert_allclose(seat.total, truth.total, rtol=1e-6)
    np.testing.assert_allclose(seat.contributions, truth.contributions, rtol=1e-5,
                               atol=1e-6 * np.abs(truth.total).max())


def test_with_noise_the_forces_are_within_their_stated_uncertainty():
    outputs, y, _, truth = _operation()
    rng = np.random.default_rng(11)
    noise = 0.01
    errors = []
    for _ in range(20):
        noisy = y * (1 + noise / np.sqrt(2) * (rng.standard_normal(y.shape) +
                                               1j * rng.standard_normal(y.shape)))
        forces = rig.inverse_forces(_receiver_frfs(outputs),
                                    _frd(noisy[:, None], ["operation"], outputs), noise=noise)
        errors.append(np.abs(forces.forces - truth.forces) / forces.std)
    errors = np.array(errors)
    # |complex Gaussian| / sigma (sigma^2 = E|e|^2): P(< x) = 1 - exp(-x^2), so 95 % lie
    # below 1.731 and 99 % below 2.146
    assert 0.93 < np.mean(errors < 1.731) < 0.97
    assert 0.98 < np.mean(errors < 2.146) < 0.995


def test_truncation_keeps_the_largest_singular_values():
    outputs, y, _, _ = _operation()
    frf, operation = _receiver_frfs(outputs), _frd(y[:, None], ["operation"], outputs)
    kept = rig.inverse_forces(frf, operation, keep=6)
    assert np.all(kept.kept == 6)
    H = np.moveaxis(np.asarray(frf.frdata), 2, 0)
    U, s, Vh = np.linalg.svd(H[10], full_matrices=False)
    expected = Vh[:6].conj().T @ np.diag(1 / s[:6]) @ U[:, :6].conj().T @ y[:, 10]
    np.testing.assert_allclose(kept.forces[:, 10], expected, rtol=1e-10)
    coarse = rig.inverse_forces(frf, operation, rcond=0.5)
    assert np.all(coarse.kept < 12)


def test_in_situ_blocked_forces_are_the_forces_into_a_rigid_ground():
    outputs, y, response, _ = _operation()
    inputs = [f"Fb_a_{m}_{a}" for m in MOUNTS for a in AXES]
    # the assembly's FRFs from a force at each attachment (the point a_<mount> on the body)
    Y = _quiet(pam.frf, CAR, F_HZ, inputs, outputs + ["b_seat_z"], method="direct")
    channels = [f"{m}_{a}" for m in MOUNTS for a in "XYZ"]
    assembled = _frd(np.asarray(Y.frdata)[:-1], channels, outputs)
    blocked = rig.inverse_forces(assembled, _frd(y[:, None], ["operation"], outputs),
                                 what="blocked forces")
    grounded = _quiet(pam.harmonic_response, SYSTEM, F_HZ, method="direct")
    into_ground = np.concatenate([-SYSTEM.mounts[k].rotation @ np.array(
        [grounded[f"F_{m}_{a}"] for a in AXES]) for k, m in enumerate(MOUNTS)])
    np.testing.assert_allclose(blocked.forces, into_ground, rtol=1e-6,
                               atol=1e-6 * np.abs(into_ground).max())
    # the blocked-force theorem: the assembly's FRFs to the seat times the blocked forces
    seat = blocked.contributions(_frd(np.asarray(Y.frdata)[-1:], channels, ["seat"]), "seat")
    np.testing.assert_allclose(seat.total, response["b_seat_z"], rtol=1e-6)


def test_the_mount_stiffness_method_gives_the_model_s_forces():
    _, _, response, truth = _operation()
    q = np.array([response[n] for n in ("x", "y", "z", "rx", "ry", "rz")])
    active, passive = {}, {}
    for mount in CAR.mounts:
        r = np.asarray(mount.location)
        # the powertrain at the mount point: t + theta x r
        active[mount.name] = q[:3] + np.cross(q[3:].T, r).T
        passive[mount.name] = np.array([response[f"b_{mount.name}_{a}"] for a in AXES])
    forces = rig.mount_stiffness_forces(CAR, F_HZ, active, passive)
    # the actuator of m1 is at rest here (no command): the passive paths carry all
    np.testing.assert_allclose(forces.forces, truth.forces, rtol=1e-9,
                               atol=1e-9 * np.abs(truth.forces).max())
    assert forces.system is CAR and forces.method == "mount stiffness"
    # a stiffness 10 % off is a force 10 % off along that element, the others unchanged
    stiff = CAR.with_element("m2", "z", pam.Rubber(1.1 * CAR.slot("m2_z").element.k,
                                                   1.1 * CAR.slot("m2_z").element.c))
    off = rig.mount_stiffness_forces(stiff, F_HZ, active, passive)
    rotation = np.asarray(CAR.mounts[1].rotation)
    local, local_off = rotation.T @ forces.forces[3:6], rotation.T @ off.forces[3:6]
    np.testing.assert_allclose(local_off, [local[0], local[1], 1.1 * local[2]], rtol=1e-9)


def test_the_mount_stiffness_method_on_inclined_mounts_on_the_ground():
    tilted = SYSTEM.replace(mounts=[pam.Mount(m.name, m.location, x=m.x, y=m.y, z=m.z,
                                              angles_deg=(12.0 * k, -20.0 + 6 * k, 30 - 9 * k))
                                    for k, m in enumerate(SYSTEM.mounts, 1)], name="tilted")
    response = _quiet(pam.harmonic_response, tilted, F_HZ, method="direct")
    q = np.array([response[n] for n in ("x", "y", "z", "rx", "ry", "rz")])
    active = {m.name: q[:3] + np.cross(q[3:].T, np.asarray(m.location)).T for m in tilted.mounts}
    forces = rig.mount_stiffness_forces(tilted, F_HZ, active, {})
    into_ground = np.concatenate([-m.rotation @ np.array([response[f"F_{m.name}_{a}"]
                                                          for a in AXES]) for m in tilted.mounts])
    np.testing.assert_allclose(forces.forces, into_ground, rtol=1e-9,
                               atol=1e-9 * np.abs(into_ground).max())


@pytest.mark.parametrize("call, message", [
    (lambda: rig.inverse_forces(_frd(np.ones((2, 3, F_HZ.size)), ["m1_X", "m1_Y", "m1_Z"],
                                     ["a", "b"]),
                                _frd(np.ones((2, 1, F_HZ.size)), ["u"], ["a", "b"])),
     "2 indicators for 3 path forces"),
    (lambda: rig.inverse_forces(_frd(np.ones((2, 1, F_HZ.size)), ["m1_X"], ["a", "b"]),
                                _frd(np.ones((1, 1, F_HZ.size)), ["u"], ["a"])),
     "no indicator 'b'"),
    (lambda: rig.inverse_forces(_frd(np.ones((2, 1, F_HZ.size)), ["m1_X"], ["a", "b"]),
                                _frd(np.ones((2, 1, 5)), ["u"], ["a", "b"], F_HZ[:5])),
     "are not the forces' 76"),
    (lambda: rig.inverse_forces(_frd(np.ones((2, 1, F_HZ.size)), ["m1_X"], ["a", "b"]),
                                _frd(np.ones((2, 1, F_HZ.size)), ["u"], ["a", "b"]), keep=2),
     "keep = 2"),
    (lambda: rig.inverse_forces(_frd(np.ones((2, 1, F_HZ.size)), ["force"], ["a", "b"]),
                                _frd(np.ones((2, 1, F_HZ.size)), ["u"], ["a", "b"])),
     "frf input 'force'"),
    (lambda: rig.inverse_forces(_frd(np.ones((2, 1, F_HZ.size)), ["m1_X"], ["a", "b"]),
                                _frd(np.ones((2, 1, F_HZ.size)), ["u"], ["a", "b"]),
                                what="in situ"), "what = 'in situ'"),
    (lambda: rig.mount_stiffness_forces(CAR, F_HZ, {"m1": np.zeros((3, F_HZ.size))}, {}),
     "no motion of mount 'm1''s attachment"),
    (lambda: rig.mount_stiffness_forces(SYSTEM, F_HZ, {"m9": np.zeros((3, F_HZ.size))}, {}),
     "mount 'm9' is not a mount"),
    (lambda: rig.mount_stiffness_forces(SYSTEM, F_HZ, {"m1": np.zeros((2, F_HZ.size))}, {}),
     "active['m1']: shape (2, 76)"),
])
def test_bad_test_data_is_named(call, message):
    with pytest.raises((pam.ModelError, pam.ModelTypeError)) as raised:
        call()
    assert message in str(raised.value)


# -- pyFBS's truncated pseudo-inverse on the same data, in the peers' venv -------------------
_PYFBS = r'''
import json, sys, warnings
import numpy as np
warnings.simplefilter("ignore")
import pyfbs
data = np.load(sys.argv[1])
H, y = data["H"], data["y"]                                      # (F, I, C), (F, I)
forces = [pyfbs.tpinv(H[k], trunc=int(data["keep"]), mode="keep") @ y[k]
          for k in range(H.shape[0])]
print(json.dumps({"re": np.real(forces).tolist(), "im": np.imag(forces).tolist()}))
'''


@pytest.mark.parametrize("keep", [12, 8])
def test_pyfbs_gives_the_same_forces(tmp_path, keep):
    from conftest import peer_python
    python = peer_python()
    outputs, y, _, _ = _operation()
    frf = _receiver_frfs(outputs)
    ours = rig.inverse_forces(frf, _frd(y[:, None], ["operation"], outputs), keep=keep)
    np.savez(tmp_path / "tpa.npz", H=np.moveaxis(np.asarray(frf.frdata), 2, 0), y=y.T,
             keep=keep)
    done = subprocess.run([python, "-c", _PYFBS, str(tmp_path / "tpa.npz")],
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    peer = json.loads(done.stdout.strip().splitlines()[-1])
    theirs = (np.array(peer["re"]) + 1j * np.array(peer["im"])).T
    np.testing.assert_allclose(ours.forces, theirs, rtol=1e-9, atol=1e-12 * np.abs(theirs).max())


def test_the_force_plot_draws_the_forces_and_the_condition():
    import matplotlib
    matplotlib.use("Agg")
    outputs, y, _, _ = _operation()
    forces = rig.inverse_forces(_receiver_frfs(outputs), _frd(y[:, None], ["operation"], outputs))
    top, bottom = rig.plot_path_forces(forces).axes[:, 0]
    for line, value in zip(top.get_lines(), forces.forces):
        np.testing.assert_allclose(line.get_ydata(), np.abs(value))
    assert [line.get_label() for line in top.get_lines()] == list(forces.channels)
    np.testing.assert_allclose(bottom.get_lines()[0].get_ydata(), forces.condition)


def test_the_placement_plot_draws_the_ranking_best_first():
    import matplotlib
    matplotlib.use("Agg")
    ranking = pam.place_actuators(pam.example("park-singh-passive"), [900.0, 3000.0])
    bars = pam.plot_placement(ranking).axes[0, 0].patches
    n = len(ranking.candidates)
    order = ranking.order()
    np.testing.assert_allclose([b.get_height() for b in bars[:n]], ranking.reduction_db[order])
    np.testing.assert_allclose([b.get_height() for b in bars[n:]], ranking.coupling_db[order])
