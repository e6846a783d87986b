"""The state a policy decides on for a throw: the exact launch state, or the ball tracker's estimate at a decision
time (simulated 120 FPS motion capture → ball EKF).

* :class:`LaunchState` — the throw's exact launch state (the thesis's simulation), decided at t = 0;
* :class:`TrackedState` — the ball flies in the simulator (arm parked: the same MuJoCo flight the trial then
  replays, as the arm does not touch the ball before its swing) up to ``decision_time`` [s after the launch]; the
  motion capture (:class:`rskills.perception.MotionCapture`: noise, outliers, dropouts) sees it and the ball EKF
  tracks it; the state is the estimate ``[p, v]`` after the last camera frame at or before the decision time.

Either state is in the world frame (the launch state's, for which the kernels were chosen): the tracker works in
the robot frame (:data:`rskills.sim.world.ROBOT_TO_WORLD`). The motion capture's random draws come from their own
stream per throw, derived from a seed sequence and the throw's ``key``: a run is reproducible and resumable, and
the noise does not consume the run's generator (which draws the throws and explores).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import partial

import numpy as np

from rskills.perception import GATE_CHI2, GATE_THESIS, BallEKF, MotionCapture, RigidTransform, Table
from rskills.sim.flight import fly_ball
from rskills.sim.simulator import Simulator
from rskills.sim.world import (
    BASE_POSITION,
    CAMERA_RATE,
    ROBOT_TO_WORLD,
    TABLE_CENTRE_X,
    TABLE_END_Y,
    TABLE_HEIGHT,
    TABLE_LENGTH,
    TABLE_WIDTH,
)
from rskills.skill.strike import launch_state

GATES = {"chi2": GATE_CHI2, "thesis": GATE_THESIS, "none": np.inf}
"""The tracker's validation gates by name: its χ² gate, the thesis code's 100², or none."""
MIN_FRAMES = 5
"""Camera frames the tracker needs before it has an estimate (``BallEKF``'s line-fit initialisation)."""
EARLIEST_DECISION = (MIN_FRAMES - 1) / CAMERA_RATE
"""The earliest decision time the tracker allows [s after the launch]: :data:`MIN_FRAMES` camera frames in."""
DECISION_SLACK = 1e-9
"""How far before :data:`EARLIEST_DECISION` a decision time may round and still be allowed [s]."""


@dataclass(frozen=True)
class TrackerSettings:
    """The ball EKF's parameters (Section VIII; the ``tracker`` config group).

    Attributes
    ----------
    rate_hz : float
        Camera rate [Hz] (the EKF's nominal step is its inverse).
    process_noise : float
        Process noise σ.
    max_rejections : int
        Consecutive gated-out measurements before the filter resets.
    restitution : (3,) tuple of float
        The table's velocity factors at a bounce (fitted on the simulator with ``spin_lift`` and ``contact_time``:
        :func:`rskills.sim.calibration.fit_table_bounce`).
    bounce_std : float
        Extra velocity noise at a bounce [m/s].
    spin_lift : float
        κ [1/m] of the Magnus lift a bounce gives the ball (``ball_model.Table.spin_lift``).
    contact_time : float
        How long a bounce lasts [s] (``ball_model.Table.contact_time``).

    The defaults are ``conf/tracker/ekf.yaml``'s.
    """

    rate_hz: float = 120.0
    process_noise: float = 3e-4
    max_rejections: int = 4
    restitution: tuple[float, ...] = field(default=(0.9185, 0.9185, -0.9267))
    bounce_std: float = 0.05
    spin_lift: float = 0.0416
    contact_time: float = 0.00700


def tracker_table(restitution, spin_lift: float = 0.0, contact_time: float = 0.0) -> Table:
    """The simulator's table in the tracker's (robot) frame, with velocity factors ``restitution`` (3,), the spin
    lift κ [1/m] and the contact time [s] of a bounce (``ball_model.Table``)."""
    x = (TABLE_CENTRE_X - TABLE_WIDTH / 2, TABLE_CENTRE_X + TABLE_WIDTH / 2)
    y = (TABLE_END_Y - TABLE_LENGTH, TABLE_END_Y)
    return Table(height=TABLE_HEIGHT - BASE_POSITION[2], x_limits=x, y_limits=y, restitution=tuple(restitution),
                 spin_lift=spin_lift, contact_time=contact_time)


def tracker_factory(tracker: TrackerSettings, gate: str, noise: float):
    """A ``BallEKF`` factory for ``tracker``'s parameters, a gate name (:data:`GATES`) and measurement noise σ [m].

    Raises
    ------
    ValueError
        For an unknown gate.
    """
    if gate not in GATES:
        raise ValueError(f"the tracker's gate must be one of {list(GATES)}, got {gate!r}")
    table = tracker_table(tracker.restitution, tracker.spin_lift, tracker.contact_time)
    return partial(BallEKF, table=table, gate=GATES[gate], measurement_std=noise,
                   process_std=tracker.process_noise, max_rejections=tracker.max_rejections,
                   bounce_std=tracker.bounce_std, dt=1.0 / tracker.rate_hz)


def world_state(state: np.ndarray, robot_to_world: RigidTransform = ROBOT_TO_WORLD) -> np.ndarray:
    """Ball states ``[p, v]`` (6,) or (K, 6) [m, m/s] from the robot frame (the tracker's) to the world frame: each
    position moved by ``robot_to_world``, each velocity rotated by it. NaN rows stay NaN."""
    state = np.asarray(state, dtype=float)
    return np.concatenate([robot_to_world.apply(state[..., :3]), state[..., 3:] @ robot_to_world.rotation.T],
                          axis=-1)


def world_covariance(covariance: np.ndarray, robot_to_world: RigidTransform = ROBOT_TO_WORLD) -> np.ndarray:
    """Covariances (6, 6) or (K, 6, 6) of ball states ``[p, v]`` from the robot frame to the world frame:
    ``J P Jᵀ`` with ``J = diag(R, R)``, the Jacobian of :func:`world_state` (a translation moves no covariance)."""
    covariance = np.asarray(covariance, dtype=float)
    jacobian = np.kron(np.eye(2), robot_to_world.rotation)
    return jacobian @ covariance @ jacobian.T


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


class LaunchState:
    """The throw's exact launch state, at t = 0 (module docstring)."""

    decision_time = 0.0

    def __call__(self, sim: Simulator, throw, key: tuple[int, ...]) -> Decision:
        """The decision for ``throw`` (position (3,), velocity (3,)); ``sim`` and ``key`` are not used."""
        launch = launch_state(throw)
        return Decision(launch, launch, 0.0)


def decision_time_of(experiment: Mapping) -> float:
    """When a run's state source decides [s after the launch], from its ``experiment`` config:
    ``experiment.decision_time`` for the tracker's estimate (``state_source`` "ekf"), the launch state's 0 else."""
    if experiment["state_source"] == "ekf":
        return float(experiment["decision_time"])
    return LaunchState.decision_time


class TrackedState:
    """The ball EKF's estimate at ``decision_time`` of the motion capture's view of the flight (module docstring).

    Parameters
    ----------
    decision_time : float
        [s after the launch]; at least :data:`MIN_FRAMES` camera frames in.
    seed : numpy.random.SeedSequence
        The run's seed sequence; the motion capture of a throw draws from its child ``key``.
    mocap : MotionCapture
        The simulated motion capture (robot frame :data:`ROBOT_TO_WORLD`).
    tracker : callable
        A ``BallEKF`` factory (:func:`tracker_factory`).

    Raises
    ------
    ValueError
        For a decision time too early for the tracker.
    """

    def __init__(self, decision_time: float, seed: np.random.SeedSequence, mocap: MotionCapture, tracker) -> None:
        earliest = EARLIEST_DECISION
        if not decision_time >= earliest - DECISION_SLACK:
            raise ValueError(f"the decision time must be at least {earliest:.4f} s (the tracker needs {MIN_FRAMES} "
                             f"frames at {CAMERA_RATE:g} Hz), got {decision_time}")
        self.decision_time, self.seed, self.mocap, self.tracker = float(decision_time), seed, mocap, tracker

    def __call__(self, sim: Simulator, throw, key: tuple[int, ...]) -> Decision:
        """The decision for ``throw`` (position (3,), velocity (3,)); ``key`` names its noise stream. Resets ``sim``."""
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
        return Decision(world_state(ekf.state), truth, float(times[-1]))
