"""The referee's rule: success = hit, next bounce on the table moving away (either half); returned = far half."""

import numpy as np
import pytest

from rskills.sim.referee import Referee
from rskills.sim.world import NET_Y, TABLE_HEIGHT

AWAY, TOWARD = np.array([0.0, -3.0, -2.0]), np.array([0.0, 3.0, -2.0])
"""Ball velocities [m/s] at a bounce: moving away from the robot (−y) and toward it."""


def _judge(referee: Referee, *, touched: bool, surface: str | None, y: float = -1.8, velocity=AWAY):
    referee.start(hit_step=0)
    referee.t_touch = 0.6 if touched else float("nan")
    if surface is not None:
        referee.bounce = (surface, 0.9, np.array([-0.4, y, TABLE_HEIGHT]), np.asarray(velocity, dtype=float))
    zeros = np.zeros(6)
    return referee.outcome(0.6, np.array([-0.4, -0.35, 1.0]), np.zeros(3), zeros, zeros, zeros, 0.0)


@pytest.fixture(scope="module")
def referee(sim):
    return Referee(sim.model)


@pytest.mark.parametrize(("touched", "surface", "y", "velocity", "success", "returned"), [
    (True, "table_far", -1.8, AWAY, True, True),
    (True, "table_near", -0.6, AWAY, True, False),  # the thesis's rule: on the table, moving away
    (True, "table_far", -1.8, TOWARD, False, False),
    (True, "net", NET_Y, AWAY, False, False),
    (True, "floor", -3.0, AWAY, False, False),
    (True, None, 0.0, AWAY, False, False),
    (False, "table_far", -1.8, AWAY, False, False),  # not hit: never a success
])
def test_success_and_return_rules(referee, touched, surface, y, velocity, success, returned):
    out = _judge(referee, touched=touched, surface=surface, y=y, velocity=velocity)
    assert (out.hit, out.success, out.returned) == (touched, success, returned)
    assert out.record()["returned"] == returned
