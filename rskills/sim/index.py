"""Where the simulator's elements are in a compiled world: :class:`WorldIndex`, resolved once per model.

The world is composed of entities (:func:`rskills.sim.entities.build_world`) and compiled as composed, so an
attached entity's elements carry its model's name as a prefix: the arm's joint ``j1`` is ``arm/j1``, the ball's
geom ``ball/ball``, the ball's free joint (its attachment frame's) ``ball/``; the arena's own geoms (``table``,
``net``, ``floor``) have none. The fast path and the composer task compile the same model, names included.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from rskills.sim import world
from rskills.sim.spec import RobotSpec

ARM = "arm"
"""The arm entity's model name (its elements' prefix)."""
BALL = "ball"
"""The ball entity's model name."""
BALL_JOINT = f"{BALL}/"
"""The ball's free joint (the attachment frame's, unnamed inside the entity)."""
BALL_GEOM = f"{BALL}/ball"
SURFACES = ("table", "net", "floor")
"""The arena's geoms the ball bounces on."""


def arm_element(name: str) -> str:
    """The compiled world's name of the arm's element ``name`` (``"j1"`` → ``"arm/j1"``)."""
    return f"{ARM}/{name}"


@dataclass(frozen=True)
class WorldIndex:
    """Addresses and ids of the elements the simulator reads and writes, for one compiled world and robot.

    Attributes
    ----------
    qadr, vadr : (dofs,) int arrays
        The arm joints' ``qpos`` and ``qvel`` addresses, base to tool.
    act : (dofs,) int array
        The joints' torque motors.
    ball_qadr, ball_vadr : int
        The ball's free joint: position (3) then quaternion (4) in ``qpos``; velocity (3) and spin (3) in ``qvel``.
    paddle_site, paddle_geom, ball_geom : int
    arm_geoms : (G,) int array
        The arm geoms that collide (``robot.names.geoms``).
    chain : (B,) int array
        The arm's bodies base to last link (``robot.names.bodies``).
    surfaces : dict of int → str
        The table's, net's and floor's geom ids and names.
    """

    qadr: np.ndarray
    vadr: np.ndarray
    act: np.ndarray
    ball_qadr: int
    ball_vadr: int
    paddle_site: int
    paddle_geom: int
    ball_geom: int
    arm_geoms: np.ndarray
    chain: np.ndarray
    surfaces: dict[int, str]

    @classmethod
    def of(cls, model: mujoco.MjModel, robot: RobotSpec) -> WorldIndex:
        """Resolve ``robot``'s elements (``robot.names``) and the ball's in ``model``.

        Raises
        ------
        KeyError
            If ``model`` lacks one of them (it is not a world of ``robot``).
        """
        names = robot.names
        joints = [model.joint(arm_element(j)) for j in names.joints]
        ball = model.joint(BALL_JOINT)
        return cls(np.array([j.qposadr[0] for j in joints]), np.array([j.dofadr[0] for j in joints]),
                   np.array([model.actuator(arm_element(a)).id for a in names.actuators]),
                   int(ball.qposadr[0]), int(ball.dofadr[0]), model.site(arm_element("paddle_centre")).id,
                   model.geom(arm_element("paddle")).id, model.geom(BALL_GEOM).id,
                   np.array([model.geom(arm_element(g)).id for g in names.geoms]),
                   np.array([model.body(arm_element(b)).id for b in names.bodies]),
                   {model.geom(g).id: g for g in SURFACES})

    def park_ball(self, data: mujoco.MjData) -> None:
        """Put the ball of a scratch ``data`` :data:`world.FAR_AWAY` (no contacts with it), unrotated."""
        data.qpos[self.ball_qadr:self.ball_qadr + 3] = world.FAR_AWAY
        data.qpos[self.ball_qadr + 3:self.ball_qadr + 7] = (1.0, 0.0, 0.0, 0.0)
