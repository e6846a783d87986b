"""QPMP on goals a user will try: bad inputs give named errors, goals on and beyond the limits give a solution
or the named infeasibility (never a LinAlgError), the rows the goal fixes are known exactly, and the outcome does
not change under 1-ulp perturbations."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import rskills.primitives.lazy_qp as lazy_qp
from rskills.primitives.demo import thesis_demonstration
from rskills.primitives.lazy_qp import Method
from rskills.primitives.qpmp import QPMP, Limits, QPMPInfeasibleError, ViaPoint
from rskills.primitives.trajectory import Trajectory

DEMO = thesis_demonstration()
POSITION, VELOCITY, ACCELERATION = 2.0, 10.0, 300.0
LIMITS = Limits.symmetric(position=POSITION, velocity=VELOCITY, acceleration=ACCELERATION)
TOL = 1e-6


@pytest.fixture(scope="module")
def qpmp():
    return QPMP(DEMO)


INFEASIBLE = [
    # (goal p0, v0, pf, vf, tf, limits, quantity named, sample named)
    ((2.5, 0, 1, 0, 1.0), Limits.symmetric(position=2.0), "position", "sample 0 "),
    ((-2.0 - 1e-3, 0, 1, 0, 1.0), Limits.symmetric(position=2.0), "position", "sample 0 "),
    ((0, 12, 1, 0, 1.0), Limits.symmetric(velocity=10.0), "velocity", "sample 0 "),
    ((0, 0, 1, -12, 1.0), Limits.symmetric(velocity=10.0), "velocity", "sample 1000 "),
    ((0, 0, 3, 0, 1.0), Limits.symmetric(position=2.0), "position", "sample 1000 "),
]


@pytest.mark.parametrize(("goal", "limits", "quantity", "sample"), INFEASIBLE)
def test_a_goal_outside_the_limits_names_the_dof_quantity_and_sample(qpmp, goal, limits, quantity, sample):
    with pytest.raises(QPMPInfeasibleError, match=f"DOF 0.*{quantity} at {sample}") as error:
        qpmp.generate(*goal, limits=limits)
    assert quantity in error.value.constraints


def test_the_switched_off_acceleration_is_checked_against_its_limits():
    with pytest.raises(QPMPInfeasibleError, match="acceleration at sample 901 .*fixed by the end to 0"):
        QPMP(DEMO, accel_off_fraction=0.1).generate(0, 0, 1, 0, 1.0, limits=Limits(acceleration=(1.0, 5.0)))


def test_a_via_point_outside_the_limits_is_named(qpmp):
    with pytest.raises(QPMPInfeasibleError, match="position at sample 500 .*via-point"):
        qpmp.generate(0, 0, 1, 0, 1.0, via=(ViaPoint(0.5, 2.5),), limits=Limits.symmetric(position=2.0))


BAD_ARGUMENTS = [
    (lambda q: q.generate(np.nan, 0, 1, 0, 1.0), "p0 must be finite"),
    (lambda q: q.generate(0, 0, np.inf, 0, 1.0), "pf must be finite"),
    (lambda q: q.generate(0, 0, 1, 0, np.inf), "tf must be positive and finite"),
    (lambda q: q.generate(0, 0, 1, 0, np.nan), "tf must be positive and finite"),
    (lambda q: q.generate(0, 0, 1, 0, 0.0), "tf must be positive"),
    (lambda q: q.generate(0, 0, 1, 0, -0.5), "tf must be positive"),
    (lambda q: q.generate(0, 0, 1, 0, 1.0, limits=Limits(velocity=(1.0, -1.0))), "lower > upper"),
    (lambda q: q.generate(0, 0, 1, 0, 1.0, limits=Limits(jerk=(np.nan, 1.0))), "without NaN"),
    (lambda q: q.generate(0, 0, 1, 0, 1.0, via=(ViaPoint(0.5, 1.0), ViaPoint(0.5, 0.5))), "linearly dependent"),
]


@pytest.mark.parametrize(("call", "message"), BAD_ARGUMENTS)
def test_a_bad_goal_is_a_value_error_naming_it(qpmp, call, message):
    with pytest.raises(ValueError, match=message):
        call(qpmp)


@pytest.mark.parametrize("demo", [
    thesis_demonstration(dt=0.01),  # 100 samples for 100 Gaussians
    Trajectory(np.array([0.0, 1.0]), np.zeros(2), np.zeros(2), np.zeros(2)),
    np.zeros((1000, 1)),
])
def test_a_demonstration_the_basis_cannot_use_is_refused(demo):
    with pytest.raises(ValueError, match="demo must be a Trajectory|too coarse"):
        QPMP(demo)


@pytest.mark.parametrize("fraction", [0.0, 0.1, 0.2345])
@pytest.mark.parametrize("via", [(), (ViaPoint(0.3, 0.5, -1.0),), (ViaPoint(0.41, None, 2.0),)])
def test_the_fixed_rows_are_the_combinations_of_the_equality_rows_they_are_listed_as(fraction, via):
    plan = QPMP(DEMO, accel_off_fraction=fraction).plan(
        0.8, tuple((v.time, v.position is not None, v.velocity is not None) for v in via))
    weights = np.random.default_rng(0).normal(size=(plan.hessian.shape[0], 4))
    fixed = plan.fixed
    np.testing.assert_allclose(plan.limit_rows[fixed.index] @ weights,
                               fixed.coefficients @ (plan.equality @ weights), atol=1e-12)
    # Every row of t = 0's position and velocity, of t_f's end state, and of a via-point on a sample is listed.
    T = plan.t.size
    assert {0, T, T - 1, 2 * T - 1} <= set(fixed.index.tolist())
    on_sample = [v for v in via if np.any(np.abs(plan.t - v.time) < 1e-12)]
    rows_on_sample = sum((v.position is not None) + (v.velocity is not None) for v in on_sample)
    assert sum(source == "via-point" for source in fixed.source) == rows_on_sample


def _limited(qpmp, goal, limits):
    try:
        return qpmp.generate(*goal, limits=limits)
    except QPMPInfeasibleError as error:
        return error


def _assert_within(solution, goal, limits: Limits):
    traj = solution.trajectory
    for (low, high), values in zip((limits.position, limits.velocity, limits.acceleration),
                                   (traj.q, traj.qd, traj.qdd)):
        assert np.all(values <= high + TOL) and np.all(values >= low - TOL)
    np.testing.assert_allclose(traj.q[0], goal[0], atol=TOL)
    np.testing.assert_allclose(traj.q[-1], goal[2], atol=TOL)
    np.testing.assert_allclose(traj.qd[-1], goal[3], atol=TOL)


GOALS = st.tuples(
    st.one_of(st.floats(-2.3, 2.3), st.sampled_from([-POSITION, POSITION])),  # p0: inside, on and beyond
    st.one_of(st.floats(-12.0, 12.0), st.just(0.0)),  # v0
    st.floats(-2.3, 2.3),  # pf
    st.one_of(st.floats(-12.0, 12.0), st.sampled_from([-VELOCITY, VELOCITY])),  # vf
    st.sampled_from([0.5, 0.8, 1.0]),  # tf
)


@pytest.mark.slow
@settings(max_examples=40, deadline=None)
@given(goal=GOALS)
def test_goals_inside_on_and_beyond_the_limits_give_a_solution_or_the_named_infeasibility(goal):
    outcome = _limited(QPMP(DEMO), goal, LIMITS)
    p0, v0, pf, vf, _ = goal
    outside = abs(p0) > POSITION + 1e-7 or abs(v0) > VELOCITY + 1e-7 or abs(pf) > POSITION + 1e-7 or \
        abs(vf) > VELOCITY + 1e-7
    if outside:
        assert isinstance(outcome, QPMPInfeasibleError)
    elif not isinstance(outcome, QPMPInfeasibleError):
        _assert_within(outcome, goal, LIMITS)


def _outcome_class(outcome) -> str:
    return "infeasible" if isinstance(outcome, QPMPInfeasibleError) else "solution"


def _ulp(limits: Limits, direction: float) -> Limits:
    """Every bound moved by one ulp toward ``direction`` (±inf)."""
    return Limits(*(None if pair is None else tuple(np.nextafter(np.asarray(b, dtype=float), direction)
                                                    for b in pair)
                    for pair in (limits.position, limits.velocity, limits.acceleration, limits.jerk)))


@pytest.mark.slow
@settings(max_examples=15, deadline=None)
@given(goal=GOALS)
def test_one_ulp_on_the_limits_or_the_rows_or_1e12_on_the_demonstration_changes_no_outcome(goal):
    reference = _outcome_class(_limited(QPMP(DEMO), goal, LIMITS))
    for direction in (-np.inf, np.inf):
        assert _outcome_class(_limited(QPMP(DEMO), goal, _ulp(LIMITS, direction))) == reference
        # t_f one ulp away: every limit row (the basis scaled to t_f) moves by about an ulp
        moved = (*goal[:4], float(np.nextafter(goal[4], direction)))
        assert _outcome_class(_limited(QPMP(DEMO), moved, LIMITS)) == reference
    for scale in (1 - 1e-12, 1 + 1e-12):
        demo = Trajectory(DEMO.t, DEMO.q * scale, DEMO.qd * scale, DEMO.qdd * scale)
        assert _outcome_class(_limited(QPMP(demo), goal, LIMITS)) == reference


HARD_GOAL = (-0.31, 0.0, -1.24, 8.3, 0.7)  # position, velocity, acceleration and jerk limits all active
HARD_LIMITS = Limits.symmetric(position=POSITION, velocity=VELOCITY, acceleration=150.0, jerk=8000.0)


def test_the_lazy_scheme_equals_the_full_piqp_solve_where_every_kind_of_limit_binds():
    lazy = QPMP(DEMO).generate(*HARD_GOAL, limits=HARD_LIMITS)
    full = QPMP(DEMO, lazy=False).generate(*HARD_GOAL, limits=HARD_LIMITS)
    traj = full.trajectory
    jerk = np.diff(traj.qdd, axis=0) / np.diff(traj.t)[:, None]
    bounds = (POSITION, VELOCITY, 150.0, 8000.0)
    assert all(np.any(np.abs(np.abs(v) - b) < 1e-6) for v, b in zip((traj.q, traj.qd, traj.qdd, jerk), bounds))
    np.testing.assert_allclose(lazy.trajectory.q, full.trajectory.q, atol=1e-6)
    assert lazy.methods == (Method.LAZY,) and full.methods == (Method.FULL,)
    assert set(lazy.rows[0]) < set(full.rows[0]) and lazy.rows[0].size < 0.5 * full.rows[0].size  # 663 of 2799


def test_a_daqp_answer_that_fails_its_kkt_check_is_solved_again_by_piqp(monkeypatch):
    solve = lazy_qp.daqp.solve

    def perturbed(*args, **kwargs):
        x, fval, flag, info = solve(*args, **kwargs)
        return np.asarray(x) + 1e-3, fval, flag, info  # no longer stationary

    monkeypatch.setattr(lazy_qp.daqp, "solve", perturbed)
    checked = QPMP(DEMO).generate(*HARD_GOAL, limits=HARD_LIMITS)
    monkeypatch.undo()
    reference = QPMP(DEMO).generate(*HARD_GOAL, limits=HARD_LIMITS)
    assert checked.methods == (Method.LAZY_PIQP,)
    np.testing.assert_allclose(checked.trajectory.q, reference.trajectory.q, atol=1e-6)


def test_an_infeasibility_daqp_reports_is_confirmed_by_piqp_before_it_is_believed(monkeypatch):
    solve = lazy_qp.daqp.solve
    monkeypatch.setattr(lazy_qp.daqp, "solve", lambda *a, **k: (*solve(*a, **k)[:2], -1, solve(*a, **k)[3]))
    solution = QPMP(DEMO).generate(*HARD_GOAL, limits=HARD_LIMITS)
    assert solution.methods == (Method.LAZY_PIQP,)
    _assert_within(solution, HARD_GOAL, HARD_LIMITS)


def test_the_likely_active_rows_are_the_acceleration_samples_nearest_the_gaussians_centres(qpmp):
    plan = qpmp.plan(HARD_GOAL[4])
    T, dt = plan.t.size, plan.t[1] - plan.t[0]
    rows = np.flatnonzero(plan.likely_active_rows)
    assert np.all(plan.limit_groups[rows] == 2)
    samples = rows - 2 * T
    assert np.all(np.abs(plan.t[samples][:, None] - plan.basis.centres[None, :]).min(axis=1) <= dt / 2 + 1e-12)
    assert samples.size == np.unique(np.rint(plan.basis.centres / dt)).size
    assert not np.any(plan.limited_qp.likely_active & ~plan.limited_qp.candidate)  # fixed rows are never guessed


def test_guessing_the_active_rows_changes_daqp_s_path_not_its_answer(monkeypatch):
    iterations = []
    solve = lazy_qp.daqp.solve

    def counted(*args, **kwargs):
        answer = solve(*args, **kwargs)
        iterations.append(answer[3]["iterations"])
        return answer

    monkeypatch.setattr(lazy_qp.daqp, "solve", counted)
    guessed = QPMP(DEMO).generate(*HARD_GOAL, limits=HARD_LIMITS)
    with_guess, iterations[:] = sum(iterations), []
    cold = QPMP(DEMO)
    plan = cold.plan(HARD_GOAL[4])
    monkeypatch.setattr(plan, "likely_active_rows", np.zeros_like(plan.likely_active_rows))
    unguessed = cold.generate(*HARD_GOAL, limits=HARD_LIMITS)
    assert sum(iterations) > with_guess
    np.testing.assert_allclose(guessed.trajectory.q, unguessed.trajectory.q, atol=1e-9)
    np.testing.assert_allclose(guessed.trajectory.qdd, unguessed.trajectory.qdd, atol=1e-6)


def test_the_rows_values_from_the_differenced_jerk_rows_equal_the_rows_products(qpmp):
    qp = qpmp.plan(HARD_GOAL[4]).limited_qp
    U = np.random.default_rng(3).normal(size=(qp.rows.shape[1], 4))
    direct = (qp.white_rows @ U).T
    np.testing.assert_allclose(qp.white_values(U), direct, rtol=1e-11, atol=1e-11 * np.abs(direct).max())


def test_a_neighbourhood_adds_rows_beside_the_violated_ones_and_gives_the_same_answer():
    plain = QPMP(DEMO).generate(*HARD_GOAL, limits=HARD_LIMITS)
    wide = QPMP(DEMO, neighbourhood=2).generate(*HARD_GOAL, limits=HARD_LIMITS)
    np.testing.assert_allclose(wide.trajectory.q, plain.trajectory.q, atol=1e-8)
    assert wide.rows[0].size > plain.rows[0].size
    assert np.all(np.diff(wide.rows[0]) > 0)  # sorted, each row once


def test_the_lazy_scheme_equals_piqp_on_every_dof_when_the_dofs_finish_in_different_rounds():
    from rskills.bench.qpmp_bench import HARD_LIMITS as BENCH_LIMITS
    from rskills.bench.qpmp_bench import hard_goals, six_dof_demo

    demo, limits = six_dof_demo(), Limits.symmetric(**BENCH_LIMITS)
    goal = hard_goals(1)[0]  # its six DOFs take 1, 2, 2, 2, 2 and 3 rounds
    lazy = QPMP(demo).generate(*goal, limits=limits)
    full = QPMP(demo, lazy=False).generate(*goal, limits=limits)
    assert len(set(lazy.rounds)) > 1  # each round checks every DOF's rows at once; the done DOFs are skipped
    np.testing.assert_allclose(lazy.trajectory.q, full.trajectory.q, atol=1e-6)


def test_the_triangular_solves_equal_scipy_s(qpmp):
    from scipy.linalg import solve_triangular

    R = qpmp.plan(HARD_GOAL[4]).limited_qp.factor
    B = np.random.default_rng(5).normal(size=(R.shape[0], 3))
    np.testing.assert_allclose(lazy_qp._solve_upper(R, B), solve_triangular(R, B), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(lazy_qp._solve_upper(R, B, transposed=True), solve_triangular(R, B, trans="T"),
                               rtol=1e-12, atol=1e-12)


def test_a_working_set_hands_daqp_the_unit_equality_rows_then_its_unit_limit_rows(qpmp):
    qp = qpmp.plan(HARD_GOAL[4]).limited_qp
    rows = np.flatnonzero(qp.candidate)[::37]
    e = np.array([0.4, -1.0])
    lo, hi = -np.arange(1.0, qp.rows.shape[0] + 1), np.arange(1.0, qp.rows.shape[0] + 1)
    ws = lazy_qp._working_set(qp, rows, e, lo, hi)
    white = np.vstack([qp.whiten_rows(qp.equality), qp.white_rows[rows]])
    norms = np.linalg.norm(white, axis=1)
    np.testing.assert_allclose(ws.A, white / norms[:, None], rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(ws.low, np.concatenate([e, lo[rows]]) / norms, rtol=1e-12)
    np.testing.assert_allclose(ws.high, np.concatenate([e, hi[rows]]) / norms, rtol=1e-12)
    assert ws.sense.tolist() == [5, 5] + [0] * rows.size
