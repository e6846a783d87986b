"""A full trial: scripted strike of a test-set throw, refereeing, determinism, refusal, collisions, recording."""

import dataclasses

import numpy as np
import pytest

from rskills.primitives import Trajectory
from rskills.sim import HOME, Q_MAX, Q_MIN, VELOCITY_LIMIT, Simulator
from rskills.sim import test_set as throws
from rskills.sim.control import ArmController
from rskills.sim.referee import BOUNCE_CODES, NOT_EXECUTED_COST, TrialOutcome
from rskills.sim.scripted import Kinematics, scripted_swing
from rskills.sim.swing_check import SwingRefused, check_swing
from rskills.sim.trial import run_trial
from rskills.sim.world import NET_Y

MAX_TRACKING_ERROR = 2e-3
"""[rad] per joint over a swing (measured: ≤ 1.22 mrad over the executed scripted strikes of the test set)."""


@pytest.fixture(scope="module")
def throw():
    p, v = throws(1)
    return p[0], v[0]


@pytest.fixture(scope="module")
def strike(sim, throw):
    return scripted_swing(sim, throw)


def _quintic(q0, q1, duration=0.5, dt=0.001) -> Trajectory:
    """Rest-to-rest 5th-order polynomial from ``q0`` to ``q1``."""
    t = np.arange(round(duration / dt) + 1) * dt
    s = (t / duration)[:, None]
    dq = np.asarray(q1) - np.asarray(q0)
    q = q0 + dq * (10 * s**3 - 15 * s**4 + 6 * s**5)
    qd = dq * (30 * s**2 - 60 * s**3 + 30 * s**4) / duration
    qdd = dq * (60 * s - 180 * s**2 + 120 * s**3) / duration**2
    return Trajectory(t, q, qd, qdd)


def _equal(a: TrialOutcome, b: TrialOutcome) -> bool:
    for f in dataclasses.fields(TrialOutcome):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if isinstance(x, np.ndarray):
            if not np.array_equal(x, y, equal_nan=True):
                return False
        elif x != y and not (isinstance(x, float) and np.isnan(x) and np.isnan(y)):
            return False
    return True


def test_scripted_strike_hits_and_returns_the_ball(sim, throw, strike):
    assert strike.aim_error < 0.01
    out = run_trial(sim, throw, strike.swing, strike.t_start)
    assert out.executed and out.infeasible is None and not out.collided
    assert out.hit and out.success, out
    assert out.bounce_surface == "table_far" and out.bounce_position[1] < NET_Y and out.bounce_velocity[1] < 0
    assert out.t_hit == pytest.approx(strike.t_hit) and out.t_touch < out.t_bounce
    # the paddle from the measured joints is where the ball was planned to be, and the cost is small
    np.testing.assert_allclose(out.paddle_position, strike.target, atol=0.01)
    assert out.cost < 0.05
    assert np.all(out.max_error < MAX_TRACKING_ERROR) and np.all(out.rms_error <= out.max_error)
    assert out.clipped_fraction == 0.0
    assert not sim.warnings()


def test_same_throw_and_swing_give_the_identical_outcome(throw, strike):
    outcomes = [run_trial(Simulator(), throw, strike.swing, strike.t_start) for _ in range(2)]
    assert _equal(*outcomes)
    # and a reused simulator gives the same again
    sim = Simulator()
    run_trial(sim, throw, strike.swing, strike.t_start)
    assert _equal(run_trial(sim, throw, strike.swing, strike.t_start), outcomes[0])


def test_a_recorded_trial_has_the_outcome_and_final_state_of_an_unrecorded_one(throw, strike, tmp_path):
    """Only a recorded trial logs its waiting and braking (the controller skips the log otherwise): the physics, the
    outcome and the simulator's final state are the same bit for bit either way."""
    from rskills.logs import Recorder

    plain, recorded = Simulator(), Simulator()
    unrecorded_outcome = run_trial(plain, throw, strike.swing, strike.t_start)
    with Recorder(tmp_path / "log.mcap", experiment="unit", config={}, seed=0) as rec:
        recorded_outcome = run_trial(recorded, throw, strike.swing, strike.t_start, recorder=rec)
    assert _equal(unrecorded_outcome, recorded_outcome) and unrecorded_outcome.hit
    assert plain.time == recorded.time
    np.testing.assert_array_equal(plain.data.qpos, recorded.data.qpos)
    np.testing.assert_array_equal(plain.data.qvel, recorded.data.qvel)


def test_missed_ball_is_no_hit_with_a_finite_cost(sim, throw, strike):
    # a swing turning the arm toward +x, away from the ball (which comes in at x < 0)
    away = _quintic(HOME, HOME + np.array([0.6, 0.0, 0.0, 0.0, 0.0, 0.0]))
    out = run_trial(sim, throw, away, strike.t_start)
    assert out.executed and not out.hit and not out.success
    assert np.isfinite(out.cost) and 0.5 < out.cost < 1.0
    assert out.bounce_surface == "table_near"  # the unhit ball lands on the robot's half


def test_referee_paddle_is_forward_kinematics_of_the_measured_joints(sim, strike):
    from rskills.sim.referee import Referee

    referee = Referee(sim.model)
    sim.reset(q=strike.q_goal)
    centre, _ = sim.paddle_pose()
    np.testing.assert_allclose(referee.paddle_position(strike.q_goal), centre, atol=1e-12)
    np.testing.assert_allclose(Kinematics(sim.model).paddle(strike.q_goal)[0], centre, atol=1e-12)


def test_swing_through_the_table_is_caught_and_not_executed(sim, throw):
    down = np.array([0.0, 1.5, 1.5, 0.0, 0.0, 0.0])  # shoulder and elbow forward: the arm goes into the table
    swing = _quintic(HOME, down, duration=0.8)
    sim.reset()
    out = run_trial(sim, throw, swing, 0.1)
    assert not out.executed and out.collided and not out.hit and not out.success
    assert any("table" in pair for pair in out.collisions), out.collisions
    assert "collides" in out.infeasible
    assert out.cost == NOT_EXECUTED_COST
    assert sim.time == 0.0  # nothing was simulated
    # without the check the arm does hit the table, and the referee sees it
    out = run_trial(sim, throw, swing, 0.1, check_collisions=False)
    assert out.executed and out.collided and any("table" in pair for pair in out.collisions)


def test_collision_checker_finds_self_collision_like_mj_forward(sim):
    from rskills.sim.collision import CollisionChecker

    folded = np.array([1.46, -1.31, -1.88, 0.06, -1.53, 1.25])  # paddle on link1 (test_simulator.py)
    checker = CollisionChecker(sim.model)
    assert ("arm/link1", "arm/paddle") in {tuple(sorted(h[:2])) for h in checker.pose(folded)}
    sim.reset(q=folded)
    assert {frozenset((c.geom1, c.geom2)) for c in sim.arm_collisions()} == \
        {frozenset(h[:2]) for h in checker.pose(folded)}
    assert checker.pose(HOME) == []
    assert checker.check(_quintic(HOME, HOME + 0.2)) == []
    # a margin flags near misses
    near = CollisionChecker(sim.model, margin=0.5).pose(HOME)
    assert near and all(d <= 0.5 for *_, d in near)


@pytest.mark.parametrize(("edit", "reason"), [
    (lambda q, qd: q.__setitem__((100, 2), np.nan), "not finite at sample 100"),
    (lambda q, qd: q.__setitem__((50, 1), Q_MAX[1] + 0.01), "joint limits"),
    (lambda q, qd: q.__setitem__((50, 0), Q_MIN[0] - 0.01), "joint limits"),
    (lambda q, qd: qd.__setitem__((70, 4), -VELOCITY_LIMIT - 0.01), "velocity limit"),
])
def test_bad_swings_are_refused_with_the_reason(sim, throw, strike, edit, reason):
    q, qd = strike.swing.q.copy(), strike.swing.qd.copy()
    edit(q, qd)
    bad = Trajectory.unchecked(strike.swing.t, q, qd, strike.swing.qdd)
    with pytest.raises(SwingRefused, match=reason):
        check_swing(bad)
    sim.reset(q=strike.swing.q[0])
    with pytest.raises(ValueError, match=reason):
        ArmController(sim).execute(bad)
    out = run_trial(sim, throw, bad, strike.t_start)
    assert not out.executed and reason in out.infeasible and not out.collided


def test_tolerances_of_the_refusal(strike):
    q = strike.swing.q.copy()
    q[10, 1] = Q_MAX[1] + 5e-7  # within the 1e-6 rad tolerance
    check_swing(Trajectory.unchecked(strike.swing.t, q, strike.swing.qd, strike.swing.qdd))
    with pytest.raises(SwingRefused, match="shape"):
        check_swing(Trajectory(strike.swing.t, q[:, :5], strike.swing.qd[:, :5], strike.swing.qdd[:, :5]))


def test_smooth_swing_is_tracked_closely_without_clipping(sim):
    goal = HOME + np.array([0.5, -0.3, 0.4, 0.6, -0.5, 0.8])
    swing = _quintic(HOME, goal, duration=0.6)
    sim.reset(q=HOME)
    run = ArmController(sim).execute(swing)
    assert np.all(run.error.max < 1e-3), run.error.max
    assert np.all(run.error.rms < 5e-4)
    assert run.error.clipped_fraction == 0.0
    assert run.executed.q.shape[1] == 6 and run.executed.t[-1] == pytest.approx(0.6)
    np.testing.assert_allclose(sim.joint_positions(), goal, atol=1e-3)
    # step() afterwards is a plain torque motor again
    sim.step(np.zeros(6))


def test_aggressive_swing_clips_and_reports_it(sim):
    goal = HOME + np.array([1.5, 0.0, 0.0, 0.0, 0.0, 0.0])
    swing = _quintic(HOME, goal, duration=0.08)  # far beyond the velocity limit: not refused by execute's caller
    sim.reset(q=HOME)
    run = ArmController(sim).execute(swing, velocity_tolerance=np.inf)
    assert run.error.clipped_fraction > 0 and run.error.clipped_per_joint[0] > 0


def test_trial_is_recorded_and_replays_with_a_3d_scene(sim, throw, strike, tmp_path):
    from rerun.chunk import RrdReader

    from rskills.logs import LogReader, Recorder
    from rskills.logs.replay import replay
    from rskills.sim.world import scene_boxes

    path = tmp_path / "log.mcap"
    with Recorder(path, experiment="unit", config={}, seed=0) as rec:
        out = run_trial(sim, throw, strike.swing, strike.t_start, recorder=rec, record_every=2)
    log = LogReader(path)
    assert {"/trial/planned", "/trial/executed", "/trial/ball", "/trial/paddle", "/trial/outcome"} <= \
        set(log.topics())
    (ball,) = log.read("/trial/ball")  # the whole flight in one message
    np.testing.assert_allclose(np.diff(ball.arrays["t"]), 1 / 120, atol=1e-9)
    np.testing.assert_array_equal(ball.arrays["position"][0], throw[0])
    assert ball.attrs["kind"] == "ball_truth"
    (paddle,) = log.read("/trial/paddle")
    assert paddle.arrays["position"].shape == ball.arrays["position"].shape
    (executed,) = log.read("/trial/executed")
    assert executed.kind == "executed" and executed.q.shape[1] == 6
    (trial,) = log.read("/trial/outcome")
    assert trial.outcome["success"] == out.success and trial.outcome["bounce"] == BOUNCE_CODES["table_far"]
    assert trial.outcome["cost"] == pytest.approx(out.cost)
    paths = {chunk.entity_path for chunk in RrdReader(replay(path, tmp_path / "out.rrd", scene=scene_boxes())).stream()}
    assert {"/world/scene/table", "/world/scene/net", "/world/trial/ball", "/world/trial/paddle",
            "/world/trial/paddle/path", "/world/trial/arm"} <= paths, paths
    (arm_record,) = log.read("/trial/arm")
    points = arm_record.arrays["points"]
    assert points.shape[1:] == (8, 3)
    np.testing.assert_allclose(points[:, 0], np.tile([0.0, 0.0, 0.762], (len(points), 1)), atol=1e-9)  # the base
