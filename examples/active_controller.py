"""Designing the active mount controller: plant, secondary path, FxLMS, feedback
=============================================================================

park-singh-active at 1500 rpm (the firing order at 50 Hz): the secondary path
from the actuator to the roll, its exact FxLMS step bound, a filtered-x LMS run
that converges to design_actuator's optimum, the order tracking of the roll,
and a force-feedback loop closed by signal name with its margins.  Runs
headless::

    python examples/active_controller.py [OUTPUT_DIR]
"""

import pathlib
import sys

import control
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import pt_active_mount as pam  # noqa: E402

RPM, DT = 1500.0, 5e-4


def main(output_dir="."):
    output = pathlib.Path(output_dir)
    output.mkdir(parents=True, exist_ok=True)
    system = pam.example("park-singh-active")
    bound = pam.step_bound(system, RPM, [2.0], ["rx"], dt=DT)
    print(f"secondary path xa_m1 -> rx; exact FxLMS step bound {bound:.3g}")
    t = np.arange(0.0, 12.0, DT)
    run = pam.fxlms(system, t, RPM, {2.0: (100.0, 0.0)}, targets=["rx"], step=0.5 * bound)
    optimum = pam.design_actuator(system, [50.0], torque=100.0, targets=["rx"]).commands[0, 0]
    final = run.final_commands()[0, 0]
    print(f"converged command {1e3 * abs(final):.4f} mm at {np.degrees(np.angle(final)):.2f} deg; "
          f"design_actuator {1e3 * abs(optimum):.4f} mm at {np.degrees(np.angle(optimum)):.2f} "
          f"deg (relative difference {abs(final - optimum) / abs(optimum):.1e})")
    track = pam.track_orders(run.t, run.errors[0], RPM, [2.0], name="rx", unit="rad")
    print(f"order-2 roll: {abs(track.phasors[0, 0]):.3e} rad -> {abs(track.phasors[0, -1]):.3e} "
          "rad")
    controller = control.tf([-2e-7], [1 / 300.0, 1.0])
    plant = pam.state_space(system)
    loop = pam.close_loop(plant, controller, "F_m1_z", "xa_m1")
    margins = pam.port_margins(plant, controller, "F_m1_z", "xa_m1")
    print(f"force feedback: closed loop stable {bool(np.all(loop.poles().real < 0))}, gain "
          f"margin {margins['gain_margin']:.3g}, stability margin "
          f"{margins['stability_margin']:.3g}")
    figure = run.plot(title="FxLMS on the firing order at 1500 rpm: roll error and actuator "
                            "command").figure
    path = output / "active_controller.png"
    figure.savefig(path, dpi=110)
    plt.close(figure)
    print(f"saved {path}")
    return path


if __name__ == "__main__":
    main(*sys.argv[1:2])
