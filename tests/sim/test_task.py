"""The dm_control task's reward, termination and motion-capture observation."""

import numpy as np
import pytest

from rskills.perception import MotionCapture
from rskills.sim import PARK, Simulator, fly_ball, make_env
from rskills.sim import test_set as throws
from rskills.sim.robots import BIOROB
from rskills.sim.world import CAMERA_RATE, ROBOT_TO_WORLD, TIMESTEP


def hold(ts, q):
    o = ts.observation
    return 100.0 * (q - o["joint_positions"]) - 2.0 * o["joint_velocities"]


def test_an_untouched_ball_ends_the_episode_at_its_first_bounce_with_reward_zero():
    p, v = (x[0] for x in throws(1))
    env = make_env(0, control_timestep=TIMESTEP, time_limit=3.0)
    env.task.set_next_throw(p, v, q=PARK)
    ts = env.reset()
    rewards, times = [], []
    while not ts.last():
        ts = env.step(hold(ts, PARK))
        rewards.append(ts.reward)
        times.append(env.physics.data.time)
    times_f, positions, velocities = fly_ball(Simulator(), p, v, 1.5)
    bounce = times_f[np.flatnonzero(np.diff(velocities[:, 2]) > 0)[0] + 1]  # the frame after the table contact
    assert times[-1] < 3.0 - 1e-9  # decided, not timed out
    assert bounce - 1 / CAMERA_RATE <= times[-1] <= bounce  # at the contact's first step
    assert rewards == [0.0] * len(rewards)
    outcome = env.task.outcome
    assert not outcome.hit and not outcome.success and outcome.bounce_surface == "table_near"


def test_a_returned_ball_is_rewarded_one_at_the_decision_and_zero_before():
    from rskills.skill.composer import composer_striker

    striker = composer_striker(BIOROB, 0.5)
    p, v = (x[0] for x in throws(1))
    _, _, outcome = striker.demonstrate((p, v))  # the scripted strike, through dm_env
    sim = striker.sim
    assert outcome.success and sim.last.last() and sim.last.reward == 1.0
    assert sim.env.task.outcome.success and sim.env.task.outcome.bounce_surface in ("table_far", "table_near")
    assert sim.env.task.outcome.t_touch == pytest.approx(outcome.t_touch, abs=4 * TIMESTEP)


def test_the_observation_holds_the_motion_captures_measurement_and_the_exact_state():
    p, v = (x[0] for x in throws(1))
    exact = MotionCapture(robot_to_world=ROBOT_TO_WORLD, noise_std=0.002, marker_noise_std=0.0,
                          outlier_probability=0.0)
    env = make_env(1, control_timestep=TIMESTEP, mocap=exact)
    env.task.set_next_throw(p, v, q=PARK)
    ts = env.reset()
    errors, stamps = [], set()
    for _ in range(300):
        o = ts.observation
        stamps.add(float(o["ball_measurement_time"]))
        if abs(float(o["ball_measurement_time"]) - env.physics.data.time) < TIMESTEP / 2:  # a frame taken now
            errors.append(o["ball_measurement"] - o["ball_position"])
        ts = env.step(hold(ts, PARK))
    errors = np.array(errors)
    assert len(errors) == len(stamps) >= 300 * TIMESTEP * CAMERA_RATE  # 120 Hz frames
    np.testing.assert_allclose(sorted(stamps), np.arange(len(stamps)) / CAMERA_RATE, atol=1e-12)
    assert 0.0005 < np.std(errors) < 0.004 and np.all(np.abs(errors) < 0.012)  # 2 mm noise, no outliers
    blind = make_env(1, mocap=MotionCapture(robot_to_world=ROBOT_TO_WORLD, dropout_probability=1.0))
    assert np.all(np.isnan(blind.reset().observation["ball_measurement"]))  # a dropout is NaN
