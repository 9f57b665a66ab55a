"""The paper's Fig. 12: the decoupled layout with and without the actuator
=======================================================================

In park-singh-decoupled a torque about X moves only the roll (x = y = z = ry =
rz = 0). Switching the actuator on (1.5 mm at 180 deg) couples z and ry, while
x, y and rz stay exactly zero. Runs headless::

    python examples/fig12_decoupled.py [OUTPUT_DIR]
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
    system = pam.example("park-singh-decoupled")
    f = np.linspace(1.0, 50.0, 491)
    off = pam.harmonic_response(system, f, 100.0, method="direct")
    on = pam.harmonic_response(system, f, 100.0, {"m1": (1.5e-3, 180.0)}, method="direct")
    for dof in pam.DOF_NAMES:  # round-off (1e-18) is 0: the decoupled layout keeps it still
        peaks = [r.significant_magnitude(dof).max() for r in (off, on)]
        off_text, on_text = (f"{p:.3e}" if p else "0 (by symmetry)" for p in peaks)
        print(f"{dof:>2}: peak off {off_text}, peak on {on_text}")
    figure, axes = plt.subplots(1, 3, figsize=(12, 3.8), layout="constrained")
    for ax, dof, title in zip(axes, ("z", "rx", "ry"), ("(a) Z", "(b) θx", "(c) θy")):
        for response, label, style in ((off, "X_A = 0 mm", "-s"),
                                       (on, "X_A = 1.5 mm, phi_A = 180 deg", "-o")):
            magnitude = response.magnitude(dof)
            ax.plot(f, np.where(magnitude > 0, magnitude, np.nan), style, markevery=40,
                    markersize=4, label=label)
        if (on.magnitude(dof) > 0).any():
            ax.set_yscale("log")
        ax.set_title(title)
        ax.set_xlabel("frequency [Hz]")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("|response| [m or rad]")
    axes[0].legend(fontsize=8)
    figure.suptitle("park-singh-decoupled (Fig. 12); X = Y = θz = 0 in both cases")
    path = output / "fig12_decoupled.png"
    figure.savefig(path, dpi=110)
    plt.close(figure)
    print(f"saved {path}")
    return path


if __name__ == "__main__":
    main(*sys.argv[1:2])
