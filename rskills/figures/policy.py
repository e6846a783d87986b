"""The learned policy drawn in Cartesian space (thesis Section VII: "the learned policy can be visualized by
variating one of the input state dimensions and plotting the resulting policy for the joint positions in cartesian
space by computing the forward kinematics").

The final CrKR policy of a striker run is rebuilt from its log: the config's policy
(:meth:`rskills.skill.policy.Policy.crkr`, on the run's output bounds) fitted on the ``experiment.demonstrations``
first ``/learner/sample`` records and given the others in order, the same calls the run made (and a resumed run
makes), so it is the run's last policy. One
launch-state dimension at a time (:data:`SWEPT`: x, ẋ, ż; ``y`` is fixed by the thrower and ``ẏ`` matters less) is
swept across the thrower's box with the others at its centre. For each state the policy's mean joint goal (clipped
to the output bounds, as a test trial plays it) is put through the arm's forward kinematics: the paddle centre at
the hit, with CrKR's ±2σ carried through the paddle's Jacobian (linearised: σ_p² = Σ_j J_ij² σ_qj²). Beside it, the
ball's centre at the policy's hitting time, predicted by the tracker's flight model with the table bounce
(:func:`rskills.perception.ball_model.predict_path`) from the same launch state.
"""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from rskills.figures.scene import Scene, robot_from_config
from rskills.logs import LogReader, Metrics
from rskills.perception.ball_model import Table, predict_path
from rskills.sim import world
from rskills.sim.scripted import Kinematics
from rskills.sim.simulator import Simulator
from rskills.sim.thrower import LAUNCH_HIGH, LAUNCH_LOW
from rskills.skill.policy import Policy
from rskills.skill.schedule import lam_at
from rskills.skill.state import decision_time_of
from rskills.skill.strike import T_HIT, output_bounds

SWEPT = ((0, "launch x [m]"), (3, "launch ẋ [m/s]"), (5, "launch ż [m/s]"))
"""Launch-state dimensions swept, one panel column each."""
POINTS = 41
"""States per sweep."""
PADDLE_SITE = "paddle_centre"
TABLE = Table(height=world.TABLE_HEIGHT,
              x_limits=(world.TABLE_CENTRE_X - world.TABLE_WIDTH / 2, world.TABLE_CENTRE_X + world.TABLE_WIDTH / 2),
              y_limits=(world.TABLE_END_Y - world.TABLE_LENGTH, world.TABLE_END_Y))
"""The table the ball bounces on, in the world frame (the launch state's)."""


def final_policy(reader: LogReader, config: dict | None = None) -> tuple[Policy, np.ndarray]:
    """The run's last policy (module docstring) and its output bounds (13, 2): its samples, and the λ of its last
    logged epoch (:func:`last_epoch_lam`; a λ schedule, ``experiment.lam_decay``, changes it per epoch).

    ``config`` is the log's resolved config (:meth:`~rskills.logs.LogReader.config`) if the caller has it; it is
    read from the log otherwise.

    Raises
    ------
    ValueError
        If the log is not a striker run's, holds fewer samples than its demonstrations, or refitted its kernels
        (``experiment.lengthscale_every``: the fitted length-scales are not logged).
    """
    config = reader.config() if config is None else config
    exp, learner = config.get("experiment", {}), config.get("learner", {})
    if exp.get("kind") != "striker":
        raise ValueError(f"{reader.path}: not a striker run (experiment.kind is {exp.get('kind')!r})")
    if exp.get("lengthscale_every"):
        raise ValueError(f"{reader.path}: its kernels were refitted during the run (experiment.lengthscale_every), "
                         f"which the log does not hold")
    samples = reader.read("/learner/sample")
    fitted = int(exp["demonstrations"])
    if len(samples) < fitted:
        raise ValueError(f"{reader.path}: {len(samples)} learner samples, fewer than the {fitted} demonstrations")
    robot = robot_from_config(config)
    bounds = output_bounds(exp["swing_duration"], exp["t_hit_max"], decision_time_of(exp), robot)
    kinematics = None
    if exp.get("prior_mean", "zero") != "zero":  # the prior's inverse kinematics
        kinematics = Kinematics(Simulator(robot=robot).model, robot)
    policy = Policy.from_config(exp, learner, bounds, kinematics, decision_time_of(exp))
    lam = last_epoch_lam(config, reader.read("/epoch") if "/epoch" in reader.topics() else [])
    if lam is not None:  # a λ schedule's last λ; set before the samples, which are then factored once
        policy.set_lam(lam)
    policy.fit([s.state for s in samples[:fitted]], [s.goal for s in samples[:fitted]],
               [s.cost for s in samples[:fitted]])
    for s in samples[fitted:]:
        policy.learn(s.state, s.goal, s.cost)
    return policy, bounds


def last_epoch_lam(config: dict, epochs: Sequence[Metrics]) -> float | None:
    """CrKR's λ in a run's last logged epoch: the last of its ``/epoch`` records ``epochs`` (in order) if it holds
    ``lam``; else (a log written before ``lam`` was logged) the λ schedule's last, recomputed from the run's
    resolved ``config`` with :func:`rskills.skill.schedule.lam_at` if it had one (``experiment.lam_decay``), or
    None (the config's ``learner.lam`` holds)."""
    if epochs and "lam" in epochs[-1].values:
        return float(epochs[-1].values["lam"])
    exp = config.get("experiment", {})
    if exp.get("lam_decay") is not None:
        return lam_at(exp["epochs"], exp["epochs"], config["learner"]["lam"], exp["lam_decay"])
    return None


def sweep_states(dim: int, n: int = POINTS) -> np.ndarray:
    """States (n, 6): the launch box's centre with dimension ``dim`` from its low to its high bound."""
    states = np.tile((LAUNCH_LOW + LAUNCH_HIGH) / 2, (n, 1))
    states[:, dim] = np.linspace(LAUNCH_LOW[dim], LAUNCH_HIGH[dim], n)
    return states


def paddle_at_goal(scene: Scene, q: np.ndarray, q_var: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Paddle centre (3,) [m] at joints ``q`` (6,) and its standard deviation (3,) [m] for independent joint
    variances ``q_var`` (6,) [rad²], through the site's positional Jacobian."""
    scene.pose(q)
    jac = scene.site_jacobian(PADDLE_SITE)
    return scene.site(PADDLE_SITE), np.sqrt((jac**2) @ np.asarray(q_var, dtype=float))


def ball_at(state: np.ndarray, t: float) -> np.ndarray:
    """The ball's centre (3,) [m] ``t`` s after launching from ``state`` (6,) (tracker's model, with bounce)."""
    _, states = predict_path(state, t, table=TABLE)
    return states[-1, :3]


def policy_sweep(policy: Policy, bounds: np.ndarray, scene: Scene, dim: int, n: int = POINTS) -> dict[str, np.ndarray]:
    """For the swept states (n, 6): ``value`` (n,), ``paddle`` (n, 3) [m], ``paddle_std`` (n, 3) [m], ``ball``
    (n, 3) [m] and ``t_hit`` (n,) [s]."""
    states = sweep_states(dim, n)
    mean, var = policy.predict(states, return_var=True)
    goals = np.clip(mean, bounds[:, 0], bounds[:, 1])
    paddle, std = zip(*(paddle_at_goal(scene, g[:6], v[:6]) for g, v in zip(goals, var)))
    ball = [ball_at(s, g[T_HIT]) for s, g in zip(states, goals)]
    return {"value": states[:, dim], "paddle": np.array(paddle), "paddle_std": np.array(std),
            "ball": np.array(ball), "t_hit": goals[:, T_HIT]}


def draw(readers: list[LogReader]) -> Figure:
    reader = readers[0]
    config = reader.config()
    policy, bounds = final_policy(reader, config)
    scene = Scene.from_config(config)
    fig, axes = plt.subplots(3, len(SWEPT), figsize=(4.2 * len(SWEPT), 7.5), sharex="col", squeeze=False)
    for col, (dim, label) in enumerate(SWEPT):
        sweep = policy_sweep(policy, bounds, scene, dim)
        v = sweep["value"]
        for row, axis in enumerate("xyz"):
            ax = axes[row, col]
            p, s = sweep["paddle"][:, row], sweep["paddle_std"][:, row]
            ax.fill_between(v, p - 2 * s, p + 2 * s, color="tab:blue", alpha=0.2, lw=0, label="paddle ± 2σ")
            ax.plot(v, p, color="tab:blue", label="paddle at the hit (FK of the policy's q)")
            ax.plot(v, sweep["ball"][:, row], "--", color="tab:orange", label="ball at the policy's t_hit")
            ax.grid(alpha=0.3)
            if col == 0:
                ax.set_ylabel(f"{axis} [m]")
        axes[-1, col].set_xlabel(label + " (others at the box's centre)")
    axes[0, 0].legend(frameon=False, fontsize=7, loc="best")
    fig.suptitle(f"The learned policy in Cartesian space — {reader.experiment} run, "
                 f"λ = {config['learner']['lam']:g}, seed {reader.seed}, final CrKR policy from {policy.samples} "
                 f"samples", fontsize=10)
    fig.tight_layout()
    return fig
