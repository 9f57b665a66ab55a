"""Phase maps: the response over the actuator phase against the torque at a fixed amplitude,
at one frequency (`phase_sweep`) or over a band (`phase_map`), with the best phase."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from ..model.system import require_system
from ..results import Result
from ..validation import real_number
from ..core.signals import phase_in_degrees
from .methods import _BASE_LOAD_NAMES

from .actuator import _actuators, _system_response

__all__ = ["phase_map", "phase_sweep", "PhaseMap"]


@dataclass(frozen=True)
class PhaseMap(Result):
    """``|y|`` of one output over frequency x actuator phase, at a fixed amplitude.

    Attributes
    ----------
    f_hz : ndarray, shape (n,)
    phases_deg : ndarray, shape (p,)
    magnitude : ndarray, shape (n, p)
    optimum_phase_deg : ndarray, shape (n,)
        The exact minimising phase at each frequency (not the grid's best);
        `plot_phase_map` draws it on the map.
    optimum_magnitude : ndarray, shape (n,)
    passive_magnitude : ndarray, shape (n,)
        ``|y|`` with the actuator off.
    output, mount : str
    amplitude : float

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> m = pam.phase_map(pam.example("park-singh-active"), [20.0], "m1", 1e-3)
    >>> m.mount, m.magnitude.shape
    ('m1', (1, 361))
    """

    f_hz: np.ndarray
    phases_deg: np.ndarray
    magnitude: np.ndarray
    optimum_phase_deg: np.ndarray
    optimum_magnitude: np.ndarray
    passive_magnitude: np.ndarray
    output: str
    mount: str
    amplitude: float

    def table(self) -> str:
        """The optimum phase and the residual ``|y|`` there, against the actuator off."""
        lines = [f"{'f [Hz]':>8} {'optimum phase [deg]':>20} {'|' + self.output + '| off':>14} "
                 f"{'|' + self.output + '| at optimum':>20}"]
        for k, f in enumerate(self.f_hz):
            lines.append(f"{f:8.2f} {self.optimum_phase_deg[k]:20.1f} "
                         f"{self.passive_magnitude[k]:14.4e} {self.optimum_magnitude[k]:20.4e}")
        return "\n".join(lines)

    def plot(self, **options):
        """The magnitude over frequency and phase with the optimum: `plot_phase_map`."""
        from ..presentation.actuator_plots import plot_phase_map
        return plot_phase_map(self, **options)


def _phases(phases_deg):
    if phases_deg is None:
        return np.linspace(0.0, 360.0, 361)
    phases = np.asarray(phases_deg, dtype=float)
    if phases.ndim != 1 or phases.size == 0 or not np.all(np.isfinite(phases)):
        raise ModelError(f"phases_deg = {phases_deg!r}: must be a non-empty 1-D array of "
                         "finite angles (deg)")
    return phases


def phase_map(system, f_hz, mount: str, amplitude: float, output: str | None = None,
              phases_deg=None, torque: float = 100.0, method: str = "modal") -> PhaseMap:
    """``|y|`` of one output for a fixed actuator amplitude over frequency x phase.

    The exact optimum phase of ``y = y_0 + X_A e^{j phi} h`` is
    ``phi* = arg(-y_0 / h)``, traced by `plot_phase_map`.

    Parameters
    ----------
    system : MountingSystem
        The mounting system.
    f_hz : array_like
        Frequencies, Hz.
    mount : str
        The active mount.
    amplitude : float
        Actuator amplitude X_A, m.
    output : str, optional
        The output whose magnitude is mapped (default the roll, `MountingSystem.roll_dof`).
    phases_deg : array_like, optional
        Actuator phases, degrees (default 0..360 in 1-degree steps).
    torque : float
        Torque amplitude, N m.
    method : {"modal", "direct", "state-space"}
        Frequency-response method (see `frf`).

    Returns
    -------
    PhaseMap
        ``|y|`` per frequency and phase, the best phase per frequency and the optimum traced
        on it.

    See Also
    --------
    plot_phase_map : the map drawn
    phase_sweep : one frequency
    design_actuator : amplitude and phase both free

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> m = pam.phase_map(pam.example("park-singh-active"), [10.0, 20.0], "m1", 1e-3)
    >>> m.magnitude.shape
    (2, 361)
    >>> bool((m.optimum_magnitude <= m.magnitude.min(axis=1) + 1e-15).all())
    True
    """
    require_system(system)
    actuators = _actuators(system, [mount])
    amplitude = real_number("amplitude", amplitude, minimum=0.0, unit="m")
    torque = real_number("torque", torque, unit="N*m")
    output = system.roll_dof if output is None else output
    if output not in system.output_names + _BASE_LOAD_NAMES:
        raise ModelError(f"output {output!r}: unknown; choose from "
                         f"{list(system.output_names + _BASE_LOAD_NAMES)}")
    phases = _phases(phases_deg)
    f, outputs, H = _system_response(system, f_hz, actuators, method)
    k = outputs.index(output)
    y0, h = torque * H[:, k, 0], H[:, k, 1]
    magnitude = np.abs(y0[:, None] + amplitude * np.exp(1j * np.radians(phases))[None, :]
                       * h[:, None])
    with np.errstate(divide="ignore", invalid="ignore"):
        best = np.where(h != 0, np.angle(-y0 / np.where(h != 0, h, 1.0)), 0.0)
    optimum = np.abs(y0 + amplitude * np.exp(1j * best) * h)
    return PhaseMap(f, phases, magnitude, phase_in_degrees(np.exp(1j * best)), optimum,
                    np.abs(y0), output, actuators[0], amplitude)


def phase_sweep(system, f_hz: float, mount: str, amplitude: float, output: str | None = None,
                phases_deg=None, torque: float = 100.0, method: str = "modal") -> PhaseMap:
    """`phase_map` at a single frequency: ``|y|`` against the actuator phase.

    Parameters
    ----------
    system : MountingSystem
        The mounting system.
    f_hz : float
        One frequency, Hz.
    mount : str
        The active mount.
    amplitude : float
        Actuator amplitude X_A, m.
    output : str, optional
        The output whose magnitude is mapped (default the roll, `MountingSystem.roll_dof`).
    phases_deg : array_like, optional
        Actuator phases, degrees (default 0..360 in 1-degree steps).
    torque : float
        Torque amplitude, N m.
    method : {"modal", "direct", "state-space"}
        Frequency-response method (see `frf`).

    Returns
    -------
    PhaseMap
        The map at one frequency: ``|y|`` per phase, and the best phase.

    See Also
    --------
    phase_map : the same over a band
    design_actuator : the optimal amplitude and phase

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> sweep = pam.phase_sweep(pam.example("park-singh-active"), 20.0, "m1", 1e-3)
    >>> sweep.magnitude.shape
    (1, 361)
    """
    require_system(system)
    if np.ndim(f_hz) != 0:
        raise ModelError(f"f_hz = {f_hz!r}: a phase sweep is at one frequency; use phase_map "
                         "for several")
    return phase_map(system, [f_hz], mount, amplitude, output, phases_deg, torque, method)
