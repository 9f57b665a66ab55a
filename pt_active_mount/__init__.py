"""pt_active_mount: 6-DOF powertrain mounting systems with spectrally-varying passive and
active mounts, built on the Python Control Systems Library.

Everything public is importable from this namespace; see ``docs/`` for the
theory and the sign conventions.
"""

from .actuator import (ActuatorDesign, OrderTracking, PhaseMap, design_actuator, engine_order,
                       order_tracking, phase_map, phase_sweep)
from .body import DOF_NAMES, RigidBody
from .catalog import example, example_names
from .decoupling import (Axis, Condition, DecouplingReport, ElasticAxes, decoupling_conditions,
                         decoupling_report, elastic_axes, elastic_centre, elastic_roll_axis,
                         response_decoupling_index, roll_purity, torque_roll_axis)
from .elements import (ActiveElement, ActiveHydraulic, ActiveHydraulicCoefficients, Element,
                       Hydraulic, HydraulicCoefficients, ParallelActive, Rational, Rubber,
                       as_element)
from .errors import ModelError, ModelTypeError, SystemFileError
from .fitting import CANDIDATE_ORDERS, StiffnessFit, fit_dynamic_stiffness
from .geometry import (euler_angles, point_displacement_matrix, principal_kinematics,
                       rotation_matrix, skew)
from .measured import FrequencyDomainElement, MeasuredStiffness, StructuralDamping
from .measurements import SAMPLES, parse_measurement, read_measurement, sample_data
from .modal import (DOMINANT_FRACTION, Mode, ModeSet, complex_modes, kinetic_energy_fractions,
                    real_modes)
from .modeshapes import animate_mode, equivalent_box, plot_axes, plot_mode_sheet, plot_mode_shape
from .mounts import AXES, Mount, rubber_mount
from .optimise import LayoutOptimisation, layout_objective, optimise_layout
from .parameters import get_parameter, parameter_names, scale_element, with_parameters
from .plots import (plot_design, plot_energy_matrix, plot_fit, plot_motions, plot_mount_forces,
                    plot_optimisation, plot_phase_map, plot_rpm_order_map, plot_time_response)
from .report import write_report
from .response import (BASE_LOAD_NAMES, METHODS, HarmonicResponse, frequency_response,
                       harmonic_response, transmissibility)
from .robustness import ToleranceStudy, tolerance_study
from .static import STANDARD_GRAVITY, StaticResult, static_analysis
from .sweep import SweepResult, sweep
from .sysfile import ELEMENT_TYPES, FORMAT_VERSION, dumps, load, loads, save
from .timedomain import (crank_angle, engine_torque, firing_orders, harmonic_command, rpm_order_map,
                         rpm_ramp, simulate, start_stop, time_grid)
from .system import EXTERNAL_INPUTS, ExtendedMatrices, FirstOrderForm, MountingSystem

__version__ = "0.1.0"

__all__ = [
    # model
    "RigidBody", "DOF_NAMES", "Mount", "rubber_mount", "AXES", "MountingSystem",
    "EXTERNAL_INPUTS", "FirstOrderForm", "ExtendedMatrices", "example", "example_names",
    # elements
    "Element", "ActiveElement", "Rubber", "Rational", "Hydraulic", "HydraulicCoefficients",
    "ActiveHydraulic", "ActiveHydraulicCoefficients", "ParallelActive", "as_element",
    "FrequencyDomainElement", "MeasuredStiffness", "StructuralDamping",
    # geometry
    "rotation_matrix", "euler_angles", "skew", "point_displacement_matrix",
    "principal_kinematics",
    # modes
    "Mode", "ModeSet", "complex_modes", "real_modes", "kinetic_energy_fractions",
    "DOMINANT_FRACTION",
    # responses
    "frequency_response", "harmonic_response", "transmissibility", "HarmonicResponse",
    "METHODS", "BASE_LOAD_NAMES",
    # actuator design
    "design_actuator", "ActuatorDesign", "phase_map", "phase_sweep", "PhaseMap",
    "engine_order", "order_tracking", "OrderTracking",
    # decoupling
    "torque_roll_axis", "elastic_centre", "elastic_axes", "elastic_roll_axis", "roll_purity",
    "response_decoupling_index", "decoupling_conditions", "decoupling_report", "Axis",
    "ElasticAxes", "Condition", "DecouplingReport",
    "optimise_layout", "layout_objective", "LayoutOptimisation", "tolerance_study",
    "ToleranceStudy",
    # statics
    "static_analysis", "StaticResult", "STANDARD_GRAVITY",
    # time domain
    "simulate", "engine_torque", "firing_orders", "crank_angle", "rpm_ramp", "start_stop",
    "harmonic_command", "rpm_order_map", "time_grid",
    # figures
    "plot_motions", "plot_mount_forces", "plot_design", "plot_phase_map", "plot_time_response",
    "plot_rpm_order_map", "plot_energy_matrix", "plot_optimisation", "plot_axes", "plot_fit",
    "plot_mode_shape",
    "plot_mode_sheet", "animate_mode", "equivalent_box",
    # parameters
    "parameter_names", "get_parameter", "with_parameters", "scale_element",
    # sweeps
    "sweep", "SweepResult",
    # measured data
    "read_measurement", "parse_measurement", "sample_data", "SAMPLES", "fit_dynamic_stiffness",
    "StiffnessFit", "CANDIDATE_ORDERS",
    # report
    "write_report",
    # files and errors
    "load", "loads", "save", "dumps", "FORMAT_VERSION", "ELEMENT_TYPES",
    "ModelError", "ModelTypeError", "SystemFileError",
]
