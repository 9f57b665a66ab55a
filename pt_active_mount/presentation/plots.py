"""Figures: the six CG motions (like the paper's Fig. 8) and the mount forces.

Every function returns a `control.ControlPlot` (``figure``, ``axes``, ``lines``) and never
calls ``plt.show()``, so it
works headless (select the Agg backend, e.g. ``MPLBACKEND=Agg``, on a server).
"""

from __future__ import annotations

import io
import re

import control
import numpy as np
from matplotlib.scale import LogScale
from matplotlib.ticker import LogFormatterSciNotation, LogLocator, NullFormatter

from ..analyses.actuator import REDUCTION_CAP_DB, ActuatorDesign
from ..analyses.phase_map import PhaseMap
from ..analyses.harmonic import HarmonicResponse
from ..core.signals import signal_unit
from ..errors import ModelError, ModelTypeError
from ..io.files import output_path, write_atomic
from ..model.body import DOF_NAMES
from ..model.body import AXES
from ..results import ZERO_TEXT
from ._figures import canvas

__all__ = ["plot_motions", "plot_mount_forces", "plot_design", "plot_phase_map",
           "plot_time_response", "plot_rpm_order_map", "plot_energy_matrix", "plot_optimisation",
           "plot_fit", "plot_static", "plot_tolerance_study", "plot_sweep", "plot_order_track", "plot_fxlms",
           "plot_acceleration_levels"]

#: The actuator figure draws reductions up to this, dB; beyond it is a cancellation (up to
#: `REDUCTION_CAP_DB`), whose depth would flatten the dB that matter.
_REDUCTION_SHOWN_DB = 40.0

_UNITS = {"x": "m", "y": "m", "z": "m", "rx": "rad", "ry": "rad", "rz": "rad"}
_TITLES = {"x": "X", "y": "Y", "z": "Z", "rx": "θx", "ry": "θy", "rz": "θz"}


_MATHTEXT = re.compile(r"^\$\\mathdefault\{(?P<body>.*)\}\$$")
_EXPONENT = re.compile(r"\^\{(?P<exponent>-?\d+)\}")
_SUPERSCRIPTS = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


class _PlainLogFormatter(LogFormatterSciNotation):
    """Log-axis tick labels as plain Unicode text (``10⁻⁶``, ``2×10⁻³``).

    Matplotlib's log labels are mathtext (``$\\mathdefault{10^{-6}}$``): the first one a
    process draws builds the mathtext parser, about a tenth of a report's drawing time.
    These are the same labels on the same ticks, as text.
    """

    def __call__(self, x, pos=None) -> str:
        label = super().__call__(x, pos)
        match = _MATHTEXT.match(label)
        if match is None:  # "" (an unlabelled minor tick) or anything that is not mathtext
            return label
        body = match["body"].replace("\\times", "×")
        return _EXPONENT.sub(lambda m: m["exponent"].translate(_SUPERSCRIPTS), body)


class _PlainLogScale(LogScale):
    """Matplotlib's base-10 log scale with `_PlainLogFormatter` labels (name ``"log"``)."""

    def set_default_locators_and_formatters(self, axis) -> None:
        super().set_default_locators_and_formatters(axis)
        axis.set_major_formatter(_PlainLogFormatter(self.base))
        axis.set_minor_formatter(_PlainLogFormatter(self.base,
                                                   labelOnlyBase=self.subs is not None))


def _log_y(ax) -> None:
    """Put the y axis of ``ax`` on a log scale labelled with `_PlainLogFormatter`."""
    ax.set_yscale(_PlainLogScale(ax.yaxis))


def _figure_bytes(figure, format: str = "png", dpi: int = 110) -> bytes:
    """The rendered figure as bytes (to be written atomically with `write_atomic`).

    Parameters
    ----------
    figure : matplotlib.figure.Figure
    format : str
        A matplotlib output format: ``"png"``, ``"pdf"``, ``"svg"``...
    dpi : int

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import matplotlib.pyplot as plt
    >>> from pt_active_mount.presentation.plots import _figure_bytes
    >>> _figure_bytes(plt.figure(figsize=(1, 1)))[:4]
    b'\x89PNG'
    """
    buffer = io.BytesIO()
    figure.savefig(buffer, format=format, dpi=dpi)
    return buffer.getvalue()


def _save_figure(figure, path, dpi: int = 110, name: str = "path"):
    """Write a figure atomically; the format follows the file's suffix (``.png`` if none).

    Parameters
    ----------
    figure : matplotlib.figure.Figure
    path : str or os.PathLike
    dpi : int
    name : str
        The parameter's name, for the message.

    Examples
    --------
    >>> import matplotlib, pathlib, tempfile
    >>> matplotlib.use("Agg")
    >>> import matplotlib.pyplot as plt
    >>> from pt_active_mount.presentation.plots import _save_figure
    >>> _save_figure(plt.figure(), pathlib.Path(tempfile.mkdtemp()) / "f.svg").suffix
    '.svg'
    """
    target = output_path(path, name)
    suffix = target.suffix.lstrip(".").lower() or "png"
    supported = figure.canvas.get_supported_filetypes()
    if suffix not in supported:
        raise ModelError(f"{name} = {str(target)!r}: the suffix .{suffix} is not a figure "
                         f"format; use one of {sorted(supported)}")
    return write_atomic(target, _figure_bytes(figure, suffix, dpi), name)


def _as_list(responses):
    if isinstance(responses, HarmonicResponse):
        responses = [responses]
    responses = list(responses)
    for r in responses:
        if not isinstance(r, HarmonicResponse):
            raise ModelTypeError(f"responses: {r!r} is not a HarmonicResponse (use "
                                 "pam.harmonic_response)")
    if not responses:
        raise ModelError("responses = []: give at least one response to plot")
    return responses


def _labels(responses, labels):
    if labels is None:
        return [f"{r.system_name} ({r.method})" for r in responses]
    labels = list(labels)
    if len(labels) != len(responses):
        raise ModelError(f"labels: {len(labels)} labels for {len(responses)} responses")
    return labels


def _styles(responses, styles):
    if styles is None:
        return [{} for _ in responses]
    styles = list(styles)
    if len(styles) != len(responses):
        raise ModelError(f"styles: {len(styles)} styles for {len(responses)} responses")
    return styles


def _log_plot(ax, frequency, magnitude, **style):
    """A log-magnitude line; exact zeros (a decoupled DOF) are left out and said so."""
    positive = magnitude > 0.0
    if not positive.any() and style.get("label"):  # a legend entry for a line that is not drawn
        style = {**style, "label": f"{style['label']}: {ZERO_TEXT}"}
    (line,) = ax.plot(frequency, np.where(positive, magnitude, np.nan), **style)
    if positive.any():
        _log_y(ax)
        values = magnitude[positive]
        if values.max() >= 10.0 * values.min():  # decades are labelled: minor labels are clutter
            ax.yaxis.set_minor_locator(LogLocator(subs=(2.0, 5.0)))
            ax.yaxis.set_minor_formatter(NullFormatter())
    elif not ax.texts:
        ax.text(0.5, 0.5, "identically 0", ha="center", va="center", transform=ax.transAxes)
        ax.set_xlim(np.min(frequency), np.max(frequency))
        ax.set_yticks([])
    return line


def plot_motions(responses, labels=None, styles=None, phase: bool = False, figure=None, *,
                 ax=None, title=None, label=None):
    """The six CG motions ``|x|``..``|rz|`` against frequency in a 2x3 grid (paper Fig. 8).

    Parameters
    ----------
    responses : HarmonicResponse or sequence of HarmonicResponse
        Overlaid, e.g. two methods or several actuator cases.
    labels : sequence of str, optional
        Legend entries (default: system name and method).
    styles : sequence of dict, optional
        Keyword arguments for ``Axes.plot`` per response, e.g.
        ``[{}, {"linestyle": "none", "marker": "x"}]`` for Fig. 8's markers.
    phase : bool, optional
        Add a row of phase plots (degrees, relative to the torque).
    figure : matplotlib.figure.Figure, optional
    ax : matplotlib.axes.Axes or array of Axes, optional
        Draw on these axes (2 x 3, or 4 x 3 with phase; shape-checked) instead of a new figure.
    title : str, optional
        The plot's title (default: none; each panel names its DOF).
    label : str, optional
        Names this call's lines in the legend, so that plots drawn on the same
        axes are told apart.

    Returns
    -------
    control.ControlPlot
        ``figure``, ``axes`` (ndarray of Axes, shape (2, 3) or (4, 3) with phase; at least 2-D) and ``lines``.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import pt_active_mount as pam
    >>> response = pam.harmonic_response(pam.example("park-singh-active"), [5.0, 10.0, 20.0])
    >>> cplt = pam.plot_motions(response)
    >>> cplt.axes.shape
    (2, 3)
    """
    responses = _as_list(responses)
    labels, styles = _labels(responses, labels), _styles(responses, styles)
    rows = 4 if phase else 2
    drawn = canvas(ax, figure, (rows, 3), (12, 3.2 * rows), "plot_motions")
    figure, axes = drawn.figure, drawn.axes
    if drawn.created:
        figure.subplots_adjust(left=0.07, right=0.985, bottom=0.09 if rows == 2 else 0.06,
                               top=0.94 if title is None else 0.9, wspace=0.3, hspace=0.42)
    for k, dof in enumerate(DOF_NAMES):
        row, col = (2 * (k // 3), k % 3) if phase else (k // 3, k % 3)
        panel = axes[row, col]
        for response, name, style in zip(responses, labels, styles):
            _log_plot(panel, response.f_hz, response.significant_magnitude(dof), label=name,
                      **style)
            if phase:
                axes[row + 1, col].plot(response.f_hz, response.phase_deg(dof),
                                        label=name, **style)
        panel.set_title(f"({'abcdef'[k]}) {_TITLES[dof]}", y=1.0, pad=4)
        panel.set_ylabel(f"|{dof}| [{_UNITS[dof]}]")
        panel.grid(True, which="both", alpha=0.3)
        if phase:
            axes[row + 1, col].set_ylabel(f"phase {dof} [deg]")
            axes[row + 1, col].set_ylim(0, 360)
            axes[row + 1, col].grid(True, alpha=0.3)
    for panel in axes[-1]:
        panel.set_xlabel("frequency [Hz]")
    axes[0, 0].legend(fontsize=8)
    return drawn.finish(title, label)


def plot_mount_forces(response, mounts=None, figure=None, *, ax=None, title=None,
                      label=None):
    """``|F_T|`` of every element of the chosen mounts, one row per mount, one column per axis.

    Parameters
    ----------
    response : HarmonicResponse
        Its mounts are those of the system it came from.
    mounts : sequence of str, optional
        Mount names (default all).
    figure : matplotlib.figure.Figure, optional
        Draw into this figure (default: a new one).
    ax : matplotlib.axes.Axes or array of Axes, optional
        Draw on these axes (mounts x 3; shape-checked) instead of a new figure.
    title : str, optional
        The plot's title (default: none; each panel names its element).
    label : str, optional
        Names this call's lines in the legend, so that plots drawn on the same
        axes are told apart.

    Returns
    -------
    control.ControlPlot
        ``figure``, ``axes`` (ndarray of Axes, shape (mounts, 3); at least 2-D) and ``lines``.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import pt_active_mount as pam
    >>> system = pam.example("park-singh-active")
    >>> cplt = pam.plot_mount_forces(pam.harmonic_response(system, [5.0, 20.0]))
    >>> cplt.axes.shape
    (4, 3)
    """
    if not isinstance(response, HarmonicResponse):
        raise ModelTypeError(f"response = {response!r:.80}: must be a HarmonicResponse")
    names = list(response.mount_forces())     # the mounts of the system it came from
    mounts = names if mounts is None else list(mounts)
    unknown = [m for m in mounts if m not in names]
    if unknown:
        raise ModelError(f"mounts {unknown}: unknown; the system has {names}")
    drawn = canvas(ax, figure, (len(mounts), 3), (11, 2.6 * len(mounts)), "plot_mount_forces")
    axes = drawn.axes
    if drawn.created:
        drawn.figure.subplots_adjust(left=0.07, right=0.985, bottom=0.35 / len(mounts),
                                     top=0.95 if title is None else 0.9, wspace=0.3, hspace=0.5)
    for row, name in enumerate(mounts):
        for col, axis in enumerate(AXES):
            panel = axes[row, col]
            output = f"F_{name}_{axis}"
            if output in response.outputs:
                _log_plot(panel, response.f_hz, np.abs(response[output]))
            else:
                panel.text(0.5, 0.5, "no element", ha="center", va="center",
                           transform=panel.transAxes)
            panel.set_title(f"{name}, local {axis}", y=1.0, pad=4)
            panel.set_ylabel("|F_T| [N]")
            panel.grid(True, which="both", alpha=0.3)
    for panel in axes[-1]:
        panel.set_xlabel("frequency [Hz]")
    return drawn.finish(title, label)


def plot_design(design, figure=None, *, ax=None, title=None, label=None):
    """An actuator design: amplitude (mm) and phase of each actuator, and each target's reduction.

    The third panel is ``reduction_db`` of each target against a 0 dB line (above
    it the commands reduce the target, below they amplify it), cancellations
    drawn at 40 dB.

    Parameters
    ----------
    design : ActuatorDesign
    figure : matplotlib.figure.Figure, optional
        Draw into this figure (default: a new one).
    ax : matplotlib.axes.Axes or array of Axes, optional
        Draw on these axes (3, amplitude, phase and reduction; shape-checked) instead of a new figure.
    title : str, optional
        The plot's title (default: the system and the torque).
    label : str, optional
        Names this call's lines in the legend, so that plots drawn on the same
        axes are told apart.

    Returns
    -------
    control.ControlPlot
        ``figure``, ``axes`` (ndarray of 3 Axes (amplitude, phase, targets); at least 2-D) and ``lines``.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import pt_active_mount as pam
    >>> design = pam.design_actuator(pam.example("park-singh-active"), [5.0, 10.0, 20.0])
    >>> cplt = pam.plot_design(design)
    >>> cplt.axes.size
    3
    """
    if not isinstance(design, ActuatorDesign):
        raise ModelTypeError(f"design = {design!r}: must be an ActuatorDesign")
    drawn = canvas(ax, figure, (3, 1), (8, 9), "plot_design", sharex=True)
    axes = drawn.axes[:, 0]
    if drawn.created:
        drawn.figure.subplots_adjust(left=0.12, right=0.97, bottom=0.07, top=0.96, hspace=0.16)
    f = design.f_hz
    for i, mount in enumerate(design.actuators):
        axes[0].plot(f, 1e3 * design.amplitude[i], label=f"X_A at {mount}")
        axes[1].plot(f, design.phase_deg[i], ".", markersize=3, label=f"phase at {mount}")
    limits = design.stroke_limit[np.isfinite(design.stroke_limit)]
    for limit in np.unique(limits):
        axes[0].axhline(1e3 * limit, color="k", linestyle=":", linewidth=1, label="stroke limit")
    axes[0].set_ylabel("amplitude [mm]")
    axes[1].set_ylabel("phase vs torque [deg]")
    axes[1].set_ylim(0, 360)
    # an amplitude starts at 0 and reads in plain mm: a saturated (flat) command is drawn flat,
    # not as round-off on an offset axis
    top = 1e3 * max(float(design.amplitude.max()), float(limits.max()) if limits.size else 0.0)
    axes[0].set_ylim(0.0, 1.15 * top if top > 0 else 1.0)
    axes[0].ticklabel_format(axis="y", style="plain", useOffset=False)
    # what the commands do, in dB against the actuators off: above 0 reduced, below amplified
    shown = []
    for target in design.targets:
        reduction = design.reduction_db(target)
        line, = axes[2].plot(f, np.minimum(reduction, _REDUCTION_SHOWN_DB),
                             label=f"{target} reduction")
        median = float(np.median(reduction))
        axes[2].axhline(min(median, _REDUCTION_SHOWN_DB), color=line.get_color(), linestyle="--",
                        linewidth=1.0, label=f"{target} median {median:.1f} dB")
        shown.append(reduction)
    shown = np.concatenate(shown)
    axes[2].axhline(0.0, color="k", linewidth=0.8)
    low = min(-3.0, float(shown.min()) - 2.0)
    high = max(3.0, min(float(shown.max()), _REDUCTION_SHOWN_DB) + 2.0)
    axes[2].set_ylim(low, high)
    if np.any(shown > _REDUCTION_SHOWN_DB):
        axes[2].set_title(f"reductions beyond {_REDUCTION_SHOWN_DB:g} dB (cancellations: "
                          f"{int(np.sum(shown > _REDUCTION_SHOWN_DB))} of {shown.size} "
                          f"frequencies) drawn at {_REDUCTION_SHOWN_DB:g} dB", fontsize=8,
                          color="0.3", loc="left", y=1.0, pad=3)
    axes[2].set_ylabel("reduction [dB]\n(actuators off / optimal)")
    axes[2].set_xlabel("frequency [Hz]")
    for panel in axes:
        panel.grid(True, which="both", alpha=0.3)
        panel.legend(fontsize=8, loc="lower right" if panel is axes[2] else "best")
    # one axes' title: the panel above the amplitudes, whatever figure it is in
    axes[0].set_title(f"{design.system_name}: optimal actuator commands, T = "
                      f"{design.torque.max():g} N m" if title is None else title, y=1.0, pad=4)
    return drawn.finish(None, label)


def plot_phase_map(phase_map, figure=None, *, ax=None, title=None, label=None):
    """Contour plot of ``20 log10 |y|`` over frequency x phase, with the optimum phase traced.

    Parameters
    ----------
    phase_map : PhaseMap
    figure : matplotlib.figure.Figure, optional
        Draw into this figure (default: a new one).
    ax : matplotlib.axes.Axes or array of Axes, optional
        Draw on these axes (one; shape-checked) instead of a new figure.
    title : str, optional
        The plot's title (default: the output and the amplitude).
    label : str, optional
        Names this call's lines in the legend, so that plots drawn on the same
        axes are told apart.

    Returns
    -------
    control.ControlPlot
        ``figure``, ``axes`` (at least 2-D) and ``lines``.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import pt_active_mount as pam
    >>> m = pam.phase_map(pam.example("park-singh-active"), [5.0, 10.0, 20.0], "m1", 1e-3)
    >>> cplt = pam.plot_phase_map(m)
    >>> cplt.axes[0, 0].get_xlabel()
    'frequency [Hz]'
    """
    if not isinstance(phase_map, PhaseMap):
        raise ModelTypeError(f"phase_map = {phase_map!r}: must be a PhaseMap")
    drawn = canvas(ax, figure, (1, 1), (8, 5), "plot_phase_map")
    figure, ax = drawn.figure, drawn.axes[0, 0]
    if drawn.created:
        figure.subplots_adjust(left=0.13, right=0.97, bottom=0.12, top=0.92)
    # a cancellation notch is round-off (1e-18 rad, -360 dB): the scale stops REDUCTION_CAP_DB
    # below the peak, where a reduction is reported as "cancelled"
    peak = max(float(np.max(phase_map.magnitude)), 1e-300)
    level = 20 * np.log10(np.maximum(phase_map.magnitude, peak * 10 ** (-REDUCTION_CAP_DB / 20)))
    if len(phase_map.f_hz) > 1:
        contour = ax.contourf(phase_map.f_hz, phase_map.phases_deg, level.T, levels=30,
                              cmap="viridis")
        figure.colorbar(contour, ax=ax, label=f"20 log10 |{phase_map.output}| "
                                              f"[dB re 1 {signal_unit(phase_map.output)}]")
    else:
        ax.plot(np.full_like(phase_map.phases_deg, phase_map.f_hz[0]),
                phase_map.phases_deg)
    ax.plot(phase_map.f_hz, phase_map.optimum_phase_deg, "w.", markersize=3,
            label="optimum phase")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel(f"phase of x_A at {phase_map.mount} vs torque [deg]")
    ax.set_ylim(phase_map.phases_deg.min(), phase_map.phases_deg.max())
    ax.legend(loc="upper right")
    return drawn.finish(title, label, f"|{phase_map.output}| with X_A = "
                                      f"{phase_map.amplitude * 1e3:g} mm")


def plot_time_response(response, outputs=None, figure=None, *, ax=None, title=None,
                       label=None):
    """Time histories: the six CG motions (default) or any outputs, one axes each.

    Parameters
    ----------
    response : control.TimeResponseData
        From `simulate`.
    outputs : sequence of str, optional
        Default ``x``..``rz``; e.g. the ``F_<mount>_<axis>`` for mount forces.
    figure : matplotlib.figure.Figure, optional
        Draw into this figure (default: a new one).
    ax : matplotlib.axes.Axes or array of Axes, optional
        Draw on these axes (one per output, three per row; shape-checked) instead of a new figure.
    title : str, optional
        The plot's title (default: none; each panel names its output).
    label : str, optional
        Names this call's lines in the legend, so that plots drawn on the same
        axes are told apart.

    Returns
    -------
    control.ControlPlot
        ``figure``, ``axes`` (at least 2-D) and ``lines``.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import numpy as np
    >>> import pt_active_mount as pam
    >>> t = np.linspace(0, 0.5, 501)
    >>> r = pam.simulate(pam.example("park-singh-passive"), t, torque=100 * np.sin(60 * t))
    >>> cplt = pam.plot_time_response(r)
    >>> cplt.axes.shape
    (2, 3)
    """
    outputs = list(DOF_NAMES) if outputs is None else list(outputs)
    unknown = [o for o in outputs if o not in response.output_labels]
    if unknown:
        raise ModelError(f"outputs {unknown}: unknown; the response has {response.output_labels}")
    drawn = _signal_grid(ax, figure, len(outputs), "time [s]", 1.1, "plot_time_response")
    for panel, name in zip(drawn.axes.flat, outputs):
        panel.plot(response.time, response.outputs[response.output_labels.index(name)],
                   linewidth=0.8)
        unit = _UNITS.get(name, "N" if name.startswith("F_") else "m")
        panel.set_title(name, y=1.0, pad=4)
        panel.set_ylabel(f"{name} [{unit}]")
    return drawn.finish(title, label)


def _signal_grid(ax, figure, count: int, xlabel: str, left: float, name: str):
    """Axes for ``count`` signals, three per row, sharing x; margins in inches (never cut off)."""
    columns = min(3, count)
    rows = -(-count // columns)
    if ax is not None:             # the caller's axes: one per signal, laid out as they are
        rows, columns = 1, count
    drawn = canvas(ax, figure, (rows, columns), (4 * columns, 2.8 * rows), name,
                   sharex=True)
    if drawn.created:
        height, width = drawn.figure.get_figheight(), drawn.figure.get_figwidth()
        drawn.figure.subplots_adjust(left=left / width, right=1 - 0.15 / width,
                                     bottom=0.5 / height, top=1 - 0.3 / height, wspace=0.35,
                                     hspace=0.35)
    axes = drawn.axes
    for panel in axes.flat:
        panel.grid(True, alpha=0.3)
    for panel in axes[-1]:
        panel.set_xlabel(xlabel)
    for panel in list(axes.flat)[count:]:
        panel.set_visible(False)
    return drawn


def plot_acceleration_levels(responses, outputs, labels=None, figure=None, *, ax=None,
                             title=None, label=None) -> control.ControlPlot:
    """Acceleration levels in dB re 1e-6 m/s^2 over frequency, one axes per output.

    Parameters
    ----------
    responses : HarmonicResponse or sequence of them
        E.g. a system on a receiver with the actuator off and on.
    outputs : sequence of str
        Translation outputs (``b_seat_rail_z``, ``z``, ...).
    labels : sequence of str, optional
        One legend entry per response.
    figure : matplotlib.figure.Figure, optional
    ax : matplotlib.axes.Axes or array of Axes, optional
        Draw on these axes (one per output; shape-checked) instead of a new figure.
    title : str, optional
        The plot's title (default: none; each panel names its output).
    label : str, optional
        Names this call's lines in the legend, so that plots drawn on the same
        axes are told apart.

    Returns
    -------
    control.ControlPlot

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import pt_active_mount as pam
    >>> r = pam.harmonic_response(pam.example("park-singh-passive"), [5.0, 10.0, 20.0])
    >>> pam.plot_acceleration_levels(r, ["z"]).axes.shape
    (1, 1)
    """
    responses = [responses] if hasattr(responses, "acceleration_db") else list(responses)
    labels = [None] * len(responses) if labels is None else list(labels)
    outputs = list(outputs)
    drawn = _signal_grid(ax, figure, len(outputs), "frequency [Hz]", 0.9,
                         "plot_acceleration_levels")
    for panel, name in zip(drawn.axes.flat, outputs):
        for response, entry in zip(responses, labels):
            level = response.acceleration_db(name)
            # round-off and 0 Hz are no acceleration: left out, not drawn at -300 dB
            panel.plot(response.f_hz, np.where(np.isfinite(level), level, np.nan), label=entry)
        panel.set_title(name, y=1.0, pad=4)
        panel.set_ylabel("dB re 1e-6 m/s²")
    legend = drawn.axes.flat[0].legend(fontsize="small") if any(labels) else None
    return drawn.finish(title, label, legend=legend)


def plot_rpm_order_map(rpm_axis, order_axis, magnitude, output="rx", figure=None, *, ax=None,
                       title=None, label=None):
    """The order content of an output during a run-up (from `rpm_order_map`), in dB.

    Returns a `control.ControlPlot`.

    Parameters
    ----------
    rpm_axis, order_axis : array_like
        The map's speeds (rev/min) and orders.
    magnitude : array_like, shape (rpm, orders)
        Order amplitudes (`rpm_order_map`).
    output : str
        Name of the output, for the labels.
    figure : matplotlib.figure.Figure, optional
        Draw into this figure (default: a new one).
    ax : matplotlib.axes.Axes or array of Axes, optional
        Draw on these axes (one; shape-checked) instead of a new figure.
    title : str, optional
        The plot's title (default: the output during the run-up).
    label : str, optional
        Names this call's lines in the legend, so that plots drawn on the same
        axes are told apart.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import numpy as np
    >>> import pt_active_mount as pam
    >>> cplt = pam.plot_rpm_order_map([1000.0, 1500.0], [1.0, 2.0], np.ones((2, 2)))
    >>> cplt.axes[0, 0].get_ylabel()
    'engine order'
    """
    drawn = canvas(ax, figure, (1, 1), (8, 5), "plot_rpm_order_map")
    figure, ax = drawn.figure, drawn.axes[0, 0]
    if drawn.created:
        figure.subplots_adjust(left=0.13, right=0.97, bottom=0.12, top=0.92)
    level = 20 * np.log10(np.maximum(np.asarray(magnitude), 1e-30))
    top = level.max()
    mesh = ax.pcolormesh(rpm_axis, order_axis, level.T, shading="nearest", cmap="magma",
                         vmin=top - 80, vmax=top)
    figure.colorbar(mesh, ax=ax, label=f"20 log10 |{output}| [dB re 1 {signal_unit(output)}]")
    ax.set_xlabel("engine speed [rpm]")
    ax.set_ylabel("engine order")
    return drawn.finish(title, label, f"{output} during the run-up")


def plot_order_track(track, figure=None, *, ax=None, title=None,
                     label=None) -> control.ControlPlot:
    """Amplitude of each tracked order against engine speed (from `track_orders`).

    Parameters
    ----------
    track : OrderTrack
    figure : matplotlib.figure.Figure, optional
        Draw into this figure (default: a new one).
    ax : matplotlib.axes.Axes or array of Axes, optional
        Draw on these axes (one; shape-checked) instead of a new figure.
    title : str, optional
        The plot's title (default: the signal and the window).
    label : str, optional
        Names this call's lines in the legend, so that plots drawn on the same
        axes are told apart.

    Returns
    -------
    control.ControlPlot

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import numpy as np
    >>> import pt_active_mount as pam
    >>> t = np.linspace(0.0, 2.0, 20001)
    >>> y = np.cos(2 * pam.crank_angle(t, 1200.0))
    >>> cplt = pam.plot_order_track(pam.track_orders(t, y, 1200.0, [2.0], name="rx", unit="rad"))
    >>> cplt.axes[0, 0].get_ylabel()
    '|rx| [rad]'
    >>> matplotlib.pyplot.close(cplt.figure)
    """
    drawn = canvas(ax, figure, (1, 1), (8, 4.5), "plot_order_track")
    ax = drawn.axes[0, 0]
    if drawn.created:
        drawn.figure.subplots_adjust(left=0.13, right=0.97, bottom=0.13, top=0.92)
    for order, phasor in zip(track.orders, track.phasors):
        _log_plot(ax, track.rpm, np.abs(phasor), label=f"order {order:g}")
    ax.set_xlabel("engine speed [rpm]")
    ax.set_ylabel(f"|{track.name}| [{track.unit or '-'}]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="best")
    return drawn.finish(title, label, f"order tracking of {track.name} "
                                      f"({track.revolutions:g}-revolution windows)")


def plot_fxlms(run, figure=None, *, ax=None, title=None, label=None) -> control.ControlPlot:
    """A filtered-x LMS run: error spectra before and after, and each order's convergence.

    Left: the amplitude spectrum of each error over the first and the last 20 %
    of the run (Hann window, amplitude-corrected), log scale clipped
    `REDUCTION_CAP_DB` below its peak; right: the command amplitude of each
    order and actuator over time.

    Parameters
    ----------
    run : FxlmsResult
    figure : matplotlib.figure.Figure, optional
    ax : matplotlib.axes.Axes or array of Axes, optional
        Draw on these axes (2, spectra and convergence; shape-checked) instead of a new figure.
    title : str, optional
        The plot's title (default: none; each panel says what it shows).
    label : str, optional
        Names this call's lines in the legend, so that plots drawn on the same
        axes are told apart.

    Returns
    -------
    control.ControlPlot

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import numpy as np
    >>> import pt_active_mount as pam
    >>> run = pam.fxlms(pam.example("park-singh-active"), np.arange(0.0, 4.0, 5e-4), 1500.0,
    ...                 {2.0: (100.0, 0.0)})
    >>> cplt = pam.plot_fxlms(run)
    >>> cplt.axes[0, 1].get_xlabel()
    'time [s]'
    >>> matplotlib.pyplot.close(cplt.figure)
    """
    drawn = canvas(ax, figure, (1, 2), (12, 4.5), "plot_fxlms")
    axes = drawn.axes
    if drawn.created:
        drawn.figure.subplots_adjust(left=0.08, right=0.98, bottom=0.13,
                                     top=0.9 if title is None else 0.84, wspace=0.25)
    n = max(len(run.t) // 5, 8)
    dt = run.t[1] - run.t[0]
    window = np.hanning(n)
    f = np.fft.rfftfreq(n, dt)
    spectra = []
    for name, e in zip(run.targets, run.errors):
        for part_name, part in (("first 20 %", e[:n]), ("last 20 %", e[-n:])):
            amplitude = 2 * np.abs(np.fft.rfft(part * window)) / window.sum()
            spectra.append((f"{name}, {part_name}", amplitude))
    peak = max(a.max() for _, a in spectra)
    floor = peak * 10 ** (-REDUCTION_CAP_DB / 20)
    for entry, amplitude in spectra:
        axes[0, 0].plot(f, np.maximum(amplitude, floor), label=entry)
    _log_y(axes[0, 0])
    units = [signal_unit(name) for name in run.targets]
    strongest = f[int(np.argmax(spectra[0][1]))]  # the order being cancelled, before
    axes[0, 0].set_xlim(0, min(f[-1], 3 * max(strongest, f[1])))
    axes[0, 0].set_xlabel("frequency [Hz]")
    axes[0, 0].set_ylabel(f"error amplitude [{', '.join(sorted(set(units)))}]")
    axes[0, 0].set_title("error spectra before and after", y=1.0, pad=4)
    axes[0, 0].legend(fontsize=8)
    command_units = run.command_units or ("m",) * len(run.actuators)
    for i, order in enumerate(run.orders):
        for j, mount in enumerate(run.actuators):
            scale = 1e3 if command_units[j] == "m" else 1.0
            unit = "mm" if command_units[j] == "m" else command_units[j]
            axes[0, 1].plot(run.t, scale * np.abs(run.weights[:, i, j]),
                            label=f"order {order:g}, {mount} [{unit}]")
    axes[0, 1].set_xlabel("time [s]")
    axes[0, 1].set_ylabel("command amplitude [mm, A or V]")
    axes[0, 1].set_title("convergence of each order", y=1.0, pad=4)
    axes[0, 1].legend(fontsize=8)
    for panel in axes.flat:
        panel.grid(True, which="both", alpha=0.3)
    return drawn.finish(title, label)


def plot_energy_matrix(modes, figure=None, *, ax=None, title=None, label=None):
    """The kinetic-energy distribution matrix as an annotated heat map (modes x DOFs, %).

    Parameters
    ----------
    modes : ModeSet or DecouplingReport
    figure : matplotlib.figure.Figure, optional
        Draw into this figure (default: a new one).
    ax : matplotlib.axes.Axes or array of Axes, optional
        Draw on these axes (one; shape-checked) instead of a new figure.
    title : str, optional
        The plot's title (default: kinetic energy distribution [%]).
    label : str, optional
        Names this call's lines in the legend, so that plots drawn on the same
        axes are told apart.

    Returns
    -------
    control.ControlPlot
        ``figure``, ``axes`` (at least 2-D) and ``lines``.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import pt_active_mount as pam
    >>> cplt = pam.plot_energy_matrix(pam.complex_modes(pam.example("park-singh-coupled")))
    >>> len(cplt.axes[0, 0].texts)
    48
    """
    energy = 100 * np.asarray(modes.energy if hasattr(modes, "energy") else modes.kinetic_energy)
    frequencies = np.asarray(modes.frequencies_hz)
    names = getattr(modes, "coordinates", DOF_NAMES)
    drawn = canvas(ax, figure, (1, 1),
                   (max(7.0, 1.1 * len(names) + 0.5), 0.45 * len(energy) + 1.8),
                   "plot_energy_matrix")
    figure, ax = drawn.figure, drawn.axes[0, 0]
    if drawn.created:
        figure.subplots_adjust(left=0.13, right=0.97, bottom=0.12, top=0.92)
    image = ax.imshow(energy, cmap="Blues", vmin=0, vmax=100, aspect="auto")
    for (i, j), value in np.ndenumerate(energy):
        ax.text(j, i, f"{value:.1f}", ha="center", va="center", fontsize=8,
                color="white" if value > 60 else "black")
    ax.set_xticks(range(len(names)), names, rotation=30 if len(names) > 6 else 0)
    ax.set_yticks(range(len(energy)), [f"{f:.2f} Hz" for f in frequencies])
    ax.set_xlabel("DOF")
    figure.colorbar(image, ax=ax, label="%")
    return drawn.finish(title, label, "kinetic energy distribution [%]")


def plot_optimisation(result, figure=None, *, ax=None, title=None, label=None):
    """Before/after of a layout optimisation: body-mode frequencies, roll purity, objective.

    Parameters
    ----------
    result : LayoutOptimisation
    figure : matplotlib.figure.Figure, optional
        Draw into this figure (default: a new one).
    ax : matplotlib.axes.Axes or array of Axes, optional
        Draw on these axes (3: frequencies, purity, objective; shape-checked) instead of a new figure.
    title : str, optional
        The plot's title (default: the system's layout optimisation).
    label : str, optional
        Names this call's lines in the legend, so that plots drawn on the same
        axes are told apart.

    Returns
    -------
    control.ControlPlot
        ``figure``, ``axes`` (3 Axes; at least 2-D) and ``lines``.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import pt_active_mount as pam
    >>> result = pam.optimise_layout(pam.example("park-singh-coupled"), {"m1.angles.x": (-30, 30)},
    ...                              maxiter=3)
    >>> cplt = pam.plot_optimisation(result)
    >>> cplt.axes.size
    3
    """
    drawn = canvas(ax, figure, (1, 3), (12, 3.8), "plot_optimisation")
    axes = drawn.axes[0]
    if drawn.created:
        drawn.figure.subplots_adjust(left=0.06, right=0.98, bottom=0.14, top=0.86, wspace=0.3)
    for report, when, marker in ((result.before, "before", "o"), (result.after, "after", "s")):
        body = [f for f, k in zip(report.frequencies_hz, report.kinds) if k == "body"]
        axes[0].plot(range(1, len(body) + 1), body, marker, label=when)
    axes[0].set_xlabel("body mode")
    axes[0].set_ylabel("frequency [Hz]")
    axes[0].legend()
    axes[1].bar(["before", "after"], [result.before.purity, result.after.purity],
                color=["0.6", "tab:blue"])
    axes[1].set_ylim(min(result.before.purity, result.after.purity) * 0.98, 1.0)
    axes[1].set_ylabel("roll-mode purity")
    axes[2].plot(np.maximum(result.history, 1e-300))
    _log_y(axes[2])
    axes[2].set_xlabel("evaluation")
    axes[2].set_ylabel("objective")
    for panel in axes:
        panel.grid(True, which="both", alpha=0.3)
    return drawn.finish(title, label, f"{result.system.name}: layout optimisation")


def plot_fit(fit, figure=None, *, ax=None, title=None, label=None):
    """Measured against fitted stiffness k(w) and damping c(w), like the paper's Fig. 2.

    Parameters
    ----------
    fit : StiffnessFit
    figure : matplotlib.figure.Figure, optional
        Draw into this figure (default: a new one).
    ax : matplotlib.axes.Axes or array of Axes, optional
        Draw on these axes (2: stiffness and damping; shape-checked) instead of a new figure.
    title : str, optional
        The plot's title (default: none; each panel names its quantity).
    label : str, optional
        Names this call's lines in the legend, so that plots drawn on the same
        axes are told apart.

    Returns
    -------
    control.ControlPlot
        ``figure``, ``axes`` (2 Axes; at least 2-D) and ``lines``.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import pt_active_mount as pam
    >>> fit = pam.fit_dynamic_stiffness(pam.read_measurement(pam.sample_data("rubber")), (1, 0))
    >>> cplt = pam.plot_fit(fit)
    >>> cplt.axes[0, 0].get_ylabel()
    'k [N/mm]'
    """
    drawn = canvas(ax, figure, (1, 2), (10, 4), "plot_fit")
    axes = drawn.axes[0]
    if drawn.created:
        drawn.figure.subplots_adjust(left=0.09, right=0.98, bottom=0.13,
                                     top=0.92 if title is None else 0.84, wspace=0.3)
    f = fit.f_hz
    dense = np.geomspace(max(f[f > 0].min(), 1e-3), f.max(), 400)
    model = fit.element.dynamic_stiffness(2j * np.pi * dense)
    omega = 2 * np.pi * f
    with np.errstate(divide="ignore", invalid="ignore"):
        measured_c = np.where(omega > 0, fit.measured.imag / omega, np.nan)
    axes[0].plot(f, fit.measured.real / 1e3, "*", label="measured")
    axes[0].plot(dense, model.real / 1e3, "-", label=f"TF, orders {fit.orders[0]}/{fit.orders[1]}")
    axes[1].plot(f, measured_c, "*", label="measured")
    axes[1].plot(dense, model.imag / (2 * np.pi * dense), "-", label="TF")
    axes[0].set_ylabel("k [N/mm]")
    axes[1].set_ylabel("c [N s/m]")
    for panel, name in zip(axes, ("(a) stiffness k(w) = Re K", "(b) damping c(w) = Im K / w")):
        panel.set_xlabel("frequency [Hz]")
        panel.set_title(name, y=1.0, pad=4)
        panel.grid(True, alpha=0.3)
        panel.legend()
    return drawn.finish(title, label)


def plot_static(result, figure=None, *, ax=None, title=None, label=None) -> control.ControlPlot:
    """Static deflection (mm, compression positive) and force (N) of every element, as bars.

    Parameters
    ----------
    result : StaticResult
    figure : matplotlib.figure.Figure, optional
    ax : matplotlib.axes.Axes or array of Axes, optional
        Draw on these axes (2: deflections and forces; shape-checked) instead of a new figure.
    title : str, optional
        The plot's title (default: the system's static equilibrium).
    label : str, optional
        Names this call's lines in the legend, so that plots drawn on the same
        axes are told apart.

    Returns
    -------
    control.ControlPlot
        Two axes: deflections and forces.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import pt_active_mount as pam
    >>> cplt = pam.plot_static(pam.static_analysis(pam.example("park-singh-passive")))
    >>> cplt.axes[0, 0].get_ylabel()
    'deflection [mm]'
    """
    drawn = canvas(ax, figure, (2, 1), (9, 5.5), "plot_static", sharex=True)
    axes = drawn.axes[:, 0]
    if drawn.created:
        drawn.figure.subplots_adjust(left=0.1, right=0.97, top=0.93, bottom=0.2, hspace=0.12)
    positions = np.arange(len(result.elements))
    axes[0].bar(positions, 1e3 * np.asarray(result.deflection), color="tab:blue")
    axes[0].set_ylabel("deflection [mm]")
    axes[1].bar(positions, np.asarray(result.force), color="tab:orange")
    axes[1].set_ylabel("force [N]")
    axes[1].set_xticks(positions, result.elements, rotation=60, fontsize=8)
    axes[1].set_xlabel("element (compression positive)")
    for panel in axes:
        panel.axhline(0.0, color="black", linewidth=0.6)
        panel.grid(True, axis="y", alpha=0.3)
    axes[0].set_title(f"{result.system_name}: static equilibrium" if title is None else title,
                      y=1.0, pad=4)
    return drawn.finish(None, label)


def plot_tolerance_study(study, figure=None, *, ax=None, title=None,
                         label=None) -> control.ControlPlot:
    """Spread of the body-mode frequencies (box per mode, nominal marked) and of the roll purity.

    Parameters
    ----------
    study : ToleranceStudy
    figure : matplotlib.figure.Figure, optional
    ax : matplotlib.axes.Axes or array of Axes, optional
        Draw on these axes (2: frequencies and purity; shape-checked) instead of a new figure.
    title : str, optional
        The plot's title (default: the study, its size and tolerance).
    label : str, optional
        Names this call's lines in the legend, so that plots drawn on the same
        axes are told apart.

    Returns
    -------
    control.ControlPlot
        Two axes: frequencies and roll purity.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import pt_active_mount as pam
    >>> study = pam.tolerance_study(pam.example("park-singh-decoupled"), 0.1,
    ...                             elements=["m1_z", "m2_z"], progress=False)
    >>> pam.plot_tolerance_study(study).axes.shape
    (1, 2)
    """
    drawn = canvas(ax, figure, (1, 2), (10, 4), "plot_tolerance_study",
                   gridspec_kw={"width_ratios": [3, 1]})
    axes = drawn.axes[0]
    if drawn.created:
        drawn.figure.subplots_adjust(left=0.07, right=0.98, top=0.9, bottom=0.14, wspace=0.3)
    frequencies = np.asarray(study.frequencies_hz)
    modes = np.arange(1, frequencies.shape[1] + 1)
    axes[0].boxplot(frequencies, positions=modes, widths=0.5)
    axes[0].plot(modes, study.nominal_frequencies_hz, "rx", label="nominal")
    axes[0].set_xlabel("body mode")
    axes[0].set_ylabel("natural frequency [Hz]")
    axes[0].legend(fontsize=8)
    axes[0].set_title(f"{study.study}, {len(study.factors)} variants, "
                      f"+-{100 * study.tolerance:g} % stiffness" if title is None else title,
                      y=1.0, pad=4)
    axes[1].hist(study.purities, bins=20, color="tab:green")
    axes[1].axvline(study.nominal_purity, color="red", label="nominal")
    axes[1].set_xlabel("roll purity [-]")
    axes[1].set_ylabel("variants")
    for panel in axes:
        panel.grid(True, alpha=0.3)
    return drawn.finish(None, label)


def plot_sweep(result, parameter: str | None = None, figure=None, *, ax=None, title=None,
               label=None) -> control.ControlPlot:
    """Body-mode frequencies and roll purity of a sweep against one varied parameter.

    Parameters
    ----------
    result : SweepResult
    parameter : str, optional
        The varied parameter on the horizontal axis (default the first).
    figure : matplotlib.figure.Figure, optional
    ax : matplotlib.axes.Axes or array of Axes, optional
        Draw on these axes (2: frequencies and purity; shape-checked) instead of a new figure.
    title : str, optional
        The plot's title (default: none).
    label : str, optional
        Names this call's lines in the legend, so that plots drawn on the same
        axes are told apart.

    Returns
    -------
    control.ControlPlot
        Two axes: frequencies (one marker series per body mode) and roll purity.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import numpy as np
    >>> import pt_active_mount as pam
    >>> result = pam.sweep(pam.example("park-singh-passive"), {"m1_z.k": np.linspace(2e5, 4e5, 5)})
    >>> pam.plot_sweep(result).axes[0, 0].get_xlabel()
    'm1_z.k'
    """
    name = result.names[0] if parameter is None else parameter
    if name not in result.names:
        raise ModelError(f"parameter = {name!r}: not varied in this sweep; it varies "
                         f"{list(result.names)}")
    x = result.values[:, result.names.index(name)]
    order = np.argsort(x, kind="stable")
    drawn = canvas(ax, figure, (2, 1), (8, 6), "plot_sweep", sharex=True)
    axes = drawn.axes[:, 0]
    if drawn.created:
        drawn.figure.subplots_adjust(left=0.1, right=0.97, top=0.96 if title is None else 0.92,
                                     bottom=0.1, hspace=0.15)
    frequencies = result.body_frequencies_hz()
    for k in range(frequencies.shape[1]):
        axes[0].plot(x[order], frequencies[order, k], ".", label=f"body mode {k + 1}")
    axes[0].set_ylabel("natural frequency [Hz]")
    axes[0].legend(fontsize=7, ncol=3)
    axes[1].plot(x[order], result.roll_purity[order], ".", color="tab:green")
    axes[1].set_ylabel("roll purity [-]")
    axes[1].set_xlabel(name)
    axes[0].set_xlabel(name)
    for panel in axes:
        panel.grid(True, alpha=0.3)
    return drawn.finish(title, label)
