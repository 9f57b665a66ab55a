"""``pt-active-mount report``: one HTML report (with a Markdown twin) of a system.

The answer first: a summary table of the numbers an engineer signs off on (the
modes in the band, the decoupling verdict, the actuator's effect and its stroke,
the warnings), each linking to its section.  Then the settings used and where
they came from (`analysis_settings`: the band, torque and stroke from the system
unless given), the system, its statics, the modes, the response, the torque roll
axis and decoupling, and for active systems the optimal actuator amplitude and
phase against the torque and what it does.  Every data block is an HTML table
with its units; figures are PNG files beside the report, embedded in the HTML so
that the HTML file stands alone.
"""

from __future__ import annotations

import base64
import html
import os
import pathlib
import pickle
import re
import shutil
import tempfile
import threading
import warnings

import numpy as np
from scipy.optimize import linear_sum_assignment

from ..analyses.actuator import REDUCTION_CAP_DB, design_actuator
from ..analyses.decoupling import decoupling_report
from ..analyses.load_cases import solve_load_cases
from ..analyses.modes import complex_modes, real_modes
from ..analyses.harmonic import harmonic_response
from ..core.signals import without_roundoff
from ..analyses.settings import DEFAULT_STROKE, analysis_settings
from ..analyses.statics import static_analysis
from ..analyses.transfer_paths import path_contributions
from ..errors import ModelError, ModelTypeError, OutputError, PlausibilityWarning
from ..io.files import write_atomic
from ..model.body import DOF_NAMES
from ..model.body import AXES
from ..model.system import require_system
from ..studies.placement import place_actuators
from ..rig.correlation import correlate_frfs, correlate_modes, model_frfs
from ..rig.uff import UffData
from ..validation import real_number
from .mode_shapes import plot_axes, plot_mode_sheet
from ._figures import offscreen
from ._figures import _figure_bytes
from .response_plots import plot_acceleration_levels

__all__ = ["write_report"]

_STYLE = """body{font-family:system-ui,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;
color:#222}table{border-collapse:collapse;margin:0.6em 0 1em;font-size:0.85em}
td,th{border:1px solid #bbb;padding:3px 7px;text-align:left;vertical-align:top}
th{background:#eee}td.n{text-align:right;white-space:nowrap}
.scroll{max-width:100%;overflow-x:auto}
table.summary{width:100%;font-size:0.95em}table.summary td{text-align:left;
overflow-wrap:anywhere}table.summary td:first-child{white-space:nowrap;font-weight:600}
table.summary td:last-child{white-space:nowrap}
tr.warning td{background:#fff4e0}
img{max-width:100%;border:1px solid #ddd;margin:0.5em 0}figure{margin:0}
figcaption{font-size:0.85em;color:#555}
h2{border-bottom:1px solid #ccc;padding-bottom:0.2em;margin-top:2em}"""


class _Link:
    """A table cell that links to a section (``#anchor``)."""

    def __init__(self, text: str, anchor: str):
        self.text, self.anchor = text, anchor

    def html(self) -> str:
        return f'<a href="#{self.anchor}">{html.escape(self.text)}</a>'

    def markdown(self) -> str:
        return f"[{self.text}](#{self.anchor})"


#: A cell of numbers (right-aligned, as numbers are read); anything else reads from the left.
_NUMERIC = re.compile(r"^[-+]?(\d[\d.,e+\- ]*|cancelled|from 0|no motion|-)$")


def _cell_html(value) -> str:
    if isinstance(value, _Link):
        return f"<td>{value.html()}</td>"
    text = str(value)
    mark = ' class="n"' if _NUMERIC.match(text) else ""
    return f"<td{mark}>{html.escape(text)}</td>"


def _cell_markdown(value) -> str:
    text = value.markdown() if isinstance(value, _Link) else str(value)
    return text.replace("|", "\\|").replace("\n", " ")


#: The summary's rows in the order an engineer reads them: what the system does, whether it
#: is decoupled, what the actuator achieves and costs, then the statics and the settings.
_SUMMARY_ORDER = ("modes", "test", "test frfs", "decoupling", "tra", "actuator",
                  "amplification", "stroke", "placement", "statics", "receiver", "paths",
                  "settings", "unavailable")


class _Document:
    """Builds the HTML and the Markdown side by side."""

    def __init__(self, folder: pathlib.Path):
        self.folder = folder
        self.html, self.markdown, self.figures = [], [], []
        self.rows, self.warnings = [], []   # of the summary: (kind, item, text, anchor)

    def heading(self, text, level=2, anchor=None):
        ident = f' id="{anchor}"' if anchor else ""
        self.html.append(f"<h{level}{ident}>{html.escape(text)}</h{level}>")
        self.markdown.append(f"{'#' * level} {text}\n")

    def summarise(self, kind: str, item: str, text: str, anchor: str):
        """A row of the summary table (placed by its ``kind``), linking to ``anchor``."""
        self.rows.append((_SUMMARY_ORDER.index(kind), item, text, anchor))

    def warn(self, message: str, anchor: str):
        """A warning: in the summary, and raised by `write_report` once written."""
        self.warnings.append((message, anchor))

    def summary(self):
        """The summary table, as the report's first content (after the title)."""
        rows = [(item, text, anchor) for _, item, text, anchor in sorted(
            self.rows, key=lambda row: row[0])]
        rows += [("Warning", message, anchor) for message, anchor in self.warnings]
        if not self.warnings:
            rows.append(("Warnings", "none", None))
        marks = {"Warning": ' class="warning"'}
        links = [_Link("section", anchor) if anchor else "" for _, _, anchor in rows]
        cells = "".join(
            f"<tr{marks.get(item, '')}><td>{html.escape(item)}</td><td>{html.escape(text)}</td>"
            f"{_cell_html(link)}</tr>" for (item, text, _), link in zip(rows, links))
        self.html.insert(1, '<table id="summary" class="summary"><thead><tr><th>summary</th>'
                         f"<th>result</th><th>see</th></tr></thead><tbody>{cells}</tbody></table>")
        self.markdown.insert(1, "| summary | result | see |\n|---|---|---|\n" + "".join(
            f"| {_cell_markdown(item)} | {_cell_markdown(text)} | {_cell_markdown(link)} |\n"
            for (item, text, _), link in zip(rows, links)))
        self.figures = [(slot + 1, *rest) for slot, *rest in self.figures]

    def paragraph(self, text):
        self.html.append(f"<p>{html.escape(text)}</p>")
        self.markdown.append(f"{text}\n")

    def table(self, header, rows):
        """A data table, its units in the header; wide ones scroll inside their box."""
        cells = "".join(f"<th>{html.escape(str(h))}</th>" for h in header)
        body = "".join("<tr>" + "".join(_cell_html(c) for c in row) + "</tr>" for row in rows)
        self.html.append(f'<div class="scroll"><table><thead><tr>{cells}</tr></thead>'
                         f"<tbody>{body}</tbody></table></div>")
        self.markdown.append("| " + " | ".join(map(_cell_markdown, header)) + " |\n|"
                             + "---|" * len(header) + "\n"
                             + "".join("| " + " | ".join(map(_cell_markdown, row)) + " |\n"
                                       for row in rows))

    def add(self, table):
        """A result's `Table` (``result.tables()``): the same table a notebook shows."""
        self.table(table.header, table.cells())

    def figure(self, draw, name, caption):
        """A figure drawn later by ``draw()`` (a `control.ControlPlot`), in its place."""
        self.html.append(None)
        self.markdown.append(f"![{caption}]({name}.png)\n")
        self.figures.append((len(self.html) - 1, draw, name, caption))

    def render(self, processes: int):
        """Draw every figure (over two processes if asked and the OS can fork), write the PNGs."""
        draws = [draw for _, draw, _, _ in self.figures]
        pngs = _render_all(draws) if processes > 1 else [_png(draw) for draw in draws]
        for (slot, _, name, caption), png in zip(self.figures, pngs):
            write_atomic(self.folder / f"{name}.png", png, "out_dir")
            encoded = base64.b64encode(png).decode("ascii")
            self.html[slot] = (f'<figure><img alt="{html.escape(caption)}" '
                               f'src="data:image/png;base64,{encoded}"><figcaption>'
                               f"{html.escape(caption)}</figcaption></figure>")


def _png(draw) -> bytes:
    """A figure's PNG, drawn on its own Agg canvas: pyplot and the caller's backend untouched."""
    with offscreen():
        figure = draw().figure
    return _figure_bytes(figure, "png", dpi=80)


def _render_all(draws) -> list:
    """PNG bytes of every figure, drawn by this process and a forked child (two cores).

    Drawing is pure Python in matplotlib (the GIL allows no threads), so the
    second core is used by a child process that inherits everything computed
    so far.  The two take figures in order from one pipe of tickets (a one-byte
    read from a pipe is atomic), so whichever is free draws the next one: the
    figures' costs differ by 4x and a fixed share would leave one core idle.
    Where ``fork`` is not available, other threads are running, or the child
    fails, this process draws whatever is missing.
    """
    # a fork copies only this thread: with other threads alive (a locked lock) draw here
    if len(draws) < 2 or len(draws) > 255 or not hasattr(os, "fork") \
            or (os.cpu_count() or 1) < 2 or threading.active_count() > 1:
        return [_png(draw) for draw in draws]
    tickets, issue = os.pipe()
    os.write(issue, bytes(range(len(draws))))  # under the pipe's 64 KiB: never blocks
    os.close(issue)  # when both processes have read every ticket, both see EOF
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: draw what it takes, send it back, leave without cleanup
        status = 0
        try:
            os.close(read)
            with os.fdopen(write, "wb") as stream:
                pickle.dump(_take_and_draw(tickets, draws), stream)
        except BaseException:  # noqa: BLE001 - the parent redraws whatever is missing
            status = 1
        os._exit(status)
    os.close(write)
    mine = _take_and_draw(tickets, draws)
    os.close(tickets)
    with os.fdopen(read, "rb") as stream:
        try:
            theirs = pickle.load(stream)
        except (EOFError, pickle.UnpicklingError):
            theirs = {}
    _, status = os.waitpid(pid, 0)
    if status == 0:
        mine.update(theirs)
    return [mine[k] if k in mine else _png(draws[k]) for k in range(len(draws))]


def _take_and_draw(tickets: int, draws) -> dict:
    """Draw figures while the ticket pipe has tickets: {figure index: PNG bytes}."""
    drawn = {}
    while ticket := os.read(tickets, 1):
        drawn[ticket[0]] = _png(draws[ticket[0]])
    return drawn


def _mm(value: float) -> str:
    return f"{1e3 * value + 0.0:.4g}"


def _settings_section(doc, system, settings, **options):
    rows = [[name, *settings.sources[key]]
            for key, name in (("band", "frequency band"), ("torque", "harmonic torque"),
                              ("stroke", "actuator stroke"), ("statics", "static load"))]
    doc.table(["setting", "value", "where it came from"], rows)
    limit = "no stroke limit" if settings.stroke_limit is None else \
        f"stroke limit {1e3 * settings.stroke_limit:g} mm"
    doc.summarise("settings", "Settings", f"{settings.f_hz[0]:g}-{settings.f_hz[-1]:g} Hz "
                  f"({settings.f_hz.size} points), T = {settings.torque:g} N m, {limit}",
                  "settings")


def _system_section(doc, system, settings, **options):
    if system.description:
        doc.paragraph(system.description)
    for table in system.tables():
        doc.add(table)


def _statics_section(doc, system, settings, **options):
    static = static_analysis(system, torque=settings.static_torque,
                             gear_ratio=settings.gear_ratio)
    doc.paragraph(f"Gravity (9.80665 m/s^2 along -Z) and the {static.torque_text()}; static "
                  "stiffness K(0) of every element; compression positive.")
    for table in static.tables():
        doc.add(table)
    tension = ", ".join(static.in_tension) or "none"
    rods = "; rods: " + ", ".join(static.rod_text(name).replace(" (normal for a rod)", "")
                                  for name in static.rods) if static.rods else ""
    q = without_roundoff(static.displacement, np.abs(static.displacement).max())
    roll = DOF_NAMES.index(system.roll_dof)
    carried = f" under {static.torque + 0.0:g} N m" if static.torque else ""
    doc.summarise("statics", "Static sag", f"CG z {_mm(q[2])} mm, {system.roll_dof} "
                  f"{_mm(q[roll])} mrad{carried}; mounts in tension: {tension}{rods}", "statics")


def _load_cases_section(doc, system, settings, load_cases, **options):
    doc.paragraph(f"{len(load_cases.cases)} cases, nonlinear statics on "
                  f"{len(load_cases.curves)} force-deflection curves "
                  f"({', '.join(load_cases.curves) or 'none'}), K(0) elsewhere; the body "
                  "modes are those of the model linearised at each operating point.")
    study = solve_load_cases(system, load_cases.cases, load_cases.curves)
    doc.table(["case", "CG x [mm]", "y [mm]", "z [mm]", "rx [mrad]", "ry [mrad]", "rz [mrad]",
               "contacts", "body modes [Hz]", "residual"],
              [[r.case.name] + [_mm(v) for v in without_roundoff(
                  r.displacement, np.abs(r.displacement).max())]
               + [int(r.contact.sum()), ", ".join(f"{f:.2f}" for f in r.body_modes_hz()),
                  f"{r.residual:.1e}"] for r in study.results])
    for r in study.results:
        doc.table([f"{r.case.name}: element", "deflection [mm]", "force [N]", "rate [N/mm]",
                   "contact"],
                  [[name, f"{round(1e3 * c, 4) + 0.0:.4f}", f"{round(F, 2) + 0.0:.2f}",
                    f"{k / 1e3:.2f}", "yes" if hit else ""]
                   for name, c, F, k, hit in zip(r.elements, r.deflection, r.force,
                                                 r.tangent_rate, r.contact)])


def _modes_section(doc, system, settings, **options):
    modes = complex_modes(system)
    real = real_modes(system)
    doc.paragraph("Complex eigensolution with the spectrally-varying mounts (Eqs. 31-32); "
                  "kinetic energy in % of each mode, full mass matrix.")
    doc.add(modes.tables()[0])
    for message in modes.plausibility():
        doc.warn(message, "modes")
    body_modes = [m for m in modes if m.kind != "mount"]
    # pair each real mode with the complex body mode of the most similar energy distribution
    overlap = np.array([[r.kinetic_energy @ c.kinetic_energy for c in body_modes] for r in real])
    rows, partner = linear_sum_assignment(-overlap)
    doc.paragraph(f"Real eigensolution ({real.stiffness}, undamped) against the body modes "
                  "of the complex one, paired by kinetic-energy distribution:")
    doc.table(["#", "real f [Hz]", "dominant", "complex f [Hz]", "dominant", "difference [%]"],
              [[i + 1, f"{r.frequency_hz:.3f}", ",".join(r.dominant),
                f"{body_modes[j].frequency_hz:.3f}", ",".join(body_modes[j].dominant),
                f"{100 * (body_modes[j].frequency_hz - r.frequency_hz) / r.frequency_hz:+.2f}"]
               for i, (r, j) in enumerate(zip([real[k] for k in rows], partner))])
    doc.figure(lambda: plot_mode_sheet(system), "mode_shapes",
               "Mode shapes: the equivalent box and the mounts, at rest and moved")
    f = settings.f_hz
    inside = [m for m in modes if f[0] <= m.frequency_hz <= f[-1]]
    doc.summarise("modes", "Modes in the band", f"{len(inside)} of {len(modes)} in "
                  f"{f[0]:g}-{f[-1]:g} Hz: " + "; ".join(
                      f"{m.frequency_hz:.2f} Hz ({100 * m.damping_ratio:.2f} %, "
                      f"{'mount ' if m.kind == 'mount' else ''}{','.join(m.dominant)})"
                      for m in inside), "modes")


def _test_section(doc, system, settings, test, **options):
    doc.paragraph(f"The model against the test {os.path.basename(test.source)}: the model's "
                  f"rigid-body motion seen at the test's {len(test.nodes)} nodes (Eq. 16), "
                  "modes paired by MAC (at least 0.6), FRFs compared channel by channel.")
    if test.modes is not None:
        correlation = correlate_modes(system, test.modes)
        for table in correlation.tables():
            doc.add(table)
        doc.figure(lambda: correlation.plot(), "test_mac",
                   "MAC of the model's modes (rows) and the test's (columns), pairs boxed")
        count = len(test.modes.frequencies_hz)
        errors = 100 * correlation.frequency_error
        text = (f"{len(correlation.pairs)} of {count} test modes paired" +
                (f" (least MAC {correlation.pair_mac.min():.2f}), frequency errors "
                 f"{errors.min():+.1f} to {errors.max():+.1f} %" if correlation.pairs else ""))
        doc.summarise("test", "Test modes", text, "test")
        if correlation.unpaired_test:
            doc.warn(f"test modes {[k + 1 for k in correlation.unpaired_test]} have no model "
                     "partner with MAC >= 0.6", "test")
    kind = test.frf_kind
    if kind is not None:
        measured = test.frf(kind)
        f = measured.omega / (2 * np.pi)
        band = (max(f[0], settings.f_hz[0]), min(f[-1], settings.f_hz[-1]))
        frfs = correlate_frfs(model_frfs(system, measured, test.nodes, kind), measured,
                              band_hz=band if band[0] < band[1] else None, unit=test.frf_unit)
        doc.add(frfs.tables()[0])
        doc.summarise("test frfs", "Test FRFs", f"{len(frfs.channels)} {kind} channels, "
                      f"{frfs.f_hz[0]:g}-{frfs.f_hz[-1]:g} Hz: FRAC median "
                      f"{np.median(frfs.frac):.3f} (least {frfs.frac.min():.3f}), level "
                      f"difference median {np.median(frfs.mean_difference_db):+.1f} dB", "test")


def _response_section(doc, system, settings, method, **options):
    f, torque = settings.f_hz, settings.torque
    response = harmonic_response(system, f, torque=torque, method=method)
    doc.figure(lambda: response.plot(labels=[f"T = {torque:g} N m"]), "frf",
               f"CG motions under T = {torque:g} N m, {f[0]:g}-{f[-1]:g} Hz")
    for message in response.plausibility():
        doc.warn(message, "response")


def _receiver_section(doc, system, settings, method, **options):
    f, torque = settings.f_hz, settings.torque
    receiver = system.receiver
    kind = type(receiver).__name__
    if system.modal_receiver is not None:
        doc.paragraph(f"{kind} {receiver.name!r}: {receiver.modes} modes (free, uncoupled) at "
                      + ", ".join(f"{f_r:g} Hz ({100 * z:g} %)" for f_r, z in
                                  zip(receiver.frequencies_hz, receiver.damping_ratios))
                      + f"; mounts on it: {', '.join(system.attached_mounts)}.")
    else:
        coupling = "its state space and its receptance" if kind == "LTIReceiver" else \
            "frequency-based substructuring of its measured receptance"
        doc.paragraph(f"{kind} {receiver.name!r}, coupled by {coupling}; mounts on it: "
                      f"{', '.join(system.attached_mounts)}.")
    response = harmonic_response(system, f, torque=torque, method=method)
    outputs = list(system.receiver_output_names)
    rows = []
    for name in outputs:
        level = response.acceleration_db(name)
        k = int(np.argmax(np.where(np.isfinite(level), level, -np.inf)))
        rows.append([name, f"{level[k]:.1f}" if np.isfinite(level[k]) else "no motion",
                     f"{f[k]:.2f}" if np.isfinite(level[k]) else "-"])
    doc.paragraph(f"Receiver acceleration under T = {torque:g} N m: peak level and where it "
                  "occurs.")
    doc.table(["output", "peak [dB re 1e-6 m/s^2]", "at [Hz]"], rows)
    points = [f"b_{p}_{a}" for p in system.receiver_points for a in AXES] or outputs[:3]
    doc.figure(lambda: plot_acceleration_levels(response, points), "receiver",
               "Acceleration levels on the receiver (dB re 1e-6 m/s^2)")
    moving = [row for row in rows if row[2] != "-"]
    if moving:
        top = max(moving, key=lambda row: float(row[1]))
        doc.summarise("receiver", "Receiver", f"loudest {top[0]}: {top[1]} dB re 1e-6 m/s^2 at "
                      f"{top[2]} Hz", "receiver")


def _paths_section(doc, system, settings, method, **options):
    f, torque = settings.f_hz, settings.torque
    response = harmonic_response(system, f, torque=torque, method=method,
                                 outputs=[f"b_{p}_{a}" for p in system.receiver_points
                                          for a in AXES])
    doc.paragraph(f"Each mount's complex contribution to the loudest axis of every point of "
                  f"the receiver under T = {torque:g} N m: the force the mount puts into the "
                  "receiver times the receiver's receptance from the attachment to the point; "
                  "the contributions sum to the coupled model's motion.")
    for point in system.receiver_points:
        target = max((f"b_{point}_{a}" for a in AXES),
                     key=lambda name: float(np.max(np.abs(response[name]))))
        paths = path_contributions(system, f, target, torque=torque, method=method)
        doc.add(paths.tables()[0])
        doc.figure(lambda paths=paths: paths.plot(), f"paths-{point}",
                   f"Path contributions to {target} under T = {torque:g} N m")
        (top, rms), total = paths.ranking()[0], np.sqrt(np.mean(np.abs(paths.total) ** 2))
        share = (f"{100 * rms / total:.0f} % of the target's RMS ({total:.3g} m)"
                 if rms <= total else
                 f"{rms / total:.2g} x the target's RMS ({total:.3g} m): the paths partly "
                 "cancel")
        doc.summarise("paths", f"Main path to {target}",
                      f"{top}: RMS {rms:.3g} m, {share} over {f[0]:g}-{f[-1]:g} Hz", "paths")


def _placement_section(doc, system, settings, method, **options):
    f, torque = settings.f_hz, settings.torque
    order = 2.0
    rpm = 60.0 * f[f > 0] / order
    if rpm.max() > 600.0:                     # an engine turns at 600 rpm or more
        rpm = rpm[rpm >= 600.0]
    stroke = settings.stroke_limit if settings.stroke_limit is not None else 1e-3
    ranking = place_actuators(system, np.linspace(rpm.min(), rpm.max(), min(rpm.size, 101)),
                              orders={order: torque}, stroke_limit=stroke, method=method)
    doc.paragraph(f"Where an actuator would buy the most against the roll {system.roll_dof}: "
                  f"every element of a grounded mount as a candidate (its base moved along its "
                  f"axis, stroke limit {1e3 * stroke:g} mm), order {order:g} at {torque:g} N m "
                  f"over {rpm.min():.0f}-{rpm.max():.0f} rpm (the report's band).")
    doc.add(ranking.tables()[0])
    doc.figure(lambda: ranking.plot(), "placement", "Reduction and coupling per candidate")
    best = ranking.order()[0]
    value = ranking.reduction_db[best]
    text = "cancels the roll over the run" if value >= REDUCTION_CAP_DB else \
        f"{value:.1f} dB off the roll's energy over the run"
    doc.summarise("placement", "Best actuator place",
                  f"{' + '.join(ranking.candidates[best])}: {text}, peak stroke "
                  f"{1e3 * ranking.peak_stroke[best]:.3g} mm", "placement")


def _decoupling_section(doc, system, settings, threshold, **options):
    report = decoupling_report(system, threshold=threshold, band_hz=settings.f_hz)
    elastic = report.elastic_roll
    axes, verdict_table, conditions = report.tables()
    doc.add(axes)
    doc.paragraph(f"Crank axis {', '.join(f'{v:g}' for v in system.crank_axis)} (global X, Y, "
                  f"Z); residual coupling of the elastic axes "
                  f"{1e3 * report.axes.residual_coupling:.3g} mm.")
    doc.add(verdict_table)
    doc.add(conditions)
    verdict = "DECOUPLED" if report.decoupled else "COUPLED"
    roll = report.roll_mode
    if report.response_index is not None:
        doc.paragraph(f"Response decoupling index over {settings.f_hz[0]:g}-"
                      f"{settings.f_hz[-1]:g} Hz: max {np.max(report.response_index):.3g}.")
    doc.figure(lambda: plot_axes(system), "axes", "Crank axis, torque roll axis, elastic roll axis")
    met = sum(c.satisfied for c in report.conditions)
    doc.summarise("decoupling", "Decoupling", f"roll mode #{roll + 1} at "
                  f"{report.frequencies_hz[roll]:.2f} Hz, purity {report.purity:.3f} (threshold {report.threshold:g}): {verdict}; "
                  f"{met} of {len(report.conditions)} conditions met", "decoupling")
    doc.summarise("tra", "Torque roll axis", f"{report.tra.angle_deg:.2f} deg from the crank axis; "
                  f"elastic roll axis {elastic.angle_deg:.2f} deg from the TRA", "decoupling")


def _actuator_section(doc, system, settings, method, **options):
    f, torque, stroke_limit = settings.f_hz, settings.torque, settings.stroke_limit
    roll = system.roll_dof
    with warnings.catch_warnings():   # the report lists them, write_report warns them once
        warnings.simplefilter("ignore", PlausibilityWarning)
        design = design_actuator(system, f, torque=torque, targets=[roll],
                                 stroke_limit=stroke_limit, method=method)
    limit = "no stroke limit" if stroke_limit is None else \
        f"stroke limit {1e3 * stroke_limit:g} mm"
    alignment = float(np.max(np.abs(system.crank_axis)))
    if alignment < 1.0 - 1e-12:
        doc.paragraph(f"The crank axis {list(system.crank_axis)} is along no body axis: the roll "
                      f"is taken as {roll}, which carries {alignment:.3f} of the rotation about "
                      "the crank axis (cosine of the angle between them).")
    reduction = design.reduction_db(roll)
    median = float(np.median(reduction))
    median = f"{median:.1f} dB" if median < REDUCTION_CAP_DB else \
        f"cancelled (reductions are capped at {REDUCTION_CAP_DB:g} dB)"
    doc.paragraph(f"Commands of {', '.join(design.actuators)} minimising the roll {roll} "
                  f"(the rotation about the crank axis) under T = {torque:g} N m, {limit}: "
                  f"median reduction {median}; cancelled at "
                  f"{100 * design.cancelled(roll).mean():.0f} % of the band; limit active at "
                  f"{100 * design.at_limit.mean():.0f} % of the band.")
    commands, coupling_table = design.tables()
    doc.add(commands)
    doc.paragraph("What the optimum does to the other DOFs (round-off counts as no motion):")
    doc.add(coupling_table)
    coupling = design.coupling()
    doc.figure(lambda: design.plot(), "actuator",
               f"Optimal actuator commands and the {roll} reduction in dB")
    for message in design.plausibility():
        doc.warn(message, "actuator")
    doc.summarise("actuator", f"Actuator effect on {roll}",
                  f"median reduction {median} over {f[0]:g}-{f[-1]:g} Hz; reduced by 1 dB or "
                  f"more at {100 * np.mean(reduction >= 1.0):.0f} % of the band, cancelled at "
                  f"{100 * design.cancelled(roll).mean():.0f} %", "actuator")
    amplified = sorted(((row["max_amplification_db"], dof, row) for dof, row in coupling.items()
                        if row["max_amplification_db"] is not None and not row["from_zero"]
                        and row["max_amplification_db"] > 0), reverse=True)
    if amplified:
        value, dof, row = amplified[0]
        others = [d for v, d, _ in amplified[1:] if v > value - 0.05]
        also = f" (as much: {', '.join(others)})" if others else ""
        text = (f"{dof} +{value:.1f} dB at {row['at_hz']:.2f} Hz, amplified over "
                f"{100 * row['amplified_fraction']:.0f} % of the band{also}")
    else:
        text = "none: no other DOF rises"
    doc.summarise("amplification", "Worst amplification of another DOF", text, "actuator")
    largest = design.amplitude.max(axis=1)
    doc.summarise("stroke", "Stroke", "; ".join(
        f"{m}: largest command {1e3 * a:.3f} mm, "
        + ("no limit" if not np.isfinite(design.stroke_limit[i]) else
           f"limit {1e3 * design.stroke_limit[i]:g} mm active over "
           f"{100 * design.at_limit[i].mean():.0f} % of the band")
        for i, (m, a) in enumerate(zip(design.actuators, largest))), "actuator")


#: Written into every report folder: a folder with this file holds a report of ours.
_REPORT_MARKER = ".pt-active-mount-report"


def write_report(system, out_dir, f_hz=None, torque: float | None = None,
                 stroke_limit: float | None = DEFAULT_STROKE, threshold: float = 0.95,
                 overwrite: bool = False, load_cases=None, test=None, *,
                 processes: int = 1) -> pathlib.Path:
    """Write ``report.html`` and ``report.md`` with their PNG figures into ``out_dir``.

    The report opens with a summary table (modes in the band, the decoupling
    verdict, the actuator's effect and stroke, warnings), each row linking to
    its section; the band, torque and stroke not given are the system's
    (`analysis_settings`), and the report says which it used and why.

    Parameters
    ----------
    system : MountingSystem
    out_dir : str or os.PathLike
        Created if needed.  A folder that already holds files but no earlier
        report of ours (marked by its ``.pt-active-mount-report`` file) is refused, unless ``overwrite``.
    f_hz : array_like, optional
        Frequencies of the response sections (default: from the modes and the
        engine, `analysis_settings`).
    torque : float, optional
        Harmonic torque amplitude, N m (default: the engine's firing-order
        torque, else 100 N m).
    stroke_limit : float or None
        Actuator stroke limit for the actuator design, m (default
        1 mm; ``None`` for none).
    threshold : float
        Roll-purity threshold of the decoupling verdict.
    overwrite : bool
        Write into a non-empty folder that is not an earlier report (its
        ``report.html``, ``report.md`` and figures are replaced).
    load_cases : LoadCaseFile, optional
        Load cases (`read_load_cases`): a section with each case's equilibrium,
        contacts and linearised body modes.
    test : UffData, optional
        A test (``rig.read_uff``): a section comparing the model with it, its mode pairs
        by MAC with their frequency errors, the MAC figure, and the FRF correlation.
    processes : {1, 2}
        Draw the figures here (1, the default) or also in a forked child process
        (2: the command line does, in its own process; where ``fork`` is missing
        or other threads run, this process draws them all).  The figures are
        drawn on their own Agg canvases either way: pyplot and the caller's
        backend are left as they were.

    Returns
    -------
    pathlib.Path
        The HTML file.

    Warns
    -----
    PlausibilityWarning
        Each warning the summary lists (an implausible actuator design).

    See Also
    --------
    analysis_settings, design_actuator, decoupling_report, static_analysis

    Examples
    --------
    >>> import tempfile
    >>> import pt_active_mount as pam
    >>> path = pam.write_report(pam.example("park-singh-passive"), tempfile.mkdtemp())
    >>> path.name, path.with_suffix(".md").exists()
    ('report.html', True)
    """
    require_system(system)
    if processes not in (1, 2):
        raise ModelError(f"processes = {processes!r}: must be 1 or 2")
    if isinstance(out_dir, bool) or not isinstance(out_dir, (str, os.PathLike)) or out_dir == "":
        raise ModelTypeError(f"out_dir = {out_dir!r}: must be a folder path (str or os.PathLike)")
    folder = pathlib.Path(out_dir)
    if folder.exists() and not folder.is_dir():
        raise OutputError(f"out_dir = {str(folder)!r}: is a file, not a folder")
    if folder.is_dir() and any(folder.iterdir()) and not (folder / _REPORT_MARKER).exists() \
            and not overwrite:
        raise OutputError(f"out_dir = {str(folder)!r}: the folder holds files that are not an "
                          "earlier report; the report would replace report.html, report.md "
                          "and its figures there (use another folder, or overwrite=True / "
                          "--force)")
    with warnings.catch_warnings():   # the summary lists them; write_report warns once
        warnings.simplefilter("ignore", PlausibilityWarning)
        settings = analysis_settings(system, f_hz, torque, stroke_limit)
    if test is not None and not isinstance(test, UffData):
        raise ModelTypeError(f"test = {test!r:.80}: must be UffData (rig.read_uff)")
    threshold = real_number("threshold", threshold, minimum=0.0, strict=True)
    if threshold > 1.0:
        raise ModelError(f"threshold = {threshold!r}: must be in (0, 1] (a roll purity)")
    created = None  # the outermost folder this call makes, removed again if it fails
    for parent in [folder, *folder.parents]:
        if parent.exists():
            break
        created = parent
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise OutputError(f"out_dir = {str(folder)!r}: cannot be created ({error.strerror})") \
            from None
    # written whole into a staging folder beside it, then swapped in: an interrupted or
    # failed report (Ctrl-C, a full disk) leaves the previous one intact, or nothing
    try:
        stage = pathlib.Path(tempfile.mkdtemp(prefix=f".{folder.name}.partial-",
                                              dir=folder.parent))
    except OSError as error:
        raise OutputError(f"out_dir = {str(folder)!r}: cannot write beside it "
                          f"({error.strerror})") from None
    umask = os.umask(0)
    os.umask(umask)
    stage.chmod(0o777 & ~umask)               # a folder as mkdir makes it, not mkdtemp's 0700
    try:
        _, messages = _write_sections(system, stage, settings, threshold, load_cases,
                                      test, processes)
        path = _swap_in(stage, folder)
    except BaseException:
        shutil.rmtree(stage, ignore_errors=True)
        if created is not None:  # a failed report leaves nothing behind in folders it made
            shutil.rmtree(created, ignore_errors=True)
        raise
    for message in messages:
        warnings.warn(f"{system.name}: {message}", PlausibilityWarning, stacklevel=2)
    return path


def _only_a_report(folder: pathlib.Path) -> bool:
    """Whether ``folder`` holds nothing but what a report writes (or nothing at all)."""
    return all(p.is_file() and (p.name in (_REPORT_MARKER, "report.html", "report.md")
                                or p.suffix in (".png", ".gif"))
               for p in folder.iterdir())


def _swap_in(stage: pathlib.Path, folder: pathlib.Path) -> pathlib.Path:
    """Put the finished report in ``stage`` at ``folder``; the path of its report.html.

    A folder that holds only an earlier report (or nothing) is replaced whole by two
    renames; one that holds other files too (``overwrite=True``) keeps them, and each of the
    report's files replaces its namesake atomically.
    """
    try:
        if not folder.exists() or _only_a_report(folder):
            old = None
            if folder.exists():
                old = pathlib.Path(tempfile.mkdtemp(prefix=f".{folder.name}.old-",
                                                    dir=folder.parent))
                os.replace(folder, old / "report")
            try:
                os.replace(stage, folder)
            except BaseException:
                if old is not None:            # put the earlier report back
                    os.replace(old / "report", folder)
                raise
            if old is not None:
                shutil.rmtree(old, ignore_errors=True)
        else:
            for item in sorted(stage.iterdir(), key=lambda p: p.name == "report.html"):
                os.replace(item, folder / item.name)       # the page last: it names the rest
            stage.rmdir()
    except OSError as error:
        raise OutputError(f"out_dir = {str(folder)!r}: the finished report could not be put "
                          f"in place ({error.strerror})") from None
    return folder / "report.html"


def _write_sections(system, folder, settings, threshold, load_cases, test, processes):
    """Every section of the report into ``folder``: the path and the warnings listed."""
    doc = _Document(folder)
    doc.heading(f"Mounting system report: {system.name}", 1)
    transfer_functions = all(e.has_transfer_function for m in system.mounts
                             for e in m.elements if e is not None)
    modal = transfer_functions and (system.receiver is None or system.receiver.in_coordinates)
    sections = [("Settings", "settings", _settings_section), ("System", "system", _system_section),
                ("Static sag and mount loads", "statics", _statics_section)]
    if load_cases is not None:
        sections.append(("Load cases", "load-cases", _load_cases_section))
    sections.append(("Modes", "modes", _modes_section))
    if test is not None:
        sections.append(("Correlation with the test", "test", _test_section))
    sections.append(("Response to the harmonic torque", "response", _response_section))
    if system.receiver is not None:
        sections.append(("Receiver", "receiver", _receiver_section))
        if system.receiver_points:
            sections.append(("Transfer paths", "paths", _paths_section))
    sections.append(("Torque roll axis and decoupling", "decoupling", _decoupling_section))
    if system.active_mounts:
        sections.append(("Actuator design against the torque", "actuator", _actuator_section))
    if transfer_functions and system.grounded_mounts:
        sections.append(("Actuator placement", "placement", _placement_section))
    options = dict(settings=settings, threshold=threshold, load_cases=load_cases, test=test,
                   method="modal" if modal else "direct")
    for title, anchor, section in sections:
        doc.heading(title, anchor=anchor)
        try:
            with warnings.catch_warnings():   # the summary lists them; write_report warns once
                warnings.simplefilter("ignore", PlausibilityWarning)
                section(doc, system, **options)
        except ModelError as error:  # e.g. measured tables: no modes, no state space
            doc.paragraph(f"Not available for this system: {error}")
            doc.summarise("unavailable", title, f"not available: {error}", anchor)
    doc.summary()
    doc.render(processes)
    write_atomic(folder / _REPORT_MARKER, "pt_active_mount report folder\n", "out_dir")
    page = (f"<!DOCTYPE html><html><head><meta charset='utf-8'><meta name='viewport' "
            f"content='width=device-width'><title>{html.escape(system.name)}</title>"
            f"<style>{_STYLE}</style></head><body>{''.join(doc.html)}</body></html>")
    write_atomic(folder / "report.md", "\n".join(doc.markdown), "out_dir")
    return write_atomic(folder / "report.html", page, "out_dir"), \
        [message for message, _ in doc.warnings]
