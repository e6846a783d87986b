"""Robot descriptions: :class:`RobotSpec` (limits, home pose, which MJCF arm) and the registry of known robots.

The values of each robot live in one place: the BioRob's in :mod:`rskills.sim.arm` (the thesis code's numbers),
from which :data:`BIOROB` is built. A config may override a spec's limits (:meth:`RobotSpec.with_limits`); the
result is checked like any spec. The simulator builds its arm from a spec
(:func:`rskills.sim.world.world_xml`, ``Simulator(robot=...)``, ``make_env(robot=...)``).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from rskills.sim import arm, jaco


@dataclass(frozen=True)
class ArmNames:
    """The names of an MJCF arm's elements that the simulator looks up (flat names, without ``arm/``).

    Attributes
    ----------
    joints, actuators : tuple of str, (dofs,)
        Hinge joints base to tool, and the torque motor of each (same order).
    bodies : tuple of str
        The kinematic chain from the base to the last link (for the arm's polyline in the viewer).
    geoms : tuple of str
        The arm geoms that collide (each gets a ball ``<pair>``); must include ``"paddle"``.
    """

    joints: tuple[str, ...]
    actuators: tuple[str, ...]
    bodies: tuple[str, ...]
    geoms: tuple[str, ...]


MODEL_NAMES: dict[str, ArmNames] = {
    "biorob": ArmNames(arm.JOINT_NAMES, arm.ACTUATOR_NAMES, ("base", *arm.ARM_BODY_NAMES), arm.ARM_GEOM_NAMES),
    "jaco": ArmNames(jaco.JOINT_NAMES, jaco.ACTUATOR_NAMES, jaco.BODY_NAMES, jaco.GEOM_NAMES),
}
"""Element names of each MJCF arm the simulator can build (:class:`rskills.sim.entities.Arm`)."""
MODELS = tuple(MODEL_NAMES)
"""MJCF arms the simulator can build."""


def _floats(name: str, values, robot: str) -> tuple[float, ...]:
    array = np.asarray(values, dtype=float)
    if array.ndim != 1 or array.size == 0:
        raise ValueError(f"robot {robot}: {name} must be a non-empty list of numbers, got {values!r}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"robot {robot}: {name} must be finite, got {values!r}")
    return tuple(float(v) for v in array)


@dataclass(frozen=True)
class RobotSpec:
    """A robot: its joints' limits, its home pose and the MJCF arm that simulates it.

    Immutable and hashable (the arrays are stored as tuples of floats), so that a world built from a spec can
    be cached per spec. Every field is checked on construction.

    Attributes
    ----------
    name : str
        Registry name (``"biorob"``).
    q_min, q_max : tuple of float, (dofs,)
        Joint position limits [rad]; ``q_min < q_max`` joint by joint.
    qd_max : tuple of float, (dofs,)
        Joint velocity limits [rad/s], positive. MuJoCo does not enforce them; planners and controllers must.
    effort_limit : tuple of float, (dofs,), or None
        Joint torque limits [N·m], positive (the actuators' ``ctrlrange`` and ``forcerange``); None for a robot
        without a simulated body.
    home : tuple of float, (dofs,)
        Rest pose [rad] at the start of an episode, within the limits.
    model : str or None
        Which MJCF arm simulates the robot (one of :data:`MODELS`); None for a robot that is only a set of
        joint limits (the single joint of the imitation experiments).
    park : tuple of float, (dofs,), or None
        A pose [rad] out of the balls' way, for ball-only flights; None: the home pose.
    """

    name: str
    q_min: tuple[float, ...]
    q_max: tuple[float, ...]
    qd_max: tuple[float, ...]
    effort_limit: tuple[float, ...] | None
    home: tuple[float, ...]
    model: str | None = None
    park: tuple[float, ...] | None = None

    def __post_init__(self) -> None:
        name = self.name
        if not isinstance(name, str) or not name:
            raise ValueError(f"a robot's name must be a non-empty string, got {name!r}")
        if self.park is None:
            object.__setattr__(self, "park", self.home)
        fields = {f: _floats(f, getattr(self, f), name) for f in ("q_min", "q_max", "qd_max", "home", "park")}
        if self.effort_limit is not None:
            fields["effort_limit"] = _floats("effort_limit", self.effort_limit, name)
        lengths = {field: len(values) for field, values in fields.items()}
        if len(set(lengths.values())) != 1:
            raise ValueError(f"robot {name}: every limit and the home pose need one value per joint; got lengths "
                             f"{lengths}")
        for field, values in fields.items():
            object.__setattr__(self, field, values)
        q_min, q_max = np.array(self.q_min), np.array(self.q_max)
        if np.any(q_min >= q_max):
            bad = np.flatnonzero(q_min >= q_max)
            raise ValueError(f"robot {name}: q_min must be below q_max for every joint; joints {bad.tolist()} have "
                             f"q_min {q_min[bad].tolist()} >= q_max {q_max[bad].tolist()}")
        for field in ("qd_max", "effort_limit"):
            values = getattr(self, field)
            if values is not None and min(values) <= 0:
                raise ValueError(f"robot {name}: {field} must be positive, got {list(values)}")
        for field in ("home", "park"):
            pose = np.array(getattr(self, field))
            if np.any(pose < q_min) or np.any(pose > q_max):
                raise ValueError(f"robot {name}: {field} {pose.tolist()} is outside the joint limits "
                                 f"[{list(self.q_min)}, {list(self.q_max)}]")
        if self.model is not None and self.model not in MODELS:
            raise ValueError(f"robot {name}: unknown MJCF model {self.model!r}; known: {list(MODELS)}")
        if self.model is not None and self.effort_limit is None:
            raise ValueError(f"robot {name}: a simulated robot needs effort limits")

    @property
    def dofs(self) -> int:
        """Number of joints."""
        return len(self.q_min)

    @property
    def simulated(self) -> bool:
        """Whether the simulator can build this robot (it has an MJCF model)."""
        return self.model is not None

    @property
    def names(self) -> ArmNames:
        """The MJCF arm's element names (:data:`MODEL_NAMES`).

        Raises
        ------
        ValueError
            If the robot has no simulated body.
        """
        if self.model is None:
            raise ValueError(f"robot {self.name} has no simulated body (model is None), hence no joint names")
        return MODEL_NAMES[self.model]

    @property
    def velocity_limit(self) -> np.ndarray:
        """``qd_max`` as an array [rad/s], (dofs,)."""
        return np.array(self.qd_max)

    @property
    def effort(self) -> np.ndarray:
        """``effort_limit`` as an array [N·m], (dofs,) (a robot without a simulated body has none: ValueError)."""
        if self.effort_limit is None:
            raise ValueError(f"robot {self.name} has no effort limits")
        return np.array(self.effort_limit)

    @property
    def lower(self) -> np.ndarray:
        """``q_min`` as an array [rad], (dofs,)."""
        return np.array(self.q_min)

    @property
    def upper(self) -> np.ndarray:
        """``q_max`` as an array [rad], (dofs,)."""
        return np.array(self.q_max)

    def with_limits(self, *, q_min: Sequence[float] | None = None, q_max: Sequence[float] | None = None,
                    qd_max: Sequence[float] | None = None) -> RobotSpec:
        """This robot with some limits replaced (None keeps the robot's own); checked like any spec."""
        changes = {k: v for k, v in (("q_min", q_min), ("q_max", q_max), ("qd_max", qd_max)) if v is not None}
        return dataclasses.replace(self, **changes)


BIOROB = RobotSpec(name="biorob", q_min=arm.Q_MIN, q_max=arm.Q_MAX, qd_max=(arm.VELOCITY_LIMIT,) * 6,
                   effort_limit=arm.EFFORT_LIMIT, home=arm.HOME, model="biorob", park=arm.PARK)
"""The BioRob X6 of the thesis (values from :mod:`rskills.sim.arm`)."""

JACO = RobotSpec(name="jaco", q_min=jaco.Q_MIN, q_max=jaco.Q_MAX, qd_max=jaco.VELOCITY_LIMIT,
                 effort_limit=jaco.EFFORT_LIMIT, home=jaco.HOME, model="jaco", park=jaco.PARK)
"""The Kinova Jaco (dm_control's arm) with the paddle, at its real velocity and torque limits
(:mod:`rskills.sim.jaco`)."""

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
