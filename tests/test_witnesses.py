"""Closed forms for quantities whose other tests used defaults or symmetric cases.

Each test here fails for a planted one-line bug that the rest of the suite let through
(transposed shapes, a swapped cross product, a missing factor, a wrong sign or power):
asymmetric shapes, unequal ratios and hand-assembled models, never the code under test.
"""

import control
import numpy as np
import pytest

import pt_active_mount as pam

ACTIVE = pam.example("park-singh-active")


def _skew(r):
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


def test_a_modal_receptance_between_different_points_is_its_closed_form():
    """rows and columns of different shapes: phi_rows phi_cols^T / (w^2 - W^2 + 2 j z w W)."""
    phi = {"m1": np.array([[1e-2, 0.0], [0.0, 2e-2], [3e-2, -1e-2]]),
           "seat": np.array([[2e-2, 1e-2], [-1e-2, 0.0], [5e-2, -2e-2]])}
    f_r, zeta = np.array([31.0, 48.0]), np.array([0.03, 0.02])
    receiver = pam.ModalReceiver(f_r, zeta, {"m1": phi["m1"]}, {"seat": phi["seat"]})
    w = 2 * np.pi * np.array([5.0, 31.0, 70.0])
    W = 2 * np.pi * f_r
    modal = 1.0 / (W ** 2 - w[:, None] ** 2 + 2j * zeta * W * w[:, None])     # (f, r)
    expected = np.einsum("ir,fr,jr->fij", phi["seat"], modal, phi["m1"])
    np.testing.assert_allclose(receiver.laplace_receptance(1j * w, rows=["seat"], columns=["m1"]),
                               expected, rtol=1e-12)
    assert not np.allclose(expected, expected.transpose(0, 2, 1))   # a transpose would show


def test_real_modes_carry_the_mounts_added_mass():
    """K(s) = m s^2 + c s + k per element: the undamped modes of (M + sum m G^T G, sum k G^T G)."""
    base = pam.example("park-singh-coupled")
    masses = [0.4, 0.9, 1.7, 2.6]
    mounts = [pam.Mount(m.name, m.location, x=m.x, y=m.y,
                        z=pam.Rational((mass, 30.0, 280e3), (1.0,)), angles_deg=m.angles_deg)
              for m, mass in zip(base.mounts, masses)]
    system = base.replace(mounts=mounts)
    M = np.zeros((6, 6))
    M[:3, :3] = system.body.mass * np.eye(3)
    M[3:, 3:] = system.body.inertia_tensor
    K = np.zeros((6, 6))
    for mount, mass in zip(system.mounts, masses):
        A = np.hstack([np.eye(3), -_skew(mount.location)])     # point motion t + theta x r
        for axis, element in zip(mount.rotation.T, mount.elements):
            g = axis @ A
            k = element.numerator[-1] if isinstance(element, pam.Rational) else element.k
            K += k * np.outer(g, g)
            if isinstance(element, pam.Rational):
                M += mass * np.outer(g, g) if np.allclose(axis, mount.rotation[:, 2]) else 0.0
    expected = np.sort(np.sqrt(np.linalg.eigvals(np.linalg.solve(M, K)).real) / (2 * np.pi))
    np.testing.assert_allclose(np.sort(pam.real_modes(system).frequencies_hz), expected,
                               rtol=1e-10)


def test_passivity_reports_the_damping_at_zero_frequency_exactly():
    """K = (n1 s + n0) / (d1 s + d0): c(w) = (n1 d0 - n0 d1) / (d0^2 + d1^2 w^2), most
    negative at 0 Hz, where it is (n1 d0 - n0 d1) / d0^2 (d1 > d0 = 2, so that D(0) is not
    1 even after the coefficients are scaled to order 1: a wrong power of D(0) shows)."""
    n1, n0, d1, d0 = 1e2, 2e5, 4.0, 2.0
    check = pam.passivity([n1, n0], [d1, d0])
    assert not check.passive
    np.testing.assert_allclose(check.min_damping, (n1 * d0 - n0 * d1) / d0 ** 2, rtol=1e-9)
    assert check.f_min_damping_hz == 0.0


def test_a_bare_k_beside_tan_delta_is_the_magnitude():
    table = pam.parse_measurement("f [Hz], K [N/mm], tan delta [-]\n1, 200, 0.2\n2, 220, 0.25\n")
    K = np.array([200e3, 220e3]) * np.exp(1j * np.arctan([0.2, 0.25]))
    np.testing.assert_allclose(table.k, K.real, rtol=1e-12)
    np.testing.assert_allclose(np.array(table.c) * 2 * np.pi * np.array([1.0, 2.0]), K.imag,
                               rtol=1e-12)


def test_the_engine_torque_order_phase_leads():
    """T = A cos(k theta + phi): with phi = +90 deg it starts falling (-A sin), not rising."""
    t = np.array([0.0, 1e-4])
    torque = pam.engine_torque(t, 1500.0, {2.0: (100.0, 90.0), 4.0: (30.0, 0.0)})
    theta = pam.crank_angle(t, np.full(2, 1500.0))
    expected = 100.0 * np.cos(2 * theta + np.pi / 2) + 30.0 * np.cos(4 * theta)
    np.testing.assert_allclose(torque, expected, atol=1e-9)
    assert torque[1] < torque[0]


def test_the_fxlms_step_is_normalised_by_half_the_largest_eigenvalue():
    """mu_k = step / lambda_max(R_k), R_k = S_k^H S_k / 2 (S from python-control's c2d)."""
    dt, rpm, targets = 5e-4, 1500.0, ["rx", "ry"]
    run = pam.fxlms(ACTIVE, np.arange(0.0, 0.05, dt), rpm, {2.0: (100.0, 0.0)},
                    targets=targets, step=1e-4)
    plant = pam.state_space(ACTIVE)
    path = control.c2d(plant[targets, ["xa_m1"]], dt, method="foh")
    S = np.asarray(path(np.exp(2j * np.pi * 2 * rpm / 60 * dt))).reshape(2, 1)
    np.testing.assert_allclose(run.step_sizes, [1e-4 / (np.linalg.norm(S) ** 2 / 2)],
                               rtol=1e-9)


def test_the_default_error_sensor_is_the_roll_about_the_crank():
    """A transverse engine (crank along y) rolls in ry: the default target follows it."""
    transverse = ACTIVE.replace(crank_axis=(0.0, 1.0, 0.0))
    run = pam.fxlms(transverse, np.arange(0.0, 0.02, 5e-4), 1500.0, {2.0: (100.0, 0.0)})
    assert run.targets == ("ry",)
    assert pam.secondary_path(transverse).output_labels == ["ry"]


def test_the_secondary_path_gain_scales_every_matrix_it_passes_through():
    """D too: the path to a force output has a feedthrough (the actuator's K_TA at inf)."""
    exact = pam.secondary_path(ACTIVE, sensors=["F_m1_z", "rx"])
    scaled = pam.secondary_path(ACTIVE, sensors=["F_m1_z", "rx"], gain=1.7)
    assert np.abs(exact.D).max() > 0
    s = 2j * np.pi * np.array([0.0, 10.0, 1e4])
    np.testing.assert_allclose(np.asarray(scaled(s)), 1.7 * np.asarray(exact(s)), rtol=1e-9)


def test_the_closed_loop_command_output_is_the_controller_alone():
    """cmd_<drive> = u_d - r: a reference on the driven input is not part of the command."""
    plant = pam.state_space(ACTIVE)
    gain = -3e-8
    loop = pam.close_loop(plant, gain, "F_m1_z", "xa_m1")
    # at 0 Hz: with a reference r on xa_m1, u = r + g y and y = P u -> cmd = g y
    P = plant.dcgain()
    out, into = plant.output_labels.index("F_m1_z"), plant.input_labels.index("xa_m1")
    y = P[out, into] / (1 - gain * P[out, into])       # per unit reference
    G = loop.dcgain()
    cmd = loop.output_labels.index("cmd_xa_m1")
    np.testing.assert_allclose(G[cmd, into], gain * y, rtol=1e-9)
    np.testing.assert_allclose(G[out, into], y, rtol=1e-9)


def test_an_inertial_actuator_moves_with_the_point_motion_t_plus_theta_cross_r():
    """g q = e . (t + theta x r) for any body motion q = (t, theta): the moment arm r x e."""
    shaker = pam.InertialActuator((0.3, -0.1, 0.12), (0.2, 0.3, 1.0), 1.2, 2e4, 30.0, 20.0)
    r, e = np.array(shaker.location), np.array(shaker.direction)
    rng = np.random.default_rng(4)
    for q in rng.normal(size=(5, 6)):
        t, theta = q[:3], q[3:]
        np.testing.assert_allclose(shaker.kinematics @ q, e @ (t + np.cross(theta, r)),
                                   rtol=1e-12)


def test_accelerations_are_refused_exactly_where_the_velocity_feeds_through():
    """Output y0 = x0 with C B != 0 (its velocity has the input in it): a_y0 refused; y1 with
    C B = 0 differentiates twice, and a_y1 = C A^2 x + C A B u is its closed form."""
    A = np.array([[0.0, 1.0], [-4.0, -0.4]])
    B = np.array([[1.0], [2.0]])
    C = np.array([[1.0, 0.0], [-2.0, 1.0]])        # C B = [1, 0]
    plant = control.ss(A, B, C, np.zeros((2, 1)), inputs=["u"], outputs=["y0", "y1"])
    with pytest.raises(pam.ModelError, match="a_y0: 'y0' feeds through"):
        pam.with_sensors(plant, accelerations=["y0"])
    sensed = pam.with_sensors(plant, velocities=["y0"], accelerations=["y1"])
    s = 2j * np.pi * np.array([0.3, 1.0, 5.0])
    H = np.asarray(plant(s))
    got = np.asarray(sensed(s))
    np.testing.assert_allclose(got[sensed.output_labels.index("v_y0"), 0], s * H[0, 0],
                               rtol=1e-10)
    np.testing.assert_allclose(got[sensed.output_labels.index("a_y1"), 0], s * s * H[1, 0],
                               rtol=1e-10)


def test_a_force_deflection_table_goes_on_with_its_end_slopes_beyond_its_ends():
    """Two straight pieces (PCHIP keeps them straight): 300 N/mm in rebound, 500 N/mm in
    compression; beyond each end the force goes on along that end's line (rising)."""
    curve = pam.ForceDeflectionTable((-0.004, -0.002, 0.0, 0.002, 0.004),
                                     (-1200.0, -600.0, 0.0, 1000.0, 2000.0))
    np.testing.assert_allclose(curve.force([0.006, -0.007]), [3000.0, -2100.0], rtol=1e-12)
    np.testing.assert_allclose(curve.rate([0.006, -0.007]), [500e3, 300e3], rtol=1e-12)
    assert list(curve.in_contact([0.006, 0.003, -0.007])) == [True, False, True]


def test_a_measured_table_holds_its_end_values_beyond_its_band():
    """Extrapolated, K(j w) is the nearest end's K' + j K'' (not the other end's)."""
    f = (2.0, 10.0, 40.0)
    table = pam.MeasuredStiffness(f, k=(2.0e5, 2.4e5, 3.1e5), c=(400.0, 250.0, 90.0),
                                  extrapolate=True)
    K = table.laplace_stiffness(2j * np.pi * np.array([0.5, 2.0, 40.0, 200.0]))
    low = 2.0e5 + 1j * 2 * np.pi * 2.0 * 400.0
    high = 3.1e5 + 1j * 2 * np.pi * 40.0 * 90.0
    np.testing.assert_allclose(K, [low, low, high, high], rtol=1e-12)
