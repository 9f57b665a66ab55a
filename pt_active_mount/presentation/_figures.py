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
import io
import re

import control
import numpy as np
from matplotlib.scale import LogScale
from matplotlib.ticker import LogFormatterSciNotation, LogLocator, NullFormatter

from ..errors import ModelError, ModelTypeError
from ..io.files import output_path, write_atomic
from ..results import ZERO_TEXT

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
    >>> from pt_active_mount.presentation._figures import _figure_bytes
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
    >>> from pt_active_mount.presentation._figures import _save_figure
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
