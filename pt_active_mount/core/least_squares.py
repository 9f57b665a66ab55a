"""Least squares with a bound on each unknown's magnitude, for a stack of complex problems:
the stroke-limited actuator optimum (``|X_i| <= X_max,i``), exact, not a clipped one."""

from __future__ import annotations

import numpy as np

from ..errors import ModelError

__all__ = ["disk_least_squares"]

# relative accuracy of the stroke-limited optimum (the limit is met to this)
_TOLERANCE = 1e-12
_MAX_ITERATIONS = 200
# relative singular value below which actuator combinations count as having no effect
_RANK_TOLERANCE = 1e-9


def disk_least_squares(A, b, limits) -> tuple:
    """Minimise ``||A X + b||^2`` subject to ``|X_i| <= limits[i]``, for a stack of problems.

    ``A`` (n, m, k) complex, ``b`` (n, m), ``limits`` (k,) with ``inf`` for no
    limit.  The unconstrained solution is the minimum-norm least-squares one:
    combinations of actuators whose effect on the targets is below
    1e-9 of the strongest (such as the symmetric combination of two
    mirrored actuators on an antisymmetric target) are treated as having none.

    Where it violates a limit, the problem is solved through its Lagrange
    dual, ``max_{mu >= 0} D(mu) = Re(g^H X(mu)) - sum mu_i R_i^2`` with
    ``X(mu) = -(Q + diag(mu))^-1 g`` (``Q = A^H A``, ``g = A^H b``), which is
    smooth and concave: projected Newton steps with a backtracking line
    search, all problems at once, until the KKT conditions hold to
    1e-12 (``|X_i| = R_i`` where ``mu_i > 0``, ``|X_i| <= R_i`` elsewhere).

    Parameters
    ----------
    A : ndarray, complex, shape (n, m, k)
        n problems of m equations in k unknowns (the targets' response per actuator).
    b : ndarray, complex, shape (n, m)
        Their constant parts (the targets' response to the torque).
    limits : ndarray, shape (k,)
        The bound of each unknown's magnitude (``inf``: none).

    Returns
    -------
    X : ndarray, complex, shape (n, k)
        The optimum of each problem.
    at_limit : ndarray of bool, shape (n, k)
        Where a bound is active.

    See Also
    --------
    pt_active_mount.design_actuator : the actuator design built on it.

    Examples
    --------
    >>> import numpy as np
    >>> from pt_active_mount.core import disk_least_squares
    >>> A, b = np.array([[[1.0 + 0j]]]), np.array([[-2.0 + 0j]])   # x = 2 unbounded
    >>> X, at_limit = disk_least_squares(A, b, np.array([0.5]))
    >>> round(float(abs(X[0, 0])), 9), bool(at_limit[0, 0])      # held at the bound
    (0.5, True)
    """
    X = -np.einsum("nkm,nm->nk", np.linalg.pinv(A, rcond=_RANK_TOLERANCE), b)
    violated = np.any(np.abs(X) > limits * (1 + _TOLERANCE), axis=1)
    if not violated.any():
        return X, np.zeros(X.shape, bool)
    A_v, b_v = A[violated], b[violated]
    Q = np.einsum("nmi,nmj->nij", A_v.conj(), A_v)
    g = np.einsum("nmi,nm->ni", A_v.conj(), b_v)
    limited = np.isfinite(limits)
    R2 = np.where(limited, limits, 0.0) ** 2
    eye = np.eye(Q.shape[1])

    def solve(mu):
        P = np.linalg.inv(Q + mu[:, :, None] * eye)
        Xm = -np.einsum("nij,nj->ni", P, g)
        return P, Xm, np.real(np.sum(g.conj() * Xm, axis=1)) - mu @ R2

    mu = np.zeros(g.shape)
    P, Xv, D = solve(mu)
    for _ in range(_MAX_ITERATIONS):
        gradient = np.where(limited, np.abs(Xv) ** 2 - R2, -np.inf)
        projected = np.where(mu > 0.0, gradient, np.maximum(gradient, 0.0))
        done = np.all(np.abs(np.where(limited, projected, 0.0)) <= _TOLERANCE * R2, axis=1)
        if done.all():
            break
        free = limited & ((mu > 0.0) | (gradient > 0.0)) & ~done[:, None]
        hessian = -2.0 * np.real(Xv.conj()[:, :, None] * P * Xv[:, None, :])
        hessian = np.where(free[:, :, None] & free[:, None, :], hessian, -eye)
        hessian -= 1e-14 * np.abs(hessian).max(axis=(1, 2), keepdims=True) * eye
        step = np.where(free, np.linalg.solve(hessian, -np.where(free, gradient, 0.0)[:, :, None])
                        [:, :, 0], 0.0)
        t = np.ones(len(mu))
        pending = ~done
        for _ in range(60):  # backtracking: accept where the dual rises enough
            trial = np.where(pending[:, None], np.maximum(mu + t[:, None] * step, 0.0), mu)
            P_t, X_t, D_t = solve(trial)
            rise = np.sum(np.where(free, gradient, 0.0) * (trial - mu), axis=1)
            # near the optimum the predicted rise is below the resolution of D:
            # there the full Newton step is taken (quadratic convergence)
            accept = pending & ((D_t >= D + 1e-4 * rise) | (np.abs(rise) <= 1e-12 * np.abs(D)))
            mu[accept], P[accept], Xv[accept], D[accept] = trial[accept], P_t[accept], \
                X_t[accept], D_t[accept]
            pending &= ~accept
            if not pending.any():
                break
            t = np.where(pending, t / 2, t)
    else:
        raise ModelError("stroke-limited actuator design did not converge; the actuators may "
                         "have no effect on the targets at some frequency")
    X[violated] = Xv
    at_limit = np.zeros(X.shape, bool)
    at_limit[violated] = mu > 0.0
    return X, at_limit
