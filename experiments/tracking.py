"""Ball-tracking experiments (Section VIII): Fig. 11 and the accuracy study, from their config
(:class:`rskills.skill.tracking.TrackingStudy`; topics written: :mod:`rskills.skill.tracking`)."""

from __future__ import annotations

import numpy as np
from omegaconf import DictConfig

from experiments import schema
from experiments.progress import progress
from rskills.sim.simulator import Simulator
from rskills.skill.state import TrackerSettings
from rskills.skill.tracking import TrackingStudy


def tracker_settings(tracker: DictConfig) -> TrackerSettings:
    """The library's tracker parameters of a ``tracker`` config node."""
    return TrackerSettings(rate_hz=tracker.rate_hz, process_noise=tracker.process_noise,
                           max_rejections=tracker.max_rejections, restitution=tuple(tracker.restitution),
                           bounce_std=tracker.bounce_std)


def run(cfg: DictConfig, rec, rng: np.random.Generator) -> None:
    """Fly the throws once, then track them under every (noise, outlier rate, gate) configuration."""
    exp = cfg.experiment
    sim = Simulator(robot=schema.robot_spec(cfg.robot))  # the ball flies with this robot parked (robot.park)
    study = TrackingStudy(tracker_settings(cfg.tracker), throws=exp.throws, duration=exp.duration,
                          horizon=exp.horizon, noise_stds=list(exp.noise_stds), outlier_rates=list(exp.outlier_rates),
                          gates=list(exp.gates), dropout_rate=exp.dropout_rate, record_paths=exp.record_paths,
                          predict_every=exp.predict_every, seed=cfg.seed, name=exp.name)
    study.run(sim, rec, rng, progress=lambda items, total: progress(items, exp.name, cfg.logging.progress, total))
