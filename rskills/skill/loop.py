"""The table-tennis learning loop (Section VII, Fig. 9): CrKR from the ball's state to the 13-D hitting goal.

:class:`LearningLoop` starts the policy from ``demonstrations`` successful scripted strikes
(:mod:`rskills.skill.demonstrations`). Epoch 0 is the test set played by that initial policy; every later epoch
plays ``train_throws`` exploration throws (γ drawn from CrKR, truncated to the output bounds; only successful trials
are added) and then the fixed test set (the mean, clipped to the output bounds). The state is the state source's
(:mod:`rskills.skill.state`): a swing that would start before the decision is infeasible. Without Hydra::

    policy = Policy.crkr(output_bounds(), lam=1.0)
    loop = LearningLoop(robot=BIOROB, policy=policy, state_source=LaunchState(), rng=np.random.default_rng(0))
    loop.run(epochs=3, recorder=Recorder("log.mcap"))

Topics written:

- ``/learner/sample`` — every sample given to CrKR: the demonstrations (time 0), then successful training
  trials (time: the trial's);
- ``/trials`` — one record per trial (``index`` counts every trial): ``epoch``, ``test`` (0 training, 1 test),
  ``hit``, ``success``, ``returned``, ``cost``, ``executed``, ``infeasible`` (1 if no swing could be planned or it
  was refused), ``t_hit``, ``state`` (6,) and ``goal`` (13,), ``decision_time`` [s], ``state_true`` (6,) (the
  ball's true state then) and ``state_error`` (6,) (``state − state_true``; zero for the launch state; NaN if the
  tracker had no estimate, when the goal is NaN and the trial infeasible);
- ``/epoch`` — per epoch (time = epoch): ``test_hit_rate``, ``test_success_rate``, ``test_return_rate`` (successes
  landing on the far half, :mod:`rskills.sim.referee`), ``test_cost``, ``test_infeasible_rate``,
  ``train_hit_rate``, ``train_success_rate``, ``samples`` (collected), ``regressed_on``, ``seconds_per_trial``,
  ``state_error_position`` [m] and ``state_error_velocity`` [m/s] (mean error norms over the epoch's trials);
- ``/trial/...`` — the planned and executed trajectories, ball, paddle, arm and outcome (:mod:`rskills.sim.trial`)
  of every ``record_trials``-th trial (by ``index``; 0: none) and, if ``record_last_epoch``, of every test trial
  of the last epoch; the executed trajectory keeps every ``record_every``-th control block
  (:mod:`rskills.sim.control`), the planned swing every ``record_every``-th sample and its last (1: all).

Every topic's record times increase, so that a checkpoint (:class:`rskills.logs.resume.RunDirectory`) can cut the
log at an epoch's end; ``seconds_per_trial`` is the only value that differs between two runs of the same settings
and seed.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable, Iterable

import numpy as np

from rskills.sim.robots import BIOROB
from rskills.sim.spec import RobotSpec
from rskills.sim.thrower import Thrower, test_set
from rskills.skill.demonstrations import demonstrations
from rskills.skill.policy import Policy
from rskills.skill.recording import Thinned
from rskills.skill.state import LaunchState
from rskills.skill.strike import OUTPUT_DIM, Striker

log = logging.getLogger(__name__)

TRIAL_SPACING = 5.0
"""Record-time step [s] between trials (a trial lasts at most 3 s of simulated time)."""
TRIAL_STREAM = 1
"""First key of the motion capture's noise stream of a trial: (TRIAL_STREAM, trial index)."""
STATE_DIM = 6
"""The ball's state ``[p, v]``."""


class LearningLoop:
    """Demonstrations, then epochs of training and testing (module docstring).

    Parameters
    ----------
    policy : Policy
        The learner and its output bounds.
    robot : RobotSpec
        The simulated robot (default the BioRob).
    state_source : callable, optional
        ``state_source(sim, throw, key) -> Decision`` (:mod:`rskills.skill.state`); default the launch state.
    striker : Striker, optional
        Plan → execute → referee; default ``Striker(robot, swing_duration)`` on the fast path.
    thrower : Thrower, optional
        The training throws' distribution (default the thesis's).
    rng : numpy.random.Generator
        Draws the throws and explores; a tracked state's noise streams derive from its seed.
    train_throws, test_throws : int
        Throws per epoch; the test set is the fixed :func:`rskills.sim.test_set`.
    demonstrations, demo_selection, demo_pool
        See :func:`rskills.skill.demonstrations.demonstrations`.
    record_trials, record_last_epoch, record_every
        Which trials' trajectories are recorded, and how thinned (module docstring).
    swing_duration : float
        [s], for the default striker.
    name : str
        For log messages.
    progress : callable, optional
        ``progress(iterable, total)`` wrapping the epochs (e.g. a progress bar).
    """

    def __init__(self, *, policy: Policy, robot: RobotSpec = BIOROB, state_source=None, striker: Striker | None = None,
                 thrower: Thrower | None = None, rng: np.random.Generator, train_throws: int = 50,
                 test_throws: int = 50, demonstrations: int = 5, demo_selection: str = "spread",
                 demo_pool: int = 200, record_trials: int = 0, record_last_epoch: bool = False,
                 record_every: int = 1, swing_duration: float = 0.5, name: str = "striker",
                 progress: Callable[[Iterable, int], Iterable] | None = None) -> None:
        if record_trials < 0 or record_every < 1:
            raise ValueError(f"record_trials must be >= 0 (0: none) and record_every >= 1, got {record_trials} and "
                             f"{record_every}")
        self.policy, self.robot, self.rng = policy, robot, rng
        self.state_source = state_source if state_source is not None else LaunchState()
        self.striker = striker if striker is not None else Striker(robot, swing_duration)
        self.thrower = thrower if thrower is not None else Thrower()
        self.train_throws, self.test_throws = train_throws, test_throws
        self.demonstrations, self.demo_selection, self.demo_pool = demonstrations, demo_selection, demo_pool
        self.record_trials, self.record_last_epoch, self.record_every = record_trials, record_last_epoch, record_every
        self.name = name
        self.progress = progress if progress is not None else (lambda items, total: items)
        self.index = 0

    # ------------------------------------------------------------------------------------------ the run
    def run(self, epochs: int, recorder, checkpoint=None) -> None:
        """Demonstrations, then epochs ``0 … epochs`` (module docstring), written to ``recorder``.

        With ``checkpoint`` (a :class:`rskills.logs.resume.RunDirectory`), the loop state is saved at the end of
        every epoch (the RNG's state, the trial index and the samples given to CrKR, in order), and a resumed run
        (``checkpoint.resumed``) continues after the saved epoch: CrKR is rebuilt by the same ``fit`` and ``add``
        calls, so it is the one the interrupted run had.
        """
        rng, policy = self.rng, self.policy
        resumed = checkpoint.resumed if checkpoint is not None else None
        if resumed is None:
            states, goals, costs = demonstrations(self.striker, self.state_source, self.thrower, rng,
                                                  self.demonstrations, policy.bounds, self.demo_selection,
                                                  self.demo_pool)
            fitted, self.index, first_epoch = len(states), 0, 0
            policy.fit(states, goals, costs)
            for s, g, c in zip(states, goals, costs, strict=True):
                recorder.learner_sample(0.0, s, g, float(c))
        else:
            rng.bit_generator.state = resumed.state["rng"]
            fitted, self.index, first_epoch = (resumed.state["fitted"], resumed.state["index"],
                                               resumed.state["epoch"] + 1)
            states, goals = list(resumed.arrays["states"]), list(resumed.arrays["goals"])
            costs = [float(c) for c in resumed.arrays["costs"]]
            policy.fit(states[:fitted], goals[:fitted], costs[:fitted])
            for s, g, c in zip(states[fitted:], goals[fitted:], costs[fitted:], strict=True):
                policy.learn(s, g, c)
        tests = list(zip(*test_set(self.test_throws), strict=True))
        schedule = range(first_epoch, epochs + 1)
        for epoch in self.progress(schedule, len(schedule)):
            started = time.perf_counter()
            train, errors = [], []
            if epoch > 0:
                for _ in range(self.train_throws):
                    decision, goal, outcome, t = self.trial(self.thrower.sample(rng), epoch, epochs, False, recorder)
                    train.append(outcome)
                    errors.append(decision.error)
                    if outcome.success:
                        state, cost = decision.state, float(outcome.cost)
                        policy.learn(state, goal, cost)
                        states.append(state)
                        goals.append(np.asarray(goal, dtype=float))
                        costs.append(cost)
                        recorder.learner_sample(t, state, goal, cost)
            test = []
            for throw in tests:
                decision, _, outcome, _ = self.trial(throw, epoch, epochs, True, recorder)
                test.append(outcome)
                errors.append(decision.error)
            seconds = (time.perf_counter() - started) / (len(train) + len(test))
            values = epoch_metrics(epoch, train, test, errors, policy, seconds)
            recorder.metrics("/epoch", time=float(epoch), **values)
            log.info("%s epoch %d: test hit %.2f success %.2f, train success %s, %d samples", self.name, epoch,
                     values["test_hit_rate"], values["test_success_rate"], values.get("train_success_rate", "-"),
                     values["samples"])
            if checkpoint is not None:
                checkpoint.save({"epoch": epoch, "index": self.index, "fitted": fitted, "rng": rng.bit_generator.state},
                                {"states": np.array(states).reshape(-1, STATE_DIM),
                                 "goals": np.array(goals).reshape(-1, OUTPUT_DIM),
                                 "costs": np.array(costs, dtype=float)})

    def trial(self, throw, epoch: int, epochs: int, testing: bool, recorder):
        """One trial: decide, act (test) or explore (training), plan, execute, referee, record ``/trials``.

        Returns (decision, goal, outcome, record time)."""
        index = self.index
        recorded = (self.record_trials > 0 and index % self.record_trials == 0) \
            or (self.record_last_epoch and testing and epoch == epochs)
        decision = self.state_source(self.striker.sim, throw, (TRIAL_STREAM, index))
        state = decision.state
        if decision.known:
            goal = self.policy.act(state) if testing else self.policy.explore(state, self.rng)
        else:
            goal = np.full(OUTPUT_DIM, np.nan)
        plan = self.striker.plan(goal, decision.time)
        t = index * TRIAL_SPACING
        trial_recorder = None
        if recorded:
            trial_recorder = recorder if self.record_every == 1 else Thinned(recorder, self.record_every)
        recorder.begin_trial(t, index, epoch)
        outcome = self.striker.play(throw, plan, trial_recorder, record_every=self.record_every, index=index, time=t)
        recorder.trial(t, index, epoch=epoch, test=int(testing), hit=outcome.hit, success=outcome.success,
                       returned=outcome.returned, cost=float(outcome.cost), executed=outcome.executed,
                       infeasible=int(outcome.infeasible is not None),
                       t_hit=float(outcome.t_hit), state=state, goal=np.asarray(goal, dtype=float),
                       decision_time=decision.time, state_true=decision.truth, state_error=decision.error)
        self.index += 1
        return decision, goal, outcome, t


def epoch_metrics(epoch: int, train: list, test: list, errors: list, policy: Policy, seconds: float) -> dict:
    """The ``/epoch`` record's values (module docstring) from an epoch's outcomes, decision errors (6,) each and
    wall-clock ``seconds`` per trial; training rates only if there was training (the log takes finite numbers
    only)."""
    values = {
        "epoch": epoch,
        "test_hit_rate": float(np.mean([o.hit for o in test])),
        "test_success_rate": float(np.mean([o.success for o in test])),
        "test_return_rate": float(np.mean([o.returned for o in test])),
        "test_cost": float(np.mean([o.cost for o in test])),
        "test_infeasible_rate": float(np.mean([o.infeasible is not None for o in test])),
    }
    if train:
        values["train_hit_rate"] = float(np.mean([o.hit for o in train]))
        values["train_success_rate"] = float(np.mean([o.success for o in train]))
    values["samples"] = policy.samples
    values["regressed_on"] = policy.regressed_on
    values["seconds_per_trial"] = seconds
    errors = np.array(errors).reshape(-1, STATE_DIM)
    errors = errors[np.all(np.isfinite(errors), axis=1)]
    if len(errors):
        values["state_error_position"] = float(np.mean(np.linalg.norm(errors[:, :3], axis=1)))
        values["state_error_velocity"] = float(np.mean(np.linalg.norm(errors[:, 3:], axis=1)))
    return values
