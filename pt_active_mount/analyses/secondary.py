"""The secondary path: from the actuator commands to the error sensors, for controller design.

Continuous (a named subsystem of `state_space`), discrete (zero-order hold at a
sample rate), as an FIR impulse response and as a frequency table; with a model
error (a gain, a phase shift of the table, or the path of a perturbed system) to
study robustness.  Error sensors are any outputs of the system: CG motions,
mount forces, body points (``x_<point>``).
"""

from __future__ import annotations

import control
import numpy as np

from ..errors import ModelError
from ..formulations.statespace import state_space
from ..model.system import require_system
from ..validation import frequency_grid, name_selection, real_number

__all__ = ["secondary_path", "secondary_path_fir", "secondary_path_table"]


def path_channels(system, actuators, sensors, sensor_name: str = "sensors"):
    """Checked actuators (default all active mounts) and sensors (default the roll).

    ``sensor_name`` is the caller's name of the sensors' parameter, for the message.
    """
    if not system.active_mounts:
        raise ModelError(f"{system.name!r} has no active mount: there is no secondary path")
    actuators = name_selection("actuators", actuators, system.active_mounts,
                               system.active_mounts, f"active mounts of {system.name!r}")
    sensors = name_selection(sensor_name, sensors, system.output_names, (system.roll_dof,),
                             f"outputs of {system.name!r}")
    return list(actuators), list(sensors)


def secondary_path(system, actuators=None, sensors=None, dt: float | None = None,
                   gain: float = 1.0, model=None) -> control.StateSpace:
    """The path from ``xa_<mount>`` to the error sensors, as a named state space.

    Parameters
    ----------
    system : MountingSystem
    actuators : str or sequence of str, optional
        Active mounts (default: all of them); the inputs are ``xa_<mount>``.
    sensors : str or sequence of str, optional
        Outputs of the system (default: the roll, `MountingSystem.roll_dof`).
    dt : float, optional
        A sample time (s): the zero-order-hold discretisation (``control.c2d``).
    gain : float
        A model error: the path scaled by this factor (> 0).
    model : MountingSystem, optional
        A perturbed system whose path is returned instead (a model error from
        the physics: e.g. ``with_parameters(system, {"m1_z.scale": 1.2})``).

    Returns
    -------
    control.StateSpace
        The path from ``xa_<mount>`` to the sensors, continuous or (with ``dt``) discrete,
        named.

    See Also
    --------
    secondary_path_fir : its impulse response
    secondary_path_table : its frequency table
    fxlms : the controller that needs it

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> path = pam.secondary_path(pam.example("park-singh-active"), dt=1e-3)
    >>> path.input_labels, path.output_labels, path.dt
    (['xa_m1'], ['rx'], 0.001)
    """
    require_system(system)
    actuators, sensors = path_channels(system, actuators, sensors)
    source = system if model is None else require_system(model, "model")
    if model is not None:
        path_channels(source, actuators, sensors)
    gain = real_number("gain", gain, minimum=0.0, strict=True)
    full = state_space(source)
    cols = [full.input_labels.index(f"xa_{a}") for a in actuators]
    rows = [full.output_labels.index(s) for s in sensors]
    path = control.ss(full.A, full.B[:, cols], gain * full.C[rows],
                      gain * full.D[np.ix_(rows, cols)], inputs=[f"xa_{a}" for a in actuators],
                      outputs=sensors, states=list(full.state_labels),
                      name=f"{source.name}-secondary-path")
    if dt is None:
        return path
    dt = real_number("dt", dt, minimum=0.0, strict=True)
    discrete = control.c2d(path, dt, method="zoh")
    return control.ss(discrete.A, discrete.B, discrete.C, discrete.D, dt,
                      inputs=path.input_labels, outputs=path.output_labels,
                      states=path.state_labels, name=f"{path.name}-discrete")


def secondary_path_fir(system, dt: float, taps: int, actuators=None, sensors=None,
                       gain: float = 1.0, model=None) -> np.ndarray:
    """The FIR impulse response of the discrete secondary path, shape (sensors, actuators, taps).

    ``h[0] = D``, ``h[k] = C A^(k-1) B`` of the zero-order-hold path: the
    response to a unit command held for one sample, the filter a filtered-x
    controller uses.

    Parameters
    ----------
    system : MountingSystem
    dt : float
        Sample time, s.
    taps : int
        Number of coefficients (1 to 100 000).
    actuators, sensors, gain, model
        As for `secondary_path`.

    Returns
    -------
    ndarray
        Shape ``(sensors, actuators, taps)``, per sample.

    See Also
    --------
    secondary_path : the path as a state space
    fxlms : the controller that filters with it

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> h = pam.secondary_path_fir(pam.example("park-singh-active"), 1e-3, 256)
    >>> h.shape
    (1, 1, 256)
    """
    if isinstance(taps, bool) or not isinstance(taps, (int, np.integer)) or \
            not 1 <= taps <= 100_000:
        raise ModelError(f"taps = {taps!r}: must be a whole number from 1 to 100,000")
    path = secondary_path(system, actuators, sensors, dt, gain, model)
    A, B, C = np.asarray(path.A), np.asarray(path.B), np.asarray(path.C)
    h = np.empty((C.shape[0], B.shape[1], taps))
    h[:, :, 0] = path.D
    state = B
    for k in range(1, taps):  # one matrix product per tap (not per frequency)
        h[:, :, k] = C @ state
        state = A @ state
    return h


def secondary_path_table(system, f_hz, actuators=None, sensors=None, gain: float = 1.0,
                         phase_deg: float = 0.0, model=None) -> control.FrequencyResponseData:
    """The secondary path as a frequency table, with a gain and phase model error.

    Parameters
    ----------
    system : MountingSystem
    f_hz : array_like
        Frequencies, Hz.
    actuators, sensors, gain, model
        As for `secondary_path`.
    phase_deg : float
        A phase error: the table multiplied by ``exp(j phase)`` (degrees).

    Returns
    -------
    control.FrequencyResponseData
        The path over frequency, with the gain and phase error applied, named.

    See Also
    --------
    secondary_path : the model itself
    step_bound : what a phase error costs the loop

    Examples
    --------
    >>> import numpy as np
    >>> import pt_active_mount as pam
    >>> system = pam.example("park-singh-active")
    >>> exact = pam.secondary_path_table(system, [20.0])
    >>> shifted = pam.secondary_path_table(system, [20.0], gain=1.2, phase_deg=30.0)
    >>> ratio = shifted.frdata[0, 0, 0] / exact.frdata[0, 0, 0]
    >>> bool(np.isclose(ratio, 1.2 * np.exp(1j * np.pi / 6)))
    True
    """
    f = frequency_grid(f_hz)
    path = secondary_path(system, actuators, sensors, None, 1.0, model)
    gain = real_number("gain", gain, minimum=0.0, strict=True)
    factor = gain * np.exp(1j * np.radians(real_number("phase_deg", phase_deg)))
    data = np.asarray(path(2j * np.pi * f)).reshape(path.noutputs, path.ninputs, len(f))
    return control.frd(data * factor, 2 * np.pi * f, inputs=path.input_labels,
                       outputs=path.output_labels, name=f"{path.name}-table")
