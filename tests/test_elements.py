"""Mount elements: transfer functions, the Eq. (7)-(10) derivation, validation."""


import re

import control
import numpy as np
import pytest
from conftest import expect_error

import pt_active_mount as pam

PHYSICAL = dict(k_r=2.1e5, A_r=4.5e-3, C_1=3e-11, C_2=6e-10, I_i=2.5e6, R_i=2e8)
PAPER = dict(alpha=(16.2, 103.0, 2590.0), beta=(2.12e-7, 1.36e-6, 8.18e-4), A_r=4123e-6,
             k_r=127.4e3)
FREQUENCIES = 2j * np.pi * np.array([0.0, 0.5, 3.0, 9.9, 27.0, 120.0])


def direct_solution(s, X, X_A, k_r, A_r, C_1, C_2, I_i, R_i, A_A=0.0, c_r=0.0, m_r=0.0):
    """Solve Eqs. (7)-(10) in the Laplace domain for F, p1, p2, q_i at one s."""
    # unknowns [F, P1, P2, Q]
    matrix = np.array([
        [1.0, -A_r, 0.0, 0.0],              # (7): F - A_r P1 = (m_r s^2 + c_r s + k_r) X
        [0.0, C_1 * s, 0.0, 1.0],           # (8): C_1 s P1 + Q = A_r s X - A_A s X_A
        [0.0, 0.0, -C_2 * s, 1.0],          # (9): Q - C_2 s P2 = 0
        [0.0, 1.0, -1.0, -(I_i * s + R_i)],  # (10): P1 - P2 - (I_i s + R_i) Q = 0
    ], dtype=complex)
    rhs = np.array([(m_r * s**2 + c_r * s + k_r) * X, A_r * s * X - A_A * s * X_A, 0.0, 0.0])
    return np.linalg.solve(matrix, rhs)[0]


@pytest.mark.parametrize("extra", [{}, {"c_r": 80.0}, {"m_r": 0.3, "c_r": 40.0}])
def test_hydraulic_matches_direct_solution_of_eqs_7_to_10(extra):
    element = pam.Hydraulic(**PHYSICAL, **extra)
    s = FREQUENCIES[1:]
    expected = [direct_solution(z, 1.0, 0.0, **PHYSICAL, **extra) for z in s]
    np.testing.assert_allclose(element.laplace_stiffness(s), expected, rtol=1e-12)


@pytest.mark.parametrize("extra", [{}, {"c_r": 80.0, "m_r": 0.2}])
def test_active_hydraulic_paths_match_direct_solution(extra):
    element = pam.ActiveHydraulic(A_A=1.7e-3, **PHYSICAL, **extra)
    s = FREQUENCIES[1:]
    passive = [direct_solution(z, 1.0, 0.0, A_A=1.7e-3, **PHYSICAL, **extra) for z in s]
    active = [direct_solution(z, 0.0, 1.0, A_A=1.7e-3, **PHYSICAL, **extra) for z in s]
    np.testing.assert_allclose(element.laplace_stiffness(s), passive, rtol=1e-12)
    np.testing.assert_allclose(element.laplace_actuator_stiffness(s), active, rtol=1e-12)


def test_printed_eq_11_differs_from_the_derivation():
    """The printed alpha_0 = A_r^2 and beta_1 R_i are typos: they do not solve Eqs. (7)-(10)."""
    p = PHYSICAL
    alpha = (p["C_2"] * p["A_r"] * p["I_i"], p["C_2"] * p["A_r"] * p["R_i"], p["A_r"] ** 2)
    beta = (p["I_i"] * p["C_1"] * p["C_2"], p["C_1"] * p["C_2"] * p["R_i"] * p["R_i"],
            p["C_1"] + p["C_2"])
    # and they make a mount that generates energy below 0.28 Hz (damping -127 N s/m at
    # 1e-3 rad/s): the passivity check says so
    with pytest.warns(pam.NonPassiveWarning, match="negative from 0 to 0.2757 Hz"):
        printed = pam.HydraulicCoefficients(alpha, beta, A_r=p["A_r"], k_r=p["k_r"])
    s = FREQUENCIES[2]
    exact = direct_solution(s, 1.0, 0.0, **PHYSICAL)
    assert abs(printed.laplace_stiffness(s) - exact) > 1e-3 * abs(exact)


def test_coefficient_form_equals_physical_form():
    physical = pam.ActiveHydraulic(A_A=1.7e-3, **PHYSICAL)
    alpha, beta = physical.alpha_beta
    coefficients = pam.ActiveHydraulicCoefficients(alpha, beta, A_r=PHYSICAL["A_r"], A_A=1.7e-3,
                                                   k_r=PHYSICAL["k_r"])
    np.testing.assert_allclose(coefficients.laplace_stiffness(FREQUENCIES),
                               physical.laplace_stiffness(FREQUENCIES), rtol=1e-13)
    np.testing.assert_allclose(coefficients.laplace_actuator_stiffness(FREQUENCIES),
                               physical.laplace_actuator_stiffness(FREQUENCIES), rtol=1e-13)


def test_paper_active_mount_static_values():
    element = pam.ActiveHydraulicCoefficients(A_A=1662e-6, **PAPER)
    # K_TP(0) = k_r + A_r alpha_0 / beta_0 and K_TA(0) = -A_A alpha_0 / beta_0
    np.testing.assert_allclose(element.static_stiffness, 127.4e3 + 4123e-6 * 2590 / 8.18e-4)
    np.testing.assert_allclose(element.laplace_actuator_stiffness(0.0), -1662e-6 * 2590 / 8.18e-4)


def test_rubber_is_a_named_transfer_function():
    tf = pam.Rubber(280e3, 30.0).tf
    assert isinstance(tf, control.TransferFunction)
    assert tf.name == "rubber" and tf.input_labels == ["compression"]
    np.testing.assert_allclose(tf(2j * np.pi * 10.0), 280e3 + 30.0 * 2j * np.pi * 10.0)


@pytest.mark.parametrize("element", [
    pam.Rubber(1e5, 20.0), pam.Hydraulic(**PHYSICAL, m_r=0.2, c_r=30.0),
    pam.Rational((2.0, 3e3, 2e6), (1e-3, 1.0)),
    pam.ActiveHydraulicCoefficients(A_A=1662e-6, **PAPER),
    pam.ParallelActive(pam.Rubber(2e5, 50.0), (3e5,), (1 / 600.0, 1.0)),
    pam.ParallelActive(pam.Hydraulic(**PHYSICAL), (3e5, 1e8), (1.0, 300.0, 4e4)),
])
def test_realisation_reproduces_the_transfer_functions(element):
    r = element.realisation()
    s = FREQUENCIES[1:]
    p0, p1, p2 = r.polynomial
    rest = np.array([(r.C @ np.linalg.solve(z * np.eye(len(r.A)) - r.A, r.B)).ravel()
                     if len(r.A) else np.zeros(r.B.shape[1]) for z in s])
    np.testing.assert_allclose(p0 + p1 * s + p2 * s**2 + rest[:, 0],
                               element.laplace_stiffness(s), rtol=1e-10)
    if element.is_active:
        np.testing.assert_allclose(r.d_a + rest[:, 1], element.laplace_actuator_stiffness(s), rtol=1e-10)
    assert len(r.A) == max(len(element.denominator),
                           len(getattr(element, "actuator_denominator", ()))) - 1 or \
        len(r.A) == len(element.denominator) + len(element.actuator_denominator) - 2


def test_active_hydraulic_paths_share_their_states():
    r = pam.ActiveHydraulicCoefficients(A_A=1662e-6, **PAPER).realisation()
    assert r.A.shape == (2, 2) and r.B.shape == (2, 2)


def test_parallel_active_from_tf_and_as_element():
    tf = control.tf([3e5], [1 / 600.0, 1])
    element = pam.ParallelActive.from_tf(control.tf([50.0, 2e5], [1.0]), tf)
    assert element.passive == pam.Rational((50.0, 2e5), (1.0,))
    np.testing.assert_allclose(element.laplace_actuator_stiffness(0.0), 3e5)
    assert pam.core.as_element(control.tf([1.0, 5.0], [1.0])) == pam.Rational((1.0, 5.0), (1.0,))


@pytest.mark.parametrize("build, message", [
    (lambda: pam.Rubber(-1.0, 2.0), "k = -1.0: must be >= 0"),
    (lambda: pam.Rubber(0.0, 0.0), "needs k > 0 or c > 0"),
    (lambda: pam.Rubber("280 N", 1.0), "k = '280 N': has dimension [mass] * [length] / [time] "
                                        "** 2, expected that of N/m"),
    (lambda: pam.Rubber(float("nan"), 1.0), "k = nan: must be finite"),
    (lambda: pam.Rational((1.0, 2.0), (1.0, -3.0)), "must be stable"),
    (lambda: pam.Rational((1.0, 2.0), (1.0, 0.0)), "must be stable"),
    (lambda: pam.Rational((1.0, 3.0, 2.0), (1.0, 1.0)), "share the root"),
    (lambda: pam.Rational((1.0, 1.0, 1.0, 1.0), (1.0,)), "at most 2 more powers of s"),
    (lambda: pam.Rational((0.0, 1.0), (1.0,)), "leading coefficient is 0"),
    (lambda: pam.Rational((-5.0,), (1.0,)), "static stiffness K(0) = -5 N/m must be >= 0"),
    (lambda: pam.Rational((-1.0, 0.0, 5.0), (1.0,)), "mass-like s^2 term -1 kg"),
    (lambda: pam.Rational((1.0, float("inf")), (1.0,)), "must be finite"),
    (lambda: pam.Rational((), (1.0,)), "must not be empty"),
    (lambda: pam.Rational((0.0,), (1.0,)), "zero polynomial"),
    (lambda: pam.Hydraulic(**{**PHYSICAL, "R_i": 0.0}), "R_i = 0.0: must be > 0"),
    (lambda: pam.Hydraulic(**{**PHYSICAL, "C_1": -1e-11}), "C_1 = -1e-11: must be > 0"),
    (lambda: pam.HydraulicCoefficients((1.0, 2.0, 3.0, 4.0), (1.0, 2.0), 1e-3, 1e5),
     "at most three coefficients"),
    (lambda: pam.ActiveHydraulicCoefficients(A_A=0.0, **PAPER), "A_A = 0.0: must be > 0"),
    (lambda: pam.ParallelActive(pam.Rubber(1e5, 1.0), (1.0, 2.0), (1.0,)),
     "must be a proper transfer function"),
    (lambda: pam.ParallelActive(pam.ActiveHydraulicCoefficients(A_A=1e-3, **PAPER), (1.0,),
                                (1.0,)), "must be a passive element"),
    (lambda: pam.ParallelActive("rubber", (1.0,), (1.0,)), "must be a mount element"),
    (lambda: pam.Rational.from_tf(control.tf([1.0], [1.0, 1.0], dt=0.1)), "continuous-time"),
])
def test_bad_elements_are_rejected_with_a_clear_message(build, message):
    with expect_error(message):
        build()


def _dense_damping(element, f_hz):
    omega = 2 * np.pi * f_hz
    return element.laplace_stiffness(1j * omega).imag / omega


# (K(s) numerator, denominator, bands of negative damping in Hz, worked out by hand)
_LEAD = 2 * np.pi * 10.0
_BANDS = [
    ([30.0, 280e3], [1.0], ()),                                        # k + c s
    ([-30.0, 280e3], [1.0], ((0.0, np.inf),)),                         # negative damping
    ([280e3 / _LEAD, 280e3], [1.0 / (4 * _LEAD), 1.0], ()),            # lead: passive
    ([280e3 / (4 * _LEAD), 280e3], [1.0 / _LEAD, 1.0], ((0.0, np.inf),)),  # lag: gives energy
    ([1.0, 0.0, 1e6], [1.0], ()),                                      # mass + spring, lossless
]


@pytest.mark.parametrize("numerator, denominator, bands", _BANDS)
def test_passivity_bands_of_simple_laws(numerator, denominator, bands):
    check = pam.passivity(numerator, denominator)
    assert check.passive == (not bands)
    np.testing.assert_allclose(np.array(check.negative_bands_hz).reshape(-1, 2),
                               np.array(bands).reshape(-1, 2))


def _absorber(c_negative):
    """A damper ``30 s`` with a branch of negative damping near 20 Hz (a finite band)."""
    w = 2 * np.pi * 20.0
    branch_num = np.array([-c_negative * 2 * 0.1 * w, 0.0, 0.0])  # -c (2 zeta w) s^2 ...
    den = np.array([1.0, 2 * 0.1 * w, w ** 2])                    # / (s^2 + 2 zeta w s + w^2)
    num = np.polyadd(np.polymul([30.0, 280e3], den), branch_num)  # c(w = 20 Hz) = 30 - c_neg
    return pam.Rational(num, den, allow_active=True)


@pytest.mark.parametrize("c_negative", [10.0, 60.0, 300.0, 3000.0])
def test_passivity_bands_agree_with_a_dense_grid(c_negative):
    """The root-based check against brute force: c(w) on 10^5 log points and its limits."""
    element = _absorber(c_negative)
    f = np.geomspace(1e-3, 1e5, 100_000)
    damping = _dense_damping(element, f)
    check = element.passivity()
    negative = damping < -1e-9 * np.abs(element.laplace_stiffness(2j * np.pi * f)) / (2 * np.pi * f)
    assert check.passive == (not negative.any())
    inside = np.zeros_like(negative)
    for low, high in check.negative_bands_hz:
        inside |= (f > low) & (f < high)
    edges = np.flatnonzero(negative != inside)
    assert edges.size <= 2 * len(check.negative_bands_hz)  # only at the band edges themselves
    assert check.min_damping <= damping.min() + 1e-9 * abs(damping.min())
    np.testing.assert_allclose(check.min_damping, min(damping.min(), 30.0), rtol=1e-3)
    assert check.passive == (c_negative < 30.0)


def test_a_non_passive_element_warns_unless_allowed(recwarn):
    with pytest.warns(pam.NonPassiveWarning, match=r"negative from 0 to inf Hz.*allow_active"):
        pam.Rational([-30.0, 280e3], [1.0])
    element = pam.Rational([-30.0, 280e3], [1.0], allow_active=True)
    assert not element.is_passive and element.passivity().min_damping == -30.0
    with pytest.warns(pam.NonPassiveWarning):
        pam.HydraulicCoefficients(alpha=(16.2, -103, 2590), beta=(2.12e-7, 1.36e-6, 8.18e-4),
                                  A_r=4123e-6, k_r=127.4e3)
    # the passive path of a ParallelActive was checked when it was built: no second warning
    pam.ParallelActive(element, [3e5], [1 / 600.0, 1.0])
    assert not [w for w in recwarn if w.category is pam.NonPassiveWarning]


def test_every_physical_element_is_passive():
    rng = np.random.default_rng(14)
    from conftest import random_element
    for _ in range(40):
        element = random_element(rng)
        check = element.passivity()
        assert check.passive, element
        f = np.geomspace(1e-2, 1e5, 20_000)
        assert _dense_damping(element, f).min() >= check.min_damping - 1e-9 * abs(check.min_damping)


@pytest.mark.parametrize("value", [1, "yes", None, 1.0])
def test_allow_active_must_be_a_boolean(value):
    with pytest.raises(pam.ModelTypeError, match=re.escape(f"allow_active = {value!r}: must be "
                                                           "True or False")):
        pam.Rational([30.0, 280e3], [1.0], allow_active=value)


def _printed_variants():
    p = PHYSICAL
    alpha = [p["C_2"] * p["A_r"] * p["I_i"], p["C_2"] * p["A_r"] * p["R_i"], p["A_r"]]
    beta = [p["I_i"] * p["C_1"] * p["C_2"], p["C_1"] * p["C_2"] * p["R_i"], p["C_1"] + p["C_2"]]
    alpha_typo = alpha[:2] + [p["A_r"] ** 2]                       # printed alpha_0 = A_r^2
    beta_typo = [beta[0], beta[1] * p["R_i"], beta[2]]              # printed beta_1 R_i
    return {"derived": (alpha, beta), "alpha_0 = A_r^2": (alpha_typo, beta),
            "beta_1 R_i": (alpha, beta_typo), "both typos": (alpha_typo, beta_typo)}


@pytest.mark.parametrize("variant", list(_printed_variants()))
def test_each_printed_typo_of_eq_11_is_told_apart_by_value(variant):
    """Every typo alone changes each path by more than 1 % somewhere in 0.5-120 Hz (10^10
    times the tolerance); the derivation matches Eqs. (7)-(10) to 1e-12 (built with
    allow_active so that no validation, only the value, decides)."""
    alpha, beta = _printed_variants()[variant]
    element = pam.ActiveHydraulicCoefficients(alpha, beta, A_r=PHYSICAL["A_r"], A_A=1.7e-3,
                                              k_r=PHYSICAL["k_r"], allow_active=True)
    s = FREQUENCIES[1:]
    passive = np.array([direct_solution(z, 1.0, 0.0, A_A=1.7e-3, **PHYSICAL) for z in s])
    active = np.array([direct_solution(z, 0.0, 1.0, A_A=1.7e-3, **PHYSICAL) for z in s])
    errors = [np.abs(element.laplace_stiffness(s) - passive) / np.abs(passive),
              np.abs(element.laplace_actuator_stiffness(s) - active) / np.abs(active)]
    if variant == "derived":
        assert max(e.max() for e in errors) < 1e-12
    else:
        assert min(e.max() for e in errors) > 1e-2


@pytest.mark.parametrize("numerator, denominator, bands_hz", [
    # a tiny negative damping is negative at every frequency, however small it looks at 1 rad/s
    ([-1e-4, 280e3], [1.0], ((0.0, np.inf),)),
    # k + c s / (1 + tau s)^2: Im K = c w (1 - tau^2 w^2) / |1 + j tau w|^4, negative above 1/tau
    (np.polyadd(280e3 * np.polymul([1e-3, 1.0], [1e-3, 1.0]), [300.0, 0.0]),
     np.polymul([1e-3, 1.0], [1e-3, 1.0]), ((1e3 / (2 * np.pi), np.inf),)),
    ([30.0, 280e3], [1.0], ()),
    ([0.0, 280e3], [1.0], ()),
])
def test_passivity_is_exact_near_zero_and_at_high_frequency(numerator, denominator, bands_hz):
    check = pam.passivity(numerator, denominator)
    assert check.passive == (not bands_hz)
    assert len(check.negative_bands_hz) == len(bands_hz)
    for got, expected in zip(check.negative_bands_hz, bands_hz):
        np.testing.assert_allclose(got, expected, rtol=1e-9)


@pytest.mark.parametrize("c_negative", [60.0, 300.0, 3000.0])
def test_the_least_damping_and_where_it_is_agree_with_a_dense_grid_in_hz(c_negative):
    """The smallest c(w) and its frequency, in Hz, against brute force on 10^6 points in Hz
    (the refinement works in log rad/s; its answer is given in Hz)."""
    element = _absorber(c_negative)
    f = np.geomspace(1.0, 400.0, 1_000_000)
    damping = _dense_damping(element, f)
    check = element.passivity()
    k = int(np.argmin(damping))
    np.testing.assert_allclose(check.min_damping, damping[k], rtol=1e-6)
    np.testing.assert_allclose(check.f_min_damping_hz, f[k], rtol=1e-4)
    assert 10.0 < check.f_min_damping_hz < 40.0        # the branch sits near 20 Hz
