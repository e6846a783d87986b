"""Exploration-learning experiments from their config: the 1-D CrKR toy (Fig. 2) and the sparsification study
(Section II.E–F): :mod:`rskills.skill.exploration` (topics written: its docstring)."""

from __future__ import annotations

import numpy as np
from omegaconf import DictConfig

from experiments.progress import progress
from experiments.settings import SCHEMA_KEYS, build
from rskills.skill.exploration import SparsificationStudy, ToyStudy


def run_crkr_toy(cfg: DictConfig, rec, rng: np.random.Generator) -> None:
    """Fig. 2: a demonstration, then ``iterations`` exploration trials of CrKR on the 1-D toy."""
    build(ToyStudy, cfg.experiment, "experiment", lam=cfg.learner.lam, variance=cfg.learner.variance).run(rec, rng)


def run_sparsification(cfg: DictConfig, rec, rng: np.random.Generator) -> None:
    """Learning curves and time per iteration of every scheme on every task."""
    learner = cfg.learner
    study = build(SparsificationStudy, cfg.experiment, "experiment", ignore=(*SCHEMA_KEYS, "name"), lam=learner.lam,
                  variance=learner.variance, budget=learner.budget, seed=cfg.seed)
    study.run(rec, progress=lambda items, label, total: progress(items, label, cfg.logging.progress, total))
