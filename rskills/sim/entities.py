"""The world as dm_control composer entities: :class:`TableTennisArena`, :class:`Arm`, :class:`Ball`.

:func:`build_world` attaches the arm at the arena's ``arm_mount`` site and the ball as a free entity, and adds the
ball's contact ``<pair>``s (:func:`rskills.sim.world.ball_pairs` of the arm's geoms) to the arena. The composer task
(:mod:`rskills.sim.environment`) and the fast path (:func:`rskills.sim.world.world_xml`, via :func:`flat_xml`)
are both built from it, so they compile the same model. Attached entities' names carry their model's prefix
(``arm/j1``, ``arm/paddle``, ``ball/ball``; the ball's attachment frame and its free joint are ``ball/``);
:func:`flat_xml` removes the prefixes for the fast path.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from dm_control import composer, mjcf

from rskills.sim import arm, jaco, world
from rskills.sim.robots import RobotSpec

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
    """The robot's arm with its paddle, built from a :class:`RobotSpec` (:func:`rskills.sim.arm.arm_xml` for the
    BioRob, :func:`rskills.sim.jaco.jaco_model` for the Jaco).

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
        if robot.model == "jaco":
            self._mjcf_root = jaco.jaco_model(robot)
        else:
            self._mjcf_root = mjcf.from_xml_string(arm.arm_xml(robot))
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


def flat_xml(arena: composer.Arena) -> str:
    """The arena's composed MJCF with the attached entities' name prefixes removed (names only; same physics).

    Every attribute value that starts with an attached model's prefix (names and references alike: ``name``,
    ``joint``, ``geom1``, ``class``…) is renamed by :func:`rskills.sim.world.flat_name`; file names are left
    alone. MuJoCo refuses the result if two elements of a kind end up with the same name.
    """
    scopes = tuple(e.mjcf_model.model for e in arena.iter_entities(exclude_self=True))
    pattern = re.compile(r'(\s(?!file=)[\w]+=")((?:' + "|".join(map(re.escape, scopes)) + r')/[^"]*)"')
    xml = arena.mjcf_model.to_xml_string()
    return pattern.sub(lambda m: f'{m.group(1)}{world.flat_name(m.group(2), scopes)}"', xml)
