"""Every file the package writes, read back by a reader nobody here wrote.

TOML system files by ``tomllib``, CSV output (``frf --csv``, ``simulate --csv``, the long
receptance CSV) by ``csv``, receptance ``.npz`` by ``numpy.load``, ``--json`` output by
``json`` in its strict form (no NaN or Infinity, which are not JSON); each compared with the
system or the API's result, not with the package's own reader (which reads them too, last).
The Nastran deck (pyNastran) and the Adams dataset (the Solver's rules) are in
``test_cae_export.py``.  The package writes no load-case files (it only reads them).
"""

import csv
import io
import json
import math
import tomllib

import numpy as np
import pytest
from conftest import random_system

import pt_active_mount as pam
from pt_active_mount.presentation.cli import main

AXES = ("x", "y", "z")


def _modal_receiver():
    return pam.ModalReceiver([31.0, 48.0], [0.03, 0.02],
                             {"m1": [[1e-3, 0.0], [0.0, 2e-3], [4e-3, -1e-3]],
                              "m2": [[0.0, 1e-3], [1e-3, 0.0], [3e-3, 2e-3]]},
                             {"seat": [[2e-3, 1e-3], [0.0, 0.0], [5e-3, -2e-3]]}, name="shell")


SYSTEMS = [pam.example(n) for n in pam.example_names()] + [
    random_system(7), random_system(11, mounts=4),
    pam.example("park-singh-active").replace(receiver=_modal_receiver(), name="on-shell")]


def _element_fields(element):
    """The element's own fields, as its dataclass holds them (numbers and tuples of numbers)."""
    fields = {}
    for name in getattr(element, "__dataclass_fields__", {}):
        value = getattr(element, name)
        if isinstance(value, bool) or value is None:
            continue
        if isinstance(value, (int, float)) or (isinstance(value, tuple) and value and
                                                all(isinstance(v, (int, float)) for v in value)):
            fields[name] = value
    return fields


@pytest.mark.parametrize("system", SYSTEMS, ids=lambda s: s.name)
def test_tomllib_reads_the_system_file_as_the_system(system):
    document = tomllib.loads(pam.format_system(system))
    assert document["format"] == 2 and document["name"] == system.name
    assert document["description"] == system.description
    np.testing.assert_allclose(document["crank_axis"], system.crank_axis, rtol=1e-15)
    body = document["body"]
    assert body["products_of_inertia"] == "tensor"
    assert body["mass"] == system.body.mass
    tensor = np.array([[body["Ixx"], body["Ixy"], body["Ixz"]],
                       [body["Ixy"], body["Iyy"], body["Iyz"]],
                       [body["Ixz"], body["Iyz"], body["Izz"]]])
    np.testing.assert_array_equal(tensor, system.body.inertia_tensor)
    assert [m["name"] for m in document["mount"]] == [m.name for m in system.mounts]
    for table, mount in zip(document["mount"], system.mounts):
        assert tuple(table["location"]) == mount.location
        assert tuple(table["angles"]) == mount.angles_deg
        assert tuple(table.get("between", ("powertrain", "base"))) == mount.between
        for axis, element in zip(AXES, mount.elements):
            if element is None:
                assert axis not in table
                continue
            written = table[axis]
            assert isinstance(written["type"], str)
            # every number the element holds is written under its own name, exactly
            fields = _element_fields(element)
            assert fields and set(fields) <= set(written), (type(element).__name__, written)
            for name, value in fields.items():
                np.testing.assert_array_equal(written[name], value, err_msg=name)
    if system.receiver is not None:
        receiver = document["receiver"]
        assert receiver["type"] == "modal"
        np.testing.assert_array_equal(receiver["frequencies_hz"], system.receiver.frequencies_hz)
    assert pam.parse_system(pam.format_system(system)) == system   # and our own reader, last


@pytest.mark.parametrize("method", ["modal", "direct", "state-space"])
def test_csv_reads_the_frf_file_as_the_harmonic_response(method, tmp_path, capsys):
    path = tmp_path / "frf.csv"
    assert main(["frf", "park-singh-active", "--fmin", "2", "--fmax", "40", "--points", "7",
                 "--torque", "80", "--xa", "m1=1.2e-3@150", "--method", method,
                 "--csv", str(path)]) == 0
    capsys.readouterr()
    with open(path, newline="") as handle:
        rows = list(csv.DictReader(handle))
    f = np.linspace(2.0, 40.0, 7)
    response = pam.harmonic_response(pam.example("park-singh-active"), f, torque=80.0,
                                     commands={"m1": (1.2e-3, 150.0)}, method=method)
    np.testing.assert_array_equal([float(r["frequency_hz"]) for r in rows], f)
    for name in ("x", "rx", "F_m1_z", "F_m4_x"):
        written = np.array([complex(float(r[f"{name}_real"]), float(r[f"{name}_imag"]))
                            for r in rows])
        np.testing.assert_allclose(written, response[name], rtol=1e-15, atol=0)


def test_csv_reads_the_simulation_file(tmp_path, capsys):
    path = tmp_path / "sim.csv"
    assert main(["simulate", "park-singh-active", "--rpm", "1200", "1800", "--duration", "0.2",
                 "--dt", "1e-3", "--csv", str(path)]) == 0
    capsys.readouterr()
    with open(path, newline="") as handle:
        reader = csv.reader(handle)
        header = next(reader)
        data = np.array([[float(v) for v in row] for row in reader])
    assert header[:3] == ["time", "rpm", "T"] and len(set(header)) == len(header)
    np.testing.assert_allclose(data[:, 0], np.arange(201) * 1e-3, rtol=0, atol=1e-15)
    np.testing.assert_allclose(data[:, 1], np.linspace(1200.0, 1800.0, 201), rtol=1e-12)
    # the torque column is the second engine order of 100 N m on the crank angle
    theta = pam.crank_angle(data[:, 0], data[:, 1])
    np.testing.assert_allclose(data[:, 2], 100.0 * np.cos(2 * theta), atol=1e-9)


def _receptance():
    f = np.array([5.0, 20.0, 80.0])
    rng = np.random.default_rng(3)
    H = (rng.normal(size=(3, 6, 6)) + 1j * rng.normal(size=(3, 6, 6))) * 1e-7
    return pam.ReceptanceReceiver(f, H + H.transpose(0, 2, 1), ["m1", "m2"], name="rig")


def test_numpy_reads_the_receptance_npz(tmp_path):
    receiver = _receptance()
    path = tmp_path / "body.npz"
    pam.write_receptance(receiver, path)
    with np.load(path, allow_pickle=False) as data:
        assert sorted(data.files) == ["f_hz", "names", "receptance"]
        np.testing.assert_array_equal(data["f_hz"], receiver.f_hz)
        np.testing.assert_array_equal(data["receptance"], receiver.matrix)
        assert [str(n) for n in data["names"]] == ["m1", "m2"]
    assert pam.read_receptance(path).matrix.tobytes() == receiver.matrix.tobytes()


def test_csv_reads_the_receptance_csv(tmp_path):
    receiver = _receptance()
    path = tmp_path / "body.csv"
    pam.write_receptance(receiver, path)
    lines = [line for line in path.read_text().splitlines() if not line.startswith("#")]
    rows = list(csv.DictReader(io.StringIO("\n".join(lines))))
    signals = [f"{n}_{a}" for n in ("m1", "m2") for a in AXES]
    assert len(rows) == 3 * 36
    for row in rows:
        k = int(np.flatnonzero(receiver.f_hz == float(row[next(iter(row))]))[0])
        values = list(row.values())
        r = signals.index(values[1].removeprefix("b_"))
        c = signals.index(values[2].removeprefix("Fb_"))
        assert complex(float(values[3]), float(values[4])) == receiver.matrix[k, r, c]
    np.testing.assert_array_equal(pam.read_receptance(path).matrix, receiver.matrix)


def _strict_json(text):
    def refuse(constant):
        raise ValueError(f"{constant} is not JSON")
    return json.loads(text, parse_constant=refuse)


@pytest.mark.parametrize("argv", [
    ["examples", "--json"],
    ["modes", "park-singh-active", "--json"],
    ["modes", "park-singh-coupled", "--real", "--json"],
    ["frf", "park-singh-active", "--points", "5", "--json"],
    ["actuator", "park-singh-active", "--target", "rx", "--points", "5", "--json"],
    ["static", "park-singh-active", "--torque", "150", "--json"],
    ["tra", "park-singh-coupled", "--json"],
    # nothing to reduce: the reduction is null, not NaN (which is not JSON)
    ["control", "park-singh-active", "--rpm", "1500", "--duration", "0.5", "--torque", "0",
     "--json"],
], ids=lambda argv: argv[0] + ("-real" if "--real" in argv else ""))
def test_json_output_is_strict_json(argv, capsys):
    assert main(argv) == 0
    document = _strict_json(capsys.readouterr().out)
    assert isinstance(document, dict) and document


def test_json_modes_are_the_api_modes(capsys):
    assert main(["modes", "park-singh-active", "--json"]) == 0
    document = _strict_json(capsys.readouterr().out)
    modes = pam.complex_modes(pam.example("park-singh-active"))
    written = [m["frequency_hz"] for m in document["modes"]]
    np.testing.assert_allclose(written, [m.frequency_hz for m in modes], rtol=1e-15)
    assert all(math.isfinite(m["damping_ratio"]) for m in document["modes"])
