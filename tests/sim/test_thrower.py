"""Launch distribution: bounds, reproducibility, and where the test set's balls go."""

import numpy as np
import pytest

from rskills.sim import BASE_POSITION, LAUNCH_HIGH, LAUNCH_LOW, TABLE_HEIGHT, Thrower, fly_ball
from rskills.sim import test_set as throws
from rskills.sim.arm import LINK_OFFSETS
from rskills.sim.world import TABLE_CENTRE_X, TABLE_CENTRE_Y, TABLE_LENGTH, TABLE_WIDTH

REACH = 0.85
"""Radius [m] of the arm's reach around the shoulder (upper arm + forearm + hand + tool ≈ 0.87 m)."""


def test_samples_within_bounds_and_reproducible():
    thrower = Thrower()
    p, v = thrower.sample_many(np.random.default_rng(0), 1000)
    states = np.hstack([p, v])
    assert np.all(states >= LAUNCH_LOW) and np.all(states <= LAUNCH_HIGH)
    p2, v2 = thrower.sample_many(np.random.default_rng(0), 1000)
    np.testing.assert_array_equal(p, p2)
    one_p, one_v = thrower.sample(np.random.default_rng(5))
    assert one_p.shape == (3,) and one_v.shape == (3,)


def test_test_set_is_fixed():
    p, v = throws()
    assert p.shape == (50, 3) and v.shape == (50, 3)
    p2, v2 = Thrower().test_set(50, 1234)
    np.testing.assert_array_equal(p, p2)
    np.testing.assert_array_equal(v, v2)


def test_bad_arguments():
    with pytest.raises(ValueError, match="low"):
        Thrower(LAUNCH_HIGH, LAUNCH_LOW)
    with pytest.raises(ValueError, match=r"\(6,\)"):
        Thrower(np.zeros(5), np.ones(5))
    with pytest.raises(ValueError, match="Generator"):
        Thrower().sample(np.random.RandomState(0))


@pytest.mark.slow
def test_test_set_reaches_the_robot_in_the_air_and_would_land_on_its_half(sim):
    """Thesis: the ball reaches the robot in ~0.5–0.7 s, 0.6–0.95 m above the table, before it bounces."""
    shoulder = BASE_POSITION + np.array([0.0, 0.0, LINK_OFFSETS[0]])
    entry_times, entry_heights, landings = [], [], []
    for p, v in zip(*throws()):
        t, x, xd = fly_ball(sim, p, v, 1.2)
        inside = np.linalg.norm(x - shoulder, axis=1) < REACH
        k = int(np.argmax(inside))
        entry_times.append(t[k])
        entry_heights.append(x[k, 2] - TABLE_HEIGHT)
        bounce = int(np.argmax(np.diff(xd[:, 2]) > 0)) + 1  # first sample after the first bounce
        assert bounce > k, "the ball must reach the arm before it bounces"
        landings.append(x[bounce, :2])
    entry_times, entry_heights, landings = map(np.array, (entry_times, entry_heights, landings))
    assert entry_times.min() >= 0.5 - 1e-9 and entry_times.max() <= 0.7
    assert 0.6 <= np.median(entry_heights) <= 0.95
    # heights at entry into the reach sphere span 0.37–0.93 m: the low ones enter it late and high up the arc's
    # falling side, still above the table
    assert entry_heights.min() > 0.3
    # every unhit ball lands on the robot's half of the table
    assert np.all(np.abs(landings[:, 0] - TABLE_CENTRE_X) < TABLE_WIDTH / 2)
    assert np.all(landings[:, 1] > TABLE_CENTRE_Y) and np.all(landings[:, 1] < TABLE_CENTRE_Y + TABLE_LENGTH / 2)
