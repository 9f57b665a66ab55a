"""The test-rig commands: correlate, update, identify, orders, and control with a path model."""

import csv
import io
import json
import pathlib

import numpy as np
import pytest

import pt_active_mount as pam
from pt_active_mount import rig
from pt_active_mount.io.measurements import SAMPLE_NAMES
from pt_active_mount.presentation.cli import main

pytest.importorskip("pyuff")
FILES = {k: str(v) for k, v in rig.sample_campaign().items()}


def run(*argv):
    out = io.StringIO()
    status = main(list(argv), out=out)
    return status, out.getvalue()


def test_correlate_prints_the_pairs_first_and_the_same_as_the_api():
    status, text = run("correlate", "park-singh-active", FILES["uff"])
    assert status == 0 and text.startswith("park-singh-active against")
    status, text = run("correlate", "park-singh-active", FILES["uff"], "--json")
    document = json.loads(text)
    api = rig.correlate_modes(pam.example("park-singh-active"), rig.read_uff(FILES["uff"]).modes)
    assert [p["mac"] for p in document["modes"]["pairs"]] == pytest.approx(list(api.pair_mac))
    assert len(document["frfs"]["channels"]) == 24


def test_update_writes_the_updated_system_and_the_factors_mean_the_models_value(tmp_path):
    out = tmp_path / "updated.toml"
    status, text = run("update", "park-singh-active", FILES["uff"], "--vary", "m2_z.k=0.5:2",
                       "--vary", "m3_z.k=0.5:2", "--vary", "m4_z.k=0.5:2", "--out", str(out),
                       "--json")
    assert status == 0
    document = json.loads(text)
    assert document["parameters"]["m2_z.k"]["bounds"] == [140e3, 560e3]
    updated = pam.read_system(out)
    assert pam.get_parameter(updated, "m2_z.k") == pytest.approx(
        document["parameters"]["m2_z.k"]["updated"])


def test_identify_from_the_channel_csv_writes_a_path_control_runs_with(tmp_path):
    path = tmp_path / "path.npz"
    status, text = run("identify", FILES["path"], "--input", "xa_m1", "--output", "rx",
                       "--nperseg", "2048", "--band", "2:60", "--tolerance", "0.05",
                       "--out", str(path), "--json")
    assert status == 0
    document = json.loads(text)
    assert document["order"] >= 2 and document["error"] <= 0.05
    with np.load(path) as archive:
        assert list(archive["inputs"]) == ["xa_m1"] and list(archive["outputs"]) == ["rx"]
    status, text = run("control", "park-singh-active", "--rpm", "1500", "--duration", "1",
                       "--path-model", str(path), "--json")
    assert status == 0
    summary = json.loads(text)
    assert summary["path_model"] == str(path) and not summary["diverged"]


def test_modes_from_test_writes_the_api_s_modes_as_a_uff_55_pyuff_reads(tmp_path):
    import pyuff
    out = tmp_path / "modes.uff"
    status, text = run("modes-from-test", FILES["uff"], "--band", "3:60", "--out", str(out),
                       "--plot", str(tmp_path / "stabilisation.png"))
    assert status == 0 and text.startswith("campaign: 7 modes from 12 x 2 FRFs, 3-60 Hz")
    assert (tmp_path / "stabilisation.png").stat().st_size > 10_000
    api = rig.identify_modes(rig.read_uff(FILES["uff"]), band_hz=(3, 60))
    sets = [s for s in pyuff.UFF(str(out)).read_sets() if s["type"] == 55]
    eig = np.array([s["eig"] for s in sets])
    np.testing.assert_allclose(np.abs(eig) / (2 * np.pi), api.modes.frequencies_hz, rtol=1e-5)
    nodes = [s for s in pyuff.UFF(str(out)).read_sets() if s["type"] == 2411][0]
    assert sorted(nodes["node_nums"]) == [1, 2, 3, 4, 5]
    status, text = run("modes-from-test", FILES["uff"], "--band", "3:60", "--out", str(out),
                       "--json")
    document = json.loads(text)
    assert document["frequencies_hz"] == pytest.approx(api.modes.frequencies_hz.tolist())
    assert document["scaled"] is False and document["out"] == str(out)
    # the file goes on into the correlation as a test's modes
    read = rig.read_uff(out).modes
    np.testing.assert_allclose(read.frequencies_hz, api.modes.frequencies_hz, rtol=1e-5)
    assert np.all(np.diag(rig.mac(read.shapes, api.modes.shapes)) > 1 - 1e-9)


def test_tpa_from_a_test_gives_the_api_s_forces_both_ways():
    mounts = {"m1": (11, 101), "m2": (12, 102), "m3": (13, 103), "m4": (14, 104)}
    argv = ["tpa", "park-singh-active", "--test", FILES["vehicle"], "--target", "301:+Z",
            "--noise", "0.01", "--frf-noise", "0.01"]
    for mount, (a, p) in mounts.items():
        argv += ["--mount", f"{mount}={a},{p}"]
    status, text = run(*argv, "--json")
    assert status == 0
    document = json.loads(text)
    data = rig.read_uff(FILES["vehicle"])
    f, active, passive = rig.mount_motions(data, mounts)
    api = rig.mount_stiffness_forces(pam.example("park-singh-active"), f, active, passive)
    re, im = document["mount stiffness"]["forces"]["forces"]
    np.testing.assert_allclose(np.array(re) + 1j * np.array(im), api.forces, rtol=1e-12)
    assert [r["path"] for r in document["matrix inversion"]["paths"]["ranking"]] and \
        document["measured_rms"] > 0
    status, text = run(*argv)
    assert status == 0 and text.startswith(f"{FILES['vehicle']}: 301:+Z measured, RMS")
    assert "path forces (matrix inversion" in text and "paths into 301:+Z (mount stiffness" in text
    assert run("tpa", "park-singh-active", "--test", FILES["vehicle"], "--target",
               "301:+Z")[0] == 2                       # no --mount


def test_samples_copies_the_shipped_files_and_keeps_what_is_there(tmp_path):
    status, text = run("samples", "--out", str(tmp_path / "data"))
    assert status == 0 and text.count("wrote") == 4 + len(SAMPLE_NAMES)
    for name, source in rig.sample_campaign().items():
        assert (tmp_path / "data" / source.name).read_bytes() == source.read_bytes()
    assert (tmp_path / "data" / "hydraulic_mount.csv").read_bytes() == \
        pam.sample_data("hydraulic").read_bytes()
    (tmp_path / "data" / "campaign.uff").write_text("mine")
    status, _ = run("samples", "--out", str(tmp_path / "data"))
    assert status == 2 and (tmp_path / "data" / "campaign.uff").read_text() == "mine"
    status, text = run("samples", "--out", str(tmp_path / "data"), "--force", "--json")
    assert status == 0 and len(json.loads(text)["files"]) == 4 + len(SAMPLE_NAMES)
    assert (tmp_path / "data" / "campaign.uff").read_bytes() == \
        rig.sample_campaign()["uff"].read_bytes()
    (tmp_path / "file").write_text("x")
    assert run("samples", "--out", str(tmp_path / "file"))[0] == 2


def test_orders_cuts_the_run_up_at_the_tacho_speed(tmp_path):
    status, text = run("orders", FILES["runup"], "--tacho", "tacho", "--channel", "rx",
                       "--order", "2", "--csv", str(tmp_path / "cuts.csv"), "--json")
    assert status == 0
    document = json.loads(text)
    # the speed is held before the first pair of pulses
    assert document["rpm_range"][0] == pytest.approx(600, rel=0.06)
    assert document["rpm_range"][1] == pytest.approx(3000, rel=0.02)
    with open(tmp_path / "cuts.csv", newline="") as handle:          # the csv module reads it
        rows = list(csv.DictReader(handle))
    data = rig.read_channels(FILES["runup"])
    pulses = rig.tacho_pulses(data.t, data["tacho"], 1)
    track = pam.track_orders(data.t, data["rx"], pulses.rpm(data.t), [2.0],
                             angle=pulses.angle(data.t))          # locked to the crank
    np.testing.assert_allclose([float(r["order_2_amplitude"]) for r in rows],
                               np.abs(track.phasors[0]), rtol=1e-12)
    np.testing.assert_allclose([float(r["rpm"]) for r in rows], track.rpm, rtol=1e-12)


@pytest.mark.parametrize("argv, message", [
    (["identify", "nowhere.csv", "--out", "p.npz"], "needs --input"),
    (["update", "park-singh-active", "nowhere.uff", "--vary", "m2_z.k=0.5:2", "--out", "x.toml"],
     "nowhere.uff: no such file"),
    (["orders", "x.csv", "--channel", "rx"], "one of the arguments --tacho --rpm-channel"),
    (["modes-from-test", FILES["path"], "--out", "m.uff"], "campaign_path.csv"),
    (["modes-from-test", FILES["uff"], "--max-order", "7", "--out", "m.uff"],
     "max_order = 7: must be an even whole number"),
    (["update", "park-singh-active", str(FILES["uff"]), "--vary", "m2_z.k=0.5:2", "--vary",
      "m2_z.k=0.8:1.2", "--out", "x.toml"], "--vary m2_z.k: given twice"),
    (["optimise", "park-singh-coupled", "--vary", "m1.location.z=-0.1:0.05", "--vary",
      "m1.location.z=-0.2:0.05", "--out", "x.toml"], "--vary m1.location.z: given twice"),
    (["control", "park-singh-active", "--voice-coil", "m1=0.05,2e5,20,50", "--voice-coil",
      "m1=0.05,2e5,20,60", "--rpm", "1500"], "--voice-coil m1: given twice"),
    (["simulate", "park-singh-active", "--actuator", "m1=1mm@0", "--actuator", "m1=2mm@0",
      "--rpm", "1500"],
     "--actuator m1: given twice"),
])
def test_bad_rig_commands_are_one_line_and_status_2(argv, message, capsys):
    status, text = run(*argv)
    err = capsys.readouterr().err
    assert status == 2 and err.count("\n") == 1 and message in err


#: (command, option dest, API function, its parameter): a CLI default must be the API's
_SHARED_DEFAULTS = [
    ("identify", "tolerance", rig.identify_path, "tolerance"),
    ("identify", "order", rig.identify_path, "order"),
    ("identify", "nperseg", rig.estimate_frf, "nperseg"),
    ("update", "frequency_noise", rig.update_model, "frequency_noise"),
    ("update", "shape_noise", rig.update_model, "shape_noise"),
    ("update", "level_noise", rig.update_model, "level_noise_db"),
    ("correlate", "threshold", rig.correlate_modes, "threshold"),
    ("modes-from-test", "max_order", rig.identify_modes, "max_order"),
]


@pytest.mark.parametrize("command, dest, function, parameter", _SHARED_DEFAULTS,
                         ids=lambda v: v if isinstance(v, str) else None)
def test_a_command_line_default_is_the_apis(command, dest, function, parameter):
    import inspect

    from pt_active_mount.presentation.cli import _parser
    parser = _parser()
    sub = next(a for a in parser._actions if getattr(a, "choices", None) and command in
               a.choices).choices[command]
    default = next(a.default for a in sub._actions if a.dest == dest)
    assert default == inspect.signature(function).parameters[parameter].default


def test_the_documented_command_and_python_give_one_path(tmp_path):
    """docs/test-rig.md's identify line and docs/test-identification.md's Python, same file."""
    import re
    docs = pathlib.Path(__file__).parent.parent / "docs"
    line = next(t for t in (docs / "test-rig.md").read_text().splitlines()
                if t.startswith("pt-active-mount identify"))
    argv = line.split()[1:]
    argv[argv.index("campaign_path.csv")] = FILES["path"]
    argv[argv.index("path.npz")] = str(tmp_path / "path.npz")
    status, text = run(*argv, "--json")
    assert status == 0
    page = (docs / "test-identification.md").read_text()
    nperseg = int(re.search(r"nperseg=(\d+)", page)[1])
    tolerance = float(re.search(r"identify_path\(estimate.frd\(\), tolerance=([\d.]+)", page)[1])
    estimate = rig.estimate_frf(rig.read_channels(FILES["path"]), ["xa_m1"], ["rx"],
                                nperseg=nperseg)
    path = rig.identify_path(estimate.frd(), tolerance=tolerance, band_hz=(2.0, 60.0))
    assert json.loads(text)["order"] == path.order


def test_an_updated_model_is_named_as_updated(tmp_path):
    out = tmp_path / "updated.toml"
    status, _ = run("update", "park-singh-active", FILES["uff"], "--vary", "m2_z.k=0.5:2",
                    "--out", str(out))
    assert status == 0
    import tomllib
    assert tomllib.loads(out.read_text())["name"] == "park-singh-active (updated)"
    status, text = run("control", str(out), "--rpm", "1500", "--duration", "0.5")
    assert status == 0 and text.startswith("park-singh-active (updated)")


@pytest.mark.parametrize("command, patched", [
    (["update", "park-singh-active", FILES["uff"], "--vary", "m2_z.k=0.5:2"],
     ("pt_active_mount.presentation._commands", "update_model")),
    (["report", "park-singh-active", "--test", FILES["uff"]],
     ("pt_active_mount.presentation.report", "correlate_frfs")),
], ids=["update", "report --test"])
def test_ctrl_c_inside_a_rig_command_is_one_line_status_130_and_nothing_left(
        command, patched, tmp_path, monkeypatch, capsys):
    import importlib
    module = importlib.import_module(patched[0])

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt
    monkeypatch.setattr(module, patched[1], interrupted)
    out = tmp_path / ("updated.toml" if command[0] == "update" else "report")
    status, _ = run(*command, "--out", str(out))
    assert status == 130
    assert capsys.readouterr().err == "pt-active-mount: interrupted\n"
    assert list(tmp_path.iterdir()) == []
