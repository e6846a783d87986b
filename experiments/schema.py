"""Structured configs: the typed schema every YAML file in ``conf/`` is checked against at start-up.

A wrong type (``learner.lam=abc``) or an unknown key (``primitive.foo=1``) fails when Hydra composes the config,
before any work starts. Each experiment YAML is a global-package file that puts the schema of its kind at
``experiment`` (``defaults: [/schema/imitation@experiment]``) and may choose other groups for itself
(``override /learner: toy``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from typing import Any

from hydra.core.config_store import ConfigStore
from omegaconf import MISSING

from rskills.sim.robots import get_robot
from rskills.sim.spec import RobotSpec


class RerunMode(Enum):
    off = "off"
    live = "live"
    file = "file"


@dataclass
class SmoothingConfig:
    """Savitzky–Golay smoothing of demonstrations; ``window: null`` differentiates the raw positions."""

    window: int | None = 201
    order: int = 5


@dataclass
class QPMPConfig:
    n_basis: int = 100
    lazy: bool = True
    neighbourhood: int = 2
    accel_off_fraction: float = 0.0


@dataclass
class DMPConfig:
    n_basis: int = 100
    alpha_y: float = 15.0
    alpha_z: float = 4.0


@dataclass
class ControllerConfig:
    """Tracking controller of eq. 19; ``beta = alpha / 4``."""

    alpha: float = 15.0


@dataclass
class PrimitiveConfig:
    dt: float = 0.001
    smoothing: SmoothingConfig = field(default_factory=SmoothingConfig)
    qpmp: QPMPConfig = field(default_factory=QPMPConfig)
    dmp: DMPConfig = field(default_factory=DMPConfig)
    controller: ControllerConfig = field(default_factory=ControllerConfig)


@dataclass
class RobotConfig:
    """A robot of the library's registry (``rskills.sim.robots.ROBOTS``), by name: its values come from the library.

    ``q_min``, ``q_max`` [rad] and ``qd_max`` [rad/s] (one value per joint), when set, override the library's
    limits for this run; ``dofs``, when set, must be the robot's. :func:`robot_spec` turns this into the
    library's ``RobotSpec`` and checks it (``experiments.run`` does so at start-up).
    """

    name: str = MISSING
    dofs: int | None = None
    q_min: list[float] | None = None
    q_max: list[float] | None = None
    qd_max: list[float] | None = None


def robot_spec(robot) -> RobotSpec:
    """The library's robot for a ``robot`` config (a :class:`RobotConfig` node), with its overrides applied.

    Raises
    ------
    ValueError
        For an unknown robot name, a ``dofs`` that is not the robot's, limits of the wrong length, a ``q_min``
        not below ``q_max``, or a non-positive velocity limit; the message names the robot and the field.
    """
    spec = get_robot(robot.name)
    if robot.dofs is not None and robot.dofs != spec.dofs:
        raise ValueError(f"robot.dofs is {robot.dofs} but robot {spec.name} has {spec.dofs} joints")
    overrides = {k: list(getattr(robot, k)) for k in ("q_min", "q_max", "qd_max") if getattr(robot, k) is not None}
    for key, values in overrides.items():
        if len(values) != spec.dofs:
            raise ValueError(f"robot.{key} has {len(values)} values; robot {spec.name} has {spec.dofs} joints")
    return spec.with_limits(**overrides)


@dataclass
class LearnerConfig:
    """CrKR (Algorithm 1) with sparsification (Algorithm 2). ``lam`` is the thesis's λ."""

    name: str = "crkr"
    lam: float = 0.01
    budget: int = 500
    sparsification: str = "anms"
    variance: str = "thesis"


@dataclass
class TrackerConfig:
    """The ball EKF of Section VIII (docs/reference-values.md §1); the gate and R are chosen per experiment."""

    name: str = "ekf"
    rate_hz: float = 120.0
    process_noise: float = 1e-3
    max_rejections: int = 4
    # Ball–table velocity factors, measured on the simulator (the thesis's code: [0.73, 0.73, -0.92]).
    restitution: list[float] = field(default_factory=lambda: [0.92, 0.92, -0.905])
    bounce_std: float = 0.1  # m/s of extra velocity noise at a bounce (spin, friction); 0 = the thesis's model


@dataclass
class LoggingConfig:
    rerun: RerunMode = RerunMode.off
    progress: bool = True
    chunk_size: int = 1024 * 1024
    compression: str = "lz4"  # MCAP chunk compression: "lz4", "zstd" or "none" (rskills.logs.Recorder)


@dataclass
class ViaConfig:
    time: float = MISSING
    position: float | None = None
    velocity: float | None = None


@dataclass
class DisturbanceConfig:
    start: float = MISSING
    end: float = MISSING
    acceleration: float = MISSING


@dataclass
class ImitationExperiment:
    """A 1-DOF imitation experiment on the thesis's test demonstration (Figs. 3–8).

    Start and goal values left ``null`` are the demonstration's own.
    """

    name: str = MISSING
    kind: str = "imitation"
    description: str = ""
    demo_noise: float = 0.0
    compare_raw: bool = False
    n_basis: int | None = None  # overrides primitive.qpmp.n_basis (Fig. 3 uses 30)
    p0: float | None = None
    v0: float | None = None
    pf: float | None = None
    vf: float | None = None
    tf: float = 1.0
    t_end: float | None = None
    position_limit: float | None = None
    via: ViaConfig | None = None
    sensor_noise: float = 0.0
    disturbance: DisturbanceConfig | None = None


@dataclass
class CrKRToyExperiment:
    """The 1-D CrKR toy of Fig. 2: learn γ(s) = tri(ω s) = asin(sin(ω s)) from a demonstration and exploration.

    The thesis's code gives the target asin(sin(x)), the cost 10 (tri(s) - γ)², λ = 1 and a unit-variance
    kernel of squared length-scale 0.5 (docs/reference-values.md §1). With ω = 2π the figure's axis s ∈ [0, 1] is one
    period of the triangle, x = ω s ∈ [0, 2π], and the kernel's length-scale applies in x.
    """

    name: str = MISSING
    kind: str = "crkr_toy"
    description: str = ""
    frequency: float = 6.283185307179586
    cost_scale: float = 10.0
    signal_variance: float = 1.0
    squared_lengthscale: float = 0.5
    demo_state: float = 0.25
    iterations: int = 5
    grid: int = 201


@dataclass
class SparsificationExperiment:
    """Learning curves and time per iteration of CrKR under sparsification schemes (Section II.E–F)."""

    name: str = MISSING
    kind: str = "sparsification"
    description: str = ""
    tasks: list[str] = field(default_factory=lambda: ["toy1d", "synthetic6d"])
    schemes: list[str] = field(default_factory=lambda: ["full", "first", "nguyen-tuong", "anms"])
    samples: int = 10_000
    demonstrations: int = 5
    full_limit: int = 3000
    evaluate_every: int = 250
    test_states: int = 200
    outputs: int = 4
    cost_width: float = 0.2
    task_seed: int = 0  # the 6-D task's target function and test states; `seed` drives the learning


@dataclass
class TrackingExperiment:
    """Ball tracking (Section VIII): simulated throws seen by 120 FPS motion capture, tracked by the EKF.

    ``throws`` throws from the seeded launch distribution (the first comes from the fixed test set) are flown in
    the simulator with the arm parked; every combination of ``noise_stds`` × ``outlier_rates`` × ``gates`` is
    tracked on the same flights. ``gates``: "chi2" (the tracker's χ² gate), "thesis" (100²) or "none".
    """

    name: str = MISSING
    kind: str = "tracking"
    description: str = ""
    throws: int = 1
    duration: float = 1.8
    horizon: float = 0.5
    noise_stds: list[float] = field(default_factory=lambda: [0.002])
    outlier_rates: list[float] = field(default_factory=lambda: [0.03])
    gates: list[str] = field(default_factory=lambda: ["chi2"])
    dropout_rate: float = 0.0
    record_paths: bool = False  # log every look-ahead path (Fig. 11); off for the study
    predict_every: int = 1  # predict ahead after every n-th frame (the study uses 3 for speed)


@dataclass
class StrikerExperiment:
    """The table-tennis learning loop (Section VII, Fig. 9): CrKR maps the ball's state to the 13-D hitting goal.

    ``demonstrations`` successful scripted strikes start CrKR (``demo_selection`` "spread": the first throws of a
    farthest-point order over ``demo_pool`` drawn throws, :func:`rskills.skill.strike.spread_order`; "random": the
    throws as drawn, :mod:`rskills.skill.demonstrations`); each epoch has ``train_throws`` exploration
    throws (only successful ones are added) and then the fixed test set of ``test_throws`` throws (mean policy).
    ``kernel``: "thesis" (one SE-ARD kernel per output, the thesis code's hyper-parameters) or "launch" (one shared
    kernel, unit variance, length-scales = the launch distribution's ranges). ``t_hit_max`` bounds ``t_hit`` [s]
    from above; the lower bound is ``swing_duration``. ``state_source`` "ekf" decides on the tracker's estimate
    after the ball's first ``decision_time`` s, seen by the motion capture with the ``mocap_*`` settings and
    tracked by the EKF (``tracker`` group, gate ``tracker_gate``): see :mod:`rskills.skill.state`.
    """

    name: str = MISSING
    kind: str = "striker"
    description: str = ""
    epochs: int = 25
    train_throws: int = 50
    test_throws: int = 50
    demonstrations: int = 5
    demo_selection: str = "spread"  # "spread" (farthest-point order over a pool of throws) or "random"
    demo_pool: int = 200  # candidate throws drawn for "spread"
    swing_duration: float = 0.5
    t_hit_max: float = 1.0
    state_source: str = "launch"  # "launch" (exact) or "ekf" (the tracker's estimate at decision_time)
    decision_time: float = 0.075  # [s after the launch] for "ekf"; no swing starts before it
    mocap_noise: float = 0.002  # [m] per axis, for "ekf"
    mocap_outlier_rate: float = 0.03
    mocap_dropout_rate: float = 0.0
    tracker_gate: str = "chi2"  # "chi2", "thesis" or "none" (rskills.skill.state.GATES)
    kernel: str = "thesis"
    record_last_epoch: bool = True  # record the executed trials of the last epoch's test set
    record_trials: int = 0  # also record every n-th trial (by index; 0: none)
    record_every: int = 1  # thin recorded trajectories: every k-th executed control block and planned sample
    resume: bool = True  # continue an interrupted run from its last completed epoch; skip a finished one
    backend: str = "fast"  # trials on the raw-MuJoCo simulator ("fast") or through dm_env ("composer"): same records


@dataclass
class Config:
    experiment: Any = MISSING
    robot: RobotConfig = MISSING
    primitive: PrimitiveConfig = MISSING
    learner: LearnerConfig = MISSING
    tracker: TrackerConfig = MISSING
    logging: LoggingConfig = MISSING
    seed: int = 0
    run_name: str = "default"


def register() -> None:
    """Put the schemas in Hydra's ConfigStore (idempotent)."""
    store = ConfigStore.instance()
    store.store(name="config_schema", node=Config)
    store.store(group="schema", name="imitation", node=ImitationExperiment)
    store.store(group="schema", name="crkr_toy", node=CrKRToyExperiment)
    store.store(group="schema", name="sparsification", node=SparsificationExperiment)
    store.store(group="schema", name="tracking", node=TrackingExperiment)
    store.store(group="schema", name="striker", node=StrikerExperiment)
    for group, node in (("robot", RobotConfig), ("primitive", PrimitiveConfig), ("learner", LearnerConfig),
                        ("tracker", TrackerConfig), ("logging", LoggingConfig)):
        store.store(group=group, name=f"{group}_schema", node=node)
