"""Mode shapes you can see: the powertrain drawn in 3-D, undeformed and deformed.

The body is drawn as the uniform box with the same mass and principal
moments of inertia as the powertrain (its *equivalent box*), centred on the CG
and aligned with the principal axes of inertia; the mounts are drawn at their
locations with their principal axes.  Works headless; animations are written
as GIF with matplotlib's own Pillow writer (no external programs).
"""

from __future__ import annotations

import itertools
import pathlib

import numpy as np

from ..analyses.decoupling import elastic_roll_axis, torque_roll_axis
from ..analyses.modes import Mode, complex_modes
from ..errors import ModelError, ModelTypeError
from ..model.kinematics import point_displacement_matrix
from ..model.system import require_system
from ._figures import Canvas, canvas, new_figure

__all__ = [ "plot_mode_shape", "plot_mode_sheet", "animate_mode", "plot_axes"]

_EDGES = [(i, j) for i, j in itertools.combinations(range(8), 2)
          if bin(i ^ j).count("1") == 1]


def _box_corners(body) -> np.ndarray:
    edges, axes = body.equivalent_box()
    signs = np.array(list(itertools.product((-0.5, 0.5), repeat=3)))
    return (signs * edges) @ axes.T  # (8, 3) global coordinates from the CG


def _mode(system, mode) -> Mode:
    if isinstance(mode, Mode):
        return mode
    modes = complex_modes(system)
    if isinstance(mode, bool) or not isinstance(mode, (int, np.integer)):
        raise ModelTypeError(f"mode = {mode!r}: must be a Mode or a mode index")
    if not 0 <= mode < len(modes):
        raise ModelError(f"mode = {mode}: the system has modes 0..{len(modes) - 1}")
    return modes[mode]


def _real_shape(mode: Mode) -> np.ndarray:
    """The body motion of the mode at the instant of its largest component (real, 6)."""
    return np.real(mode.shape[:6])


def deformed_points(system, mode, points, scale=None):
    """Points moved by a mode, scaled so the largest box/mount displacement is 15 % of the box.

    Returns ``(moved points, scale)``.
    """
    require_system(system)
    shape = _real_shape(mode)
    corners = _box_corners(system.body)
    reference = np.vstack([corners] + [m.location for m in system.mounts])
    motion = np.array([point_displacement_matrix(p) @ shape for p in reference])
    if scale is None:
        largest = np.linalg.norm(motion, axis=1).max()   # the longest displacement vector
        size = system.body.equivalent_box()[0].max()
        scale = 0.15 * size / largest if largest > 0 else 1.0
    moved = np.array([p + scale * (point_displacement_matrix(p) @ shape)
                      for p in np.atleast_2d(points)])
    return moved, scale


def out_of_phase(mode: Mode) -> float:
    """The share of a complex mode's body motion a drawn instant leaves out: ``|Im u| / |u|``
    (the shape scaled so its largest component is real; 0 for a real or proportional mode)."""
    u = np.asarray(mode.shape[:6])
    return float(np.linalg.norm(u.imag) / max(np.linalg.norm(u), 1e-300))


def _title(mode: Mode, index=None) -> str:
    number = f"#{index + 1}: " if index is not None else ""
    # a drawing is one instant: say how much of a complex mode it leaves to the animation
    share = out_of_phase(mode)
    complex_part = f", {100 * share:.0f} % out of phase" if share >= 0.005 else ""
    return (f"{number}{mode.frequency_hz:.2f} Hz, zeta {100 * mode.damping_ratio:.2f} %, "
            f"{mode.kind} {','.join(mode.dominant)}{complex_part}")


def _element_glyphs(system, length) -> np.ndarray:
    """One segment per element, centred on its mount and along the element's own axis
    (global frame): a torque rod is drawn along its rod, not as a vertical mount."""
    segments = [(mount.location - 0.5 * length * mount.rotation[:, k],
                 mount.location + 0.5 * length * mount.rotation[:, k])
                for mount in system.mounts for k, element in enumerate(mount.elements)
                if element is not None]
    return np.array(segments)


def _draw_mounts(ax, system, length):
    """Each mount at its location, a segment along each of its elements' axes (``length`` m),
    rods marked apart (`_name_mounts` writes their names once the layout is final)."""
    locations = np.array([m.location for m in system.mounts])
    rods = np.array([m.is_rod for m in system.mounts])
    # markers as lines without a line: a 3-D scatter depth-sorts its points at every draw
    for chosen, marker, label in ((~rods, "^", "mount"), (rods, "s", "torque rod")):
        if chosen.any():
            ax.plot(*locations[chosen].T, color="tab:red", marker=marker, markersize=6,
                    linestyle="none", label=label)
    segments = _element_glyphs(system, length)
    path = np.concatenate([segments, np.full((len(segments), 1, 3), np.nan)], axis=1)
    ax.plot(*path.reshape(-1, 3).T, color="tab:red", linewidth=1.2, label="element axes")
    return locations


def _name_mounts(ax, system, fontsize: float = 7.0):
    """Each mount's name beside it on the drawing, none over another.

    The names are placed on the projected (2-D) picture: a name starts 12 points
    from its mount, away from the projected CG, and moves down a line until its
    box clears the names placed before it.  Call once the figure's layout is final.
    """
    from mpl_toolkits.mplot3d import proj3d

    figure = ax.figure
    points_per_pixel = 72.0 / figure.dpi
    placed = []                                           # boxes (x0, y0, x1, y1), points
    centre = np.array(ax.transData.transform(proj3d.proj_transform(0, 0, 0, ax.get_proj())[:2]))
    height = 1.3 * fontsize
    for mount in system.mounts:
        x, y, _ = proj3d.proj_transform(*mount.location, ax.get_proj())
        anchor = np.array(ax.transData.transform((x, y)))
        away = anchor - centre
        away = away / np.linalg.norm(away) if np.linalg.norm(away) > 0 else np.array([1.0, 0])
        offset = 12.0 * away                               # points
        width = 0.62 * fontsize * len(mount.name)
        here = anchor * points_per_pixel + offset
        for _ in range(40):
            box = (here[0] - width / 2, here[1] - height / 2, here[0] + width / 2,
                   here[1] + height / 2)
            if all(box[2] <= b[0] or box[0] >= b[2] or box[3] <= b[1] or box[1] >= b[3]
                   for b in placed):
                break
            here = here + np.array([0.0, -height if away[1] <= 0 else height])
        placed.append(box)
        ax.annotate(mount.name, (x, y), xytext=here - anchor * points_per_pixel,
                    textcoords="offset points", fontsize=fontsize, ha="center", va="center",
                    annotation_clip=False)


def _draw(ax, system, mode, scale, index=None):
    corners = _box_corners(system.body)
    moved, scale = deformed_points(system, mode, corners, scale)
    # the twelve edges as one polyline each (NaN breaks it): two artists, not 24
    edges = np.array(_EDGES)
    for points, style in ((corners, dict(color="0.6", linestyle="--", linewidth=0.8,
                                         label="at rest (equivalent box)")),
                          (moved, dict(color="tab:blue", linewidth=1.5,
                                       label="moved by the mode"))):
        path = np.concatenate([points[edges], np.full((len(edges), 1, 3), np.nan)], axis=1)
        ax.plot(*path.reshape(-1, 3).T, **style)
    locations = np.array([m.location for m in system.mounts])
    moved_mounts, _ = deformed_points(system, mode, locations, scale)
    _draw_mounts(ax, system, 0.25 * system.body.equivalent_box()[0].max())
    ax.plot(*moved_mounts.T, color="tab:orange", marker="o", markersize=4, linestyle="none",
            label="mount points, moved")
    ax.plot([0.0], [0.0], [0.0], color="k", marker="o", markersize=4.5, linestyle="none",
            label="CG")
    span = np.abs(np.vstack([corners, moved, locations])).max() * 1.1
    ax.set_xlim(-span, span)
    ax.set_ylim(-span, span)
    ax.set_zlim(-span, span)
    ax.set_xlabel("X [m]")
    ax.set_ylabel("Y [m]")
    ax.set_zlabel("Z [m]")
    ax.set_title(_title(mode, index), fontsize=8, y=1.0, pad=2)
    return scale


def plot_mode_shape(system, mode=0, scale=None, figure=None, *, ax=None, title=None,
                    label=None):
    """One mode in 3-D: the equivalent box and the mounts, undeformed (dashed) and moved.

    Parameters
    ----------
    system : MountingSystem
    mode : Mode or int
        A mode of ``complex_modes(system)`` (or of ``real_modes()``) or its index.
    scale : float, optional
        Displacement magnification; default so the largest displacement of the
        box corners and mounts is 15 % of the box.
    figure : matplotlib.figure.Figure, optional
        Draw into this figure (default: a new one).
    ax : matplotlib.axes.Axes, optional
        Draw on these 3-D axes (``projection="3d"``; checked) instead of a new figure.
    title : str, optional
        The plot's title (default: frequency, damping, kind, dominant DOFs).
    label : str, optional
        Names this call's lines in the legend, so that plots drawn on the same
        axes are told apart.

    Returns
    -------
    control.ControlPlot
        ``figure``, ``axes`` (at least 2-D) and ``lines``.

    See Also
    --------
    plot_mode_sheet : every mode
    animate_mode : a mode animated
    complex_modes : the modes

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import pt_active_mount as pam
    >>> cplt = pam.plot_mode_shape(pam.example("park-singh-active"), 5)
    >>> cplt.axes[0, 0].get_title()
    '28.79 Hz, zeta 0.84 %, body rx, 1 % out of phase'
    """
    require_system(system)
    mode = _mode(system, mode)
    drawn = canvas(ax, figure, (1, 1), (6, 6), "plot_mode_shape", projection="3d")
    ax = drawn.axes[0, 0]
    _draw(ax, system, mode, scale)
    if title is not None:
        ax.set_title(title, fontsize=8, y=1.0, pad=2)
    ax.legend(fontsize=7, loc="upper left")
    _name_mounts(ax, system)
    return drawn.finish(None, label)


def plot_mode_sheet(system, modes=None, figure=None, *, ax=None, title=None, label=None):
    """All modes on one sheet, each titled with frequency, damping, kind and dominant DOFs.

    Parameters
    ----------
    system : MountingSystem
        The mounting system.
    modes : ModeSet, optional
        Default ``complex_modes(system)``.
    figure : matplotlib.figure.Figure, optional
        Draw into this figure (default: a new one).
    ax : matplotlib.axes.Axes or sequence of Axes, optional
        Draw on these 3-D axes, one per mode (``projection="3d"``; checked) instead of a new figure.
    title : str, optional
        The plot's title (default: the system and the eigensolution).
    label : str, optional
        Names this call's lines in the legend, so that plots drawn on the same
        axes are told apart.

    Returns
    -------
    control.ControlPlot
        ``figure``, ``axes`` (list of 3-D Axes; at least 2-D) and ``lines``.

    See Also
    --------
    plot_mode_shape : one mode
    complex_modes : the modes

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import pt_active_mount as pam
    >>> cplt = pam.plot_mode_sheet(pam.example("park-singh-passive"))
    >>> cplt.axes.size
    6
    """
    require_system(system)
    modes = complex_modes(system) if modes is None else modes
    columns = min(4, len(modes))
    rows = -(-len(modes) // columns)
    if ax is not None:              # the caller's 3-D axes, one per mode
        drawn = canvas(ax, None, (1, len(modes)), (0, 0), "plot_mode_sheet", projection="3d")
    else:
        figure = new_figure((3.6 * columns, 3.6 * rows)) if figure is None else figure
        panels = [figure.add_subplot(rows, columns, k + 1, projection="3d")
                  for k in range(len(modes))]
        drawn = Canvas(figure, np.array(panels, dtype=object)[None, :], created=True)
    figure, axes = drawn.figure, list(drawn.axes.flat)
    for index, (panel, mode) in enumerate(zip(axes, modes)):
        _draw(panel, system, mode, None, index)
        # a sheet shows shapes, not coordinates: no ticks, and the axis names close in
        for axis in (panel.xaxis, panel.yaxis, panel.zaxis):
            axis.set_ticks([])
            axis.labelpad = -12
    box = system.body.equivalent_box()[0]
    # a mode's amplitude is arbitrary: each is drawn to the same largest displacement
    heading = f"{system.name}: mode shapes ({modes.method} eigensolution)" if title is None \
        else title
    figure.suptitle(f"{heading}\nscale: each mode drawn with its largest box or mount "
                    f"displacement {0.15e3 * box.max():.0f} mm (15 % of the "
                    f"{1e3 * box.max():.0f} mm box); mount names in #1", fontsize=10)
    if drawn.created:
        figure.subplots_adjust(left=0.01, right=0.99, bottom=0.06, top=0.88, wspace=0.02,
                               hspace=0.18)
    _name_mounts(axes[0], system)
    result = drawn.finish(None, label)
    # one legend of the glyphs for the sheet (after the labels are final)
    handles, names = axes[0].get_legend_handles_labels()
    if axes[0].get_legend() is not None:
        axes[0].get_legend().remove()
    figure.legend(handles, names, loc="lower center", ncol=len(names), fontsize=8,
                  frameon=False)
    return result


def animate_mode(system, mode, path, frames: int = 24, fps: int = 12, scale=None):
    """Write a GIF of one mode oscillating (matplotlib's Pillow writer).

    Parameters
    ----------
    system : MountingSystem
        The mounting system.
    path : str or os.PathLike
        The ``.gif`` file to write.
    frames : int
        Frames per period (>= 4).
    mode : Mode or int
        The mode, or its index in `complex_modes`.
    fps : int
        Frames per second of the GIF.
    scale : float, optional
        Drawing scale of the motion (default: a readable size).

    Returns
    -------
    pathlib.Path

    See Also
    --------
    plot_mode_shape : one mode, still

    Examples
    --------
    >>> import tempfile, pathlib, matplotlib
    >>> matplotlib.use("Agg")
    >>> import pt_active_mount as pam
    >>> path = pam.animate_mode(pam.example("park-singh-passive"), 2,
    ...                         pathlib.Path(tempfile.mkdtemp()) / "bounce.gif", frames=4)
    >>> path.suffix
    '.gif'
    """
    require_system(system)

    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation, PillowWriter

    mode = _mode(system, mode)
    if isinstance(frames, bool) or not isinstance(frames, (int, np.integer)) or frames < 4:
        raise ModelError(f"frames = {frames!r}: must be a whole number >= 4")
    path = pathlib.Path(path)
    if path.suffix.lower() != ".gif":
        raise ModelError(f"path = {str(path)!r}: animations are written as .gif")
    _, scale = deformed_points(system, mode, np.zeros((1, 3)), scale)
    figure = plt.figure(figsize=(5, 5))
    ax = figure.add_subplot(projection="3d")

    def frame(k):
        ax.clear()
        phase = np.exp(2j * np.pi * k / frames)
        _draw(ax, system, Mode(**{**mode.__dict__, "shape": mode.shape * phase}), scale)

    animation = FuncAnimation(figure, frame, frames=frames)
    try:
        animation.save(path, writer=PillowWriter(fps=fps))
    finally:
        plt.close(figure)
    return path


def plot_axes(system, figure=None, *, ax=None, title=None, label=None):
    """The powertrain's equivalent box, the crank axis, the TRA, the elastic roll axis and mounts.

    Parameters
    ----------
    system : MountingSystem
        The mounting system.
    figure : matplotlib.figure.Figure, optional
        Draw into this figure (default: a new one).
    ax : matplotlib.axes.Axes, optional
        Draw on these 3-D axes (``projection="3d"``; checked) instead of a new figure.
    title : str, optional
        The plot's title (default: the TRA's and the elastic axis's angles).
    label : str, optional
        Names this call's lines in the legend, so that plots drawn on the same
        axes are told apart.

    Returns
    -------
    control.ControlPlot
        ``figure``, ``axes`` (at least 2-D) and ``lines``.

    See Also
    --------
    torque_roll_axis : the TRA drawn
    elastic_roll_axis : the elastic roll axis drawn

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import pt_active_mount as pam
    >>> cplt = pam.plot_axes(pam.example("park-singh-coupled"))
    >>> [line.get_label() for line in cplt.axes[0, 0].get_lines()][:3]
    ['crank axis', 'torque roll axis', 'elastic roll axis']
    """
    require_system(system)
    drawn = canvas(ax, figure, (1, 1), (6.5, 6), "plot_axes", projection="3d")
    figure, ax = drawn.figure, drawn.axes[0, 0]
    corners = _box_corners(system.body)
    length = np.abs(corners).max() * 1.4
    lines = [("crank axis", np.zeros(3), np.array(system.crank_axis), "k", ":"),
             ("torque roll axis", np.zeros(3), torque_roll_axis(system).direction, "tab:green",
              "-")]
    elastic = elastic_roll_axis(system)
    lines.append(("elastic roll axis", elastic.point, elastic.direction, "tab:purple", "--"))
    for name, point, direction, color, style in lines:
        ends = np.array([point - length * direction, point + length * direction])
        ax.plot(*ends.T, color=color, linestyle=style, linewidth=1.8, label=name)
    for i, j in _EDGES:
        ax.plot(*zip(corners[i], corners[j]), color="0.6", linewidth=0.8)
    locations = _draw_mounts(ax, system, 0.25 * length)
    span = max(length, np.abs(locations).max() * 1.2)
    for setter in (ax.set_xlim, ax.set_ylim, ax.set_zlim):
        setter(-span, span)
    ax.set_xlabel("X [m]")
    ax.set_ylabel("Y [m]")
    ax.set_zlabel("Z [m]")
    heading = (f"{system.name}: TRA {torque_roll_axis(system).angle_deg:.2f} deg from the "
               f"crank axis, elastic axis {elastic.angle_deg:.2f} deg from the TRA")
    if drawn.created:   # its own figure: the title over it, clear of the legend
        figure.suptitle(heading if title is None else title, fontsize=9)
    else:
        ax.set_title(heading if title is None else title, fontsize=9, y=1.0, pad=4)
    ax.legend(fontsize=7, loc="upper right")
    _name_mounts(ax, system)
    return drawn.finish(None, label)
