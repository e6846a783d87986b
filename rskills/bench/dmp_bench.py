"""Hitting-DMP rollout speed and goal accuracy: ours against ``movement_primitives.dmp.DMPWithFinalVelocity``.

Run ``python -m rskills.bench.dmp_bench`` to print the result as JSON. Needs the ``bench`` extra.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable

import numpy as np

from rskills.primitives.demo import swing_demonstration
from rskills.primitives.hitting_dmp import HittingDMP
from rskills.primitives.trajectory import Trajectory

GOAL = np.array([0.0186, 0.2469, 0.3176, -0.1487, 0.6939, 0.2067])
GOAL_VELOCITY = np.array([0.1796, -0.664, -0.218, 0.0832, -0.0216, 0.0089])
"""The first of the thesis's five initial CrKR samples: joint goal [rad] and velocity [rad/s] at the hit."""


def _median_seconds(run: Callable[[], object], repeats: int) -> float:
    run()  # warm-up
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        run()
        times.append(time.perf_counter() - start)
    return float(np.median(times))


def bench_hitting_dmp(repeats: int = 50, duration: float = 0.6, dt: float = 0.001) -> dict:
    """Fit both hitting DMPs to :func:`swing_demonstration`, roll both out to a new goal, time the rollouts.

    Both use 100 weights per DOF, α_y = 15, β_y = α_y/4, explicit (ours) or semi-implicit (theirs) Euler at
    ``dt``, from the demonstration's start at rest to :data:`GOAL` and :data:`GOAL_VELOCITY` at ``duration``.
    Theirs runs through ``open_loop()``; its final velocity is the last position difference over dt, which is
    its integrator's velocity exactly when one Euler substep is taken per sample.

    Returns
    -------
    dict
        Median seconds per rollout (``ours_s``, ``movement_primitives_s``), ``speedup`` (theirs / ours),
        ours for 1000 steps (``ours_1000_steps_s``), and the max-over-DOFs final position [rad] and velocity
        [rad/s] errors of both.
    """
    from movement_primitives.dmp import DMPWithFinalVelocity

    demo = swing_demonstration(dt)
    start, start_velocity = demo.q[0], np.zeros(demo.dofs)

    ours = HittingDMP(n_basis=100, alpha_y=15.0).fit(demo)

    def run_ours() -> Trajectory:
        return ours.rollout(start, start_velocity, GOAL, GOAL_VELOCITY, duration, dt=dt)

    theirs = DMPWithFinalVelocity(
        n_dims=demo.dofs, execution_time=demo.duration, dt=dt, n_weights_per_dim=100, int_dt=dt,
        alpha_y=15.0, beta_y=15.0 / 4,
    )
    theirs.imitate(demo.t, demo.q)
    theirs.configure(start_y=start, start_yd=start_velocity, goal_y=GOAL, goal_yd=GOAL_VELOCITY)
    theirs.execution_time_ = duration

    def run_theirs() -> tuple[np.ndarray, np.ndarray]:
        return theirs.open_loop()

    ours_s = _median_seconds(run_ours, repeats)
    ours_1000_s = _median_seconds(
        lambda: ours.rollout(start, start_velocity, GOAL, GOAL_VELOCITY, 1000 * dt, dt=dt), repeats
    )
    theirs_s = _median_seconds(run_theirs, repeats)

    out = run_ours()
    k = round(duration / dt)
    t_theirs, y_theirs = run_theirs()
    if not np.isclose(t_theirs[-1], duration):
        raise RuntimeError(f"movement_primitives ended at t = {t_theirs[-1]}, not at {duration}")
    velocity_theirs = (y_theirs[-1] - y_theirs[-2]) / (t_theirs[-1] - t_theirs[-2])
    return {
        "dofs": demo.dofs,
        "steps": k,
        "repeats": repeats,
        "ours_s": ours_s,
        "movement_primitives_s": theirs_s,
        "speedup": theirs_s / ours_s,
        "ours_1000_steps_s": ours_1000_s,
        "ours_final_position_error": float(np.abs(out.q[k] - GOAL).max()),
        "ours_final_velocity_error": float(np.abs(out.qd[k] - GOAL_VELOCITY).max()),
        "movement_primitives_final_position_error": float(np.abs(y_theirs[-1] - GOAL).max()),
        "movement_primitives_final_velocity_error": float(np.abs(velocity_theirs - GOAL_VELOCITY).max()),
    }


if __name__ == "__main__":
    print(json.dumps(bench_hitting_dmp(), indent=2))
