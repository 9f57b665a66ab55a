"""Feedback designs on the plant: skyhook damping, LQR and H2 (python-control + slycot)
====================================================================================

park-singh-active:

- skyhook: an inertial actuator at mount 1 pushes against the absolute vertical
  velocity of its point, F = -c_sky v (``with_actuators`` + ``close_loop``);
- LQR: state feedback on the actuator displacement xa_m1 weighting the roll
  (``control.lqr``);
- H2: an output-feedback controller from a noisy roll measurement to xa_m1
  (``control.h2syn``, slycot).

Prints the damping of the roll mode and the roll peak under the torque for
each, and saves the roll FRFs. Runs headless::

    python examples/feedback_designs.py [OUTPUT_DIR]
"""

import pathlib
import sys

import control
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import pt_active_mount as pam  # noqa: E402

F_HZ = np.linspace(1.0, 50.0, 491)


def with_velocity(plant, output):
    """The plant with the velocity of one output added (d/dt C x = C A x + C B u)."""
    row = plant.output_labels.index(output)
    C = np.vstack([plant.C, plant.C[row] @ plant.A])
    D = np.vstack([plant.D, plant.C[row] @ plant.B])
    return control.ss(plant.A, plant.B, C, D, inputs=plant.input_labels,
                      outputs=plant.output_labels + [f"v_{output}"], name=plant.name)


def under_torque(system_ss, output):
    """|output| under T = 100 N m over F_HZ (SI units)."""
    response = np.asarray(system_ss(2j * np.pi * F_HZ))
    return 100.0 * np.abs(response[system_ss.output_labels.index(output),
                                   system_ss.input_labels.index("T")])


def designs():
    system = pam.example("park-singh-active")
    plant = pam.state_space(system)
    results = {"passive (actuator off)": plant}
    # skyhook on the absolute vertical velocity at mount 1
    point = system.mounts[0].location
    shaker = pam.InertialActuator(point, (0.0, 0.0, 1.0), 2.0, 2e3, 20.0, 30.0)
    driven = pam.with_actuators(plant, {"sky": shaker})
    g = shaker.kinematics
    height = control.ss([], [], [], [g], inputs=pam.DOF_NAMES, outputs=["u_point"])
    observed = control.interconnect([driven, height], inplist=driven.input_labels,
                                    outlist=driven.output_labels + ["u_point"],
                                    inputs=driven.input_labels,
                                    outputs=driven.output_labels + ["u_point"])
    observed = with_velocity(control.ss(observed.A, observed.B, observed.C, observed.D,
                                        inputs=driven.input_labels,
                                        outputs=driven.output_labels + ["u_point"],
                                        name="skyhook-plant"), "u_point")
    # the coil pushes the body with -Bl i above the shaker resonance: i = +c v / Bl damps
    results["skyhook, 400 N s/m"] = pam.close_loop(observed, 400.0 / 30.0, "v_u_point",
                                                   "u_sky")
    # LQR: state feedback on xa_m1 weighting the roll
    c = plant.input_labels.index("xa_m1")
    roll = plant.C[[plant.output_labels.index("rx")]]
    K, _, _ = control.lqr(plant.A, plant.B[:, [c]], 1e2 * roll.T @ roll + 1e-6 * np.eye(
        plant.nstates), np.array([[1.0]]))
    # full-state feedback (an idealisation: every state measured); the command is an output
    results["LQR on xa_m1"] = control.ss(plant.A - plant.B[:, [c]] @ K, plant.B,
                                         np.vstack([plant.C, -K]), np.vstack([plant.D, np.zeros(
                                             (1, plant.ninputs))]), inputs=plant.input_labels,
                                         outputs=plant.output_labels + ["cmd_xa_m1"], name="lqr")
    results["H2 from the roll"] = pam.close_loop(plant, h2_controller(plant), "rx", "xa_m1",
                                                 name="h2")
    return results


def h2_controller(plant):
    """H2 from a noisy roll measurement to xa_m1: w = [T, noise], z = [rx, xa], y = rx + noise."""
    t, c = plant.input_labels.index("T"), plant.input_labels.index("xa_m1")
    roll = plant.C[[plant.output_labels.index("rx")]]
    A, Bw, Bu = plant.A, plant.B[:, [t]], plant.B[:, [c]]
    n = plant.nstates
    B = np.hstack([Bw / 100.0, np.zeros((n, 1)), Bu])
    C = np.vstack([1e3 * roll, np.zeros((1, n)), roll])
    D = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1e-5, 0.0]])
    return control.h2syn(control.ss(A, B, C, D), 1, 1)


def main(output_dir="."):
    output = pathlib.Path(output_dir)
    output.mkdir(parents=True, exist_ok=True)
    figure, ax = plt.subplots(figsize=(8, 4.5), layout="constrained")
    for label, closed in designs().items():
        stable = bool(np.all(closed.poles().real < 0))
        peak = under_torque(closed, "rx")
        effort = next((f"{name} peak {1e3 * under_torque(closed, name).max():.3g} mm"
                       for name in ("cmd_xa_m1", "s_sky") if name in closed.output_labels), "")
        print(f"{label:<24} stable {stable}, roll peak {peak.max():.3e} rad at "
              f"{F_HZ[np.argmax(peak)]:.1f} Hz {effort}")
        ax.semilogy(F_HZ, peak, label=label)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("|rx| under 100 N m [rad]")
    ax.set_title("park-singh-active: roll with feedback designs")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    path = output / "feedback_designs.png"
    figure.savefig(path, dpi=110)
    plt.close(figure)
    print(f"saved {path}")
    return path


if __name__ == "__main__":
    main(*sys.argv[1:2])
