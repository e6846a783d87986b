"""The composer environment: entities, dm_env API, options, the fast path's model and trajectories, seeding, checks."""

import dataclasses

import mujoco
import numpy as np
import pytest

from rskills.sim import HOME, Q_MAX, Q_MIN, Simulator, make_env
from rskills.sim.entities import Arm, Ball, TableTennisArena
from rskills.sim.environment import CONTROL_TIMESTEP, TableTennisTask
from rskills.sim.robots import BIOROB, ONE_DOF
from rskills.sim.world import TIMESTEP

KP, KD = 100.0, 2.0


def _pd(q, qd):
    return KP * (HOME - q) - KD * qd


@pytest.fixture(scope="module")
def env():
    return make_env(7)


def test_spec_and_observations(env):
    spec = env.action_spec()
    assert spec.shape == (6,)
    np.testing.assert_array_equal(spec.maximum, [50, 50, 30, 30, 30, 10])
    ts = env.reset()
    shapes = {k: v.shape for k, v in ts.observation.items()}
    assert shapes == {"joint_positions": (6,), "joint_velocities": (6,), "ball_position": (3,),
                      "ball_velocity": (3,), "ball_measurement": (3,), "ball_measurement_time": ()}
    np.testing.assert_array_equal(ts.observation["joint_positions"], HOME)
    np.testing.assert_array_equal(ts.observation["ball_position"], env.task.last_throw[0])


def test_options_are_the_worlds_not_composers_defaults(env):
    opt = env.physics.model.opt
    assert opt.noslip_iterations == 0
    assert opt.timestep == TIMESTEP
    assert env.control_timestep() == pytest.approx(CONTROL_TIMESTEP)


def test_the_task_holds_the_arena_the_arm_and_the_ball(env):
    task = env.task
    assert isinstance(task.root_entity, TableTennisArena)
    assert isinstance(task.arm, Arm) and isinstance(task.ball, Ball)
    assert task.arm.parent is task.root_entity and task.ball.parent is task.root_entity
    m = env.physics.model
    assert m.joint("arm/j1").id >= 0 and m.geom("arm/paddle").id >= 0 and m.geom("ball/ball").id >= 0
    assert m.joint("ball/").type == mujoco.mjtJoint.mjJNT_FREE
    physics = env.physics
    np.testing.assert_array_equal(physics.bind(task.root_entity.mount).xpos, physics.named.data.xpos["arm/base"])


def _numeric_fields(model):
    """Every array of a compiled model except the name tables (compared apart)."""
    fields = {}
    for key in dir(model):
        if key.startswith("_") or key.startswith("name_") or key == "names_map":
            continue
        value = getattr(model, key)
        if isinstance(value, np.ndarray):
            fields[key] = value
    return fields


def test_composer_and_fast_path_compile_the_same_model(env):
    composer, fast = env.physics.model.ptr, Simulator().model
    a, b = _numeric_fields(composer), _numeric_fields(fast)
    assert len(a) > 400 and a.keys() == b.keys()
    different = [k for k in a if a[k].shape != b[k].shape or not np.array_equal(a[k], b[k], equal_nan=True)]
    assert different == []
    for kind, count in (("body", "nbody"), ("joint", "njnt"), ("geom", "ngeom"), ("site", "nsite"),
                        ("actuator", "nu"), ("pair", "npair")):
        names = [getattr(composer, kind)(i).name for i in range(getattr(composer, count))]
        assert names == [getattr(fast, kind)(i).name for i in range(len(names))]  # one model, one set of names


def test_composer_and_fast_path_give_identical_trajectories(env):
    ts = env.reset()
    position, velocity = env.task.last_throw
    sim = Simulator()
    sim.reset(position, velocity, q=HOME)
    substeps = round(CONTROL_TIMESTEP / TIMESTEP)
    n = 0
    while not ts.last():
        o = ts.observation
        ts = env.step(_pd(o["joint_positions"], o["joint_velocities"]))
        sim.step(_pd(sim.joint_positions(), sim.joint_velocities()), substeps)
        np.testing.assert_array_equal(ts.observation["ball_position"], sim.ball_position())
        np.testing.assert_array_equal(ts.observation["joint_positions"], sim.joint_positions())
        n += 1
    decided = env.task.outcome is not None  # the referee ends the episode at the ball's first bounce
    assert decided == (n * CONTROL_TIMESTEP < 1.5 - 1e-9) and n > 100
    assert env.physics.data.time == pytest.approx(sim.time)


def test_same_seed_same_episodes():
    a, b, c = make_env(3), make_env(3), make_env(4)
    throws = []
    for e in (a, b, c):
        e.reset()
        first = e.task.last_throw
        e.reset()
        throws.append((first, e.task.last_throw))
    np.testing.assert_array_equal(throws[0][0][0], throws[1][0][0])
    np.testing.assert_array_equal(throws[0][1][1], throws[1][1][1])
    assert not np.array_equal(throws[0][0][0], throws[0][1][0])  # episodes differ
    assert not np.array_equal(throws[0][0][0], throws[2][0][0])  # seeds differ


def test_set_next_throw(env):
    env.task.set_next_throw([-0.5, -2.0, 1.8], [0.0, 3.0, 2.5])
    ts = env.reset()
    np.testing.assert_array_equal(ts.observation["ball_position"], [-0.5, -2.0, 1.8])
    with pytest.raises(ValueError, match="throw"):
        env.task.set_next_throw([0, 0], [0, 0, 0])


@pytest.mark.parametrize("bad", [np.full(6, np.nan), np.zeros(5)])
def test_bad_actions_raise(env, bad):
    env.reset()
    with pytest.raises(ValueError, match="action"):
        env.step(bad)


def test_bad_control_timestep():
    with pytest.raises(ValueError, match="multiple"):
        make_env(0, control_timestep=1e-3)


def test_a_simulator_on_the_composer_physics_resolves_the_prefixed_names(env):
    env.reset()
    sim = Simulator.from_physics(env.physics)
    ours = Simulator()
    for s in (sim, ours):
        s.reset([-0.5, -2.0, 1.8], [0.0, 3.0, 2.5], q=HOME)
        s.step(np.full(6, 0.5), 600)
    np.testing.assert_array_equal(sim.ball_position(), ours.ball_position())
    np.testing.assert_array_equal(sim.joint_positions(), ours.joint_positions())
    np.testing.assert_array_equal(sim.paddle_pose()[0], ours.paddle_pose()[0])


def test_the_environment_is_built_from_the_robot_spec():
    narrow = dataclasses.replace(BIOROB, q_min=Q_MIN / 2, q_max=Q_MAX / 2, park=BIOROB.home)  # PARK is outside
    env = make_env(0, robot=narrow)
    np.testing.assert_array_equal(env.physics.named.model.jnt_range["arm/j2"], [Q_MIN[1] / 2, Q_MAX[1] / 2])
    assert env.task.robot is narrow
    ts = env.reset()
    np.testing.assert_array_equal(ts.observation["joint_positions"], HOME)
    with pytest.raises(ValueError, match="no simulated body"):
        make_env(0, robot=ONE_DOF)
    with pytest.raises(ValueError, match="home .* is outside the joint limits"):
        make_env(0, robot=BIOROB.with_limits(q_min=np.full(6, 0.6)))
    with pytest.raises(ValueError, match="outside robot biorob's joint limits"):
        TableTennisTask(q0=np.full(6, 2.6))


def test_the_viewer_policy_environment_steps():
    """The environment ``python -m rskills.sim.environment`` opens in the viewer constructs and steps (no display
    here, so the viewer itself is not opened)."""
    env = make_env(1)
    env.reset()
    for _ in range(30):
        ts = env.step(np.zeros(6))
    assert ts.mid() and env.physics.data.time == pytest.approx(30 * CONTROL_TIMESTEP)
    assert all(np.all(np.isfinite(v)) for v in ts.observation.values())
