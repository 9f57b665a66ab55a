"""Which mount to make active: the batched ranking against designing each candidate by hand."""

import warnings

import control
import numpy as np
import pytest

import pt_active_mount as pam
from pt_active_mount.analyses.actuator import REDUCTION_CAP_DB

PASSIVE = pam.example("park-singh-passive")
RPM = np.linspace(900.0, 6000.0, 18)
#: The passive layout with every mount inclined: element axes that are not global axes.
TILTED = PASSIVE.replace(mounts=[pam.Mount(m.name, m.location, x=m.x, y=m.y, z=m.z,
                                           angles_deg=(10.0 * k, -15.0 + 5 * k, 25.0 - 7 * k))
                                 for k, m in enumerate(PASSIVE.mounts, 1)], name="tilted")


def _one_by_one(system, label, actuator_tf, rpm, orders, targets, limit):
    """The candidate built as a real active mount and designed with `design_actuator`."""
    slot = system.slot(label)
    element = pam.ParallelActive.from_tf(slot.element, actuator_tf)
    active = system.with_element(slot.mount.name, slot.axis, element)
    f = np.concatenate([o * rpm / 60.0 for o in orders])
    T = np.concatenate([np.full(rpm.size, t) for t in orders.values()])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", pam.PlausibilityWarning)
        design = pam.design_actuator(active, f, torque=T, targets=list(targets),
                                     stroke_limit=limit, actuators=[slot.mount.name],
                                     method="direct")
    rows = [design.outputs.index(t) for t in targets]
    before = np.sum(np.abs(design.passive[rows]) ** 2)
    after = np.sum(np.abs(design.residual[rows]) ** 2)
    return 10 * np.log10(before / after), design


@pytest.mark.parametrize("system", [PASSIVE, TILTED], ids=["upright", "tilted"])
@pytest.mark.parametrize("targets", [("rx",), ("rx", "F_m1_z")])
def test_the_ranking_is_that_of_designing_each_candidate_by_hand(targets, system):
    k = 280e3                                          # a constant actuator path, N/m
    actuator = control.tf([k], [1.0])
    orders = {2.0: 100.0, 4.0: 30.0}
    ranking = pam.place_actuators(system, RPM, orders=orders, targets=targets,
                                  stroke_limit=0.5e-3, actuator=actuator)
    assert len(ranking.candidates) == 12
    f = np.concatenate([o * RPM / 60.0 for o in orders])
    for label, reduction, peak, coupling, coupled, levels in zip(
            ranking.candidates, ranking.reduction_db, ranking.peak_stroke, ranking.coupling_db,
            ranking.coupled, ranking.other_levels_db):
        expected, design = _one_by_one(system, label[0], actuator, RPM, orders, targets,
                                       0.5e-3)
        np.testing.assert_allclose(reduction, expected, rtol=1e-6, atol=1e-6)
        np.testing.assert_allclose(peak, np.abs(design.amplitude).max(), rtol=1e-6)
        # the coupling: the worst other motion against the largest passive one of its kind
        energy = {n: np.sum(np.abs(design.passive[design.outputs.index(n)]) ** 2)
                  for n in ("x", "y", "z", "rx", "ry", "rz")}
        for name, value in zip(ranking.others, levels):
            kind = ("x", "y", "z") if name in ("x", "y", "z") else ("rx", "ry", "rz")
            level = np.sum(np.abs(design.residual[design.outputs.index(name)]) ** 2)
            expected = max(10 * np.log10(level / max(energy[n] for n in kind)), -120.0)
            np.testing.assert_allclose(value, expected, rtol=1e-6, atol=1e-6)   # -120: none
        assert coupling == levels.max() and coupled == ranking.others[int(np.argmax(levels))]
    assert f.size == ranking.commands.shape[1]


def test_the_default_actuator_is_base_motion_of_the_element():
    """K_TA = K_TP: the candidate's effect is the mount's base moving along the element."""
    ranking = pam.place_actuators(PASSIVE, RPM, candidates=["m2_z", "m3_y"],
                                  stroke_limit=1.0)          # no limit reached
    f = 2.0 * RPM / 60.0
    H = pam.frf(PASSIVE, f, ["T", "xb_m2_z"], ["rx"], method="direct").frdata[0]
    # the roll cancelled by x = -100 H_T / H_xb: the command the ranking found
    np.testing.assert_allclose(ranking.commands[0, :, 0], -100.0 * H[0] / H[1], rtol=1e-9)
    assert ranking.reduction_db[0] == REDUCTION_CAP_DB        # cancelled
    assert ranking.table().splitlines()[3].split()[2] == "cancelled"


def test_pairs_are_ranked_and_a_pair_does_no_worse_than_its_members():
    ranking = pam.place_actuators(PASSIVE, RPM, pairs=True, stroke_limit=0.3e-3)
    singles = {c[0]: r for c, r in zip(ranking.candidates, ranking.reduction_db)
               if len(c) == 1}
    pairs = [(c, r) for c, r in zip(ranking.candidates, ranking.reduction_db) if len(c) == 2]
    assert len(singles) == 12 and len(pairs) == 66
    for (a, b), reduction in pairs:
        assert reduction >= max(singles[a], singles[b]) - 1e-6, (a, b)
    assert len(ranking.best()) == 2


def test_a_pair_that_cancels_one_target_takes_the_least_norm_commands():
    ranking = pam.place_actuators(PASSIVE, RPM, candidates=["m1_z", "m2_y"], pairs=True,
                                  stroke_limit=1.0)
    f = 2.0 * RPM / 60.0
    H = np.asarray(pam.frf(PASSIVE, f, ["T", "xb_m1_z", "xb_m2_y"], ["rx"],
                           method="direct").frdata)[0]               # (inputs, F)
    a, b = H[1:].T, 100.0 * H[0]
    least = -a.conj() * (b / np.sum(np.abs(a) ** 2, axis=1))[:, None]
    np.testing.assert_allclose(ranking.commands[-1], least, rtol=1e-9)


def test_a_symmetric_layout_s_round_off_is_not_coupling():
    ranking = pam.place_actuators(PASSIVE, RPM, candidates=["m1_x"])
    # m1_x along X moves x; the passive system's x is round-off, judged against its largest
    # passive translation instead
    assert np.isfinite(ranking.coupling_db).all() and ranking.coupling_db[0] < 60


def test_the_result_is_read_only_and_keeps_its_system():
    ranking = pam.place_actuators(PASSIVE, RPM[:3])
    assert ranking.system is PASSIVE
    with pytest.raises(ValueError):
        ranking.reduction_db[0] = 0.0
    assert ranking.as_dict()["ranking"][0]["candidate"] == list(ranking.best())


@pytest.mark.parametrize("call, message", [
    (lambda: pam.place_actuators(PASSIVE, [0.0, 900.0]), "engine speeds must be finite and > 0"),
    (lambda: pam.place_actuators(PASSIVE, RPM, candidates=["m9_z"]), "candidates"),
    (lambda: pam.place_actuators(PASSIVE, RPM, orders=[2.0]), "orders = [2.0]: must be a dict"),
    (lambda: pam.place_actuators(PASSIVE, RPM, stroke_limit=0.0), "stroke_limit"),
    (lambda: pam.place_actuators(PASSIVE, RPM, targets=["rx"], weights=[1.0, 2.0]),
     "weights: 2 values for 1 targets"),
    (lambda: pam.place_actuators(PASSIVE, RPM, actuator=3.0), "actuator = 3.0"),
])
def test_bad_input_is_named(call, message):
    with pytest.raises((pam.ModelError, pam.ModelTypeError), match=None) as raised:
        call()
    assert message in str(raised.value)


def test_a_pair_is_that_of_designing_both_actuators_by_hand():
    k = 280e3
    actuator = control.tf([k], [1.0])
    targets, weights = ("rx", "F_m1_z"), [1.0, 1e-10]       # rad and N made comparable
    ranking = pam.place_actuators(PASSIVE, RPM, targets=targets, weights=weights,
                                  stroke_limit=0.3e-3, actuator=actuator,
                                  candidates=["m2_z", "m3_z"], pairs=True)
    assert ranking.candidates[-1] == ("m2_z", "m3_z")
    active = PASSIVE
    for label in ("m2_z", "m3_z"):
        slot = active.slot(label)
        active = active.with_element(slot.mount.name, slot.axis,
                                     pam.ParallelActive.from_tf(slot.element, actuator))
    f = 2.0 * RPM / 60.0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", pam.PlausibilityWarning)
        design = pam.design_actuator(active, f, targets=list(targets), weights=weights,
                                     stroke_limit=0.3e-3, actuators=["m2", "m3"],
                                     method="direct")
    rows = [design.outputs.index(t) for t in targets]
    w = np.array(weights)[:, None]
    expected = 10 * np.log10(np.sum(w * np.abs(design.passive[rows]) ** 2) /
                             np.sum(w * np.abs(design.residual[rows]) ** 2))
    np.testing.assert_allclose(ranking.reduction_db[-1], expected, rtol=1e-6)
    np.testing.assert_allclose(ranking.commands[-1], design.amplitude.T *
                               np.exp(1j * np.radians(design.phase_deg.T)), rtol=1e-6,
                               atol=1e-12)
