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
``s2 = r^T r / (m - n)`` (the residual variance; 1 when the noise levels are right) and
Student's t for the ``m - n`` degrees of freedom folded in, so that +-1.96 of them is the
95 % interval.  Three things keep them honest where the linear picture fails:

- below 5 degrees of freedom ``s2`` is not trusted (its own relative spread is
  ``sqrt(2 / (m - n))``): the stated noise levels (``s2 = 1``) scale them, with a warning;
- each principal axis of the covariance is stretched to where the cost really rises by
  ``1.96^2 / 2`` when it rises slower than its linearisation (warned above 1.25x);
- the fit is restarted 4 and 8 standard errors out along each principal axis; other
  minima within ``chi2(n, 0.95) / 2`` of the best (a near-symmetry of the test's layout
  makes them) are warned about and the standard errors span them.

A parameter set is refused when the Jacobian's smallest singular value lies below the
finite-difference Jacobian's own uncertainty (the difference of the Jacobians at two
steps), naming the combination no data move; a condition number above 1e6 is warned about.
"""

from __future__ import annotations

import os
import warnings
from dataclasses import dataclass, field

import numpy as np
import scipy.stats
from scipy.optimize import least_squares

from ..analyses.methods import direct_motions, input_loads
from ..analyses.modes import solve_modes
from ..errors import ModelError, ModelTypeError, PlausibilityWarning
from ..formulations.first_order import first_order_matrices
from ..model.parameters import get_parameter, parameter_names, with_parameters
from ..model.system import require_system
from ..results import Result, Table
from ..studies.sweeps import assemble_variants
from ..validation import frequency_band, real_number
from .correlation import MeasuredModes, _dof_label, _pair, correlate_modes, dof_rows, mac
from .uff import UffData

__all__ = ["update_model", "ModelUpdate"]

_UPDATED = " (updated)"   # the suffix of an updated model's name
_STEP = 1e-6          # forward-difference step of the scaled variables
_LOADS = ("Fx", "Fy", "Fz", "Mx", "My", "Mz")
_POWER = {"receptance": 0, "mobility": 1, "accelerance": 2}
_CONDITION_WARNING = 1e6
#: Below this residual variance (in stated-noise units) the fit is exact to round-off: the
#: standard errors are ~0 and the nonlinearity along them is not measured.
_RESOLVED_VARIANCE = 1e-10
#: A widening of the standard errors (for nonlinearity) above which update_model warns.
_WIDENING_WARNING = 1.25
#: Below this many degrees of freedom the residual variance is not trusted to scale the
#: standard errors (its relative standard deviation, sqrt(2 / dof), exceeds 0.63).
_MIN_DEGREES_OF_FREEDOM = 5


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

    def predictions(self, x):
        """The model's frequencies, shapes at the test's DOFs, valid flags and FRFs at ``x``."""
        return tuple(None if v is None else v[0] for v in self._modes(np.asarray(x)[None]))

    def with_data(self, test, measured_frfs):
        """The same problem against other data (the bootstrap's simulated tests)."""
        other = _Objective(self.system, test if self.test is not None else None, self.names,
                           self.nominal, self.scale, self.sigma_f, self.sigma_phi, self.lam,
                           None if self.frfs is None else self.frfs[:4] + (measured_frfs,),
                           self.sigma_db)
        return other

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

    def cost_rise(self, x, directions, lower, upper):
        """``(c(x + d) - c(x))`` for every row ``d`` of ``directions``, ``c = r^T r / 2``, one batch.

        A point beyond the bounds, or one at which the modes pair differently, rises by inf.
        """
        points = x + directions
        inside = np.all((points >= lower - 1e-12) & (points <= upper + 1e-12), axis=1)
        batch = self._modes(np.vstack([x, np.clip(points, lower, upper)]))
        base, _ = self._residual(*[None if v is None else v[0] for v in batch], x)
        rise = np.full(len(points), np.inf)
        for k in np.flatnonzero(inside):
            moved, _ = self._residual(*[None if v is None else v[k + 1] for v in batch],
                                      points[k])
            if moved.size == base.size:
                rise[k] = (moved @ moved - base @ base) / 2
        return rise

    def widened_covariance(self, x, covariance, variance, lower, upper):
        """The covariance with each principal axis widened to where the cost really rises.

        Along each axis ``d_i`` (one standard error), the linearisation says the cost rises
        by ``t^2 / 2`` at ``x +- t d_i``; where the model is nonlinear and the cost rises
        slower (a flat valley, a near-symmetry of the test), the axis is stretched to the
        ``t`` at which it reaches ``1.96^2 / 2`` (never shrunk).  Returns the covariance, the
        largest stretch and the axis it is along, as text.
        """
        eigenvalues, axes = np.linalg.eigh(covariance)
        eigenvalues = np.clip(eigenvalues, 0.0, None)
        steps = np.array([1.96, 3.0, 4.5, 7.0, 10.0])
        target = 1.96 ** 2 / 2
        directions = np.array([sign * t * np.sqrt(eigenvalues[i]) * axes[:, i]
                               for i in range(len(eigenvalues)) for sign in (1, -1)
                               for t in steps])
        rise = self.cost_rise(x, directions, lower, upper).reshape(len(eigenvalues), 2,
                                                                  len(steps)) / variance
        stretch = np.ones(len(eigenvalues))
        for i in range(len(eigenvalues)):
            for side in rise[i]:
                if side[0] >= target:
                    continue
                above = np.flatnonzero(side >= target)
                if above.size == 0:
                    stretch[i] = max(stretch[i], steps[-1] / 1.96)
                    continue
                k = above[0]       # between steps[k - 1] (below) and steps[k] (above)
                t = np.interp(target, side[k - 1:k + 1], steps[k - 1:k + 1])
                stretch[i] = max(stretch[i], t / 1.96)
        worst = int(np.argmax(stretch))
        along = " + ".join(f"{v:+.2f} {n}" for v, n in sorted(
            zip(axes[:, worst], self.names), key=lambda p: -abs(p[0]))[:4] if abs(v) > 0.05)
        widened = (axes * (eigenvalues * stretch ** 2)) @ axes.T
        return widened, float(stretch[worst]), along

    def jacobian(self, x, steps=(_STEP,)):
        """The forward-difference Jacobian at ``x``, one per step in ``steps`` (one batch)."""
        x = np.asarray(x, dtype=float)
        n = x.size
        X = np.vstack([x] + [x + h * np.eye(n) for h in steps])
        batch = self._modes(X)

        def variant(k):
            return [None if v is None else v[k] for v in batch]
        base, pairs = self._residual(*variant(0), x)
        jacobians = []
        for j, h in enumerate(steps):
            columns = []
            for k in range(n):
                moved, _ = self._residual(*variant(1 + j * n + k), X[1 + j * n + k])
                if moved.size != base.size:
                    raise ModelError(f"update_model: moving {self.names[k]} changes which "
                                     "modes pair with the test's; start nearer, or narrow "
                                     "the bounds")
                columns.append((moved - base) / h)
            jacobians.append(np.column_stack(columns))
        self.cache = {tuple(np.round(x, 15)): (base, pairs)}
        return jacobians[0] if len(steps) == 1 else jacobians


#: Refits of simulated data in the parametric bootstrap (seeded: the same data, the same errors).
_BOOTSTRAP_DRAWS = 40


def _bootstrap_spread(objective, x, solve, noise: float) -> np.ndarray:
    """The standard deviation of refits to data simulated from the fit at the stated noise.

    Each draw takes the fitted model's frequencies (and shapes, FRF levels) at the test's
    pairs, adds noise at the stated levels (times ``noise``, the residual scale in use),
    and refits from the starting model, as the estimate itself was found (so a second basin
    the data allow shows in the spread); draws whose modes pair otherwise are left out.
    Scaled variables.
    """
    test, frfs = objective.test, objective.frfs
    frequencies, shapes, _, model_frfs = objective.predictions(x)
    pairs = objective.pairs(x)
    rng = np.random.default_rng(12345)
    draws = []
    for _ in range(_BOOTSTRAP_DRAWS):
        simulated = objective.with_data(None if test is None else _simulated_modes(
            test, frequencies, shapes, pairs, objective.sigma_f * noise,
            None if objective.sigma_phi is None else objective.sigma_phi * noise, rng),
            None if frfs is None else model_frfs * 10 ** (
                objective.sigma_db * noise * rng.standard_normal(model_frfs.shape) / 20))
        try:
            refit = solve(np.zeros(len(x)), simulated)   # from the start, as the fit itself
        except ModelError:
            continue
        draws.append(refit.x)
    if len(draws) < _BOOTSTRAP_DRAWS // 2:
        return np.zeros(len(x))
    return np.std(draws, axis=0, ddof=1)


def _simulated_modes(test, frequencies, shapes, pairs, sigma_f, sigma_phi, rng):
    """The test's modes as the model gives them at its pairs, with noise at the stated levels."""
    f = np.array(test.frequencies_hz, dtype=float)
    phi = np.array(test.shapes, dtype=complex)
    for m, t in pairs:
        f[t] = frequencies[m] * (1 + sigma_f * rng.standard_normal())
        if sigma_phi is not None:
            model = shapes[:, m] * (np.linalg.norm(phi[:, t]) / np.linalg.norm(shapes[:, m]))
            phi[:, t] = model + sigma_phi * np.linalg.norm(model) / np.sqrt(2) * (
                rng.standard_normal(model.shape) + 1j * rng.standard_normal(model.shape))
    return MeasuredModes(f, test.damping_ratios, phi, test.dofs, test.coordinates,
                         name=test.name)


def _other_solutions(objective, fit, solve, lower, upper):
    """The best fit from starts around ``fit`` and the other minima that fit about as well.

    The starts lie 4 and 8 standard errors (stated noise) out along each principal axis of
    the linearised covariance, both ways: far enough to leave the first minimum's basin
    (a near-symmetry of the test leaves a second one several standard errors away), near
    enough to stay in the region the data allow.  A minimum counts as another solution when
    its cost is within ``chi2(n, 0.95) / 2`` of the best and it lies more than 2 standard
    errors from it.  Returns the best fit and the other solutions (scaled variables).
    """
    J = objective.jacobian(fit.x)
    try:
        covariance = np.linalg.inv(J.T @ J)
    except np.linalg.LinAlgError:
        return fit, []
    eigenvalues, axes = np.linalg.eigh(covariance)
    spread = np.sqrt(np.clip(eigenvalues, 0.0, None))
    fits = [fit]
    for i in range(len(spread)):
        for step in (4.0, -4.0, 8.0, -8.0):
            start = np.clip(fit.x + step * spread[i] * axes[:, i], lower, upper)
            try:
                fits.append(solve(start))
            except ModelError:             # the modes paired otherwise there: no solution
                continue
    best = min(fits, key=lambda f: f.cost)
    limit = best.cost + scipy.stats.chi2.ppf(0.95, len(spread)) / 2
    inverse = np.linalg.inv(covariance)
    others = []
    for candidate in fits:
        d = candidate.x - best.x
        if candidate.cost <= limit and d @ inverse @ d > 4.0 and \
                all((candidate.x - o) @ inverse @ (candidate.x - o) > 4.0 for o in others):
            others.append(candidate.x)
    return best, others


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
                              100 * (b - a) / a if a != 0 else None)       # "" from 0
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
            band_hz = frequency_band("band_hz", band_hz)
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
    J0, J_half = objective.jacobian(x0, steps=(_STEP, 2 * _STEP))
    r0 = objective.residual(x0)
    singular = np.linalg.svd(J0, compute_uv=True)
    s_values, vt = singular[1], singular[2]
    # what the finite-difference Jacobian itself is uncertain by (truncation and round-off):
    # a singular value below it is indistinguishable from zero
    uncertainty = max(float(np.linalg.norm(J0 - J_half, 2)), 1e-10 * s_values[0])
    data = " and ".join(part for part in (
        None if modes is None else f"{len(modes.frequencies_hz)} modes at {len(modes.dofs)} "
                                   "DOFs",
        None if frfs is None else f"{frfs[4].shape[0] * frfs[4].shape[1]} FRFs") if part)
    if r0.size < len(names):
        raise ModelError(f"update_model: the parameters {list(names)} cannot all be identified "
                         f"from {r0.size} residuals ({data}): {len(names)} parameters need at "
                         "least as many; give fewer parameters, or more data")
    if s_values[-1] <= uncertainty:
        combination = " + ".join(f"{v:+.2f} {n}" for v, n in
                                 sorted(zip(vt[-1], names), key=lambda p: -abs(p[0]))[:4]
                                 if abs(v) > 0.05)
        raise ModelError(f"update_model: the parameters {list(names)} cannot all be identified "
                         f"from {data}: the combination {combination} moves no residual "
                         f"(Jacobian rank {int(np.sum(s_values > uncertainty))} of "
                         f"{len(names)}: its smallest singular value, "
                         f"{s_values[-1] / s_values[0]:.2g} of the largest, is below the "
                         f"finite-difference uncertainty {uncertainty / s_values[0]:.2g}); fix "
                         "one of them")
    condition = float(s_values[0] / s_values[-1])
    if condition > _CONDITION_WARNING:
        warnings.warn(f"update_model: the parameters are poorly identifiable together "
                      f"(condition {condition:.3g}); their standard errors will be large",
                      PlausibilityWarning, stacklevel=2)
    lower, upper = (low - nominal) / scale, (high - nominal) / scale

    def solve(start, problem=None):
        problem = objective if problem is None else problem
        return least_squares(problem.residual, start, jac=problem.jacobian,
                             bounds=(lower, upper), method="trf", x_scale=1.0, xtol=1e-12,
                             ftol=1e-12, gtol=1e-12)
    fit = solve(x0)
    fit, others = _other_solutions(objective, fit, solve, lower, upper)
    values = objective.values(fit.x)
    J = objective.jacobian(fit.x)
    r = objective.residual(fit.x)
    dof = r.size - len(names)
    variance = float(r @ r / dof) if dof > 0 else float("nan")
    if dof < _MIN_DEGREES_OF_FREEDOM:
        # s2 from so few residuals is itself too uncertain (its relative standard deviation
        # is sqrt(2 / dof)): the stated noise levels scale the standard errors instead
        warnings.warn(f"update_model: {r.size} residuals for {len(names)} parameters leave "
                      f"{dof} degrees of freedom; the standard errors rest on the stated noise "
                      f"levels (the residual variance {variance:.3g} from so few is not "
                      "trusted): check them", PlausibilityWarning, stacklevel=2)
        variance_used = 1.0
    else:
        variance_used = variance
    try:
        covariance = np.linalg.inv(J.T @ J) * variance_used
    except np.linalg.LinAlgError:
        covariance = np.full((len(names), len(names)), np.inf)
    widened = 1.0
    # (a fit to noise-free data has s2 ~ 0: no uncertainty whose shape could be measured)
    if np.all(np.isfinite(covariance)) and variance_used > _RESOLVED_VARIANCE:
        covariance, widened, along = objective.widened_covariance(
            fit.x, covariance, variance_used, (low - nominal) / scale, (high - nominal) / scale)
        if widened > _WIDENING_WARNING:
            warnings.warn(f"update_model: the model is nonlinear over its uncertainty: along "
                          f"{along} the residual rises slower than its linearisation says, so "
                          f"the standard errors there are widened {widened:.2g}x (to where the "
                          "cost rises by 1.96^2 / 2)", PlausibilityWarning, stacklevel=2)
    if others and np.all(np.isfinite(covariance)):
        # the data fit other, separate solutions about as well: the uncertainty spans them
        for other in others:
            d = other - fit.x
            covariance = covariance + np.outer(d, d) / 1.96 ** 2
        listed = "; ".join(", ".join(f"{n} = {v:.4g}" for n, v in zip(names,
                                                                        objective.values(o)))
                           for o in others[:3])
        warnings.warn(f"update_model: the data fit {len(others)} other solution(s) about as "
                      f"well as the one returned ({listed}): the parameters are not uniquely "
                      "determined by these data; the standard errors span the solutions. Add "
                      "shapes or FRFs, or fix a parameter", PlausibilityWarning, stacklevel=2)
    if dof >= _MIN_DEGREES_OF_FREEDOM:
        # Student's t: +-1.96 standard errors is the 95 % interval with s2 estimated
        covariance = covariance * (scipy.stats.t.ppf(0.975, dof) / 1.96) ** 2
    errors = np.sqrt(np.diag(covariance)) * scale
    if (widened > _WIDENING_WARNING or others or dof < _MIN_DEGREES_OF_FREEDOM) and \
            np.all(np.isfinite(covariance)):
        # where the linear picture is not trusted, the spread of refits to data simulated
        # from the fitted model at the stated noise (a parametric bootstrap) is the floor
        spread = _bootstrap_spread(objective, fit.x, solve, np.sqrt(variance_used))
        errors = np.maximum(errors, spread * scale)
    on_bound = [n for n, v, lo, hi in zip(names, values, low, high)
                if np.isclose(v, lo, rtol=1e-6) or np.isclose(v, hi, rtol=1e-6)]
    if on_bound:
        warnings.warn(f"update_model: {on_bound} ended on a bound; widen it, or the data ask "
                      "for a value outside it", PlausibilityWarning, stacklevel=2)
    updated = with_parameters(system, dict(zip(names, map(float, values))))
    # named as what it is, in results, files and reports: never mistaken for the original
    name = system.name if system.name.endswith(_UPDATED) else system.name + _UPDATED
    updated = updated.replace(name=name)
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
