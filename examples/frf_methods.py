"""The paper's Fig. 8: Method II (modal expansion) against Method I (direct inversion)
===================================================================================

Frequency response of ``park-singh-active`` to a 100 N m harmonic torque: the
six CG motions by the modal expansion of Eq. (33) (lines) and by direct
inversion with each mount's K(j w) (markers), and the largest difference.
Runs headless::

    python examples/frf_methods.py [OUTPUT_DIR]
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
    modal = pam.harmonic_response(system, f, torque=100.0, method="modal")
    direct = pam.harmonic_response(system, f[::10], torque=100.0, method="direct")
    check = pam.harmonic_response(system, f[::10], torque=100.0, method="modal")
    for group in (("x", "y", "z"), ("rx", "ry", "rz")):
        # compare with the largest motion of the same kind (rz is exactly 0 here)
        scale = max(np.abs(check[dof]).max() for dof in group)
        for dof in group:
            peak = modal.significant_magnitude(dof).max()
            peak = f"{peak:.4e}" if peak else "0 (by symmetry)"
            print(f"{dof:>2}: peak {peak}, max |II - I| / largest peak "
                  f"of its kind = {np.abs(check[dof] - direct[dof]).max() / scale:.1e}")
    plot = pam.plot_motions([modal, direct],
                            labels=["analytical (modal expansion, Method II)",
                                    "numerical (direct inversion, Method I)"],
                            styles=[{}, {"linestyle": "none", "marker": "x"}],
                            title="park-singh-active, T = 100 N m (Fig. 8)")
    figure = plot.figure
    path = output / "frf_methods.png"
    figure.savefig(path, dpi=110)
    plt.close(figure)
    print(f"saved {path}")
    return path


if __name__ == "__main__":
    main(*sys.argv[1:2])
