"""MAC, mode pairing and FRF correlation: analytic properties and the model against itself."""

import re

import control
import numpy as np
import pytest
from conftest import expect_error
from hypothesis import given, settings
from hypothesis import strategies as st

import pt_active_mount as pam
from pt_active_mount import rig

SYSTEM = pam.example("park-singh-active")
NODES = {1: (0.35, -0.25, 0.15), 2: (0.35, 0.25, 0.15), 3: (-0.35, -0.25, 0.15),
         4: (-0.35, 0.25, 0.15)}
DOFS = [(n, d) for n in NODES for d in (1, 2, 3)]


def test_the_mac_of_a_set_with_itself_is_the_identity_for_orthogonal_shapes():
    q, _ = np.linalg.qr(np.random.default_rng(0).standard_normal((12, 5)))
    np.testing.assert_allclose(rig.mac(q), np.eye(5), atol=1e-12)


@settings(max_examples=30, deadline=None)
@given(st.lists(st.complex_numbers(min_magnitude=1e-3, max_magnitude=1e3, allow_nan=False,
                                   allow_infinity=False), min_size=3, max_size=3))
def test_the_mac_does_not_see_the_scaling_of_a_shape(scales):
    shapes = rig.model_shapes(SYSTEM, DOFS, NODES)[:, :3]
    np.testing.assert_allclose(rig.mac(shapes * np.array(scales), shapes), rig.mac(shapes),
                               rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(np.diag(rig.mac(shapes * np.array(scales), shapes)), 1.0,
                               rtol=1e-12)


def test_the_rows_are_eq_16_at_each_point():
    rows = rig.dof_rows(DOFS, NODES)
    q = np.array([1e-3, -2e-3, 0.5e-3, 0.01, -0.02, 0.005])
    for (node, direction), row in zip(DOFS, rows):
        motion = q[:3] + np.cross(q[3:], NODES[node])
        np.testing.assert_allclose(row @ q, motion[direction - 1], rtol=1e-12, atol=1e-18)


def test_the_model_against_its_own_modes_pairs_every_mode_exactly():
    modes = pam.complex_modes(SYSTEM)
    test = rig.MeasuredModes(modes.frequencies_hz, modes.damping_ratios,
                             rig.model_shapes(SYSTEM, DOFS, NODES) * (2 - 1j), DOFS, NODES)
    result = rig.correlate_modes(SYSTEM, test)
    assert result.pairs == tuple((k, k) for k in range(len(modes)))
    np.testing.assert_allclose(result.pair_mac, 1.0, rtol=1e-12)
    np.testing.assert_allclose(result.frequency_error, 0.0, atol=1e-15)
    assert result.unpaired_model == () and result.unpaired_test == ()
    assert "MAC" in result.table() and result.as_dict()["pairs"][0]["mac"] == pytest.approx(1.0)


def test_a_mode_the_test_missed_is_listed_unpaired():
    modes = pam.complex_modes(SYSTEM)
    body = [k for k, m in enumerate(modes) if m.kind == "body"]
    test = rig.MeasuredModes(modes.frequencies_hz[body], modes.damping_ratios[body],
                             rig.model_shapes(SYSTEM, DOFS, NODES)[:, body], DOFS, NODES)
    result = rig.correlate_modes(SYSTEM, test)
    assert result.unpaired_model == tuple(k for k in range(len(modes)) if k not in body)
    assert [m for m, _ in result.pairs] == body


def test_model_frfs_at_the_dofs_are_the_point_responses():
    f = np.linspace(2.0, 40.0, 30)
    template = control.frd(np.zeros((2, 1, f.size)), 2 * np.pi * f, inputs=["1:+Z"],
                           outputs=["2:+Z", "3:-X"])
    model = rig.model_frfs(SYSTEM, template, NODES)
    H = np.asarray(pam.frf(SYSTEM, f, ["Fx", "Fy", "Fz", "Mx", "My", "Mz"],
                           ["x", "y", "z", "rx", "ry", "rz"]).frdata)
    load = np.concatenate([[0, 0, 1], np.cross(NODES[1], [0, 0, 1])])
    motion = np.einsum("klf,l->kf", H, load)
    expected_2z = motion[2] + (np.cross(motion[3:].T, NODES[2]).T)[2]
    expected_3x = -(motion[0] + (np.cross(motion[3:].T, NODES[3]).T)[0])
    np.testing.assert_allclose(np.asarray(model.frdata)[0, 0], expected_2z, rtol=1e-12)
    np.testing.assert_allclose(np.asarray(model.frdata)[1, 0], expected_3x, rtol=1e-12)
    # reciprocity: the receptance matrix of the passive-at-rest model is symmetric
    square = control.frd(np.zeros((2, 2, f.size)), 2 * np.pi * f, inputs=["1:+Z", "2:+Y"],
                         outputs=["1:+Z", "2:+Y"])
    R = np.asarray(rig.model_frfs(SYSTEM, square, NODES).frdata)
    np.testing.assert_allclose(R[0, 1], R[1, 0], rtol=1e-9)


def test_the_frac_of_frfs_equal_up_to_a_factor_is_one_and_the_db_difference_that_factor():
    f = np.linspace(2.0, 40.0, 100)
    model = pam.frf(SYSTEM, f, ["T"], ["rx", "z"])
    test = control.frd(np.asarray(model.frdata) * 0.5, model.omega, inputs=["T"],
                       outputs=["rx", "z"])
    result = rig.correlate_frfs(model, test)
    np.testing.assert_allclose(result.frac, 1.0, rtol=1e-12)
    np.testing.assert_allclose(result.mean_difference_db, 20 * np.log10(2), rtol=1e-12)
    band = rig.correlate_frfs(model, test, band_hz=(10.0, 20.0))
    assert band.f_hz.min() >= 10.0 and band.f_hz.max() <= 20.0


@pytest.mark.parametrize("make, message", [
    (lambda: rig.MeasuredModes([10.0], [0.01], [[1.0]], [(1, 7)], {1: (0, 0, 0)}),
     "the direction must be one of 1..6"),
    (lambda: rig.MeasuredModes([10.0], [0.01], [[1.0]], [(2, 3)], {1: (0, 0, 0)}),
     "node 2 has no coordinates"),
    (lambda: rig.MeasuredModes([10.0], [0.01], [[1.0], [2.0]], [(1, 3)], {1: (0, 0, 0)}),
     "shapes: shape (2, 1), expected (dofs, modes) = (1, 1)"),
    (lambda: rig.MeasuredModes([-1.0], [0.01], [[1.0]], [(1, 3)], {1: (0, 0, 0)}),
     "frequencies_hz = [-1.0]: must be positive"),
    (lambda: rig.mac(np.zeros((3, 1))), "a shape is zero at every DOF"),
    (lambda: rig.mac(np.array([[1.0], [np.nan]])), "mac: a[1, 0] = (nan+0j): shapes must be"),
    (lambda: rig.mac(np.ones((2, 1)), np.array([[np.inf], [1.0]])), "mac: b[0, 0] = (inf+0j)"),
    (lambda: rig.MeasuredModes([10.0], [-0.01], [[1.0]], [(1, 3)], {1: (0, 0, 0)}),
     "damping_ratios[0] = -0.01: must be in [0, 1)"),
    (lambda: rig.MeasuredModes([10.0], [1.2], [[1.0]], [(1, 3)], {1: (0, 0, 0)}),
     "damping_ratios[0] = 1.2: must be in [0, 1)"),
    (lambda: rig.MeasuredModes([10.0], [0.01], [[1.0], [2.0]], [(1, 3), (1, -3)],
                               {1: (0, 0, 0)}),
     "dofs[1] = (1, -3): the same DOF as dofs[0]; each DOF is measured once"),
    (lambda: rig.dof_name(101, 9), "direction = 9: must be 1..6"),
])
def test_bad_measured_modes(make, message):
    with expect_error(message):
        make()


@pytest.mark.parametrize("make, message", [
    (lambda: rig.MeasuredModes([10.0], [0.01], [[1.0]], [(1.7, 3)], {1: (0, 0, 0)}),
     "dofs[0] = (1.7, 3): must be a (node, direction) pair of integers"),
    (lambda: rig.MeasuredModes([10.0], [0.01], [[1.0]], [(1, 3)], {"a": (0, 0, 0)}),
     "coordinates: node 'a': must be a whole number"),
    (lambda: rig.dof_name(1.7, 3), "dof_name(1.7, 3): node and direction must be whole"),
    (lambda: rig.mac([["x"]]), "mac: shapes must be arrays of numbers"),
])
def test_wrong_types_in_measured_modes_are_named(make, message):
    with pytest.raises(pam.ModelTypeError, match=re.escape(message)):
        make()


def test_a_measured_zero_or_a_band_that_is_no_pair_is_named():
    system = pam.example("park-singh-active")
    nodes = {1: (0.3, -0.2, 0.1), 2: (0.3, 0.2, 0.1)}
    f = np.linspace(2.0, 40.0, 20)
    test = rig.model_frfs(system, control.frd(np.zeros((1, 1, f.size)), 2 * np.pi * f,
                                              inputs=["1:+Z"], outputs=["2:+Z"]), nodes)
    data = np.array(test.frdata)
    data[0, 0, 3] = 0.0
    empty = control.frd(data, test.omega, inputs=["1:+Z"], outputs=["2:+Z"])
    with expect_error(f"test: 2:+Z/1:+Z is exactly 0 at {f[3]:.6g} Hz"):
        rig.correlate_frfs(test, empty)
    with pytest.raises(pam.ModelTypeError, match="band_hz = 5.0: must be a pair"):
        rig.correlate_frfs(test, test, band_hz=5.0)


def test_the_modes_of_another_system_are_refused():
    system, other = pam.example("park-singh-active"), pam.example("park-singh-coupled")
    nodes = {1: (0.3, -0.2, 0.1)}
    dofs = [(1, 1), (1, 2), (1, 3)]
    modes = pam.complex_modes(system)
    test = rig.MeasuredModes(modes.frequencies_hz[:3], modes.damping_ratios[:3],
                             rig.model_shapes(system, dofs, nodes)[:, :3], dofs, nodes)
    with expect_error("modes: they are the modes of 'park-singh-coupled', not of "
                      "'park-singh-active'"):
        rig.correlate_modes(system, test, modes=pam.complex_modes(other))
    with pytest.raises(pam.ModelTypeError, match="modes = 3: must be a ModeSet"):
        rig.model_shapes(system, dofs, nodes, modes=3)
    same = rig.correlate_modes(pam.example("park-singh-active"), test, modes=modes)   # equal
    assert len(same.pairs) == 3


def test_frequency_errors_are_relative_to_the_test():
    """Test frequencies 1.25x the model's: (f_model - f_test) / f_test = 1/1.25 - 1 = -0.2
    (relative to the model it would be -0.25)."""
    modes = pam.complex_modes(SYSTEM)
    test = rig.MeasuredModes(modes.frequencies_hz * 1.25, modes.damping_ratios,
                             rig.model_shapes(SYSTEM, DOFS, NODES), DOFS, NODES)
    result = rig.correlate_modes(SYSTEM, test)
    np.testing.assert_allclose(result.frequency_error, -0.2, rtol=1e-12)


def test_a_pair_exactly_at_the_threshold_is_kept_and_just_below_it_is_not():
    """The threshold is the least MAC of a pair: MAC >= threshold pairs."""
    modes = pam.complex_modes(SYSTEM)
    shapes = rig.model_shapes(SYSTEM, DOFS, NODES)
    mixed = shapes + 0.4 * np.roll(shapes, 1, axis=1)                 # each mode blurred
    test = rig.MeasuredModes(modes.frequencies_hz, modes.damping_ratios, mixed, DOFS, NODES)
    values = rig.mac(shapes, mixed)
    best = int(np.argmax(np.diag(values)))
    weakest = min(np.max(values, axis=1))
    at = float(values[best, best])
    assert at > weakest
    kept = rig.correlate_modes(SYSTEM, test, threshold=at)
    assert (best, best) in kept.pairs
    above = rig.correlate_modes(SYSTEM, test, threshold=float(np.nextafter(at, 2.0)))
    assert (best, best) not in above.pairs and best in above.unpaired_model


def test_a_test_of_fewer_modes_leaves_the_model_s_others_unpaired():
    modes = pam.complex_modes(SYSTEM)
    shapes = rig.model_shapes(SYSTEM, DOFS, NODES)
    test = rig.MeasuredModes(modes.frequencies_hz[:2], modes.damping_ratios[:2],
                             shapes[:, :2], DOFS, NODES)
    result = rig.correlate_modes(SYSTEM, test)
    assert result.pairs == ((0, 0), (1, 1))
    assert result.unpaired_model == tuple(range(2, len(modes))) and result.unpaired_test == ()
    assert result.mac.shape == (len(modes), 2)


@pytest.mark.parametrize("f_hz", [0.05, 0.5, 1.0])
def test_measured_modes_below_1_hz_are_modes(f_hz):
    modes = rig.MeasuredModes([f_hz], [0.01], [[1.0]], [(1, 3)], {1: (0, 0, 0)})
    assert modes.frequencies_hz.tolist() == [f_hz]
