"""Designing the actuator commands against the engine torque.

For each frequency, the complex actuator displacements ``X_A`` (one per
active mount, amplitude in m, phase relative to the torque) that minimise the
weighted sum of squared output magnitudes

    J(X) = sum_k w_k |y_k|^2,   y = T_eng H_T + H_A X,

exactly: the least-squares solution without a stroke limit, and with
``|X_i| <= X_max,i`` the exact optimum of that convex problem (not a clipped
unconstrained one), found by a semismooth Newton iteration on the Lagrange
multipliers (`pt_active_mount.core.least_squares`), vectorised over frequency; and the
coupling of the optimum into the other DOFs.  Phase maps for a fixed amplitude are in
`pt_active_mount.analyses.phase_map`, the design along an engine run in
`pt_active_mount.analyses.run_design`.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import ModelError, ModelTypeError, PlausibilityWarning
from ..model.body import DOF_NAMES
from ..model.system import require_system
from ..results import ZERO_TEXT, Result, Table, magnitude_text
from ..validation import frequency_grid, name_selection, real_number
from ..core.signals import phase_in_degrees, roundoff_scale, signal_unit, without_roundoff
from ..core.least_squares import disk_least_squares
from .methods import _BASE_LOAD_NAMES, _evaluate_response, _require_stable
from ._plausibility import command_judgements

__all__ = ["design_actuator", "ActuatorDesign", "REDUCTION_CAP_DB"]


def _weights(targets, weights) -> np.ndarray:
    if weights is None:
        return np.ones(len(targets))
    if isinstance(weights, dict):
        unknown = [t for t in weights if t not in targets]
        if unknown:
            raise ModelError(f"weights {unknown}: not among the targets {list(targets)}")
        values = [weights.get(t, 1.0) for t in targets]
    else:
        values = list(weights)
        if len(values) != len(targets):
            raise ModelError(f"weights = {weights!r}: {len(values)} weights for "
                             f"{len(targets)} targets")
    values = np.array([real_number(f"weights[{t!r}]", v, minimum=0.0)
                       for t, v in zip(targets, values)])
    if not values.any():
        raise ModelError(f"weights = {weights!r}: at least one weight must be > 0")
    return values


def _limits(stroke_limit, actuators) -> np.ndarray:
    if stroke_limit is None:
        return np.full(len(actuators), np.inf)
    if isinstance(stroke_limit, dict):
        unknown = [m for m in stroke_limit if m not in actuators]
        if unknown:
            raise ModelError(f"stroke_limit {unknown}: not among the actuators {list(actuators)}")
        values = [stroke_limit.get(m, np.inf) for m in actuators]
    else:
        values = [stroke_limit] * len(actuators)
    return np.array([np.inf if v == np.inf else
                     real_number(f"stroke_limit[{m!r}]", v, minimum=0.0, strict=True, unit="m")
                     for m, v in zip(actuators, values)])


def _actuators(system, actuators) -> tuple:
    if not system.active_mounts:
        raise ModelError(f"system {system.name!r} has no active mount; nothing to design")
    return name_selection("actuators", actuators, system.active_mounts, system.active_mounts,
                          f"active mounts of {system.name!r}")


def _torque(torque, count) -> np.ndarray:
    if isinstance(torque, str):
        torque = real_number("torque", torque, unit="N*m")
    try:
        values = None if isinstance(torque, (str, bytes)) else \
            np.atleast_1d(np.asarray(torque, dtype=float))
    except (TypeError, ValueError):
        values = None
    if values is None or values.ndim != 1 or values.size not in (1, count):
        raise ModelTypeError(f"torque = {torque!r}: must be a number or one value per "
                             "frequency (N m)")
    if not np.all(np.isfinite(values)):
        raise ModelError(f"torque = {torque!r}: must be finite")
    return np.broadcast_to(values, (count,)).copy()


#: A residual below this fraction of the actuators-off response at the same frequency is
#: a cancellation: what is left is the round-off of the subtraction, not a level.
_CANCELLATION_FLOOR = 1e-6
#: The largest reduction reported, dB: ``-20 log10(_CANCELLATION_FLOOR)``.
REDUCTION_CAP_DB = 120.0


#: The largest command an active mount's actuator plausibly makes, m: beyond it (with no
#: stroke limit given) a design warns.  Electromagnetic actuators of active mounts move
#: about +-1 mm; 3 mm leaves room for a long-stroke one.
#: A target reduced by less than 1 dB (median over the band) while another DOF rises by more
#: than this, dB, is a design with little authority: it warns.
_LITTLE_AUTHORITY_DB = 6.0
#: The share of the band beyond which a design held at its stroke limit warns.
_MOSTLY_LIMITED = 0.5


def _db(passive, active) -> np.ndarray:
    """20 log10(|passive| / |active|) within +-120 dB (0 where both are 0).

    A residual at or below 1e-6 of the passive value is a
    cancellation and reads as the cap; the other way round, an output that was 0
    and moves is an amplification "from 0", also at the cap.
    """
    a, b = np.abs(passive), np.abs(active)
    with np.errstate(divide="ignore", invalid="ignore"):
        value = 20.0 * np.log10(a / b)
    value = np.where((a == 0.0) & (b == 0.0), 0.0, value)
    return np.clip(np.nan_to_num(value, nan=0.0, posinf=REDUCTION_CAP_DB,
                                 neginf=-REDUCTION_CAP_DB), -REDUCTION_CAP_DB, REDUCTION_CAP_DB)


def _db_text(value: float, width: int = 12) -> str:
    """A reduction for a table: the number, or "cancelled" at the cap."""
    text = "cancelled" if value >= REDUCTION_CAP_DB else f"{value:.1f}"
    return f"{text:>{width}}"


@dataclass(frozen=True)
class ActuatorDesign(Result):
    """The optimal actuator commands and what they do to every output.

    Attributes
    ----------
    system_name : str
    f_hz : ndarray, shape (n,)
    actuators : tuple of str
        Active mounts used, in the order of ``commands``.
    commands : ndarray, complex, shape (actuators, n)
        ``X_A e^{j phi_A}`` in m, phase relative to the torque.
    at_limit : ndarray, bool, shape (actuators, n)
        Where the stroke limit is active (``|X_A| = X_max``).
    targets : tuple of str
    weights : ndarray
    stroke_limit : ndarray
        Per actuator, m (``inf``: none).
    torque : ndarray
        T_eng per frequency, N m.
    outputs : tuple of str
        Every output (system outputs and the base load).
    residual, passive : ndarray, complex, shape (outputs, n)
        Complex amplitudes with the optimal commands and with the actuators off.
    method : str
    system : MountingSystem
        The system it was designed for.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> design = pam.design_actuator(pam.example("park-singh-active"), [10.0, 20.0])
    >>> design.actuators, design.commands.shape
    (('m1',), (1, 2))
    """

    system_name: str
    f_hz: np.ndarray
    actuators: tuple
    commands: np.ndarray
    at_limit: np.ndarray
    targets: tuple
    weights: np.ndarray
    stroke_limit: np.ndarray
    torque: np.ndarray
    outputs: tuple
    residual: np.ndarray
    passive: np.ndarray
    method: str
    system: Any = field(default=None, repr=False, compare=False)

    @property
    def amplitude(self) -> np.ndarray:
        """``|X_A|`` per actuator and frequency, m."""
        return np.abs(self.commands)

    @property
    def phase_deg(self) -> np.ndarray:
        """Phase of ``X_A`` relative to the torque, degrees in [0, 360)."""
        return phase_in_degrees(self.commands)

    def as_commands(self) -> dict:
        """The optimal commands as ``harmonic_response(commands=...)`` takes them:
        mount -> complex phasor per frequency, m (``harmonic_response`` also takes the
        design itself).

        Examples
        --------
        >>> import numpy as np, pt_active_mount as pam
        >>> system = pam.example("park-singh-active")
        >>> design = pam.design_actuator(system, [10.0, 20.0], stroke_limit=1e-3)
        >>> response = pam.harmonic_response(system, design.f_hz, commands=design)
        >>> bool(np.allclose(response["rx"], design.residual[design.outputs.index("rx")]))
        True
        """
        return {mount: np.array(self.commands[i]) for i, mount in enumerate(self.actuators)}

    def _rows(self, names):
        return [self.outputs.index(n) for n in names]

    def cost(self, which: str = "residual") -> np.ndarray:
        """The weighted cost ``sum_k w_k |y_k|^2`` per frequency (``"residual"`` or ``"passive"``)."""
        values = self.residual if which == "residual" else self.passive
        return self.weights @ np.abs(values[self._rows(self.targets)]) ** 2

    def reduction_db(self, output: str) -> np.ndarray:
        """``20 log10(|y_off| / |y_opt|)``: positive where the actuators reduce the output.

        Capped at 120 dB: beyond it the output is
        `cancelled`, and the number would be round-off.
        """
        k = self._output(output)
        return _db(self.passive[k], self.residual[k])

    def reduction_text(self, output: str) -> list:
        """`reduction_db` for tables: ``"12.3"`` dB, or ``"cancelled"`` at the cap."""
        return [_db_text(value, 0) for value in self.reduction_db(output)]

    def cancelled(self, output: str) -> np.ndarray:
        """Where the residual is at most 1e-6 of the actuators-off response."""
        k = self._output(output)
        passive = np.abs(self.passive[k])
        return (passive > 0) & (np.abs(self.residual[k]) <= _CANCELLATION_FLOOR * passive)

    def _output(self, output: str) -> int:
        if output not in self.outputs:
            raise ModelError(f"output {output!r}: unknown; the outputs are {list(self.outputs)}")
        return self.outputs.index(output)

    def coupling(self) -> dict:
        """What the optimum does to the non-target DOFs.

        For each of ``x``..``rz`` that is not a target: the largest
        amplification in dB (``-reduction``) and where, and the share of the
        band where it is amplified; the paper notes that the active force
        couples z, rx and ry even in a decoupled layout.  Frequencies where a
        DOF moves less than ``ROUNDOFF`` (1e-9) of the largest motion of its unit
        count as not moving: round-off is not coupling.  A DOF that moves only
        with the actuators on has ``max_amplification_db = None`` and
        ``from_zero = True``.
        """
        report = {}
        for dof in DOF_NAMES:
            if dof in self.targets:
                continue
            k = self.outputs.index(dof)
            scale = max(roundoff_scale(self.outputs, self.passive, dof),
                        roundoff_scale(self.outputs, self.residual, dof))
            passive = without_roundoff(self.passive[k], scale)
            residual = without_roundoff(self.residual[k], scale)
            change = -_db(passive, residual)
            meaningful = (passive != 0) | (residual != 0)
            worst = int(np.argmax(np.where(meaningful, change, -np.inf))) if meaningful.any() \
                else 0
            from_zero = bool(meaningful.any() and passive[worst] == 0)
            report[dof] = {"max_amplification_db": None if from_zero else
                           float(change[worst]) if meaningful.any() else 0.0,
                           "from_zero": from_zero,
                           "at_hz": float(self.f_hz[worst]),
                           "amplified_fraction": float(np.mean(change[meaningful] > 0.0))
                           if meaningful.any() else 0.0,
                           "peak_passive": float(np.abs(passive).max()),
                           "peak_residual": float(np.abs(residual).max())}
        return report

    def table(self, rows: int = 11) -> str:
        """The commands (mm, degrees) and the target reductions (dB) at up to ``rows`` frequencies.

        Parameters
        ----------
        rows : int
            How many frequencies, evenly spread over the grid (ends included).
        """
        f = self.f_hz
        lines = [f"{'f [Hz]':>8}" + "".join(f" {m + ' [mm]':>11} {'phase [deg]':>11}"
                                            for m in self.actuators)
                 + "".join(f" {t + ' [dB]':>12}" for t in self.targets)]
        for k in np.unique(np.linspace(0, len(f) - 1, min(len(f), rows)).round().astype(int)):
            row = f"{f[k]:8.2f}" + "".join(f" {1e3 * self.amplitude[i, k]:11.4f} "
                                           f"{self.phase_deg[i, k]:11.1f}"
                                           for i in range(len(self.actuators)))
            row += "".join(" " + _db_text(self.reduction_db(t)[k]) for t in self.targets)
            lines.append(row)
        return "\n".join(lines)

    def tables(self, rows: int = 11) -> tuple:
        """Two `Table` objects: the commands and each target's reduction at up to ``rows``
        frequencies, and what the optimum does to the other DOFs (`coupling`)."""
        f = self.f_hz
        picks = np.unique(np.linspace(0, len(f) - 1, min(len(f), rows)).round().astype(int))
        commands = Table(
            "optimal commands (phase relative to the torque) and the targets' reduction",
            ("f [Hz]",) + tuple(f"{m} amplitude [mm]" for m in self.actuators)
            + tuple(f"{m} phase vs torque [deg]" for m in self.actuators)
            + tuple(f"{t} reduction [dB]" for t in self.targets),
            tuple((f[k],) + tuple(1e3 * self.amplitude[:, k]) + tuple(self.phase_deg[:, k])
                  + tuple("cancelled" if r >= REDUCTION_CAP_DB else r
                          for r in (self.reduction_db(t)[k] for t in self.targets))
                  for k in picks),
            (".2f",) + (".3f",) * len(self.actuators) + (".1f",) * len(self.actuators)
            + (".1f",) * len(self.targets))
        coupling = []
        for dof, row in self.coupling().items():
            off = row["peak_passive"]
            change = "from 0" if row["from_zero"] else "cancelled" \
                if row["max_amplification_db"] <= -REDUCTION_CAP_DB else \
                row["max_amplification_db"]
            coupling.append((dof, magnitude_text(off, ".3e"), magnitude_text(
                row["peak_residual"], ".3e", ZERO_TEXT if off == 0 else "0 (cancelled)"),
                signal_unit(dof), change, row["at_hz"], 100 * row["amplified_fraction"]))
        return commands, Table(
            "what the optimum does to the other DOFs (round-off counts as no motion)",
            ("DOF", "peak, actuators off", "peak, optimal commands", "unit",
             "largest change [dB]", "at [Hz]", "amplified over [% of band]"),
            tuple(coupling), ("", "", "", "", "+.1f", ".2f", ".0f"))

    def plot(self, **options):
        """Commands and targets over frequency: `plot_design`."""
        from ..presentation.actuator_plots import plot_design
        return plot_design(self, **options)

    def coupling_table(self) -> str:
        """`coupling` as a readable table."""
        lines = [f"{'DOF':<4} {'peak off':>15} {'peak on':>15} {'max ampl. [dB]':>15} "
                 f"{'at [Hz]':>8} {'amplified':>9}"]
        for dof, row in self.coupling().items():
            change = "from 0" if row["from_zero"] else \
                "cancelled" if row["max_amplification_db"] <= -REDUCTION_CAP_DB else \
                f"{row['max_amplification_db']:.1f}"
            off = row["peak_passive"]
            peaks = [magnitude_text(off, ".3e"), magnitude_text(
                row["peak_residual"], ".3e", ZERO_TEXT if off == 0 else "0 (cancelled)")]
            lines.append(f"{dof:<4} {peaks[0]:>15} {peaks[1]:>15} {change:>15} "
                         f"{row['at_hz']:8.2f} {100 * row['amplified_fraction']:8.0f}%")
        lines.append(f"{ZERO_TEXT}: the DOF does not move, to round-off, with the actuators "
                     "off or on; 0 (cancelled): the actuators stop it; from 0: it moves only "
                     "with the actuators on")
        return "\n".join(lines)

    def plausibility(self) -> tuple:
        """What makes the design implausible, one message each (empty for a plausible one).

        - without a stroke limit, a command beyond 3 mm;
        - a target whose median reduction is under 1 dB while a non-target DOF is
          amplified by more than 6 dB (the actuators have little
          authority over it);
        - an actuator at its stroke limit over more than half the band.

        `design_actuator` warns each as a `PlausibilityWarning`; the report lists them.
        """
        messages = []
        worst = [(row["max_amplification_db"], dof, row["at_hz"])
                 for dof, row in self.coupling().items()
                 if row["max_amplification_db"] is not None and not row["from_zero"]]
        worst = max(worst, default=None)
        rises = "" if worst is None or worst[0] <= 0.0 else \
            f"; {worst[1]} rises by up to {worst[0]:.1f} dB (at {worst[2]:.4g} Hz)"
        for message in command_judgements(self.actuators, self.amplitude, self.f_hz,
                                          self.stroke_limit):
            messages.append(f"{message}, with no stroke limit given{rises}; give stroke_limit "
                            "(--stroke-limit) for a design an actuator can make")
        for target in self.targets:
            median = float(np.median(self.reduction_db(target)))
            if median < 1.0 and worst is not None and worst[0] > _LITTLE_AUTHORITY_DB:
                messages.append(
                    f"target {target}: reduced by a median {median:.1f} dB over "
                    f"{self.f_hz[0]:.4g}-{self.f_hz[-1]:.4g} Hz (under 1 dB) while {worst[1]} "
                    f"rises by up to {worst[0]:.1f} dB (at {worst[2]:.4g} Hz): "
                    + ("the actuator at " if len(self.actuators) == 1 else "the actuators at ")
                    + f"{', '.join(self.actuators)} "
                    + ("has" if len(self.actuators) == 1 else "have")
                    + f" little authority over {target}")
        for i, mount in enumerate(self.actuators):
            share = float(self.at_limit[i].mean())
            if share > _MOSTLY_LIMITED:
                messages.append(
                    f"actuator {mount}: at its stroke limit of {1e3 * self.stroke_limit[i]:g} mm "
                    f"over {100 * share:.0f} % of the band: the stroke, not the optimum, sets "
                    "the design there")
        return tuple(messages)

    def as_dict(self) -> dict:
        """The JSON form of ``pt-active-mount actuator --json``."""
        limits = [None if not np.isfinite(v) else float(v) for v in self.stroke_limit]
        stroke = limits[0] if len(set(limits)) == 1 else dict(zip(self.actuators, limits))
        return {"system": self.system_name, "targets": list(self.targets),
                "stroke_limit": stroke, "frequency_hz": self.f_hz.tolist(),
                "actuators": {m: {"amplitude": self.amplitude[i].tolist(),
                                  "phase_deg": self.phase_deg[i].tolist()}
                              for i, m in enumerate(self.actuators)},
                "residual": {o: {"real": self.residual[k].real.tolist(),
                                 "imag": self.residual[k].imag.tolist()}
                             for k, o in enumerate(self.outputs)},
                "reduction_db": {o: self.reduction_db(o).tolist() for o in self.outputs},
                "reduction_cap_db": REDUCTION_CAP_DB,
                "cancelled": {o: self.cancelled(o).tolist() for o in self.outputs}}


def _system_response(system, f_hz, actuators, method):
    _require_stable(system, "the actuator design")
    outputs = list(system.output_names) + list(_BASE_LOAD_NAMES)
    inputs = ["T"] + [f"xa_{m}" for m in actuators]
    f, _, outputs, data = _evaluate_response(system, f_hz, inputs, outputs, method)
    return f, tuple(outputs), np.moveaxis(data, 2, 0)  # (frequency, output, input) view


def design_actuator(system, f_hz, torque=100.0, targets=None, weights=None,
                    stroke_limit=None, actuators=None, method: str = "modal") -> ActuatorDesign:
    """Optimal actuator commands against a harmonic engine torque, per frequency.

    Parameters
    ----------
    system : MountingSystem
    f_hz : array_like
        Frequencies, Hz.
    torque : float or array_like
        ``T_eng``, N m (one value, or one per frequency).
    targets : sequence of str, optional
        Outputs to quieten: ``x``..``rz``, ``F_<mount>_<axis>``, the base load
        ``base_Fx``..``base_Mz``, or a named point's ``x_<point>``...; default
        the roll about the crank axis (`MountingSystem.roll_dof`).
    weights : dict or sequence of float, optional
        ``w_k >= 0`` per target (default 1).  Targets in different units
        (m, rad, N) are summed as given: choose the weights accordingly.
    stroke_limit : float or dict, optional
        ``X_max`` in m, for all actuators or per mount; the result is the
        exact constrained optimum.
    actuators : sequence of str, optional
        The active mounts to use (default all).
    method : {"modal", "direct", "state-space"}
        The frequency-response method underneath.

    Returns
    -------
    ActuatorDesign

    Warns
    -----
    PlausibilityWarning
        For each of `ActuatorDesign.plausibility`: commands beyond a
        plausible stroke, a target the actuators have little authority over, a
        stroke limit active over most of the band.

    See Also
    --------
    ActuatorDesign.plausibility, phase_map, design_along_run

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> design = pam.design_actuator(pam.example("park-singh-active"), [20.0], targets=["rx"])
    >>> bool(design.reduction_db("rx")[0] > 100)   # one actuator cancels one target
    True
    >>> limited = pam.design_actuator(pam.example("park-singh-active"), [20.0], targets=["rx"],
    ...                               stroke_limit=0.1e-3)
    >>> round(float(limited.amplitude[0, 0]), 12), bool(limited.at_limit[0, 0])
    (0.0001, True)
    """
    require_system(system)
    actuators = _actuators(system, actuators)
    targets = name_selection("targets", targets, system.output_names + _BASE_LOAD_NAMES,
                             (system.roll_dof,), "outputs")
    w = _weights(targets, weights)
    limits = _limits(stroke_limit, actuators)
    f = frequency_grid(f_hz)
    T = _torque(torque, len(f))
    f, outputs, H = _system_response(system, f, actuators, method)
    rows = [outputs.index(t) for t in targets]
    root = np.sqrt(w)
    y0 = T[:, None] * H[:, rows, 0]                       # (n, targets)
    A = root[None, :, None] * H[:, rows, 1:]              # (n, targets, actuators)
    X, at_limit = disk_least_squares(A, root * y0, limits)
    passive = T[:, None] * H[:, :, 0]
    residual = passive + np.einsum("noa,na->no", H[:, :, 1:], X)
    design = ActuatorDesign(system.name, f, actuators, X.T, at_limit.T, targets, w, limits, T,
                            outputs, residual.T, passive.T, method, system)
    for message in design.plausibility():
        warnings.warn(f"{system.name}: {message}", PlausibilityWarning, stacklevel=2)
    return design


