"""Model updating recovers known perturbations of mount rates, with honest standard errors."""

import warnings

import numpy as np
import pytest
from conftest import expect_error

import pt_active_mount as pam
from pt_active_mount import rig

BASE = pam.example("park-singh-active")
NODES = {1: (0.35, -0.25, 0.15), 2: (0.35, 0.25, 0.15), 3: (-0.35, -0.25, 0.15),
         4: (-0.35, 0.25, 0.15)}
DOFS = [(n, d) for n in NODES for d in (1, 2, 3)]
BOUNDS = {name: (140e3, 560e3) for name in ("m2_z.k", "m3_z.k", "m4_z.k")}


def _test(truth, rng=None, f_noise=0.0, shape_noise=0.0):
    system = pam.with_parameters(BASE, truth)
    modes = pam.complex_modes(system)
    body = [k for k, m in enumerate(modes) if m.kind == "body"]
    shapes = rig.model_shapes(system, DOFS, NODES)[:, body]
    f = modes.frequencies_hz[body]
    if rng is not None:
        f = f * (1 + f_noise * rng.standard_normal(f.size))
        shapes = shapes + shape_noise * np.linalg.norm(shapes, axis=0) / np.sqrt(2) * (
            rng.standard_normal(shapes.shape) + 1j * rng.standard_normal(shapes.shape))
    return rig.MeasuredModes(f, modes.damping_ratios[body], shapes, DOFS, NODES)


@pytest.mark.parametrize("factors", [(1.03, 0.97, 1.0), (1.3, 0.8, 1.15), (0.7, 1.2, 1.4)])
def test_noise_free_data_give_back_the_perturbed_rates(factors):
    truth = dict(zip(BOUNDS, np.array(factors) * 280e3))
    result = rig.update_model(BASE, _test(truth), BOUNDS)
    np.testing.assert_allclose(result.values, list(truth.values()), rtol=1e-6)
    assert result.cost_after < 1e-8 * max(result.cost_before, 1.0)
    np.testing.assert_allclose(result.frequency_errors_after, 0.0, atol=1e-8)
    assert [round(pam.get_parameter(result.system, n)) for n in BOUNDS] == \
        [round(v) for v in truth.values()]


def test_the_standard_errors_cover_the_truth_over_repeated_noise_draws():
    truth = {"m2_z.k": 313.6e3, "m3_z.k": 252e3, "m4_z.k": 294e3}
    rng = np.random.default_rng(7)
    z = []
    for _ in range(30):
        result = rig.update_model(BASE, _test(truth, rng, 0.004, 0.04), BOUNDS,
                                  frequency_noise=0.004, shape_noise=0.04)
        z.append((result.values - np.array(list(truth.values()))) / result.standard_errors)
    z = np.array(z)
    covered = np.mean(np.abs(z) < 1.96)
    assert covered > 0.85, covered                        # 95 % stated; 90 samples
    assert 0.6 < np.std(z) < 1.5, np.std(z)


def test_the_updated_system_saves_and_reads_back(tmp_path):
    truth = dict(zip(BOUNDS, (300e3, 260e3, 290e3)))
    result = rig.update_model(BASE, _test(truth), BOUNDS)
    pam.write_system(result.system, tmp_path / "updated.toml")
    back = pam.read_system(tmp_path / "updated.toml")
    np.testing.assert_allclose([pam.get_parameter(back, n) for n in BOUNDS], result.values)
    assert "updated" in result.table() and result.as_dict()["parameters"]["m2_z.k"]


def test_a_set_the_data_cannot_tell_apart_is_refused():
    # the body mass and every vertical rate scaled together leave every frequency alone
    with expect_error("cannot all be identified"):
        rig.update_model(BASE, _test({}), {"m1_z.scale": (0.5, 2.0), "m2_z.scale": (0.5, 2.0),
                                           "m3_z.scale": (0.5, 2.0), "m4_z.scale": (0.5, 2.0),
                                           "m1_x.scale": (0.5, 2.0), "m2_x.scale": (0.5, 2.0),
                                           "m3_x.scale": (0.5, 2.0), "m4_x.scale": (0.5, 2.0),
                                           "m1_y.scale": (0.5, 2.0), "m2_y.scale": (0.5, 2.0),
                                           "m3_y.scale": (0.5, 2.0), "m4_y.scale": (0.5, 2.0),
                                           "body.mass": (50.0, 200.0), "body.Ixx": (0.8, 3.3),
                                           "body.Iyy": (1.2, 4.9), "body.Izz": (1.2, 5.1)},
                         shape_noise=None)


@pytest.mark.parametrize("parameters, message", [
    ({"m9_z.k": (1.0, 2.0)}, "m9_z.k"),
    ({"m2_z.k": (300e3, 400e3)}, "need low < high around the model's value 280000"),
    ({"m2_z.k": 5.0}, "must be (low, high)"),
    ({}, "must be a dict name -> (low, high), at least one"),
])
def test_bad_update_requests(parameters, message):
    with pytest.raises((pam.ModelError, pam.ModelTypeError), match=__import__("re").escape(
            message)):
        rig.update_model(BASE, _test({}), parameters)


def test_a_solution_on_a_bound_is_warned_about():
    truth = {"m2_z.k": 400e3, "m3_z.k": 280e3, "m4_z.k": 280e3}
    with pytest.warns(pam.PlausibilityWarning, match="ended on a bound"):
        rig.update_model(BASE, _test(truth), {"m2_z.k": (200e3, 350e3)})
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        rig.update_model(BASE, _test(truth), {"m2_z.k": (200e3, 500e3)})
    assert [str(w.message) for w in caught if "damped less than" not in str(w.message)] == []


def test_frfs_need_the_whole_test_and_something_must_be_fitted():
    with expect_error("level_noise_db: FRFs need the whole test"):
        rig.update_model(BASE, _test({}), BOUNDS, level_noise_db=0.5)
    with expect_error("nothing to fit"):
        rig.update_model(BASE, _test({}), BOUNDS, frequency_noise=None)


def test_an_exactly_redundant_set_is_refused_naming_the_combination():
    """scale * (k + c s): {scale, k, c} of one rubber element moves the data along two
    directions only; the third singular value sits at the finite-difference noise (~1e-8 of
    the largest), which the refusal must see (a threshold of 1e-10 did not)."""
    with expect_error("cannot all be identified") as caught:
        rig.update_model(BASE, _test({}), {"m2_z.c": (1.0, 300.0), "m2_z.scale": (0.5, 2.0),
                                           "m2_z.k": (140e3, 560e3)})
    message = str(caught.value)
    assert "Jacobian rank 2 of 3" in message and "m2_z.scale" in message and \
        "m2_z.k" in message and "below the finite-difference uncertainty" in message


def test_the_model_returned_is_the_model_fitted_whatever_the_key_order():
    """A scale given before the rate it scales: the returned system is the one whose
    residuals were minimised (noise-free data are matched exactly)."""
    truth = {"m3_z.k": 260e3, "m2_z.scale": 1.1, "m4_z.k": 300e3}
    bounds = {"m2_z.scale": (0.5, 2.0), "m3_z.k": (140e3, 560e3), "m4_z.k": (140e3, 560e3)}
    result = rig.update_model(BASE, _test(truth), bounds)
    np.testing.assert_allclose(result.values, [1.1, 260e3, 300e3], rtol=1e-6)
    np.testing.assert_allclose(result.frequency_errors_after, 0.0, atol=1e-8)
    fitted = pam.complex_modes(pam.with_parameters(BASE, truth)).frequencies_hz
    np.testing.assert_allclose(pam.complex_modes(result.system).frequencies_hz, fitted,
                               rtol=1e-7)


def test_few_degrees_of_freedom_are_said_and_rest_on_the_stated_noise():
    """6 frequencies, 3 parameters: s2 from 3 degrees of freedom is not trusted."""
    truth = {"m2_z.k": 313.6e3, "m3_z.k": 252e3, "m4_z.k": 294e3}
    test = _test(truth, np.random.default_rng(3), 0.003, 0.0)
    with pytest.warns(pam.PlausibilityWarning, match="leave 3 degrees of freedom; the "
                      "standard errors rest on the stated noise levels"):
        result = rig.update_model(BASE, test, BOUNDS, frequency_noise=0.003, shape_noise=None)
    # the stated noise scales them, not s2 (here 3 residual degrees of freedom): a larger
    # stated noise, larger errors, the same estimate
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        doubled = rig.update_model(BASE, test, BOUNDS, frequency_noise=0.006, shape_noise=None)
    np.testing.assert_allclose(doubled.values, result.values, rtol=1e-5)
    assert np.all(doubled.standard_errors > 1.2 * result.standard_errors)


@pytest.mark.slow
def test_frequency_only_standard_errors_cover_the_truth_over_noise_draws():
    """30 draws of 6 frequencies at 0.3 % noise, 3 rates: the near-symmetry of the layout
    leaves a second solution several standard errors away in some draws, which the
    standard errors must span.  Measured 94 % coverage of 1.96 s.e. (76 % with the
    linearised errors alone, 86 % with the restarts and the stated-noise rule, 94 % with
    the parametric bootstrap)."""
    truth = {"m2_z.k": 313.6e3, "m3_z.k": 252e3, "m4_z.k": 294e3}
    z = []
    for seed in range(30):
        test = _test(truth, np.random.default_rng(100 + seed), 0.003, 0.0)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", pam.PlausibilityWarning)
            result = rig.update_model(BASE, test, BOUNDS, frequency_noise=0.003,
                                      shape_noise=None)
        z.append((result.values - np.array(list(truth.values()))) / result.standard_errors)
    covered = np.mean(np.abs(np.array(z)) < 1.96)
    assert 0.88 <= covered <= 0.99, covered


def _seven_modes_one_rate():
    """m2_z.k 10 % stiff in truth; the test its seven frequencies with fixed offsets of
    +-0.1..0.7 %; the model updated from frequencies only (m - n = 6)."""
    system = pam.example("park-singh-active")
    truth = pam.with_parameters(system, {"m2_z.k": 1.1 * pam.get_parameter(system, "m2_z.k")})
    nodes = {1: (0.3, -0.2, 0.1), 2: (0.3, 0.2, 0.1), 3: (-0.3, 0.0, 0.2)}
    dofs = [(n, d) for n in nodes for d in (1, 2, 3)]
    modes = pam.complex_modes(truth)
    offsets = np.array([0.004, -0.006, 0.002, 0.007, -0.003, 0.001, -0.005])
    test = rig.MeasuredModes(modes.frequencies_hz * (1 + offsets), modes.damping_ratios,
                             rig.model_shapes(truth, dofs, nodes), dofs, nodes)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        result = rig.update_model(system, test, {"m2_z.k": (140e3, 560e3)},
                                  frequency_noise=0.005, shape_noise=None)
    return system, test, result


def test_the_residual_variance_is_r_r_over_m_minus_n_recomputed_from_the_updated_model():
    """Frequencies only, seven modes, one parameter: m - n = 6. The residuals recomputed
    here from complex_modes of the updated model and the pairing of correlate_modes."""
    system, test, result = _seven_modes_one_rate()
    pairs = rig.correlate_modes(result.system, test).pairs
    f_model = pam.complex_modes(result.system).frequencies_hz
    r = np.array([(f_model[m] - test.frequencies_hz[t]) / (test.frequencies_hz[t] * 0.005)
                  for m, t in pairs])
    assert len(r) == 7 and result.degrees_of_freedom == 7 - 1
    np.testing.assert_allclose(result.cost_after, r @ r / 2, rtol=1e-9)
    np.testing.assert_allclose(result.residual_variance, r @ r / (7 - 1), rtol=1e-9)


def test_the_standard_error_of_a_near_linear_fit_is_s2_over_j_t_j_with_student_t():
    """Frequencies only, one parameter, m - n = 6: the standard error is
    sqrt(s2 / J^T J) times t(0.975, 6) / 1.96, with J the central difference of the
    residuals recomputed here from complex_modes (the fit is near-linear: no widening)."""
    import scipy.stats
    system, test, result = _seven_modes_one_rate()
    name = "m2_z.k"
    k = float(result.values[0])
    pairs = rig.correlate_modes(result.system, test).pairs
    f_t = test.frequencies_hz

    def residuals(value):
        f_m = pam.complex_modes(pam.with_parameters(system, {name: value})).frequencies_hz
        return np.array([(f_m[m] - f_t[t]) / (f_t[t] * 0.005) for m, t in pairs])
    h = 1e-4 * k
    J = (residuals(k + h) - residuals(k - h)) / (2 * h)
    r = residuals(k)
    s2 = r @ r / (len(r) - 1)
    expected = np.sqrt(s2 / (J @ J)) * scipy.stats.t.ppf(0.975, len(r) - 1) / 1.96
    np.testing.assert_allclose(result.standard_errors[0], expected, rtol=0.01)


def test_an_axis_is_stretched_to_where_the_cost_really_rises_on_either_side():
    """A cost of known shape along one parameter (standard error 1): t^2 / 2 on one side and
    (t / 2)^2 / 2 on the other, which reaches 1.96^2 / 2 at t = 3.92: that side stretches
    the axis 2x; the other is linear and leaves it. Both sides, and a second axis that is
    quadratic both ways, in closed form."""
    from pt_active_mount.rig.updating import _Objective

    class Shaped(_Objective):
        def __init__(self, slow_side):
            self.names, self.slow_side = ("a", "b"), slow_side

        def cost_rise(self, x, directions, lower, upper):
            t = directions[:, 0]
            slow = (t * self.slow_side > 0)
            return np.where(slow, (t / 2) ** 2 / 2, t ** 2 / 2) + directions[:, 1] ** 2 / 2

    covariance = np.diag([1.0, 1.0])
    for side in (1, -1):
        widened, stretch, along = Shaped(side).widened_covariance(
            np.zeros(2), covariance, 1.0, np.full(2, -100.0), np.full(2, 100.0))
        np.testing.assert_allclose(stretch, 2.0, rtol=0.05)
        np.testing.assert_allclose(np.diag(widened), [stretch ** 2, 1.0], rtol=1e-9)
        assert along == "+1.00 a" or along == "-1.00 a"


@pytest.mark.parametrize("failures, spread", [(20, True), (21, False)])
def test_the_bootstrap_needs_half_of_its_refits(failures, spread):
    """40 refits; with 20 failing the other 20 give the spread (their standard deviation,
    ddof 1), with 21 failing there is no spread to trust (zeros)."""
    from pt_active_mount.rig import updating

    class Data:
        test = frfs = None
        sigma_f = sigma_phi = sigma_db = 1.0

        def predictions(self, x):
            return None, None, None, None

        def pairs(self, x):
            return []

        def with_data(self, test, frfs):
            return self

    values = iter(np.arange(40.0))

    def solve(start, data):
        value = next(values)
        if value < failures:
            raise pam.ModelError("no fit")
        return type("Fit", (), {"x": np.array([value])})()
    result = updating._bootstrap_spread(Data(), np.zeros(1), solve, 1.0)
    expected = np.std(np.arange(float(failures), 40.0), ddof=1) if spread else 0.0
    np.testing.assert_allclose(result, [expected])
    assert updating._BOOTSTRAP_DRAWS == 40


def test_the_bootstrap_simulates_frf_levels_at_the_residual_scale_in_use():
    """The simulated FRF levels scatter by sigma_db times the residual scale: 0.5 dB x 3."""
    from pt_active_mount.rig import updating
    seen = []

    class Data:
        test = None
        frfs = object()
        sigma_f = sigma_phi = None
        sigma_db = 0.5

        def predictions(self, x):
            return None, None, None, np.ones(200)

        def pairs(self, x):
            return []

        def with_data(self, test, frfs):
            seen.append(frfs)
            return self

    updating._bootstrap_spread(Data(), np.zeros(1), lambda start, data: type(
        "Fit", (), {"x": np.zeros(1)})(), 3.0)
    levels = 20 * np.log10(np.array(seen))
    assert levels.shape == (40, 200)
    np.testing.assert_allclose(np.std(levels), 1.5, rtol=0.05)
