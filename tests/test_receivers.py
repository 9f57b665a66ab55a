"""Flexible receivers: coupling, limits, closed forms, reciprocity and bad input."""

import numpy as np
import pytest
from conftest import expect_error, match_eigenvalues, response_difference
from test_responses import symmetric_box

import pt_active_mount as pam


def receiver_for(system, seed=0, frequencies=(28.0, 41.0), damping=(0.02, 0.03), scale=0.03,
                 name="body"):
    rng = np.random.default_rng(seed)
    shapes = {m.name: rng.normal(scale=scale, size=(3, len(frequencies))) for m in system.mounts}
    points = {"seat_rail": rng.normal(scale=scale, size=(3, len(frequencies)))}
    return pam.ModalReceiver(frequencies, damping, shapes, points, name=name)


ACTIVE = pam.example("park-singh-active")
COUPLED = ACTIVE.replace(receiver=receiver_for(ACTIVE))
F_HZ = np.linspace(0.0, 80.0, 321)


def test_signals_of_a_coupled_system():
    assert COUPLED.coordinate_names == pam.DOF_NAMES + ("body_mode1", "body_mode2")
    assert COUPLED.output_names[-15:-12] == ("b_m1_x", "b_m1_y", "b_m1_z")
    assert COUPLED.output_names[-3:] == ("b_seat_rail_x", "b_seat_rail_y", "b_seat_rail_z")
    assert COUPLED.input_names == pam.EXTERNAL_INPUTS + (
        "Fb_seat_rail_x", "Fb_seat_rail_y", "Fb_seat_rail_z", "xa_m1")
    assert COUPLED.base_input_names == ()   # every mount sits on the receiver
    ss = pam.state_space(COUPLED)
    assert ss.output_labels == list(COUPLED.output_names)
    assert ss.input_labels == list(COUPLED.input_names)
    assert ss.nstates == pam.state_space(ACTIVE).nstates + 4


@pytest.mark.parametrize("system", [COUPLED, pam.example("park-singh-coupled").replace(
    receiver=receiver_for(pam.example("park-singh-coupled"), seed=3, frequencies=(22.0, 35.0, 60.0),
                          damping=(0.01, 0.04, 0.02)))], ids=["active", "coupled-3-modes"])
def test_three_methods_agree_on_a_flexible_receiver(system):
    r = {m: pam.frequency_response(system, F_HZ, method=m).frdata for m in pam.METHODS}
    assert response_difference(system, r["modal"], r["direct"]) < 1e-9
    assert response_difference(system, r["state-space"], r["direct"]) < 1e-9


@pytest.mark.parametrize("system", [COUPLED, pam.example("park-singh-decoupled").replace(
    receiver=receiver_for(pam.example("park-singh-decoupled"), seed=1))],
    ids=["active", "decoupled"])
def test_modes_of_the_coupled_system_are_the_poles_of_its_state_space(system):
    modes = pam.complex_modes(system)
    assert match_eigenvalues(modes.eigenvalues, pam.state_space(system).poles()) < 1e-10
    np.testing.assert_allclose(modes.kinetic_energy.sum(axis=1), 1.0, rtol=1e-12)
    assert modes.kinetic_energy.shape[1] == 6 + system.receiver.modes
    kinds = [m.kind for m in modes]
    assert kinds.count("receiver") == system.receiver.modes
    assert all(set(m.dominant) <= set(system.coordinate_names) for m in modes)


def test_a_stiff_heavy_receiver_converges_to_the_rigid_ground():
    """Modes at 3-30 kHz and modal masses of 1e4-1e6 kg: the receiver hardly moves."""
    f = np.linspace(1.0, 60.0, 120)
    rigid = pam.frequency_response(ACTIVE, f).frdata
    errors = []
    for factor in (1.0, 10.0, 100.0):
        receiver = receiver_for(ACTIVE, seed=2, frequencies=(3000.0 * np.sqrt(factor),
                                                             4500.0 * np.sqrt(factor)),
                                scale=0.01 / np.sqrt(factor))
        flexible = pam.frequency_response(ACTIVE.replace(receiver=receiver), f,
                                          ACTIVE.input_names, ACTIVE.output_names).frdata
        errors.append(response_difference(ACTIVE, flexible, rigid))
    # 10 x the frequencies and 100 x the modal masses: the difference falls 100 x
    assert errors[0] < 1e-4 and errors[1] < errors[0] / 50 and errors[2] < errors[1] / 50
    modes = pam.complex_modes(ACTIVE.replace(receiver=receiver))
    lowest = [m.eigenvalue for m in modes if m.kind != "receiver"]
    assert match_eigenvalues(np.array(lowest), np.array(
        [m.eigenvalue for m in pam.complex_modes(ACTIVE)])) < 1e-6


def test_a_rigid_ground_is_the_default_and_replace_gives_it_back():
    assert ACTIVE.receiver is None and COUPLED.replace(receiver=None) == ACTIVE
    np.testing.assert_array_equal(pam.frequency_response(COUPLED.replace(receiver=None),
                                                         F_HZ).frdata,
                                  pam.frequency_response(ACTIVE, F_HZ).frdata)


@pytest.mark.parametrize("method", pam.METHODS)
def test_bounce_on_one_receiver_mode_is_the_two_dof_closed_form(method):
    """A symmetric box on one vertical body mode with equal shapes at the four attachments."""
    kz, cz, mass, a = 2.0e5, 400.0, 150.0, 0.05
    box = symmetric_box(kz, cz, mass)
    f_r, zeta = 32.0, 0.03
    receiver = pam.ModalReceiver([f_r], [zeta], {m.name: [[0.0], [0.0], [a]] for m in box.mounts},
                                 points={"floor": [[0.0], [0.0], [2 * a]]})
    system = box.replace(receiver=receiver)
    f = np.linspace(0.0, 60.0, 241)
    s = 2j * np.pi * f
    K = 4 * (kz + cz * s)
    w = 2 * np.pi * f_r
    # [[m s^2 + K, -a K], [-a K, s^2 + 2 zeta w s + w^2 + a^2 K]] [z, eta] = [Fz, 0]
    det = (mass * s**2 + K) * (s**2 + 2 * zeta * w * s + w**2 + a**2 * K) - (a * K) ** 2
    z = (s**2 + 2 * zeta * w * s + w**2 + a**2 * K) / det
    eta = a * K / det
    frd = pam.frequency_response(system, f, ["Fz", "Fb_floor_z"], ["z", "b_m1_z", "b_floor_z",
                                                                  "F_m3_z"], method=method)
    np.testing.assert_allclose(frd.frdata[0, 0], z, rtol=1e-9)
    np.testing.assert_allclose(frd.frdata[1, 0], a * eta, rtol=1e-9)
    np.testing.assert_allclose(frd.frdata[2, 0], 2 * a * eta, rtol=1e-9)
    np.testing.assert_allclose(frd.frdata[3, 0], (kz + cz * s) * (a * eta - z), rtol=1e-8)
    # reciprocity: the floor moves under the body force as the body under a floor force
    np.testing.assert_allclose(frd.frdata[0, 1], frd.frdata[2, 0], rtol=1e-9)


@pytest.mark.parametrize("method", pam.METHODS)
def test_receptance_between_powertrain_and_receiver_is_reciprocal(method):
    system = pam.example("park-singh-coupled").replace(
        receiver=receiver_for(pam.example("park-singh-coupled"), seed=4))
    f = np.linspace(0.5, 70.0, 140)
    loads = ["Fx", "Fy", "Fz"]
    points = ["Fb_seat_rail_x", "Fb_seat_rail_y", "Fb_seat_rail_z"]
    forward = pam.frequency_response(system, f, loads, ["b_seat_rail_x", "b_seat_rail_y",
                                                        "b_seat_rail_z"], method=method).frdata
    reverse = pam.frequency_response(system, f, points, ["x", "y", "z"], method=method).frdata
    np.testing.assert_allclose(forward, np.swapaxes(reverse, 0, 1), rtol=1e-8,
                               atol=1e-10 * np.abs(forward).max())


def test_receiver_points_move_with_the_modal_coordinates():
    f = np.linspace(1.0, 50.0, 50)
    frd = pam.frequency_response(COUPLED, f, ["T"], method="direct").frdata[:, 0]
    H = pam.receptance(COUPLED.assembly(), 2j * np.pi * f)[0]        # (f, d, d)
    eta = H[:, 6:, :] @ COUPLED.assembly().load_matrix[:, 0]
    receiver = COUPLED.receiver
    rows = [COUPLED.output_names.index(n) for n in receiver.output_names()]
    np.testing.assert_allclose(frd[rows].T, eta @ receiver.output_matrix().T, rtol=1e-9)


def test_statics_deflect_the_receiver():
    sag = pam.static_analysis(COUPLED)
    rigid = pam.static_analysis(ACTIVE)
    assert abs(sag.displacement[2]) > abs(rigid.displacement[2])
    np.testing.assert_allclose(sum(sag.load_share.values()), 1.0)


@pytest.mark.parametrize("build, message", [
    (lambda: pam.ModalReceiver([20.0], [0.02], {"m9": np.zeros((3, 1))}).__class__ and
     ACTIVE.replace(receiver=pam.ModalReceiver([20.0], [0.02], {"m9": np.zeros((3, 1))})),
     "shapes for mounts ['m9'], which the system does not have"),
    (lambda: pam.ModalReceiver([20.0, 30.0], [0.02, 0.02], {"m1": np.zeros((3, 1))}),
     "shapes['m1']: has shape (3, 1); must be (3, 2)"),
    (lambda: pam.ModalReceiver([20.0], [-0.01], {"m1": np.zeros((3, 1))}),
     "damping_ratios[0] = -0.01: must be in [0, 1)"),
    (lambda: pam.ModalReceiver([20.0], [0.01, 0.02], {"m1": np.zeros((3, 1))}),
     "damping_ratios: 2 values for 1 modes"),
    (lambda: pam.ModalReceiver([0.0], [0.01], {"m1": np.zeros((3, 1))}),
     "frequencies_hz[0] = 0.0: must be > 0 Hz"),
    (lambda: pam.ModalReceiver([20.0], [0.01], {"m1": [[np.nan], [0], [0]]}),
     "shapes['m1']: holds non-finite values"),
    (lambda: pam.ModalReceiver([20.0], [0.01], {}), "shapes = {}: name at least one mount"),
    (lambda: pam.ModalReceiver([20.0], [0.01], {"m1": np.zeros((3, 1))},
                               points={"m1": np.zeros((3, 1))}), "points ['m1']: have the names"),
    (lambda: pam.ModalReceiver([20.0], [0.01], [np.zeros((3, 1))]), "shapes = [array("),
    (lambda: ACTIVE.replace(receiver="body"), "receiver = 'body': must be a ModalReceiver"),
])
def test_bad_receivers_are_refused(build, message):
    with expect_error(message):
        build()
