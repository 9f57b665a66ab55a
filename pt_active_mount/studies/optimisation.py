"""Layout optimisation for TRA decoupling and frequency placement (scipy.optimize, bounded).

The objective, for the complex modes of the spectrally-varying system, is

    J = w_d (1 - roll purity)
      + w_w sum over body modes of (distance outside the window / window width)^2
      + w_s sum over neighbouring body modes of max(0, 1 - gap / separation)^2,

with the chosen parameters (`parameter_names`) inside their bounds; bounds
on ``<mount>.L_k`` are the manufacturing limits of the stiffness ratio.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import optimize

from ..analyses.decoupling import DecouplingReport, decoupling_report, roll_purity
from ..analyses.modes import complex_modes
from ..errors import ModelError
from ..model.parameters import get_parameter, parameter_names, with_parameters
from ..model.system import require_system
from ..results import Result
from ..validation import real_number

__all__ = ["optimise_layout", "LayoutOptimisation"]

_METHODS = ("L-BFGS-B", "Powell", "Nelder-Mead", "differential_evolution")

#: Every term of the objective is a non-negative penalty, so its least value is 0: an
#: objective at or below this has converged, whatever the optimiser's own test said.
_OBJECTIVE_TOLERANCE = 1e-12

_TERMS = {"decoupling": "(1 - roll purity)", "window": "window penalty",
          "separation": "separation penalty"}


def _weights(weights) -> dict:
    w = {"decoupling": 1.0, "window": 1.0, "separation": 1.0, **(weights or {})}
    unknown = sorted(set(w) - set(_TERMS))
    if unknown:
        raise ModelError(f"weights: unknown term(s) {unknown}; the terms are {list(_TERMS)}")
    return {k: real_number(f"weights[{k!r}]", v, minimum=0.0) for k, v in w.items()}


def _objective_terms(system, band_hz, min_separation_hz, weights) -> dict:
    """Each weighted term of the objective (the module docstring); their sum is J."""
    w = _weights(weights)
    modes = complex_modes(system)
    _, purity = roll_purity(system, modes)
    terms = {"decoupling": w["decoupling"] * (1.0 - purity)}
    body = np.sort([m.frequency_hz for m in modes if m.kind == "body"])
    if band_hz is not None:
        low, high = band_hz
        width = high - low
        outside = np.maximum(low - body, 0.0) + np.maximum(body - high, 0.0)
        terms["window"] = w["window"] * float(np.sum((outside / width) ** 2))
    if min_separation_hz:
        gaps = np.diff(body)
        terms["separation"] = w["separation"] * float(np.sum(np.maximum(
            0.0, 1.0 - gaps / min_separation_hz) ** 2))
    return terms


def _definition(terms: dict, weights) -> str:
    w = _weights(weights)
    return "J = " + " + ".join(f"{w[k]:g} x {_TERMS[k]}" for k in terms)


def _layout_objective(system, band_hz=None, min_separation_hz=None,
                     weights=None) -> float:
    """The objective `optimise_layout` minimises, for one system (see the module docstring).

    Parameters
    ----------
    system : MountingSystem
        The mounting system.
    band_hz : (float, float), optional
        Keep the body modes inside this band, Hz.
    min_separation_hz : float, optional
        Penalise body modes closer than this, Hz.
    weights : dict, optional
        Weights of the terms.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> round(_layout_objective(pam.example("park-singh-decoupled")), 12)
    0.0
    """
    require_system(system)
    return float(sum(_objective_terms(system, band_hz, min_separation_hz, weights).values()))


@dataclass(frozen=True)
class LayoutOptimisation(Result):
    """The result of `optimise_layout`.

    Attributes
    ----------
    system : MountingSystem
        The optimised layout (a new system).
    values : dict
        The optimised parameters.
    start : dict
        Their starting values.
    bounds : dict
        name -> (low, high).
    history : ndarray
        The objective at every evaluation, in order.
    objective_before, objective_after : float
    before, after : DecouplingReport
    success : bool
    message : str
        A complete sentence: converged or not, why (scipy's status, as words), and for an
        answer short of the target whether it is a local minimum and the way out.
    optimum : {"global", "local", "best found"}
        ``"global"`` when the objective reached its least value 0 (`reached_target`: no
        layout does better); above it, ``"local"`` for a local method (the minimum
        nearest the start: a lower one may exist), ``"best found"`` for
        ``differential_evolution`` (a search of the whole box, without a proof).
    definition : str
        The objective minimised, ``J = w x term + ...`` (the terms the call used).
    terms_before, terms_after : dict
        Each weighted term of ``J`` for the start and the result.
    evaluations : int

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> result = pam.optimise_layout(pam.example("park-singh-coupled"), {"m1.angles.x": (-30, 30)},
    ...                              maxiter=3)
    >>> list(result.values)
    ['m1.angles.x']
    """

    system: object
    values: dict
    start: dict
    bounds: dict
    history: np.ndarray
    objective_before: float
    objective_after: float
    before: DecouplingReport
    after: DecouplingReport
    success: bool
    message: str
    evaluations: int
    definition: str = ""
    terms_before: dict | None = None
    terms_after: dict | None = None
    optimum: str = "local"

    @property
    def reached_target(self) -> bool:
        """Whether the objective reached its least value, 0 (every term met): then the layout
        is a global optimum, whatever method found it."""
        return self.objective_after <= _OBJECTIVE_TOLERANCE

    def table(self) -> str:
        """Objective and roll purity before and after, and every optimised parameter."""
        lines = [f"{self.system.name}: objective {self.objective_before:.6g} -> "
                 f"{self.objective_after:.6g} in {self.evaluations} evaluations.",
                 self.message, f"objective minimised: {self.definition}; its terms "
                 + ", ".join(f"{k} {self.terms_before[k]:.3g} -> {self.terms_after[k]:.3g}"
                             for k in self.terms_after)]
        for name, value in self.values.items():
            low, high = self.bounds[name]
            lines.append(f"  {name} = {value:.6g} (start {self.start[name]:.6g}, bounds "
                         f"{low:g}..{high:g})")
        lines.append(f"roll purity {self.before.purity:.6f} -> {self.after.purity:.6f}")
        return "\n".join(lines)

    def plot(self, **options):
        """The objective history and the energy distributions before and after: `plot_optimisation`."""
        from ..presentation.study_plots import plot_optimisation
        return plot_optimisation(self, **options)

    def as_dict(self) -> dict:
        """The JSON form of ``pt-active-mount optimise --json``."""
        return {"system": self.system.name, "values": self.values, "start": self.start,
                "bounds": {k: list(v) for k, v in self.bounds.items()},
                "objective_before": self.objective_before,
                "objective_after": self.objective_after,
                "purity_before": self.before.purity, "purity_after": self.after.purity,
                "frequencies_before_hz": self.before.frequencies_hz.tolist(),
                "frequencies_after_hz": self.after.frequencies_hz.tolist(),
                "success": self.success, "message": self.message,
                "evaluations": self.evaluations, "objective": self.definition,
                "terms_before": self.terms_before, "terms_after": self.terms_after,
                "optimum": self.optimum, "reached_target": self.reached_target}


def optimise_layout(system, variables: dict, band_hz=None, min_separation_hz=None,
                    weights=None, method: str = "L-BFGS-B", maxiter: int = 200,
                    seed: int | None = 0, name: str | None = None) -> LayoutOptimisation:
    """Choose mount locations, angles and stiffness rates to decouple the TRA and place modes.

    Parameters
    ----------
    system : MountingSystem
        The starting layout (its parameter values must lie inside the bounds).
    variables : dict
        ``{parameter name: (low, high)}``, e.g. ``{"m1.location.z": (-0.1, 0.05),
        "m1.angles.x": (-30, 30), "m3.L_k": (2.0, 4.0)}``.
    band_hz : (float, float), optional
        Body-mode frequencies should lie in it, Hz.
    min_separation_hz : float, optional
        Neighbouring body modes should be at least this far apart, Hz.
    weights : dict, optional
        ``{"decoupling": ..., "window": ..., "separation": ...}`` (default 1 each).
    method : {"L-BFGS-B", "Powell", "Nelder-Mead", "differential_evolution"}
        Local bounded methods start from the layout; ``differential_evolution``
        searches the whole box (seeded by ``seed``).
    maxiter : int
    name : str, optional
        Name of the new system (default ``<name>-optimised``).
    seed : int, optional
        Seed of ``differential_evolution``.

    Returns
    -------
    LayoutOptimisation

    See Also
    --------
    decoupling_report : what it improves
    sweep : the batched evaluation it uses
    plot_optimisation : before and after drawn

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> result = pam.optimise_layout(pam.example("park-singh-coupled"),
    ...                              {"m1.location.z": (-0.1, 0.05), "m1.angles.x": (-30, 30)})
    >>> result.after.purity > 1 - 1e-9, result.objective_after < result.objective_before
    (True, True)
    """
    require_system(system)
    if method not in _METHODS:
        raise ModelError(f"method = {method!r}: must be one of {_METHODS}")
    if not isinstance(variables, dict) or not variables:
        raise ModelError(f"variables = {variables!r}: give at least one parameter with bounds, "
                         "e.g. {'m1.location.z': (-0.1, 0.05)}")
    known = parameter_names(system)
    bounds, start = {}, {}
    for key, bound in variables.items():
        if key not in known:
            raise ModelError(f"variables: {key!r} is not a parameter of {system.name!r}; see "
                             "parameter_names(system)")
        if np.ndim(bound) != 1 or len(bound) != 2:
            raise ModelError(f"variables[{key!r}] = {bound!r}: must be (low, high)")
        low = real_number(f"variables[{key!r}] low", bound[0])
        high = real_number(f"variables[{key!r}] high", bound[1])
        if not low < high:
            raise ModelError(f"variables[{key!r}] = ({low:g}, {high:g}): low must be < high")
        value = get_parameter(system, key)
        if not low <= value <= high:
            raise ModelError(f"variables[{key!r}]: the start value {value:g} is outside "
                             f"({low:g}, {high:g})")
        bounds[key], start[key] = (low, high), value
    if band_hz is not None:
        low, high = (real_number("band_hz", v, minimum=0.0) for v in band_hz)
        if not low < high:
            raise ModelError(f"band_hz = {band_hz!r}: low must be < high")
        band_hz = (low, high)
    if min_separation_hz is not None:
        min_separation_hz = real_number("min_separation_hz", min_separation_hz, minimum=0.0,
                                        strict=True)
    if isinstance(maxiter, bool) or not isinstance(maxiter, int) or maxiter < 1:
        raise ModelError(f"maxiter = {maxiter!r}: must be a whole number >= 1")
    _weights(weights)
    keys = list(bounds)
    low = np.array([bounds[k][0] for k in keys])
    span = np.array([bounds[k][1] - bounds[k][0] for k in keys])
    history = []

    def build(unit):
        return with_parameters(system, dict(zip(keys, low + span * np.clip(unit, 0.0, 1.0))))

    def objective(unit):
        try:
            value = _layout_objective(build(unit), band_hz, min_separation_hz, weights)
        except ModelError:  # e.g. a layout that no longer restrains the body
            value = 1e6
        history.append(value)
        return value

    x0 = (np.array([start[k] for k in keys]) - low) / span
    objective_before = objective(x0)
    unit_bounds = [(0.0, 1.0)] * len(keys)
    if method == "differential_evolution":
        result = optimize.differential_evolution(objective, unit_bounds, maxiter=maxiter,
                                                 seed=seed, tol=1e-12, polish=True, x0=x0)
    else:
        options = {"maxiter": maxiter}
        if method == "L-BFGS-B":
            options.update(ftol=1e-15, gtol=1e-12)
        elif method == "Nelder-Mead":
            options.update(xatol=1e-10, fatol=1e-14)
        result = optimize.minimize(objective, x0, method=method, bounds=unit_bounds,
                                   options=options)
    best = np.clip(result.x, 0.0, 1.0)
    values = dict(zip(keys, (float(v) for v in low + span * best)))
    optimised = with_parameters(system, values).replace(name=name or f"{system.name}-optimised")
    terms_before = _objective_terms(system, band_hz, min_separation_hz, weights)
    terms_after = _objective_terms(optimised, band_hz, min_separation_hz, weights)
    after = float(sum(terms_after.values()))
    report_after = decoupling_report(optimised)
    optimum = "global" if after <= _OBJECTIVE_TOLERANCE else \
        "best found" if method == "differential_evolution" else "local"
    message = _optimiser_message(result, method, maxiter, after, optimum)
    if optimum != "global":
        message += " " + _short_of_target(method, after, terms_after, report_after.purity)
    return LayoutOptimisation(optimised, values, start, bounds, np.array(history),
                              objective_before, after, decoupling_report(system), report_after,
                              bool(result.success) or after <= _OBJECTIVE_TOLERANCE,
                              message, len(history), _definition(terms_after, weights),
                              terms_before, terms_after, optimum)


def _short_of_target(method: str, objective: float, terms: dict, purity: float) -> str:
    """What an answer above the objective's least value 0 is, and the way out, in words."""
    unmet = ", ".join(f"{k} {v:.3g}" for k, v in terms.items() if v > _OBJECTIVE_TOLERANCE)
    where = (f"J = {objective:.3g} is above its least value 0 (unmet: {unmet}; roll purity "
             f"{purity:.4f} of 1)")
    if method == "differential_evolution":
        return (f"It is the best layout the global search found, not a proven optimum: "
                f"{where}; the targets may not all be reachable within the bounds, or a "
                "larger maxiter finds more.")
    return (f"It is a local minimum only, the one nearest the start: {where}, and a lower "
            "one may lie elsewhere in the bounds; method='differential_evolution' searches "
            "the whole box, or start from another layout.")


#: scipy's terse status texts, in words.
_SCIPY_TEXTS = {
    "NORM_OF_PROJECTED_GRADIENT": "the projected gradient fell below its tolerance",
    "REL_REDUCTION_OF_F": "the objective stopped decreasing (its relative change fell below "
                          "the tolerance)",
    "ABNORMAL": "its line search could not lower the objective any further",
}


def _optimiser_message(result, method: str, maxiter: int, objective: float | None = None,
                       optimum: str = "") -> str:
    """A complete sentence for a scipy ``OptimizeResult``: converged or not, why, what to do.

    Convergence is judged by the objective's own tolerance first: its least value
    is 0, so an ``objective`` within 1e-12 of it has converged even where scipy's
    test (a line search that cannot go lower than 0) says it stopped.

    Parameters
    ----------
    result : scipy.optimize.OptimizeResult
    method : str
        The method used.
    maxiter : int
        The iteration limit given.
    objective : float, optional
        The objective reached.
    optimum : str, optional
        ``"local"`` says a converged local method found a local minimum.

    Returns
    -------
    str

    Examples
    --------
    >>> from scipy.optimize import OptimizeResult
    >>> from pt_active_mount.studies.optimisation import _optimiser_message
    >>> _optimiser_message(OptimizeResult(success=False, message="ABNORMAL: ", nit=4),
    ...                   "L-BFGS-B", 200).split(";")[0]
    'The optimiser (L-BFGS-B) stopped without converging: its line search could not lower the objective any further'
    """
    raw = str(getattr(result, "message", "")).strip()
    if objective is not None and objective <= _OBJECTIVE_TOLERANCE:
        return (f"The optimiser ({method}) converged: the objective reached {objective:.2g}, "
                f"its least value 0 to within {_OBJECTIVE_TOLERANCE:g} (every term met).")
    # scipy spells its status with spaces or underscores, depending on the version
    key_text = raw.upper().replace(" ", "_")
    words = next((text for key, text in _SCIPY_TEXTS.items() if key in key_text), None)
    if words is None:
        words = raw.rstrip(".").strip() or "no reason given"
        words = words.lower() if words.isupper() else words[0].lower() + words[1:]
    if result.success:
        local = " to a local minimum" if optimum == "local" else ""
        return f"The optimiser ({method}) converged{local}: {words}."
    if "maximum number" in raw.lower() or getattr(result, "nit", 0) >= maxiter:
        return (f"The optimiser ({method}) stopped after {maxiter} iterations without "
                "converging; the result is the best layout found (a larger maxiter continues).")
    return (f"The optimiser ({method}) stopped without converging: {words}; the result is the "
            "best layout found (another method, e.g. 'Powell' or 'differential_evolution', "
            "may go further).")
