"""CrKR on a subset of its samples (Section II.E–F): every sample is kept, a budget of them is regressed on.

Schemes (``SparseCrKR(crkr, budget, scheme)``):

* ``"anms"`` — the thesis's choice: the ANMS subset (Algorithm 2), kept up to date by
  :class:`~rskills.learning.anms.IncrementalANMS`; its entered/left changes are applied to the inner CrKR with
  ``add``/``remove`` (O(n²) each) instead of refitting.
* ``"first"`` — the fixed-budget baseline: the first ``budget`` samples; later ones are stored only.
* ``"nguyen-tuong"`` — Nguyen-Tuong & Peters' independence-measure dictionary with the thesis's cost decay
  (:class:`~rskills.learning.budget.IndependenceBudget`).

The ANMS functions live in :mod:`rskills.learning.anms` and are re-exported here.
"""

from __future__ import annotations

import math

import numpy as np

from rskills.learning._validation import costs_array, finite_rows, finite_vector
from rskills.learning.anms import _check_budget, anms, anms_naive, anms_radii
from rskills.learning.anms_incremental import IncrementalANMS
from rskills.learning.budget import IndependenceBudget
from rskills.learning.crkr import CrKR
from rskills.learning.kernels import Kernel

SCHEMES = ("anms", "first", "nguyen-tuong")

__all__ = ["SCHEMES", "IncrementalANMS", "IndependenceBudget", "SparseCrKR", "anms", "anms_naive",
           "anms_radii"]


class _First:
    """The first ``budget`` samples (the fixed-budget baseline)."""

    def __init__(self, budget: int) -> None:
        self.budget = budget
        self._n = 0

    def add(self, state, cost) -> tuple[list[int], list[int]]:
        i, self._n = self._n, self._n + 1
        return ([i], []) if i < self.budget else ([], [])


class SparseCrKR:
    """CrKR (Algorithm 1) that keeps every sample but regresses on at most ``budget`` of them.

    Parameters
    ----------
    crkr : CrKR
        The inner regressor (its kernels, λ, variance, bounds); its current data are discarded.
    budget : int
        Maximum number of samples regressed on, ≥ 1 (the thesis: 500).
    scheme : {"anms", "first", "nguyen-tuong"}
        How the subset is chosen (module docstring).
    threshold : float
        ``"nguyen-tuong"`` only: minimum relative independence ``δ(x) / k(x, x)`` for a sample to enter.
    kernel : Kernel, optional
        ``"nguyen-tuong"`` only: the kernel of δ; default the inner CrKR's first kernel.
    """

    def __init__(self, crkr: CrKR, budget: int, scheme: str = "anms", *, threshold: float = 0.01,
                 kernel: Kernel | None = None) -> None:
        if not isinstance(crkr, CrKR):
            raise TypeError(f"crkr must be a CrKR, got {type(crkr).__name__}")
        if scheme not in SCHEMES:
            raise ValueError(f"scheme must be one of {SCHEMES}, got {scheme!r}")
        self.crkr = crkr
        self.budget = _check_budget(budget)
        self.scheme = scheme
        self.threshold = threshold
        self.kernel = crkr.kernels[0] if kernel is None else kernel
        self._reset()

    def _reset(self) -> None:
        if self.scheme == "anms":
            self._selector = IncrementalANMS(self.budget)
        elif self.scheme == "first":
            self._selector = _First(self.budget)
        else:
            self._selector = IndependenceBudget(self.kernel, self.budget, self.threshold, self.crkr.jitter)
        self._n = 0
        self._S = np.empty((0, 0))
        self._Gamma = np.empty((0, 0))
        self._c = np.empty(0)
        self._inner: list[int] = []  # sample index of each inner CrKR row, in the inner order
        if self.crkr.n_samples:  # discard the inner CrKR's data
            self.crkr.fit(np.empty((0, self.crkr.input_dim)), np.empty((0, self.crkr.n_outputs)), np.empty(0))

    # ------------------------------------------------------------------------------------ training

    def fit(self, S, Gamma, costs) -> SparseCrKR:
        """Replace the data by (S (n, d), Γ (n, G), c (n,)): the scheme sees them in order, the inner CrKR is
        fitted once on the resulting subset. Returns ``self``.

        Raises
        ------
        ValueError
            If a shape is wrong, a value is NaN or infinite or a cost negative (naming the sample).
        """
        S = finite_rows("states S", S)
        Gamma = finite_rows("outputs Gamma", Gamma, n=S.shape[0])
        costs = costs_array(costs, S.shape[0])
        self._reset()
        self._store_all(S, Gamma, costs)
        members: set[int] = set()
        for i in range(S.shape[0]):
            entered, left = self._selector.add(S[i], costs[i])
            members.difference_update(left)
            members.update(entered)
        self._inner = sorted(members)
        self.crkr.fit(S[self._inner], Gamma[self._inner], costs[self._inner])
        return self

    def add(self, s, gamma, cost: float) -> SparseCrKR:
        """Store one sample (s (d,), γ (G,), cost ≥ 0) and update the subset and the inner CrKR. Returns self.

        Raises
        ------
        ValueError
            If a value is NaN or infinite, the cost negative, or a size differs from earlier samples.
        """
        i = self._n
        s = finite_vector(f"state of sample {i}", s, size=self._S.shape[1] if i else None)
        gamma = finite_vector(f"output of sample {i}", gamma, size=self._Gamma.shape[1] if i else None)
        cost = float(cost)
        if not math.isfinite(cost) or cost < 0:
            raise ValueError(f"the cost of sample {i} must be finite and >= 0, got {cost}")
        self._store_all(s[None, :], gamma[None, :], np.array([cost]))
        entered, left = self._selector.add(s, cost)
        for j in left:
            position = self._inner.index(j)
            self.crkr.remove(position)
            del self._inner[position]
        for j in entered:
            self.crkr.add(self._S[j], self._Gamma[j], self._c[j])
            self._inner.append(j)
        return self

    def retune(self, kernels=None, lam: float | None = None) -> SparseCrKR:
        """The inner CrKR's :meth:`CrKR.retune` (new kernels and/or λ, refactored on the subset). The subset is
        unchanged: ANMS and the first-N budget choose on states and costs only; the Nguyen-Tuong dictionary keeps
        its own kernel. Returns ``self``."""
        self.crkr.retune(kernels, lam)
        return self

    def _store_all(self, S: np.ndarray, Gamma: np.ndarray, costs: np.ndarray) -> None:
        n, m = self._n, S.shape[0]
        if n + m > self._S.shape[0]:
            capacity = max(64, 2 * self._S.shape[0], n + m)
            for name, cols in (("_S", S.shape[1]), ("_Gamma", Gamma.shape[1]), ("_c", None)):
                old = getattr(self, name)
                new = np.empty((capacity,) if cols is None else (capacity, cols))
                if n:
                    new[:n] = old[:n]
                setattr(self, name, new)
        self._S[n: n + m], self._Gamma[n: n + m], self._c[n: n + m] = S, Gamma, costs
        self._n = n + m

    # ---------------------------------------------------------------------------------- prediction

    def predict(self, S, return_std: bool = False, return_var: bool = False):
        """The inner CrKR's mean (and standard deviation or variance) at states S (m, d) or (d,); see
        :meth:`CrKR.predict`."""
        return self.crkr.predict(S, return_std=return_std, return_var=return_var)

    def sample(self, S, rng: np.random.Generator, bounds=None) -> np.ndarray:
        """Exploration by the inner CrKR (Algorithm 1); see :meth:`CrKR.sample`."""
        return self.crkr.sample(S, rng, bounds)

    # ----------------------------------------------------------------------------------------- data

    @property
    def n_collected(self) -> int:
        """Number of samples stored (all of them)."""
        return self._n

    @property
    def n_samples(self) -> int:
        """Number of samples regressed on (the inner CrKR's)."""
        return self.crkr.n_samples

    @property
    def subset(self) -> np.ndarray:
        """Indices (into the collected samples) regressed on, ascending, shape (≤ budget,)."""
        return np.sort(np.array(self._inner, dtype=np.intp))

    def _view(self, data: np.ndarray) -> np.ndarray:
        view = data[: self._n]
        view.flags.writeable = False
        return view

    @property
    def states(self) -> np.ndarray:
        """Every collected state, (n, d), read-only."""
        return self._view(self._S)

    @property
    def outputs(self) -> np.ndarray:
        """Every collected output, (n, G), read-only."""
        return self._view(self._Gamma)

    @property
    def costs(self) -> np.ndarray:
        """Every collected cost, (n,), read-only."""
        return self._view(self._c)
