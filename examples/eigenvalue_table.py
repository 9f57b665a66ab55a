"""Table-1-style comparison: modes of the paper's passive and active focalized systems
===================================================================================

Prints, for ``park-singh-passive`` and ``park-singh-active``, the complex
eigensolution (spectrally-varying mounts) next to the real eigensolution with
static stiffness, and saves a frequency/damping chart.  Runs headless::

    python examples/eigenvalue_table.py [OUTPUT_DIR]
"""

import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import pt_active_mount as pam  # noqa: E402


def main(output_dir="."):
    output = pathlib.Path(output_dir)
    output.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(7, 4))
    for name, marker in (("park-singh-passive", "o"), ("park-singh-active", "s")):
        system = pam.example(name)
        complex_modes, real_modes = pam.complex_modes(system), pam.real_modes(system)
        print(f"{name}: complex eigensolution")
        print(complex_modes.table())
        print(f"{name}: real eigensolution ({real_modes.stiffness})")
        print(real_modes.table())
        print()
        ax.scatter(complex_modes.frequencies_hz, 100 * complex_modes.damping_ratios,
                   marker=marker, label=name)
        for mode in complex_modes:
            ax.annotate(",".join(mode.dominant), (mode.frequency_hz, 100 * mode.damping_ratio),
                        textcoords="offset points", xytext=(4, 4), fontsize=7)
    ax.set_xlabel("natural frequency [Hz]")
    ax.set_ylabel("damping ratio [%]")
    ax.set_title("Complex eigensolution of the focalized system (Park & Singh, Fig. 6)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    path = output / "eigenvalue_table.png"
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    print(f"saved {path}")
    return path


if __name__ == "__main__":
    main(*sys.argv[1:2])
