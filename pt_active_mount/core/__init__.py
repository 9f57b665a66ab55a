"""The kernels: batched building blocks for those who build on pt_active_mount.

The user API is ``pt_active_mount`` itself; this namespace holds what it is built from and
stays public for code that builds on it: the stacked complex-symmetric solver (Method I),
the magnitude-bounded least squares of the stroke-limited actuator design,
the kinematics of Eqs. (16-22), the arrays of a system or of many variants (`Assembly`), the
first-order and extended forms (Eqs. 27-30), the modal solution (Eqs. 31-32), the loads and
receptances of Method I, and the decoupling measures behind `decoupling_report`.

Its own modules (`pt_active_mount.core.linalg`, `pt_active_mount.core.least_squares`,
`pt_active_mount.core.signals`) are plain
numerics at the bottom of the layers (after ``results``); the names gathered from the model,
formulations and analyses layers load lazily from their modules, as ``pt_active_mount``'s
do, so the layers stay one-way.

Examples
--------
>>> import numpy as np
>>> import pt_active_mount as pam
>>> from pt_active_mount import core
>>> assembly = pam.example("park-singh-active").assembly()     # the arrays of Eq. (3)
>>> assembly.mass.shape
(1, 6, 6)
>>> s = 2j * np.pi * np.array([5.0, 20.0])
>>> H = core.receptance(assembly, s)                            # [s^2 M + K(s)]^-1, batched
>>> H.shape
(1, 2, 6, 6)
"""

import importlib

#: Every kernel and the module that defines it (loaded when first used).
_KERNELS = {
    # core.linalg
    "symmetric_solve": "core.linalg",
    "symmetric_inverse": "core.linalg",
    # core.least_squares
    "disk_least_squares": "core.least_squares",
    # elements.base
    "Realisation": "elements.base",
    "Passivity": "elements.base",
    # elements.analytic
    "as_element": "elements.analytic",
    # model.kinematics
    "rotation_matrix": "model.kinematics",
    "rotation_matrices": "model.kinematics",
    "euler_angles": "model.kinematics",
    "skew": "model.kinematics",
    "point_displacement_matrix": "model.kinematics",
    "principal_kinematics": "model.kinematics",
    "mount_kinematics": "model.kinematics",
    # model.assembly
    "Assembly": "model.assembly",
    "SlotStack": "model.assembly",
    "polynomial_values": "model.assembly",
    # model.system
    "ElementSlot": "model.system",
    # model.parameters
    "Parameter": "model.parameters",
    # formulations.first_order
    "FirstOrderForm": "formulations.first_order",
    "first_order_form": "formulations.first_order",
    "first_order_matrices": "formulations.first_order",
    "first_order_ports": "formulations.first_order",
    "first_order_base_ports": "formulations.first_order",
    # formulations.extended
    "ExtendedMatrices": "formulations.extended",
    "extended_matrices": "formulations.extended",
    "extended_matrices_batch": "formulations.extended",
    # formulations.statespace
    "base_ports": "formulations.statespace",
    # analyses.modes
    "ModalSolution": "analyses.modes",
    "solve_modes": "analyses.modes",
    "kinetic_energy_fractions": "analyses.modes",
    # analyses.methods
    "input_loads": "analyses.methods",
    "receptance": "analyses.methods",
    "direct_motions": "analyses.methods",
    # analyses.substructuring
    "substructured_response": "analyses.substructuring",
    # analyses.decoupling
    "Axis": "analyses.decoupling",
    "ElasticAxes": "analyses.decoupling",
    "Condition": "analyses.decoupling",
    "tra_directions": "analyses.decoupling",
    "elastic_centre": "analyses.decoupling",
    "roll_alignment": "analyses.decoupling",
    "roll_purity": "analyses.decoupling",
    "response_decoupling_index": "analyses.decoupling",
}

__all__ = list(_KERNELS)


def __getattr__(name):
    module = _KERNELS.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f"pt_active_mount.{module}"), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_KERNELS))
