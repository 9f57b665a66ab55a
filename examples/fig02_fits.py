"""The paper's Fig. 2: measured k(w), c(w) of a rubber and a hydraulic mount, and their TF fits
============================================================================================

Uses the shipped synthetic measurements (see docs/fitting.md): the rubber
mount fitted with orders 1/0 (k + c s) and the hydraulic mount with orders
3/2. Runs headless::

    python examples/fig02_fits.py [OUTPUT_DIR]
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
    paths = []
    for name, orders in (("rubber", (1, 0)), ("hydraulic", (3, 2))):
        fit = pam.fit_dynamic_stiffness(pam.read_measurement(pam.sample_data(name)), orders,
                                        passive=True)
        print(f"{name}:")
        print(fit.table())
        plot = pam.plot_fit(fit, title=f"{name} mount (synthetic data) and its TF fit (Fig. 2)")
        figure = plot.figure
        paths.append(output / f"fig02_{name}.png")
        figure.savefig(paths[-1], dpi=100)
        plt.close(figure)
        print(f"saved {paths[-1]}")
    return paths


if __name__ == "__main__":
    main(*sys.argv[1:2])
