"""The state source's frames: an EKF state in the robot frame is moved to the world frame as a whole."""

import numpy as np

from rskills.perception import RigidTransform
from rskills.skill.state import ROBOT_TO_WORLD, LaunchState, decision_time_of, world_covariance, world_state


def test_a_robot_frame_state_is_moved_to_the_world_its_velocity_rotated():
    turned = RigidTransform.from_rotvec([0.3, -0.2, np.pi / 2], [0.5, -1.0, 0.8])
    robot = np.array([[0.1, 2.0, -0.3, 1.5, -4.0, 2.5], [np.nan] * 6])
    world = world_state(robot, turned)
    assert world.shape == (2, 6) and np.all(np.isnan(world[1]))
    dt = 1e-3  # the world velocity is the rate of change of the world position of the moving ball
    later = turned.apply(robot[0, :3] + dt * robot[0, 3:])
    np.testing.assert_allclose(world[0, 3:], (later - world[0, :3]) / dt, rtol=1e-9)
    np.testing.assert_allclose(world[0, :3], turned.rotation @ robot[0, :3] + turned.translation)
    assert not np.allclose(world[0, 3:], robot[0, 3:])  # rotated, not only moved
    np.testing.assert_allclose(world_state(robot[0], turned), world[0])
    np.testing.assert_allclose(world_state(world[0], turned.inverse()), robot[0])
    np.testing.assert_array_equal(world_state(robot[0]), world_state(robot[0], ROBOT_TO_WORLD))


def test_a_robot_frame_covariance_is_the_world_states_sample_covariance():
    turned = RigidTransform.from_rotvec([0.3, -0.2, np.pi / 2], [0.5, -1.0, 0.8])
    rng = np.random.default_rng(3)
    root = rng.normal(size=(6, 6))
    covariance = root @ root.T
    robot = rng.multivariate_normal(np.zeros(6), covariance, size=200_000)
    world = world_state(robot, turned)
    np.testing.assert_allclose(world_covariance(covariance, turned), np.cov(world.T), atol=0.05 * covariance.max())
    exact = world_covariance(np.stack([covariance, 2 * covariance]), turned)  # a stack, and the linear map exactly
    jacobian = np.kron(np.eye(2), turned.rotation)
    np.testing.assert_allclose(exact[1], 2 * jacobian @ covariance @ jacobian.T, rtol=1e-12)
    assert not np.allclose(exact[0], covariance)
    np.testing.assert_allclose(world_covariance(covariance), covariance, rtol=1e-12)  # the robot's base: no turn


def test_a_runs_decision_time_is_its_state_sources():
    assert decision_time_of({"state_source": "ekf", "decision_time": 0.25}) == 0.25
    assert decision_time_of({"state_source": "launch", "decision_time": 0.25}) == LaunchState.decision_time == 0.0
