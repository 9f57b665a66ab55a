"""Figures of the active mount: the actuator design (commands and reductions), phase maps,
and a filtered-x LMS run.

Every function takes ``ax=``, ``title=`` and ``label=``, returns a `control.ControlPlot`
(``figure``, ``axes``, ``lines``) and never calls ``plt.show()``, so it works headless.
"""

from __future__ import annotations


import control
import numpy as np

from ..analyses.actuator import REDUCTION_CAP_DB, ActuatorDesign
from ..analyses.phase_map import PhaseMap
from ..core.signals import signal_unit
from ..errors import ModelTypeError
from ._figures import _log_y, canvas

__all__ = ["plot_design", "plot_phase_map", "plot_fxlms"]


#: The actuator figure draws reductions up to this, dB; beyond it is a cancellation (up to
#: ``REDUCTION_CAP_DB``), whose depth would flatten the dB that matter.
_REDUCTION_SHOWN_DB = 40.0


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

    See Also
    --------
    design_actuator : the design it draws
    plot_phase_map : the phase map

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

    See Also
    --------
    phase_map : the map it draws
    plot_design : the optimal design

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


def plot_fxlms(run, figure=None, *, ax=None, title=None, label=None) -> control.ControlPlot:
    """A filtered-x LMS run: error spectra before and after, and each order's convergence.

    Left: the amplitude spectrum of each error over the first and the last 20 %
    of the run (Hann window, amplitude-corrected), log scale clipped
    120 dB below its peak; right: the command amplitude of each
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

    See Also
    --------
    fxlms : the run it draws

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
