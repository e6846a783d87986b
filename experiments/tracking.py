"""Ball-tracking experiments (Section VIII): Fig. 11 and the accuracy study.

Throws fly in the simulator with the arm parked; the simulated motion capture sees them at 120 FPS in the robot
frame; the EKF tracks them and predicts ``horizon`` ahead after every frame. Everything is logged in the world
frame. Topics written:

- ``/ball/truth``, ``/ball/measurement``, ``/ball/estimate`` (with covariance and, for Fig. 11, the look-ahead
  path): the first throw of the first configuration;
- ``/tracking/frames``: per frame of that throw, the measurement, whether it was an injected outlier, rejected,
  a dropout, and the 0.5 s-ahead prediction with the truth it is compared to;
- ``/tracking/<σ mm>mm/<outlier %>pct/<gate>``: per configuration, the look-ahead errors made before and after
  the bounce (arrays) and their summary (metrics).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, replace
from functools import partial

import numpy as np
from omegaconf import DictConfig

from experiments import schema
from experiments.progress import progress
from rskills.logs import LogReader, Recorder
from rskills.perception import GATE_CHI2, GATE_THESIS, BallEKF, MotionCapture, Table
from rskills.perception.offline import track_offline
from rskills.perception.transform import RigidTransform
from rskills.sim import BASE_POSITION, TABLE_HEIGHT, Simulator, Thrower, fly_ball
from rskills.sim.world import TABLE_CENTRE_X, TABLE_END_Y, TABLE_LENGTH, TABLE_WIDTH

log = logging.getLogger(__name__)

GATES = {"chi2": GATE_CHI2, "thesis": GATE_THESIS, "none": np.inf}
ROBOT_TO_WORLD = RigidTransform.from_rotvec([0.0, 0.0, 0.0], BASE_POSITION)


@dataclass(frozen=True)
class Flight:
    """A simulated throw at 120 Hz (world frame), while the ball is in play (above the table plane; after that
    it falls to the floor, which the tracker does not model), and the index of its first bounce."""

    times: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    bounce: int


def fly(sim: Simulator, position: np.ndarray, velocity: np.ndarray, duration: float) -> Flight:
    times, positions, velocities = fly_ball(sim, position, velocity, duration)
    below = np.flatnonzero(positions[:, 2] < TABLE_HEIGHT)
    end = below[0] if below.size else times.size
    times, positions, velocities = times[:end], positions[:end], velocities[:end]
    rising = np.flatnonzero((velocities[:-1, 2] < 0) & (velocities[1:, 2] > 0))
    bounce = int(rising[0] + 1) if rising.size else times.size
    return Flight(times, positions, velocities, bounce)


def tracker_table(restitution) -> Table:
    """The simulator's table in the tracker's (robot) frame, with velocity factors ``restitution`` (3,)."""
    x = (TABLE_CENTRE_X - TABLE_WIDTH / 2, TABLE_CENTRE_X + TABLE_WIDTH / 2)
    y = (TABLE_END_Y - TABLE_LENGTH, TABLE_END_Y)
    return Table(height=TABLE_HEIGHT - BASE_POSITION[2], x_limits=x, y_limits=y, restitution=tuple(restitution))


def tracker_factory(tracker: DictConfig, gate: str, noise: float):
    """A ``BallEKF`` factory from the ``tracker`` config, a gate name and the measurement noise σ [m]."""
    table = replace(tracker_table(tracker.restitution), spin_lift=tracker.spin_lift, contact_time=tracker.contact_time)
    return partial(BallEKF, table=table, gate=GATES[gate], measurement_std=noise,
                   process_std=tracker.process_noise, max_rejections=tracker.max_rejections,
                   bounce_std=tracker.bounce_std, dt=1.0 / tracker.rate_hz)


def _throws(exp: DictConfig, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    thrower = Thrower()
    first_p, first_v = thrower.test_set(1)
    rest_p, rest_v = thrower.sample_many(rng, exp.throws - 1) if exp.throws > 1 else (np.empty((0, 3)),) * 2
    return np.vstack([first_p, rest_p]), np.vstack([first_v, rest_v])


def _evaluate(flight: Flight, recording, result, steps: int) -> dict:
    """Look-ahead errors before/after the bounce, outliers caught, resets."""
    predicted = result.predictions
    k = np.arange(flight.times.size - steps)
    target = k + steps
    usable = np.isfinite(predicted[k, 0])
    error = np.linalg.norm(predicted[k] - recording.true_positions[target], axis=1)
    before = usable & (k < flight.bounce)
    gap = np.linalg.norm(result.states[:, :3] - recording.true_positions, axis=1)[result.has_estimate]
    return {"before": error[before], "after": error[usable & (k >= flight.bounce)],
            "outliers": int(recording.is_outlier.sum()),
            "outliers_rejected": int((recording.is_outlier & result.rejected).sum()),
            "good_rejected": int((~recording.is_outlier & ~recording.is_dropout & result.rejected).sum()),
            "resets": int((result.statuses == "reset").sum()),
            "diverged": bool(gap.size and gap.max() > 0.1),
            "no_estimate": not result.has_estimate.any()}


def _record_throw(rec: Recorder, flight: Flight, recording, result, steps: int, record_paths: bool) -> None:
    to_world = ROBOT_TO_WORLD.apply
    for t, p, v in zip(flight.times, flight.positions, flight.velocities):
        rec.ball_truth(float(t), p, v)
    measured = to_world(np.nan_to_num(recording.positions))
    for i, t in enumerate(recording.times):
        if not recording.is_dropout[i]:
            rec.measurement(float(t), measured[i])
        if result.has_estimate[i]:
            state = result.states[i].copy()
            state[:3] = to_world(state[:3][None])[0]
            path = result.paths[i] if record_paths else None
            rec.estimate(float(t), state, result.covariances[i],
                         None if path is None else path[0], None if path is None else to_world(path[1]))
    predictions = result.predictions
    predicted = to_world(np.nan_to_num(predictions))
    predicted[np.isnan(predictions[:, 0])] = np.nan
    ahead = np.full_like(predicted, np.nan)
    ahead[: -steps] = flight.positions[steps:]
    rec.arrays("/tracking/frames", t=recording.times, measured=np.where(recording.is_dropout[:, None], np.nan,
                                                                        measured),
               outlier=recording.is_outlier, rejected=result.rejected, dropout=recording.is_dropout,
               predicted=predicted, truth_ahead=ahead, bounce_time=np.array(flight.times[min(flight.bounce,
                                                                                              flight.times.size - 1)]))


def track_log(reader: LogReader, tracker: DictConfig, gate: str = "chi2", noise: float = 0.002,
              topic: str = "/ball/measurement", horizon: float = 0.5):
    """Replay a log's motion-capture measurements (world frame) through the tracker, as for a real recording.

    Returns the ``TrackResult`` in the robot frame (the tracker's).
    """
    times, world = reader.measurements(topic)
    return track_offline(times, ROBOT_TO_WORLD.inverse().apply(world), tracker_factory(tracker, gate, noise),
                         horizon=horizon)


def run(cfg: DictConfig, rec: Recorder, rng: np.random.Generator) -> None:
    """Fly the throws once, then track them under every (noise, outlier rate, gate) configuration."""
    exp = cfg.experiment
    sim = Simulator(robot=schema.robot_spec(cfg.robot))  # the ball flies with this robot parked (robot.park)
    positions, velocities = _throws(exp, rng)
    flights = [fly(sim, p, v, exp.duration) for p, v in zip(positions, velocities)]
    steps = int(round(exp.horizon * cfg.tracker.rate_hz))
    configs = [(s, o, g) for s in exp.noise_stds for o in exp.outlier_rates for g in exp.gates]
    for number, (noise, outliers, gate) in enumerate(progress(configs, exp.name, cfg.logging.progress)):
        mocap = MotionCapture(robot_to_world=ROBOT_TO_WORLD, noise_std=noise, outlier_probability=outliers,
                              dropout_probability=exp.dropout_rate)
        factory = tracker_factory(cfg.tracker, gate, noise)
        stream = np.random.default_rng([cfg.seed, number])  # the same noise for a config whatever else runs
        summary = {"before": [], "after": [], "outliers": 0, "outliers_rejected": 0, "good_rejected": 0,
                   "resets": 0, "diverged": 0, "reset_throws": 0, "no_estimate_throws": 0}
        for index, flight in enumerate(flights):
            recording = mocap.observe(flight.times, flight.positions, stream)
            result = track_offline(recording.times, recording.positions, factory, horizon=exp.horizon,
                                   every=exp.predict_every)
            outcome = _evaluate(flight, recording, result, steps)
            for key in ("before", "after"):
                summary[key].append(outcome[key])
            for key in ("outliers", "outliers_rejected", "good_rejected", "resets"):
                summary[key] += outcome[key]
            summary["diverged"] += outcome["diverged"]
            summary["no_estimate_throws"] += outcome["no_estimate"]
            summary["reset_throws"] += outcome["resets"] > 0
            if number == 0 and index == 0:
                _record_throw(rec, flight, recording, result, steps, exp.record_paths)
        before, after = np.concatenate(summary["before"]), np.concatenate(summary["after"])
        topic = f"/tracking/{1e3 * noise:g}mm/{100 * outliers:g}pct/{gate}"
        rec.arrays(topic, errors_before=before, errors_after=after)
        metrics = {"noise_std": noise, "outlier_rate": outliers, "throws": len(flights),
                   **{key: int(summary[key]) for key in ("outliers", "outliers_rejected", "good_rejected",
                                                         "resets", "diverged", "reset_throws",
                                                         "no_estimate_throws")}}
        for name, errors in (("before", before), ("after", after)):
            if errors.size:  # a short flight may have no prediction made after its bounce
                metrics[f"median_{name}"] = float(np.median(errors))
                metrics[f"p90_{name}"] = float(np.percentile(errors, 90))
        rec.metrics(topic + "/summary", **metrics)
        log.info("%s σ=%g mm outliers=%g%% gate=%s: median before %.1f mm, after %.1f mm, outliers rejected %d/%d",
                 exp.name, 1e3 * noise, 100 * outliers, gate, 1e3 * metrics.get("median_before", np.nan),
                 1e3 * metrics.get("median_after", np.nan), metrics["outliers_rejected"], metrics["outliers"])
