"""The rigid body: validation and the products-of-inertia convention."""


import numpy as np
import pytest
from conftest import expect_error

import pt_active_mount as pam
from pt_active_mount.analyses.statics import _STANDARD_GRAVITY
from pt_active_mount.analyses.methods import _METHODS as METHODS


def test_mass_matrix_uses_the_full_tensor():
    J = [[1.65, -0.1, 0.05], [-0.1, 2.43, 0.0], [0.05, 0.0, 2.54]]
    M = pam.RigidBody(100.5, J).mass_matrix()
    np.testing.assert_allclose(M[:3, :3], 100.5 * np.eye(3))
    np.testing.assert_allclose(M[3:, 3:], J)


@pytest.mark.parametrize("products, sign", [("tensor", 1.0), ("integral", -1.0)])
def test_cad_constructor_applies_the_named_convention(products, sign):
    body = pam.RigidBody.from_cad(50.0, 1.0, 2.0, 2.5, 0.1, -0.05, 0.02, products=products)
    np.testing.assert_allclose(body.inertia_tensor[0, 1], sign * 0.1)
    np.testing.assert_allclose(body.inertia_tensor[0, 2], sign * -0.05)
    np.testing.assert_allclose(body.inertia_tensor[1, 2], sign * 0.02)


def test_point_mass_tensor_convention():
    """A point mass at (a, a, 0) has J_xy = -m a^2 (tensor) and P_xy = +m a^2 (integral)."""
    m, a = 2.0, 0.3
    p = np.array([a, a, 0.0])
    J = m * (p @ p * np.eye(3) - np.outer(p, p)) + 1e-3 * np.eye(3)
    assert J[0, 1] == pytest.approx(-m * a * a)
    body = pam.RigidBody.from_cad(m, J[0, 0], J[1, 1], J[2, 2], m * a * a, 0, 0,
                                  products="integral")
    np.testing.assert_allclose(body.inertia_tensor, J)


@pytest.mark.parametrize("mass, inertia, message", [
    (0.0, np.eye(3), "mass = 0.0: must be > 0"),
    (-1.0, np.eye(3), "mass = -1.0: must be > 0"),
    (1.0, np.eye(2), "must be a 3x3 array"),
    (1.0, [[1, 0.1, 0], [0, 1, 0], [0, 0, 1]], "must be symmetric"),
    (1.0, np.diag([1.0, 1.0, -1.0]), "must be positive definite"),
    (1.0, np.diag([1.0, 1.0, 3.0]), "triangle inequality"),
    (1.0, [[1, 0, 0], [0, float("nan"), 0], [0, 0, 1]], "inertia[1][1] = nan: must be finite"),
    ("heavy", np.eye(3), "mass = 'heavy': must be a number followed by a unit of kg"),
])
def test_bad_bodies_are_rejected(mass, inertia, message):
    with expect_error(message):
        pam.RigidBody(mass, inertia)


def test_unknown_convention_is_rejected():
    with pytest.raises(pam.ModelError, match="products = 'solidworks'"):
        pam.RigidBody.from_cad(1, 1, 1, 1, 0, 0, 0, products="solidworks")


# -- several bodies -------------------------------------------------------------------------

from conftest import match_eigenvalues, response_difference  # noqa: E402


def two_stage(base=None, bushing=(6e5, 300.0, 1.2e6, 600.0)):
    """park-singh-active's mounts on a subframe, the subframe on four bushings."""
    powertrain = pam.example("park-singh-active")
    subframe = pam.PlacedBody(pam.RigidBody(35.0, np.diag([1.5, 1.0, 2.2])), (0.02, 0.0, -0.30))
    mounts = [pam.Mount(m.name, m.location, x=m.x, y=m.y, z=m.z, angles_deg=m.angles_deg,
                        between=("powertrain", "subframe")) for m in powertrain.mounts]
    shear, vertical = pam.Rubber(*bushing[:2]), pam.Rubber(*bushing[2:])
    for i, (x, y) in enumerate([(0.4, 0.3), (-0.4, 0.3), (-0.4, -0.3), (0.4, -0.3)], 1):
        mounts.append(pam.Mount(f"b{i}", (x, y, -0.35), x=shear, y=shear, z=vertical,
                                between=("subframe", "base")))
    return powertrain.replace(mounts=mounts, bodies={"subframe": subframe}, name="two-stage",
                              receiver=base)


TWO = two_stage()


def test_signals_of_a_two_body_system():
    assert TWO.coordinate_names[6:] == tuple(f"subframe_{d}" for d in pam.DOF_NAMES)
    assert TWO.output_names[-6:] == tuple(f"subframe_{d}" for d in pam.DOF_NAMES)
    assert TWO.base_input_names == tuple(f"xb_b{i}_{a}" for i in range(1, 5) for a in "xyz")
    assert pam.state_space(TWO).nstates == 2 * 12 + 2


@pytest.mark.parametrize("inputs", [None, ["xb_z", "xb_b2_x"]], ids=["loads", "base"])
def test_three_methods_agree_on_two_bodies(inputs):
    f = np.linspace(0.0, 120.0, 241)
    r = {m: pam.frf(TWO, f, inputs, method=m).frdata for m in METHODS}
    assert response_difference(TWO, r["modal"], r["direct"]) < 1e-9
    assert response_difference(TWO, r["state-space"], r["direct"]) < 1e-9


def test_two_body_modes_are_the_poles_and_their_energy_sums_to_one_over_both_bodies():
    modes = pam.complex_modes(TWO)
    assert match_eigenvalues(modes.eigenvalues, pam.state_space(TWO).poles()) < 1e-10
    np.testing.assert_allclose(modes.kinetic_energy.sum(axis=1), 1.0, rtol=1e-12)
    subframe = [m for m in modes if m.dominant[0].startswith("subframe_")]
    assert len(subframe) == 6 and all(m.kind == "body" for m in subframe)


def _offset_pair():
    """TWO with offset, tilted mounts between the bodies (far ends 60-110 mm away)."""
    offsets = {"m1": (0.03, -0.05, -0.09), "m2": (-0.02, 0.04, -0.1), "m3": (0.0, 0.0, -0.06),
               "m4": (0.05, 0.02, -0.08)}
    mounts = [pam.Mount(m.name, m.location, x=m.x, y=m.y, z=m.z,
                        angles_deg=(10.0 * i, -7.0 * i, 4.0), between=m.between,
                        base_location=tuple(np.add(m.location, offsets[m.name])))
              if m.name in offsets else m for i, m in enumerate(TWO.mounts, 1)]
    return TWO.replace(mounts=mounts)


def _rigid_motion(system, translation, rotation):
    """Coordinates of every body moving as one rigid body (small rotation about the origin)."""
    q = []
    for cg in [np.zeros(3)] + [np.array(p.cg) for p in system.bodies.values()]:
        q += list(np.asarray(translation) + np.cross(rotation, cg)) + list(rotation)
    return np.array(q)


def test_a_rigid_motion_of_both_bodies_strains_no_mount_between_them():
    """Offset mounts between two bodies: 1 mrad of rigid rotation compresses nothing, so
    the pair feels no force and no moment from its own mounts (each element in equilibrium)."""
    system = _offset_pair()
    q = _rigid_motion(system, (1e-3, -2e-3, 5e-4), (1e-3, -2e-3, 1.5e-3))
    G = system.assembly().kinematics[0]                          # (elements, coordinates)
    between = [k for k, s in enumerate(system.element_slots()) if s.mount.between[1] != "base"]
    compression = -G[between] @ q
    assert np.abs(compression).max() < 1e-18
    # any element forces: the generalised loads on the two bodies do no work in a rigid motion
    forces = np.random.default_rng(1).normal(size=len(between)) * 1e3
    assert abs(q @ (G[between].T @ forces)) < 1e-12


def test_the_far_point_of_a_mount_does_not_change_the_dynamics():
    """A point bushing: base_location places the far attachment, the spring acts at location."""
    offset = _offset_pair()
    coincident = offset.replace(mounts=[pam.Mount(m.name, m.location, x=m.x, y=m.y, z=m.z,
                                                  angles_deg=m.angles_deg, between=m.between)
                                        for m in offset.mounts])
    np.testing.assert_allclose(pam.complex_modes(offset).eigenvalues,
                               pam.complex_modes(coincident).eigenvalues, rtol=1e-12)


def test_statics_of_two_bodies_carry_both_weights():
    result = pam.static_analysis(TWO)
    total = (TWO.body.mass + TWO.bodies["subframe"].body.mass) * _STANDARD_GRAVITY
    base = sum(result.mount_forces[f"b{i}"][2] for i in range(1, 5))
    upper = sum(result.mount_forces[m][2] for m in ("m1", "m2", "m3", "m4"))
    np.testing.assert_allclose(base, total, rtol=1e-10)
    np.testing.assert_allclose(upper, TWO.body.mass * _STANDARD_GRAVITY, rtol=1e-10)
    np.testing.assert_allclose(sum(result.load_share.values()), 1.0)
    assert set(result.load_share) == {"b1", "b2", "b3", "b4"} and "subframe" in result.bodies


def welded(stiffness):
    """One body cut in two, welded by three stiff tri-axial mounts; four soft mounts to the base."""
    mass, J = 120.0, np.diag([4.0, 6.0, 7.0])
    rear = pam.PlacedBody(pam.RigidBody(40.0, np.diag([1.0, 1.5, 1.2])), (-0.45, 0.1, 0.05))
    stiff = pam.Rubber(stiffness, 1e-6 * stiffness)
    mounts = [pam.Mount(f"w{i}", p, x=stiff, y=stiff, z=stiff, between=("powertrain", "rear"))
              for i, p in enumerate([(-0.3, 0.2, 0.0), (-0.3, -0.1, 0.2), (-0.3, 0.0, -0.2)], 1)]
    soft = pam.Rubber(2e5, 150.0)
    for i, p in enumerate([(0.3, 0.25, -0.2), (0.3, -0.25, -0.2), (-0.6, 0.25, -0.15),
                           (-0.6, -0.25, -0.15)], 1):
        mounts.append(pam.Mount(f"s{i}", p, x=soft, y=soft, z=soft,
                                between=("rear", "base") if i > 2 else ("powertrain", "base")))
    split = pam.MountingSystem(pam.RigidBody(mass, J), mounts, bodies={"rear": rear})
    # the same as one body: CG, mass and inertia (parallel axes) combined
    c = np.array(rear.cg) * rear.body.mass / (mass + rear.body.mass)
    def shifted(m, inertia, r):
        r = np.asarray(r, float)
        return inertia + m * (r @ r * np.eye(3) - np.outer(r, r))
    inertia = shifted(mass, J, -c) + shifted(rear.body.mass, rear.body.inertia_tensor,
                                              np.array(rear.cg) - c)
    single = pam.MountingSystem(pam.RigidBody(mass + rear.body.mass, inertia),
                                [pam.Mount(m.name, np.array(m.location) - c, x=soft, y=soft,
                                           z=soft) for m in mounts[3:]])
    return split, single


def test_two_bodies_joined_by_stiff_mounts_behave_as_one():
    errors = []
    for stiffness in (1e8, 1e9, 1e10):
        split, single = welded(stiffness)
        low = sorted(pam.complex_modes(split), key=lambda m: m.frequency_hz)[:6]
        errors.append(match_eigenvalues(np.array([m.eigenvalue for m in low]),
                                        np.array([m.eigenvalue for m in pam.complex_modes(single)])))
    assert errors[0] < 1e-2 and errors[1] < errors[0] / 5 and errors[2] < errors[1] / 5
    # and the soft mounts carry the same forces under a torque (a pure moment either way)
    f = np.linspace(1.0, 40.0, 40)
    forces = [f"F_s{i}_{a}" for i in range(1, 5) for a in "xyz"]
    a = pam.frf(split, f, ["T"], forces, method="direct").frdata
    b = pam.frf(single, f, ["T"], forces, method="direct").frdata
    assert np.max(np.abs(a - b)) < 1e-3 * np.abs(b).max()


@pytest.mark.parametrize("build, message", [
    (lambda: pam.Mount("m1", (0, 0, 0), z=pam.Rubber(1e5, 1.0), between=("base", "powertrain")),
     "mount m1: between = ('base', 'powertrain'): the first end must be a body"),
    (lambda: pam.Mount("m1", (0, 0, 0), z=pam.Rubber(1e5, 1.0), between="base"),
     "between = 'base': must be a pair"),
    (lambda: TWO.replace(bodies={}), "between = ('powertrain', 'subframe'): no body 'subframe'"),
    (lambda: TWO.replace(bodies={**TWO.bodies, "spare": TWO.bodies["subframe"]}),
     "bodies ['spare']: no mount holds them"),
    (lambda: TWO.replace(bodies={"base": TWO.bodies["subframe"]}),
     "bodies['base']: the name is reserved"),
    (lambda: TWO.replace(bodies={"subframe": pam.RigidBody(30.0, np.eye(3))}),
     "bodies['subframe'] = RigidBody("),
    (lambda: two_stage(pam.ModalReceiver([30.0], [0.02], {"m1": np.zeros((3, 1))})),
     "mounts ['m1'] join two bodies; only a mount whose far end is 'base'"),
    (lambda: pam.PlacedBody(pam.RigidBody(30.0, np.eye(3)), (0.0, 0.0)), "cg = (0.0, 0.0): must be 3"),
])
def test_bad_bodies_are_refused(build, message):
    with expect_error(message):
        build()


def test_decoupling_report_of_two_bodies_shows_both_bodies_energies():
    report = pam.decoupling_report(TWO)
    assert report.coordinates == TWO.coordinate_names and report.energy.shape[1] == 12
    assert "subframe_rz" in report.table()
    assert set(report.as_dict()["modes"][0]["kinetic_energy"]) == set(TWO.coordinate_names)
    cplt = report.plot()
    assert [t.get_text() for t in cplt.axes[0, 0].get_xticklabels()][-1] == "subframe_rz"
