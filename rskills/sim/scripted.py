"""A scripted striker: inverse kinematics to put the paddle on the ball, and a QPMP swing to that joint goal.

For tests and for making demonstrations (the thesis starts CrKR from five demonstrated hits). Not the learner:
it uses the simulator's exact ball flight.

* :func:`aim` — joint positions placing the paddle centre at a point with its face normal along a direction
  (``scipy.optimize.least_squares`` on ``mj_kinematics``, inside the joint limits).
* :func:`strike_velocity` — joint velocities giving the paddle centre a velocity (Jacobian pseudo-inverse,
  scaled into the velocity limits).
* :func:`scripted_swing` — for a throw: the ball's position at a chosen ``t_hit``, the joint goal and velocity there,
  and a QPMP swing to it from a backswing pose at rest, within the joint and velocity limits.

Limits and poses are a :class:`~rskills.sim.spec.RobotSpec`'s: the kinematics' (``Kinematics.robot``), the
simulator's (``sim.robot``), or a ``robot`` parameter defaulting to the BioRob for the pure functions.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
from scipy.optimize import least_squares

from rskills.primitives import QPMP, Limits, Trajectory
from rskills.primitives.demo import swing_demonstration
from rskills.sim import world
from rskills.sim.flight import first_bounce, fly_ball
from rskills.sim.index import WorldIndex
from rskills.sim.robots import BIOROB
from rskills.sim.simulator import Simulator
from rskills.sim.spec import RobotSpec

TILT = 0.5
"""Upward tilt [rad] of the default paddle face normal (see :data:`NORMAL`)."""
NORMAL = np.array([0.0, -np.cos(TILT), np.sin(TILT)])
"""Default paddle face normal at the hit: toward the thrower (−y), tilted :data:`TILT` up.

With :data:`PADDLE_VELOCITY`, chosen on a grid (tilt 0.3–0.6 rad, paddle ``ẏ`` −1 to −2 m/s, ``ż`` 0.3–0.6 m/s)
by the scripted striker's successes on 40 throws drawn with seed 12345 (not the test set): 39/40, returns landing
at a median ``y`` = −2.08 m on the far half (−1.07 to −2.44 m). The earlier 0.3 rad tilt and −1 m/s won 29/40,
its returns landing just past the net (median −1.49 m), so that small errors put the ball in the net.
"""
PADDLE_VELOCITY = np.array([0.0, -1.5, 0.3])
"""Default paddle-centre velocity at the hit [m/s]: toward the thrower and a little up (see :data:`NORMAL`)."""
HIT_Y = -0.35
"""Default ``y`` [m] of the ball at the hit (in front of the robot, in reach)."""
SWING_DURATION = 0.5
"""[s] (the thesis demonstration's duration)."""
BACKSWING = 0.25
"""The swing starts at ``q_goal − BACKSWING · q̇_goal`` [s · rad/s], at rest."""


class Kinematics:
    """Forward kinematics and Jacobian of the paddle centre on a scratch ``MjData`` of a world model.

    Parameters
    ----------
    model : mujoco.MjModel
        A compiled world (``Simulator.model``).
    robot : RobotSpec
        The robot the world was built with (its joint names, limits and home pose); default the BioRob.
    """

    def __init__(self, model: mujoco.MjModel, robot: RobotSpec = BIOROB):
        self.model = model
        self.robot = robot
        self.data = mujoco.MjData(model)
        ix = WorldIndex.of(model, robot)
        ix.park_ball(self.data)
        self._qadr, self._vadr, self._site = ix.qadr, ix.vadr, ix.paddle_site

    def paddle(self, q) -> tuple[np.ndarray, np.ndarray]:
        """Paddle centre [m] (3,) and face normal (3,) at joint positions ``q`` (6,) [rad]."""
        self.data.qpos[self._qadr] = q
        mujoco.mj_kinematics(self.model, self.data)
        return self.data.site_xpos[self._site].copy(), self.data.site_xmat[self._site].reshape(3, 3)[:, 2].copy()

    def jacobian(self, q) -> np.ndarray:
        """∂(paddle centre)/∂q, (3, 6) [m/rad]."""
        self.data.qpos[self._qadr] = q
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mj_comPos(self.model, self.data)
        jp = np.zeros((3, self.model.nv))
        mujoco.mj_jacSite(self.model, self.data, jp, None, self._site)
        return jp[:, self._vadr]


def aim(kin: Kinematics, target, normal=NORMAL, q0=None, normal_weight: float = 0.3,
        margin: float = 0.05) -> tuple[np.ndarray, float]:
    """Joint positions putting the paddle centre at ``target`` (3,) [m] with face normal ``normal`` (3,).

    Least squares on the position error, ``normal_weight`` × the normal error and a small pull toward ``q0``
    (default the robot's home pose), within the robot's joint limits (``kin.robot``) shrunk by ``margin`` [rad].

    Returns
    -------
    q : (6,) array
        [rad]
    position_error : float
        Distance [m] left between the paddle centre and ``target``.
    """
    target = np.asarray(target, dtype=float)
    normal = np.asarray(normal, dtype=float) / np.linalg.norm(normal)
    q0 = np.asarray(kin.robot.home if q0 is None else q0, dtype=float)

    def residual(q):
        c, n = kin.paddle(q)
        return np.concatenate([c - target, normal_weight * (n - normal), 0.02 * (q - q0)])

    lo, hi = kin.robot.lower + margin, kin.robot.upper - margin
    sol = least_squares(residual, np.clip(q0, lo, hi), bounds=(lo, hi))
    return sol.x, float(np.linalg.norm(kin.paddle(sol.x)[0] - target))


def strike_velocity(kin: Kinematics, q, paddle_velocity=PADDLE_VELOCITY, limit=None) -> np.ndarray:
    """Joint velocities [rad/s] (6,) giving the paddle centre ``paddle_velocity`` (3,) [m/s] at ``q``.

    Least-norm solution, scaled down uniformly if a joint would exceed its ``limit`` [rad/s] (a float or (6,);
    default 0.9 × the robot's velocity limits, ``kin.robot.qd_max``).
    """
    qd = np.linalg.lstsq(kin.jacobian(q), np.asarray(paddle_velocity, dtype=float), rcond=None)[0]
    limit = np.broadcast_to(0.9 * kin.robot.velocity_limit if limit is None else np.asarray(limit, float), (6,))
    moving = qd != 0
    if not moving.any():
        return qd
    # min over joints of limit / |q̇|: with equal limits, limit / max |q̇| exactly (division is monotonic)
    return qd * min(1.0, np.min(limit[moving] / np.abs(qd[moving])))


@dataclass(frozen=True)
class ScriptedSwing:
    """A planned strike.

    Attributes
    ----------
    swing : Trajectory
        The QPMP swing, (T, 6), from rest at ``q_start`` to ``q_goal``, ``q̇_goal`` at its end.
    t_start, t_hit : float
        When it starts and ends [s] since the launch.
    target : (3,) array
        The ball's position at ``t_hit`` [m] (exact flight, arm out of the way).
    q_goal, qd_goal : (6,) arrays
        Joint goal [rad] and velocity [rad/s] at ``t_hit``.
    aim_error : float
        Paddle-to-target distance left by the inverse kinematics [m].
    """

    swing: Trajectory
    t_start: float
    t_hit: float
    target: np.ndarray
    q_goal: np.ndarray
    qd_goal: np.ndarray
    aim_error: float


START_MARGIN = 0.05
"""The backswing pose is clipped this far [rad] inside the joint limits."""


def default_planner() -> QPMP:
    """The striker's planner: QPMP on the thesis demonstration, 60 Gaussians."""
    return QPMP(swing_demonstration(duration=SWING_DURATION), n_basis=60)


def swing_limits(robot: RobotSpec = BIOROB) -> Limits:
    """``robot``'s joint position limits and ``±qd_max`` at every sample."""
    return Limits((robot.lower, robot.upper), (-robot.velocity_limit, robot.velocity_limit))


def strike_goal(kin: Kinematics, point, normal=NORMAL,
                paddle_velocity=PADDLE_VELOCITY) -> tuple[np.ndarray, np.ndarray, float]:
    """The scripted strike's joint goal for hitting the ball at ``point`` (3,) [m]: the pose (6,) [rad] that puts the
    paddle there with face ``normal`` (:func:`aim`), the joint velocities (6,) [rad/s] that move it at
    ``paddle_velocity`` (:func:`strike_velocity`), and the aim's position error [m]."""
    q_goal, aim_error = aim(kin, point, normal)
    return q_goal, strike_velocity(kin, q_goal, paddle_velocity), aim_error


def backswing_start(q_hit, qd_hit, robot: RobotSpec = BIOROB) -> np.ndarray:
    """The swing's start pose at rest: ``q_hit − BACKSWING · q̇_hit``, inside ``robot``'s joint limits."""
    return np.clip(np.asarray(q_hit) - BACKSWING * np.asarray(qd_hit), robot.lower + START_MARGIN,
                   robot.upper - START_MARGIN)


def start_time(t_hit: float, duration: float) -> float:
    """When a swing of ``duration`` [s] must start to end at ``t_hit`` [s], rounded to a physics step."""
    return round((t_hit - duration) / world.TIMESTEP) * world.TIMESTEP


def scripted_swing(sim: Simulator, throw, *, hit_y: float = HIT_Y, normal=NORMAL,
                   paddle_velocity=PADDLE_VELOCITY, duration: float = SWING_DURATION, qpmp: QPMP | None = None,
                   kinematics: Kinematics | None = None) -> ScriptedSwing:
    """Plan a strike of ``throw`` (position (3,), velocity (3,)): hit the ball where its ``y`` is nearest ``hit_y``.

    The ball's flight is sampled at 120 Hz with the arm parked (:func:`fly_ball`; resets ``sim``); ``t_hit`` is the
    frame with ``y`` nearest ``hit_y`` before the first bounce. The swing is QPMP (60 Gaussians, the thesis
    demonstration by default) within the joint and velocity limits of the simulator's robot (``sim.robot``).
    """
    position, velocity = (np.asarray(x, dtype=float) for x in throw)
    t, x, xd = fly_ball(sim, position, velocity, 1.2)
    end = first_bounce(xd)
    k = int(np.argmin(np.abs(x[:end, 1] - hit_y)))
    t_hit = float(t[k])
    if t_hit <= duration:
        raise ValueError(f"the ball reaches y = {hit_y} m at {t_hit:.3f} s, before a {duration} s swing could end")
    robot = sim.robot
    kin = kinematics if kinematics is not None else Kinematics(sim.model, robot)
    if kin.robot != robot:
        raise ValueError(f"the kinematics are of robot {kin.robot.name}, the simulator's is {robot.name} (or its "
                         f"limits differ): build them with Kinematics(sim.model, sim.robot)")
    q_goal, qd_goal, aim_error = strike_goal(kin, x[k], normal, paddle_velocity)
    planner = qpmp if qpmp is not None else default_planner()
    swing = planner.generate(backswing_start(q_goal, qd_goal, robot), np.zeros(6), q_goal, qd_goal, duration,
                             limits=swing_limits(robot)).trajectory
    t_start = start_time(t_hit, duration)
    return ScriptedSwing(swing, t_start, t_start + swing.duration, x[k].copy(), q_goal, qd_goal, aim_error)
