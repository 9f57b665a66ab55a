"""Frequency responses three ways (Method I, Method II of Eq. 33, python-control's state
space) as named `control.FrequencyResponseData`, and transmissibilities.

All three are vectorised over frequency.  Frequencies are in Hz at the interface;
``omega = 2 pi f`` inside.
"""

from __future__ import annotations


import control
import numpy as np

from ..errors import ModelError
from ..model.system import require_system
from .methods import _BASE_LOAD_NAMES, _GROUND_INPUTS, _evaluate_response

__all__ = ["frf", "transmissibility", "base_transmissibility"]


def frf(system, f_hz, inputs=None, outputs=None,
        method: str = "modal") -> control.FrequencyResponseData:
    """Frequency response of a mounting system, by any of three methods.

    Parameters
    ----------
    system : MountingSystem
    f_hz : array_like
        Frequencies in Hz (finite, >= 0).
    inputs, outputs : list of str, optional
        Signal names (default all): inputs ``T``, ``Fx``..``Mz``, ``xa_<mount>``
        (default), and on request base motion: ``xb_<mount>_<x|y|z>`` and
        ``xb_x``, ``xb_y``, ``xb_z`` (m, see ``docs/ports.md``); outputs ``x``..``rz``,
        ``F_<mount>_<axis>``, ``x_<point>``... (default), and on request the
        load into the base, ``base_Fx``..``base_Mz``.
    method : {"modal", "direct", "state-space"}
        Method II (modal expansion, Eq. 33), Method I (direct inversion with
        the elements' K(j w), the only one that takes measured tables and
        structural damping), or python-control's own evaluation (base motion
        through the displacement and rate ports of
        ``state_space(system, base_motion=True)``).

    Returns
    -------
    control.FrequencyResponseData
        Shape (outputs, inputs, frequencies), with the signal names, so that
        `control.bode_plot` and the rest of python-control work on it; its
        ``omega`` is in rad/s.

    See Also
    --------
    harmonic_response : the response to a torque and actuator commands
    state_space : the model as a control.StateSpace
    transmissibility : loads into the base per input

    Examples
    --------
    >>> import numpy as np
    >>> import pt_active_mount as pam
    >>> system = pam.example("park-singh-active")
    >>> frd = pam.frf(system, [5.0, 20.0], inputs=["T"], outputs=["rx"])
    >>> frd.frdata.shape, frd.input_labels, frd.output_labels
    ((1, 1, 2), ['T'], ['rx'])
    >>> direct = pam.frf(system, [5.0, 20.0], ["T"], ["rx"], method="direct")
    >>> bool(np.allclose(frd.frdata, direct.frdata, rtol=1e-9))
    True
    """
    require_system(system)
    f, inputs, outputs, data = _evaluate_response(system, f_hz, inputs, outputs, method)
    return _frequency_response_data(data, 2 * np.pi * f, inputs, outputs, system.name)


def _frequency_response_data(data, omega, inputs, outputs, name):
    """A named FRD that holds ``data`` itself: python-control's constructor would copy it.

    The FRD is built on a one-frequency placeholder, then given the array and
    the frequencies (as its copy constructor does with another FRD's arrays).
    """
    frd = control.FrequencyResponseData(np.zeros(data.shape[:2] + (1,), dtype=complex),
                                         omega[:1], inputs=inputs, outputs=outputs, name=name)
    frd.frdata, frd.omega = data, omega
    return frd


def transmissibility(system, f_hz, inputs=None, method: str = "modal") \
        -> control.FrequencyResponseData:
    """Load into the base per unit input: force and moment (``base_Fx``..``base_Mz``) over each input.

    For a force input the force rows are the classical (dimensionless) force
    transmissibility; for the torque ``T`` the moment rows are the torque
    transmissibility and the force rows are in N per N m.

    Parameters
    ----------
    system : MountingSystem
        The mounting system.
    f_hz : array_like
        Frequencies, Hz.
    inputs : list of str, optional
        Input names (default all).
    method : {"modal", "direct", "state-space"}
        Frequency-response method (see `frf`).

    Returns
    -------
    control.FrequencyResponseData
        Outputs ``base_Fx``..``base_Mz`` over the chosen inputs, named.

    See Also
    --------
    base_transmissibility : the response to base motion
    frf : any outputs over any inputs

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> frd = pam.transmissibility(pam.example("park-singh-passive"), [0.0], inputs=["Fz"])
    >>> round(float(abs(frd.frdata[2, 0, 0])), 9)   # static: the base carries the whole load
    1.0
    """
    require_system(system)
    return frf(system, f_hz, inputs, list(_BASE_LOAD_NAMES), method)


def base_transmissibility(system, f_hz, inputs=_GROUND_INPUTS, outputs=None,
                          method: str = "modal") -> control.FrequencyResponseData:
    """Response per unit base displacement: motion transmissibility (m/m, rad/m) and forces (N/m).

    With the default inputs the whole ground translates (a uniform road
    input along x, y, z); ``xb_<mount>_<axis>`` moves one attachment.  At
    0 Hz a uniform translation carries the body along rigidly (``x/xb_x = 1``)
    and compresses no element.

    Parameters
    ----------
    system : MountingSystem
    f_hz : array_like
        Frequencies, Hz.
    inputs : list of str
        ``xb_x``, ``xb_y``, ``xb_z`` and/or `MountingSystem.base_input_names`.
    outputs : list of str, optional
        Default every output; ``base_Fx``..``base_Mz`` may be added.
    method : {"modal", "direct", "state-space"}

    Returns
    -------
    control.FrequencyResponseData
        The chosen outputs over the base displacements, named.

    See Also
    --------
    transmissibility : loads into the base per input
    state_space : ``base_motion=True`` for the time domain

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> frd = pam.base_transmissibility(pam.example("park-singh-passive"), [0.0], ["xb_z"], ["z"])
    >>> round(float(abs(frd.frdata[0, 0, 0])), 9)
    1.0
    """
    require_system(system)
    if isinstance(inputs, str):
        inputs = [inputs]
    inputs = list(inputs)
    moving = system.base_input_names + _GROUND_INPUTS
    others = [u for u in inputs if u not in moving]
    if others:
        raise ModelError(f"inputs {others}: not base motion; base_transmissibility() takes "
                         f"{list(_GROUND_INPUTS)} and xb_<mount>_<x|y|z> (use "
                         "frf() for loads and actuators)")
    return frf(system, f_hz, inputs, outputs, method)
