"""One judgement of plausibility, on every path: stroke, small motion, mount travel, lift-off
and light damping, each warned once with its value and its rule (analyses/_plausibility.py)."""

import io
import warnings

import control
import numpy as np
import pytest

import pt_active_mount as pam
from pt_active_mount.presentation.cli import main

ACTIVE = pam.example("park-singh-active")


def _caught(call):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = call()
    return result, [str(w.message) for w in caught if w.category is pam.PlausibilityWarning]


def test_a_command_in_metres_given_as_millimetres_warns_of_stroke_and_rotation():
    """commands={"m1": (1.5, 180)}: 1.5 m, not 1.5 mm; exact, and said to be absurd."""
    f = np.linspace(1.0, 50.0, 50)
    response, messages = _caught(lambda: pam.harmonic_response(
        ACTIVE, f, commands={"m1": (1.5, 180.0)}))
    stroke = [m for m in messages if "plausible stroke" in m]
    assert stroke == ["park-singh-active: actuator m1: commands up to 1.5e+03 mm (at 1 Hz), "
                      "beyond a plausible stroke of 3 mm"]
    rotation = max((np.abs(response[d]).max(), d) for d in ("rx", "ry", "rz"))
    [small] = [m for m in messages if "small-motion" in m]
    assert f"{rotation[1]} reaches {rotation[0]:.3g} rad" in small and "(0.1 rad)" in small
    assert len(messages) == len(set(messages))                       # each kind once


def test_lift_off_is_the_dynamic_force_against_the_static_preload():
    """The numbers of the message from two other paths: the preload from K(0) and the
    gravity load solved by hand, the dynamic force from python-control's state space."""
    f = np.linspace(1.0, 50.0, 491)
    _, messages = _caught(lambda: pam.harmonic_response(ACTIVE, f, torque=100.0))
    [lift] = [m for m in messages if "lift-off" in m]
    K0 = ACTIVE.static_stiffness()
    gravity = np.zeros(6)
    gravity[2] = -ACTIVE.body.mass * 9.80665
    q = np.linalg.solve(K0, gravity)
    plant = pam.state_space(ACTIVE)
    H = np.abs(np.asarray(control.frequency_response(plant[[f"F_{m}_z" for m in
                                                            ("m1", "m2", "m3", "m4")], "T"],
                                                     2 * np.pi * f).complex))[:, 0] * 100.0
    statics = pam.static_analysis(ACTIVE)
    preload = {e: statics.force[statics.elements.index(e)] for e in ("m1_z", "m2_z", "m3_z",
                                                                     "m4_z")}
    np.testing.assert_allclose(-statics.displacement, -q, rtol=1e-10)
    ratios = {e: H[k].max() / preload[e] for k, e in enumerate(preload)}
    worst = max(ratios, key=ratios.get)
    k = list(preload).index(worst)
    assert lift.startswith(f"park-singh-active: mount lift-off: {worst} carries a dynamic force "
                           f"of {H[k].max():.4g} N (at {f[np.argmax(H[k])]:.4g} Hz) against a "
                           f"static preload of {preload[worst]:.4g} N")
    assert "3 more mounts too" in lift


def test_light_damping_is_said_once_per_system_with_the_modes():
    system = ACTIVE.replace(name="fresh")                  # modes not yet computed
    modes, messages = _caught(lambda: pam.complex_modes(system))
    light = [m for m in modes if m.kind == "body" and m.damping_ratio < 0.01]
    assert len(light) == 6 and messages == [f"fresh: {modes.plausibility()[0]}"]
    for m in light:
        assert f"{m.frequency_hz:.4g} Hz ({100 * m.damping_ratio:.2f} %)" in messages[0]
    assert _caught(lambda: pam.complex_modes(system))[1] == []       # once per system


def test_a_well_damped_small_motion_design_is_quiet():
    """Rubber of 10 % loss, a small torque: nothing to judge."""
    mounts = [pam.rubber_mount(m.name, m.location, 280e3, 280e3 * 0.1 / (2 * np.pi * 10.0))
              for m in ACTIVE.mounts]
    quiet = pam.MountingSystem(ACTIVE.body, mounts, name="quiet")
    _, messages = _caught(lambda: (pam.complex_modes(quiet), pam.harmonic_response(
        quiet, np.linspace(1.0, 50.0, 99), torque=5.0)))
    assert messages == []


@pytest.mark.parametrize("argv, words", [
    (["frf", "park-singh-active", "--xa", "m1=1.5@180"],
     "actuator m1: commands up to 1.5e+03 mm (at 1 Hz), beyond a plausible stroke of 3 mm"),
    (["control", "park-singh-active", "--rpm", "1500"],
     "actuator m1: commands up to 3.19 mm (at 50 Hz), beyond a plausible stroke of 3 mm "
     "(the converged command)"),
])
def test_the_command_line_prints_each_judgement_as_one_line(argv, words, capsys):
    assert main(argv, out=io.StringIO()) == 0
    lines = capsys.readouterr().err.splitlines()
    assert f"pt-active-mount: warning: park-singh-active: {words}" in lines
    assert all(line.startswith("pt-active-mount: warning: ") for line in lines)
