"""TRA, elastic axes, decoupling checks, layout optimisation, tolerance studies."""


import numpy as np
import pytest
from conftest import expect_error

import pt_active_mount as pam
from pt_active_mount.studies.optimisation import _optimiser_message


def test_tra_of_a_symmetric_body_is_the_crank_axis():
    body = pam.RigidBody(100.0, np.diag([1.5, 2.5, 2.8]))
    tra = pam.torque_roll_axis(body)
    np.testing.assert_allclose(tra.direction, [1, 0, 0])
    assert tra.angle_deg == 0.0
    tilted = pam.torque_roll_axis(body, crank_axis=(0, 1, 0))
    np.testing.assert_allclose(tilted.direction, [0, 1, 0])


def test_tra_with_products_of_inertia_matches_a_hand_computation():
    # J = [[a, -p, 0], [-p, b, 0], [0, 0, c]]: J^-1 e_x = [b, p, 0] / (a b - p^2)
    a, b, c, p = 2.0, 3.0, 3.5, 0.3
    tra = pam.torque_roll_axis(pam.RigidBody(100.0, [[a, -p, 0], [-p, b, 0], [0, 0, c]]))
    expected = np.array([b, p, 0.0]) / np.hypot(b, p)
    np.testing.assert_allclose(tra.direction, expected, rtol=1e-14)
    np.testing.assert_allclose(tra.angle_deg, np.degrees(np.arctan(p / b)), rtol=1e-12)
    # and products of inertia given the CAD way ("integral") give the same axis
    cad = pam.RigidBody.from_cad(100.0, a, b, c, p, 0.0, 0.0, products="integral")
    np.testing.assert_allclose(pam.torque_roll_axis(cad).direction, expected, rtol=1e-14)


def test_elastic_centre_of_the_focalised_passive_layout():
    axes = pam.elastic_axes(pam.example("park-singh-passive"))
    np.testing.assert_allclose(axes.centre, [0, 0, -0.094], atol=1e-12)
    assert axes.residual_coupling < 1e-12 and axes.stiffness == "static K(0)"
    np.testing.assert_allclose(sorted(axes.translational_stiffness), [4 * 112e3, 4 * 112e3,
                                                                      4 * 280e3])
    dynamic = pam.elastic_axes(pam.example("park-singh-active"), frequency_hz=20.0)
    assert "20 Hz" in dynamic.stiffness


def test_elastic_roll_axis_is_where_the_body_does_not_move():
    system = pam.example("park-singh-coupled")
    axis = pam.elastic_roll_axis(system)
    load = np.zeros(6)
    load[3:] = system.crank_axis
    q = np.linalg.solve(system.static_stiffness(), load)
    for s in (-0.3, 0.0, 0.4):  # points on the axis move only along it (a screw motion)
        point = axis.point + s * axis.direction
        motion = q[:3] + np.cross(q[3:], point)
        assert np.linalg.norm(np.cross(motion, axis.direction)) < 1e-12 * np.linalg.norm(q[3:])
    assert axis.angle_deg > 1.0


def test_decoupled_example_passes_every_check():
    system = pam.example("park-singh-decoupled")
    report = pam.decoupling_report(system, threshold=0.999999, band_hz=np.linspace(1, 50, 50),
                                   f_hz=(5.0, 20.0, 45.0))
    assert report.decoupled and report.purity > 1 - 1e-12
    # static stiffness, then storage stiffness and damping at each of 3 frequencies
    assert all(c.satisfied for c in report.conditions) and len(report.conditions) == 35
    assert report.response_index.max() < 1e-12
    assert report.elastic_roll.angle_deg < 1e-9
    energy = report.energy[report.roll_mode]
    np.testing.assert_allclose(energy, [0, 0, 0, 1, 0, 0], atol=1e-12)


def test_coupled_example_fails_the_conditions_it_should():
    system = pam.example("park-singh-coupled")
    report = pam.decoupling_report(system, threshold=0.95, band_hz=np.linspace(1, 50, 50),
                                   f_hz=(20.0,))
    assert not report.decoupled and report.purity < 0.95
    failed = {c.name for c in report.conditions if not c.satisfied}
    # the inclined, lowered mount #1 couples roll with lateral and vertical motion and yaw
    for expected in ("static stiffness: force y'", "static stiffness: moment z'",
                     "storage stiffness at 20 Hz: force y'", "damping at 20 Hz: force y'"):
        assert expected in failed
    assert "static stiffness: force x'" not in failed
    assert report.response_index.max() > 1.0
    # the passive layout with r_z = -94 mm couples roll with the lateral motion only
    passive = {c.name for c in pam.decoupling_conditions(pam.example("park-singh-passive"))
               if not c.satisfied}
    assert passive == {"static stiffness: force y'"}


def test_roll_purity_is_the_mass_weighted_alignment_with_the_tra():
    system = pam.example("park-singh-active")
    index, purity = pam.core.roll_purity(system)
    mode = pam.complex_modes(system)[index]
    # for a diagonal mass matrix and the TRA along X it is the rx kinetic-energy share
    np.testing.assert_allclose(purity, mode.kinetic_energy[3], rtol=1e-12)


def test_optimiser_decouples_the_coupled_layout_within_bounds():
    start = pam.example("park-singh-coupled")
    variables = {"m1.location.z": (-0.1, 0.05), "m1.angles.x": (-30.0, 30.0)}
    result = pam.optimise_layout(start, variables)
    decoupled = pam.decoupling_report(pam.example("park-singh-decoupled"))
    assert result.objective_after < 1e-9 * result.objective_before
    assert result.after.purity >= decoupled.purity - 1e-9
    for name, (low, high) in variables.items():
        assert low <= result.values[name] <= high
        np.testing.assert_allclose(pam.get_parameter(result.system, name), result.values[name])
    assert result.history[0] == result.objective_before and len(result.history) == \
        result.evaluations
    assert np.min(result.history) <= result.objective_after * (1 + 1e-9)
    assert result.system.name == "park-singh-coupled-optimised"
    # converged by the objective's own tolerance, and it says what it minimised
    assert result.success and "converged: the objective reached" in result.message
    assert result.definition == "J = 1 x (1 - roll purity)"
    np.testing.assert_allclose(result.terms_before["decoupling"],
                               1.0 - result.before.purity, rtol=1e-12)
    np.testing.assert_allclose(result.terms_after["decoupling"], 1.0 - result.after.purity,
                               atol=1e-15)
    assert "objective minimised: J = 1 x (1 - roll purity); its terms decoupling" \
        in result.table()


@pytest.mark.slow
def test_optimiser_places_frequencies_and_respects_stiffness_ratio_bounds():
    start = pam.example("park-singh-passive")
    variables = {f"m{i}.L_k": (2.0, 4.0) for i in range(1, 5)}
    result = pam.optimise_layout(start, variables, band_hz=(11.0, 40.0),
                                 min_separation_hz=1.0, method="Powell", maxiter=50,
                                 weights={"window": 100.0})
    assert result.objective_after < result.objective_before
    assert all(2.0 <= v <= 4.0 for v in result.values.values())
    body = [f for f, k in zip(result.after.frequencies_hz, result.after.kinds) if k == "body"]
    before = [f for f, k in zip(result.before.frequencies_hz, result.before.kinds) if k == "body"]
    assert min(body) > min(before)  # pushed up towards the window


def test_global_optimiser_is_repeatable_with_a_seed():
    start = pam.example("park-singh-coupled")
    variables = {"m1.angles.x": (-30.0, 30.0)}
    a = pam.optimise_layout(start, variables, method="differential_evolution", maxiter=5, seed=3)
    b = pam.optimise_layout(start, variables, method="differential_evolution", maxiter=5, seed=3)
    assert a.values == b.values


def test_tolerance_studies_are_reproducible_and_bracket_the_nominal():
    system = pam.example("park-singh-active")
    a = pam.tolerance_study(system, 0.1, study="monte-carlo", samples=40, seed=7, progress=False)
    b = pam.tolerance_study(system, 0.1, study="monte-carlo", samples=40, seed=7, progress=False)
    np.testing.assert_array_equal(a.factors, b.factors)
    np.testing.assert_array_equal(a.frequencies_hz, b.frequencies_hz)
    assert np.all((a.factors >= 0.9) & (a.factors <= 1.1))
    corners = pam.tolerance_study(system, 0.1, elements=["m1_z", "m2_z", "m3_z"], progress=False)
    assert corners.study == "corners" and corners.factors.shape == (8, 3)
    # all four vertical stiffnesses up by 10 % raise the bounce by sqrt(1.1) (rubber) or less
    assert np.all(corners.frequencies_hz.min(axis=0) <= corners.nominal_frequencies_hz + 1e-9)
    assert np.all(corners.frequencies_hz.max(axis=0) >= corners.nominal_frequencies_hz - 1e-9)
    assert "corners study, 8 variants" in corners.table()
    # every variant is the system with those elements scaled
    for k in (0, 5, 7):
        variant = pam.with_parameters(system, {f"{e}.scale": f for e, f in
                                               zip(corners.elements, corners.factors[k])})
        body = sorted(m.frequency_hz for m in pam.complex_modes(variant) if m.kind == "body")
        np.testing.assert_allclose(corners.frequencies_hz[k], body, rtol=1e-9)
        np.testing.assert_allclose(corners.purities[k], pam.core.roll_purity(variant)[1], rtol=1e-9)


def test_uniform_stiffness_scaling_scales_frequencies_by_its_square_root():
    system = pam.example("park-singh-passive")
    study = pam.tolerance_study(system, 0.21, study="corners",
                                elements=[f"m{i}_{a}" for i in range(1, 5) for a in "xyz"][:1],
                                progress=False)
    everything = pam.with_parameters(system, {f"m{i}_{a}.k": 1.21 * pam.get_parameter(
        system, f"m{i}_{a}.k") for i in range(1, 5) for a in "xyz"})
    everything = pam.with_parameters(everything, {f"m{i}_{a}.c": 1.21 * pam.get_parameter(
        system, f"m{i}_{a}.c") for i in range(1, 5) for a in "xyz"})
    np.testing.assert_allclose(pam.complex_modes(everything).frequencies_hz,
                               1.1 * pam.complex_modes(system).frequencies_hz, rtol=1e-9)
    assert study.factors.shape == (2, 1)


@pytest.mark.parametrize("call, message", [
    (lambda s: pam.torque_roll_axis("body"), "must be a MountingSystem or a RigidBody"),
    (lambda s: pam.torque_roll_axis(s.body, crank_axis=(0, 0, 0)), "must be a non-zero"),
    (lambda s: pam.decoupling_report(s, threshold=1.5), "a purity is at most 1"),
    (lambda s: pam.decoupling_conditions(s, f_hz=(0.0,)), "must be > 0"),
    (lambda s: pam.optimise_layout(s, {}), "give at least one parameter"),
    (lambda s: pam.optimise_layout(s, {"m1.location.q": (0, 1)}), "not a parameter"),
    (lambda s: pam.optimise_layout(s, {"m1.angles.x": (10, -10)}), "low must be < high"),
    (lambda s: pam.optimise_layout(s, {"m1.angles.x": (20, 30)}), "start value 15 is outside"),
    (lambda s: pam.optimise_layout(s, {"m1.angles.x": (-30, 30)}, method="BFGS"),
     "method = 'BFGS'"),
    (lambda s: pam.optimise_layout(s, {"m1.angles.x": (-30, 30)}, band_hz=(50, 10)),
     "low must be < high"),
    (lambda s: pam.tolerance_study(s, 1.5), "must be < 1"),
    (lambda s: pam.tolerance_study(s, 0.1, elements=["m1_w"]), "must be element labels"),
    (lambda s: pam.tolerance_study(s, 0.1, study="grid"), "study = 'grid'"),
    (lambda s: pam.with_parameters(s, {"m1.L_k": 3.0}), "no such parameter"),
    (lambda s: pam.get_parameter(s, "m7.location.x"), "no mount or element 'm7'"),
    (lambda s: pam.get_parameter(s, "nonsense"), "not a parameter name"),
])
def test_bad_decoupling_requests(call, message):
    with expect_error(message):
        call(pam.example("park-singh-coupled"))


@pytest.mark.usefixtures("close_figures")
def test_decoupling_figures():
    import matplotlib
    matplotlib.use("Agg")
    report = pam.decoupling_report(pam.example("park-singh-coupled"))
    plot = pam.plot_energy_matrix(report)
    ax = plot.axes[0, 0]
    assert len(ax.texts) == 6 * len(report.energy)
    result = pam.optimise_layout(pam.example("park-singh-coupled"), {"m1.angles.x": (-30, 30)},
                                 maxiter=5)
    plot = pam.plot_optimisation(result)
    assert plot.axes.size == 3 and len(plot.lines.ravel()) == 3
    plot = pam.plot_axes(pam.example("park-singh-coupled"))
    ax = plot.axes[0, 0]
    tra = ax.get_lines()[1]
    np.testing.assert_allclose(np.array(tra.get_data_3d())[:, 1] / np.abs(
        np.array(tra.get_data_3d())[0, 1]), [1, 0, 0], atol=1e-12)


def test_a_tolerance_study_honours_samples_or_refuses_them():
    system = pam.example("park-singh-decoupled")
    with pytest.raises(pam.ModelError, match="a corners study takes all 2"):
        pam.tolerance_study(system, 0.1, elements=["m1_z", "m2_z"], samples=500, progress=False)
    study = pam.tolerance_study(system, 0.1, elements=["m1_z", "m2_z"], study="monte-carlo",
                                samples=50, progress=False)
    assert study.factors.shape == (50, 2)


@pytest.mark.parametrize("fields, expected", [
    ({"success": False, "message": "ABNORMAL: ", "nit": 4},
     "The optimiser (L-BFGS-B) stopped without converging: its line search could not lower the "
     "objective any further; the result is the best layout found"),
    ({"success": True, "message": "CONVERGENCE: REL_REDUCTION_OF_F_<=_FACTR*EPSMCH", "nit": 9},
     "The optimiser (L-BFGS-B) converged: the objective stopped decreasing"),
    ({"success": False, "message": "STOP: TOTAL NO. OF ITERATIONS REACHED LIMIT", "nit": 200},
     "The optimiser (L-BFGS-B) stopped after 200 iterations without converging"),
    ({"success": True, "message": "Optimization terminated successfully.", "nit": 3},
     "The optimiser (L-BFGS-B) converged: optimization terminated successfully."),
    # scipy >= 1.15 spells its status with spaces
    ({"success": True, "message": "CONVERGENCE: NORM OF PROJECTED GRADIENT <= PGTOL", "nit": 9},
     "The optimiser (L-BFGS-B) converged: the projected gradient fell below its tolerance."),
    # an objective at its least value, 0, has converged whatever the line search said
    ({"success": False, "message": "ABNORMAL: ", "nit": 4, "objective": 4.4e-16},
     "The optimiser (L-BFGS-B) converged: the objective reached 4.4e-16, its least value 0 "
     "to within 1e-12 (every term met)."),
    ({"success": False, "message": "ABNORMAL: ", "nit": 4, "objective": 2e-3},
     "The optimiser (L-BFGS-B) stopped without converging: its line search"),
])
def test_optimiser_messages_are_sentences(fields, expected):
    from scipy.optimize import OptimizeResult
    objective = fields.pop("objective", None)
    message = _optimiser_message(OptimizeResult(**fields), "L-BFGS-B", 200, objective)
    assert message.startswith(expected) and message.endswith(".") and "ABNORMAL" not in message


def test_an_optimisation_reports_in_sentences():
    result = pam.optimise_layout(pam.example("park-singh-coupled"), {"m1.angles.x": (-30, 30)},
                                 maxiter=2)
    assert result.message.startswith("The optimiser (L-BFGS-B) ") and result.message in \
        result.table() and "(" + result.message not in result.table()


def _focal_box(theta_deg):
    """A box on four mounts leaning +-theta in the y-z plane (compression axes meeting above
    the mounts), whose decoupling tilt has a closed form (below)."""
    kp, ks, b, h, a = 300e3, 75e3, 0.2, 0.1, 0.3
    c = 1e-4                                  # damping proportional to stiffness, s
    mounts = [pam.Mount(f"m{i}", (x, y, -h), x=pam.Rubber(ks, c * ks), y=pam.Rubber(ks, c * ks),
                        z=pam.Rubber(kp, c * kp), angles_deg=(np.sign(y) * theta_deg, 0, 0))
              for i, (x, y) in enumerate([(a, b), (a, -b), (-a, b), (-a, -b)], 1)]
    return pam.MountingSystem(pam.RigidBody(100.0, [[16, 0, 0], [0, 10, 0], [0, 0, 12]]),
                              mounts, name="box")


def _focal_tilt_deg():
    """K_{y,rx} = sum h (kp sin^2 + ks cos^2) - b (kp - ks) sin cos = 0: the smaller root of
    kp h t^2 - b (kp - ks) t + ks h = 0, t = tan(theta)."""
    kp, ks, b, h = 300e3, 75e3, 0.2, 0.1
    t = (b * (kp - ks) - np.sqrt(b ** 2 * (kp - ks) ** 2 - 4 * kp * ks * h ** 2)) / (2 * kp * h)
    return float(np.degrees(np.arctan(t)))


def test_a_local_optimum_short_of_the_target_says_so_and_names_the_way_out():
    """Roll purity falls (0.56 -> 0.51 near 4 deg) before it rises to 1 at the focal tilt
    (10.81 deg, closed form): a local method from the untilted box stops at a local minimum
    (purity 0.57) and must say it is one, with the way out, never "converged" alone."""
    focal = _focal_tilt_deg()
    assert focal == pytest.approx(10.8123, abs=1e-3)
    assert pam.core.roll_purity(_focal_box(focal))[1] > 0.9999     # the target is reachable
    purity = [pam.core.roll_purity(_focal_box(t))[1] for t in (0.0, 4.0, focal)]
    assert purity[1] < purity[0] < purity[2]                       # falls before it rises
    result = pam.optimise_layout(_focal_box(0.0), {f"m{i}.angles.x": (-30, 30)
                                                   for i in range(1, 5)}, method="Powell")
    assert result.after.purity < 0.6 and result.optimum == "local" and not result.reached_target
    assert "converged to a local minimum" in result.message
    assert "differential_evolution" in result.message and "above its least value 0" in \
        result.message and f"roll purity {result.after.purity:.4f} of 1" in result.message
    assert result.as_dict()["optimum"] == "local"


def test_a_layout_that_meets_every_term_is_a_global_optimum():
    result = pam.optimise_layout(pam.example("park-singh-coupled"),
                                 {"m1.location.z": (-0.1, 0.05), "m1.angles.x": (-30, 30)})
    assert result.reached_target and result.optimum == "global"
    assert "local" not in result.message
