"""Executing a planned joint trajectory on the simulated arm: computed torque + PD (the eq. 19 idea in torques).

The thesis's tracking controller (eq. 19, :func:`rskills.primitives.track`) commands an acceleration
``g̈ + α(β(g − y) + ġ − ẏ)``. On the simulated arm the same idea becomes joint torques:

``τ = ID(g, ġ, g̈) + K_p (g − q) + K_d (ġ − q̇)``, clipped to the robot's effort limits,

with ``ID`` MuJoCo's inverse dynamics (``mj_inverse`` on a scratch ``MjData``: mass matrix with armature,
Coriolis, gravity, joint damping) evaluated along the reference, so that the PD term only corrects errors.

Fast path. The reference is sampled at the midpoint of control blocks of ``substeps`` physics steps (default
3, i.e. 1/600 s); in each block MuJoCo itself evaluates the PD at every physics step (the actuators as affine
servos, as :meth:`Simulator.step_pd` sets them up) with the inverse-dynamics torque as a held feedforward, so that
a block is two small array writes and one ``mj_step`` call: :mod:`rskills.sim.native` makes them in C++ where it is
built, else a Python loop makes the same ones. Inverse dynamics is computed every ``feedforward_stride`` blocks and
interpolated linearly in between (it is smooth along a smooth reference).

A swing is checked before it runs (:mod:`rskills.sim.swing_check`); its blocks and its reference on them are
:mod:`rskills.sim.blocks`'.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from functools import partial
from typing import Literal

import mujoco
import numpy as np

from rskills.primitives.trajectory import Trajectory
from rskills.sim import native, world
from rskills.sim.blocks import block_ends, swing_position_at, swing_reference
from rskills.sim.simulator import Simulator, as_slice
from rskills.sim.swing_check import SwingRefused, check_swing

KP = np.array([300.0, 400.0, 150.0, 15.0, 25.0, 10.0])
"""Default position gains [N·m/rad] (natural frequency ≈ 40 rad/s for the arm's inertia at ``HOME``)."""
KD = np.array([10.0, 14.0, 5.0, 0.5, 0.8, 0.35])
"""Default velocity gains [N·m·s/rad] (damping ratio ≈ 0.8)."""
SUBSTEPS = 3
"""Physics steps per control block (1/600 s at the 1/1800 s timestep); must divide :data:`world.STEPS_PER_FRAME`."""
FEEDFORWARD_STRIDE = 4
"""Control blocks between two inverse-dynamics evaluations (linear interpolation in between)."""
FEEDFORWARD_CHUNK = 60
"""Blocks of a lazy :class:`Feedforward` evaluated at a time (0.1 s of 3-step blocks)."""
_PLAIN_ADVANCE = Simulator.advance
"""``Simulator.advance`` as defined (a subclass's or a wrapper's own is called instead of ``mj_step``)."""
_STATE_QPOS_QVEL = int(mujoco.mjtState.mjSTATE_QPOS | mujoco.mjtState.mjSTATE_QVEL)
"""``mj_getState`` signature of the state the controller logs: qpos then qvel."""


@dataclass(frozen=True)
class BlockLog:
    """State at the end of each executed control block.

    Attributes
    ----------
    step : (K,) int array
        Global physics-step index at the block's end (time = step · timestep since the reset).
    q, qd : (K, dofs) arrays
        Measured joint positions [rad] and velocities [rad/s].
    ball_position, ball_velocity : (K, 3) arrays
        Ball state [m], [m/s].
    paddle_position : (K, 3) array
        Paddle centre [m] as MuJoCo last computed it: the kinematics of the block's last physics step, i.e. one
        step (1/1800 s) behind ``q`` (for the log and the viewer; the referee uses exact kinematics of ``q``).
    torque : (K, dofs) array
        Commanded (unclipped) torque [N·m] at the block's first physics step.
    """

    step: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    ball_position: np.ndarray
    ball_velocity: np.ndarray
    paddle_position: np.ndarray
    torque: np.ndarray

    @staticmethod
    def concatenate(logs: list[BlockLog]) -> BlockLog:
        """One log from consecutive ones."""
        return BlockLog(*(np.concatenate([getattr(g, f) for g in logs]) for f in
                          ("step", "q", "qd", "ball_position", "ball_velocity", "paddle_position", "torque")))


@dataclass(frozen=True)
class TrackingError:
    """Joint tracking error of an executed swing against its reference, over the swing's duration.

    Attributes
    ----------
    rms, max : (dofs,) arrays
        RMS and maximum absolute position error per joint [rad].
    clipped_fraction : float
        Fraction of control blocks in which the commanded torque of at least one joint exceeded its effort limit
        (MuJoCo clipped it).
    clipped_per_joint : (dofs,) array
        The same fraction per joint.
    """

    rms: np.ndarray
    max: np.ndarray
    clipped_fraction: float
    clipped_per_joint: np.ndarray


@dataclass(frozen=True)
class Execution:
    """An executed swing.

    Attributes
    ----------
    t : (K,) array
        Times from the swing's start [s] of the control blocks' ends during the swing.
    reference : (K, dofs) array
        The swing's reference position at those times [rad].
    error : TrackingError
        Tracking error and torque clipping.
    log : BlockLog
        Everything sampled during the swing (its first K blocks are those at ``t``).
    """

    t: np.ndarray
    reference: np.ndarray
    error: TrackingError
    log: BlockLog

    @property
    def executed(self) -> Trajectory | None:
        """Measured joints at ``t`` (accelerations by finite differences); None if fewer than two blocks ran.
        Built on demand: a trial needs only the error."""
        k = len(self.t)
        if k < 2:
            return None
        qd = self.log.qd[:k]
        return Trajectory(self.t, self.log.q[:k], qd, np.gradient(qd, self.t, axis=0))


class Feedforward:
    """Inverse-dynamics torques along a reference, evaluated on demand: at every ``feedforward_stride``-th sample
    and the last (:meth:`ArmController.inverse_dynamics`), linearly interpolated between them.

    The samples at which inverse dynamics is evaluated are fixed by the whole reference, so any rows asked for equal
    the same rows of the whole (each interpolated between the same two evaluated samples).

    Parameters
    ----------
    controller : ArmController
        Whose inverse dynamics and stride.
    q, qd, qdd : (K, dofs) arrays
        The reference [rad], [rad/s], [rad/s²].
    """

    def __init__(self, controller: ArmController, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> None:
        self._controller, self._q, self._qd, self._qdd = controller, q, qd, qdd
        n = len(q)
        keep = np.arange(0, n, controller.feedforward_stride)
        if n and keep[-1] != n - 1:
            keep = np.append(keep, n - 1)
        self._keep = keep
        self._tau = np.empty((len(keep), controller.dofs))
        self._slope = np.empty((max(len(keep) - 1, 0), controller.dofs))  # per segment between two samples
        self._done = 0  # evaluated: the first _done samples of keep

    def __len__(self) -> int:
        return len(self._q)

    def rows(self, start: int, stop: int) -> np.ndarray:
        """The feedforward of rows ``[start, stop)`` [N·m], (stop − start, dofs)."""
        if not 0 <= start <= stop <= len(self):
            raise ValueError(f"rows [{start}, {stop}) outside the reference's {len(self)}")
        if start == stop:
            return np.empty((0, self._controller.dofs))
        keep, stride = self._keep, self._controller.feedforward_stride
        need = min(-(-(stop - 1) // stride) + 1, len(keep))  # up to the sample at or after stop − 1
        if need > self._done:
            at = keep[self._done:need]
            self._tau[self._done:need] = self._controller.inverse_dynamics(
                self._q.take(at, 0), self._qd.take(at, 0), self._qdd.take(at, 0))
            first = max(self._done - 1, 0)  # the segments between samples that end at a new sample
            tau = self._tau
            self._slope[first:need - 1] = (tau[first + 1:need] - tau[first:need - 1]) \
                / (keep[first + 1:need] - keep[first:need - 1])[:, None]
            self._done = need
        if len(keep) == len(self):  # every sample evaluated (stride 1)
            return self._tau[start:stop].copy()
        # np.interp's rule on the regular grid of samples, all joints at once: between samples keep[lo] <= k <
        # keep[lo + 1], slope · (k − keep[lo]) + τ[lo] with slope = (τ[lo + 1] − τ[lo]) / (keep[lo + 1] − keep[lo])
        # (exactly τ[lo] at a sample), and the last sample's own value. (take: a fancy index costs 4x as much.)
        k = np.arange(start, stop)
        lo = np.minimum(k // stride, len(keep) - 2)
        out = self._slope.take(lo, 0) * (k - keep.take(lo))[:, None] + self._tau.take(lo, 0)
        if stop == len(self):
            out[-1] = self._tau[-1]
        return out


class ArmController:
    """Computed-torque + PD execution of joint references on a :class:`Simulator` (see the module docstring).

    Parameters
    ----------
    sim : Simulator
        The simulator it drives (its actuators are put in servo mode).
    kp, kd : (dofs,) arrays or floats
        PD gains [N·m/rad], [N·m·s/rad].
    substeps : int
        Physics steps per control block; divides :data:`world.STEPS_PER_FRAME`.
    feedforward_stride : int
        Blocks between inverse-dynamics evaluations.
    native : bool
        Step the blocks through :mod:`rskills.sim.native`'s compiled loop when it is built (the same physics as the
        Python loop, which runs otherwise).
    """

    def __init__(self, sim: Simulator, kp=KP, kd=KD, substeps: int = SUBSTEPS,
                 feedforward_stride: int = FEEDFORWARD_STRIDE, native: bool = True):
        if isinstance(substeps, bool) or not isinstance(substeps, int) or substeps < 1 \
                or world.STEPS_PER_FRAME % substeps:
            raise ValueError(f"substeps must be a positive divisor of {world.STEPS_PER_FRAME}, got {substeps!r}")
        if isinstance(feedforward_stride, bool) or not isinstance(feedforward_stride, int) or feedforward_stride < 1:
            raise ValueError(f"feedforward_stride must be a positive integer, got {feedforward_stride!r}")
        self.dofs = dofs = sim.robot.dofs
        self.kp = np.broadcast_to(np.asarray(kp, dtype=float), (dofs,)).copy()
        self.kd = np.broadcast_to(np.asarray(kd, dtype=float), (dofs,)).copy()
        if not (np.all(np.isfinite(self.kp)) and np.all(np.isfinite(self.kd))) or np.any(self.kp < 0) \
                or np.any(self.kd < 0):
            raise ValueError(f"kp and kd must be finite and non-negative, got {kp}, {kd}")
        self.sim = sim
        self.substeps = substeps
        self.feedforward_stride = feedforward_stride
        self.native = native
        m, ix = sim.model, sim.index
        self._qadr, self._vadr, self._act = ix.qadr, ix.vadr, ix.act
        self._effort = sim.robot.effort
        self._ball_q, self._ball_v = ix.ball_qadr, ix.ball_vadr
        self._paddle_site = ix.paddle_site
        self._qsl, self._vsl, self._asl = as_slice(self._qadr), as_slice(self._vadr), as_slice(self._act)
        if not all(isinstance(x, slice) for x in (self._qsl, self._vsl, self._asl)):
            raise ValueError("the arm's joints and actuators must have contiguous addresses (views on the hot path)")
        # Inverse dynamics on a copy without contact detection: the reference is collision-free (a colliding swing
        # is refused before execution) and the ball is far away, so mj_inverse's collision pass finds nothing and
        # only costs time (about a third of mj_inverse); the torques are the same.
        self._id_model = copy.copy(m)
        self._id_model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
        self._scratch = mujoco.MjData(self._id_model)
        ix.park_ball(self._scratch)

    # ------------------------------------------------------------------------------------- reference

    def inverse_dynamics(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
        """Joint torques [N·m] (K, dofs) realising accelerations ``qdd`` at states ``(q, qd)``, each (K, dofs).

        MuJoCo's ``mj_inverse`` (mass matrix with armature, bias, joint damping, joint limits; no contacts) on a copy
        of the simulator's model taken when the controller was built.
        """
        m, d = self._id_model, self._scratch
        lib = native.library() if self.native else None
        if lib is not None:
            return native.inverse_dynamics(lib, m, d, q, qd, qdd, self._qsl.start, self._vsl.start)
        out = np.empty((len(q), self.dofs))
        qpos, qvel, qacc = d.qpos[self._qsl], d.qvel[self._vsl], d.qacc[self._vsl]
        force, inverse = d.qfrc_inverse[self._vsl], mujoco.mj_inverse
        for k in range(len(q)):
            qpos[:] = q[k]
            qvel[:] = qd[k]
            qacc[:] = qdd[k]
            inverse(m, d)
            out[k] = force
        return out

    def feedforward(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
        """Inverse dynamics every ``feedforward_stride`` samples (and the last), linearly interpolated, (K, dofs)."""
        return Feedforward(self, q, qd, qdd).rows(0, len(q))

    # ------------------------------------------------------------------------------------- execution

    def run(self, ends: np.ndarray, q_ref: np.ndarray, qd_ref: np.ndarray, tau_ff: np.ndarray | Feedforward,
            watch=None, record: bool | Literal["joints"] = True) -> tuple[BlockLog | None, bool]:
        """Run control blocks ending at global steps ``ends`` (K,) with per-block references (K, dofs).

        Parameters
        ----------
        ends : (K,) int array
            Block ends, from :func:`block_ends`; the first block starts at the simulator's current step.
        q_ref, qd_ref, tau_ff : (K, dofs) arrays
            Reference position [rad], velocity [rad/s] and feedforward torque [N·m] held over each block;
            ``tau_ff`` may be a :class:`Feedforward`, evaluated :data:`FEEDFORWARD_CHUNK` blocks at a time as the run
            reaches them.
        watch : callable, optional
            ``watch(data, step) -> bool`` called after the run's first block and after every block when MuJoCo
            reports contacts (and after the first block without them again); True stops the run.
        record : bool or "joints"
            What to sample at the blocks' ends: True the whole log; ``"joints"`` the arm's joints only (the log's
            ``step``, ``q``, ``qd`` and ``torque``; its ball and paddle arrays empty, (0, 3): what a swing's tracking
            error needs); False nothing (no log: a trial nobody records needs none of its waiting and braking). The
            physics is the same in all three.

        Returns
        -------
        log : BlockLog or None
            The blocks actually run (None if ``record`` is False).
        stopped : bool
            Whether ``watch`` stopped the run early.
        """
        if record not in (True, False, "joints"):
            raise ValueError(f"record must be True, False or 'joints', got {record!r}")
        sim, m, d = self.sim, self.sim.model, self.sim.data
        k_total = len(ends)
        if k_total == 0:
            if record is False:
                return None, False
            empty = np.empty((0, self.dofs))
            return BlockLog(np.empty(0, dtype=int), empty, empty, np.empty((0, 3)), np.empty((0, 3)),
                            np.empty((0, 3)), empty), False
        # |q_ref| <= the smallest bound suffices (one reduction); else joint by joint
        if not np.abs(q_ref).max() <= sim.ctrl_bound_min and (np.abs(q_ref) > sim.ctrl_bound).any():
            raise SwingRefused("a reference position is outside the actuators' control range")
        sim.servo(self.kp, self.kd)  # then write only what changes per block
        lazy = isinstance(tau_ff, Feedforward)
        if lazy:
            bias, filled = np.empty((k_total, self.dofs)), 0  # rows [0, filled) written
        else:  # biasprm[0]: τ = kp (q_ref − q) − kd q̇ + (τ_ff + kd q̇_ref)
            bias, filled = tau_ff + self.kd * qd_ref, k_total
        starts = np.empty_like(ends)
        starts[0], starts[1:] = round(d.time / m.opt.timestep), ends[:-1]
        steps = ends - starts
        if steps.min() < 1:
            raise ValueError("block ends must be after the simulator's current step and increasing")
        full, joints = record is True, record == "joints"
        states = pp = qs = qds = None
        if full:  # one mj_getState per block (qpos and qvel together) is cheaper than copying four slices
            states, pp = np.empty((k_total + 1, m.nq + m.nv)), np.empty((k_total, 3))
            mujoco.mj_getState(m, d, states[0], _STATE_QPOS_QVEL)
        elif joints:  # two slices are cheaper than the whole state
            qs, qds = np.empty((k_total + 1, self.dofs)), np.empty((k_total + 1, self.dofs))
            qs[0], qds[0] = d.qpos[self._qsl], d.qvel[self._vsl]
        blocks = self._block_runner(steps, bias, np.ascontiguousarray(q_ref, dtype=float), lazy, watch is not None,
                                    states, pp, qs, qds)
        stopped, k, n = False, 0, 0
        while k < k_total:
            if lazy and k == filled:  # a lazy feedforward's next chunk
                filled = min(k + FEEDFORWARD_CHUNK, k_total)
                bias[k:filled] = tau_ff.rows(k, filled) + self.kd * qd_ref[k:filled]
            n, watch_due = blocks(k, filled)
            if watch_due and watch(d, int(ends[n - 1])):
                stopped = True
                break
            k = n
        if record is False:
            return None, stopped
        if full:
            qpos_all, qvel_all = states[:n + 1, :m.nq], states[:n + 1, m.nq:]
            qs, qds = qpos_all[:, self._qsl], qvel_all[:, self._vsl]
            bp = qpos_all[1:, self._ball_q:self._ball_q + 3].copy()
            bvel = qvel_all[1:, self._ball_v:self._ball_v + 3].copy()
            pp = pp[:n]
        else:
            qs, qds = qs[:n + 1], qds[:n + 1]
            bp = bvel = pp = np.empty((0, 3))
        tau = tau_ff.rows(0, n) if lazy else tau_ff[:n]
        torque = self.kp * (q_ref[:n] - qs[:n]) + self.kd * (qd_ref[:n] - qds[:n]) + tau
        return BlockLog(ends[:n].copy(), qs[1:].copy(), qds[1:].copy(), bp, bvel, pp, torque), stopped

    def _block_runner(self, steps: np.ndarray, bias: np.ndarray, q_ref: np.ndarray, lazy: bool, watch: bool,
                      states: np.ndarray | None, paddle: np.ndarray | None, qs: np.ndarray | None,
                      qds: np.ndarray | None):
        """``blocks(start, stop) -> (next, watch_due)``, running blocks ``[start, stop)`` of one :meth:`run` (see
        :class:`rskills.sim.native.BlockRunner` for the arguments; ``lazy``: ``bias`` is filled as the run goes):
        the native loop when it is built and the simulator steps MuJoCo itself, else the same loop in Python."""
        sim, m, d = self.sim, self.sim.model, self.sim.data
        plain = type(sim).advance is _PLAIN_ADVANCE
        lib = native.library() if self.native and plain else None
        if lib is not None:
            return native.BlockRunner(lib, m, d, steps, bias, q_ref, self._asl.start, watch, states,
                                      _STATE_QPOS_QVEL, paddle, self._paddle_site, qs, qds, self._qsl.start,
                                      self._vsl.start)
        steps = steps.tolist()  # a list's items are cheaper to take one by one
        # a held reference (every block's the same, e.g. :meth:`hold_reference`) is written once
        held = not lazy and bool((q_ref == q_ref[0]).all() and (bias == bias[0]).all())
        # views bound once (slices where the addresses are contiguous): the loop is the hot path
        bias_col, ctrl = m.actuator_biasprm[self._asl, 0], d.ctrl[self._asl]
        # mj_step itself when the simulator steps MuJoCo (a Python call less per block); a subclass's own advance
        advance = partial(mujoco.mj_step, m, d) if plain else sim.advance
        full, joints = states is not None, qs is not None
        get, spec, paddle_p = mujoco.mj_getState, _STATE_QPOS_QVEL, d.site_xpos[self._paddle_site]
        qpos, qvel = d.qpos[self._qsl], d.qvel[self._vsl]
        if held:
            bias_col[:] = bias[0]
            ctrl[:] = q_ref[0]
        # the watch also looks after the first block: contacts seen at the previous run's end may have ended since
        had_contacts = [True]

        def blocks(start: int, stop: int) -> tuple[int, bool]:
            for k in range(start, stop):
                if not held:
                    bias_col[:] = bias[k]
                    ctrl[:] = q_ref[k]
                advance(steps[k])
                if full:
                    get(m, d, states[k + 1], spec)
                    paddle[k] = paddle_p
                elif joints:
                    qs[k + 1] = qpos
                    qds[k + 1] = qvel
                if watch and (d.ncon or had_contacts[0]):  # also once after contacts end
                    had_contacts[0] = bool(d.ncon)
                    return k + 1, True
            return stop, False
        return blocks

    def hold_reference(self, q: np.ndarray, count: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """References holding ``q`` at rest for ``count`` blocks: q (count, dofs), zero velocity, gravity torques."""
        q = np.asarray(q, dtype=float)
        tau = self.inverse_dynamics(q[None], np.zeros((1, self.dofs)), np.zeros((1, self.dofs)))[0]
        q_ref, tau_ff = np.empty((count, self.dofs)), np.empty((count, self.dofs))
        q_ref[:], tau_ff[:] = q, tau  # rows by broadcasting: cheaper than np.tile
        return q_ref, np.zeros((count, self.dofs)), tau_ff

    def swing_reference(self, swing: Trajectory, start_step: int, ends: np.ndarray, first_start: int | None = None,
                        lazy: bool = False) -> tuple[np.ndarray, np.ndarray, np.ndarray | Feedforward]:
        """Swing references at the midpoints of the blocks ending at ``ends``, the swing starting at ``start_step``,
        the first block at ``first_start`` (default ``start_step``).

        After the swing's end the reference is :func:`~rskills.sim.blocks.follow_through` (τ = 0.1 s); the
        feedforward is :meth:`feedforward` along it (:func:`rskills.sim.blocks.swing_reference`), or with ``lazy``
        the same as a :class:`Feedforward` that :meth:`run` evaluates as it reaches its rows (for a run that may
        stop early: the follow-through stops at the ball's bounce, on average about half way).
        """
        q, qd, qdd = swing_reference(swing, start_step, ends, self.sim.timestep, self.sim.robot, first_start)
        return q, qd, Feedforward(self, q, qd, qdd) if lazy else self.feedforward(q, qd, qdd)

    def execute(self, swing: Trajectory, watch=None, **tolerances) -> Execution:
        """Check and execute ``swing`` from the simulator's current time; return the execution and its error.

        The swing's sample ``swing.t[0]`` is played at the current simulated time; execution ends at the swing's
        end (rounded to a physics step). Raises :class:`SwingRefused` (see :func:`check_swing`; the limits are
        ``sim.robot``'s).
        """
        check_swing(swing, robot=self.sim.robot, **tolerances)
        h = self.sim.timestep
        start = round(self.sim.time / h)
        stop = start + round(swing.duration / h)
        ends = block_ends(start, stop, self.substeps)
        q_ref, qd_ref, tau_ff = self.swing_reference(swing, start, ends)
        log, _ = self.run(ends, q_ref, qd_ref, tau_ff, watch)
        return self.evaluate(swing, start, log)

    def evaluate(self, swing: Trajectory, start_step: int, log: BlockLog) -> Execution:
        """Tracking error of the blocks of ``log`` that lie within the swing started at ``start_step``."""
        h = self.sim.timestep
        s = (log.step - start_step) * h
        k = int(np.count_nonzero(s <= swing.duration + 1e-9))  # a prefix: the steps increase
        s, q = s[:k], log.q[:k]
        ref = swing_position_at(swing, s)
        err = np.abs(q - ref)
        clipped = np.abs(log.torque[:k]) > self._effort
        n = max(k, 1)
        # np.add.reduce(·) / k is np.mean's own arithmetic, without its Python wrapper
        error = TrackingError(np.sqrt(np.add.reduce(err**2, axis=0) / k) if k else np.zeros(self.dofs),
                              err.max(axis=0) if k else np.zeros(self.dofs),
                              float(clipped.any(axis=1).sum() / n), clipped.sum(axis=0) / n)
        return Execution(s, ref, error, log)
