"""Filtered-x LMS (pt_active_mount.analyses.adaptive): it converges to design_actuator's
optimum, its exact step bound separates convergence from divergence, saturation holds."""

import dataclasses
import re

import numpy as np
import pytest
from numpy.testing import assert_allclose

import pt_active_mount as pam
from pt_active_mount.analyses.adaptive import _STEP_BOUND

DT, RPM = 5e-4, 1500.0
ACTIVE = pam.example("park-singh-active")


def _two_actuators():
    m1, m2 = ACTIVE.mounts[0], ACTIVE.mounts[1]
    return ACTIVE.replace(mounts=[m1, dataclasses.replace(m2, z=m1.z), *ACTIVE.mounts[2:]],
                          name="two-actuators")


def _demodulated(run, order, periods=20):
    """The error phasor over the last whole periods of an order (lock-in)."""
    f = order * RPM / 60.0
    n = int(round(periods / (f * DT)))
    psi = 2 * np.pi * f * run.t[-n:]
    return 2 * np.mean(run.errors[:, -n:] * np.exp(-1j * psi), axis=1)


@pytest.mark.parametrize("system, orders, targets, duration", [
    (ACTIVE, {2.0: (100.0, 0.0)}, ["rx"], 14.0),
    (ACTIVE, {2.0: (100.0, 0.0), 4.0: (30.0, 45.0)}, ["rx"], 14.0),
    (ACTIVE, {2.0: (100.0, 0.0)}, ["rx", "ry"], 14.0),
    # two actuators on a nearly collinear pair of paths: the slow direction needs longer
    (_two_actuators(), {2.0: (100.0, 0.0)}, ["rx", "ry"], 45.0),
    (_two_actuators(), {2.0: (100.0, 0.0), 4.0: (30.0, -60.0)}, ["rx", "ry"], 90.0),
], ids=["1 order, 1 actuator", "2 orders", "2 errors", "2 actuators", "2 orders, 2 actuators"])
def test_converged_commands_equal_the_least_squares_optimum(system, orders, targets, duration):
    t = np.arange(0.0, duration, DT)
    bound = pam.step_bound(system, RPM, list(orders), targets, dt=DT)
    run = pam.fxlms(system, t, RPM, orders, targets=targets, step=0.9 * bound)
    assert not run.diverged
    for k, (order, (amplitude, _)) in enumerate(orders.items()):
        design = pam.design_actuator(system, [order * RPM / 60.0], torque=amplitude,
                                     targets=targets)
        expected = design.commands[:, 0]  # both against the torque order's own phase
        np.testing.assert_allclose(run.final_commands()[k], expected,
                                   rtol=1e-3, atol=1e-3 * np.abs(expected).max())
        residual = np.array([design.residual[design.outputs.index(e), 0] for e in targets])
        scale = max(np.abs([design.passive[design.outputs.index(e), 0] for e in targets]))
        np.testing.assert_allclose(np.abs(_demodulated(run, order)), np.abs(residual),
                                   atol=2e-3 * scale)


def test_a_step_above_the_bound_diverges_and_says_so():
    t = np.arange(0.0, 20.0, DT)
    bound = pam.step_bound(ACTIVE, RPM, [2.0], dt=DT)
    stable = pam.fxlms(ACTIVE, t, RPM, {2.0: (100.0, 0.0)}, step=0.8 * bound)
    with pytest.warns(RuntimeWarning, match="unstable at 1500 rpm: spectral radius 1.00"):
        unstable = pam.fxlms(ACTIVE, t, RPM, {2.0: (100.0, 0.0)}, step=3.0 * bound)
    assert not stable.diverged and stable.t[-1] == t[-1] and stable.spectral_radius < 1
    assert unstable.diverged and unstable.t[-1] < t[-1] and unstable.spectral_radius > 1
    assert "diverged at t =" in unstable.message and "the error grows by e every" in \
        unstable.message and "DIVERGED" in unstable.table()
    assert np.all(np.isfinite(unstable.errors))
    assert 0 < bound < _STEP_BOUND  # far below the averaging bound: the path is slow


def test_the_stroke_limit_is_honoured():
    t = np.arange(0.0, 4.0, DT)
    limit = 1e-3  # the optimum needs about 3.2 mm at 50 Hz
    run = pam.fxlms(ACTIVE, t, RPM, {2.0: (100.0, 0.0)}, stroke_limit=limit, leak=1e-4)
    assert np.abs(run.commands).max() <= limit and run.saturated.any()
    assert "stroke limit clipped" in run.message


def test_a_run_up_reduces_the_roll():
    t = np.arange(0.0, 6.0, DT)
    rpm = pam.rpm_ramp(t, 1400.0, 1600.0)
    run = pam.fxlms(ACTIVE, t, rpm, {2.0: (100.0, 0.0)})
    n = len(t) // 10
    assert not run.diverged
    assert np.sqrt(np.mean(run.errors[0, -n:] ** 2)) < 0.5 * np.sqrt(np.mean(run.errors[0, :n] ** 2))


@pytest.mark.parametrize("kwargs, message", [
    (dict(torque_orders={}), "must be a dict order"),
    (dict(torque_orders={2.0: 100.0}), "must be (amplitude_Nm, phase_deg)"),
    (dict(torque_orders={80.0: (100.0, 0.0)}), "it would alias"),
    (dict(actuators=["m2"]), "'m2' is not one of the active mounts"),
    (dict(actuators=["m1", "m1"]), "['m1'] given twice"),
    (dict(targets=["q"]), "targets = ['q']: 'q' is not one of the outputs"),
    (dict(step=-1.0), "step = -1.0: must be > 0"),
    (dict(leak=1.0), "leak = 1.0: must be < 1"),
    (dict(stroke_limit=0.0), "stroke_limit = 0.0: must be > 0"),
])
def test_bad_fxlms_requests(kwargs, message):
    arguments = dict(torque_orders={2.0: (100.0, 0.0)}, **kwargs) if "torque_orders" not in \
        kwargs else kwargs
    with pytest.raises((pam.ModelError, pam.ModelTypeError), match=re.escape(message)):
        pam.fxlms(ACTIVE, np.arange(0.0, 0.1, DT), RPM, **arguments)


def test_through_an_actuator_model_it_converges_to_the_same_stroke_and_honours_the_current():
    coil = pam.VoiceCoilActuator(0.05, 2e5, 20.0, 50.0, stroke_limit=2e-3, force_limit=500.0)
    t = np.arange(0.0, 14.0, DT)
    run = pam.fxlms(ACTIVE, t, RPM, {2.0: (100.0, 0.0)}, actuator_models={"m1": coil},
                    step=0.9 * pam.step_bound(ACTIVE, RPM, [2.0], dt=DT,
                                              actuator_models={"m1": coil}))
    optimum = pam.design_actuator(ACTIVE, [50.0], torque=100.0, targets=["rx"]).commands[0, 0]
    # the converged current times the coil's stroke per ampere is the optimal stroke
    stroke = run.final_commands()[0, 0] * complex(coil.laplace_stroke_per_input(2j * np.pi * 50.0))
    np.testing.assert_allclose(stroke, optimum, rtol=2e-3)
    assert run.command_units == ("A",) and set(run.monitors) == {"xa_m1", "i_m1", "Fa_m1"}
    assert run.limits["xa_m1"]["exceeded"] and "beyond the actuator limits: xa_m1" in run.message
    limited = pam.fxlms(ACTIVE, t[:4000], RPM, {2.0: (100.0, 0.0)}, actuator_models={
        "m1": pam.VoiceCoilActuator(0.05, 2e5, 20.0, 50.0, current_limit=4.0)})
    assert np.abs(limited.commands).max() <= 4.0 and limited.saturated.any()
    assert isinstance(run.response, pam.TimeResponse) and "cmd_m1" in run.response.output_labels


def test_a_step_in_rpm_is_followed():
    t = np.arange(0.0, 16.0, DT)
    rpm = np.where(t < 8.0, 1500.0, 1560.0)
    run = pam.fxlms(ACTIVE, t, rpm, {2.0: (100.0, 0.0)})
    optimum = pam.design_actuator(ACTIVE, [52.0], torque=100.0, targets=["rx"]).commands[0, 0]
    np.testing.assert_allclose(run.final_commands()[0, 0], optimum, rtol=2e-2)
    assert not run.diverged



def test_just_above_the_bound_the_verdict_is_unstable_before_the_run():
    """1.1x the bound: the error grows slowly; the run says so from the spectral radius (its
    growth time from the radius matches the error's own growth)."""
    t = np.arange(0.0, 6.0, DT)
    bound = pam.step_bound(ACTIVE, RPM, [2.0], dt=DT)
    with pytest.warns(RuntimeWarning, match="unstable"):
        run = pam.fxlms(ACTIVE, t, RPM, {2.0: (100.0, 0.0)}, step=1.1 * bound)
    assert "unstable at 1500 rpm" in run.message and run.spectral_radius > 1.0
    # and the error does grow: its envelope over the last seconds rises
    envelope = [np.abs(run.errors[0, (t >= a) & (t < a + 0.5)]).max() for a in (4.0, 5.5)]
    assert envelope[1] > envelope[0]


def test_no_stable_step_with_a_path_model_180_degrees_off():
    with pytest.raises(pam.ModelError, match=r"no stable step: .* off the plant's by up to "
                                             r"180 deg"):
        pam.step_bound(ACTIVE, RPM, [2.0], dt=DT, path_phase_deg=180.0)
    with pytest.raises(pam.ModelError, match="no stable step"):
        pam.fxlms(ACTIVE, np.arange(0.0, 0.1, DT), RPM, {2.0: (100.0, 0.0)},
                  path_phase_deg=180.0)


def test_a_first_sample_at_a_zero_crossing_is_no_divergence():
    """The blow-up is judged against the uncontrolled error amplitude, not sample one."""
    # the first sample is linear in the torque phasor: A cos(phi) + B sin(phi), zero at
    # phi = atan2(-A, B)
    short = np.arange(0.0, 0.02, DT)
    A = pam.fxlms(ACTIVE, short, RPM, {2.0: (100.0, 0.0)}).errors[0, 0]
    B = pam.fxlms(ACTIVE, short, RPM, {2.0: (100.0, 90.0)}).errors[0, 0]
    amplitude = np.hypot(A, B)
    run = pam.fxlms(ACTIVE, np.arange(0.0, 1.0, DT), RPM,
                    {2.0: (100.0, float(np.degrees(np.arctan2(-A, B))))})
    assert abs(run.errors[0, 0]) < 1e-9 * amplitude
    assert not run.diverged and "ran to the end" in run.message


def test_a_run_shorter_than_the_weakest_direction_needs_warns():
    system = _two_actuators()
    with pytest.warns(RuntimeWarning, match=r"shorter than the loop needs: .*eigenvalue "
                                            r"spread 3.9"):
        run = pam.fxlms(system, np.arange(0.0, 1.0, DT), RPM, {2.0: (100.0, 0.0)},
                        targets=["rx", "ry"])
    assert run.time_constant > 1.0 / 4.6


def test_with_a_residual_the_mean_weights_are_the_optimum_and_a_slow_step_says_it_is_slow():
    """Two errors, one actuator: a residual remains, the weights ripple about the optimum.

    At 0.9x the bound the mean over the last revolutions is the least-squares optimum
    to 1e-4 and the ripple is 1e-4; at 0.1x the 14 s run is too short, and says so
    (4.6 time constants are 25 s): what looks like a bias growing as the step shrinks is
    a loop that has not converged yet.
    """
    t = np.arange(0.0, 14.0, DT)
    targets = ["rx", "ry"]
    bound = pam.step_bound(ACTIVE, RPM, [2.0], targets, dt=DT)
    optimum = pam.design_actuator(ACTIVE, [2.0 * RPM / 60.0], torque=100.0,
                                  targets=targets).commands[0, 0]
    run = pam.fxlms(ACTIVE, t, RPM, {2.0: (100.0, 0.0)}, targets=targets, step=0.9 * bound)
    assert abs(run.final_commands()[0, 0] - optimum) < 1e-4 * abs(optimum)
    assert run.weight_ripple < 1e-3 and "swing about it by" in run.table()
    with pytest.warns(RuntimeWarning, match="shorter than the loop needs"):
        slow = pam.fxlms(ACTIVE, t, RPM, {2.0: (100.0, 0.0)}, targets=targets,
                         step=0.1 * bound)
    assert 4.6 * slow.time_constant > t[-1]


# -- the block-exact recursion against the sample-by-sample loop it replaced --------------

def _loop(Ad, Bd, Cd, Dd, x, torque, phasors, paths, mu, leak, clip, n_e, scale_e):
    """The filtered-x LMS as it was written first: one sample at a time, complex weights."""
    n_o, count, _, n_a = paths.shape
    W = np.zeros((n_o, n_a), dtype=complex)
    errors, commands = np.zeros((n_e, count)), np.zeros((n_a, count))
    watched, saturated = np.zeros((len(Cd) - n_e, count)), np.zeros((n_a, count), bool)
    history = np.zeros((count, n_o, n_a), dtype=complex)
    for k in range(count):
        u = (W * phasors[:, k, None]).real.sum(axis=0)
        clipped = np.clip(u, -clip, clip)
        saturated[:, k] = clipped != u
        inputs = np.concatenate([[torque[k]], clipped])
        y = Cd @ x + Dd @ inputs
        e = y[:n_e]
        x = Ad @ x + Bd @ inputs
        errors[:, k], commands[:, k], watched[:, k] = e, clipped, y[n_e:]
        filtered = paths[:, k] * phasors[:, k, None, None]
        gradient = np.einsum("e,oea->oa", e, filtered.real) \
            - 1j * np.einsum("e,oea->oa", e, filtered.imag)
        W = (1.0 - leak) * W - mu[:, None] * gradient
        history[k] = W
        if not np.all(np.isfinite(e)) or np.abs(e).max() > 1e6 * scale_e:
            return (errors[:, :k + 1], commands[:, :k + 1], watched[:, :k + 1],
                    history[:k + 1], saturated[:, :k + 1], k)
    return errors, commands, watched, history, saturated, None


def _random_loop(seed, n_o, n_a, n_e, count, clip, step=0.003, leak=1e-4):
    """A random stable plant (spectral radius 0.98) in a run-up, with its exact paths.

    The filtered references use the plant's own path at each order's frequency
    per sample, and the steps are normalised as `fxlms` does: the loop
    converges for ``step = 0.003`` and blows up for 5 (0.1 is already too much
    for some of these plants' transients).
    """
    rng = np.random.default_rng(seed)
    n_x, n_m = 9, 2
    Q, _ = np.linalg.qr(rng.normal(size=(n_x, n_x)))
    Ad = Q @ np.diag(rng.uniform(0.5, 0.98, n_x)) @ Q.T
    Bd = rng.normal(size=(n_x, 1 + n_a))
    Cd, Dd = rng.normal(size=(n_e + n_m, n_x)), 0.1 * rng.normal(size=(n_e + n_m, 1 + n_a))
    increments = np.linspace(0.05, 0.2, count)
    orders = rng.uniform(1.0, 3.0, n_o)
    psi = orders[:, None] * np.cumsum(increments)[None, :] \
        + rng.uniform(0, 2 * np.pi, n_o)[:, None]
    torque = np.cos(psi).sum(axis=0)
    z = np.exp(1j * orders[:, None] * increments[None, :])                 # (o, t)
    resolvent = np.linalg.solve(z[..., None, None] * np.eye(n_x) - Ad, Bd[:, 1:])
    paths = Cd[:n_e] @ resolvent + Dd[:n_e, 1:]                            # (o, t, e, a)
    middle = paths[:, count // 2]
    lam = np.linalg.eigvalsh(np.conj(np.swapaxes(middle, 1, 2)) @ middle).max(axis=1) / 2
    return (Ad, Bd, Cd, Dd, np.zeros(n_x), torque, np.exp(1j * psi), paths, step / lam, leak,
            np.full(n_a, clip), n_e, 1.0)


@pytest.mark.parametrize("seed, n_o, n_a, n_e, clip, step", [
    (0, 1, 1, 1, None, 0.003), (1, 2, 1, 1, None, 0.003), (2, 2, 2, 3, None, 0.003),
    (3, 1, 1, 1, 0.7, 0.003), (4, 2, 2, 2, 0.8, 0.003), (5, 3, 2, 1, 0.3, 0.003),
    (6, 1, 1, 2, None, 5.0)],
    ids=["1 order", "2 orders", "2x2x3", "clipped", "clipped 2x2", "clipped hard",
         "diverges"])
def test_the_block_exact_recursion_is_the_sample_by_sample_loop(seed, n_o, n_a, n_e, clip,
                                                                step):
    """Across blocks (5000 samples: three blocks of 2048), clipping and divergence alike.

    ``clip``: none, or the quantile of the unclipped run's commands it clips at.
    """
    from pt_active_mount.analyses.adaptive import _BLOCK, _adapt
    arguments = _random_loop(seed, n_o, n_a, n_e, 5000, np.inf, step)
    if clip is not None:
        free = np.abs(_loop(*arguments)[1])
        arguments = arguments[:10] + (np.quantile(free, clip, axis=1),) + arguments[11:]
    assert 5000 > 2 * _BLOCK
    fast, slow = _adapt(*arguments), _loop(*arguments)
    assert fast[5] == slow[5]
    assert (fast[5] is None) == (step < 1)            # converging runs end, the other blows up
    for a, b in zip(fast[:4], slow[:4]):
        assert a.shape == b.shape
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-12 * np.abs(b).max())
    np.testing.assert_array_equal(fast[4], slow[4])
    if clip is not None:
        assert 0.05 < slow[4].mean() < 0.95           # the clip acted, and not always


def test_order_reductions_of_a_run():
    """dB of the first over the last demodulated window; None without an error; {} too short."""
    system = pam.example("park-singh-active")
    t = np.arange(0.0, 2.0, 2e-4)
    with pytest.warns(RuntimeWarning):
        run = pam.fxlms(system, t, 1500.0, {2.0: (100.0, 0.0)})
        quiet = pam.fxlms(system, t, 1500.0, {2.0: (0.0, 0.0)})
    assert quiet.order_reductions() == {"rx": {2.0: None}}  # no torque: nothing to reduce
    reductions = run.order_reductions()
    track = pam.track_orders(run.t, run.errors[0], np.full(len(t), 1500.0), [2.0])
    first, last = np.abs(track.phasors[0, [0, -1]])
    assert_allclose(reductions["rx"][2.0], 20 * np.log10(first / last), rtol=1e-12)
    assert reductions["rx"][2.0] > 5.0
    assert run.order_reductions(revolutions=30.0) == {}   # two 30-turn windows need 2.4 s


# -- the numbers of the verdict against the run's own weights and errors ------------------

def _optimum(targets):
    return pam.design_actuator(ACTIVE, [2.0 * RPM / 60.0], torque=100.0,
                               targets=targets).commands[0, 0]


@pytest.mark.parametrize("fraction", [0.1, 0.3])
def test_the_stated_time_constant_is_the_weights_own_decay(fraction):
    """The weights' distance from the optimum decays as exp(-t / tau): tau fitted to the
    run (from 30 % down to 0.3 % of the optimum) against the stated one."""
    t = np.arange(0.0, 6.0, DT)
    bound = pam.step_bound(ACTIVE, RPM, [2.0], ["rx"], dt=DT)
    with pytest.warns(RuntimeWarning) if fraction == 0.1 else _no_warning():
        run = pam.fxlms(ACTIVE, t, RPM, {2.0: (100.0, 0.0)}, targets=["rx"],
                        step=fraction * bound)
    optimum = _optimum(["rx"])
    distance = np.abs(run.weights[:, 0, 0] - optimum) / abs(optimum)
    inside = (distance < 0.3) & (distance > 0.003)
    slope = np.polyfit(run.t[inside], np.log(distance[inside]), 1)[0]
    assert_allclose(run.time_constant, -1.0 / slope, rtol=0.01)
    numbers = re.search(r"time constant ([0-9.]+) s .* to 1 % in about ([0-9.]+) s",
                        run.message)
    assert_allclose([float(numbers[1]), float(numbers[2])],
                    [run.time_constant, 4.6 * run.time_constant], rtol=5e-3)   # 3 digits


def _no_warning():
    import contextlib
    import warnings as _warnings

    @contextlib.contextmanager
    def strict():
        with _warnings.catch_warnings():
            _warnings.simplefilter("error", RuntimeWarning)
            yield
    return strict()


def test_the_stated_growth_time_is_the_errors_own_growth():
    """1.1x the bound: the error's envelope over the second half of a 20 s run grows by e
    in the time the verdict states (from the spectral radius), to 10 %."""
    t = np.arange(0.0, 20.0, DT)
    bound = pam.step_bound(ACTIVE, RPM, [2.0], ["rx"], dt=DT)
    with pytest.warns(RuntimeWarning, match="grows by e every"):
        run = pam.fxlms(ACTIVE, t, RPM, {2.0: (100.0, 0.0)}, targets=["rx"],
                        step=1.1 * bound)
    stated = float(re.search(r"grows by e every ([0-9.]+) s", run.message)[1])
    assert_allclose(stated, DT / np.log(run.spectral_radius), rtol=5e-3)
    width = int(0.05 / DT)
    count = run.t.size // width
    envelope = np.abs(run.errors[0, :count * width]).reshape(count, width).max(axis=1)
    middle = run.t[:count * width].reshape(count, width).mean(axis=1)
    late = slice(count // 2, None)
    measured = 1.0 / np.polyfit(middle[late], np.log(envelope[late]), 1)[0]
    assert_allclose(stated, measured, rtol=0.1)


def test_final_commands_are_the_mean_of_the_ripple_not_its_last_sample():
    """Two errors, one actuator: the weights ripple about the optimum at twice the order
    frequency (10 ms). Ending the run a quarter and a half ripple later moves the last
    sample by the ripple; the mean over whole revolutions stays on the optimum."""
    targets = ["rx", "ry"]
    bound = pam.step_bound(ACTIVE, RPM, [2.0], targets, dt=DT)
    optimum = _optimum(targets)
    last, mean, ripple = [], [], []
    for end in (14.0, 14.0025, 14.005, 14.0075):
        run = pam.fxlms(ACTIVE, np.arange(0.0, end, DT), RPM, {2.0: (100.0, 0.0)},
                        targets=targets, step=0.9 * bound)
        last.append(abs(run.weights[-1, 0, 0] - optimum) / abs(optimum))
        mean.append(abs(run.final_commands()[0, 0] - optimum) / abs(optimum))
        ripple.append(run.weight_ripple)
    assert max(last) - min(last) > 0.3 * max(ripple)   # the last sample swings with it
    assert max(mean) - min(mean) < 0.01 * (max(last) - min(last))     # the mean does not
    assert max(mean) < 1e-4                            # and sits on the optimum


def test_the_run_starts_in_the_torque_s_periodic_steady_state():
    """Before the weights move, the error is the passive response to the torque order from
    python-control's frequency response of the state space, with no start-up transient."""
    import control
    t = np.arange(0.0, 0.02, DT)
    bound = pam.step_bound(ACTIVE, RPM, [2.0], ["rx"], dt=DT)
    with pytest.warns(RuntimeWarning, match="shorter than the loop needs"):
        run = pam.fxlms(ACTIVE, t, RPM, {2.0: (100.0, 30.0)}, targets=["rx"],
                        step=1e-6 * bound)
    ss = pam.state_space(ACTIVE)
    w = 2 * np.pi * 2.0 * RPM / 60.0
    H = control.frequency_response(ss[ss.output_labels.index("rx"), ss.input_labels.index("T")],
                                   [w]).complex.ravel()[0]
    passive = (H * 100.0 * np.exp(1j * np.radians(30.0)) * np.exp(1j * w * t)).real
    assert_allclose(run.errors[0], passive, rtol=0, atol=5e-3 * np.abs(passive).max())


def test_a_run_that_starts_later_is_the_same_run():
    """Times from 5 s instead of 0 (a logger's clock): the crank angle, the step and the
    steady state are those of the run from 0; the errors and weights are the same."""
    t = np.arange(0.0, 0.5, DT)
    with pytest.warns(RuntimeWarning):
        first = pam.fxlms(ACTIVE, t, RPM, {2.0: (100.0, 0.0)}, targets=["rx"])
    with pytest.warns(RuntimeWarning):
        later = pam.fxlms(ACTIVE, t + 5.0, RPM, {2.0: (100.0, 0.0)}, targets=["rx"])
    assert_allclose(later.errors, first.errors, rtol=1e-6, atol=1e-9 * np.abs(first.errors).max())
    assert_allclose(later.weights, first.weights, rtol=1e-6,
                    atol=1e-9 * np.abs(first.weights).max())
