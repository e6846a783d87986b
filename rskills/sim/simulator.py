"""The fast path: raw ``mujoco.MjModel`` / ``MjData`` of the world, with a small, checked API.

Same model as the composer environment (:func:`rskills.sim.environment.make_env`): both are built from the composed
world of :func:`rskills.sim.entities.build_world`; the fast path compiles it with flat names
(:func:`rskills.sim.world.world_xml`: ``j1`` rather than ``arm/j1``), and :meth:`Simulator.from_physics` wraps a
composer physics' own model. Names are resolved once, in the constructor.
Stepping is ``mujoco.mj_step`` with the controls held for ``n`` steps, exactly what the composer environment does
for one control step, so equal inputs give equal trajectories (``tests/sim/test_environment.py``).
"""

from __future__ import annotations

import copy
import functools
import math
from dataclasses import dataclass

import mujoco
import numpy as np

from rskills.sim import robots, world
from rskills.sim.robots import RobotSpec


@dataclass(frozen=True)
class Contact:
    """One active contact.

    Attributes
    ----------
    geom1, geom2 : str
        Names of the two geoms.
    position : (3,) array
        Contact point in the world [m].
    distance : float
        Signed distance [m] (negative: penetration).
    """

    geom1: str
    geom2: str
    position: np.ndarray
    distance: float


def _vector(name: str, value, size: int) -> np.ndarray:
    array = np.asarray(value, dtype=float)
    if array.shape != (size,):
        raise ValueError(f"{name} must have shape ({size},), got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite, got {array}")
    return array


def _element(model: mujoco.MjModel, kind: str, name: str):
    """The ``kind`` element (``"joint"``, ``"geom"``…) named ``name``, or ``scope/name`` in a composer model.

    A composer model prefixes attached entities' names (``arm/j1``; the ball's frame joint is ``ball/``); the
    element whose name :func:`world.flat_name` maps to ``name`` is taken if there is exactly one.
    """
    accessor = getattr(model, kind)
    try:
        return accessor(name)
    except KeyError:
        pass
    count = getattr(model, {"joint": "njnt", "geom": "ngeom", "site": "nsite", "actuator": "nu"}[kind])
    names = [accessor(i).name for i in range(count)]
    scopes = tuple({n.partition("/")[0] for n in names if "/" in n})
    matches = [n for n in names if "/" in n and world.flat_name(n, scopes) == name]
    if len(matches) != 1:
        raise KeyError(f"the model has no {kind} named {name!r} (nor one unique 'entity/{name}'); found {matches}")
    return accessor(matches[0])


def _vector6(name: str, value) -> np.ndarray:
    """``value`` as a (6,) float array (itself if it already is one); finiteness is left to the caller."""
    if type(value) is np.ndarray and value.dtype == np.float64 and value.shape == (6,):
        return value
    array = np.asarray(value, dtype=float)
    if array.shape != (6,):
        raise ValueError(f"{name} must have shape (6,), got {array.shape}")
    return array


def as_slice(index: np.ndarray) -> slice | np.ndarray:
    """``index`` as a slice if it is a contiguous run (basic indexing gives views and is faster), else itself."""
    if len(index) and np.array_equal(index, np.arange(index[0], index[0] + len(index))):
        return slice(int(index[0]), int(index[0]) + len(index))
    return index


def _count(n) -> int:
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
        raise ValueError(f"n must be a positive integer, got {n!r}")
    return int(n)


class Simulator:
    """The world on raw MuJoCo: reset, step with joint torques, read the ball, the joints and the paddle.

    Parameters
    ----------
    model : mujoco.MjModel, optional
        A compiled world: the flat-named :func:`world_xml` or a composer physics' model (``arm/j1`` names, see
        :meth:`from_physics`); by default ``world.compile_world(robot)``.
    robot : RobotSpec, optional
        The robot the world was built with (its limits, poses and element names); default :data:`robots.BIOROB`.
        The other simulator modules take the robot from here (``sim.robot``).

    Notes
    -----
    The other simulator modules (controller, referee, collision check) look elements up by their flat names
    (``j1``, ``ball``, ``paddle``), so give them a simulator on a flat-named model.
    """

    def __init__(self, model: mujoco.MjModel | None = None, robot: RobotSpec | None = None):
        self.robot = robots.BIOROB if robot is None else robot
        if not isinstance(self.robot, RobotSpec):
            raise TypeError(f"robot must be a RobotSpec, got {type(self.robot).__name__}")
        if self.robot.dofs != 6:
            raise ValueError(f"the simulator drives 6-joint arms; robot {self.robot.name} has {self.robot.dofs}")
        self.model = model if model is not None else world.compile_world(self.robot)
        self.data = mujoco.MjData(self.model)
        m = self.model
        find = functools.partial(_element, m)
        names = self.robot.names
        self._qadr = np.array([find("joint", j).qposadr[0] for j in names.joints])
        self._vadr = np.array([find("joint", j).dofadr[0] for j in names.joints])
        ball = find("joint", "ball")
        self._ball_q = int(ball.qposadr[0])
        self._ball_v = int(ball.dofadr[0])
        self._act = np.array([find("actuator", a).id for a in names.actuators])
        self._vsl, self._asl = as_slice(self._vadr), as_slice(self._act)
        self._paddle_site = find("site", "paddle_centre").id
        self._paddle_geom = find("geom", "paddle").id
        self._ball_geom = find("geom", "ball").id
        self._arm_geoms = frozenset(find("geom", g).id for g in names.geoms)
        self._home, self._q_min, self._q_max = np.array(self.robot.home), self.robot.lower, self.robot.upper
        self.ctrl_low = m.actuator_ctrlrange[self._act, 0].copy()
        self.ctrl_high = m.actuator_ctrlrange[self._act, 1].copy()
        self._servo = False  # actuators as torque motors (False) or as PD servos (True, see step_pd)
        self._gains_key = None
        self._servo_gains = (np.zeros(6), np.zeros(6))
        self._ctrl_bound = np.minimum(-self.ctrl_low, self.ctrl_high)
        self._ctrl_bound_min_squared = float(np.min(self._ctrl_bound)) ** 2

    @classmethod
    def from_physics(cls, physics, robot: RobotSpec | None = None) -> Simulator:
        """A simulator on a copy of a dm_control physics' compiled model (``physics.model.ptr``; own ``MjData``)."""
        return cls(copy.copy(physics.model.ptr), robot)

    # ------------------------------------------------------------------------------------------ state

    @property
    def timestep(self) -> float:
        """Physics timestep [s]."""
        return float(self.model.opt.timestep)

    @property
    def time(self) -> float:
        """Simulated time since the last reset [s]."""
        return float(self.data.time)

    def reset(self, ball_position=None, ball_velocity=None, q=None, qd=None) -> None:
        """Reset time, warnings and state, then ``mj_forward``.

        Parameters
        ----------
        ball_position : (3,) array, optional
            Ball centre [m]; default :data:`world.BALL_PARK` (resting on the floor, out of the way).
        ball_velocity : (3,) array, optional
            Ball velocity [m/s]; default zero. The ball starts without spin.
        q : (6,) array, optional
            Joint positions [rad]; default the robot's home pose. Must lie within the robot's joint limits.
        qd : (6,) array, optional
            Joint velocities [rad/s]; default zero.
        """
        position = world.BALL_PARK if ball_position is None else _vector("ball_position", ball_position, 3)
        velocity = np.zeros(3) if ball_velocity is None else _vector("ball_velocity", ball_velocity, 3)
        q = self._home if q is None else _vector("q", q, 6)
        qd = np.zeros(6) if qd is None else _vector("qd", qd, 6)
        if np.any(q < self._q_min - 1e-9) or np.any(q > self._q_max + 1e-9):
            raise ValueError(f"q must lie within the joint limits [{self._q_min}, {self._q_max}], got {q}")
        m, d = self.model, self.data
        if self._servo:
            self._torque_mode()
        mujoco.mj_resetData(m, d)
        d.qpos[self._qadr] = q
        d.qvel[self._vadr] = qd
        d.qpos[self._ball_q:self._ball_q + 3] = position
        d.qpos[self._ball_q + 3:self._ball_q + 7] = (1.0, 0.0, 0.0, 0.0)
        d.qvel[self._ball_v:self._ball_v + 3] = velocity
        d.qvel[self._ball_v + 3:self._ball_v + 6] = 0.0
        mujoco.mj_forward(m, d)

    def step(self, torques, n: int = 1) -> None:
        """Apply joint torques [N·m] (shape (6,), clipped by MuJoCo to the robot's effort limits) for ``n`` steps.

        Raises
        ------
        ValueError
            If ``torques`` is not a finite (6,) array or ``n`` is not a positive integer.
        """
        torques = _vector("torques", torques, 6)
        n = _count(n)
        if self._servo:
            self._torque_mode()
        self.data.ctrl[self._act] = torques
        mujoco.mj_step(self.model, self.data, nstep=n)

    def step_pd(self, q_ref, qd_ref, kp, kd, feedforward=None, n: int = 1) -> None:
        """PD control evaluated by MuJoCo at every one of ``n`` steps (no Python in the loop).

        Torque ``τ = kp (q_ref − q) + kd (qd_ref − q̇) + feedforward`` [N·m], clipped to the robot's effort limits,
        recomputed from the state at each physics step (the references are held). Implemented by turning the
        motors ``a1``…``a6`` into affine servos of this model (``gainprm``/``biasprm``); :meth:`step` turns them
        back into torque motors. Shares the model with nothing else (see :meth:`from_physics`).

        Parameters
        ----------
        q_ref, qd_ref : (6,) arrays
            Reference joint positions [rad] and velocities [rad/s].
        kp, kd : float or (6,) arrays
            Gains [N·m/rad], [N·m·s/rad]; non-negative.
        feedforward : (6,) array, optional
            Added torque [N·m] (e.g. :meth:`gravity_torques`); default zero.
        n : int
            Number of physics steps.
        """
        # The hot path of a trial (one call per control block): cheap checks, views, no copies.
        q_ref, qd_ref = _vector6("q_ref", q_ref), _vector6("qd_ref", qd_ref)
        gains = (kp, kd)
        if gains != self._gains_key:  # new gains: check them and write them to the model
            kp_v = np.broadcast_to(np.asarray(kp, dtype=float), (6,)).copy()
            kd_v = np.broadcast_to(np.asarray(kd, dtype=float), (6,)).copy()
            if not (np.all(np.isfinite(kp_v)) and np.all(np.isfinite(kd_v))) or np.any(kp_v < 0) or np.any(kd_v < 0):
                raise ValueError(f"kp and kd must be finite and non-negative, got kp={kp}, kd={kd}")
            self._servo_gains = (kp_v, kd_v)
            self._servo = False
            self._gains_key = gains if np.isscalar(kp) and np.isscalar(kd) else None
        kp_v, kd_v = self._servo_gains
        bias = kd_v * qd_ref
        if feedforward is not None:
            bias += _vector6("feedforward", feedforward)
        # |q_ref| <= its bound for every joint, tested first by one dot (‖q_ref‖ ≤ the smallest bound suffices, and
        # fails for NaN and ±inf too), then joint by joint
        if not q_ref @ q_ref <= self._ctrl_bound_min_squared and not (np.abs(q_ref) <= self._ctrl_bound).all():
            _vector("q_ref", q_ref, 6)
            raise ValueError(f"q_ref is out of the actuators' control range ±{self._ctrl_bound}, got {q_ref}")
        if not math.isfinite(bias @ bias):  # a non-finite qd_ref or feedforward (one dot is cheaper): name it
            _vector("qd_ref", qd_ref, 6)
            if feedforward is not None:
                _vector("feedforward", feedforward, 6)
        n = _count(n)
        m, asl = self.model, self._asl
        if not self._servo:
            m.actuator_gainprm[asl, 0] = kp_v
            m.actuator_biasprm[asl, 1] = -kp_v
            m.actuator_biasprm[asl, 2] = -kd_v
            m.actuator_biastype[asl] = mujoco.mjtBias.mjBIAS_AFFINE
            self._servo = True
        m.actuator_biasprm[asl, 0] = bias
        self.data.ctrl[asl] = q_ref
        mujoco.mj_step(m, self.data, n)

    def _torque_mode(self) -> None:
        """Turn the actuators back into plain torque motors (gain 1, no bias)."""
        m, act = self.model, self._act
        m.actuator_gainprm[act, 0] = 1.0
        m.actuator_biasprm[act, :3] = 0.0
        m.actuator_biastype[act] = mujoco.mjtBias.mjBIAS_NONE
        self._servo = False

    # ------------------------------------------------------------------------------------------ readings

    def ball_position(self) -> np.ndarray:
        """Ball centre [m], (3,)."""
        return self.data.qpos[self._ball_q:self._ball_q + 3].copy()

    def ball_velocity(self) -> np.ndarray:
        """Ball linear velocity [m/s], (3,) (world frame)."""
        return self.data.qvel[self._ball_v:self._ball_v + 3].copy()

    def ball_spin(self) -> np.ndarray:
        """Ball angular velocity [rad/s], (3,) (MuJoCo's free-joint convention: in the ball's body frame)."""
        return self.data.qvel[self._ball_v + 3:self._ball_v + 6].copy()

    def joint_positions(self) -> np.ndarray:
        """Joint positions q [rad], (6,)."""
        return self.data.qpos[self._qadr].copy()

    def joint_velocities(self) -> np.ndarray:
        """Joint velocities q̇ [rad/s], (6,)."""
        return self.data.qvel[self._vadr].copy()

    def paddle_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """Paddle centre [m] (3,) and unit face normal (3,) in the world (the normal is the hand's ``+y``)."""
        site = self.data.site(self._paddle_site)
        return site.xpos.copy(), site.xmat.reshape(3, 3)[:, 2].copy()

    def paddle_velocity(self) -> np.ndarray:
        """Linear velocity [m/s] of the paddle centre, (3,) (world frame)."""
        velocity = np.zeros(6)
        mujoco.mj_objectVelocity(self.model, self.data, mujoco.mjtObj.mjOBJ_SITE, self._paddle_site, velocity, 0)
        return velocity[3:].copy()

    def gravity_torques(self) -> np.ndarray:
        """Bias torques [N·m] (gravity, Coriolis, centrifugal) on j1…j6 at the current state, (6,)."""
        return self.data.qfrc_bias[self._vsl].copy()

    def contacts(self) -> list[Contact]:
        """Every active contact."""
        name = lambda i: mujoco.mj_id2name(self.model, mujoco.mjtObj.mjOBJ_GEOM, i)
        return [Contact(name(c.geom1), name(c.geom2), c.pos.copy(), float(c.dist))
                for c in self.data.contact[:self.data.ncon]]

    def ball_contacts(self) -> list[str]:
        """Names of the geoms touching the ball now."""
        c = self.data.contact
        others = [int(g2) if g1 == self._ball_geom else int(g1)
                  for g1, g2 in zip(c.geom1[:self.data.ncon], c.geom2[:self.data.ncon])
                  if self._ball_geom in (g1, g2)]
        return [mujoco.mj_id2name(self.model, mujoco.mjtObj.mjOBJ_GEOM, g) for g in others]

    def arm_collisions(self) -> list[Contact]:
        """Contacts of the arm with itself, the table, the net or the floor (not with the ball)."""
        return [c for c in self.contacts() if "ball" not in (c.geom1, c.geom2)
                and (self.model.geom(c.geom1).id in self._arm_geoms or self.model.geom(c.geom2).id in self._arm_geoms)]

    def warnings(self) -> dict[str, int]:
        """MuJoCo warnings raised since the last reset: name → count (only those that occurred)."""
        return {mujoco.mjtWarning(i).name: int(w.number) for i, w in enumerate(self.data.warning) if w.number}
