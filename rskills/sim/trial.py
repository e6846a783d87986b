"""One table-tennis trial on the fast path: throw, wait, swing, follow the ball to its next bounce, referee.

Timeline (simulated time from the launch, in physics steps of 1/1800 s):

1. reset: the ball at its launch state, the arm at the swing's first sample;
2. wait until ``t_start``, holding the swing's first pose (PD + gravity torques, blocks of ``idle_substeps``);
3. execute the swing (:class:`~rskills.sim.control.ArmController`); ``t_hit = t_start + swing.duration``;
4. brake (:func:`~rskills.sim.blocks.follow_through`, 0.5 s) and hold, until the ball's next bounce after
   ``t_hit`` or ``time_limit``;
5. referee (:class:`~rskills.sim.referee.Referee`).

Before 2, the swing is checked (:func:`~rskills.sim.swing_check.check_swing`) and sampled for collisions
(:class:`~rskills.sim.collision.CollisionChecker`); a refused or colliding swing is not executed and the outcome
says why (``executed=False``, ``infeasible``), as the thesis discards such trials.

Recording (topics under ``topic``, default ``/trial``; record times are ``time`` + simulated time):
``<topic>/planned`` and ``<topic>/executed`` joint trajectories (``kind="planned"`` / ``"executed"``, the latter
every ``record_every``-th control block), ``<topic>/ball`` ball ground truth at 120 Hz, ``<topic>/paddle`` the paddle
centre at the same instants (arrays ``t`` [s] and ``position`` (K, 3) [m], as simulated: one physics step behind the
measured joints), ``<topic>/arm`` the arm as a polyline for the viewer (arrays ``t`` and ``points`` (K, 8, 3): base,
link origins, paddle centre; 15 Hz), and ``<topic>/outcome`` the outcome (:meth:`TrialOutcome.record`).
"""

from __future__ import annotations

import weakref

import numpy as np

from rskills.primitives.trajectory import Trajectory
from rskills.sim import world
from rskills.sim.blocks import block_ends
from rskills.sim.collision import INTERVAL, CollisionChecker
from rskills.sim.control import ArmController, BlockLog
from rskills.sim.referee import Referee, TrialOutcome, not_executed
from rskills.sim.simulator import Simulator
from rskills.sim.swing_check import SwingRefused, check_swing

TIME_LIMIT = 3.0
"""Default end of a trial [s] since the launch, if the ball has not bounced after ``t_hit`` by then."""
BRAKE_DURATION = 0.5
"""Follow-through braking time after the swing [s] (5 time constants of 0.1 s)."""
_RUNNERS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()
IDLE_SUBSTEPS = 5
"""Physics steps per block while the arm holds still (a ball contact lasts ≥ 7 steps, so none is missed)."""


class TrialRunner:
    """The parts a trial needs, built once per simulator: controller, referee, collision checker.

    Parameters
    ----------
    sim : Simulator
    controller : ArmController, optional
        Default gains if not given. Its ``native`` choice is the collision checker's too.
    margin : float
        Collision-check margin [m].
    """

    def __init__(self, sim: Simulator, controller: ArmController | None = None, margin: float = 0.0):
        self.sim = sim
        self.controller = controller if controller is not None else ArmController(sim)
        self.referee = Referee(sim.model, sim.robot)
        self.checker = CollisionChecker(sim.model, margin, sim.robot, native=self.controller.native)

    def __call__(self, throw, swing: Trajectory, t_start: float, recorder=None, record_every: int = 1, *,
                 time_limit: float = TIME_LIMIT, check_collisions: bool = True, collision_interval: float = INTERVAL,
                 idle_substeps: int = IDLE_SUBSTEPS, index: int = 0, time: float = 0.0,
                 topic: str = "/trial") -> TrialOutcome:
        """Run one trial; see :func:`run_trial`."""
        sim, ctl, ref = self.sim, self.controller, self.referee
        position, velocity = (np.asarray(x, dtype=float) for x in throw)
        if not (np.isfinite(t_start) and t_start >= 0):
            raise ValueError(f"t_start must be a finite time >= 0 [s], got {t_start}")
        if isinstance(record_every, bool) or not isinstance(record_every, int) or record_every < 1:
            raise ValueError(f"record_every must be a positive integer, got {record_every!r}")
        if world.STEPS_PER_FRAME % idle_substeps:
            raise ValueError(f"idle_substeps must divide {world.STEPS_PER_FRAME}, got {idle_substeps}")
        h = sim.timestep
        s_start = round(t_start / h)
        try:
            check_swing(swing, robot=sim.robot)
        except SwingRefused as refused:
            duration = float(np.ptp(np.asarray(swing.t, dtype=float)))
            t_hit = (s_start + (round(duration / h) if np.isfinite(duration) else 0)) * h
            outcome = not_executed(t_hit, refused.reason)
            self._record(recorder, outcome, swing, s_start, None, throw, record_every, index, time, topic)
            return outcome
        s_hit = s_start + round(swing.duration / h)
        t_hit = s_hit * h
        if check_collisions:
            found = self.checker.check(swing, collision_interval)
            if found:
                c = found[0]
                pairs = tuple(sorted({f.pair for f in found}))
                outcome = not_executed(t_hit, f"the planned swing collides: {c.geom1} with {c.geom2} at "
                                              f"{c.time:.3f} s into the swing", pairs)
                self._record(recorder, outcome, swing, s_start, None, throw, record_every, index, time, topic)
                return outcome
        if time_limit <= t_hit:
            raise ValueError(f"time_limit {time_limit} s must be after t_hit {t_hit} s")
        s_end = round(time_limit / h)
        robot = sim.robot
        sim.reset(position, velocity, q=np.minimum(np.maximum(swing.q[0], robot.lower), robot.upper), qd=swing.qd[0])
        ref.start(s_hit)
        logs: list[BlockLog | None] = []
        keep = recorder is not None  # only a recorded trial needs the log of its waiting and braking
        # 2. wait
        ends = block_ends(0, s_start, idle_substeps)
        log, _ = ctl.run(ends, *ctl.hold_reference(swing.q[0], len(ends)), ref.watch,  # never stops: before t_hit
                         record=keep)
        logs.append(log)
        # 3. swing
        ends = block_ends(s_start, s_hit, ctl.substeps)
        log, _ = ctl.run(ends, *ctl.swing_reference(swing, s_start, ends), ref.watch,  # never stops: up to t_hit
                         record=True if keep else "joints")
        logs.append(log)
        execution = ctl.evaluate(swing, s_start, log)
        q_hit, ball_p, ball_v = sim.joint_positions(), sim.ball_position(), sim.ball_velocity()  # at t_hit
        # 4. brake, then hold, until the next bounce
        s_brake = min(s_hit + round(BRAKE_DURATION / h), s_end)
        ends = block_ends(s_hit, s_brake, ctl.substeps)
        log, stopped = ctl.run(ends, *ctl.swing_reference(swing, s_start, ends, s_hit, lazy=True), ref.watch,
                               record=keep)
        logs.append(log)
        if not stopped and s_brake < s_end:
            ends = block_ends(s_brake, s_end, idle_substeps)
            log, stopped = ctl.run(ends, *ctl.hold_reference(sim.joint_positions(), len(ends)), ref.watch,
                                   record=keep)
            logs.append(log)
        err = execution.error
        outcome = ref.outcome(t_hit, ball_p, ball_v, q_hit, err.rms, err.max, err.clipped_fraction)
        self._record(recorder, outcome, swing, s_start, BlockLog.concatenate(logs) if keep else None,
                     (position, velocity), record_every, index, time, topic)
        return outcome

    def _record(self, recorder, outcome: TrialOutcome, swing: Trajectory, s_start: int, log: BlockLog | None,
                throw, record_every: int, index: int, time: float, topic: str) -> None:
        """Write the trial to ``recorder`` (module docstring); ``log`` is None when nothing was executed."""
        if recorder is None:
            return
        position, velocity = throw
        h = self.sim.timestep
        t_start = s_start * h
        if np.all(np.isfinite(np.asarray(swing.q, float))) and np.all(np.isfinite(np.asarray(swing.t, float))):
            recorder.trajectory(f"{topic}/planned", np.asarray(swing.t) - swing.t[0] + t_start, swing.q, swing.qd,
                                swing.qdd, kind="planned", label="swing", time=time)
        if log is not None and len(log.step):
            keep = slice(None, None, record_every)
            t = np.concatenate([[0.0], log.step[keep] * h])
            q = np.vstack([swing.q[0], log.q[keep]])
            qd = np.vstack([swing.qd[0], log.qd[keep]])
            recorder.trajectory(f"{topic}/executed", t, q, qd, kind="executed", label="sim", time=time)
            frames = log.step % world.STEPS_PER_FRAME == 0
            tf = np.concatenate([[0.0], log.step[frames] * h])
            bp = np.vstack([position, log.ball_position[frames]])
            bv = np.vstack([velocity, log.ball_velocity[frames]])
            robot = self.sim.robot
            first_paddle = self.referee.paddle_position(np.clip(swing.q[0], robot.lower, robot.upper))
            # One message per trial, like a trajectory: per-sample ball records cost more than the trial itself.
            recorder.arrays(f"{topic}/ball", time=time, attrs={"kind": "ball_truth"}, t=tf, position=bp,
                            velocity=bv)
            paddle = np.vstack([first_paddle, log.paddle_position[frames]])
            recorder.arrays(f"{topic}/paddle", time=time, t=tf, position=paddle)
            # The arm for the 3D view, from the measured joints, at an eighth of the camera rate (15 Hz).
            arm_frames = np.flatnonzero(frames)[::8]
            recorder.arrays(f"{topic}/arm", time=time, t=log.step[arm_frames] * h,
                            points=self.referee.arm_points(log.q[arm_frames]))
        recorder.trial(time + outcome.t_hit, index, topic=f"{topic}/outcome", **outcome.record())


def run_trial(sim: Simulator, throw, swing: Trajectory, t_start: float, recorder=None, record_every: int = 1,
              **options) -> TrialOutcome:
    """Run one trial (module docstring): throw, wait until ``t_start``, swing, follow the ball, referee.

    Parameters
    ----------
    sim : Simulator
        Reset by this call.
    throw : (position (3,), velocity (3,))
        Launch state [m], [m/s].
    swing : Trajectory
        Planned joint trajectory (T, 6); its first sample is played at ``t_start`` and its last at ``t_hit``.
    t_start : float
        When the swing starts [s] since the launch (rounded to a physics step).
    recorder : rskills.logs.Recorder, optional
        Where to record the trial (module docstring).
    record_every : int
        Record every this many control blocks of the executed trajectory.
    **options
        ``time_limit`` [s] (default 3), ``check_collisions`` (True), ``collision_interval`` [s] (0.005),
        ``idle_substeps`` (4), ``index`` (trial index in the log), ``time`` (record-time offset [s]), ``topic``
        ("/trial"); see :class:`TrialRunner`.

    Returns
    -------
    TrialOutcome
    """
    runner = _RUNNERS.get(sim)
    if runner is None:  # one per simulator: building the scratch data costs a little
        runner = _RUNNERS[sim] = TrialRunner(sim)
    return runner(throw, swing, t_start, recorder, record_every, **options)
