"""Beyond the paper: which mount carries the vibration to the seat, and which to make active
==========================================================================================

``park-singh-active`` on a made-up flexible body (four modes, 21-47 Hz, shapes at the four
attachments and at a seat rail).  `path_contributions` splits the seat rail's vertical motion into what each
mount brings (complex, summing to the coupled model's motion); `order_path_contributions`
does it for the firing order over a run-up; `place_actuators` ranks every mount and axis by
what a 1 mm actuator there would buy against the roll of the powertrain on the rigid
ground.  It runs headless::

    python examples/transfer_paths.py [OUTPUT_DIR]
"""

# %%
# The paths to the seat rail
# --------------------------
import pathlib
import sys
import warnings

import matplotlib

matplotlib.use("Agg")
import numpy as np  # noqa: E402

import pt_active_mount as pam  # noqa: E402

OUT = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
OUT.mkdir(parents=True, exist_ok=True)
warnings.simplefilter("ignore", pam.PlausibilityWarning)
# shapes in 1/sqrt(kg) (modal masses of 100-400 kg at the attachments): made up, plausible
body = pam.ModalReceiver(
    [21.0, 28.0, 36.0, 47.0], [0.02, 0.02, 0.03, 0.03],
    {"m1": [[0.0, 0.01, 0.0, 0.0], [0.0, 0.0, 0.01, 0.0], [0.06, 0.05, -0.02, 0.03]],
     "m2": [[0.0, 0.01, 0.0, 0.0], [0.0, 0.0, 0.01, 0.0], [-0.06, 0.05, 0.03, -0.02]],
     "m3": [[0.0, -0.01, 0.0, 0.0], [0.0, 0.0, -0.01, 0.0], [0.06, -0.04, 0.02, 0.02]],
     "m4": [[0.0, -0.01, 0.0, 0.0], [0.0, 0.0, -0.01, 0.0], [-0.06, -0.04, -0.03, -0.03]]},
    points={"seat_rail": [[0.0, 0.002, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0],
                          [0.05, -0.04, 0.02, 0.01]]}, name="body")
car = pam.example("park-singh-active").replace(receiver=body, name="car")
f = np.linspace(5.0, 50.0, 451)
paths = pam.path_contributions(car, f, "b_seat_rail_z")
print(paths.table())
paths.plot().figure.savefig(OUT / "paths_over_frequency.png", dpi=110)
peak = float(f[np.argmax(np.abs(paths.total))])
paths.plot(f_hz=peak).figure.savefig(OUT / "paths_at_the_peak.png", dpi=110)

# %%
# The firing order over a run-up
# ------------------------------
run = pam.order_path_contributions(car, np.linspace(900.0, 3000.0, 211), 2.0,
                                   "b_seat_rail_z")
print(run.table())
run.plot().figure.savefig(OUT / "paths_over_rpm.png", dpi=110)

# %%
# Where to put an actuator
# ------------------------
ranking = pam.place_actuators(pam.example("park-singh-active"), np.linspace(900, 6000, 52),
                              orders={2.0: 100.0, 4.0: 30.0}, stroke_limit=1e-3)
print(ranking.table())
ranking.plot().figure.savefig(OUT / "placement.png", dpi=110)
