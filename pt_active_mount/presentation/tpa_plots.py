"""Figures of transfer path analysis and actuator placement: contributions per path, at one
frequency or over frequency (over rpm for an engine order), and the placement ranking.

Every function takes ``ax=``, ``title=`` and ``label=``, returns a `control.ControlPlot`
and never calls ``plt.show()``.
"""

from __future__ import annotations

import numpy as np

from ._figures import _log_y, canvas

__all__ = ["plot_path_contributions", "plot_placement"]


def plot_path_contributions(contributions, f_hz=None, figure=None, *, ax=None, title=None,
                            label=None):
    """Each path's contribution to the target: bars at one frequency, or lines over frequency.

    Parameters
    ----------
    contributions : PathContributions
    f_hz : float, optional
        Bars of the magnitude of each path's contribution (and the target's total) at this
        frequency, Hz (the nearest computed); default each path and the total over
        frequency (over rpm for an engine order), log magnitude.
    figure : matplotlib.figure.Figure, optional
        Draw into this figure (default: a new one).
    ax : matplotlib.axes.Axes or array of Axes, optional
        Draw on these axes (one; shape-checked) instead of a new figure.
    title : str, optional
        The plot's title (default: the target and the method).
    label : str, optional
        Names this call's lines in the legend.

    Returns
    -------
    control.ControlPlot
        ``figure``, ``axes`` (at least 2-D) and ``lines``.

    See Also
    --------
    path_contributions : the model's contributions
    rig.OperationalForces.contributions : a test's

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import numpy as np, pt_active_mount as pam
    >>> car = pam.example("park-singh-active").replace(receiver=pam.ModalReceiver(
    ...     [24.0], [0.02], {m: [[0.0], [0.0], [0.05]] for m in ("m1", "m2", "m3", "m4")},
    ...     points={"seat": [[0.0], [0.0], [0.06]]}))
    >>> tpa = pam.path_contributions(car, np.linspace(5, 50, 46), "b_seat_z")
    >>> len(pam.plot_path_contributions(tpa, f_hz=20.0).axes[0, 0].patches)
    5
    """
    drawn = canvas(ax, figure, (1, 1), (8.0, 4.8), "plot_path_contributions")
    axis = drawn.axes[0, 0]
    paths = contributions.by_path()
    unit = f" [{contributions.unit}]" if contributions.unit else ""
    if f_hz is not None:
        k = contributions.nearest(f_hz)
        names = list(paths) + ["total"]
        values = [abs(v[k]) for v in paths.values()] + [abs(contributions.total[k])]
        phases = [np.degrees(np.angle(v[k])) % 360 for v in paths.values()] + \
            [np.degrees(np.angle(contributions.total[k])) % 360]
        bars = axis.bar(names, values, color=["tab:blue"] * len(paths) + ["0.35"])
        for bar, phase in zip(bars, phases):
            axis.annotate(f"{phase:.0f} deg", (bar.get_x() + bar.get_width() / 2,
                                               bar.get_height()),
                          ha="center", va="bottom", fontsize=7)
        axis.set_ylabel(f"|contribution|{unit}")
        where = f"at {contributions.f_hz[k]:g} Hz" + (
            f" ({contributions.rpm[k]:.0f} rpm)" if contributions.rpm is not None else "")
    else:
        x = contributions.rpm if contributions.rpm is not None else contributions.f_hz
        for path, value in paths.items():
            axis.plot(x, np.abs(value), label=path)
        axis.plot(x, np.abs(contributions.total), color="k", linewidth=2, label="total")
        _log_y(axis)
        axis.set_xlabel("engine speed [rpm]" if contributions.rpm is not None
                        else "frequency [Hz]")
        axis.set_ylabel(f"|contribution|{unit}")
        axis.legend(fontsize=8)
        where = (f"order {contributions.order:g}" if contributions.rpm is not None else
                 f"{contributions.f_hz.min():g}-{contributions.f_hz.max():g} Hz")
    axis.grid(True, which="both", alpha=0.3)
    return drawn.finish(title, label, f"paths into {contributions.target} "
                                      f"({contributions.method}), {where}")


def plot_placement(placement, figure=None, *, ax=None, title=None, label=None):
    """The placement ranking: each candidate's reduction of the targets and the coupling it
    causes in the other outputs, dB, best first.

    Parameters
    ----------
    placement : ActuatorPlacement
    figure : matplotlib.figure.Figure, optional
        Draw into this figure (default: a new one).
    ax : matplotlib.axes.Axes or array of Axes, optional
        Draw on these axes (one; shape-checked) instead of a new figure.
    title : str, optional
        The plot's title (default: the targets and the speed range).
    label : str, optional
        Names this call's bars in the legend.

    Returns
    -------
    control.ControlPlot
        ``figure``, ``axes`` (at least 2-D) and ``lines``.

    See Also
    --------
    place_actuators : the ranking it draws

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import pt_active_mount as pam
    >>> ranking = pam.place_actuators(pam.example("park-singh-passive"), [900, 3000])
    >>> len(pam.plot_placement(ranking).axes[0, 0].patches) == 2 * len(ranking.candidates)
    True
    """
    drawn = canvas(ax, figure, (1, 1), (9.0, 4.8), "plot_placement")
    axis = drawn.axes[0, 0]
    order = placement.order()
    names = [" + ".join(placement.candidates[k]) for k in order]
    x = np.arange(len(names))
    axis.bar(x - 0.2, placement.reduction_db[order], 0.4, label="target reduction [dB]")
    axis.bar(x + 0.2, placement.coupling_db[order], 0.4, color="tab:red",
             label="worst other motion [dB re largest passive of its kind]")
    axis.axhline(0.0, color="k", linewidth=0.8)
    axis.set_xticks(x, names, rotation=60, ha="right", fontsize=8)
    axis.set_ylabel("dB")
    axis.legend(fontsize=8)
    axis.grid(True, axis="y", alpha=0.3)
    return drawn.finish(title, label, f"actuator placement against "
                                      f"{', '.join(placement.targets)}, "
                                      f"{placement.rpm.min():.0f}-{placement.rpm.max():.0f} rpm")
