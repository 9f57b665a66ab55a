"""Nastran and Adams export (pt_active_mount.io.nastran, .adams): read back, compared, same modes."""

import re

import numpy as np
import pytest

import pt_active_mount as pam

SYSTEMS = [pam.example(n) for n in pam.example_names()]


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
    cards = pam.parse_bulk_data(text)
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
        assert p.fields[1] == "K" and p.fields[8] == "B"
        mounts.append((grids[ga], frames[cid], [p.number(k) for k in (3, 4, 5)],
                       [p.number(k) for k in (10, 11, 12)]))
    rbe2 = by_name["RBE2"][0]
    assert rbe2.fields[2] == "123456"
    dependent = {int(v) for v in rbe2.fields[3:]}
    assert dependent == {int(c.fields[2]) for c in by_name["CBUSH"]}
    return mass, J, mounts, by_name


@pytest.mark.parametrize("system", SYSTEMS, ids=lambda s: s.name)
@pytest.mark.parametrize("units", ["SI", "mm-t-s"])
def test_the_nastran_deck_reads_back_to_the_system_and_its_modes(system, units):
    length, mass_scale = (1.0, 1.0) if units == "SI" else (1e3, 1e-3)
    mass, J, mounts, _ = _read_deck(pam.nastran_deck(system, units=units))
    np.testing.assert_allclose(mass / mass_scale, system.body.mass, rtol=1e-9)
    np.testing.assert_allclose(J / (mass_scale * length ** 2), system.body.inertia_tensor,
                               rtol=1e-9, atol=1e-12)
    for (point, frame, k, b), mount in zip(mounts, system.mounts):
        np.testing.assert_allclose(point / length, mount.location, rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(frame, mount.rotation, atol=1e-9)
        expected = [pam.element_rates(e) for e in mount.elements]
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
    _, _, _, cards = _read_deck(pam.nastran_deck(system, f_hz=f))
    pbusht = cards["PBUSHT"]
    assert len(pbusht) == 1 and int(pbusht[0].fields[0]) == 2  # mount m1, its z axis only
    tables = {int(c.fields[0]): c for c in cards["TABLED1"]}
    k_table, b_table = int(pbusht[0].fields[4]), int(pbusht[0].fields[11])
    element = system.mounts[0].z
    K = element.dynamic_stiffness(2j * np.pi * f)
    for table, expected in ((k_table, K.real), (b_table, K.imag / (2 * np.pi * f))):
        values = [v for v in tables[table].fields[8:] if v]
        assert values[-1] == "ENDT"
        pairs = np.array(values[:-1], dtype=float).reshape(-1, 2)
        np.testing.assert_allclose(pairs[:, 0], f)
        np.testing.assert_allclose(pairs[:, 1], expected, rtol=1e-9)


def test_every_line_is_a_strict_large_field_line():
    deck = pam.nastran_deck(pam.example("park-singh-coupled"), first_id=5000)
    for line in deck.splitlines():
        if line.startswith("$"):
            continue
        assert len(line) <= 72 and (line[:8].rstrip().endswith("*") or line[:8].strip() == "*")
    ids = [int(c.fields[0]) for c in pam.parse_bulk_data(deck) if c.name == "GRID"]
    assert min(ids) == 5000 and len(set(ids)) == len(ids)


@pytest.mark.parametrize("text, message", [
    ("GRID    1       0.0\n", "is not a large-field card name"),
    ("*       1.0\n", "a continuation before any card"),
    ("GRID*   " + "1".ljust(16) * 5 + "\n", "a large-field line has at most 64"),
])
def test_the_reader_is_strict(text, message):
    with pytest.raises(pam.SystemFileError, match=message):
        pam.parse_bulk_data(text)


@pytest.mark.parametrize("system", SYSTEMS, ids=lambda s: s.name)
def test_the_adams_dataset_reads_back_to_the_same_modes(system):
    text = pam.adams_dataset(system, units="mm-t-s")
    part = re.search(r"PART/2, MASS = ([^,]+), CM = 2, IP = (.+)", text)
    mass = float(part[1]) * 1e3
    xx, yy, zz, xy, xz, yz = (float(v) * 1e-3 for v in part[2].split(","))
    J = np.array([[xx, -xy, -xz], [-xy, yy, -yz], [-xz, -yz, zz]])  # Adams: +integral(x y dm)
    np.testing.assert_allclose(J, system.body.inertia_tensor, atol=1e-12)
    markers = {}
    for m in re.finditer(r"MARKER/(\d+), PART = (\d), QP = ([^A-Z]+), ZP = ([^A-Z]+), "
                         r"XP = (.+)", text):
        qp, zp, xp = (np.array(m[k].rstrip(", ").split(","), dtype=float) / 1e3
                      for k in (3, 4, 5))
        ez = (zp - qp) / np.linalg.norm(zp - qp)
        ex = (xp - qp) / np.linalg.norm(xp - qp)
        markers[int(m[1])] = (qp, np.column_stack([ex, np.cross(ez, ex), ez]))
    points, frames, rates = [], [], []
    for b in re.finditer(r"BUSHING/\d+, I = (\d+), J = (\d+), K = ([^A-Z]+), C = ", text):
        point, frame = markers[int(b[1])]
        assert np.allclose(markers[int(b[2])][0], point)
        points.append(point)
        frames.append(frame)
        rates.append(np.array(b[3].rstrip(", ").split(","), dtype=float) * 1e3)
    M = np.zeros((6, 6))
    M[:3, :3], M[3:, 3:] = mass * np.eye(3), J
    np.testing.assert_allclose(_modes_hz(_rigid_stiffness(points, frames, rates), M),
                               np.sort(pam.real_modes(system).frequencies_hz), rtol=1e-8)


@pytest.mark.parametrize("call, message", [
    (lambda: pam.nastran_deck(pam.example("park-singh-active"), units="inch"), "units = 'inch'"),
    (lambda: pam.nastran_deck(pam.example("park-singh-active"), first_id=0), "first_id = 0"),
    (lambda: pam.nastran_deck(pam.example("park-singh-active"), f_hz=[0.0, 1.0]), "> 0 Hz"),
    (lambda: pam.adams_dataset("park-singh-active"), "must be a MountingSystem"),
    (lambda: pam.write_nastran(pam.example("park-singh-active"), "/no/such/dir/m.bdf"),
     "does not exist"),
])
def test_bad_export_requests(call, message):
    with pytest.raises((pam.ModelError, pam.ModelTypeError, pam.OutputError), match=message):
        call()
