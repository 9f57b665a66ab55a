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
    sections = {"settings": "Settings", "system": "System",
                "statics": "Static sag and mount loads", "modes": "Modes",
                "response": "Response to the harmonic torque",
                "decoupling": "Torque roll axis and decoupling"}
    if system.active_mounts:
        sections["actuator"] = "Actuator design against the torque"
    sections["placement"] = "Actuator placement"
    for anchor, section in sections.items():
        assert f'<h2 id="{anchor}">{section}</h2>' in html and f"## {section}" in markdown
    assert ("Actuator design" in html) == bool(system.active_mounts)
    # the modes table carries the API's numbers
    for mode in pam.complex_modes(system):
        assert f"{mode.frequency_hz:.3f}" in markdown
    # figures: beside the report, and embedded in the HTML (a file that stands alone)
    pictures = re.findall(r"!\[[^\]]*\]\(([^)]+\.png)\)", markdown)
    assert len(pictures) == (5 if system.active_mounts else 4)
    assert "<pre" not in html   # every data block is a table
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
    assert '<h2 id="response">Response to the harmonic torque</h2>' in html
    assert "CG motions under" in html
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
    # the transfer paths to the seat rail's loudest axis (by peak): the API's ranking
    f = pam.analysis_settings(COUPLED).f_hz
    response = pam.harmonic_response(COUPLED, f, method="direct")
    target = max((f"b_seat_rail_{a}" for a in "xyz"),
                 key=lambda name: np.abs(response[name]).max())
    paths = pam.path_contributions(COUPLED, f, target, method="modal")
    top, rms = paths.ranking()[0]
    assert f"| Main path to {target} | {top}: RMS {rms:.3g} m" in text
    assert (tmp_path / "receiver" / "receiver.png").stat().st_size > 10000
    level = pam.harmonic_response(COUPLED, pam.analysis_settings(COUPLED).f_hz).acceleration_db(
        "b_seat_rail_z")
    assert f"{level.max():.1f}" in text
    pam.write_report(TWO, tmp_path / "two")
    text = (tmp_path / "two" / "report.md").read_text()
    assert "| subframe | 35 | 1.5, 1, 2.2 | 20, 0, -300 |" in text and "subframe - base" in text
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


class _Tables(__import__("html.parser").parser.HTMLParser):
    """The report's tables as the standard library's HTML parser reads them: every table's
    id and rows of cell texts, and the tags of the body's children in order."""

    def __init__(self):
        super().__init__()
        self.tables, self.children, self._depth, self._cell = [], [], 0, None

    def handle_starttag(self, tag, attrs):
        if self._depth == 1:
            self.children.append((tag, dict(attrs).get("id")))
        if tag == "body":
            self._depth = 1
        elif self._depth:
            self._depth += 1
        if tag == "table":
            self.tables.append((dict(attrs).get("id"), []))
        elif tag == "tr":
            self.tables[-1][1].append([])
        elif tag in ("td", "th"):
            self._cell = []

    def handle_endtag(self, tag):
        if self._depth > 1:
            self._depth -= 1
        if tag in ("td", "th"):
            self.tables[-1][1][-1].append("".join(self._cell))
            self._cell = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell.append(data)


def _summary(path):
    reader = _Tables()
    reader.feed(path.read_text())
    return reader, {row[0]: row[1] for row in dict(reader.tables)["summary"][1:]}


@pytest.mark.parametrize("name", ["park-singh-active", "transverse-rod"])
def test_the_report_opens_with_a_summary_whose_numbers_are_the_apis(name, tmp_path):
    import warnings
    system = pam.example(name)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        path = pam.write_report(system, tmp_path / "out")
    reader, summary = _summary(path)
    # the title, then the summary table: the first content
    assert reader.children[:2] == [("h1", None), ("table", "summary")]
    settings = pam.analysis_settings(system)
    f = settings.f_hz
    modes = pam.complex_modes(system)
    for mode in modes:
        assert f"{mode.frequency_hz:.2f} Hz ({100 * mode.damping_ratio:.2f} %" \
            in summary["Modes in the band"]
    report = pam.decoupling_report(system)
    verdict = "DECOUPLED" if report.decoupled else "COUPLED"
    assert summary["Decoupling"].startswith(
        f"roll mode #{report.roll_mode + 1} at {modes[report.roll_mode].frequency_hz:.2f} Hz, "
        f"purity {report.purity:.3f} (threshold 0.95): {verdict}")
    assert summary["Torque roll axis"].startswith(f"{report.tra.angle_deg:.2f} deg")
    roll = system.roll_dof
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", pam.PlausibilityWarning)
        design = pam.design_actuator(system, f, torque=settings.torque, stroke_limit=1e-3)
    reduction = design.reduction_db(roll)
    assert summary[f"Actuator effect on {roll}"].startswith(
        f"median reduction {np.median(reduction):.1f} dB over {f[0]:g}-{f[-1]:g} Hz; reduced "
        f"by 1 dB or more at {100 * np.mean(reduction >= 1):.0f} % of the band")
    worst = max((row["max_amplification_db"], dof) for dof, row in design.coupling().items())
    assert summary["Worst amplification of another DOF"].startswith(
        f"{worst[1]} +{worst[0]:.1f} dB at ")
    mount = system.active_mounts[0]
    assert summary["Stroke"] == (f"{mount}: largest command {1e3 * design.amplitude.max():.3f} "
                                 f"mm, limit 1 mm active over "
                                 f"{100 * design.at_limit.mean():.0f} % of the band")
    # the placement: the API's ranking over the band's order-2 speeds from 600 rpm
    rpm = 30.0 * f[f > 0]
    rpm = rpm[rpm >= 600.0] if rpm.max() > 600.0 else rpm
    ranking = pam.place_actuators(system, np.linspace(rpm.min(), rpm.max(), min(rpm.size, 101)),
                                  orders={2.0: settings.torque}, stroke_limit=1e-3,
                                  method="modal")
    best = ranking.order()[0]
    effect = ("cancels the roll over the run" if ranking.reduction_db[best] >= 120.0 else
              f"{ranking.reduction_db[best]:.1f} dB off the roll's energy over the run")
    assert summary["Best actuator place"] == (
        f"{' + '.join(ranking.candidates[best])}: {effect}, peak stroke "
        f"{1e3 * ranking.peak_stroke[best]:.3g} mm")
    engine = system.engine
    static = pam.static_analysis(system, torque=engine.mean_torque if engine else 0.0,
                                 gear_ratio=engine.gear_ratio if engine else None)
    assert summary["Static sag"].startswith(f"CG z {1e3 * static.displacement[2]:.4g} mm")
    # the warnings the summary lists are the modes', the response's and the design's (the
    # one judgement of each, analyses._plausibility), and write_report raised them too
    listed = [row[1] for row in dict(reader.tables)["summary"][1:] if row[0] == "Warning"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", pam.PlausibilityWarning)
        response = pam.harmonic_response(system, f, torque=settings.torque)
    assert listed == list(modes.plausibility() + response.plausibility()
                          + design.plausibility()) and listed
    assert any("mount lift-off: " in m for m in listed)     # kN against a few hundred N
    assert [str(w.message) for w in caught if w.category is pam.PlausibilityWarning] == \
        [f"{name}: {message}" for message in listed]
    # every link of the summary leads to a section of the page
    anchors = set(__import__("re").findall(r'href="#([^"]+)"', path.read_text()))
    assert anchors <= set(__import__("re").findall(r' id="([^"]+)"', path.read_text()))


def test_the_report_takes_its_band_torque_and_static_torque_from_the_engine(tmp_path):
    system = pam.example("transverse-rod")
    reader, summary = _summary(pam.write_report(system, tmp_path / "r"))
    settings = reader.tables[1][1]       # the table after the summary: the settings
    assert settings[0] == ["setting", "value", "where it came from"]
    rows = {row[0]: row[1:] for row in settings[1:]}
    # the firing order (2) at 6000 rpm is 200 Hz: beyond 1.3 x the highest mode
    assert rows["frequency band"][0] == "1-200 Hz in 1991 points"
    assert "the firing order (order 2) at 6000 rpm (200.0 Hz)" in rows["frequency band"][1]
    assert rows["harmonic torque"] == ["60 N m", "the engine's firing-order torque"]
    assert rows["static load"][0] == "gravity and 180 N m mean torque x gear ratio 3.9 = " \
                                     "702 N m carried"
    assert summary["Settings"] == "1-200 Hz (1991 points), T = 60 N m, stroke limit 1 mm"
    # the rod is judged as a rod; the torque carried is the geared one
    assert "under 702 N m; mounts in tension: none; rods: rod" in summary["Static sag"]
    # and everything given overrides the system's
    reader, summary = _summary(pam.write_report(system, tmp_path / "given", f_hz=[10, 20, 30],
                                                torque=50.0, stroke_limit=None))
    rows = {row[0]: row[1:] for row in reader.tables[1][1][1:]}
    assert rows["frequency band"] == ["10-30 Hz in 3 points", "given"]
    assert rows["harmonic torque"] == ["50 N m", "given"]
    assert rows["actuator stroke"] == ["no stroke limit", "given"]


def test_the_summary_quoted_in_getting_started_is_the_reports(tmp_path):
    import pathlib
    import warnings
    text = (pathlib.Path(__file__).parents[1] / "docs" / "getting-started.md").read_text()
    quoted = dict(re.findall(r"^\| ([A-Z][^|]+?) \| ([^|]+?) \|$", text, re.M))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", pam.PlausibilityWarning)
        _, summary = _summary(pam.write_report(pam.example("park-singh-active"), tmp_path))
    assert len(quoted) == 5 and {k: summary[k] for k in quoted} == quoted


def test_the_report_leaves_the_callers_backend_and_process_alone(tmp_path):
    """A notebook user's backend stays theirs, pyplot holds no figure of the report, and the
    caller's process is not forked (the command line, its own process, draws on two)."""
    import subprocess
    import sys
    script = f"""
import os, matplotlib
matplotlib.use("svg")
import matplotlib.pyplot as plt
import pt_active_mount as pam
forks = []
real_fork = os.fork
os.fork = lambda: forks.append(1) or real_fork()
pam.write_report(pam.example("park-singh-passive"), {str(tmp_path / "r")!r},
                 f_hz=[5.0, 10.0, 20.0])
assert matplotlib.get_backend() == "svg", matplotlib.get_backend()
assert plt.get_fignums() == [], plt.get_fignums()
assert forks == [], forks
print("untouched")
"""
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                            timeout=300)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "untouched"
    assert len(list((tmp_path / "r").glob("*.png"))) == 4


def test_a_test_adds_its_correlation_to_the_report_and_the_summary(tmp_path):
    pytest.importorskip("pyuff")
    from pt_active_mount import rig
    test = rig.read_uff(rig.sample_campaign()["uff"])
    system = pam.example("park-singh-active")
    path = pam.write_report(system, tmp_path / "tested", test=test)
    markdown = path.with_suffix(".md").read_text()
    expected = rig.correlate_modes(system, test.modes)
    assert "## Correlation with the test" in markdown and (path.parent / "test_mac.png").exists()
    summary = markdown.split("\n## ")[0]
    assert f"| Test modes | {len(expected.pairs)} of 6 test modes paired (least MAC " \
           f"{expected.pair_mac.min():.2f})" in summary
    assert "| Test FRFs | 24 accelerance channels" in summary
    with pytest.raises(pam.ModelTypeError, match="must be UffData"):
        pam.write_report(system, tmp_path / "other", test="campaign.uff")


def _snapshot(folder):
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


@pytest.mark.parametrize("failure", [KeyboardInterrupt(), OSError(28, "No space left on device")],
                         ids=["ctrl-c", "full-disk"])
def test_an_interrupted_report_leaves_the_earlier_one_intact(tmp_path, monkeypatch, failure):
    """Ctrl-C or a full disk while the figures are written: the earlier report is there,
    byte for byte, and nothing else is left beside it (no partial folder, no stray file)."""
    import pt_active_mount.presentation.report as report
    monkeypatch.setattr(report, "_png", lambda draw: b"\x89PNG\r\n\x1a\n")
    folder = tmp_path / "report"
    pam.write_report(pam.example("park-singh-passive"), folder, f_hz=np.linspace(1, 50, 20))
    before = _snapshot(folder)
    written = []
    original = report.write_atomic

    def failing(path, data, name):
        written.append(path)
        if len(written) == 4:             # after three of the figures
            raise failure
        return original(path, data, name)
    monkeypatch.setattr(report, "write_atomic", failing)
    with pytest.raises(type(failure)):
        pam.write_report(pam.example("park-singh-active"), folder, f_hz=np.linspace(1, 50, 20))
    assert _snapshot(folder) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["report"]
    assert all(folder not in p.parents and p.parent != folder for p in written)  # staged


def test_ctrl_c_in_a_command_is_one_line_and_status_130(tmp_path, monkeypatch, capsys):
    import pt_active_mount.presentation._commands as commands

    def interrupted(arguments, out):
        raise KeyboardInterrupt
    monkeypatch.setattr(commands, "_report", interrupted)
    status = main(["report", "park-singh-passive", "--out", str(tmp_path / "r")])
    assert status == 130
    err = capsys.readouterr().err
    assert err == "pt-active-mount: interrupted\n"
    assert not (tmp_path / "r").exists()


def test_a_report_folder_has_the_permissions_mkdir_gives(tmp_path):
    import os
    umask = os.umask(0o022)
    try:
        pam.write_report(pam.example("park-singh-passive"), tmp_path / "r",
                         f_hz=np.linspace(1, 50, 10))
    finally:
        os.umask(umask)
    assert (tmp_path / "r").stat().st_mode & 0o777 == 0o755
