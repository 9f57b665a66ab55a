"""Nonlinear statics and load cases (pt_active_mount.analyses.load_cases, elements.static_curves,
io.load_case_file): linear limit, hand solutions, finite differences, linearised models."""

import dataclasses
import re

import numpy as np
import pytest

import pt_active_mount as pam
from pt_active_mount.io.measurements import parse_amplitude_tables
from pt_active_mount.analyses.statics import _STANDARD_GRAVITY
from pt_active_mount.analyses.load_cases import _RESIDUAL_TOLERANCE

PASSIVE = pam.example("park-singh-passive")
CASES = [pam.LoadCase("curb"), pam.LoadCase("bump", (0.0, 0.0, -3.0)),
         pam.LoadCase("WOT", torque=300.0, gear_ratio=3.5, acceleration_g=(0.4, 0.0, 0.0)),
         pam.LoadCase("braking", acceleration_g=(-0.9, 0.0, 0.0), force=(0.0, 200.0, 0.0),
                      moment=(10.0, 0.0, -20.0))]


def _linear_curves(system):
    return {s.label: pam.SnubberCurve(s.element.static_stiffness) for s in system.element_slots()}


@pytest.mark.parametrize("system", [pam.example(n) for n in pam.example_names()],
                         ids=lambda s: s.name)
def test_linear_curves_give_the_linear_statics_exactly(system):
    for curves in (None, _linear_curves(system)):
        study = pam.solve_load_cases(system, CASES, curves)
        for case, result in zip(CASES, study.results):
            torque = case.torque * (case.gear_ratio or 1.0)
            g = _STANDARD_GRAVITY
            linear = pam.static_analysis(
                system, gravity=tuple(g * (np.array(case.gravity_g) - case.acceleration_g)),
                torque=torque, force=case.force, moment=case.moment)
            np.testing.assert_allclose(result.displacement, linear.displacement, rtol=1e-12,
                                       atol=1e-15)
            np.testing.assert_allclose(result.force, linear.force, rtol=1e-12, atol=1e-9)
            assert result.residual < _RESIDUAL_TOLERANCE and not result.contact.any()


def test_equilibrium_residuals_are_below_1e_9_of_the_load():
    curves = {f"m{i}_z": pam.SnubberCurve(280e3, 0.6e-3, 1e-3, 3e6) for i in range(1, 5)}
    curves["m1_y"] = pam.ForceDeflectionTable((-0.01, -0.002, 0.0, 0.002, 0.01),
                                              (-9000.0, -250.0, 0.0, 250.0, 9000.0))
    study = pam.solve_load_cases(PASSIVE, CASES, curves)
    G = PASSIVE.element_kinematics()
    for result in study.results:
        residual = result.load + G.T @ result.force  # recomputed from the reported forces
        assert np.linalg.norm(residual) <= 1e-9 * np.linalg.norm(result.load)


def test_a_snubber_case_against_a_hand_solution():
    """Four equal vertical mounts, a vertical load: each carries W/4 on k, then k + k_s."""
    k, gap, ks = 280e3, 0.5e-3, 2e6
    curves = {f"m{i}_z": pam.SnubberCurve(k, gap, float("inf"), ks) for i in range(1, 5)}
    for g, contact in ((0.5, False), (1.0, True), (3.0, True)):
        result = pam.solve_load_cases(PASSIVE, [pam.LoadCase("w", (0, 0, -g))], curves).results[0]
        share = PASSIVE.body.mass * _STANDARD_GRAVITY * g / 4
        c = share / k if share <= k * gap else (share + ks * gap) / (k + ks)
        np.testing.assert_allclose(-result.displacement[2], c, rtol=1e-12)
        z = [result.contact[result.elements.index(f"m{i}_z")] for i in range(1, 5)]
        assert all(hit == contact for hit in z)
        np.testing.assert_allclose(result.tangent_rate[result.elements.index("m1_z")],
                                   k + ks if contact else k)


def test_the_tangent_stiffness_is_the_derivative_of_the_restoring_force():
    curves = {"m1_z": pam.SnubberCurve(280e3, 0.4e-3, 1e-3, 3e6),
              "m2_z": pam.ForceDeflectionTable((-0.01, 0.0, 0.003, 0.01),
                                               (-2000.0, 0.0, 1500.0, 9000.0))}
    result = pam.solve_load_cases(PASSIVE, [CASES[2]], curves).results[0]
    G = PASSIVE.element_kinematics()
    element_curves = [curves.get(label) for label in result.elements]
    statics = np.array([s.element.static_stiffness for s in PASSIVE.element_slots()])

    def restoring(q):  # minus the mounts' generalised force on the body
        c = -G @ q
        F = np.array([cv.force(cj) if cv is not None else k * cj
                      for cv, cj, k in zip(element_curves, c, statics)])
        return -(G.T @ F)
    h = 1e-9
    numeric = np.column_stack([(restoring(result.displacement + h * e)
                                - restoring(result.displacement - h * e)) / (2 * h)
                               for e in np.eye(6)])
    np.testing.assert_allclose(result.tangent_stiffness, numeric, rtol=1e-5, atol=1e-3)
    # the linearised dynamic model carries the same static stiffness
    np.testing.assert_allclose(result.system.static_stiffness(), result.tangent_stiffness,
                               rtol=1e-12, atol=1e-6)


def test_each_case_has_its_own_modes():
    curves = {f"m{i}_z": pam.SnubberCurve(280e3, 0.5e-3, 1e-3, 2e6) for i in range(1, 5)}
    study = pam.solve_load_cases(PASSIVE, CASES[:2], curves)
    free = np.sort(pam.real_modes(PASSIVE).frequencies_hz)
    stiff = study["bump"].body_modes_hz()
    assert stiff.max() > free.max()  # the snubbers stiffen the bounce and pitch modes
    np.testing.assert_allclose(np.sort(pam.real_modes(study["bump"].system).frequencies_hz),
                               np.sort(np.sqrt(np.linalg.eigvals(np.linalg.solve(
                                   PASSIVE.mass_matrix(), study["bump"].tangent_stiffness))
                                   .real) / (2 * np.pi)), rtol=1e-9)
    assert "body modes [Hz]" in study.table() and study.as_dict()["cases"][0]["case"] == "curb"


CASE_FILE = '''
[curves.m1_z]
type = "snubber"
rate = "280 N/mm"
gap_compression = "0.5 mm"
snubber_rate = "2000 N/mm"

[curves.m2_z]
type = "table"
deflection = ["-4 mm", "0 mm", "4 mm"]
force = ["-1.2 kN", "0 N", "1.2 kN"]

[[case]]
name = "curb"

[[case]]
name = "WOT"
torque = "300 N*m"
gear_ratio = 3.5
acceleration_g = [0.3, 0, 0]
'''


def test_a_load_case_file_reads_to_the_same_objects():
    file = pam.parse_load_cases(CASE_FILE)
    assert file.cases == (pam.LoadCase("curb"), pam.LoadCase("WOT", torque=300.0,
                                                             gear_ratio=3.5,
                                                             acceleration_g=(0.3, 0.0, 0.0)))
    assert file.curves == {"m1_z": pam.SnubberCurve(280e3, 5e-4, float("inf"), 2e6),
                           "m2_z": pam.ForceDeflectionTable((-4e-3, 0.0, 4e-3),
                                                            (-1200.0, 0.0, 1200.0))}


@pytest.mark.parametrize("text, message", [
    ("[[case]]\n", "missing key(s) ['name']"),
    ("", "missing key(s) ['case']"),
    ("[[case]]\nname = 'a'\ntorque = '3 N'\n", "has dimension"),
    ("[[case]]\nname = 'a'\ngravity_g = [0, -1]\n", "must be a list of 3 values"),
    ("[[case]]\nname = 'a'\nspeed = 3\n", "unknown key(s) ['speed']"),
    ("[curves.m1_z]\ntype = 'spring'\n[[case]]\nname = 'a'\n", "type = \"snubber\" or \"table\""),
    ("[curves.m1_z]\ntype = 'snubber'\nrate = -1\n[[case]]\nname = 'a'\n", "must be > 0"),
    ("[curves.m1_z]\ntype = 'table'\ndeflection = [0, 1]\nforce = [1, 2]\n[[case]]\nname = 'a'\n",
     "must be 0 at zero deflection"),
    ("[[case]\n", "not valid TOML"),
])
def test_bad_load_case_files(text, message):
    with pytest.raises(pam.SystemFileError, match=re.escape(message)):
        pam.parse_load_cases(text)


@pytest.mark.parametrize("call, kind, message", [
    (lambda: pam.solve_load_cases(PASSIVE, []), pam.ModelTypeError, "non-empty sequence"),
    (lambda: pam.solve_load_cases(PASSIVE, [pam.LoadCase("a"), pam.LoadCase("a")]),
     pam.ModelError, "must be unique"),
    (lambda: pam.solve_load_cases(PASSIVE, CASES, {"m9_z": pam.SnubberCurve(1e5)}),
     pam.ModelError, "curves['m9_z']: no such element"),
    (lambda: pam.solve_load_cases(PASSIVE, CASES, {"m1_z": 1e5}), pam.ModelTypeError,
     "must be a SnubberCurve or ForceDeflectionTable"),
    (lambda: pam.LoadCase(""), pam.ModelTypeError, "must be a non-empty string"),
    (lambda: pam.LoadCase("a", gear_ratio=0.0), pam.ModelError, "gear_ratio = 0.0: must be > 0"),
    (lambda: pam.SnubberCurve(0.0), pam.ModelError, "rate = 0.0: must be > 0"),
    (lambda: pam.ForceDeflectionTable((0.0, 1.0), (0.0, -1.0)), pam.ModelError,
     "must increase"),
])
def test_bad_load_case_requests(call, kind, message):
    with pytest.raises(kind, match=re.escape(message)):
        call()


def test_each_case_sets_the_amplitude_and_preload_of_amplitude_tables():
    text = "frequency [Hz], amplitude [mm], preload [N], k [N/mm], c [N*s/m]\n" + "".join(
        f"{f}, {a}, {p}, {k + dk}, 300\n" for a, p, dk in
        ((0.1, 0, 0), (0.1, 1000, 40), (1, 0, -40), (1, 1000, 0)) for f, k in ((0.5, 280), (60, 300)))
    element = parse_amplitude_tables(text, amplitude=1e-4, preload=0.0)
    element = dataclasses.replace(element, tables=tuple(
        dataclasses.replace(t, static_stiffness=2.8e5) for t in element.tables))
    mounts = [pam.Mount(m.name, m.location, x=m.x, y=m.y, z=element) for m in PASSIVE.mounts]
    system = PASSIVE.replace(mounts=mounts)
    result = pam.solve_load_cases(system, [pam.LoadCase("curb", amplitude=0.55e-3)]).results[0]
    z = result.system.mounts[0].z
    force = result.force[result.elements.index("m1_z")]
    assert z.amplitude == 0.55e-3 and z.preload == pytest.approx(force)
    assert pam.parse_load_cases('[[case]]\nname = "a"\namplitude = "0.5 mm"\n').cases[0] \
        .amplitude == 5e-4


def test_a_stiffened_amplitude_table_is_scaled_as_a_whole():
    element = parse_amplitude_tables(
        "frequency [Hz], k [N/mm], c [N*s/m]\n# amplitude = 0.1 mm\n0.5, 280, 300\n60, 300, 250\n"
        "# amplitude = 1 mm\n0.5, 240, 400\n60, 260, 350\n", amplitude=5e-4)
    element = dataclasses.replace(element, tables=tuple(
        dataclasses.replace(t, static_stiffness=s) for t, s in zip(element.tables, (2.8e5, 2.4e5))))
    mounts = [pam.Mount(m.name, m.location, x=m.x, y=m.y, z=element) for m in PASSIVE.mounts]
    system = PASSIVE.replace(mounts=mounts)
    curves = {f"m{i}_z": pam.SnubberCurve(2.6e5, 0.2e-3, float("inf"), 1e6) for i in range(1, 5)}
    result = pam.solve_load_cases(system, [pam.LoadCase("curb")], curves).results[0]
    z = result.system.mounts[0].z
    rate = result.tangent_rate[result.elements.index("m1_z")]
    np.testing.assert_allclose(z.static_stiffness, rate, rtol=1e-12)
    np.testing.assert_allclose(result.system.static_stiffness(), result.tangent_stiffness,
                               rtol=1e-12, atol=1e-6)
