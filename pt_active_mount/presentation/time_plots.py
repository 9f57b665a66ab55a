"""Figures of the time domain: signals over time, rpm x order maps, order tracks.

Every function takes ``ax=``, ``title=`` and ``label=``, returns a `control.ControlPlot`
(``figure``, ``axes``, ``lines``) and never calls ``plt.show()``, so it works headless.
"""

from __future__ import annotations


import control
import numpy as np

from ..core.signals import signal_unit
from ..errors import ModelError
from ..model.body import DOF_NAMES
from ._figures import _UNITS, _log_plot, _signal_grid, canvas

__all__ = ["plot_time_response", "plot_rpm_order_map", "plot_order_track"]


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

    See Also
    --------
    simulate : the run it draws
    plot_rpm_order_map : its order content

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

    Returns
    -------
    control.ControlPlot
        The figure, its axes and the image.

    See Also
    --------
    rpm_order_map : the map it draws
    plot_order_track : chosen orders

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

    See Also
    --------
    track_orders : the tracks it draws
    plot_rpm_order_map : the whole map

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
