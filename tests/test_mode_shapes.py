"""Mode-shape pictures: headless, with the system's geometry."""


import dataclasses

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from conftest import expect_error  # noqa: E402

import pt_active_mount as pam
from pt_active_mount.presentation.mode_shapes import deformed_points  # noqa: E402

pytestmark = pytest.mark.usefixtures("close_figures")


def test_equivalent_box_has_the_body_inertia():
    body = pam.RigidBody(80.0, [[2.0, -0.2, 0.1], [-0.2, 3.0, 0.0], [0.1, 0.0, 3.5]])
    edges, axes = body.equivalent_box()
    a, b, c = edges
    box = np.diag([b * b + c * c, a * a + c * c, a * a + b * b]) * 80.0 / 12.0
    np.testing.assert_allclose(axes @ box @ axes.T, body.inertia_tensor, atol=1e-12)


def test_mode_picture_geometry_matches_the_system():
    system = pam.example("park-singh-active")
    ax = pam.plot_mode_shape(system, 5).axes[0, 0]
    mounts = np.array([m.location for m in system.mounts])
    offsets = [np.array(line.get_data_3d()).T for line in ax.get_lines()
               if line.get_linestyle() == "None"]
    assert any(o.shape == mounts.shape and np.allclose(o, mounts) for o in offsets)
    assert any(o.shape == (1, 3) and np.allclose(o, 0.0) for o in offsets)  # the CG
    moved, scale = deformed_points(system, pam.complex_modes(system)[5], mounts)
    shape = np.real(pam.complex_modes(system)[5].shape)
    expected = mounts + scale * (shape[:3] + np.cross(shape[3:], mounts))
    np.testing.assert_allclose(moved, expected)
    assert any(o.shape == mounts.shape and np.allclose(o, moved) for o in offsets)
    assert ax.get_title().startswith("28.79 Hz")


def test_mode_sheet_and_real_modes():
    system = pam.example("park-singh-decoupled")
    plot = pam.plot_mode_sheet(system)
    axes = plot.axes.ravel()
    assert len(axes) == len(pam.complex_modes(system)) == 8
    assert axes[0].get_title().startswith("#1: ")
    plot = pam.plot_mode_sheet(system, pam.real_modes(system))
    axes = plot.axes.ravel()
    assert len(axes) == 6


def test_animation_writes_a_gif(tmp_path):
    path = pam.animate_mode(pam.example("park-singh-passive"), 2, tmp_path / "bounce.gif",
                            frames=6)
    assert path.read_bytes()[:6] in (b"GIF89a", b"GIF87a")


@pytest.mark.parametrize("call, message", [
    (lambda s, p: pam.plot_mode_shape(s, 9), "mode = 9: the system has modes 0..6"),
    (lambda s, p: pam.plot_mode_shape(s, "rx"), "must be a Mode or a mode index"),
    (lambda s, p: pam.animate_mode(s, 0, p / "a.mp4"), "animations are written as .gif"),
    (lambda s, p: pam.animate_mode(s, 0, p / "a.gif", frames=2), "frames = 2"),
])
def test_bad_picture_requests(call, message, tmp_path):
    with expect_error(message):
        call(pam.example("park-singh-active"), tmp_path)


def test_a_drawn_instant_says_how_much_of_a_complex_mode_it_leaves_out():
    from pt_active_mount.presentation.mode_shapes import out_of_phase
    system = pam.example("park-singh-active")
    mode = pam.complex_modes(system)[0]
    shape = np.zeros_like(mode.shape)
    shape[:2] = [1.0, 0.5j]                           # |Im u| / |u| = 0.5 / sqrt(1.25)
    odd = dataclasses.replace(mode, shape=shape)
    np.testing.assert_allclose(out_of_phase(odd), 0.5 / np.sqrt(1.25), rtol=1e-12)
    cplt = pam.plot_mode_shape(system, odd)
    assert cplt.axes[0, 0].get_title().endswith("45 % out of phase")
    real = pam.real_modes(system)[0]
    assert out_of_phase(real) == 0.0
    assert "out of phase" not in pam.plot_mode_shape(system, real).axes[0, 0].get_title()


def test_the_sheet_has_a_legend_a_stated_scale_and_glyphs_along_each_element():
    system = pam.example("transverse-rod")
    plot = pam.plot_mode_sheet(system)
    labels = [t.get_text() for t in plot.figure.legends[0].texts]
    assert labels == ["at rest (equivalent box)", "moved by the mode", "mount", "torque rod",
                      "element axes", "mount points, moved", "CG"]
    edges, frame = system.body.equivalent_box()
    box = edges.max()
    assert f"largest box or mount displacement {150 * box:.0f} mm (15 % of the " \
        f"{1e3 * box:.0f} mm box)" in plot.figure._suptitle.get_text()
    # the moved points really are 15 % of the box away at most, in every panel
    for mode in pam.complex_modes(system):
        signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
        points = np.vstack([(0.5 * signs * edges) @ frame.T, [m.location for m in system.mounts]])
        moved, _ = deformed_points(system, mode, points)
        np.testing.assert_allclose(np.linalg.norm(moved - points, axis=1).max(), 0.15 * box,
                                   rtol=1e-12)
    # each element a segment along its own axis: the rod's along global X, not vertical
    ax = plot.axes.ravel()[0]
    [glyphs] = [line for line in ax.get_lines() if line.get_label() == "element axes"]
    segments = np.array(glyphs.get_data_3d()).T.reshape(-1, 3, 3)[:, :2]
    directions = segments[:, 1] - segments[:, 0]
    directions /= np.linalg.norm(directions, axis=1)[:, None]
    rod = system.mounts[2]
    assert rod.is_rod and len(segments) == 3 + 3 + 1
    np.testing.assert_allclose(segments[-1].mean(axis=0), rod.location, atol=1e-12)
    np.testing.assert_allclose(np.abs(directions[-1]), [1.0, 0.0, 0.0], atol=1e-12)
    markers = {line.get_label(): line.get_marker() for line in ax.get_lines()}
    assert markers["torque rod"] == "s" and markers["mount"] == "^"
    # mount names once, on the first panel, none over another as the renderer draws them
    assert sorted(t.get_text() for t in ax.texts) == ["engine", "gearbox", "rod"]
    assert all(not other.texts for other in plot.axes.ravel()[1:])
    renderer = plot.figure.canvas.get_renderer()
    boxes = [t.get_window_extent(renderer) for t in ax.texts]
    assert not any(a.overlaps(b) for i, a in enumerate(boxes) for b in boxes[i + 1:])


@pytest.mark.parametrize("name", ["park-singh-active", "park-singh-coupled", "transverse-rod"])
def test_mount_names_never_overlap(name):
    system = pam.example(name)
    for cplt in (pam.plot_mode_shape(system, 0), pam.plot_axes(system)):
        ax = cplt.axes[0, 0]
        renderer = cplt.figure.canvas.get_renderer()
        boxes = [t.get_window_extent(renderer) for t in ax.texts]
        assert len(boxes) == len(system.mounts)
        assert not any(a.overlaps(b) for i, a in enumerate(boxes) for b in boxes[i + 1:])
