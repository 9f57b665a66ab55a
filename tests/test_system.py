"""The MIMO state space, the paper's first-order and extended forms, sign conventions."""


import re

import control
import numpy as np
import pytest
from conftest import (actuator_only_poles, expect_error, match_eigenvalues, random_system,
                      scaled_examples)
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

import pt_active_mount as pam


def element_state_count(system):
    """States the physics needs: each element's denominator order, shared with K_TA when equal."""
    return sum(len(e.denominator) - 1 for m in system.mounts for e in m.elements
                         if e is not None) + sum(len(p) for p in [actuator_only_poles(system)])


def pbh_minimal(ss):
    """Popov-Belevitch-Hautus rank test on a balanced copy: all modes controllable, observable."""
    import scipy.linalg
    _, (scale, _) = scipy.linalg.matrix_balance(ss.A, permute=False, separate=True)
    A = ss.A * scale[None, :] / scale[:, None]
    B, C = ss.B / scale[:, None], ss.C * scale[None, :]
    n = len(A)
    for value in np.linalg.eigvals(A):
        pencil = value * np.eye(n) - A
        controllable = np.linalg.svd(np.hstack([pencil, B]), compute_uv=False)
        observable = np.linalg.svd(np.vstack([pencil, C]), compute_uv=False)
        if controllable[-1] < 1e-10 * controllable[0] or observable[-1] < 1e-10 * observable[0]:
            return False
    return True


def test_signal_names_are_exactly_the_documented_ones():
    system = pam.example("park-singh-active")
    ss = pam.state_space(system)
    assert ss.input_labels == ["T", "Fx", "Fy", "Fz", "Mx", "My", "Mz", "xa_m1"]
    forces = [f"F_m{i}_{a}" for i in range(1, 5) for a in "xyz"]
    assert ss.output_labels == ["x", "y", "z", "rx", "ry", "rz"] + forces
    assert ss.state_labels == ([f"body_{d}" for d in pam.DOF_NAMES]
                               + [f"body_v{d}" for d in pam.DOF_NAMES] + ["m1_z_xi0", "m1_z_xi1"])
    # built once, handed out as a copy per call: equal, never the same object
    again = pam.state_space(system)
    assert isinstance(ss, control.StateSpace) and ss is not again
    np.testing.assert_array_equal(ss.A, again.A)


def test_names_survive_standard_tools():
    ss = pam.state_space(pam.example("park-singh-active"))
    response = control.frequency_response(ss, [10.0])
    assert response.input_labels[-1] == "xa_m1" and response.output_labels[3] == "rx"


@pytest.mark.parametrize("name", pam.example_names())
def test_paper_examples_are_minimal_and_the_three_eigen_formulations_agree(name):
    system = pam.example(name)
    ss = pam.state_space(system)
    assert ss.nstates == 12 + element_state_count(system)
    assert pbh_minimal(ss)
    poles = ss.poles()
    assert match_eigenvalues(poles, pam.complex_modes(system).eigenvalues) < 1e-12
    assert match_eigenvalues(poles, pam.core.extended_matrices(system).eigenvalues()) < 1e-9


def test_separately_realised_actuator_path_would_not_be_minimal():
    """The check above can fail: duplicating the fluid states breaks the PBH test."""
    system = pam.example("park-singh-active")
    element = system.mounts[0].z
    r = element.realisation()
    A = np.block([[r.A, np.zeros((2, 2))], [np.zeros((2, 2)), r.A]])
    B = np.block([[r.B[:, :1], np.zeros((2, 1))], [np.zeros((2, 1)), r.B[:, 1:]]])
    C = np.hstack([r.C, r.C])
    block = control.ss(A, B, C, np.zeros((1, 2)))
    assert not pbh_minimal(block)
    assert pbh_minimal(control.ss(r.A, r.B, r.C, np.zeros((1, 2))))


@settings(max_examples=scaled_examples(25), deadline=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**31 - 1), second_order=st.booleans())
@example(seed=242, second_order=True)  # every element dynamic: the body block of K_e is zero
def test_random_systems_three_formulations_agree(seed, second_order):
    system = random_system(seed, allow_high_order=not second_order)
    ss = pam.state_space(system)
    poles = ss.poles()
    assert ss.nstates == 12 + element_state_count(system)
    assert poles.real.max() < 0.0  # passive mounts on a rigid body: asymptotically stable
    assert match_eigenvalues(poles, pam.complex_modes(system).eigenvalues) < 1e-9
    if second_order:
        extended = pam.core.extended_matrices(system).eigenvalues()
        assert match_eigenvalues(poles, np.concatenate([extended, actuator_only_poles(system)])) \
            < 1e-8


def test_zero_frequency_gain_is_the_static_solution():
    system = pam.example("park-singh-active")
    gain = pam.state_space(system).dcgain()
    static = np.linalg.solve(system.static_stiffness(), system.input_matrix())
    # entries that vanish by symmetry are round-off either way: judged against the scale
    np.testing.assert_allclose(gain[:6, :7], static, rtol=1e-10, atol=1e-12 * np.abs(static).max())


def test_static_sag_sign_convention():
    """A weight on four symmetric rubber mounts sinks the body and compresses every mount."""
    mounts = [pam.rubber_mount(f"m{i}", (x, y, 0.0), k_a=2e5, c_a=10.0)
              for i, (x, y) in enumerate([(0.3, 0.2), (0.3, -0.2), (-0.3, 0.2), (-0.3, -0.2)])]
    system = pam.MountingSystem(pam.RigidBody(100.0, np.diag([2.0, 3.0, 3.5])), mounts)
    gain = pam.state_space(system).dcgain()
    weight = 100.0 * 9.80665
    fz = system.input_names.index("Fz")
    response = gain[:, fz] * -weight
    np.testing.assert_allclose(response[2], -weight / (4 * 2e5))
    np.testing.assert_allclose(response[[0, 1, 3, 4, 5]], 0.0, atol=1e-15)
    for i in range(4):
        np.testing.assert_allclose(response[system.output_names.index(f"F_m{i}_z")], weight / 4)


def test_actuator_force_sign_convention():
    """F_T = K_TP c + K_TA x_A and the body receives +F_T along the principal axis."""
    system = pam.example("park-singh-active")
    element = system.mounts[0].z
    gain = pam.state_space(system).dcgain()
    xa = system.input_names.index("xa_m1")
    G = system.mounts[0].kinematics()[2]
    q = np.linalg.solve(system.static_stiffness(), G * element.laplace_actuator_stiffness(0.0).real)
    np.testing.assert_allclose(gain[:6, xa], q, rtol=1e-10, atol=1e-12 * np.abs(q).max())
    compression = -G @ q
    np.testing.assert_allclose(gain[system.output_names.index("F_m1_z"), xa],
                               element.static_stiffness * compression
                               + element.laplace_actuator_stiffness(0.0).real, rtol=1e-10)
    # K_TA(0) < 0: a positive stroke pulls the engine down at mount 1 (z < 0 there)
    assert (system.mounts[0].kinematics()[2] @ q) < 0


def test_fig_9_out_of_phase_actuator_reduces_roll_and_in_phase_amplifies_it():
    system = pam.example("park-singh-active")
    s = 2j * np.pi * np.linspace(1.0, 50.0, 491)
    H = pam.state_space(system)(s)
    T, xa, rx = system.input_names.index("T"), system.input_names.index("xa_m1"), 3
    passive = np.abs(100.0 * H[rx, T])
    out_of_phase = np.abs(100.0 * H[rx, T] + 1.5e-3 * np.exp(1j * np.pi) * H[rx, xa])
    in_phase = np.abs(100.0 * H[rx, T] + 1.0e-3 * H[rx, xa])
    assert np.mean(out_of_phase < passive) > 0.7
    assert np.mean(in_phase > passive) > 0.7


def rotated(system, R):
    mounts = [pam.Mount(m.name, R @ np.array(m.location), *m.elements,
                        angles_deg=pam.core.euler_angles(R @ m.rotation)) for m in system.mounts]
    J = R @ system.body.inertia_tensor @ R.T
    return pam.MountingSystem(pam.RigidBody(system.body.mass, (J + J.T) / 2), mounts,
                              crank_axis=R @ np.array(system.crank_axis), name="rotated")


@pytest.mark.parametrize("angles", [(90, 0, 0), (12, -35, 71)])
@pytest.mark.parametrize("system", [pam.example("park-singh-coupled"), random_system(5)])
def test_whole_system_rotation_leaves_the_modes_unchanged(system, angles):
    R = pam.core.rotation_matrix(angles)
    before, after = pam.complex_modes(system), pam.complex_modes(rotated(system, R))
    np.testing.assert_allclose(after.frequencies_hz, before.frequencies_hz, rtol=1e-10)
    np.testing.assert_allclose(after.damping_ratios, before.damping_ratios, rtol=1e-8)


def test_extended_matrices_have_the_structure_of_eq_27():
    system = pam.example("park-singh-active")
    ext = pam.core.extended_matrices(system)
    assert ext.coordinates == pam.DOF_NAMES + ("f_m1_z",)
    G = system.mounts[0].kinematics()[2]
    np.testing.assert_allclose(ext.K[:6, 6], -G)
    np.testing.assert_allclose(ext.K[6, :6], 4123e-6 * 2590.0 * G + 127.4e3 * 8.18e-4 * G)
    np.testing.assert_allclose(ext.M[6, 6], 2.12e-7)
    A, B = ext.duncan_form()
    np.testing.assert_allclose(A[:7, :7], ext.M)
    np.testing.assert_allclose(B[7:, :7], ext.K)


def test_extended_form_refuses_high_order_elements():
    base = pam.example("park-singh-passive")
    # a passive third-order element: zeros and poles interlaced on the negative real axis,
    # a zero first (5 < 20 < 40 < 150 < 300 < 1200 Hz), so its phase stays in (0, 90) deg
    zeros = 2 * np.pi * np.array([5.0, 40.0, 300.0])
    poles = 2 * np.pi * np.array([20.0, 150.0, 1200.0])
    third_order = pam.Rational(tuple(2e5 * np.poly(-zeros) / np.prod(zeros)),
                               tuple(np.poly(-poles) / np.prod(poles)))
    assert pam.passivity(third_order.numerator, third_order.denominator).passive
    system = base.replace(mounts=[pam.Mount("m1", base.mounts[0].location, x=base.mounts[0].x,
                                            y=base.mounts[0].y, z=third_order),
                                  *base.mounts[1:]])
    with pytest.raises(pam.ModelError, match="extended form of Eq. \\(27\\) needs at most 2"):
        pam.core.extended_matrices(system)
    assert pam.state_space(system).nstates == 15  # the state space takes any order


@pytest.mark.parametrize("build, message", [
    (lambda: pam.MountingSystem(pam.RigidBody(1.0, np.eye(3)),
                                [pam.Mount("a", (0, 0, 0), z=pam.Rubber(1e5))]),
     "the mounts do not restrain the bodies"),
    (lambda: pam.MountingSystem("body", []), "body = 'body': must be a RigidBody"),
    (lambda: pam.MountingSystem(pam.RigidBody(1.0, np.eye(3)), []), "at least one mount"),
    (lambda: pam.example("park-singh-active").replace(
        mounts=pam.example("park-singh-active").mounts * 2), "must be unique"),
    (lambda: pam.example("park-singh-active").replace(crank_axis=(1, 1, 0)),
     "must be a unit vector"),
    (lambda: pam.example("park-singh-active").replace(colour="red"), "unknown arguments"),
    (lambda: pam.example("nope"), "example name = 'nope': unknown"),
])
def test_bad_systems_are_rejected(build, message):
    with expect_error(message):
        build()


def test_a_numerically_rigid_element_is_named_as_such():
    """One element 1e15 times stiffer than the others is not 'unrestrained': the message says
    what is wrong."""
    passive = pam.example("park-singh-passive")
    mounts = list(passive.mounts)
    mounts[0] = pam.Mount("m1", mounts[0].location, x=mounts[0].x, y=mounts[0].y,
                          z=pam.Rubber(1e20, 30.0))
    with pytest.raises(pam.ModelError, match=r"element m1_z: K\(0\) = 1e\+20 N/m .* numerically rigid"):
        pam.MountingSystem(passive.body, mounts)


def test_a_parallel_active_element_needs_a_transfer_function_passive_path():
    table = pam.MeasuredStiffness((1.0, 50.0), k=(2.8e5, 3e5), c=(30.0, 30.0))
    with pytest.raises(pam.ModelTypeError, match="must be a transfer-function element"):
        pam.ParallelActive(table, (1e5,), (1.0,))


def test_what_a_system_keeps_cannot_be_changed_by_a_caller():
    """The cached state space, assembly and modes are read-only; a response handed out is the
    caller's own: no change of theirs alters a later result of the system."""
    system = pam.example("park-singh-active")
    f = np.linspace(1.0, 50.0, 25)
    before = pam.frf(system, f, method="state-space")
    direct = pam.frf(system, f, method="direct")
    ss = pam.state_space(system)
    for array in (ss.A, ss.B, ss.C, ss.D):
        with pytest.raises(ValueError, match="read-only"):
            array[:] *= 2
    assembly = system.assembly()
    with pytest.raises(ValueError, match="read-only"):
        assembly.mass[:] *= 2
    modes = pam.complex_modes(system)
    for array in (modes.right, modes.eigenvalues, modes[0].shape, modes[0].kinetic_energy):
        with pytest.raises(ValueError, match="read-only"):
            array[...] = 0
    response = pam.harmonic_response(system, f)
    kept = response.amplitudes.copy()
    response.amplitudes[...] = 0                      # the caller's own copy: allowed
    np.testing.assert_array_equal(pam.harmonic_response(system, f).amplitudes, kept)
    np.testing.assert_array_equal(pam.frf(system, f, method="state-space").frdata,
                                  before.frdata)
    np.testing.assert_array_equal(pam.frf(system, f, method="direct").frdata,
                                  direct.frdata)
    assert pam.complex_modes(system).frequencies_hz.tolist() == modes.frequencies_hz.tolist()


@pytest.mark.parametrize("name, guess", [
    ("rod.x.k", "did you mean 'rod_x.k' or 'rod_x.c'?"),
    ("rod.location.zz", "did you mean 'rod.location.z'"),
    ("bodyy.mass", "did you mean 'body.mass'?"),
])
def test_a_misspelt_parameter_gets_a_did_you_mean(name, guess):
    with pytest.raises(pam.ModelError, match=re.escape(guess)):
        pam.get_parameter(pam.example("transverse-rod"), name)
    with pytest.raises(pam.ModelError, match="did you mean"):
        pam.with_parameters(pam.example("transverse-rod"), {name: 1.0})


def test_with_element_replaces_one_element_and_keeps_the_original():
    system = pam.example("park-singh-passive")
    rubber = pam.Rubber("400 N/mm", "0.2 N*s/mm")
    changed = system.with_element("m2", "z", rubber)
    assert changed.mounts[1].z is rubber and system.mounts[1].z is not rubber
    assert [m.name for m in changed.mounts] == [m.name for m in system.mounts]
    static = [np.abs(pam.frf(s, [0.0], ["Fz"], ["z"]).frdata).item()
              for s in (system, changed)]
    assert static[1] < static[0]            # a stiffer mount: less static sag per newton


@pytest.mark.parametrize("mount, axis, error", [("m9", "z", "has mounts"),
                                                ("m2", "w", "must be one of")])
def test_with_element_names_what_is_wrong(mount, axis, error):
    with pytest.raises(pam.ModelError, match=error):
        pam.example("park-singh-passive").with_element(mount, axis, pam.Rubber(1e5, 10.0))


def test_with_element_keeps_an_actuator_unless_told():
    system = pam.example("park-singh-active")
    with pytest.raises(pam.ModelError, match="replace_actuator=True"):
        system.with_element("m1", "z", pam.Rubber(2e5, 100.0))
    passive = system.with_element("m1", "z", pam.Rubber(2e5, 100.0), replace_actuator=True)
    assert system.active_mounts and not passive.active_mounts


@pytest.mark.parametrize("base_motion", [False, True])
def test_setting_any_attribute_of_a_state_space_changes_no_later_result(base_motion):
    """dt, name, the signal names: each set on the state space handed out; the next one,
    and the state-space frequency response, are as before (dt = 1e-3 once turned every
    later state-space response of the system into a discrete one's)."""
    system = pam.example("park-singh-active").replace(name="fresh-attributes")
    f = np.linspace(1.0, 50.0, 25)
    before = pam.frf(system, f, method="state-space").frdata.copy()
    ss = pam.state_space(system, base_motion=base_motion)
    reference = (ss.dt, ss.name, list(ss.input_labels), list(ss.output_labels),
                 list(ss.state_labels))
    ss.dt = 1e-3
    ss.name = "changed"
    ss.input_labels = [f"u{k}" for k in range(ss.ninputs)]
    ss.output_labels = [f"y{k}" for k in range(ss.noutputs)]
    ss.state_labels = [f"q{k}" for k in range(ss.nstates)]
    again = pam.state_space(system, base_motion=base_motion)
    assert (again.dt, again.name, list(again.input_labels), list(again.output_labels),
            list(again.state_labels)) == reference
    np.testing.assert_array_equal(pam.frf(system, f, method="state-space").frdata, before)


def _kept_objects(system):
    """Every object a system keeps and hands out as it is (not as a copy)."""
    from pt_active_mount.formulations.first_order import first_order_form
    modes = pam.complex_modes(system)
    return {"assembly": system.assembly(), "complex_modes": modes, "mode": modes[0],
            "first_order_form": first_order_form(system), "held": system.held(),
            "element_slots": system.element_slots()[0]}


def _attribute_names(value):
    import dataclasses
    names = set(getattr(value, "__dict__", {}))
    if dataclasses.is_dataclass(value):
        names |= {f.name for f in dataclasses.fields(value)}
    return sorted(names | set(getattr(value, "_fields", ())))


def test_no_attribute_of_any_kept_object_can_be_set_and_later_results_stay():
    """Each object a system keeps (its assembly, modes, first-order form, held system,
    slots): setting or deleting any of its attributes is refused, its arrays are read-only,
    and the modes and the frequency response afterwards are those from before."""
    system = pam.example("park-singh-active").replace(name="fresh-kept-objects")
    f = np.linspace(1.0, 50.0, 25)
    before = (pam.frf(system, f).frdata.copy(), pam.complex_modes(system).frequencies_hz)
    tried = 0
    for where, value in _kept_objects(system).items():
        names = _attribute_names(value)
        assert names, where
        for name in names:
            with pytest.raises((AttributeError, TypeError)):
                setattr(value, name, None)
            with pytest.raises((AttributeError, TypeError)):
                delattr(value, name)
            item = getattr(value, name)
            if isinstance(item, np.ndarray):
                assert not item.flags.writeable, f"{where}.{name}"
            tried += 1
    assert tried > 30
    np.testing.assert_array_equal(pam.frf(system, f).frdata, before[0])
    np.testing.assert_array_equal(pam.complex_modes(system).frequencies_hz, before[1])
