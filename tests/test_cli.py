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
    assert pam.load(path) == pam.example("park-singh-coupled")
    status, text = run("modes", str(path), "--json")
    assert status == 0 and json.loads(text)["system"] == "park-singh-coupled"


@pytest.mark.parametrize("argv, message", [
    (["modes", "nowhere.toml"], "SYSTEM = 'nowhere.toml': neither a built-in example"),
    (["example", "park-singh"], "NAME = 'park-singh': unknown"),
    (["modes", "park-singh-active", "--frequency", "10"], "use it with --real"),
    (["modes", "park-singh-active", "--real", "--frequency", "ten"], "invalid float value"),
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
    path.write_text(pam.dumps(pam.example("park-singh-passive")).replace(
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
                              "response"]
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


@pytest.mark.parametrize("argv, message", [
    (["frf", "park-singh-active", "--xa", "m1=1e-3"], "must be MOUNT=AMPLITUDE_M@PHASE_DEG"),
    (["frf", "park-singh-active", "--xa", "m1=big@0"], "amplitude and phase must be numbers"),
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
                              "residual", "reduction_db"]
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
    (["actuator", "park-singh-active", "--target", "roll"], "targets ['roll']: unknown"),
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
                                              "over_limit"]
    np.testing.assert_allclose(document["displacement"]["z"],
                               -100.5 * 9.80665 / (4 * 280e3))
    status, text = run("static", "park-singh-active", "--torque", "300", "--gear-ratio", "2",
                       "--deflection-limit", "2e-3")
    assert status == 0 and "in tension:" in text and "beyond the deflection limit:" in text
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
    assert header[:3] == ["time_s", "rpm", "T"] and "F_m1_z" in header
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
    optimised = pam.load(out)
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
    system = pam.load(new)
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
