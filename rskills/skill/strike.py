"""The striker's step: a goal γ = (q_hit, q̇_hit, t_hit) (13,) → a QPMP swing → a trial in the simulator → the
referee's outcome; and the scripted striker's demonstrations.

* :class:`Striker` — plan → execute → referee for one throw, on its own simulator; the swing may not start before
  the decision it was planned on.

* :data:`OUTPUT_LOW`, :data:`OUTPUT_HIGH` — bounds of the 13-D output (docs/reference-values.md §1, adapted: the
  joint velocities to the robot's velocity limits and ``t_hit`` to what a swing of
  :data:`scripted.SWING_DURATION` can reach in this simulator, see :func:`output_bounds`).
* :func:`plan_swing` — the swing for a goal: from the scripted striker's backswing pose at rest
  (``q_hit − BACKSWING · q̇_hit``) to the goal, QPMP within the joint and velocity limits, started at
  ``t_hit − duration``; an infeasible plan is a :class:`StrikePlan` with a reason, not an exception.
* :func:`execute` — run one planned trial (an infeasible plan gives a not-executed outcome).
* :func:`demonstrations` — (state, goal, cost) of the scripted striker's hits, the CrKR's initial samples;
  :func:`spread_order` — which throws to demonstrate so that a few demonstrations cover the launch box.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rskills.primitives import QPMP, QPMPInfeasibleError, Trajectory
from rskills.sim.referee import TrialOutcome, not_executed
from rskills.sim.robots import BIOROB
from rskills.sim.scripted import (
    SWING_DURATION,
    Kinematics,
    backswing_start,
    default_planner,
    scripted_swing,
    start_time,
    swing_limits,
)
from rskills.sim.simulator import Simulator
from rskills.sim.spec import RobotSpec
from rskills.sim.thrower import LAUNCH_HIGH, LAUNCH_LOW
from rskills.sim.trial import run_trial

OUTPUT_DIM = 13
"""6 joint positions [rad], 6 joint velocities [rad/s] at the hit, and ``t_hit`` [s] since the launch."""
T_HIT = 12
"""Index of ``t_hit`` in the goal (after the 6 joint positions and the 6 joint velocities)."""
T_HIT_MAX = 1.0
"""Upper bound of ``t_hit`` [s]: this simulator's throws reach the robot at 0.55–0.75 s (the thesis: 1.7 s)."""
def output_bounds(duration: float = SWING_DURATION, t_hit_max: float = T_HIT_MAX, decision_time: float = 0.0,
                  robot: RobotSpec = BIOROB) -> np.ndarray:
    """Bounds (13, 2) of the output: ``robot``'s joint limits, ``±qd_max``,
    ``t_hit ∈ [decision_time + duration, t_hit_max]``.

    The thesis bounds q̇ to ±3 rad/s and ``t_hit`` to [0.3, 1.7] s; here a q̇ beyond the robot's limits (the
    BioRob's 2.617 rad/s) could not be planned, and a ``t_hit`` before ``decision_time + duration`` would start
    the swing before the decision [s after the launch; 0 for the launch state].
    """
    if robot.dofs * 2 + 1 != OUTPUT_DIM:
        raise ValueError(f"the striker's output is {OUTPUT_DIM}-D (6 joints); robot {robot.name} has {robot.dofs}")
    earliest = decision_time + duration
    if not (decision_time >= 0 and earliest < t_hit_max):
        raise ValueError(f"the decision time {decision_time} s (>= 0) plus the swing duration {duration} s must be "
                         f"below t_hit_max {t_hit_max} s")
    low = np.concatenate([robot.lower, -robot.velocity_limit, [earliest]])
    high = np.concatenate([robot.upper, robot.velocity_limit, [t_hit_max]])
    return np.column_stack([low, high])


OUTPUT_LOW, OUTPUT_HIGH = output_bounds().T


def split_goal(goal) -> tuple[np.ndarray, np.ndarray, float]:
    """``(q_hit (6,), q̇_hit (6,), t_hit)`` of a 13-D goal."""
    goal = np.asarray(goal, dtype=float)
    if goal.shape != (OUTPUT_DIM,):
        raise ValueError(f"goal must have shape ({OUTPUT_DIM},), got {goal.shape}")
    return goal[:6].copy(), goal[6:T_HIT].copy(), float(goal[T_HIT])


def make_goal(q_hit, qd_hit, t_hit: float) -> np.ndarray:
    """The 13-D goal of ``q_hit`` (6,), ``q̇_hit`` (6,) and ``t_hit``."""
    return np.concatenate([np.asarray(q_hit, dtype=float), np.asarray(qd_hit, dtype=float), [float(t_hit)]])


@dataclass(frozen=True)
class StrikePlan:
    """A planned swing for a goal.

    Attributes
    ----------
    goal : (13,) array
        The goal asked for.
    swing : Trajectory or None
        From rest at the start pose to ``(q_hit, q̇_hit)``; None if infeasible.
    t_start, t_hit : float
        When the swing starts and ends [s] since the launch (``t_start`` on the physics grid).
    infeasible : str or None
        Why no swing could be planned.
    """

    goal: np.ndarray
    swing: Trajectory | None
    t_start: float
    t_hit: float
    infeasible: str | None = None


def plan_swing(goal, *, duration: float = SWING_DURATION, planner: QPMP | None = None, start=None,
               robot: RobotSpec = BIOROB) -> StrikePlan:
    """Plan the swing reaching ``goal`` = (q_hit (6,), q̇_hit (6,), t_hit) (13,).

    Parameters
    ----------
    goal : (13,) array
        Joint positions [rad] and velocities [rad/s] at the hit, and ``t_hit`` [s] since the launch.
    duration : float
        Swing duration [s]; the swing starts at ``t_hit − duration``, rounded to a physics step.
    planner : QPMP, optional
        Default :func:`default_planner` (build it once and pass it in a loop: it caches its plans).
    start : (6,) array, optional
        A fixed start pose at rest [rad]; default the backswing rule :func:`backswing_start`.
    robot : RobotSpec
        Whose joint and velocity limits bound the goal and the swing (default the BioRob; pass ``sim.robot``).

    Returns
    -------
    StrikePlan
        ``infeasible`` says why when the goal is out of bounds, the swing would start before the launch, or the
        QPMP has no solution within the limits.
    """
    q_hit, qd_hit, t_hit = split_goal(goal)
    goal = make_goal(q_hit, qd_hit, t_hit)
    t_start = start_time(t_hit, duration) if np.isfinite(t_hit) else float("nan")

    def refuse(reason: str) -> StrikePlan:
        return StrikePlan(goal, None, t_start, t_hit, reason)

    if not np.all(np.isfinite(goal)):
        return refuse(f"the goal is not finite: {goal}")
    if t_start < 0:
        return refuse(f"t_hit {t_hit:.3f} s is before the end of a {duration} s swing started at the launch")
    outside = np.flatnonzero((q_hit < robot.lower) | (q_hit > robot.upper))
    if len(outside):
        return refuse(f"q_hit of joint {int(outside[0]) + 1} is outside the joint limits: {q_hit[outside[0]]:.3f}")
    fast = np.flatnonzero(np.abs(qd_hit) > robot.velocity_limit)
    if len(fast):
        return refuse(f"q̇_hit of joint {int(fast[0]) + 1} exceeds the velocity limit: {qd_hit[fast[0]]:.3f}")
    q_start = backswing_start(q_hit, qd_hit, robot) if start is None else np.asarray(start, dtype=float)
    planner = planner if planner is not None else default_planner()
    try:
        swing = planner.generate(q_start, np.zeros(6), q_hit, qd_hit, duration,
                                 limits=swing_limits(robot)).trajectory
    except QPMPInfeasibleError as error:
        return refuse(str(error))
    return StrikePlan(goal, swing, t_start, t_start + swing.duration)


def execute(sim: Simulator, throw, plan: StrikePlan, recorder=None, **options) -> TrialOutcome:
    """Run the trial of ``plan`` against ``throw`` (:func:`rskills.sim.trial.run_trial`; ``options`` passed on).

    An infeasible plan is not executed: its outcome has ``executed=False`` and ``infeasible`` = the plan's reason
    (recorded under ``<topic>/outcome`` like a refused swing when ``recorder`` is given).
    """
    if plan.swing is None:
        t_hit = plan.t_hit if np.isfinite(plan.t_hit) else 0.0
        outcome = not_executed(t_hit, plan.infeasible or "no swing")
        if recorder is not None:
            recorder.trial(options.get("time", 0.0) + max(t_hit, 0.0), options.get("index", 0),
                           topic=f"{options.get('topic', '/trial')}/outcome", **outcome.record())
        return outcome
    return run_trial(sim, throw, plan.swing, plan.t_start, recorder, **options)


def spread_order(throws, low=LAUNCH_LOW, high=LAUNCH_HIGH) -> np.ndarray:
    """Indices of ``throws`` in farthest-point order over the launch box: the throw nearest the box's centre first,
    then each next throw the farthest from all chosen so far.

    Demonstrating the first few throws of this order spreads a handful of demonstrations over the launch
    distribution (its corners and the centre) instead of wherever a random draw falls.

    Parameters
    ----------
    throws : sequence of (position (3,), velocity (3,))
        Candidate throws [m], [m/s].
    low, high : (6,) arrays
        The launch box; distances are measured in box-normalised coordinates (fixed coordinates ignored).

    Returns
    -------
    (n,) int array
        A permutation of ``range(len(throws))``.
    """
    low, high = np.asarray(low, dtype=float), np.asarray(high, dtype=float)
    states = np.array([launch_state(throw) for throw in throws]).reshape(-1, 6)
    if len(states) == 0:
        return np.empty(0, dtype=int)
    varying = high > low
    z = (states[:, varying] - (low[varying] + high[varying]) / 2) / (high[varying] - low[varying])
    order = [int(np.argmin(np.sum(z**2, axis=1)))]
    distance = np.full(len(z), np.inf)  # squared distance to the nearest chosen throw; -inf once chosen
    for _ in range(len(z) - 1):
        distance = np.minimum(distance, np.sum((z - z[order[-1]]) ** 2, axis=1))
        distance[order[-1]] = -np.inf
        order.append(int(np.argmax(distance)))
    return np.array(order)


def launch_state(throw) -> np.ndarray:
    """The CrKR state of a throw: its exact launch position and velocity, (6,)."""
    position, velocity = throw
    return np.concatenate([np.asarray(position, dtype=float), np.asarray(velocity, dtype=float)])


def demonstrate(sim: Simulator, throw, *, duration: float = SWING_DURATION, kinematics: Kinematics | None = None,
                planner: QPMP | None = None) -> tuple[np.ndarray, np.ndarray, TrialOutcome]:
    """The scripted striker's strike of ``throw``: launch state (6,), goal ``(q_goal, q̇_goal, t_hit)`` (13,)
    (which :func:`plan_swing` replans to the same swing) and the trial's outcome.

    ``duration``, ``kinematics``, ``planner`` as in :func:`rskills.sim.scripted.scripted_swing`.
    """
    scripted = scripted_swing(sim, throw, duration=duration, qpmp=planner, kinematics=kinematics)
    outcome = run_trial(sim, throw, scripted.swing, scripted.t_start)
    return launch_state(throw), make_goal(scripted.q_goal, scripted.qd_goal, scripted.t_hit), outcome


def demonstrations(sim: Simulator, throws, *, duration: float = SWING_DURATION, kinematics: Kinematics | None = None,
                   planner: QPMP | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The scripted striker's strikes of ``throws`` (sequence of (position (3,), velocity (3,))) as CrKR samples.

    Returns
    -------
    states : (n, 6) array
        Exact launch states.
    goals : (n, 13) array
        ``(q_goal, q̇_goal, t_hit)`` of each scripted swing.
    costs : (n,) array
        The trial's cost (eq. 8), whether or not it succeeded (:func:`demonstrate` gives the outcome).
    """
    kinematics = kinematics if kinematics is not None else Kinematics(sim.model, sim.robot)
    planner = planner if planner is not None else default_planner()
    rows = [demonstrate(sim, throw, duration=duration, kinematics=kinematics, planner=planner) for throw in throws]
    return (np.array([r[0] for r in rows]).reshape(-1, 6), np.array([r[1] for r in rows]).reshape(-1, OUTPUT_DIM),
            np.array([r[2].cost for r in rows], dtype=float))


class Striker:
    """Plan → execute → referee on one simulator (module docstring).

    Parameters
    ----------
    robot : RobotSpec
        The simulated robot (six joints: the 13-D goal).
    duration : float
        Swing duration [s].
    planner : QPMP, optional
        Default :func:`default_planner` (it caches its plans: one per striker).
    sim : Simulator, optional
        Default a new ``Simulator(robot=robot)`` (the fast path); a composer environment's works the same.
    """

    def __init__(self, robot: RobotSpec = BIOROB, duration: float = SWING_DURATION, planner: QPMP | None = None,
                 sim: Simulator | None = None) -> None:
        self.robot, self.duration = robot, float(duration)
        self.sim = sim if sim is not None else Simulator(robot=robot)
        self.kinematics = Kinematics(self.sim.model, robot)
        self.planner = planner if planner is not None else default_planner()

    def plan(self, goal, decision_time: float = 0.0) -> StrikePlan:
        """The swing for ``goal`` (13,) (:func:`plan_swing`), infeasible if it would start before ``decision_time``
        [s since the launch] or the goal is unknown (NaN: no state to decide on)."""
        goal = np.asarray(goal, dtype=float)
        if np.all(np.isnan(goal)):
            return StrikePlan(goal, None, np.nan, np.nan, f"no ball estimate at the decision ({decision_time:.4f} s)")
        plan = plan_swing(goal, duration=self.duration, planner=self.planner, robot=self.robot)
        if plan.swing is not None and plan.t_start < decision_time:
            plan = StrikePlan(plan.goal, None, plan.t_start, plan.t_hit, f"the swing would start at "
                              f"{plan.t_start:.4f} s, before the decision at {decision_time:.4f} s")
        return plan

    def play(self, throw, plan: StrikePlan, recorder=None, **options) -> TrialOutcome:
        """Execute ``plan`` against ``throw`` and referee it (:func:`execute`; ``options`` as there)."""
        return execute(self.sim, throw, plan, recorder, **options)

    def demonstrate(self, throw) -> tuple[np.ndarray, np.ndarray, TrialOutcome]:
        """The scripted striker's strike of ``throw`` (:func:`demonstrate`). Raises ValueError if it cannot reach
        the ball in time."""
        return demonstrate(self.sim, throw, duration=self.duration, kinematics=self.kinematics, planner=self.planner)
