"""Exploration-learning studies on synthetic tasks: the 1-D CrKR toy (Fig. 2) and the sparsification study
(Section II.E–F).

Topics written:

- Fig. 2 (:class:`ToyStudy`): ``/learner/sample`` (every sample: state, output, cost), ``/learner/query``,
  ``/crkr/posterior`` (mean and variance on a grid after every iteration, with the target), ``/claims``;
- sparsification (:class:`SparsificationStudy`): ``/<task>/<scheme>/learning_curve`` (test cost, subset size
  against samples collected) and ``/timing/<task>/<scheme>`` (wall-clock seconds per iteration: the only topics
  that differ between two runs of the same settings).
"""

from __future__ import annotations

import logging
import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from rskills.learning import SEARD, CrKR, SparseCrKR, SyntheticTask, ToyTask

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class ToyStudy:
    """Fig. 2: a demonstration, then ``iterations`` exploration trials of CrKR (λ ``lam``, ``variance``) on the 1-D
    toy γ(s) = tri(ω s) (:class:`rskills.learning.ToyTask`), the posterior recorded on ``grid`` states."""

    lam: float = 1.0
    variance: str = "thesis"
    frequency: float = 2 * np.pi
    cost_scale: float = 10.0
    signal_variance: float = 1.0
    squared_lengthscale: float = 0.5
    demo_state: float = 0.25
    iterations: int = 5
    grid: int = 201
    name: str = "fig2"

    def run(self, rec, rng: np.random.Generator) -> None:
        task = ToyTask(self.frequency, self.cost_scale, self.squared_lengthscale)
        kernel = SEARD(self.signal_variance, task.lengthscales())
        crkr = CrKR(kernel, lam=self.lam, variance=self.variance)
        grid = np.linspace(0.0, 1.0, self.grid)[:, None]
        state = np.array([[self.demo_state]])
        demo = task.target(state)  # the demonstration plays the best output
        crkr.fit(state, demo, task.cost(state, demo))
        rec.learner_sample(0.0, state[0], demo[0], float(task.cost(state, demo)[0]))
        for iteration in range(1, self.iterations + 1):
            state = task.sample_states(rng, 1)
            mean, var = crkr.predict(state, return_var=True)
            output = crkr.sample(state[0], rng)[None, :]
            cost = float(task.cost(state, output)[0])
            rec.learner_query(float(iteration), state[0], mean[0], var[0])
            rec.learner_sample(float(iteration), state[0], output[0], cost)
            crkr.add(state[0], output[0], cost)
            mean, var = crkr.predict(grid, return_var=True)
            rec.arrays("/crkr/posterior", time=float(iteration), x=grid[:, 0], mean=mean[:, 0],
                       variance=var[:, 0], target=task.target(grid)[:, 0])
        rmse = float(np.sqrt(np.mean((mean - task.target(grid)) ** 2)))
        rec.metrics("/claims", samples=crkr.n_samples, posterior_rmse=rmse,
                    max_variance=float(var.max()), min_variance=float(var.min()))
        log.info("%s: %d samples, posterior RMSE %.3g", self.name, crkr.n_samples, rmse)


@dataclass(frozen=True)
class SparsificationStudy:
    """Learning curves and time per iteration of CrKR under sparsification schemes ("full" or
    :data:`rskills.learning.sparsification.SCHEMES`) on the 1-D toy and the 6-D synthetic task."""

    lam: float = 0.01
    variance: str = "thesis"
    budget: int = 500
    tasks: Sequence[str] = ("toy1d", "synthetic6d")
    schemes: Sequence[str] = ("full", "first", "nguyen-tuong", "anms")
    samples: int = 10_000
    demonstrations: int = 5
    full_limit: int = 3000
    evaluate_every: int = 250
    test_states: int = 200
    outputs: int = 4
    cost_width: float = 0.2
    task_seed: int = 0
    seed: int = 0

    def learner(self, task, scheme: str):
        crkr = CrKR(SEARD(task.signal_variance, task.lengthscales()), lam=self.lam, variance=self.variance)
        return crkr if scheme == "full" else SparseCrKR(crkr, self.budget, scheme)

    def run(self, rec, progress=None) -> None:
        """Every scheme on every task (each scheme sees the same stream of states and exploration noise, drawn from
        ``seed``; the 6-D task's target function and test states from ``task_seed``)."""
        tasks = {"toy1d": ToyTask(), "synthetic6d": SyntheticTask(self.outputs, self.cost_width, seed=self.task_seed)}
        for task_name in self.tasks:
            task = tasks[task_name]
            test_states = task.sample_states(np.random.default_rng([self.task_seed, 1]), self.test_states)
            for scheme in self.schemes:
                self.curve(rec, task_name, task, scheme, test_states, progress)

    def curve(self, rec, task_name: str, task, scheme: str, test_states: np.ndarray, progress=None) -> None:
        """One scheme's learning curve on one task."""
        stream = np.random.default_rng([self.seed, 2])
        learner = self.learner(task, scheme)
        # Demonstrations play the best output (cost 0), like the thesis's five initial samples.
        demos = task.sample_states(stream, self.demonstrations)
        learner.fit(demos, task.target(demos), task.cost(demos, task.target(demos)))
        limit = self.full_limit if scheme == "full" else self.samples
        started = time.perf_counter()
        first = self.demonstrations + 1
        steps = range(first, limit + 1)
        for n in (steps if progress is None else progress(steps, f"{task_name}/{scheme}", limit - first + 1)):
            state = task.sample_states(stream, 1)
            output = learner.sample(state[0], stream)[None, :]
            learner.add(state[0], output[0], float(task.cost(state, output)[0]))
            if n % self.evaluate_every == 0 or n == limit:
                elapsed = (time.perf_counter() - started) / self.evaluate_every
                test_cost = float(task.cost(test_states, learner.predict(test_states)).mean())
                subset = getattr(learner, "subset", None)
                rec.metrics(f"/{task_name}/{scheme}/learning_curve", time=float(n), samples=n,
                            test_cost=test_cost, regressed_on=n if subset is None else len(subset))
                rec.metrics(f"/timing/{task_name}/{scheme}", time=float(n), samples=n,
                            seconds_per_iteration=elapsed)
                started = time.perf_counter()
        log.info("%s %s: %d samples, final test cost %.3g", task_name, scheme, limit, test_cost)
