"""Beyond the paper: road shake, a uniform vertical road input through the mounts
==============================================================================

The ground under ``park-singh-passive`` moves 1 mm up and down (``xb_z``). With
its lightly damped rubber mounts (c = 30 N s/m) the engine bounce resonates;
four hydraulic mounts of the same static rate, their inertia track tuned near
the bounce, act as tuned absorbers. The tuning and the track resistance are
chosen here on a small grid. The hydraulic parameters are made up but
plausible (upper-chamber compliance 2.1e-10 m^5/N, piston area 41 cm^2).
Runs headless::

    python examples/road_shake.py [OUTPUT_DIR]
"""

import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import pt_active_mount as pam  # noqa: E402

A_R, C_1, C_2, STATIC_RATE = 4.1e-3, 2.1e-10, 5e-9, 280e3   # m^2, m^5/N, m^5/N, N/m


def hydraulic(tuning_hz: float, resistance: float) -> pam.Hydraulic:
    """A hydraulic mount with K(0) = STATIC_RATE and its fluid resonance at ``tuning_hz``."""
    inertance = (1 / C_1 + 1 / C_2) / (2 * np.pi * tuning_hz) ** 2
    return pam.Hydraulic(k_r=STATIC_RATE - A_R**2 / (C_1 + C_2), A_r=A_R, C_1=C_1, C_2=C_2,
                         I_i=inertance, R_i=resistance, c_r=30.0)


def with_vertical(system, element, name):
    mounts = [pam.Mount(m.name, m.location, x=m.x, y=m.y, z=element, angles_deg=m.angles_deg)
              for m in system.mounts]
    return system.replace(mounts=mounts, name=name)


def main(output_dir="."):
    output = pathlib.Path(output_dir)
    output.mkdir(parents=True, exist_ok=True)
    rubber = pam.example("park-singh-passive")
    f = np.linspace(2.0, 40.0, 1901)
    road = {"xb_z": (1e-3, 0.0)}
    bounce = lambda system: pam.harmonic_response(system, f, torque=0.0, base=road)
    grid = [(tuning, resistance) for tuning in (14.0, 16.0, 18.0, 20.0, 22.0)
            for resistance in (5e6, 1e7, 2e7, 5e7)]
    peaks = [bounce(with_vertical(rubber, hydraulic(*p), "h")).magnitude("z").max()
             for p in grid]
    tuning, resistance = grid[int(np.argmin(peaks))]
    tuned = with_vertical(rubber, hydraulic(tuning, resistance), "tuned hydraulic")
    before, after = bounce(rubber), bounce(tuned)
    for label, response in (("rubber", before), (f"hydraulic, tuned {tuning:g} Hz", after)):
        z = response.magnitude("z")
        force = response.magnitude("F_m1_z")
        print(f"{label:<24}: bounce peak {z.max() / 1e-3:6.2f} mm per mm of road at "
              f"{f[np.argmax(z)]:5.2f} Hz; mount m1 force peak {force.max():8.0f} N")
    print(f"the tuned absorber (R_i = {resistance:.0e} N s/m^5) lowers the bounce peak by "
          f"{20 * np.log10(before.magnitude('z').max() / after.magnitude('z').max()):.1f} dB")
    figure, axes = plt.subplots(1, 2, figsize=(11, 3.8), layout="constrained")
    for response, label in ((before, "rubber (c = 30 N s/m)"),
                            (after, f"hydraulic, tuned to {tuning:g} Hz")):
        axes[0].semilogy(f, response.magnitude("z") / 1e-3, label=label)
        axes[1].semilogy(f, response.magnitude("F_m1_z"), label=label)
    axes[0].set(xlabel="frequency [Hz]", ylabel="|z / xb_z| [m/m]",
                title="engine bounce per unit road motion")
    axes[1].set(xlabel="frequency [Hz]", ylabel="|F_m1_z| [N] per mm",
                title="force through mount m1")
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    figure.savefig(output / "road_shake.png", dpi=120)
    plt.close(figure)


if __name__ == "__main__":
    main(*sys.argv[1:])
