"""Frequency responses: three methods, analytic limits, reciprocity, decoupling, base loads."""


import re

import control
import numpy as np
import pytest
from conftest import expect_error, random_system, response_difference, scaled_examples
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import pt_active_mount as pam
from pt_active_mount.core.signals import roundoff_scale, signal_unit, without_roundoff
from pt_active_mount.analyses.methods import _BASE_LOAD_NAMES, _GROUND_INPUTS
from pt_active_mount.analyses.methods import _METHODS as METHODS

F_HZ = np.linspace(0.0, 60.0, 241)


def all_methods(system, f_hz=F_HZ):
    return {m: np.asarray(pam.frf(system, f_hz, method=m).frdata)
            for m in METHODS}


@pytest.mark.parametrize("name", pam.example_names())
def test_three_methods_agree_on_the_paper_examples(name):
    system = pam.example(name)
    r = all_methods(system)
    assert response_difference(system, r["modal"], r["direct"]) < 1e-10
    assert response_difference(system, r["state-space"], r["direct"]) < 1e-10


@settings(max_examples=scaled_examples(15), deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**31 - 1))
def test_three_methods_agree_on_random_systems(seed):
    system = random_system(seed).replace(points={"sensor": (0.4, -0.2, 0.3)})
    r = all_methods(system, np.linspace(0.0, 80.0, 161))
    assert response_difference(system, r["modal"], r["direct"]) < 1e-9
    # python-control's evaluation (slycot tb05ad, unbalanced) is the least accurate of the
    # three: up to ~6e-9 seen on random systems
    assert response_difference(system, r["state-space"], r["direct"]) < 1e-8


def test_frequency_response_data_works_with_python_control():
    system = pam.example("park-singh-active")
    frd = pam.frf(system, F_HZ[1:], inputs=["T", "xa_m1"], outputs=["rx", "F_m1_z"])
    assert isinstance(frd, control.FrequencyResponseData)
    assert frd.input_labels == ["T", "xa_m1"] and frd.output_labels == ["rx", "F_m1_z"]
    np.testing.assert_allclose(frd.omega, 2 * np.pi * F_HZ[1:])
    reference = control.frequency_response(pam.state_space(system)[["rx"], ["T"]], frd.omega)
    np.testing.assert_allclose(frd.frdata[0, 0], reference.frdata[0, 0], rtol=1e-9)
    import matplotlib.pyplot as plt
    control.bode_plot(frd)
    plt.close("all")


def test_zero_frequency_equals_the_static_solution():
    system = pam.example("park-singh-coupled")
    frd = pam.frf(system, [0.0], outputs=list(pam.DOF_NAMES))
    static = np.linalg.solve(system.static_stiffness(), system.input_matrix())
    np.testing.assert_allclose(frd.frdata[:, :7, 0], static, rtol=1e-10,
                               atol=1e-14 * np.abs(static).max())


@pytest.mark.parametrize("system", [pam.example("park-singh-coupled"), random_system(7)],
                         ids=["coupled", "random"])
@pytest.mark.parametrize("method", METHODS)
def test_force_to_displacement_response_is_reciprocal(system, method):
    inputs = ["Fx", "Fy", "Fz", "Mx", "My", "Mz"]
    H = np.asarray(pam.frf(system, [3.0, 17.0, 45.0], inputs=inputs,
                           outputs=list(pam.DOF_NAMES), method=method).frdata)
    for k in range(H.shape[2]):
        np.testing.assert_allclose(H[:, :, k], H[:, :, k].T, rtol=1e-8,
                                   atol=1e-9 * np.abs(H[:, :, k]).max())


def test_decoupled_layout_torque_moves_only_z_rx_ry():
    system = pam.example("park-singh-decoupled")
    f = np.linspace(1.0, 50.0, 99)
    for actuators in (None, {"m1": (1.5e-3, 180.0)}):
        response = pam.harmonic_response(system, f, commands=actuators, method="direct")
        roll = response.magnitude("rx").max()
        for dof in ("x", "y", "rz"):
            assert response.magnitude(dof).max() <= 1e-14 * roll, dof
    passive = pam.harmonic_response(system, f)
    active = pam.harmonic_response(system, f, commands={"m1": (1.5e-3, 180.0)})
    assert passive.magnitude("z").max() < 1e-12 * passive.magnitude("rx").max()
    assert active.magnitude("z").max() > 1e-3 * active.magnitude("rx").max()
    assert active.magnitude("ry").max() > 1e-3 * active.magnitude("rx").max()


def test_fig_9_actuator_phase_effect_on_roll():
    system = pam.example("park-singh-active")
    f = np.linspace(1.0, 50.0, 491)
    off = pam.harmonic_response(system, f).magnitude("rx")
    out_of_phase = pam.harmonic_response(system, f, commands={"m1": (1.5e-3, 180.0)})
    in_phase = pam.harmonic_response(system, f, commands={"m1": (1.0e-3, 0.0)})
    assert np.mean(out_of_phase.magnitude("rx") < off) > 0.7
    assert np.mean(in_phase.magnitude("rx") > off) > 0.7


def test_harmonic_response_is_the_superposition():
    system = pam.example("park-singh-active")
    f = np.array([4.0, 12.0, 33.0])
    frd = np.asarray(pam.frf(system, f, inputs=["T", "xa_m1"]).frdata)
    response = pam.harmonic_response(system, f, torque=80.0, commands={"m1": (1e-3, 45.0)})
    expected = 80.0 * frd[:, 0] + 1e-3 * np.exp(1j * np.pi / 4) * frd[:, 1]
    np.testing.assert_allclose(response.amplitudes, expected, rtol=1e-12)
    np.testing.assert_allclose(response.phase_deg("rx"), np.mod(np.degrees(np.angle(expected[3])), 360))


@pytest.mark.parametrize("system", [pam.example("park-singh-active"), random_system(9)],
                         ids=["active", "random"])
def test_base_load_balances_the_body_momentum(system):
    """Newton: load into the base = applied load + omega^2 M q (actuator forces are internal)."""
    f = np.array([0.0, 7.0, 26.0])
    actuators = {m: (1e-3, 30.0) for m in system.active_mounts}
    response = pam.harmonic_response(system, f, torque=100.0, commands=actuators)
    q = np.array([response[d] for d in pam.DOF_NAMES])
    applied = system.input_matrix()[:, :1] * 100.0
    omega = 2 * np.pi * f
    expected = applied + omega**2 * (system.mass_matrix() @ q)
    np.testing.assert_allclose(response.base_load(), expected, rtol=1e-9,
                               atol=1e-9 * np.abs(expected).max())


def test_transmissibility_and_global_mount_forces():
    system = pam.example("park-singh-passive")
    frd = pam.transmissibility(system, [0.0, 10.0], inputs=["Fz", "T"])
    assert frd.output_labels == list(_BASE_LOAD_NAMES)
    np.testing.assert_allclose(frd.frdata[:, 0, 0], [0, 0, 1, 0, 0, 0], atol=1e-12)
    np.testing.assert_allclose(frd.frdata[:, 1, 0], [0, 0, 0, 1, 0, 0], atol=1e-12)
    tilted = pam.example("park-singh-coupled")
    response = pam.harmonic_response(tilted, [10.0])
    local = response.mount_forces()["m1"]
    world = response.mount_forces(frame="global")["m1"]
    np.testing.assert_allclose(world, tilted.mounts[0].rotation @ local)
    np.testing.assert_allclose(np.linalg.norm(world), np.linalg.norm(local))


def test_point_displacement_is_eq_16():
    system = pam.example("park-singh-active").replace(points={"p": (0.5, 0.1, 0.2)})
    response = pam.harmonic_response(system, [8.0, 30.0], method="direct")
    q = np.array([response[d] for d in pam.DOF_NAMES])
    expected = pam.core.point_displacement_matrix((0.5, 0.1, 0.2)) @ q
    np.testing.assert_allclose([response["x_p"], response["y_p"], response["z_p"]], expected,
                               rtol=1e-12)
    assert pam.state_space(system).output_labels[-3:] == ["x_p", "y_p", "z_p"]


def tabulated(system, f_hz, form):
    """The system with every element replaced by a measured table sampled from its TF."""
    mounts = []
    w = 2 * np.pi * np.asarray(f_hz)
    for mount in system.mounts:
        elements = {}
        for axis, element in zip(pam.AXES, mount.elements):
            if element is None or element.is_active:
                elements[axis] = element
                continue
            K = element.laplace_stiffness(1j * w)
            if form == "kc":
                table = pam.MeasuredStiffness(tuple(f_hz), k=tuple(K.real),
                                              c=tuple(K.imag / w))
            else:
                table = pam.MeasuredStiffness(tuple(f_hz), magnitude=tuple(np.abs(K)),
                                              loss_angle_deg=tuple(np.degrees(np.angle(K))))
            elements[axis] = table
        mounts.append(pam.Mount(mount.name, mount.location, angles_deg=mount.angles_deg,
                                **elements))
    return system.replace(mounts=mounts)


@pytest.mark.parametrize("form", ["kc", "magnitude"])
def test_method_i_with_tables_sampled_from_tfs_equals_method_ii(form):
    system = pam.example("park-singh-decoupled")
    f = np.linspace(1.0, 50.0, 50)
    table_system = tabulated(system, f, form)
    direct = np.asarray(pam.frf(table_system, f, method="direct").frdata)
    modal = np.asarray(pam.frf(system, f, method="modal").frdata)
    assert response_difference(system, direct, modal) < 1e-10
    with pytest.raises(pam.ModelError, match="frequency 60 Hz is outside the measured table"):
        pam.frf(table_system, [60.0], method="direct")
    for method in ("modal", "state-space"):
        with pytest.raises(pam.ModelError, match=f"method='{method}' needs transfer-function"):
            pam.frf(table_system, f, method=method)


def test_structural_damping_matches_an_equivalent_viscous_element_at_one_frequency():
    system = pam.example("park-singh-passive")
    f0 = 13.0
    w0 = 2 * np.pi * f0
    mounts = [pam.Mount(m.name, m.location,
                        *[pam.StructuralDamping(e.k, e.c * w0 / e.k) for e in m.elements])
              for m in system.mounts]
    structural = system.replace(mounts=mounts)
    a = pam.frf(structural, [f0], method="direct").frdata
    b = pam.frf(system, [f0], method="direct").frdata
    np.testing.assert_allclose(a, b, rtol=1e-12)
    with pytest.raises(pam.ModelError, match="needs transfer-function elements"):
        pam.complex_modes(structural)


def test_measured_table_extrapolation_holds_the_end_values():
    table = pam.MeasuredStiffness((1.0, 10.0), k=(1e5, 2e5), c=(100.0, 50.0), extrapolate=True)
    w = 2 * np.pi * np.array([0.5, 20.0])
    np.testing.assert_allclose(table.laplace_stiffness(1j * w),
                               [1e5 + 1j * 2 * np.pi * 1.0 * 100.0,
                                2e5 + 1j * 2 * np.pi * 10.0 * 50.0])


@pytest.mark.parametrize("call, message", [
    (lambda s: pam.frf(s, [1.0], method="exact"), "method = 'exact': must be one"),
    (lambda s: pam.frf(s, [1.0], inputs=["Tq"]), "inputs ['Tq']: unknown"),
    (lambda s: pam.frf(s, [1.0], outputs=["theta"]), "outputs ['theta']: unknown"),
    (lambda s: pam.frf(s, [-1.0]), "f_hz contains -1.0"),
    (lambda s: pam.frf(s, [np.nan]), "must be finite and >= 0 Hz"),
    (lambda s: pam.frf(s, []), "non-empty 1-D array"),
    (lambda s: pam.frf(s, [[1.0, 2.0]]), "non-empty 1-D array"),
    (lambda s: pam.frf(s, "10 Hz"), "f_hz = '10 Hz'"),
    (lambda s: pam.harmonic_response(s, [1.0], commands={"m2": (1e-3, 0.0)}),
     "commands['m2']: not an active mount"),
    (lambda s: pam.harmonic_response(s, [1.0], commands={"m1": 1e-3}), "(amplitude, phase_deg)"),
    (lambda s: pam.harmonic_response(s, [1.0], commands={"m1": (-1e-3, 0.0)}), "must be >= 0"),
    (lambda s: pam.harmonic_response(s, [1.0], torque=float("inf")), "torque = inf"),
    (lambda s: pam.harmonic_response(s, [1.0])["phi"], "output 'phi': unknown"),
])
def test_bad_requests_are_rejected(call, message):
    with expect_error(message):
        call(pam.example("park-singh-active"))


@pytest.mark.parametrize("kwargs, message", [
    (dict(f_hz=(1.0,), k=(1.0,), c=(1.0,)), "at least two points"),
    (dict(f_hz=(2.0, 1.0), k=(1.0, 1.0), c=(1.0, 1.0)), "strictly increasing"),
    (dict(f_hz=(1.0, 1.0), k=(1.0, 1.0), c=(1.0, 1.0)), "no duplicates"),
    (dict(f_hz=(1.0, 2.0), k=(1.0, 1.0)), "c is missing"),
    (dict(f_hz=(1.0, 2.0), k=(1.0, 1.0), c=(1.0, 1.0), magnitude=(1.0, 1.0)),
     "exactly one of the two forms"),
    (dict(f_hz=(1.0, 2.0), magnitude=(1.0, -1.0), loss_angle_deg=(1.0, 1.0)),
     "|K| must be >= 0"),
    (dict(f_hz=(1.0, 2.0), k=(1.0, 1.0, 1.0), c=(1.0, 1.0)), "has 3 values for 2"),
    (dict(f_hz=(1.0, 2.0), magnitude=(1.0, 1.0), loss_angle_deg=(10.0, 185.0)),
     "must be in (-180, 180]"),
    (dict(f_hz=(1.0, 2.0), k=(1.0, 1.0), c=(1.0, 1.0), static_stiffness=0.0),
     "static_stiffness = 0.0: must be > 0"),
])
def test_bad_tables_are_rejected(kwargs, message):
    with expect_error(message):
        pam.MeasuredStiffness(**kwargs)


def test_table_without_static_rate_has_no_static_stiffness():
    system = tabulated(pam.example("park-singh-passive"), np.linspace(1, 50, 10), "kc")
    with pytest.raises(pam.ModelError, match="measured table without static_stiffness"):
        system.static_stiffness()


@pytest.mark.parametrize("seed", range(4))
def test_symmetric_solver_against_lapack_with_and_without_pivoting(seed):
    """The vectorised LDL^T solve of Method I against numpy's LAPACK solve, also where a
    leading pivot vanishes (those matrices must fall back to partial pivoting)."""
    rng = np.random.default_rng(seed)
    P = 200
    A = rng.standard_normal((P, 6, 6)) + 1j * rng.standard_normal((P, 6, 6))
    Z = A + np.swapaxes(A, 1, 2)
    Z[:10, 0, 0] = 0.0                      # a zero first pivot: LDL^T without pivoting fails
    Z[10:20, 1, 1] = Z[10:20, 1, 0] ** 2 / Z[10:20, 0, 0]  # a zero second pivot
    B = rng.standard_normal((P, 6, 3)) + 1j * rng.standard_normal((P, 6, 3))
    x = pam.core.symmetric_solve(np.moveaxis(Z, 0, 2), np.moveaxis(B, 0, 2))
    np.testing.assert_allclose(np.moveaxis(x, 2, 0), np.linalg.solve(Z, B), rtol=1e-9, atol=1e-9)
    # the inverse from the same factorisation (Method I with more loads than coordinates)
    H = pam.core.symmetric_inverse(np.moveaxis(Z, 0, 2))
    np.testing.assert_allclose(np.moveaxis(H, 2, 0), np.linalg.inv(Z), rtol=1e-9, atol=1e-9)
    np.testing.assert_array_equal(H, np.swapaxes(H, 0, 1))


@pytest.mark.parametrize("inputs", [None, ["T", "Fz"], ["xb_z", "T", "Fx", "Fy", "Fz", "Mx",
                                                        "My", "Mz", "xa_m1", "xb_m2_x"]],
                         ids=["all-8-inverse", "2-solve", "10-with-base-inverse"])
def test_method_i_by_inverse_and_by_solve_agree(inputs):
    """More load columns than coordinates take the inverse; fewer the solve: the same numbers."""
    system = pam.example("park-singh-active")
    f = np.linspace(0.0, 80.0, 161)
    direct = pam.frf(system, f, inputs, method="direct").frdata
    modal = pam.frf(system, f, inputs, method="modal").frdata
    assert response_difference(system, direct, modal) < 1e-10
    one_by_one = np.concatenate([pam.frf(system, f, [u], method="direct").frdata
                                 for u in (inputs or system.input_names)], axis=1)
    assert response_difference(system, direct, one_by_one) < 1e-12


def _undamped_system():
    body = pam.RigidBody(100.0, [[2.0, 0, 0], [0, 3.0, 0], [0, 0, 4.0]])
    mounts = [pam.Mount(f"m{i}", (x, y, -0.1), x=pam.Rubber(1e5), y=pam.Rubber(1e5),
                        z=pam.Rubber(3e5))
              for i, (x, y) in enumerate([(0.3, -0.2), (0.3, 0.2), (-0.3, -0.2), (-0.3, 0.2)], 1)]
    return pam.MountingSystem(body, mounts, name="undamped")


@pytest.mark.parametrize("method", METHODS)
def test_a_frequency_at_an_undamped_resonance_is_refused(method):
    """An undamped system evaluated exactly at a natural frequency has no finite response:
    the error names the mode instead of returning 1e16."""
    system = _undamped_system()
    mode = pam.complex_modes(system)[2]
    assert mode.damping_ratio < 1e-12      # zero to the eigensolver's round-off
    with pytest.raises(pam.ModelError, match=r"mode 3 .* is undamped"):
        pam.frf(system, [1.0, mode.frequency_hz], method=method)
    frd = pam.frf(system, [1.0, 1.001 * mode.frequency_hz], method=method)
    assert np.all(np.isfinite(frd.frdata))


def test_an_unstable_system_has_no_steady_state():
    """Negative damping makes modes grow: harmonic responses and actuator designs say so."""
    system = pam.example("park-singh-passive")
    negative = pam.Rational([-300.0, 280e3], [1.0], allow_active=True)  # k - 300 s
    mounts = [m if m.name != "m1" else pam.Mount("m1", m.location, x=m.x, y=m.y, z=negative)
              for m in system.mounts]
    unstable = system.replace(mounts=mounts, name="unstable")
    growing = [m for m in pam.complex_modes(unstable) if m.eigenvalue.real > 0]
    assert growing
    with pytest.raises(pam.ModelError, match="is unstable: mode"):
        pam.harmonic_response(unstable, [5.0, 20.0])
    formal = pam.harmonic_response(unstable, [5.0, 20.0], allow_unstable=True)
    direct = pam.frf(unstable, [5.0, 20.0], inputs=["T"], method="direct")
    expected = 100.0 * direct.frdata[:, 0]
    units = [signal_unit(name) for name in formal.outputs]
    scale = {u: max(np.abs(w).max() for w, v in zip(expected, units) if v == u) for u in units}
    for row, want, unit in zip(formal.amplitudes, expected, units):  # round-off: per unit
        np.testing.assert_allclose(row, want, rtol=1e-9, atol=1e-12 * scale[unit])


def test_zero_by_symmetry_is_reported_as_zero_not_as_round_off():
    """The decoupled layout moves only in roll: the table and JSON say 0, not 1e-17."""
    response = pam.harmonic_response(pam.example("park-singh-decoupled"), np.linspace(1, 50, 50))
    assert response.zero_outputs() == ("x", "y", "z", "ry", "rz") + tuple(
        f"F_m{i}_{a}" for i in range(1, 5) for a in "xy")
    assert np.abs(response["y"]).max() > 0  # the raw amplitude is round-off ...
    assert not response.significant("y").any()  # ... and reads as exactly 0
    table = response.table()
    assert table.count("0 (by symmetry)") == len(response.zero_outputs()) + 1 and "e-17" not in table and "e-16" not in table
    document = response.as_dict()
    assert document["zero_by_symmetry"] == list(response.zero_outputs())
    assert set(document["response"]["y"]["real"]) == {0.0}
    np.testing.assert_allclose(document["response"]["rx"]["real"], response["rx"].real)


def test_roundoff_is_measured_against_motions_of_both_units():
    outputs = ["y", "rx", "F_m1_z", "base_Mx"]
    values = np.array([[2e-17], [0.09], [9e3], [1e-13]])
    assert roundoff_scale(outputs, values, "y") == 0.09
    assert roundoff_scale(outputs, values, "base_Mx") == 9e3
    assert without_roundoff(values[0], 0.09)[0] == 0.0


# -- base motion (docs/ports.md) ------------------------------------------------------------

def symmetric_box(kz=2.0e5, cz=400.0, mass=150.0):
    """A body on four identical tri-axial rubber mounts at (+-a, +-b, 0): vertical bounce decouples."""
    shear = pam.Rubber(0.4 * kz, 0.4 * cz)
    mounts = [pam.Mount(f"m{i}", (sx * 0.3, sy * 0.2, 0.0), x=shear, y=shear,
                        z=pam.Rubber(kz, cz))
              for i, (sx, sy) in enumerate([(1, 1), (-1, 1), (-1, -1), (1, -1)], 1)]
    return pam.MountingSystem(pam.RigidBody(mass, np.diag([8.0, 12.0, 15.0])), mounts)


@pytest.mark.parametrize("method", METHODS)
def test_uniform_base_motion_is_the_textbook_transmissibility(method):
    kz, cz, mass = 2.0e5, 400.0, 150.0
    system = symmetric_box(kz, cz, mass)
    f = np.linspace(0.0, 40.0, 161)
    frd = pam.base_transmissibility(system, f, ["xb_z"], method=method)
    s = 2j * np.pi * f
    stiffness = 4 * (kz + cz * s)
    bounce = stiffness / (mass * s**2 + stiffness)
    z = frd.frdata[system.output_names.index("z"), 0]
    np.testing.assert_allclose(z, bounce, rtol=1e-10, atol=0)
    # the classical |T| = sqrt((1 + (2 zeta r)^2) / ((1 - r^2)^2 + (2 zeta r)^2))
    r = f / (np.sqrt(4 * kz / mass) / (2 * np.pi))
    zeta = 4 * cz / (2 * np.sqrt(4 * kz * mass))
    textbook = np.sqrt((1 + (2 * zeta * r) ** 2) / ((1 - r**2) ** 2 + (2 * zeta * r) ** 2))
    np.testing.assert_allclose(np.abs(z), textbook, rtol=1e-10)
    force = frd.frdata[system.output_names.index("F_m2_z"), 0]
    np.testing.assert_allclose(force, (kz + cz * s) * (1 - bounce), rtol=1e-9,
                               atol=1e-12 * kz)
    others = [system.output_names.index(n) for n in ("x", "y", "rx", "ry", "rz")]
    assert np.abs(frd.frdata[others]).max() < 1e-12


@pytest.mark.parametrize("system", [pam.example("park-singh-active"), random_system(0),
                                    random_system(3), random_system(9)],
                         ids=["park-singh-active", "seed0", "seed3", "seed9"])
def test_three_methods_agree_on_base_motion(system):
    """Including elements with states, active paths and s^2 terms (ab ports)."""
    system = system.replace(points={"sensor": (0.4, -0.2, 0.3)})
    f = np.linspace(0.0, 250.0, 251)
    inputs = list(system.base_input_names) + list(_GROUND_INPUTS)
    r = {m: pam.frf(system, f, inputs, method=m).frdata for m in METHODS}
    assert response_difference(system, r["modal"], r["direct"]) < 1e-9
    assert response_difference(system, r["state-space"], r["direct"]) < 1e-9


@pytest.mark.parametrize("name", pam.example_names())
def test_a_static_ground_translation_carries_the_body_and_compresses_nothing(name):
    system = pam.example(name)
    frd = pam.base_transmissibility(system, [0.0], method="direct")
    np.testing.assert_allclose(frd.frdata[:6, :, 0], np.eye(6)[:, :3], atol=1e-12)
    stiffness = np.abs(system.static_stiffness()).max()
    assert np.abs(frd.frdata[6:6 + len(system.force_output_names), :, 0]).max() < 1e-12 * stiffness


def test_ground_inputs_are_the_sum_of_the_attachments():
    system = pam.example("park-singh-coupled")
    f = np.linspace(1.0, 60.0, 60)
    one = pam.frf(system, f, ["xb_y"]).frdata[:, 0]
    each = pam.frf(system, f, [n for n in system.base_input_names
                                              if n.endswith("_y")]).frdata
    np.testing.assert_allclose(one, each.sum(axis=1), rtol=1e-9,
                               atol=1e-12 * np.abs(one).max())


def test_base_motion_leaves_the_fixed_ground_results_alone():
    system = pam.example("park-singh-active")
    assert system.input_names == ("T", "Fx", "Fy", "Fz", "Mx", "My", "Mz", "xa_m1")
    assert pam.state_space(system).input_labels == list(system.input_names)
    moved = pam.state_space(system, base_motion=True)
    assert moved.input_labels == list(system.input_names) + [
        name.replace("xb_", f"{port}_", 1) for port in ("xb", "vb")
        for name in system.base_input_names]
    np.testing.assert_allclose(moved.A, pam.state_space(system).A)
    fixed = pam.frf(system, F_HZ).frdata
    mixed = pam.frf(system, F_HZ, list(system.input_names) + ["xb_z"]).frdata
    assert response_difference(system, mixed[:, :-1], fixed) < 1e-13


def test_harmonic_base_motion_is_the_superposition():
    system = pam.example("park-singh-active")
    f = np.linspace(2.0, 50.0, 25)
    base = {"xb_z": (1e-3, 30.0), "xb_m3_x": (2e-4, -60.0)}
    response = pam.harmonic_response(system, f, torque=50.0, commands={"m1": (1e-4, 90.0)},
                                     base=base, method="direct")
    frd = pam.frf(system, f, ["T", "xa_m1", "xb_z", "xb_m3_x"],
                  method="direct").frdata
    expected = np.einsum("pmf,m->pf", frd, [50.0, 1e-4 * 1j, 1e-3 * np.exp(1j * np.pi / 6),
                                             2e-4 * np.exp(-1j * np.pi / 3)])
    np.testing.assert_allclose(response.amplitudes, expected, rtol=1e-12, atol=1e-18)
    assert response.as_dict()["base"]["xb_z"] == {"amplitude": 1e-3, "phase_deg": 30.0}


@pytest.mark.parametrize("method", METHODS)
def test_base_motion_response_is_reciprocal_with_the_force_on_the_base(method):
    """Maxwell-Betti: body motion per base motion is the base force per body load."""
    system = random_system(5)
    f = np.linspace(0.5, 80.0, 40)
    inputs = ["Fx", "Fy", "Fz", "Mx", "My", "Mz"]
    moved = pam.frf(system, f, ["xb_x", "xb_y", "xb_z"], method=method).frdata
    # force (N) into the ground per unit body load = (body motion per unit ground motion)^T
    base = pam.frf(system, f, inputs, list(_BASE_LOAD_NAMES[:3]),
                   method=method).frdata
    np.testing.assert_allclose(base, np.swapaxes(moved[:6], 0, 1), rtol=1e-8,
                               atol=1e-9 * np.abs(base).max())
    static = pam.frf(system, [0.0], inputs, list(_BASE_LOAD_NAMES[:3]),
                     method=method).frdata[:, :, 0]
    np.testing.assert_allclose(static[:, :3], np.eye(3), atol=1e-9)   # the ground carries it


@pytest.mark.parametrize("call, message", [
    (lambda s: pam.frf(s, [1.0], ["xb_m9_z"]), "inputs ['xb_m9_z']: unknown"),
    (lambda s: pam.harmonic_response(s, [1.0], base={"xb_q": (1e-3, 0.0)}),
     "base['xb_q']: unknown base input"),
    (lambda s: pam.harmonic_response(s, [1.0], base={"xb_z": (-1e-3, 0.0)}),
     "base['xb_z'] amplitude = -0.001"),
    (lambda s: pam.harmonic_response(s, [1.0], base={"xb_z": 1e-3}),
     "base['xb_z'] = 0.001: must be (amplitude, phase_deg)"),
    (lambda s: pam.harmonic_response(s, [1.0], base=[("xb_z", 1e-3)]),
     "base = [('xb_z', 0.001)]: must be a dict"),
    (lambda s: pam.base_transmissibility(s, [1.0], ["T"]), "inputs ['T']: not base motion"),
    (lambda s: pam.state_space(s, base_motion=1), "base_motion = 1: must be True or False"),
])
def test_bad_base_motion_is_refused(call, message):
    with expect_error(message):
        call(pam.example("park-singh-active"))


def test_a_response_keeps_its_system_and_takes_its_geometry_from_it():
    """The base load and the mount forces come from the system the response came from: no
    system can be passed for another one's response (one was, silently, before)."""
    active, coupled = pam.example("park-singh-active"), pam.example("park-singh-coupled")
    f = np.array([5.0, 12.0, 30.0])
    response = pam.harmonic_response(active, f)
    assert response.system is active
    # -sum_j G_j^T F_j from the active system's own kinematics, written out here
    expected = np.zeros((6, f.size), dtype=complex)
    for slot in active.element_slots():
        expected -= np.outer(slot.kinematics[:6], response[f"F_{slot.label}"])
    np.testing.assert_allclose(response.base_load(), expected, rtol=1e-10,
                               atol=1e-10 * np.abs(expected).max())
    assert set(response.mount_forces()) == {m.name for m in active.mounts}
    with pytest.raises(TypeError):
        response.base_load(coupled)                      # the old, silent, form
    built = pam.HarmonicResponse("hand", f, ("x",), np.zeros((1, 3), complex), 100.0, {},
                                 "direct")
    with pytest.raises(pam.ModelError, match="keeps no system"):
        built.mount_forces()
    for result in (pam.complex_modes(active), pam.real_modes(active),
                   pam.static_analysis(active), pam.design_actuator(active, f, stroke_limit=0.01)):
        assert result.system is active


@pytest.mark.parametrize("form", ["design", "phasors", "pairs"])
def test_a_designs_commands_feed_the_harmonic_response(form):
    """One commands form everywhere: the design itself, its per-frequency phasors, or
    (amplitude, phase) arrays reproduce the design's residual."""
    import warnings
    system = pam.example("park-singh-active")
    f = np.linspace(2.0, 40.0, 39)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", pam.PlausibilityWarning)
        design = pam.design_actuator(system, f, targets=["rx", "z"], stroke_limit=1e-3)
    commands = {"design": design, "phasors": {"m1": design.commands[0]},
                "pairs": {"m1": (design.amplitude[0], design.phase_deg[0])}}[form]
    response = pam.harmonic_response(system, f, commands=commands, method="direct")
    for output in ("rx", "z", "F_m2_z"):
        expected = design.residual[design.outputs.index(output)]
        np.testing.assert_allclose(response[output], expected, rtol=1e-9,
                                   atol=1e-12 * np.abs(expected).max())


@pytest.mark.parametrize("commands, message", [
    ({"m1": np.ones(5, complex)}, "commands['m1']: 5 phasors for 3 frequencies"),
    ({"m1": (np.ones(4), 0.0)}, "commands['m1'] amplitude: one number or one per frequency (3)"),
    ({"m1": (np.full(3, -1.0), 0.0)}, "commands['m1'] amplitude: must be >= 0 m"),
    ({"m1": "1 mm"}, "commands['m1'] = '1 mm': must be (amplitude, phase_deg)"),
    (np.ones(1000), "commands = array([1., 1., 1., 1., 1., 1., 1., 1., 1., 1., 1., 1., 1."),
])
def test_bad_commands_are_refused_in_one_short_line(commands, message):
    with pytest.raises((pam.ModelError, pam.ModelTypeError), match=re.escape(message)) as info:
        pam.harmonic_response(pam.example("park-singh-active"), [5.0, 10.0, 20.0],
                              commands=commands)
    assert len(str(info.value)) < 250
