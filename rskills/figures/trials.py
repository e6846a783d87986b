"""One recorded table-tennis trial read back from a striker run's log (:mod:`rskills.sim.trial`'s topics).

A striker run writes every trial's outcome on ``/trials`` (record time = the trial's start) and, for the trials it
records, the planned and executed joint trajectories, the ball and the paddle under ``/trial/...`` at the same
record time. :func:`recorded_trial` gathers one trial's records; :func:`pick_trial` chooses the one a figure shows.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from rskills.logs import LogReader, Record, Trial

TOPIC = "/trial"
"""Where :func:`rskills.sim.trial.run_trial` records a trial."""
MATCH = 1e-6
"""Tolerance [s] when matching a trial's records by their record time (all are written with the same time)."""


@dataclass(frozen=True)
class RecordedTrial:
    """A recorded trial, in simulated time since the throw [s].

    Attributes
    ----------
    index : int
        The trial's index in the run (``/trials``).
    time : float
        Its record time in the log [s].
    outcome : dict
        Its ``/trials`` record (``epoch``, ``test``, ``hit``, ``success``, ``t_hit``, ``state``, ``goal``, ...).
    t, q : (T,), (T, 6) arrays
        Executed joint positions [rad] at times [s].
    planned_t, planned_q : (P,), (P, 6) arrays
        The planned swing [s], [rad].
    ball_t, ball : (K,), (K, 3) arrays
        The ball's true centre [m] at the camera's instants [s].
    """

    index: int
    time: float
    outcome: dict
    t: np.ndarray
    q: np.ndarray
    planned_t: np.ndarray
    planned_q: np.ndarray
    ball_t: np.ndarray
    ball: np.ndarray

    @property
    def t_hit(self) -> float:
        """The planned hitting time [s] since the throw."""
        return float(self.outcome["t_hit"])

    @property
    def t_start(self) -> float:
        """When the swing starts [s] (the planned swing's first sample)."""
        return float(self.planned_t[0])

    @property
    def duration(self) -> float:
        """Until the last executed or ball sample [s]."""
        return float(max(self.t[-1], self.ball_t[-1]))

    def joints_at(self, times: np.ndarray) -> np.ndarray:
        """Executed joint positions (N, 6) [rad] at ``times`` (N,) [s], linearly interpolated."""
        times = np.atleast_1d(np.asarray(times, dtype=float))
        return np.stack([np.interp(times, self.t, self.q[:, k]) for k in range(self.q.shape[1])], axis=1)

    def ball_at(self, times: np.ndarray) -> np.ndarray:
        """Ball centre (N, 3) [m] at ``times`` (N,) [s], linearly interpolated."""
        times = np.atleast_1d(np.asarray(times, dtype=float))
        return np.stack([np.interp(times, self.ball_t, self.ball[:, k]) for k in range(3)], axis=1)


def _one(reader: LogReader, topic: str, time: float):
    records = reader.read(topic, time - MATCH, time + MATCH)
    if len(records) != 1:
        raise LookupError(f"{reader.path}: expected one {topic} record at time {time} s, found {len(records)}")
    return records[0]


def recorded_indices(reader: LogReader) -> list[int]:
    """Indices of the trials whose trajectories and ball the log holds (executed trials only)."""
    if f"{TOPIC}/executed" not in reader.topics():
        return []
    times = np.array([r.time for r in reader.read(f"{TOPIC}/executed")])
    return [r.index for r in reader.trials() if len(times) and np.min(np.abs(times - r.time)) < MATCH]


def recorded_trial(reader: LogReader, index: int) -> RecordedTrial:
    """The recorded trial ``index`` of a striker run.

    Raises
    ------
    LookupError
        If the run has no such trial or did not record its trajectories (name the indices it did record).
    """
    trials = [r for r in reader.trials() if r.index == index]
    if not trials:
        raise LookupError(f"{reader.path}: no trial {index} in /trials")
    trial = trials[0]
    if index not in recorded_indices(reader):
        recorded = recorded_indices(reader)
        raise LookupError(f"{reader.path}: trial {index} was not recorded (executed and recorded: "
                          f"{recorded[:10]}{' ...' if len(recorded) > 10 else ''}; see experiment.record_trials)")
    records = {topic: _one(reader, topic, trial.time) for topic in TRIAL_TOPICS}
    return from_records(trial, records)


TRIAL_TOPICS = (f"{TOPIC}/executed", f"{TOPIC}/planned", f"{TOPIC}/ball")
"""The records of a recorded trial besides its ``/trials`` outcome."""


def from_records(trial: Trial, records: Mapping[str, Record]) -> RecordedTrial:
    """A recorded trial from its ``/trials`` record and its other records by topic (:data:`TRIAL_TOPICS`; a
    live view has them as the run writes them).

    Raises
    ------
    LookupError
        If one of :data:`TRIAL_TOPICS` is missing (the trial was not recorded, or not executed).
    """
    missing = [topic for topic in TRIAL_TOPICS if topic not in records]
    if missing:
        raise LookupError(f"trial {trial.index}: no {', '.join(missing)} record")
    executed, planned, ball = (records[topic] for topic in TRIAL_TOPICS)
    return RecordedTrial(trial.index, trial.time, dict(trial.outcome), np.asarray(executed.t, float),
                         np.asarray(executed.q, float), np.asarray(planned.t, float), np.asarray(planned.q, float),
                         np.asarray(ball.arrays["t"], float), np.asarray(ball.arrays["position"], float))


def pick_trial(reader: LogReader) -> int:
    """The trial a figure shows: the recorded successful test trial of the last epoch with the lowest cost (the
    first such trial of any epoch if the last has none).

    Raises
    ------
    LookupError
        If the log holds no recorded successful test trial.
    """
    recorded = set(recorded_indices(reader))
    good = [r for r in reader.trials() if r.index in recorded and r.outcome["test"] and r.outcome["success"]]
    if not good:
        raise LookupError(f"{reader.path}: no recorded successful test trial (record_trials, record_last_epoch)")
    last = max(r.outcome["epoch"] for r in good)
    return min((r for r in good if r.outcome["epoch"] == last), key=lambda r: (r.outcome["cost"], r.index)).index


def last_test_trial(reader: LogReader) -> int:
    """The last recorded test trial (the last epoch's last test throw, if it was executed).

    Raises
    ------
    LookupError
        If the log holds no recorded test trial.
    """
    recorded = set(recorded_indices(reader))
    tests = [r.index for r in reader.trials() if r.index in recorded and r.outcome["test"]]
    if not tests:
        raise LookupError(f"{reader.path}: no recorded test trial (record_trials, record_last_epoch)")
    return max(tests)
