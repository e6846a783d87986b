"""The table-tennis learning loop (Section VII, Fig. 9): CrKR from the ball's state to the 13-D hitting goal.

The state is the exact launch state or the ball tracker's estimate at a decision time (``state_source``,
:mod:`experiments.decision`; a swing that would start before the decision is infeasible). Five successful
scripted strikes (:func:`rskills.sim.striker.demonstrate`), on throws spread over the launch box by default
(``demo_selection``), start CrKR. Epoch 0 is the test set
played by that initial policy; every later epoch plays ``train_throws`` exploration throws (γ drawn from CrKR,
truncated to the output bounds; only successful trials are added) and then the fixed test set (the mean, clipped
to the output bounds).

Topics written:

- ``/learner/sample`` — every sample given to CrKR: the demonstrations (time 0), then successful training
  trials (time: the trial's);
- ``/trials`` — one record per trial (``index`` counts every trial): ``epoch``, ``test`` (0 training, 1 test),
  ``hit``, ``success``, ``returned``, ``cost``, ``executed``, ``infeasible`` (1 if no swing could be planned or it
  was refused), ``t_hit``, ``state`` (6,) and ``goal`` (13,), ``decision_time`` [s], ``state_true`` (6,) (the
  ball's true state then) and ``state_error`` (6,) (``state − state_true``; zero for the launch state; NaN if the
  tracker had no estimate, when the goal is NaN and the trial infeasible);
- ``/epoch`` — per epoch (time = epoch): ``test_hit_rate``, ``test_success_rate``, ``test_return_rate`` (successes
  landing on the far half, :mod:`rskills.sim.referee`), ``test_cost``,
  ``train_hit_rate``, ``train_success_rate``, ``samples`` (collected), ``regressed_on``, ``seconds_per_trial``,
  ``state_error_position`` [m] and ``state_error_velocity`` [m/s] (mean error norms over the epoch's trials);
- ``/trial/...`` — the planned and executed trajectories, ball, paddle, arm and outcome (:mod:`rskills.sim.trial`)
  of every ``record_trials``-th trial (by ``index``; 0: none) and, if ``record_last_epoch``, of every test trial
  of the last epoch; the executed trajectory keeps every ``record_every``-th control block
  (:mod:`rskills.sim.control`), the planned swing every ``record_every``-th sample and its last (1: all).

Every topic's record times increase, so that a checkpoint (:mod:`experiments.checkpoint`) can cut the log at an
epoch's end; ``seconds_per_trial`` is the only value that differs between two runs of the same config and seed.
"""

from __future__ import annotations

import logging
import time

import numpy as np
from omegaconf import DictConfig

from experiments import schema
from experiments.checkpoint import RunDirectory
from experiments.decision import StateSource
from experiments.progress import progress
from rskills.learning import SEARD, CrKR, SparseCrKR
from rskills.learning.kernels import thesis_table_tennis_kernels
from rskills.logs import Recorder
from rskills.sim import Simulator, Thrower, test_set
from rskills.sim import striker as strike
from rskills.sim.robots import RobotSpec
from rskills.sim.scripted import Kinematics, start_time
from rskills.sim.striker import StrikePlan
from rskills.sim.thrower import LAUNCH_HIGH, LAUNCH_LOW

log = logging.getLogger(__name__)

TRIAL_SPACING = 5.0
"""Record-time step [s] between trials (a trial lasts at most 3 s of simulated time)."""
DEMO_ATTEMPTS = 10
"""At most this many throws per demonstration wanted (the scripted striker succeeds on most throws)."""
DEMO_STREAM, TRIAL_STREAM = 0, 1
"""Keys of the motion capture's noise streams: (DEMO_STREAM, attempt) and (TRIAL_STREAM, trial index)."""


KERNELS = ("thesis", "launch")
"""The choices of ``experiment.kernel`` (:func:`kernels`)."""
DEMO_SELECTIONS = ("spread", "random")
"""The choices of ``experiment.demo_selection``."""


def kernels(kind: str):
    """The CrKR kernels: "thesis" (the thesis code's 13 SE-ARD) or "launch" (one shared SE-ARD)."""
    if kind == "thesis":
        return thesis_table_tennis_kernels()
    if kind == "launch":
        ranges = LAUNCH_HIGH - LAUNCH_LOW
        return SEARD(1.0, np.where(ranges > 0, ranges, 1.0))
    raise ValueError(f"kernel must be one of {list(KERNELS)}, got {kind!r}")


def output_bounds(exp: DictConfig, robot: RobotSpec) -> np.ndarray:
    """The 13-D output's bounds for ``robot`` (:func:`rskills.sim.striker.output_bounds`); with the tracker's state,
    ``t_hit`` starts a swing after the decision."""
    decision_time = exp.decision_time if exp.state_source == "ekf" else 0.0
    return strike.output_bounds(exp.swing_duration, exp.t_hit_max, decision_time, robot)


def make_learner(cfg: DictConfig, robot: RobotSpec):
    """CrKR (``cfg.learner``) on ``robot``'s output bounds, sparsified unless ``sparsification`` is "none"."""
    exp = cfg.experiment
    crkr = CrKR(kernels(exp.kernel), lam=cfg.learner.lam, variance=cfg.learner.variance,
                bounds=output_bounds(exp, robot))
    if cfg.learner.sparsification == "none":
        return crkr
    return SparseCrKR(crkr, cfg.learner.budget, cfg.learner.sparsification)


class _Thinned:
    """A recorder for one trial that also keeps only every ``every``-th sample (and the last) of the planned swing.

    The planned swing (1 kHz, recomputable from the trial's goal) is most of a recorded trial's bytes; every other
    record goes to ``rec`` unchanged (``run_trial`` thins the executed trajectory itself).
    """

    def __init__(self, rec: Recorder, every: int) -> None:
        self.rec, self.every = rec, every

    def trajectory(self, topic: str, t, q, qd=None, qdd=None, **options) -> None:
        t = np.asarray(t)
        if options.get("kind") != "planned" or len(t) == 0:
            self.rec.trajectory(topic, t, q, qd, qdd, **options)
            return
        keep = np.unique(np.r_[np.arange(0, len(t), self.every), len(t) - 1])
        self.rec.trajectory(topic, t[keep], np.asarray(q)[keep], None if qd is None else np.asarray(qd)[keep],
                            None if qdd is None else np.asarray(qdd)[keep], **options)

    def __getattr__(self, name: str):
        return getattr(self.rec, name)


def _demonstrations(exp: DictConfig, sim: Simulator, thrower: Thrower, kin: Kinematics, planner,
                    bounds: np.ndarray, rng: np.random.Generator, source: StateSource) -> tuple[list, list, list]:
    """(states, goals, costs) of ``exp.demonstrations`` successful scripted strikes within the output bounds,
    each swing starting after the decision on its throw (whose state is the sample's); the throws are tried in
    ``exp.demo_selection``'s order."""
    states, goals, costs = [], [], []
    if exp.demo_selection == "spread":
        pool = [thrower.sample(rng) for _ in range(exp.demo_pool)]
        candidates = iter([pool[i] for i in strike.spread_order(pool)])
    elif exp.demo_selection == "random":
        candidates = iter(lambda: thrower.sample(rng), None)
    else:
        raise ValueError(f"demo_selection must be one of {list(DEMO_SELECTIONS)}, got {exp.demo_selection!r}")
    for attempt, throw in zip(range(DEMO_ATTEMPTS * exp.demonstrations), candidates):
        if len(states) == exp.demonstrations:
            break
        decision = source(sim, throw, (DEMO_STREAM, attempt))
        if not decision.known:
            log.info("demonstration skipped: the tracker had no estimate at %.3f s", decision.time)
            continue
        try:
            _, goal, outcome = strike.demonstrate(sim, throw, duration=exp.swing_duration, kinematics=kin,
                                                  planner=planner)
        except ValueError as error:  # the scripted striker cannot reach this throw in time
            log.info("demonstration skipped: %s", error)
            continue
        if start_time(goal[12], exp.swing_duration) < decision.time:
            log.info("demonstration skipped: its swing starts before the decision at %.3f s", decision.time)
            continue
        if outcome.success and np.all((goal >= bounds[:, 0]) & (goal <= bounds[:, 1])):
            states.append(decision.state)
            goals.append(goal)
            costs.append(outcome.cost)
    if len(states) < exp.demonstrations:
        raise RuntimeError(f"only {len(states)} of {exp.demonstrations} demonstrations succeeded")
    return states, goals, costs


def run(cfg: DictConfig, rec: Recorder, rng: np.random.Generator, checkpoint: RunDirectory | None = None) -> None:
    """Demonstrations, then ``epochs`` epochs of training and testing (module docstring).

    With ``checkpoint``, the loop state is saved at the end of every epoch (the RNG's state, the trial index and
    the samples given to CrKR, in order), and a resumed run (``checkpoint.resumed``) continues after the saved
    epoch: CrKR is rebuilt by the same ``fit`` and ``add`` calls, so it is the one the interrupted run had.
    """
    exp = cfg.experiment
    source = StateSource(cfg, rng.bit_generator.seed_seq)
    if exp.record_trials < 0 or exp.record_every < 1:
        raise ValueError(f"experiment.record_trials must be >= 0 (0: none) and experiment.record_every >= 1, got "
                         f"{exp.record_trials} and {exp.record_every}")
    robot = schema.robot_spec(cfg.robot)  # the spec experiments.run.check_config accepted
    sim = Simulator(robot=robot)
    kin = Kinematics(sim.model, robot)
    planner = strike.default_planner()
    thrower = Thrower()
    bounds = output_bounds(exp, robot)
    learner = make_learner(cfg, robot)
    resumed = checkpoint.resumed if checkpoint is not None else None
    if resumed is None:
        states, goals, costs = _demonstrations(exp, sim, thrower, kin, planner, bounds, rng, source)
        fitted, index, first_epoch = len(states), 0, 0
        learner.fit(np.array(states), np.array(goals), np.array(costs))
        for s, g, c in zip(states, goals, costs, strict=True):
            rec.learner_sample(0.0, s, g, float(c))
    else:
        rng.bit_generator.state = resumed.state["rng"]
        fitted, index, first_epoch = resumed.state["fitted"], resumed.state["index"], resumed.state["epoch"] + 1
        states, goals = list(resumed.arrays["states"]), list(resumed.arrays["goals"])
        costs = [float(c) for c in resumed.arrays["costs"]]
        learner.fit(np.array(states[:fitted]), np.array(goals[:fitted]), np.array(costs[:fitted]))
        for s, g, c in zip(states[fitted:], goals[fitted:], costs[fitted:], strict=True):
            learner.add(s, g, c)

    recorder = rec if exp.record_every == 1 else _Thinned(rec, exp.record_every)
    test_positions, test_velocities = test_set(exp.test_throws)
    tests = list(zip(test_positions, test_velocities, strict=True))

    def trial(throw, epoch: int, testing: bool):
        nonlocal index
        recorded = (exp.record_trials > 0 and index % exp.record_trials == 0) \
            or (exp.record_last_epoch and testing and epoch == exp.epochs)
        decision = source(sim, throw, (TRIAL_STREAM, index))
        state = decision.state
        if decision.known:
            # the mean can leave the output bounds (zero-mean kernel regression); it is clipped like a sample
            goal = np.clip(learner.predict(state), bounds[:, 0], bounds[:, 1]) if testing \
                else learner.sample(state, rng)
            plan = strike.plan_swing(goal, duration=exp.swing_duration, planner=planner, robot=robot)
            if plan.swing is not None and plan.t_start < decision.time:
                plan = StrikePlan(plan.goal, None, plan.t_start, plan.t_hit, f"the swing would start at "
                                  f"{plan.t_start:.4f} s, before the decision at {decision.time:.4f} s")
        else:
            goal = np.full(strike.OUTPUT_DIM, np.nan)
            plan = StrikePlan(goal, None, np.nan, np.nan, f"no ball estimate at the decision ({decision.time:.4f} s)")
        t = index * TRIAL_SPACING
        outcome = strike.execute(sim, throw, plan, recorder if recorded else None, record_every=exp.record_every,
                                 index=index, time=t)
        rec.trial(t, index, epoch=epoch, test=int(testing), hit=outcome.hit, success=outcome.success,
                  returned=outcome.returned, cost=float(outcome.cost), executed=outcome.executed,
                  infeasible=int(outcome.infeasible is not None),
                  t_hit=float(outcome.t_hit), state=state, goal=np.asarray(goal, dtype=float),
                  decision_time=decision.time, state_true=decision.truth, state_error=decision.error)
        index += 1
        return decision, goal, outcome, t

    epochs = range(first_epoch, exp.epochs + 1)
    for epoch in progress(epochs, exp.name, cfg.logging.progress, len(epochs)):
        started = time.perf_counter()
        train, errors = [], []
        if epoch > 0:
            for _ in range(exp.train_throws):
                decision, goal, outcome, t = trial(thrower.sample(rng), epoch, False)
                train.append(outcome)
                errors.append(decision.error)
                state = decision.state
                if outcome.success:
                    learner.add(state, goal, float(outcome.cost))
                    states.append(state)
                    goals.append(np.asarray(goal, dtype=float))
                    costs.append(float(outcome.cost))
                    rec.learner_sample(t, state, goal, float(outcome.cost))
        test = []
        for throw in tests:
            decision, _, outcome, _ = trial(throw, epoch, True)
            test.append(outcome)
            errors.append(decision.error)
        elapsed = (time.perf_counter() - started) / (len(train) + len(test))
        subset = getattr(learner, "subset", None)
        values = {
            "epoch": epoch,
            "test_hit_rate": float(np.mean([o.hit for o in test])),
            "test_success_rate": float(np.mean([o.success for o in test])),
            "test_return_rate": float(np.mean([o.returned for o in test])),
            "test_cost": float(np.mean([o.cost for o in test])),
            "test_infeasible_rate": float(np.mean([o.infeasible is not None for o in test])),
            "train_hit_rate": float(np.mean([o.hit for o in train])) if train else float("nan"),
            "train_success_rate": float(np.mean([o.success for o in train])) if train else float("nan"),
            "samples": learner.n_collected if hasattr(learner, "n_collected") else learner.n_samples,
            "regressed_on": learner.n_samples if subset is None else len(subset),
            "seconds_per_trial": elapsed,
        }
        if not train:  # the log takes finite numbers only
            del values["train_hit_rate"], values["train_success_rate"]
        errors = np.array(errors).reshape(-1, 6)
        errors = errors[np.all(np.isfinite(errors), axis=1)]
        if len(errors):
            values["state_error_position"] = float(np.mean(np.linalg.norm(errors[:, :3], axis=1)))
            values["state_error_velocity"] = float(np.mean(np.linalg.norm(errors[:, 3:], axis=1)))
        rec.metrics("/epoch", time=float(epoch), **values)
        log.info("%s epoch %d: test hit %.2f success %.2f, train success %s, %d samples", exp.name, epoch,
                 values["test_hit_rate"], values["test_success_rate"], values.get("train_success_rate", "-"),
                 values["samples"])
        if checkpoint is not None:
            checkpoint.save({"epoch": epoch, "index": index, "fitted": fitted, "rng": rng.bit_generator.state},
                            {"states": np.array(states).reshape(-1, 6), "goals": np.array(goals).reshape(-1, 13),
                             "costs": np.array(costs, dtype=float)})
