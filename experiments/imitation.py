"""Imitation experiments on the thesis's test demonstration (Figs. 3–8) from their config:
:class:`rskills.skill.imitation.ImitationStudy` (topics written: :mod:`rskills.skill.imitation`)."""

from __future__ import annotations

import numpy as np
from omegaconf import DictConfig

from experiments.progress import progress
from experiments.settings import build
from rskills.skill.imitation import ImitationStudy, PrimitiveSettings


def primitive_settings(prim: DictConfig) -> PrimitiveSettings:
    """The library's primitive parameters of a ``primitive`` config node."""
    return build(PrimitiveSettings, prim, "primitive")


def run(cfg: DictConfig, rec, rng: np.random.Generator) -> None:
    """Run one imitation experiment (``cfg.experiment`` of kind ``imitation``) and record it in ``rec``: its via
    point and disturbance, if set, are the library's ``ViaPoint`` and ``AccelerationStep``."""
    exp = cfg.experiment
    study = build(ImitationStudy, exp, "experiment", primitive=primitive_settings(cfg.primitive))
    study.run(rec, rng, progress=lambda items, total: progress(items, exp.name, cfg.logging.progress, total))
