"""Figures are produced headless, with the data and labels they claim."""


import re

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


@pytest.mark.parametrize("low, high", [(2e-3, 4e-3), (1e-7, 1e-2), (3.0, 4.0e4), (1e-13, 1e-12)])
def test_log_axes_label_the_same_ticks_as_matplotlib_in_plain_text(low, high):
    import matplotlib.pyplot as plt

    from pt_active_mount.presentation.plots import _log_y

    figure, (plain, reference) = plt.subplots(1, 2)
    for ax in (plain, reference):
        ax.plot([1.0, 2.0], [low, high])
    _log_y(plain)
    reference.set_yscale("log")
    figure.canvas.draw()
    superscripts = str.maketrans("⁻⁰¹²³⁴⁵⁶⁷⁸⁹×", "-0123456789*")
    for minor in (False, True):
        ticks = plain.get_yticks(minor=minor)
        np.testing.assert_allclose(ticks, reference.get_yticks(minor=minor))
        texts = [t.get_text() for t in plain.get_yticklabels(minor=minor)]
        expected = [t.get_text() for t in reference.get_yticklabels(minor=minor)]
        assert not any("$" in t for t in texts)
        assert [bool(t) for t in texts] == [bool(t) for t in expected]
        for tick, text in zip(ticks, texts):
            if text:  # "2×10⁻³" -> 2*10**-3: the label is the tick's value
                parsed = re.fullmatch(r"(?:([\d.]+)\*)?10(-?\d+)?", text.translate(superscripts))
                assert parsed, text
                value = float(parsed[1] or 1.0) * 10.0 ** int(parsed[2] or 1)
                np.testing.assert_allclose(value, tick, rtol=1e-12)
    assert plain.get_yscale() == "log"


@pytest.mark.slow
def test_the_report_figures_need_no_mathtext(monkeypatch):
    """The mathtext parser costs ~0.2 s to build in each process that draws: none is drawn."""
    import matplotlib.mathtext

    from pt_active_mount.presentation.plots import figure_bytes

    def refuse(self, text, *args, **kwargs):
        raise AssertionError(f"mathtext drawn: {text!r}")

    monkeypatch.setattr(matplotlib.mathtext.MathTextParser, "parse", refuse)
    system = pam.example("park-singh-active")
    f = np.geomspace(1.0, 200.0, 60)
    response = pam.harmonic_response(system, f, torque=100.0)
    design = pam.design_actuator(system, [20.0, 40.0], torque=100.0, actuators=["m1"])
    for draw in (lambda: response.plot(), lambda: pam.plot_mount_forces(response, system),
                 design.plot, lambda: pam.decoupling_report(system).plot(),
                 lambda: pam.plot_mode_sheet(system), lambda: pam.plot_axes(system)):
        assert figure_bytes(draw().figure, dpi=40)[:4] == b"\x89PNG"


@pytest.mark.filterwarnings("ignore::pt_active_mount.PlausibilityWarning")
def test_the_design_figure_draws_reductions_in_db_and_flat_commands_flat():
    """The paper's example at a 1 mm stroke: held at the limit over 94 % of the band (the
    amplitude flat to round-off), a median reduction of a few dB and three cancellations."""
    design = pam.design_actuator(pam.example("park-singh-active"), np.linspace(1, 50, 491),
                                 stroke_limit=1e-3)
    cplt = pam.plot_design(design)
    amplitude, _, reduction = cplt.axes.ravel()
    cplt.figure.canvas.draw()
    # a saturated command: plain mm from 0, no offset text of round-off
    assert amplitude.yaxis.get_offset_text().get_text() == ""
    assert amplitude.get_ylim() == pytest.approx((0.0, 1.15))
    assert all("e" not in t.get_text() for t in amplitude.get_yticklabels())
    # the reduction in dB against a 0 dB line; cancellations clipped at REDUCTION_SHOWN_DB
    drawn = reduction.get_lines()[0].get_ydata()
    expected = np.minimum(design.reduction_db("rx"), pam.REDUCTION_SHOWN_DB)
    np.testing.assert_allclose(drawn, expected)
    assert any(np.all(np.asarray(line.get_ydata()) == 0.0) for line in reduction.get_lines())
    low, high = reduction.get_ylim()
    assert low < 0.0 < high <= pam.REDUCTION_SHOWN_DB + 2.0
    median = np.median(design.reduction_db("rx"))
    assert f"rx median {median:.1f} dB" in [t.get_text() for t in reduction.get_legend().texts]
    assert "cancellations: 29 of 491 frequencies" in reduction.get_title(loc="left")
    assert reduction.get_ylabel().startswith("reduction [dB]")
