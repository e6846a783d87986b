"""The ball-tracking study (Section VIII): Fig. 11 and the accuracy study.

Throws fly in the simulator with the arm parked; the simulated motion capture sees them at 120 FPS in the robot
frame; the EKF tracks them and predicts ``horizon`` ahead after every ``predict_every``-th frame. Everything is
recorded in the world frame (:data:`rskills.skill.state.ROBOT_TO_WORLD`). Topics written:

- ``/ball/truth``, ``/ball/measurement``, ``/ball/estimate`` (with covariance and, with ``record_paths``, the
  look-ahead path): the first throw of the first configuration;
- ``/tracking/frames``: per frame of that throw, the measurement, whether it was an injected outlier, rejected,
  a dropout, and the 0.5 s-ahead prediction with the truth it is compared to;
- ``/tracking/<σ mm>mm/<outlier %>pct/<gate>``: per configuration, the look-ahead errors made before and after
  the bounce (arrays) and their summary (metrics).
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from rskills.perception import MotionCapture
from rskills.perception.offline import track_offline
from rskills.sim.flight import fly_ball, in_play
from rskills.sim.simulator import Simulator
from rskills.sim.thrower import Thrower
from rskills.skill.state import ROBOT_TO_WORLD, TrackerSettings, tracker_factory, world_covariance, world_state

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Flight:
    """A simulated throw at 120 Hz (world frame) while the ball is in play (:func:`rskills.sim.flight.in_play`),
    and the index of its first bounce."""

    times: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    bounce: int


def fly(sim: Simulator, position: np.ndarray, velocity: np.ndarray, duration: float) -> Flight:
    """The throw's :class:`Flight` over ``duration`` [s] (resets ``sim``)."""
    times, positions, velocities = fly_ball(sim, position, velocity, duration)
    end, bounce = in_play(positions, velocities)
    return Flight(times[:end], positions[:end], velocities[:end], bounce)


def throws(count: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """``count`` throws: the first of the fixed test set, then ``count − 1`` drawn; positions, velocities (n, 3)."""
    thrower = Thrower()
    first_p, first_v = thrower.test_set(1)
    rest_p, rest_v = thrower.sample_many(rng, count - 1) if count > 1 else (np.empty((0, 3)),) * 2
    return np.vstack([first_p, rest_p]), np.vstack([first_v, rest_v])


def evaluate(flight: Flight, recording, result, steps: int) -> dict:
    """Look-ahead errors [m] before/after the bounce, outliers caught, resets, divergence of one tracked throw."""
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


def record_throw(rec, flight: Flight, recording, result, steps: int, record_paths: bool) -> None:
    """Write one tracked throw (truth, measurements, estimates with their covariances, ``/tracking/frames``) in the
    world frame."""
    to_world = ROBOT_TO_WORLD.apply
    for t, p, v in zip(flight.times, flight.positions, flight.velocities):
        rec.ball_truth(float(t), p, v)
    measured = to_world(np.nan_to_num(recording.positions))
    for i, t in enumerate(recording.times):
        if not recording.is_dropout[i]:
            rec.measurement(float(t), measured[i])
        if result.has_estimate[i]:
            path = result.paths[i] if record_paths else None
            rec.estimate(float(t), world_state(result.states[i]), world_covariance(result.covariances[i]),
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


def track_measurements(times: np.ndarray, world: np.ndarray, tracker: TrackerSettings, gate: str = "chi2",
                       noise: float = 0.002, horizon: float = 0.5):
    """Track motion-capture measurements (times (K,) [s], world-frame positions (K, 3) [m], NaN for a dropout), as
    for a real recording (e.g. a log's ``/ball/measurement``). Returns the ``TrackResult`` in the robot frame."""
    return track_offline(times, ROBOT_TO_WORLD.inverse().apply(world), tracker_factory(tracker, gate, noise),
                         horizon=horizon)


@dataclass
class TrackingStudy:
    """Every combination of ``noise_stds`` × ``outlier_rates`` × ``gates`` tracked on the same flights.

    Attributes
    ----------
    tracker : TrackerSettings
    throws : int
        Throws (:func:`throws`).
    duration, horizon : float
        Flight time simulated and look-ahead [s].
    noise_stds, outlier_rates : sequences of float
        Motion-capture noise σ [m] and outlier probabilities.
    gates : sequence of str
        :data:`rskills.skill.state.GATES` names.
    dropout_rate : float
    record_paths : bool
        Record every look-ahead path of the first throw (Fig. 11).
    predict_every : int
        Predict after every n-th frame.
    seed : int
        With the configuration's number, seeds its motion capture (the same noise whatever else runs).
    name : str
        For log messages.
    """

    tracker: TrackerSettings
    throws: int = 1
    duration: float = 1.8
    horizon: float = 0.5
    noise_stds: Sequence[float] = (0.002,)
    outlier_rates: Sequence[float] = (0.03,)
    gates: Sequence[str] = ("chi2",)
    dropout_rate: float = 0.0
    record_paths: bool = False
    predict_every: int = 1
    seed: int = 0
    name: str = "tracking"

    def run(self, sim: Simulator, recorder, rng: np.random.Generator,
            progress: Callable[[Iterable, int], Iterable] | None = None) -> None:
        """Fly the throws once (drawn from ``rng``), then track them under every configuration; write to
        ``recorder`` (module docstring)."""
        positions, velocities = throws(self.throws, rng)
        flights = [fly(sim, p, v, self.duration) for p, v in zip(positions, velocities)]
        steps = int(round(self.horizon * self.tracker.rate_hz))
        configs = [(s, o, g) for s in self.noise_stds for o in self.outlier_rates for g in self.gates]
        wrapped = progress(configs, len(configs)) if progress is not None else configs
        for number, (noise, outliers, gate) in enumerate(wrapped):
            self.configuration(number, noise, outliers, gate, flights, steps, recorder)

    def configuration(self, number: int, noise: float, outliers: float, gate: str, flights: list[Flight],
                      steps: int, rec) -> dict:
        """Track ``flights`` with one (noise, outlier rate, gate); record and return the summary metrics."""
        mocap = MotionCapture(robot_to_world=ROBOT_TO_WORLD, noise_std=noise, outlier_probability=outliers,
                              dropout_probability=self.dropout_rate)
        factory = tracker_factory(self.tracker, gate, noise)
        stream = np.random.default_rng([self.seed, number])  # the same noise for a config whatever else runs
        summary = {"before": [], "after": [], "outliers": 0, "outliers_rejected": 0, "good_rejected": 0,
                   "resets": 0, "diverged": 0, "reset_throws": 0, "no_estimate_throws": 0}
        for index, flight in enumerate(flights):
            recording = mocap.observe(flight.times, flight.positions, stream)
            result = track_offline(recording.times, recording.positions, factory, horizon=self.horizon,
                                   every=self.predict_every)
            outcome = evaluate(flight, recording, result, steps)
            for key in ("before", "after"):
                summary[key].append(outcome[key])
            for key in ("outliers", "outliers_rejected", "good_rejected", "resets"):
                summary[key] += outcome[key]
            summary["diverged"] += outcome["diverged"]
            summary["no_estimate_throws"] += outcome["no_estimate"]
            summary["reset_throws"] += outcome["resets"] > 0
            if number == 0 and index == 0:
                record_throw(rec, flight, recording, result, steps, self.record_paths)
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
                 self.name, 1e3 * noise, 100 * outliers, gate, 1e3 * metrics.get("median_before", np.nan),
                 1e3 * metrics.get("median_after", np.nan), metrics["outliers_rejected"], metrics["outliers"])
        return metrics
