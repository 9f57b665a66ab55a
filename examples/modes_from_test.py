"""Beyond the paper: modes from the measured FRFs of the shipped campaign, against the model
=========================================================================================

The campaign's UFF file holds 24 accelerances (12 accelerometer DOFs over a shaker along +Z
and +Y, 2-60 Hz, 2 % noise). `rig.identify_modes` finds the modes in them (LSCF poles over
the model orders, the stabilisation, the physical poles picked without help, LSFD shapes);
the stabilisation diagram shows how, the MAC against the model what they are.  It runs
headless::

    python examples/modes_from_test.py [OUTPUT_DIR]
"""

# %%
# Identify the modes
# ------------------
import pathlib
import sys
import warnings

import matplotlib

matplotlib.use("Agg")
import pt_active_mount as pam  # noqa: E402
from pt_active_mount import rig  # noqa: E402

OUT = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
OUT.mkdir(parents=True, exist_ok=True)
test = rig.read_uff(rig.sample_campaign()["uff"])
ema = rig.identify_modes(test, band_hz=(3.0, 60.0))
print(ema.table())

# %%
# The stabilisation diagram
# -------------------------
# Each order's poles in the band, by what is stable; the selected modes as lines.
cplt = ema.plot()
cplt.figure.savefig(OUT / "stabilisation.png", dpi=110)

# %%
# Against the model
# -----------------
# The identified modes pair with the nominal model's by MAC, as a file's modes do; the
# frequency errors are what the updating (`rig.update_model`) would work on.
with warnings.catch_warnings():
    warnings.simplefilter("ignore", pam.PlausibilityWarning)
    correlation = rig.correlate_modes(pam.example("park-singh-active"), ema.modes)
print(correlation.table())
correlation.plot().figure.savefig(OUT / "mac_identified.png", dpi=110)
