"""The striker's CrKR state for a throw: the exact launch state, or the ball tracker's estimate at a decision time.

``experiment.state_source``:

- ``"launch"`` — the throw's exact launch state (the thesis's simulation), decided at t = 0;
- ``"ekf"`` — the ball flies in the simulator (arm parked: the same MuJoCo flight the trial then replays, as the
  arm does not touch the ball before its swing) up to ``experiment.decision_time`` [s after the launch]; the
  simulated 120 FPS motion capture sees it (``experiment.mocap_noise`` [m], ``mocap_outlier_rate``,
  ``mocap_dropout_rate``) and the ball EKF (``cfg.tracker``, gate ``experiment.tracker_gate``) tracks it; the
  state is the estimate ``[p, v]`` after the last camera frame at or before the decision time.

Either state is in the world frame (the launch state's, for which the kernels were chosen): the tracker works in
the robot frame and its estimate is mapped by :data:`experiments.tracking.ROBOT_TO_WORLD`. The motion capture's
random draws come from their own stream per throw, derived from the run's seed (``key``): a run is reproducible
and resumable, and the noise does not consume the run's generator (which draws the throws and explores).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from omegaconf import DictConfig

from experiments.tracking import GATES, ROBOT_TO_WORLD, tracker_factory
from rskills.perception import MotionCapture
from rskills.sim import Simulator, fly_ball
from rskills.sim import striker as strike
from rskills.sim.world import CAMERA_RATE

SOURCES = ("launch", "ekf")
MIN_FRAMES = 5
"""Camera frames the tracker needs before it has an estimate (``BallEKF``'s line-fit initialisation)."""


@dataclass(frozen=True)
class Decision:
    """The state a policy decides on.

    Attributes
    ----------
    state : (6,) array
        ``[p (m), v (m/s)]`` in the world frame: exact or estimated; NaN if the tracker had no estimate.
    truth : (6,) array
        The ball's true state at ``time``, world frame.
    time : float
        When the state holds and the decision is made [s since the launch]; no swing may start before it.
    """

    state: np.ndarray
    truth: np.ndarray
    time: float

    @property
    def error(self) -> np.ndarray:
        """``state − truth`` (6,) [m, m/s]."""
        return self.state - self.truth

    @property
    def known(self) -> bool:
        """The state exists (the tracker had an estimate)."""
        return bool(np.all(np.isfinite(self.state)))


class StateSource:
    """Decisions for throws, as ``experiment`` configures them (module docstring).

    Parameters
    ----------
    cfg : DictConfig
        The run's config (``experiment`` and ``tracker``).
    seed : numpy.random.SeedSequence
        The run's seed sequence; the motion capture of a throw draws from its child ``key``.

    Raises
    ------
    ValueError
        For an unknown ``state_source`` or ``tracker_gate``, or a decision time too early for the tracker.
    """

    def __init__(self, cfg: DictConfig, seed: np.random.SeedSequence) -> None:
        exp = cfg.experiment
        if exp.state_source not in SOURCES:
            raise ValueError(f"experiment.state_source must be one of {list(SOURCES)}, got {exp.state_source!r}")
        self.source, self.seed = exp.state_source, seed
        if self.source == "ekf":
            if exp.tracker_gate not in GATES:
                raise ValueError(f"experiment.tracker_gate must be one of {list(GATES)}, got {exp.tracker_gate!r}")
            earliest = (MIN_FRAMES - 1) / CAMERA_RATE
            if not earliest - 1e-9 <= exp.decision_time < exp.t_hit_max:
                raise ValueError(f"experiment.decision_time must be in [{earliest:.4f}, t_hit_max) s (the tracker "
                                 f"needs {MIN_FRAMES} frames at {CAMERA_RATE:g} Hz), got {exp.decision_time}")
            self.decision_time = float(exp.decision_time)
            self.mocap = MotionCapture(robot_to_world=ROBOT_TO_WORLD, noise_std=exp.mocap_noise,
                                       outlier_probability=exp.mocap_outlier_rate,
                                       dropout_probability=exp.mocap_dropout_rate)
            self.tracker = tracker_factory(cfg.tracker, exp.tracker_gate, exp.mocap_noise)

    def __call__(self, sim: Simulator, throw, key: tuple[int, ...]) -> Decision:
        """The decision for ``throw`` (position (3,), velocity (3,)); ``key`` names its noise stream.

        Resets ``sim`` (``"ekf"``).
        """
        launch = strike.launch_state(throw)
        if self.source == "launch":
            return Decision(launch, launch, 0.0)
        times, positions, velocities = fly_ball(sim, throw[0], throw[1], self.decision_time)
        stream = np.random.default_rng(np.random.SeedSequence(self.seed.entropy,
                                                              spawn_key=(*self.seed.spawn_key, *key)))
        recording = self.mocap.observe(times, positions, stream)
        ekf = self.tracker()
        for t, z in zip(recording.times, recording.positions, strict=True):
            ekf.update(t, z)
        truth = np.concatenate([positions[-1], velocities[-1]])
        if not ekf.has_estimate:
            return Decision(np.full(6, np.nan), truth, float(times[-1]))
        robot = ekf.state
        state = np.concatenate([ROBOT_TO_WORLD.apply(robot[None, :3])[0], ROBOT_TO_WORLD.rotation @ robot[3:]])
        return Decision(state, truth, float(times[-1]))
