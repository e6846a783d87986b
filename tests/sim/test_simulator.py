"""The fast path: input checks, readings, PD servo mode, collisions, determinism."""

import numpy as np
import pytest

from rskills.sim import EFFORT_LIMIT, HOME, JOINT_NAMES, Q_MAX, Simulator, compile_world
from rskills.sim import test_set as throws


def test_model_names_and_options(sim):
    m = sim.model
    assert [m.joint(f"arm/{j}").qposadr[0] for j in JOINT_NAMES] == list(sim.index.qadr)
    assert m.actuator("arm/a6").ctrlrange[1] == 10.0 and m.actuator("arm/a1").forcerange[1] == 50.0
    assert m.opt.noslip_iterations == 0
    assert 1 / 120 / m.opt.timestep == pytest.approx(round(1 / 120 / m.opt.timestep), abs=1e-9)
    ball = m.body("ball/")
    assert ball.mass[0] == pytest.approx(0.0027)
    np.testing.assert_allclose(ball.inertia, 2 / 3 * 0.0027 * 0.02**2)
    assert m.geom("arm/paddle").size[0] == pytest.approx(0.08)


@pytest.mark.parametrize("bad", [np.full(6, np.nan), np.zeros(5), np.zeros((6, 1)), [0, 0, 0, 0, 0, np.inf]])
def test_bad_torques_raise(sim, bad):
    sim.reset()
    with pytest.raises(ValueError, match="torques"):
        sim.step(bad)


@pytest.mark.parametrize("n", [0, -1, 1.5, True])
def test_bad_step_count_raises(sim, n):
    sim.reset()
    with pytest.raises(ValueError, match="n must"):
        sim.step(np.zeros(6), n)


def test_bad_reset_raises(sim):
    with pytest.raises(ValueError, match="ball_position"):
        sim.reset(np.zeros(2))
    with pytest.raises(ValueError, match="ball_velocity"):
        sim.reset(np.zeros(3), [np.nan, 0, 0])
    with pytest.raises(ValueError, match="joint limits"):
        sim.reset(q=Q_MAX + 0.1)
    with pytest.raises(ValueError, match="kp"):
        sim.reset()
        sim.step_pd(HOME, np.zeros(6), -1.0, 1.0)


@pytest.mark.parametrize("field, args", [
    ("q_ref", (np.full(6, np.nan), np.zeros(6), None)), ("q_ref", ([0, 0, 0, 0, 0, np.inf], np.zeros(6), None)),
    ("q_ref", (np.zeros(5), np.zeros(6), None)), ("qd_ref", (HOME, np.full(6, np.nan), None)),
    ("qd_ref", (HOME, np.zeros((6, 1)), None)), ("feedforward", (HOME, np.zeros(6), [0, 0, np.inf, 0, 0, 0])),
    ("feedforward", (HOME, np.zeros(6), np.zeros(7)))])
def test_bad_step_pd_inputs_raise_naming_the_input(sim, field, args):
    sim.reset()
    q_ref, qd_ref, feedforward = args
    with pytest.raises(ValueError, match=field):
        sim.step_pd(q_ref, qd_ref, 100.0, 2.0, feedforward)
    with pytest.raises(ValueError, match="control range"):
        sim.step_pd(np.full(6, 20.0), np.zeros(6), 100.0, 2.0)
    assert sim.time == 0.0  # nothing was stepped


def test_readings(sim):
    p, v = throws(1)
    sim.reset(p[0], v[0], q=HOME)
    np.testing.assert_array_equal(sim.ball_position(), p[0])
    np.testing.assert_array_equal(sim.ball_velocity(), v[0])
    np.testing.assert_array_equal(sim.joint_positions(), HOME)
    centre, normal = sim.paddle_pose()
    assert centre.shape == (3,) and np.linalg.norm(normal) == pytest.approx(1.0)
    assert sim.time == 0.0 and not sim.warnings()


def test_torques_are_clipped_to_the_effort_limits(sim):
    sim.reset(q=np.zeros(6))
    sim.step(10 * EFFORT_LIMIT)
    np.testing.assert_allclose(sim.data.actuator_force[:6], EFFORT_LIMIT)


def test_step_pd_holds_and_torque_mode_is_restored(sim):
    sim.reset(q=HOME)
    sim.step_pd(HOME, np.zeros(6), 100.0, 2.0, sim.gravity_torques(), 1200)
    np.testing.assert_allclose(sim.joint_positions(), HOME, atol=1e-4)
    # after step_pd, step() is a pure torque motor again: same as a fresh simulator
    fresh = Simulator()
    for s in (sim, fresh):
        s.reset(q=HOME)
        s.step(np.ones(6), 100)
    np.testing.assert_array_equal(sim.joint_positions(), fresh.joint_positions())


def test_step_pd_equals_the_same_pd_computed_in_python():
    a, b = Simulator(), Simulator()
    q_ref, qd_ref, kp, kd = HOME + 0.1, np.full(6, 0.2), 50.0, 1.5
    for s in (a, b):
        s.reset(q=HOME)
    for _ in range(200):
        a.step_pd(q_ref, qd_ref, kp, kd, np.zeros(6), 1)
        b.step(kp * (q_ref - b.joint_positions()) + kd * (qd_ref - b.joint_velocities()))
    np.testing.assert_allclose(a.joint_positions(), b.joint_positions(), atol=1e-10)


def test_arm_collisions_are_detected_and_leave_the_ball_alone(sim):
    # drive the arm down onto the table with the shoulder and elbow at full torque
    sim.reset(q=np.array([0.0, 1.5, 1.5, 0.0, 0.0, 0.0]))
    seen = set()
    for _ in range(300):
        sim.step(np.array([0.0, 50.0, 30.0, 0.0, 0.0, 0.0]), 4)
        seen |= {frozenset((c.geom1, c.geom2)) for c in sim.arm_collisions()}
    assert any("table" in pair for pair in seen), seen
    assert sim.ball_contacts() == ["floor"]  # the parked ball rests on the floor, untouched


def test_self_collision_is_detected(sim):
    # shoulder and elbow folded back, wrist folded: the paddle comes down onto the base link
    sim.reset(q=np.array([1.46, -1.31, -1.88, 0.06, -1.53, 1.25]))
    hits = {frozenset((c.geom1, c.geom2)) for c in sim.arm_collisions()}
    assert frozenset(("arm/link1", "arm/paddle")) in hits, hits


def test_same_inputs_same_trajectory():
    p, v = throws(1)
    runs = []
    for _ in range(2):
        s = Simulator()
        s.reset(p[0], v[0], q=HOME)
        for _ in range(90):
            s.step_pd(HOME, np.zeros(6), 100.0, 2.0, s.gravity_torques(), 20)
        runs.append((s.ball_position(), s.joint_positions()))
    np.testing.assert_array_equal(runs[0][0], runs[1][0])
    np.testing.assert_array_equal(runs[0][1], runs[1][1])


def test_wraps_a_given_model():
    model = compile_world()
    assert Simulator(model).model is model
