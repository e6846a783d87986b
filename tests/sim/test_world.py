"""The world composed of entities: arena, arm at its mount, free ball, and the ball pairs that survive composition."""

import dataclasses

import mujoco
import numpy as np
import pytest

from rskills.perception.ball_model import BALL_MASS
from rskills.sim import arm, contacts, world
from rskills.sim.entities import build_world, compile_world
from rskills.sim.robots import BIOROB, ONE_DOF

BALL_PAIRS = world.ball_pairs(arm.ARM_GEOM_NAMES)


@pytest.fixture(scope="module")
def model():
    return compile_world()


@pytest.mark.parametrize("name", BALL_PAIRS)
def test_every_ball_pair_survives_composition(model, name):
    other, parameters = BALL_PAIRS[name]
    pair = model.pair(name)
    expected = other if other in ("table", "net", "floor") else f"arm/{other}"
    assert {model.geom(pair.geom1[0]).name, model.geom(pair.geom2[0]).name} == {"ball/ball", expected}
    np.testing.assert_array_equal(pair.solref, parameters.solref)
    np.testing.assert_array_equal(pair.friction, parameters.friction)
    np.testing.assert_array_equal(pair.solimp, contacts.SOLIMP)
    assert pair.dim[0] == parameters.condim


def test_the_pairs_are_in_the_composer_model_too():
    composed = build_world(BIOROB).arena.mjcf_model
    pairs = {p.name: (p.geom1.full_identifier, p.geom2.full_identifier) for p in composed.contact.pair}
    assert set(pairs) == set(BALL_PAIRS)
    assert pairs["ball_paddle"] == ("ball/ball", "arm/paddle")
    assert pairs["ball_table"] == ("ball/ball", "table")


def test_the_ball_is_a_free_hollow_shell_parked_on_the_floor(model):
    ball = model.body("ball/")
    assert ball.parentid[0] == 0 and ball.jntnum[0] == 1
    assert model.joint("ball/").type[0] == mujoco.mjtJoint.mjJNT_FREE
    assert ball.mass[0] == pytest.approx(BALL_MASS, rel=1e-12)
    np.testing.assert_allclose(ball.inertia, world.BALL_INERTIA, rtol=1e-12)
    np.testing.assert_array_equal(model.qpos0[model.joint("ball/").qposadr[0]:][:3], world.BALL_PARK)


def test_the_arm_is_mounted_at_the_base_position(model):
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    np.testing.assert_array_equal(data.body("arm/base").xpos, world.BASE_POSITION)
    np.testing.assert_array_equal(data.site("arm_mount").xpos, world.BASE_POSITION)
    assert model.body("arm/base").parentid[0] == model.body("arm/").id  # the attachment frame


def test_the_fast_path_compiles_the_composer_model_itself():
    """One builder: the fast path's model is composer's, names and all (no renaming)."""
    from dm_control import mjcf

    composer = mjcf.Physics.from_mjcf_model(build_world(BIOROB).arena.mjcf_model).model.ptr
    fast = compile_world()
    for kind, count in (("joint", "njnt"), ("geom", "ngeom"), ("body", "nbody"), ("actuator", "nu")):
        assert [getattr(fast, kind)(i).name for i in range(getattr(fast, count))] == \
            [getattr(composer, kind)(i).name for i in range(getattr(composer, count))]
    for field in ("body_mass", "geom_size", "jnt_range", "actuator_ctrlrange", "pair_solref", "qpos0"):
        np.testing.assert_array_equal(getattr(fast, field), getattr(composer, field))
    assert compile_world() is not fast  # a fresh model per call: the simulator writes its actuators


def test_the_world_follows_the_robot_spec():
    narrow = dataclasses.replace(BIOROB, q_min=arm.Q_MIN / 2, q_max=arm.Q_MAX / 2, park=BIOROB.home)  # PARK is outside
    m = compile_world(narrow)
    np.testing.assert_array_equal(m.jnt_range[[m.joint(f"arm/{j}").id for j in arm.JOINT_NAMES]],
                                  np.column_stack([arm.Q_MIN / 2, arm.Q_MAX / 2]))
    with pytest.raises(ValueError, match="one_dof has no simulated body"):
        compile_world(ONE_DOF)
