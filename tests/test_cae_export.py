"""Nastran and Adams export (pt_active_mount.io.nastran, .adams): read back, compared, same modes."""

import json
import os
import re
import subprocess

import numpy as np
import pytest

import pt_active_mount as pam
from pt_active_mount.io.nastran import _element_rates, _parse_bulk_data

def _with_products_of_inertia():
    """The active system on a body whose inertia tensor has products (no example has)."""
    system = pam.example("park-singh-active")
    J = np.array(system.body.inertia_tensor, dtype=float)
    J += np.array([[0.0, 0.8, -0.5], [0.8, 0.0, 0.3], [-0.5, 0.3, 0.0]])
    return system.replace(body=pam.RigidBody(system.body.mass, J),
                          name="products-of-inertia")


SYSTEMS = [pam.example(n) for n in pam.example_names()] + [_with_products_of_inertia()]


def _skew(r):
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


def _rigid_stiffness(points, axes, rates):
    """K of a rigid body on springs, built here from the deck's numbers alone.

    A point r of the body moves u = t + theta x r = [I, -skew(r)] q; a spring of
    rate k along the unit vector e adds k (e^T A)^T (e^T A).
    """
    K = np.zeros((6, 6))
    for r, frame, k in zip(points, axes, rates):
        A = np.hstack([np.eye(3), -_skew(r)])
        for e, rate in zip(frame.T, k):
            g = e @ A
            K += rate * np.outer(g, g)
    return K


def _modes_hz(K, M):
    eigenvalues = np.linalg.eigvals(np.linalg.solve(M, K)).real
    return np.sort(np.sqrt(np.abs(eigenvalues)) / (2 * np.pi))


def _read_deck(text):
    cards = _parse_bulk_data(text)
    by_name = {}
    for card in cards:
        by_name.setdefault(card.name, []).append(card)
    grids = {int(c.fields[0]): np.array([c.number(k) for k in (3, 4, 5)]) for c in by_name["GRID"]}
    conm2 = by_name["CONM2"][0]
    mass = conm2.number(4)
    I11, I21, I22, I31, I32, I33 = (conm2.number(k) for k in range(9, 15))
    J = np.array([[I11, -I21, -I31], [-I21, I22, -I32], [-I31, -I32, I33]])
    frames = {}
    for c in by_name["CORD2R"]:
        a, b, cc = (np.array([c.number(k) for k in range(i, i + 3)]) for i in (3, 6, 9))
        ez = (b - a) / np.linalg.norm(b - a)
        ex = cc - a - ((cc - a) @ ez) * ez
        ex /= np.linalg.norm(ex)
        frames[int(c.fields[0])] = np.column_stack([ex, np.cross(ez, ex), ez])
    pbush = {int(c.fields[0]): c for c in by_name["PBUSH"]}
    mounts = []
    for c in by_name["CBUSH"]:
        pid, ga, cid = int(c.fields[1]), int(c.fields[2]), int(c.fields[7])
        p = pbush[pid]
        # the flags K and B stand in the second field of their small-field line (8 fields)
        assert p.fields[1] == "K" and p.fields[8] == "" and p.fields[9] == "B"
        mounts.append((grids[ga], frames[cid], [p.number(k) for k in (3, 4, 5)],
                       [p.number(k) for k in (11, 12, 13)]))
    rbe2 = by_name["RBE2"][0]
    assert rbe2.fields[2] == "123456"
    dependent = {int(v) for v in rbe2.fields[3:]}
    assert dependent == {int(c.fields[2]) for c in by_name["CBUSH"]}
    return mass, J, mounts, by_name


@pytest.mark.parametrize("system", SYSTEMS, ids=lambda s: s.name)
@pytest.mark.parametrize("units", ["SI", "mm-t-s"])
def test_the_nastran_deck_reads_back_to_the_system_and_its_modes(system, units):
    length, mass_scale = (1.0, 1.0) if units == "SI" else (1e3, 1e-3)
    mass, J, mounts, _ = _read_deck(pam.format_nastran(system, units=units))
    np.testing.assert_allclose(mass / mass_scale, system.body.mass, rtol=1e-9)
    np.testing.assert_allclose(J / (mass_scale * length ** 2), system.body.inertia_tensor,
                               rtol=1e-9, atol=1e-12)
    for (point, frame, k, b), mount in zip(mounts, system.mounts):
        np.testing.assert_allclose(point / length, mount.location, rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(frame, mount.rotation, atol=1e-9)
        expected = [_element_rates(e) for e in mount.elements]
        np.testing.assert_allclose(np.array(k) * length, [r[0] for r in expected], rtol=1e-9)
        np.testing.assert_allclose(np.array(b) * length, [r[1] for r in expected], rtol=1e-9)
    # the deck's own mass and stiffness matrices give the undamped modes of real_modes()
    M = np.zeros((6, 6))
    M[:3, :3], M[3:, 3:] = mass * np.eye(3), J
    K = _rigid_stiffness([m[0] for m in mounts], [m[1] for m in mounts],
                         [m[2] for m in mounts])
    np.testing.assert_allclose(_modes_hz(K, M), np.sort(pam.real_modes(system).frequencies_hz),
                               rtol=1e-8)


def test_frequency_dependent_mounts_get_their_tables():
    system = pam.example("park-singh-active")
    f = np.array([2.0, 10.0, 40.0])
    _, _, _, cards = _read_deck(pam.format_nastran(system, f_hz=f))
    pbusht = cards["PBUSHT"]
    assert len(pbusht) == 1 and int(pbusht[0].fields[0]) == 2  # mount m1, its z axis only
    tables = {int(c.fields[0]): c for c in cards["TABLED1"]}
    assert pbusht[0].fields[1] == "K" and pbusht[0].fields[9] == "B"
    k_table, b_table = int(pbusht[0].fields[4]), int(pbusht[0].fields[12])
    element = system.mounts[0].z
    K = element.laplace_stiffness(2j * np.pi * f)
    for table, expected in ((k_table, K.real), (b_table, K.imag / (2 * np.pi * f))):
        values = [v for v in tables[table].fields[8:] if v]
        assert values[-1] == "ENDT"
        pairs = np.array(values[:-1], dtype=float).reshape(-1, 2)
        np.testing.assert_allclose(pairs[:, 0], f)
        np.testing.assert_allclose(pairs[:, 1], expected, rtol=1e-9)


def test_every_line_is_a_strict_large_field_line():
    deck = pam.format_nastran(pam.example("park-singh-coupled"), first_id=5000)
    for line in deck.splitlines():
        if line.startswith("$"):
            continue
        assert len(line) <= 72 and (line[:8].rstrip().endswith("*") or line[:8].strip() == "*")
    ids = [int(c.fields[0]) for c in _parse_bulk_data(deck) if c.name == "GRID"]
    assert min(ids) == 5000 and len(set(ids)) == len(ids)


@pytest.mark.parametrize("text, message", [
    ("GRID    1       0.0\n", "is not a large-field card name"),
    ("*       1.0\n", "a continuation before any card"),
    ("GRID*   " + "1".ljust(16) * 5 + "\n", "a large-field line has at most 64"),
])
def test_the_reader_is_strict(text, message):
    with pytest.raises(pam.SystemFileError, match=message):
        _parse_bulk_data(text)


@pytest.mark.parametrize("call, message", [
    (lambda: pam.format_nastran(pam.example("park-singh-active"), units="inch"), "units = 'inch'"),
    (lambda: pam.format_nastran(pam.example("park-singh-active"), first_id=0), "first_id = 0"),
    (lambda: pam.format_nastran(pam.example("park-singh-active"), f_hz=[0.0, 1.0]), "> 0 Hz"),
    (lambda: pam.format_adams("park-singh-active"), "must be a MountingSystem"),
    (lambda: pam.write_nastran(pam.example("park-singh-active"), "/no/such/dir/m.bdf"),
     "does not exist"),
])
def test_bad_export_requests(call, message):
    with pytest.raises((pam.ModelError, pam.ModelTypeError, pam.OutputError), match=message):
        call()


# -- the deck as a reader nobody here wrote reads it: pyNastran, in a venv of its own ---------
# pyNastran pins numpy < 2, so it cannot share this venv; `.ci/run` makes one and names its
# python in PAM_PYNASTRAN_PYTHON.  This script runs there and prints what pyNastran read.
_PYNASTRAN_READ = r'''
import json, sys
from pyNastran.bdf.bdf import BDF
from pyNastran.bdf.mesh_utils.mass_properties import mass_properties
for path in sys.argv[1:]:   # one process reads every deck: one line of JSON each
  model = BDF(debug=None)
  model.read_bdf(path, punch=True, xref=True)
  mass, cg, _ = mass_properties(model)   # its inertia mixes sign conventions: not used
  print(json.dumps({
    "grids": {n.nid: list(n.get_position()) for n in model.nodes.values()},
    "conm2": [{"eid": m.eid, "nid": m.Nid(), "mass": m.mass, "offset": list(m.X),
               "cid": m.Cid(), "inertia": [list(r) for r in m.Inertia()]}
              for m in model.masses.values()],
    "total_mass": mass, "cg": list(cg),
    "coords": {c.cid: {"origin": list(c.origin), "beta": [list(r) for r in c.beta()]}
               for c in model.coords.values() if c.cid != 0},
    "cbush": [{"eid": e.eid, "pid": e.Pid(), "ga": e.Ga(), "gb": e.Gb(), "cid": e.Cid(),
               "s": e.s}
              for e in model.elements.values() if e.type == "CBUSH"],
    "others": sorted({e.type for e in model.elements.values()} - {"CBUSH"}),
    "pbush": {p.pid: {"K": list(p.Ki), "B": list(p.Bi)} for p in model.properties.values()},
    "pbusht": {p.pid: {"K": list(p.k_tables), "B": list(p.b_tables)}
               for p in model.pbusht.values()},
    "tables": {t.tid: {"x": list(t.x), "y": list(t.y), "type": t.type}
               for t in model.tables_d.values()},
    "rbe2": [{"eid": r.eid, "gn": r.Gn(), "cm": r.cm, "gm": list(r.Gmi_node_ids)}
             for r in model.rigid_elements.values()],
    "spc1": {sid: [{"components": c.components, "nodes": list(c.node_ids)} for c in cards]
             for sid, cards in model.spcs.items()},
    "spcadd": {sid: [list(c.spc_ids) for c in cards] for sid, cards in model.spcadds.items()},
  }), flush=True)
'''


def _pynastran_python():
    python = os.environ.get("PAM_PYNASTRAN_PYTHON")
    if python:
        return python
    if os.environ.get("CI"):
        pytest.fail("PAM_PYNASTRAN_PYTHON is not set in CI: .ci/run makes the pyNastran venv")
    pytest.skip("the pyNastran round trip needs PAM_PYNASTRAN_PYTHON, a python with pyNastran "
                "(bash .ci/run makes one)")


def _read_with_pynastran(decks, folder):
    """What pyNastran reads from each deck (one pyNastran process for them all)."""
    paths = []
    for k, deck in enumerate(decks):
        paths.append(folder / f"deck{k}.bdf")
        paths[-1].write_text(deck)
    done = subprocess.run([_pynastran_python(), "-c", _PYNASTRAN_READ, *map(str, paths)],
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    reads = [json.loads(line) for line in done.stdout.strip().splitlines()[-len(decks):]]
    assert len(reads) == len(decks)
    for read in reads:
        for key in ("grids", "coords", "pbush", "pbusht", "tables", "spc1", "spcadd"):
            read[key] = {int(k): v for k, v in read[key].items()}
    return reads


def _two_stage_system():
    """A powertrain with products of inertia on an asymmetric subframe on a modal receiver."""
    base = pam.example("park-singh-active")
    products = np.array([[1.65, 0.08, -0.05], [0.08, 2.43, 0.11], [-0.05, 0.11, 2.54]])
    subframe = pam.PlacedBody(pam.RigidBody(35.0, [[1.5, -0.04, 0.02], [-0.04, 1.0, 0.03],
                                                   [0.02, 0.03, 2.2]]), (0.02, -0.01, -0.25))
    mounts = [pam.Mount(m.name, m.location, x=m.x, y=m.y, z=m.z, angles_deg=m.angles_deg,
                        between=("powertrain", "subframe")) for m in base.mounts]
    mounts += [pam.Mount(f"b{i}", (x, y, -0.30), x=pam.Rubber(1.5e6 * (1 + 0.1 * i), 500.0),
                         y=pam.Rubber(1.2e6, 400.0), z=pam.Rubber(3.0e6 / i, 1000.0),
                         angles_deg=(5.0 * i, -3.0, 10.0 * i), between=("subframe", "base"))
               for i, (x, y) in enumerate([(0.45, -0.30), (0.45, 0.30), (-0.40, -0.35),
                                           (-0.45, 0.30)], 1)]
    receiver = pam.ModalReceiver([31.0, 48.0], [0.03, 0.02],
                                 {"b1": [[1e-3, 0.0], [0.0, 2e-3], [4e-3, -1e-3]],
                                  "b2": [[0.0, 1e-3], [1e-3, 0.0], [3e-3, 2e-3]]}, name="shell")
    return base.replace(body=pam.RigidBody(base.body.mass, products), mounts=mounts,
                        bodies={"subframe": subframe}, receiver=receiver, name="two-stage")


def _deck_modes_hz(read):
    """Undamped modes of what pyNastran read: rigid bodies (CONM2 + RBE2) on the CBUSH springs.

    Every grid on an RBE2 moves with its independent grid's body; a grid in an SPC1 is held.
    A spring at ``x_s = x_A + s (x_B - x_A)`` (coincident grids: at A) along the rows of its
    CORD2R's ``beta`` stretches by the difference of both bodies' motions taken there.
    """
    bodies = {m["nid"]: m for m in read["conm2"]}
    order = sorted(bodies)
    owner = {gn: gn for gn in bodies}
    for rbe2 in read["rbe2"]:
        assert rbe2["cm"] == "123456"
        owner.update({g: rbe2["gn"] for g in rbe2["gm"]})
    held = {n for cards in read["spc1"].values() for c in cards for n in c["nodes"]
            if c["components"] == "123456"}
    n = 6 * len(order)
    M, K = np.zeros((n, n)), np.zeros((n, n))
    for b, nid in enumerate(order):
        assert bodies[nid]["offset"] == [0.0, 0.0, 0.0] and bodies[nid]["cid"] == 0
        M[6 * b:6 * b + 3, 6 * b:6 * b + 3] = bodies[nid]["mass"] * np.eye(3)
        M[6 * b + 3:6 * b + 6, 6 * b + 3:6 * b + 6] = bodies[nid]["inertia"]
    for bush in read["cbush"]:
        a, b = (np.array(read["grids"][g]) for g in (bush["ga"], bush["gb"]))
        point = a + (bush["s"] if np.linalg.norm(b - a) > 0 else 0.0) * (b - a)
        rows = np.zeros((3, n))
        for grid, sign in ((bush["ga"], 1.0), (bush["gb"], -1.0)):
            if grid in held:
                continue
            body = order.index(owner[grid])
            arm = point - np.array(read["grids"][owner[grid]])
            rows[:, 6 * body:6 * body + 6] += sign * np.hstack([np.eye(3), -_skew(arm)])
        beta = np.array(read["coords"][bush["cid"]]["beta"])
        G = beta @ rows
        K += G.T @ np.diag(read["pbush"][bush["pid"]]["K"][:3]) @ G
    eigenvalues = np.linalg.eigvals(np.linalg.solve(M, K)).real
    return np.sort(np.sqrt(np.abs(eigenvalues)) / (2 * np.pi))


_DECK_SYSTEMS = SYSTEMS + [_two_stage_system()]
_DECK_UNITS = ["SI", "mm-t-s"]
_DECK_F = np.array([2.0, 10.0, 40.0, 150.0])


def _deck(system, units):
    return pam.format_nastran(system, units=units, first_id=101, f_hz=_DECK_F)


@pytest.fixture(scope="module")
def pynastran_reads(tmp_path_factory):
    """Every test deck as pyNastran reads it, ``{(system name, units): (deck, read)}``."""
    python = _pynastran_python()  # noqa: F841 - skips (or fails in CI) before any work
    cases = [(system, units) for system in _DECK_SYSTEMS for units in _DECK_UNITS]
    decks = [_deck(system, units) for system, units in cases]
    reads = _read_with_pynastran(decks, tmp_path_factory.mktemp("decks"))
    return {(system.name, units): (deck, read)
            for (system, units), deck, read in zip(cases, decks, reads)}


@pytest.mark.parametrize("system", _DECK_SYSTEMS, ids=lambda s: s.name)
@pytest.mark.parametrize("units", _DECK_UNITS)
def test_pynastran_reads_the_deck_as_the_system(system, units, pynastran_reads):
    length, mass_scale = (1.0, 1.0) if units == "SI" else (1e3, 1e-3)
    f = _DECK_F
    deck, read = pynastran_reads[(system.name, units)]
    assert deck == _deck(system, units)            # the deck read is this test's deck
    assert read["others"] == []
    bodies = [(system.body, np.zeros(3))] + [(p.body, np.array(p.cg))
                                              for p in system.bodies.values()]
    # one CONM2 a body at its CG: mass and the full inertia tensor (products and their sign)
    conm2 = sorted(read["conm2"], key=lambda m: m["eid"])
    assert len(conm2) == len(bodies)
    for (body, cg), card in zip(bodies, conm2):
        np.testing.assert_allclose(np.array(read["grids"][card["nid"]]) / length, cg, atol=1e-12)
        np.testing.assert_allclose(card["mass"] / mass_scale, body.mass, rtol=1e-9)
        np.testing.assert_allclose(np.array(card["inertia"]) / (mass_scale * length ** 2),
                                   body.inertia_tensor, rtol=1e-9, atol=1e-12)
    total = sum(b.mass for b, _ in bodies)
    np.testing.assert_allclose(read["total_mass"] / mass_scale, total, rtol=1e-9)
    np.testing.assert_allclose(np.array(read["cg"]) / length,
                               sum(b.mass * cg for b, cg in bodies) / total, atol=1e-12)
    # element ids are unique across CONM2, CBUSH and RBE2 (pyNastran would refuse a clash)
    eids = [m["eid"] for m in read["conm2"]] + [e["eid"] for e in read["cbush"]] + \
        [r["eid"] for r in read["rbe2"]]
    assert len(set(eids)) == len(eids) == 2 * len(bodies) + len(system.mounts)
    attached = set(system.attached_mounts)
    bushes = sorted(read["cbush"], key=lambda e: e["eid"])
    assert len(bushes) == len(system.mounts)
    for mount, bush in zip(system.mounts, bushes):
        np.testing.assert_allclose(np.array(read["grids"][bush["ga"]]) / length, mount.location,
                                   atol=1e-12)
        np.testing.assert_allclose(np.array(read["grids"][bush["gb"]]) / length,
                                   mount.far_location, atol=1e-12)
        # the CORD2R's axes (rows of beta) are the mount's principal axes (columns of rotation)
        frame = read["coords"][bush["cid"]]
        np.testing.assert_allclose(np.array(frame["beta"]), mount.rotation.T, atol=1e-9)
        np.testing.assert_allclose(np.array(frame["origin"]) / length, mount.location,
                                   atol=1e-12)
        # K and B along local x, y, z from the elements themselves; rotations 0
        K = np.array([e.static_stiffness if e is not None else 0.0 for e in mount.elements])
        B = np.array([0.0 if e is None else e.c if isinstance(e, pam.Rubber) else
                      e.laplace_stiffness(2j * np.pi * f[0]).imag / (2 * np.pi * f[0])
                      for e in mount.elements])
        prop = read["pbush"][bush["pid"]]
        np.testing.assert_allclose(np.array(prop["K"]) * length, np.r_[K, 0, 0, 0], rtol=1e-9)
        np.testing.assert_allclose(np.array(prop["B"]) * length, np.r_[B, 0, 0, 0], rtol=1e-9,
                                   atol=1e-12)
        # frequency-dependent axes: a PBUSHT with TABLED1s of Re K and Im K / w at f
        dynamic = [j for j, e in enumerate(mount.elements)
                   if e is not None and not isinstance(e, pam.Rubber)]
        if not dynamic:
            assert bush["pid"] not in read["pbusht"]
            continue
        tables = read["pbusht"][bush["pid"]]
        for j, element in enumerate(mount.elements):
            if j not in dynamic:
                assert tables["K"][j] in (0, None) and tables["B"][j] in (0, None)
                continue
            Kf = element.laplace_stiffness(2j * np.pi * f)
            for tid, expected in ((tables["K"][j], Kf.real), (tables["B"][j],
                                                               Kf.imag / (2 * np.pi * f))):
                table = read["tables"][tid]
                assert table["type"] == "TABLED1"
                np.testing.assert_allclose(table["x"], f, rtol=1e-12)
                np.testing.assert_allclose(np.array(table["y"]) * length, expected, rtol=1e-9)
        # every end is on a body's RBE2 or held: the near end on its body
    held_base = {g for c in read["spc1"].get(101, []) for g in c["nodes"]}
    held_receiver = {g for c in read["spc1"].get(102, []) for g in c["nodes"]}
    expected_base = {b["gb"] for m, b in zip(system.mounts, bushes)
                     if m.between[1] == "base" and m.name not in attached}
    expected_receiver = {b["gb"] for m, b in zip(system.mounts, bushes) if m.name in attached}
    assert held_base == expected_base and held_receiver == expected_receiver
    if expected_receiver:
        assert read["spcadd"] == {103: [[101, 102]]}
    # the deck's own matrices, as pyNastran read them, have the system's undamped modes (every
    # base held: the receiver is not in the deck)
    np.testing.assert_allclose(_deck_modes_hz(read),
                               np.sort(pam.real_modes(system.held()).frequencies_hz), rtol=1e-8)


# -- the Adams dataset against the Adams Solver statement rules (docs/cae-export.md) --------
# No Adams reader is to be had here; these are the rules of the Solver's statement reference,
# written down once and checked on every dataset.
_ADAMS_UNITS = {"FORCE": {"NEWTON"}, "MASS": {"KILOGRAM", "TONNE"},
                "LENGTH": {"METER", "MILLIMETER"}, "TIME": {"SECOND"}}
_ADAMS_ARGUMENTS = {  # statement: {argument: number of values (0: a flag)}, required ones
    "UNITS": ({"FORCE": 1, "MASS": 1, "LENGTH": 1, "TIME": 1}, {"FORCE", "MASS", "LENGTH",
                                                                 "TIME"}),
    "PART": ({"GROUND": 0, "MASS": 1, "CM": 1, "IP": 6}, set()),
    "MARKER": ({"PART": 1, "QP": 3, "ZP": 3, "XP": 3}, {"PART", "QP"}),
    "BUSHING": ({"I": 1, "J": 1, "K": 3, "C": 3, "KT": 3, "CT": 3}, {"I", "J"}),
}


def _adams_statements(text):
    """The statements of a dataset, strictly: title line, ``NAME/id, ARG = v, ...``, END.

    A line is at most 80 characters; ``!`` starts a comment line; a line starting with
    ``,`` continues the statement before it.
    """
    lines = text.splitlines()
    assert lines[-1] == "END" and lines[0] and not lines[0].startswith(("!", ","))
    joined = []
    for line in lines[1:-1]:
        assert len(line) <= 80, line
        if line.startswith("!"):
            continue
        if line.startswith(","):
            joined[-1] += line
        else:
            joined.append(line)
    statements = []
    for line in joined:
        head, _, rest = line.partition(",")
        name, _, ident = head.partition("/")
        if name == "UNITS":  # UNITS/FORCE = ..., no id
            rest, ident = ident + "," + rest, None
        assert name in _ADAMS_ARGUMENTS, line
        allowed, required = _ADAMS_ARGUMENTS[name]
        arguments, key = {}, None
        for token in (t.strip() for t in rest.split(",") if t.strip()):
            if "=" in token:
                key, _, value = (part.strip() for part in token.partition("="))
                assert key in allowed and key not in arguments, (line, key)
                arguments[key] = [value]
            elif token in allowed and allowed[token] == 0:
                key = None
                arguments[token] = []
            else:
                assert key is not None, (line, token)
                arguments[key].append(token)
        for key, values in arguments.items():
            assert len(values) == allowed[key], (line, key, values)
        assert required <= set(arguments), (line, required - set(arguments))
        statements.append((name, None if ident is None else int(ident), arguments))
    return statements


def _read_adams(text):
    """Parts, markers and bushings of a dataset, every cross-reference and range checked."""
    statements = _adams_statements(text)
    units = [a for n, _, a in statements if n == "UNITS"]
    assert len(units) == 1 and all(units[0][k][0] in v for k, v in _ADAMS_UNITS.items())
    ids = {}
    for name, ident, _ in statements:
        if ident is not None:
            assert ident > 0 and ident not in ids.setdefault(name, set()), (name, ident)
            ids[name].add(ident)
    parts = {i: a for n, i, a in statements if n == "PART"}
    assert [i for i, a in parts.items() if "GROUND" in a] == [1]
    markers = {}
    for name, ident, args in statements:
        if name != "MARKER":
            continue
        assert int(args["PART"][0]) in parts
        qp = np.array(args["QP"], dtype=float)
        zp = np.array(args.get("ZP", qp + [0, 0, 1]), dtype=float)
        xp = np.array(args.get("XP", qp + [1, 0, 0]), dtype=float)
        ez = (zp - qp) / np.linalg.norm(zp - qp)
        ex = xp - qp - ((xp - qp) @ ez) * ez  # XP: in the x-z plane, not on the z axis
        assert np.linalg.norm(ex) > 1e-6 * np.linalg.norm(xp - qp)
        ex /= np.linalg.norm(ex)
        markers[ident] = (int(args["PART"][0]), qp, np.column_stack([ex, np.cross(ez, ex), ez]))
    bodies = {}
    for pid, args in parts.items():
        if pid == 1:
            continue
        mass = float(args["MASS"][0])
        xx, yy, zz, xy, xz, yz = (float(v) for v in args["IP"])
        J = np.array([[xx, -xy, -xz], [-xy, yy, -yz], [-xz, -yz, zz]])  # Adams: +int(x y dm)
        cm_part, cm_point, cm_frame = markers[int(args["CM"][0])]
        assert cm_part == pid and np.allclose(cm_frame, np.eye(3))
        assert mass > 0 and np.linalg.eigvalsh(J).min() > 0
        bodies[pid] = (mass, J, cm_point)
    bushings = []
    for name, ident, args in statements:
        if name != "BUSHING":
            continue
        (part_i, qi, frame_i), (part_j, qj, frame_j) = (markers[int(args[k][0])] for k in "IJ")
        # I and J coincident and alike: no preload from an offset, the axes of J are the frame
        assert part_i != part_j and np.allclose(qi, qj) and np.allclose(frame_i, frame_j)
        values = {k: np.array(args.get(k, [0, 0, 0]), dtype=float) for k in ("K", "C", "KT", "CT")}
        assert all((v >= 0).all() for v in values.values())
        bushings.append((part_i, part_j, qi, frame_j, values))
    return bodies, bushings


def _adams_modes_hz(bodies, bushings):
    order = sorted(bodies)
    n = 6 * len(order)
    M, K = np.zeros((n, n)), np.zeros((n, n))
    for b, pid in enumerate(order):
        mass, J, _ = bodies[pid]
        M[6 * b:6 * b + 3, 6 * b:6 * b + 3], M[6 * b + 3:6 * b + 6, 6 * b + 3:6 * b + 6] = \
            mass * np.eye(3), J
    for part_i, part_j, point, frame, values in bushings:
        rows = np.zeros((3, n))
        for pid, sign in ((part_i, 1.0), (part_j, -1.0)):
            if pid != 1:
                b = order.index(pid)
                arm = point - bodies[pid][2]
                rows[:, 6 * b:6 * b + 6] += sign * np.hstack([np.eye(3), -_skew(arm)])
        G = frame.T @ rows
        K += G.T @ np.diag(values["K"]) @ G
    eigenvalues = np.linalg.eigvals(np.linalg.solve(M, K)).real
    return np.sort(np.sqrt(np.abs(eigenvalues)) / (2 * np.pi))


@pytest.mark.parametrize("system", _DECK_SYSTEMS, ids=lambda s: s.name)
@pytest.mark.parametrize("units", ["SI", "mm-t-s"])
def test_the_adams_dataset_keeps_the_rules_and_has_the_systems_modes(system, units):
    length, mass_scale = (1.0, 1.0) if units == "SI" else (1e3, 1e-3)
    bodies, bushings = _read_adams(pam.format_adams(system, units=units))
    expected = [(system.body, np.zeros(3))] + [(p.body, np.array(p.cg))
                                                for p in system.bodies.values()]
    assert sorted(bodies) == list(range(2, 2 + len(expected)))
    for pid, (body, cg) in zip(sorted(bodies), expected):
        mass, J, point = bodies[pid]
        np.testing.assert_allclose(mass / mass_scale, body.mass, rtol=1e-9)
        np.testing.assert_allclose(J / (mass_scale * length ** 2), body.inertia_tensor,
                                   rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(point / length, cg, atol=1e-12)
    assert len(bushings) == len(system.mounts)
    part = {"powertrain": 2, "base": 1, **{n: 3 + k for k, n in enumerate(system.bodies)}}
    for mount, (part_i, part_j, point, frame, values) in zip(system.mounts, bushings):
        assert (part_i, part_j) == (part[mount.between[0]], part[mount.between[1]])
        np.testing.assert_allclose(point / length, mount.location, atol=1e-12)
        np.testing.assert_allclose(frame, mount.rotation, atol=1e-9)
        K = [e.static_stiffness if e is not None else 0.0 for e in mount.elements]
        np.testing.assert_allclose(values["K"] * length, K, rtol=1e-9)
        # C: a rubber's c, else Im K / w at 1 Hz (N s/m; N s/mm in mm-t-s)
        C = [0.0 if e is None else e.c if isinstance(e, pam.Rubber) else
             e.laplace_stiffness(2j * np.pi).imag / (2 * np.pi) for e in mount.elements]
        np.testing.assert_allclose(values["C"] * length, C, rtol=1e-9, atol=1e-12)
        assert not values["KT"].any() and not values["CT"].any()
    np.testing.assert_allclose(_adams_modes_hz(bodies, bushings),
                               np.sort(pam.real_modes(system.held()).frequencies_hz), rtol=1e-8)


@pytest.mark.parametrize("text, rule", [
    ("t\nUNITS/FORCE = NEWTON, MASS = MEGAGRAM, LENGTH = METER, TIME = SECOND\nEND", "MASS"),
    ("t\nPART/1, GROUND\nMARKER/2, PART = 1, QP = 0, 0\nEND", "QP"),
    ("t\nPART/1, GROUND\nBUSHING/1, I = 2\nEND", "J"),
    ("t\nPART/1, GROUND\n" + "MARKER/2, PART = 1, QP = 0, 0, 0" + " " * 60 + "\nEND", "80"),
])
def test_the_adams_rules_refuse_what_the_solver_refuses(text, rule):
    """The checker above can fail: a mass unit only Adams/View knows, 2 of 3 values, ..."""
    with pytest.raises(AssertionError):
        _read_adams(text)
