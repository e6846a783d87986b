"""The striker's policy: CrKR from the ball's state (6,) to the 13-D hitting goal, within the output bounds.

:class:`Policy` wraps a learner (:class:`rskills.learning.CrKR` or :class:`rskills.learning.SparseCrKR`):
:meth:`Policy.explore` draws γ from CrKR (truncated to the bounds), :meth:`Policy.act` plays the mean clipped to
the bounds (the mean of zero-mean kernel regression can leave them), :meth:`Policy.learn` adds a sample. With an
``arrival_window``, both keep ``t_hit`` within that window of the ball's predicted arrival at the hitting plane
(:mod:`rskills.skill.arrival`). Between epochs the loop may change CrKR's λ (:meth:`Policy.set_lam`) and refit its
kernels' length-scales by marginal likelihood on the samples it regresses on (:meth:`Policy.fit_lengthscales`).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from rskills.learning import SEARD, CrKR, SparseCrKR
from rskills.learning.gp import fit_lengthscales
from rskills.learning.kernels import thesis_table_tennis_kernels
from rskills.learning.sparsification import SCHEMES
from rskills.sim.thrower import LAUNCH_HIGH, LAUNCH_LOW
from rskills.skill.arrival import arrival_bounds

KERNELS = ("thesis", "launch")
"""The kernel choices (:func:`kernels`)."""
SPARSIFICATIONS = ("none", *SCHEMES)
"""``"none"`` or one of :data:`rskills.learning.sparsification.SCHEMES`."""


def kernels(kind: str):
    """The CrKR kernels: "thesis" (the thesis code's 13 SE-ARD) or "launch" (one shared SE-ARD on the launch box).

    Raises
    ------
    ValueError
        For another ``kind``.
    """
    if kind == "thesis":
        return thesis_table_tennis_kernels()
    if kind == "launch":
        ranges = LAUNCH_HIGH - LAUNCH_LOW
        return SEARD(1.0, np.where(ranges > 0, ranges, 1.0))
    raise ValueError(f"kernel must be one of {list(KERNELS)}, got {kind!r}")


class Policy:
    """CrKR within output bounds (module docstring).

    Parameters
    ----------
    learner : CrKR or SparseCrKR
        Unfitted or fitted; its own ``bounds`` truncate its samples.
    bounds : (G, 2) array
        Lower and upper bound of every output.
    arrival_window : float
        [s]; > 0 bounds ``t_hit`` to the ball's predicted arrival ± this (:func:`arrival_bounds`); 0: not.
    """

    def __init__(self, learner, bounds: np.ndarray, arrival_window: float = 0.0) -> None:
        if not arrival_window >= 0:
            raise ValueError(f"arrival_window must be >= 0 s (0: t_hit within the output bounds only), got "
                             f"{arrival_window}")
        self.learner = learner
        self.bounds = np.asarray(bounds, dtype=float)
        self.arrival_window = float(arrival_window)

    @classmethod
    def crkr(cls, bounds: np.ndarray, *, kernel: str = "thesis", lam: float = 0.01, variance: str = "thesis",
             sparsification: str = "anms", budget: int = 500, arrival_window: float = 0.0) -> Policy:
        """CrKR (Algorithm 1) on ``bounds`` with :func:`kernels` ``kernel``, sparsified (Algorithm 2) unless
        ``sparsification`` is "none"."""
        crkr = CrKR(kernels(kernel), lam=lam, variance=variance, bounds=bounds)
        learner = crkr if sparsification == "none" else SparseCrKR(crkr, budget, sparsification)
        return cls(learner, bounds, arrival_window)

    @classmethod
    def from_config(cls, experiment: Mapping, learner: Mapping, bounds: np.ndarray) -> Policy:
        """:meth:`crkr` as a run's ``experiment`` and ``learner`` config sections ask (a composed config or the one
        a log holds; a log from before ``arrival_window`` existed has none)."""
        return cls.crkr(bounds, kernel=experiment["kernel"], lam=learner["lam"], variance=learner["variance"],
                        sparsification=learner["sparsification"], budget=learner["budget"],
                        arrival_window=experiment.get("arrival_window", 0.0))

    def bounds_at(self, state, decision_time: float = 0.0) -> np.ndarray:
        """The output bounds (G, 2) for ``state`` decided at ``decision_time`` [s since the launch]."""
        if self.arrival_window > 0:
            return arrival_bounds(self.bounds, state, decision_time, self.arrival_window)
        return self.bounds

    def fit(self, states, goals, costs) -> Policy:
        """Fit the learner to ``states`` (n, d), ``goals`` (n, G), ``costs`` (n,). Returns self."""
        self.learner.fit(np.array(states), np.array(goals), np.array(costs))
        return self

    def learn(self, state, goal, cost: float) -> None:
        """Add one sample."""
        self.learner.add(state, goal, cost)

    def act(self, state, decision_time: float = 0.0) -> np.ndarray:
        """The mean goal for ``state``, clipped to the bounds (:meth:`bounds_at`), (G,)."""
        bounds = self.bounds_at(state, decision_time)
        return np.clip(self.learner.predict(state), bounds[:, 0], bounds[:, 1])

    def explore(self, state, rng: np.random.Generator, decision_time: float = 0.0) -> np.ndarray:
        """A goal drawn from CrKR's predictive distribution at ``state`` (truncated to the bounds,
        :meth:`bounds_at`), (G,)."""
        if self.arrival_window > 0:
            return self.learner.sample(state, rng, self.bounds_at(state, decision_time))
        return self.learner.sample(state, rng)

    @property
    def regressor(self) -> CrKR:
        """The CrKR that regresses (a sparse learner's inner one)."""
        return getattr(self.learner, "crkr", self.learner)

    def set_lam(self, lam: float) -> None:
        """CrKR's λ (refactored on the current samples)."""
        self.learner.retune(lam=lam)

    @property
    def lengthscales(self) -> list[list[float]]:
        """Every kernel's length-scales (one list per kernel, in input units)."""
        return [[float(v) for v in kernel.lengthscales] for kernel in self.regressor.kernels]

    def set_lengthscales(self, lengthscales) -> None:
        """Replace every kernel's length-scales (a sequence of (d,) per kernel), keeping its variance."""
        kernels = [SEARD(kernel.variance, scales) for kernel, scales in zip(self.regressor.kernels, lengthscales,
                                                                             strict=True)]
        self.learner.retune(kernels=kernels)

    def fit_lengthscales(self, max_samples: int) -> None:
        """Refit every kernel's length-scales by marginal likelihood (eq. 6–7, :func:`fit_lengthscales`) on at most
        ``max_samples`` of the samples CrKR regresses on (evenly spaced in their order), each kernel on its own
        output (a shared kernel on all of them), its variance kept; then refactor CrKR."""
        if max_samples < 2:
            raise ValueError(f"max_samples must be >= 2, got {max_samples}")
        crkr = self.regressor
        n = crkr.n_samples
        if n < 2:
            return
        chosen = np.unique(np.linspace(0, n - 1, min(n, max_samples)).round().astype(int))
        states, outputs = crkr.states[chosen], crkr.outputs[chosen]
        if crkr.shared:
            kernels = [fit_lengthscales(crkr.kernels[0], states, outputs)]
        else:
            kernels = [fit_lengthscales(kernel, states, outputs[:, g]) for g, kernel in enumerate(crkr.kernels)]
        self.learner.retune(kernels=kernels)

    @property
    def samples(self) -> int:
        """Samples collected (all of them, also those a sparse learner does not regress on)."""
        learner = self.learner
        return learner.n_collected if hasattr(learner, "n_collected") else learner.n_samples

    @property
    def regressed_on(self) -> int:
        """Samples the learner regresses on."""
        subset = getattr(self.learner, "subset", None)
        return self.learner.n_samples if subset is None else len(subset)
