"""The arm's MJCF is built from the robot's spec: its joint and effort limits reach the compiled model."""

import dataclasses

import mujoco
import numpy as np
import pytest

from rskills.sim import arm
from rskills.sim.robots import BIOROB, ONE_DOF


def _model(robot):
    return mujoco.MjModel.from_xml_string(arm.arm_xml(robot))


def test_limits_come_from_the_spec():
    m = _model(BIOROB)
    np.testing.assert_array_equal(m.jnt_range, np.column_stack([arm.Q_MIN, arm.Q_MAX]))
    np.testing.assert_array_equal(m.actuator_ctrlrange, np.column_stack([-arm.EFFORT_LIMIT, arm.EFFORT_LIMIT]))
    np.testing.assert_array_equal(m.actuator_forcerange, m.actuator_ctrlrange)
    narrow = dataclasses.replace(BIOROB, q_min=arm.Q_MIN / 2, q_max=arm.Q_MAX / 2, park=BIOROB.home)  # PARK is outside
    np.testing.assert_array_equal(_model(narrow).jnt_range, np.column_stack([arm.Q_MIN / 2, arm.Q_MAX / 2]))


def test_names_and_paddle():
    m = _model(BIOROB)
    assert [m.joint(i).name for i in range(m.njnt)] == list(arm.JOINT_NAMES)
    assert [m.actuator(i).name for i in range(m.nu)] == list(arm.ACTUATOR_NAMES)
    assert m.geom("paddle").size[0] == arm.PADDLE_RADIUS and m.geom("paddle").size[1] == arm.PADDLE_THICKNESS / 2
    assert m.site("paddle_centre").id >= 0


def test_a_robot_without_the_biorob_model_is_refused():
    with pytest.raises(ValueError, match="one_dof.*model 'biorob' and 6 joints"):
        arm.arm_xml(ONE_DOF)
