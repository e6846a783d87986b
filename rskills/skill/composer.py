"""The learning loop through the dm_env API: the striker's trials in the composer environment
(``experiment.backend=composer``).

:class:`EnvironmentSimulator` is a :class:`~rskills.sim.Simulator` on a :func:`~rskills.sim.make_env`
environment's own physics (its model and data, not copies): resets go through ``env.reset()`` (the throw, the arm's
state and the hit time given to the task first), physics steps through ``env.step(action)``, one control step of
one physics step, the action being the actuators' controls as the trial's controller set them (joint torques, or
the reference of the servos :meth:`~rskills.sim.Simulator.servo` made of them). The environment's physics is the fast
path's model compiled by the same builder, so a run gives the same records as the fast path
(``tests/skill/test_composer.py``).

When the task's referee has decided (dm_env's last step) before the trial's own referee has seen the bounce at
its control block's end, the block is finished on the same physics without dm_env: the trial logs the same block
ends as on the fast path.
"""

from __future__ import annotations

import mujoco
import numpy as np

from rskills.sim.environment import make_env
from rskills.sim.simulator import Simulator
from rskills.sim.spec import RobotSpec
from rskills.sim.world import TIMESTEP
from rskills.skill.strike import StrikePlan, Striker


class EnvironmentSimulator(Simulator):
    """A simulator whose resets and steps go through a composer environment (module docstring).

    Parameters
    ----------
    env : dm_control.composer.Environment
        From :func:`rskills.sim.make_env` with ``control_timestep`` = one physics step.

    Attributes
    ----------
    last : dm_env.TimeStep
        The environment's latest time step (its reward, its observations).
    episodes : int
        Resets so far; ``rewards`` the reward of each decided episode, in order.
    """

    def __init__(self, env) -> None:
        if round(env.control_timestep() / TIMESTEP) != 1:
            raise ValueError(f"the environment's control step must be one physics step ({TIMESTEP} s), got "
                             f"{env.control_timestep()} s")
        self.env = env
        self.last = env.reset()  # compiles the physics the episodes then reuse
        physics = env.physics
        super().__init__(physics.model.ptr, env.task.robot)
        self.data = physics.data.ptr
        self.next_hit_time: float | None = None
        """The hit time given to the task at the next reset (then forgotten)."""
        self.episodes, self.rewards = 0, []

    def reset(self, ball_position=None, ball_velocity=None, q=None, qd=None) -> None:
        super().reset(ball_position, ball_velocity, q, qd)  # checks the inputs; torque motors (as on the fast path)
        ix = self.index
        d = self.data
        self.env.task.set_next_throw(d.qpos[ix.ball_qadr:ix.ball_qadr + 3].copy(),
                                     d.qvel[ix.ball_vadr:ix.ball_vadr + 3].copy(), q=d.qpos[ix.qadr].copy(),
                                     qd=d.qvel[ix.vadr].copy(), hit_time=self.next_hit_time)
        self.next_hit_time = None
        self.last = self.env.reset()
        self.episodes += 1

    def advance(self, n: int) -> None:
        action = self.data.ctrl[self._act].copy()
        for _ in range(n):
            if self.last.last():  # decided: finish the trial's block on the same physics
                mujoco.mj_step(self.model, self.data)
                continue
            self.last = self.env.step(action)
            if self.last.last():
                self.rewards.append(float(self.last.reward))


class EnvironmentStriker(Striker):
    """A :class:`~rskills.skill.strike.Striker` whose trials run in the composer environment, the planned hit time
    given to the task (its referee judges the bounce after it)."""

    def play(self, throw, plan: StrikePlan, recorder=None, **options):
        if plan.swing is not None:
            self.sim.next_hit_time = plan.t_start + round(plan.swing.duration / TIMESTEP) * TIMESTEP
        return super().play(throw, plan, recorder, **options)


def composer_striker(robot: RobotSpec, duration: float, seed: int = 0) -> EnvironmentStriker:
    """A striker on a new composer environment of ``robot`` (one physics step per control step, no time limit:
    the trial ends itself)."""
    env = make_env(seed, robot=robot, control_timestep=TIMESTEP, time_limit=np.inf)
    return EnvironmentStriker(robot, duration, sim=EnvironmentSimulator(env))
