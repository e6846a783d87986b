"""The cost of logging one imitation trial against the cost of computing it (``python -m rskills.bench``).

A trial plans a 6-DOF swing with QPMP (``rskills.bench.qpmp_bench``'s problem, the goal moved a little per
trial), executes it with the tracking controller of eq. 19 (1 % sensor noise, so the logged data are not
repetitive), and records the planned and executed trajectories and a metrics message through ``Recorder``
into an MCAP file in a temporary directory. Compute and logging are timed separately for every trial.

Logging time per trial is the mean over the trials of the recording calls plus the ``close()`` at the end
divided by the number of trials: the Recorder compresses whole chunks, so single calls are uneven and the mean
is the honest per-trial cost. Opening the Recorder (provenance, git) is once per run and reported apart.
"""

from __future__ import annotations

import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

from rskills.bench.qpmp_bench import problem
from rskills.logs.recorder import Recorder
from rskills.primitives.qpmp import QPMP
from rskills.primitives.tracking import track


def _stats(times: list[float]) -> dict:
    return {"seconds_mean": statistics.fmean(times), "seconds_median": statistics.median(times),
            "seconds_min": min(times)}


def bench_logging(trials: int = 40, warmup: int = 2, limited: bool = True) -> dict:
    """Seconds per trial of compute (QPMP generate + track) and of logging, and their ratio.

    Parameters
    ----------
    trials : int
        Timed trials, all in one Recorder.
    warmup : int
        Untimed trials first (fill QPMP's cache, warm the imports), logged to a separate file.
    limited : bool
        Plan with the benchmark's limits (lazy constraints) or with the end-state constraints only.
    """
    prob = problem(limited=limited)
    qpmp = QPMP(prob.demo)
    compute_times: list[float] = []
    logging_times: list[float] = []

    def trial(rec: Recorder, index: int, timed: bool) -> None:
        start = time.perf_counter()
        pf = prob.pf + 0.02 * np.sin(index + np.arange(prob.demo.dofs))
        plan = qpmp.generate(prob.p0, prob.v0, pf, prob.vf, prob.tf, limits=prob.limits).trajectory
        executed = track(plan, noise=0.01, rng=np.random.default_rng(index))
        middle = time.perf_counter()
        t0 = float(index)
        rec.trajectory("/swing/planned", plan.t, plan.q, plan.qd, plan.qdd, kind="planned", label="QP",
                       time=t0)
        rec.trajectory("/swing/executed", executed.t, executed.q, executed.qd, executed.qdd, kind="executed",
                       label="QP", time=t0)
        rec.metrics("/swing/metrics", time=t0, trial=index,
                    final_position_error_rad=float(np.abs(executed.q[-1] - pf).max()),
                    final_velocity_error_rad_s=float(np.abs(executed.qd[-1] - prob.vf).max()),
                    tracking_rmse_rad=float(np.sqrt(np.mean((executed.q - plan.q) ** 2))))
        end = time.perf_counter()
        if timed:
            compute_times.append(middle - start)
            logging_times.append(end - middle)

    config = {"bench": "logging", "trials": trials, "limited": limited}
    with tempfile.TemporaryDirectory() as tmp:
        with Recorder(Path(tmp) / "warmup.mcap", experiment="bench", config=config, seed=0) as rec:
            for index in range(warmup):
                trial(rec, index, timed=False)
        start = time.perf_counter()
        rec = Recorder(Path(tmp) / "log.mcap", experiment="bench", config=config, seed=0)
        open_seconds = time.perf_counter() - start
        for index in range(trials):
            trial(rec, warmup + index, timed=True)
        start = time.perf_counter()
        rec.close()
        close_seconds = time.perf_counter() - start
        size = (Path(tmp) / "log.mcap").stat().st_size

    compute = _stats(compute_times)
    logging = _stats(logging_times)
    logging["seconds_mean"] = (sum(logging_times) + close_seconds) / trials  # amortise the last chunk
    fraction = logging["seconds_mean"] / compute["seconds_mean"]
    target = 0.10
    return {
        "title": f"Logging cost per imitation trial ({'limited' if limited else 'equality-only'} plan)",
        "problem": {"trials": trials, "warmup": warmup, "limited_plan": limited, "dofs": prob.demo.dofs,
                    "samples_per_trajectory": int(prob.demo.t.size),
                    "messages_per_trial": 3, "mcap_bytes_per_trial": size / trials,
                    "recorder_open_seconds": open_seconds, "recorder_close_seconds": close_seconds},
        "ours": {"label": "Recorder: planned + executed trajectory + metrics", "repeats": trials, **logging},
        "baselines": {"compute": {"label": "QPMP generate + track", "repeats": trials, **compute,
                                  "logging_fraction_of_compute": fraction, "ratio_kind": "fraction"}},
        # The goal is judged on the table-tennis trial (bench_logging_table_tennis); this trial has no physics.
        "targets": [],
        "fraction_goal_for_reference": target,
    }


def bench_logging_table_tennis(trials: int = 30, warmup: int = 2) -> dict:
    """Logging cost of a table-tennis trial (``rskills.sim.run_trial``) against the trial's own compute.

    A trial flies the ball, executes a scripted strike in MuJoCo (computed torque at 600 Hz, physics at
    1.8 kHz), follows the ball to its next bounce and referees it; the recording is the planned and executed
    joint trajectories, the ball's flight and the paddle at 120 Hz, and the outcome. The strikes are planned
    beforehand (not timed). Compute is a trial without a recorder; logging is the extra time of the same
    trial with one (means over alternating runs, the last chunk and close amortised).
    """
    from rskills.sim import Simulator, test_set
    from rskills.sim.scripted import scripted_swing
    from rskills.sim.trial import run_trial

    sim = Simulator()
    strikes = []
    for position, velocity in zip(*test_set()):
        try:
            strikes.append(((position, velocity), scripted_swing(sim, (position, velocity))))
        except ValueError:  # a ball too early for the scripted swing: not a trial here
            continue
    plain: list[float] = []
    logged: list[float] = []
    config = {"bench": "logging_table_tennis", "trials": trials}
    with tempfile.TemporaryDirectory() as tmp:
        rec = Recorder(Path(tmp) / "log.mcap", experiment="bench", config=config, seed=0)
        for index in range(warmup + trials):
            throw, strike = strikes[index % len(strikes)]
            start = time.perf_counter()
            run_trial(sim, throw, strike.swing, strike.t_start)
            middle = time.perf_counter()
            run_trial(sim, throw, strike.swing, strike.t_start, recorder=rec, index=index, time=10.0 * index)
            end = time.perf_counter()
            if index >= warmup:
                plain.append(middle - start)
                logged.append(end - middle)
        start = time.perf_counter()
        rec.close()
        close_seconds = time.perf_counter() - start
        size = (Path(tmp) / "log.mcap").stat().st_size
    compute = _stats(plain)
    logging = {"seconds_mean": (sum(logged) - sum(plain) + close_seconds) / trials,
               "seconds_median": statistics.median(np.subtract(logged, plain)),
               "seconds_min": float(np.min(np.subtract(logged, plain)))}
    fraction = logging["seconds_mean"] / compute["seconds_mean"]
    target = 0.10
    return {
        "title": "Logging cost per table-tennis trial (MuJoCo strike, ball to its next bounce, referee)",
        "problem": {"trials": trials, "warmup": warmup, "strikes": len(strikes), "mcap_bytes_per_trial":
                    size / (warmup + trials), "recorder_close_seconds": close_seconds},
        "ours": {"label": "Recorder: planned + executed trajectory, ball flight, paddle, outcome", "repeats": trials,
                 **logging},
        "baselines": {"compute": {"label": "run_trial without a recorder", "repeats": trials, **compute,
                                  "logging_fraction_of_compute": fraction, "ratio_kind": "fraction"}},
        "targets": [{"text": "logging < 10 % of compute", "baseline": "compute", "fraction_max": target,
                     "met": fraction < target}],
    }
