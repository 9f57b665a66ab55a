"""Beyond the paper: the loop with the test rig, on the shipped synthetic campaign
================================================================================

A test campaign on the ``park-singh-active`` powertrain (shipped with the package, made
from a variant of the model the package does not know, plus measurement noise): modes
and accelerances in a UFF file, a random actuator command with the roll it made, and a
run-up with a tacho.  The script reads them, correlates the model with the test, updates
the three rubber mounts' vertical rates, identifies the secondary path from the time data
and runs filtered-x LMS with it on the updated model, then cuts the orders of the run-up.
It runs headless::

    python examples/test_rig_loop.py [OUTPUT_DIR]
"""

# %%
# Set-up
# ------
import pathlib
import sys
import warnings

import matplotlib.pyplot as plt
import numpy as np

import pt_active_mount as pam
from pt_active_mount import rig

OUT = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
OUT.mkdir(parents=True, exist_ok=True)
files = rig.sample_campaign()
model = pam.example("park-singh-active")

# %%
# 1. Read the test
# ----------------
# Everything is converted to SI on reading (the file is in mm); the signal names come from
# the nodes and directions (``"1:+Z"``).
test = rig.read_uff(files["uff"])
print(test.table())

# %%
# 2. Correlate the model with it
# ------------------------------
# The model's mode shapes at the test's twelve accelerometer DOFs, paired with the measured
# modes by MAC; the mount mode the accelerometers cannot see stays unpaired.
before = rig.correlate_modes(model, test.modes)
print(before.table())
drawn = before.plot()
drawn.figure.savefig(OUT / "test_rig_1_mac.png", dpi=80)
plt.close(drawn.figure)

measured = test.frf("accelerance")
frfs = rig.correlate_frfs(rig.model_frfs(model, measured, test.nodes, "accelerance"),
                          measured, band_hz=(5.0, 45.0), unit=test.frf_unit)
print(frfs.table())

# %%
# 3. Update the mount rates
# -------------------------
# The vertical rates of the three rubber mounts, bounded to half and twice the model's,
# against the six measured frequencies and shapes; the standard errors come from the
# Jacobian at the solution.
update = rig.update_model(model, test.modes, {name: (140e3, 560e3) for name in
                                              ("m2_z.k", "m3_z.k", "m4_z.k")})
print(update.table())
drawn = update.plot()
drawn.figure.savefig(OUT / "test_rig_2_update.png", dpi=80)
plt.close(drawn.figure)
pam.write_system(update.system, OUT / "updated.toml")
after = rig.correlate_frfs(rig.model_frfs(update.system, measured, test.nodes, "accelerance"),
                           measured, band_hz=(5.0, 45.0), unit=test.frf_unit)
print(f"FRAC over 5-45 Hz, median of the 24 channels: {np.median(frfs.frac):.3f} before, "
      f"{np.median(after.frac):.3f} after the update")
# the vertical accelerances over the vertical shaker force, at the four corners
drawn = after.plot(channels=[f"{n}:+Z/5:+Z" for n in (1, 2, 3, 4)],
                   title="updated model (lines) against the test (dots)")
drawn.figure.savefig(OUT / "test_rig_3_frfs.png", dpi=80)
plt.close(drawn.figure)

# %%
# 4. Identify the secondary path from the time data
# -------------------------------------------------
# H1 from the random actuator command to the roll, then a stable rational model of it
# (vector fitting, the order chosen by the tolerance).
path_data = rig.read_channels(files["path"])
estimate = rig.estimate_frf(path_data, ["xa_m1"], ["rx"], nperseg=2048)
path = rig.identify_path(estimate.frd(), tolerance=0.05, band_hz=(2.0, 60.0),
                         unit=estimate.unit)
print(path.table())
drawn = path.plot()
drawn.figure.savefig(OUT / "test_rig_4_path.png", dpi=80)
plt.close(drawn.figure)

# %%
# 5. Filtered-x LMS with the identified path
# ------------------------------------------
# The controller filters its reference with the identified model; the plant is the
# updated model.  Its exact step bound with that filter, then a 3 s run at 1500 rpm.
bound = pam.step_bound(update.system, 1500.0, [2.0], model=path.system)
print(f"step bound at 1500 rpm with the identified path: {bound:.3g} "
      f"(with the model's own path: {pam.step_bound(update.system, 1500.0, [2.0]):.3g})")
t = np.arange(0.0, 3.0, 2e-4)
with warnings.catch_warnings():
    warnings.simplefilter("ignore", RuntimeWarning)        # a short run, said in its message
    run = pam.fxlms(update.system, t, 1500.0, {2.0: (100.0, 0.0)}, model=path.system)
print(f"FxLMS: roll at the 2nd order reduced by {run.order_reductions()['rx'][2.0]:.1f} dB "
      "over the run")

# %%
# 6. Orders of the run-up
# -----------------------
# The speed from the tacho (one sine per revolution), the 2nd and 4th orders of the roll,
# and the roll's map over speed and frequency.
runup = rig.read_channels(files["runup"])
pulses = rig.tacho_pulses(runup.t, runup["tacho"], 1)
speed = pulses.rpm(runup.t)
track = pam.track_orders(runup.t, runup["rx"], speed, [2.0, 4.0], revolutions=4.0,
                         name="rx", unit="rad", angle=pulses.angle(runup.t))
peak = track.rpm[np.argmax(np.abs(track.phasors[0]))]
print(f"the 2nd order of the roll peaks at {peak:.0f} rpm ({2 * peak / 60:.1f} Hz)")
drawn = rig.rpm_frequency_map(runup, "rx", speed, nperseg=512).plot()
drawn.figure.savefig(OUT / "test_rig_5_map.png", dpi=80)
plt.close(drawn.figure)
