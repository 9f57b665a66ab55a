"""Beyond the paper: the optimal actuator command, with a stroke limit, and its cost
=================================================================================

For park-singh-active: the amplitude and phase of x_A that minimise the roll
(unconstrained and within a 1 mm stroke), the phase map for a fixed 1 mm
amplitude with the optimum traced on it, what the optimum does to the other
DOFs, and the command along a four-cylinder run-up (second order). Runs
headless::

    python examples/optimal_actuator.py [OUTPUT_DIR]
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
    f = np.linspace(1.0, 50.0, 491)
    free = pam.design_actuator(system, f, torque=100.0, targets=["rx"])
    limited = pam.design_actuator(system, f, torque=100.0, targets=["rx"], stroke_limit=1e-3)
    print(f"unconstrained: roll cancelled, |X_A| from {1e3 * free.amplitude.min():.2f} to "
          f"{1e3 * free.amplitude.max():.1f} mm")
    print(f"1 mm stroke: limit active at {100 * limited.at_limit.mean():.0f} % of the band, "
          f"roll reduced by {np.median(limited.reduction_db('rx')):.1f} dB (median)")
    print(limited.coupling_table())
    paths = []
    plot = pam.plot_design(limited)
    figure = plot.figure
    paths.append(output / "optimal_actuator.png")
    figure.savefig(paths[-1], dpi=110)
    plt.close(figure)

    phase_map = pam.phase_map(system, f, "m1", 1.0e-3, output="rx")
    plot = pam.plot_phase_map(phase_map)
    figure = plot.figure
    paths.append(output / "phase_map.png")
    figure.savefig(paths[-1], dpi=110)
    plt.close(figure)

    run = pam.design_along_run(system, np.linspace(600, 1500, 181), cylinders=4,
                             torque=100.0, targets=["rx"], stroke_limit=1e-3)
    figure, axes = plt.subplots(2, 1, sharex=True, figsize=(8, 6), layout="constrained")
    axes[0].plot(run.rpm, 1e3 * run.design.amplitude[0])
    axes[0].set_ylabel("|X_A| [mm]")
    axes[1].semilogy(run.rpm, np.abs(run.design.passive[run.design.outputs.index("rx")]),
                     label="actuator off")
    axes[1].semilogy(run.rpm, np.abs(run.design.residual[run.design.outputs.index("rx")]),
                     label="optimal, 1 mm stroke")
    axes[1].set_ylabel("|θx| [rad]")
    axes[1].set_xlabel("engine speed [rpm] (order 2 of a four-cylinder engine)")
    axes[1].legend()
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
    paths.append(output / "order_tracking.png")
    figure.savefig(paths[-1], dpi=110)
    plt.close(figure)
    for path in paths:
        print(f"saved {path}")
    return paths


if __name__ == "__main__":
    main(*sys.argv[1:2])
