"""The table-tennis learning loop of Fig. 9 from its config: :class:`rskills.skill.LearningLoop` (topics written: its
module docstring, :mod:`rskills.skill.loop`).

``experiment.evaluation`` "test" plays the thesis's test set after every epoch and then the final set
(``final_throws``); "validation" plays the validation set, and never the final set: the runs that choose methods and
parameters (:data:`rskills.sim.thrower.THROW_SETS`). ``experiment.state_source`` "launch" decides on the throw's
exact launch state, "ekf" on the ball EKF's estimate at ``experiment.decision_time`` of the simulated motion
capture's view (``mocap_*``, ``tracker`` group, gate ``tracker_gate``; :mod:`rskills.skill.state`).
``experiment.backend`` "fast" runs trials on the raw-MuJoCo simulator, "composer" through the dm_control environment
(:mod:`rskills.skill.composer`): the same records.
"""

from __future__ import annotations

import numpy as np
from omegaconf import DictConfig

from experiments import schema
from experiments.progress import progress
from experiments.tracking import tracker_settings
from rskills.logs.resume import RunDirectory
from rskills.perception import MotionCapture
from rskills.skill import LaunchState, LearningLoop, Policy, Striker, TrackedState, output_bounds
from rskills.skill.composer import composer_striker
from rskills.skill.state import ROBOT_TO_WORLD, decision_time_of, tracker_factory

SOURCES = ("launch", "ekf")
"""The choices of ``experiment.state_source``."""

LOOP_SETTINGS = ("train_throws", "test_throws", "evaluation", "learn_from", "failure_cost", "landing_weight",
                 "landing_width", "lam_decay", "lengthscale_every", "lengthscale_samples", "demonstrations",
                 "demo_selection", "demo_pool", "record_trials", "record_last_epoch", "record_every")
"""The ``experiment`` keys passed to :class:`rskills.skill.LearningLoop` as its keyword arguments of the same name
(``final_throws`` too, but 0 for a validation run)."""


def state_source(cfg: DictConfig, seed: np.random.SeedSequence):
    """The run's state source (the config validated by :mod:`experiments.validate`); the motion capture's noise
    streams derive from ``seed``."""
    exp = cfg.experiment
    if exp.state_source == "launch":
        return LaunchState()
    mocap = MotionCapture(robot_to_world=ROBOT_TO_WORLD, noise_std=exp.mocap_noise,
                          outlier_probability=exp.mocap_outlier_rate, dropout_probability=exp.mocap_dropout_rate)
    tracker = tracker_factory(tracker_settings(cfg.tracker), exp.tracker_gate, exp.mocap_noise)
    return TrackedState(decision_time_of(exp), seed, mocap, tracker)


def run(cfg: DictConfig, rec, rng: np.random.Generator, checkpoint: RunDirectory | None = None) -> None:
    """Build the loop from ``cfg`` and run it (checkpointing every epoch in ``checkpoint``)."""
    exp, learner = cfg.experiment, cfg.learner
    source = state_source(cfg, rng.bit_generator.seed_seq)
    robot = schema.robot_spec(cfg.robot)  # the spec experiments.run.check_config accepted
    backend = composer_striker if exp.backend == "composer" else Striker
    striker = backend(robot, exp.swing_duration)
    bounds = output_bounds(exp.swing_duration, exp.t_hit_max, source.decision_time, robot)
    policy = Policy.from_config(exp, learner, bounds)
    loop = LearningLoop(policy=policy, robot=robot, state_source=source, striker=striker, rng=rng,
                        final_throws=exp.final_throws if exp.evaluation == "test" else 0, name=exp.name,
                        progress=lambda items, total: progress(items, exp.name, cfg.logging.progress, total),
                        **{key: exp[key] for key in LOOP_SETTINGS})
    loop.run(exp.epochs, rec, checkpoint)
