"""Ball-tracking experiments (Section VIII): Fig. 11 and the accuracy study, from their config
(:class:`rskills.skill.tracking.TrackingStudy`; topics written: :mod:`rskills.skill.tracking`)."""

from __future__ import annotations

import numpy as np
from omegaconf import DictConfig

from experiments import schema
from experiments.progress import progress
from experiments.settings import build
from rskills.sim.simulator import Simulator
from rskills.skill.state import TrackerSettings
from rskills.skill.tracking import TrackingStudy


def tracker_settings(tracker: DictConfig) -> TrackerSettings:
    """The library's tracker parameters of a ``tracker`` config node."""
    return build(TrackerSettings, tracker, "tracker", ignore=("name",))


def run(cfg: DictConfig, rec, rng: np.random.Generator) -> None:
    """Fly the throws once, then track them under every (noise, outlier rate, gate) configuration."""
    exp = cfg.experiment
    sim = Simulator(robot=schema.robot_spec(cfg.robot))  # the ball flies with this robot parked (robot.park)
    study = build(TrackingStudy, exp, "experiment", tracker=tracker_settings(cfg.tracker), seed=cfg.seed)
    study.run(sim, rec, rng, progress=lambda items, total: progress(items, exp.name, cfg.logging.progress, total))
