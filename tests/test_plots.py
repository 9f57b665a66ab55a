"""Figures are produced headless, with the data and labels they claim."""


import re

import matplotlib

matplotlib.use("Agg")

import control  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from conftest import expect_error  # noqa: E402

import pt_active_mount as pam
from pt_active_mount.presentation.actuator_plots import _REDUCTION_SHOWN_DB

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
    plot = pam.plot_mount_forces(response, mounts=["m1", "m3"])
    axes = plot.axes
    assert axes.shape == (2, 3) and axes[0, 2].get_title() == "m1, local z"
    np.testing.assert_allclose(axes[0, 2].get_lines()[0].get_ydata(), response.magnitude("F_m1_z"))


@pytest.mark.parametrize("call, message", [
    (lambda r, s: pam.plot_motions([]), "give at least one response"),
    (lambda r, s: pam.plot_motions(["rx"]), "is not a HarmonicResponse"),
    (lambda r, s: pam.plot_motions([r], labels=["a", "b"]), "2 labels for 1 responses"),
    (lambda r, s: pam.plot_mount_forces(r, mounts=["m9"]), "mounts ['m9']: unknown"),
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

    from pt_active_mount.presentation._figures import _log_y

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

    from pt_active_mount.presentation._figures import _figure_bytes as figure_bytes

    def refuse(self, text, *args, **kwargs):
        raise AssertionError(f"mathtext drawn: {text!r}")

    monkeypatch.setattr(matplotlib.mathtext.MathTextParser, "parse", refuse)
    system = pam.example("park-singh-active")
    f = np.geomspace(1.0, 200.0, 60)
    response = pam.harmonic_response(system, f, torque=100.0)
    design = pam.design_actuator(system, [20.0, 40.0], torque=100.0, actuators=["m1"])
    for draw in (lambda: response.plot(), lambda: pam.plot_mount_forces(response),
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
    expected = np.minimum(design.reduction_db("rx"), _REDUCTION_SHOWN_DB)
    np.testing.assert_allclose(drawn, expected)
    assert any(np.all(np.asarray(line.get_ydata()) == 0.0) for line in reduction.get_lines())
    low, high = reduction.get_ylim()
    assert low < 0.0 < high <= _REDUCTION_SHOWN_DB + 2.0
    median = np.median(design.reduction_db("rx"))
    assert f"rx median {median:.1f} dB" in [t.get_text() for t in reduction.get_legend().texts]
    assert "cancellations: 29 of 491 frequencies" in reduction.get_title(loc="left")
    assert reduction.get_ylabel().startswith("reduction [dB]")


def _plot_cases():
    """Every plot function with arguments, the shape of its axes and whether they are 3-D."""
    import warnings
    active, passive = pam.example("park-singh-active"), pam.example("park-singh-passive")
    f = [5.0, 10.0, 20.0]
    t = np.linspace(0.0, 2.0, 20001)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        run = pam.fxlms(active, np.arange(0.0, 0.5, 5e-4), 1500.0, {2.0: (100.0, 0.0)})
    return {
        "plot_motions": (lambda: (pam.harmonic_response(active, f),), (2, 3), False),
        "plot_mount_forces": (lambda: (pam.harmonic_response(active, f),), (4, 3), False),
        "plot_design": (lambda: (pam.design_actuator(active, f),), (3, 1), False),
        "plot_phase_map": (lambda: (pam.phase_map(active, f, "m1", 1e-3),), (1, 1), False),
        "plot_time_response": (lambda: (pam.simulate(passive, t[:501] / 4,
                                                     torque=100 * np.sin(60 * t[:501] / 4)),),
                               (2, 3), False),
        "plot_acceleration_levels": (lambda: (pam.harmonic_response(passive, f), ["z", "y"]),
                                     (1, 2), False),
        "plot_rpm_order_map": (lambda: ([1000.0, 1500.0], [1.0, 2.0], np.ones((2, 2))), (1, 1),
                               False),
        "plot_order_track": (lambda: (pam.track_orders(t, np.cos(2 * pam.crank_angle(t, 1200.0)),
                                                       1200.0, [2.0], name="rx", unit="rad"),),
                             (1, 1), False),
        "plot_fxlms": (lambda: (run,), (1, 2), False),
        "plot_energy_matrix": (lambda: (pam.complex_modes(passive),), (1, 1), False),
        "plot_optimisation": (lambda: (pam.optimise_layout(pam.example("park-singh-coupled"),
                                                           {"m1.angles.x": (-30, 30)},
                                                           maxiter=2),), (1, 3), False),
        "plot_fit": (lambda: (pam.fit_dynamic_stiffness(pam.read_measurement(
            pam.sample_data("rubber")), (1, 0)),), (1, 2), False),
        "plot_static": (lambda: (pam.static_analysis(passive),), (2, 1), False),
        "plot_tolerance_study": (lambda: (pam.tolerance_study(
            pam.example("park-singh-decoupled"), 0.1, elements=["m1_z", "m2_z"],
            progress=False),), (1, 2), False),
        "plot_sweep": (lambda: (pam.sweep(passive, {"m1_z.k": np.linspace(2e5, 4e5, 5)}),),
                       (2, 1), False),
        "plot_path_contributions": (lambda: (pam.path_contributions(active.replace(
            receiver=pam.ModalReceiver([24.0], [0.02], {m: [[0.0], [0.0], [0.05]] for m in
                                                        ("m1", "m2", "m3", "m4")},
                                       points={"seat": [[0.0], [0.0], [0.06]]})),
            f, "b_seat_z"),), (1, 1), False),
        "plot_placement": (lambda: (pam.place_actuators(passive, [900.0, 3000.0]),), (1, 1),
                           False),
        "plot_mode_shape": (lambda: (passive, 2), (1, 1), True),
        "plot_mode_sheet": (lambda: (passive,), (1, 6), True),
        "plot_axes": (lambda: (passive,), (1, 1), True),
    }


PLOTS = _plot_cases()


def test_every_plot_function_is_in_the_composable_set():
    plots = {name for name in pam.__all__ if name.startswith("plot_")}
    assert plots == set(PLOTS)


@pytest.mark.parametrize("name", sorted(PLOTS))
def test_every_plot_draws_on_the_callers_axes_with_a_title_and_a_label(name):
    """``ax=`` (checked for its shape), ``title=`` and ``label=``, as python-control's plots:
    two calls on the same axes are told apart in the legend."""
    import matplotlib.pyplot as plt
    function = getattr(pam, name)
    build, shape, three_d = PLOTS[name]
    arguments = build()
    default = function(*arguments)
    assert isinstance(default, control.ControlPlot)
    assert default.axes.shape == (shape if name != "plot_acceleration_levels" else (1, 2))
    figure = plt.figure()
    axes = np.array([[figure.add_subplot(*shape, 1 + i * shape[1] + j,
                                         projection="3d" if three_d else None)
                      for j in range(shape[1])] for i in range(shape[0])], dtype=object)
    drawn = function(*arguments, ax=axes, title="my title", label="variant A")
    assert drawn.figure is figure and drawn.axes.size == axes.size
    assert all(a is b for a, b in zip(drawn.axes.flat, axes.flat))
    titles = [ax.get_title() for ax in axes.flat] + [figure._suptitle.get_text()
                                                     if figure._suptitle else ""]
    assert any("my title" in text for text in titles), titles
    lines = [line for ax in axes.flat for line in ax.get_lines()
             if not line.get_label().startswith("_")]
    if lines:   # images (the maps) have no lines to name
        assert all(line.get_label().startswith("variant A") for line in lines)
        legends = [ax.get_legend() for ax in axes.flat if ax.get_legend()] + figure.legends
        assert any(text.get_text().startswith("variant A")
                   for legend in legends for text in legend.texts)
    # a second call on the same axes keeps the first one's lines and names its own
    if lines and name not in ("plot_mode_sheet", "plot_mode_shape", "plot_axes"):
        function(*arguments, ax=axes, label="variant B")
        names = {line.get_label().split(":")[0] for ax in axes.flat for line in ax.get_lines()
                 if not line.get_label().startswith("_")}
        assert {"variant A", "variant B"} <= names
    # the wrong number of axes is refused, naming the layout
    wrong = [plt.figure().add_subplot(projection="3d" if three_d else None)
             for _ in range(axes.size + 1)]
    with pytest.raises(pam.ModelError, match=re.escape(
            f"{name}: ax holds {len(wrong)} axes; this plot draws on")):
        function(*arguments, ax=wrong)
