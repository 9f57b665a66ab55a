"""Time domain: engine torque pulsation, run-ups and start-up transients through the state space.

Signals are sampled on a uniform time grid ``t`` (s).  The engine speed may
vary (a run-up); the crank angle is ``theta(t) = 2 pi * integral(rpm / 60 dt)``
and a torque order ``k`` contributes ``A_k cos(k theta + phi_k)``, so that at
constant speed it is the harmonic ``Re(A_k e^{j phi_k} e^{j w t})`` of the
frequency-domain functions with ``w = 2 pi k rpm / 60``.
"""

from __future__ import annotations

import control
import numpy as np

from ._validate import real_number
from .actuator import engine_order
from .errors import ModelError, ModelTypeError

__all__ = ["time_grid", "crank_angle", "engine_torque", "firing_orders", "rpm_ramp",
           "start_stop", "harmonic_command", "simulate", "rpm_order_map"]


def time_grid(t) -> np.ndarray:
    """Check a time grid: 1-D, finite, at least 2 points, strictly increasing, uniform.

    `control.forced_response` needs equally spaced times; the message says so.

    Examples
    --------
    >>> from pt_active_mount import time_grid
    >>> time_grid([0.0, 0.1, 0.2]).tolist()
    [0.0, 0.1, 0.2]
    """
    if isinstance(t, (str, bytes)):
        raise ModelTypeError(f"t = {t!r}: must be a 1-D array of times (s)")
    try:
        t = np.asarray(t, dtype=float)
    except (TypeError, ValueError):
        raise ModelTypeError(f"t = {t!r}: must be a 1-D array of times (s)") from None
    if t.ndim != 1 or t.size < 2:
        raise ModelError(f"t: must be a 1-D array of at least 2 times, has shape {t.shape}")
    if not np.all(np.isfinite(t)):
        raise ModelError("t: times must be finite")
    steps = np.diff(t)
    if np.any(steps <= 0):
        raise ModelError(f"t: times must be strictly increasing (step {steps.min():g} s found)")
    if np.ptp(steps) > 1e-9 * steps.mean():
        raise ModelError(f"t: times must be equally spaced (steps from {steps.min():g} to "
                         f"{steps.max():g} s); use numpy.linspace")
    return t


def _profile(name, values, t) -> np.ndarray:
    values = np.asarray(values, dtype=float) if not isinstance(values, (str, bytes)) else None
    if values is None or values.ndim > 1 or (values.ndim == 1 and values.size != t.size):
        raise ModelError(f"{name}: must be a number or one value per time point ({t.size})")
    values = np.broadcast_to(values, t.shape).astype(float)
    if not np.all(np.isfinite(values)):
        raise ModelError(f"{name}: must be finite")
    return values


def crank_angle(t, rpm) -> np.ndarray:
    """Crank angle (rad) from the engine speed, ``2 pi * integral(rpm / 60)`` (trapezoids).

    Examples
    --------
    >>> import numpy as np
    >>> from pt_active_mount import crank_angle
    >>> round(float(crank_angle(np.linspace(0, 1, 11), 60.0)[-1] / (2 * np.pi)), 12)  # one turn
    1.0
    """
    t = time_grid(t)
    speed = _profile("rpm", rpm, t)
    if np.any(speed < 0):
        raise ModelError("rpm: engine speeds must be >= 0")
    revolutions = np.concatenate([[0.0], np.cumsum(0.5 * (speed[1:] + speed[:-1]) * np.diff(t))])
    return 2 * np.pi * revolutions / 60.0


def firing_orders(cylinders: int, strokes: int = 4, amplitudes=(100.0,), phases_deg=None) -> dict:
    """Torque orders of an evenly firing engine: the firing order and its multiples.

    ``amplitudes[n]`` (N m) is the amplitude of order ``(n + 1) * cylinders * 2 / strokes``.

    Examples
    --------
    >>> from pt_active_mount import firing_orders
    >>> firing_orders(4, amplitudes=(120.0, 30.0))
    {2.0: (120.0, 0.0), 4.0: (30.0, 0.0)}
    """
    base = engine_order(cylinders, strokes)
    phases = [0.0] * len(amplitudes) if phases_deg is None else list(phases_deg)
    if len(phases) != len(amplitudes):
        raise ModelError(f"phases_deg: {len(phases)} phases for {len(amplitudes)} amplitudes")
    return {base * (n + 1): (real_number(f"amplitudes[{n}]", a, minimum=0.0),
                             real_number(f"phases_deg[{n}]", p))
            for n, (a, p) in enumerate(zip(amplitudes, phases))}


def engine_torque(t, rpm, orders, mean=0.0) -> np.ndarray:
    """The engine torque about the crank axis: mean plus harmonic orders, N m.

    Parameters
    ----------
    t : array_like
        Uniform time grid, s.
    rpm : float or array_like
        Engine speed, constant or one value per time (a run-up, `rpm_ramp`).
    orders : dict
        ``{order: (amplitude_Nm, phase_deg)}``, e.g. from `firing_orders`.
    mean : float or array_like
        Mean torque, N m (a start-up can give one value per time).

    Examples
    --------
    >>> import numpy as np
    >>> from pt_active_mount import engine_torque
    >>> t = np.linspace(0.0, 0.125, 6)   # half periods of 20 Hz
    >>> np.round(engine_torque(t, 600.0, {2.0: (100.0, 0.0)}), 6).tolist()   # 20 Hz
    [100.0, -100.0, 100.0, -100.0, 100.0, -100.0]
    """
    t = time_grid(t)
    theta = crank_angle(t, rpm)
    if not isinstance(orders, dict) or not orders:
        raise ModelTypeError(f"orders = {orders!r}: must be a dict order -> (amplitude_Nm, "
                             "phase_deg)")
    torque = _profile("mean", mean, t).copy()
    for order, value in orders.items():
        order = real_number("order", order, minimum=0.0, strict=True)
        if isinstance(value, (str, bytes)) or np.ndim(value) != 1 or len(value) != 2:
            raise ModelError(f"orders[{order:g}] = {value!r}: must be (amplitude_Nm, phase_deg)")
        amplitude = real_number(f"orders[{order:g}] amplitude", value[0], minimum=0.0)
        phase = np.radians(real_number(f"orders[{order:g}] phase_deg", value[1]))
        torque += amplitude * np.cos(order * theta + phase)
    return torque


def rpm_ramp(t, start: float, end: float, t_start=None, t_end=None) -> np.ndarray:
    """Engine speed ramping linearly from ``start`` to ``end`` rpm (a run-up or run-down).

    Constant before ``t_start`` and after ``t_end`` (default: the ends of ``t``).

    Examples
    --------
    >>> import numpy as np
    >>> from pt_active_mount import rpm_ramp
    >>> rpm_ramp(np.linspace(0, 2, 5), 1000, 3000).tolist()
    [1000.0, 1500.0, 2000.0, 2500.0, 3000.0]
    """
    t = time_grid(t)
    start = real_number("start", start, minimum=0.0)
    end = real_number("end", end, minimum=0.0)
    t0 = t[0] if t_start is None else real_number("t_start", t_start)
    t1 = t[-1] if t_end is None else real_number("t_end", t_end)
    if t1 <= t0:
        raise ModelError(f"t_start = {t0:g}, t_end = {t1:g}: t_end must be after t_start")
    return start + (end - start) * np.clip((t - t0) / (t1 - t0), 0.0, 1.0)


def start_stop(t, idle_rpm: float, ramp_time: float, stop_time=None) -> np.ndarray:
    """A start-up (and optional shut-down) speed profile: 0 -> idle in ``ramp_time``, smoothly.

    The speed follows ``(1 - cos)/2`` ramps: up from ``t[0]``, and down from
    ``stop_time`` over ``ramp_time`` if given.

    Examples
    --------
    >>> import numpy as np
    >>> from pt_active_mount import start_stop
    >>> start_stop(np.linspace(0, 1, 3), 800.0, 0.5).tolist()
    [0.0, 800.0, 800.0]
    """
    t = time_grid(t)
    idle = real_number("idle_rpm", idle_rpm, minimum=0.0, strict=True)
    ramp = real_number("ramp_time", ramp_time, minimum=0.0, strict=True)
    up = 0.5 * (1 - np.cos(np.pi * np.clip((t - t[0]) / ramp, 0.0, 1.0)))
    if stop_time is not None:
        stop = real_number("stop_time", stop_time)
        up = up * (1 - 0.5 * (1 - np.cos(np.pi * np.clip((t - stop) / ramp, 0.0, 1.0))))
    return idle * up


def harmonic_command(t, rpm, order: float, amplitude: float, phase_deg: float,
                     reference_phase_deg: float = 0.0) -> np.ndarray:
    """An actuator displacement locked to a torque order: ``X cos(k theta + phi_k + phi_A)`` (m).

    ``phase_deg`` is relative to the torque order, whose own phase is
    ``reference_phase_deg``, as in `harmonic_response`.

    Examples
    --------
    >>> import numpy as np
    >>> from pt_active_mount import harmonic_command
    >>> round(float(harmonic_command([0.0, 0.01], 600.0, 2.0, 1e-3, 180.0)[0]), 12)
    -0.001
    """
    theta = crank_angle(t, rpm)
    order = real_number("order", order, minimum=0.0, strict=True)
    amplitude = real_number("amplitude", amplitude, minimum=0.0)
    phase = np.radians(real_number("phase_deg", phase_deg)
                       + real_number("reference_phase_deg", reference_phase_deg))
    return amplitude * np.cos(order * theta + phase)


def simulate(system, t, torque=None, actuators=None, loads=None, x0=None
             ) -> control.TimeResponseData:
    """Time response through `control.forced_response` on ``system.state_space()``.

    Parameters
    ----------
    system : MountingSystem
    t : array_like
        Uniform time grid, s (inputs are linearly interpolated between points).
    torque : array_like, optional
        Engine torque ``T(t)``, N m (e.g. `engine_torque`); default zero.
    actuators : dict, optional
        ``{mount: x_A(t)}`` actuator displacements, m (e.g. `harmonic_command`).
    loads : dict, optional
        ``{"Fx": array, ..., "Mz": array}`` extra force and moment at the CG.
    x0 : array_like, optional
        Initial state (``system.state_space().state_labels``); default zero.

    Returns
    -------
    control.TimeResponseData
        With the system's input, output and state names; outputs include every
        mount's transmitted force ``F_<mount>_<axis>``.

    Examples
    --------
    >>> import numpy as np
    >>> import pt_active_mount as pam
    >>> system = pam.example("park-singh-active")
    >>> t = np.linspace(0.0, 1.0, 2001)
    >>> response = pam.simulate(system, t, torque=pam.engine_torque(t, 1200.0, {2.0: (100.0, 0.0)}))
    >>> response.outputs.shape, response.output_labels[3]
    ((18, 2001), 'rx')
    """
    t = time_grid(t)
    ss = system.state_space()
    U = np.zeros((ss.ninputs, t.size))
    if torque is not None:
        U[0] = _profile("torque", torque, t)
    for mount, signal in (actuators or {}).items():
        if mount not in system.active_mounts:
            raise ModelError(f"actuators[{mount!r}]: not an active mount of {system.name!r}; "
                             f"active mounts are {list(system.active_mounts)}")
        U[ss.input_labels.index(f"xa_{mount}")] = _profile(f"actuators[{mount!r}]", signal, t)
    for name, signal in (loads or {}).items():
        if name not in ("Fx", "Fy", "Fz", "Mx", "My", "Mz"):
            raise ModelError(f"loads[{name!r}]: unknown; use Fx, Fy, Fz, Mx, My, Mz")
        U[ss.input_labels.index(name)] = _profile(f"loads[{name!r}]", signal, t)
    if x0 is not None:
        x0 = np.asarray(x0, dtype=float)
        if x0.shape != (ss.nstates,) or not np.all(np.isfinite(x0)):
            raise ModelError(f"x0: must be {ss.nstates} finite numbers (the states "
                             f"{ss.state_labels})")
    return control.forced_response(ss, T=t, U=U, X0=0.0 if x0 is None else x0)


def rpm_order_map(response, rpm, output: str = "rx", window: float = 0.5, orders=None):
    """Order content of one output during a run-up: ``|Y|`` over rpm x engine order.

    A short-time Fourier transform (flat-top window of ``window`` s, half
    overlap, so amplitudes are right to about 0.1 dB wherever the order falls
    between frequency bins) of the output; each segment's frequencies are
    divided by its mean speed ``rpm / 60`` to give orders.

    Returns
    -------
    rpm_axis : ndarray, shape (segments,)
    order_axis : ndarray, shape (orders,)
    magnitude : ndarray, shape (segments, orders)
        Amplitude of the output at each (rpm, order), in the output's unit.

    Examples
    --------
    >>> import numpy as np
    >>> import pt_active_mount as pam
    >>> t = np.linspace(0.0, 2.0, 4001)
    >>> rpm = pam.rpm_ramp(t, 1200.0, 1800.0)
    >>> response = pam.simulate(pam.example("park-singh-passive"), t,
    ...                         torque=pam.engine_torque(t, rpm, {2.0: (100.0, 0.0)}))
    >>> rpm_axis, orders, magnitude = pam.rpm_order_map(response, rpm, "rx", window=0.5)
    >>> magnitude.shape == (len(rpm_axis), len(orders))
    True
    """
    from scipy.signal import stft

    t = time_grid(response.time)
    if output not in response.output_labels:
        raise ModelError(f"output {output!r}: unknown; the outputs are {response.output_labels}")
    speed = _profile("rpm", rpm, t)
    dt = t[1] - t[0]
    window = real_number("window", window, minimum=0.0, strict=True)
    segment = int(round(window / dt))
    if segment < 8 or segment > t.size:
        raise ModelError(f"window = {window:g} s: must hold between 8 samples and the whole "
                         f"record ({t.size * dt:g} s)")
    y = response.outputs[response.output_labels.index(output)]
    f, times, Z = stft(y, fs=1.0 / dt, window="flattop", nperseg=segment,
                       noverlap=segment // 2, boundary=None, padded=False)
    amplitude = 2.0 * np.abs(Z)  # "spectrum" scaling: a sinusoid of amplitude A peaks at A / 2
    centres = t[0] + times
    segment_rpm = np.interp(centres, t, speed)
    order_axis = np.linspace(0.0, 8.0, 161) if orders is None else np.asarray(orders, float)
    magnitude = np.zeros((len(centres), len(order_axis)))
    for k, r in enumerate(segment_rpm):  # one interpolation per segment (not per frequency)
        if r > 0:
            magnitude[k] = np.interp(order_axis * r / 60.0, f, amplitude[:, k], right=0.0)
    return segment_rpm, order_axis, magnitude
