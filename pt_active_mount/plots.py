"""Figures: the six CG motions (like the paper's Fig. 8) and the mount forces.

Every function returns ``(figure, axes)`` and never calls ``plt.show()``, so it
works headless (select the Agg backend, e.g. ``MPLBACKEND=Agg``, on a server).
"""

from __future__ import annotations

import numpy as np

from .body import DOF_NAMES
from .errors import ModelError, ModelTypeError
from .mounts import AXES
from .response import HarmonicResponse

__all__ = ["plot_motions", "plot_mount_forces"]

_UNITS = {"x": "m", "y": "m", "z": "m", "rx": "rad", "ry": "rad", "rz": "rad"}
_TITLES = {"x": "X", "y": "Y", "z": "Z", "rx": "θx", "ry": "θy", "rz": "θz"}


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
    ax.plot(frequency, np.where(positive, magnitude, np.nan), **style)
    if positive.any():
        ax.set_yscale("log")
    elif not ax.texts:
        ax.text(0.5, 0.5, "identically 0", ha="center", va="center", transform=ax.transAxes)


def plot_motions(responses, labels=None, styles=None, phase: bool = False, figure=None):
    """The six CG motions |x|..|rz| against frequency in a 2x3 grid (paper Fig. 8).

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

    Returns
    -------
    figure, axes : Figure and ndarray of Axes, shape (2, 3) or (4, 3) with phase

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import pt_active_mount as pam
    >>> response = pam.harmonic_response(pam.example("park-singh-active"), [5.0, 10.0, 20.0])
    >>> figure, axes = pam.plot_motions(response)
    >>> axes.shape
    (2, 3)
    """
    import matplotlib.pyplot as plt

    responses = _as_list(responses)
    labels, styles = _labels(responses, labels), _styles(responses, styles)
    rows = 4 if phase else 2
    if figure is None:
        figure = plt.figure(figsize=(12, 3.2 * rows), layout="constrained")
    axes = figure.subplots(rows, 3, squeeze=False)
    for k, dof in enumerate(DOF_NAMES):
        row, col = (2 * (k // 3), k % 3) if phase else (k // 3, k % 3)
        ax = axes[row, col]
        for response, label, style in zip(responses, labels, styles):
            _log_plot(ax, response.frequency_hz, response.magnitude(dof), label=label, **style)
            if phase:
                axes[row + 1, col].plot(response.frequency_hz, response.phase_deg(dof),
                                        label=label, **style)
        ax.set_title(f"({'abcdef'[k]}) {_TITLES[dof]}")
        ax.set_ylabel(f"|{dof}| [{_UNITS[dof]}]")
        ax.grid(True, which="both", alpha=0.3)
        if phase:
            axes[row + 1, col].set_ylabel(f"phase {dof} [deg]")
            axes[row + 1, col].set_ylim(-180, 180)
            axes[row + 1, col].grid(True, alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("frequency [Hz]")
    axes[0, 0].legend(fontsize=8)
    return figure, axes


def plot_mount_forces(response, system, mounts=None, figure=None):
    """|F_T| of every element of the chosen mounts, one row per mount, one column per axis.

    Parameters
    ----------
    response : HarmonicResponse
    system : MountingSystem
        The system the response belongs to.
    mounts : sequence of str, optional
        Mount names (default all).

    Returns
    -------
    figure, axes : Figure and ndarray of Axes, shape (mounts, 3)

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import pt_active_mount as pam
    >>> system = pam.example("park-singh-active")
    >>> figure, axes = pam.plot_mount_forces(pam.harmonic_response(system, [5.0, 20.0]), system)
    >>> axes.shape
    (4, 3)
    """
    import matplotlib.pyplot as plt

    if not isinstance(response, HarmonicResponse):
        raise ModelTypeError(f"response = {response!r}: must be a HarmonicResponse")
    names = [m.name for m in system.mounts]
    mounts = names if mounts is None else list(mounts)
    unknown = [m for m in mounts if m not in names]
    if unknown:
        raise ModelError(f"mounts {unknown}: unknown; the system has {names}")
    if figure is None:
        figure = plt.figure(figsize=(11, 2.6 * len(mounts)), layout="constrained")
    axes = figure.subplots(len(mounts), 3, squeeze=False)
    for row, name in enumerate(mounts):
        for col, axis in enumerate(AXES):
            ax = axes[row, col]
            output = f"F_{name}_{axis}"
            if output in response.outputs:
                _log_plot(ax, response.frequency_hz, np.abs(response[output]))
            else:
                ax.text(0.5, 0.5, "no element", ha="center", va="center",
                        transform=ax.transAxes)
            ax.set_title(f"{name}, local {axis}")
            ax.set_ylabel("|F_T| [N]")
            ax.grid(True, which="both", alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("frequency [Hz]")
    return figure, axes
