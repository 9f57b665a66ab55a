"""Time domain: engine torque pulsation, run-ups and start-up transients through the state space.

Signals are sampled on a uniform time grid ``t`` (s).  The engine speed may
vary (a run-up); the crank angle is ``theta(t) = 2 pi * integral(rpm / 60 dt)``
and a torque order ``k`` contributes ``A_k cos(k theta + phi_k)``, so that at
constant speed it is the harmonic ``Re(A_k e^{j phi_k} e^{j w t})`` of the
frequency-domain functions with ``w = 2 pi k rpm / 60``.
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np
from scipy.signal import stft

from ..errors import ModelError, ModelTypeError
from ..formulations.statespace import base_ports, state_space
from ..model.system import require_system
from ..results import Result
from ..validation import real_number
from .engine import _check_sampling, crank_angle, profile, time_grid
from ..core.signals import phase_in_degrees
from .methods import _GROUND_INPUTS

__all__ = ["TimeResponse", "harmonic_command", "simulate", "rpm_order_map", "track_orders",
           "OrderTrack"]


class TimeResponse(Result, control.TimeResponseData):
    """A `control.TimeResponseData` that prints its peaks and plots with `plot_time_response`.

    Everything python-control offers on a time response works on it; `table`
    lists each output's peak and when it occurs, and `plot` draws the outputs
    (python-control's own figure is `control.time_response_plot`).

    Examples
    --------
    >>> import numpy as np
    >>> import pt_active_mount as pam
    >>> t = np.linspace(0.0, 0.5, 501)
    >>> response = pam.simulate(pam.example("park-singh-active"), t, torque=np.full(501, 10.0))
    >>> isinstance(response, pam.TimeResponse), response.table().split()[:3]
    (True, ['output', 'peak', 'at'])
    """

    @classmethod
    def of(cls, response: control.TimeResponseData) -> "TimeResponse":
        """The same response as a `TimeResponse`."""
        return cls(response.t, response.y, response.x, response.u, issiso=response.issiso,
                   output_labels=response.output_labels, state_labels=response.state_labels,
                   input_labels=response.input_labels, title=response.title,
                   transpose=response.transpose, return_x=response.return_x,
                   squeeze=response.squeeze, plot_inputs=response.plot_inputs,
                   sysname=response.sysname)

    def peaks(self) -> dict:
        """``{output: (peak magnitude, time of the peak in s, RMS)}``, in the outputs' SI units."""
        result = {}
        for name, y in zip(self.output_labels, np.atleast_2d(self.y)):
            k = int(np.argmax(np.abs(y)))
            result[name] = (float(abs(y[k])), float(self.t[k]), float(np.sqrt(np.mean(y ** 2))))
        return result

    def as_dict(self) -> dict:
        """The JSON form of ``pt-active-mount simulate --json``: peaks and RMS per output."""
        return {"time": [float(self.t[0]), float(self.t[-1])], "steps": int(len(self.t) - 1),
                "outputs": {name: {"peak": peak, "at": at, "rms": rms}
                            for name, (peak, at, rms) in self.peaks().items()}}

    def table(self) -> str:
        """Peak magnitude of every output, the time where it occurs, and its RMS."""
        lines = [f"{'output':<10} {'peak':>12} {'at [s]':>8} {'RMS':>12}"]
        for name, (peak, at, rms) in self.peaks().items():
            lines.append(f"{name:<10} {peak:12.4e} {at:8.3f} {rms:12.4e}")
        return "\n".join(lines)

    def plot(self, **options):
        """The outputs over time: `plot_time_response` (its keywords are accepted)."""
        from ..presentation.time_plots import plot_time_response
        return plot_time_response(self, **options)


def harmonic_command(t, rpm, order: float, amplitude: float, phase_deg: float,
                     reference_phase_deg: float = 0.0) -> np.ndarray:
    """An actuator displacement locked to a torque order: ``X cos(k theta + phi_k + phi_A)`` (m).

    ``phase_deg`` is relative to the torque order, whose own phase is
    ``reference_phase_deg``, as in `harmonic_response`.

    Parameters
    ----------
    t : array_like
        Uniform time grid, s.
    rpm : float or array_like
        Engine speed, rev/min (> 0), constant or one value per time.
    order : float
        The engine order the command follows.
    amplitude : float
        Amplitude X_A, m.
    phase_deg : float
        Phase against the torque order, degrees.
    reference_phase_deg : float
        Phase of the torque order itself, degrees.

    Returns
    -------
    ndarray
        The actuator displacement at each time, m.

    See Also
    --------
    design_along_run : the optimal amplitude and phase per speed
    simulate : feed it as ``commands={mount: x}``

    Examples
    --------
    >>> import numpy as np
    >>> from pt_active_mount import harmonic_command
    >>> round(float(harmonic_command([0.0, 0.01], 600.0, 2.0, 1e-3, 180.0)[0]), 12)
    -0.001
    """
    theta = crank_angle(t, rpm)
    order = real_number("order", order, minimum=0.0, strict=True)
    _check_sampling(t, rpm, order, "command order")
    amplitude = real_number("amplitude", amplitude, minimum=0.0)
    phase = np.radians(real_number("phase_deg", phase_deg)
                       + real_number("reference_phase_deg", reference_phase_deg))
    return amplitude * np.cos(order * theta + phase)


def simulate(system, t, torque=None, commands=None, loads=None, x0=None, base=None
             ) -> TimeResponse:
    """Time response through `control.forced_response` on ``state_space(system)``.

    With ``base``, the state space with base-motion ports
    (``state_space(system, base_motion=True)``) is used; the base velocity
    (and acceleration, where an element has an ``s^2`` term) are the
    second-order finite differences of the sampled displacement
    (`numpy.gradient`), so sample the base motion finely.

    Parameters
    ----------
    system : MountingSystem
    t : array_like
        Uniform time grid, s (inputs are linearly interpolated between points).
    torque : array_like, optional
        Engine torque ``T(t)``, N m (e.g. `engine_torque`); default zero.
    commands : dict, optional
        ``{mount: x_A(t)}`` actuator displacements, m (e.g. `harmonic_command`).
    loads : dict, optional
        ``{"Fx": array, ..., "Mz": array}`` extra force and moment at the CG.
    x0 : array_like, optional
        Initial state (``state_space(system).state_labels``); default zero.
    base : dict, optional
        ``{input: x_b(t)}`` base displacements, m: ``xb_<mount>_<x|y|z>``
        (`MountingSystem.base_input_names`) or ``xb_x``, ``xb_y``, ``xb_z`` (the whole
        ground).

    Returns
    -------
    control.TimeResponseData
        With the system's input, output and state names; outputs include every
        mount's transmitted force ``F_<mount>_<axis>``.

    See Also
    --------
    engine_torque : the torque to apply
    rpm_order_map : the order content of the result
    plot_time_response : the result drawn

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
    require_system(system)
    t = time_grid(t)
    if base is not None and not isinstance(base, dict):
        raise ModelTypeError(f"base = {base!r:.80}: must be a dict input -> x_b(t) (m), e.g. "
                             "{'xb_z': road}")
    ss = state_space(system, base_motion=bool(base))
    U = np.zeros((ss.ninputs, t.size))
    for name, signal in (base or {}).items():
        if name not in system.base_input_names + _GROUND_INPUTS:
            raise ModelError(f"base[{name!r}]: unknown base input; use {list(_GROUND_INPUTS)} "
                             "or xb_<mount>_<x|y|z> of the system's mounts "
                             f"({system.base_input_names[0]!r}, ...)")
        rates = [profile(f"base[{name!r}]", signal, t)]
        for _ in base_ports(system)[1:]:
            rates.append(np.gradient(rates[-1], t, edge_order=2))
        moved = [b for b in system.base_input_names if b.endswith(name[2:])] \
            if name in _GROUND_INPUTS else [name]
        for port, rate in zip(base_ports(system), rates):
            for b in moved:
                U[ss.input_labels.index(b.replace("xb_", f"{port}_", 1))] += rate
    if torque is not None:
        U[0] = profile("torque", torque, t)
    for mount, signal in (commands or {}).items():
        if mount not in system.active_mounts:
            raise ModelError(f"commands[{mount!r}]: not an active mount of {system.name!r}; "
                             f"active mounts are {list(system.active_mounts)}")
        U[ss.input_labels.index(f"xa_{mount}")] = profile(f"commands[{mount!r}]", signal, t)
    for name, signal in (loads or {}).items():
        if name not in ("Fx", "Fy", "Fz", "Mx", "My", "Mz"):
            raise ModelError(f"loads[{name!r}]: unknown; use Fx, Fy, Fz, Mx, My, Mz")
        U[ss.input_labels.index(name)] = profile(f"loads[{name!r}]", signal, t)
    if x0 is not None:
        x0 = np.asarray(x0, dtype=float)
        if x0.shape != (ss.nstates,) or not np.all(np.isfinite(x0)):
            raise ModelError(f"x0: must be {ss.nstates} finite numbers (the states "
                             f"{ss.state_labels})")
    return TimeResponse.of(control.forced_response(ss, T=t, U=U,
                                                   X0=0.0 if x0 is None else x0))


def rpm_order_map(response, rpm, output: str = "rx", window: float = 0.5, orders=None):
    """Order content of one output during a run-up: ``|Y|`` over rpm x engine order.

    A short-time Fourier transform (flat-top window of ``window`` s, half
    overlap, so amplitudes are right to about 0.1 dB wherever the order falls
    between frequency bins) of the output; each segment's frequencies are
    divided by its mean speed ``rpm / 60`` to give orders.

    Parameters
    ----------
    response : control.TimeResponseData
        A simulation (`simulate`).
    rpm : array_like
        The engine speed at each time, rev/min.
    output : str
        The output to analyse.
    window : float
        STFT window length, s.
    orders : array_like, optional
        Orders to map (default from the spectrum).

    Returns
    -------
    rpm_axis : ndarray, shape (segments,)
    order_axis : ndarray, shape (orders,)
    magnitude : ndarray, shape (segments, orders)
        Amplitude of the output at each (rpm, order), in the output's unit.

    See Also
    --------
    plot_rpm_order_map : the map drawn
    track_orders : chosen orders with exact windows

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

    t = time_grid(response.time)
    if output not in response.output_labels:
        raise ModelError(f"output {output!r}: unknown; the outputs are {response.output_labels}")
    speed = profile("rpm", rpm, t)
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


@dataclass(frozen=True)
class OrderTrack(Result):
    """Amplitude and phase of engine orders in a time signal, against time and rpm.

    Attributes
    ----------
    t : ndarray
        Times of the track points, s (the centres of the averaging windows).
    rpm : ndarray
        The engine speed there, rev/min.
    orders : tuple of float
    phasors : ndarray, complex, shape (orders, points)
        ``Y`` with ``y ~ Re(Y e^{j k theta})``: amplitude in the signal's unit,
        phase against the crank angle ``k theta`` (in degrees, [0, 360)).
    revolutions : float
        The averaging window, in crank revolutions.
    name, unit : str
        What the signal is and its unit (for tables and figures).

    Examples
    --------
    >>> import numpy as np
    >>> import pt_active_mount as pam
    >>> t = np.linspace(0.0, 2.0, 20001)
    >>> theta = pam.crank_angle(t, 1200.0)
    >>> track = pam.track_orders(t, 3.0 * np.cos(2 * theta + 0.5), 1200.0, [2.0])
    >>> round(float(abs(track.phasors[0, 5])), 6), round(float(np.angle(track.phasors[0, 5])), 6)
    (3.0, 0.5)
    """

    t: np.ndarray
    rpm: np.ndarray
    orders: tuple
    phasors: np.ndarray
    revolutions: float
    name: str = "signal"
    unit: str = ""

    def table(self) -> str:
        """Amplitude and phase of each order at up to 11 points."""
        lines = [f"{'t [s]':>8} {'rpm':>8}" + "".join(f" {f'order {o:g}':>12} {'phase':>7}"
                                                     for o in self.orders)]
        for k in np.unique(np.linspace(0, len(self.t) - 1, min(len(self.t), 11)).astype(int)):
            lines.append(f"{self.t[k]:8.3f} {self.rpm[k]:8.0f}" + "".join(
                f" {abs(Y):12.4e} {float(phase_in_degrees(Y)):7.1f}" for Y in self.phasors[:, k]))
        return "\n".join(lines)

    def plot(self, **options):
        """Each order's amplitude against rpm: `plot_order_track`."""
        from ..presentation.time_plots import plot_order_track
        return plot_order_track(self, **options)


def track_orders(t, signal, rpm, orders, revolutions: float = 8.0, name: str = "signal",
                 unit: str = "", angle=None) -> OrderTrack:
    """Per-order amplitude and phase of a time signal by synchronous demodulation.

    Each order ``k`` is ``Y_k(t) = 2 <y e^{-j k theta}>``, the mean taken over a
    window of ``revolutions`` crank turns (an integer number of periods of every
    integer and half order when ``revolutions`` is even), centred on each point;
    the windows step by a quarter of their length.  At constant speed this is
    the steady-state phasor (for a torque order of phase 0, the FRF times the
    torque).

    Parameters
    ----------
    t : array_like
        Uniform time grid, s.
    signal : array_like
        The time signal (a simulation output or a measurement), one value per time.
    rpm : float or array_like
        Engine speed (the tacho), constant or one value per time.
    orders : sequence of float
        Orders to track (> 0).
    revolutions : float
        Window length in crank revolutions (> 0).
    name, unit : str
        What the signal is and its unit (e.g. ``"rx"``, ``"rad"``).
    angle : array_like, optional
        The crank angle at each time, rad, locked to the crank (a measured tacho's
        ``rig.tacho_pulses(...).angle(t)``): the phases then hold over any number of
        revolutions.  Default: ``rpm`` integrated (`crank_angle`), exact for a speed that
        is known exactly (a simulation), drifting with any error of a measured one.

    Returns
    -------
    OrderTrack
        Each order's complex amplitude against rpm.

    See Also
    --------
    design_along_run : the actuator design along a run (not a signal's orders).

    Examples
    --------
    >>> import numpy as np
    >>> import pt_active_mount as pam
    >>> t = np.linspace(0.0, 4.0, 40001)
    >>> rpm = pam.rpm_ramp(t, 900.0, 2700.0)
    >>> y = np.cos(2 * pam.crank_angle(t, rpm))
    >>> bool(np.allclose(abs(pam.track_orders(t, y, rpm, [2.0]).phasors), 1.0, atol=1e-2))
    True
    """
    t = time_grid(t)
    y = profile("signal", signal, t)
    speed = profile("rpm", rpm, t)
    if angle is None:
        theta = crank_angle(t, speed)
    else:
        theta = profile("angle", angle, t)
        if np.any(np.diff(theta) < 0):
            raise ModelError("angle: the crank angle must not decrease with time")
    orders = tuple(real_number("order", o, minimum=0.0, strict=True) for o in orders)
    if not orders:
        raise ModelError("orders: give at least one order to track")
    revolutions = real_number("revolutions", revolutions, minimum=0.0, strict=True)
    for order in orders:
        _check_sampling(t, speed, order, "tracked order")
    turns = theta / (2 * np.pi)
    half = revolutions / 2
    if turns[-1] - turns[0] < revolutions:
        raise ModelError(f"revolutions = {revolutions:g}: the signal covers only "
                         f"{turns[-1] - turns[0]:.3g} crank turns")
    centres = np.arange(turns[0] + half, turns[-1] - half + 1e-12, revolutions / 4)
    # the mean over crank angle of each window is a difference of the cumulative
    # (trapezoid) integral, interpolated at the window's exact ends in turns
    demodulated = 2 * y[None, :] * np.exp(-1j * np.array(orders)[:, None] * theta[None, :])
    steps = np.diff(turns)
    cumulative = np.concatenate([np.zeros((len(orders), 1)), np.cumsum(
        0.5 * (demodulated[:, 1:] + demodulated[:, :-1]) * steps, axis=1)], axis=1)

    def integral(at):
        return np.array([np.interp(at, turns, c.real) + 1j * np.interp(at, turns, c.imag)
                         for c in cumulative])
    phasors = (integral(centres + half) - integral(centres - half)) / revolutions
    at = np.searchsorted(turns, centres).clip(0, len(t) - 1)
    return OrderTrack(t[at], speed[at], orders, phasors, revolutions, str(name), str(unit))
