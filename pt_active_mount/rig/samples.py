"""The shipped synthetic test campaign, to learn the test-rig loop on (``docs/test-rig.md``).

It was made from a perturbed variant of ``park-singh-active`` plus measurement noise; the
perturbation is known to the package's tests only (``tests/campaign.py``), so what the loop
recovers from it is checked against something the loop never saw.
"""

from __future__ import annotations

import importlib.resources
import pathlib

__all__ = ["sample_campaign"]


def sample_campaign() -> dict:
    """The paths of the shipped synthetic test campaign's files.

    Returns
    -------
    dict
        ``"uff"``: nodes, six measured modes and 24 accelerances over a shaker force (UFF,
        in mm); ``"path"``: 60 s of a random actuator command and the roll it made (the
        secondary path's measurement, channel CSV); ``"runup"``: a 600-3000 rpm run-up with a
        one-pulse-per-revolution tacho and the roll (channel CSV); ``"vehicle"``: the same
        powertrain on a made-up vehicle body, for transfer path analysis (UFF, SI): the body's
        receptances with the powertrain removed and the operational responses at both sides
        of each mount, six indicators and the seat (nodes 11-14 powertrain side, 101-104
        body side, 201-206 indicators, 301 seat).

    See Also
    --------
    read_uff : read the first
    read_channels : read the others

    Examples
    --------
    >>> from pt_active_mount import rig
    >>> sorted(rig.sample_campaign())
    ['path', 'runup', 'uff', 'vehicle']
    """
    folder = pathlib.Path(str(importlib.resources.files("pt_active_mount.rig") / "data"))
    return {"uff": folder / "campaign.uff", "path": folder / "campaign_path.csv",
            "runup": folder / "campaign_runup.csv", "vehicle": folder / "vehicle_tpa.uff"}
