"""What CrKR regresses the hitting goal on: the ball's state, or the ball model's prediction of its arrival.

* ``"state"`` — the decided state ``[p, v]`` (6,), world frame (the thesis);
* ``"arrival"`` — :func:`arrival_features`: where, when and how fast the ball reaches the striker's hitting plane
  ``y = HIT_Y``, predicted from the decided state by the tracker's flight model (:func:`rskills.skill.arrival.arrival`):
  ``[x, z, Δt, ẋ, ẏ, ż]`` there, ``Δt`` [s] the flight time from the decision. A goal's joint positions put the
  paddle where the ball arrives, and its ``t_hit`` is the arrival's time, so the map from these features to the
  goal is nearly the striker's inverse kinematics, less curved than the map from the launch state. ``Δt`` rather
  than the time since the launch: a run decides at one decision time, and the SE kernel is stationary, so the two
  give the same regression.

:func:`arrival_kernels` rescales the thesis code's kernels to the features (this departs from the thesis, whose
kernels are for ``[p, v]``): each keeps its variance, and its width relative to the launch box — the geometric mean,
over the box's five varying coordinates, of ``l_d / range_d`` — is applied to every feature's range over the box
(:func:`feature_ranges`).
"""

from __future__ import annotations

import itertools
from functools import cache

import numpy as np

from rskills.learning import SEARD
from rskills.learning.kernels import thesis_table_tennis_kernels
from rskills.sim.thrower import LAUNCH_HIGH, LAUNCH_LOW
from rskills.skill.arrival import arrival

FEATURES = ("state", "arrival")
"""The inputs CrKR may regress on (module docstring)."""
FEATURE_STEP = 1.0 / 60.0
"""The arrival prediction's time step [s]: the crossing, interpolated between steps, is within 0.4 mm and 0.4 ms
of a 1/240 s prediction's over the launch box, at a quarter of its cost."""


def arrival_features(state) -> np.ndarray:
    """``[x, z (m), Δt (s), ẋ, ẏ, ż (m/s)]`` (6,) of the ball of ``state`` (6,) (world frame) at the hitting plane,
    ``Δt`` after ``state`` (module docstring); NaN (6,) if it does not get there within the prediction's horizon.

    Raises
    ------
    ValueError
        For a state that is not a finite (6,) array.
    """
    dt, there = arrival(state, 0.0, step=FEATURE_STEP)
    return np.array([there[0], there[2], dt, *there[3:]])


def box_corners(low=LAUNCH_LOW, high=LAUNCH_HIGH) -> np.ndarray:
    """The launch states at the corners of the box ``[low, high]`` (6,) each, (2^m, 6) for its m varying
    coordinates."""
    axes = [(a, b) if b > a else (a,) for a, b in zip(low, high, strict=True)]
    return np.array(list(itertools.product(*axes)), dtype=float)


@cache
def feature_ranges() -> tuple[float, ...]:
    """Each arrival feature's range (max − min) over the launch box's corners (:func:`box_corners`), 6 values [m, m,
    s, m/s, m/s, m/s]: within 0.3 % of its range over a grid of 4 values per varying coordinate (measured when this
    was written): the extremes of this flight lie at the box's corners."""
    features = np.array([arrival_features(corner) for corner in box_corners()])
    return tuple(float(v) for v in np.ptp(features, axis=0))


def arrival_kernels(kind: str):
    """The CrKR kernels on the arrival features: "thesis" (13 SE-ARD, each the thesis code's variance and its
    relative width on the launch box applied to :func:`feature_ranges`, module docstring) or "launch" (one shared
    SE-ARD, unit variance, length-scales = the feature ranges, as the "launch" kernel on the state).

    Raises
    ------
    ValueError
        For another ``kind``.
    """
    ranges = np.array(feature_ranges())
    if kind == "launch":
        return SEARD(1.0, ranges)
    if kind != "thesis":
        raise ValueError(f"kernel must be one of ['thesis', 'launch'], got {kind!r}")
    box = LAUNCH_HIGH - LAUNCH_LOW
    varying = box > 0
    kernels = []
    for kernel in thesis_table_tennis_kernels():
        width = float(np.exp(np.mean(np.log(kernel.lengthscales[varying] / box[varying]))))
        kernels.append(SEARD(kernel.variance, width * ranges))
    return kernels
