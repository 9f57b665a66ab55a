"""Model updating: the parameters (mount rates, damping, locations, mass, ...) that make the
model's modes match measured ones, by bounded nonlinear least squares.

The residuals, each divided by its stated noise level so that they are numbers of standard
deviations:

- a frequency residual per paired mode, ``(f_model - f_test) / (f_test sigma_f)``;
- a shape residual per paired mode and DOF (real and imaginary parts),
  ``(phi_t - a phi_m) / (|phi_t| sigma_phi)`` with ``a = phi_m^H phi_t / phi_m^H phi_m``
  (the modal scale factor: any scaling of either shape gives the same residual);
- with ``regularisation = lambda > 0``, ``lambda (p - p_0) / s`` per parameter (Tikhonov,
  towards the starting model, ``s`` the parameter's scale).

Each test mode is paired, at every evaluation, with the model mode of the largest MAC (each
model mode used once).  The variables are the parameters scaled by ``s`` (their starting
magnitude, or the width of their bounds where that is 0), bounded by
`scipy.optimize.least_squares` (trust region reflective).  The Jacobian is a forward
difference of all parameters at once: the ``n + 1`` variants are one batch of the sweep
core (`pt_active_mount.core.solve_modes` on stacked first-order matrices).

The standard errors are ``sqrt(diag((J^T J)^-1) s2)`` at the solution, with
``s2 = r^T r / (m - n)`` (the residual variance; 1 when the noise levels are right), and
so cover the truth with 68 % probability each (1.96 of them, 95 %) when the model is
linear enough over them.  A parameter set whose Jacobian is rank deficient at the start is
refused (no data moves that combination); a condition number above 1e6 is warned about.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares

from ..analyses.modes import solve_modes
from ..errors import ModelError, ModelTypeError, PlausibilityWarning
from ..formulations.first_order import first_order_matrices
from ..model.parameters import get_parameter, parameter_names, with_parameters
from ..model.system import require_system
from ..results import Result, Table
from ..studies.sweeps import assemble_variants
from ..validation import real_number
from .correlation import MeasuredModes, correlate_modes, dof_rows, mac

__all__ = ["update_model", "ModelUpdate"]

_STEP = 1e-6          # forward-difference step of the scaled variables
_CONDITION_WARNING = 1e6


class _Objective:
    """The residual vector of a parameter set and its Jacobian, one batch per Jacobian."""

    def __init__(self, system, test, names, nominal, scale, sigma_f, sigma_phi, lam):
        self.system, self.test, self.names = system, test, names
        self.nominal, self.scale = nominal, scale
        self.rows = dof_rows(test.dofs, test.coordinates)
        self.sigma_f, self.sigma_phi, self.lam = sigma_f, sigma_phi, lam
        self.cache = {}

    def values(self, x):
        return self.nominal + x * self.scale

    def _modes(self, X):
        """Frequencies and shapes at the test's DOFs of a batch of scaled variables."""
        values = np.array([self.values(x) for x in X])
        assembly = assemble_variants(self.system, self.names, values)
        A, B = first_order_matrices(assembly)
        solution = solve_modes(A, B, assembly.mass, vectors=True, adjoint=False,
                               rigid=assembly.rigid_coordinates)
        shapes = np.einsum("dk,nwk->ndw", self.rows, solution.shapes[:, :, :6])
        return solution.frequencies_hz, shapes, solution.valid

    def _residual(self, frequencies, shapes, valid, x):
        test = self.test
        model = np.where(valid[None, :], shapes, 0.0)
        values = mac(np.where(np.any(model != 0, axis=0), model, 1e-300), test.shapes)
        values = np.where(valid[:, None], values, -1.0)
        pairs, used = [], set()
        for t in np.argsort(-values.max(axis=0)):
            order = [m for m in np.argsort(-values[:, t]) if m not in used]
            pairs.append((int(order[0]), int(t)))
            used.add(int(order[0]))
        pairs.sort(key=lambda p: p[1])
        parts = []
        for m, t in pairs:
            f_t = test.frequencies_hz[t]
            parts.append(np.array([(frequencies[m] - f_t) / (f_t * self.sigma_f)]))
            if self.sigma_phi is not None:
                phi_m, phi_t = shapes[:, m], test.shapes[:, t]
                a = (phi_m.conj() @ phi_t) / (phi_m.conj() @ phi_m)
                # sigma_phi of a complex entry: its real and imaginary parts sigma_phi / sqrt 2
                d = (phi_t - a * phi_m) / (np.linalg.norm(phi_t) * self.sigma_phi / np.sqrt(2))
                parts.append(np.concatenate([d.real, d.imag]))
        if self.lam > 0:
            parts.append(self.lam * np.asarray(x))
        return np.concatenate(parts), pairs

    def residual(self, x):
        key = tuple(np.round(x, 15))
        if key not in self.cache:
            f, shapes, valid = self._modes(np.asarray(x)[None])
            self.cache = {key: self._residual(f[0], shapes[0], valid[0], x)}
        return self.cache[key][0]

    def pairs(self, x):
        self.residual(x)
        return next(iter(self.cache.values()))[1]

    def jacobian(self, x):
        x = np.asarray(x, dtype=float)
        n = x.size
        X = np.vstack([x, x + _STEP * np.eye(n)])
        f, shapes, valid = self._modes(X)
        base, pairs = self._residual(f[0], shapes[0], valid[0], x)
        columns = []
        for k in range(n):
            moved, _ = self._residual(f[k + 1], shapes[k + 1], valid[k + 1], X[k + 1])
            if moved.size != base.size:
                raise ModelError(f"update_model: moving {self.names[k]} changes which modes "
                                 "pair with the test's; start nearer, or narrow the bounds")
            columns.append((moved - base) / _STEP)
        self.cache = {tuple(np.round(x, 15)): (base, pairs)}
        return np.column_stack(columns)


@dataclass(frozen=True)
class ModelUpdate(Result):
    """Updated parameters, their standard errors, and the residual before and after.

    Attributes
    ----------
    names : tuple of str
        The updated parameters.
    initial, values : ndarray
        Their values before and after (SI; angles in degrees).
    standard_errors : ndarray
        One standard error per parameter, same units.
    bounds : ndarray
        Shape ``(parameters, 2)``: the bounds searched.
    cost_before, cost_after : float
        ``r^T r / 2`` of the residuals (in standard deviations) before and after.
    frequency_errors_before, frequency_errors_after : ndarray
        ``(f_model - f_test) / f_test`` of each test mode's partner.
    mac_before, mac_after : ndarray
        The MAC of each test mode with its partner.
    condition : float
        The condition number of the scaled Jacobian at the start.
    degrees_of_freedom : int
        Residuals less parameters.
    residual_variance : float
        ``s2 = r^T r / (m - n)`` at the solution, which scales the standard errors.
    message : str
        The optimiser's status, as a sentence.
    system : MountingSystem
        The updated model (save it with `write_system`).
    initial_system : MountingSystem
    test : MeasuredModes

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> from pt_active_mount import rig
    >>> test = rig.read_uff(rig.sample_campaign()["uff"]).modes
    >>> result = rig.update_model(pam.example("park-singh-active"), test,
    ...                           {"m2_z.k": (140e3, 560e3)})
    >>> result.names, bool(result.cost_after < result.cost_before)
    (('m2_z.k',), True)
    """

    names: tuple
    initial: np.ndarray
    values: np.ndarray
    standard_errors: np.ndarray
    bounds: np.ndarray
    cost_before: float
    cost_after: float
    frequency_errors_before: np.ndarray
    frequency_errors_after: np.ndarray
    mac_before: np.ndarray
    mac_after: np.ndarray
    condition: float
    degrees_of_freedom: int
    residual_variance: float
    message: str
    system: object = field(repr=False)
    initial_system: object = field(repr=False)
    test: MeasuredModes = field(repr=False)

    def tables(self) -> tuple:
        values = Table(f"{self.initial_system.name} updated against {self.test.name}",
                       ("parameter", "initial", "updated", "standard error", "change [%]"),
                       tuple((n, float(a), float(b), float(e),
                              100 * (b - a) / a if a != 0 else float("nan"))
                             for n, a, b, e in zip(self.names, self.initial, self.values,
                                                   self.standard_errors)),
                       ("", ".6g", ".6g", ".3g", "+.2f"))
        modes = Table("test modes: frequency error and MAC with the model's partner",
                      ("test #", "f test [Hz]", "f error before [%]", "f error after [%]",
                       "MAC before", "MAC after"),
                      tuple((k + 1, float(f), 100 * float(a), 100 * float(b), float(c),
                             float(d))
                            for k, (f, a, b, c, d) in enumerate(zip(
                                self.test.frequencies_hz, self.frequency_errors_before,
                                self.frequency_errors_after, self.mac_before,
                                self.mac_after))),
                      ("d", ".3f", "+.3f", "+.3f", ".4f", ".4f"))
        return values, modes

    def table(self) -> str:
        values, modes = self.tables()
        return "\n".join([f"cost (half the sum of squared residuals, in standard deviations): "
                          f"{self.cost_before:.4g} -> {self.cost_after:.4g}; {self.message}",
                          f"Jacobian condition {self.condition:.3g}; residual variance "
                          f"{self.residual_variance:.3g} over {self.degrees_of_freedom} "
                          "degrees of freedom", "", values.text(), "", modes.text()])

    def as_dict(self) -> dict:
        return {"system": self.initial_system.name, "test": self.test.name,
                "parameters": {n: {"initial": float(a), "updated": float(b),
                                   "standard_error": float(e), "bounds": list(map(float, c))}
                               for n, a, b, e, c in zip(self.names, self.initial, self.values,
                                                        self.standard_errors, self.bounds)},
                "cost_before": self.cost_before, "cost_after": self.cost_after,
                "frequency_errors_before": self.frequency_errors_before.tolist(),
                "frequency_errors_after": self.frequency_errors_after.tolist(),
                "mac_before": self.mac_before.tolist(), "mac_after": self.mac_after.tolist(),
                "condition": self.condition, "residual_variance": self.residual_variance,
                "degrees_of_freedom": self.degrees_of_freedom, "message": self.message}


def _bounds(system, parameters) -> tuple:
    if not isinstance(parameters, dict) or not parameters:
        raise ModelTypeError(f"parameters = {parameters!r:.80}: must be a dict name -> (low, "
                             "high), at least one")
    known = parameter_names(system)
    names, nominal, low, high = [], [], [], []
    for name, bound in parameters.items():
        if name not in known:
            get_parameter(system, name)        # its error, with "did you mean"
        try:
            lo, hi = bound
        except (TypeError, ValueError):
            raise ModelTypeError(f"parameters[{name!r}] = {bound!r}: must be (low, high)") \
                from None
        lo = real_number(f"parameters[{name!r}] low", lo)
        hi = real_number(f"parameters[{name!r}] high", hi)
        value = get_parameter(system, name)
        if not lo < hi or not lo <= value <= hi:
            raise ModelError(f"parameters[{name!r}] = ({lo:g}, {hi:g}): need low < high around "
                             f"the model's value {value:g}")
        names.append(name)
        nominal.append(value)
        low.append(lo)
        high.append(hi)
    return tuple(names), np.array(nominal), np.array(low), np.array(high)


def update_model(system, test: MeasuredModes, parameters: dict, frequency_noise: float = 0.005,
                 shape_noise: float | None = 0.05, regularisation: float = 0.0,
                 threshold: float = 0.6) -> ModelUpdate:
    """Update chosen parameters so that the model's modes match measured ones.

    Parameters
    ----------
    system : MountingSystem
        The model to start from.
    test : MeasuredModes
        The measured modes (``read_uff(...).modes``), at DOFs with coordinates in the model's
        frame.
    parameters : dict
        ``{name: (low, high)}``: the parameters to update (`parameter_names`) and their
        bounds, in the parameter's units (SI; angles in degrees), around the model's value.
    frequency_noise : float
        The standard deviation of a measured frequency, relative (0.005 = 0.5 %).
    shape_noise : float or None
        The standard deviation of a shape entry relative to the shape's norm; ``None``
        fits the frequencies only.
    regularisation : float
        ``lambda >= 0`` of the pull towards the starting values (in their scales).
    threshold : float
        The least MAC for a test mode to count as paired before the update; every test
        mode must pair.

    Returns
    -------
    ModelUpdate
        Updated values, standard errors, residuals and MACs before and after, the updated
        system.

    Raises
    ------
    ModelError
        When a test mode has no model partner, or the parameters cannot be identified
        from these modes (a rank-deficient Jacobian: the message names the combination).

    Warns
    -----
    PlausibilityWarning
        For an ill-conditioned set (condition number above 1e6) and for a solution on a
        bound.

    See Also
    --------
    correlate_modes : the comparison before updating
    parameter_names : what can be updated
    write_system : save the updated system

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> from pt_active_mount import rig
        >>> true = pam.with_parameters(pam.example("park-singh-active"), {"m2_z.k": 300e3})
    >>> nodes = {1: (0.3, -0.2, 0.1), 2: (0.3, 0.2, 0.1), 3: (-0.3, 0.0, 0.1)}
    >>> dofs = [(n, d) for n in nodes for d in (1, 2, 3)]
    >>> modes = pam.complex_modes(true)
    >>> body = [k for k, m in enumerate(modes) if m.kind == "body"]
    >>> test = rig.MeasuredModes(modes.frequencies_hz[body], modes.damping_ratios[body],
    ...                          rig.model_shapes(true, dofs, nodes)[:, body], dofs, nodes)
    >>> result = rig.update_model(pam.example("park-singh-active"), test,
    ...                           {"m2_z.k": (140e3, 560e3)})
    >>> round(float(result.values[0]))
    300000
    """
    system = require_system(system)
    if not isinstance(test, MeasuredModes):
        raise ModelTypeError(f"test = {test!r:.80}: must be MeasuredModes")
    sigma_f = real_number("frequency_noise", frequency_noise, minimum=0.0, strict=True)
    sigma_phi = None if shape_noise is None else real_number("shape_noise", shape_noise,
                                                             minimum=0.0, strict=True)
    lam = real_number("regularisation", regularisation, minimum=0.0)
    names, nominal, low, high = _bounds(system, parameters)
    before = correlate_modes(system, test, threshold)
    if before.unpaired_test:
        missing = ", ".join(f"#{k + 1} ({test.frequencies_hz[k]:.2f} Hz)"
                            for k in before.unpaired_test)
        raise ModelError(f"update_model: test modes {missing} have no model partner with MAC "
                         f">= {threshold:g}; leave them out, or start from a nearer model")
    scale = np.where(nominal != 0, np.abs(nominal), high - low)
    objective = _Objective(system, test, names, nominal, scale, sigma_f, sigma_phi, lam)
    x0 = np.zeros(len(names))
    J0 = objective.jacobian(x0)
    r0 = objective.residual(x0)
    singular = np.linalg.svd(J0, compute_uv=True)
    s_values, vt = singular[1], singular[2]
    if r0.size < len(names) or s_values[-1] <= 1e-10 * s_values[0]:
        combination = " + ".join(f"{v:+.2f} {n}" for v, n in
                                 sorted(zip(vt[-1], names), key=lambda p: -abs(p[0]))[:4]
                                 if abs(v) > 0.05)
        raise ModelError(f"update_model: the parameters {list(names)} cannot all be identified "
                         f"from {len(test.frequencies_hz)} modes at {len(test.dofs)} DOFs: the "
                         f"combination {combination} moves no residual (Jacobian rank "
                         f"{int(np.sum(s_values > 1e-10 * s_values[0]))} of {len(names)}); fix "
                         "one of them")
    condition = float(s_values[0] / s_values[-1])
    if condition > _CONDITION_WARNING:
        warnings.warn(f"update_model: the parameters are poorly identifiable together "
                      f"(condition {condition:.3g}); their standard errors will be large",
                      PlausibilityWarning, stacklevel=2)
    fit = least_squares(objective.residual, x0, jac=objective.jacobian,
                        bounds=((low - nominal) / scale, (high - nominal) / scale),
                        method="trf", x_scale=1.0, xtol=1e-12, ftol=1e-12, gtol=1e-12)
    values = objective.values(fit.x)
    J = objective.jacobian(fit.x)
    r = objective.residual(fit.x)
    dof = r.size - len(names)
    variance = float(r @ r / dof) if dof > 0 else float("nan")
    try:
        covariance = np.linalg.inv(J.T @ J) * variance
        errors = np.sqrt(np.diag(covariance)) * scale
    except np.linalg.LinAlgError:
        errors = np.full(len(names), np.inf)
    on_bound = [n for n, v, lo, hi in zip(names, values, low, high)
                if np.isclose(v, lo, rtol=1e-6) or np.isclose(v, hi, rtol=1e-6)]
    if on_bound:
        warnings.warn(f"update_model: {on_bound} ended on a bound; widen it, or the data ask "
                      "for a value outside it", PlausibilityWarning, stacklevel=2)
    updated = with_parameters(system, dict(zip(names, map(float, values))))
    after = correlate_modes(updated, test, 1e-9)
    partner = {t: (m, v, e) for (m, t), v, e in zip(after.pairs, after.pair_mac,
                                                      after.frequency_error)}
    first = {t: (v, e) for (m, t), v, e in zip(before.pairs, before.pair_mac,
                                                 before.frequency_error)}
    count = len(test.frequencies_hz)
    message = (f"converged ({fit.message.rstrip('.')})" if fit.success else
               f"stopped without converging ({fit.message.rstrip('.')})")
    arrays = dict(initial=nominal, values=values, standard_errors=errors,
                  bounds=np.column_stack([low, high]),
                  frequency_errors_before=np.array([first[t][1] for t in range(count)]),
                  frequency_errors_after=np.array([partner[t][2] for t in range(count)]),
                  mac_before=np.array([first[t][0] for t in range(count)]),
                  mac_after=np.array([partner[t][1] for t in range(count)]))
    for value in arrays.values():
        value.flags.writeable = False
    return ModelUpdate(names=names, cost_before=float(r0 @ r0 / 2), cost_after=float(r @ r / 2),
                       condition=condition, degrees_of_freedom=int(dof),
                       residual_variance=variance, message=message, system=updated,
                       initial_system=system, test=test, **arrays)
