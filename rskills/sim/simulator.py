"""The fast path: raw ``mujoco.MjModel`` / ``MjData`` of the world, with a small, checked API.

Same model as the composer environment (:func:`rskills.sim.environment.make_env`): both compile the composed world of
:func:`rskills.sim.entities.build_world` (:func:`rskills.sim.entities.compile_world`), names included, and
:meth:`Simulator.from_physics` wraps a composer physics' own model. Elements are resolved once, in the constructor
(:class:`rskills.sim.index.WorldIndex`).
Stepping is ``mujoco.mj_step`` with the controls held for ``n`` steps, exactly what the composer environment does
for one control step, so equal inputs give equal trajectories (``tests/sim/test_environment.py``).
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass

import mujoco
import numpy as np

from rskills.sim import world
from rskills.sim.entities import compile_world
from rskills.sim.index import WorldIndex
from rskills.sim.robots import BIOROB
from rskills.sim.spec import RobotSpec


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
    if not np.isfinite(array).all():
        raise ValueError(f"{name} must be finite, got {array}")
    return array


def _vector_fast(name: str, value, size: int) -> np.ndarray:
    """``value`` as a (size,) float array (itself if it already is one); finiteness is left to the caller."""
    if type(value) is np.ndarray and value.dtype == np.float64 and value.shape == (size,):
        return value
    array = np.asarray(value, dtype=float)
    if array.shape != (size,):
        raise ValueError(f"{name} must have shape ({size},), got {array.shape}")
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
        A compiled world of ``robot`` (:func:`~rskills.sim.entities.compile_world`, or a composer physics' model,
        see :meth:`from_physics`); by default a fresh ``compile_world(robot)``.
    robot : RobotSpec, optional
        The robot the world was built with (its limits, poses and element names); default the BioRob.
        The other simulator modules take the robot (``sim.robot``) and the elements (``sim.index``) from here.
    """

    def __init__(self, model: mujoco.MjModel | None = None, robot: RobotSpec | None = None):
        self.robot = BIOROB if robot is None else robot
        if not isinstance(self.robot, RobotSpec):
            raise TypeError(f"robot must be a RobotSpec, got {type(self.robot).__name__}")
        self.model = model if model is not None else compile_world(self.robot)
        self.data = mujoco.MjData(self.model)
        m = self.model
        self.index = WorldIndex.of(m, self.robot)
        """Where the robot's and the ball's elements are in the model."""
        self.dofs = self.robot.dofs
        ix = self.index
        self._qadr, self._vadr, self._act = ix.qadr, ix.vadr, ix.act
        self._ball_q, self._ball_v = ix.ball_qadr, ix.ball_vadr
        self._vsl, self._asl = as_slice(self._vadr), as_slice(self._act)
        self._paddle_site, self._paddle_geom, self._ball_geom = ix.paddle_site, ix.paddle_geom, ix.ball_geom
        self._arm_geoms = frozenset(ix.arm_geoms.tolist())
        self._home, self._q_min, self._q_max = np.array(self.robot.home), self.robot.lower, self.robot.upper
        self.ctrl_low = m.actuator_ctrlrange[self._act, 0].copy()
        self.ctrl_high = m.actuator_ctrlrange[self._act, 1].copy()
        self._servo = False  # actuators as torque motors (False) or as PD servos (True, see step_pd)
        self._gains_key = None
        self._servo_gains = (np.zeros(self.dofs), np.zeros(self.dofs))
        self.ctrl_bound = np.minimum(-self.ctrl_low, self.ctrl_high)
        """The largest ``|q_ref|`` [rad] a servo reference may have, per joint (the actuators' control range)."""
        self.ctrl_bound_min = float(np.min(self.ctrl_bound))
        """The smallest of :attr:`ctrl_bound` [rad]: a reference no larger in magnitude is within every joint's."""
        self._ctrl_bound_min_squared = self.ctrl_bound_min ** 2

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
        q : (dofs,) array, optional
            Joint positions [rad]; default the robot's home pose. Must lie within the robot's joint limits.
        qd : (dofs,) array, optional
            Joint velocities [rad/s]; default zero.
        """
        position = world.BALL_PARK if ball_position is None else _vector("ball_position", ball_position, 3)
        velocity = np.zeros(3) if ball_velocity is None else _vector("ball_velocity", ball_velocity, 3)
        q = self._home if q is None else _vector("q", q, self.dofs)
        qd = np.zeros(self.dofs) if qd is None else _vector("qd", qd, self.dofs)
        if (q < self._q_min - 1e-9).any() or (q > self._q_max + 1e-9).any():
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
        """Apply joint torques [N·m] (shape (dofs,), clipped by MuJoCo to the robot's effort limits) for ``n`` steps.

        Raises
        ------
        ValueError
            If ``torques`` is not a finite (dofs,) array or ``n`` is not a positive integer.
        """
        torques = _vector("torques", torques, self.dofs)
        n = _count(n)
        if self._servo:
            self._torque_mode()
        self.data.ctrl[self._act] = torques
        self.advance(n)

    def step_pd(self, q_ref, qd_ref, kp, kd, feedforward=None, n: int = 1) -> None:
        """PD control evaluated by MuJoCo at every one of ``n`` steps (no Python in the loop).

        Torque ``τ = kp (q_ref − q) + kd (qd_ref − q̇) + feedforward`` [N·m], clipped to the robot's effort limits,
        recomputed from the state at each physics step (the references are held). Implemented by turning the
        motors ``a1``…``a6`` into affine servos of this model (``gainprm``/``biasprm``); :meth:`step` turns them
        back into torque motors. Shares the model with nothing else (see :meth:`from_physics`).

        Parameters
        ----------
        q_ref, qd_ref : (dofs,) arrays
            Reference joint positions [rad] and velocities [rad/s].
        kp, kd : float or (dofs,) arrays
            Gains [N·m/rad], [N·m·s/rad]; non-negative.
        feedforward : (dofs,) array, optional
            Added torque [N·m] (e.g. :meth:`gravity_torques`); default zero.
        n : int
            Number of physics steps.
        """
        # The hot path of a trial (one call per control block): cheap checks, views, no copies.
        n_dof = self.dofs
        q_ref, qd_ref = _vector_fast("q_ref", q_ref, n_dof), _vector_fast("qd_ref", qd_ref, n_dof)
        gains = (kp, kd)
        if gains != self._gains_key:  # new gains: check them and write them to the model
            kp_v = np.broadcast_to(np.asarray(kp, dtype=float), (n_dof,)).copy()
            kd_v = np.broadcast_to(np.asarray(kd, dtype=float), (n_dof,)).copy()
            if not (np.all(np.isfinite(kp_v)) and np.all(np.isfinite(kd_v))) or np.any(kp_v < 0) or np.any(kd_v < 0):
                raise ValueError(f"kp and kd must be finite and non-negative, got kp={kp}, kd={kd}")
            self._servo_gains = (kp_v, kd_v)
            self._servo = False
            self._gains_key = gains if np.isscalar(kp) and np.isscalar(kd) else None
        kp_v, kd_v = self._servo_gains
        bias = kd_v * qd_ref
        if feedforward is not None:
            bias += _vector_fast("feedforward", feedforward, n_dof)
        # |q_ref| <= its bound for every joint, tested first by one dot (‖q_ref‖ ≤ the smallest bound suffices, and
        # fails for NaN and ±inf too), then joint by joint
        if not q_ref @ q_ref <= self._ctrl_bound_min_squared and not (np.abs(q_ref) <= self.ctrl_bound).all():
            _vector("q_ref", q_ref, n_dof)
            raise ValueError(f"q_ref is out of the actuators' control range ±{self.ctrl_bound}, got {q_ref}")
        if not math.isfinite(bias @ bias):  # a non-finite qd_ref or feedforward (one dot is cheaper): name it
            _vector("qd_ref", qd_ref, n_dof)
            if feedforward is not None:
                _vector("feedforward", feedforward, n_dof)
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
        self.advance(n)

    def advance(self, n: int) -> None:
        """``n`` physics steps with the controls as they are (``mujoco.mj_step``); every stepping goes through here
        (:class:`rskills.skill.composer.EnvironmentSimulator` steps a dm_env environment instead), but for the
        controller's block loop, which calls ``mj_step`` itself unless a subclass overrides this."""
        mujoco.mj_step(self.model, self.data, n)

    def servo(self, kp: np.ndarray, kd: np.ndarray) -> None:
        """Make the actuators PD servos with gains ``kp``, ``kd`` (dofs,) [N·m/rad], [N·m·s/rad], as :meth:`step_pd`
        does; a caller that then writes ``biasprm[:, 0]`` (feedforward + ``kd q̇_ref``) and ``ctrl`` (``q_ref``) per
        block and calls ``mj_step`` runs the same control (:class:`rskills.sim.control.ArmController`).
        :meth:`step` turns them back into torque motors; :meth:`step_pd` with other gains rewrites them."""
        m, act = self.model, self._asl
        m.actuator_gainprm[act, 0] = kp
        m.actuator_biasprm[act, 1] = -kp
        m.actuator_biasprm[act, 2] = -kd
        m.actuator_biastype[act] = mujoco.mjtBias.mjBIAS_AFFINE
        self._servo, self._gains_key = True, None  # step_pd checks and writes its own gains next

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
        """Joint positions q [rad], (dofs,)."""
        return self.data.qpos[self._qadr].copy()

    def joint_velocities(self) -> np.ndarray:
        """Joint velocities q̇ [rad/s], (dofs,)."""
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
        """Bias torques [N·m] (gravity, Coriolis, centrifugal) on the arm joints at the current state, (dofs,)."""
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
        ball = self.model.geom(self._ball_geom).name
        return [c for c in self.contacts() if ball not in (c.geom1, c.geom2)
                and (self.model.geom(c.geom1).id in self._arm_geoms or self.model.geom(c.geom2).id in self._arm_geoms)]

    def warnings(self) -> dict[str, int]:
        """MuJoCo warnings raised since the last reset: name → count (only those that occurred)."""
        return {mujoco.mjtWarning(i).name: int(w.number) for i, w in enumerate(self.data.warning) if w.number}
