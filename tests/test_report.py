"""The report: HTML and Markdown with every section, figures beside, numbers from the API."""

import base64
import re

import numpy as np
import pytest

import pt_active_mount as pam
from pt_active_mount.presentation.cli import main

pytestmark = pytest.mark.usefixtures("close_figures")


@pytest.mark.parametrize("name", ["park-singh-active", "park-singh-passive"])
def test_report_has_every_section(name, tmp_path):
    system = pam.example(name)
    path = pam.write_report(system, tmp_path / "out", f_hz=np.linspace(1, 50, 50))
    html = path.read_text()
    markdown = (tmp_path / "out" / "report.md").read_text()
    sections = ["System", "Static sag and mount loads", "Modes", "Response to the harmonic torque",
                "Torque roll axis and decoupling"]
    if system.active_mounts:
        sections.append("Actuator design against the torque")
    for section in sections:
        assert f"<h2>{section}</h2>" in html and f"## {section}" in markdown
    assert ("Actuator design" in html) == bool(system.active_mounts)
    # the modes table carries the API's numbers
    for mode in pam.complex_modes(system):
        assert f"{mode.frequency_hz:.3f}" in markdown
    # figures: beside the report, and embedded in the HTML (a file that stands alone)
    pictures = re.findall(r"!\[[^\]]*\]\(([^)]+\.png)\)", markdown)
    assert len(pictures) == (5 if system.active_mounts else 4)
    for picture in pictures:
        data = (tmp_path / "out" / picture).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n"
        assert base64.b64encode(data).decode() in html
    assert "src=\"data:image/png;base64," in html and "<img src=\"" not in html


def test_report_command_is_the_readme_main_job(tmp_path, capsys):
    import io
    out = io.StringIO()
    status = main(["report", "--out", str(tmp_path / "r"), "--points", "40"], out=out)
    assert status == 0 and "report.html" in out.getvalue()
    assert "park-singh-active" in (tmp_path / "r" / "report.html").read_text()
    status = main(["report", "park-singh-active", "--out", str(tmp_path / "x"),
                   "--stroke-limit", "0"], out=io.StringIO())
    assert status == 2 and "--stroke-limit 0.0: must be > 0" in capsys.readouterr().err


def test_report_of_a_system_with_measured_tables(tmp_path):
    base = pam.example("park-singh-passive")
    table = pam.read_measurement(pam.sample_data("rubber"), extrapolate=True,
                                 static_stiffness=280e3)
    system = base.replace(mounts=[pam.Mount(m.name, m.location, x=m.x, y=m.y, z=table)
                                  for m in base.mounts], name="measured")
    html = pam.write_report(system, tmp_path, f_hz=np.linspace(1, 50, 30)).read_text()
    assert "<h2>Response to the harmonic torque</h2>" in html and "CG motions under" in html
    assert html.count("Not available for this system") == 2  # modes, decoupling


@pytest.mark.slow
def test_figures_drawn_in_a_forked_child_equal_the_ones_drawn_here():
    """The report draws every other figure in a child process: the same bytes as drawing all.

    Run in a fresh interpreter: the test session has other threads (tqdm's monitor, dask),
    and with other threads alive the report rightly draws everything itself.
    """
    import os
    import subprocess
    import sys

    if not hasattr(os, "fork") or (os.cpu_count() or 1) < 2:
        pytest.skip("no fork on this machine: the report draws serially")
    script = """
import os, matplotlib
matplotlib.use("Agg")
import numpy as np
import pt_active_mount as pam
from pt_active_mount.presentation import report
system = pam.example("park-singh-passive")
response = pam.harmonic_response(system, np.linspace(1.0, 50.0, 60))
draws = [lambda: response.plot(), lambda: pam.complex_modes(system).plot(),
         lambda: pam.plot_axes(system)]
forks, real_fork = [], os.fork
def counting_fork():
    forks.append(1)
    return real_fork()
os.fork = counting_fork
parallel = report._render_all(draws)
assert parallel == [report._png(draw) for draw in draws], "different bytes"
assert forks == [1], forks
print("same bytes, one child")
"""
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                            timeout=300)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "same bytes, one child"


def test_the_report_never_overwrites_a_users_folder(tmp_path, capsys, monkeypatch):
    """A folder with the user's own files is refused (exit 2, nothing changed) unless --force;
    an earlier report's folder is written again.  (What the figures show is not the point
    here: each is drawn as an empty PNG.)"""
    import pt_active_mount.presentation.report as report
    monkeypatch.setattr(report, "_png", lambda draw: b"\x89PNG\r\n\x1a\n")
    own = tmp_path / "mine"
    own.mkdir()
    (own / "report.md").write_text("my notes")
    status = main(["report", "park-singh-passive", "--out", str(own), "--points", "20"])
    assert status == 2 and "not an earlier report" in capsys.readouterr().err
    assert (own / "report.md").read_text() == "my notes" and len(list(own.iterdir())) == 1
    assert main(["report", "park-singh-passive", "--out", str(own), "--points", "20",
                 "--force"]) == 0
    assert (own / "report.md").read_text() != "my notes"
    fresh = tmp_path / "fresh"
    assert main(["report", "park-singh-passive", "--out", str(fresh), "--points", "20"]) == 0
    assert main(["report", "park-singh-passive", "--out", str(fresh), "--points", "20"]) == 0
    with pytest.raises(pam.OutputError, match="is a file"):
        pam.write_report(pam.example("park-singh-passive"), own / "report.md")


@pytest.mark.slow
def test_report_of_a_system_on_a_receiver_and_of_two_bodies(tmp_path):
    from test_body import TWO
    from test_receivers import COUPLED
    pam.write_report(COUPLED, tmp_path / "receiver")
    text = (tmp_path / "receiver" / "report.md").read_text()
    assert "## Receiver" in text and "b_seat_rail_z" in text and "body_mode1" in text
    assert (tmp_path / "receiver" / "receiver.png").stat().st_size > 10000
    level = pam.harmonic_response(COUPLED, np.linspace(1.0, 50.0, 491)).acceleration_db(
        "b_seat_rail_z")
    assert f"{level.max():.1f}" in text
    pam.write_report(TWO, tmp_path / "two")
    text = (tmp_path / "two" / "report.md").read_text()
    assert "Body 'subframe': mass 35 kg" in text and "subframe - base" in text
    assert "subframe_rz" in text and "Not available" not in text


def test_a_report_that_fails_leaves_no_folder_behind(tmp_path, monkeypatch):
    import pt_active_mount.presentation.report as report

    def broken(*args, **kwargs):  # not a ModelError, which a section reports as not available
        raise RuntimeError("a section failed")
    monkeypatch.setattr(report, "static_analysis", broken)
    folder = tmp_path / "new" / "report"
    with pytest.raises(RuntimeError, match="a section failed"):
        pam.write_report(pam.example("park-singh-passive"), folder)
    assert list(tmp_path.iterdir()) == []   # nor the folder above it, which it made too


@pytest.mark.parametrize("kwargs, message", [
    (dict(f_hz=[-1.0, 10.0]), "f_hz contains -1.0"), (dict(torque=float("nan")), "torque = nan"),
    (dict(stroke_limit=-1e-3), "stroke_limit = -0.001"), (dict(threshold=1.5), "threshold = 1.5"),
])
def test_report_arguments_are_checked_before_anything_is_written(kwargs, message, tmp_path):
    folder = tmp_path / "r"
    with pytest.raises(pam.ModelError, match=re.escape(message)):
        pam.write_report(pam.example("park-singh-passive"), folder, **kwargs)
    assert not folder.exists()
