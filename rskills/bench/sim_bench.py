"""Simulator speed: simulated seconds per wall second for one table-tennis trial (for ``python -m rskills.bench``).

One trial: a throw from the fixed test set, the arm holding its home pose with a PD torque (kp = 100 N·m/rad,
kd = 2 N·m·s/rad, plus gravity feed-forward), 1.5 s simulated — ball flight, the bounce on the table, contacts
checked at every step. Ours: the fast path, ``Simulator.step_pd`` (the PD evaluated by MuJoCo at every 1/1800 s
step, references and feed-forward updated once per 1/120 s camera frame). Baselines: the same trial on the fast
path with the PD computed in Python at the composer control rate (``Simulator.step``), and through the composer
environment (``make_env``, ``env.step`` at its 1/600 s control rate). Each also as trials per second.

Also measured (in the details): the learning loop's trial, :func:`rskills.sim.trial.run_trial` — collision check of
the planned swing, wait, scripted swing (computed torque), follow-through and refereeing until the next bounce — on
executed scripted strikes of the test set (planning them is not timed); its simulated time varies per throw.
"""

from __future__ import annotations

import numpy as np

from rskills.bench.qpmp_bench import _versus, measure
from rskills.sim import HOME, STEPS_PER_FRAME, Simulator, make_env
from rskills.sim import test_set as thrower_test_set
from rskills.sim.environment import CONTROL_TIMESTEP
from rskills.sim.scripted import scripted_swing
from rskills.sim.trial import run_trial
from rskills.sim.world import TIMESTEP

DURATION = 1.5
"""Simulated time of one trial [s]."""
KP, KD = 100.0, 2.0
"""PD gains [N·m/rad], [N·m·s/rad] (the thesis's Gazebo P = 100)."""
REALTIME_TARGET = 100.0
"""The fast path should simulate at least this many seconds per wall second."""


def _throws(n: int = 10) -> list[tuple[np.ndarray, np.ndarray]]:
    positions, velocities = thrower_test_set(n)
    return list(zip(positions, velocities))


def fast_trial(sim: Simulator, throw) -> None:
    """One trial on the fast path with MuJoCo-side PD (``step_pd``), one call per camera frame."""
    sim.reset(*throw, q=HOME)
    zero = np.zeros(6)
    for _ in range(round(DURATION * 120)):
        sim.step_pd(HOME, zero, KP, KD, sim.gravity_torques(), STEPS_PER_FRAME)


def fast_python_pd_trial(sim: Simulator, throw) -> None:
    """One trial on the fast path with the PD computed in Python at the composer control rate."""
    sim.reset(*throw, q=HOME)
    substeps = round(CONTROL_TIMESTEP / TIMESTEP)
    for _ in range(round(DURATION / CONTROL_TIMESTEP)):
        tau = KP * (HOME - sim.joint_positions()) - KD * sim.joint_velocities() + sim.gravity_torques()
        sim.step(tau, substeps)


def composer_trial(env, throw) -> None:
    """One trial through the composer environment (PD in Python, gravity feed-forward from its physics)."""
    env.task.set_next_throw(*throw)
    ts = env.reset()
    bias = env.physics.named.data.qfrc_bias
    names = [f"arm/j{i}" for i in range(1, 7)]  # the composer model prefixes the arm entity's names
    while not ts.last():
        o = ts.observation
        ts = env.step(KP * (HOME - o["joint_positions"]) - KD * o["joint_velocities"] + bias[names])


def _strikes(sim: Simulator, throws) -> list[tuple[tuple, object]]:
    """(throw, scripted strike) for the throws whose scripted swing is executed (not refused, not colliding)."""
    out = []
    for throw in throws:
        strike = scripted_swing(sim, throw)
        if run_trial(sim, throw, strike.swing, strike.t_start).executed:
            out.append((throw, strike))
    return out


def bench_run_trial(sim: Simulator, throws, repeats: int) -> dict:
    """Seconds per :func:`run_trial` (median over ``repeats`` passes over the executed strikes), trials per second
    and simulated seconds per wall second."""
    strikes = _strikes(sim, throws)
    simulated = []
    for throw, strike in strikes:
        run_trial(sim, throw, strike.swing, strike.t_start)
        simulated.append(sim.time)
    timing = measure(lambda: [run_trial(sim, throw, s.swing, s.t_start) for throw, s in strikes], repeats, warmup=1)
    per_trial = timing["seconds_median"] / len(strikes)
    return {"label": "rskills.sim.trial.run_trial (collision check, swing, follow the ball, referee)",
            "trials": len(strikes), "repeats": repeats, "seconds_per_trial_median": per_trial,
            "trials_per_second": 1.0 / per_trial, "simulated_seconds_per_trial_mean": float(np.mean(simulated)),
            "realtime_factor": float(np.sum(simulated)) / timing["seconds_median"]}


def _cycling(trial, target, throws):
    calls = iter(range(10**9))
    return lambda: trial(target, throws[next(calls) % len(throws)])


def bench_sim(repeats: int = 20, composer_repeats: int = 5, trial_repeats: int = 3) -> dict:
    """Fast path against the composer environment; seconds per 1.5 s trial, trials and simulated seconds per second;
    and :func:`bench_run_trial` (``trial_repeats`` passes)."""
    throws = _throws()
    sim = Simulator()
    ours = measure(_cycling(fast_trial, sim, throws), repeats, warmup=1)
    python_pd = measure(_cycling(fast_python_pd_trial, sim, throws), repeats, warmup=1)
    env = make_env(0, time_limit=DURATION)
    composer = measure(_cycling(composer_trial, env, throws), composer_repeats, warmup=1)
    sim.reset(*throws[0], q=HOME)
    for _ in range(round(DURATION * 120)):  # warnings over one trial (there should be none)
        sim.step_pd(HOME, np.zeros(6), KP, KD, sim.gravity_torques(), STEPS_PER_FRAME)
    learning_trial = bench_run_trial(sim, throws, trial_repeats)
    factor = lambda timing: DURATION / timing["seconds_median"]
    rate = lambda timing: 1.0 / timing["seconds_median"]
    seconds_max = DURATION / REALTIME_TARGET
    return {
        "title": "Simulator, one 1.5 s trial (arm held by PD, ball flight and bounce)",
        "problem": {"simulated_seconds": DURATION, "timestep_seconds": TIMESTEP,
                    "steps": round(DURATION / TIMESTEP), "kp": KP, "kd": KD,
                    "throws": f"first {len(throws)} of the fixed test set, cycled",
                    "warnings_in_one_trial": sim.warnings(), "run_trial": learning_trial},
        "ours": {"label": "Simulator.step_pd (PD in MuJoCo), one call per 1/120 s frame", **ours,
                 "realtime_factor": factor(ours), "trials_per_second": rate(ours)},
        "baselines": {
            "fast_python_pd": _versus(ours, python_pd, "Simulator.step, PD in Python every 1/600 s",
                                      realtime_factor=factor(python_pd), trials_per_second=rate(python_pd)),
            "composer": _versus(ours, composer, "composer Environment.step, PD in Python every 1/600 s",
                                realtime_factor=factor(composer), trials_per_second=rate(composer)),
        },
        "targets": [{"text": f"ours ≥ {REALTIME_TARGET:g}× real time", "baseline": "composer",
                     "seconds_max": seconds_max, "met": ours["seconds_median"] <= seconds_max}],
    }
