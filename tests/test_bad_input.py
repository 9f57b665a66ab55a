"""Bad input, everywhere: one clear error of our own type (or exit status 2), nothing changed.

Every case asserts the exception type exactly (a subclass of ValueError or
TypeError that we raise: `ModelError`, `ModelTypeError`, `SystemFileError`,
`OutputError`), a one-line message naming what is wrong, and, for files and
the command line, that no file that existed before changed (and none was
left half-written).
"""

import hashlib
import io
import math
import subprocess
import sys

import control
import numpy as np
import pytest
from conftest import scaled_examples
from hypothesis import given, settings
from hypothesis import strategies as st

import pt_active_mount as pam
from pt_active_mount.validation import MAX_FREQUENCIES, MAX_TIME_STEPS
from pt_active_mount.io.nastran import _parse_bulk_data
from pt_active_mount.presentation.cli import main

SYSTEM = pam.example("park-singh-active")
PASSIVE = pam.example("park-singh-passive")
M1 = SYSTEM.mounts[0]
PLANT = pam.state_space(SYSTEM)
ON_SHELL = SYSTEM.replace(receiver=pam.ModalReceiver([30.0], [0.02],
                                                     {"m1": [[0.0], [0.0], [1e-2]]}))
F = np.linspace(1.0, 50.0, 5)
T = np.linspace(0.0, 0.2, 801)

ME, MT, SF, OE = pam.ModelError, pam.ModelTypeError, pam.SystemFileError, pam.OutputError

# (call, exception type, a piece of the message)
API = [
    # elements
    (lambda: pam.Rubber(-1.0, 0.0), ME, "k = -1.0: must be >= 0"),
    (lambda: pam.Rubber(1e5, -30.0), ME, "c = -30.0: must be >= 0"),
    (lambda: pam.Rubber(0.0, 0.0), ME, "k = 0 and c = 0"),
    (lambda: pam.Rubber(math.nan, 1.0), ME, "k = nan: must be finite"),
    (lambda: pam.Rubber(math.inf, 1.0), ME, "k = inf: must be finite"),
    (lambda: pam.Rubber("stiff"), ME, "k = 'stiff': must be a number followed by a unit of "
                                      "N/m, e.g. '2.5 N/m'"),
    (lambda: pam.Rubber(True), MT, "must be a real number, not bool"),
    (lambda: pam.Rubber(None), MT, "must be a real number, not NoneType"),
    (lambda: pam.Rubber(1j), MT, "must be a real number, not complex"),
    (lambda: pam.Rational([1.0, 2.0], [1.0, -3.0]), ME, "the denominator must be stable"),
    (lambda: pam.Rational([0.0, 1.0], [1.0]), ME, "the leading coefficient is 0"),
    (lambda: pam.Rational([0.0], [1.0]), ME, "must not be the zero polynomial"),
    (lambda: pam.Rational([1.0, 0, 0, 0, 1.0], [1.0]), ME, "at most 2 more powers of s"),
    (lambda: pam.Rational([1.0, 1.0], [1.0, 1.0]), ME, "share the root"),
    (lambda: pam.Rational([-1e5], [1.0]), ME, "static stiffness K(0) = -100000 N/m must be >= 0"),
    (lambda: pam.Rational([-1.0, 0.0, 1e5], [1.0]), ME, "the mass-like s^2 term -1 kg"),
    (lambda: pam.Rational("1, 2", [1.0]), MT, "must be a sequence of numbers"),
    (lambda: pam.Rational([], [1.0]), ME, "must not be empty"),
    (lambda: pam.Rational([1.0, math.nan], [1.0]), ME, "must be finite"),
    (lambda: pam.Rational([30.0, 1e5], [1.0], allow_active="yes"), MT, "must be True or False"),
    (lambda: pam.Rational.from_tf("1/s"), MT, "must be a control.TransferFunction"),
    (lambda: pam.Hydraulic(k_r=1e5, A_r=0.0, C_1=1e-11, C_2=1e-10, I_i=1e6, R_i=1e8), ME,
     "A_r = 0.0: must be > 0"),
    (lambda: pam.Hydraulic(k_r=1e5, A_r=4e-3, C_1=-1e-11, C_2=1e-10, I_i=1e6, R_i=1e8), ME,
     "C_1 = -1e-11: must be > 0"),
    (lambda: pam.HydraulicCoefficients((1, 2, 3, 4), (1, 2, 3), A_r=4e-3, k_r=1e5), ME,
     "at most three coefficients"),
    (lambda: pam.ActiveHydraulicCoefficients((16.2, 103, 2590), (2.12e-7, 1.36e-6, 8.18e-4),
                                             A_r=4123e-6, A_A=0.0, k_r=127.4e3), ME,
     "A_A = 0.0: must be > 0"),
    (lambda: pam.ParallelActive(pam.Rubber(1e5, 10.0), [1.0, 0.0], [1.0]), ME,
     "a proper transfer function"),
    (lambda: pam.ParallelActive(pam.StructuralDamping(1e5, 0.1), [1.0], [1.0, 1.0]), MT,
     "must be a transfer-function element"),
    (lambda: pam.ParallelActive("rubber", [1.0], [1.0]), MT, "must be a mount element"),
    (lambda: pam.StructuralDamping(1e5, -0.1), ME, "eta"),
    (lambda: pam.MeasuredStiffness((1.0,), k=(1e5,), c=(10.0,)), ME, "at least two points"),
    (lambda: pam.MeasuredStiffness((2.0, 1.0), k=(1e5, 1e5), c=(1.0, 1.0)), ME, "increas"),
    (lambda: pam.MeasuredStiffness((1.0, 2.0), k=(1e5, 1e5), c=(1.0,)), ME,
     "c: has 1 values for 2 frequencies"),
    (lambda: pam.MeasuredStiffness((1.0, 2.0), k=(1e5, 1e5), c=(1.0, 1.0), allow_active=1), MT,
     "allow_active = 1: must be True or False"),
    (lambda: pam.core.as_element(3.0), MT, "must be a mount element"),
    # body, mounts, system
    (lambda: pam.RigidBody(0.0, np.eye(3)), ME, "mass = 0.0: must be > 0"),
    (lambda: pam.RigidBody(-1.0, np.eye(3)), ME, "mass = -1.0: must be > 0"),
    (lambda: pam.RigidBody("heavy", np.eye(3)), ME, "mass = 'heavy': must be a number followed "
                                                    "by a unit of kg"),
    (lambda: pam.RigidBody(100.0, np.eye(2)), MT, "must be a 3x3 array"),
    (lambda: pam.RigidBody(100.0, -np.eye(3)), ME, "inertia"),
    (lambda: pam.RigidBody(100.0, [[1, 2, 0], [0, 1, 0], [0, 0, 1]]), ME, "symmetric"),
    (lambda: pam.Mount("1m", (0, 0, 0), z=pam.Rubber(1e5)), ME, "must start with a letter"),
    (lambda: pam.Mount("m-1", (0, 0, 0), z=pam.Rubber(1e5)), ME, "only letters, digits"),
    (lambda: pam.Mount("m1", (0, 0), z=pam.Rubber(1e5)), ME, "must have 3 items, has 2"),
    (lambda: pam.Mount("m1", (0, 0, math.nan), z=pam.Rubber(1e5)), ME, "must be finite"),
    (lambda: pam.Mount("m1", (0, 0, 0)), ME, "a mount needs at least one element"),
    (lambda: pam.Mount("m1", (0, 0, 0), z=pam.Rubber(1e5), angles_deg=(1e9, 0, 0)), ME,
     "within +-720 degrees"),
    (lambda: pam.Mount("m1", (0, 0, 0), z="rubber"), MT, "must be a mount element"),
    (lambda: pam.MountingSystem("body", SYSTEM.mounts), MT, "body = 'body': must be a RigidBody"),
    (lambda: pam.MountingSystem(SYSTEM.body, []), ME, "mount"),
    (lambda: pam.MountingSystem(SYSTEM.body, [M1, M1]), ME, "must be unique"),
    (lambda: pam.MountingSystem(SYSTEM.body, SYSTEM.mounts, crank_axis=(1, 1, 0)), ME,
     "must be a unit vector"),
    (lambda: SYSTEM.replace(name=""), MT, "name = '': must be a non-empty string"),
    (lambda: SYSTEM.replace(name="a\ud800"), ME, "lone surrogate"),
    (lambda: SYSTEM.replace(description=3), MT, "description = 3: must be a string"),
    (lambda: pam.MountingSystem(SYSTEM.body, [pam.Mount("m1", (0, 0, 0), z=pam.Rubber(1e5))]), ME,
     "do not restrain the bodies"),
    # parameters
    (lambda: pam.get_parameter(SYSTEM, "m9.location.x"), ME, "no mount or element 'm9'"),
    (lambda: pam.get_parameter(SYSTEM, "m1.location.w"), ME, "no such parameter"),
    (lambda: pam.get_parameter(SYSTEM, "not a name"), ME, "not a parameter name"),
    (lambda: pam.with_parameters(SYSTEM, {"body.mass": 0.0}), ME, "mass = 0.0: must be > 0"),
    (lambda: pam.with_parameters(SYSTEM, {"m2_z.k": -5.0}), ME, "k = -5.0: must be >= 0"),
    (lambda: pam.with_parameters(SYSTEM, {"m1.angles.x": 1e4}), ME, "within +-720 degrees"),
    # frequencies and responses
    (lambda: pam.frf(SYSTEM, [-1.0]), ME, "frequencies must be finite and >= 0"),
    (lambda: pam.frf(SYSTEM, [math.nan]), ME, "must be finite"),
    (lambda: pam.frf(SYSTEM, []), ME, "non-empty 1-D array"),
    (lambda: pam.frf(SYSTEM, "10 Hz"), MT, "f_hz = '10 Hz'"),
    (lambda: pam.frf(SYSTEM, [[1.0, 2.0]]), ME, "1-D array"),
    (lambda: pam.frf(SYSTEM, np.ones(MAX_FREQUENCIES + 1)), ME,
     "more than MAX_FREQUENCIES = 1,000,000"),
    (lambda: pam.simulate(SYSTEM, np.arange(MAX_TIME_STEPS + 2) * 1e-6), ME,
     "more than MAX_TIME_STEPS = 10,000,000"),
    (lambda: pam.frf(SYSTEM, F, method="fast"), ME, "method = 'fast'"),
    (lambda: pam.frf(SYSTEM, F, inputs=["Q"]), ME, "inputs ['Q']: unknown"),
    (lambda: pam.frf(SYSTEM, F, outputs=["F_m9_z"]), ME, "unknown"),
    (lambda: pam.frf(SYSTEM, F, inputs=[]), ME, "choose at least one"),
    (lambda: pam.harmonic_response(SYSTEM, F, torque="100"), ME, "torque = '100': has no unit"),
    (lambda: pam.harmonic_response(SYSTEM, F, torque="100 kg"), ME,
     "torque = '100 kg': has dimension [mass], expected that of N*m"),
    (lambda: pam.harmonic_response(SYSTEM, F, torque=b"100"), MT, "torque = b'100'"),
    (lambda: pam.harmonic_response(SYSTEM, F, commands={"m1": ("1 kg", 0.0)}), ME,
     "amplitude = '1 kg': has dimension [mass]"),
    (lambda: pam.design_actuator(SYSTEM, F, stroke_limit="1 s"), ME,
     "stroke_limit['m1'] = '1 s': has dimension [time]"),
    (lambda: pam.harmonic_response(SYSTEM, F, torque=math.nan), ME, "must be finite"),
    (lambda: pam.harmonic_response(SYSTEM, F, commands={"m2": (1e-3, 0.0)}), ME,
     "not an active mount"),
    (lambda: pam.harmonic_response(SYSTEM, F, commands={"m9": (1e-3, 0.0)}), ME,
     "unknown mount"),
    (lambda: pam.harmonic_response(SYSTEM, F, commands={"m1": 1e-3}), ME,
     "must be (amplitude, phase_deg)"),
    (lambda: pam.harmonic_response(SYSTEM, F, commands={"m1": (-1e-3, 0.0)}), ME,
     "amplitude = -0.001: must be >= 0"),
    (lambda: pam.harmonic_response(SYSTEM, F, commands=[("m1", 1e-3)]), MT, "must be a dict"),
    (lambda: pam.transmissibility(SYSTEM, F, inputs=["x"]), ME, "x"),
    # actuator design
    (lambda: pam.design_actuator(PASSIVE, F), ME, "no active mount"),
    (lambda: pam.design_actuator(SYSTEM, F, targets=["q"]), ME, "q"),
    (lambda: pam.design_actuator(SYSTEM, F, stroke_limit=0.0), ME, "stroke_limit"),
    (lambda: pam.design_actuator(SYSTEM, F, stroke_limit=-1e-3), ME, "stroke_limit"),
    (lambda: pam.design_actuator(SYSTEM, F, weights=[-1.0], targets=["rx"]), ME, "weights"),
    (lambda: pam.phase_map(SYSTEM, F, "m2", 1e-3), ME, "m2"),
    (lambda: pam.phase_map(SYSTEM, F, "m1", -1e-3), ME, "amplitude"),
    (lambda: pam.design_along_run(SYSTEM, [0.0, 1000.0]), ME, "rpm"),
    (lambda: pam.design_along_run(SYSTEM, [1000.0], cylinders=0), ME, "cylinders"),
    # modes, statics, decoupling
    (lambda: pam.real_modes(SYSTEM, -5.0), ME, "frequency"),
    (lambda: pam.complex_modes("park-singh-active"), MT, "must be a MountingSystem"),
    (lambda: pam.static_analysis(SYSTEM, torque=math.inf), ME, "torque"),
    (lambda: pam.static_analysis(SYSTEM, deflection_limit=-1.0), ME, "deflection_limit"),
    (lambda: pam.static_analysis(SYSTEM, gravity=(0, 0)), ME, "gravity"),
    (lambda: pam.decoupling_report(SYSTEM, threshold=1.5), ME, "threshold"),
    (lambda: pam.decoupling_report(SYSTEM, tolerance=-1.0), ME, "tolerance"),
    (lambda: pam.torque_roll_axis(3.0), MT, "must be a MountingSystem or a RigidBody"),
    # time domain
    (lambda: pam.simulate(SYSTEM, [0.0, 0.1, 0.3]), ME, "equally spaced"),
    (lambda: pam.simulate(SYSTEM, [0.0]), ME, "at least 2 times"),
    (lambda: pam.simulate(SYSTEM, [0.1, 0.0]), ME, "strictly increasing"),
    (lambda: pam.simulate(SYSTEM, T, torque=np.ones(3)), ME, "torque"),
    (lambda: pam.simulate(SYSTEM, T, commands={"m2": np.zeros(len(T))}), ME, "m2"),
    (lambda: pam.engine_torque(T, 1000.0, {}), MT, "must be a dict order"),
    (lambda: pam.engine_torque(T, 1000.0, {-2.0: (1.0, 0.0)}), ME, "order = -2.0: must be > 0"),
    (lambda: pam.engine_torque(T, 1e6, {2.0: (1.0, 0.0)}), ME, "it would alias"),
    (lambda: pam.engine_torque(T, -5.0, {2.0: (1.0, 0.0)}), ME, "rpm"),
    (lambda: pam.harmonic_command(T, 1000.0, 2.0, 1e-3, math.nan), ME, "phase_deg = nan"),
    (lambda: pam.engine_order(3, 3), ME, "strokes"),
    (lambda: pam.engine_order(0), ME, "cylinders"),
    (lambda: pam.rpm_ramp(T, 1000.0, -1.0), ME, "end"),
    # studies
    (lambda: pam.sweep(SYSTEM, {}), ME, "at least one"),
    (lambda: pam.sweep(SYSTEM, {"m9.location.x": [0.1]}), ME, "is not a parameter"),
    (lambda: pam.sweep(SYSTEM, {"m1_x.k": [1e5, math.inf]}), ME, "finite"),
    (lambda: pam.sweep(SYSTEM, {"m1_x.scale": [0.0]}), ME, "a stiffness scale must be finite and > 0"),
    (lambda: pam.sweep(SYSTEM, {"m1.angles.x": [0.0, 1e5]}), ME, "within +-720 degrees"),
    (lambda: pam.sweep(SYSTEM, {"m1_x.k": [1e5], "m2_x.k": [1e5]}), ME, "say how they combine"),
    (lambda: pam.sweep(SYSTEM, {"m1_x.k": [1e5, 2e5], "m2_x.k": [1e5]}, grid=False), ME,
     "equal lengths"),
    (lambda: pam.sweep(SYSTEM, {"m1_x.k": np.ones(4000) * 1e5, "m2_x.k": np.ones(4000) * 1e5},
                       grid=True), ME, "10,000,000 a sweep holds"),
    (lambda: pam.sweep(SYSTEM, {"m1_x.k": [-1e5]}), ME, "sweep variant 0 (m1_x.k = -100000.0)"),
    (lambda: pam.sweep(SYSTEM, {"m1_x.k": [1e5]}, chunk_size=0), ME, "chunk_size = 0"),
    (lambda: pam.sweep(SYSTEM, {"m1_x.k": [1e5]}, executor="pool"), MT, "must be a concurrent"),
    (lambda: pam.sweep(SYSTEM, {"m1_x.k": [1e5]}, on_error="ignore"), ME, "on_error"),
    (lambda: pam.tolerance_study(SYSTEM, 0.1, study="corners", samples=500), ME, "samples"),
    (lambda: pam.tolerance_study(SYSTEM, -0.1), ME, "tolerance"),
    (lambda: pam.optimise_layout(SYSTEM, {"m1.angles.x": (30, -30)}), ME, "low must be < high"),
    (lambda: pam.optimise_layout(SYSTEM, {"m1.angles.x": (-30, 30)}, method="magic"), ME,
     "method"),
    (lambda: pam.fit_dynamic_stiffness("data.csv"), MT, "MeasuredStiffness"),
    (lambda: pam.fit_dynamic_stiffness(pam.read_measurement(pam.sample_data("rubber")), (5, 1)),
     ME, "orders"),
    # io
    (lambda: pam.read_system("/no/such/file.toml"), SF, "cannot be read"),
    (lambda: pam.read_system(3), MT, "path"),
    (lambda: pam.parse_system("[[mount]"), SF, "not valid TOML"),
    (lambda: pam.parse_system("format = 99"), SF, "missing key"),
    (lambda: pam.read_measurement("/no/such/file.csv"), SF, "cannot be read"),
    (lambda: pam.parse_measurement("f [Hz], k [N/mm]\n1, 2\n"), SF, "expected one pair of"),
    (lambda: pam.parse_measurement(HEADER + "1, 2, 3\n2, 3, 4\n", columns=["k"]), MT,
     "columns = ['k']: must be a dict"),
    (lambda: pam.parse_measurement(HEADER + "1, 2, 3\n2, 3, 4\n", columns={"stiff": 1}), ME,
     "role 'stiff' is unknown"),
    (lambda: pam.sample_data("steel"), SF, "sample 'steel': unknown"),
    (lambda: pam.example("v12"), ME, "v12"),
    (lambda: pam.write_system(SYSTEM, "/no/such/folder/s.toml"), OE,
     "the folder '/no/such/folder' does not exist"),
    (lambda: pam.write_system(SYSTEM, None), MT, "path"),
    (lambda: pam.write_system("system", "s.toml"), MT, "MountingSystem"),
    (lambda: pam.write_report(SYSTEM, 3), MT, "out_dir = 3: must be a folder path"),
    # supplier data: an angle outside (-180, 180] is not wrapped; a loss factor has no unit
    (lambda: pam.parse_measurement("f [Hz], |K| [N/mm], loss angle [deg]\n1, 200, 365\n"
                                   "2, 200, 10\n", source="rig.csv"), SF,
     "rig.csv: line 2, column 'loss angle': loss angle 365 deg must be in (-180, 180]"),
    (lambda: pam.parse_measurement("f [Hz], |K| [N/mm], tan delta [deg]\n1, 200, 0.1\n"
                                   "2, 200, 0.1\n", source="rig.csv"), SF,
     "a loss factor tan delta has no unit (give '-'), not 'deg'"),
    # one signal, one name: a body "F_m1" would give the outputs of mount m1's forces again
    (lambda: SYSTEM.replace(
        mounts=[pam.Mount(m.name, m.location, x=m.x, y=m.y, z=m.z,
                          between=("powertrain", "F_m1")) for m in SYSTEM.mounts]
        + [pam.Mount(f"b{i}", p, x=pam.Rubber(1e6), y=pam.Rubber(1e6), z=pam.Rubber(1e6),
                     between=("F_m1", "base"))
           for i, p in enumerate([(0.3, 0, -0.3), (-0.3, 0.2, -0.3), (-0.3, -0.2, -0.3)], 1)],
        bodies={"F_m1": pam.PlacedBody(pam.RigidBody(30.0, np.eye(3)), (0, 0, -0.3))}), ME,
     "the output names ['F_m1_x', 'F_m1_y', 'F_m1_z'] come out twice"),
    # what used to end in a traceback: one line each now
    (lambda: pam.write_system(SYSTEM, "/tmp/" + "x" * 300 + ".toml"), OE, "cannot be written"),
    (lambda: pam.LTIReceiver(control.ss([[np.nan]], [[1.0, 0.0, 0.0]], [[1.0], [0.0], [0.0]],
                                        np.zeros((3, 3)),
                                        inputs=["Fb_m1_x", "Fb_m1_y", "Fb_m1_z"],
                                        outputs=["b_m1_x", "b_m1_y", "b_m1_z"])), ME,
     "its A matrix holds NaN or inf"),
    (lambda: pam.close_loop(PLANT, 1e-9, 3, "xa_m1"), MT, "measure = 3: must be a name"),
    (lambda: pam.close_loop(PLANT, 1e-9, "F_m1_z", "xa_m1", name=3), MT, "name = 3: must be a "
     "string"),
    (lambda: pam.close_loop(PLANT, 1e-9, "F_m1_z", "xa_m1", name="a\nb"), ME, "no line breaks"),
    (lambda: pam.fxlms(SYSTEM, T, 1500.0, {2: (100.0, 0.0)}, actuator_models=3), MT,
     "actuator_models = 3: must be a dict"),
    (lambda: pam.step_bound(SYSTEM, 1500.0, [2.0], actuator_models=["m1"]), MT,
     "actuator_models = ['m1']: must be a dict"),
    (lambda: pam.step_bound(SYSTEM, 1500.0, []), ME, "orders = []: give at least one"),
    (lambda: pam.step_bound(SYSTEM, 1500.0, [200.0], dt=2e-4), ME, "Nyquist"),
    (lambda: _parse_bulk_data(3), MT, "text = 3: must be the text of a deck"),
    (lambda: pam.parse_system(3), MT, "text = 3: must be the text of a system file"),
    (lambda: pam.parse_system("a = " + "[" * 10000 + "]" * 10000), SF, "nested too deep"),
    (lambda: pam.SnubberCurve(1e5, 10**400), ME, "a 401-digit number: must be finite"),
    (lambda: pam.fit_dynamic_stiffness(pam.MeasuredStiffness((1.0, 2.0, 3.0), k=(0.0,) * 3,
                                                             c=(0.0,) * 3), "auto"), ME,
     "K = 0 at 1 Hz and at every other frequency"),
    # silent fallbacks, now refused (issue: what independent checks found)
    (lambda: pam.harmonic_response(SYSTEM, [True, 2.0]), MT, "True/False are not numbers"),
    (lambda: pam.frf(SYSTEM, True), MT, "f_hz = True"),
    (lambda: pam.sweep(SYSTEM.replace(receiver=pam.LTIReceiver(ON_SHELL.receiver.state_space())),
                       {"m1.angles.x": [0.0, 5.0]}), ME, "sweep(): system 'park-singh-active' "
     "sits on LTIReceiver"),
    (lambda: pam.sweep(ON_SHELL, {"receiver.damping_ratios[0]": [0.02, 1.5]}), ME,
     "damping_ratios[0] = 1.5: must be in [0, 1)"),
    (lambda: pam.sweep(ON_SHELL, {"receiver.frequencies_hz[0]": [-30.0]}), ME,
     "frequencies_hz[0] = -30.0: must be > 0 Hz"),
    (lambda: pam.step_bound(SYSTEM, 1500.0, [2.0], actuators=["m1", "m1"]), ME,
     "['m1'] given twice"),
    (lambda: pam.secondary_path(SYSTEM, sensors=["rx", "rx"]), ME, "['rx'] given twice"),
    (lambda: pam.secondary_path(SYSTEM, sensors=[3]), MT, "must be a name or a list of names"),
]


@pytest.mark.parametrize("call, kind, message", API, ids=[f"api{i}" for i in range(len(API))])
def test_api_bad_input(call, kind, message):
    with pytest.raises(kind) as caught:
        call()
    assert type(caught.value) is kind, (type(caught.value), kind, caught.value)
    text = str(caught.value)
    assert message in text and "\n" not in text, text


# system files: one key spoiled at a time (SystemFileError naming the key)
GOOD = pam.format_system(PASSIVE)


def _spoil(old, new):
    assert old in GOOD, old
    return GOOD.replace(old, new, 1)


TOML = [
    (_spoil('mass = 100.5', 'mass = "heavy"'), "body.mass = 'heavy'"),
    (_spoil('mass = 100.5', 'mass = "100 m"'), "has dimension"),
    (_spoil('mass = 100.5', 'mass = -1.0'), "mass = -1.0: must be > 0"),
    (_spoil('mass = 100.5', 'mass = "1/0 kg"'), "arithmetic is not evaluated"),
    (_spoil('mass = 100.5', 'mass = "1 kg**99999999"'), "arithmetic is not evaluated"),
    (_spoil('mass = 100.5', 'mass = true'), "not a boolean"),
    (_spoil('mass = 100.5', 'mass = nan'), "must be finite"),
    (_spoil('mass = 100.5', 'mass = inf'), "must be finite"),
    (_spoil('mass = 100.5', 'mass = [100.5]'), "body.mass"),
    (_spoil('mass = 100.5', 'weight = 100.5'), "weight"),
    (_spoil('type = "rubber"', 'type = "steel"'), "unknown; known types are"),
    (_spoil('type = "rubber"', 'kind = "rubber"'), "must be a table with a 'type' key"),
    (_spoil('k = 280000.0', 'k = "280 N"'), "has dimension"),
    (_spoil('k = 280000.0', 'k = -280000.0'), "must be >= 0"),
    (_spoil('k = 280000.0', 'k = "lots"'), "must be a number followed by a unit"),
    (_spoil('k = 280000.0', 'k = "280 N/blorg"'), "unknown unit"),
    (_spoil('k = 280000.0', 'stiffness = 280000.0'), "stiffness"),
    (_spoil('name = "m1"', 'name = "1m"'), "must start with a letter"),
    (_spoil('name = "m1"', 'name = "m2"'), "must be unique"),
    (_spoil('location = [', 'location = [1.0, '), "must have 3 items"),
    (GOOD + "\n[[mount]]\n", "mount"),
    (GOOD + "\nunknown_key = 1\n", "unknown_key"),
    (GOOD.replace("[[mount]]", "[mount]", 1), "not valid TOML"),
    ("", "missing key"),
    ("\x00", "not valid TOML"),
]


HEADER = "frequency [Hz], k [N/mm], c [N*s/m]\n"
CSV = [
    ("", "no header row"),
    ("# only a comment\n", "no header row"),
    ("frequency, k, c\n1, 2, 3\n", "column 'frequency' has no unit"),
    ("speed [Hz], k [N/mm], c [N*s/m]\n1, 2, 3\n2, 3, 4\n", "no frequency column"),
    ("frequency [Hz], k [N/mm], colour [-]\n1, 2, 3\n2, 3, 4\n", "expected one pair of"),
    ("frequency [Hz]; k [N/mm]; c [N*s/m]\n1; 2; 3\n2; 3,x; 4\n",
     "line 3, column 'k': '3.x' is not a number"),
    ("# amplitude = big\nfrequency [Hz], k [N/mm], c [N*s/m]\n1, 2, 3\n2, 3, 4\n",
     "line 1: amplitude = 'big': must be a number with a unit"),
    ("frequency [N], k [N/mm], c [N*s/m]\n1, 2, 3\n2, 3, 4\n", "has dimension"),
    ("frequency [Hz], k [N/mm/0], c [N*s/m]\n1, 2, 3\n2, 3, 4\n", "arithmetic is not evaluated"),
    ("frequency [Hz], k [blorg], c [N*s/m]\n1, 2, 3\n2, 3, 4\n", "unknown unit"),
    ("frequency [Hz], k [furlong], c [N*s/m]\n1, 2, 3\n2, 3, 4\n", "has dimension [length]"),
    (HEADER + "1, 2, 3\n", "needs at least two data rows"),
    (HEADER + "1, 2, 3\n2, x, 4\n", "line 3, column 'k': 'x' is not a number"),
    (HEADER + "1, 2, 3\n2, inf, 4\n", "'inf' is not finite"),
    (HEADER + "1, 2, 3\n2, 3\n", "line 3: has 2 values, expected 3"),
    (HEADER + "1, 2, 3\n1, 3, 4\n", "duplicate frequency 1 Hz"),
    (HEADER + "2, 2, 3\n1, 3, 4\n", "frequencies must increase"),
    (HEADER + "-1, 2, 3\n1, 3, 4\n", "is negative"),
    ("frequency [Hz], K' [N/mm], K'' [N/mm]\n0, 2, 3\n1, 3, 4\n", "at 0 Hz"),
]


FILES = [(pam.parse_system, text, message) for text, message in TOML] + \
    [(pam.parse_measurement, text, message) for text, message in CSV]


@pytest.mark.parametrize("read, text, message", FILES,
                         ids=[f"toml{i}" for i in range(len(TOML))]
                         + [f"csv{i}" for i in range(len(CSV))])
def test_file_bad_input(read, text, message):
    """A system file (`loads`) or a measurement file (`parse_measurement`) spoiled once."""
    with pytest.raises(SF) as caught:
        read(text)
    assert type(caught.value) is SF and message in str(caught.value), str(caught.value)
    assert "\n" not in str(caught.value)


@pytest.fixture
def workspace(tmp_path, monkeypatch):
    """A folder of the user's own files: a system, a CSV, a figure, a report folder."""
    monkeypatch.chdir(tmp_path)
    pam.write_system(PASSIVE, tmp_path / "mine.toml")
    (tmp_path / "frf.csv").write_text("my own data\n")
    (tmp_path / "frf.png").write_bytes(b"my own picture")
    (tmp_path / "notes").mkdir()
    (tmp_path / "notes" / "report.md").write_text("my own notes\n")
    return tmp_path


def _snapshot(folder):
    return {p.relative_to(folder): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in folder.rglob("*") if p.is_file()}


CLI = [
    [], ["frobnicate"], ["modes"], ["modes", "nothing-here"], ["modes", "mine.toml", "--frequency",
                                                              "5"],
    ["modes", "mine.toml", "--real", "--frequency", "ten"],
    ["modes", "mine.toml", "--real", "--frequency", "5 N"],
    ["frf", "mine.toml", "--points", "0"], ["frf", "mine.toml", "--points", "-1"],
    ["frf", "mine.toml", "--points", "100000000"], ["frf", "mine.toml", "--points", "1e3"],
    ["frf", "mine.toml", "--fmin", "10", "--fmax", "5"], ["frf", "mine.toml", "--fmin", "-1"],
    ["frf", "mine.toml", "--fmax", "inf"], ["frf", "mine.toml", "--torque", "nan"],
    ["frf", "mine.toml", "--torque", "100 N"], ["frf", "mine.toml", "--torque", "1/0 N*m"],
    ["frf", "mine.toml", "--fmax", "9**9**9 Hz"], ["frf", "mine.toml", "--method", "fast"],
    ["frf", "park-singh-active", "--xa", "m1=1e-3"], ["frf", "park-singh-active", "--xa",
                                                     "m1=big@0"],
    ["frf", "park-singh-active", "--xa", "m1=1 N@0"], ["frf", "park-singh-active", "--xa",
                                                      "m2=1mm@0"],
    ["frf", "park-singh-active", "--xa", "m1=1mm@0", "--xa", "m1=2mm@0"],
    ["frf", "park-singh-active", "--xb", "xb_z=1mm"], ["frf", "mine.toml", "--xb", "xb_w=1mm@0"],
    ["frf", "park-singh-active", "--xb", "xb_z=-1mm@0"],
    ["frf", "mine.toml", "--json", "--csv", "frf.csv"],
    ["frf", "mine.toml", "--csv", "-", "--plot", "-"],
    ["frf", "mine.toml", "--points", "3", "--csv", "missing/dir/frf.csv"],
    ["frf", "mine.toml", "--points", "3", "--csv", "notes"],
    ["frf", "mine.toml", "--points", "3", "--plot", "notes"],
    ["frf", "mine.toml", "--points", "3", "--plot", "frf.xyz"],
    ["actuator", "mine.toml", "--target", "rx"], ["actuator", "park-singh-active"],
    ["actuator", "park-singh-active", "--target", "q"],
    ["actuator", "park-singh-active", "--target", "rx", "--stroke-limit", "0"],
    ["actuator", "park-singh-active", "--target", "rx", "--stroke-limit", "-1 mm"],
    ["actuator", "park-singh-active", "--target", "rx", "--stroke-limit", "1 kg"],
    ["static", "mine.toml", "--torque", "inf"], ["static", "mine.toml", "--g", "nine"],
    ["static", "mine.toml", "--deflection-limit", "-1"],
    ["simulate", "mine.toml"], ["simulate", "mine.toml", "--rpm", "0"],
    ["simulate", "mine.toml", "--rpm", "1000", "2000", "3000"],
    ["simulate", "mine.toml", "--rpm", "1000", "--duration", "inf"],
    ["simulate", "mine.toml", "--rpm", "1000", "--dt", "1e-9"],
    ["simulate", "mine.toml", "--rpm", "1000", "--dt", "0"],
    ["simulate", "mine.toml", "--rpm", "1000", "--dt", "0.02"],
    ["simulate", "mine.toml", "--rpm", "1000", "--order-map", "map.png"],
    ["simulate", "mine.toml", "--rpm", "1000", "--strokes", "3"],
    ["simulate", "park-singh-active", "--rpm", "1000", "--actuator", "m1=1mm"],
    ["tra", "mine.toml", "--band", "30", "5"], ["tra", "mine.toml", "--threshold", "x"],
    ["optimise", "mine.toml", "--vary", "m1.angles.x=-30:30", "--out", "mine.toml"],
    ["optimise", "mine.toml", "--vary", "m1.angles.x", "--out", "new.toml"],
    ["optimise", "mine.toml", "--vary", "m1.angles.x=a:b", "--out", "new.toml"],
    ["optimise", "mine.toml", "--vary", "m9.angles.x=-30:30", "--out", "new.toml"],
    ["optimise", "mine.toml", "--vary", "m1.angles.x=-30:30"],
    ["fit", "nothing.csv"], ["fit", "frf.csv"],
    ["fit", str(pam.sample_data("rubber")), "--orders", "3-2"],
    ["fit", str(pam.sample_data("rubber")), "--orders", "1/0", "--into", "mine.toml"],
    ["fit", str(pam.sample_data("rubber")), "--orders", "1/0", "--into", "mine.toml", "--mount",
     "m9", "--axis", "z", "--out", "new.toml"],
    ["fit", str(pam.sample_data("rubber")), "--orders", "1/0", "--into", "mine.toml", "--mount",
     "m1", "--axis", "z", "--out", "mine.toml"],
    ["fit", str(pam.sample_data("rubber")), "--orders", "1/0", "--into", "park-singh-active",
     "--mount", "m1", "--axis", "z", "--out", "new.toml"],
    ["report", "mine.toml", "--out", "notes"], ["report", "mine.toml", "--out", "frf.csv"],
    ["report", "mine.toml", "--out", "r", "--points", "0"],
    ["report", "mine.toml", "--out", "r", "--torque", "nan"],
    ["report", "mine.toml", "--out", "r", "--stroke-limit", "0"],
    ["example", "v12"], ["examples", "--jsn"],
    ["static", "mine.toml", "--cases", "nothing.toml"], ["static", "mine.toml", "--cases",
                                                         "frf.csv"],
    ["static", "mine.toml", "--cases", "notes"],
    ["control", "mine.toml", "--rpm", "1500"], ["control", "park-singh-active"],
    ["control", "park-singh-active", "--rpm", "0"],
    ["control", "park-singh-active", "--rpm", "1500", "--dt", "0.05"],
    ["control", "park-singh-active", "--rpm", "1500", "--step", "-1"],
    ["control", "park-singh-active", "--rpm", "1500", "--target", "q"],
    ["control", "park-singh-active", "--rpm", "1500", "--duration", "inf"],
    ["control", "park-singh-active", "--rpm", "1500", "--voice-coil", "m1=heavy"],
    ["control", "park-singh-active", "--rpm", "1500", "--voice-coil", "m1=0.05,0,20,50"],
    ["control", "park-singh-active", "--rpm", "1500", "--voice-coil", "m2=0.05,2e5,20,50"],
    ["export", "mine.toml"], ["export", "mine.toml", "--nastran", "frf.csv/x.bdf"],
    ["export", "mine.toml", "--nastran", "notes"], ["export", "mine.toml", "--units", "inch",
                                                    "--adams", "a.adm"],
    ["export", "mine.toml", "--nastran", "a.bdf", "--first-id", "0"],
    ["export", "mine.toml", "--nastran", "-", "--adams", "-"],
    # an output over the input, or two outputs on one file: refused before anything runs
    ["frf", "mine.toml", "--csv", "mine.toml"], ["export", "mine.toml", "--nastran", "mine.toml"],
    ["export", "mine.toml", "--nastran", "x.bdf", "--adams", "x.bdf"],
    ["frf", "mine.toml", "--csv", "frf.csv", "--plot", "./frf.csv"],
    ["fit", "frf.csv", "--plot", "frf.csv"],
    ["report", "mine.toml", "--out", "new-folder", "--fmin", "-5"],
    ["tra", "park-singh-coupled", "--band", "1", "50", "--points", "-3"],
]


@pytest.mark.parametrize("argv", CLI, ids=[f"cli{i}" for i in range(len(CLI))])
def test_cli_bad_input_exits_2_with_one_line_and_changes_nothing(argv, workspace, capsys):
    before = _snapshot(workspace)
    assert main(argv, out=io.StringIO()) == 2
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    # one error line, last; before it at most the judgements of what was computed (a
    # lightly damped model warns), each one line of its own
    assert lines[-1].startswith("pt-active-mount: error: "), err
    assert all(line.startswith("pt-active-mount: warning: ") for line in lines[:-1]), err
    assert "Traceback" not in err
    assert _snapshot(workspace) == before  # nothing changed, nothing new (no half-written file)


def test_the_console_script_exits_2_without_a_traceback(workspace):
    result = subprocess.run([sys.executable, "-m", "pt_active_mount", "frf", "mine.toml",
                             "--points", "-1"], capture_output=True, text=True, check=False)
    assert result.returncode == 2 and result.stdout == ""
    assert result.stderr.count("\n") == 1 and "Traceback" not in result.stderr


@settings(max_examples=scaled_examples(60), deadline=None)
@given(st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=12),
                 st.integers(), st.booleans(), st.none(), st.lists(st.floats(), max_size=3)))
def test_any_value_as_a_stiffness_is_accepted_or_refused_clearly(value):
    try:
        element = pam.Rubber(value, 10.0)
    except (ME, MT) as error:
        assert str(error).startswith("k = ") and "\n" not in str(error)
    else:
        assert math.isfinite(element.k) and element.k >= 0


def test_there_are_at_least_150_cases():
    assert len(API) + len(TOML) + len(CSV) + len(CLI) >= 150


def test_a_failed_save_leaves_the_old_file_whole(tmp_path, monkeypatch):
    path = tmp_path / "s.toml"
    pam.write_system(PASSIVE, path)
    before = path.read_bytes()
    from pt_active_mount.io import files

    def broken(*args, **kwargs):
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(files.os, "replace", broken)
    with pytest.raises(OE, match="No space left on device"):
        pam.write_system(SYSTEM, path)
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.toml"]  # no temporary file left


@pytest.mark.parametrize("build", [
    lambda: pam.MeasuredStiffness((1.0, 2.0), k=(1e5, 1e5), c=(1.0, -1.0)),
    lambda: pam.parse_measurement(HEADER + "1, 2, -3\n2, 3, 4\n"),
    lambda: pam.Rational([-30.0, 280e3], [1.0]),
    lambda: pam.parse_system(_spoil('type = "rubber"\nk = 280000.0  # N/m\nc = 30.0  # N*s/m',
                             'type = "rational"\nnumerator = [-30.0, 280000.0]\n'
                             'denominator = [1.0]')),
])
def test_non_passive_input_warns_and_says_how_to_keep_it(build):
    with pytest.warns(pam.NonPassiveWarning, match="allow_active=True"):
        build()
