"""Time domain: steady state equals the frequency response, energy decays, errors."""


import numpy as np
import pytest
from conftest import expect_error, random_system

import pt_active_mount as pam
from pt_active_mount.analyses.methods import _GROUND_INPUTS


def steady_state_initial_state(system, f_hz, torque, commands):
    """The state at t = 0 of the steady harmonic response (so no transient is excited)."""
    ss = pam.state_space(system)
    u = np.zeros(ss.ninputs, dtype=complex)
    u[0] = torque
    for mount, (amplitude, phase) in commands.items():
        u[ss.input_labels.index(f"xa_{mount}")] = amplitude * np.exp(1j * np.radians(phase))
    X = np.linalg.solve(2j * np.pi * f_hz * np.eye(ss.nstates) - ss.A, ss.B @ u)
    return X.real


@pytest.mark.parametrize("name, rpm, commands", [
    ("park-singh-active", 1200.0, {"m1": (1.0e-3, 90.0)}),   # order 2 at 40 Hz
    ("park-singh-coupled", 555.0, {"m1": (0.5e-3, 200.0)}),  # 18.5 Hz
])
def test_harmonic_steady_state_matches_the_frequency_response(name, rpm, commands):
    system = pam.example(name)
    f = 2.0 * rpm / 60.0
    t = np.linspace(0.0, 10.0 / f, 20001)  # ten whole periods
    torque = pam.engine_torque(t, rpm, {2.0: (100.0, 0.0)})
    actuators = {m: pam.harmonic_command(t, rpm, 2.0, a, p) for m, (a, p) in commands.items()}
    x0 = steady_state_initial_state(system, f, 100.0, commands)
    response = pam.simulate(system, t, torque=torque, commands=actuators, x0=x0)
    expected = pam.harmonic_response(system, [f], 100.0, commands, method="direct")
    for output in ("x", "z", "rx", "ry", "F_m1_z", "F_m3_y"):
        y = response.outputs[response.output_labels.index(output)]
        reference = np.real(expected[output][0] * np.exp(2j * np.pi * f * t))
        scale = np.abs(expected[output][0])
        assert np.max(np.abs(y - reference)) <= 1e-5 * scale, output
        # amplitude and phase by projection on the harmonic
        fitted = 2 * np.mean(y[:-1] * np.exp(-2j * np.pi * f * t[:-1]))
        np.testing.assert_allclose(abs(fitted), scale, rtol=1e-4)
        np.testing.assert_allclose(np.angle(fitted / expected[output][0]), 0.0, atol=1e-4)


def test_free_response_energy_of_a_passive_system_decays():
    system = pam.example("park-singh-passive")
    ss = pam.state_space(system)
    x0 = np.zeros(ss.nstates)
    x0[:6] = [1e-3, -5e-4, 2e-3, 0.01, -0.005, 0.004]  # displaced, at rest
    t = np.linspace(0.0, 5.0, 10001)
    response = pam.simulate(system, t, x0=x0)
    q, v = response.states[:6], response.states[6:12]
    energy = 0.5 * np.einsum("it,ij,jt->t", v, system.mass_matrix(), v) + \
        0.5 * np.einsum("it,ij,jt->t", q, system.static_stiffness(), q)
    assert np.all(np.diff(energy) <= 1e-9 * energy[0])
    assert energy[-1] < 0.5 * energy[0]


def test_zero_input_gives_zero_response():
    response = pam.simulate(pam.example("park-singh-active"), np.linspace(0.0, 1.0, 101))
    assert not np.any(response.outputs) and not np.any(response.states)


def test_run_up_torque_crank_angle_and_order_map():
    t = np.linspace(0.0, 4.0, 16001)
    rpm = pam.rpm_ramp(t, 900.0, 2700.0)
    theta = pam.crank_angle(t, rpm)
    np.testing.assert_allclose(theta, 2 * np.pi / 60 * (900.0 * t + 0.5 * 450.0 * t**2),
                               rtol=1e-12, atol=1e-9)  # trapezoids are exact for a ramp
    orders = pam.firing_orders(4, amplitudes=(100.0, 20.0))
    torque = pam.engine_torque(t, rpm, orders, mean=50.0)
    np.testing.assert_allclose(torque, 50 + 100 * np.cos(2 * theta) + 20 * np.cos(4 * theta))
    response = pam.simulate(pam.example("park-singh-active"), t, torque=torque - 50.0)
    rpm_axis, order_axis, magnitude = pam.rpm_order_map(response, rpm, "rx", window=0.5)
    assert rpm_axis.min() > 900 and rpm_axis.max() < 2700
    # early on, the lightly damped roll mode (28.8 Hz, excited as order 2 sweeps through it
    # at 864 rpm) rings at a falling order; later the second order dominates, at the
    # quasi-steady amplitude of the frequency response
    late = rpm_axis > 2100
    dominant = order_axis[np.argmax(magnitude, axis=1)]
    assert np.all(np.abs(dominant[late] - 2.0) < 0.06)
    expected = pam.harmonic_response(pam.example("park-singh-active"), 2 * rpm_axis[late] / 60,
                                     100.0).magnitude("rx")
    at_order_2 = magnitude[late][:, np.argmin(np.abs(order_axis - 2.0))]
    np.testing.assert_allclose(at_order_2, expected, rtol=0.05)


def test_start_stop_profile_and_loads():
    t = np.linspace(0.0, 3.0, 301)
    rpm = pam.start_stop(t, 800.0, 0.5, stop_time=2.0)
    assert rpm[0] == 0.0 and rpm[100] == pytest.approx(800.0) and rpm[-1] == pytest.approx(0.0)
    response = pam.simulate(pam.example("park-singh-passive"), t, loads={"Fz": np.full(301, -10.0)})
    assert response.outputs[2, -1] < 0.0


@pytest.mark.parametrize("call, message", [
    (lambda s: pam.simulate(s, [0.0]), "at least 2 times"),
    (lambda s: pam.simulate(s, [0.0, 0.1, 0.15]), "must be equally spaced"),
    (lambda s: pam.simulate(s, [0.0, 0.1, 0.1]), "strictly increasing"),
    (lambda s: pam.simulate(s, [0.0, np.nan]), "times must be finite"),
    (lambda s: pam.simulate(s, "0 to 1 s"), "must be a 1-D array of times"),
    (lambda s: pam.simulate(s, [0.0, 0.1], torque=[1.0, 2.0, 3.0]), "one value per time point"),
    (lambda s: pam.simulate(s, [0.0, 0.1], commands={"m2": [0.0, 0.0]}), "not an active mount"),
    (lambda s: pam.simulate(s, [0.0, 0.1], loads={"Fw": [0.0, 0.0]}), "loads['Fw']: unknown"),
    (lambda s: pam.simulate(s, [0.0, 0.1], x0=[0.0]), "x0: must be 14 finite numbers"),
    (lambda s: pam.engine_torque([0.0, 0.1], 1000.0, {}), "must be a dict order"),
    (lambda s: pam.engine_torque([0.0, 0.1], -5.0, {2.0: (1.0, 0.0)}), "must be >= 0"),
    (lambda s: pam.engine_torque([0.0, 0.1], 800.0, {2.0: 5.0}), "(amplitude_Nm, phase_deg)"),
    (lambda s: pam.rpm_ramp([0.0, 1.0], 800, 900, t_start=1.0, t_end=0.5), "must be after"),
    (lambda s: pam.firing_orders(4, amplitudes=(1.0,), phases_deg=(0.0, 1.0)), "2 phases for 1"),
])
def test_bad_time_domain_input(call, message):
    with expect_error(message):
        call(pam.example("park-singh-active"))


@pytest.mark.parametrize("cylinders, strokes, order", [
    (1, 4, 0.5), (2, 4, 1.0), (3, 4, 1.5), (4, 4, 2.0), (5, 4, 2.5), (6, 4, 3.0), (8, 4, 4.0),
    (12, 4, 6.0), (1, 2, 1.0), (3, 2, 3.0), (4, 2, 4.0)])
def test_engine_orders_of_evenly_firing_engines(cylinders, strokes, order):
    """A four-stroke fires every other turn per cylinder, a two-stroke every turn."""
    assert pam.engine_order(cylinders, strokes) == order
    assert pam.firing_orders(cylinders, strokes, amplitudes=(100.0, 20.0)) == \
        {order: (100.0, 0.0), 2 * order: (20.0, 0.0)}


@pytest.mark.parametrize("dt, rpm, order, ok", [
    (2.5e-4, 6000.0, 2.0, True),      # 200 Hz, Nyquist 2 kHz
    (5e-3, 6000.0, 2.0, False),       # 200 Hz, Nyquist 100 Hz: would alias to 0 Hz
    (5e-3, 2999.0, 2.0, True),        # just below
    (5e-3, 3000.0, 2.0, False),       # exactly at the Nyquist frequency
])
def test_an_order_above_the_nyquist_frequency_is_refused(dt, rpm, order, ok):
    t = np.arange(0.0, 0.5 + dt / 2, dt)
    calls = [lambda: pam.engine_torque(t, rpm, {order: (100.0, 0.0)}),
             lambda: pam.harmonic_command(t, rpm, order, 1e-3, 0.0)]
    for call in calls:
        if ok:
            call()
        else:
            with pytest.raises(pam.ModelError, match=r"at or above the Nyquist frequency .* it "
                                                     r"would alias; use dt <"):
                call()


def test_a_run_up_is_checked_at_its_top_speed():
    t = np.linspace(0.0, 1.0, 501)  # Nyquist 250 Hz
    pam.engine_torque(t, pam.rpm_ramp(t, 1000.0, 7000.0), {2.0: (100.0, 0.0)})  # 233 Hz
    with pytest.raises(pam.ModelError, match="torque order 2 at 8000 rpm is 266.667 Hz"):
        pam.engine_torque(t, pam.rpm_ramp(t, 1000.0, 8000.0), {2.0: (100.0, 0.0)})


@pytest.mark.parametrize("rpm", [1200.0, "ramp"])
def test_order_tracking_recovers_a_synthetic_multi_order_signal(rpm):
    t = np.linspace(0.0, 4.0, 80001)
    speed = pam.rpm_ramp(t, 900.0, 2700.0) if rpm == "ramp" else np.full_like(t, rpm)
    theta = pam.crank_angle(t, speed)
    truth = {1.0: (0.3, -40.0), 2.0: (2.0, 30.0), 4.0: (0.7, 170.0), 6.0: (0.1, 0.0)}
    y = sum(a * np.cos(k * theta + np.radians(p)) for k, (a, p) in truth.items())
    track = pam.track_orders(t, y, speed, list(truth), revolutions=8.0)
    for Y, (a, p) in zip(track.phasors, truth.values()):
        tolerance = 1e-3 if rpm != "ramp" else 2e-3
        np.testing.assert_allclose(np.abs(Y), a, rtol=tolerance)
        np.testing.assert_allclose(np.angle(Y * np.exp(-1j * np.radians(p))), 0.0,
                                   atol=tolerance)


def test_order_tracking_at_constant_speed_matches_the_frf():
    system = pam.example("park-singh-active")
    t = np.linspace(0.0, 30.0, 120001)
    torque = pam.engine_torque(t, 1500.0, {2.0: (100.0, 0.0)})
    response = pam.simulate(system, t, torque=torque)
    rx = response.outputs[list(response.output_labels).index("rx")]
    track = pam.track_orders(t, rx, 1500.0, [2.0], name="rx", unit="rad")
    late = track.t > 25.0  # the light modes' start-up transient has died out
    expected = pam.harmonic_response(system, [50.0], torque=100.0)["rx"][0]
    np.testing.assert_allclose(track.phasors[0, late], expected, rtol=2e-3)
    assert "order 2" in track.table()


def test_bad_order_tracking():
    t = np.linspace(0.0, 0.1, 1001)
    with pytest.raises(pam.ModelError, match="covers only"):
        pam.track_orders(t, np.zeros_like(t), 600.0, [2.0])
    with pytest.raises(pam.ModelError, match="it would alias"):
        pam.track_orders(t, np.zeros_like(t), 60000.0, [20.0])


@pytest.mark.parametrize("system", [pam.example("park-singh-active"), random_system(0)],
                         ids=["park-singh-active", "seed0-with-ab-ports"])
def test_harmonic_base_motion_in_steady_state_equals_the_frequency_domain(system):
    """Started on the steady state, the simulation stays on harmonic_response(base=...)."""
    f, t = 9.0, np.arange(0.0, 0.5, 1.0 / 20000.0)
    motion = {"xb_z": (1e-3, 17.0), f"xb_{system.mounts[1].name}_x": (4e-4, -80.0)}
    expected = pam.harmonic_response(system, [f], torque=0.0, base=motion, method="direct")
    ss = pam.state_space(system, base_motion=True)
    u = np.zeros(ss.ninputs, dtype=complex)
    s = 2j * np.pi * f
    for name, (amplitude, phase) in motion.items():
        moved = [b for b in system.base_input_names if b.endswith(name[2:])] \
            if name in _GROUND_INPUTS else [name]
        for power, port in enumerate(pam.core.base_ports(system)):
            for b in moved:
                u[ss.input_labels.index(b.replace("xb_", f"{port}_", 1))] += \
                    amplitude * np.exp(1j * np.radians(phase)) * s**power
    x0 = np.real(np.linalg.solve(s * np.eye(ss.nstates) - ss.A, ss.B @ u))
    signals = {name: a * np.cos(2 * np.pi * f * t + np.radians(p)) for name, (a, p) in motion.items()}
    run = pam.simulate(system, t, base=signals, x0=x0)
    for output in ("z", "rx", f"F_{system.element_slots()[2].label}", "x"):
        y = run.outputs[run.output_labels.index(output)]
        steady = np.real(expected[output][0] * np.exp(2j * np.pi * f * t))
        # linear interpolation of the inputs and finite-difference rates: ~1e-6 at 2200 steps/period
        assert np.max(np.abs(y - steady)) < 5e-5 * np.max(np.abs(steady)), output


def test_bad_base_signals_are_refused():
    system, t = pam.example("park-singh-active"), np.linspace(0.0, 0.1, 101)
    with expect_error("base['xb_m7_z']: unknown base input"):
        pam.simulate(system, t, base={"xb_m7_z": np.zeros(101)})
    with expect_error("base = 3: must be a dict input"):
        pam.simulate(system, t, base=3)


@pytest.mark.parametrize("t", [np.linspace(0.0, 2100.0, 4_200_001), 1e6 + np.arange(2000) * 1e-3,
                               np.linspace(-5e3, 5e3, 100_001)],
                         ids=["2100 s", "from 1e6 s", "about 0"])
def test_long_and_late_uniform_grids_are_uniform(t):
    np.testing.assert_array_equal(pam.time_grid(t), t)


def test_a_grid_off_by_more_than_rounding_is_refused():
    t = np.linspace(0.0, 10.0, 10_001)
    t[5000] += 1e-9
    with pytest.raises(pam.ModelError, match="times must be equally spaced"):
        pam.time_grid(t)
