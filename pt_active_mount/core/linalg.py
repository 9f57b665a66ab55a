"""Stacked complex-symmetric solves: the unpivoted LDL^T of many small matrices at once.

Method I solves ``[-w^2 M + K(j w)] q = f`` at every frequency (and variant) of a
batch; these kernels do it with the frequencies in the trailing axes, so numpy
loops in C over the stack, and fall back to LAPACK where the elimination is unsafe.
"""

from __future__ import annotations

import numpy as np

__all__ = ["symmetric_solve", "symmetric_inverse"]


def _ldl(Z) -> tuple:
    """``Z = L D L^T`` of a stack of complex symmetric matrices, frequencies last, unpivoted.

    Returns the strictly lower entries ``L[i][j]`` (i > j), the pivots ``D[j]``
    and the indices of the matrices where the elimination is not safe (a pivot
    below 1e-12 of the matrix or a multiplier above 1e6; there ``D`` is 1 and
    the callers solve with LAPACK instead).
    """
    n = Z.shape[0]
    L = [[None] * n for _ in range(n)]
    W = [[None] * n for _ in range(n)]
    D = []
    scale = np.max(np.abs(Z), axis=(0, 1))
    unsafe = np.zeros(Z.shape[2:], dtype=bool)
    for j in range(n):
        d = np.array(Z[j, j], dtype=complex)
        for k in range(j):
            d -= L[j][k] * W[j][k]
        unsafe |= np.abs(d) <= 1e-12 * scale
        D.append(np.where(unsafe, 1.0, d))
        inverse = 1.0 / D[j]
        for i in range(j + 1, n):
            v = np.array(Z[i, j], dtype=complex)
            for k in range(j):
                v -= L[i][k] * W[j][k]
            W[i][j] = v                                                 # L_ij D_j
            L[i][j] = v * inverse
            unsafe |= np.abs(L[i][j]) > 1e6
    return L, D, np.flatnonzero(unsafe)


def symmetric_inverse(Z) -> np.ndarray:
    """``Z^-1`` for stacks of complex symmetric matrices, frequencies last (`symmetric_solve`'s
    factorisation): ``Z^-1 = L^-T D^-1 L^-1``, 21 entries of a 6x6 computed, mirrored.

    Cheaper than `symmetric_solve` when there are more right-hand sides than
    rows: every operation is on one entry over the stack, not on all the
    right-hand sides.  Where the elimination is not safe, LAPACK's inverse.

    Parameters
    ----------
    Z : ndarray, complex, shape (n, n, P)
        Symmetric matrices (only the lower triangle is read).

    Returns
    -------
    ndarray, complex, shape (n, n, P)

    See Also
    --------
    symmetric_solve : solve without the inverse

    Examples
    --------
    >>> import numpy as np
    >>> from pt_active_mount.core import symmetric_inverse
    >>> Z = np.broadcast_to((np.eye(6) * 2.0 + 1.0 + 0.5j)[:, :, None], (6, 6, 3))
    >>> bool(np.allclose(symmetric_inverse(Z)[:, :, 0], np.linalg.inv(Z[:, :, 0])))
    True
    """
    n = Z.shape[0]
    L, D, index = _ldl(Z)
    # Y = L^-1 (unit lower triangular), by columns
    Y = [[None] * n for _ in range(n)]
    for j in range(n):
        for i in range(j + 1, n):
            y = -L[i][j]
            for k in range(j + 1, i):
                y = y - L[i][k] * Y[k][j]
            Y[i][j] = y
    inverse_D = [1.0 / d for d in D]
    H = np.empty((n, n) + Z.shape[2:], dtype=complex)
    for i in range(n):                 # H_ij = sum_{k >= i} Y_ki Y_kj / D_k, i >= j
        for j in range(i + 1):
            h = (Y[i][j] if i > j else 1.0) * inverse_D[i]
            for k in range(i + 1, n):
                h = h + Y[k][i] * Y[k][j] * inverse_D[k]
            H[i, j] = h
            if i != j:
                H[j, i] = h
    if index.size:  # LAPACK (pivoting); the inverse of a symmetric matrix is symmetric
        inverse = np.moveaxis(np.linalg.inv(np.moveaxis(Z[:, :, index], 2, 0)), 0, 2)
        H[:, :, index] = 0.5 * (inverse + np.swapaxes(inverse, 0, 1))
    return H


def symmetric_solve(Z, B, out=None) -> np.ndarray:
    """``x = Z^-1 B`` for stacks of complex symmetric 6x6 matrices, frequencies last.

    A dynamic stiffness ``s^2 M + sum G_j^T K_j(s) G_j`` is complex symmetric,
    so ``Z = L D L^T``; the factorisation and the two triangular solves run
    as whole-array operations over the stack (the stack is the last axis),
    which is faster than one LAPACK call per matrix.  Where the elimination
    without pivoting is not safe (a pivot below 1e-12 of the matrix or a
    multiplier above 1e6), those matrices are solved again by LAPACK with
    partial pivoting.

    Parameters
    ----------
    Z : ndarray, complex, shape (6, 6, P)
        Symmetric matrices (only the lower triangle is read).
    B : ndarray, shape (6, m, P)
        Right-hand sides.
    out : ndarray, complex, shape (6, m, P), optional
        Where to write the solution; it may be ``B`` itself (solved in place).

    Returns
    -------
    ndarray, complex, shape (6, m, P)

    See Also
    --------
    symmetric_inverse : the inverse itself
    receptance : a user of it

    Examples
    --------
    >>> import numpy as np
    >>> from pt_active_mount.core import symmetric_solve
    >>> Z = np.broadcast_to((np.eye(6) * 2.0 + 1.0 + 0.5j)[:, :, None], (6, 6, 3))
    >>> b = np.ones((6, 1, 3))
    >>> x = symmetric_solve(Z, b)
    >>> bool(np.allclose(np.einsum("ijp,jmp->imp", Z, x), b))
    True
    """
    n = Z.shape[0]
    L, D, index = _ldl(Z)
    saved = np.array(np.asarray(B)[:, :, index]) if index.size else None
    x = np.empty((n,) + np.shape(B)[1:], dtype=complex) if out is None else out
    if x is not B:
        x[:] = B
    product = np.empty(x.shape[1:], dtype=complex)
    for i in range(1, n):  # L y = b
        for k in range(i):
            np.multiply(L[i][k], x[k], out=product)
            x[i] -= product
    for i in range(n):
        x[i] /= D[i]
    for i in range(n - 2, -1, -1):  # D L^T x = y
        for k in range(i + 1, n):
            np.multiply(L[k][i], x[k], out=product)
            x[i] -= product
    if index.size:
        x[:, :, index] = np.moveaxis(np.linalg.solve(
            np.moveaxis(Z[:, :, index], 2, 0), np.moveaxis(saved, 2, 0)), 0, 2)
    return x
