"""The registry of known robots: the BioRob (:mod:`rskills.sim.arm`), the Jaco (:mod:`rskills.sim.jaco`) and the
single joint of the imitation experiments. A robot is a :class:`~rskills.sim.spec.RobotSpec`.
"""

from __future__ import annotations

from rskills.sim.arm import BIOROB
from rskills.sim.jaco import JACO
from rskills.sim.spec import RobotSpec

__all__ = ["BIOROB", "JACO", "ONE_DOF", "ROBOTS", "RobotSpec", "get_robot"]

ONE_DOF = RobotSpec(name="one_dof", q_min=(-2.0,), q_max=(2.0,), qd_max=(50.0,), effort_limit=None, home=(0.0,))
"""The single joint of the imitation experiments (Figs. 3–8); not simulated. Its limits describe the joint;
each figure states the limits its QP enforces (Fig. 5: ±2.0 rad)."""

ROBOTS: dict[str, RobotSpec] = {r.name: r for r in (BIOROB, JACO, ONE_DOF)}
"""Known robots by name."""


def get_robot(name: str) -> RobotSpec:
    """The registered robot ``name``.

    Raises
    ------
    ValueError
        If no robot of that name is registered (the message lists the known ones).
    """
    if name not in ROBOTS:
        raise ValueError(f"unknown robot {name!r}; known robots: {sorted(ROBOTS)}")
    return ROBOTS[name]
