"""Flexible receivers: coupling, limits, closed forms, reciprocity and bad input."""

import control
import numpy as np
import pytest
from conftest import expect_error, match_eigenvalues, response_difference
from test_responses import symmetric_box

import pt_active_mount as pam
from pt_active_mount.model.parameters import parameter_unit
from pt_active_mount.model.assembly import _EXTERNAL_INPUTS
from pt_active_mount.analyses.methods import _METHODS as METHODS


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
    assert COUPLED.input_names == _EXTERNAL_INPUTS + (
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
    r = {m: pam.frf(system, F_HZ, method=m).frdata for m in METHODS}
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
    rigid = pam.frf(ACTIVE, f).frdata
    errors = []
    for factor in (1.0, 10.0, 100.0):
        receiver = receiver_for(ACTIVE, seed=2, frequencies=(3000.0 * np.sqrt(factor),
                                                             4500.0 * np.sqrt(factor)),
                                scale=0.01 / np.sqrt(factor))
        flexible = pam.frf(ACTIVE.replace(receiver=receiver), f,
                           ACTIVE.input_names, ACTIVE.output_names).frdata
        errors.append(response_difference(ACTIVE, flexible, rigid))
    # each step: 10 x the modal masses and 10 x the squared frequencies; the difference falls 100 x
    assert errors[0] < 1e-4 and errors[1] < errors[0] / 50 and errors[2] < errors[1] / 50
    modes = pam.complex_modes(ACTIVE.replace(receiver=receiver))
    lowest = [m.eigenvalue for m in modes if m.kind != "receiver"]
    assert match_eigenvalues(np.array(lowest), np.array(
        [m.eigenvalue for m in pam.complex_modes(ACTIVE)])) < 1e-6


def test_a_rigid_ground_is_the_default_and_replace_gives_it_back():
    assert ACTIVE.receiver is None and COUPLED.replace(receiver=None) == ACTIVE
    np.testing.assert_array_equal(pam.frf(COUPLED.replace(receiver=None),
                                          F_HZ).frdata,
                                  pam.frf(ACTIVE, F_HZ).frdata)


@pytest.mark.parametrize("method", METHODS)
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
    frd = pam.frf(system, f, ["Fz", "Fb_floor_z"], ["z", "b_m1_z", "b_floor_z",
                                                                  "F_m3_z"], method=method)
    np.testing.assert_allclose(frd.frdata[0, 0], z, rtol=1e-9)
    np.testing.assert_allclose(frd.frdata[1, 0], a * eta, rtol=1e-9)
    np.testing.assert_allclose(frd.frdata[2, 0], 2 * a * eta, rtol=1e-9)
    np.testing.assert_allclose(frd.frdata[3, 0], (kz + cz * s) * (a * eta - z), rtol=1e-8)
    # reciprocity: the floor moves under the body force as the body under a floor force
    np.testing.assert_allclose(frd.frdata[0, 1], frd.frdata[2, 0], rtol=1e-9)


@pytest.mark.parametrize("method", METHODS)
def test_receptance_between_powertrain_and_receiver_is_reciprocal(method):
    system = pam.example("park-singh-coupled").replace(
        receiver=receiver_for(pam.example("park-singh-coupled"), seed=4))
    f = np.linspace(0.5, 70.0, 140)
    loads = ["Fx", "Fy", "Fz"]
    points = ["Fb_seat_rail_x", "Fb_seat_rail_y", "Fb_seat_rail_z"]
    forward = pam.frf(system, f, loads, ["b_seat_rail_x", "b_seat_rail_y",
                                                        "b_seat_rail_z"], method=method).frdata
    reverse = pam.frf(system, f, points, ["x", "y", "z"], method=method).frdata
    np.testing.assert_allclose(forward, np.swapaxes(reverse, 0, 1), rtol=1e-8,
                               atol=1e-10 * np.abs(forward).max())


def test_receiver_points_move_with_the_modal_coordinates():
    f = np.linspace(1.0, 50.0, 50)
    frd = pam.frf(COUPLED, f, ["T"], method="direct").frdata[:, 0]
    H = pam.core.receptance(COUPLED.assembly(), 2j * np.pi * f)[0]        # (f, d, d)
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


# -- the same receiver coupled three ways ---------------------------------------------------

@pytest.mark.parametrize("system", [ACTIVE, pam.example("park-singh-coupled")],
                         ids=["active", "coupled"])
def test_state_space_direct_and_substructured_couplings_agree(system):
    receiver = receiver_for(system, seed=6)
    modal = system.replace(receiver=receiver)
    lti = system.replace(receiver=pam.LTIReceiver(receiver.state_space()))
    measured = system.replace(receiver=pam.ReceptanceReceiver.from_receiver(receiver, F_HZ))
    assert lti.input_names == modal.input_names and lti.output_names == modal.output_names
    reference = pam.frf(modal, F_HZ, method="direct").frdata
    for coupled, method in ((modal, "modal"), (modal, "state-space"), (lti, "state-space"),
                            (lti, "direct"), (measured, "direct")):
        data = pam.frf(coupled, F_HZ, method=method).frdata
        assert response_difference(modal, data, reference) < 1e-9, (coupled.receiver, method)
    assert match_eigenvalues(pam.state_space(lti).poles(),
                             pam.complex_modes(modal).eigenvalues) < 1e-10


def test_measured_receptance_is_interpolated_between_its_frequencies():
    receiver = receiver_for(ACTIVE, seed=7)
    f = np.linspace(0.0, 80.0, 8001)                  # 0.01 Hz steps
    measured = ACTIVE.replace(receiver=pam.ReceptanceReceiver.from_receiver(receiver, f))
    modal = ACTIVE.replace(receiver=receiver)
    between = np.linspace(0.005, 79.995, 200)
    exact = pam.frf(modal, between, ["T"], ["rx", "b_seat_rail_z"],
                    method="direct").frdata
    interpolated = pam.frf(measured, between, ["T"], ["rx", "b_seat_rail_z"],
                           method="direct").frdata
    assert np.max(np.abs(interpolated - exact) / np.abs(exact).max(axis=2, keepdims=True)) < 1e-3
    with expect_error("80.5 Hz is outside its measured range 0-80 Hz"):
        pam.frf(measured, [80.5], method="direct")


def test_harmonic_and_time_responses_on_a_receiver():
    response = pam.harmonic_response(COUPLED, [12.0, 30.0], commands={"m1": (1e-4, 180.0)})
    direct = pam.frf(COUPLED, [12.0, 30.0], ["T", "xa_m1"], ["b_seat_rail_z"],
                     method="direct").frdata[0]
    np.testing.assert_allclose(response["b_seat_rail_z"], 100.0 * direct[0] - 1e-4 * direct[1],
                               rtol=1e-9)
    t = np.linspace(0.0, 0.2, 401)
    run = pam.simulate(COUPLED, t, torque=np.full(t.size, 10.0))
    assert "b_seat_rail_z" in run.output_labels


@pytest.mark.parametrize("build, message", [
    (lambda: pam.LTIReceiver(3), "system = 3: must be a control.StateSpace"),
    (lambda: pam.LTIReceiver(control.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]],
                                        inputs=["F1"], outputs=["b_m1_z"])),
     "input 'F1': must be named Fb_<name>_<x|y|z>"),
    (lambda: pam.LTIReceiver(control.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]],
                                        inputs=["Fb_m1_z"], outputs=["b_m1_z"])),
     "inputs: ['Fb_m1_x', 'Fb_m1_y'] are missing"),
    (lambda: pam.LTIReceiver(control.ss(-np.eye(3), np.eye(3), np.eye(3), np.eye(3) * 1e-9,
                                        inputs=["Fb_m1_x", "Fb_m1_y", "Fb_m1_z"],
                                        outputs=["b_m1_x", "b_m1_y", "b_m1_z"])),
     "D != 0, its displacement responds instantly"),
    (lambda: ACTIVE.replace(receiver=pam.LTIReceiver(control.ss(
        -np.eye(3), np.eye(3), np.eye(3), np.zeros((3, 3)),
        inputs=["Fb_q_x", "Fb_q_y", "Fb_q_z"], outputs=["b_q_x", "b_q_y", "b_q_z"]))),
     "none of its names ['q'] is a mount of the system"),
    (lambda: pam.state_space(ACTIVE.replace(receiver=pam.LTIReceiver(control.ss(
        -np.eye(3), np.eye(3), np.eye(3), np.zeros((3, 3)),
        inputs=["Fb_m1_x", "Fb_m1_y", "Fb_m1_z"], outputs=["b_m1_x", "b_m1_y", "b_m1_z"],
        name="firstorder")))), "C B != 0, its velocity responds instantly"),
    (lambda: pam.ReceptanceReceiver([1.0, 2.0], np.zeros((2, 3, 3)), ["m1", "m2"]),
     "receptance: has shape (2, 3, 3); must be (2, 6, 6)"),
    (lambda: pam.ReceptanceReceiver([1.0, 2.0], np.full((2, 3, 3), np.nan), ["m1"]),
     "receptance[0, 0, 0] = np.float64(nan) at 1 Hz: must be finite"),
    (lambda: pam.ReceptanceReceiver([2.0, 1.0], np.zeros((2, 3, 3)), ["m1"]),
     "f_hz = [2.0, 1.0]: must be at least two finite, increasing frequencies"),
    (lambda: pam.complex_modes(ACTIVE.replace(receiver=pam.ReceptanceReceiver(
        [1.0, 2.0], np.zeros((2, 3, 3)), ["m1"]))), "sits on ReceptanceReceiver 'receiver'"),
    (lambda: pam.frf(ACTIVE.replace(receiver=pam.ReceptanceReceiver(
        [1.0, 2.0], np.zeros((2, 3, 3)), ["m1"])), [1.5]), "method='modal': system"),
])
def test_bad_lti_and_measured_receivers_are_refused(build, message):
    with expect_error(message):
        build()


def test_seat_rail_acceleration_in_si_and_db():
    f = np.array([0.0, 10.0, 25.0])
    response = pam.harmonic_response(COUPLED, f)
    a = response.acceleration("b_seat_rail_z")
    np.testing.assert_allclose(a, -(2 * np.pi * f) ** 2 * response["b_seat_rail_z"])
    level = response.acceleration_db("b_seat_rail_z")
    np.testing.assert_allclose(level[1:], 20 * np.log10(np.abs(a[1:]) / 1e-6))
    assert level[0] == -np.inf
    with expect_error("output 'F_m1_z': is a N signal"):
        response.acceleration("F_m1_z")
    with expect_error("acceleration levels in dB re 1e-6 m/s^2 are for translations"):
        response.acceleration_db("rx")


def test_actuator_design_can_quiet_the_seat_rail_instead_of_the_roll():
    f = np.linspace(5.0, 45.0, 81)
    rail = pam.design_actuator(COUPLED, f, targets=["b_seat_rail_z"])
    roll = pam.design_actuator(COUPLED, f, targets=["rx"])
    k = COUPLED.output_names.index("b_seat_rail_z")
    assert np.all(np.abs(rail.residual[k]) <= np.abs(roll.residual[k]) * (1 + 1e-9))
    # one actuator, one target: the seat rail is cancelled (to round-off) at every frequency
    assert np.all(np.abs(rail.residual[k]) < 1e-9 * np.abs(rail.passive[k]))
    commanded = pam.harmonic_response(COUPLED, f[:3], commands={
        "m1": (float(rail.amplitude[0, 0]), float(rail.phase_deg[0, 0]))})
    np.testing.assert_allclose(commanded["b_seat_rail_z"][0], rail.residual[k, 0],
                               atol=1e-9 * abs(rail.passive[k, 0]))


def test_sweeps_over_receiver_parameters_equal_rebuilt_systems():
    values = {"receiver.frequencies_hz[0]": [24.0, 28.0, 36.0],
              "receiver.damping_ratios[1]": [0.01, 0.03, 0.05]}
    result = pam.sweep(COUPLED, values, grid=False, f_hz=[10.0, 30.0], inputs=["T"])
    for k in range(3):
        rebuilt = pam.with_parameters(COUPLED, {n: v[k] for n, v in values.items()})
        modes = pam.complex_modes(rebuilt)
        np.testing.assert_allclose(result.frequencies_hz[k], modes.frequencies_hz, rtol=1e-10)
        np.testing.assert_allclose(result.kinetic_energy[k], modes.kinetic_energy, atol=1e-10)
        np.testing.assert_array_equal(result.is_body[k], [m.kind == "body" for m in modes])
        response = pam.frf(rebuilt, [10.0, 30.0], ["T"], list(pam.DOF_NAMES),
                           method="direct").frdata
        np.testing.assert_allclose(result.response[k, :, :, 0], response[:, 0].T, rtol=1e-10)
    assert pam.get_parameter(COUPLED, "receiver.frequencies_hz[1]") == 41.0
    assert parameter_unit(COUPLED, "receiver.frequencies_hz[1]") == "Hz"
    assert "receiver.damping_ratios[0]" in pam.parameter_names(COUPLED)
    assert "receiver.damping_ratios[0]" not in pam.parameter_names(ACTIVE)


@pytest.mark.parametrize("which", ["receiver", "two bodies"])
def test_extended_form_of_coupled_systems_has_the_same_eigenvalues(which):
    from test_body import TWO
    system = COUPLED if which == "receiver" else TWO
    extended = pam.core.extended_matrices(system)
    assert extended.coordinates[:len(system.coordinate_names)] == system.coordinate_names
    assert match_eigenvalues(extended.eigenvalues(), pam.complex_modes(system).eigenvalues) < 1e-9


def _double_pole_receiver(a, gain):
    """Each of m1's and m2's axes: ``g / (s + a)^2`` (a defective A: one eigenvector a pair)."""
    names = ["m1", "m2"]
    blocks = len(names) * 3
    A = np.zeros((2 * blocks, 2 * blocks))
    B = np.zeros((2 * blocks, blocks))
    C = np.zeros((blocks, 2 * blocks))
    for k in range(blocks):
        A[2 * k:2 * k + 2, 2 * k:2 * k + 2] = [[-a, 1.0], [0.0, -a]]
        B[2 * k + 1, k] = 1.0
        C[k, 2 * k] = gain * (1.0 + 0.3 * k)      # unequal channels: a swap would show
    lti = control.ss(A, B, C, np.zeros((blocks, blocks)),
                     inputs=[f"Fb_{n}_{x}" for n in names for x in "xyz"],
                     outputs=[f"b_{n}_{x}" for n in names for x in "xyz"], name="double")
    return pam.LTIReceiver(lti)


def test_a_receiver_with_repeated_poles_has_its_exact_receptance():
    a = 2 * np.pi * 30.0
    receiver = _double_pole_receiver(a, 1e-7 * a * a)
    f = np.array([0.0, 3.0, 30.0, 90.0])
    s = 2j * np.pi * f
    H = receiver.laplace_receptance(s)
    for k in range(6):
        np.testing.assert_allclose(H[:, k, k], 1e-7 * a * a * (1 + 0.3 * k) / (s + a) ** 2,
                                   rtol=1e-12)
    off = H.copy()
    off[:, range(6), range(6)] = 0.0
    assert np.abs(off).max() == 0.0
    # Method I (receptance) and the state space agree on a system on it
    system = ACTIVE.replace(receiver=receiver)
    f = np.linspace(2.0, 60.0, 30)
    direct = pam.frf(system, f, ["T", "xa_m1"], method="direct").frdata
    state = pam.frf(system, f, ["T", "xa_m1"], method="state-space").frdata
    assert response_difference(system, direct, state) < 1e-9


def test_a_critically_damped_mode_has_its_exact_receptance():
    """One mode at 25 Hz with damping ratio 1 (A has a double eigenvalue, one eigenvector)."""
    w = 2 * np.pi * 25.0
    shape = np.array([1e-2, 2e-2, -3e-2])         # m1's x, y, z
    A = np.array([[0.0, 1.0], [-w * w, -2 * w]])
    lti = pam.LTIReceiver(control.ss(A, np.vstack([np.zeros(3), shape]), np.vstack(
        [shape, np.zeros(3)]).T, np.zeros((3, 3)), inputs=["Fb_m1_x", "Fb_m1_y", "Fb_m1_z"],
        outputs=["b_m1_x", "b_m1_y", "b_m1_z"]))
    s = 2j * np.pi * np.array([0.0, 5.0, 25.0, 80.0])
    expected = np.outer(shape, shape)[None] / (s * s + 2 * w * s + w * w)[:, None, None]
    np.testing.assert_allclose(lti.laplace_receptance(s), expected, rtol=1e-10, atol=0)


def test_every_receiver_says_its_kind():
    """One protocol: the model asks a receiver its kind, never which attributes it has."""
    modal = pam.ModalReceiver([25.0], [0.02], {"m1": [[0.0], [0.0], [0.01]]})
    lti = pam.LTIReceiver(modal.state_space())
    f = np.linspace(1.0, 100.0, 100)
    measured = pam.ReceptanceReceiver(f, np.broadcast_to(np.eye(3) * 1e-7, (100, 3, 3)), ["m1"])
    kinds = [(r.kind, r.in_coordinates) for r in (modal, lti, measured)]
    assert kinds == [("modal", True), ("lti", False), ("receptance", False)]
    system = pam.example("park-singh-active")
    on = {r.kind: system.replace(receiver=r) for r in (modal, lti, measured)}
    assert on["modal"].modal_receiver is modal
    assert on["lti"].modal_receiver is None and on["receptance"].modal_receiver is None
    with pytest.raises(pam.ModelError, match="state_space"):
        pam.complex_modes(on["lti"])


def test_no_receiver_can_be_changed_after_it_is_built():
    """Every kind: setting or deleting any attribute is refused, the arrays it keeps are
    read-only, and the state space an LTIReceiver hands out is a copy."""
    modal = receiver_for(ACTIVE, seed=8)
    lti = pam.LTIReceiver(modal.state_space())
    measured = pam.ReceptanceReceiver.from_receiver(modal, F_HZ)
    system = ACTIVE.replace(receiver=lti)
    before = pam.frf(system, F_HZ[:20], method="state-space").frdata.copy()
    for receiver in (modal, lti, measured):
        for name in set(vars(receiver)) | {"name", "kind"}:
            with pytest.raises((AttributeError, TypeError)):
                setattr(receiver, name, None)
            with pytest.raises((AttributeError, TypeError)):
                delattr(receiver, name)
    assert not measured.f_hz.flags.writeable and not measured.matrix.flags.writeable
    handed = lti.system
    handed.dt = 1e-3
    handed.input_labels = [f"u{k}" for k in range(handed.ninputs)]
    assert lti.system.dt == 0 and lti.system.input_labels[0].startswith("Fb_")
    kept = lti.system.A[0, 0]
    handed.A[0, 0] = kept + 1.0                       # a copy's own array
    assert lti.system.A[0, 0] == kept
    np.testing.assert_array_equal(pam.frf(system, F_HZ[:20], method="state-space").frdata,
                                  before)
