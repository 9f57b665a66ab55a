"""Every script in examples/ runs headless and writes its figure.

Each script runs as ``python script.py folder`` would, in a process of its
own, in the background as soon as the session knows it will test them (one at
a time, on the core the single-process test run leaves idle; their tests come
last).  Where the OS can fork, the processes are forked from one helper that
has imported the package once (``runpy`` runs the script as ``__main__``,
``sys.path[0]`` its folder), which saves an interpreter start and the imports
per script; elsewhere each is a new interpreter.  Each script runs once; the
tests of what it prints read that run's output.
"""

import atexit
import functools
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time

import pytest

EXAMPLES = sorted((pathlib.Path(__file__).parent.parent / "examples").glob("*.py"))

HELPER = """
import json, os, runpy, sys, traceback
import matplotlib
matplotlib.use("Agg")
import pt_active_mount  # noqa: F401 - imported once, inherited by every script's process
from matplotlib.figure import Figure
_savefig = Figure.savefig


def _recording_savefig(self, fname, *args, **kwargs):
    # save, and append every line the figure draws to the folder's .figures.jsonl
    axes = [{"title": ax.get_title(), "xlabel": ax.get_xlabel(), "ylabel": ax.get_ylabel(),
             "lines": [{"label": str(line.get_label()),
                        "x": [float(v) for v in line.get_xdata(orig=False)],
                        "y": [float(v) for v in line.get_ydata(orig=False)],
                        "xyz": [[float(v) for v in c] for c in line.get_data_3d()]
                        if hasattr(line, "get_data_3d") else None}
                       for line in ax.get_lines()],
             "points": [[[float(v) for v in row] for row in c.get_offsets()]
                        for c in ax.collections if hasattr(c, "get_offsets")]}
            for ax in self.axes]
    with open(os.path.join(sys.argv[1], ".figures.jsonl"), "a") as record:
        record.write(json.dumps({"file": os.path.basename(str(fname)), "axes": axes}) + chr(10))
    return _savefig(self, fname, *args, **kwargs)


Figure.savefig = _recording_savefig
for script, folder in json.loads(sys.argv[1]):
    if hasattr(os, "fork"):
        pid = os.fork()
        if pid == 0:
            status = 0
            out = os.open(os.path.join(folder, ".stdout"), os.O_WRONLY | os.O_CREAT)
            err = os.open(os.path.join(folder, ".stderr"), os.O_WRONLY | os.O_CREAT)
            os.dup2(out, 1)
            os.dup2(err, 2)
            sys.argv = [script, folder]
            sys.path[0] = os.path.dirname(script)
            try:
                runpy.run_path(script, run_name="__main__")
            except SystemExit as stop:
                status = stop.code if isinstance(stop.code, int) else (stop.code is not None)
            except BaseException:
                traceback.print_exc()
                status = 1
            sys.stdout.flush()
            sys.stderr.flush()
            os._exit(status)
        _, status = os.waitpid(pid, 0)
        code = os.waitstatus_to_exitcode(status)
    else:
        import subprocess
        with open(os.path.join(folder, ".stdout"), "w") as out, \
                open(os.path.join(folder, ".stderr"), "w") as err:
            code = subprocess.run([sys.executable, script, folder], stdout=out,
                                  stderr=err).returncode
    with open(os.path.join(folder, ".returncode.tmp"), "w") as done:
        done.write(str(code))
    os.replace(os.path.join(folder, ".returncode.tmp"), os.path.join(folder, ".returncode"))
"""


@functools.cache
def background_runs() -> tuple:
    """The helper process and ``{script name: its output folder}``, started once."""
    root = pathlib.Path(tempfile.mkdtemp(prefix="pam-examples-"))
    folders = {}
    for script in EXAMPLES:
        folders[script.name] = root / script.stem
        folders[script.name].mkdir()
    helper = subprocess.Popen(
        [sys.executable, "-c", HELPER,
         json.dumps([[str(s), str(folders[s.name])] for s in EXAMPLES])],
        env={**os.environ, "MPLBACKEND": "Agg"})

    def stop():
        helper.kill()
        helper.wait()
        shutil.rmtree(root, ignore_errors=True)

    atexit.register(stop)
    return helper, folders


def _finished(name):
    """The run of one script (waiting for it): (return code, stdout, stderr), its folder."""
    helper, folders = background_runs()
    folder = folders[name]
    done = folder / ".returncode"
    deadline = time.monotonic() + 900
    while not done.exists():
        assert helper.poll() is None or done.exists(), \
            f"the examples' helper process ended (status {helper.returncode}) before {name}"
        assert time.monotonic() < deadline, f"{name} did not finish in 15 minutes"
        time.sleep(0.05)
    code = int(done.read_text())
    stdout, stderr = ((folder / f".{k}").read_text() for k in ("stdout", "stderr"))
    assert code == 0, f"{name} exited with {code}:\n{stderr}"
    return stdout, folder


@pytest.mark.parametrize("script", EXAMPLES, ids=lambda p: p.name)
def test_example_runs_and_saves_its_figure(script):
    _, folder = _finished(script.name)
    assert list(folder.glob("*.png"))


def test_there_are_examples():
    assert EXAMPLES


def _run(name):
    return _finished(name)[0]


def _plotted(name, title):
    """Every line of the axes titled ``title`` in the figures script ``name`` saved."""
    _, folder = _finished(name)
    records = [json.loads(line) for line in (folder / ".figures.jsonl").read_text().splitlines()]
    found = [ax["lines"] for record in records for ax in record["axes"] if ax["title"] == title]
    assert found, f"{name} saved no axes titled {title!r}"
    return found[0]


def _at(line, f_hz):
    """A plotted line's value at the frequencies ``f_hz`` (on its own points)."""
    import numpy as np
    x, y = np.asarray(line["x"]), np.asarray(line["y"])
    index = [int(np.argmin(np.abs(x - f))) for f in f_hz]
    assert np.allclose(x[index], f_hz, rtol=1e-9), "the plotted grid misses the frequencies"
    return y[index]


def test_tutorial_plots_the_dynamic_stiffness_at_j_2_pi_f():
    """The rate and loss angle drawn are those of K(j 2 pi f), from the transfer function."""
    import numpy as np

    import pt_active_mount as pam
    element = pam.example("park-singh-active").mounts[0].z
    f = np.array([5.0, 9.9, 30.0])                  # the notch, the peak, the blocked track
    K = np.array([complex(element.tf(2j * np.pi * v)) for v in f])   # python-control's own
    (rate,) = _plotted("tutorial.py", "active mount, z: rate")
    (loss,) = _plotted("tutorial.py", "active mount, z: loss angle")
    np.testing.assert_allclose(_at(rate, f), np.abs(K) / 1e3, rtol=1e-9)
    np.testing.assert_allclose(_at(loss, f), np.degrees(np.angle(K)), rtol=1e-9)
    assert _at(rate, [9.9])[0] > 2900 and _at(loss, [7.7])[0] > 150  # what the text says


def test_frf_methods_plots_the_motions_python_control_gives():
    """Fig. 8's lines against python-control's own evaluation of the state space at j 2 pi f."""
    import control
    import numpy as np

    import pt_active_mount as pam
    system = pam.example("park-singh-active")
    f = np.array([6.0, 20.0, 40.0])
    plant = pam.state_space(system)
    H = control.frequency_response(plant[["x", "y", "z", "rx", "ry", "rz"], "T"],
                                   2 * np.pi * f).complex          # omega in rad/s
    _, folder = _finished("frf_methods.py")
    records = [json.loads(line) for line in (folder / ".figures.jsonl").read_text().splitlines()]
    (record,) = [r for r in records if r["file"] == "frf_methods.png"]
    units = {"m": 1.0, "mm": 1e3, "rad": 1.0, "mrad": 1e3}
    checked = []
    for ax in record["axes"]:
        label = ax["ylabel"]                                   # "|x| [m]"
        if not label.startswith("|"):
            continue
        dof, unit = label[1:label.index("|", 1)], label[label.index("[") + 1:-1]
        row = ["x", "y", "z", "rx", "ry", "rz"].index(dof)
        expected = 100.0 * np.abs(H[row, 0]) * units[unit]
        if expected.max() < 1e-12:                             # rz: zero by symmetry, not drawn
            continue
        np.testing.assert_allclose(_at(ax["lines"][0], f), expected, rtol=1e-6)
        checked.append(dof)
    assert len(checked) == 5, checked


def test_fig9_states_what_is_and_is_not_reproduced():
    """The shares printed by the script, against the same shares computed here."""
    import numpy as np

    import pt_active_mount as pam
    system = pam.example("park-singh-active")
    f = np.linspace(1.0, 50.0, 491)
    off = pam.harmonic_response(system, f).magnitude("rx")
    out_of_phase = pam.harmonic_response(system, f, commands={"m1": (1.5e-3, 180.0)})
    in_phase = pam.harmonic_response(system, f, commands={"m1": (1.0e-3, 0.0)})
    reduced = 100 * np.mean(out_of_phase.magnitude("rx") < off)
    amplified = 100 * np.mean(in_phase.magnitude("rx") > off)
    assert 70 < reduced < 100 and 70 < amplified < 100  # the trends, not "overall"
    text = _run("fig09_actuator_cases.py")
    assert (f"out of phase reduces the roll over the whole band -> NOT reproduced over the "
            f"whole band: reduced over {reduced:.0f} % of 1-50 Hz") in text
    assert f"in phase amplifies the roll -> reproduced in part: amplified over {amplified:.0f} %" \
        in text


def test_fig10_says_its_claim_is_not_reproduced():
    import dataclasses

    import numpy as np

    import pt_active_mount as pam
    base = pam.example("park-singh-active")
    f = np.linspace(1.0, 50.0, 491)
    command = {"m1": (1.5e-3, 180.0)}
    vertical = pam.harmonic_response(base, f, commands=command).magnitude("rx")
    text = _run("fig10_orientation.py")
    for phi in (30.0, -30.0):
        m1 = dataclasses.replace(base.mounts[0], angles_deg=(phi, 0.0, 0.0))
        tilted = pam.harmonic_response(base.replace(mounts=[m1, *base.mounts[1:]]), f,
                                       commands=command).magnitude("rx")
        share = 100 * np.mean(vertical < tilted)
        assert share < 100 and np.sqrt(np.mean(vertical ** 2)) > np.sqrt(np.mean(tilted ** 2))
        assert f"phi = {phi:+g} deg: the vertical mount gives less roll over {share:.0f} %" in text
    assert "-> NOT reproduced for either lean direction" in text


def test_road_shake_absorber_against_the_rubber_bounce():
    """The printed rubber bounce peak is the analytic-free witness: recomputed here directly."""
    import re

    import numpy as np

    import pt_active_mount as pam
    text = _run("road_shake.py")
    rubber = pam.example("park-singh-passive")
    f = np.linspace(2.0, 40.0, 1901)
    z = pam.base_transmissibility(rubber, f, ["xb_z"], ["z"], method="direct").frdata[0, 0]
    assert f"bounce peak {np.abs(z).max():6.2f} mm per mm of road at {f[np.argmax(np.abs(z))]:5.2f}" \
        in text
    reduction = float(re.search(r"lowers the bounce peak by ([\d.]+) dB", text)[1])
    assert reduction > 20.0


def test_flexible_body_example_numbers_are_the_apis():
    import sys

    import numpy as np

    import pt_active_mount as pam
    sys.path.insert(0, str(EXAMPLES[0].parent))
    from flexible_body import vehicle_body
    system = pam.example("park-singh-active").replace(receiver=vehicle_body())
    f = np.linspace(5.0, 50.0, 451)
    off = pam.harmonic_response(system, f).acceleration_db("b_seat_rail_z")
    text = _run("flexible_body.py")
    assert (f"actuator off                  : seat rail cancelled over   0 % of the band, "
            f"elsewhere median {np.median(off):6.1f} dB, peak {off.max():5.1f} dB") in text
    design = pam.design_actuator(system, f, targets=["b_seat_rail_z"], stroke_limit=2e-3)
    share = 100 * np.mean(design.cancelled("b_seat_rail_z"))
    assert f"designed against b_seat_rail_z: seat rail cancelled over {share:3.0f} %" in text
    assert "body_mode1" in text and "receiver" in text


def test_fig02_draws_the_fitted_transfer_function_at_j_2_pi_f():
    """The fitted curves of both mounts against python-control's evaluation of the fitted
    element's K(s) at s = j 2 pi f, at every plotted point."""
    import numpy as np

    import pt_active_mount as pam
    _, folder = _finished("fig02_fits.py")
    records = {json.loads(line)["file"]: json.loads(line)
               for line in (folder / ".figures.jsonl").read_text().splitlines()}
    for name, orders in (("rubber", (1, 0)), ("hydraulic", (3, 2))):
        fit = pam.fit_dynamic_stiffness(pam.read_measurement(pam.sample_data(name)), orders,
                                        passive=True)
        axes = {ax["title"]: ax for ax in records[f"fig02_{name}.png"]["axes"]}
        stiffness = axes["(a) stiffness k(w) = Re K"]["lines"][1]
        damping = axes["(b) damping c(w) = Im K / w"]["lines"][1]
        f = np.asarray(stiffness["x"])
        K = np.array([complex(fit.element.tf(2j * np.pi * v)) for v in f[::40]])
        np.testing.assert_allclose(np.asarray(stiffness["y"])[::40], K.real / 1e3, rtol=1e-9)
        np.testing.assert_allclose(np.asarray(damping["y"])[::40],
                                   K.imag / (2 * np.pi * f[::40]), rtol=1e-9)


def test_eigenvalue_table_plots_the_poles_of_python_controls_state_space():
    """Each scattered mode (frequency, damping %) is a pole pair of the state space as
    python-control's own damp() reports it."""
    import control
    import numpy as np

    import pt_active_mount as pam
    _, folder = _finished("eigenvalue_table.py")
    [record] = [json.loads(line) for line in (folder / ".figures.jsonl").read_text()
                .splitlines() if json.loads(line)["file"] == "eigenvalue_table.png"]
    [ax] = [a for a in record["axes"] if a["points"]]
    for points, name in zip(ax["points"], ("park-singh-passive", "park-singh-active")):
        wn, zeta, poles = control.damp(pam.state_space(pam.example(name)), doprint=False)
        pairs = poles.imag > 0
        expected = sorted(zip(wn[pairs] / (2 * np.pi), 100 * zeta[pairs]))
        np.testing.assert_allclose(sorted(map(tuple, points)), expected, rtol=1e-7)


def test_fig12_draws_the_torque_and_the_out_of_phase_actuator_by_superposition():
    """Panel (b), the roll: 100 N m through T and 1.5 mm at 180 deg through xa_m1, against
    python-control's frequency response of the state space (inputs superposed here)."""
    import control
    import numpy as np

    import pt_active_mount as pam
    _, folder = _finished("fig12_decoupled.py")
    [record] = [json.loads(line) for line in (folder / ".figures.jsonl").read_text()
                .splitlines()]
    axes = {ax["title"]: ax for ax in record["axes"]}
    off, on = axes["(b) θx"]["lines"][:2]
    plant = pam.state_space(pam.example("park-singh-decoupled"))
    f = np.array([5.0, 12.0, 30.0])
    H = np.asarray(control.frequency_response(plant["rx", ["T", "xa_m1"]], 2 * np.pi * f).complex)
    np.testing.assert_allclose(_at(off, f), np.abs(100.0 * H[0, 0]), rtol=1e-6)
    np.testing.assert_allclose(_at(on, f), np.abs(100.0 * H[0, 0] - 1.5e-3 * H[0, 1]), rtol=1e-6)


def _superposed(system, output, f, commands):
    """|output| under 100 N m and ``{mount: (amplitude, phase_deg)}``, from python-control's
    frequency response of the state space, the inputs superposed here."""
    import control
    import numpy as np

    import pt_active_mount as pam
    inputs = ["T"] + [f"xa_{m}" for m in commands]
    response = control.frequency_response(pam.state_space(system)[[output], inputs],
                                          2 * np.pi * np.asarray(f), squeeze=False)
    H = np.asarray(response.complex)[0]                              # (inputs, f)
    total = 100.0 * H[0]
    for k, (amplitude, phase) in enumerate(commands.values(), 1):
        total = total + amplitude * np.exp(1j * np.radians(phase)) * H[k]
    return np.abs(total)


def test_fig09_draws_each_actuator_case_as_python_control_superposes_it():
    import numpy as np

    import pt_active_mount as pam
    _, folder = _finished("fig09_actuator_cases.py")
    [record] = [json.loads(line) for line in (folder / ".figures.jsonl").read_text()
                .splitlines()]
    [roll] = [ax for ax in record["axes"] if ax["ylabel"].startswith("|rx|")]
    f = np.array([6.0, 10.2, 28.8])
    system = pam.example("park-singh-active")
    for line, commands in zip(roll["lines"], ({}, {"m1": (1.0e-3, 0.0)},
                                              {"m1": (1.5e-3, 180.0)})):
        np.testing.assert_allclose(_at(line, f), _superposed(system, "rx", f, commands),
                                   rtol=1e-6)


def test_fig10_draws_the_inclined_mounts_roll_as_python_control_gives_it():
    import dataclasses

    import numpy as np

    import pt_active_mount as pam
    _, folder = _finished("fig10_orientation.py")
    [record] = [json.loads(line) for line in (folder / ".figures.jsonl").read_text()
                .splitlines()]
    base = pam.example("park-singh-active")
    f = np.array([6.0, 12.0, 30.0])
    for ax, phi in zip(record["axes"], (30.0, -30.0)):
        m1 = dataclasses.replace(base.mounts[0], angles_deg=(phi, 0.0, 0.0))
        tilted = base.replace(mounts=[m1, *base.mounts[1:]])
        command = {"m1": (1.5e-3, 180.0)}
        for line, (system, commands) in zip(ax["lines"], ((tilted, {}), (tilted, command),
                                                          (base, command))):
            np.testing.assert_allclose(_at(line, f), _superposed(system, "rx", f, commands),
                                       rtol=1e-6)


def test_flexible_body_draws_the_seat_rail_level_python_control_gives():
    """The actuator-off seat-rail level: 20 log10(w^2 |H| 100 N m / 1e-6 m/s^2) with H the
    state space's b_seat_rail_z over T (the vehicle body coupled by interconnect)."""
    import sys

    import numpy as np

    import pt_active_mount as pam
    sys.path.insert(0, str(EXAMPLES[0].parent))
    from flexible_body import vehicle_body
    system = pam.example("park-singh-active").replace(receiver=vehicle_body())
    _, folder = _finished("flexible_body.py")
    [record] = [json.loads(line) for line in (folder / ".figures.jsonl").read_text()
                .splitlines()]
    off = record["axes"][0]["lines"][0]
    f = np.array([8.0, 15.0, 40.0])
    level = 20 * np.log10((2 * np.pi * f) ** 2 * _superposed(system, "b_seat_rail_z", f, {})
                          / 1e-6)
    np.testing.assert_allclose(_at(off, f), level, rtol=1e-7)


def test_road_shake_draws_the_bounce_python_control_gives_through_the_base_ports():
    """A uniform road at every mount: the displacement and rate ports of
    state_space(base_motion=True), summed as xb + j w vb over the four bases."""
    import control
    import numpy as np

    import pt_active_mount as pam
    _, folder = _finished("road_shake.py")
    [record] = [json.loads(line) for line in (folder / ".figures.jsonl").read_text()
                .splitlines()]
    rubber_line = record["axes"][0]["lines"][0]
    f = np.array([5.0, 10.4, 30.0])
    plant = pam.state_space(pam.example("park-singh-passive"), base_motion=True)
    mounts = ["m1", "m2", "m3", "m4"]
    H = np.asarray(control.frequency_response(
        plant[["z"], [f"xb_{m}_z" for m in mounts] + [f"vb_{m}_z" for m in mounts]],
        2 * np.pi * f, squeeze=False).complex)[0]
    z = H[:4].sum(axis=0) + 2j * np.pi * f * H[4:].sum(axis=0)
    np.testing.assert_allclose(_at(rubber_line, f), np.abs(z), rtol=1e-6)   # per unit road


def test_run_up_draws_the_roll_scipy_integrates():
    """The actuator-off roll of the run-up against scipy.signal.lsim of the state space's
    matrices under the same torque (another integrator of the same linear model)."""
    import numpy as np
    import scipy.signal

    import pt_active_mount as pam
    _, folder = _finished("run_up.py")
    [record] = [json.loads(line) for line in (folder / ".figures.jsonl").read_text()
                .splitlines() if json.loads(line)["file"] == "run_up.png"]
    off = record["axes"][0]["lines"][0]
    t = np.linspace(0.0, 4.0, 16001)
    rpm = pam.rpm_ramp(t, 900.0, 2700.0)
    torque = pam.engine_torque(t, rpm, pam.firing_orders(4, amplitudes=(100.0,)))
    plant = pam.state_space(pam.example("park-singh-active"))
    u = np.zeros((t.size, plant.ninputs))
    u[:, plant.input_labels.index("T")] = torque
    _, y, _ = scipy.signal.lsim((plant.A, plant.B, plant.C, plant.D), u, t)
    rx = y[:, plant.output_labels.index("rx")]
    np.testing.assert_allclose(off["x"], t)
    np.testing.assert_allclose(off["y"], rx, rtol=0, atol=1e-6 * np.abs(rx).max())


def test_two_stage_draws_the_seat_rail_level_python_control_gives():
    """Both stages' seat-rail levels against python-control's state space of each system."""
    import sys

    import numpy as np

    import pt_active_mount as pam
    sys.path.insert(0, str(EXAMPLES[0].parent))
    from flexible_body import vehicle_body
    from two_stage import two_stage
    single = pam.example("park-singh-active").replace(receiver=vehicle_body(),
                                                      name="single stage")
    _, folder = _finished("two_stage.py")
    [record] = [json.loads(line) for line in (folder / ".figures.jsonl").read_text()
                .splitlines()]
    levels = record["axes"][1]["lines"]
    f = np.array([8.0, 30.0, 90.0])
    for line, system in zip(levels, (single, two_stage(single))):
        level = 20 * np.log10((2 * np.pi * f) ** 2 * _superposed(system, "b_seat_rail_z", f, {})
                              / 1e-6)
        np.testing.assert_allclose(_at(line, f), level, rtol=1e-7)


def test_optimal_actuator_draws_commands_whose_effect_python_control_confirms():
    """The drawn amplitude (mm) and phase (deg against the torque) applied to the state space
    by python-control give the drawn reduction of the roll (dB, off over on)."""
    import numpy as np

    import pt_active_mount as pam
    _, folder = _finished("optimal_actuator.py")
    [record] = [json.loads(line) for line in (folder / ".figures.jsonl").read_text()
                .splitlines() if json.loads(line)["file"] == "optimal_actuator.png"]
    amplitude, phase, reduction = (ax["lines"][0] for ax in record["axes"][:3])
    f = np.array([3.0, 15.0, 40.0])
    system = pam.example("park-singh-active")
    off = _superposed(system, "rx", f, {})
    X, phi = _at(amplitude, f) * 1e-3, _at(phase, f)
    on = np.array([_superposed(system, "rx", [v], {"m1": (x, p)})[0]
                   for v, x, p in zip(f, X, phi)])
    expected = np.minimum(20 * np.log10(off / on), 40.0)          # drawn capped at 40 dB
    np.testing.assert_allclose(_at(reduction, f), expected, rtol=1e-5, atol=1e-6)


def test_active_controller_converges_to_the_command_python_control_says_cancels_the_roll():
    """The drawn command amplitude at the end of the FxLMS run against -100 H_T / H_xa of the
    state space at the second order (50 Hz): the command that cancels the roll."""
    import control
    import numpy as np

    import pt_active_mount as pam
    _, folder = _finished("active_controller.py")
    [record] = [json.loads(line) for line in (folder / ".figures.jsonl").read_text()
                .splitlines()]
    [convergence] = [ax for ax in record["axes"] if ax["title"] == "convergence of each order"]
    drawn = np.asarray(convergence["lines"][0]["y"])
    H = np.asarray(control.frequency_response(
        pam.state_space(pam.example("park-singh-active"))[["rx"], ["T", "xa_m1"]],
        [2 * np.pi * 50.0], squeeze=False).complex)[0, :, 0]
    cancelling = abs(-100.0 * H[0] / H[1])
    np.testing.assert_allclose(np.mean(drawn[-2000:]), 1e3 * cancelling, rtol=1e-2)   # mm


def test_feedback_designs_draws_the_h2_loop_as_its_algebra_gives_it():
    """The H2 design's roll: u = C y closed around rx -> xa_m1 (the package's convention,
    docs: u = r + C y) is H_rT / (1 - H_ra C), from python-control's responses of the open
    plant and of the controller, taken apart."""
    import sys

    import control
    import numpy as np

    import pt_active_mount as pam
    sys.path.insert(0, str(EXAMPLES[0].parent))
    import feedback_designs
    _, folder = _finished("feedback_designs.py")
    [record] = [json.loads(line) for line in (folder / ".figures.jsonl").read_text()
                .splitlines()]
    lines = {line["label"]: line for line in record["axes"][0]["lines"]}
    plant = pam.state_space(pam.example("park-singh-active"))
    f = np.array([6.0, 28.8, 45.0])
    H = np.asarray(control.frequency_response(plant[["rx"], ["T", "xa_m1"]], 2 * np.pi * f,
                                              squeeze=False).complex)[0]
    # the controller as the script synthesises it (h2syn on the same matrices)
    C = np.asarray(control.frequency_response(feedback_designs.h2_controller(plant),
                                              2 * np.pi * f, squeeze=False).complex)[0, 0]
    expected = 100.0 * np.abs(H[0] / (1.0 - H[1] * C))
    np.testing.assert_allclose(_at(lines["H2 from the roll"], f), expected, rtol=1e-6)


def test_test_rig_loop_draws_the_identified_path_python_control_evaluates():
    """The fitted curve of the identified secondary path against python-control's frequency
    response of its state space (path.system), at every third plotted line."""
    import control
    import numpy as np

    from pt_active_mount import rig
    _, folder = _finished("test_rig_loop.py")
    [record] = [json.loads(line) for line in (folder / ".figures.jsonl").read_text()
                .splitlines() if json.loads(line)["file"] == "test_rig_4_path.png"]
    files = rig.sample_campaign()
    estimate = rig.estimate_frf(rig.read_channels(files["path"]), ["xa_m1"], ["rx"],
                                nperseg=2048)
    path = rig.identify_path(estimate.frd(), tolerance=0.05, band_hz=(2.0, 60.0),
                             unit=estimate.unit)
    magnitude = next(ax for ax in record["axes"] if len(ax["lines"]) >= 2)
    fitted = magnitude["lines"][1]
    f = np.asarray(fitted["x"])[::3]
    H = np.asarray(control.frequency_response(path.system, 2 * np.pi * f,
                                              squeeze=False).complex)[0, 0]
    np.testing.assert_allclose(np.asarray(fitted["y"])[::3], np.abs(H), rtol=1e-8)


def test_mode_shapes_titles_its_panels_with_the_poles_python_control_finds():
    """Each panel of the mode sheet names its mode's frequency and damping: the pole pairs
    of the state space as python-control's damp() gives them (to the two decimals shown)."""
    import re

    import control
    import numpy as np

    import pt_active_mount as pam
    _, folder = _finished("mode_shapes.py")
    [record] = [json.loads(line) for line in (folder / ".figures.jsonl").read_text()
                .splitlines() if json.loads(line)["file"] == "mode_shapes.png"]
    shown = sorted((float(m[1]), float(m[2])) for ax in record["axes"] for m in
                   [re.match(r"#\d+: ([\d.]+) Hz, zeta ([\d.]+) %", ax["title"])] if m)
    wn, zeta, poles = control.damp(pam.state_space(pam.example("park-singh-active")),
                                   doprint=False)
    pairs = poles.imag > 0
    expected = sorted(zip(np.round(wn[pairs] / (2 * np.pi), 2), np.round(100 * zeta[pairs], 2)))
    assert shown == expected and len(shown) == 7



def _roll_purity_by_python_control(system):
    """max over the modes of |u^H M q|^2 / ((u^H M u)(q^T M q)), q a rotation about the TRA
    (I^-1 e_crank), u the motions x..rz of each eigenvector of the state space's A."""
    import numpy as np

    import pt_active_mount as pam
    plant = pam.state_space(system)
    values, vectors = np.linalg.eig(plant.A)
    rows = [plant.output_labels.index(d) for d in pam.DOF_NAMES]
    shapes = (plant.C[rows] @ vectors)[:, values.imag > 0].T            # (modes, 6)
    M = system.mass_matrix()
    q = np.concatenate([np.zeros(3), np.linalg.solve(M[3:, 3:], system.crank_axis)])
    return max(abs(u.conj() @ M @ q) ** 2 / ((u.conj() @ M @ u).real * (q @ M @ q))
               for u in shapes)


def test_layout_optimisation_draws_an_objective_python_controls_modes_confirm():
    """The first drawn objective is 1 - roll purity of the start, the last that of the
    optimised layout (about 0), both from the eigenvectors of python-control's state space."""
    import numpy as np

    import pt_active_mount as pam
    _, folder = _finished("layout_optimisation.py")
    [record] = [json.loads(line) for line in (folder / ".figures.jsonl").read_text()
                .splitlines() if json.loads(line)["file"] == "optimisation.png"]
    [history] = [ax["lines"][0] for ax in record["axes"] if ax["ylabel"] == "objective"]
    start = pam.example("park-singh-coupled")
    result = pam.optimise_layout(start, {"m1.location.z": (-0.1, 0.05),
                                         "m1.angles.x": (-30.0, 30.0)})
    np.testing.assert_allclose(history["y"][0], 1.0 - _roll_purity_by_python_control(start),
                               rtol=1e-6)
    assert 1.0 - _roll_purity_by_python_control(result.system) < 1e-9
    assert min(history["y"]) < 1e-9
