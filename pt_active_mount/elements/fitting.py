"""Fitting a rational dynamic stiffness K(s) (Eq. 2) to measured k(w), c(w).

Sanathanan-Koerner iterations: with ``K = N / D`` and ``D(0) = 1``, each
iteration solves the linear least-squares problem
``min sum |w_i / D_prev(j w_i)|^2 |N(j w_i) - K_i D(j w_i)|^2`` for the
coefficients, which converges to the weighted rational least-squares fit;
frequencies are scaled by their geometric mean for conditioning.  Default
weights ``1 / |K_i|`` make the error relative.

- Unstable poles are reflected into the left half-plane and the numerator
  refitted with the denominator fixed (as in vector fitting); the report says
  how many were reflected.
- With ``passive=True`` the numerator is refitted under the constraints
  ``c(w) >= 0`` on a grid three decades beyond the band each side, then at the
  frequencies where the exact check (`passivity`: the roots of Im K) still
  finds negative damping, until c(w) >= 0 holds at *all* frequencies, 0 and
  infinity included; if no such fit of those orders exists, the fit is
  refused.  Without it, a non-passive fit is returned with ``passive=False``
  in its report (and its element built with ``allow_active=True``).
- A root the fit puts in both numerator and denominator (a passive fit can
  end on one) is cancelled: the report's ``orders`` are then lower than asked.
- ``orders="auto"`` fits the candidate orders and keeps the one with the
  smallest Akaike information criterion.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import nnls

from ..errors import ModelError, ModelTypeError
from ..results import Result, Table
from .analytic import Rational
from .base import passivity
from .tables import AmplitudeDependentStiffness, MeasuredStiffness

__all__ = ["fit_dynamic_stiffness", "StiffnessFit", "fit_amplitude_tables"]

#: (numerator order, denominator order) tried by ``orders="auto"``.
_CANDIDATE_ORDERS = ((0, 0), (1, 0), (1, 1), (2, 1), (2, 2), (3, 2), (3, 3), (4, 3))


@dataclass(frozen=True)
class StiffnessFit(Result):
    """A fitted dynamic stiffness and its report.

    Attributes
    ----------
    element : Rational
        The fit, a mount element; ``element.tf`` is the `control.TransferFunction`.
    orders : (int, int)
        (numerator order b, denominator order a) of the result; lower than
        requested when common roots were cancelled.
    f_hz : ndarray
    measured, fitted : ndarray, complex
        ``K(j w)`` measured and fitted at the data frequencies, N/m.
    relative_residuals : ndarray, complex
        ``(K_fit - K) / |K|`` per point.
    rms_k, max_k, rms_c, max_c : float
        RMS and largest relative error of the stiffness ``k = Re K`` and of the
        loss stiffness ``w c = Im K``, both relative to ``|K|``.
    iterations : int
    reflected_poles : int
        Unstable poles moved into the left half-plane.
    passive : bool
        ``c(w) >= 0`` at all frequencies (the exact check `passivity`).
    min_damping : float
        Smallest ``c(w)`` at any frequency, N s/m.
    aic : float
        Akaike information criterion of the fit (used by ``orders="auto"``).

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> fit = pam.fit_dynamic_stiffness(pam.read_measurement(pam.sample_data("rubber")), (1, 0))
    >>> fit.orders, fit.passive
    ((1, 0), True)
    """

    element: Rational
    orders: tuple
    f_hz: np.ndarray
    measured: np.ndarray
    fitted: np.ndarray
    relative_residuals: np.ndarray
    rms_k: float
    max_k: float
    rms_c: float
    max_c: float
    iterations: int
    reflected_poles: int
    passive: bool
    min_damping: float
    aic: float

    def as_dict(self) -> dict:
        """The JSON form of ``pt-active-mount fit --json``."""
        return {"orders": list(self.orders), "numerator": list(self.element.numerator),
                "denominator": list(self.element.denominator),
                "rms_k": self.rms_k, "max_k": self.max_k, "rms_c": self.rms_c,
                "max_c": self.max_c, "iterations": self.iterations,
                "reflected_poles": self.reflected_poles, "passive": self.passive,
                "min_damping": self.min_damping, "aic": self.aic,
                "residuals": {"frequency_hz": self.f_hz.tolist(),
                              "real": self.relative_residuals.real.tolist(),
                              "imag": self.relative_residuals.imag.tolist()}}

    def plot(self, **options):
        """Data and fit, storage stiffness and damping: `plot_fit`."""
        from ..presentation.model_plots import plot_fit
        return plot_fit(self, **options)

    def tables(self) -> tuple:
        """One `Table`: the coefficients and the errors of the fit."""
        b, a = self.orders
        rows = [("orders (numerator/denominator)", f"{b}/{a}"),
                ("numerator, highest power first", ", ".join(f"{v:.10g}"
                                                             for v in self.element.numerator)),
                ("denominator, highest power first",
                 ", ".join(f"{v:.10g}" for v in self.element.denominator)),
                ("k error RMS [%]", 100 * self.rms_k), ("k error max [%]", 100 * self.max_k),
                ("w c error RMS [%]", 100 * self.rms_c), ("w c error max [%]", 100 * self.max_c),
                ("passive at all frequencies", "yes" if self.passive else "NO"),
                ("least damping c [N s/m]", self.min_damping),
                ("iterations", self.iterations)]
        return (Table("the fitted transfer function and its errors", ("quantity", "value"),
                      tuple(rows), ("", ".4g")),)

    def table(self) -> str:
        """A readable report."""
        b, a = self.orders
        return "\n".join([
            f"fit of orders {b}/{a} (numerator/denominator), {self.iterations} iterations"
            + (f", {self.reflected_poles} unstable poles reflected" if self.reflected_poles
               else ""),
            "numerator   (highest power first): " + ", ".join(f"{v:.10g}"
                                                             for v in self.element.numerator),
            "denominator (highest power first): " + ", ".join(f"{v:.10g}"
                                                             for v in self.element.denominator),
            f"relative error of k: RMS {100 * self.rms_k:.3g} %, max {100 * self.max_k:.3g} %",
            f"relative error of w c: RMS {100 * self.rms_c:.3g} %, max {100 * self.max_c:.3g} %",
            f"passive at all frequencies: {'yes' if self.passive else 'NO'} "
            f"(min c = {self.min_damping:.4g} N s/m)"])


def _basis(s, order):
    return s[:, None] ** np.arange(order + 1)[None, :]


def _solve_numerator(S, K, D, weight, b, constraint_grid=None, margin=0.0):
    """Numerator coefficients (ascending, scaled s) with the denominator fixed.

    With ``constraint_grid``, ``Im K >= margin |n|`` on it (each row of unit norm).
    """
    A = _basis(S, b) * (weight / D)[:, None]
    rhs = K * weight
    stacked = np.vstack([A.real, A.imag])
    target = np.concatenate([rhs.real, rhs.imag])
    coefficients, *_ = np.linalg.lstsq(stacked, target, rcond=None)
    if constraint_grid is None:
        return coefficients
    grid_s, grid_D = constraint_grid
    G = (_basis(grid_s, b) / grid_D[:, None]).imag  # Im K(j w) = G @ n must be >= 0
    norms = np.linalg.norm(G, axis=1)
    G = G[norms > 0] / norms[norms > 0, None]  # a positive row scale keeps each constraint
    if np.all(G @ coefficients >= 0):
        return coefficients
    # a margin of 1e-8 of the unconstrained size keeps an active constraint on the passive
    # side between the grid points (an exactly active one may dip by round-off in between)
    x = _least_squares_nonnegative(stacked, target, G, margin * np.linalg.norm(coefficients))
    trivial = x is None or np.linalg.norm(x) <= 1e-9 * np.linalg.norm(coefficients)
    # rows of G have unit norm: |G x| <= |x|, so -1e-9 |x| is round-off of an active constraint
    if trivial or np.any(G @ x < -1e-9 * np.linalg.norm(x)):
        raise ModelError(f"fit of numerator order {b}: no passive fit (c(w) >= 0 at all frequencies) "
                         "with this denominator; try other orders or passive=False")
    return x


def _least_squares_nonnegative(E, f, G, margin=0.0):
    """``min ||E x - f||`` subject to ``G x >= margin``, exactly; None where it is infeasible.

    Lawson & Hanson's route (Solving Least Squares Problems, ch. 23): with
    ``E = Q R`` and ``z = R x - Q^T f`` it is the least-distance problem
    ``min ||z||, G R^-1 z >= margin - G R^-1 Q^T f``, whose solution comes from one
    non-negative least-squares problem (`scipy.optimize.nnls`): no iterative
    optimiser and its tolerances.
    """
    Q, R = np.linalg.qr(E)
    f1 = Q.T @ f
    H = np.linalg.solve(R.T, G.T).T          # G R^-1
    h = margin - H @ f1
    n = R.shape[0]
    # LDP min ||z||, H z >= h:  u >= 0 minimising ||[H^T; h^T] u - e_{n+1}||
    A = np.vstack([H.T, h[None, :]])
    target = np.zeros(n + 1)
    target[-1] = 1.0
    scale = np.abs(A).max(axis=0)
    scale[scale == 0] = 1.0
    u, _ = nnls(A / scale, target, maxiter=50 * A.shape[1])
    r = (A / scale) @ u - target
    if abs(r[-1]) <= 1e-14:
        return None                            # infeasible: only the origin
    z = -r[:n] / r[-1]
    return np.linalg.solve(R, z + f1)


def _cancel_common_roots(numerator, denominator):
    """Divide out roots the fit put in both polynomials (a passive fit can end on them)."""
    numerator, denominator = np.array(numerator), np.array(denominator)
    cancelled = 0
    changed = True
    while changed and len(denominator) > 1 and len(numerator) > 1:
        changed = False
        for root in np.roots(denominator):
            size = np.polyval(np.abs(numerator), abs(root))
            if abs(np.polyval(numerator, root)) <= 1e-8 * size:
                factor = np.real(np.poly([root, np.conj(root)])) if abs(root.imag) > 1e-12 \
                    else np.array([1.0, -root.real])
                numerator = np.real(np.polydiv(numerator, factor)[0])
                denominator = np.real(np.polydiv(denominator, factor)[0])
                cancelled += len(factor) - 1
                changed = True
                break
    return numerator, denominator, cancelled


def _fit(f, K, weight, b, a, max_iterations, passive, tolerance):
    omega = 2 * np.pi * f
    positive = omega[omega > 0]
    omega0 = float(np.exp(np.mean(np.log(positive)))) if positive.size else 1.0
    S = 1j * omega / omega0
    d = np.zeros(a)  # denominator 1 + d_1 S + ... + d_a S^a
    D = np.ones_like(S)
    iterations = 0
    for iterations in range(1, max_iterations + 1):
        w = weight / np.abs(D)
        columns = [_basis(S, b) * w[:, None]]
        if a:
            columns.append(-(K * w)[:, None] * _basis(S, a)[:, 1:])
        A = np.hstack(columns)
        rhs = K * w
        x, *_ = np.linalg.lstsq(np.vstack([A.real, A.imag]),
                                np.concatenate([rhs.real, rhs.imag]), rcond=None)
        new_d = x[b + 1:]
        change = np.max(np.abs(new_d - d)) / max(1.0, np.max(np.abs(new_d))) if a else 0.0
        d = new_d
        D = _basis(S, a) @ np.concatenate([[1.0], d])
        if change < tolerance:
            break
    den = np.concatenate([[1.0], d])  # ascending in S
    reflected = 0
    if a:
        roots = np.roots(den[::-1])
        unstable = roots.real >= 0
        reflected = int(np.count_nonzero(unstable))
        if reflected:
            roots = np.where(unstable, -np.abs(roots.real) - 1e-9 + 1j * roots.imag, roots)
            den = np.real(np.poly(roots))[::-1]
            den = den / den[0]
    D = _basis(S, a) @ den
    scale_num = omega0 ** -np.arange(b + 1.0)
    denominator = (den * omega0 ** -np.arange(a + 1.0))[::-1]
    if not passive:
        num = _solve_numerator(S, K, D, weight, b)
        return (num * scale_num)[::-1], denominator, iterations, reflected
    # c(w) >= 0 at all frequencies: constraints on a wide grid, then at the frequencies
    # where the exact check (`passivity`) still finds negative damping, until none is left
    band = np.geomspace(max(positive.min() if positive.size else 1.0, 1e-6) * 1e-3,
                        omega.max() * 1e3, 600) / omega0
    grid_s = np.concatenate([1j * band, S[omega > 0]])
    margin, bands = 0.0, None
    for _ in range(20):
        num = _solve_numerator(S, K, D, weight, b, (grid_s, _basis(grid_s, a) @ den), margin)
        numerator = (num * scale_num)[::-1]
        check = passivity(numerator, denominator)
        if check.passive:
            return numerator, denominator, iterations, reflected
        if check.negative_bands_hz == bands:
            # more points did not help: an active constraint that round-off leaves a hair on
            # the wrong side (e.g. at w -> inf); keep Im K a small margin above zero instead
            margin = max(10.0 * margin, 1e-10)
        bands = check.negative_bands_hz
        extra = [np.geomspace(max(low, 1e-9), high if np.isfinite(high) else max(low, 1e-9) * 1e8,
                              50) * 2 * np.pi / omega0 for low, high in check.negative_bands_hz]
        grid_s = np.concatenate([grid_s, 1j * np.concatenate(extra)])
    raise ModelError(f"fit of orders {b}/{a}: no numerator found with c(w) >= 0 at all "
                     "frequencies for this denominator; try other orders or passive=False")


def _report(table_f, K, numerator, denominator, orders, iterations, reflected, weight):
    numerator, denominator, cancelled = _cancel_common_roots(numerator, denominator)
    if cancelled:
        orders = (len(numerator) - 1, len(denominator) - 1)
    try:
        # a fit asked without passive=True may generate energy: its report says so
        element = Rational(tuple(numerator), tuple(denominator),
                           allow_active=not passivity(numerator, denominator).passive)
    except ModelError as error:
        raise ModelError(f"fit of orders {orders[0]}/{orders[1]} was rejected as a mount "
                         f"element ({error}); try lower orders") from None
    omega = 2 * np.pi * table_f
    fitted = element.laplace_stiffness(1j * omega)
    magnitude = np.abs(K)
    residual = (fitted - K) / magnitude
    check = element.passivity()
    weighted = np.abs((fitted - K) * weight) ** 2
    n, p = 2 * len(K), orders[0] + orders[1] + 1
    aic = n * np.log(max(weighted.sum() / n, 1e-300)) + 2 * p
    return StiffnessFit(element, orders, table_f, K, fitted, residual,
                        float(np.sqrt(np.mean(residual.real ** 2))),
                        float(np.max(np.abs(residual.real))),
                        float(np.sqrt(np.mean(residual.imag ** 2))),
                        float(np.max(np.abs(residual.imag))), iterations, reflected,
                        check.passive, check.min_damping, float(aic))


def fit_dynamic_stiffness(data, orders=(1, 0), weights=None, passive: bool = False,
                          max_iterations: int = 100, tolerance: float = 1e-10) -> StiffnessFit:
    """Fit ``K(s) = N(s) / D(s)`` of given orders to a measured dynamic stiffness.

    Parameters
    ----------
    data : MeasuredStiffness
        From `read_measurement` (or built directly).
    orders : (int, int) or "auto"
        (numerator order b, denominator order a), at most ``b <= a + 2``; or
        ``"auto"`` to choose among the orders (0, 0) .. (4, 3) by the Akaike criterion.
    weights : array_like, optional
        One weight per point (default ``1 / |K|``: relative errors).
    passive : bool
        Constrain ``c(w) >= 0`` at all frequencies (refitting the numerator).
    max_iterations : int
        Sanathanan-Koerner iterations at most.
    tolerance : float
        Relative change of the coefficients that ends the iteration.

    Returns
    -------
    StiffnessFit

    See Also
    --------
    read_measurement : the measured table this fits
    fit_amplitude_tables : one fit per amplitude
    plot_fit : the measurement against the fit

    Examples
    --------
    >>> import numpy as np
    >>> import pt_active_mount as pam
    >>> f = np.geomspace(1, 50, 30)
    >>> K = pam.Rubber(280e3, 300.0).laplace_stiffness(2j * np.pi * f)
    >>> data = pam.MeasuredStiffness(tuple(f), k=tuple(K.real), c=tuple(K.imag / (2 * np.pi * f)))
    >>> fit = pam.fit_dynamic_stiffness(data, orders=(1, 0))
    >>> [round(float(v), 6) for v in fit.element.numerator]
    [300.0, 280000.0]
    """
    if not isinstance(data, MeasuredStiffness):
        raise ModelTypeError(f"data = {data!r}: must be a MeasuredStiffness (see "
                             "read_measurement)")
    f = np.array(data.f_hz)
    K = data.laplace_stiffness(2j * np.pi * f)
    if weights is None and np.any(K == 0):
        zero = int(np.flatnonzero(K == 0)[0])
        raise ModelError(f"data: K = 0 at {f[zero]:g} Hz"
                         + (" and at every other frequency" if np.all(K == 0) else "")
                         + "; relative errors (the default weights 1/|K|) need K != 0 (a "
                         "mount without stiffness has nothing to fit; or give weights=)")
    if weights is None:
        weight = 1.0 / np.abs(K)
    else:
        weight = np.asarray(weights, dtype=float)
        if weight.shape != f.shape or not np.all(np.isfinite(weight)) or np.any(weight < 0):
            raise ModelError(f"weights: must be {f.size} finite numbers >= 0")
    if isinstance(max_iterations, bool) or not isinstance(max_iterations, int) or \
            max_iterations < 1:
        raise ModelError(f"max_iterations = {max_iterations!r}: must be a whole number >= 1")
    if isinstance(orders, str):
        if orders != "auto":
            raise ModelError(f"orders = {orders!r}: must be (b, a) or 'auto'")
        fits = []
        for candidate in _CANDIDATE_ORDERS:
            if sum(candidate) + 1 > 2 * len(f) - 1:
                continue
            try:
                fits.append(fit_dynamic_stiffness(data, candidate, weights, passive,
                                                  max_iterations, tolerance))
            except ModelError:
                continue
        if not fits:
            raise ModelError("orders='auto': no candidate order gave an acceptable fit")
        return min(fits, key=lambda fit: fit.aic)
    if np.ndim(orders) != 1 or len(orders) != 2 or not all(
            isinstance(o, (int, np.integer)) and not isinstance(o, bool) and o >= 0
            for o in orders):
        raise ModelError(f"orders = {orders!r}: must be two whole numbers >= 0 (b, a)")
    b, a = int(orders[0]), int(orders[1])
    if b > a + 2:
        raise ModelError(f"orders = ({b}, {a}): a mount has at most two more powers of s in "
                         "the numerator than in the denominator")
    if b + a + 1 > 2 * len(f):
        raise ModelError(f"orders = ({b}, {a}): {b + a + 1} coefficients from {len(f)} points "
                         f"({2 * len(f)} real numbers) is not determined")
    numerator, denominator, iterations, reflected = _fit(f, K, weight, b, a, max_iterations,
                                                         passive, tolerance)
    return _report(f, K, numerator, denominator, (b, a), iterations, reflected, weight)


def fit_amplitude_tables(element, orders=(1, 0), passive: bool = False) -> dict:
    """Fit every table of an `AmplitudeDependentStiffness`: one `StiffnessFit` per node.

    Parameters
    ----------
    element : AmplitudeDependentStiffness
    orders : (int, int) or "auto"
        As for `fit_dynamic_stiffness`, the same for every table.
    passive : bool
        As for `fit_dynamic_stiffness`.

    Returns
    -------
    dict
        ``{amplitude: StiffnessFit}``, or ``{(amplitude, preload): StiffnessFit}``
        when the tables have preloads, in the order of the tables.

    See Also
    --------
    fit_dynamic_stiffness : the fit of one table
    read_amplitude_tables : the tables this fits

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> fits = pam.fit_amplitude_tables(pam.read_amplitude_tables(pam.sample_data("rig-amplitudes")),
    ...                                 (3, 2), passive=True)
    >>> list(fits)
    [0.0001, 0.0005, 0.001]
    """
    if not isinstance(element, AmplitudeDependentStiffness):
        raise ModelTypeError(f"element = {element!r}: must be an AmplitudeDependentStiffness "
                             "(see read_amplitude_tables)")
    keys = list(element.amplitudes) if element.preloads is None else \
        list(zip(element.amplitudes, element.preloads))
    return {key: fit_dynamic_stiffness(table, orders, passive=passive)
            for key, table in zip(keys, element.tables)}
