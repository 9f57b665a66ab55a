"""Beyond the paper: decoupling the TRA of the coupled layout by optimisation, and tolerances
==========================================================================================

Starts from park-singh-coupled (mount #1 inclined 15 deg and 68 mm low),
lets the optimiser choose mount #1's height and inclination, prints the
before/after decoupling reports, and studies +-10 % stiffness tolerances of
the result. Runs headless::

    python examples/layout_optimisation.py [OUTPUT_DIR]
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
    start = pam.example("park-singh-coupled")
    result = pam.optimise_layout(start, {"m1.location.z": (-0.1, 0.05),
                                         "m1.angles.x": (-30.0, 30.0)})
    print(result.before.table())
    print()
    print(result.after.table())
    print(f"\nm1 height {1e3 * result.values['m1.location.z']:.4f} mm, inclination "
          f"{result.values['m1.angles.x']:.5f} deg after {result.evaluations} evaluations")
    study = pam.tolerance_study(result.system, 0.1, study="monte-carlo", samples=200, seed=1,
                                progress=False)
    print(study.table())
    paths = [output / "optimisation.png", output / "energy_before.png",
             output / "energy_after.png", output / "axes_before.png"]
    for path, plot in zip(paths, (pam.plot_optimisation(result),
                                  pam.plot_energy_matrix(result.before),
                                  pam.plot_energy_matrix(result.after),
                                  pam.plot_axes(start))):
        plot.figure.savefig(path, dpi=100)
        plt.close(plot.figure)
        print(f"saved {path}")
    return paths


if __name__ == "__main__":
    main(*sys.argv[1:2])
