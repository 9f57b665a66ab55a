"""The paper's Fig. 10: orientation of the active mount and the roll response
==========================================================================

park-singh-active with mount #1 inclined 30 deg about X (actuator off and
1.5 mm at 180 deg) against the vertical mount with the same command.  The
paper does not say which way the mount leans; mount #1 sits at y < 0, so
+30 deg (our convention, local z towards -Y) leans it outwards and -30 deg
inwards, towards the roll axis.  Both are drawn, and the share of the band
where the vertical mount gives less roll is printed for each.  The paper's claim
(the vertical mount gives less roll "in overall frequency range") is NOT
reproduced for either direction: 44 % (+30 deg) and 58 % (-30 deg) of 1-50 Hz,
and the vertical case has the larger band RMS both ways (docs/reproduction.md).
Runs headless::

    python examples/fig10_orientation.py [OUTPUT_DIR]
"""

import dataclasses
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import pt_active_mount as pam  # noqa: E402


def inclined(system, phi_deg):
    """The system with mount #1 rotated by phi about global X."""
    m1 = dataclasses.replace(system.mounts[0], angles_deg=(phi_deg, 0.0, 0.0))
    return system.replace(mounts=[m1, *system.mounts[1:]], name=f"{system.name}, phi={phi_deg:g}")


def main(output_dir="."):
    output = pathlib.Path(output_dir)
    output.mkdir(parents=True, exist_ok=True)
    base = pam.example("park-singh-active")
    f = np.linspace(1.0, 50.0, 491)
    command = {"m1": (1.5e-3, 180.0)}
    vertical = pam.harmonic_response(base, f, 100.0, command).magnitude("rx")
    verdicts = []
    figure, axes = plt.subplots(1, 2, figsize=(13, 4.5), layout="constrained", sharey=True)
    for ax, phi in zip(axes, (30.0, -30.0)):
        tilted = inclined(base, phi)
        cases = [(f"X_A = 0, phi = {phi:g} deg", tilted, None),
                 (f"X_A = 1.5 mm at 180 deg, phi = {phi:g} deg", tilted, command)]
        for label, system, actuators in cases:
            ax.semilogy(f, pam.harmonic_response(system, f, 100.0, actuators).magnitude("rx"),
                        label=label)
        ax.semilogy(f, vertical, label="X_A = 1.5 mm at 180 deg, phi = 0 deg (vertical)")
        tilted_roll = pam.harmonic_response(tilted, f, 100.0, command).magnitude("rx")
        share = 100 * np.mean(vertical < tilted_roll)
        ratio = np.sqrt(np.mean(vertical ** 2) / np.mean(tilted_roll ** 2))
        verdicts.append(share == 100)
        print(f"phi = {phi:+g} deg: the vertical mount gives less roll over {share:.0f} % of "
              f"1-50 Hz; band RMS of the vertical case x{ratio:.2f} of the inclined one")
        ax.set_title(f"mount #1 inclined {phi:+g} deg about X: vertical lower over "
                     f"{share:.0f} % of the band")
        ax.set_xlabel("frequency [Hz]")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    axes[0].set_ylabel("|θx| [rad]")
    verdict = "reproduced" if any(verdicts) else "NOT reproduced for either lean direction"
    print(f"paper: the vertical active mount gives less roll than one inclined 30 deg over "
          f"the band -> {verdict}")
    figure.suptitle("Roll and the orientation of the active mount, cases of the paper's "
                    f"Fig. 10: its claim (vertical gives less roll) is {verdict.lower()}")
    path = output / "fig10_orientation.png"
    figure.savefig(path, dpi=110)
    plt.close(figure)
    print(f"saved {path}")
    return path


if __name__ == "__main__":
    main(*sys.argv[1:2])
