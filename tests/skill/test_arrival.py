"""The t_hit bound from the ball's predicted arrival, and the loop's choice of which trials CrKR learns from."""

import numpy as np
import pytest

from rskills.sim import Simulator, fly_ball
from rskills.sim.referee import not_executed
from rskills.sim.scripted import HIT_Y
from rskills.sim.thrower import throw_set
from rskills.skill import LearningLoop, Policy, output_bounds
from rskills.skill.arrival import arrival_bounds, arrival_time


def test_the_predicted_arrival_is_when_the_simulated_ball_reaches_the_hitting_plane():
    sim = Simulator()
    positions, velocities = throw_set("validation", 6)
    for p, v in zip(positions, velocities, strict=True):
        t, x, xd = fly_ball(sim, p, v, 1.0)
        k = int(np.flatnonzero(x[:, 1] >= HIT_Y)[0])  # the first frame past the plane
        simulated = t[k - 1] + (HIT_Y - x[k - 1, 1]) / (x[k, 1] - x[k - 1, 1]) * (t[k] - t[k - 1])
        assert arrival_time(np.r_[p, v], 0.0) == pytest.approx(simulated, abs=0.004)  # MuJoCo's drag and step
        # the same ball seen 10 frames later (an EKF decision time): the same arrival
        assert arrival_time(np.r_[x[9], xd[9]], t[9]) == pytest.approx(simulated, abs=0.004)


def test_the_arrival_bounds_narrow_t_hit_only_and_stay_within_the_output_bounds():
    bounds = output_bounds()
    state = np.r_[throw_set("test", 1)[0][0], throw_set("test", 1)[1][0]]
    arrival = arrival_time(state, 0.0)
    narrowed = arrival_bounds(bounds, state, 0.0, 0.05)
    np.testing.assert_array_equal(narrowed[:12], bounds[:12])
    np.testing.assert_allclose(narrowed[12], [arrival - 0.05, arrival + 0.05])
    wide = arrival_bounds(bounds, state, 0.0, 5.0)
    np.testing.assert_array_equal(wide, bounds)  # clipped to the output bounds
    policy = Policy.crkr(bounds, lam=1.0, arrival_window=0.05)
    policy.fit([state], [np.r_[np.zeros(12), 0.9]], [0.001])  # a demonstration far from this throw's arrival
    assert policy.act(state)[12] == pytest.approx(arrival + 0.05)
    draws = np.array([policy.explore(state, np.random.default_rng(k)) for k in range(20)])
    assert np.all((draws[:, 12] >= arrival - 0.05) & (draws[:, 12] <= arrival + 0.05))
    with pytest.raises(ValueError, match="arrival_window"):
        Policy.crkr(bounds, arrival_window=-0.1)


def test_the_loop_learns_from_failures_only_when_asked_and_never_from_unexecuted_trials():
    class Outcome:
        def __init__(self, success, cost, executed=True):
            self.success, self.cost, self.executed = success, cost, executed

    def loop(learn_from):
        return LearningLoop(policy=Policy.crkr(output_bounds()), rng=np.random.default_rng(0), learn_from=learn_from,
                            failure_cost=0.8)

    successes, everything = loop("successes"), loop("all")
    assert successes.learned_cost(Outcome(True, 0.01)) == everything.learned_cost(Outcome(True, 0.01)) == 0.01
    assert successes.learned_cost(Outcome(False, 0.3)) is None
    assert everything.learned_cost(Outcome(False, 0.3)) == 0.8 and everything.learned_cost(Outcome(False, 0.9)) == 0.9
    assert everything.learned_cost(not_executed(0.6, "no swing")) is None
    with pytest.raises(ValueError, match="learn_from"):
        loop("failures")
