"""Beyond the paper: a two-stage layout, powertrain on a subframe on a flexible body
=================================================================================

``park-singh-active``'s four mounts now hold the powertrain on a 35 kg
subframe, which sits on four bushings on the vehicle body of
``flexible_body.py`` (two made-up modes). The force reaching the body and the
seat-rail vibration are compared with the single-stage layout (the same
mounts straight on the body). Subframe and bushing data are made up but
plausible. Runs headless::

    python examples/two_stage.py [OUTPUT_DIR]
"""

import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import pt_active_mount as pam  # noqa: E402

sys.path.insert(0, str(pathlib.Path(sys.argv[0]).resolve().parent))  # flexible_body.py
from flexible_body import vehicle_body  # noqa: E402

BUSHINGS = {"b1": (0.45, -0.30), "b2": (0.45, 0.30), "b3": (-0.45, -0.30), "b4": (-0.45, 0.30)}


def two_stage(single: pam.MountingSystem) -> pam.MountingSystem:
    """The mounts onto a subframe; the subframe on bushings that sit where the body was."""
    subframe = pam.PlacedBody(pam.RigidBody(35.0, np.diag([1.5, 1.0, 2.2])), (0.0, 0.0, -0.25))
    mounts = [pam.Mount(m.name, m.location, x=m.x, y=m.y, z=m.z, angles_deg=m.angles_deg,
                        between=("powertrain", "subframe")) for m in single.mounts]
    shear, vertical = pam.Rubber(1.5e6, 500.0), pam.Rubber(3.0e6, 1000.0)
    mounts += [pam.Mount(name, (x, y, -0.30), x=shear, y=shear, z=vertical,
                         between=("subframe", "base")) for name, (x, y) in BUSHINGS.items()]
    body = vehicle_body()
    # the body's shapes at the bushings: those of the nearest mount attachment (made up)
    nearest = {"b1": "m1", "b2": "m2", "b3": "m3", "b4": "m4"}
    receiver = pam.ModalReceiver(body.frequencies_hz, body.damping_ratios,
                                 {b: body.shapes[m] for b, m in nearest.items()}, body.points,
                                 name=body.name)
    return single.replace(mounts=mounts, bodies={"subframe": subframe}, receiver=receiver,
                          name="two-stage")


def main(output_dir="."):
    output = pathlib.Path(output_dir)
    output.mkdir(parents=True, exist_ok=True)
    single = pam.example("park-singh-active").replace(receiver=vehicle_body(),
                                                      name="single stage")
    double = two_stage(single)
    print(pam.complex_modes(double).table())
    f = np.linspace(5.0, 120.0, 1151)
    results = {}
    for system, mounts in ((single, single.attached_mounts), (double, list(BUSHINGS))):
        response = pam.harmonic_response(system, f)
        force = np.sqrt(sum(np.abs(response[f"F_{m}_z"]) ** 2 for m in mounts))
        results[system.name] = (force, response.acceleration_db("b_seat_rail_z"))
    for name, (force, level) in results.items():
        above = f >= 60.0
        print(f"{name:<12}: vertical force into the body, RMS over the attachments: "
              f"{np.median(force[~above]):7.1f} N median below 60 Hz, "
              f"{np.median(force[above]):7.2f} N above; seat rail median "
              f"{np.median(level):.1f} dB re 1e-6 m/s^2")
    ratio = results["two-stage"][0] / results["single stage"][0]
    print(f"with the subframe the force into the body is lower over {100 * np.mean(ratio < 1):.0f} "
          f"% of {f[0]:g}-{f[-1]:g} Hz: {np.median(ratio[f < 60.0]):.2f} x below 60 Hz, "
          f"{np.median(ratio[f >= 60.0]):.2f} x above (medians)")
    figure, axes = plt.subplots(1, 2, figsize=(11, 3.8), layout="constrained")
    for name, (force, level) in results.items():
        axes[0].semilogy(f, force, label=name)
        axes[1].plot(f, level, label=name)
    axes[0].set(xlabel="frequency [Hz]", ylabel="vertical force into the body [N]",
                title="Force into the body, T = 100 N m")
    axes[1].set(xlabel="frequency [Hz]", ylabel="seat rail z [dB re 1e-6 m/s²]",
                title="Seat-rail vibration")
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    figure.savefig(output / "two_stage.png", dpi=120)
    plt.close(figure)


if __name__ == "__main__":
    main(*sys.argv[1:])
