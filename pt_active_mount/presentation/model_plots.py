"""Figures of a model's modes, fits and statics: the kinetic-energy matrix, a dynamic
stiffness fit against its data, the static sag and mount loads.

Every function takes ``ax=``, ``title=`` and ``label=``, returns a `control.ControlPlot`
(``figure``, ``axes``, ``lines``) and never calls ``plt.show()``, so it works headless.
"""

from __future__ import annotations


import control
import numpy as np

from ..model.body import DOF_NAMES
from ._figures import canvas

__all__ = ["plot_energy_matrix", "plot_fit", "plot_static"]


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

    See Also
    --------
    decoupling_report : the energy matrix it draws
    complex_modes : the modes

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

    See Also
    --------
    fit_dynamic_stiffness : the fit it draws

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
    model = fit.element.dynamic_stiffness(dense)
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

    See Also
    --------
    static_analysis : the result it draws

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
