"""Imitation experiments on the thesis's test demonstration (Figs. 3–8) from their config:
:class:`rskills.skill.imitation.ImitationStudy` (topics written: :mod:`rskills.skill.imitation`)."""

from __future__ import annotations

import numpy as np
from omegaconf import DictConfig

from experiments.progress import progress
from rskills.primitives import AccelerationStep, ViaPoint
from rskills.skill.imitation import ImitationStudy, PrimitiveSettings


def primitive_settings(prim: DictConfig) -> PrimitiveSettings:
    """The library's primitive parameters of a ``primitive`` config node."""
    return PrimitiveSettings(dt=prim.dt, window=prim.smoothing.window, order=prim.smoothing.order,
                             qpmp_basis=prim.qpmp.n_basis, lazy=prim.qpmp.lazy, neighbourhood=prim.qpmp.neighbourhood,
                             accel_off_fraction=prim.qpmp.accel_off_fraction, dmp_basis=prim.dmp.n_basis,
                             alpha_y=prim.dmp.alpha_y, alpha_z=prim.dmp.alpha_z, alpha=prim.controller.alpha)


def run(cfg: DictConfig, rec, rng: np.random.Generator) -> None:
    """Run one imitation experiment (``cfg.experiment`` of kind ``imitation``) and record it in ``rec``."""
    exp = cfg.experiment
    via = None if exp.via is None else ViaPoint(exp.via.time, exp.via.position, exp.via.velocity)
    disturbance = None if exp.disturbance is None else AccelerationStep(
        exp.disturbance.start, exp.disturbance.end, exp.disturbance.acceleration)
    study = ImitationStudy(primitive_settings(cfg.primitive), name=exp.name, demo_noise=exp.demo_noise,
                           compare_raw=exp.compare_raw, n_basis=exp.n_basis, p0=exp.p0, v0=exp.v0, pf=exp.pf,
                           vf=exp.vf, tf=exp.tf, t_end=exp.t_end, position_limit=exp.position_limit, via=via,
                           sensor_noise=exp.sensor_noise, disturbance=disturbance)
    study.run(rec, rng, progress=lambda items, total: progress(items, exp.name, cfg.logging.progress, total))
