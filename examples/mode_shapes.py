"""Static sag and mount loads, and the mode shapes of park-singh-active, drawn in 3-D
==================================================================================

Prints the static equilibrium under gravity and a 150 N m mean torque, saves
a sheet with all seven complex modes and an animation of the roll mode.
Runs headless::

    python examples/mode_shapes.py [OUTPUT_DIR]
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
    system = pam.example("park-singh-active")
    print(pam.static_analysis(system, torque=150.0, deflection_limit=3e-3).table())
    plot = pam.plot_mode_sheet(system)
    figure = plot.figure
    sheet = output / "mode_shapes.png"
    figure.savefig(sheet, dpi=90)
    plt.close(figure)
    roll = next(i for i, m in enumerate(pam.complex_modes(system)) if m.kind == "body"
                and m.dominant[0] == "rx")
    animation = pam.animate_mode(system, roll, output / "roll_mode.gif", frames=16)
    for path in (sheet, animation):
        print(f"saved {path}")
    return sheet, animation


if __name__ == "__main__":
    main(*sys.argv[1:2])
