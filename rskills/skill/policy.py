"""The striker's policy: CrKR from the ball's state (6,) to the 13-D hitting goal, within the output bounds.

:class:`Policy` wraps a learner (:class:`rskills.learning.CrKR` or :class:`rskills.learning.SparseCrKR`):
:meth:`Policy.explore` draws γ from CrKR (truncated to the bounds), :meth:`Policy.act` plays the mean clipped to
the bounds (the mean of zero-mean kernel regression can leave them), :meth:`Policy.learn` adds a sample. With an
``arrival_window``, both keep ``t_hit`` within that window of the ball's predicted arrival at the hitting plane
(:mod:`rskills.skill.arrival`). With ``features="arrival"``, CrKR regresses on the ball model's prediction of the
ball's arrival at the hitting plane rather than on the state (:mod:`rskills.skill.features`); every method still
takes the state. With a ``prior`` (:class:`rskills.skill.prior.ArrivalPrior`), CrKR learns the residual of the goal
from that prior mean, which the policy adds back (a departure from the thesis's zero prior mean). Between epochs
the loop may change CrKR's λ (:meth:`Policy.set_lam`) and refit its kernels' length-scales by marginal likelihood
on the samples it regresses on (:meth:`Policy.fit_lengthscales`).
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
from rskills.skill.features import FEATURES, arrival_features, arrival_kernels
from rskills.skill.prior import ArrivalPrior

KERNELS = ("thesis", "launch")
"""The kernel choices (:func:`kernels`)."""
SPARSIFICATIONS = ("none", *SCHEMES)
"""``"none"`` or one of :data:`rskills.learning.sparsification.SCHEMES`."""


def kernels(kind: str, features: str = "state"):
    """The CrKR kernels on ``features`` (:data:`FEATURES`): on the state, "thesis" (the thesis code's 13 SE-ARD) or
    "launch" (one shared SE-ARD on the launch box); on the arrival, :func:`arrival_kernels` ``kind``.

    Raises
    ------
    ValueError
        For another ``kind`` or ``features``.
    """
    if features not in FEATURES:
        raise ValueError(f"features must be one of {list(FEATURES)}, got {features!r}")
    if features == "arrival":
        return arrival_kernels(kind)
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
    features : {"state", "arrival"}
        What the learner regresses on (:data:`FEATURES`); its kernels must be for these inputs.
    prior : callable, optional
        ``prior(state) -> (G,)`` goal, CrKR's prior mean (NaN if unknown); None: zero (the thesis).
    """

    def __init__(self, learner, bounds: np.ndarray, arrival_window: float = 0.0, features: str = "state",
                 prior=None) -> None:
        if not arrival_window >= 0:
            raise ValueError(f"arrival_window must be >= 0 s (0: t_hit within the output bounds only), got "
                             f"{arrival_window}")
        if features not in FEATURES:
            raise ValueError(f"features must be one of {list(FEATURES)}, got {features!r}")
        self.learner = learner
        self.bounds = np.asarray(bounds, dtype=float)
        self.arrival_window = float(arrival_window)
        self.features, self.prior = features, prior
        self._last = (None, None, None)  # the last state, its inputs and prior: act/explore and learn share them

    @classmethod
    def crkr(cls, bounds: np.ndarray, *, kernel: str = "thesis", lam: float = 0.01, variance: str = "thesis",
             sparsification: str = "anms", budget: int = 500, arrival_window: float = 0.0,
             features: str = "state", prior=None) -> Policy:
        """CrKR (Algorithm 1) on ``bounds`` with :func:`kernels` ``kernel`` on ``features``, sparsified (Algorithm 2)
        unless ``sparsification`` is "none"; ``prior`` its prior mean (the class docstring)."""
        crkr = CrKR(kernels(kernel, features), lam=lam, variance=variance, bounds=bounds)
        learner = crkr if sparsification == "none" else SparseCrKR(crkr, budget, sparsification)
        return cls(learner, bounds, arrival_window, features, prior)

    @classmethod
    def from_config(cls, experiment: Mapping, learner: Mapping, bounds: np.ndarray, kinematics=None,
                    decision_time: float = 0.0) -> Policy:
        """:meth:`crkr` as a run's ``experiment`` and ``learner`` config sections ask (a composed config or the one
        a log holds; a log from before ``arrival_window``, ``features`` or ``prior_mean`` existed has none); the
        arrival prior needs the arm's ``kinematics`` and the run's ``decision_time`` [s]."""
        prior = None
        if experiment.get("prior_mean", "zero") == "arrival":
            if kinematics is None:
                raise ValueError("experiment.prior_mean=arrival needs the arm's kinematics")
            prior = ArrivalPrior(kinematics, decision_time)
        return cls.crkr(bounds, kernel=experiment["kernel"], lam=learner["lam"], variance=learner["variance"],
                        sparsification=learner["sparsification"], budget=learner["budget"],
                        arrival_window=experiment.get("arrival_window", 0.0),
                        features=experiment.get("features", "state"), prior=prior)

    def _of(self, state) -> tuple[np.ndarray, np.ndarray]:
        """``state``'s learner inputs and prior mean (module docstring), the last state's cached."""
        state = np.asarray(state, dtype=float)
        last, inputs, prior = self._last
        if last is None or not np.array_equal(last, state):
            inputs = state if self.features == "state" else arrival_features(state)
            prior = np.zeros(len(self.bounds)) if self.prior is None else np.asarray(self.prior(state), dtype=float)
            self._last = (state.copy(), inputs, prior)
        return inputs, prior

    def inputs(self, state) -> np.ndarray:
        """What the learner regresses on for ``state`` (6,): the state itself or its arrival features (6,), NaN if
        the ball does not reach the hitting plane."""
        return self._of(state)[0]

    def prior_mean(self, state) -> np.ndarray:
        """The prior mean goal (G,) at ``state``: zero, or the ``prior``'s (NaN if unknown)."""
        return self._of(state)[1]

    def predict(self, states, return_var: bool = False):
        """The unclipped mean goal (prior + learner) at ``states`` (m, 6), (m, G), and with ``return_var`` the
        learner's variance (m, G)."""
        inputs = np.array([self.inputs(s) for s in states])
        priors = np.array([self.prior_mean(s) for s in states])
        mean, var = self.learner.predict(inputs, return_var=True)
        return (priors + mean, var) if return_var else priors + mean

    def bounds_at(self, state, decision_time: float = 0.0) -> np.ndarray:
        """The output bounds (G, 2) for ``state`` decided at ``decision_time`` [s since the launch]."""
        if self.arrival_window > 0:
            return arrival_bounds(self.bounds, state, decision_time, self.arrival_window)
        return self.bounds

    def fit(self, states, goals, costs) -> Policy:
        """Fit the learner to ``states`` (n, d), ``goals`` (n, G), ``costs`` (n,). Returns self."""
        inputs = np.array([self.inputs(s) for s in states]).reshape(len(states), -1)
        residuals = np.array(goals) - np.array([self.prior_mean(s) for s in states]).reshape(len(states), -1)
        self.learner.fit(inputs, residuals, np.array(costs))
        return self

    def learn(self, state, goal, cost: float) -> None:
        """Add one sample."""
        inputs, prior = self._of(state)
        self.learner.add(inputs, np.asarray(goal, dtype=float) - prior, cost)

    def act(self, state, decision_time: float = 0.0) -> np.ndarray:
        """The mean goal for ``state``, clipped to the bounds (:meth:`bounds_at`), (G,); NaN if the features are
        unknown (the ball does not reach the hitting plane: the striker finds no swing)."""
        inputs, prior = self._of(state)
        if not (np.all(np.isfinite(inputs)) and np.all(np.isfinite(prior))):
            return np.full(len(self.bounds), np.nan)
        bounds = self.bounds_at(state, decision_time)
        return np.clip(prior + self.learner.predict(inputs), bounds[:, 0], bounds[:, 1])

    def explore(self, state, rng: np.random.Generator, decision_time: float = 0.0) -> np.ndarray:
        """A goal drawn from CrKR's predictive distribution at ``state`` (truncated to the bounds,
        :meth:`bounds_at`), (G,); NaN as :meth:`act`'s."""
        inputs, prior = self._of(state)
        if not (np.all(np.isfinite(inputs)) and np.all(np.isfinite(prior))):
            return np.full(len(self.bounds), np.nan)
        if self.prior is not None:  # the residual's draw, within the bounds shifted by the prior
            return prior + self.learner.sample(inputs, rng, self.bounds_at(state, decision_time) - prior[:, None])
        if self.arrival_window > 0:
            return self.learner.sample(inputs, rng, self.bounds_at(state, decision_time))
        return self.learner.sample(inputs, rng)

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
