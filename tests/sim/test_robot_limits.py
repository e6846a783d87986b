"""The simulator's robot, not the BioRob's module constants, sets what is planned, checked, refused and executed."""

import numpy as np
import pytest

from rskills.primitives import Trajectory
from rskills.sim import HOME, Simulator, fly_ball
from rskills.sim import test_set as throws
from rskills.sim.control import ArmController
from rskills.sim.robots import BIOROB
from rskills.sim.scripted import Kinematics, backswing_start, scripted_swing, strike_velocity, swing_limits
from rskills.sim.swing_check import SwingRefused, check_swing
from rskills.sim.trial import run_trial
from rskills.skill import strike as striker

FAST = BIOROB.with_limits(qd_max=[3.0] * 6)
"""The BioRob with the thesis's ±3 rad/s (its own limit is 2.617 rad/s)."""


@pytest.fixture(scope="module")
def fast_sim():
    return Simulator(robot=FAST)


def _yaw_swing(dq: float, duration: float = 0.5, dt: float = 0.001) -> Trajectory:
    """Rest-to-rest quintic of j1 by ``dq`` [rad] from HOME; peak speed 1.875 dq / duration."""
    t = np.arange(round(duration / dt) + 1) * dt
    s = (t / duration)[:, None]
    step = np.zeros(6)
    step[0] = dq
    q = HOME + step * (10 * s**3 - 15 * s**4 + 6 * s**5)
    qd = step * (30 * s**2 - 60 * s**3 + 30 * s**4) / duration
    qdd = step * (60 * s - 180 * s**2 + 120 * s**3) / duration**2
    return Trajectory(t, q, qd, qdd)


SWING = _yaw_swing(0.75)
"""Peak j1 speed 2.8125 rad/s: over the BioRob's limit, within FAST's."""


def test_the_velocity_override_changes_the_output_bounds_and_the_swing_limits():
    default, fast = striker.output_bounds(), striker.output_bounds(robot=FAST)
    np.testing.assert_array_equal(default, np.column_stack([striker.OUTPUT_LOW, striker.OUTPUT_HIGH]))
    np.testing.assert_array_equal(default[6:12], [[-2.617, 2.617]] * 6)
    np.testing.assert_array_equal(fast[6:12], [[-3.0, 3.0]] * 6)
    np.testing.assert_array_equal(np.delete(fast, np.s_[6:12], 0), np.delete(default, np.s_[6:12], 0))
    np.testing.assert_array_equal(swing_limits(FAST).velocity[1], np.full(6, 3.0))
    narrow = BIOROB.with_limits(q_min=np.array(BIOROB.q_min) + 0.3)
    np.testing.assert_array_equal(backswing_start(narrow.lower - 1.0, np.zeros(6), narrow), narrow.lower + 0.05)


def test_a_too_fast_swing_is_refused_by_the_biorob_and_accepted_by_the_faster_robot(sim, fast_sim):
    assert np.max(np.abs(SWING.qd)) == pytest.approx(2.8125)
    with pytest.raises(SwingRefused, match="velocity limit 2.617 rad/s of robot biorob"):
        check_swing(SWING)
    check_swing(SWING, robot=FAST)
    throw = tuple(x[0] for x in throws(1))
    refused = run_trial(sim, throw, SWING, 0.0, check_collisions=False)
    assert not refused.executed and "velocity limit" in refused.infeasible
    executed = run_trial(fast_sim, throw, SWING, 0.0, check_collisions=False)
    assert executed.executed and executed.infeasible is None
    with pytest.raises(SwingRefused, match="velocity limit"):
        ArmController(sim).execute(SWING)


def test_plan_swing_bounds_the_goal_by_the_robots_limits():
    goal = striker.make_goal(HOME, np.array([2.8, 0, 0, 0, 0, 0]), 0.7)
    refused = striker.plan_swing(goal)
    assert refused.swing is None and "velocity limit" in refused.infeasible
    planned = striker.plan_swing(goal, robot=FAST)
    assert planned.swing is not None
    peak = np.max(np.abs(planned.swing.qd))
    assert 2.617 < peak <= 3.0 + 1e-6


def test_the_scripted_striker_scales_into_the_robots_velocity_limits(fast_sim, sim):
    slow = BIOROB.with_limits(qd_max=[0.5] * 6)
    q = np.array([-0.6, 0.04, 1.4, -0.55, 0.94, -0.19])
    for robot in (BIOROB, FAST, slow):
        qd = strike_velocity(Kinematics(sim.model, robot), q, np.array([0.0, -3.0, 0.5]))
        assert np.max(np.abs(qd)) == pytest.approx(0.9 * robot.qd_max[0])
    throw = tuple(x[0] for x in throws(1))
    with pytest.raises(ValueError, match="Kinematics\\(sim.model, sim.robot\\)"):
        scripted_swing(fast_sim, throw, kinematics=Kinematics(fast_sim.model))
    assert np.max(np.abs(scripted_swing(fast_sim, throw).swing.qd)) <= 3.0 + 1e-6


def test_ball_flights_park_the_simulators_robot(sim):
    fly_ball(sim, [0.0, -2.0, 1.0], [0.0, 3.0, 0.0], 0.01)
    np.testing.assert_allclose(sim.joint_positions(), BIOROB.park, atol=1e-3)
    assert BIOROB.park == tuple(np.array([-1.57, -1.2, 0.0, 0.0, 0.0, 0.0]))


def test_limits_that_exclude_the_robots_poses_are_refused_with_the_pose_named():
    with pytest.raises(ValueError, match="robot biorob: home .* outside the joint limits"):
        BIOROB.with_limits(q_max=[0.1] * 6)
    with pytest.raises(ValueError, match="robot biorob: park .* outside the joint limits"):
        BIOROB.with_limits(q_min=[-1.0] * 6)
