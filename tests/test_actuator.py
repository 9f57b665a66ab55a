"""Actuator design: optimality, stroke limits, several actuators, phase maps, order tracking."""

import dataclasses

import numpy as np
import pytest
from conftest import expect_error

import pt_active_mount as pam
from pt_active_mount.analyses.actuator import REDUCTION_CAP_DB
from pt_active_mount.analyses._plausibility import PLAUSIBLE_STROKE

F = np.linspace(2.0, 50.0, 25)


def two_actuator_system():
    """park-singh-active with a second, tilted active mount near #3: no symmetry left.

    (On a symmetric layout two actuators can act identically on the targets;
    the design then uses the minimum-norm combination.)
    """
    system = pam.example("park-singh-active")
    m1 = system.mounts[0]
    m3 = dataclasses.replace(m1, name="m3", location=(-0.25, -0.15, -0.05),
                             angles_deg=(0.0, 10.0, 0.0))
    return system.replace(mounts=[m1, system.mounts[1], m3, system.mounts[3]])


def cost(design, commands, k):
    """The design's weighted cost at frequency index k for arbitrary commands (actuators, m)."""
    system_rows = [design.outputs.index(t) for t in design.targets]
    passive = design.passive[system_rows, k]
    # the actuator part is linear: recover H_A from the design itself
    H_A = _actuator_columns(design, k)
    y = passive + H_A[system_rows] @ commands
    return float(design.weights @ np.abs(y) ** 2)


_COLUMNS = {}


def _actuator_columns(design, k):
    key = (id(design), k)
    if key not in _COLUMNS:
        system = design._system
        frd = pam.frf(system, design.f_hz[k:k + 1],
                      inputs=[f"xa_{m}" for m in design.actuators],
                      outputs=list(design.outputs), method=design.method)
        _COLUMNS[key] = np.asarray(frd.frdata)[:, :, 0]
    return _COLUMNS[key]


def designed(system, **kwargs):
    design = pam.design_actuator(system, F, **kwargs)
    object.__setattr__(design, "_system", system)
    return design


@pytest.mark.parametrize("targets, weights", [(["rx"], None), (["rx", "z", "ry"], [1.0, 30.0, 2.0]),
                                              (["base_Fz", "base_Mx"], {"base_Mx": 10.0})])
def test_unconstrained_optimum_has_zero_gradient_and_beats_perturbations(targets, weights):
    system = two_actuator_system()
    design = designed(system, targets=targets, weights=weights)
    rng = np.random.default_rng(0)
    rows = [design.outputs.index(t) for t in targets]
    for k in range(0, len(F), 4):
        H_A = _actuator_columns(design, k)[rows]
        residual = design.residual[rows, k]
        gradient = H_A.conj().T @ (design.weights * residual)
        scale = np.linalg.norm(H_A) * np.linalg.norm(np.sqrt(design.weights) * design.passive[rows, k])
        assert np.linalg.norm(gradient) <= 1e-9 * scale
        best = cost(design, design.commands[:, k], k)
        for _ in range(20):
            step = (rng.normal(size=2) + 1j * rng.normal(size=2)) * 1e-3 * \
                (np.abs(design.commands[:, k]).max() + 1e-9)
            assert cost(design, design.commands[:, k] + step, k) >= best * (1 - 1e-12)


def test_one_actuator_cancels_one_target_exactly():
    design = pam.design_actuator(pam.example("park-singh-active"), F, targets=["rx"])
    k = design.outputs.index("rx")
    assert np.all(np.abs(design.residual[k]) <= 1e-10 * np.abs(design.passive[k]))
    # beyond 120 dB a reduction is round-off: it is capped there and reported as cancelled
    assert np.all(design.reduction_db("rx") == REDUCTION_CAP_DB)
    assert np.all(design.cancelled("rx")) and "cancelled" in design.table()
    assert not design.cancelled("x").any() and np.all(design.reduction_db("x") < 120.0)
    # the command that cancels rx is -T H_T / H_A
    frd = np.asarray(pam.frf(pam.example("park-singh-active"), F,
                             inputs=["T", "xa_m1"], outputs=["rx"]).frdata)
    np.testing.assert_allclose(design.commands[0], -100.0 * frd[0, 0] / frd[0, 1], rtol=1e-10)


def test_two_actuators_cancel_two_targets():
    design = pam.design_actuator(two_actuator_system(), F, targets=["rx", "z"])
    for target in ("rx", "z"):
        k = design.outputs.index(target)
        assert np.all(np.abs(design.residual[k]) <= 1e-9 * np.abs(design.passive[k]).max())
    assert design.commands.shape == (2, len(F))


@pytest.mark.parametrize("method", ["direct", "state-space"])
def test_design_is_the_same_whichever_method_underneath(method):
    system = two_actuator_system()
    reference = pam.design_actuator(system, F, targets=["rx", "ry", "y"], stroke_limit=0.4e-3)
    other = pam.design_actuator(system, F, targets=["rx", "ry", "y"], stroke_limit=0.4e-3,
                                method=method)
    np.testing.assert_allclose(other.commands, reference.commands, rtol=1e-7,
                               atol=1e-10 * np.abs(reference.commands).max())
    np.testing.assert_array_equal(other.at_limit, reference.at_limit)


def test_stroke_limit_one_actuator_meets_the_limit_and_beats_brute_force():
    system = pam.example("park-singh-active")
    free = designed(system, targets=["rx", "z"], weights=[1.0, 50.0])
    limit = 0.5 * np.median(free.amplitude)
    limited = designed(system, targets=["rx", "z"], weights=[1.0, 50.0], stroke_limit=limit)
    assert limited.at_limit.any() and not limited.at_limit.all()
    np.testing.assert_allclose(limited.amplitude[limited.at_limit], limit, rtol=1e-10)
    assert np.all(limited.amplitude <= limit * (1 + 1e-10))
    np.testing.assert_allclose(limited.commands[~limited.at_limit], free.commands[~limited.at_limit],
                               rtol=1e-9)
    phases = np.exp(1j * np.linspace(0, 2 * np.pi, 3601))
    radii = np.linspace(0, 1, 41)
    for k in np.flatnonzero(limited.at_limit[0]):
        best = cost(limited, limited.commands[:, k], k)
        grid = (limit * radii[:, None] * phases[None, :]).ravel()
        H_A = _actuator_columns(limited, k)
        rows = [limited.outputs.index(t) for t in limited.targets]
        y = limited.passive[rows, k][:, None] + H_A[rows, 0][:, None] * grid[None, :]
        brute = (limited.weights[:, None] * np.abs(y) ** 2).sum(axis=0)
        assert best <= brute.min() * (1 + 1e-9)


def test_stroke_limit_two_actuators_is_the_exact_constrained_optimum():
    system = two_actuator_system()
    targets = ["rx", "z", "ry"]
    free = designed(system, targets=targets)
    limit = 0.3 * np.median(free.amplitude)
    limited = designed(system, targets=targets, stroke_limit={"m1": limit, "m3": 2 * limit})
    limits = np.array([limit, 2 * limit])[:, None]
    assert np.all(limited.amplitude <= limits * (1 + 1e-10))
    np.testing.assert_allclose(limited.amplitude[limited.at_limit],
                               np.broadcast_to(limits, limited.amplitude.shape)[limited.at_limit],
                               rtol=1e-10)
    rng = np.random.default_rng(3)
    for k in range(len(F)):
        best = cost(limited, limited.commands[:, k], k)
        # random feasible commands (inside and on the disks) never do better
        r = np.sqrt(rng.uniform(0, 1, (2, 4000))) * limits
        r[:, :1000] = limits  # on the limits
        trial = r * np.exp(2j * np.pi * rng.uniform(size=(2, 4000)))
        H_A = _actuator_columns(limited, k)
        rows = [limited.outputs.index(t) for t in targets]
        y = limited.passive[rows, k][:, None] + H_A[rows] @ trial
        brute = (limited.weights[:, None] * np.abs(y) ** 2).sum(axis=0)
        assert best <= brute.min() * (1 + 1e-9)


def test_phase_map_optimum_is_the_exact_minimum():
    system = pam.example("park-singh-active")
    m = pam.phase_map(system, F, "m1", 1.0e-3, output="rx", phases_deg=np.arange(0, 360, 0.1))
    assert m.magnitude.shape == (len(F), 3600)
    assert np.all(m.optimum_magnitude <= m.magnitude.min(axis=1) * (1 + 1e-12))
    grid_best = m.phases_deg[np.argmin(m.magnitude, axis=1)]
    difference = np.abs((grid_best - m.optimum_phase_deg + 180) % 360 - 180)
    assert np.all(difference <= 0.1)
    np.testing.assert_allclose(m.passive_magnitude,
                               pam.harmonic_response(system, F).magnitude("rx"), rtol=1e-12)
    sweep = pam.phase_sweep(system, 20.0, "m1", 1.0e-3)
    np.testing.assert_allclose(sweep.magnitude[0], pam.phase_map(system, [20.0], "m1",
                                                                 1.0e-3).magnitude[0])


def test_decoupled_layout_coupling_report():
    """The paper's Fig. 12 point: quieting roll with the actuator couples z and ry."""
    design = pam.design_actuator(pam.example("park-singh-decoupled"), F, targets=["rx"],
                                 method="direct")
    report = design.coupling()
    assert set(report) == {"x", "y", "z", "ry", "rz"}
    for dof in ("z", "ry"):
        assert report[dof]["peak_passive"] == 0.0 and report[dof]["peak_residual"] > 0.0
        assert report[dof]["max_amplification_db"] is None and report[dof]["from_zero"]
    for dof in ("x", "y", "rz"):
        assert report[dof]["peak_residual"] == 0.0 and report[dof]["max_amplification_db"] == 0.0
    table = design.coupling_table()
    assert "max ampl. [dB]" in table and table.count("from 0") == 3  # z, ry and the legend
    assert "0 (by symmetry)" in table and "e-1" not in table.split("\n")[1]  # x: no round-off


def test_order_tracking_follows_the_firing_order():
    run = pam.design_along_run(pam.example("park-singh-active"), np.linspace(600, 3000, 9),
                             cylinders=6, torque=np.linspace(50, 150, 9))
    assert run.order == 3.0
    np.testing.assert_allclose(run.f_hz, 3.0 * np.linspace(600, 3000, 9) / 60.0)
    np.testing.assert_allclose(run.design.torque, np.linspace(50, 150, 9))
    single = pam.design_actuator(pam.example("park-singh-active"), [run.f_hz[4]],
                                 torque=100.0)
    np.testing.assert_allclose(run.design.commands[:, 4], single.commands[:, 0], rtol=1e-12)


def test_design_json_form():
    design = pam.design_actuator(pam.example("park-singh-active"), [10.0, 20.0], targets=["rx"],
                                 stroke_limit=1e-3)
    document = design.as_dict()
    assert list(document) == ["system", "targets", "stroke_limit", "frequency_hz", "actuators",
                              "residual", "reduction_db", "reduction_cap_db", "cancelled"]
    assert document["stroke_limit"] == 1e-3 and document["targets"] == ["rx"]
    assert document["reduction_cap_db"] == 120.0
    assert document["cancelled"]["rx"] == design.cancelled("rx").tolist()
    assert set(document["actuators"]["m1"]) == {"amplitude", "phase_deg"}
    assert "base_Fz" in document["residual"] and "x" in document["reduction_db"]


@pytest.mark.parametrize("call, message", [
    (lambda s: pam.design_actuator(pam.example("park-singh-passive"), F), "has no active mount"),
    (lambda s: pam.design_actuator(s, F, targets=["theta"]), "targets = ['theta']: 'theta' is not one of the outputs"),
    (lambda s: pam.design_actuator(s, F, targets=[]), "targets = []: give at least one of"),
    (lambda s: pam.design_actuator(s, F, weights=[-1.0]), "must be >= 0"),
    (lambda s: pam.design_actuator(s, F, weights=[0.0]), "at least one weight must be > 0"),
    (lambda s: pam.design_actuator(s, F, weights=[1.0, 2.0]), "2 weights for 1 targets"),
    (lambda s: pam.design_actuator(s, F, weights={"z": 1.0}), "not among the targets"),
    (lambda s: pam.design_actuator(s, F, stroke_limit=0.0), "must be > 0"),
    (lambda s: pam.design_actuator(s, F, stroke_limit={"m2": 1e-3}), "not among the actuators"),
    (lambda s: pam.design_actuator(s, F, actuators=["m3"]), "'m3' is not one of the active mounts"),
    (lambda s: pam.design_actuator(s, F, actuators=["m1", "m1"]), "['m1'] given twice"),
    (lambda s: pam.design_actuator(s, F, targets=["rx", "rx"]), "['rx'] given twice"),
    (lambda s: pam.design_actuator(s, F, targets=["rxx"]), "did you mean 'rx'"),
    (lambda s: pam.design_actuator(s, F, torque=[1.0, 2.0]), "one value per frequency"),
    (lambda s: pam.design_actuator(s, F, torque="100 kg"), "has dimension [mass]"),
    (lambda s: pam.design_actuator(s, F).reduction_db("q"), "output 'q': unknown"),
    (lambda s: pam.phase_map(s, F, "m1", -1e-3), "amplitude = -0.001: must be >= 0"),
    (lambda s: pam.phase_map(s, F, "m1", 1e-3, output="q"), "output 'q': unknown"),
    (lambda s: pam.phase_map(s, F, "m1", 1e-3, phases_deg=[]), "phases_deg = []"),
    (lambda s: pam.phase_sweep(s, F, "m1", 1e-3), "a phase sweep is at one frequency"),
    (lambda s: pam.engine_order(0), "cylinders = 0"),
    (lambda s: pam.engine_order(4, strokes=3), "strokes = 3: must be 2 or 4"),
    (lambda s: pam.design_along_run(s, [0.0, 1000.0]), "engine speeds must be > 0"),
])
def test_bad_design_requests(call, message):
    with expect_error(message):
        call(pam.example("park-singh-active"))


@pytest.mark.parametrize("seed", range(12))
def test_disk_constrained_solver_against_an_independent_optimiser(seed):
    """Random stacks of problems with 1-3 actuators, checked against scipy's SLSQP and the KKT."""
    from scipy.optimize import minimize

    from pt_active_mount.core import disk_least_squares as _disk_least_squares

    rng = np.random.default_rng(seed)
    k = 1 + seed % 3
    m = k + int(rng.integers(0, 3))
    A = rng.normal(size=(6, m, k)) + 1j * rng.normal(size=(6, m, k))
    A[:, :, -1] *= 10.0 ** rng.uniform(-2, 1)  # unequal actuator authority
    b = rng.normal(size=(6, m)) + 1j * rng.normal(size=(6, m))
    free = np.abs(-np.einsum("nkm,nm->nk", np.linalg.pinv(A), b))
    limits = np.median(free, axis=0) * rng.uniform(0.2, 0.9, size=k)
    X, at_limit = _disk_least_squares(A, b, limits)
    assert np.all(np.abs(X) <= limits * (1 + 1e-10))
    np.testing.assert_allclose(np.abs(X)[at_limit], np.broadcast_to(limits, X.shape)[at_limit],
                               rtol=1e-10)
    for n in range(len(A)):
        def cost(v, n=n):
            z = v[:k] + 1j * v[k:]
            return float(np.sum(np.abs(A[n] @ z + b[n]) ** 2))
        constraints = [{"type": "ineq", "fun": (lambda v, i=i: limits[i] ** 2 - v[i] ** 2
                                                 - v[k + i] ** 2)} for i in range(k)]
        reference = minimize(cost, np.zeros(2 * k), method="SLSQP", constraints=constraints,
                             options={"ftol": 1e-14, "maxiter": 500})
        ours = cost(np.concatenate([X[n].real, X[n].imag]))
        assert ours <= reference.fun * (1 + 1e-7)


@pytest.mark.parametrize("stroke_limit", [None, 1e-3])
def test_the_designed_commands_fed_back_reproduce_the_residual(stroke_limit):
    """An independent witness of the design: its amplitude and phase, given to
    harmonic_response as commands, reproduce the design's residual (and without a stroke
    limit cancel the single target)."""
    system = pam.example("park-singh-active")
    f = np.array([4.0, 9.0, 17.0, 33.0])
    design = pam.design_actuator(system, f, targets=["rx"], stroke_limit=stroke_limit)
    for k, frequency in enumerate(f):
        commands = {"m1": (float(design.amplitude[0, k]), float(design.phase_deg[0, k]))}
        response = pam.harmonic_response(system, [frequency], commands=commands,
                                         method="direct")
        np.testing.assert_allclose(response["rx"][0], design.residual[design.outputs.index("rx"), k],
                                   rtol=1e-8, atol=1e-14)
        if stroke_limit is None:
            assert abs(response["rx"][0]) < 1e-10 * abs(design.passive[
                design.outputs.index("rx"), k])


def test_the_roll_follows_the_crank_axis():
    """A transverse engine rolls in ry: designs and phase maps target it by default."""
    system = pam.example("park-singh-active")
    transverse = system.replace(crank_axis=(0.0, 1.0, 0.0), name="transverse")
    assert system.roll_dof == "rx" and transverse.roll_dof == "ry"
    assert pam.design_actuator(transverse, [20.0]).targets == ("ry",)
    assert pam.phase_map(transverse, [20.0], "m1", 1e-3).output == "ry"
    assert pam.design_along_run(transverse, [1200.0]).design.targets == ("ry",)


TRANSVERSE = pam.example("transverse-rod")
BAND = np.linspace(5.0, 200.0, 196)


def _designed(*args, **kwargs):
    """The design and the PlausibilityWarning messages it raised."""
    import warnings
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        design = pam.design_actuator(*args, **kwargs)
    # the modes' own judgement (light damping, once per system) is complex_modes', not the design's
    messages = [str(w.message) for w in caught if w.category is pam.PlausibilityWarning
                and "damped less than" not in str(w.message)]
    assert [w for w in caught if w.category is not pam.PlausibilityWarning] == []
    assert len(messages) == len(design.plausibility())
    return design, messages


def test_commands_beyond_any_stroke_warn_with_their_size():
    """Cancelling the rod force without a stroke limit takes tens of mm: a design, not a
    product; the warning gives the largest command, where, and what rises."""
    design, messages = _designed(TRANSVERSE, BAND, torque=60.0, targets=["F_rod_x"])
    assert design.reduction_db("F_rod_x").min() > 100          # exact: it is cancelled
    largest = design.amplitude.max()
    assert largest > 10 * PLAUSIBLE_STROKE
    [stroke] = [m for m in messages if "plausible stroke" in m]
    assert f"commands up to {1e3 * largest:.3g} mm (at " \
        f"{BAND[np.argmax(design.amplitude[0])]:.4g} Hz)" in stroke
    worst = max(row["max_amplification_db"] for row in design.coupling().values())
    assert f"rises by up to {worst:.1f} dB" in stroke and "stroke_limit" in stroke


def test_a_target_the_actuator_barely_moves_warns_of_little_authority():
    design, messages = _designed(TRANSVERSE, BAND, torque=60.0, targets=["ry"],
                                 stroke_limit=0.5e-3)
    median = np.median(design.reduction_db("ry"))
    assert median < 1.0
    [authority] = [m for m in messages if "little authority" in m]
    assert f"reduced by a median {median:.1f} dB over 5-200 Hz" in authority
    assert "the actuator at engine has little authority over ry" in authority
    [limited] = [m for m in messages if "stroke limit" in m]
    assert f"over {100 * design.at_limit.mean():.0f} % of the band" in limited


@pytest.mark.parametrize("stroke_limit, warned", [(1e-3, True), (5e-3, False)])
def test_a_design_held_at_its_stroke_over_most_of_the_band_warns(stroke_limit, warned):
    design, messages = _designed(pam.example("park-singh-active"), np.linspace(1.0, 50.0, 200),
                                 stroke_limit=stroke_limit)
    assert (design.at_limit.mean() > 0.5) == warned
    assert bool(messages) == warned
    if warned:
        assert messages == [f"park-singh-active: actuator m1: at its stroke limit of 1 mm over "
                            f"{100 * design.at_limit.mean():.0f} % of the band: the stroke, "
                            "not the optimum, sets the design there"]
