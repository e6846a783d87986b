"""Robot descriptions: the registry, one source of the BioRob's values, and clear errors for bad specs."""

import dataclasses

import numpy as np
import pytest

from rskills.sim import arm
from rskills.sim.robots import BIOROB, ONE_DOF, ROBOTS, RobotSpec, get_robot


def test_the_biorob_is_built_from_the_arm_constants():
    np.testing.assert_array_equal(BIOROB.q_min, arm.Q_MIN)
    np.testing.assert_array_equal(BIOROB.q_max, arm.Q_MAX)
    np.testing.assert_array_equal(BIOROB.qd_max, np.full(6, arm.VELOCITY_LIMIT))
    np.testing.assert_array_equal(BIOROB.effort_limit, arm.EFFORT_LIMIT)
    np.testing.assert_array_equal(BIOROB.home, arm.HOME)
    assert BIOROB.dofs == 6 and BIOROB.simulated
    assert ONE_DOF.dofs == 1 and not ONE_DOF.simulated


def test_registry_and_unknown_names():
    assert get_robot("biorob") is BIOROB and set(ROBOTS) == {"biorob", "jaco", "one_dof"}
    with pytest.raises(ValueError, match=r"unknown robot 'kuka'.*biorob"):
        get_robot("kuka")


def test_specs_are_immutable_hashable_values():
    same = BIOROB.with_limits(qd_max=BIOROB.qd_max)
    assert same == BIOROB and hash(same) == hash(BIOROB)
    faster = BIOROB.with_limits(qd_max=[6.0] * 6)
    assert faster != BIOROB and faster.qd_max == (6.0,) * 6 and faster.q_min == BIOROB.q_min
    with pytest.raises(dataclasses.FrozenInstanceError):
        BIOROB.name = "other"


@pytest.mark.parametrize(("change", "message"), [
    ({"q_min": [-1.0] * 5}, r"one value per joint; got lengths \{'q_min': 5, 'q_max': 6"),
    ({"qd_max": [1.0] * 7}, "'qd_max': 7"),
    ({"q_max": list(arm.Q_MIN)}, r"q_min must be below q_max.*joints \[0, 1, 2, 3, 4, 5\]"),
    ({"qd_max": [1.0, 1.0, 0.0, 1.0, 1.0, 1.0]}, "qd_max must be positive"),
    ({"qd_max": [1.0, 1.0, -2.0, 1.0, 1.0, 1.0]}, "qd_max must be positive"),
    ({"q_min": [np.nan] * 6}, "q_min must be finite"),
])
def test_bad_limits_are_refused_with_the_reason(change, message):
    with pytest.raises(ValueError, match=message):
        BIOROB.with_limits(**change)


def test_other_bad_specs():
    base = dict(name="r", q_min=[-1.0], q_max=[1.0], qd_max=[1.0], effort_limit=[1.0], home=[0.0])
    RobotSpec(**base)  # valid
    with pytest.raises(ValueError, match="home .* outside the joint limits"):
        RobotSpec(**{**base, "home": [1.5]})
    with pytest.raises(ValueError, match="effort_limit must be positive"):
        RobotSpec(**{**base, "effort_limit": [0.0]})
    with pytest.raises(ValueError, match="model must be an ArmModel"):
        RobotSpec(**base, model="ur5")
    with pytest.raises(ValueError, match="needs effort limits"):
        RobotSpec(**{**base, "effort_limit": None}, model=arm.MODEL)
    with pytest.raises(ValueError, match="name"):
        RobotSpec(**{**base, "name": ""})
