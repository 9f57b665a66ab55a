"""The one scaffold every plot function draws on: its axes, its title, its labels.

Private to `pt_active_mount.presentation`.  A plot function asks `canvas` for the
axes of its layout: the caller's ``ax=`` (checked to be that layout, as
python-control's ``_process_ax_keyword`` does), axes in the caller's
``figure=``, or a new figure; it draws; `Canvas.finish` applies ``title=`` and
``label=`` and returns the `control.ControlPlot`.  Inside `offscreen` (the
report) new figures are drawn on their own Agg canvases: pyplot, and the
caller's backend, are left alone.
"""

from __future__ import annotations

import contextlib
import contextvars

import control
import numpy as np

from ..errors import ModelError, ModelTypeError

_OFFSCREEN = contextvars.ContextVar("offscreen", default=False)


@contextlib.contextmanager
def offscreen():
    """New figures inside this block are Agg figures outside pyplot (nothing shown, nothing
    switched); the caller closes nothing."""
    token = _OFFSCREEN.set(True)
    try:
        yield
    finally:
        _OFFSCREEN.reset(token)


def new_figure(figsize):
    """A new figure: pyplot's (the user's backend), or an Agg one inside `offscreen`."""
    if _OFFSCREEN.get():
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
        figure = Figure(figsize=figsize)
        FigureCanvasAgg(figure)
        return figure
    import matplotlib.pyplot as plt
    return plt.figure(figsize=figsize)


def control_plot(figure, axes, legend=None) -> control.ControlPlot:
    """A figure and its axes as python-control's `control.ControlPlot` (lines per axes)."""
    grid = np.atleast_2d(np.asarray(axes, dtype=object))
    lines = np.empty(grid.shape, dtype=object)
    for index, ax in np.ndenumerate(grid):
        lines[index] = list(ax.get_lines())
    return control.ControlPlot(lines, grid, figure, legend)


class Canvas:
    """The axes a plot draws on, and what the call asked of its title and labels."""

    def __init__(self, figure, axes, created: bool):
        self.figure, self.axes, self.created = figure, axes, created
        self._before = {id(ax): len(ax.get_lines()) for ax in axes.flat if ax is not None}

    def finish(self, title=None, label=None, default_title=None, legend=None):
        """Apply ``title`` (else ``default_title``) and ``label``; the `control.ControlPlot`.

        The title goes over the figure when the plot has several axes and made the
        figure, else over its first axes.  ``label`` names this call's lines in the
        legends (``"label: line"``, or ``label`` for an unnamed line), so that plots
        drawn on the same axes are told apart.
        """
        text = default_title if title is None else title
        if text is not None:
            if self.axes.size > 1 and self.created:
                self.figure.suptitle(text)
            else:
                self.axes.flat[0].set_title(text, y=1.0, pad=4)
        if label is not None:
            if not isinstance(label, str):
                raise ModelTypeError(f"label = {label!r:.80}: must be a string")
            for ax in self.axes.flat:
                lines = ax.get_lines()[self._before.get(id(ax), 0):]
                for line in lines:
                    own = line.get_label()
                    line.set_label(label if own.startswith("_") else f"{label}: {own}")
                if lines and (ax.get_legend() is not None or ax is self.axes.flat[0]):
                    ax.legend(fontsize=8)
        return control_plot(self.figure, self.axes, legend)


def canvas(ax, figure, shape, figsize, name: str, projection=None, **subplots) -> Canvas:
    """The axes of a plot of ``shape`` (rows, columns): ``ax``, axes in ``figure``, or new.

    Parameters
    ----------
    ax : matplotlib.axes.Axes or array of them, optional
        The caller's axes: as many as ``shape`` holds (any nesting), 3-D where
        ``projection="3d"``.
    figure : matplotlib.figure.Figure, optional
        A figure to draw into (not with ``ax``).
    shape : (int, int)
    figsize : (float, float)
        Of a new figure, inches.
    name : str
        The plot function, for messages.
    """
    rows, columns = shape
    if ax is not None:
        if figure is not None:
            raise ModelError(f"{name}: give ax or figure, not both")
        grid = np.asarray(ax, dtype=object).reshape(-1)
        from matplotlib.axes import Axes
        if not all(isinstance(a, Axes) for a in grid):
            raise ModelTypeError(f"{name}: ax = {ax!r:.80}: must be matplotlib Axes")
        if grid.size != rows * columns:
            raise ModelError(f"{name}: ax holds {grid.size} axes; this plot draws on "
                             f"{rows} x {columns} = {rows * columns}")
        if projection == "3d" and not all(a.name == "3d" for a in grid):
            raise ModelError(f"{name}: ax must be 3-D axes (projection='3d')")
        return Canvas(grid[0].figure, grid.reshape(rows, columns), created=False)
    figure = new_figure(figsize) if figure is None else figure
    kw = {"subplot_kw": {"projection": projection}} if projection else {}
    axes = figure.subplots(rows, columns, squeeze=False, **kw, **subplots)
    return Canvas(figure, axes, created=True)
