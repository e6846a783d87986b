"""Launch distribution: bounds, reproducibility, and where the test set's balls go."""

import numpy as np
import pytest

from rskills.sim import BASE_POSITION, LAUNCH_HIGH, LAUNCH_LOW, TABLE_HEIGHT, THROW_SETS, Thrower, fly_ball, throw_set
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


FIRST_AND_LAST = {
    "validation": ([-0.455757, -2.0, 1.703836, -0.107628, 2.951342, 2.435697],
                   [-0.55971, -2.0, 1.871193, -0.226346, 3.196564, 2.710795]),
    "test": ([-0.26165, -2.0, 2.011623, -0.119154, 2.909549, 2.309046],
             [-0.574451, -2.0, 1.551631, -0.022566, 2.906979, 2.381825]),
    "final": ([-0.633294, -2.0, 1.924618, 0.099431, 2.866735, 2.475028],
              [-0.575252, -2.0, 1.776601, -0.094677, 2.860425, 2.398467]),
}
"""Each set's first and last throw when the protocol was fixed (issue 13): a changed seed, size or generator fails."""


def test_the_three_throw_sets_are_fixed():
    assert {name: s.size for name, s in THROW_SETS.items()} == {"validation": 100, "test": 50, "final": 200}
    for name, (first, last) in FIRST_AND_LAST.items():
        p, v = throw_set(name)
        states = np.hstack([p, v])
        assert states.shape == (THROW_SETS[name].size, 6)
        np.testing.assert_allclose(states[0], first, atol=1e-6)
        np.testing.assert_allclose(states[-1], last, atol=1e-6)
        np.testing.assert_array_equal(states, np.hstack(throw_set(name)))  # drawn anew, the same
    np.testing.assert_array_equal(np.hstack(throw_set("test")), np.hstack(throws()))  # the thesis's test set


def test_the_three_throw_sets_are_disjoint_and_their_seeds_distinct_from_run_seeds():
    seeds = [s.seed for s in THROW_SETS.values()]
    assert len(set(seeds)) == 3 and not set(seeds) & set(range(100))  # sweeps seed their training throws 0, 1, ...
    sets = {name: np.hstack(throw_set(name)) for name in THROW_SETS}
    low, high = LAUNCH_LOW, LAUNCH_HIGH
    varying = high > low
    for a in sets:
        for b in sets:
            if a < b:
                za, zb = (sets[n][:, varying] / (high - low)[varying] for n in (a, b))
                nearest = np.min(np.linalg.norm(za[:, None] - zb[None], axis=2))
                assert nearest > 1e-3, f"the {a} and {b} sets share a throw (nearest pair {nearest:.2e} apart)"


def test_a_throw_set_names_what_is_wrong():
    assert throw_set("final", 3)[0].shape == (3, 3)
    with pytest.raises(ValueError, match="one of"):
        throw_set("training")
    with pytest.raises(ValueError, match=r"validation set has 100 throws"):
        throw_set("validation", 101)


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
