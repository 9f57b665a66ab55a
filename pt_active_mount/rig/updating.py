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

import os
import warnings
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares

from ..analyses.methods import direct_motions, input_loads
from ..analyses.modes import solve_modes
from ..errors import ModelError, ModelTypeError, PlausibilityWarning
from ..formulations.first_order import first_order_matrices
from ..model.parameters import get_parameter, parameter_names, with_parameters
from ..model.system import require_system
from ..results import Result, Table
from ..studies.sweeps import assemble_variants
from ..validation import real_number
from .correlation import MeasuredModes, _dof_label, _pair, correlate_modes, dof_rows, mac
from .uff import UffData

__all__ = ["update_model", "ModelUpdate"]

_STEP = 1e-6          # forward-difference step of the scaled variables
_LOADS = ("Fx", "Fy", "Fz", "Mx", "My", "Mz")
_POWER = {"receptance": 0, "mobility": 1, "accelerance": 2}
_CONDITION_WARNING = 1e6


class _Objective:
    """The residual vector of a parameter set and its Jacobian, one batch per Jacobian."""

    def __init__(self, system, test, names, nominal, scale, sigma_f, sigma_phi, lam,
                 frfs=None, sigma_db=None):
        self.system, self.test, self.names = system, test, names
        self.nominal, self.scale = nominal, scale
        self.rows = None if test is None else dof_rows(test.dofs, test.coordinates)
        self.sigma_f, self.sigma_phi, self.lam = sigma_f, sigma_phi, lam
        self.frfs, self.sigma_db = frfs, sigma_db
        self.cache = {}

    def values(self, x):
        return self.nominal + x * self.scale

    def _modes(self, X):
        """Frequencies and shapes at the test's DOFs (and FRFs) of a batch of variables."""
        values = np.array([self.values(x) for x in X])
        assembly = assemble_variants(self.system, self.names, values)
        frfs = None
        if self.frfs is not None:
            s, rows_out, rows_in, power, _ = self.frfs
            H = direct_motions(assembly, s, input_loads(assembly, s, _LOADS))[:, :, :6]
            frfs = np.einsum("ak,nfkl,bl->nabf", rows_out, H, rows_in) * s ** power
        if self.test is None:
            return None, None, None, frfs
        A, B = first_order_matrices(assembly)
        solution = solve_modes(A, B, assembly.mass, vectors=True, adjoint=False,
                               rigid=assembly.rigid_coordinates)
        shapes = np.einsum("dk,nwk->ndw", self.rows, solution.shapes[:, :, :6])
        return solution.frequencies_hz, shapes, solution.valid, frfs

    def _residual(self, frequencies, shapes, valid, frfs, x):
        parts, pairs = [], []
        if self.test is not None:
            pairs = self._pairs(shapes, valid)
            parts += self._mode_residuals(frequencies, shapes, pairs)
        if frfs is not None:
            measured = self.frfs[4]
            # levels in dB over their noise: robust where a resonance has moved a little
            parts.append((20 * np.log10(np.abs(frfs) / np.abs(measured))).ravel()
                         / self.sigma_db)
        if self.lam > 0:
            parts.append(self.lam * np.asarray(x))
        return np.concatenate(parts), pairs

    def _pairs(self, shapes, valid):
        test = self.test
        model = np.where(valid[None, :], shapes, 0.0)
        values = mac(np.where(np.any(model != 0, axis=0), model, 1e-300), test.shapes)
        # every test mode with a valid model mode: correlate_modes' pairing, no threshold
        return _pair(np.where(valid[:, None], values, -1.0), 0.0)

    def _mode_residuals(self, frequencies, shapes, pairs):
        test, parts = self.test, []
        for m, t in pairs:
            f_t = test.frequencies_hz[t]
            parts.append(np.array([(frequencies[m] - f_t) / (f_t * self.sigma_f)]))
            if self.sigma_phi is not None:
                phi_m, phi_t = shapes[:, m], test.shapes[:, t]
                a = (phi_m.conj() @ phi_t) / (phi_m.conj() @ phi_m)
                # sigma_phi of a complex entry: its real and imaginary parts sigma_phi / sqrt 2
                d = (phi_t - a * phi_m) / (np.linalg.norm(phi_t) * self.sigma_phi / np.sqrt(2))
                parts.append(np.concatenate([d.real, d.imag]))
        return parts

    def level_rms(self, x) -> float:
        """The RMS level difference of model and test FRFs, dB (NaN without FRFs)."""
        if self.frfs is None:
            return float("nan")
        frfs = self._modes(np.asarray(x)[None])[3][0]
        return float(np.sqrt(np.mean((20 * np.log10(np.abs(frfs) / np.abs(self.frfs[4])))
                                     ** 2)))

    def residual(self, x):
        key = tuple(np.round(x, 15))
        if key not in self.cache:
            f, shapes, valid, frfs = (None if v is None else v[0]
                                      for v in self._modes(np.asarray(x)[None]))
            self.cache = {key: self._residual(f, shapes, valid, frfs, x)}
        return self.cache[key][0]

    def pairs(self, x):
        self.residual(x)
        return next(iter(self.cache.values()))[1]

    def jacobian(self, x):
        x = np.asarray(x, dtype=float)
        n = x.size
        X = np.vstack([x, x + _STEP * np.eye(n)])
        batch = self._modes(X)

        def variant(k):
            return [None if v is None else v[k] for v in batch]
        base, pairs = self._residual(*variant(0), x)
        columns = []
        for k in range(n):
            moved, _ = self._residual(*variant(k + 1), X[k + 1])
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
        ``(f_model - f_test) / f_test`` of each test mode's partner (empty without modes).
    mac_before, mac_after : ndarray
        The MAC of each test mode with its partner (empty without modes).
    level_difference_db_before, level_difference_db_after : float
        The RMS level difference of the model's FRFs from the test's, dB (NaN without
        FRFs).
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
    level_difference_db_before: float
    level_difference_db_after: float
    condition: float
    degrees_of_freedom: int
    residual_variance: float
    message: str
    system: object = field(repr=False)
    initial_system: object = field(repr=False)
    test: object = field(repr=False)

    def plot(self, **options):
        """The result drawn (`plot_update`)."""
        from ..presentation.rig_plots import plot_update
        return plot_update(self, **options)

    def _test_name(self) -> str:
        return getattr(self.test, "name", None) or os.path.basename(self.test.source)

    def tables(self) -> tuple:
        values = Table(f"{self.initial_system.name} updated against {self._test_name()}",
                       ("parameter", "initial", "updated", "standard error", "change [%]"),
                       tuple((n, float(a), float(b), float(e),
                              100 * (b - a) / a if a != 0 else float("nan"))
                             for n, a, b, e in zip(self.names, self.initial, self.values,
                                                   self.standard_errors)),
                       ("", ".6g", ".6g", ".3g", "+.2f"))
        if not self.mac_before.size:
            return (values,)
        measured = self.test.modes if isinstance(self.test, UffData) else self.test
        modes = Table("test modes: frequency error and MAC with the model's partner",
                      ("test #", "f test [Hz]", "f error before [%]", "f error after [%]",
                       "MAC before", "MAC after"),
                      tuple((k + 1, float(f), 100 * float(a), 100 * float(b), float(c),
                             float(d))
                            for k, (f, a, b, c, d) in enumerate(zip(
                                measured.frequencies_hz, self.frequency_errors_before,
                                self.frequency_errors_after, self.mac_before,
                                self.mac_after))),
                      ("d", ".3f", "+.3f", "+.3f", ".4f", ".4f"))
        return values, modes

    def table(self) -> str:
        lines = [f"cost (half the sum of squared residuals, in standard deviations): "
                 f"{self.cost_before:.4g} -> {self.cost_after:.4g}; {self.message}",
                 f"Jacobian condition {self.condition:.3g}; residual variance "
                 f"{self.residual_variance:.3g} over {self.degrees_of_freedom} "
                 "degrees of freedom"]
        if np.isfinite(self.level_difference_db_before):
            lines.append(f"FRF levels: RMS difference {self.level_difference_db_before:.2f} dB "
                         f"-> {self.level_difference_db_after:.2f} dB")
        for table in self.tables():
            lines += ["", table.text()]
        return "\n".join(lines)

    def as_dict(self) -> dict:
        return {"system": self.initial_system.name, "test": self._test_name(),
                "parameters": {n: {"initial": float(a), "updated": float(b),
                                   "standard_error": float(e), "bounds": list(map(float, c))}
                               for n, a, b, e, c in zip(self.names, self.initial, self.values,
                                                        self.standard_errors, self.bounds)},
                "cost_before": self.cost_before, "cost_after": self.cost_after,
                "frequency_errors_before": self.frequency_errors_before.tolist(),
                "frequency_errors_after": self.frequency_errors_after.tolist(),
                "mac_before": self.mac_before.tolist(), "mac_after": self.mac_after.tolist(),
                "level_difference_db_before": (self.level_difference_db_before if np.isfinite(
                    self.level_difference_db_before) else None),
                "level_difference_db_after": (self.level_difference_db_after if np.isfinite(
                    self.level_difference_db_after) else None),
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


def _measured_frfs(test: UffData, band_hz):
    """``(s, rows_out, rows_in, power, H)`` of a test's FRFs (as measured, within the band)."""
    kind = test.frf_kind
    if kind is None:
        raise ModelError(f"update_model: {test.source} holds no FRFs (dataset 58); give "
                         "level_noise_db=None to fit its modes only")
    frd = test.frf(kind)
    f = frd.omega / (2 * np.pi)
    keep = np.ones(f.size, dtype=bool)
    if band_hz is not None:
        keep = (f >= band_hz[0]) & (f <= band_hz[1])
        if keep.sum() < 2:
            raise ModelError(f"band_hz = {band_hz!r}: holds {int(keep.sum())} measured "
                             "frequencies")
    H = np.asarray(frd.frdata)[:, :, keep]
    if np.any(H == 0):
        raise ModelError(f"update_model: {test.source} has FRF values of exactly 0; their "
                         "levels in dB cannot be compared")
    rows_out = dof_rows([_dof_label(o) for o in frd.output_labels], test.nodes)
    rows_in = dof_rows([_dof_label(i) for i in frd.input_labels], test.nodes)
    return 2j * np.pi * f[keep], rows_out, rows_in, _POWER[kind], H


def update_model(system, test, parameters: dict, frequency_noise: float | None = 0.005,
                 shape_noise: float | None = 0.05, level_noise_db: float | None = None,
                 band_hz=None, regularisation: float = 0.0,
                 threshold: float = 0.6) -> ModelUpdate:
    """Update chosen parameters so that the model's modes (and FRFs) match measured ones.

    Parameters
    ----------
    system : MountingSystem
        The model to start from.
    test : MeasuredModes or UffData
        The measured modes (``read_uff(...).modes``, at DOFs with coordinates in the
        model's frame), or a whole test (``read_uff(...)``: its modes, and its FRFs when
        ``level_noise_db`` is given).
    parameters : dict
        ``{name: (low, high)}``: the parameters to update (`parameter_names`) and their
        bounds, in the parameter's units (SI; angles in degrees), around the model's value.
    frequency_noise : float or None
        The standard deviation of a measured frequency, relative (0.005 = 0.5 %); ``None``
        leaves the modes out (FRFs only).
    shape_noise : float or None
        The standard deviation of a shape entry relative to the shape's norm; ``None``
        fits the frequencies only.
    level_noise_db : float or None
        The standard deviation of a measured FRF level, dB: with a `UffData` test, its FRFs
        (as measured: receptance, mobility or accelerance) join the residuals, one per
        channel and frequency, ``20 log10(|H_model| / |H_test|) / level_noise_db``.
    band_hz : (float, float), optional
        The FRFs' band; default all measured frequencies.
    regularisation : float
        ``lambda >= 0`` of the pull towards the starting values (in their scales).
    threshold : float
        The least MAC for a test mode to count as paired before the update; every test
        mode must pair.

    Returns
    -------
    ModelUpdate
        Updated values, standard errors, residuals, MACs and FRF levels before and after,
        the updated system.

    Raises
    ------
    ModelError
        When a test mode has no model partner, or the parameters cannot be identified
        from these data (a rank-deficient Jacobian: the message names the combination).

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
    if isinstance(test, UffData):
        whole, modes = test, test.modes
    elif isinstance(test, MeasuredModes):
        whole, modes = None, test
    else:
        raise ModelTypeError(f"test = {test!r:.80}: must be MeasuredModes or UffData "
                             "(rig.read_uff)")
    if frequency_noise is None:
        modes = None
    sigma_f = None if modes is None else real_number("frequency_noise", frequency_noise,
                                                     minimum=0.0, strict=True)
    sigma_phi = None if shape_noise is None else real_number("shape_noise", shape_noise,
                                                             minimum=0.0, strict=True)
    frfs = sigma_db = None
    if level_noise_db is not None:
        if whole is None:
            raise ModelError("level_noise_db: FRFs need the whole test (read_uff(...)), not "
                             "its modes alone")
        sigma_db = real_number("level_noise_db", level_noise_db, minimum=0.0, strict=True)
        if band_hz is not None:
            band_hz = (real_number("band_hz[0]", band_hz[0], minimum=0.0),
                       real_number("band_hz[1]", band_hz[1], minimum=0.0))
        frfs = _measured_frfs(whole, band_hz)
    if modes is None and frfs is None:
        raise ModelError("update_model: nothing to fit: the test has no modes (or "
                         "frequency_noise=None) and no FRFs are asked for (level_noise_db)")
    lam = real_number("regularisation", regularisation, minimum=0.0)
    names, nominal, low, high = _bounds(system, parameters)
    before = None
    if modes is not None:
        before = correlate_modes(system, modes, threshold)
        if before.unpaired_test:
            missing = ", ".join(f"#{k + 1} ({modes.frequencies_hz[k]:.2f} Hz)"
                                for k in before.unpaired_test)
            raise ModelError(f"update_model: test modes {missing} have no model partner with "
                             f"MAC >= {threshold:g}; leave them out, or start from a nearer "
                             "model")
    scale = np.where(nominal != 0, np.abs(nominal), high - low)
    objective = _Objective(system, modes, names, nominal, scale, sigma_f, sigma_phi, lam,
                           frfs, sigma_db)
    x0 = np.zeros(len(names))
    J0 = objective.jacobian(x0)
    r0 = objective.residual(x0)
    singular = np.linalg.svd(J0, compute_uv=True)
    s_values, vt = singular[1], singular[2]
    data = " and ".join(part for part in (
        None if modes is None else f"{len(modes.frequencies_hz)} modes at {len(modes.dofs)} "
                                   "DOFs",
        None if frfs is None else f"{frfs[4].shape[0] * frfs[4].shape[1]} FRFs") if part)
    if r0.size < len(names) or s_values[-1] <= 1e-10 * s_values[0]:
        combination = " + ".join(f"{v:+.2f} {n}" for v, n in
                                 sorted(zip(vt[-1], names), key=lambda p: -abs(p[0]))[:4]
                                 if abs(v) > 0.05)
        raise ModelError(f"update_model: the parameters {list(names)} cannot all be identified "
                         f"from {data}: the combination {combination} moves no residual "
                         f"(Jacobian rank {int(np.sum(s_values > 1e-10 * s_values[0]))} of "
                         f"{len(names)}); fix one of them")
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
    mode_arrays = {k: np.array([]) for k in ("frequency_errors_before", "frequency_errors_after",
                                             "mac_before", "mac_after")}
    if modes is not None:
        after = correlate_modes(updated, modes, 1e-9)
        partner = {t: (v, e) for (m, t), v, e in zip(after.pairs, after.pair_mac,
                                                      after.frequency_error)}
        first = {t: (v, e) for (m, t), v, e in zip(before.pairs, before.pair_mac,
                                                     before.frequency_error)}
        count = len(modes.frequencies_hz)
        mode_arrays = dict(
            frequency_errors_before=np.array([first[t][1] for t in range(count)]),
            frequency_errors_after=np.array([partner[t][1] for t in range(count)]),
            mac_before=np.array([first[t][0] for t in range(count)]),
            mac_after=np.array([partner[t][0] for t in range(count)]))
    message = (f"converged ({fit.message.rstrip('.')})" if fit.success else
               f"stopped without converging ({fit.message.rstrip('.')})")
    arrays = dict(initial=nominal, values=values, standard_errors=errors,
                  bounds=np.column_stack([low, high]), **mode_arrays)
    for value in arrays.values():
        value.flags.writeable = False
    return ModelUpdate(names=names, cost_before=float(r0 @ r0 / 2), cost_after=float(r @ r / 2),
                       level_difference_db_before=objective.level_rms(x0),
                       level_difference_db_after=objective.level_rms(fit.x),
                       condition=condition, degrees_of_freedom=int(dof),
                       residual_variance=variance, message=message, system=updated,
                       initial_system=system, test=modes if whole is None else whole,
                       **arrays)
