"""QPMP speed against the baselines (called by ``python -m rskills.bench``).

Two problems, both 6 DOF, 1000 samples (``t_f`` = 0.999 s at 1 ms), 100 Gaussians:

* **equality only** — start and end position/velocity (eq. 22). Ours: ``QPMP.generate`` with a warm
  per-duration cache (closed-form KKT solution). Baselines: the same QP handed to PIQP per call and per DOF
  (equality rows only), and the thesis code's approach (one CVXOPT ``solvers.qp`` per DOF, serial, dense,
  ``P = 2ΨᵀΨ`` from the sampled basis).
* **limits** — position, velocity, acceleration and jerk limits at every sample (eq. 25–26, 8T-2 inequality
  rows per DOF), some of them active for every DOF. Ours: the lazy scheme, ``QPMP(demo)``. Baselines: every
  row handed to PIQP at once, ``QPMP(demo, lazy=False)``, and CVXOPT as above with all rows.

Every baseline call returns the weights and the sampled positions, as ``generate`` does. The baselines get
the sampled basis (ψ, ψ′, ψ″ at the samples) precomputed, so only the per-call work of building and solving
the QP is timed — an advantage to them.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import piqp

from rskills.primitives.demo import thesis_demonstration
from rskills.primitives.qpmp import QPMP, Limits, QPMPInfeasibleError, QPMPSolution
from rskills.primitives.trajectory import Trajectory

SCALES = np.array([1.0, 1.04, 1.08, 1.12, 1.16, 1.2])
"""Per-DOF scale of the thesis demonstration; all ≥ 1 so that every DOF's free solution breaks a limit."""
OFFSETS = np.array([0.0, 0.05, -0.05, 0.1, -0.1, 0.02])
"""Per-DOF offset of the thesis demonstration [rad]."""
LIMITS = {"position": 2.0, "velocity": 12.0, "acceleration": 300.0, "jerk": 1e4}
"""Symmetric limits [rad, rad/s, rad/s², rad/s³] of the limited problem."""
GOAL_OFFSET = -1.0
"""The new goal is the demonstration's end position plus this [rad]."""
FINAL_VELOCITY = 10.0
"""The new final velocity [rad/s]."""
N_BASIS = 100
EPS = 1e-10
"""PIQP's absolute tolerance, as in ``rskills.primitives.lazy_qp``."""


# ---------------------------------------------------------------------------------------------------- timing

def measure(fn: Callable[[], object], repeats: int, warmup: int = 1) -> dict:
    """Wall-clock time of ``fn()``: ``warmup`` untimed calls, then ``repeats`` timed ones (perf_counter).

    Returns
    -------
    dict
        ``seconds_median``, ``seconds_min``, ``seconds_mean`` [s per call], ``repeats``, ``warmup``.
    """
    if repeats < 1:
        raise ValueError(f"repeats must be >= 1, got {repeats}")
    for _ in range(warmup):
        fn()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return summarise(times) | {"warmup": warmup}


def summarise(times: list[float]) -> dict:
    """``seconds_median``, ``seconds_p90``, ``seconds_min``, ``seconds_mean`` and ``repeats`` of ``times`` [s]."""
    return {"seconds_median": statistics.median(times), "seconds_p90": float(np.percentile(times, 90)),
            "seconds_min": min(times), "seconds_mean": statistics.fmean(times), "repeats": len(times)}


# ---------------------------------------------------------------------------------------------------- problem

@dataclass(frozen=True)
class Problem:
    """A 6-DOF QPMP problem: the demonstration and the arguments of ``QPMP.generate``."""

    demo: Trajectory
    p0: np.ndarray
    v0: np.ndarray
    pf: np.ndarray
    vf: np.ndarray
    tf: float
    limits: Limits | None

    @property
    def args(self) -> tuple:
        return self.p0, self.v0, self.pf, self.vf, self.tf


def six_dof_demo() -> Trajectory:
    """The thesis demonstration (1000 samples at 1 ms) scaled and offset per DOF (analytic derivatives)."""
    d = thesis_demonstration()
    return Trajectory(d.t, d.q * SCALES + OFFSETS, d.qd * SCALES, d.qdd * SCALES)


def problem(limited: bool) -> Problem:
    """The benchmark problem: from rest at the demonstration's start to its end - 1 rad at 10 rad/s."""
    demo = six_dof_demo()
    dofs = demo.dofs
    limits = Limits.symmetric(**LIMITS) if limited else None
    return Problem(demo, demo.q[0].copy(), np.zeros(dofs), demo.q[-1] + GOAL_OFFSET,
                   np.full(dofs, FINAL_VELOCITY), demo.duration, limits)


def _violations(solution: QPMPSolution) -> dict[str, list[bool]]:
    """Per quantity and DOF, whether ``solution`` leaves the benchmark limits."""
    traj = solution.trajectory
    jerk = np.diff(traj.qdd, axis=0) / np.diff(traj.t)[:, None]
    values = {"position": traj.q, "velocity": traj.qd, "acceleration": traj.qdd, "jerk": jerk}
    return {name: (np.abs(values[name]).max(axis=0) > bound + 1e-6).tolist()
            for name, bound in LIMITS.items()}


# -------------------------------------------------------------------------------------------------- baselines

def _sampled(qpmp: QPMP, prob: Problem):
    """What the baselines get precomputed: the cached plan and the time-scaled demo acceleration (T, D)."""
    plan = qpmp.plan(prob.tf)
    scale = prob.demo.duration / prob.tf
    target = np.stack([np.interp(plan.t * scale, prob.demo.t, column) for column in prob.demo.qdd.T], axis=1)
    return plan, target * scale**2


def _equality_rhs(plan, prob: Problem) -> np.ndarray:
    """Right-hand sides of the end-state rows for the weights, (2, D): ``pf - p0 - tf v0`` and ``vf - v0``."""
    return np.stack([prob.pf - prob.p0 - prob.tf * prob.v0, prob.vf - prob.v0])


def _limit_bounds(plan, prob: Problem, dof: int) -> tuple[np.ndarray, np.ndarray]:
    """Bounds on ``plan.limit_rows @ w`` for one DOF, (4T-1,) each."""
    T = plan.t.size
    free = prob.p0[dof] + plan.t * prob.v0[dof]
    high = np.concatenate([LIMITS["position"] - free, np.full(T, LIMITS["velocity"] - prob.v0[dof]),
                           np.full(T, LIMITS["acceleration"]), np.full(T - 1, LIMITS["jerk"])])
    low = np.concatenate([-LIMITS["position"] - free, np.full(T, -LIMITS["velocity"] - prob.v0[dof]),
                          np.full(T, -LIMITS["acceleration"]), np.full(T - 1, -LIMITS["jerk"])])
    return low, high


def piqp_equality_baseline(qpmp: QPMP, prob: Problem) -> Callable[[], tuple[np.ndarray, np.ndarray]]:
    """Per call: one PIQP ``DenseSolver`` setup and solve per DOF on QPMP's equality-only QP (eq. 20–22)."""
    plan, _ = _sampled(qpmp, prob)
    c = -plan.theta  # (N, D)
    H = np.asfortranarray(plan.hessian)
    E = np.asfortranarray(plan.equality)

    def solve() -> tuple[np.ndarray, np.ndarray]:
        rhs = _equality_rhs(plan, prob)
        weights = np.empty((qpmp.n_basis, prob.demo.dofs))
        for dof in range(prob.demo.dofs):
            solver = piqp.DenseSolver()
            solver.settings.eps_abs = EPS
            solver.settings.eps_rel = 0.0
            solver.setup(H, c[:, dof], E, rhs[:, dof], None, None, None)
            status = solver.solve()
            if status != piqp.PIQP_SOLVED:
                raise RuntimeError(f"PIQP baseline failed on DOF {dof}: {status.name}")
            weights[:, dof] = solver.result.x
        return weights, prob.p0 + plan.t[:, None] * prob.v0 + plan.double_integrals @ weights

    return solve


def cvxopt_baseline(qpmp: QPMP, prob: Problem) -> Callable[[], tuple[np.ndarray, np.ndarray]]:
    """Per call, the thesis code's approach: per DOF, serially, build the dense QP and call CVXOPT.

    ``minimise ‖Ψw - a‖²`` (``P = 2ΨᵀΨ``, ``q = -2Ψᵀa``, Ψ the (T, N) basis sampled at the trajectory's
    samples, ``a`` the time-scaled demonstration acceleration) subject to the end-state rows and, when the
    problem has limits, ``[L; -L] w ≤ [hi; -lo]`` with all 4T-1 limit rows L. ImportError without CVXOPT.
    """
    from cvxopt import matrix, solvers

    plan, target = _sampled(qpmp, prob)
    psi = plan.gaussians
    equality = np.vstack([plan.double_integrals[-1], plan.integrals[-1]])
    options = {"show_progress": False}

    def solve() -> tuple[np.ndarray, np.ndarray]:
        rhs = _equality_rhs(plan, prob)
        weights = np.empty((qpmp.n_basis, prob.demo.dofs))
        for dof in range(prob.demo.dofs):
            P = 2.0 * psi.T @ psi
            q = -2.0 * psi.T @ target[:, dof]
            inequality = {}
            if prob.limits is not None:
                low, high = _limit_bounds(plan, prob, dof)
                rows = plan.limit_rows
                inequality = {"G": matrix(np.vstack([rows, -rows])),
                              "h": matrix(np.concatenate([high, -low]))}
            result = solvers.qp(matrix(P), matrix(q), A=matrix(equality), b=matrix(rhs[:, dof]),
                                options=options, **inequality)
            if result["status"] != "optimal":
                raise RuntimeError(f"CVXOPT baseline failed on DOF {dof}: {result['status']}")
            weights[:, dof] = np.asarray(result["x"]).ravel()
        return weights, prob.p0 + plan.t[:, None] * prob.v0 + plan.double_integrals @ weights

    return solve


def _versus(ours: dict, baseline: dict, label: str, **extra) -> dict:
    return {"label": label, **baseline, "speedup_median": baseline["seconds_median"] / ours["seconds_median"],
            "speedup_min": baseline["seconds_min"] / ours["seconds_min"], **extra}


def _cvxopt_row(qpmp: QPMP, prob: Problem, ours_solution: QPMPSolution, ours: dict, repeats: int) -> dict:
    try:
        solve = cvxopt_baseline(qpmp, prob)
    except ImportError as error:
        return {"label": "CVXOPT solvers.qp per DOF (thesis code)", "available": False, "reason": str(error)}
    _, q = solve()  # untimed: the solution to compare
    timing = measure(solve, repeats, warmup=0)
    return _versus(ours, timing, "CVXOPT solvers.qp per DOF, dense (thesis code)", available=True,
                   max_abs_dq_rad_vs_ours=float(np.abs(q - ours_solution.trajectory.q).max()),
                   note="sampled least-squares cost, so it differs from QPMP's exact-integral cost at O(dt)")


# ---------------------------------------------------------------------------------------------------- cases

def bench_equality(repeats: int = 2000, piqp_repeats: int = 200, cvxopt_repeats: int = 20) -> dict:
    """6-DOF equality-only QPMP against PIQP per call and CVXOPT per DOF; seconds per 6-DOF call."""
    prob = problem(limited=False)
    qpmp = QPMP(prob.demo, n_basis=N_BASIS)
    solution = qpmp.generate(*prob.args)  # fills the per-duration cache
    ours = measure(lambda: qpmp.generate(*prob.args), repeats, warmup=10)
    piqp_solve = piqp_equality_baseline(qpmp, prob)
    piqp_weights, piqp_q = piqp_solve()
    piqp_timing = measure(piqp_solve, piqp_repeats, warmup=2)
    target = 100e-6
    return {
        "title": "QPMP, 6 DOF, 1000 samples, equality constraints only",
        "problem": _describe(prob, solution),
        "ours": {"label": "QPMP.generate, warm cache (closed-form KKT)", **ours},
        "baselines": {
            "piqp_direct": _versus(
                ours, piqp_timing, "PIQP DenseSolver setup+solve per DOF, per call",
                max_abs_dw_vs_ours=float(np.abs(piqp_weights - solution.weights).max()),
                max_abs_dq_rad_vs_ours=float(np.abs(piqp_q - solution.trajectory.q).max())),
            "cvxopt_thesis": _cvxopt_row(qpmp, prob, solution, ours, cvxopt_repeats),
        },
        "targets": [{"text": "ours ≤ 100 µs", "baseline": "piqp_direct", "seconds_max": target,
                     "met": ours["seconds_median"] <= target}],
    }


def bench_limits(repeats: int = 50, full_repeats: int = 3, cvxopt_repeats: int = 2) -> dict:
    """6-DOF QPMP with active limits: lazy against the full PIQP QP and CVXOPT; seconds per 6-DOF call."""
    prob = problem(limited=True)
    lazy_qpmp = QPMP(prob.demo, n_basis=N_BASIS)
    full_qpmp = QPMP(prob.demo, n_basis=N_BASIS, lazy=False)
    free = lazy_qpmp.generate(*prob.args)
    free_violations = _violations(free)
    if not all(any(column) for column in zip(*free_violations.values())):
        raise RuntimeError(f"the benchmark's limits must be active for every DOF; broken: {free_violations}")
    lazy = lazy_qpmp.generate(*prob.args, limits=prob.limits)
    full = full_qpmp.generate(*prob.args, limits=prob.limits)  # raises QPMPInfeasibleError if infeasible
    if any(any(column) for column in _violations(full).values()):
        raise RuntimeError("the full QP's solution leaves the limits")
    repeated = measure(lambda: lazy_qpmp.generate(*prob.args, limits=prob.limits), repeats, warmup=2)
    # What a learning loop sees: a new goal every call (so new active rows), on a QPMP whose per-duration
    # plan is warm but whose cache of active-row solves starts cold.
    rng = np.random.default_rng(0)
    goals = [(prob.pf + rng.uniform(-0.1, 0.1, prob.pf.shape), prob.vf + rng.uniform(-1.0, 1.0, prob.vf.shape))
             for _ in range(repeats)]
    varied_qpmp = QPMP(prob.demo, n_basis=N_BASIS)
    varied_qpmp.generate(*prob.args)
    calls = iter(goals)
    ours = measure(lambda: varied_qpmp.generate(prob.p0, prob.v0, *next(calls), prob.tf, limits=prob.limits),
                   repeats, warmup=0)
    full_timing = measure(lambda: full_qpmp.generate(*prob.args, limits=prob.limits), full_repeats, warmup=0)
    speedup_target, seconds_target = 10.0, 5e-3
    baselines = {
        "piqp_full": _versus(ours, full_timing, "QPMP(demo, lazy=False): every row to PIQP",
                             inequality_rows_per_dof=[2 * len(r) for r in full.rows]),
        "cvxopt_thesis": _cvxopt_row(lazy_qpmp, prob, lazy, ours, cvxopt_repeats),
    }
    return {
        "title": "QPMP, 6 DOF, 1000 samples, position/velocity/acceleration/jerk limits (8T-2 rows per DOF)",
        "problem": {**_describe(prob, lazy), "limits": dict(LIMITS),
                    "free_solution_violates": free_violations,
                    "lazy_rounds_per_dof": list(lazy.rounds),
                    "lazy_limit_rows_per_dof": [len(r) for r in lazy.rows],
                    "lazy_methods_per_dof": [method.value for method in lazy.methods],
                    "varied_goals": "pf + U(-0.1, 0.1) rad, vf + U(-1, 1) rad/s per DOF, a new goal per call",
                    "same_goal_every_call_seconds_median": repeated["seconds_median"]},
        "ours": {"label": "QPMP(demo).generate, lazy constraints, a new goal per call", **ours},
        "baselines": baselines,
        "agreement": {
            "lazy_vs_full_max_abs_dq_rad": float(np.abs(lazy.trajectory.q - full.trajectory.q).max()),
            "lazy_vs_full_max_abs_dw": float(np.abs(lazy.weights - full.weights).max()),
            "full_max_abs_w": float(np.abs(full.weights).max())},
        "targets": [
            {"text": "ours ≤ 5 ms", "baseline": "piqp_full", "seconds_max": seconds_target,
             "met": ours["seconds_median"] <= seconds_target},
            {"text": "≥ 10× faster than full PIQP", "baseline": "piqp_full", "speedup_min": speedup_target,
             "met": baselines["piqp_full"]["speedup_median"] >= speedup_target},
        ],
    }


def _describe(prob: Problem, solution: QPMPSolution) -> dict:
    return {"dofs": prob.demo.dofs, "samples": int(solution.trajectory.t.size), "n_basis": N_BASIS,
            "tf_seconds": prob.tf, "demo_scales": SCALES.tolist(), "demo_offsets_rad": OFFSETS.tolist(),
            "goal": "pf = demo end + (-1.0) rad, vf = 10 rad/s, start at rest at the demo start"}


# ------------------------------------------------------------------------------------------------ hard case

HARD_LIMITS = {"position": 1.6, "velocity": 10.0, "acceleration": 150.0, "jerk": 1e4}
"""Symmetric limits of the hard case [rad, rad/s, rad/s², rad/s³]: each kind binds on some of its goals."""
HARD_SEED = 2016
HARD_DURATIONS = np.round(np.arange(0.6, 1.0 + 1e-9, 0.05), 2)
"""The hard case's durations [s], drawn per goal (nine plans, all cached after their first goal)."""


def hard_goals(count: int, seed: int = HARD_SEED) -> list[tuple]:
    """``count`` random 6-DOF goals ``(p0, v0, pf, vf, tf)`` for the hard case, from ``seed``.

    Start within 0.3 rad of the demonstration's start at rest; end 1.5 rad below to 0.5 rad above its end at
    U(-8, 8) rad/s; duration from ``HARD_DURATIONS``.
    """
    demo = six_dof_demo()
    rng = np.random.default_rng(seed)
    goals = []
    for _ in range(count):
        tf = float(rng.choice(HARD_DURATIONS))
        p0 = demo.q[0] + rng.uniform(-0.3, 0.3, 6)
        pf = demo.q[-1] + rng.uniform(-1.5, 0.5, 6)
        goals.append((p0, np.zeros(6), pf, rng.uniform(-8.0, 8.0, 6), tf))
    return goals


def _timed(qpmp: QPMP, goal: tuple, limits: Limits) -> tuple[float, QPMPSolution | None, float]:
    """Wall seconds, the solution (None if infeasible) and the process's CPU seconds of one limited call."""
    start, cpu = time.perf_counter(), time.process_time()
    try:
        solution = qpmp.generate(*goal, limits=limits)
    except QPMPInfeasibleError:
        solution = None
    return time.perf_counter() - start, solution, time.process_time() - cpu


def _binding(solution: QPMPSolution) -> list[bool]:
    """Per quantity of ``HARD_LIMITS``, whether it is active (within 1e-6 of its bound) somewhere."""
    traj = solution.trajectory
    jerk = np.diff(traj.qdd, axis=0) / np.diff(traj.t)[:, None]
    return [bool(np.any(np.abs(np.abs(values) - HARD_LIMITS[name]) < 1e-6))
            for name, values in zip(HARD_LIMITS, (traj.q, traj.qd, traj.qdd, jerk))]


def bench_limits_hard(goals: int = 50, full_goals: int | None = None) -> dict:
    """6-DOF QPMP on ``goals`` random goals where all four kinds of limit bind: lazy (DAQP) against full PIQP.

    Each goal's plan is made warm by an untimed equality-only call first (what a learning loop's cache holds);
    the first limited call of each duration, which whitens its rows, is reported apart. Seconds per 6-DOF call.
    The full PIQP solve is timed on the first ``full_goals`` goals (all by default), the same run.
    """
    demo = six_dof_demo()
    limits = Limits.symmetric(**HARD_LIMITS)
    problems = hard_goals(goals)
    full_goals = goals if full_goals is None else full_goals
    lazy_qpmp, full_qpmp = QPMP(demo, n_basis=N_BASIS), QPMP(demo, n_basis=N_BASIS, lazy=False)
    cold = []
    for tf in HARD_DURATIONS:  # whiten every duration's rows once, untimed in the median
        goal = next((g for g in problems if g[4] == tf), None)
        if goal is not None:
            lazy_qpmp.generate(*goal)
            cold.append(_timed(lazy_qpmp, goal, limits)[0])
    lazy_runs = [_timed(lazy_qpmp, goal, limits) for goal in problems]
    full_runs = []
    for goal in problems[:full_goals]:
        full_qpmp.generate(*goal)
        full_runs.append(_timed(full_qpmp, goal, limits))
    ours, full = summarise([t for t, _, _ in lazy_runs]), summarise([t for t, _, _ in full_runs])
    # CPU time of the same calls: on a shared machine, wall time also counts the time other processes held the CPU.
    ours["cpu_seconds_median"] = statistics.median(cpu for _, _, cpu in lazy_runs)
    ours["cpu_seconds_p90"] = float(np.percentile([cpu for _, _, cpu in lazy_runs], 90))
    pairs = list(zip(lazy_runs, full_runs))
    same_outcome = sum((a is None) == (b is None) for (_, a, _), (_, b, _) in pairs)
    solved = [(a, b) for (_, a, _), (_, b, _) in pairs if a is not None and b is not None]
    difference = max((float(np.abs(a.trajectory.q - b.trajectory.q).max()) for a, b in solved), default=float("nan"))
    binds = np.array([_binding(b) for _, b in solved]) if solved else np.zeros((0, 4), dtype=bool)
    methods = [m.value for _, a, _ in lazy_runs if a is not None for m in a.methods]
    full_median_per_goal = full["seconds_median"]
    speedup_target, seconds_target, agreement_target = 10.0, 5e-3, 1e-6
    baseline = {"label": "QPMP(demo, lazy=False): every row to PIQP", **full,
                "speedup_median": full_median_per_goal / ours["seconds_median"],
                "speedup_min": full["seconds_min"] / ours["seconds_min"]}
    return {
        "title": "QPMP, 6 DOF, hard case: 50 random goals, position/velocity/acceleration/jerk limits all binding",
        "problem": {"goals": goals, "seed": HARD_SEED, "limits": dict(HARD_LIMITS),
                    "durations_seconds": HARD_DURATIONS.tolist(), "n_basis": N_BASIS,
                    "goal": "p0 = demo start + U(-0.3, 0.3), v0 = 0, pf = demo end + U(-1.5, 0.5), vf = U(-8, 8)",
                    "infeasible_goals_lazy": sum(a is None for _, a, _ in lazy_runs),
                    "same_outcome_as_full": f"{same_outcome} of {len(pairs)}",
                    "goals_where_each_limit_binds": dict(zip(HARD_LIMITS, binds.sum(axis=0).tolist())),
                    "lazy_methods": {m: methods.count(m) for m in sorted(set(methods))},
                    "first_call_per_duration_seconds_median": statistics.median(cold) if cold else None},
        "ours": {"label": "QPMP(demo).generate, lazy constraints on DAQP, warm plan", **ours},
        "baselines": {"piqp_full": baseline},
        "agreement": {"lazy_vs_full_max_abs_dq_rad": difference},
        "targets": [
            {"text": "ours ≤ 5 ms (median)", "baseline": "piqp_full", "seconds_max": seconds_target,
             "met": ours["seconds_median"] <= seconds_target},
            {"text": "≥ 10× faster than full PIQP", "baseline": "piqp_full", "speedup_min": speedup_target,
             "met": baseline["speedup_median"] >= speedup_target},
            {"text": "equal to the full solve to 1e-6 rad", "baseline": "piqp_full",
             "met": bool(difference <= agreement_target) and same_outcome == len(pairs)},
        ],
    }


# --------------------------------------------------------------------------------------- working-set solvers

def _proxsuite_solve(H, c, E, e, G, lo, hi, eps: float) -> np.ndarray | None:
    """One dense proxsuite (ProxQP) solve, cold; None unless it reports PROXQP_SOLVED. ImportError without it."""
    import proxsuite

    qp = proxsuite.proxqp.dense.QP(H.shape[0], E.shape[0], G.shape[0])
    qp.settings.eps_abs, qp.settings.eps_rel, qp.settings.verbose = eps, 0.0, False
    qp.init(H, c, E, e, G, lo, hi)
    qp.solve()
    solved = qp.results.info.status == proxsuite.proxqp.QPSolverOutput.PROXQP_SOLVED
    return np.array(qp.results.x) if solved else None


def bench_working_set_solvers(goals: int = 10, repeats: int = 3) -> dict:
    """The final working sets of the hard case's first ``goals`` goals, solved by DAQP (as ``lazy_qp`` does),
    proxsuite and PIQP: seconds per working set, and the largest weight difference from PIQP.

    How the lazy scheme's solver was chosen: the same problems, each solver cold per working set (as the lazy
    scheme calls it), DAQP in the whitened coordinates ``lazy_qp`` gives it, the others in the original ones.
    """
    from rskills.primitives import lazy_qp

    demo = six_dof_demo()
    limits = Limits.symmetric(**HARD_LIMITS)
    qpmp = QPMP(demo, n_basis=N_BASIS)
    problems = []
    for goal in hard_goals(goals):
        try:
            solution = qpmp.generate(*goal, limits=limits)
        except QPMPInfeasibleError:
            continue
        p0, v0, pf, vf, tf = goal
        plan = qpmp.plan(tf)
        lo, hi = qpmp._bounds(limits, plan, p0, v0)
        rhs = np.stack([pf - p0 - tf * v0, vf - v0])
        cost = -plan.theta
        for dof, rows in enumerate(solution.rows):
            if rows.size:
                problems.append((plan.limited_qp, cost[:, dof], rhs[:, dof], lo[:, dof], hi[:, dof], rows))

    def daqp_solve(qp, c, e, lo, hi, rows):
        c_white = np.linalg.solve(qp.factor.T, c)
        u, _, _ = lazy_qp._solve_working_set(qp, c_white, c, e, lo, hi, rows, np.zeros(e.size + rows.size))
        return np.linalg.solve(qp.factor, u)

    def proxsuite_solve(qp, c, e, lo, hi, rows):  # the whitened, unit-row problem DAQP gets
        ws = lazy_qp._working_set(qp, rows, e, lo, hi)
        m = e.size
        u = _proxsuite_solve(qp.identity, np.linalg.solve(qp.factor.T, c), ws.A[:m], ws.low[:m], ws.A[m:],
                             ws.low[m:], ws.high[m:], EPS)
        return None if u is None else np.linalg.solve(qp.factor, u)

    solvers = {
        "daqp": daqp_solve,
        "proxsuite": proxsuite_solve,
        "piqp": lambda qp, c, e, lo, hi, rows: lazy_qp.solve_piqp(qp.hessian, c, qp.equality, e, qp.rows[rows],
                                                                  lo[rows], hi[rows], EPS),
    }
    results = {}
    reference = [solvers["piqp"](*problem) for problem in problems]
    for name, solve in solvers.items():
        try:
            answers = [solve(*problem) for problem in problems]
        except ImportError as error:
            results[name] = {"label": name, "available": False, "reason": str(error)}
            continue
        times = []
        for problem in problems:
            start = time.perf_counter()
            for _ in range(repeats):
                solve(*problem)
            times.append((time.perf_counter() - start) / repeats)
        solved = [(a, b) for a, b in zip(answers, reference) if a is not None]
        results[name] = {"label": f"{name}, cold, per working set", **summarise(times),
                         "solved": f"{len(solved)} of {len(problems)} (the rest reported infeasible)",
                         "max_abs_dw_vs_piqp": max((float(np.abs(a - b).max()) for a, b in solved), default=None)}
    ours = results.pop("daqp")
    for name in results:
        if results[name].get("available", True):
            results[name]["speedup_median"] = results[name]["seconds_median"] / ours["seconds_median"]
    return {
        "title": "QPMP working-set solvers: the hard case's final working sets, DAQP against proxsuite and PIQP",
        "problem": {"working_sets": len(problems), "rows_median": float(np.median([p[-1].size for p in problems])),
                    "rows_max": int(max(p[-1].size for p in problems)), "n_basis": N_BASIS},
        "ours": ours,
        "baselines": results,
        "targets": [],
    }
