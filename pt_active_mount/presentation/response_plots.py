"""Figures of frequency responses: the six CG motions (the paper's Fig. 8), the mount forces
and acceleration levels.

Every function takes ``ax=``, ``title=`` and ``label=``, returns a `control.ControlPlot`
(``figure``, ``axes``, ``lines``) and never calls ``plt.show()``, so it works headless.
"""

from __future__ import annotations


import control
import numpy as np

from ..analyses.harmonic import HarmonicResponse
from ..errors import ModelError, ModelTypeError
from ..model.body import DOF_NAMES
from ..model.body import AXES
from ._figures import _TITLES, _UNITS, _log_plot, _signal_grid, canvas

__all__ = ["plot_motions", "plot_mount_forces", "plot_acceleration_levels"]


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

    See Also
    --------
    harmonic_response : the responses it draws
    plot_mount_forces : the mount forces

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

    See Also
    --------
    HarmonicResponse.mount_forces : the forces drawn
    plot_motions : the CG motions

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

    See Also
    --------
    HarmonicResponse.acceleration_db : the levels drawn
    plot_motions : the motions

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
