"""The dm_control composer environment of the world: :class:`TableTennisTask` and ``make_env``.

The task holds the composed world of :func:`rskills.sim.entities.build_world`: the arena (table, net, floor,
light, camera and the world's own ``<option>``) as the root entity, the arm with its paddle attached at the arena's
``arm_mount`` site and the ball attached as a free entity. Attached names carry their entity's prefix
(``arm/j1``, ``ball/ball``). The fast path (:class:`rskills.sim.Simulator`) compiles the same world with flat
names, so both run the same model (``tests/sim/test_environment.py``).

The task owns the episode: each reset draws a throw from its :class:`Thrower` (with a ``numpy.random.Generator``
seeded from the environment's random state), or takes the one given to :meth:`TableTennisTask.set_next_throw`, and
puts the arm at rest at the robot's home pose (or the given state); each control step applies the action, the
joint torques [N·m], for ``control_timestep / TIMESTEP`` physics steps.

Observations: the exact state — ``joint_positions`` (dofs,) [rad], ``joint_velocities`` (dofs,) [rad/s],
``ball_position`` (3,) [m], ``ball_velocity`` (3,) [m/s] — and what the motion capture sees:
``ball_measurement`` (3,) [m, world frame], its latest 120 Hz frame with the capture's noise, outliers and
dropouts (NaN: a dropout, or no frame yet; :class:`rskills.perception.MotionCapture`, in the robot frame
:data:`rskills.sim.world.ROBOT_TO_WORLD` and mapped to the world), and ``ball_measurement_time`` [s].

Reward and termination: the referee (:class:`rskills.sim.referee.Referee`) watches every physics step. It decides
at the ball's first bounce after the hit time (:meth:`TableTennisTask.set_next_throw`'s ``hit_time``; without one,
at the first bounce): the episode ends then, with reward 1 if the trial is a success (the paddle touched the ball
and its bounce is on the table, moving away from the robot: the thesis's rule, Fig. 9's measure) and 0 otherwise;
the reward is 0 at every step before. The success rather than −cost of eq. 8 is the reward because the cost needs
a planned hit time, which an agent of its own may not have; :attr:`TableTennisTask.outcome` holds the referee's
whole outcome, eq. 8's cost at the hit time included. An undecided episode ends at the time limit.

dm_control's viewer opens it (needs a display)::

    python -m rskills.sim.environment [seed]
"""

from __future__ import annotations

import collections
import sys

import numpy as np
from dm_control import composer
from dm_control.composer.observation import observable

from rskills.perception import MotionCapture
from rskills.sim import world
from rskills.sim.entities import TableTennisArena, build_world
from rskills.sim.index import WorldIndex
from rskills.sim.referee import Referee, TrialOutcome
from rskills.sim.robots import BIOROB
from rskills.sim.spec import RobotSpec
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
        The simulated robot; default the BioRob.
    mocap : MotionCapture, optional
        The motion capture whose measurement is observed; default 2 mm noise, 3 % outliers, no dropouts, in the
        robot frame :data:`rskills.sim.world.ROBOT_TO_WORLD`, calibrated exactly (``marker_noise_std`` 0: the task
        measures frame by frame, and a camera-to-robot fit from one frame's markers would be redrawn each frame).
    """

    def __init__(self, thrower: Thrower | None = None, control_timestep: float = CONTROL_TIMESTEP,
                 q0=None, robot: RobotSpec | None = None, mocap: MotionCapture | None = None):
        self.robot = BIOROB if robot is None else robot
        self.mocap = mocap if mocap is not None else MotionCapture(
            robot_to_world=world.ROBOT_TO_WORLD, noise_std=0.002, marker_noise_std=0.0, outlier_probability=0.03)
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
            ball_velocity=observable.Generic(lambda physics: np.array(physics.bind(ball_joint).qvel[:3])),
            ball_measurement=observable.Generic(lambda physics: self._measurement.copy()),
            ball_measurement_time=observable.Generic(lambda physics: np.array(self._measurement_time)))
        for obs in self._task_observables.values():
            obs.enabled = True
        self._next: dict | None = None
        self.last_throw: tuple[np.ndarray, np.ndarray] | None = None
        """The (position (3,), velocity (3,)) thrown in the current episode."""
        self.outcome: TrialOutcome | None = None
        """The referee's outcome once it has decided (None before); the arm's tracking error is not judged (NaN)."""
        self._referee: Referee | None = None
        self._measurement, self._measurement_time = np.full(3, np.nan), np.nan
        self._mocap_rng = np.random.default_rng(0)
        self._hit_step, self._at_hit, self._had_contacts = 0, None, False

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

    def set_next_throw(self, position, velocity, *, q=None, qd=None, hit_time: float | None = None) -> None:
        """Use this throw (position (3,) [m], velocity (3,) [m/s]) at the next reset instead of a random one.

        ``q``, ``qd`` (dofs,): the arm's state then [rad, rad/s] (default the task's ``q0`` at rest); ``hit_time``
        [s since the launch]: when the swing hits (the referee judges the first bounce after it, and eq. 8's cost
        at it); default none (the first bounce decides).
        """
        position, velocity = np.asarray(position, float), np.asarray(velocity, float)
        if position.shape != (3,) or velocity.shape != (3,):
            raise ValueError(f"a throw is a (3,) position and a (3,) velocity, got {position.shape}, "
                             f"{velocity.shape}")
        dofs = self.robot.dofs
        q = self._q0.copy() if q is None else np.asarray(q, dtype=float)
        qd = np.zeros(dofs) if qd is None else np.asarray(qd, dtype=float)
        if q.shape != (dofs,) or qd.shape != (dofs,):
            raise ValueError(f"q and qd must have shape ({dofs},), got {q.shape}, {qd.shape}")
        if hit_time is not None and not (np.isfinite(hit_time) and hit_time >= 0):
            raise ValueError(f"hit_time must be a finite time >= 0 [s], got {hit_time}")
        self._next = {"throw": (position.copy(), velocity.copy()), "q": q.copy(), "qd": qd.copy(),
                      "hit_time": hit_time}

    def after_compile(self, physics, random_state) -> None:
        self._referee = Referee(physics.model.ptr, self.robot)
        self._index = WorldIndex.of(physics.model.ptr, self.robot)

    def initialize_episode(self, physics, random_state) -> None:
        if self._next is not None:
            position, velocity = self._next["throw"]
            q, qd, hit_time = self._next["q"], self._next["qd"], self._next["hit_time"]
            self._next = None
        else:
            rng = np.random.default_rng(random_state.randint(2**32, dtype=np.uint64))
            position, velocity = self._thrower.sample(rng)
            q, qd, hit_time = self._q0, np.zeros(self.robot.dofs), None
        self.last_throw = (position, velocity)
        physics.bind(self._arm.joints).qpos = q
        physics.bind(self._arm.joints).qvel = qd
        ball = physics.bind(self._ball.free_joint)
        ball.qpos = np.concatenate([position, [1.0, 0.0, 0.0, 0.0]])
        ball.qvel = np.concatenate([velocity, np.zeros(3)])
        self._hit_step = 0 if hit_time is None else round(hit_time / world.TIMESTEP)
        self._referee.start(self._hit_step)
        self.outcome, self._had_contacts = None, False
        # the state at the hit: the launch's when no hit time is given (eq. 8 then means little)
        self._at_hit = (np.array(position), np.array(velocity), np.array(q)) if self._hit_step == 0 else None
        self._mocap_rng = np.random.default_rng(random_state.randint(2**32, dtype=np.uint64))
        self._measurement, self._measurement_time = np.full(3, np.nan), np.nan
        self._measure(0.0, position)

    def _measure(self, t: float, position: np.ndarray) -> None:
        """One motion-capture frame of the ball at ``position`` (world frame) at time ``t``."""
        frame = self.mocap.observe(np.array([t]), np.asarray(position, dtype=float)[None], self._mocap_rng)
        measured = world.ROBOT_TO_WORLD.apply(frame.positions)[0]
        self._measurement = np.full(3, np.nan) if frame.is_dropout[0] else measured
        self._measurement_time = t

    def after_substep(self, physics, random_state) -> None:
        """The referee looks at the contacts (as the trial's controller does, and once after they end); the state
        at the hit is kept; a camera frame is taken every :data:`world.STEPS_PER_FRAME` steps."""
        if self.outcome is not None:
            return
        data, ix = physics.data.ptr, self._index
        step = round(data.time / world.TIMESTEP)
        if step == self._hit_step:
            self._at_hit = (data.qpos[ix.ball_qadr:ix.ball_qadr + 3].copy(),
                            data.qvel[ix.ball_vadr:ix.ball_vadr + 3].copy(), data.qpos[ix.qadr].copy())
        if step % world.STEPS_PER_FRAME == 0:
            self._measure(step * world.TIMESTEP, data.qpos[ix.ball_qadr:ix.ball_qadr + 3])
        if data.ncon or self._had_contacts:
            self._had_contacts = bool(data.ncon)
            if self._referee.watch(data, step) and self._at_hit is not None:
                ball_p, ball_v, q_hit = self._at_hit
                nan = np.full(self.robot.dofs, np.nan)
                self.outcome = self._referee.outcome(self._hit_step * world.TIMESTEP, ball_p, ball_v, q_hit, nan,
                                                     nan, np.nan)

    def should_terminate_episode(self, physics) -> bool:
        """The referee has decided."""
        return self.outcome is not None

    def before_step(self, physics, action, random_state) -> None:
        action = np.asarray(action, dtype=float)
        if action.shape != (self.robot.dofs,):
            raise ValueError(f"the action must be {self.robot.dofs} joint torques, shape ({self.robot.dofs},), got "
                             f"{action.shape}")
        if not np.all(np.isfinite(action)):
            raise ValueError(f"the action must be finite, got {action}")
        physics.bind(self._arm.actuators).ctrl = action

    def get_reward(self, physics) -> float:
        """1 at the referee's decision if the trial is a success, else 0 (module docstring)."""
        return float(self.outcome is not None and self.outcome.success)


def make_env(seed: int | None = None, *, thrower: Thrower | None = None,
             control_timestep: float = CONTROL_TIMESTEP, time_limit: float = TIME_LIMIT,
             robot: RobotSpec | None = None, mocap: MotionCapture | None = None) -> composer.Environment:
    """A composer environment of the table-tennis world (dm_env API).

    Parameters
    ----------
    seed : int, optional
        Seeds the environment's random state, hence the throws: same seed, same episodes.
    thrower, control_timestep, robot, mocap
        See :class:`TableTennisTask`.
    time_limit : float
        Episode length [s].

    Notes
    -----
    ``legacy_step=False`` so that each physics step is one ``mujoco.mj_step``, as on the fast path; the MJCF is
    compiled once (it does not change between episodes), so ``env.physics`` stays the same object after the first
    reset.
    """
    task = TableTennisTask(thrower=thrower, control_timestep=control_timestep, robot=robot, mocap=mocap)
    return composer.Environment(task, time_limit=time_limit, random_state=seed, legacy_step=False,
                                strip_singleton_obs_buffer_dim=True, recompile_mjcf_every_episode=False)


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
