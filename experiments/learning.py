"""Exploration-learning experiments from their config: the 1-D CrKR toy (Fig. 2) and the sparsification study
(Section II.E–F): :mod:`rskills.skill.exploration` (topics written: its docstring)."""

from __future__ import annotations

import numpy as np
from omegaconf import DictConfig

from experiments.progress import progress
from rskills.skill.exploration import SparsificationStudy, ToyStudy


def run_crkr_toy(cfg: DictConfig, rec, rng: np.random.Generator) -> None:
    """Fig. 2: a demonstration, then ``iterations`` exploration trials of CrKR on the 1-D toy."""
    exp = cfg.experiment
    ToyStudy(lam=cfg.learner.lam, variance=cfg.learner.variance, frequency=exp.frequency, cost_scale=exp.cost_scale,
             signal_variance=exp.signal_variance, squared_lengthscale=exp.squared_lengthscale,
             demo_state=exp.demo_state, iterations=exp.iterations, grid=exp.grid, name=exp.name).run(rec, rng)


def run_sparsification(cfg: DictConfig, rec, rng: np.random.Generator) -> None:
    """Learning curves and time per iteration of every scheme on every task."""
    exp, learner = cfg.experiment, cfg.learner
    study = SparsificationStudy(lam=learner.lam, variance=learner.variance, budget=learner.budget,
                                tasks=list(exp.tasks), schemes=list(exp.schemes), samples=exp.samples,
                                demonstrations=exp.demonstrations, full_limit=exp.full_limit,
                                evaluate_every=exp.evaluate_every, test_states=exp.test_states, outputs=exp.outputs,
                                cost_width=exp.cost_width, task_seed=exp.task_seed, seed=cfg.seed)
    study.run(rec, progress=lambda items, label, total: progress(items, label, cfg.logging.progress, total))
