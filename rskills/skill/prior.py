"""A prior mean for CrKR from the ball model: the goal the predicted arrival implies (a departure from the thesis).

The thesis's CrKR has a zero prior mean: far from its samples, its mean goal falls toward zero joint angles. With
:class:`ArrivalPrior`, CrKR learns the residual ``γ − m(s)`` instead, where ``m(s)`` is the scripted striker's goal
(:mod:`rskills.sim.scripted`) for the flight that the ball model predicts from the decided state: the paddle on the
ball where it arrives at the hitting plane (:func:`rskills.skill.arrival.arrival`), its face along
:data:`~rskills.sim.scripted.NORMAL`, moving at :data:`~rskills.sim.scripted.PADDLE_VELOCITY`, at the arrival's
time. Far from its samples the policy falls back to that striker's goal, not to zero. The scripted striker itself
strikes on the simulator's exact flight; this prior sees only the decided state.
"""

from __future__ import annotations

import numpy as np

from rskills.sim.scripted import Kinematics, strike_goal
from rskills.skill.arrival import arrival
from rskills.skill.strike import OUTPUT_DIM, make_goal

PRIORS = ("zero", "arrival")
"""CrKR's prior mean: zero (the thesis) or :class:`ArrivalPrior`."""


class ArrivalPrior:
    """``m(s)``: the scripted striker's goal (13,) for the ball model's predicted arrival (module docstring).

    Parameters
    ----------
    kinematics : Kinematics
        The arm's forward kinematics (the striker's), for the inverse kinematics of the paddle's aim.
    decision_time : float
        When the states it is given hold [s since the launch]: the run's state source's (one for every trial).
    """

    def __init__(self, kinematics: Kinematics, decision_time: float = 0.0) -> None:
        self.kinematics, self.decision_time = kinematics, float(decision_time)

    def __call__(self, state) -> np.ndarray:
        """The goal for the ball of ``state`` (6,) (world frame); NaN (13,) if the ball does not reach the hitting
        plane within the prediction's horizon."""
        t_hit, there = arrival(state, self.decision_time)
        if not np.isfinite(t_hit):
            return np.full(OUTPUT_DIM, np.nan)
        q_hit, qd_hit, _ = strike_goal(self.kinematics, there[:3])
        return make_goal(q_hit, qd_hit, t_hit)
