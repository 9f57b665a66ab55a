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
_SUBPACKAGES = ("analyses", "elements", "errors", "formulations", "io", "model",
                "presentation", "results", "studies", "units", "validation")

#: Every public name and the module that defines it: the namespace loads lazily (SPEC 1),
#: so that ``import pt_active_mount`` (and ``pt-active-mount --version``) imports neither
#: python-control nor scipy until a name that needs them is used.  A test keeps this table
#: equal to the modules' own ``__all__``.
_EXPORTS = {
    # errors
    "ModelError": "errors",
    "ModelTypeError": "errors",
    "SystemFileError": "errors",
    "OutputError": "errors",
    "ExecutorError": "errors",
    "NonPassiveWarning": "errors",
    "PlausibilityWarning": "errors",
    # units
    "to_si": "units",
    "unit_factor": "units",
    "with_units": "units",
    # validation
    "MAX_FREQUENCIES": "validation",
    "MAX_TIME_STEPS": "validation",
    # results
    "Result": "results",
    "Table": "results",
    "magnitude_text": "results",
    "ZERO_TEXT": "results",
    # elements.base
    "Element": "elements.base",
    "ActiveElement": "elements.base",
    "Realisation": "elements.base",
    "Passivity": "elements.base",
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
    "as_element": "elements.analytic",
    # elements.hydraulic
    "Hydraulic": "elements.hydraulic",
    "HydraulicCoefficients": "elements.hydraulic",
    "ActiveHydraulic": "elements.hydraulic",
    "ActiveHydraulicCoefficients": "elements.hydraulic",
    # elements.fitting
    "fit_dynamic_stiffness": "elements.fitting",
    "StiffnessFit": "elements.fitting",
    "CANDIDATE_ORDERS": "elements.fitting",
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
    "MAIN_BODY": "model.body",
    "BASE": "model.body",
    # model.engine
    "Engine": "model.engine",
    "engine_order": "model.engine",
    # model.kinematics
    "rotation_matrix": "model.kinematics",
    "rotation_matrices": "model.kinematics",
    "euler_angles": "model.kinematics",
    "skew": "model.kinematics",
    "point_displacement_matrix": "model.kinematics",
    "principal_kinematics": "model.kinematics",
    "mount_kinematics": "model.kinematics",
    # model.mounts
    "Mount": "model.mounts",
    "rubber_mount": "model.mounts",
    "AXES": "model.mounts",
    "MAX_ANGLE_DEG": "model.mounts",
    # model.assembly
    "Assembly": "model.assembly",
    "SlotStack": "model.assembly",
    "polynomial_values": "model.assembly",
    "BASE_AXES": "model.assembly",
    "BASE_PORTS": "model.assembly",
    "EXTERNAL_INPUTS": "model.assembly",
    # model.system
    "MountingSystem": "model.system",
    "ElementSlot": "model.system",
    "require_system": "model.system",
    # model.parameters
    "parameter_names": "model.parameters",
    "get_parameter": "model.parameters",
    "with_parameters": "model.parameters",
    "scale_element": "model.parameters",
    "parse_parameter": "model.parameters",
    "Parameter": "model.parameters",
    "element_with": "model.parameters",
    "parameter_unit": "model.parameters",
    # model.receivers
    "ModalReceiver": "model.receivers",
    "LTIReceiver": "model.receivers",
    "ReceptanceReceiver": "model.receivers",
    "RECEIVER_AXES": "model.receivers",
    "receiver_signal": "model.receivers",
    # formulations.first_order
    "FirstOrderForm": "formulations.first_order",
    "first_order_form": "formulations.first_order",
    "first_order_matrices": "formulations.first_order",
    "first_order_ports": "formulations.first_order",
    "first_order_base_ports": "formulations.first_order",
    "proper_base_inputs": "formulations.first_order",
    # formulations.extended
    "ExtendedMatrices": "formulations.extended",
    "extended_matrices": "formulations.extended",
    "extended_matrices_batch": "formulations.extended",
    # formulations.statespace
    "state_space": "formulations.statespace",
    "base_ports": "formulations.statespace",
    # analyses.modes
    "Mode": "analyses.modes",
    "ModeSet": "analyses.modes",
    "ModalSolution": "analyses.modes",
    "solve_modes": "analyses.modes",
    "complex_modes": "analyses.modes",
    "real_modes": "analyses.modes",
    "kinetic_energy_fractions": "analyses.modes",
    "DOMINANT_FRACTION": "analyses.modes",
    # analyses.responses
    "frequency_response": "analyses.responses",
    "harmonic_response": "analyses.responses",
    "transmissibility": "analyses.responses",
    "base_transmissibility": "analyses.responses",
    "HarmonicResponse": "analyses.responses",
    "METHODS": "analyses.responses",
    "BASE_LOAD_NAMES": "analyses.responses",
    "GROUND_INPUTS": "analyses.responses",
    "ACCELERATION_REFERENCE": "analyses.responses",
    "input_loads": "analyses.responses",
    "receptance": "analyses.responses",
    "direct_motions": "analyses.responses",
    "symmetric_solve": "analyses.responses",
    "symmetric_inverse": "analyses.responses",
    "phase_deg": "analyses.responses",
    "signal_unit": "analyses.responses",
    "ROUNDOFF": "analyses.responses",
    "without_roundoff": "analyses.responses",
    "roundoff_scale": "analyses.responses",
    "check_frequencies": "analyses.responses",
    "require_stable": "analyses.responses",
    # analyses.statics
    "static_analysis": "analyses.statics",
    "StaticResult": "analyses.statics",
    "STANDARD_GRAVITY": "analyses.statics",
    "displacement_text": "analyses.statics",
    # analyses.decoupling
    "Axis": "analyses.decoupling",
    "torque_roll_axis": "analyses.decoupling",
    "tra_directions": "analyses.decoupling",
    "roll_alignment": "analyses.decoupling",
    "elastic_centre": "analyses.decoupling",
    "ElasticAxes": "analyses.decoupling",
    "elastic_axes": "analyses.decoupling",
    "elastic_roll_axis": "analyses.decoupling",
    "roll_purity": "analyses.decoupling",
    "response_decoupling_index": "analyses.decoupling",
    "Condition": "analyses.decoupling",
    "decoupling_conditions": "analyses.decoupling",
    "DecouplingReport": "analyses.decoupling",
    "decoupling_report": "analyses.decoupling",
    # analyses.actuator
    "design_actuator": "analyses.actuator",
    "ActuatorDesign": "analyses.actuator",
    "phase_sweep": "analyses.actuator",
    "phase_map": "analyses.actuator",
    "PhaseMap": "analyses.actuator",
    "design_along_run": "analyses.actuator",
    "RunDesign": "analyses.actuator",
    "CANCELLATION_FLOOR": "analyses.actuator",
    "REDUCTION_CAP_DB": "analyses.actuator",
    "PLAUSIBLE_STROKE": "analyses.actuator",
    # analyses.engine
    "time_grid": "analyses.engine",
    "crank_angle": "analyses.engine",
    "firing_orders": "analyses.engine",
    "engine_torque": "analyses.engine",
    "rpm_ramp": "analyses.engine",
    "start_stop": "analyses.engine",
    "check_sampling": "analyses.engine",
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
    "RESIDUAL_TOLERANCE": "analyses.load_cases",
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
    "STEP_BOUND": "analyses.adaptive",
    "step_bound": "analyses.adaptive",
    # analyses.substructuring
    "substructured_response": "analyses.substructuring",
    # analyses.settings
    "analysis_settings": "analyses.settings",
    "AnalysisSettings": "analyses.settings",
    "DEFAULT_STROKE": "analyses.settings",
    "DEFAULT_TORQUE": "analyses.settings",
    # studies.sweeps
    "sweep": "studies.sweeps",
    "SweepResult": "studies.sweeps",
    "MAX_VARIANTS": "studies.sweeps",
    # studies.optimisation
    "optimise_layout": "studies.optimisation",
    "LayoutOptimisation": "studies.optimisation",
    "layout_objective": "studies.optimisation",
    "optimiser_message": "studies.optimisation",
    # studies.tolerances
    "tolerance_study": "studies.tolerances",
    "ToleranceStudy": "studies.tolerances",
    # io.files
    "write_atomic": "io.files",
    "output_path": "io.files",
    "read_text": "io.files",
    # io.system_file
    "load": "io.system_file",
    "loads": "io.system_file",
    "save": "io.system_file",
    "dumps": "io.system_file",
    "FORMAT_VERSION": "io.system_file",
    "ELEMENT_TYPES": "io.system_file",
    # io.measurements
    "read_measurement": "io.measurements",
    "parse_measurement": "io.measurements",
    "read_amplitude_tables": "io.measurements",
    "parse_amplitude_tables": "io.measurements",
    "sample_data": "io.measurements",
    "SAMPLES": "io.measurements",
    "COLUMN_NAMES": "io.measurements",
    # io.examples
    "example": "io.examples",
    "example_names": "io.examples",
    # io.nastran
    "nastran_deck": "io.nastran",
    "write_nastran": "io.nastran",
    "parse_bulk_data": "io.nastran",
    "BulkCard": "io.nastran",
    "UNIT_SYSTEMS": "io.nastran",
    "element_rates": "io.nastran",
    # io.adams
    "adams_dataset": "io.adams",
    "write_adams": "io.adams",
    # io.load_case_file
    "parse_load_cases": "io.load_case_file",
    "read_load_cases": "io.load_case_file",
    "LoadCaseFile": "io.load_case_file",
    # io.receptance_file
    "read_receptance": "io.receptance_file",
    "write_receptance": "io.receptance_file",
    "RECEPTANCE_COLUMNS": "io.receptance_file",
    # presentation.plots
    "plot_motions": "presentation.plots",
    "plot_mount_forces": "presentation.plots",
    "plot_design": "presentation.plots",
    "plot_phase_map": "presentation.plots",
    "plot_time_response": "presentation.plots",
    "plot_rpm_order_map": "presentation.plots",
    "plot_energy_matrix": "presentation.plots",
    "plot_optimisation": "presentation.plots",
    "plot_fit": "presentation.plots",
    "plot_static": "presentation.plots",
    "plot_tolerance_study": "presentation.plots",
    "plot_sweep": "presentation.plots",
    "figure_bytes": "presentation.plots",
    "save_figure": "presentation.plots",
    "REDUCTION_SHOWN_DB": "presentation.plots",
    "plot_order_track": "presentation.plots",
    "plot_fxlms": "presentation.plots",
    "plot_acceleration_levels": "presentation.plots",
    # presentation.mode_shapes
    "equivalent_box": "presentation.mode_shapes",
    "plot_mode_shape": "presentation.mode_shapes",
    "plot_mode_sheet": "presentation.mode_shapes",
    "animate_mode": "presentation.mode_shapes",
    "plot_axes": "presentation.mode_shapes",
    # presentation.report
    "write_report": "presentation.report",
    "REPORT_MARKER": "presentation.report",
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
