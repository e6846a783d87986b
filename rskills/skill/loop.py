"""The table-tennis learning loop (Section VII, Fig. 9): CrKR from the ball's state to the 13-D hitting goal.

:class:`LearningLoop` starts the policy from ``demonstrations`` successful scripted strikes
(:mod:`rskills.skill.demonstrations`). Epoch 0 is the test set played by that initial policy; every later epoch
plays ``train_throws`` exploration throws (γ drawn from CrKR, truncated to the output bounds; which trials are added
is ``learn_from``'s: the successful ones, as the thesis, or every executed one with its cost) and then the fixed
evaluation set (the mean, clipped to the output bounds): the ``test`` set, or for choosing methods and parameters
the ``validation`` set (:data:`rskills.sim.thrower.THROW_SETS`). After the last epoch the final policy plays the
``final`` set once (``final_throws`` of it; 0: not). The state is the state source's (:mod:`rskills.skill.state`):
a swing that would start before the decision is infeasible. Without Hydra::

    policy = Policy.crkr(output_bounds(), lam=1.0)
    loop = LearningLoop(robot=BIOROB, policy=policy, state_source=LaunchState(), rng=np.random.default_rng(0))
    loop.run(epochs=3, recorder=Recorder("log.mcap"))

Topics written:

- ``/learner/sample`` — every sample given to CrKR: the demonstrations (time 0), then the training trials
  ``learn_from`` keeps (time: the trial's);
- ``/trials`` — one record per trial (``index`` counts every trial): ``epoch``, ``test`` (0 training, 1 the
  per-epoch evaluation set, 2 the final set),
  ``hit``, ``success``, ``returned``, ``cost``, ``executed``, ``infeasible`` (1 if no swing could be planned or it
  was refused), ``t_hit``, ``state`` (6,) and ``goal`` (13,), ``decision_time`` [s], ``state_true`` (6,) (the
  ball's true state then) and ``state_error`` (6,) (``state − state_true``; zero for the launch state; NaN if the
  tracker had no estimate, when the goal is NaN and the trial infeasible);
- ``/epoch`` — per epoch (time = epoch): ``test_hit_rate``, ``test_success_rate``, ``test_return_rate`` (successes
  landing on the far half, :mod:`rskills.sim.referee`), ``test_cost``, ``test_infeasible_rate``,
  ``train_hit_rate``, ``train_success_rate``, ``samples`` (collected), ``regressed_on``, ``lam`` (CrKR's λ in the
  epoch), ``seconds_per_trial``, ``state_error_position`` [m] and ``state_error_velocity`` [m/s] (mean error norms
  over the epoch's trials); the ``test_*`` rates are the evaluation set's (a validation run's config says
  ``evaluation: validation``);
- ``/final`` — once, after the last epoch (time = the last epoch + 1), if ``final_throws``: ``final_hit_rate``,
  ``final_success_rate``, ``final_return_rate``, ``final_cost``, ``final_infeasible_rate``, ``final_throws``;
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
from rskills.sim.thrower import THROW_SETS, Thrower, throw_set
from rskills.skill.demonstrations import demonstrations
from rskills.skill.landing import landing_cost
from rskills.skill.policy import Policy
from rskills.skill.recording import Thinned
from rskills.skill.schedule import check_decay, lam_at
from rskills.skill.state import LaunchState
from rskills.skill.strike import OUTPUT_DIM, Striker

log = logging.getLogger(__name__)

TRIAL_SPACING = 5.0
"""Record-time step [s] between trials (a trial lasts at most 3 s of simulated time)."""
TRIAL_STREAM = 1
"""First key of the motion capture's noise stream of a trial: (TRIAL_STREAM, trial index)."""
STATE_DIM = 6
"""The ball's state ``[p, v]``."""
EVALUATIONS = ("test", "validation")
"""The sets an epoch may be evaluated on (:data:`rskills.sim.thrower.THROW_SETS`)."""
LEARN_FROM = ("successes", "all")
"""Which training trials CrKR learns from: the successful ones (the thesis), or every executed one with its cost
(Kober et al.'s CrKR: a failure's high cost widens the variance and weakens its pull on the mean)."""
FINAL, TESTING, TRAINING = 2, 1, 0
"""``/trials`` ``test`` of a final-set, an evaluation-set and a training trial."""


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
        Exploration throws per epoch, and how many of the evaluation set (its first; at most its size) are played.
    evaluation : {"test", "validation"}
        The fixed set played after every epoch (:func:`rskills.sim.thrower.throw_set`).
    final_throws : int
        Throws of the final set the final policy plays after the last epoch (0: none; at most its size).
    learn_from : {"successes", "all"}
        :data:`LEARN_FROM`.
    failure_cost : float
        The cost given to a failed trial learned from (``learn_from="all"``), in [0, 1]: a miss's eq. 8 cost can
        be low when the ball passed near the paddle; the sample's cost is the larger of the two.
    landing_weight, landing_width : float
        A successful trial's cost is eq. 8's plus ``landing_weight`` × :func:`rskills.skill.landing.landing_cost`
        of its bounce (width ``landing_width`` [m]); 0: eq. 8's alone (the thesis).
    lam_decay : float, optional
        CrKR's λ in the last training epoch is the policy's λ times this, moved geometrically from the policy's λ in
        the first (:func:`rskills.skill.schedule.lam_at`); None keeps the policy's λ (the thesis).
    lengthscale_every : int
        Refit the kernels' length-scales by marginal likelihood (eq. 6–7, :meth:`Policy.fit_lengthscales`) at the
        end of the training of every this many epochs; 0: never (the thesis code's fixed kernels).
    lengthscale_samples : int
        At most this many of the regressed-on samples are fitted on.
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
                 test_throws: int = 50, evaluation: str = "test", final_throws: int = 0,
                 learn_from: str = "successes", failure_cost: float = 1.0, landing_weight: float = 0.0,
                 landing_width: float = 0.4, lam_decay: float | None = None,
                 lengthscale_every: int = 0, lengthscale_samples: int = 200, demonstrations: int = 5,
                 demo_selection: str = "spread",
                 demo_pool: int = 200, record_trials: int = 0, record_last_epoch: bool = False,
                 record_every: int = 1, swing_duration: float = 0.5, name: str = "striker",
                 progress: Callable[[Iterable, int], Iterable] | None = None) -> None:
        if record_trials < 0 or record_every < 1:
            raise ValueError(f"record_trials must be >= 0 (0: none) and record_every >= 1, got {record_trials} and "
                             f"{record_every}")
        if evaluation not in EVALUATIONS:
            raise ValueError(f"evaluation must be one of {list(EVALUATIONS)}, got {evaluation!r}")
        if learn_from not in LEARN_FROM:
            raise ValueError(f"learn_from must be one of {list(LEARN_FROM)}, got {learn_from!r}")
        if lam_decay is not None:
            check_decay(lam_decay)
        if lengthscale_every < 0 or lengthscale_samples < 2:
            raise ValueError(f"lengthscale_every must be >= 0 (0: never) and lengthscale_samples >= 2, got "
                             f"{lengthscale_every} and {lengthscale_samples}")
        if not (landing_weight >= 0 and landing_width > 0):
            raise ValueError(f"landing_weight must be >= 0 (0: eq. 8's cost alone) and landing_width > 0 m, got "
                             f"{landing_weight} and {landing_width}")
        if not 0.0 <= failure_cost <= 1.0:
            raise ValueError(f"failure_cost must be in [0, 1] (eq. 8's range), got {failure_cost}")
        for key, n, least, chosen in (("test_throws", test_throws, 1, evaluation),
                                      ("final_throws", final_throws, 0, "final")):
            if not least <= n <= THROW_SETS[chosen].size:
                raise ValueError(f"{key} must be in [{least}, {THROW_SETS[chosen].size}] (the {chosen} set's size), "
                                 f"got {n}")
        self.policy, self.robot, self.rng = policy, robot, rng
        self.evaluation, self.final_throws = evaluation, final_throws
        self.learn_from, self.failure_cost = learn_from, float(failure_cost)
        self.landing_weight, self.landing_width = float(landing_weight), float(landing_width)
        self.lam, self.lam_decay = policy.regressor.lam, lam_decay
        self.lengthscale_every, self.lengthscale_samples = lengthscale_every, lengthscale_samples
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
            if self.lam_decay is not None:  # before the samples, which are then factored once
                policy.set_lam(lam_at(first_epoch - 1, epochs, self.lam, self.lam_decay))
            policy.fit(states[:fitted], goals[:fitted], costs[:fitted])
            for s, g, c in zip(states[fitted:], goals[fitted:], costs[fitted:], strict=True):
                policy.learn(s, g, c)
            if "lengthscales" in resumed.state:
                policy.set_lengthscales(resumed.state["lengthscales"])
        tests = list(zip(*throw_set(self.evaluation, self.test_throws), strict=True))
        schedule = range(first_epoch, epochs + 1)
        for epoch in self.progress(schedule, len(schedule)):
            started = time.perf_counter()
            train, errors = [], []
            if epoch > 0:
                if self.lam_decay is not None:
                    policy.set_lam(lam_at(epoch, epochs, self.lam, self.lam_decay))
                for _ in range(self.train_throws):
                    decision, goal, outcome, t = self.trial(self.thrower.sample(rng), epoch, epochs, TRAINING,
                                                            recorder)
                    train.append(outcome)
                    errors.append(decision.error)
                    cost = self.learned_cost(outcome)
                    if cost is not None:
                        state = decision.state
                        policy.learn(state, goal, cost)
                        states.append(state)
                        goals.append(np.asarray(goal, dtype=float))
                        costs.append(cost)
                        recorder.learner_sample(t, state, goal, cost)
                if self.lengthscale_every and epoch % self.lengthscale_every == 0:
                    policy.fit_lengthscales(self.lengthscale_samples)
            test = []
            for throw in tests:
                decision, _, outcome, _ = self.trial(throw, epoch, epochs, TESTING, recorder)
                test.append(outcome)
                errors.append(decision.error)
            seconds = (time.perf_counter() - started) / (len(train) + len(test))
            values = epoch_metrics(epoch, train, test, errors, policy, seconds)
            recorder.metrics("/epoch", time=float(epoch), **values)
            log.info("%s epoch %d: test hit %.2f success %.2f, train success %s, %d samples", self.name, epoch,
                     values["test_hit_rate"], values["test_success_rate"], values.get("train_success_rate", "-"),
                     values["samples"])
            if checkpoint is not None:
                loop_state = {"epoch": epoch, "index": self.index, "fitted": fitted, "rng": rng.bit_generator.state}
                if self.lengthscale_every:
                    loop_state["lengthscales"] = policy.lengthscales
                checkpoint.save(loop_state,
                                {"states": np.array(states).reshape(-1, STATE_DIM),
                                 "goals": np.array(goals).reshape(-1, OUTPUT_DIM),
                                 "costs": np.array(costs, dtype=float)})
        if self.final_throws:
            self.final(epochs, recorder)

    def learned_cost(self, outcome) -> float | None:
        """The cost CrKR learns a training trial with, or None if it is not learned from (``learn_from``)."""
        if outcome.success:
            if self.landing_weight:
                return float(outcome.cost) + self.landing_weight * landing_cost(outcome.bounce_position,
                                                                                self.landing_width)
            return float(outcome.cost)
        if self.learn_from == "all" and outcome.executed:
            return max(float(outcome.cost), self.failure_cost)
        return None

    def final(self, epochs: int, recorder) -> None:
        """The final policy plays the first ``final_throws`` of the final set once; ``/final`` records its rates."""
        outcomes = [self.trial(throw, epochs, epochs, FINAL, recorder)[2]
                    for throw in zip(*throw_set("final", self.final_throws), strict=True)]
        values = {f"final_{key}": value for key, value in outcome_rates(outcomes).items()}
        recorder.metrics("/final", time=float(epochs + 1), final_throws=len(outcomes), **values)
        log.info("%s final set (%d throws): hit %.2f success %.2f", self.name, len(outcomes),
                 values["final_hit_rate"], values["final_success_rate"])

    def trial(self, throw, epoch: int, epochs: int, kind: int, recorder):
        """One trial: decide, act (evaluation and final sets) or explore (training), plan, execute, referee, record
        ``/trials`` (``kind``: :data:`TRAINING`, :data:`TESTING` or :data:`FINAL`).

        Returns (decision, goal, outcome, record time)."""
        index, testing = self.index, kind != TRAINING
        recorded = kind != FINAL and ((self.record_trials > 0 and index % self.record_trials == 0)
                                      or (self.record_last_epoch and testing and epoch == epochs))
        decision = self.state_source(self.striker.sim, throw, (TRIAL_STREAM, index))
        state = decision.state
        if decision.known:
            goal = (self.policy.act(state, decision.time) if testing
                    else self.policy.explore(state, self.rng, decision.time))
        else:
            goal = np.full(OUTPUT_DIM, np.nan)
        plan = self.striker.plan(goal, decision.time)
        t = index * TRIAL_SPACING
        trial_recorder = None
        if recorded:
            trial_recorder = recorder if self.record_every == 1 else Thinned(recorder, self.record_every)
        recorder.begin_trial(t, index, epoch)
        outcome = self.striker.play(throw, plan, trial_recorder, record_every=self.record_every, index=index, time=t)
        recorder.trial(t, index, epoch=epoch, test=kind, hit=outcome.hit, success=outcome.success,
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
    values = {"epoch": epoch, **{f"test_{key}": value for key, value in outcome_rates(test).items()}}
    if train:
        rates = outcome_rates(train)
        values.update({f"train_{key}": rates[key] for key in ("hit_rate", "success_rate")})
    values["samples"] = policy.samples
    values["regressed_on"] = policy.regressed_on
    values["lam"] = policy.regressor.lam
    values["seconds_per_trial"] = seconds
    errors = np.array(errors).reshape(-1, STATE_DIM)
    errors = errors[np.all(np.isfinite(errors), axis=1)]
    if len(errors):
        values["state_error_position"] = float(np.mean(np.linalg.norm(errors[:, :3], axis=1)))
        values["state_error_velocity"] = float(np.mean(np.linalg.norm(errors[:, 3:], axis=1)))
    return values


def outcome_rates(outcomes: list) -> dict:
    """``hit_rate``, ``success_rate``, ``return_rate``, mean ``cost`` and ``infeasible_rate`` of trial outcomes."""
    return {
        "hit_rate": float(np.mean([o.hit for o in outcomes])),
        "success_rate": float(np.mean([o.success for o in outcomes])),
        "return_rate": float(np.mean([o.returned for o in outcomes])),
        "cost": float(np.mean([o.cost for o in outcomes])),
        "infeasible_rate": float(np.mean([o.infeasible is not None for o in outcomes])),
    }
