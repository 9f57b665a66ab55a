"""Beyond the paper: a four-cylinder run-up in the time domain, actuator off and on
================================================================================

park-singh-active from 900 to 2700 rpm in 4 s under a 100 N m second-order
torque: the roll over time with the actuator off and with a 1 mm command at
180 deg locked to the order, and the rpm-order map of the roll. Runs headless::

    python examples/run_up.py [OUTPUT_DIR]
"""

import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import pt_active_mount as pam  # noqa: E402


def main(output_dir="."):
    output = pathlib.Path(output_dir)
    output.mkdir(parents=True, exist_ok=True)
    system = pam.example("park-singh-active")
    t = np.linspace(0.0, 4.0, 16001)
    rpm = pam.rpm_ramp(t, 900.0, 2700.0)
    orders = pam.firing_orders(4, amplitudes=(100.0,))
    torque = pam.engine_torque(t, rpm, orders)
    off = pam.simulate(system, t, torque=torque)
    on = pam.simulate(system, t, torque=torque,
                      commands={"m1": pam.harmonic_command(t, rpm, 2.0, 1e-3, 180.0)})
    rx = off.output_labels.index("rx")
    late = t > 2.0
    print(f"RMS roll over the second half: off {np.sqrt(np.mean(off.outputs[rx, late] ** 2)):.3e}"
          f" rad, on {np.sqrt(np.mean(on.outputs[rx, late] ** 2)):.3e} rad")
    figure, ax = plt.subplots(figsize=(9, 4), layout="constrained")
    ax.plot(t, off.outputs[rx], linewidth=0.6, label="actuator off")
    ax.plot(t, on.outputs[rx], linewidth=0.6, label="1 mm at 180 deg, locked to order 2")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("θx [rad]")
    ax.set_title("Run-up 900 -> 2700 rpm, four-cylinder second order, 100 N m")
    ax.legend()
    ax.grid(True, alpha=0.3)
    paths = [output / "run_up.png", output / "run_up_order_map.png"]
    figure.savefig(paths[0], dpi=110)
    plt.close(figure)
    plot = pam.plot_rpm_order_map(*pam.rpm_order_map(off, rpm, "rx"), output="rx")
    figure = plot.figure
    figure.savefig(paths[1], dpi=110)
    plt.close(figure)
    for path in paths:
        print(f"saved {path}")
    return paths


if __name__ == "__main__":
    main(*sys.argv[1:2])
