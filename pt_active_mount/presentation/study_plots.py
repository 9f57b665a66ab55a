"""Figures of studies of many variants: a layout optimisation, a tolerance study, a sweep.

Every function takes ``ax=``, ``title=`` and ``label=``, returns a `control.ControlPlot`
(``figure``, ``axes``, ``lines``) and never calls ``plt.show()``, so it works headless.
"""

from __future__ import annotations


import control
import numpy as np

from ..errors import ModelError
from ._figures import _log_y, canvas

__all__ = ["plot_optimisation", "plot_tolerance_study", "plot_sweep"]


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

    See Also
    --------
    optimise_layout : the result it draws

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

    See Also
    --------
    tolerance_study : the study it draws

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

    See Also
    --------
    sweep : the result it draws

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
