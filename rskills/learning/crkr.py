"""Cost-regularized Kernel Regression, CrKR (Section II.C, Algorithm 1), with O(n²) sample updates.

For states S (n, d), outputs Γ (n, G) and costs c (n,), with ``C = diag(c)``:

* mean ``γ̄(s) = k(s)ᵀ (K + λC)⁻¹ Γ``;
* variance ``σ²(s) = k(s, s) - k(s)ᵀ (K + λC)⁻¹ k(s)`` (Algorithm 1, the default ``variance="thesis"``), or
  ``σ²(s) = k(s, s) + λ - k(s)ᵀ (K + λC)⁻¹ k(s)`` (Kober et al.'s form, ``variance="kober"``).

``K + λC + jitter I = L Lᵀ`` is kept as a Cholesky factor that grows by one row per :meth:`CrKR.add` and
loses one row and column per :meth:`CrKR.remove`, each O(n²); the factor is stored packed, row after row,
in a buffer that grows geometrically, so that appending a row copies nothing and the triangular solves
(BLAS ``dtpsv``) read it in place.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Sequence

import numpy as np
from scipy.linalg import blas, solve_triangular
from scipy.stats import truncnorm

from rskills.learning._validation import (
    costs_array,
    finite_rows,
    finite_vector,
    jittered_cholesky,
    non_negative,
    positive,
    uncertainty,
)
from rskills.learning.kernels import Kernel

VARIANCES = ("thesis", "kober")
_MIN_CAPACITY = 16
_DENSE_SOLVE_COLUMNS = 4
"""Right-hand sides above which a triangular solve unpacks the factor (cached) instead of looping dtpsv."""


def _rank_one_update(U: np.ndarray, x: np.ndarray) -> None:
    """In place, ``U ← U'`` with ``U'ᵀ U' = Uᵀ U + x xᵀ`` for upper triangular U (..., m, m); O(m²) each.

    The standard rank-one Cholesky update (Golub & Van Loan, *Matrix Computations*, §6.5.4): one Givens-like
    rotation per row zeroes ``x`` (..., m) against the diagonal. Leading dimensions are a batch of independent
    updates (one per factor), done in the same loop: each entry gets the same floating-point operations as in
    an update of its own. ``x`` is overwritten. U's diagonal must be > 0.
    """
    m = x.shape[-1]
    for k in range(m):
        ukk, xk = U[..., k, k], x[..., k]
        r = np.array([math.hypot(a, b) for a, b in zip(ukk.ravel().tolist(), xk.ravel().tolist())]).reshape(ukk.shape)
        c, s = (r / ukk)[..., None], (xk / ukk)[..., None]
        U[..., k, k] = r
        if k + 1 < m:
            row, rest = U[..., k, k + 1:], x[..., k + 1:]
            row += s * rest
            row /= c
            rest *= c
            rest -= s * row


class _PackedCholesky:
    """Lower triangular L (n, n) stored row after row (row-major packed) in a growable 1-D buffer.

    Row-major packed lower L is column-major packed upper Lᵀ, the layout BLAS ``dtpsv`` reads; so
    ``L x = b`` is ``dtpsv(uplo="U", trans="T")`` on the buffer, without a copy. A dense copy of L is kept
    from a refactorisation or deletion, or made when a solve needs it, until the next :meth:`append`; whether
    it is kept decides which BLAS routine a solve uses, so the rule is part of the factor's numerics.
    """

    def __init__(self, jitter: float) -> None:
        self.jitter = jitter
        self.n = 0
        self._buffer = np.empty(0)
        self._dense: np.ndarray | None = None
        self._spare = np.empty(0)  # memory for the next dense copy (reused: no fresh pages per deletion)

    @property
    def packed(self) -> np.ndarray:
        return self._buffer[: self.n * (self.n + 1) // 2]

    def _reserve(self, rows: int) -> None:
        need = rows * (rows + 1) // 2
        if self._buffer.size < need:
            capacity = max(rows, _MIN_CAPACITY, 2 * int(math.isqrt(2 * self._buffer.size)))
            grown = np.empty(capacity * (capacity + 1) // 2)
            grown[: self.packed.size] = self.packed
            self._buffer = grown

    def set_dense(self, L: np.ndarray) -> None:
        """Replace the factor by the lower triangle of ``L`` (n, n)."""
        n = L.shape[0]
        self._reserve(n)
        self.n = n
        self._release()
        self._dense = np.tril(L)
        self._buffer[: n * (n + 1) // 2] = self._dense[_lower(n)]

    def dense(self) -> np.ndarray:
        """L as a dense (n, n) array (cached until the factor changes)."""
        if self._dense is None:
            dense = self._take(self.n)
            dense[...] = 0.0
            dense[_lower(self.n)] = self.packed
            self._dense = dense
        return self._dense

    def _take(self, n: int) -> np.ndarray:
        """A C-contiguous (n, n) array on the spare memory (never the dense copy's), for a new dense copy."""
        spare = self._spare if self._spare.size >= n * n else np.empty((n + _MIN_CAPACITY) ** 2)
        self._spare = np.empty(0)
        return spare[: n * n].reshape(n, n)

    def _release(self) -> None:
        """Drop the dense copy, keeping its memory as the spare."""
        if self._dense is not None:
            self._spare, self._dense = _base(self._dense), None

    def solve(self, b: np.ndarray) -> np.ndarray:
        """``L⁻¹ b`` for b (n,) or (n, m)."""
        if self.n == 0:
            return np.array(b, dtype=float)
        if b.ndim == 1:
            return blas.dtpsv(self.n, self.packed, b, lower=0, trans=1)
        if b.shape[1] <= _DENSE_SOLVE_COLUMNS and self._dense is None:
            if b.shape[1] == 1:
                return blas.dtpsv(self.n, self.packed, b[:, 0], lower=0, trans=1)[:, None]
            return np.stack([blas.dtpsv(self.n, self.packed, column, lower=0, trans=1) for column in b.T], axis=1)
        return solve_triangular(self.dense(), b, lower=True, check_finite=False)

    def append(self, row: np.ndarray, diagonal: float) -> None:
        """Add the row ``[row, diagonal]`` (n + 1 entries) at the bottom of L."""
        self._reserve(self.n + 1)
        start = self.n * (self.n + 1) // 2
        self._buffer[start: start + self.n] = row
        self._buffer[start + self.n] = diagonal
        self.n += 1
        self._release()


def _base(array: np.ndarray) -> np.ndarray:
    """The 1-D memory a view was made from (the array itself if it owns its memory)."""
    while array.base is not None:
        array = array.base
    return array.reshape(-1)


def _lower(n: int) -> np.ndarray:
    """Boolean mask (n, n) of the lower triangle, diagonal included, row-major order = the packed order."""
    return np.tri(n, dtype=bool)


def _delete(factors: Sequence[_PackedCholesky], i: int, work: list[np.ndarray] | None = None) -> None:
    """Remove row and column i of every ``A = L Lᵀ`` of ``factors`` (all n × n), in O(n²) each.

    With ``L = [[L11, 0, 0], [l21ᵀ, l22, 0], [L31, l32, L33]]`` (row/column i in the middle), the matrix
    without row and column i is factored by ``[[L11, 0], [L31, L33']]`` where
    ``L33' L33'ᵀ = L33 L33ᵀ + l32 l32ᵀ``: a rank-one update of the trailing block, done for all factors in one
    batched loop. The packed rows above i are kept; the last row is simply dropped. ``work``, a one-element
    list, holds memory for the trailing blocks that later deletions reuse.
    """
    n = factors[0].n
    if i == n - 1:
        for factor in factors:
            factor.n -= 1
            if factor._dense is not None:
                factor._dense = factor._dense[:-1, :-1]
        return
    dense = [factor.dense() for factor in factors]
    m, work = n - 1 - i, [np.empty(0)] if work is None else work
    if work[0].size < len(factors) * m * m:
        work[0] = np.empty(len(factors) * m * m)
    trailing = work[0][: len(factors) * m * m].reshape(len(factors), m, m)
    for block, L in zip(trailing, dense):
        block[...] = L[i + 1:, i + 1:].T  # the upper factor of the trailing block
    _rank_one_update(trailing, np.stack([L[i + 1:, i] for L in dense]))
    start, lower = i * (i + 1) // 2, _lower(n - 1)[i:]
    for factor, L, block in zip(factors, dense, trailing):
        kept = factor._take(n - 1)
        kept[:i, :i] = L[:i, :i]
        kept[:i, i:] = 0.0
        kept[i:, :i] = L[i + 1:, :i]
        kept[i:, i:] = block.T
        factor.n, factor._spare, factor._dense = n - 1, _base(L), kept
        factor._buffer[start: (n - 1) * n // 2] = kept[i:][lower]


class CrKR:
    """Cost-regularized Kernel Regression (Section II.C, Algorithm 1): state s → outputs γ, explored by cost.

    Parameters
    ----------
    kernels : Kernel or sequence of Kernel
        One kernel shared by every output (one factorisation, one triangular solve per state for all
        outputs), or one kernel per output, as in the thesis's code (then G = ``len(kernels)``).
    lam : float
        λ > 0, the exploration/exploitation trade-off that scales the costs (Algorithm 1). λ = 0 is refused:
        the costs would drop out of ``K + λC``, leaving a noise-free kernel interpolation that only the jitter
        keeps factorisable, and no longer cost-regularised.
    variance : {"thesis", "kober"}
        ``"thesis"``: ``σ² = k(s,s) - kᵀ(K + λC)⁻¹k`` as in Algorithm 1; ``"kober"`` adds ``+λ``.
    bounds : array_like, shape (G, 2), optional
        Per-output ``[low, high]`` used by :meth:`sample` to truncate the exploration (±inf allowed);
        None samples untruncated.
    jitter : float
        Added to the diagonal of ``K + λC`` for stability (e.g. duplicate states with zero cost); raised ×10
        (to a cap) if a factorisation fails, after which ``add`` keeps the raised value until the next ``fit``.
    n_outputs : int, optional
        G, when neither the kernels nor ``bounds`` give it and the prior is wanted before any sample.

    Raises
    ------
    ValueError
        Naming the argument: a ``lam`` that is not finite and > 0, a negative ``jitter``, an unknown
        ``variance``, or inconsistent numbers of outputs.
    """

    def __init__(self, kernels: Kernel | Sequence[Kernel], lam: float = 0.01, variance: str = "thesis",
                 bounds=None, jitter: float = 1e-10, n_outputs: int | None = None) -> None:
        if isinstance(kernels, Kernel):
            self.kernels: tuple[Kernel, ...] = (kernels,)
            self.shared = True
        else:
            self.kernels = tuple(kernels)
            self.shared = False
            if not self.kernels:
                raise ValueError("kernels must be a Kernel or a non-empty sequence of Kernels")
            for g, kernel in enumerate(self.kernels):
                if not isinstance(kernel, Kernel):
                    raise TypeError(f"kernels[{g}] must be a Kernel, got {type(kernel).__name__}")
        if variance not in VARIANCES:
            raise ValueError(f"variance must be one of {VARIANCES}, got {variance!r}")
        self.lam = positive("lam", lam)
        self.variance = variance
        self.jitter = non_negative("jitter", jitter)
        sizes = {} if self.shared else {"one kernel per output": len(self.kernels)}
        if n_outputs is not None:
            sizes["n_outputs"] = operator.index(n_outputs)
        self.bounds = None if bounds is None else self._bounds(bounds)
        if self.bounds is not None:
            sizes["bounds"] = self.bounds.shape[0]
        if len(set(sizes.values())) > 1:
            raise ValueError(f"inconsistent numbers of outputs: {sizes}")
        self._G: int | None = next(iter(sizes.values()), None)
        if self._G is not None and self._G < 1:
            raise ValueError(f"the number of outputs must be >= 1, got {self._G}")
        dims = {kernel.input_dim for kernel in self.kernels} - {None}
        if len(dims) > 1:
            raise ValueError(f"the kernels have different input dimensions: {sorted(dims)}")
        self._d: int | None = dims.pop() if dims else None
        self._n = 0
        self._S = np.empty((0, 0))
        self._Gamma = np.empty((0, 0))
        self._c = np.empty(0)
        self._B = np.empty((0, 0))  # L⁻¹ Γ, one block of columns per factor
        self._scaled = [np.empty((0, 0)) for _ in self.kernels]  # the states in each kernel's scaled form
        self._factors = [_PackedCholesky(self.jitter) for _ in self.kernels]
        self._work = [np.empty(0)]  # memory reused by remove

    # ------------------------------------------------------------------------------------------ checks

    @staticmethod
    def _bounds(bounds) -> np.ndarray:
        array = np.array(bounds, dtype=float)
        if array.ndim != 2 or array.shape[1] != 2:
            raise ValueError(f"bounds must have shape (G, 2), got {array.shape}")
        bad = np.flatnonzero(np.isnan(array).any(axis=1) | ~(array[:, 0] < array[:, 1]))
        if bad.size:
            raise ValueError(f"bounds of output {bad[0]} must satisfy low < high, got {array[bad[0]]}")
        array.flags.writeable = False
        return array

    def _check_dims(self, d: int, G: int | None) -> None:
        if d < 1 or (G is not None and G < 1):
            raise ValueError(f"states and outputs need at least one column, got d={d}, G={G}")
        if self._d is not None and d != self._d:
            raise ValueError(f"states must have {self._d} columns, got {d}")
        if G is not None and self._G is not None and G != self._G:
            raise ValueError(f"outputs must have {self._G} columns (one per output), got {G}")

    def _columns(self, g: int) -> slice:
        """The output columns served by factor g."""
        return slice(None) if self.shared else slice(g, g + 1)

    def _allocate(self, capacity: int) -> None:
        capacity = max(capacity, _MIN_CAPACITY)
        n = self._n
        for name, shape in (("_S", (capacity, self._d)), ("_Gamma", (capacity, self._G)),
                            ("_B", (capacity, self._G)), ("_c", (capacity,))):
            grown = np.empty(shape)
            if n:
                grown[:n] = getattr(self, name)[:n]
            setattr(self, name, grown)
        for g, scaled in enumerate(self._scaled):
            grown = np.empty((capacity, self._d))
            if n:
                grown[:n] = scaled[:n]
            self._scaled[g] = grown

    # ---------------------------------------------------------------------------------------- training

    def fit(self, S, Gamma, costs) -> CrKR:
        """Replace the data by (S, Γ, c) and factor ``K + λC`` for each kernel (O(n³)).

        Parameters
        ----------
        S : array_like, shape (n, d)
            States.
        Gamma : array_like, shape (n, G)
            Outputs (meta-parameters) played in those states.
        costs : array_like, shape (n,)
            Costs ≥ 0 of those samples (eq. 8 for the table-tennis task).

        Returns
        -------
        CrKR
            ``self``.

        Raises
        ------
        ValueError
            If a shape is wrong, a state, output or cost is NaN or infinite, or a cost is negative (the first
            bad sample is named).
        """
        S = finite_rows("states S", S)
        Gamma = finite_rows("outputs Gamma", Gamma, n=S.shape[0])
        costs = costs_array(costs, S.shape[0])
        self._check_dims(S.shape[1], Gamma.shape[1])
        self._d, self._G = S.shape[1], Gamma.shape[1]
        self._n = 0
        self._allocate(S.shape[0])
        n = self._n = S.shape[0]
        self._S[:n], self._Gamma[:n], self._c[:n] = S, Gamma, costs
        for g in range(len(self.kernels)):
            self._scaled[g][:n] = self.kernels[g].scaled(S)
            self._factors[g] = _PackedCholesky(self.jitter)
            self._refactor(g)
        return self

    def retune(self, kernels: Sequence[Kernel] | None = None, lam: float | None = None) -> CrKR:
        """Replace the kernels (as many as before, same input dimension) and/or λ, and refactor ``K + λC`` of the
        current samples (O(n³) per kernel). Returns ``self``.

        Raises
        ------
        ValueError
            For a different number of kernels, another input dimension, or a ``lam`` not finite and > 0.
        """
        if kernels is not None:
            kernels = (kernels,) if isinstance(kernels, Kernel) else tuple(kernels)
            if len(kernels) != len(self.kernels) or not all(isinstance(k, Kernel) for k in kernels):
                raise ValueError(f"retune needs {len(self.kernels)} Kernel(s), as the CrKR has, got {len(kernels)}")
            dims = {kernel.input_dim for kernel in kernels} - {None}
            if dims and dims != {self._d} and self._d is not None:
                raise ValueError(f"the new kernels' input dimensions {sorted(dims)} differ from the states' {self._d}")
        lam = self.lam if lam is None else positive("lam", lam)
        self.kernels, self.lam = (self.kernels if kernels is None else kernels), lam
        for g in range(len(self.kernels)):
            self._factors[g] = _PackedCholesky(self.jitter)
            if self._n:
                self._scaled[g][: self._n] = self.kernels[g].scaled(self._S[: self._n])
                self._refactor(g)
        return self

    def _refactor(self, g: int, jitter: float | None = None) -> None:
        """Factor ``K_g + λC`` of the current data for kernel g from scratch; update its block of L⁻¹Γ."""
        n, factor, columns = self._n, self._factors[g], self._columns(g)
        K = self.kernels[g].cross(self._scaled[g][:n], self._scaled[g][:n])
        K[np.diag_indices(n)] += self.lam * self._c[:n]
        L, factor.jitter = jittered_cholesky(K, factor.jitter if jitter is None else jitter)
        factor.set_dense(L)
        self._B[:n, columns] = factor.solve(self._Gamma[:n, columns])

    def add(self, s, gamma, cost: float) -> CrKR:
        """Append one sample, extending each Cholesky factor of ``K + λC`` by one row in O(n²).

        For ``K' = [[K, k], [kᵀ, k(s,s) + λc]]`` the new row of L is ``[lᵀ, δ]`` with ``L l = k`` and
        ``δ² = k(s,s) + λc + jitter - lᵀl``; the new row of ``L⁻¹Γ`` is ``(γᵀ - lᵀ L⁻¹Γ) / δ``. If rounding
        makes δ² smaller than half its lower bound ``λc + jitter``, that factor is rebuilt with ten times
        the jitter instead.

        Parameters
        ----------
        s : array_like, shape (d,)
            State.
        gamma : array_like, shape (G,)
            Outputs played in state ``s``.
        cost : float
            Its cost, ≥ 0.

        Returns
        -------
        CrKR
            ``self``.
        """
        s = finite_vector("state s", s)
        gamma = finite_vector("output gamma", gamma)
        cost = float(cost)
        if not np.isfinite(cost) or cost < 0:
            raise ValueError(f"the cost of the new sample (index {self._n}) must be finite and >= 0, got {cost}")
        self._check_dims(s.size, gamma.size)
        if self._S.shape[0] == 0:  # first data
            self._d, self._G = s.size, gamma.size
            self._allocate(_MIN_CAPACITY)
        n = self._n
        if n + 1 > self._S.shape[0]:
            self._allocate(2 * self._S.shape[0])
        self._S[n], self._Gamma[n], self._c[n] = s, gamma, cost
        state = s[None, :]
        for g, (kernel, factor) in enumerate(zip(self.kernels, self._factors)):
            columns = self._columns(g)
            self._scaled[g][n] = kernel.scaled(state)[0]
            k = kernel.cross(self._scaled[g][:n], self._scaled[g][n: n + 1])[:, 0]
            l = factor.solve(k)  # noqa: E741
            floor = self.lam * cost + factor.jitter
            delta2 = kernel.diag(state)[0] + floor - l @ l
            if delta2 <= 0.5 * floor:
                self._n = n + 1
                self._refactor(g, jitter=max(10.0 * factor.jitter, 1e-12))
                self._n = n
                continue
            delta = math.sqrt(delta2)
            factor.append(l, delta)
            self._B[n, columns] = (gamma[columns] - l @ self._B[:n, columns]) / delta
        self._n = n + 1
        return self

    def remove(self, index: int) -> CrKR:
        """Delete one sample in O(n²): a rank-one update of the trailing block of each Cholesky factor.

        Deleting row and column i of ``K + λC = L Lᵀ`` leaves the leading block of L as it is and replaces
        the trailing block L33 by the factor of ``L33 L33ᵀ + l32 l32ᵀ`` (l32 = column i of L below the
        diagonal), a rank-one Cholesky update; ``L⁻¹Γ`` is then recomputed by one triangular solve.
        Removing the newest sample only drops the last row of L and of ``L⁻¹Γ``.

        Parameters
        ----------
        index : int
            Position of the sample in insertion order (negative counts from the end).

        Returns
        -------
        CrKR
            ``self``.

        Raises
        ------
        IndexError
            If there is no sample ``index``.
        """
        i = operator.index(index)
        n = self._n
        if not -n <= i < n:
            raise IndexError(f"sample index {index} is out of range for {n} samples")
        i %= n
        for data in (self._S, self._Gamma, self._c, *self._scaled):
            data[i: n - 1] = data[i + 1: n]
        self._n = n - 1
        _delete(self._factors, i, self._work)
        for g, factor in enumerate(self._factors):
            if i < n - 1:  # rows of L⁻¹Γ above i are unchanged, and all of them when the last sample goes
                columns = self._columns(g)
                self._B[: n - 1, columns] = factor.solve(self._Gamma[: n - 1, columns])
        return self

    # -------------------------------------------------------------------------------------- prediction

    def _states(self, S) -> tuple[np.ndarray, bool]:
        array = np.asarray(S, dtype=float)
        single = array.ndim == 1
        return finite_rows("states S", array[None, :] if single else array, cols=self._d), single

    def predict(self, S, return_std: bool = False, return_var: bool = False):
        """CrKR mean ``γ̄(s) = k(s)ᵀ(K + λC)⁻¹Γ`` and variance ``σ²(s)`` (Algorithm 1) at each state.

        With no samples this is the prior: mean 0, variance ``k(s, s)`` (``+ λ`` for ``"kober"``).

        Parameters
        ----------
        S : array_like, shape (m, d) or (d,)
            States (a 1-D array is one state).
        return_std : bool
            Also return the standard deviation σ(s) (scikit-learn's convention).
        return_var : bool
            Also return the variance σ²(s) instead (not with ``return_std``).

        Returns
        -------
        mean : ndarray, shape (m, G) or (G,)
        std or var : ndarray, shape (m, G) or (G,)
            Per output (equal across outputs with a shared kernel; the variance clipped at 0); only if asked for.
        """
        return_var = uncertainty(return_std, return_var)
        S, single = self._states(S)
        if self._G is None:
            raise ValueError("the number of outputs G is not known yet: pass n_outputs, bounds or one kernel "
                             "per output, or add a sample")
        m, n = S.shape[0], self._n
        mean = np.zeros((m, self._G))
        var = np.empty((m, self._G)) if return_var else None
        extra = self.lam if self.variance == "kober" else 0.0
        for g, (kernel, factor) in enumerate(zip(self.kernels, self._factors)):
            columns = self._columns(g)
            if n == 0:
                if return_var:
                    var[:, columns] = kernel.diag(S)[:, None] + extra
                continue
            V = factor.solve(kernel.cross(self._scaled[g][:n], kernel.scaled(S)))  # (n, m)
            mean[:, columns] = V.T @ self._B[:n, columns]
            if return_var:
                var[:, columns] = np.maximum(kernel.diag(S) - np.einsum("ij,ij->j", V, V), 0.0)[:, None] + extra
        if single:
            mean = mean[0]
            var = None if var is None else var[0]
        if not return_var:
            return mean
        return (mean, np.sqrt(var)) if return_std else (mean, var)

    def sample(self, S, rng: np.random.Generator, bounds=None) -> np.ndarray:
        """Exploration (Algorithm 1): each output drawn independently from ``N(γ̄(s), σ²(s))``, truncated to
        ``bounds`` if given (``scipy.stats.truncnorm``).

        An output with zero variance is its mean, clipped to the bounds.

        Parameters
        ----------
        S : array_like, shape (d,) or (m, d)
            State(s).
        rng : numpy.random.Generator
            Source of randomness.
        bounds : array_like, shape (G, 2), optional
            Bounds for this draw instead of the model's own (e.g. narrower for this state).

        Returns
        -------
        ndarray, shape (G,) or (m, G)
        """
        if not isinstance(rng, np.random.Generator):
            raise ValueError(f"rng must be a numpy.random.Generator, got {type(rng).__name__}")
        bounds = self.bounds if bounds is None else self._bounds(bounds)
        mean, var = self.predict(S, return_var=True)
        std = np.sqrt(var)
        if bounds is None:
            return mean + std * rng.standard_normal(mean.shape)
        if bounds.shape[0] != mean.shape[-1]:
            raise ValueError(f"bounds must have one row per output ({mean.shape[-1]}), got {bounds.shape[0]}")
        low, high = bounds[:, 0], bounds[:, 1]
        moving = std > 0
        scale = np.where(moving, std, 1.0)
        draw = truncnorm.rvs((low - mean) / scale, (high - mean) / scale, loc=mean, scale=scale,
                             size=mean.shape, random_state=rng)
        return np.where(moving, np.clip(draw, low, high), np.clip(mean, low, high))

    # -------------------------------------------------------------------------------------------- data

    def _view(self, data: np.ndarray) -> np.ndarray:
        view = data[: self._n]
        view.flags.writeable = False
        return view

    @property
    def n_samples(self) -> int:
        """Number n of samples kept."""
        return self._n

    @property
    def n_outputs(self) -> int | None:
        """Number G of outputs (None until known)."""
        return self._G

    @property
    def input_dim(self) -> int | None:
        """State dimension d (None until known)."""
        return self._d

    @property
    def states(self) -> np.ndarray:
        """Read-only view of the states, (n, d), in insertion order."""
        return self._view(self._S) if self._n else np.empty((0, self._d or 0))

    @property
    def outputs(self) -> np.ndarray:
        """Read-only view of the outputs Γ, (n, G), in insertion order."""
        return self._view(self._Gamma) if self._n else np.empty((0, self._G or 0))

    @property
    def costs(self) -> np.ndarray:
        """Read-only view of the costs c, (n,), in insertion order."""
        return self._view(self._c)
