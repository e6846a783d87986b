"""Guards shared by the learners: input checks that name the bad sample, and a Cholesky that adds jitter."""

from __future__ import annotations

import numpy as np
from scipy.linalg import LinAlgError, cho_factor

MAX_RELATIVE_JITTER = 1e-4
"""Cap of the jitter escalation, relative to the mean of the matrix's diagonal."""


def finite_rows(name: str, values, ndim: int = 2, n: int | None = None, cols: int | None = None) -> np.ndarray:
    """``values`` as a finite float array of shape (n, cols) (``ndim=2``) or (n,) (``ndim=1``).

    Parameters
    ----------
    name : str
        What the array is ("states S"), used in error messages.
    values : array_like
        One sample per row (``ndim=2``) or one scalar per sample (``ndim=1``).
    ndim : {1, 2}
        Required number of dimensions.
    n : int, optional
        Expected number of samples.
    cols : int, optional
        Expected number of columns (``ndim=2`` only).

    Raises
    ------
    ValueError
        If the shape is wrong, or a sample is NaN or infinite (the first bad sample is named).
    """
    array = np.asarray(values, dtype=float)
    if array.ndim != ndim:
        expected = "(n,)" if ndim == 1 else "(n, d)"
        raise ValueError(f"{name} must have shape {expected}, got {array.shape}")
    if n is not None and array.shape[0] != n:
        raise ValueError(f"{name} has {array.shape[0]} samples, expected {n}")
    if cols is not None and ndim == 2 and array.shape[1] != cols:
        raise ValueError(f"{name} must have {cols} columns, got shape {array.shape}")
    bad = ~np.isfinite(array)
    if bad.any():
        where = np.argwhere(bad)[0]
        column = f" (column {where[1]})" if ndim == 2 else ""
        raise ValueError(f"{name} is not finite at sample {where[0]}{column}: {array[tuple(where)]}")
    return array


def finite_vector(name: str, values, size: int | None = None) -> np.ndarray:
    """``values`` as a finite float array of shape (size,).

    Raises
    ------
    ValueError
        Naming ``name`` if the shape is wrong or an entry is NaN or infinite.
    """
    array = np.asarray(values, dtype=float)
    if array.ndim != 1 or (size is not None and array.size != size):
        expected = f"({size},)" if size is not None else "(d,)"
        raise ValueError(f"{name} must have shape {expected}, got {array.shape}")
    if not np.isfinite(array).all():
        raise ValueError(f"{name} must be finite, got {array}")
    return array


def costs_array(values, n: int) -> np.ndarray:
    """Sample costs as a finite, non-negative float array of shape (n,).

    Raises
    ------
    ValueError
        Naming the first sample whose cost is NaN, infinite or negative.
    """
    costs = finite_rows("costs", values, ndim=1, n=n)
    negative = np.flatnonzero(costs < 0)
    if negative.size:
        raise ValueError(f"costs must be >= 0; sample {negative[0]} has cost {costs[negative[0]]}")
    return costs


def positive(name: str, value) -> float:
    """``value`` as a finite float > 0, else ValueError naming ``name``."""
    value = float(value)
    if not np.isfinite(value) or value <= 0:
        raise ValueError(f"{name} must be finite and > 0, got {value}")
    return value


def non_negative(name: str, value) -> float:
    """``value`` as a finite float >= 0, else ValueError naming ``name``."""
    value = float(value)
    if not np.isfinite(value) or value < 0:
        raise ValueError(f"{name} must be finite and >= 0, got {value}")
    return value


def jittered_cholesky(matrix: np.ndarray, jitter: float) -> tuple[np.ndarray, float]:
    """Lower Cholesky factor of ``matrix + jitter I``, raising ``jitter`` ×10 while the factorisation fails.

    The escalation stops at ``MAX_RELATIVE_JITTER`` times the mean of the diagonal (or at ``jitter`` if
    that is larger).

    Parameters
    ----------
    matrix : ndarray, shape (n, n)
        Symmetric positive semi-definite matrix (only its lower triangle is read).
    jitter : float
        First jitter to add to the diagonal (same units as ``matrix``).

    Returns
    -------
    L : ndarray, shape (n, n)
        Lower triangular factor, ``L Lᵀ = matrix + used I``; its upper triangle is zero.
    used : float
        The jitter that made the factorisation succeed.

    Raises
    ------
    numpy.linalg.LinAlgError
        If ``matrix + cap I`` is still not positive definite.
    """
    n = matrix.shape[0]
    if n == 0:
        return np.zeros((0, 0)), jitter
    cap = max(jitter, MAX_RELATIVE_JITTER * float(np.mean(np.abs(np.diag(matrix)))))
    used = jitter
    diagonal = np.arange(n)
    while True:
        work = matrix.copy()
        work[diagonal, diagonal] += used
        try:
            factor, _ = cho_factor(work, lower=True, overwrite_a=True, check_finite=False)
            return np.tril(factor), used
        except LinAlgError:
            if used >= cap:
                raise LinAlgError(f"the {n}x{n} kernel matrix is not positive definite even with jitter "
                                  f"{used:.3g} added to its diagonal (cap {cap:.3g}); check for NaN "
                                  "hyper-parameters or a kernel that is not positive semi-definite") from None
            used = min(used * 10.0, cap) if used > 0 else cap * 1e-8


def uncertainty(return_std: bool, return_var: bool) -> bool:
    """Whether a ``predict(..., return_std=, return_var=)`` needs the variance; both at once is an error."""
    if return_std and return_var:
        raise ValueError("predict: ask for return_std or return_var, not both")
    return bool(return_std or return_var)
