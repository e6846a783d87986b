"""ANMS filtering of the samples for the regression (Section II.F, Algorithm 2): naive and fast.

The incremental version, for samples that arrive one at a time, is in ``anms_incremental.py``.

Every sample gets a *radius*: the Euclidean distance, in the raw state space, to the nearest sample of lower
cost; the lowest-cost sample gets an infinite radius. The ``budget`` samples with the largest radii are the
ones regressed on (docs/reference-values.md §1: budget 500, every sample kept).

Tie rule, shared by every function here so that they select exactly the same samples:

* **cost order** is by cost, then by sample index (a stable sort). "Lower cost" means *earlier in that
  order*, so of two samples with equal costs the later one measures its radius to the earlier one (as
  Algorithm 2's "distance to nearest point already in result" does). Only the first sample in that order
  has an infinite radius.
* **selection** is by radius, largest first, then by cost order (a stable sort of Algorithm 2's result list,
  which is in cost order). A returned index array is in that selection order.

Distances are computed by :func:`euclidean`, whose floating-point operations are the ones SciPy's k-d tree
uses, so that the naive and the tree-based versions agree to the last bit (and so on exact ties).
"""

from __future__ import annotations

import operator

import numpy as np
from scipy.spatial import cKDTree

from rskills.learning._validation import costs_array, finite_rows

LEAF = 64
"""Rank blocks this small are searched by brute force in :func:`anms`."""
PREFIX_MIN = 1024
""":func:`anms` computes the radii of at least this many lowest-cost samples exactly before pruning."""
PREFIX_PER_BUDGET = 4
"""... and of ``PREFIX_PER_BUDGET * budget`` of them, to bound the budget-th largest radius from below."""
_CHUNK = 4096


def euclidean(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """Row-wise Euclidean distances ``‖A[i] - B[i]‖`` (broadcasting over leading axes).

    The squares are summed in the order SciPy's ``cKDTree`` sums them (four interleaved accumulators over
    blocks of four coordinates, then the rest one by one), so that a distance computed here equals the one
    the tree reports bit for bit.

    Parameters
    ----------
    A, B : ndarray, shape (..., d)
        Points (broadcast against each other).

    Returns
    -------
    ndarray, shape (...)
    """
    diff = A - B
    sq = diff * diff
    d = sq.shape[-1]
    if d >= 8:
        acc = [sq[..., k].copy() for k in range(4)]
        i = 4
        while i + 4 <= d:
            for k in range(4):
                acc[k] += sq[..., i + k]
            i += 4
        total = ((acc[0] + acc[1]) + acc[2]) + acc[3]
    else:
        total, i = sq[..., 0].copy(), 1
    for j in range(i, d):
        total += sq[..., j]
    return np.sqrt(total)


def _check_budget(budget) -> int:
    if isinstance(budget, bool):
        raise ValueError(f"budget must be an integer >= 1, got {budget!r}")
    try:
        value = operator.index(budget)
    except TypeError:
        raise ValueError(f"budget must be an integer >= 1, got {budget!r}") from None
    if value < 1:
        raise ValueError(f"budget must be >= 1, got {value}")
    return value


def _inputs(states, costs, budget) -> tuple[np.ndarray, np.ndarray, int]:
    X = finite_rows("states", states, ndim=2)
    return X, costs_array(costs, X.shape[0]), _check_budget(budget)


def cost_order(costs: np.ndarray) -> np.ndarray:
    """Sample indices by cost, ties by index (the order Algorithm 2 inserts the samples in), shape (n,)."""
    return np.argsort(costs, kind="stable")


def _top(radii: np.ndarray, budget: int) -> np.ndarray:
    """Ranks (positions in cost order) of the ``budget`` largest radii, by radius then rank, O(n + b log b)."""
    n = radii.size
    if budget >= n:
        return np.argsort(-radii, kind="stable")
    threshold = -np.partition(-radii, budget - 1)[budget - 1]  # the budget-th largest radius
    above = np.flatnonzero(radii > threshold)
    tied = np.flatnonzero(radii == threshold)[: budget - above.size]  # ranks ascending
    chosen = np.concatenate([above, tied])
    return chosen[np.lexsort((chosen, -radii[chosen]))]


# ------------------------------------------------------------------------------------------------ naive

def anms_naive(states, costs, budget: int) -> np.ndarray:
    """ANMS filtering exactly as Algorithm 2 writes it, O(n² d).

    Sort the samples by cost; the first gets radius ∞; every next one the distance to the nearest sample
    already in the result list; sort the list by radius (stably) and return the first ``budget`` entries.
    Ties as in the module docstring.

    Parameters
    ----------
    states : array_like, shape (n, d)
        Sample states (the raw state space).
    costs : array_like, shape (n,)
        Sample costs ≥ 0.
    budget : int
        Number of samples to keep, ≥ 1.

    Returns
    -------
    ndarray of int, shape (min(budget, n),)
        Indices into ``states``, in selection order (largest radius first); empty for n = 0.

    Raises
    ------
    ValueError
        If a state or cost is NaN or infinite, a cost is negative (naming the sample) or ``budget < 1``.
    """
    X, c, budget = _inputs(states, costs, budget)
    order = cost_order(c)
    P = X[order]
    radii = np.full(P.shape[0], np.inf)
    for i in range(1, P.shape[0]):
        radii[i] = euclidean(P[:i], P[i]).min()
    return order[np.argsort(-radii, kind="stable")[:budget]]


# ------------------------------------------------------------------------------------------------- fast

def _brute_leaves(P: np.ndarray, radii: np.ndarray, queries: np.ndarray) -> None:
    """In place: radii[q] ← min(radii[q], distance to the earlier ranks of q's aligned block of LEAF)."""
    offsets = np.arange(LEAF)
    for start in range(0, queries.size, _CHUNK):
        q = queries[start: start + _CHUNK]
        candidates = (q - q % LEAF)[:, None] + offsets  # (m, LEAF)
        valid = candidates < q[:, None]
        dist = euclidean(P[np.minimum(candidates, P.shape[0] - 1)], P[q][:, None, :])
        dist[~valid] = np.inf
        radii[q] = np.minimum(radii[q], dist.min(axis=1))


def _ranked_radii(P: np.ndarray, threshold: float = -np.inf, head: np.ndarray | None = None) -> np.ndarray:
    """Radii of points already in cost order, P (n, d): ``r[i] = min_{j<i} ‖P[i] - P[j]‖``, ``r[0] = ∞``.

    Divide and conquer over ranks: for every aligned block of ranks split in halves, one k-d tree on the
    left half answers a batched nearest-neighbour query for the right half (O(n log² n)); blocks of
    ``LEAF`` ranks are searched by brute force. ``head``, if given, holds the exact radii of the first
    ``head.size`` ranks, which are then not searched again. A rank whose running upper bound falls below
    ``threshold`` is dropped: its returned value is then only an upper bound, known to be < ``threshold``.
    """
    n = P.shape[0]
    radii = np.full(n, np.inf)
    exact = 0 if head is None else head.size
    if head is not None:
        radii[:exact] = head
    alive = np.arange(n) >= exact
    alive[0] = False
    if n <= 1:
        return radii
    half = 1 << ((n - 1).bit_length() - 1)  # the largest power of two < n
    while half >= LEAF:
        for lo in range(0, n - half, 2 * half):
            mid, hi = lo + half, min(lo + 2 * half, n)
            q = mid + np.flatnonzero(alive[mid:hi])
            if q.size == 0:
                continue
            tree = cKDTree(P[lo:mid], balanced_tree=False, compact_nodes=False)
            dist, j = tree.query(P[q], k=1, distance_upper_bound=float(radii[q].max()))
            better = dist < radii[q]
            q, j = q[better], lo + j[better]
            radii[q] = euclidean(P[q], P[j])
            if q.size and threshold > -np.inf:
                alive[q] = radii[q] >= threshold
        half //= 2
    _brute_leaves(P, radii, np.flatnonzero(alive))
    return radii


def anms_radii(states, costs) -> np.ndarray:
    """Every sample's ANMS radius (Algorithm 2), in sample order, shape (n,); O(n log² n) expected.

    Parameters
    ----------
    states : array_like, shape (n, d)
    costs : array_like, shape (n,)

    Returns
    -------
    ndarray, shape (n,)
        Distance to the nearest sample earlier in cost order; ∞ for the first one (empty for n = 0).
    """
    X, c, _ = _inputs(states, costs, 1)
    if X.shape[0] == 0:
        return np.empty(0)
    order = cost_order(c)
    radii = np.empty(X.shape[0])
    radii[order] = _ranked_radii(X[order])
    return radii


def anms(states, costs, budget: int) -> np.ndarray:
    """ANMS filtering (Algorithm 2), sub-quadratic: the same samples, in the same order, as :func:`anms_naive`.

    The nearest lower-cost sample of every sample is found by divide and conquer over the cost order with
    batched SciPy k-d tree queries. Only the ``budget`` largest radii matter, so the radii of the
    ``max(PREFIX_PER_BUDGET * budget, PREFIX_MIN)`` lowest-cost samples are computed first; their
    ``budget``-th largest, τ, is a lower bound on the overall ``budget``-th largest radius, and a sample
    whose radius is already known to be < τ (it has a lower-cost sample closer than τ) is not searched
    further.

    Parameters
    ----------
    states : array_like, shape (n, d)
        Sample states (the raw state space).
    costs : array_like, shape (n,)
        Sample costs ≥ 0.
    budget : int
        Number of samples to keep, ≥ 1.

    Returns
    -------
    ndarray of int, shape (min(budget, n),)
        Indices into ``states``, in selection order (largest radius first; ties as in the module docstring);
        empty for n = 0, as from :func:`anms_naive`.

    Raises
    ------
    ValueError
        If a state or cost is NaN or infinite, a cost is negative (naming the sample) or ``budget < 1``.
    """
    X, c, budget = _inputs(states, costs, budget)
    n = X.shape[0]
    if n == 0:
        return np.empty(0, dtype=np.intp)
    order = cost_order(c)
    P = X[order]
    prefix = max(PREFIX_PER_BUDGET * budget, PREFIX_MIN)
    if prefix >= n:
        radii = _ranked_radii(P)
    else:
        head = _ranked_radii(P[:prefix])
        threshold = -np.partition(-head, budget - 1)[budget - 1]
        radii = _ranked_radii(P, threshold=threshold, head=head)
    return order[_top(radii, budget)]
