"""The command line: the modes contract, TOML output, one-line errors with status 2."""

import io
import json
import subprocess
import sys

import numpy as np
import pytest

import pt_active_mount as pam
from pt_active_mount.presentation.cli import main


def run(*argv):
    out = io.StringIO()
    status = main(list(argv), out=out)
    return status, out.getvalue()


def test_modes_json_contract():
    status, text = run("modes", "park-singh-active", "--json")
    assert status == 0
    document = json.loads(text)
    assert list(document) == ["system", "modes"] and document["system"] == "park-singh-active"
    modes = document["modes"]
    assert len(modes) == 7
    for mode in modes:
        assert list(mode) == ["frequency_hz", "damping_ratio", "kind", "dominant",
                              "kinetic_energy"]
        assert isinstance(mode["frequency_hz"], float) and isinstance(mode["damping_ratio"], float)
        assert mode["kind"] in ("body", "mount")
        assert set(mode["dominant"]) <= set(pam.DOF_NAMES) and mode["dominant"]
        assert list(mode["kinetic_energy"]) == list(pam.DOF_NAMES)
        assert sum(mode["kinetic_energy"].values()) == pytest.approx(1.0, abs=1e-12)
    frequencies = [m["frequency_hz"] for m in modes]
    assert frequencies == sorted(frequencies)
    np.testing.assert_allclose(frequencies, pam.complex_modes(pam.example("park-singh-active")).frequencies_hz)
    assert [m["kind"] for m in modes].count("mount") == 1


def test_modes_table_and_real_modes():
    status, text = run("modes", "park-singh-passive")
    assert status == 0 and "6 modes (complex eigensolution" in text and "zeta [%]" in text
    status, text = run("modes", "park-singh-passive", "--real", "--frequency", "20", "--json")
    document = json.loads(text)
    assert all(m["kind"] == "body" and m["damping_ratio"] == 0.0 for m in document["modes"])


def test_examples_and_example_round_trip(tmp_path):
    status, text = run("examples")
    assert status == 0 and all(name in text for name in pam.example_names())
    status, text = run("example", "park-singh-coupled")
    path = tmp_path / "coupled.toml"
    path.write_text(text)
    assert pam.read_system(path) == pam.example("park-singh-coupled")
    status, text = run("modes", str(path), "--json")
    assert status == 0 and json.loads(text)["system"] == "park-singh-coupled"


@pytest.mark.parametrize("argv, message", [
    (["modes", "nowhere.toml"], "SYSTEM = 'nowhere.toml': neither a built-in example"),
    (["example", "park-singh"], "NAME = 'park-singh': unknown"),
    (["modes", "park-singh-active", "--frequency", "10"], "use it with --real"),
    (["modes", "park-singh-active", "--real", "--frequency", "ten"],
     "argument --frequency: 'ten': must be a number followed by a unit of Hz"),
    (["modes", "park-singh-active", "--real", "--frequency", "-5"], "must be >= 0"),
    (["launch"], "invalid choice"),
    ([], "the following arguments are required"),
])
def test_bad_input_is_one_line_on_stderr_and_status_2(argv, message, capsys):
    status, text = run(*argv)
    err = capsys.readouterr().err
    assert status == 2 and text == ""
    assert err.count("\n") == 1 and err.startswith("pt-active-mount: error: ")
    assert message in err


def test_bad_file_reports_the_key(tmp_path, capsys):
    path = tmp_path / "bad.toml"
    path.write_text(pam.format_system(pam.example("park-singh-passive")).replace(
        "k = 280000.0", 'k = "280 N"', 1))
    status, _ = run("modes", str(path))
    err = capsys.readouterr().err
    assert status == 2 and "mount[0] (m1).z.k = '280 N'" in err and err.count("\n") == 1


def test_module_entry_point_runs():
    result = subprocess.run([sys.executable, "-m", "pt_active_mount", "examples"],
                            capture_output=True, text=True, check=False)
    assert result.returncode == 0 and "park-singh-active" in result.stdout


def test_frf_json_contract():
    status, text = run("frf", "park-singh-active", "--json", "--xa", "m1=1.5e-3@180")
    assert status == 0
    document = json.loads(text)
    assert list(document) == ["system", "method", "torque", "actuators", "frequency_hz",
                              "response", "zero_by_symmetry", "roundoff"]
    assert document["method"] == "modal" and document["torque"] == 100.0
    assert document["actuators"] == {"m1": {"amplitude": 1.5e-3, "phase_deg": 180.0}}
    np.testing.assert_allclose(document["frequency_hz"], np.linspace(1.0, 50.0, 491))
    system = pam.example("park-singh-active")
    assert list(document["response"]) == list(system.output_names)
    expected = pam.harmonic_response(system, np.linspace(1, 50, 491),
                                     commands={"m1": (1.5e-3, 180.0)})
    rx = document["response"]["rx"]
    np.testing.assert_allclose(np.array(rx["real"]) + 1j * np.array(rx["imag"]), expected["rx"],
                               rtol=1e-12)


def test_frf_csv_plot_and_options(tmp_path):
    csv_path, png_path = tmp_path / "frf.csv", tmp_path / "frf.png"
    status, text = run("frf", "park-singh-passive", "--fmin", "2", "--fmax", "30", "--points",
                       "15", "--torque", "50", "--method", "direct", "--csv", str(csv_path),
                       "--plot", str(png_path))
    assert status == 0 and "T = 50 N m" in text and "method direct" in text
    rows = csv_path.read_text().splitlines()
    assert rows[0].startswith("frequency_hz,x_real,x_imag,y_real") and len(rows) == 16
    assert png_path.stat().st_size > 10000
    values = np.loadtxt(csv_path, delimiter=",", skiprows=1)
    expected = pam.harmonic_response(pam.example("park-singh-passive"), np.linspace(2, 30, 15),
                                     torque=50.0)
    np.testing.assert_allclose(values[:, 7] + 1j * values[:, 8], expected["rx"], rtol=1e-9)


def test_frf_with_base_motion():
    status, text = run("frf", "park-singh-active", "--json", "--torque", "0", "--xb",
                       "xb_z=1mm@0", "--xb", "xb_m2_x=0.2mm@90deg", "--points", "40")
    assert status == 0
    document = json.loads(text)
    assert document["base"] == {"xb_z": {"amplitude": 1e-3, "phase_deg": 0.0},
                                "xb_m2_x": {"amplitude": 2e-4, "phase_deg": 90.0}}
    expected = pam.harmonic_response(pam.example("park-singh-active"), np.linspace(1, 50, 40),
                                     torque=0.0, base={"xb_z": (1e-3, 0.0),
                                                       "xb_m2_x": (2e-4, 90.0)})
    z = document["response"]["z"]
    np.testing.assert_allclose(np.array(z["real"]) + 1j * np.array(z["imag"]), expected["z"],
                               rtol=1e-12)
    status, text = run("frf", "park-singh-passive", "--torque", "0", "--xb", "xb_z=1mm@0",
                       "--points", "5")
    assert status == 0 and "xb_z: 0.001 m at 0 deg" in text


@pytest.mark.parametrize("argv, message", [
    (["frf", "park-singh-active", "--xb", "xb_z=1mm"], "--xb 'xb_z=1mm': must be"),
    (["frf", "park-singh-active", "--xb", "xb_m9_z=1mm@0"], "base['xb_m9_z']: unknown base"),
    (["frf", "park-singh-active", "--xb", "xb_z=1mm@0", "--xb", "xb_z=2mm@0"],
     "base input 'xb_z' is given twice"),
    (["frf", "park-singh-active", "--xa", "m1=1e-3"], "must be MOUNT=AMPLITUDE@PHASE"),
    (["frf", "park-singh-active", "--xa", "m1=big@0"],
     "--xa 'm1=big@0': 'big': must be a number followed by a unit of m"),
    (["frf", "park-singh-active", "--xa", "m1=1 N@0"], "'1 N': has dimension"),
    (["frf", "park-singh-active", "--xa", "m1=1mm@1/0"], "arithmetic is not evaluated"),
    (["frf", "park-singh-active", "--xa", "m9=1e-3@0"], "unknown mount"),
    (["frf", "park-singh-active", "--xa", "m3=1e-3@0"], "not an active mount"),
    (["frf", "park-singh-active", "--xa", "m1=1e-3@0", "--xa", "m1=2e-3@0"], "given twice"),
    (["frf", "park-singh-active", "--fmin", "20", "--fmax", "20"], "fmin must be < fmax"),
    (["frf", "park-singh-active", "--fmin", "-1"], "must be >= 0 Hz"),
    (["frf", "park-singh-active", "--points", "0"], "must be a whole number from 1"),
    (["frf", "park-singh-active", "--method", "fast"], "invalid choice"),
    (["frf", "park-singh-active", "--json", "--csv", "a.csv"], "not allowed with"),
])
def test_frf_bad_input(argv, message, capsys):
    status, _ = run(*argv)
    err = capsys.readouterr().err
    assert status == 2 and message in err and err.count("\n") == 1


def test_actuator_json_contract(tmp_path):
    png = tmp_path / "design.png"
    status, text = run("actuator", "park-singh-active", "--target", "rx", "--target", "base_Fz",
                       "--stroke-limit", "1e-3", "--points", "20", "--json", "--plot", str(png))
    assert status == 0 and png.stat().st_size > 10000
    document = json.loads(text)
    assert list(document) == ["system", "targets", "stroke_limit", "frequency_hz", "actuators",
                              "residual", "reduction_db", "reduction_cap_db", "cancelled"]
    assert document["targets"] == ["rx", "base_Fz"] and document["stroke_limit"] == 1e-3
    np.testing.assert_allclose(document["frequency_hz"], np.linspace(1, 50, 20))
    assert list(document["actuators"]) == ["m1"]
    assert max(document["actuators"]["m1"]["amplitude"]) <= 1e-3 * (1 + 1e-10)
    expected = pam.design_actuator(pam.example("park-singh-active"), np.linspace(1, 50, 20),
                                   targets=["rx", "base_Fz"], stroke_limit=1e-3)
    np.testing.assert_allclose(document["actuators"]["m1"]["phase_deg"], expected.phase_deg[0])
    assert set(document["residual"]) == set(document["reduction_db"]) == set(expected.outputs)


def test_actuator_text_and_null_limit():
    status, text = run("actuator", "park-singh-active", "--target", "rx", "--points", "11")
    assert status == 0 and "stroke limit none" in text and "max ampl. [dB]" in text
    status, text = run("actuator", "park-singh-active", "--target", "rx", "--points", "3",
                       "--json")
    assert json.loads(text)["stroke_limit"] is None


@pytest.mark.parametrize("argv, message", [
    (["actuator", "park-singh-active"], "the following arguments are required: --target"),
    (["actuator", "park-singh-passive", "--target", "rx"], "has no active mount"),
    (["actuator", "park-singh-active", "--target", "roll"], "targets = ['roll']: 'roll' is not one of the outputs"),
    (["actuator", "park-singh-active", "--target", "rx", "--stroke-limit", "0"], "must be > 0"),
    (["actuator", "park-singh-active", "--target", "rx", "--points", "-1"], "must be a whole number from 1"),
])
def test_actuator_bad_input(argv, message, capsys):
    status, _ = run(*argv)
    err = capsys.readouterr().err
    assert status == 2 and message in err and err.count("\n") == 1


def test_static_command():
    status, text = run("static", "park-singh-passive", "--json")
    document = json.loads(text)
    assert status == 0 and list(document) == ["system", "displacement", "elements",
                                              "mount_forces", "load_share", "in_tension",
                                              "over_limit", "rods", "torque", "gear_ratio"]
    np.testing.assert_allclose(document["displacement"]["z"],
                               -100.5 * 9.80665 / (4 * 280e3))
    status, text = run("static", "park-singh-active", "--torque", "300", "--gear-ratio", "2",
                       "--deflection-limit", "2e-3")
    assert status == 0 and "mounts in tension:" in text and "beyond the deflection limit:" in text
    assert "mean torque carried: 600 N m about the crank axis (300 N m at the crank x gear " \
        "ratio 2)" in text
    status, text = run("static", "park-singh-active", "--no-gravity", "--torque", "100")
    assert status == 0 and "no gravity" in text


def test_static_bad_input(capsys):
    status, _ = run("static", "park-singh-active", "--gear-ratio", "-2")
    err = capsys.readouterr().err
    assert status == 2 and "gear_ratio = -2.0: must be > 0" in err


def test_simulate_command(tmp_path):
    csv_path, png, order_map = tmp_path / "sim.csv", tmp_path / "sim.png", tmp_path / "map.png"
    status, text = run("simulate", "park-singh-active", "--rpm", "900", "2100", "--duration", "1",
                       "--dt", "5e-4", "--actuator", "m1=1e-3@180", "--csv", str(csv_path),
                       "--plot", str(png), "--order-map", str(order_map))
    assert status == 0 and "run-up 900 -> 2100 rpm" in text
    assert png.stat().st_size > 10000 and order_map.stat().st_size > 10000
    data = np.loadtxt(csv_path, delimiter=",", skiprows=1)
    header = csv_path.read_text().splitlines()[0].split(",")
    assert header[:3] == ["time", "rpm", "T"] and "F_m1_z" in header
    assert data.shape == (2001, len(header))
    np.testing.assert_allclose(data[[0, -1], 1], [900.0, 2100.0])
    t = data[:, 0]
    theta = pam.crank_angle(t, data[:, 1])
    np.testing.assert_allclose(data[:, header.index("T")], 100 * np.cos(2 * theta), atol=1e-9)
    np.testing.assert_allclose(data[:, header.index("xa_m1")], 1e-3 * np.cos(2 * theta + np.pi),
                               atol=1e-15)


@pytest.mark.parametrize("argv, message", [
    (["simulate", "park-singh-active"], "the following arguments are required: --rpm"),
    (["simulate", "park-singh-active", "--rpm", "1", "2", "3"], "give one speed, or a start"),
    (["simulate", "park-singh-active", "--rpm", "-100"], "speeds must be > 0"),
    (["simulate", "park-singh-active", "--rpm", "1000", "--dt", "0"], "both must be > 0"),
    (["simulate", "park-singh-active", "--rpm", "1000", "--cylinders", "0"], "cylinders = 0"),
    (["simulate", "park-singh-active", "--rpm", "1000", "--order-map", "m.png"], "needs a run-up"),
    (["simulate", "park-singh-active", "--rpm", "1000", "--actuator", "m1=1@"], "must be MOUNT="),
])
def test_simulate_bad_input(argv, message, capsys):
    status, _ = run(*argv)
    err = capsys.readouterr().err
    assert status == 2 and message in err and err.count("\n") == 1


def test_tra_command(tmp_path):
    status, text = run("tra", "park-singh-decoupled", "--json", "--band", "1", "50",
                       "--check-frequency", "20", "--plot", str(tmp_path / "energy.png"))
    document = json.loads(text)
    assert status == 0 and document["decoupled"] is True and document["purity"] > 1 - 1e-12
    assert document["tra"]["angle_deg"] == 0.0 and len(document["modes"]) == 8
    assert all(c["satisfied"] for c in document["conditions"])
    assert document["response_index_max"] < 1e-12
    assert (tmp_path / "energy.png").stat().st_size > 10000
    status, text = run("tra", "park-singh-coupled")
    assert status == 0 and "COUPLED" in text and "violated: static stiffness: force y'" in text


def test_optimise_command(tmp_path):
    out = tmp_path / "new.toml"
    status, text = run("optimise", "park-singh-coupled", "--vary", "m1.location.z=-0.1:0.05",
                       "--vary", "m1.angles.x=-30:30", "--out", str(out), "--json")
    document = json.loads(text)
    assert status == 0 and document["purity_after"] > 1 - 1e-9
    optimised = pam.read_system(out)
    assert optimised.name == "park-singh-coupled-optimised"
    np.testing.assert_allclose(pam.get_parameter(optimised, "m1.angles.x"),
                               document["values"]["m1.angles.x"])


@pytest.mark.parametrize("argv, message", [
    (["optimise", "park-singh-coupled", "--out", "x.toml"], "required: --vary"),
    (["optimise", "park-singh-coupled", "--vary", "m1.angles.x", "--out", "x.toml"],
     "must be NAME=LOW:HIGH"),
    (["optimise", "park-singh-coupled", "--vary", "m1.angles.x=a:b", "--out", "x.toml"],
     "LOW and HIGH must be numbers"),
    (["optimise", "park-singh-coupled", "--vary", "m1.angles.x=-30:30", "--window", "40:10",
      "--out", "x.toml"], "low must be < high"),
    (["tra", "park-singh-coupled", "--band", "10", "5"], "must be 0 <= FMIN < FMAX"),
    (["tra", "park-singh-coupled", "--threshold", "2"], "a purity is at most 1"),
])
def test_tra_and_optimise_bad_input(argv, message, capsys):
    status, _ = run(*argv)
    err = capsys.readouterr().err
    assert status == 2 and message in err and err.count("\n") == 1


def test_fit_command(tmp_path):
    data = str(pam.sample_data("hydraulic"))
    png, new = tmp_path / "fit.png", tmp_path / "fitted.toml"
    status, text = run("fit", data, "--orders", "3/2", "--json", "--plot", str(png),
                       "--into", "park-singh-passive", "--mount", "m2", "--axis", "z",
                       "--out", str(new))
    document = json.loads(text)
    assert status == 0 and document["orders"] == [3, 2] and document["passive"] is True
    assert document["rms_k"] < 0.015 and png.stat().st_size > 10000
    system = pam.read_system(new)
    np.testing.assert_allclose(system.mounts[1].z.numerator, document["numerator"])
    status, text = run("fit", str(pam.sample_data("rubber")))
    assert status == 0 and "fit of orders 1/0" in text


@pytest.mark.parametrize("argv, message", [
    (["fit", "missing.csv"], "missing.csv: cannot be read"),
    (["fit", "SAMPLE", "--orders", "3"], "must be B/A"),
    (["fit", "SAMPLE", "--orders", "5/1"], "at most two more powers of s"),
    (["fit", "SAMPLE", "--into", "park-singh-passive"], "go together"),
    (["fit", "SAMPLE", "--into", "park-singh-passive", "--mount", "m9", "--axis", "z", "--out",
      "x.toml"], "--mount 'm9'"),
])
def test_fit_bad_input(argv, message, capsys):
    argv = [str(pam.sample_data("rubber")) if a == "SAMPLE" else a for a in argv]
    status, _ = run(*argv)
    err = capsys.readouterr().err
    assert status == 2 and message in err and err.count("\n") == 1


def test_version_and_a_closed_pipe(tmp_path):
    import subprocess
    import sys

    result = subprocess.run([sys.executable, "-m", "pt_active_mount", "--version"],
                            capture_output=True, text=True)
    assert result.returncode == 0 and result.stdout.strip() == f"pt-active-mount {pam.__version__}"
    script = ("import sys; from pt_active_mount.presentation.cli import main_entry; "
              "sys.argv = ['pt-active-mount', 'frf', 'park-singh-active', '--json']; main_entry()")
    reader = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE)
    reader.stdout.read(10)
    reader.stdout.close()  # like `| head -c 10`, long before the ~1 MB of JSON is written
    error = reader.stderr.read().decode()
    assert reader.wait(timeout=60) == 1
    assert "Traceback" not in error and "BrokenPipe" not in error


@pytest.mark.parametrize("argv, message", [
    (["frf", "park-singh-active", "--points", "-1"], "--points -1: must be a whole number"),
    (["frf", "park-singh-active", "--points", "100000000"], "from 1 to 1,000,000"),
    (["report", "--torque", "nan", "--out", "{tmp}/nan"], "--torque nan: must be a finite"),
    (["simulate", "park-singh-active", "--rpm", "900", "--duration", "inf"],
     "--duration inf: must be finite"),
    (["simulate", "park-singh-active", "--rpm", "900", "--dt", "1e-9"], "time steps is more"),
])
def test_sizes_and_non_finite_values_are_refused_up_front(argv, message, tmp_path, capsys):
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    assert main(argv) == 2
    error = capsys.readouterr().err
    assert message in error and error.count("\n") == 1 and not (tmp_path / "nan").exists()


@pytest.mark.parametrize("command, plain, with_units", [
    ("frf", ["--torque", "120", "--fmin", "10", "--fmax", "20", "--points", "3"],
     ["--torque", "0.12 kN*m", "--fmin", "600 rpm", "--fmax", "125.66370614359172 rad/s",
      "--points", "3"]),
    ("frf", ["--xa", "m1=0.0015@180", "--points", "3"], ["--xa", "m1=1.5mm@3.14159265358979 rad",
                                                         "--points", "3"]),
    ("actuator", ["--target", "rx", "--stroke-limit", "0.0008", "--points", "3"],
     ["--target", "rx", "--stroke-limit", "0.8 mm", "--points", "3"]),
    ("static", ["--torque", "150", "--deflection-limit", "0.005", "--g", "9.81"],
     ["--torque", "150 N*m", "--deflection-limit", "5 mm", "--g", "9810 mm/s^2"]),
    ("simulate", ["--rpm", "1200", "--duration", "0.2", "--dt", "0.0005"],
     ["--rpm", "20 Hz", "--duration", "200 ms", "--dt", "0.5 ms"]),
    ("tra", ["--band", "5", "30", "--points", "5"], ["--band", "300 rpm", "1800 rpm", "--points",
                                                    "5"]),
])
def test_dimensional_flags_take_unit_strings(command, plain, with_units):
    """The same run with plain SI numbers and with unit strings prints the same JSON."""
    first = run(command, "park-singh-active", *plain, "--json")
    second = run(command, "park-singh-active", *with_units, "--json")
    assert first[0] == second[0] == 0
    a, b = json.loads(first[1]), json.loads(second[1])
    a.pop("description", None), b.pop("description", None)
    _assert_close_documents(a, b)


def _assert_close_documents(a, b):
    if isinstance(a, dict):
        assert a.keys() == b.keys()
        for key in a:
            _assert_close_documents(a[key], b[key])
    elif isinstance(a, list) and a and not isinstance(a[0], str):
        for x, y in zip(a, b, strict=True):
            _assert_close_documents(x, y)
    elif isinstance(a, float):
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-300)
    else:
        assert a == b


def test_standard_input_and_output(tmp_path, monkeypatch):
    toml = pam.format_system(pam.example("park-singh-active"))
    monkeypatch.setattr(sys, "stdin", io.StringIO(toml))
    status, text = run("modes", "-", "--json")
    assert status == 0 and json.loads(text)["system"] == "park-singh-active"
    status, text = run("frf", "park-singh-active", "--points", "4", "--csv", "-")
    rows = text.splitlines()
    assert status == 0 and rows[0].startswith("frequency_hz,x_real") and len(rows) == 5
    csv_text = pam.sample_data("rubber").read_text()
    monkeypatch.setattr(sys, "stdin", io.StringIO(csv_text))
    status, text = run("fit", "-", "--orders", "1/0", "--json")
    assert status == 0 and json.loads(text)["orders"] == [1, 0]
    status, text = run("fit", str(pam.sample_data("rubber")), "--orders", "1/0", "--into",
                       "park-singh-passive", "--mount", "m2", "--axis", "z", "--out", "-")
    assert status == 0 and pam.parse_system(text).mounts[1].z == pam.fit_dynamic_stiffness(
        pam.read_measurement(pam.sample_data("rubber")), (1, 0)).element
    binary = io.TextIOWrapper(io.BytesIO())
    assert main(["tra", "park-singh-active", "--plot", "-"], out=binary) == 0
    binary.flush()
    assert binary.buffer.getvalue().startswith(b"\x89PNG")


def test_only_one_output_goes_to_standard_output(capsys):
    status, _ = run("frf", "park-singh-active", "--csv", "-", "--plot", "-")
    assert status == 2 and "only one output can go to standard output" in capsys.readouterr().err


def test_report_simulate_and_examples_print_json(tmp_path):
    status, text = run("report", "park-singh-passive", "--out", str(tmp_path / "r"), "--points",
                       "50", "--json")
    document = json.loads(text)
    assert status == 0 and document["html"] == str(tmp_path / "r" / "report.html")
    assert document["figures"] and all((tmp_path / "r" / f).exists() for f in document["figures"])
    status, text = run("simulate", "park-singh-active", "--rpm", "1200", "--duration", "0.2",
                       "--json")
    outputs = json.loads(text)["outputs"]
    assert status == 0 and set(outputs) >= set(pam.DOF_NAMES)
    t = np.linspace(0.0, 0.2, 801)
    rpm = np.full_like(t, 1200.0)
    torque = pam.engine_torque(t, rpm, {2.0: (100.0, 0.0)})
    witness = pam.simulate(pam.example("park-singh-active"), t, torque=torque)
    roll = witness.outputs[list(witness.output_labels).index("rx")]
    np.testing.assert_allclose(outputs["rx"]["peak"], np.abs(roll).max(), rtol=1e-12)
    np.testing.assert_allclose(outputs["rx"]["rms"], np.sqrt(np.mean(roll ** 2)), rtol=1e-12)
    status, text = run("examples", "--json")
    assert status == 0 and list(json.loads(text)) == list(pam.example_names())


@pytest.mark.parametrize("command", ["examples", "example", "modes", "frf", "actuator", "static",
                                     "simulate", "tra", "optimise", "fit", "export", "report"])
def test_every_subcommand_help_has_examples(command, capsys):
    with pytest.raises(SystemExit):
        main([command, "--help"])
    text = capsys.readouterr().out
    assert "examples:\n  pt-active-mount " + command in text and "'1 mm'" in text


def test_fit_into_an_active_axis_needs_replace_actuator(tmp_path, capsys):
    data = str(pam.sample_data("rubber"))
    out = tmp_path / "fitted.toml"
    args = ["fit", data, "--orders", "1/0", "--into", "park-singh-active", "--mount", "m1",
            "--axis", "z", "--out", str(out)]
    status, _ = run(*args)
    error = capsys.readouterr().err
    assert status == 2 and "removes the actuator input xa_m1" in error and "--replace-actuator" in error
    assert not out.exists()
    status, _ = run(*args, "--replace-actuator")
    assert status == 0 and not pam.read_system(out).active_mounts


def test_outputs_never_overwrite_their_own_input(tmp_path, capsys):
    source = tmp_path / "system.toml"
    pam.write_system(pam.example("park-singh-coupled"), source)
    before = source.read_bytes()
    status, _ = run("optimise", str(source), "--vary", "m1.angles.x=-30:30", "--out", str(source))
    assert status == 2 and "is the SYSTEM file this command reads" in capsys.readouterr().err
    status, _ = run("fit", str(pam.sample_data("rubber")), "--orders", "1/0", "--into",
                    str(source), "--mount", "m2", "--axis", "z", "--out", str(source))
    assert status == 2 and "is the INTO file this command reads" in capsys.readouterr().err
    assert source.read_bytes() == before


def test_optimise_bounds_take_units(tmp_path):
    plain = run("optimise", "park-singh-coupled", "--vary", "m1.location.z=-0.1:0.05",
                "--maxiter", "3", "--out", str(tmp_path / "a.toml"), "--json")
    units = run("optimise", "park-singh-coupled", "--vary", "m1.location.z=-100mm:50 mm",
                "--maxiter", "3", "--out", str(tmp_path / "b.toml"), "--json")
    assert plain[0] == units[0] == 0
    assert (tmp_path / "a.toml").read_text() == (tmp_path / "b.toml").read_text()


def _epilog_examples():
    from pt_active_mount.presentation.cli import _EPILOGS
    return [line for lines in _EPILOGS.values() for line in lines
            if "|" not in line and ">" not in line]


#: A car: the active powertrain on a body with one mode and a seat (the tpa examples' system).
CAR = pam.example("park-singh-active").replace(
    receiver=pam.ModalReceiver([24.0], [0.02], {m: [[0.0], [0.0], [0.05]] for m in
                                                ("m1", "m2", "m3", "m4")},
                               points={"seat": [[0.0], [0.0], [0.06]]}, name="body"),
    name="car")


def test_tpa_prints_the_api_s_ranking_and_place_the_api_s_placement(tmp_path):
    path = tmp_path / "car.toml"
    pam.write_system(CAR, path)
    status, text = run("tpa", str(path), "--target", "b_seat_z", "--fmin", "5", "--fmax",
                       "60", "--points", "56", "--json")
    assert status == 0
    api = pam.path_contributions(pam.read_system(path), np.linspace(5, 60, 56), "b_seat_z")
    assert [r["path"] for r in json.loads(text)["ranking"]] == [p for p, _ in api.ranking()]
    status, text = run("tpa", str(path), "--target", "b_seat_z", "--rpm", "900", "3000",
                       "--points", "22", "--order", "2", "--plot", str(tmp_path / "p.png"))
    assert status == 0 and text.startswith("paths into b_seat_z (model, order 2, 900-3000 rpm)")
    assert (tmp_path / "p.png").stat().st_size > 10_000
    status, text = run("place", "park-singh-passive", "--rpm", "900", "6000", "--rpm-points",
                       "12", "--order", "2=100", "--order", "4=30 N*m", "--stroke-limit",
                       "0.5 mm", "--json")
    assert status == 0
    api = pam.place_actuators(pam.example("park-singh-passive"), np.linspace(900, 6000, 12),
                              orders={2.0: 100.0, 4.0: 30.0}, stroke_limit=0.5e-3)
    document = json.loads(text)
    assert [r["candidate"] for r in document["ranking"]] == \
        [list(api.candidates[i]) for i in api.order()]
    assert document["orders"] == {"2": 100.0, "4": 30.0}


@pytest.mark.parametrize("argv, message", [
    (["tpa", "park-singh-active", "--target", "b_seat_z"], "the system has no receiver"),
    (["place", "park-singh-passive", "--rpm", "900", "600"], "--rpm 900 600: must be 0 < FROM"),
    (["place", "park-singh-passive", "--rpm", "900", "6000", "--order", "2"],
     "--order 2: must be ORDER=TORQUE"),
    (["place", "park-singh-passive", "--rpm", "900", "6000", "--order", "2=100", "--order",
      "2=50"], "--order 2.0: given twice"),
])
def test_bad_tpa_and_place_commands_are_one_line(argv, message, capsys):
    status, _ = run(*argv)
    err = capsys.readouterr().err
    assert status == 2 and err.count("\n") == 1 and message in err, err


@pytest.mark.parametrize("line", _epilog_examples())
def test_every_help_example_runs(line, tmp_path, monkeypatch):
    """The examples at the end of each subcommand's help work as written."""
    import shlex
    monkeypatch.chdir(tmp_path)
    pam.write_system(pam.example("park-singh-active"), tmp_path / "my_system.toml")
    pam.write_system(CAR, tmp_path / "car.toml")
    (tmp_path / "my_mount.csv").write_text(pam.sample_data("hydraulic").read_text())
    (tmp_path / "cases.toml").write_text('[[case]]\nname = "curb"\n')
    (tmp_path / "rig.csv").write_text(pam.sample_data("rig-amplitudes").read_text())
    campaign = pam.rig.sample_campaign()
    for name, source in (("test.uff", "uff"), ("path.csv", "path"), ("runup.csv", "runup"),
                         ("vehicle.uff", "vehicle")):
        (tmp_path / name).write_bytes(campaign[source].read_bytes())
    exact = pam.secondary_path(pam.example("park-singh-active"))
    pam.rig.write_path(tmp_path / "path.npz", exact)
    status = main(shlex.split(line), out=io.StringIO())
    assert status == 0, line


def test_export_writes_the_same_decks_as_the_api(tmp_path):
    system = pam.example("park-singh-active")
    bdf, adm = tmp_path / "m.bdf", tmp_path / "m.adm"
    status, text = run("export", "park-singh-active", "--nastran", str(bdf), "--adams", str(adm),
                       "--units", "mm-t-s", "--first-id", "500")
    assert status == 0 and "wrote" in text and "N, mm, tonne, s" in text
    assert bdf.read_text() == pam.format_nastran(system, "mm-t-s", 500)
    assert adm.read_text() == pam.format_adams(system, "mm-t-s")
    status, text = run("export", "park-singh-active", "--nastran", "-")
    assert status == 0 and text == pam.format_nastran(system)


def test_static_with_a_load_case_file(tmp_path):
    from test_load_cases import CASE_FILE
    cases = tmp_path / "cases.toml"
    cases.write_text(CASE_FILE)
    status, text = run("static", "park-singh-passive", "--cases", str(cases), "--json")
    assert status == 0
    document = json.loads(text)
    file = pam.read_load_cases(cases)
    expected = pam.solve_load_cases(pam.example("park-singh-passive"), file.cases, file.curves)
    assert document == json.loads(json.dumps(expected.as_dict()))
    status, text = run("static", "park-singh-passive", "--cases", str(cases))
    assert status == 0 and "load case 'WOT'" in text and "body modes [Hz]" in text


def test_static_cases_refuse_the_single_case_flags(tmp_path, capsys):
    cases = tmp_path / "cases.toml"
    cases.write_text('[[case]]\nname = "curb"\n')
    status, _ = run("static", "park-singh-passive", "--cases", str(cases), "--torque", "100")
    assert status == 2 and "--cases with --torque" in capsys.readouterr().err


def test_the_report_takes_load_cases(tmp_path):
    from test_load_cases import CASE_FILE
    cases = tmp_path / "cases.toml"
    cases.write_text(CASE_FILE)
    status, _ = run("report", "park-singh-passive", "--out", str(tmp_path / "r"), "--points",
                    "30", "--cases", str(cases))
    text = (tmp_path / "r" / "report.md").read_text()
    assert status == 0 and "## Load cases" in text and "| WOT: element | deflection [mm] |" in text


def test_fit_per_amplitude_and_one_block():
    path = str(pam.sample_data("rig-amplitudes"))
    status, text = run("fit", path, "--per-amplitude", "--orders", "3/2", "--passive", "--json")
    fits = json.loads(text)["fits"]
    expected = pam.fit_amplitude_tables(pam.read_amplitude_tables(path), (3, 2), passive=True)
    assert status == 0 and [f["amplitude"] for f in fits] == list(expected)
    for document, fit in zip(fits, expected.values()):
        np.testing.assert_allclose(document["numerator"], fit.element.numerator, rtol=1e-12)
    status, text = run("fit", path, "--amplitude", "0.5 mm", "--orders", "3/2", "--json")
    one = pam.fit_dynamic_stiffness(pam.read_measurement(path, amplitude=5e-4), (3, 2))
    assert status == 0
    np.testing.assert_allclose(json.loads(text)["numerator"], one.element.numerator, rtol=1e-12)


def test_control_runs_fxlms_and_summarises_it(tmp_path):
    png = tmp_path / "control.png"
    status, text = run("control", "park-singh-active", "--rpm", "1500", "--duration", "8",
                       "--json", "--plot", str(png))
    summary = json.loads(text)
    assert status == 0 and png.stat().st_size > 10000 and not summary["diverged"]
    t = np.linspace(0.0, 8.0, 16001)  # the command line's grid: both ends
    expected = pam.fxlms(pam.example("park-singh-active"), t, np.full_like(t, 1500.0),
                         {2.0: (100.0, 0.0)})
    assert summary["step"] == expected.step and summary["step_bound"] == expected.step_bound
    assert summary["peak_stroke"]["m1"] == float(np.abs(expected.commands).max())
    assert summary["reduction_db"]["rx"]["2"] > 20.0


def test_control_through_a_voice_coil_reports_its_current_and_force():
    status, text = run("control", "park-singh-active", "--rpm", "1500", "--duration", "4",
                       "--voice-coil", "m1=0.05,2e5,20,50,8", "--json")
    limits = json.loads(text)["actuator_limits"]
    assert status == 0 and set(limits) == {"xa_m1", "i_m1", "Fa_m1"}
    assert limits["i_m1"]["peak"] <= 8.0 and limits["i_m1"]["limit"] == 8.0
    np.testing.assert_allclose(limits["Fa_m1"]["peak"], 50.0 * limits["i_m1"]["peak"])


def test_fit_reads_supplier_files_as_they_arrive(tmp_path, capsys):
    """cp1252 with a preamble (auto), named columns (--columns), an explicit --encoding."""
    german = tmp_path / "lager.csv"
    german.write_bytes(("Prüfstand 3\nLager Motorseite\n"
                        "Frequenz [Hz];Steifigkeit [N/mm];Dämpfung [N*s/m]\n"
                        "1,0;280,0;300\n10,0;280,0;300\n50,0;280,0;300\n").encode("cp1252"))
    status, text = run("fit", str(german), "--orders", "1/0", "--json")
    fit = json.loads(text)
    assert status == 0
    np.testing.assert_allclose(fit["numerator"], [300.0, 280e3], rtol=1e-9)
    odd = tmp_path / "odd.csv"
    K = 280e3 + 2j * np.pi * np.array([1.0, 10.0]) * 300.0          # rubber k + c s
    odd.write_text("F (Hz),Stiff [N/mm],Phi [deg]\n" + "".join(
        f"{f!r},{float(abs(k)) / 1e3!r},{float(np.degrees(np.angle(k)))!r}\n"
        for f, k in zip([1.0, 10.0], K)),
        encoding="utf-16")
    status, text = run("fit", str(odd), "--orders", "1/0", "--encoding", "utf-16",
                       "--columns", "frequency=F,magnitude=Stiff", "--columns", "loss_angle=Phi",
                       "--json")
    assert status == 0
    np.testing.assert_allclose(json.loads(text)["numerator"], [300.0, 280e3], rtol=1e-9)
    capsys.readouterr()
    assert run("fit", str(odd), "--columns", "frequency")[0] == 2
    assert "must be ROLE=NAME" in capsys.readouterr().err
    assert run("fit", str(german), "--encoding", "klingon")[0] == 2
    assert "encoding = 'klingon': unknown" in capsys.readouterr().err


def test_binary_standard_input_is_one_line_of_error(monkeypatch, capsys):
    class Binary:
        buffer = io.BytesIO(bytes(range(128, 256)))
    monkeypatch.setattr(sys, "stdin", Binary())
    assert main(["modes", "-"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "<stdin>: not UTF-8 text (byte 0 (0x80))" in err


def test_an_implausible_design_warns_on_the_command_line(capsys):
    status, text = run("actuator", "transverse-rod", "--target", "F_rod_x", "--fmin", "5",
                       "--fmax", "200", "--points", "60")
    err = capsys.readouterr().err
    assert status == 0 and "f [Hz]" in text
    assert "pt-active-mount: warning: transverse-rod: actuator engine: commands up to" in err
    assert "beyond a plausible stroke of 3 mm" in err


@pytest.mark.parametrize("argv, guess", [
    (["reprot"], "did you mean 'report'?"),
    (["modse", "park-singh-active"], "did you mean 'modes'?"),
    (["report", "--fmaxx", "30"], "did you mean '--fmax'?"),
    (["modes", "park-singh-active", "--jsn"], "did you mean '--json'?"),
])
def test_a_typo_on_the_command_line_gets_a_did_you_mean(argv, guess, capsys):
    assert main(argv, out=io.StringIO()) == 2
    error = capsys.readouterr().err.strip()
    assert error.endswith(guess) and error.count("\n") == 0


@pytest.mark.parametrize("argv", [["--version"], ["--help"], ["modes", "--help"],
                                  ["report", "--help"], ["control", "--help"]])
def test_version_and_help_import_neither_control_nor_scipy(argv):
    """``pt-active-mount --version`` and every ``--help`` answer from the parser alone: a
    page, not the 2-3 s of python-control, scipy and matplotlib (times in benchmarks/)."""
    script = f"""
import sys
sys.argv = ["pt-active-mount"] + {argv!r}
from pt_active_mount.__main__ import main
try:
    main()
except SystemExit as stop:
    heavy = sorted(m for m in ("control", "scipy", "matplotlib", "numpy") if m in sys.modules)
    print("exit", stop.code, "heavy", heavy)
"""
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                            timeout=120)
    lines = result.stdout.splitlines()
    if argv == ["--version"]:
        assert lines[0] == f"pt-active-mount {pam.__version__}"
    else:
        assert lines[0].startswith("usage: pt-active-mount"), result.stdout
    assert lines[-1] == "exit 0 heavy []", result.stderr


def test_the_parser_offers_what_the_api_takes():
    """The parser writes its choices and defaults out (to start fast); they are the API's."""
    from pt_active_mount.analyses.methods import _METHODS
    from pt_active_mount.analyses.settings import DEFAULT_STROKE
    from pt_active_mount.io.nastran import UNIT_SYSTEMS
    from pt_active_mount.presentation import cli
    from pt_active_mount.validation import MAX_FREQUENCIES
    assert cli._METHODS == _METHODS
    assert cli._UNIT_SYSTEMS == tuple(UNIT_SYSTEMS)
    assert cli._DEFAULT_STROKE == DEFAULT_STROKE
    assert cli._MAX_POINTS == MAX_FREQUENCIES


def test_importing_the_package_imports_neither_control_nor_scipy():
    # and importing the package itself imports none of them (its namespace is lazy)
    result = subprocess.run([sys.executable, "-c", "import sys, pt_active_mount as pam; "
                             "print(sorted(m for m in ('control', 'scipy', 'numpy') "
                             "if m in sys.modules), len(pam.__all__))"], capture_output=True,
                            text=True, timeout=120)
    assert result.stdout.split("]")[0] + "]" == "[]", result.stderr
