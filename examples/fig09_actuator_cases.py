"""The paper's Fig. 9: the effect of the actuator displacement on park-singh-active.

Three cases under T = 100 N m: X_A = 0; X_A = 1.0 mm in phase with the torque;
X_A = 1.5 mm out of phase (180 deg). The out-of-phase command reduces the roll
over most of 1-50 Hz, the in-phase one amplifies it. Runs headless:

    python examples/fig09_actuator_cases.py [OUTPUT_DIR]
"""

import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import pt_active_mount as pam  # noqa: E402

CASES = {"X_A = 0 mm": None, "X_A = 1.0 mm, phi_A = 0 deg": {"m1": (1.0e-3, 0.0)},
         "X_A = 1.5 mm, phi_A = 180 deg": {"m1": (1.5e-3, 180.0)}}


def main(output_dir="."):
    output = pathlib.Path(output_dir)
    output.mkdir(parents=True, exist_ok=True)
    system = pam.example("park-singh-active")
    f = np.linspace(1.0, 50.0, 491)
    responses = [pam.harmonic_response(system, f, 100.0, actuators) for actuators in
                 CASES.values()]
    off = responses[0].magnitude("rx")
    for label, response in zip(CASES, responses):
        share = np.mean(response.magnitude("rx") < off)
        print(f"{label:<32} |rx| below the passive case over {100 * share:5.1f} % of 1-50 Hz")
    plot = pam.plot_motions(responses, labels=list(CASES))
    figure = plot.figure
    figure.suptitle("park-singh-active: actuator cases, T = 100 N m (Fig. 9)")
    path = output / "fig09_actuator_cases.png"
    figure.savefig(path, dpi=110)
    plt.close(figure)
    print(f"saved {path}")
    return path


if __name__ == "__main__":
    main(*sys.argv[1:2])
