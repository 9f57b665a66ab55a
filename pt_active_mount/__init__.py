"""pt_active_mount: 6-DOF powertrain mounting systems with spectrally-varying passive and
active mounts, built on the Python Control Systems Library.

Unit strings (`pt_active_mount.units`) are read at every edge a user types into, the
constructors included.  The package is layered; data flows one way, and each layer imports only from
the layers before it (a test keeps it so):

1. `pt_active_mount.elements`: mount elements, K(s) = force / compression;
2. `pt_active_mount.model`: body, mounts, kinematics, the system and its arrays;
3. `pt_active_mount.formulations`: first-order form, extended matrices, state space;
4. `pt_active_mount.analyses`: modes, responses, statics, decoupling, actuator, time domain;
5. `pt_active_mount.studies`: sweeps, layout optimisation, tolerance studies;
6. `pt_active_mount.io`: system files, measurement files, built-in examples;
7. `pt_active_mount.presentation`: figures, the report, the command line.

Everything public is importable from this namespace; see ``docs/architecture.md``
for the map from the paper's equations to the functions and ``docs/conventions.md``
for the sign conventions.
"""

import importlib
from importlib.metadata import PackageNotFoundError
from importlib.metadata import version as _version

try:
    __version__ = _version("pt_active_mount")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0+unknown"

#: The subpackages and top-level modules, imported when first used (``pam.analyses``).
_SUBPACKAGES = ("analyses", "core", "elements", "errors", "formulations", "io", "model",
                "presentation", "results", "rig", "studies", "units", "validation")

#: Every name a user calls and the module that defines it: the namespace loads lazily
#: (SPEC 1), so that ``import pt_active_mount`` (and ``pt-active-mount --version``) imports
#: neither python-control nor scipy until a name that needs them is used.  The kernels those
#: who build on the package use are in `pt_active_mount.core`; a module's other public names
#: are its interface to the rest of the package (a test keeps both rules).
_EXPORTS = {
    # errors
    "ModelError": "errors",
    "ModelTypeError": "errors",
    "SystemFileError": "errors",
    "OutputError": "errors",
    "ExecutorError": "errors",
    "NonPassiveWarning": "errors",
    "PlausibilityWarning": "errors",
    "PartialFileWarning": "errors",
    # units
    "to_si": "units",
    # results
    "Result": "results",
    "Table": "results",
    # elements.base
    "Element": "elements.base",
    "ActiveElement": "elements.base",
    "passivity": "elements.base",
    # elements.tables
    "FrequencyDomainElement": "elements.tables",
    "MeasuredStiffness": "elements.tables",
    "StructuralDamping": "elements.tables",
    "AmplitudeDependentStiffness": "elements.tables",
    # elements.analytic
    "Rubber": "elements.analytic",
    "Rational": "elements.analytic",
    "ParallelActive": "elements.analytic",
    # elements.hydraulic
    "Hydraulic": "elements.hydraulic",
    "HydraulicCoefficients": "elements.hydraulic",
    "ActiveHydraulic": "elements.hydraulic",
    "ActiveHydraulicCoefficients": "elements.hydraulic",
    # elements.fitting
    "fit_dynamic_stiffness": "elements.fitting",
    "StiffnessFit": "elements.fitting",
    "fit_amplitude_tables": "elements.fitting",
    # elements.static_curves
    "StaticCurve": "elements.static_curves",
    "SnubberCurve": "elements.static_curves",
    "ForceDeflectionTable": "elements.static_curves",
    # elements.actuators
    "VoiceCoilActuator": "elements.actuators",
    "InertialActuator": "elements.actuators",
    # model.body
    "RigidBody": "model.body",
    "PlacedBody": "model.body",
    "DOF_NAMES": "model.body",
    "AXES": "model.body",
    # model.engine
    "Engine": "model.engine",
    "engine_order": "model.engine",
    # model.mounts
    "Mount": "model.mounts",
    "rubber_mount": "model.mounts",
    # model.system
    "MountingSystem": "model.system",
    # model.parameters
    "parameter_names": "model.parameters",
    "get_parameter": "model.parameters",
    "with_parameters": "model.parameters",
    "scale_element": "model.parameters",
    # model.receivers
    "ModalReceiver": "model.receivers",
    "LTIReceiver": "model.receivers",
    "ReceptanceReceiver": "model.receivers",
    # formulations.statespace
    "state_space": "formulations.statespace",
    # analyses.modes
    "Mode": "analyses.modes",
    "ModeSet": "analyses.modes",
    "complex_modes": "analyses.modes",
    "real_modes": "analyses.modes",
    # analyses.frequency
    "frf": "analyses.frequency",
    "transmissibility": "analyses.frequency",
    "base_transmissibility": "analyses.frequency",
    # analyses.harmonic
    "harmonic_response": "analyses.harmonic",
    "HarmonicResponse": "analyses.harmonic",
    # analyses.statics
    "static_analysis": "analyses.statics",
    "StaticResult": "analyses.statics",
    # analyses.decoupling
    "torque_roll_axis": "analyses.decoupling",
    "elastic_axes": "analyses.decoupling",
    "elastic_roll_axis": "analyses.decoupling",
    "decoupling_conditions": "analyses.decoupling",
    "DecouplingReport": "analyses.decoupling",
    "decoupling_report": "analyses.decoupling",
    # analyses.actuator
    "design_actuator": "analyses.actuator",
    "ActuatorDesign": "analyses.actuator",
    # analyses.phase_map
    "phase_sweep": "analyses.phase_map",
    "phase_map": "analyses.phase_map",
    "PhaseMap": "analyses.phase_map",
    # analyses.run_design
    "design_along_run": "analyses.run_design",
    "RunDesign": "analyses.run_design",
    # analyses.transfer_paths
    "path_contributions": "analyses.transfer_paths",
    "order_path_contributions": "analyses.transfer_paths",
    "PathContributions": "analyses.transfer_paths",
    # analyses.engine
    "time_grid": "analyses.engine",
    "crank_angle": "analyses.engine",
    "firing_orders": "analyses.engine",
    "engine_torque": "analyses.engine",
    "rpm_ramp": "analyses.engine",
    "start_stop": "analyses.engine",
    # analyses.timedomain
    "TimeResponse": "analyses.timedomain",
    "harmonic_command": "analyses.timedomain",
    "simulate": "analyses.timedomain",
    "rpm_order_map": "analyses.timedomain",
    "track_orders": "analyses.timedomain",
    "OrderTrack": "analyses.timedomain",
    # analyses.load_cases
    "LoadCase": "analyses.load_cases",
    "LoadCaseResult": "analyses.load_cases",
    "LoadCaseStudy": "analyses.load_cases",
    "solve_load_cases": "analyses.load_cases",
    # analyses.feedback
    "close_loop": "analyses.feedback",
    "loop_transfer": "analyses.feedback",
    "sensitivity": "analyses.feedback",
    "port_margins": "analyses.feedback",
    "with_actuators": "analyses.feedback",
    "with_sensors": "analyses.feedback",
    # analyses.secondary
    "secondary_path": "analyses.secondary",
    "secondary_path_fir": "analyses.secondary",
    "secondary_path_table": "analyses.secondary",
    # analyses.adaptive
    "fxlms": "analyses.adaptive",
    "FxlmsResult": "analyses.adaptive",
    "step_bound": "analyses.adaptive",
    # analyses.settings
    "analysis_settings": "analyses.settings",
    "AnalysisSettings": "analyses.settings",
    # studies.sweeps
    "sweep": "studies.sweeps",
    "SweepResult": "studies.sweeps",
    # studies.optimisation
    "optimise_layout": "studies.optimisation",
    "LayoutOptimisation": "studies.optimisation",
    # studies.placement
    "place_actuators": "studies.placement",
    "ActuatorPlacement": "studies.placement",
    # studies.tolerances
    "tolerance_study": "studies.tolerances",
    "ToleranceStudy": "studies.tolerances",
    # io.system_file
    "read_system": "io.system_file",
    "parse_system": "io.system_file",
    "write_system": "io.system_file",
    "format_system": "io.system_file",
    # io.measurements
    "read_measurement": "io.measurements",
    "parse_measurement": "io.measurements",
    "read_amplitude_tables": "io.measurements",
    "parse_amplitude_tables": "io.measurements",
    "sample_data": "io.measurements",
    # io.examples
    "example": "io.examples",
    "example_names": "io.examples",
    # io.nastran
    "format_nastran": "io.nastran",
    "write_nastran": "io.nastran",
    # io.adams
    "format_adams": "io.adams",
    "write_adams": "io.adams",
    # io.load_case_file
    "read_load_cases": "io.load_case_file",
    "LoadCaseFile": "io.load_case_file",
    "parse_load_cases": "io.load_case_file",
    # io.receptance_file
    "read_receptance": "io.receptance_file",
    "write_receptance": "io.receptance_file",
    # presentation: response_plots, actuator_plots, time_plots, model_plots, study_plots
    "plot_motions": "presentation.response_plots",
    "plot_mount_forces": "presentation.response_plots",
    "plot_design": "presentation.actuator_plots",
    "plot_phase_map": "presentation.actuator_plots",
    "plot_time_response": "presentation.time_plots",
    "plot_rpm_order_map": "presentation.time_plots",
    "plot_energy_matrix": "presentation.model_plots",
    "plot_optimisation": "presentation.study_plots",
    "plot_fit": "presentation.model_plots",
    "plot_static": "presentation.model_plots",
    "plot_tolerance_study": "presentation.study_plots",
    "plot_sweep": "presentation.study_plots",
    "plot_order_track": "presentation.time_plots",
    "plot_fxlms": "presentation.actuator_plots",
    "plot_acceleration_levels": "presentation.response_plots",
    # presentation.tpa_plots
    "plot_path_contributions": "presentation.tpa_plots",
    "plot_placement": "presentation.tpa_plots",
    # presentation.mode_shapes
    "plot_mode_shape": "presentation.mode_shapes",
    "plot_mode_sheet": "presentation.mode_shapes",
    "animate_mode": "presentation.mode_shapes",
    "plot_axes": "presentation.mode_shapes",
    # presentation.report
    "write_report": "presentation.report",
}

__all__ = list(_EXPORTS)


def __getattr__(name):
    module = _EXPORTS.get(name)
    if module is not None:
        value = getattr(importlib.import_module(f"{__name__}.{module}"), name)
    elif name in _SUBPACKAGES:
        value = importlib.import_module(f"{__name__}.{name}")
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    globals()[name] = value          # found once: a plain attribute from then on
    return value


def __dir__():
    return sorted(set(globals()) | set(_EXPORTS) | set(_SUBPACKAGES))
