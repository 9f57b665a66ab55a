"""pt_active_mount: 6-DOF powertrain mounting systems with spectrally-varying passive and
active mounts, built on the Python Control Systems Library.

Everything public is importable from this namespace; see ``docs/`` for the
theory and the sign conventions.
"""

from .actuator import (ActuatorDesign, OrderTracking, PhaseMap, design_actuator, engine_order,
                       order_tracking, phase_map, phase_sweep)
from .body import DOF_NAMES, RigidBody
from .catalog import example, example_names
from .elements import (ActiveElement, ActiveHydraulic, ActiveHydraulicCoefficients, Element,
                       Hydraulic, HydraulicCoefficients, ParallelActive, Rational, Rubber,
                       as_element)
from .errors import ModelError, ModelTypeError, SystemFileError
from .geometry import (euler_angles, point_displacement_matrix, principal_kinematics,
                       rotation_matrix, skew)
from .measured import FrequencyDomainElement, MeasuredStiffness, StructuralDamping
from .modal import (DOMINANT_FRACTION, Mode, ModeSet, complex_modes, kinetic_energy_fractions,
                    real_modes)
from .modeshapes import animate_mode, equivalent_box, plot_mode_sheet, plot_mode_shape
from .mounts import AXES, Mount, rubber_mount
from .system import EXTERNAL_INPUTS, ExtendedMatrices, FirstOrderForm, MountingSystem
from .plots import plot_design, plot_motions, plot_mount_forces, plot_phase_map
from .response import (BASE_LOAD_NAMES, METHODS, HarmonicResponse, frequency_response,
                       harmonic_response, transmissibility)
from .static import STANDARD_GRAVITY, StaticResult, static_analysis
from .sysfile import ELEMENT_TYPES, FORMAT_VERSION, dumps, load, loads, save

__version__ = "0.1.0"

__all__ = [
    "ActuatorDesign", "OrderTracking", "PhaseMap", "design_actuator", "engine_order",
    "order_tracking", "phase_map", "phase_sweep",
    "DOF_NAMES", "RigidBody", "example", "example_names", "ActiveElement", "ActiveHydraulic",
    "ActiveHydraulicCoefficients", "Element", "Hydraulic", "HydraulicCoefficients",
    "ParallelActive", "Rational", "Rubber", "as_element", "ModelError", "ModelTypeError",
    "SystemFileError", "euler_angles", "point_displacement_matrix", "principal_kinematics",
    "rotation_matrix", "skew", "DOMINANT_FRACTION", "Mode", "ModeSet", "complex_modes",
    "kinetic_energy_fractions", "real_modes", "AXES", "Mount", "rubber_mount",
    "EXTERNAL_INPUTS", "ExtendedMatrices", "FirstOrderForm", "MountingSystem",
    "FrequencyDomainElement", "MeasuredStiffness", "StructuralDamping", "ELEMENT_TYPES", "FORMAT_VERSION", "dumps", "load", "loads", "save",
]
