"""The actuator design along an engine run: the optimal commands of the firing order (or any
order) at every speed of a run-up, as the rpm maps of an active-mount calibration."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from ..model.system import require_system
from ..results import Result
from ..validation import frequency_grid, real_number
from .engine import engine_order

from .actuator import ActuatorDesign, design_actuator

__all__ = ["design_along_run", "RunDesign"]


@dataclass(frozen=True)
class RunDesign(Result):
    """An actuator design along an engine run: rpm, the order and the design at its frequency.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> run = pam.design_along_run(pam.example("park-singh-active"), [1200.0], cylinders=4)
    >>> run.order, run.f_hz.tolist()
    (2.0, [40.0])
    """

    rpm: np.ndarray
    order: float
    design: ActuatorDesign

    @property
    def f_hz(self) -> np.ndarray:
        """The order's frequency at each rpm, ``order * rpm / 60``."""
        return self.design.f_hz

    def table(self) -> str:
        """The design along the run, one row per rpm."""
        rows = self.design.table(rows=len(self.rpm)).split("\n")
        lines = [f"order {self.order:g}", f"{'rpm':>8} " + rows[0]]
        lines += [f"{rpm:8.0f} " + row for rpm, row in zip(self.rpm, rows[1:])]
        return "\n".join(lines)

    def plot(self, **options):
        """The commands and targets along the run (over the order's frequency): `plot_design`."""
        return self.design.plot(**options)


def design_along_run(system, rpm, cylinders: int = 4, strokes: int = 4, order=None,
                     torque=100.0, targets=None, weights=None, stroke_limit=None,
                     actuators=None, method: str = "modal") -> RunDesign:
    """The actuator design along an engine run: the optimal command at one order, per rpm.

    Not to be confused with `track_orders`, which demodulates a measured or simulated
    signal into its orders.

    Parameters
    ----------
    system : MountingSystem
        The mounting system.
    rpm : array_like
        Engine speeds, rev/min (> 0).
    cylinders, strokes : int
        Define the firing order (`engine_order`) unless ``order`` is given.
    order : float, optional
        The torque order to track (e.g. 1.5 for a three-cylinder four-stroke).
    torque : float or array_like
        Order amplitude, N m, or one per rpm.
    targets, weights, stroke_limit, actuators : optional
        As in `design_actuator`.
    method : {"modal", "direct", "state-space"}
        Frequency-response method (see `frf`).

    Other parameters are those of `design_actuator`.

    Returns
    -------
    RunDesign
        The speeds, the order and the `ActuatorDesign` at its frequency per speed.

    See Also
    --------
    design_actuator : the design over a frequency band
    fxlms : an adaptive controller along a run
    track_orders : an order of a simulated run

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> run = pam.design_along_run(pam.example("park-singh-active"), [600, 1500, 3000])
    >>> run.f_hz.tolist()
    [20.0, 50.0, 100.0]
    """
    require_system(system)
    order = engine_order(cylinders, strokes) if order is None else \
        real_number("order", order, minimum=0.0, strict=True)
    speeds = frequency_grid(rpm)
    if np.any(speeds <= 0.0):
        raise ModelError(f"rpm = {rpm!r}: engine speeds must be > 0")
    design = design_actuator(system, order * speeds / 60.0, torque, targets, weights,
                             stroke_limit, actuators, method)
    return RunDesign(speeds, order, design)
