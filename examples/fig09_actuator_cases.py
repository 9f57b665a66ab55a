"""The paper's Fig. 9: the effect of the actuator displacement on park-singh-active
================================================================================

Three cases under T = 100 N m: X_A = 0; X_A = 1.0 mm in phase with the torque;
X_A = 1.5 mm out of phase (180 deg). The paper says the out-of-phase command
reduces the roll "in overall frequency range" and the in-phase one amplifies it.
The model reproduces the trends but not "overall": out of phase reduces the roll
over 78 % of 1-50 Hz, in phase amplifies it over 83 %; the script prints the
measured shares and band-RMS ratios (docs/reproduction.md). Runs headless::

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
    rms = [float(np.sqrt(np.mean(r.magnitude("rx") ** 2))) for r in responses]
    for label, response, value in zip(CASES, responses, rms):
        share = np.mean(response.magnitude("rx") < off)
        print(f"{label:<32} |rx| below the passive case over {100 * share:5.1f} % of 1-50 Hz, "
              f"band RMS {value / rms[0]:.3f} of the passive case")
    # the paper: roll "significantly reduced in overall frequency range" out of phase,
    # "amplified by an in-phase actuator input"
    reduced = 100 * np.mean(responses[2].magnitude("rx") < off)
    amplified = 100 * np.mean(responses[1].magnitude("rx") > off)
    verdict = "reproduced" if reduced == 100 else "NOT reproduced over the whole band"
    print(f"paper: out of phase reduces the roll over the whole band -> {verdict}: reduced over "
          f"{reduced:.0f} % of 1-50 Hz (band RMS x{rms[2] / rms[0]:.2f})")
    verdict = "reproduced" if amplified == 100 else "reproduced in part"
    print(f"paper: in phase amplifies the roll -> {verdict}: amplified over {amplified:.0f} % "
          f"of 1-50 Hz (band RMS x{rms[1] / rms[0]:.2f})")
    plot = pam.plot_motions(responses, labels=list(CASES),
                            title=f"park-singh-active model, actuator cases as in the paper's "
                                  f"Fig. 9: out of phase lowers the roll over {reduced:.0f} % of "
                                  "1-50 Hz, not all of it")
    figure = plot.figure
    path = output / "fig09_actuator_cases.png"
    figure.savefig(path, dpi=110)
    plt.close(figure)
    print(f"saved {path}")
    return path


if __name__ == "__main__":
    main(*sys.argv[1:2])
