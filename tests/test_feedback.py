"""Closed loops by signal name (pt_active_mount.analyses.feedback) and the secondary path
(analyses.secondary): hand-assembled loops, python-control's own interconnect, FRF identities."""

import re

import control
import numpy as np
import pytest

import pt_active_mount as pam

SYSTEM = pam.example("park-singh-active")
PLANT = pam.state_space(SYSTEM)
LOWPASS = control.tf([-2e-7], [1 / 300.0, 1.0])  # a force-feedback controller, strictly proper
DT = 2e-4
DISCRETE = control.c2d(PLANT, DT)
DLOWPASS = control.c2d(LOWPASS, DT)


def _sub(M, rows, cols):
    return np.asarray(M)[np.ix_(rows, cols)]


@pytest.mark.parametrize("measure", ["F_m1_z", "rx", "F_m3_z"])
def test_closed_loop_poles_equal_the_hand_assembled_loop(measure):
    loop = pam.close_loop(PLANT, LOWPASS, measure, "xa_m1")
    C = control.ss(LOWPASS)
    r, c = PLANT.output_labels.index(measure), PLANT.input_labels.index("xa_m1")
    A, B, Cp, D = PLANT.A, PLANT.B, PLANT.C, PLANT.D
    Bd, Cm, Dmd = B[:, [c]], Cp[[r]], D[r, c]
    hand = np.block([[A, Bd @ C.C], [C.B @ Cm, C.A + C.B * Dmd @ C.C]])
    np.testing.assert_allclose(np.sort_complex(loop.poles()),
                               np.sort_complex(np.linalg.eigvals(hand)), rtol=1e-9, atol=1e-9)
    # python-control's own interconnect of the same loop (possible: no algebraic loop)
    plant = control.ss(A, B, Cp, D, inputs=[n if n != "xa_m1" else "xa_plant"
                                            for n in PLANT.input_labels],
                       outputs=PLANT.output_labels, name="plant")
    ctrl = control.ss(C.A, C.B, C.C, C.D, inputs=[measure], outputs=["cmd"], name="ctrl")
    junction = control.summing_junction(inputs=["xa_m1", "cmd"], output="xa_plant")
    reference = control.interconnect([plant, ctrl, junction], inplist=PLANT.input_labels,
                                     outlist=PLANT.output_labels, inputs=PLANT.input_labels,
                                     outputs=PLANT.output_labels)
    np.testing.assert_allclose(np.sort_complex(loop.poles()),
                               np.sort_complex(reference.poles()), rtol=1e-9, atol=1e-9)
    f = 2j * np.pi * np.array([3.0, 17.0, 41.0])
    ours = np.asarray(loop(f))[:len(PLANT.output_labels)]
    np.testing.assert_allclose(ours, np.asarray(reference(f)), rtol=1e-9, atol=1e-12)


def test_names_survive_and_commands_are_outputs():
    loop = pam.close_loop(PLANT, LOWPASS, ["F_m1_z"], ["xa_m1"], name="force-feedback")
    assert loop.input_labels == PLANT.input_labels and loop.name == "force-feedback"
    assert loop.output_labels == PLANT.output_labels + ["cmd_xa_m1"]
    assert loop.state_labels[:PLANT.nstates] == PLANT.state_labels


def test_a_static_gain_closes_the_algebraic_loop_exactly():
    """F_m1_z feeds through from xa_m1: interconnect refuses; the loop is solved."""
    g = -1e-8
    loop = pam.close_loop(PLANT, g, "F_m1_z", "xa_m1")
    r, c = PLANT.output_labels.index("F_m1_z"), PLANT.input_labels.index("xa_m1")
    d = PLANT.D[r, c]
    hand = PLANT.A + PLANT.B[:, [c]] * (g / (1 - g * d)) @ PLANT.C[[r]]
    np.testing.assert_allclose(np.sort_complex(loop.poles()),
                               np.sort_complex(np.linalg.eigvals(hand)), rtol=1e-9, atol=1e-9)
    # the frequency-domain identity y = P_rT T + P_rx (1 - g P_Fx)^-1 g P_FT T at every w
    s = 2j * np.pi * np.array([5.0, 28.8, 44.0])
    H = np.asarray(PLANT(s))
    t, rx = PLANT.input_labels.index("T"), PLANT.output_labels.index("rx")
    closed = H[rx, t] + H[rx, c] * g * H[r, t] / (1 - g * H[r, c])
    np.testing.assert_allclose(np.asarray(loop(s))[rx, t], closed, rtol=1e-9)
    command = np.asarray(loop(s))[loop.output_labels.index("cmd_xa_m1"), t]
    np.testing.assert_allclose(command, g * H[r, t] / (1 - g * H[r, c]), rtol=1e-9)


def test_sensitivity_and_complementary_sensitivity():
    f = np.array([2.0, 10.0, 28.8, 45.0])
    S, T = pam.sensitivity(PLANT, LOWPASS, "F_m1_z", "xa_m1", f)
    L = np.asarray(pam.loop_transfer(PLANT, LOWPASS, "F_m1_z", "xa_m1")(2j * np.pi * f)).ravel()
    np.testing.assert_allclose(S.frdata.ravel(), 1 / (1 + L), rtol=1e-12)
    np.testing.assert_allclose(S.frdata.ravel() + T.frdata.ravel(), 1.0, rtol=1e-12)
    H = np.asarray(PLANT(2j * np.pi * f))
    r, c = PLANT.output_labels.index("F_m1_z"), PLANT.input_labels.index("xa_m1")
    C = np.asarray(LOWPASS(2j * np.pi * f)).ravel()
    np.testing.assert_allclose(L, -C * H[r, c], rtol=1e-9)


def test_port_margins_agree_with_the_loop_at_its_crossovers():
    controller = control.tf([-2e-6], [1 / 300.0, 1.0])
    margins = pam.port_margins(PLANT, controller, "F_m1_z", "xa_m1")
    L = pam.loop_transfer(PLANT, controller, "F_m1_z", "xa_m1")
    if np.isfinite(margins["gain_margin"]):
        w = 2j * np.pi * margins["phase_crossover_hz"]
        np.testing.assert_allclose(abs(complex(L(w))) * margins["gain_margin"], 1.0, rtol=1e-4)
    if np.isfinite(margins["phase_margin_deg"]):
        w = 2j * np.pi * margins["gain_crossover_hz"]
        np.testing.assert_allclose(abs(complex(L(w))), 1.0, rtol=1e-4)


@pytest.mark.parametrize("call, message", [
    (lambda: pam.close_loop("plant", LOWPASS, "F_m1_z", "xa_m1"), "must be a named"),
    (lambda: pam.close_loop(PLANT, LOWPASS, "F_m9_z", "xa_m1"), "measure = ['F_m9_z']"),
    (lambda: pam.close_loop(PLANT, LOWPASS, "F_m1_z", "xa_m2"), "drive = ['xa_m2']"),
    (lambda: pam.close_loop(PLANT, LOWPASS, ["F_m1_z", "rx"], "xa_m1"), "has 1 inputs"),
    (lambda: pam.close_loop(PLANT, "gain", "F_m1_z", "xa_m1"), "must be a control.StateSpace"),
    (lambda: pam.close_loop(PLANT, control.c2d(LOWPASS, 1e-3), "F_m1_z", "xa_m1"),
     "continuous-time"),
    (lambda: pam.close_loop(PLANT, 1 / PLANT.D[PLANT.output_labels.index("F_m1_z"),
                                               PLANT.input_labels.index("xa_m1")],
                            "F_m1_z", "xa_m1"), "ill-posed"),
    # a near-cancellation is judged relative to the loop, whatever the size of D
    (lambda: pam.close_loop(PLANT, (1 - 1e-14) / PLANT.D[PLANT.output_labels.index("F_m1_z"),
                                                         PLANT.input_labels.index("xa_m1")],
                            "F_m1_z", "xa_m1"), "ill-posed"),
    (lambda: pam.close_loop(PLANT, control.tf([np.nan], [1.0, 1.0]), "F_m1_z", "xa_m1"),
     "coefficients hold NaN or inf"),
    (lambda: pam.close_loop(PLANT, control.ss([[-1.0]], [[np.inf]], [[1.0]], [[0.0]]),
                            "F_m1_z", "xa_m1"), "matrices hold NaN or inf"),
    (lambda: pam.close_loop(DISCRETE, LOWPASS, "F_m1_z", "xa_m1"),
     "but the plant is discrete-time with dt = 0.0002 s"),
    (lambda: pam.close_loop(DISCRETE, control.c2d(LOWPASS, 1e-3), "F_m1_z", "xa_m1"),
     "dt = 0.001, but the plant is discrete-time with dt = 0.0002 s"),
    (lambda: pam.sensitivity(DISCRETE, DLOWPASS, "F_m1_z", "xa_m1", [10.0, 3000.0]),
     "3000 Hz is above the Nyquist frequency 2500 Hz"),
])
def test_bad_loops(call, message):
    with pytest.raises((pam.ModelError, pam.ModelTypeError), match=re.escape(message)):
        call()


def test_a_discrete_plant_keeps_its_sample_time_through_the_loop():
    """close_loop, loop_transfer, sensitivity and port_margins on a c2d plant: z-domain."""
    loop = pam.close_loop(DISCRETE, DLOWPASS, "F_m1_z", "xa_m1")
    assert loop.dt == DT and pam.loop_transfer(DISCRETE, DLOWPASS, "F_m1_z", "xa_m1").dt == DT
    # the poles are python-control's own discrete feedback (positive: u = r + C y)
    reference = control.feedback(DISCRETE[["F_m1_z"], ["xa_m1"]], DLOWPASS, sign=1)
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(loop.A))[-6:],
                               np.sort_complex(reference.poles())[-6:], rtol=1e-9)
    assert np.abs(np.linalg.eigvals(loop.A)).max() < 1.0
    # S from python-control's evaluation of plant and controller on the unit circle
    f = np.array([5.0, 40.0, 400.0])
    S, T = pam.sensitivity(DISCRETE, DLOWPASS, "F_m1_z", "xa_m1", f)
    # (each factor on its own: python-control's product TF * SS loses digits near z = 1)
    z = np.exp(2j * np.pi * f * DT)
    Lf = -np.asarray(DLOWPASS(z)).reshape(-1) * np.asarray(
        DISCRETE[["F_m1_z"], ["xa_m1"]](z)).reshape(-1)
    np.testing.assert_allclose(S.frdata.reshape(-1), 1 / (1 + Lf), rtol=1e-8)
    # at 5 kHz the discrete margins are the continuous ones but for the hold's delay
    discrete = pam.port_margins(DISCRETE, DLOWPASS, "F_m1_z", "xa_m1")
    continuous = pam.port_margins(PLANT, LOWPASS, "F_m1_z", "xa_m1")
    np.testing.assert_allclose(discrete["gain_margin"], continuous["gain_margin"], rtol=0.08)
    np.testing.assert_allclose(discrete["phase_crossover_hz"], continuous["phase_crossover_hz"],
                               rtol=0.01)


def test_the_secondary_path_is_the_plant_channel():
    f = np.array([3.0, 12.0, 30.0])
    path = pam.secondary_path(SYSTEM, sensors=["rx", "F_m1_z"])
    frd = pam.frf(SYSTEM, f, inputs=["xa_m1"], outputs=["rx", "F_m1_z"],
                  method="direct")
    np.testing.assert_allclose(np.asarray(path(2j * np.pi * f)).reshape(2, 1, 3), frd.frdata,
                               rtol=1e-9)
    assert path.input_labels == ["xa_m1"] and path.output_labels == ["rx", "F_m1_z"]


def test_the_fir_is_the_impulse_response_of_the_discrete_path():
    dt, taps = 1e-3, 60_000  # 60 s: the lightest mode (0.4 % at 10 Hz) has decayed by e^-15
    h = pam.secondary_path_fir(SYSTEM, dt, taps)
    discrete = pam.secondary_path(SYSTEM, dt=dt)
    w = 2 * np.pi * np.array([5.0, 20.0, 60.0])
    z = np.exp(1j * w * dt)
    dtft = (h[0, 0][None, :] * z[:, None] ** -np.arange(taps)).sum(axis=1)
    np.testing.assert_allclose(dtft, np.asarray(discrete(z)).ravel(), rtol=1e-6, atol=1e-9)
    # and the discrete path matches the continuous one well below the Nyquist frequency
    continuous = np.asarray(pam.secondary_path(SYSTEM)(1j * w[:1])).ravel()
    np.testing.assert_allclose(np.asarray(discrete(z[:1])).ravel(), continuous, rtol=0.05)


def test_model_errors():
    f = [8.0, 25.0]
    exact = pam.secondary_path_table(SYSTEM, f).frdata
    shifted = pam.secondary_path_table(SYSTEM, f, gain=0.8, phase_deg=-20.0).frdata
    np.testing.assert_allclose(shifted, exact * 0.8 * np.exp(-1j * np.radians(20.0)), rtol=1e-14)
    stiffer = pam.with_parameters(SYSTEM, {"m2_z.scale": 1.3})
    model = pam.secondary_path_table(SYSTEM, f, model=stiffer).frdata
    np.testing.assert_allclose(model, pam.secondary_path_table(stiffer, f).frdata, rtol=1e-14)
    assert not np.allclose(model, exact)
    with pytest.raises(pam.ModelError, match="has no active mount"):
        pam.secondary_path(pam.example("park-singh-passive"))


@pytest.mark.parametrize("drive", ["current", "voltage"])
def test_the_voice_coil_stroke_is_its_closed_form(drive):
    coil = pam.VoiceCoilActuator(0.2, 2e5, 20.0, 50.0, resistance=4.0, inductance=1e-3,
                                 drive=drive)
    s = 2j * np.pi * np.array([0.5, 10.0, 50.0, 400.0])
    m, c, k, bl, R, L = 0.2, 20.0, 2e5, 50.0, 4.0, 1e-3
    mechanics = m * s ** 2 + c * s + k
    closed = bl / mechanics if drive == "current" else bl / (mechanics * (L * s + R) + bl ** 2 * s)
    H = np.asarray(coil.system("m1")(s))
    np.testing.assert_allclose(H[0, 0], closed, rtol=1e-12)
    current = np.ones_like(s) if drive == "current" else mechanics / (mechanics * (L * s + R)
                                                                       + bl ** 2 * s)
    np.testing.assert_allclose(H[1, 0], current, rtol=1e-12)
    np.testing.assert_allclose(H[2, 0], bl * current, rtol=1e-12)


def test_a_stiff_massless_actuator_is_the_ideal_displacement_input():
    ideal = pam.VoiceCoilActuator(0.0, 50.0, 0.0, 50.0)  # x = Bl / k i = i
    driven = pam.with_actuators(PLANT, {"m1": ideal})
    s = 2j * np.pi * np.array([3.0, 28.8, 45.0])
    np.testing.assert_allclose(np.asarray(driven(s))[:PLANT.noutputs], np.asarray(PLANT(s)),
                               rtol=1e-12, atol=1e-15)
    assert driven.input_labels == [n if n != "xa_m1" else "u_m1" for n in PLANT.input_labels]


def test_a_dynamic_actuator_is_in_series_with_the_plant():
    coil = pam.VoiceCoilActuator(0.2, 2e5, 20.0, 50.0)
    driven = pam.with_actuators(PLANT, {"m1": coil})
    s = 2j * np.pi * np.array([5.0, 28.8, 80.0])
    c = PLANT.input_labels.index("xa_m1")
    expected = np.asarray(PLANT(s))[:, c] * coil.laplace_stroke_per_input(s)
    np.testing.assert_allclose(np.asarray(driven(s))[:PLANT.noutputs, c], expected, rtol=1e-9)
    assert driven.nstates == PLANT.nstates + 2


@pytest.mark.parametrize("call, message", [
    (lambda: pam.VoiceCoilActuator(0.2, 0.0, 20.0, 50.0), "stiffness = 0.0: must be > 0"),
    (lambda: pam.VoiceCoilActuator(0.2, 2e5, 20.0, 50.0, drive="pwm"), "drive = 'pwm'"),
    (lambda: pam.with_actuators(PLANT, {"m2": pam.VoiceCoilActuator(0.2, 2e5, 20.0, 50.0)}),
     "the plant has no input xa_m2"),
    (lambda: pam.with_actuators(PLANT, {"m1": 3.0}), "must be an actuator model"),
])
def test_bad_actuators(call, message):
    with pytest.raises((pam.ModelError, pam.ModelTypeError), match=re.escape(message)):
        call()


LOADS = ["Fx", "Fy", "Fz", "Mx", "My", "Mz"]


@pytest.mark.parametrize("stiffness, damping", [(0.0, 0.0), (4e3, 10.0), (6e4, 40.0)])
def test_an_inertial_actuator_couples_with_the_body_as_the_hand_solution(stiffness, damping):
    """F = -m s^2 Bl I / (M + m s^2 Z h), Z = k + c s, M = m s^2 + Z, h = g^T H g."""
    m, bl = 1.2, 20.0
    shaker = pam.InertialActuator((0.3, -0.1, 0.1), (0.0, 0.3, 1.0), m, stiffness, damping, bl)
    driven = pam.with_actuators(PLANT, {"front": shaker})
    s = 2j * np.pi * np.array([4.0, 10.2, 28.8, 60.0])
    H = np.asarray(PLANT(s))
    H_qF = H[:6][:, [PLANT.input_labels.index(n) for n in LOADS]]     # (6, 6, f)
    g = shaker.kinematics
    h = np.einsum("i,ijf,j->f", g, H_qF, g)
    Z, M = stiffness + damping * s, m * s ** 2 + stiffness + damping * s
    F = -m * s ** 2 * bl / (M + m * s ** 2 * Z * h)
    q = np.einsum("ijf,j,f->if", H_qF, g, F)
    ours = np.asarray(driven(s))[:6, driven.input_labels.index("u_front")]
    np.testing.assert_allclose(ours, q, rtol=1e-9, atol=1e-12 * np.abs(q).max())
    force = np.asarray(driven(s))[driven.output_labels.index("Fa_front"),
                                  driven.input_labels.index("u_front")]
    np.testing.assert_allclose(force, bl)
    assert driven.input_labels == PLANT.input_labels + ["u_front"]


def test_the_feedback_design_examples_are_stable_and_lower_the_roll_peak():
    import importlib.util
    import pathlib
    path = pathlib.Path(__file__).parent.parent / "examples" / "feedback_designs.py"
    spec = importlib.util.spec_from_file_location("feedback_designs", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    results = module.designs()
    passive = module.under_torque(results.pop("passive (actuator off)"), "rx").max()
    assert set(results) == {"skyhook, 400 N s/m", "LQR on xa_m1", "H2 from the roll"}
    for closed in results.values():
        assert np.all(closed.poles().real < 0)
        assert module.under_torque(closed, "rx").max() < 0.8 * passive


def test_velocity_and_accelerometer_outputs_are_the_derivatives():
    sensed = pam.with_sensors(PLANT, velocities=["z", "F_m1_z"][:1], accelerations=["rx", "z"])
    s = 2j * np.pi * np.array([3.0, 17.0, 44.0])
    H = np.asarray(sensed(s))
    for kind, order in (("v", 1), ("a", 2)):
        for name in {"v": ["z"], "a": ["rx", "z"]}[kind]:
            base = H[sensed.output_labels.index(name)]
            np.testing.assert_allclose(H[sensed.output_labels.index(f"{kind}_{name}")],
                                       s ** order * base, rtol=1e-9,
                                       atol=1e-12 * np.abs(s ** order * base).max())
    with pytest.raises(pam.ModelError, match="feeds through from an input"):
        pam.with_sensors(PLANT, velocities=["F_m1_z"])  # the force feeds through from xa_m1
