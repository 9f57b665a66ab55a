"""The test rig: measured data in, the model correlated and updated, the secondary path
identified.

Test data arrive as UFF files (`read_uff`: FRFs, time histories, modes, nodes, units) or
channel CSVs with a time column (`read_channels`).  From time data: FRF estimates with
coherence (`estimate_frf`), the engine speed from a tacho (`rpm_from_tacho`), order cuts
(`pt_active_mount.track_orders`) and rpm x frequency maps (`rpm_frequency_map`).  A
measured FRF matrix becomes a stable named state space (`identify_path`) for
`pt_active_mount.fxlms`, `pt_active_mount.step_bound` and `pt_active_mount.close_loop`.
Model and test are compared at the test's points (`correlate_modes`: MAC, pairs,
frequency errors; `correlate_frfs`: FRAC, dB differences), and chosen parameters are
updated to match (`update_model`).  Model results go back to the test team as UFF
(`write_uff`).  ``docs/test-rig.md`` walks through the loop.

Its modules sit between ``io`` and ``presentation`` in the layers; the names load lazily.

Examples
--------
>>> import pt_active_mount as pam
>>> from pt_active_mount import rig
>>> system = pam.example("park-singh-active")
>>> nodes = {1: (0.3, -0.2, 0.1), 2: (0.3, 0.2, 0.1), 3: (-0.3, 0.0, 0.1)}
>>> dofs = [(n, d) for n in nodes for d in (1, 2, 3)]
>>> shapes = rig.model_shapes(system, dofs, nodes)           # the model seen by the test
>>> shapes.shape
(9, 7)
"""

import importlib

#: Every name of the test-rig API and the module that defines it (loaded when first used).
_EXPORTS = {
    # rig.uff
    "read_uff": "rig.uff",
    "write_uff": "rig.uff",
    "UffData": "rig.uff",
    "UffFunction": "rig.uff",
    "dof_name": "rig.uff",
    # rig.samples
    "sample_campaign": "rig.samples",
    # rig.channels
    "ChannelData": "rig.channels",
    "read_channels": "rig.channels",
    "parse_channels": "rig.channels",
    # rig.estimation
    "estimate_frf": "rig.estimation",
    "FrfEstimate": "rig.estimation",
    # rig.speed
    "rpm_from_tacho": "rig.speed",
    "tacho_pulses": "rig.speed",
    "TachoPulses": "rig.speed",
    "rpm_frequency_map": "rig.speed",
    "RpmFrequencyMap": "rig.speed",
    # rig.path_file
    "write_path": "rig.path_file",
    "read_path": "rig.path_file",
    # rig.identification
    "identify_path": "rig.identification",
    "PathIdentification": "rig.identification",
    # rig.modal_analysis
    "identify_modes": "rig.modal_analysis",
    "ModalIdentification": "rig.modal_analysis",
    "STABILISATION_TOLERANCES": "rig.modal_analysis",
    # rig.tpa
    "mount_stiffness_forces": "rig.tpa",
    "inverse_forces": "rig.tpa",
    "OperationalForces": "rig.tpa",
    "mount_motions": "rig.tpa",
    "path_frf": "rig.tpa",
    # rig.correlation
    "MeasuredModes": "rig.correlation",
    "mac": "rig.correlation",
    "dof_rows": "rig.correlation",
    "model_shapes": "rig.correlation",
    "model_frfs": "rig.correlation",
    "correlate_modes": "rig.correlation",
    "ModeCorrelation": "rig.correlation",
    "correlate_frfs": "rig.correlation",
    "FrfCorrelation": "rig.correlation",
    # rig.updating
    "update_model": "rig.updating",
    "ModelUpdate": "rig.updating",
    # presentation.rig_plots
    "plot_mac": "presentation.rig_plots",
    "plot_frf_correlation": "presentation.rig_plots",
    "plot_identification": "presentation.rig_plots",
    "plot_rpm_frequency_map": "presentation.rig_plots",
    "plot_frf_estimate": "presentation.rig_plots",
    "plot_update": "presentation.rig_plots",
    "plot_stabilisation": "presentation.rig_plots",
    "plot_path_forces": "presentation.rig_plots",
}

__all__ = list(_EXPORTS)


def __getattr__(name):
    if name in _EXPORTS:
        value = getattr(importlib.import_module(f"pt_active_mount.{_EXPORTS[name]}"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'pt_active_mount.rig' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(__all__))
