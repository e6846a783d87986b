"""The world's one model builder: dm_control composer entities :class:`TableTennisArena`, :class:`Arm`, :class:`Ball`.

:func:`build_world` attaches the arm at the arena's ``arm_mount`` site and the ball as a free entity, and adds the
ball's contact ``<pair>``s (:func:`rskills.sim.world.ball_pairs` of the arm's geoms) to the arena. The composer task
(:mod:`rskills.sim.environment`) holds it; the fast path (:class:`rskills.sim.Simulator`) compiles it
(:func:`compile_world`) exactly as composer does, so both run one model with one set of names: attached entities'
names carry their model's prefix (``arm/j1``, ``arm/paddle``, ``ball/ball``; the ball's free joint is ``ball/``),
:mod:`rskills.sim.index`.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import mujoco
from dm_control import composer, mjcf

from rskills.sim import index, world
from rskills.sim.robots import BIOROB
from rskills.sim.spec import RobotSpec

ARENA_GEOMS = ("table", "net", "floor")
"""The arena's geoms that the ball can touch."""


class TableTennisArena(composer.Arena):
    """Floor, ITTF table and net, light and camera, and the world's options (:func:`world.arena_xml`).

    Not composer's default arena: that one sets ``noslip_iterations = 5``, which makes stepping ten times slower.
    """

    def _build(self, name: str | None = None) -> None:
        self._mjcf_root = mjcf.from_xml_string(world.arena_xml())
        if name:
            self._mjcf_root.model = name
        self.mount = self._mjcf_root.find("site", "arm_mount")
        self.geoms = {g: self._mjcf_root.find("geom", g) for g in ARENA_GEOMS}


class Arm(composer.Entity):
    """The robot's arm with its paddle, built from a :class:`RobotSpec` by its model's builder
    (``robot.model.build``: :func:`rskills.sim.arm.arm_model`, :func:`rskills.sim.jaco.jaco_model`).

    Attributes
    ----------
    robot : RobotSpec
    joints, actuators : tuple of mjcf elements
        The robot's joints and their torque motors (``robot.names``: ``j1``…``j6``, ``a1``…``a6`` on the BioRob).
    geoms : dict of str → mjcf element
        The geoms the ball can touch (``robot.names.geoms``), by name.
    paddle_centre : mjcf element
        The tool-frame site at the paddle's centre.
    """

    def _build(self, robot: RobotSpec) -> None:
        self.robot = robot
        self._mjcf_root = robot.model.build(robot)
        if self._mjcf_root.model != index.ARM:
            raise ValueError(f"robot {robot.name}: the arm's MJCF model must be named {index.ARM!r}, got "
                             f"{self._mjcf_root.model!r}")
        names = robot.names
        self.joints = tuple(self._mjcf_root.find("joint", j) for j in names.joints)
        self.actuators = tuple(self._mjcf_root.find("actuator", a) for a in names.actuators)
        self.geoms = {g: self._mjcf_root.find("geom", g) for g in names.geoms}
        self.paddle_centre = self._mjcf_root.find("site", "paddle_centre")

    @property
    def mjcf_model(self):
        return self._mjcf_root


class Ball(composer.Entity):
    """A regulation table-tennis ball (:func:`rskills.sim.world.ball_xml`); attach it with ``add_free_entity``."""

    def _build(self) -> None:
        self._mjcf_root = mjcf.from_xml_string(world.ball_xml())
        self._mjcf_root.model = index.BALL
        self.geom = self._mjcf_root.find("geom", "ball")

    @property
    def mjcf_model(self):
        return self._mjcf_root

    @property
    def free_joint(self):
        """The free joint of the ball's attachment frame (once attached)."""
        return mjcf.get_frame_freejoint(self._mjcf_root)


@dataclass(frozen=True)
class World:
    """The composed world: the arena (root entity) holding the arm and the ball."""

    arena: TableTennisArena
    arm: Arm
    ball: Ball


def build_world(robot: RobotSpec) -> World:
    """Compose the table-tennis world for ``robot``: the arena, the arm at its mount, the ball, the ball pairs.

    Parameters
    ----------
    robot : RobotSpec
        A simulated robot (``robot.simulated``).

    Raises
    ------
    ValueError
        If the robot has no MJCF model.
    """
    if not robot.simulated:
        raise ValueError(f"robot {robot.name} has no simulated body (model is None); the simulator needs one of "
                         f"the robots with a model, e.g. 'biorob'")
    arena, arm_entity, ball = TableTennisArena(), Arm(robot), Ball()
    arena.attach(arm_entity, arena.mount)
    frame = arena.add_free_entity(ball)
    frame.pos = world.BALL_PARK
    geoms = {**arena.geoms, **arm_entity.geoms}
    for name, (other, parameters) in world.ball_pairs(robot.names.geoms).items():
        arena.mjcf_model.contact.add("pair", name=name, geom1=ball.geom, geom2=geoms[other],
                                     **world.pair_attributes(parameters))
    return World(arena, arm_entity, ball)


@functools.cache
def _world_source(robot: RobotSpec) -> tuple[str, dict[str, bytes]]:
    model = build_world(robot).arena.mjcf_model
    return model.to_xml_string(), model.get_assets()


def compile_world(robot: RobotSpec = BIOROB) -> mujoco.MjModel:
    """A fresh compiled world for ``robot``: :func:`build_world`'s MJCF and assets (the Jaco's meshes), compiled as
    ``dm_control.mjcf.Physics`` compiles them. The source is cached per spec; each call compiles a new model (the
    simulator writes its actuators' parameters)."""
    xml, assets = _world_source(robot)
    return mujoco.MjModel.from_xml_string(xml, assets)
