"""Complex and real eigensolutions: analytic limits, decoupling, energies, kinds."""

import numpy as np
import pytest
from conftest import random_system

import pt_active_mount as pam

PHYSICAL = dict(k_r=2.1e5, A_r=4.5e-3, C_1=3e-11, C_2=6e-10, I_i=2.5e6, R_i=2e8)


def symmetric_system(element, mass=80.0):
    """Four identical mounts in the CG plane at (+-a, +-b, 0): z is exactly a 1-DOF system."""
    shear = pam.Rubber(9e4, 15.0)
    mounts = [pam.Mount(f"m{i}", (x, y, 0.0), x=shear, y=shear, z=element)
              for i, (x, y) in enumerate([(0.3, 0.2), (0.3, -0.2), (-0.3, 0.2), (-0.3, -0.2)])]
    return pam.MountingSystem(pam.RigidBody(mass, np.diag([2.0, 3.1, 3.6])), mounts)


@pytest.mark.parametrize("element", [pam.Rubber(2.5e5, 120.0), pam.Hydraulic(**PHYSICAL),
                                     pam.Hydraulic(**PHYSICAL, m_r=0.4, c_r=60.0)])
def test_bounce_mode_equals_the_one_dof_mass_on_four_mounts(element):
    """Roots of m s^2 + 4 K(s) = 0, i.e. of m s^2 den(s) + 4 num(s)."""
    system = symmetric_system(element)
    characteristic = np.polyadd(np.polymul([80.0, 0.0, 0.0], element.denominator),
                                4 * np.asarray(element.numerator))
    roots = np.roots(characteristic)
    eigenvalues = pam.complex_modes(system).eigenvalues
    for root in roots:
        assert np.min(np.abs(eigenvalues - root)) < 1e-9 * abs(root)
    bounce = [m for m in pam.complex_modes(system) if m.dominant == ("z",) and m.kind == "body"]
    assert len(bounce) == 1
    np.testing.assert_allclose(bounce[0].kinetic_energy, [0, 0, 1, 0, 0, 0], atol=1e-12)


def test_rubber_bounce_frequency_and_damping_are_the_textbook_ones():
    k, c, m = 2.5e5, 120.0, 80.0
    bounce = [x for x in pam.complex_modes(symmetric_system(pam.Rubber(k, c), m)) if x.dominant == ("z",)][0]
    omega_n = np.sqrt(4 * k / m)
    np.testing.assert_allclose(bounce.frequency_hz, omega_n / (2 * np.pi), rtol=1e-12)
    np.testing.assert_allclose(bounce.damping_ratio, 4 * c / (2 * m * omega_n), rtol=1e-10)


def test_decoupled_example_roll_mode_is_pure():
    modes = pam.complex_modes(pam.example("park-singh-decoupled"))
    roll = [m for m in modes if m.kind == "body" and m.dominant == ("rx",)]
    assert len(roll) == 1
    np.testing.assert_allclose(roll[0].kinetic_energy[[0, 1, 2, 4, 5]], 0.0, atol=1e-14)
    coupled = [m for m in pam.complex_modes(pam.example("park-singh-coupled"))
               if m.kind == "body" and m.dominant[0] == "rx"]
    assert len(coupled) == 1 and coupled[0].kinetic_energy[3] < 0.99  # inclined mount #1 couples


def test_repeated_eigenvalues_get_pure_biorthonormal_vectors():
    """In the decoupled example x and y share one eigenvalue (same shear on a symmetric layout)."""
    modes = pam.complex_modes(pam.example("park-singh-decoupled"))
    x, y = [m for m in modes if m.dominant in (("x",), ("y",))]
    np.testing.assert_allclose(x.eigenvalue, y.eigenvalue, rtol=1e-12)
    np.testing.assert_allclose(x.kinetic_energy + y.kinetic_energy, [1, 1, 0, 0, 0, 0], atol=1e-12)
    form = modes.first_order_form
    np.testing.assert_allclose(modes.left.T @ form.A @ modes.right, np.eye(len(form.A)),
                               atol=1e-10)


@pytest.mark.parametrize("system", [pam.example("park-singh-active"), random_system(8)])
def test_right_and_left_vectors_solve_eqs_31_and_32(system):
    modes = pam.complex_modes(system)
    A, B = modes.first_order_form.A, modes.first_order_form.B
    lam, U, V = modes.eigenvalues, modes.right, modes.left
    scale = np.abs(B).max()
    np.testing.assert_allclose(A @ U * lam + B @ U, 0.0, atol=1e-9 * scale * np.abs(U).max())
    np.testing.assert_allclose(A.T @ V * lam + B.T @ V, 0.0, atol=1e-9 * scale * np.abs(V).max())
    np.testing.assert_allclose(V.T @ A @ U, np.eye(len(A)), atol=1e-9)
    np.testing.assert_allclose(V.T @ B @ U, -np.diag(lam), atol=1e-9 * np.abs(lam).max())


def test_kinetic_energy_uses_the_full_mass_matrix():
    rng = np.random.default_rng(4)
    u = rng.normal(size=6) + 1j * rng.normal(size=6)
    M = pam.RigidBody(50.0, [[2.0, -0.3, 0.1], [-0.3, 2.5, 0.05], [0.1, 0.05, 2.8]]).mass_matrix()
    energy = pam.core.kinetic_energy_fractions(u, M)
    np.testing.assert_allclose(energy.sum(), 1.0)
    # the rotational share equals the rotational kinetic energy over the total
    rotational = np.real(np.conj(u[3:]) @ M[3:, 3:] @ u[3:]) / np.real(np.conj(u) @ M @ u)
    np.testing.assert_allclose(energy[3:].sum(), rotational)
    diagonal_only = np.abs(u) ** 2 * np.diag(M) / np.sum(np.abs(u) ** 2 * np.diag(M))
    assert np.abs(energy - diagonal_only).max() > 1e-3


@pytest.mark.parametrize("name, mount_modes", [("park-singh-passive", 0), ("park-singh-active", 1),
                                               ("park-singh-decoupled", 2),
                                               ("park-singh-coupled", 2)])
def test_paper_examples_have_six_body_modes_and_the_mount_modes(name, mount_modes):
    modes = pam.complex_modes(pam.example(name))
    kinds = [m.kind for m in modes]
    assert kinds.count("body") == 6 and kinds.count("mount") == mount_modes
    assert list(modes.frequencies_hz) == sorted(modes.frequencies_hz)
    body = [m for m in modes if m.kind == "body"]
    assert sorted(d for m in body for d in m.dominant[:1]) == sorted(pam.DOF_NAMES)
    for m in modes:
        np.testing.assert_allclose(m.kinetic_energy.sum(), 1.0, rtol=1e-12)
        assert 0.0 < m.damping_ratio < 1.0


def test_undamped_complex_modes_equal_real_modes():
    mounts = [pam.rubber_mount(m.name, m.location, 280e3, 1e-12) for m in
              pam.example("park-singh-passive").mounts]
    system = pam.example("park-singh-passive").replace(mounts=mounts)
    np.testing.assert_allclose(pam.complex_modes(system).frequencies_hz, pam.real_modes(system).frequencies_hz,
                               rtol=1e-10)


def test_real_modes_stiffness_choice():
    passive = pam.example("park-singh-passive")
    np.testing.assert_allclose(pam.real_modes(passive, 35.0).frequencies_hz,
                               pam.real_modes(passive).frequencies_hz, rtol=1e-13)
    active = pam.example("park-singh-active")
    static, dynamic = pam.real_modes(active), pam.real_modes(active, 30.0)
    assert "30 Hz" in dynamic.stiffness and static.stiffness == "static K(0)"
    assert not np.allclose(static.frequencies_hz, dynamic.frequencies_hz)
    M = active.mass_matrix()
    for m in static:  # mass-normalised shapes
        np.testing.assert_allclose(m.shape @ M @ m.shape, 1.0)
    with pytest.raises(pam.ModelError, match="frequency_hz = -1.0: must be >= 0"):
        pam.real_modes(active, -1.0)


def test_mode_table_and_dict():
    modes = pam.complex_modes(pam.example("park-singh-active"))
    table = modes.table()
    assert "f [Hz]" in table and "mount" in table and len(table.splitlines()) == 2 + len(modes)
    entry = modes[0].as_dict()
    assert set(entry) == {"frequency_hz", "damping_ratio", "kind", "dominant", "kinetic_energy"}
    assert list(entry["kinetic_energy"]) == list(pam.DOF_NAMES)


# -- the sweep's route: each mode from its own right vector -------------------------------

def _both_routes(system):
    from pt_active_mount.analyses.modes import _own_participation, solve_modes
    assembly = system.assembly()
    A, B = pam.core.first_order_matrices(assembly)
    full = solve_modes(A, B, assembly.mass, rigid=assembly.rigid_coordinates)
    own = solve_modes(A, B, assembly.mass, adjoint=False, rigid=assembly.rigid_coordinates)
    lam = np.take_along_axis(full.eigenvalues, full.picked, axis=1)
    picked_right = np.take_along_axis(full.right, full.picked[:, None, :], axis=2)
    weights = np.where(np.abs(lam.imag) > 0, 2, 1) * full.valid
    _, _, exact, _ = _own_participation(lam, picked_right, weights, A, B, assembly.dof)
    return full, own, exact


def _receiver_system():
    from test_receivers import COUPLED
    return COUPLED


def _two_bodies():
    from test_body import TWO
    return TWO


@pytest.mark.parametrize("build", [lambda: pam.example("park-singh-active"),
                                   lambda: pam.example("park-singh-coupled"),
                                   _receiver_system, _two_bodies]
                         + [lambda seed=seed: random_system(seed) for seed in range(12)],
                         ids=["active", "coupled", "receiver", "two-bodies"]
                         + [f"random-{seed}" for seed in range(12)])
def test_participation_from_each_right_vector_equals_the_inverse_route(build):
    """The left vector built from the right one's coordinates (D(lambda) complex symmetric)
    gives U^-1's participation: the route itself serves the system, no fallback."""
    full, own, exact = _both_routes(build())
    assert exact.all()
    valid = full.valid
    np.testing.assert_allclose(own.participation[valid], full.participation[valid], atol=1e-10)
    assert np.array_equal(own.is_body, full.is_body)
    assert np.array_equal(own.is_receiver, full.is_receiver)
    np.testing.assert_array_equal(own.kinetic_energy, full.kinetic_energy)
    assert own.right is None and own.left is None


@pytest.mark.parametrize("build", [lambda: pam.example("park-singh-active"), _two_bodies,
                                   lambda: random_system(2), lambda: random_system(5)],
                         ids=["active", "two-bodies", "random-2", "random-5"])
def test_the_own_vector_route_gives_the_condition_number_of_the_eigenvectors(build):
    """The defectiveness check without U^-1: numpy's cond(U, 1) (which inverts U) is the witness."""
    from pt_active_mount.analyses.modes import _own_participation
    assembly = build().assembly()
    A, B = pam.core.first_order_matrices(assembly)
    values, right = np.linalg.eig(-np.linalg.solve(A, B))
    full = pam.core.solve_modes(A, B, assembly.mass)
    picked = full.picked
    lam = np.take_along_axis(full.eigenvalues, picked, axis=1)
    order = np.lexsort((values.imag, np.abs(values)), axis=-1)
    columns = np.take_along_axis(order, picked, axis=1)
    weights = np.where(np.abs(lam.imag) > 0, 2, 1) * full.valid
    _, condition, exact, _ = _own_participation(
        lam, np.take_along_axis(right, columns[:, None, :], axis=2), weights, A, B,
        assembly.dof)
    assert exact.all()
    np.testing.assert_allclose(condition[0], np.linalg.cond(right[0], 1), rtol=1e-6)


def test_a_defective_variant_is_refused_with_its_condition_number():
    from pt_active_mount.analyses.modes import _raise_defective
    _raise_defective(np.array([1e3, 1e13]))
    with pytest.raises(pam.ModelError, match=r"variant 1 .*condition number 2e\+14"):
        _raise_defective(np.array([1e3, 2e14]))
    with pytest.raises(pam.ModelError, match="variant 0 "):
        _raise_defective(np.array([np.nan, 2.0]))
