"""What the simulator needs to know of a robot: :class:`RobotSpec` (limits, poses) and its :class:`ArmModel`.

Each robot's values and MJCF live together (:mod:`rskills.sim.arm` for the BioRob, :mod:`rskills.sim.jaco` for
the Jaco), each module defining its spec; :mod:`rskills.sim.robots` is the registry. A config may override a spec's
limits (:meth:`RobotSpec.with_limits`); the result is checked like any spec.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np


@dataclass(frozen=True)
class ArmNames:
    """The names of an MJCF arm's elements that the simulator looks up, as the arm's own model names them
    (attached to the world they carry the entity's prefix, ``arm/j1``: :mod:`rskills.sim.index`).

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


@dataclass(frozen=True)
class ArmModel:
    """An MJCF arm the simulator can build.

    Attributes
    ----------
    name : str
        Its name (``"biorob"``, ``"jaco"``).
    names : ArmNames
        The elements the simulator looks up.
    build : callable
        ``build(robot) -> dm_control.mjcf.RootElement``: the arm's model (named ``arm``) with ``robot``'s limits.
    """

    name: str
    names: ArmNames
    build: Callable[[Any], Any]

    def __repr__(self) -> str:
        return f"ArmModel({self.name!r})"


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
    model : ArmModel or None
        The MJCF arm that simulates the robot (its builder and element names); None for a robot that is only a set of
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
    model: ArmModel | None = None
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
        if self.model is not None and not isinstance(self.model, ArmModel):
            raise ValueError(f"robot {name}: model must be an ArmModel (an MJCF builder and its element names), "
                             f"got {self.model!r}")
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
        """The MJCF arm's element names (``model.names``).

        Raises
        ------
        ValueError
            If the robot has no simulated body.
        """
        if self.model is None:
            raise ValueError(f"robot {self.name} has no simulated body (model is None), hence no joint names")
        return self.model.names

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
