"""Figures are produced headless, with the data and labels they claim."""


import matplotlib

matplotlib.use("Agg")

import control  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from conftest import expect_error  # noqa: E402

import pt_active_mount as pam

pytestmark = pytest.mark.usefixtures("close_figures")


def test_motion_grid_overlays_every_response_with_its_data():
    system = pam.example("park-singh-active")
    f = np.linspace(1.0, 50.0, 50)
    off = pam.harmonic_response(system, f)
    on = pam.harmonic_response(system, f, commands={"m1": (1.5e-3, 180.0)})
    plot = pam.plot_motions([off, on], labels=["X_A = 0", "X_A = 1.5 mm, 180 deg"], phase=True)
    assert isinstance(plot, control.ControlPlot) and plot.figure is plot.axes[0, 0].figure
    assert plot.lines[2, 0] == plot.axes[2, 0].get_lines()
    axes = plot.axes
    assert axes.shape == (4, 3)
    roll = axes[2, 0]  # rx magnitude row in the phase layout
    assert roll.get_title() == "(d) θx" and roll.get_yscale() == "log"
    lines = roll.get_lines()
    assert len(lines) == 2
    np.testing.assert_allclose(lines[1].get_ydata(), on.magnitude("rx"))
    np.testing.assert_allclose(axes[3, 0].get_lines()[0].get_ydata(), off.phase_deg("rx"))
    assert [t.get_text() for t in axes[0, 0].get_legend().get_texts()] == \
        ["X_A = 0", "X_A = 1.5 mm, 180 deg"]


def test_identically_zero_motion_is_said_not_log_plotted():
    response = pam.harmonic_response(pam.example("park-singh-decoupled"), [5.0, 10.0],
                                     method="direct")
    plot = pam.plot_motions(response)
    axes = plot.axes
    assert [t.get_text() for t in axes[0, 0].texts] == ["identically 0"]  # x under a roll torque


def test_mount_force_grid():
    system = pam.example("park-singh-active")
    response = pam.harmonic_response(system, [2.0, 20.0])
    plot = pam.plot_mount_forces(response, system, mounts=["m1", "m3"])
    axes = plot.axes
    assert axes.shape == (2, 3) and axes[0, 2].get_title() == "m1, local z"
    np.testing.assert_allclose(axes[0, 2].get_lines()[0].get_ydata(), response.magnitude("F_m1_z"))


@pytest.mark.parametrize("call, message", [
    (lambda r, s: pam.plot_motions([]), "give at least one response"),
    (lambda r, s: pam.plot_motions(["rx"]), "is not a HarmonicResponse"),
    (lambda r, s: pam.plot_motions([r], labels=["a", "b"]), "2 labels for 1 responses"),
    (lambda r, s: pam.plot_mount_forces(r, s, mounts=["m9"]), "mounts ['m9']: unknown"),
])
def test_bad_plot_requests(call, message):
    system = pam.example("park-singh-active")
    response = pam.harmonic_response(system, [5.0])
    with expect_error(message):
        call(response, system)


def test_a_line_that_is_zero_by_symmetry_says_so_in_the_legend():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    f = np.linspace(1.0, 50.0, 30)
    active = pam.harmonic_response(pam.example("park-singh-decoupled"), f,
                                   commands={"m1": (1.5e-3, 180.0)})
    passive = pam.harmonic_response(pam.example("park-singh-decoupled"), f)
    cplt = pam.plot_motions([active, passive], labels=["on", "off"])
    labels = [line.get_label() for line in cplt.axes[0, 2].get_lines()]  # the z panel
    assert labels == ["on", "off: 0 (by symmetry)"]
    plt.close(cplt.figure)
