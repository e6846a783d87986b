"""The dm_control composer environment of the world: :class:`TableTennisTask` and ``make_env``.

The task holds the composed world of :func:`rskills.sim.entities.build_world`: the arena (table, net, floor,
light, camera and the world's own ``<option>``) as the root entity, the arm with its paddle attached at the arena's
``arm_mount`` site and the ball attached as a free entity. Attached names carry their entity's prefix
(``arm/j1``, ``ball/ball``). The fast path (:class:`rskills.sim.Simulator`) compiles the same world with flat
names, so both run the same model (``tests/sim/test_environment.py``).

The task owns the episode: each reset draws a throw from its :class:`Thrower` (with a ``numpy.random.Generator``
seeded from the environment's random state) and puts the arm at rest at the robot's home pose; each control step
applies the action, six joint torques [N·m], for ``control_timestep / TIMESTEP`` physics steps. Observations:
``joint_positions`` (6,) [rad], ``joint_velocities`` (6,) [rad/s], ``ball_position`` (3,) [m],
``ball_velocity`` (3,) [m/s].

dm_control's viewer opens it (needs a display)::

    python -m rskills.sim.environment [seed]
"""

from __future__ import annotations

import collections
import sys

import numpy as np
from dm_control import composer
from dm_control.composer.observation import observable

from rskills.sim import robots, world
from rskills.sim.entities import TableTennisArena, build_world
from rskills.sim.robots import RobotSpec
from rskills.sim.thrower import Thrower

__all__ = ["CONTROL_TIMESTEP", "TIME_LIMIT", "TableTennisArena", "TableTennisTask", "make_env"]

CONTROL_TIMESTEP = 1.0 / 600.0
"""Default control period [s]: four physics steps, five control steps per 1/120 s camera frame."""
TIME_LIMIT = 1.5
"""Default episode length [s]."""


class TableTennisTask(composer.Task):
    """One throw per episode; the agent sends joint torques.

    Parameters
    ----------
    thrower : Thrower, optional
        Launch distribution; default the thesis one.
    control_timestep : float
        Control period [s]; a multiple of :data:`world.TIMESTEP`.
    q0 : (6,) array, optional
        Arm pose at the start of each episode [rad] (at rest); default the robot's home pose.
    robot : RobotSpec, optional
        The simulated robot; default :data:`robots.BIOROB`.
    """

    def __init__(self, thrower: Thrower | None = None, control_timestep: float = CONTROL_TIMESTEP,
                 q0=None, robot: RobotSpec | None = None):
        self.robot = robots.BIOROB if robot is None else robot
        composed = build_world(self.robot)
        self._arena, self._arm, self._ball = composed.arena, composed.arm, composed.ball
        self._thrower = thrower if thrower is not None else Thrower()
        self._q0 = np.array(self.robot.home if q0 is None else q0, dtype=float)
        if self._q0.shape != (self.robot.dofs,):
            raise ValueError(f"q0 must have shape ({self.robot.dofs},), got {self._q0.shape}")
        if np.any(self._q0 < self.robot.lower) or np.any(self._q0 > self.robot.upper):
            raise ValueError(f"q0 {self._q0} is outside robot {self.robot.name}'s joint limits")
        substeps = control_timestep / world.TIMESTEP
        if not np.isclose(substeps, round(substeps), rtol=0, atol=1e-9) or round(substeps) < 1:
            raise ValueError(f"control_timestep {control_timestep} s is not a multiple of {world.TIMESTEP} s")
        self.set_timesteps(control_timestep=control_timestep, physics_timestep=world.TIMESTEP)
        ball_joint = self._ball.free_joint
        self._task_observables = collections.OrderedDict(
            joint_positions=observable.MJCFFeature("qpos", self._arm.joints),
            joint_velocities=observable.MJCFFeature("qvel", self._arm.joints),
            ball_position=observable.Generic(lambda physics: np.array(physics.bind(ball_joint).qpos[:3])),
            ball_velocity=observable.Generic(lambda physics: np.array(physics.bind(ball_joint).qvel[:3])))
        for obs in self._task_observables.values():
            obs.enabled = True
        self._next_throw: tuple[np.ndarray, np.ndarray] | None = None
        self.last_throw: tuple[np.ndarray, np.ndarray] | None = None
        """The (position (3,), velocity (3,)) thrown in the current episode."""

    @property
    def root_entity(self) -> TableTennisArena:
        return self._arena

    @property
    def arm(self):
        """The arm entity (:class:`rskills.sim.entities.Arm`)."""
        return self._arm

    @property
    def ball(self):
        """The ball entity (:class:`rskills.sim.entities.Ball`)."""
        return self._ball

    @property
    def task_observables(self):
        return self._task_observables

    def set_next_throw(self, position, velocity) -> None:
        """Use this throw (position (3,) [m], velocity (3,) [m/s]) at the next reset instead of a random one."""
        position, velocity = np.asarray(position, float), np.asarray(velocity, float)
        if position.shape != (3,) or velocity.shape != (3,):
            raise ValueError(f"a throw is a (3,) position and a (3,) velocity, got {position.shape}, "
                             f"{velocity.shape}")
        self._next_throw = (position.copy(), velocity.copy())

    def initialize_episode(self, physics, random_state) -> None:
        if self._next_throw is not None:
            position, velocity = self._next_throw
            self._next_throw = None
        else:
            rng = np.random.default_rng(random_state.randint(2**32, dtype=np.uint64))
            position, velocity = self._thrower.sample(rng)
        self.last_throw = (position, velocity)
        physics.bind(self._arm.joints).qpos = self._q0
        physics.bind(self._arm.joints).qvel = 0.0
        ball = physics.bind(self._ball.free_joint)
        ball.qpos = np.concatenate([position, [1.0, 0.0, 0.0, 0.0]])
        ball.qvel = np.concatenate([velocity, np.zeros(3)])

    def before_step(self, physics, action, random_state) -> None:
        action = np.asarray(action, dtype=float)
        if action.shape != (6,):
            raise ValueError(f"the action must be 6 joint torques, shape (6,), got {action.shape}")
        if not np.all(np.isfinite(action)):
            raise ValueError(f"the action must be finite, got {action}")
        physics.bind(self._arm.actuators).ctrl = action

    def get_reward(self, physics) -> float:
        """Zero: success and cost are judged by the referee after the episode, not by a per-step reward."""
        return 0.0


def make_env(seed: int | None = None, *, thrower: Thrower | None = None,
             control_timestep: float = CONTROL_TIMESTEP, time_limit: float = TIME_LIMIT,
             robot: RobotSpec | None = None) -> composer.Environment:
    """A composer environment of the table-tennis world (dm_env API).

    Parameters
    ----------
    seed : int, optional
        Seeds the environment's random state, hence the throws: same seed, same episodes.
    thrower, control_timestep, robot
        See :class:`TableTennisTask`.
    time_limit : float
        Episode length [s].

    Notes
    -----
    ``legacy_step=False`` so that each physics step is one ``mujoco.mj_step``, as on the fast path.
    """
    task = TableTennisTask(thrower=thrower, control_timestep=control_timestep, robot=robot)
    return composer.Environment(task, time_limit=time_limit, random_state=seed, legacy_step=False,
                                strip_singleton_obs_buffer_dim=True)


def launch_viewer(seed: int = 0) -> None:  # pragma: no cover - needs a display
    """Open the environment in dm_control's viewer; the default policy holds the arm at its home pose by PD."""
    from dm_control import viewer

    env = make_env(seed)
    home, spec = env.task.robot.home, env.action_spec()

    def hold(time_step):
        o = time_step.observation
        return np.clip(100.0 * (home - o["joint_positions"]) - 2.0 * o["joint_velocities"], spec.minimum,
                       spec.maximum)

    viewer.launch(env, policy=hold)


if __name__ == "__main__":  # pragma: no cover
    launch_viewer(int(sys.argv[1]) if len(sys.argv) > 1 else 0)
