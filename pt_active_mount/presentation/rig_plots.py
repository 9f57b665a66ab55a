"""Figures of the test-rig loop: the MAC matrix, model against measured FRFs, an FRF estimate
with its coherence, an identified path against its measurement, a model update, and a
channel's rpm x frequency map.

Every function takes ``ax=``, ``title=`` and ``label=``, returns a `control.ControlPlot`
(``figure``, ``axes``, ``lines``) and never calls ``plt.show()``, so it works headless.
"""

from __future__ import annotations

import numpy as np
from matplotlib.patches import Rectangle

from ..rig.identification import LMS_PHASE_LIMIT_DEG
from ..errors import ModelError
from ._figures import _log_y, canvas

__all__ = ["plot_mac", "plot_frf_correlation", "plot_identification", "plot_rpm_frequency_map",
           "plot_frf_estimate", "plot_update", "plot_stabilisation", "plot_path_forces"]


def plot_mac(correlation, figure=None, *, ax=None, title=None, label=None):
    """The MAC of model modes (rows) against test modes (columns), annotated, pairs boxed.

    Parameters
    ----------
    correlation : ModeCorrelation
    figure : matplotlib.figure.Figure, optional
        Draw into this figure (default: a new one).
    ax : matplotlib.axes.Axes or array of Axes, optional
        Draw on these axes (one; shape-checked) instead of a new figure.
    title : str, optional
        The plot's title (default: the system and the test).
    label : str, optional
        Names this call's artists in a legend.

    Returns
    -------
    control.ControlPlot
        ``figure``, ``axes`` (at least 2-D) and ``lines``.

    See Also
    --------
    correlate_modes : the correlation it draws

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import pt_active_mount as pam
    >>> from pt_active_mount import rig
    >>> system = pam.example("park-singh-active")
    >>> nodes = {1: (0.3, -0.2, 0.1), 2: (0.3, 0.2, 0.1), 3: (-0.3, 0.0, 0.1)}
    >>> dofs = [(n, d) for n in nodes for d in (1, 2, 3)]
    >>> modes = pam.complex_modes(system)
    >>> test = rig.MeasuredModes(modes.frequencies_hz, modes.damping_ratios,
    ...                          rig.model_shapes(system, dofs, nodes), dofs, nodes)
    >>> cplt = rig.plot_mac(rig.correlate_modes(system, test))
    >>> len(cplt.axes[0, 0].texts)
    49
    """
    values = np.asarray(correlation.mac)
    rows, columns = values.shape
    drawn = canvas(ax, figure, (1, 1), (max(7.0, 1.0 * columns + 2.5), 0.6 * rows + 1.8),
                   "plot_mac")
    figure, ax = drawn.figure, drawn.axes[0, 0]
    image = ax.imshow(values, cmap="Blues", vmin=0.0, vmax=1.0, aspect="auto")
    for (i, j), value in np.ndenumerate(values):
        ax.text(j, i, f"{value:.2f}", ha="center", va="center", fontsize=8,
                color="white" if value > 0.6 else "black")
    for m, t in correlation.pairs:
        ax.add_patch(Rectangle((t - 0.5, m - 0.5), 1, 1, fill=False, edgecolor="tab:red",
                               linewidth=1.5,
                               label=label if (m, t) == correlation.pairs[0] else None))
    ax.set_xticks(range(columns), [f"{f:.2f}" for f in correlation.test_frequencies_hz],
                  rotation=30)
    ax.set_yticks(range(rows), [f"{f:.2f}" for f in correlation.model_frequencies_hz])
    ax.set_xlabel("test mode [Hz]")
    ax.set_ylabel("model mode [Hz]")
    figure.colorbar(image, ax=ax, label="MAC")
    return drawn.finish(title, label, f"MAC of {correlation.system.name} and "
                                      f"{correlation.test.name}, pairs boxed")


def plot_frf_correlation(correlation, channels=None, figure=None, *, ax=None, title=None,
                         label=None):
    """Model (lines) against test (dots) FRF magnitudes of each channel, and their FRAC.

    Parameters
    ----------
    correlation : FrfCorrelation
    channels : sequence of str, optional
        The channels to draw (``"output/input"``); default all.
    figure : matplotlib.figure.Figure, optional
        Draw into this figure (default: a new one).
    ax : matplotlib.axes.Axes or array of Axes, optional
        Draw on these axes (one per channel, in a column; shape-checked).
    title : str, optional
        The plot's title (default: none; each panel names its channel and FRAC).
    label : str, optional
        Names this call's model lines in the legend.

    Returns
    -------
    control.ControlPlot
        ``figure``, ``axes`` (at least 2-D) and ``lines``.

    See Also
    --------
    correlate_frfs : the correlation it draws

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import numpy as np, pt_active_mount as pam
    >>> from pt_active_mount import rig
    >>> frd = pam.frf(pam.example("park-singh-active"), np.linspace(2, 40, 50),
    ...                              ["T"], ["rx", "ry"])
    >>> rig.plot_frf_correlation(rig.correlate_frfs(frd, frd)).axes.shape
    (2, 1)
    """
    names = list(correlation.channels)
    chosen = names if channels is None else list(channels)
    unknown = [c for c in chosen if c not in names]
    if unknown or not chosen:
        raise ModelError(f"channels = {channels!r:.80}: give some of {names[:6]}"
                         + (f"; {unknown[:3]} are not among them" if unknown else ""))
    count = len(chosen)
    drawn = canvas(ax, figure, (count, 1), (8.0, 2.2 * count + 0.8), "plot_frf_correlation",
                   sharex=True)
    unit = f" [{correlation.unit}]" if correlation.unit else ""
    for row, channel in enumerate(chosen):
        k = names.index(channel)
        ax = drawn.axes[row, 0]
        ax.plot(correlation.f_hz, np.abs(correlation.model[k]), label=label or "model")
        ax.plot(correlation.f_hz, np.abs(correlation.test[k]), ".", markersize=3,
                label="test")
        _log_y(ax)
        ax.set_ylabel(f"|H|{unit}")
        # round(.., 1) + 0.0: a level difference that rounds to 0 prints as 0.0, not -0.0
        ax.text(0.01, 0.95, f"{channel}: FRAC {correlation.frac[k]:.3f}, mean "
                f"{round(float(correlation.mean_difference_db[k]), 1) + 0.0:+.1f} dB",
                transform=ax.transAxes, va="top", fontsize=8)
        ax.grid(True, which="both", alpha=0.3)
    drawn.axes[0, 0].legend(fontsize=8)
    drawn.axes[-1, 0].set_xlabel("frequency [Hz]")
    return drawn.finish(title, label, None)


def plot_identification(identification, figure=None, *, ax=None, title=None, label=None):
    """An identified path against its measurement: magnitude, phase and the phase error.

    Parameters
    ----------
    identification : PathIdentification
    figure : matplotlib.figure.Figure, optional
        Draw into this figure (default: a new one).
    ax : matplotlib.axes.Axes or array of Axes, optional
        Draw on these axes (three rows: magnitude, phase, phase error; shape-checked).
    title : str, optional
        The plot's title (default: the order and the error).
    label : str, optional
        Names this call's fitted lines in the legend.

    Returns
    -------
    control.ControlPlot
        ``figure``, ``axes`` (at least 2-D) and ``lines``.

    See Also
    --------
    identify_path : the identification it draws

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import numpy as np, control, pt_active_mount as pam
    >>> from pt_active_mount import rig
    >>> true = control.ss(control.tf([1.0], [1.0, 0.4, 100.0]), inputs=["u"], outputs=["y"])
    >>> f = np.linspace(0.1, 5.0, 100)
    >>> measured = control.frd(true(2j * np.pi * f).reshape(1, 1, -1), 2 * np.pi * f,
    ...                        inputs=["u"], outputs=["y"])
    >>> rig.plot_identification(rig.identify_path(measured, tolerance=1e-6)).axes.shape
    (3, 1)
    """
    drawn = canvas(ax, figure, (3, 1), (8.0, 7.5), "plot_identification", sharex=True)
    magnitude, phase, error = drawn.axes[:, 0]
    f = identification.f_hz
    for k, channel in enumerate(identification.channels):
        line, = magnitude.plot(f, np.abs(identification.measured[k]), ".", markersize=3,
                               label=f"{channel} measured")
        magnitude.plot(f, np.abs(identification.fitted[k]), color=line.get_color(),
                       label=f"{channel} {label or 'identified'}")
        phase.plot(f, np.degrees(np.angle(identification.measured[k])), ".", markersize=3,
                   color=line.get_color())
        phase.plot(f, np.degrees(np.angle(identification.fitted[k])), color=line.get_color())
        error.plot(f, identification.phase_error_deg[k], color=line.get_color())
    _log_y(magnitude)
    magnitude.set_ylabel(f"|H| [{identification.unit}]" if identification.unit else "|H|")
    magnitude.legend(fontsize=7)
    phase.set_ylabel("phase [deg]")
    for limit in (-LMS_PHASE_LIMIT_DEG, LMS_PHASE_LIMIT_DEG):
        error.axhline(limit, color="tab:red", linestyle="--", linewidth=0.8)
    error.set_ylabel("phase error [deg]")
    error.set_xlabel("frequency [Hz]")
    for ax in drawn.axes[:, 0]:
        ax.grid(True, which="both", alpha=0.3)
    return drawn.finish(title, label, f"identified path: {identification.order} poles per "
                                      f"input, relative RMS error {identification.error:.2g}")


def plot_rpm_frequency_map(speed_map, figure=None, *, ax=None, title=None, label=None):
    """A channel's amplitude over rpm and frequency, in dB of its largest value.

    Parameters
    ----------
    speed_map : RpmFrequencyMap
    figure : matplotlib.figure.Figure, optional
        Draw into this figure (default: a new one).
    ax : matplotlib.axes.Axes or array of Axes, optional
        Draw on these axes (one; shape-checked) instead of a new figure.
    title : str, optional
        The plot's title (default: the channel).
    label : str, optional
        Labels the image (for a colour-bar legend).

    Returns
    -------
    control.ControlPlot
        ``figure``, ``axes`` (at least 2-D) and ``lines``.

    See Also
    --------
    rpm_frequency_map : the map it draws

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import numpy as np
    >>> from pt_active_mount import rig
    >>> t = np.arange(0, 2, 1e-3)
    >>> data = rig.ChannelData(t, {"a": np.sin(2 * np.pi * 30 * t)})
    >>> m = rig.rpm_frequency_map(data, "a", 900 + 900 * t, nperseg=256)
    >>> rig.plot_rpm_frequency_map(m).axes.shape
    (1, 1)
    """
    drawn = canvas(ax, figure, (1, 1), (8.0, 5.0), "plot_rpm_frequency_map")
    figure, ax = drawn.figure, drawn.axes[0, 0]
    amplitude = np.asarray(speed_map.amplitude)
    peak = amplitude.max() if amplitude.max() > 0 else 1.0
    with np.errstate(divide="ignore"):
        level = 20 * np.log10(np.maximum(amplitude / peak, 1e-6))
    order = np.argsort(speed_map.rpm)
    image = ax.pcolormesh(speed_map.f_hz, speed_map.rpm[order], level[order], shading="nearest",
                          vmin=-60.0, vmax=0.0, cmap="viridis", label=label)
    # the band with content: up to where the map last comes within 40 dB of its peak
    content = speed_map.f_hz[np.any(level > -40.0, axis=0)]
    if content.size:
        ax.set_xlim(speed_map.f_hz[0], min(speed_map.f_hz[-1], 1.25 * content.max()))
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("engine speed [rpm]")
    figure.colorbar(image, ax=ax, label=f"dB re {peak:.3g} {speed_map.unit}".rstrip())
    return drawn.finish(title, label, f"{speed_map.channel} over engine speed")


def plot_frf_estimate(estimate, figure=None, *, ax=None, title=None, label=None):
    """An FRF estimate: magnitude of each channel above, its coherence below.

    Parameters
    ----------
    estimate : FrfEstimate
    figure : matplotlib.figure.Figure, optional
        Draw into this figure (default: a new one).
    ax : matplotlib.axes.Axes or array of Axes, optional
        Draw on these axes (two rows: magnitude, coherence; shape-checked).
    title : str, optional
        The plot's title (default: the estimator and its averages).
    label : str, optional
        Names this call's lines in the legend.

    Returns
    -------
    control.ControlPlot
        ``figure``, ``axes`` (at least 2-D) and ``lines``.

    See Also
    --------
    estimate_frf : the estimate it draws

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import numpy as np
    >>> from pt_active_mount import rig
    >>> x = np.random.default_rng(0).standard_normal(4096)
    >>> data = rig.ChannelData(np.arange(x.size) / 100.0, {"F": x, "a": 2 * x})
    >>> rig.plot_frf_estimate(rig.estimate_frf(data, ["F"], ["a"], nperseg=256)).axes.shape
    (2, 1)
    """
    drawn = canvas(ax, figure, (2, 1), (8.0, 6.0), "plot_frf_estimate", sharex=True)
    magnitude, coherence = drawn.axes[:, 0]
    for i, out in enumerate(estimate.outputs):
        for j, inp in enumerate(estimate.inputs):
            name = f"{out}/{inp}" + (f" {label}" if label else "")
            line, = magnitude.plot(estimate.f_hz, np.abs(estimate.H[i, j]), label=name)
            coherence.plot(estimate.f_hz, estimate.coherence[i, j], color=line.get_color())
    _log_y(magnitude)
    magnitude.set_ylabel(f"|H| [{estimate.unit}]" if estimate.unit else "|H|")
    magnitude.legend(fontsize=8)
    coherence.set_ylim(0.0, 1.05)
    coherence.set_ylabel("coherence")
    coherence.set_xlabel("frequency [Hz]")
    for axis in drawn.axes[:, 0]:
        axis.grid(True, which="both", alpha=0.3)
    return drawn.finish(title, label, f"{estimate.estimator}: {estimate.averages} averages of "
                                      f"{estimate.nperseg} samples")


def plot_update(update, figure=None, *, ax=None, title=None, label=None):
    """A model update: each parameter's change with its standard error, and the test modes'
    frequency errors before and after.

    Parameters
    ----------
    update : ModelUpdate
    figure : matplotlib.figure.Figure, optional
        Draw into this figure (default: a new one).
    ax : matplotlib.axes.Axes or array of Axes, optional
        Draw on these axes (one row, two columns; shape-checked).
    title : str, optional
        The plot's title (default: the system and the test).
    label : str, optional
        Names this call's bars in the legend.

    Returns
    -------
    control.ControlPlot
        ``figure``, ``axes`` (at least 2-D) and ``lines``.

    See Also
    --------
    update_model : the update it draws

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import pt_active_mount as pam
    >>> from pt_active_mount import rig
    >>> test = rig.read_uff(rig.sample_campaign()["uff"]).modes
    >>> update = rig.update_model(pam.example("park-singh-active"), test,
    ...                           {"m2_z.k": (140e3, 560e3)})
    >>> rig.plot_update(update).axes.shape
    (1, 2)
    """
    drawn = canvas(ax, figure, (1, 2), (11.0, 4.0), "plot_update")
    changes, errors = drawn.axes[0]
    position = np.arange(len(update.names))
    initial = np.where(update.initial != 0, np.abs(update.initial), 1.0)
    changes.bar(position, 100 * (update.values - update.initial) / initial,
                yerr=100 * update.standard_errors / initial, capsize=4,
                label=label or "change, +-1 standard error")
    changes.set_xticks(position, update.names, rotation=20)
    changes.set_ylabel("change [%]")
    changes.axhline(0.0, color="black", linewidth=0.8)
    changes.legend(fontsize=8)
    if update.mac_before.size:
        modes = np.arange(1, update.frequency_errors_before.size + 1)
        errors.bar(modes - 0.2, 100 * update.frequency_errors_before, width=0.4,
                   label="before")
        errors.bar(modes + 0.2, 100 * update.frequency_errors_after, width=0.4,
                   label="after")
        errors.set_xticks(modes)
        errors.set_xlabel("test mode")
        errors.set_ylabel("frequency error [%]")
        errors.axhline(0.0, color="black", linewidth=0.8)
        errors.legend(fontsize=8)
    else:
        errors.text(0.5, 0.5, f"FRF levels: RMS difference\n"
                              f"{update.level_difference_db_before:.2f} dB before, "
                              f"{update.level_difference_db_after:.2f} dB after",
                    ha="center", va="center", transform=errors.transAxes)
        errors.set_axis_off()
    for axis in drawn.axes[0]:
        axis.grid(True, axis="y", alpha=0.3)
    return drawn.finish(title, label, f"{update.initial_system.name} updated against the test")


#: The stabilisation diagram's markers: code -> (marker, colour, legend).
_STABILISATION_MARKERS = {0: ("o", "0.6", "new"), 1: ("x", "tab:orange", "frequency"),
                          2: ("d", "tab:purple", "frequency + damping"),
                          3: ("v", "tab:blue", "frequency + shape"),
                          4: ("s", "tab:green", "stable (f, damping, shape)")}


def plot_stabilisation(identification, figure=None, *, ax=None, title=None, label=None):
    """The stabilisation diagram: each order's poles over the FRFs' sum, selected modes marked.

    Parameters
    ----------
    identification : ModalIdentification
    figure : matplotlib.figure.Figure, optional
        Draw into this figure (default: a new one).
    ax : matplotlib.axes.Axes or array of Axes, optional
        Draw on these axes (one; shape-checked) instead of a new figure.
    title : str, optional
        The plot's title (default: the modes found and the orders).
    label : str, optional
        Names this call's markers in the legend.

    Returns
    -------
    control.ControlPlot
        ``figure``, ``axes`` (at least 2-D) and ``lines``: the markers of each stability
        class, the selected modes' lines and the FRF sum (on a twin axis).

    See Also
    --------
    identify_modes : the identification it draws

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from pt_active_mount import rig
    >>> ema = rig.identify_modes(rig.read_uff(rig.sample_campaign()["uff"]), band_hz=(3, 60))
    >>> rig.plot_stabilisation(ema).axes.shape
    (1, 1)
    """
    drawn = canvas(ax, figure, (1, 1), (9.0, 5.5), "plot_stabilisation")
    axis = drawn.axes[0, 0]
    for code, (marker, colour, legend) in _STABILISATION_MARKERS.items():
        f, n = [], []
        for order, poles, codes in zip(identification.orders, identification.poles,
                                       identification.codes):
            chosen = codes == code
            f.extend(np.abs(poles[chosen]) / (2 * np.pi))
            n.extend([order] * int(chosen.sum()))
        axis.plot(f, n, marker, color=colour, markersize=4, linestyle="none",
                  markerfacecolor="none" if code < 4 else colour, label=legend)
    for k, f in enumerate(identification.modes.frequencies_hz):
        axis.axvline(f, color="tab:green", linewidth=0.8, alpha=0.6,
                     label="selected" if k == 0 else None)
    axis.set_xlim(*identification.band_hz)
    axis.set_xlabel("frequency [Hz]")
    axis.set_ylabel("model order")
    frf = identification.frf
    w = np.asarray(frf.omega)
    total = np.sum(np.abs(np.asarray(frf.frdata)), axis=(0, 1))
    twin = axis.twinx()
    twin.plot(w / (2 * np.pi), total, color="0.3", linewidth=0.8, label="sum of |H|")
    _log_y(twin)
    twin.set_ylabel("sum of |H| [m/N]")
    axis.legend(fontsize=7, loc="upper right")
    axis.grid(True, alpha=0.3)
    return drawn.finish(title, label, f"{identification.modes.name}: "
                                      f"{identification.modes.frequencies_hz.size} modes, "
                                      f"LSCF orders 2-{identification.orders[-1]}")


def plot_path_forces(forces, figure=None, *, ax=None, title=None, label=None):
    """Path forces found from test data: the magnitude of each channel over frequency, with the
    inverted FRF matrix's condition number where there is one.

    Parameters
    ----------
    forces : OperationalForces
    figure : matplotlib.figure.Figure, optional
        Draw into this figure (default: a new one).
    ax : matplotlib.axes.Axes or array of Axes, optional
        Draw on these axes (two rows: forces, condition; shape-checked).
    title : str, optional
        The plot's title (default: the method).
    label : str, optional
        Names this call's lines in the legend.

    Returns
    -------
    control.ControlPlot
        ``figure``, ``axes`` (at least 2-D) and ``lines``.

    See Also
    --------
    inverse_forces, mount_stiffness_forces : the forces it draws

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import numpy as np, pt_active_mount as pam
    >>> from pt_active_mount import rig
    >>> down = {"m1": np.array([[0.0, 0.0], [0.0, 0.0], [-1e-3, -1e-3]])}
    >>> forces = rig.mount_stiffness_forces(pam.example("park-singh-passive"), [1.0, 2.0],
    ...                                     down, {})
    >>> rig.plot_path_forces(forces).axes.shape
    (2, 1)
    """
    drawn = canvas(ax, figure, (2, 1), (8.0, 6.0), "plot_path_forces", sharex=True)
    top, bottom = drawn.axes[:, 0]
    for channel, value in zip(forces.channels, forces.forces):
        top.plot(forces.f_hz, np.abs(value), label=channel)
    _log_y(top)
    top.set_ylabel("|force| [N]")
    top.legend(fontsize=6, ncol=3)
    if forces.condition is not None:
        bottom.plot(forces.f_hz, forces.condition, color="k", label="condition of H")
        _log_y(bottom)
        bottom.set_ylabel("condition number")
    else:
        bottom.text(0.5, 0.5, "no inversion (mount stiffness)", ha="center", va="center",
                    transform=bottom.transAxes)
    bottom.set_xlabel("frequency [Hz]")
    for axis in drawn.axes[:, 0]:
        axis.grid(True, which="both", alpha=0.3)
    return drawn.finish(title, label, f"path forces ({forces.method})")
