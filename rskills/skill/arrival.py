"""When the ball will be where the robot hits it: the bound on ``t_hit`` that the ball's predicted arrival gives.

CrKR explores ``t_hit`` within its output bounds (:func:`rskills.skill.strike.output_bounds`, 0.575–1 s), while a
throw's ball passes the hitting region in a few tens of milliseconds of that. :func:`arrival_time` predicts, from
the state the policy decides on, when the ball's ``y`` reaches the scripted striker's hitting plane
(:data:`rskills.sim.scripted.HIT_Y`): the flight model with drag of the ball tracker
(:func:`rskills.perception.ball_model.predict_path`, no bounce: the ball is struck before it bounces).
:func:`arrival` gives the ball's state there too (the features :mod:`rskills.skill.features` gives CrKR);
:func:`arrival_bounds` narrows ``t_hit``'s bounds to ``±window`` around the arrival.
"""

from __future__ import annotations

import numpy as np

from rskills.perception.ball_model import predict_path
from rskills.sim.scripted import HIT_Y
from rskills.skill.strike import T_HIT

STEP = 1.0 / 240.0
"""The prediction's time step [s] (the crossing is interpolated between steps)."""


def arrival(state, decision_time: float, horizon: float = 1.2, hit_y: float = HIT_Y,
            step: float = STEP) -> tuple[float, np.ndarray]:
    """When and in what state the ball of ``state`` reaches ``y = hit_y``: the time [s since the launch] and the
    state ``[p, v]`` (6,) there (both interpolated linearly between the prediction's steps), or NaN and a NaN state
    if not within ``horizon``. A ball already at or past the plane arrives at ``decision_time`` in ``state``.

    Parameters
    ----------
    state : (6,) array
        ``[p (m), v (m/s)]`` in the world frame (z up, the ball flying toward +y), at ``decision_time``.
    decision_time : float
        [s since the launch].
    horizon : float
        How far ahead to predict [s].
    hit_y : float
        The plane's ``y`` [m], world frame.
    step : float
        The prediction's time step [s].
    """
    state = np.asarray(state, dtype=float)
    if state.shape != (6,) or not np.all(np.isfinite(state)):
        raise ValueError(f"state must be a finite (6,) array [p, v], got {state!r}")
    if state[1] >= hit_y:
        return float(decision_time), state.copy()
    times, states = predict_path(state, horizon, dt=step)
    states = np.vstack([state, states])
    t = np.concatenate([[0.0], times])
    after = np.flatnonzero(states[:, 1] >= hit_y)
    if not after.size:
        return float("nan"), np.full(6, np.nan)
    k = int(after[0])
    y = states[:, 1]
    fraction = (hit_y - y[k - 1]) / (y[k] - y[k - 1])  # y[k] > y[k-1]: it crossed upward between the steps
    there = states[k - 1] + fraction * (states[k] - states[k - 1])
    return float(decision_time + t[k - 1] + fraction * (t[k] - t[k - 1])), there


def arrival_time(state, decision_time: float, horizon: float = 1.2, hit_y: float = HIT_Y) -> float:
    """When the ball of ``state`` reaches ``y = hit_y`` [s since the launch], or NaN if not within ``horizon``
    (:func:`arrival`, whose parameters these are)."""
    return arrival(state, decision_time, horizon, hit_y)[0]


def arrival_bounds(bounds: np.ndarray, state, decision_time: float, window: float) -> np.ndarray:
    """``bounds`` (13, 2) with ``t_hit``'s narrowed to ``arrival ± window`` [s] (within its own); unchanged if the
    arrival is unknown or the two do not overlap."""
    arrival = arrival_time(state, decision_time)
    low, high = bounds[T_HIT]
    narrowed = (max(low, arrival - window), min(high, arrival + window))
    if not np.isfinite(arrival) or not narrowed[0] < narrowed[1]:
        return bounds
    out = np.array(bounds, dtype=float)
    out[T_HIT] = narrowed
    return out
