"""The Kinova Jaco: dm_control's arm with the paddle, on the fast path and in the composer env; it strikes a ball."""

import numpy as np
import pytest

from rskills.sim import Simulator, jaco, make_env
from rskills.sim import test_set as throws
from rskills.sim.arm import PADDLE_RADIUS, PADDLE_THICKNESS
from rskills.sim.collision import CollisionChecker
from rskills.sim.robots import JACO, get_robot
from rskills.sim.scripted import scripted_swing
from rskills.sim.trial import run_trial
from rskills.sim.world import BASE_POSITION


@pytest.fixture(scope="module")
def jaco_sim():
    return Simulator(robot=JACO)


def _numeric_fields(model):
    return {k: getattr(model, k) for k in dir(model) if not k.startswith(("_", "name_")) and k != "names_map"
            and isinstance(getattr(model, k), np.ndarray)}


def test_the_limits_are_the_real_arms():
    from dm_control.entities.manipulators.kinova import jaco_arm

    real = jaco_arm.JacoArm()
    np.testing.assert_array_equal([a.ctrlrange[1] for a in real.actuators], JACO.qd_max)  # its velocity servos
    np.testing.assert_array_equal([a.forcerange[1] for a in real.actuators], JACO.effort_limit)
    np.testing.assert_array_equal([real.joints[i].range for i in (1, 2)],
                                  np.column_stack([JACO.q_min[1:3], JACO.q_max[1:3]]))
    assert get_robot("jaco") is JACO and JACO.dofs == 6 and JACO.simulated


def test_the_fast_path_builds_the_jaco_with_the_paddle_at_the_mount(jaco_sim):
    m = jaco_sim.model
    assert m.nmesh >= 5 and m.nu == 6  # dm_control's meshes; torque motors only
    np.testing.assert_array_equal(m.geom("arm/paddle").size[:2], [PADDLE_RADIUS, PADDLE_THICKNESS / 2])
    np.testing.assert_array_equal(m.actuator_ctrlrange[:, 1], JACO.effort_limit)
    np.testing.assert_array_equal(m.actuator_gainprm[:, 0], np.ones(6))
    joints = [m.joint(f"arm/{j}").id for j in jaco.JOINT_NAMES]
    np.testing.assert_array_equal(m.jnt_range[joints], np.column_stack([JACO.q_min, JACO.q_max]))
    jaco_sim.reset()
    np.testing.assert_allclose(jaco_sim.data.xpos[m.body("arm/b_base").id], BASE_POSITION)
    centre, normal = jaco_sim.paddle_pose()
    assert centre[1] < -0.4 and centre[2] > BASE_POSITION[2] + 0.1 and normal[1] < -0.5  # in front, facing -y
    assert jaco_sim.arm_collisions() == []
    jaco_sim.reset(q=JACO.park)
    assert jaco_sim.paddle_pose()[0][0] > 0.4 and jaco_sim.arm_collisions() == []  # turned away toward +x


def test_the_composer_env_constructs_steps_and_compiles_the_fast_paths_model(jaco_sim):
    env = make_env(3, robot=JACO)
    np.testing.assert_array_equal(env.action_spec().maximum, JACO.effort_limit)
    ts = env.reset()
    np.testing.assert_array_equal(ts.observation["joint_positions"], JACO.home)
    for _ in range(20):
        o = ts.observation
        ts = env.step(100.0 * (np.array(JACO.home) - o["joint_positions"]) - 2.0 * o["joint_velocities"])
    assert np.all(np.isfinite(ts.observation["joint_positions"]))
    composer, fast = env.physics.model.ptr, jaco_sim.model
    a, b = _numeric_fields(composer), _numeric_fields(fast)
    assert a.keys() == b.keys()
    assert [k for k in a if a[k].shape != b[k].shape or not np.array_equal(a[k], b[k], equal_nan=True)] == []
    names = [composer.joint(i).name for i in range(composer.njnt)]
    assert names == [fast.joint(i).name for i in range(fast.njnt)]


def test_a_scripted_swing_of_the_jaco_returns_a_known_ball(jaco_sim):
    p, v = throws(1)
    strike = scripted_swing(jaco_sim, (p[0], v[0]))
    assert strike.aim_error < 0.01
    assert np.all(np.abs(strike.swing.qd) <= np.array(JACO.qd_max) + 1e-6)
    outcome = run_trial(jaco_sim, (p[0], v[0]), strike.swing, strike.t_start)
    # measured: hit, returned to the far half; tracking error 0.7 mrad, no torque clipped
    assert outcome.executed and outcome.hit and outcome.success and outcome.returned
    assert np.max(outcome.max_error) < 2e-3 and outcome.clipped_fraction == 0.0


def test_the_collision_check_sees_the_jacos_links_and_paddle(jaco_sim):
    checker = CollisionChecker(jaco_sim.model, robot=JACO)
    assert checker.pose(JACO.home) == []
    low = np.array(JACO.home)
    low[1] = 4.2  # the upper arm leans down: the paddle touches the table first (measured, 1.7 cm deep)...
    assert [c[:2] for c in checker.pose(low)] == [("arm/paddle", "table")]
    low[1] = 4.6  # ... then the handle and the wrist's meshes
    assert {("arm/handle", "table"), ("arm/link_5", "table")} <= {tuple(sorted(c[:2])) for c in checker.pose(low)}
    ids = {jaco_sim.model.geom(f"arm/{g}").id for g in jaco.GEOM_NAMES}
    assert set(jaco_sim.index.arm_geoms.tolist()) == ids and jaco_sim.model.geom("arm/base").contype == 0


def test_the_jaco_model_refuses_another_robot():
    from rskills.sim.robots import BIOROB

    with pytest.raises(ValueError, match="the Jaco arm needs model 'jaco'"):
        jaco.jaco_model(BIOROB)
