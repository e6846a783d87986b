"""The trial controller's inverse dynamics and its logged state."""

import mujoco
import numpy as np
import pytest

from rskills.sim import HOME, Q_MAX, Q_MIN
from rskills.sim import test_set as throws
from rskills.sim.control import ArmController
from rskills.sim.world import FAR_AWAY


def test_inverse_dynamics_equals_mj_inverse_on_the_simulators_own_model(sim):
    """The controller's contact-free copy of the model gives MuJoCo's inverse dynamics bit for bit."""
    ctl = ArmController(sim)
    rng = np.random.default_rng(3)
    q = HOME + rng.uniform(-0.3, 0.3, (20, 6))
    qd, qdd = rng.uniform(-2, 2, (20, 6)), rng.uniform(-30, 30, (20, 6))
    m = sim.model
    d = mujoco.MjData(m)
    ball = m.joint("ball/")
    d.qpos[ball.qposadr[0]:ball.qposadr[0] + 4] = (*FAR_AWAY, 1.0)
    expected = np.empty((20, 6))
    for k in range(20):
        d.qpos[:6], d.qvel[:6], d.qacc[:6] = q[k], qd[k], qdd[k]
        mujoco.mj_inverse(m, d)
        expected[k] = d.qfrc_inverse[:6]
    assert np.all((q >= Q_MIN) & (q <= Q_MAX))
    np.testing.assert_array_equal(ctl.inverse_dynamics(q, qd, qdd), expected)


def test_logged_state_is_the_simulators_state(sim):
    """The block log (read with mj_getState) holds the joints and ball of the simulator at each block's end."""
    p, v = throws(1)
    ctl = ArmController(sim)
    sim.reset(p[0], v[0], q=HOME)
    ends = np.arange(3, 31, 3)
    log, _ = ctl.run(ends, *ctl.hold_reference(HOME, len(ends)))
    np.testing.assert_array_equal(log.q[-1], sim.joint_positions())
    np.testing.assert_array_equal(log.qd[-1], sim.joint_velocities())
    np.testing.assert_array_equal(log.ball_position[-1], sim.ball_position())
    np.testing.assert_array_equal(log.ball_velocity[-1], sim.ball_velocity())
    assert log.q.shape == (len(ends), 6) and log.ball_position.shape == (len(ends), 3)


def test_every_recording_mode_steps_the_same_physics_and_stops_at_the_same_block(sim):
    """``record=False`` (no log) and ``record="joints"`` (the joints' log only) give the same simulator state and
    the same stop as a recorded run, for a held reference (written once) and a moving one (written per block), with a
    watch that stops at the ball's first contact; the joints' log equals the whole log's joints and torques."""
    p, v = throws(1)
    ctl = ArmController(sim)
    ends = np.arange(5, 1801, 5)
    held = ctl.hold_reference(HOME, len(ends))
    moving = tuple(x.copy() for x in held)
    moving[0][:, 0] += np.linspace(0.0, 0.2, len(ends))

    def watch(data, step):
        return data.ncon > 0

    finals = []
    for reference in (held, moving):
        runs = []
        for record in (True, False, "joints"):
            sim.reset(p[0], v[0], q=HOME)
            log, stopped = ctl.run(ends, *reference, watch, record=record)
            runs.append((log, stopped, sim.time, sim.data.qpos.copy(), sim.data.qvel.copy()))
        (log, *recorded), (none, *unrecorded), (joints, *joints_only) = runs
        assert none is None and log is not None and recorded[0]  # the ball bounced: the watch stopped all three
        for other in (unrecorded, joints_only):
            assert recorded[:2] == other[:2]
            np.testing.assert_array_equal(recorded[2], other[2])
            np.testing.assert_array_equal(recorded[3], other[3])
        for name in ("step", "q", "qd", "torque"):
            np.testing.assert_array_equal(getattr(joints, name), getattr(log, name))
        assert joints.ball_position.shape == joints.paddle_position.shape == (0, 3)
        finals.append(recorded[2])
    assert not np.array_equal(*finals)  # the moving reference moved the arm


def test_a_run_refuses_an_unknown_recording_mode(sim):
    ctl = ArmController(sim)
    with pytest.raises(ValueError, match="record must be"):
        ctl.run(np.arange(5, 50, 5), *ctl.hold_reference(HOME, 9), record="ball")


def test_follow_through_blocks_are_sampled_at_their_own_midpoints(sim):
    """Blocks that start at the swing's end are referenced after it (the follow-through), not from its start."""
    from rskills.primitives import Trajectory
    from rskills.sim.blocks import FOLLOW_THROUGH_TAU, block_ends, follow_through

    t = np.linspace(0.0, 0.5, 501)
    q = HOME + 0.2 * np.sin(np.pi * t)[:, None]
    qd = 0.2 * np.pi * np.cos(np.pi * t)[:, None] * np.ones(6)
    swing = Trajectory(t, q, qd, np.gradient(qd, t, axis=0))
    h, start, stop = sim.timestep, 7, 7 + 900  # a start off the blocks' grid: the first follow-through block is short
    ends = block_ends(stop, stop + 30, 3)
    q_ref, qd_ref, _ = ArmController(sim).swing_reference(swing, start, ends, stop)
    mid = (np.concatenate([[stop], ends[:-1]]) + ends) / 2
    expected = follow_through(q[-1], qd[-1], (mid - stop) * h, FOLLOW_THROUGH_TAU)
    np.testing.assert_allclose(q_ref, expected[0], rtol=0, atol=1e-12)
    np.testing.assert_allclose(qd_ref, expected[1], rtol=0, atol=1e-12)


def test_a_lazy_feedforward_equals_the_whole_one_row_for_row(sim):
    """Rows of a :class:`Feedforward` asked for in any chunks equal the same rows of the whole feedforward bit for
    bit (the evaluated samples are the whole reference's), for a stride that divides the length and one that does
    not; the whole is the samples' linear interpolation (np.interp's) and exactly the samples at their rows; and a run
    with it steps the same physics as with the array."""
    from rskills.sim.control import Feedforward

    rng = np.random.default_rng(4)
    n = 101
    q = HOME + 0.2 * np.sin(np.linspace(0, 3, n))[:, None] * rng.uniform(0.5, 1, 6)
    qd, qdd = np.gradient(q, axis=0) * 600, np.gradient(np.gradient(q, axis=0), axis=0) * 600**2
    for stride in (1, 4, 5):
        ctl = ArmController(sim, feedforward_stride=stride)
        whole = ctl.feedforward(q, qd, qdd)
        lazy = Feedforward(ctl, q, qd, qdd)
        cuts = [0, 3, 4, 17, 60, 60, 99, 101]
        parts = [lazy.rows(a, b) for a, b in zip(cuts[:-1], cuts[1:])]
        np.testing.assert_array_equal(np.concatenate(parts), whole)
        np.testing.assert_array_equal(Feedforward(ctl, q, qd, qdd).rows(50, 51), whole[50:51])
        samples = np.unique(np.append(np.arange(0, n, stride), n - 1))
        tau = ctl.inverse_dynamics(q[samples], qd[samples], qdd[samples])
        by_interp = np.stack([np.interp(np.arange(n), samples, column) for column in tau.T], axis=1)
        # np.interp's rule: equal bit for bit where NumPy evaluates it without a fused multiply-add (x86-64)
        np.testing.assert_allclose(whole, by_interp, rtol=4 * np.finfo(float).eps, atol=0)
        np.testing.assert_array_equal(whole[samples], tau)  # the samples themselves, exactly
    with pytest.raises(ValueError, match="outside"):
        lazy.rows(100, 102)
    p, v = throws(1)
    ends = np.arange(3, 3 * n + 1, 3)
    finals = []
    for tau in (whole, Feedforward(ctl, q, qd, qdd)):
        sim.reset(p[0], v[0], q=q[0])
        log, _ = ctl.run(ends, q, qd, tau)
        finals.append((sim.data.qpos.copy(), log.torque))
    np.testing.assert_array_equal(finals[0][0], finals[1][0])
    np.testing.assert_array_equal(finals[0][1], finals[1][1])


def test_a_watcher_sees_contacts_end_between_two_runs(sim):
    """A ball bouncing twice on the table, its blocks split into two runs right after the first contact's last
    block: the referee counts the second contact as the bounce after the hit, as it does in one unsplit run (a watch
    called only on contacts would not see the first contact end between the runs, and would miss the second)."""
    from rskills.sim.referee import Referee
    from rskills.sim.world import BALL_RADIUS, TABLE_HEIGHT

    ctl, referee = ArmController(sim), Referee(sim.model, sim.robot)
    ends = np.arange(5, 1801, 5)
    reference = ctl.hold_reference(HOME, len(ends))
    drop = np.array([-0.4, -1.6, TABLE_HEIGHT + BALL_RADIUS + 0.08])
    seen = []

    def table_blocks(data, step):
        ball = referee._ball
        if any(ball in pair and set(pair) - {ball} <= set(referee._surfaces) for pair in
               zip(data.contact.geom1[:data.ncon].tolist(), data.contact.geom2[:data.ncon].tolist())):
            seen.append(step)
        return False

    sim.reset(drop, np.zeros(3), q=HOME)
    ctl.run(ends, *reference, table_blocks, record=False)
    first_end = next(s for s, t in zip(seen, seen[1:]) if t - s > 5)  # the first contact's last block
    second = seen[seen.index(first_end) + 1]
    split = int(np.searchsorted(ends, first_end)) + 1  # run 1: blocks up to and with first_end
    for runs in ((slice(None),), (slice(None, split), slice(split, None))):
        sim.reset(drop, np.zeros(3), q=HOME)
        referee.start(hit_step=first_end)
        for part in runs:
            _, stopped = ctl.run(ends[part], *(x[part] for x in reference), referee.watch, record=False)
            if stopped:
                break
        assert referee.bounce is not None and referee.bounce[0].startswith("table"), runs
        assert referee.bounce[1] == pytest.approx(second * sim.timestep), runs


def test_the_follow_through_is_clipped_only_where_it_reaches_a_limit():
    """Inside the limits the braking is the exponential itself (the clipping skipped changes no bit); a joint that
    brakes past its limit stops there, its velocity and acceleration zero from then on, the others untouched."""
    from rskills.sim.blocks import follow_through
    from rskills.sim.robots import BIOROB

    s = np.linspace(0.0, 0.5, 300)
    q_end, qd_end, tau = np.zeros(6), np.full(6, 0.5), 0.1
    decay = np.exp(-s / tau)[:, None]
    free = (q_end + qd_end * tau * (1.0 - decay), qd_end * decay, -qd_end / tau * decay)
    for got, want in zip(follow_through(q_end, qd_end, s, tau), free):
        np.testing.assert_array_equal(got, want)
    q_end = BIOROB.upper - 0.01  # 0.05 rad of braking left: every joint reaches its upper limit
    q, qd, qdd = follow_through(q_end, qd_end, s, tau)
    at_limit = q_end + qd_end * tau * (1.0 - decay) > BIOROB.upper
    assert at_limit.any() and not at_limit.all()
    np.testing.assert_array_equal(q[at_limit], np.broadcast_to(BIOROB.upper, q.shape)[at_limit])
    assert not qd[at_limit].any() and not qdd[at_limit].any()
    np.testing.assert_array_equal(qd[~at_limit], (qd_end * decay)[~at_limit])


def test_a_reference_one_ulp_beyond_the_control_range_is_refused(sim):
    """The control-range check (the smallest bound first, then joint by joint) at its boundaries: a reference
    exactly at a joint's bound runs, one ulp beyond it is refused, for the joint of the smallest bound and another."""
    from rskills.sim.swing_check import SwingRefused

    ctl, bound = ArmController(sim), sim.ctrl_bound
    ends = np.arange(3, 31, 3)
    for joint in (int(np.argmin(bound)), int(np.argmax(bound))):
        for sign in (1.0, -1.0):
            q_ref = np.zeros((len(ends), 6))
            q_ref[4, joint] = sign * bound[joint]
            sim.reset(q=HOME)
            ctl.run(ends, q_ref, np.zeros_like(q_ref), np.zeros_like(q_ref), record=False)
            q_ref[4, joint] = np.nextafter(sign * bound[joint], sign * np.inf)
            sim.reset(q=HOME)
            with pytest.raises(SwingRefused, match="control range"):
                ctl.run(ends, q_ref, np.zeros_like(q_ref), np.zeros_like(q_ref), record=False)
