"""The engine as an excitation: firing orders, torque pulsation and speed profiles.

An evenly firing engine with ``n`` cylinders and ``s`` strokes fires at order
``2 n / s`` of the crank speed.  The crank angle is
``theta(t) = 2 pi * integral(rpm / 60 dt)`` and a torque order ``k``
contributes ``A_k cos(k theta + phi_k)``, so that at constant speed it is the
harmonic ``Re(A_k e^{j phi_k} e^{j w t})`` of the frequency-domain functions
with ``w = 2 pi k rpm / 60``.
"""

from __future__ import annotations

import numpy as np

from ..errors import ModelError, ModelTypeError
from ..model.engine import engine_order
from ..validation import MAX_TIME_STEPS, float_array, real_number, uniform_steps

__all__ = ["time_grid", "crank_angle", "firing_orders", "engine_torque", "rpm_ramp",
           "start_stop"]


def time_grid(t) -> np.ndarray:
    """Check a time grid: 1-D, finite, at least 2 points, strictly increasing, uniform.

    `control.forced_response` needs equally spaced times; the message says so.

    Parameters
    ----------
    t : array_like
        Uniform time grid, s.

    Returns
    -------
    ndarray
        The grid as a float array, s.

    See Also
    --------
    rpm_ramp : a speed profile on the grid
    simulate : runs on such a grid

    Examples
    --------
    >>> from pt_active_mount import time_grid
    >>> time_grid([0.0, 0.1, 0.2]).tolist()
    [0.0, 0.1, 0.2]
    """
    t = float_array("t", t, "must be a 1-D array of times (s)")
    if t.ndim != 1 or t.size < 2:
        raise ModelError(f"t: must be a 1-D array of at least 2 times, has shape {t.shape}")
    if t.size > MAX_TIME_STEPS + 1:
        raise ModelError(f"t: {t.size - 1:,} time steps is more than MAX_TIME_STEPS = "
                         f"{MAX_TIME_STEPS:,}; use a longer step or a shorter time")
    if not np.all(np.isfinite(t)):
        raise ModelError("t: times must be finite")
    steps = np.diff(t)
    if np.any(steps <= 0):
        raise ModelError(f"t: times must be strictly increasing (step {steps.min():g} s found)")
    if not uniform_steps(t):
        raise ModelError(f"t: times must be equally spaced (steps from {steps.min():g} to "
                         f"{steps.max():g} s); use numpy.linspace")
    return t


def profile(name, values, t) -> np.ndarray:
    values = np.asarray(values, dtype=float) if not isinstance(values, (str, bytes)) else None
    if values is None or values.ndim > 1 or (values.ndim == 1 and values.size != t.size):
        raise ModelError(f"{name}: must be a number or one value per time point ({t.size})")
    values = np.broadcast_to(values, t.shape).astype(float)
    if not np.all(np.isfinite(values)):
        raise ModelError(f"{name}: must be finite")
    return values


def crank_angle(t, rpm) -> np.ndarray:
    """Crank angle (rad) from the engine speed, ``2 pi * integral(rpm / 60)`` (trapezoids).

    Parameters
    ----------
    t : array_like
        Uniform time grid, s.
    rpm : float or array_like
        Engine speed, rev/min (> 0), constant or one value per time.

    Returns
    -------
    ndarray
        The crank angle at each time, rad, 0 at ``t[0]``.

    See Also
    --------
    engine_torque : the torque orders at this angle
    harmonic_command : a command locked to an order

    Examples
    --------
    >>> import numpy as np
    >>> from pt_active_mount import crank_angle
    >>> round(float(crank_angle(np.linspace(0, 1, 11), 60.0)[-1] / (2 * np.pi)), 12)  # one turn
    1.0
    """
    t = time_grid(t)
    speed = profile("rpm", rpm, t)
    if np.any(speed < 0):
        raise ModelError("rpm: engine speeds must be >= 0")
    revolutions = np.concatenate([[0.0], np.cumsum(0.5 * (speed[1:] + speed[:-1]) * np.diff(t))])
    return 2 * np.pi * revolutions / 60.0


def firing_orders(cylinders: int, strokes: int = 4, amplitudes=(100.0,), phases_deg=None) -> dict:
    """Torque orders of an evenly firing engine: the firing order and its multiples.

    ``amplitudes[n]`` (N m) is the amplitude of order ``(n + 1) * cylinders * 2 / strokes``.

    Parameters
    ----------
    cylinders : int
        Number of cylinders.
    strokes : {2, 4}
    amplitudes : sequence of float
        Torque amplitude of the firing order and its harmonics, N m.
    phases_deg : sequence of float, optional
        Their phases against the crank angle, degrees (default 0).

    Returns
    -------
    dict
        Order -> ``(amplitude, phase_deg)``: the firing order and its multiples.

    See Also
    --------
    engine_torque : the torque of these orders over time
    engine_order : the firing order of an engine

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


def _check_sampling(t, rpm, order: float, name: str = "order") -> None:
    """Refuse an engine order at or above the Nyquist frequency ``1 / (2 dt)`` of ``t``.

    Sampled there, the order would alias to a lower frequency without a word.

    Parameters
    ----------
    t : array_like
        Uniform time grid, s.
    rpm : float or array_like
        Engine speed, rev/min, constant or one value per time.
    order : float
        The engine order.
    name : str
        What the order belongs to, for the message.

    Examples
    --------
    >>> import numpy as np
    >>> import pt_active_mount as pam
    >>> try:
    ...     _check_sampling(np.linspace(0.0, 1.0, 101), 3000.0, 2.0)
    ... except pam.ModelError as error:
    ...     print(str(error).split(":")[0])
    order 2 at 3000 rpm is 100 Hz, at or above the Nyquist frequency 50 Hz of the time grid (dt = 0.01 s)
    """
    t = time_grid(t)
    speed = float(np.max(profile("rpm", rpm, t)))
    dt = (t[-1] - t[0]) / (len(t) - 1)
    frequency, nyquist = order * speed / 60.0, 0.5 / dt
    if frequency >= nyquist:
        raise ModelError(f"{name} {order:g} at {speed:g} rpm is {frequency:g} Hz, at or above "
                         f"the Nyquist frequency {nyquist:g} Hz of the time grid (dt = {dt:g} s):"
                         f" it would alias; use dt < {0.5 / frequency:.3g} s")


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

    Returns
    -------
    ndarray
        The torque at each time, N m.

    Raises
    ------
    ModelError
        For an order at or above the grid's Nyquist frequency.

    See Also
    --------
    firing_orders : the orders of an evenly firing engine
    simulate : the response to this torque
    crank_angle : the angle the orders follow

    Examples
    --------
    >>> import numpy as np
    >>> from pt_active_mount import engine_torque
    >>> t = np.linspace(0.0, 0.1, 9)   # quarter periods of 20 Hz
    >>> (np.round(engine_torque(t, 600.0, {2.0: (100.0, 0.0)}), 6) + 0.0).tolist()   # 20 Hz
    [100.0, 0.0, -100.0, 0.0, 100.0, 0.0, -100.0, 0.0, 100.0]
    """
    t = time_grid(t)
    theta = crank_angle(t, rpm)
    if not isinstance(orders, dict) or not orders:
        raise ModelTypeError(f"orders = {orders!r}: must be a dict order -> (amplitude_Nm, "
                             "phase_deg)")
    torque = profile("mean", mean, t).copy()
    for order, value in orders.items():
        order = real_number("order", order, minimum=0.0, strict=True)
        if isinstance(value, (str, bytes)) or np.ndim(value) != 1 or len(value) != 2:
            raise ModelError(f"orders[{order:g}] = {value!r}: must be (amplitude_Nm, phase_deg)")
        amplitude = real_number(f"orders[{order:g}] amplitude", value[0], minimum=0.0)
        phase = np.radians(real_number(f"orders[{order:g}] phase_deg", value[1]))
        _check_sampling(t, rpm, order, "torque order")
        torque += amplitude * np.cos(order * theta + phase)
    return torque


def rpm_ramp(t, start: float, end: float, t_start=None, t_end=None) -> np.ndarray:
    """Engine speed ramping linearly from ``start`` to ``end`` rpm (a run-up or run-down).

    Constant before ``t_start`` and after ``t_end`` (default: the ends of ``t``).

    Parameters
    ----------
    t : array_like
        Uniform time grid, s.
    start, end : float
        Speeds at the start and the end of the ramp, rev/min.
    t_start, t_end : float, optional
        When the ramp starts and ends (default the grid's ends), s.

    Returns
    -------
    ndarray
        The speed at each time, rpm.

    See Also
    --------
    start_stop : a start-up profile
    engine_torque : the torque along the profile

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

    Parameters
    ----------
    t : array_like
        Uniform time grid, s.
    idle_rpm : float
        Idle speed, rev/min.
    ramp_time : float
        Duration of the start (and stop) ramp, s.
    stop_time : float, optional
        When the engine is switched off, s (default: it keeps running).

    Returns
    -------
    ndarray
        The speed at each time, rpm.

    See Also
    --------
    rpm_ramp : a linear run-up or run-down
    engine_torque : the torque along the profile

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
