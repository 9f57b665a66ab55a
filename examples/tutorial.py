"""Tutorial: the paper's active powertrain, end to end
====================================================

Park & Singh (SAE 2009-01-2034) put a 100.5 kg powertrain on four mounts, the one at
location #1 an active hydraulic mount, and ask how the engine rolls under its torque and
how the actuator's amplitude and phase change that.  This page builds that system from
the paper's numbers, in its units, and answers the paper's questions one after the
other: the mounts as transfer functions, the static sag, the modes (Table 1), the
response to the torque by both of the paper's methods (Fig. 8), the actuator cases of
Fig. 9, the best actuator command, and the torque roll axis.  It ends with the system
file and the command line.  It runs headless and saves its figures::

    python examples/tutorial.py [OUTPUT_DIR]
"""

# %%
# Set-up
# ------
# Everything is SI inside; a quantity typed by hand may carry its unit.  The figures are
# saved into ``OUT`` (matplotlib draws without a display when there is none).
import pathlib
import sys

import control
import matplotlib.pyplot as plt
import numpy as np

import pt_active_mount as pam

OUT = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
OUT.mkdir(parents=True, exist_ok=True)

# %%
# 1. The body and the mounts
# --------------------------
# The rigid body: mass and inertia tensor about the centre of gravity (CG), principal
# axes along the vehicle (x forward, z up; ``docs/conventions.md``).
body = pam.RigidBody("100.5 kg", [["1.65 kg m^2", 0, 0],
                                  [0, "2.43 kg m^2", 0],
                                  [0, 0, "2.54 kg m^2"]])

# %%
# Three rubber mounts (Fig. 6): compressive rate ``k_a = 280 N/mm`` and damping
# ``c_a = 30 N s/m`` on the mount's local z, shear rates ``k_a / 2.5`` on x and y.
# Locations are the elastic centres from the CG.
xy = {"m1": ("318 mm", "-198 mm"), "m2": ("318 mm", "198 mm"),
      "m3": ("-318 mm", "-198 mm"), "m4": ("-318 mm", "198 mm")}
rubber = [pam.rubber_mount(name, (*xy[name], "-94 mm"), "280 N/mm", "30 N s/m")
          for name in ("m2", "m3", "m4")]

# %%
# The active hydraulic mount at #1: its vertical element is the paper's Eq. (11), from the
# printed coefficients alpha, beta, the effective areas of the rubber (A_r) and of the
# actuator (A_A) and the rubber rate k_r; its shear elements are rubber.
active_z = pam.ActiveHydraulicCoefficients(alpha=(16.2, 103.0, 2590.0),
                                           beta=(2.12e-7, 1.36e-6, 8.18e-4),
                                           A_r="4123 mm^2", A_A="1662 mm^2",
                                           k_r="127.4 N/mm")
shear = pam.Rubber("112 N/mm", "12 N s/m")
m1 = pam.Mount("m1", (*xy["m1"], "-94 mm"), x=shear, y=shear, z=active_z)
system = pam.MountingSystem(body, [m1, *rubber], name="tutorial")
for table in system.tables():
    print(table)

# %%
# It is the built-in ``park-singh-active`` (``pam.example``), which every other page uses:
builtin = pam.example("park-singh-active")
same = np.allclose(pam.complex_modes(system).eigenvalues,
                   pam.complex_modes(builtin).eigenvalues, rtol=1e-12)
print(f"the same eigenvalues as pam.example('park-singh-active'): {same}")

# %%
# 2. Each mount element is a transfer function
# ----------------------------------------------
# ``K(s)`` = force / compression, a ``control.TransferFunction``; its dynamic stiffness
# ``K(j 2 pi f)`` (``dynamic_stiffness(f_hz)``, frequencies in Hz) is the rate and loss
# angle the paper draws.  The active mount's passive path is 137 N/mm at 1 Hz, dips to a
# notch of about 37 N/mm near 5 Hz, where the fluid in the inertia track moves against
# the rubber, and peaks at about 2,960 N/mm near 9.9 Hz, its resonance; between the two
# the storage stiffness is negative and the loss angle exceeds 90 deg (153 deg at
# 7.7 Hz), and above 20 Hz the track is blocked: 455 N/mm at 50 Hz, almost no loss.
print(active_z.tf)
f = np.linspace(1.0, 50.0, 491)
K = active_z.dynamic_stiffness(f)                    # K(j 2 pi f): f_hz in Hz
figure, (rate, loss) = plt.subplots(1, 2, figsize=(10, 3.6), layout="constrained")
rate.plot(f, np.abs(K) / 1e3)
rate.set(xlabel="frequency [Hz]", ylabel="|K| [N/mm]", title="active mount, z: rate")
loss.plot(f, np.degrees(np.angle(K)))
loss.set(xlabel="frequency [Hz]", ylabel="loss angle [deg]", title="active mount, z: loss angle")
figure.savefig(OUT / "tutorial_1_stiffness.png", dpi=90)
plt.close(figure)

# %%
# 3. Static sag under gravity
# ---------------------------
# Where the CG settles and what each element carries (the model is linear about this point).
print(pam.static_analysis(system).table())

# %%
# 4. Modes (the paper's Table 1)
# ------------------------------
# The complex modes use each mount's K(s) at its own eigenvalue; the kinetic energy of
# each mode by coordinate says which motion it is.  The roll mode (``rx``) sits near 29 Hz.
modes = pam.complex_modes(system)
print(modes.table())
sheet = pam.plot_mode_sheet(system, modes)
sheet.figure.savefig(OUT / "tutorial_2_modes.png", dpi=80)
plt.close(sheet.figure)

# %%
# 5. The engine under its torque, two ways (Fig. 8)
# -------------------------------------------------
# A 100 N m harmonic torque about the crank axis (x).  Method II expands in the complex
# modes (Eq. 33), Method I inverts the dynamic stiffness at each frequency; they agree to
# round-off, and with the state space.
modal = pam.harmonic_response(system, f, "100 Nm", method="modal")
direct = pam.harmonic_response(system, f, "100 Nm", method="direct")
ss = pam.harmonic_response(system, f, "100 Nm", method="state-space")
for name, other in (("direct (Method I)", direct), ("state space", ss)):
    gap = np.max(np.abs(other.magnitude("rx") - modal.magnitude("rx")) / modal.magnitude("rx"))
    print(f"roll, Method II against {name}: largest relative difference {gap:.1e}")
motions = pam.plot_motions([modal], labels=["100 N m torque"],
                           title="the six CG motions under the torque")
motions.figure.savefig(OUT / "tutorial_3_motions.png", dpi=80)
plt.close(motions.figure)

# %%
# 6. The state space, for every python-control tool
# -------------------------------------------------
# The master model is one named ``control.StateSpace``: inputs the torque ``T``, the
# forces ``Fx``..``Mz`` and the actuator displacement ``xa_m1``; outputs the CG motions and
# every mount force.  Its poles are the modes' eigenvalues.
plant = pam.state_space(system)
print(f"{plant.nstates} states; inputs {plant.input_labels}")
gap = np.abs(np.sort_complex(plant.poles()) - np.sort_complex(modes.eigenvalues))
print(f"largest |pole - eigenvalue|: {gap.max():.1e} rad/s")
bode = control.bode_plot(plant[["rx"], ["T", "xa_m1"]], np.linspace(1, 50, 400) * 2 * np.pi,
                         Hz=True, title="roll against the torque and the actuator")
bode.figure.savefig(OUT / "tutorial_4_bode.png", dpi=80)
plt.close(bode.figure)

# %%
# 7. The actuator cases of Fig. 9
# -------------------------------
# A command is an amplitude (m) and a phase (deg) against the torque.  Out of phase
# (180 deg) the actuator reduces the roll over most of the band, in phase it amplifies it
# (the paper says "overall"; ``docs/reproduction.md`` gives the shares).
cases = {"actuator off": None,
         "1.0 mm in phase": {"m1": ("1.0 mm", 0.0)},
         "1.5 mm at 180 deg": {"m1": ("1.5 mm", 180.0)}}
responses = [pam.harmonic_response(system, f, "100 Nm", commands) for commands in
             cases.values()]
off = responses[0].magnitude("rx")
for label, response in zip(cases, responses):
    share = 100 * np.mean(response.magnitude("rx") < off)
    print(f"{label:>18}: roll below the actuator-off case over {share:3.0f} % of 1-50 Hz")
fig9 = pam.plot_motions(responses, labels=list(cases), title="the actuator cases of Fig. 9")
fig9.figure.savefig(OUT / "tutorial_5_fig9.png", dpi=80)
plt.close(fig9.figure)

# %%
# 8. The best command, within the stroke
# --------------------------------------
# At each frequency, the amplitude and phase of ``x_A`` that minimise the roll, here
# within a 1 mm stroke.  The design keeps the system it came from, and feeds
# ``harmonic_response`` as it is (``commands=design``, or ``design.as_commands()``).
design = pam.design_actuator(system, f, "100 Nm", targets=["rx"], stroke_limit="1 mm")
print(design.table())
quiet = pam.harmonic_response(system, f, "100 Nm", commands=design)
print(f"roll peak: {off.max():.2e} rad off, {quiet.magnitude('rx').max():.2e} rad with the "
      "design")
drawn = pam.plot_design(design, title="optimal command within 1 mm")
drawn.figure.savefig(OUT / "tutorial_6_design.png", dpi=80)
plt.close(drawn.figure)

# %%
# 9. Is the torque roll axis decoupled?
# -------------------------------------
# The torque roll axis (TRA) is where a free body would roll under the torque; a mount
# layout decouples it when the roll mode moves about that axis alone.  The focalized
# layout of the paper does not; its decoupled layout (Fig. 11) does.
print(pam.decoupling_report(system).table())
print(pam.decoupling_report(pam.example("park-singh-decoupled")).table())

# %%
# 10. Files and the command line
# ------------------------------
# A system is a TOML file (``docs/system-file.md``); what is written reads back identical.
# The same analyses run from a shell, and ``report`` writes them all into one page::
#
#     pt-active-mount modes tutorial.toml
#     pt-active-mount report tutorial.toml --out report
path = OUT / "tutorial.toml"
pam.write_system(system, path)
print(path.read_text().splitlines()[0])
print("read back identical:", pam.read_system(path) == system)
