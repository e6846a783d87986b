"""CrKR on the ball model's predicted arrival (features), and the prior mean from the scripted striker's goal."""

import numpy as np
import pytest

from rskills.learning.kernels import thesis_table_tennis_kernels
from rskills.perception.ball_model import predict_path
from rskills.sim import Simulator, fly_ball
from rskills.sim.scripted import HIT_Y, Kinematics
from rskills.sim.thrower import LAUNCH_HIGH, LAUNCH_LOW, Thrower, throw_set
from rskills.skill import LaunchState, LearningLoop, Policy, Striker, output_bounds
from rskills.skill.features import arrival_features, arrival_kernels, box_corners, feature_ranges
from rskills.skill.prior import ArrivalPrior
from rskills.skill.strike import demonstrate


class Log:
    """Keeps the loop's /learner/sample records; drops the rest."""

    def __init__(self):
        self.samples = []

    def learner_sample(self, t, state, goal, cost):
        self.samples.append((np.array(state), np.array(goal)))

    def __getattr__(self, name):
        return lambda *args, **kwargs: None


@pytest.fixture(scope="module")
def sim():
    return Simulator()


def test_the_arrival_features_are_the_ball_models_prediction_at_the_hitting_plane(sim):
    positions, velocities = throw_set("validation", 5)
    for p, v in zip(positions, velocities, strict=True):
        x, z, dt, *velocity = arrival_features(np.r_[p, v])
        _, states = predict_path(np.r_[p, v], dt, dt=1e-3)  # the same model, a fine step, to the arrival
        there = states[-1]
        assert there[1] == pytest.approx(HIT_Y, abs=1e-3)
        np.testing.assert_allclose([x, z], there[[0, 2]], atol=1e-3)
        np.testing.assert_allclose(velocity, there[3:], atol=1e-3)
        # the ball seen 9 frames into its flight: the same arrival, 9 frames less far ahead
        t, xs, xds = fly_ball(sim, p, v, 0.1)
        later = arrival_features(np.r_[xs[9], xds[9]])
        np.testing.assert_allclose(later[[0, 1, 3, 4, 5]], [x, z, *velocity], atol=0.01)
        assert later[2] == pytest.approx(dt - t[9], abs=0.004)  # MuJoCo's flight against the model's
    assert np.all(np.isnan(arrival_features(np.r_[-0.5, -2.0, 1.8, 0.0, -3.0, 2.0])))  # flying away: never arrives


def test_the_arrival_kernels_keep_the_thesis_variances_and_relative_widths():
    corners = box_corners()
    assert corners.shape == (32, 6) and np.all(corners[:, 1] == LAUNCH_LOW[1])
    ranges = np.array(feature_ranges())
    assert np.all(ranges > 0) and ranges[0] == pytest.approx((LAUNCH_HIGH - LAUNCH_LOW)[0] + 0.3, abs=0.05)
    box = (LAUNCH_HIGH - LAUNCH_LOW)[[0, 2, 3, 4, 5]]
    for thesis, kernel in zip(thesis_table_tennis_kernels(), arrival_kernels("thesis"), strict=True):
        assert kernel.variance == thesis.variance
        width = kernel.lengthscales / ranges
        np.testing.assert_allclose(width, width[0])  # one relative width for every feature
        assert np.log(width[0]) == pytest.approx(np.mean(np.log(thesis.lengthscales[[0, 2, 3, 4, 5]] / box)))
    np.testing.assert_allclose(arrival_kernels("launch").lengthscales, ranges)
    with pytest.raises(ValueError, match="kernel"):
        arrival_kernels("ml")
    with pytest.raises(ValueError, match="features"):
        Policy.crkr(output_bounds(), features="velocity")


def test_a_policy_on_the_arrival_features_learns_in_a_short_loop():
    policy = Policy.crkr(output_bounds(), lam=1.0, features="arrival")
    log = Log()
    loop = LearningLoop(policy=policy, rng=np.random.default_rng(3), train_throws=8, test_throws=4,
                        demonstrations=3, demo_pool=20)
    loop.run(epochs=1, recorder=log)
    states = np.array([s for s, _ in log.samples])
    assert policy.samples == len(states) >= 3
    # CrKR regressed on the features of the states it was given, not on the states
    np.testing.assert_allclose(policy.regressor.states, [arrival_features(s) for s in states])
    for state, goal in log.samples[:3]:  # near its own demonstrations the mean is near their goals
        assert np.abs(policy.act(state) - goal).max() < 0.5


def test_the_arrival_prior_is_the_scripted_goal_and_crkr_learns_the_residual(sim):
    kinematics = Kinematics(sim.model, sim.robot)
    prior = ArrivalPrior(kinematics)
    throws = list(zip(*throw_set("validation", 3), strict=True))
    for throw in throws:
        state, goal, _ = demonstrate(sim, throw, kinematics=kinematics)
        implied = prior(state)
        assert abs(implied[12] - goal[12]) < 0.01  # t_hit: the model's arrival against the 120 Hz frame nearest
        assert np.abs(implied[:12] - goal[:12]).max() < 0.1  # the aim at the interpolated against that frame's ball
    bounds = output_bounds()
    policy = Policy.crkr(bounds, lam=1.0, prior=prior)
    state, goal, _ = demonstrate(sim, throws[0], kinematics=kinematics)
    policy.fit([state], [goal], [0.01])
    np.testing.assert_allclose(policy.regressor.outputs[0], goal - prior(state))  # the residual is learned
    far = np.r_[LAUNCH_HIGH[:3], LAUNCH_LOW[3:]]  # a corner of the box, away from the sample
    expected = np.clip(prior(far) + policy.learner.predict(far), bounds[:, 0], bounds[:, 1])
    np.testing.assert_allclose(policy.act(far), expected, rtol=0, atol=1e-12)
    zero_mean = Policy.crkr(bounds, lam=1.0).fit([state], [goal], [0.01])
    assert np.abs(policy.act(far) - prior(far)).max() < 0.1 < np.abs(zero_mean.act(far) - prior(far)).max()
    draws = np.array([policy.explore(far, np.random.default_rng(k)) for k in range(10)])
    assert np.all((draws >= bounds[:, 0]) & (draws <= bounds[:, 1]))
    assert np.abs(draws.mean(axis=0) - prior(far)).max() < 1.5  # exploring around the prior, not around zero


def test_a_policy_with_the_arrival_prior_runs_a_short_loop(sim):
    striker = Striker()
    policy = Policy.crkr(output_bounds(), lam=1.0, prior=ArrivalPrior(striker.kinematics))
    log = Log()
    LearningLoop(policy=policy, striker=striker, state_source=LaunchState(), thrower=Thrower(),
                 rng=np.random.default_rng(4), train_throws=5, test_throws=3, demonstrations=2,
                 demo_pool=10).run(epochs=1, recorder=log)
    assert policy.samples == len(log.samples) >= 2
