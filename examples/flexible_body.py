"""Beyond the paper: the active system on a flexible vehicle body, quieting the seat rail
======================================================================================

``park-singh-active`` sits on a body with two modes, a torsion at 24 Hz and a
bending at 33 Hz (2 % damping), whose mass-normalised shapes at the four
mount attachments and at a seat rail are **made up but plausible** (modal
masses of 100-200 kg at the attachments). The actuator is designed twice:
against the engine roll, as in the paper, and against the vertical seat-rail
acceleration. Runs headless::

    python examples/flexible_body.py [OUTPUT_DIR]
"""

import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import pt_active_mount as pam  # noqa: E402


def vehicle_body() -> pam.ModalReceiver:
    """Two made-up body modes: torsion (about X) and first bending, shapes in 1/sqrt(kg)."""
    mounts = {"m1": (0.318, -0.198), "m2": (0.318, 0.198), "m3": (-0.318, -0.198),
              "m4": (-0.318, 0.198)}
    torsion = lambda y: 0.10 * y / 0.2      # vertical, antisymmetric in y
    bending = lambda x: 0.07 * (1.0 - 2.0 * (x / 0.9) ** 2)
    shapes = {name: [[0.0, 0.0], [0.0, 0.0], [torsion(y), bending(x)]]
              for name, (x, y) in mounts.items()}
    seat_rail = [[0.0, 0.002], [0.0, 0.0], [0.06, -0.05]]     # modal masses 280-400 kg there
    return pam.ModalReceiver([24.0, 33.0], [0.02, 0.02], shapes, {"seat_rail": seat_rail},
                             name="body")


def main(output_dir="."):
    output = pathlib.Path(output_dir)
    output.mkdir(parents=True, exist_ok=True)
    system = pam.example("park-singh-active").replace(receiver=vehicle_body(),
                                                      name="active on a flexible body")
    print(pam.complex_modes(system).table())
    f = np.linspace(5.0, 50.0, 451)
    passive = pam.harmonic_response(system, f)
    designs = {target: pam.design_actuator(system, f, targets=[target], stroke_limit=2e-3)
               for target in ("rx", "b_seat_rail_z")}
    k, roll = system.output_names.index("b_seat_rail_z"), system.output_names.index("rx")
    levels = {"actuator off": passive.acceleration_db("b_seat_rail_z")}
    rolls = {"actuator off": passive["rx"]}
    for target, design in designs.items():
        # where the seat rail is cancelled its residual is round-off: no motion (-inf dB)
        cancelled = design.cancelled("b_seat_rail_z")
        with np.errstate(divide="ignore"):
            level = 20 * np.log10(np.abs((2 * np.pi * f) ** 2 * design.residual[k]) / 1e-6)
        levels[f"designed against {target}"] = np.where(cancelled, -np.inf, level)
        rolls[f"designed against {target}"] = design.residual[roll]
    for label, level in levels.items():
        moving = np.isfinite(level)
        print(f"{label:<30}: seat rail cancelled over {100 * np.mean(~moving):3.0f} % of the "
              f"band, elsewhere median {np.median(level[moving]):6.1f} dB, peak "
              f"{level.max():5.1f} dB re 1e-6 m/s^2; roll RMS over the band "
              f"{np.sqrt(np.mean(np.abs(rolls[label]) ** 2)):.3e} rad")
    rail, rx = levels["designed against b_seat_rail_z"], levels["designed against rx"]
    print(f"the seat-rail design is quieter at the seat rail than the roll design over "
          f"{100 * np.mean(rail < rx - 1e-9):.0f} % of {f[0]:g}-{f[-1]:g} Hz (the peaks are the "
          "stroke-limited roll resonance, where both designs are at the limit)")
    off = levels["actuator off"]
    figure, ax = plt.subplots(figsize=(7, 4), layout="constrained")
    ax.plot(f, off, label="actuator off")
    for label, level in list(levels.items())[1:]:
        ax.plot(f, np.where(np.isfinite(level), level, np.nan), label=f"{label} (gaps: cancelled)")
    ax.set(xlabel="frequency [Hz]", ylabel="seat rail z [dB re 1e-6 m/s²]",
           title="Seat-rail vibration under T = 100 N m (2 mm stroke limit)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    figure.savefig(output / "flexible_body.png", dpi=120)
    plt.close(figure)


if __name__ == "__main__":
    main(*sys.argv[1:])
