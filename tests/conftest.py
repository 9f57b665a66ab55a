"""Shared test helpers: random valid systems and eigenvalue matching; Hypothesis profiles."""

import importlib
import os

import numpy as np
import pytest
from hypothesis import settings
from scipy.optimize import linear_sum_assignment

import pt_active_mount as pam

# Hypothesis: the default profile is derandomised and keeps no example database, so every
# run (the README's, CI's) draws the same examples and a red example cannot come and go;
# HYPOTHESIS_PROFILE=random draws new examples, ten times as many, on demand.
settings.register_profile("fixed", derandomize=True, database=None, print_blob=True)
settings.register_profile("random", derandomize=False, database=None, print_blob=True)
HYPOTHESIS_PROFILE = os.environ.get("HYPOTHESIS_PROFILE", "fixed")
settings.load_profile(HYPOTHESIS_PROFILE)


def optional_import(name):
    """An optional extra's module: the test is skipped without it, unless PAM_REQUIRE_EXTRAS
    is set (CI's extras venv), where a missing extra fails."""
    if os.environ.get("PAM_REQUIRE_EXTRAS"):
        return importlib.import_module(name)
    return pytest.importorskip(name)


def scaled_examples(count):
    """``count`` Hypothesis examples in the fixed profile, ten times as many in ``random``."""
    return count * 10 if HYPOTHESIS_PROFILE == "random" else count


def match_eigenvalues(a, b):
    """Largest relative distance between two eigenvalue sets, optimally paired."""
    a, b = np.asarray(a), np.asarray(b)
    assert a.shape == b.shape, (a.shape, b.shape)
    distance = np.abs(a[:, None] - b[None, :])
    rows, cols = linear_sum_assignment(distance)
    return float(np.max(distance[rows, cols] / np.abs(a[rows])))


def random_inertia(rng):
    """A physical inertia tensor with products of inertia (from point masses)."""
    points = rng.normal(scale=0.2, size=(12, 3))
    masses = rng.uniform(1.0, 10.0, size=12)
    tensor = sum(m * (p @ p * np.eye(3) - np.outer(p, p)) for m, p in zip(masses, points))
    return masses.sum(), tensor


def random_element(rng, allow_active=True, allow_high_order=True):
    """A random valid element; ``allow_high_order=False`` keeps every K_TP(s) within 2/2."""
    kinds = ["rubber", "hydraulic", "coefficients", "rational2"]
    if allow_high_order:
        kinds.append("rational3")
    if allow_active:
        kinds += ["active", "active-coefficients", "parallel"]
    kind = kinds[rng.integers(len(kinds))]
    k = rng.uniform(5e4, 5e5)
    c = rng.uniform(10.0, 500.0)
    if kind == "rubber":
        return pam.Rubber(k, c)
    physical = dict(k_r=k, A_r=rng.uniform(2e-3, 6e-3), C_1=rng.uniform(1e-11, 5e-11),
                    C_2=rng.uniform(2e-10, 8e-10), I_i=rng.uniform(1e6, 5e6),
                    R_i=rng.uniform(5e7, 5e8))
    if allow_high_order:
        physical.update(c_r=rng.choice([0.0, c]), m_r=rng.choice([0.0, rng.uniform(0.05, 0.5)]))
    if kind == "hydraulic":
        return pam.Hydraulic(**physical)
    if kind == "active":
        return pam.ActiveHydraulic(A_A=rng.uniform(1e-3, 3e-3), **physical)
    # the coefficient forms from physical parameters, so that they stay passive
    alpha, beta = pam.Hydraulic(**physical).alpha_beta
    rubber = {key: physical[key] for key in ("k_r", "c_r", "m_r") if key in physical}
    if kind == "coefficients":
        return pam.HydraulicCoefficients(alpha, beta, A_r=physical["A_r"], **rubber)
    if kind == "active-coefficients":
        return pam.ActiveHydraulicCoefficients(alpha, beta, A_r=physical["A_r"], A_A=1.6e-3,
                                               **rubber)
    pole = rng.uniform(50.0, 400.0)
    if kind == "rational2":  # k (1 + s/z1)(1 + s/z2) / ((1 + s/p)(1 + s / 2p))
        zeros = pole * rng.uniform(0.3, 0.9, size=2)
        num = k * np.poly(-zeros) / np.prod(zeros)
        den = np.poly([-pole, -2 * pole]) / (2 * pole * pole)
        return pam.Rational(tuple(num), tuple(den))
    if kind == "rational3":  # numerator order 3 over denominator order 3
        zeros = pole * rng.uniform(0.3, 0.9, size=3)
        poles = pole * np.array([1.0, 1.7, 2.9])
        num = k * np.poly(-zeros) / np.prod(zeros)
        den = np.poly(-poles) / np.prod(poles)
        return pam.Rational(tuple(num), tuple(den))
    passive = pam.Rubber(k, c)
    return pam.ParallelActive(passive, (rng.uniform(1e4, 1e5),), (1.0 / pole, 1.0))


def random_system(seed, allow_high_order=True, mounts=None):
    """A random but valid system: 3 to 5 mounts around the CG, arbitrary orientations."""
    rng = np.random.default_rng(seed)
    mass, inertia = random_inertia(rng)
    count = mounts or int(rng.integers(3, 6))
    result = []
    for i in range(count):
        angle = 2 * np.pi * i / count + rng.uniform(-0.3, 0.3)
        location = (0.35 * np.cos(angle), 0.25 * np.sin(angle), rng.uniform(-0.15, 0.05))
        elements = {}
        active_used = False
        for axis in pam.AXES:
            if axis != "z" and rng.random() < 0.15:
                continue
            if axis != "z" and rng.random() < 0.7:
                elements[axis] = pam.Rubber(rng.uniform(5e4, 2e5), rng.uniform(10.0, 100.0))
                continue
            element = random_element(rng, allow_active=not active_used,
                                     allow_high_order=allow_high_order)
            active_used |= element.is_active
            elements[axis] = element
        result.append(pam.Mount(f"m{i + 1}", location, angles_deg=rng.uniform(-40, 40, 3),
                                **elements))
    axis = rng.normal(size=3)
    try:
        return pam.MountingSystem(pam.RigidBody(mass, inertia), result,
                                  crank_axis=axis / np.linalg.norm(axis), name=f"random-{seed}")
    except pam.ModelError:  # too few axes restrain the body: give every mount all three
        full = [pam.Mount(m.name, m.location, *(e or pam.Rubber(1e5, 20.0) for e in m.elements),
                          angles_deg=m.angles_deg) for m in result]
        return pam.MountingSystem(pam.RigidBody(mass, inertia), full,
                                  crank_axis=axis / np.linalg.norm(axis), name=f"random-{seed}")


@pytest.fixture
def close_figures():
    """Close every matplotlib figure a test made."""
    yield
    import matplotlib.pyplot as plt
    plt.close("all")


def actuator_only_poles(system):
    """Poles of actuator paths that do not share the passive path's states.

    The extended form of Eq. (27) holds the passive dynamics only; the state
    space also holds these poles (driven by x_A alone).
    """
    poles = []
    for mount in system.mounts:
        for element in mount.elements:
            if element is not None and element.is_active:
                den_p = np.asarray(element.denominator)
                den_a = np.asarray(element.actuator_denominator)
                if len(den_p) == len(den_a) and np.allclose(den_p / den_p[0], den_a / den_a[0]):
                    continue
                poles += list(np.roots(den_a))
    return np.array(poles, dtype=complex)


def response_difference(system, a, b):
    """Largest difference of two (outputs, inputs, frequencies) responses, relative, unit-consistent.

    For each input, the body motion is compared in the kinetic-energy norm
    ``sqrt(dq^H M dq)`` against the largest motion over frequency, and the
    element forces and point displacements as vectors against their largest
    norm; so channels that vanish exactly (a decoupled layout) are judged
    against the physical scale of the response, not against zero.
    """
    a, b = np.asarray(a), np.asarray(b)
    names = system.output_names
    worst = 0.0
    M = system.mass_matrix()
    for i in range(a.shape[1]):
        dq, q = a[:6, i] - b[:6, i], b[:6, i]
        energy = lambda v: np.sqrt(np.abs(np.einsum("kf,kl,lf->f", v.conj(), M, v)))
        worst = max(worst, energy(dq).max() / energy(q).max())
        for group in (system.force_output_names, system.point_output_names):
            rows = [names.index(n) for n in group]
            if rows:
                scale = np.linalg.norm(b[rows, i], axis=0).max()
                if scale > 0:
                    worst = max(worst, np.linalg.norm(a[rows, i] - b[rows, i], axis=0).max()
                                / scale)
    return float(worst)


#: Messages of the bad-input cases that are wrong *types* (ModelTypeError); every other
#: bad-input case in the parametrised tables is a wrong *value* (exactly ModelError).
TYPE_ERROR_MESSAGES = {
    "one value per frequency", "must be a number", "must be a 3x3 array",
    "must be a MountingSystem or a RigidBody",
    "must be a real number, not str", "must be a mount element", "must be a Mode or a mode index",
    "is not a HarmonicResponse", "f_hz = '10 Hz'", "torque = '100': must be a real number",
    "must be numbers", "must be a concurrent", "body = 'body': must be a RigidBody",
    "unknown arguments", "must be a 1-D array of times", "must be a dict order",
    "base = [('xb_z', 0.001)]: must be a dict", "shapes = [array(",
    "receiver = 'body': must be a ModalReceiver", "between = 'base': must be a pair",
    "bodies['subframe'] = RigidBody(", "cg = (0.0, 0.0): must be 3", "system = 3: must be a control.StateSpace", "base = 3: must be a dict input", "base_motion = 1: must be True or False",
}


def expect_error(message):
    """``pytest.raises`` for exactly the error type of a bad-input case, matching its message."""
    import re

    import pytest

    import pt_active_mount as pam

    expected = pam.ModelTypeError if message in TYPE_ERROR_MESSAGES else pam.ModelError
    return _Exactly(pytest.raises(expected, match=re.escape(message)), expected)


class _Exactly:
    def __init__(self, context, expected):
        self.context, self.expected = context, expected

    def __enter__(self):
        self.info = self.context.__enter__()
        return self.info

    def __exit__(self, *exc):
        handled = self.context.__exit__(*exc)
        assert type(self.info.value) is self.expected, (type(self.info.value), self.expected)
        return handled


def pytest_collection_modifyitems(items):
    """The example scripts' tests last: their runs, in the background, are done by then."""
    items.sort(key=lambda item: item.path.name == "test_examples.py")


def pytest_collection_finish(session):
    """Start the example scripts in the background once the session will test them."""
    for item in session.items:
        if item.path.name == "test_examples.py":
            item.module.background_runs()
            break


def peer_python():
    """The python of the field's peer packages (sdypy-EMA, pyFBS), in a venv of their own
    (`.ci/run` makes it and names it in PAM_PEERS_PYTHON): skipped without one, failed in CI."""
    python = os.environ.get("PAM_PEERS_PYTHON")
    if python:
        return python
    if os.environ.get("CI"):
        pytest.fail("PAM_PEERS_PYTHON is not set in CI: .ci/run makes the peers' venv")
    pytest.skip("the peers' comparison needs PAM_PEERS_PYTHON, a python with sdypy-EMA and "
                "pyFBS (bash .ci/run makes one)")
