import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rskills.primitives.demo import differentiate, thesis_demonstration
from rskills.primitives.lazy_qp import Method
from rskills.primitives.qpmp import QPMP, Limits, QPMPInfeasibleError, ViaPoint

DEMO = thesis_demonstration()
TOL = 1e-6


@pytest.fixture(scope="module")
def qpmp():
    return QPMP(DEMO)


def assert_ends(solution, pf, vf):
    np.testing.assert_allclose(solution.trajectory.q[-1], pf, atol=TOL)
    np.testing.assert_allclose(solution.trajectory.qd[-1], vf, atol=TOL)


def test_same_boundary_conditions_reproduce_the_demo(qpmp):
    sol = qpmp.generate(DEMO.q[0], DEMO.qd[0], DEMO.q[-1], DEMO.qd[-1], DEMO.duration)
    assert sol.trajectory.t.size == DEMO.t.size
    np.testing.assert_allclose(sol.trajectory.q, DEMO.q, atol=2e-3)  # 100 Gaussians: measured 8e-4 rad


def test_new_start_goal_and_duration_are_met_exactly(qpmp):
    sol = qpmp.generate(-0.5, 0.0, DEMO.q[-1], 5.0, 0.8)
    assert sol.trajectory.t[-1] == pytest.approx(0.8)
    assert sol.trajectory.q[0, 0] == pytest.approx(-0.5)
    assert_ends(sol, DEMO.q[-1], 5.0)
    assert all(r == 0 for r in sol.rounds)


def test_position_limits_hold_where_the_unconstrained_qp_leaves_them(qpmp):
    free = qpmp.generate(DEMO.q[0], DEMO.qd[0], -1.0, 10.0, 1.0)
    assert free.trajectory.q.min() < -2.0
    sol = qpmp.generate(DEMO.q[0], DEMO.qd[0], -1.0, 10.0, 1.0, limits=Limits.symmetric(position=2.0))
    assert np.all(np.abs(sol.trajectory.q) <= 2.0 + TOL)
    assert_ends(sol, -1.0, 10.0)
    assert sol.rounds[0] >= 1 and sol.methods == (Method.LAZY,)


@pytest.mark.slow
def test_lazy_constraints_equal_the_full_qp():
    demo6 = differentiate(DEMO.t, np.hstack([DEMO.q + 0.1 * k for k in range(3)]))
    limits = Limits.symmetric(position=2.0, velocity=12.0, acceleration=300.0, jerk=1e4)
    args = (demo6.q[0], 0.0, demo6.q[-1] - 1.0, 10.0, 1.0)
    lazy = QPMP(demo6).generate(*args, limits=limits)
    full = QPMP(demo6, lazy=False).generate(*args, limits=limits)
    np.testing.assert_allclose(lazy.trajectory.q, full.trajectory.q, atol=1e-7)
    np.testing.assert_allclose(lazy.trajectory.qdd, full.trajectory.qdd, atol=1e-5)
    assert max(len(r) for r in lazy.rows) < 0.1 * min(len(r) for r in full.rows)
    assert set(lazy.methods) == {Method.LAZY} and set(full.methods) == {Method.FULL}


def test_via_point_is_met(qpmp):
    sol = qpmp.generate(DEMO.q[0], DEMO.qd[0], DEMO.q[-1], DEMO.qd[-1], 1.0, via=(ViaPoint(0.5, 1.0, 1.0),))
    k = int(np.argmin(np.abs(sol.trajectory.t - 0.5)))
    assert sol.trajectory.t[k] == pytest.approx(0.5)
    assert sol.trajectory.q[k, 0] == pytest.approx(1.0, abs=TOL)
    assert sol.trajectory.qd[k, 0] == pytest.approx(1.0, abs=TOL)
    assert_ends(sol, DEMO.q[-1], DEMO.qd[-1])


def test_accelerations_switched_off_over_the_final_fraction():
    sol = QPMP(DEMO, accel_off_fraction=0.1).generate(DEMO.q[0], 0.0, 0.5, 3.0, 1.0)
    late = sol.trajectory.t > 0.9 + 1e-9
    assert np.all(sol.trajectory.qdd[late] == 0.0)
    np.testing.assert_allclose(sol.trajectory.qd[late], 3.0, atol=TOL)
    assert_ends(sol, 0.5, 3.0)


def test_all_dofs_in_one_call_equal_one_call_per_dof():
    q = np.hstack([DEMO.q, -0.5 * DEMO.q])
    demo2 = differentiate(DEMO.t, q)
    both = QPMP(demo2).generate([0.1, 0.2], [0.0, 1.0], [0.3, -0.4], [2.0, -1.0], 0.9)
    for dof in range(2):
        one = QPMP(differentiate(DEMO.t, q[:, dof])).generate(
            [0.1, 0.2][dof], [0.0, 1.0][dof], [0.3, -0.4][dof], [2.0, -1.0][dof], 0.9)
        np.testing.assert_allclose(both.trajectory.q[:, dof], one.trajectory.q[:, 0], atol=1e-12)


def test_plans_are_cached_per_duration(qpmp):
    qpmp.generate(0.0, 0.0, 1.0, 0.0, 0.7)
    n = len(qpmp.cached_plans)
    qpmp.generate(0.3, 1.0, -1.0, 2.0, 0.7)
    assert len(qpmp.cached_plans) == n
    qpmp.generate(0.3, 1.0, -1.0, 2.0, 0.75)
    assert len(qpmp.cached_plans) == n + 1


def test_infeasible_limits_name_the_dof_and_constraints():
    demo2 = differentiate(DEMO.t, np.hstack([DEMO.q, DEMO.q]))
    with pytest.raises(QPMPInfeasibleError, match="DOF 1.*velocity") as error:
        QPMP(demo2).generate([0, 0], [0, 0], [0, 0], [1.0, 10.0], 1.0, limits=Limits.symmetric(velocity=9.0))
    assert error.value.dof == 1 and "velocity" in error.value.constraints


def test_bad_arguments_are_named(qpmp):
    with pytest.raises(ValueError, match="tf must be positive"):
        qpmp.generate(0, 0, 1, 0, 0.0)
    with pytest.raises(ValueError, match="p0"):
        qpmp.generate([0, 0], 0, 1, 0, 1.0)
    with pytest.raises(ValueError, match="outside the movement"):
        qpmp.generate(0, 0, 1, 0, 1.0, via=(ViaPoint(1.5, 0.0),))
    with pytest.raises(ValueError, match="lower > upper"):
        qpmp.generate(0, 0, 1, 0, 1.0, limits=Limits(position=(1.0, -1.0)))


@pytest.mark.slow
@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    p0=st.floats(-1.5, 1.5), pf=st.floats(-1.5, 1.5), vf=st.floats(-12, 12), tf=st.sampled_from([0.5, 0.8, 1.0]),
    position=st.floats(1.6, 3.0), velocity=st.floats(4.0, 30.0), acceleration=st.floats(100.0, 500.0),
)
def test_qpmp_never_breaks_its_constraints(qpmp, p0, pf, vf, tf, position, velocity, acceleration):
    limits = Limits.symmetric(position=position, velocity=velocity, acceleration=acceleration)
    try:
        sol = qpmp.generate(p0, 0.0, pf, vf, tf, limits=limits)
    except QPMPInfeasibleError:
        return
    traj = sol.trajectory
    assert np.all(np.abs(traj.q) <= position + TOL)
    assert np.all(np.abs(traj.qd) <= velocity + TOL)
    assert np.all(np.abs(traj.qdd) <= acceleration + TOL)
    assert_ends(sol, pf, vf)


def test_the_plan_cache_is_bounded():
    qpmp = QPMP(DEMO, max_plans=3)
    for tf in (0.5, 0.6, 0.7, 0.8, 0.6):
        qpmp.generate(0.0, 0.0, 1.0, 0.0, tf)
    assert qpmp.cached_plans == ((0.7, ()), (0.8, ()), (0.6, ()))


DEMO6 = differentiate(DEMO.t, DEMO.q * np.linspace(1.0, 1.2, 6) + np.linspace(-0.1, 0.1, 6))


@pytest.mark.slow
@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**31 - 1))
def test_six_dof_limited_qpmp_never_breaks_its_constraints(seed):
    """Random goals on six DOFs with every kind of limit: the lazy working sets (active set and PIQP) must end
    feasible and meet the end state; an infeasible goal must be reported, not returned."""
    rng = np.random.default_rng(seed)
    limits = Limits.symmetric(position=2.0, velocity=rng.uniform(8, 14), acceleration=rng.uniform(150, 400),
                              jerk=1e4)
    pf = DEMO6.q[-1] + rng.uniform(-1.5, 0.5, 6)
    vf = rng.uniform(-6, 6, 6)
    try:
        sol = QPMP(DEMO6).generate(DEMO6.q[0], 0.0, pf, vf, rng.choice([0.6, 0.8, 1.0]), limits=limits)
    except QPMPInfeasibleError:
        return
    traj = sol.trajectory
    for (low, high), values in zip((limits.position, limits.velocity, limits.acceleration),
                                   (traj.q, traj.qd, traj.qdd)):
        assert np.all(values <= high + 1e-6) and np.all(values >= low - 1e-6)
    jerk = np.diff(traj.qdd, axis=0) / np.diff(traj.t)[:, None]
    assert np.all(np.abs(jerk) <= 1e4 + 1e-4)
    assert_ends(sol, pf, vf)
