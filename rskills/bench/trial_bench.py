"""The learning loop's trial against the engine's floor (issue 13; a case of ``python -m rskills.bench``).

A real Fig. 9 run (``experiments.run.run_experiment``, its config composed by Hydra, logging on) plays one epoch of
exploration and test throws, every 10th trial recorded whole as in the sweep (which also records its last epoch's
test set: 2 % of its trials more; here the one epoch is not recorded whole, so that the mix is the sweep's). Its
trials' simulation, :meth:`rskills.skill.Striker.play` (the collision check of the planned swing, the references,
the physics, the referee and the trial's records), is timed per trial.

The floor is the engine alone: the same model stepped for the same number of steps from the same initial states by
``mujoco.rollout`` (C, no Python between steps), its actuators replaying each step's control open-loop. The PD
servo's references are folded into its control (``ctrl + biasprm₀ / gain``, on a copy of the model whose
``biasprm₀`` is zero), so that the engine computes the same motion: the largest difference of the ball's final
position between the trial and its replay is reported as a check.

Times are process (CPU) times, so that the ratio holds on a loaded machine. The floor is interleaved with the loop
trial by trial: right after each trial's simulation its replay runs on the trial's own model and data (timed on its
own, outside the trial's time), so that both see the host at the same moment (a shared host's speed moves by 2x
between rounds seconds apart: whole runs alternated round by round gave 1.05 and 1.43 for the two state sources in
one run at load < 1, session 7);
a trial after a replay took as long as one after none (14.76 against 14.75 ms, 75 trials each). Each timed trial's
outcome is checked against the capture run's. Over ``rounds`` runs the ratio is of the medians. The breakdown of a
trial (exclusive times per category, see :data:`CATEGORIES`) comes from the same runs: each function timed is called
a few times per trial, so that reading the clock costs little.
"""

from __future__ import annotations

import copy
import statistics
import tempfile
import time
from collections import Counter, defaultdict
from contextlib import contextmanager
from pathlib import Path

import mujoco
import numpy as np
from mujoco import rollout

from rskills.logs.recorder import Recorder
from rskills.sim import native
from rskills.sim.collision import CollisionChecker
from rskills.sim.control import ArmController, Feedforward
from rskills.sim.referee import Referee
from rskills.sim.simulator import Simulator
from rskills.sim.trial import TrialRunner
from rskills.skill import state as state_module
from rskills.skill.loop import LearningLoop
from rskills.skill.policy import Policy
from rskills.skill.state import LaunchState, TrackedState
from rskills.skill.strike import Striker

GOAL = 1.3
"""The trial's simulation may cost at most this many times the engine's floor."""
CONF = Path(__file__).resolve().parents[2] / "conf"
FULL_PHYSICS = mujoco.mjtState.mjSTATE_FULLPHYSICS
CATEGORIES = {
    "stepping": [(ArmController, "run")],
    "control": [(ArmController, "swing_reference"), (ArmController, "hold_reference"), (ArmController, "evaluate"),
                (Feedforward, "rows"), (TrialRunner, "__call__"), (Striker, "play")],
    "collision_check": [(CollisionChecker, "check")],
    "referee": [(Referee, "watch"), (Referee, "outcome")],
    "logging": [(TrialRunner, "_record"), (Recorder, "trial"), (Recorder, "learner_sample"),
                (Recorder, "metrics")],
    "planning": [(Striker, "plan")],
    "learner": [(Policy, "act"), (Policy, "explore"), (Policy, "learn")],
    "state_source": [(LaunchState, "__call__"), (TrackedState, "__call__")],
    "state_flight": [(state_module, "fly_ball")],
    "loop": [(LearningLoop, "trial")],
}
"""Breakdown categories and what each times (exclusive times: a nested call is its own category's). Each is called
a few times per trial, so that the clock readings cost little. ``stepping`` is the controller's loop around
``mj_step`` (with :mod:`rskills.sim.native` built, its compiled block loop and the Python around it): the floor's
engine time (``physics``) plus the rest (``stepping_python``, the difference; below zero where the trial's own
stepping costs less than ``mujoco.rollout``'s, which copies every step's state out). The compiled loop's calls are
not timed apart: a clock reading costs ~1 µs of process time, and the loop returns to Python ~12 times a trial.
``control`` is the references and feedforward (also a lazy feedforward's rows, evaluated inside the block loop),
the tracking error, the trial's set-up; ``state_flight`` the ball's flight up to the decision (EKF state only, its
physics included), ``state_source`` the motion capture and the EKF; ``loop`` the learning loop's own per trial."""
SIMULATION = ("stepping", "control", "collision_check", "referee", "logging")
"""The categories inside :meth:`Striker.play`, a trial's simulation (its records are ``logging``)."""


class _Clock:
    """Exclusive and inclusive process times of wrapped calls (a nested call's time is its own, not its caller's),
    counted only inside a call wrapped with ``outer=True`` (the learning loop's trial: not the demonstrations)."""

    def __init__(self) -> None:
        self.exclusive: defaultdict[str, float] = defaultdict(float)
        self.inclusive: defaultdict[str, float] = defaultdict(float)
        self.calls: Counter[str] = Counter()
        self._children: list[float] = []

    def wrap(self, function, key: str, label: str, outer: bool = False):
        """``function`` timed: its exclusive time adds to ``key``'s, its inclusive time and calls to ``label``'s."""
        clock, children = time.process_time, self._children

        def timed(*args, **kwargs):
            if not (outer or children):
                return function(*args, **kwargs)
            start = clock()
            children.append(0.0)
            try:
                return function(*args, **kwargs)
            finally:
                elapsed = clock() - start
                self.exclusive[key] += elapsed - children.pop()
                self.inclusive[label] += elapsed
                self.calls[label] += 1
                if children:
                    children[-1] += elapsed
        return timed

    @property
    def inside(self) -> bool:
        """Whether a call wrapped with ``outer=True`` is running."""
        return bool(self._children)

    def exclude(self, seconds: float) -> None:
        """Take ``seconds`` spent inside the running call out of its exclusive time (not out of its inclusive)."""
        self._children[-1] += seconds


@contextmanager
def _patched(wrappers: dict[tuple[object, str], object]):
    """Replace attributes of classes (or modules) for the duration (restored after, also on error)."""
    saved = {(cls, name): cls.__dict__[name] for cls, name in wrappers}
    try:
        for (cls, name), wrapper in wrappers.items():
            setattr(cls, name, wrapper)
        yield
    finally:
        for (cls, name), original in saved.items():
            setattr(cls, name, original)


class _Steps:
    """Captures a trial's stepping for the floor: per :meth:`Simulator.reset` inside ``play``, the full physics state
    and the actuators' parameters, then every ``advance``'s step count and control (the servo's references folded
    into it). Each segment knows the ``play`` call it belongs to (its index among all ``play`` calls of the run)."""

    def __init__(self) -> None:
        self.segments: list[dict] = []
        self.playing = False
        self.plays = 0
        self.outcomes: list[tuple[float, float]] = []  # per play: its cost and bounce time, to check a replay

    def wrappers(self) -> dict:
        reset, advance, play = Simulator.reset, Simulator.advance, Striker.play
        steps = self

        def on_reset(sim, *args, **kwargs):
            reset(sim, *args, **kwargs)
            if steps.playing:
                initial = np.empty(mujoco.mj_stateSize(sim.model, FULL_PHYSICS))
                mujoco.mj_getState(sim.model, sim.data, initial, FULL_PHYSICS)
                steps.segments.append({"sim": sim, "state": initial, "key": None, "controls": [],
                                       "play": steps.plays - 1})

        def on_advance(sim, n):
            if steps.playing and steps.segments and steps.segments[-1]["sim"] is sim:
                m = sim.model
                key = (m.actuator_gainprm[:, 0].tobytes(), m.actuator_biasprm[:, 1:3].tobytes(),
                       m.actuator_biastype.tobytes())
                segment = steps.segments[-1]
                if segment["key"] is None:
                    segment["key"] = key
                    segment["model"] = _floor_model(m)
                if key != segment["key"]:
                    raise RuntimeError("the actuators changed mode within a trial: the floor cannot replay it")
                folded = sim.data.ctrl + m.actuator_biasprm[:, 0] / m.actuator_gainprm[:, 0]
                segment["controls"].append((int(n), folded))
            advance(sim, n)
            if steps.playing and steps.segments:
                steps.segments[-1]["final_ball"] = sim.ball_position()

        def on_play(striker, *args, **kwargs):
            steps.playing = True
            steps.plays += 1
            try:
                outcome = play(striker, *args, **kwargs)
            finally:
                steps.playing = False
            steps.outcomes.append(_signature(outcome))
            return outcome

        return {(Simulator, "reset"): on_reset, (Simulator, "advance"): on_advance, (Striker, "play"): on_play}

    def rollouts(self) -> list[tuple[mujoco.MjModel, np.ndarray, np.ndarray, dict]]:
        """(floor model, initial state (1, nstate), controls (1, steps, nu), the segment: its simulator, its ``play``
        and the trial's final ball position) per stepped segment."""
        out = []
        for segment in self.segments:
            if segment["controls"]:
                controls = np.concatenate([np.repeat(c[None], n, axis=0) for n, c in segment["controls"]])
                out.append((segment["model"], segment["state"][None], controls[None], segment))
        return out


class _Floor:
    """Replays, right after each ``play`` of a timed run, the same ``play``'s segments of the capture run with
    ``mujoco.rollout`` (the same run is deterministic: its k-th ``play`` is the capture's k-th), timing them apart
    from the trial: their time counts in :attr:`seconds` (only inside a learning-loop trial) and is taken out of the
    caller's exclusive time.

    The replay steps the trial's own ``MjModel`` and ``MjData`` (the actuators switched to the folded control for
    the replay's duration, :func:`_folded_actuators`), so that the trial and its floor find the same memory in the
    caches: a replay on a copy evicts the trial's model and data between trials."""

    def __init__(self, steps: _Steps, clock: _Clock) -> None:
        self.by_play: defaultdict[int, list] = defaultdict(list)
        for replay in steps.rollouts():
            self.by_play[replay[3]["play"]].append(replay)
        self.outcomes = steps.outcomes
        self.clock = clock
        self.plays = 0
        self.seconds = 0.0

    def wrap(self, play):
        floor, clock = self, self.clock

        def interleaved(striker, *args, **kwargs):
            result = play(striker, *args, **kwargs)
            index, floor.plays = floor.plays, floor.plays + 1
            if index >= len(floor.outcomes) or _signature(result) != floor.outcomes[index]:
                raise RuntimeError(f"trial {index} of the timed run differs from the capture run's: the floor would "
                                   "replay another trial")
            if not clock.inside:  # outside a learning-loop trial (demonstrations): no floor
                return result
            sim = striker.sim
            with _folded_actuators(sim.model):
                start = time.process_time()
                for _, initial, controls, _ in floor.by_play[index]:
                    rollout.rollout(sim.model, sim.data, initial, controls)
                elapsed = time.process_time() - start
            floor.seconds += elapsed
            clock.exclude(elapsed)  # not the caller's own time
            return result
        return interleaved


def _signature(outcome) -> tuple[str, str]:
    """A trial's cost and bounce time, exactly (as text: NaN equals NaN)."""
    return repr(float(outcome.cost)), repr(float(outcome.t_bounce))


@contextmanager
def _folded_actuators(model: mujoco.MjModel):
    """``model``'s actuators take the folded control (:func:`_fold`) until the block ends."""
    bias, limited = model.actuator_biasprm[:, 0].copy(), model.actuator_ctrllimited.copy()
    _fold(model)
    try:
        yield
    finally:
        model.actuator_biasprm[:, 0] = bias
        model.actuator_ctrllimited[:] = limited


def _floor_model(model: mujoco.MjModel) -> mujoco.MjModel:
    """A copy of ``model`` whose actuators take the folded control (:func:`_fold`)."""
    floor = copy.copy(model)
    _fold(floor)
    return floor


def _fold(model: mujoco.MjModel) -> None:
    """Make ``model``'s actuators take the folded control, in place: ``biasprm₀`` zero, no control clamping (the
    folded control may leave the references' range; the force is still clamped to the effort limits)."""
    model.actuator_biasprm[:, 0] = 0.0
    model.actuator_ctrllimited[:] = 0


def _config(state_source: str, train_throws: int, test_throws: int, seed: int):
    """The run's config, as ``python -m experiments.run`` composes it, and its overrides."""
    from hydra import compose, initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra

    try:
        from experiments import schema
    except ImportError as error:
        raise RuntimeError("the learning-trial bench runs the experiments package: run it from the repository's "
                           "root (`make bench`)") from error
    from hydra_plugins.rskills_launchers import config as launchers

    schema.register()
    launchers.register()
    experiments = {"launch": "fig9", "ekf": "fig9_ekf"}
    if state_source not in experiments:
        raise ValueError(f"state_source must be one of {list(experiments)}, got {state_source!r}")
    experiment = experiments[state_source]
    overrides = [f"experiment={experiment}", "experiment.epochs=1", f"experiment.train_throws={train_throws}",
                 f"experiment.test_throws={test_throws}", f"seed={seed}", "logging.progress=false",
                 "experiment.resume=false", "experiment.record_last_epoch=false"]
    GlobalHydra.instance().clear()
    try:
        with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
            cfg = compose("config", overrides=overrides)
    finally:
        GlobalHydra.instance().clear()
    if "final_throws" in cfg.experiment:  # a run's final set (issue 13's protocol) is no trial of the epoch timed
        cfg.experiment.final_throws = 0
        overrides.append("experiment.final_throws=0")
    return cfg, overrides


def _run(cfg, wrappers: dict) -> float:
    """Process time [s] of one run of ``cfg`` into a temporary directory, with ``wrappers`` in place."""
    from experiments.run import run_experiment

    with tempfile.TemporaryDirectory() as out, _patched(wrappers):
        start = time.process_time()
        run_experiment(cfg, Path(out))
        return time.process_time() - start


def _replay_difference(model, initial, controls, segment) -> float:
    """Largest difference [m] of the ball's final position between a trial and the floor's replay of it."""
    final = rollout.rollout(model, mujoco.MjData(model), initial, controls)[0][0, -1]
    ball = 1 + segment["sim"].index.ball_qadr  # the state starts with the time, then qpos
    return float(np.max(np.abs(final[ball:ball + 3] - segment["final_ball"])))


def bench_learning_trial(state_source: str = "launch", train_throws: int = 50, test_throws: int = 50,
                         rounds: int = 3, seed: int = 0) -> dict:
    """One epoch of Fig. 9's learning loop: a trial's simulation against the engine's floor, and its breakdown.

    Parameters
    ----------
    state_source : {"launch", "ekf"}
        ``experiment=fig9`` or ``fig9_ekf``.
    train_throws, test_throws : int
        The epoch's trials.
    rounds : int
        Timed runs of the loop, each trial followed by its floor.
    seed : int
        The run's seed.
    """
    cfg, overrides = _config(state_source, train_throws, test_throws, seed)
    steps = _Steps()  # an untimed run records the steps the floor replays
    _run(cfg, steps.wrappers())
    replays = steps.rollouts()
    drift = max((_replay_difference(*replay) for replay in replays), default=0.0)
    rounds_out, floors = [], []
    for _ in range(rounds):
        clock = _Clock()
        wrappers = {(owner, name): clock.wrap(owner.__dict__[name], key, f"{owner.__name__}.{name}", key == "loop")
                    for key, targets in CATEGORIES.items() for owner, name in targets}
        floor = _Floor(steps, clock)
        wrappers[Striker, "play"] = floor.wrap(wrappers[Striker, "play"])
        _run(cfg, wrappers)
        if floor.plays != steps.plays:
            raise RuntimeError(f"the timed run played {floor.plays} trials, the capture run {steps.plays}: the floor "
                               "would replay other trials")
        rounds_out.append(clock)
        floors.append(floor.seconds)
    trials = rounds_out[0].calls["LearningLoop.trial"]
    median = lambda values: statistics.median(values) / trials
    floor_s = median(floors)
    sim_all = [c.inclusive["Striker.play"] / trials for c in rounds_out]
    sim_s = statistics.median(sim_all)
    loop_s = median([c.inclusive["LearningLoop.trial"] - f for c, f in zip(rounds_out, floors)])
    breakdown = {key: median([c.exclusive[key] for c in rounds_out]) for key in CATEGORIES}
    breakdown["physics"] = floor_s
    breakdown["stepping_python"] = breakdown.pop("stepping") - floor_s
    ratios = [c.inclusive["Striker.play"] / f for c, f in zip(rounds_out, floors)]
    total_steps = sum(r[2].shape[1] for r in replays)
    ratio = sim_s / floor_s
    return {
        "title": f"Learning-loop trial against the engine's floor ({overrides[0].split('=')[1]})",
        "problem": {"overrides": overrides, "trials": trials, "rounds": rounds, "clock": "process time",
                    "physics_steps_per_trial": total_steps / trials,
                    "floor_replay_ball_difference_m": drift, "native_loops": native.library() is not None,
                    "breakdown_ms_per_trial": {key: 1e3 * value for key, value in breakdown.items()},
                    "loop_trial_ms": 1e3 * loop_s, "loop_trial_over_floor": loop_s / floor_s,
                    "trial_over_floor_per_round": ratios, "interleaved": "per trial"},
        "ours": {"label": "Striker.play (collision check, control, physics, referee, records), per trial",
                 "seconds_median": sim_s, "seconds_min": min(sim_all), "repeats": rounds},
        "baselines": {"floor": {"label": "mujoco.rollout of the same steps (the engine alone)",
                                "seconds_median": floor_s, "repeats": rounds, "speedup_median": floor_s / sim_s,
                                "trial_over_floor": ratio}},
        "targets": [{"text": f"trial ≤ {GOAL:g}× the floor", "baseline": "floor", "met": bool(ratio <= GOAL)}],
    }
