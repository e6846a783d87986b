"""Exact solves of a lazy-constraint working set on a cached KKT factorisation.

A QP whose active inequality rows are known is an equality-constrained QP, which has a closed-form KKT solution.
Adding k rows ``W x = s`` to the factorised system ``K = [[H, Eᵀ], [E, 0]]`` with solution ``x₀`` costs only a
k×k Schur complement: with ``Y = (K⁻¹ [Wᵀ; 0])[:n]`` the multipliers are ``λ = (W Y)⁻¹ (W x₀ - s)`` and the
solution is ``x = x₀ - Y λ``. Every row's value follows as ``G x = G x₀ - (G Y) λ``, so once a row's column
``G Y`` is known (``RowCache``, kept per duration), checking all 8T-2 rows costs O(T k), not a product with G.

``solve_active_set`` guesses the active rows the way the lazy scheme adds them (the worst sample of each violated
stretch), solves exactly, drops the row whose multiplier has the most wrong sign until none has, and repeats. It
stops when the point is feasible for every row and every working row's multiplier has the right sign: these are
the KKT conditions of the full convex QP, so the point is its exact minimiser. When the guesses cycle, become
degenerate (a limit active over a whole stretch of samples) or do not settle within ``max_rounds``, it gives up,
and the caller hands the problem to PIQP with the rows it visited as the first working set.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import lu_solve


class RowCache:
    """For inequality rows j of G: ``Y_j = (K⁻¹ [G_jᵀ; 0])[:n]`` and ``G Y_j``, computed once and kept.

    Parameters
    ----------
    kkt : tuple
        ``scipy.linalg.lu_factor`` of ``[[H, Eᵀ], [E, 0]]``, shape (n + m, n + m).
    G : ndarray, shape (r, n)
        All inequality rows.
    max_rows : int
        Rows kept (8 (n + r) bytes each); the cache starts afresh when full.
    """

    def __init__(self, kkt: tuple, G: np.ndarray, max_rows: int = 512):
        self.kkt, self.G, self.max_rows = kkt, G, max_rows
        self._slot = np.full(G.shape[0], -1)
        # One row per cached inequality row, so that gathering k of them reads contiguous memory.
        self._solve = np.empty((max_rows, G.shape[1]))
        self._effect = np.empty((max_rows, G.shape[0]))
        self._used = 0

    def columns(self, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``Y`` (n, k) and ``G Y`` (r, k) for ``rows``."""
        missing = np.unique(rows[self._slot[rows] < 0])
        if missing.size:
            if self._used + missing.size > self.max_rows:
                self._slot[:] = -1
                self._used = 0
                missing = np.unique(rows)
            n = self.G.shape[1]
            border = np.zeros(self.kkt[0].shape[0])
            # One row at a time: a batched solve's last bits depend on the batch, which would make a plan
            # depend on the plans made before it (and a resumed run differ from an uninterrupted one).
            for row in missing:
                border[:n] = self.G[row]
                solved = lu_solve(self.kkt, border)[:n]
                self._solve[self._used] = solved
                self._effect[self._used] = self.G @ solved
                self._slot[row] = self._used
                self._used += 1
        slots = self._slot[rows]
        return self._solve[slots].T, self._effect[slots].T


@dataclass(frozen=True)
class ActiveSetResult:
    """Outcome of ``solve_active_set``: ``x`` (n,), ``rows`` (int), ``rounds`` and whether it ``settled``."""

    x: np.ndarray
    rows: np.ndarray
    rounds: int
    settled: bool


def solve_active_set(cache: RowCache, lo: np.ndarray, hi: np.ndarray, groups: np.ndarray, x0: np.ndarray,
                     values0: np.ndarray, *, tol: float,
                     max_rounds: int = 25) -> ActiveSetResult:
    """Exact minimiser of ``½xᵀHx + cᵀx`` s.t. ``E x = e`` and ``lo ≤ G x ≤ hi``, or None if not found.

    Parameters
    ----------
    cache : RowCache
        The factorised KKT system of H and E, and the rows G.
    lo, hi : ndarray, shape (r,)
        Bounds on ``G x`` (±inf: none).
    groups : ndarray of int, shape (r,)
        Quantity of each row, for finding violated stretches.
    x0, values0 : ndarray, shapes (n,) and (r,)
        The equality-only minimiser (the solution for this c and e) and ``G @ x0``.
    tol : float
        Feasibility tolerance, in the rows' units.

    Returns
    -------
    ActiveSetResult
        Settled: the minimiser and its active rows. Not settled (the working set cycled, became degenerate,
        or took ``max_rounds``): the rows it visited, a good first working set for PIQP.
    """
    from rskills.primitives.lazy_qp import worst_of_runs  # one violation rule for both schemes

    working = np.empty(0, dtype=int)
    upper = np.empty(0, dtype=bool)
    x, values = x0, values0
    seen: set[frozenset] = set()
    visited = np.zeros(lo.size, dtype=bool)
    for rounds in range(max_rounds + 1):
        violation = np.maximum(values - hi, lo - values) - tol
        violation[working] = 0.0
        new = worst_of_runs(violation, groups)
        if new.size == 0:
            return ActiveSetResult(x, working, rounds, settled=True)
        key = frozenset(working.tolist())
        if rounds == max_rounds or key in seen:  # cycling: hand over to PIQP
            return ActiveSetResult(x, np.flatnonzero(visited | (violation > 0)), rounds, settled=False)
        seen.add(key)
        working = np.concatenate([working, new])
        visited[new] = True
        upper = np.concatenate([upper, values[new] > hi[new]])
        Y, effect = cache.columns(working)
        while True:
            if working.size == 0:  # every row was dropped: back to the equality-only minimiser
                multipliers = np.empty(0)
                break
            bounds = np.where(upper, hi[working], lo[working])
            schur = effect[working]
            # Rows of different quantities differ in scale by 1/dt³: judge dependence on the scaled matrix.
            scale = np.sqrt(np.abs(np.diag(schur)))
            singular = np.linalg.svd(schur / np.outer(scale, scale), compute_uv=False)
            if singular[-1] <= 1e-10 * singular[0]:  # nearly dependent rows: a degenerate working set
                return ActiveSetResult(x, np.flatnonzero(visited), rounds, settled=False)
            multipliers = np.linalg.solve(schur, values0[working] - bounds)
            # An upper bound pushes down (λ ≥ 0), a lower bound up (λ ≤ 0); a wrong sign means inactive.
            wrong = np.where(upper, multipliers < 0, multipliers > 0) & (np.abs(multipliers) > 1e-12)
            if not wrong.any():
                break
            # Drop only the most wrong row, then re-solve: dropping them all at once can cycle.
            keep = np.ones(working.size, dtype=bool)
            keep[np.argmax(np.where(wrong, np.abs(multipliers), -1.0))] = False
            working, upper, Y, effect = working[keep], upper[keep], Y[:, keep], effect[:, keep]
        x = x0 - Y @ multipliers
        values = values0 - effect @ multipliers
    raise AssertionError("unreachable: the loop returns by max_rounds")
