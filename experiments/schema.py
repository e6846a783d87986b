"""Structured configs: the typed schema every YAML file in ``conf/`` is checked against at start-up.

A wrong type (``learner.lam=abc``), an unknown key (``primitive.foo=1``) or a choice that does not exist
(``logging.compression=foo``: every choice is an Enum) fails when Hydra composes the config. What types cannot
say is in each field's metadata: the range of every size and rate (:func:`ranged`, a :class:`Range`), checked
with each schema's cross-field rules by :func:`experiments.validate.validate` before anything is written. Each
experiment YAML is a global-package file that puts the schema of its kind at ``experiment``
(``defaults: [/schema/imitation@experiment]``) and may choose other groups for itself (``override /learner: toy``).
A schema whose runner builds a settings dataclass of the library from its node (:func:`experiments.settings.build`:
the studies', the tracker's, the primitives') takes its defaults from that dataclass.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum, StrEnum
from typing import Any

from hydra.core.config_store import ConfigStore
from omegaconf import MISSING

from rskills.learning.crkr import VARIANCES
from rskills.learning.sparsification import SCHEMES
from rskills.logs.recorder import COMPRESSIONS
from rskills.logs.viewer import DEFAULT_ADDRESS
from rskills.sim.robots import RobotSpec, get_robot
from rskills.skill.demonstrations import SELECTIONS
from rskills.skill.exploration import SparsificationStudy, ToyStudy
from rskills.skill.features import FEATURES
from rskills.skill.imitation import (
    ControllerSettings,
    DMPSettings,
    ImitationStudy,
    PrimitiveSettings,
    QPMPSettings,
    SmoothingSettings,
)
from rskills.skill.loop import EVALUATIONS, LEARN_FROM
from rskills.skill.policy import KERNELS, SPARSIFICATIONS
from rskills.skill.prior import PRIORS
from rskills.skill.state import GATES, TrackerSettings
from rskills.skill.tracking import TrackingStudy


def choices(name: str, values) -> type[StrEnum]:
    """An Enum whose members' names are their values (``"nguyen-tuong"`` included), so that a member equals, hashes
    and prints as the string a runner compares it with."""
    return StrEnum(name, [(value, value) for value in values])


Compression = choices("Compression", COMPRESSIONS)
"""``logging.compression``: MCAP chunk compression (``rskills.logs.Recorder``)."""
Variance = choices("Variance", VARIANCES)
"""``learner.variance``: CrKR's variance (``rskills.learning.CrKR``)."""
Sparsification = choices("Sparsification", SPARSIFICATIONS)
"""``learner.sparsification``: the subset CrKR regresses on, or none (``rskills.learning.SparseCrKR``)."""
StudyScheme = choices("StudyScheme", ("full", *SCHEMES))
"""``experiment.schemes`` of the sparsification study: full CrKR or a subset scheme."""
StudyTask = choices("StudyTask", ("toy1d", "synthetic6d"))
"""``experiment.tasks`` of the sparsification study (``rskills.learning.tasks``)."""
Gate = choices("Gate", GATES)
"""The EKF's validation gate by name (``rskills.skill.state.GATES``)."""
StateSource = choices("StateSource", ("launch", "ekf"))
"""``experiment.state_source`` of the striker (``experiments.striker.SOURCES``)."""
Kernel = choices("Kernel", KERNELS)
"""``experiment.kernel`` of the striker (``rskills.skill.policy.KERNELS``)."""
Features = choices("Features", FEATURES)
"""``experiment.features`` of the striker: what CrKR regresses on (``rskills.skill.features.FEATURES``)."""
PriorMean = choices("PriorMean", PRIORS)
"""``experiment.prior_mean`` of the striker: CrKR's prior mean (``rskills.skill.prior.PRIORS``)."""
DemoSelection = choices("DemoSelection", SELECTIONS)
"""``experiment.demo_selection`` of the striker (``rskills.skill.demonstrations.SELECTIONS``)."""
Evaluation = choices("Evaluation", EVALUATIONS)
"""``experiment.evaluation`` of the striker: the set played after every epoch (``rskills.skill.loop.EVALUATIONS``)."""
LearnFrom = choices("LearnFrom", LEARN_FROM)
"""``experiment.learn_from`` of the striker (``rskills.skill.loop.LEARN_FROM``)."""
Backend = choices("Backend", ("fast", "composer"))
"""``experiment.backend`` of the striker: its trials on the raw-MuJoCo path or through dm_env (same records)."""
LearnerName = choices("LearnerName", ("crkr",))
TrackerName = choices("TrackerName", ("ekf",))


@dataclass(frozen=True)
class Range:
    """The interval a number (or every number of a list) must lie in, and a list's length.

    ``low``/``high`` are inclusive unless ``low_open``/``high_open``; a number must also be finite. ``None`` (an
    optional field left unset) is always allowed. ``why`` ends the error message.
    """

    low: float = -math.inf
    high: float = math.inf
    low_open: bool = False
    high_open: bool = False
    why: str = ""
    length: int | None = None
    min_length: int = 0

    def rule(self) -> str:
        """The rule in words, e.g. ``must be in [0, 1)``."""
        if math.isinf(self.low) and math.isinf(self.high):
            text = "must be a finite number"
        elif math.isinf(self.high):
            text = f"must be {'>' if self.low_open else '>='} {self.low:g}"
        elif math.isinf(self.low):
            text = f"must be {'<' if self.high_open else '<='} {self.high:g}"
        else:
            text = (f"must be in {'(' if self.low_open else '['}{self.low:g}, {self.high:g}"
                    f"{')' if self.high_open else ']'}")
        return text + (f" ({self.why})" if self.why else "")

    def problem(self, value: Any) -> str | None:
        """What is wrong with ``value`` (None if nothing)."""
        if isinstance(value, list):
            if self.length is not None and len(value) != self.length:
                return f"must have {self.length} values, got {len(value)}" + (f" ({self.why})" if self.why else "")
            if len(value) < self.min_length:
                return f"must have at least {self.min_length} value{'s' * (self.min_length > 1)}"
            bad = [v for v in value if self.problem(v) is not None]
            return None if not bad else f"{self.rule()}, every value; {bad[0]!r} is not"
        if value is None or isinstance(value, bool) or not isinstance(value, int | float):
            return None
        inside = (self.low < value if self.low_open else self.low <= value) and \
            (value < self.high if self.high_open else value <= self.high)
        return None if math.isfinite(value) and inside else self.rule()


def ranged(default: Any = MISSING, *, ge: float | None = None, gt: float | None = None, le: float | None = None,
           lt: float | None = None, why: str = "", length: int | None = None, min_length: int = 0) -> Any:
    """A dataclass field with ``default`` (a list gets a factory) and its :class:`Range` in the metadata."""
    if (ge is not None and gt is not None) or (le is not None and lt is not None):
        raise ValueError("give at most one lower (ge, gt) and one upper (le, lt) bound")
    low = ge if ge is not None else gt if gt is not None else -math.inf
    high = le if le is not None else lt if lt is not None else math.inf
    metadata = {"range": Range(low, high, gt is not None, lt is not None, why, length, min_length)}
    if isinstance(default, list):
        return field(default_factory=lambda: list(default), metadata=metadata)
    return field(default=default, metadata=metadata)


def range_of(schema: type, name: str) -> Range | None:
    """The :class:`Range` of field ``name`` of the dataclass ``schema`` (None if it has none)."""
    return schema.__dataclass_fields__[name].metadata.get("range")


class RerunMode(Enum):
    """``logging.rerun``: no Rerun, a live viewer at ``logging.rerun_addr``, or a ``log.rrd`` file."""

    off = "off"
    live = "live"
    file = "file"


@dataclass
class SmoothingConfig:
    """Savitzky–Golay smoothing of demonstrations; ``window: null`` differentiates the raw positions."""

    window: int | None = ranged(SmoothingSettings.window, ge=3, why="samples, odd and above the order")
    order: int = ranged(SmoothingSettings.order, ge=0)


@dataclass
class QPMPConfig:
    n_basis: int = ranged(QPMPSettings.n_basis, ge=2, why="a basis needs two Gaussians")
    lazy: bool = QPMPSettings.lazy
    neighbourhood: int = ranged(QPMPSettings.neighbourhood, ge=0, why="samples added beside a violated one")
    accel_off_fraction: float = ranged(QPMPSettings.accel_off_fraction, ge=0.0, lt=1.0,
                                       why="final fraction of the movement")


@dataclass
class DMPConfig:
    n_basis: int = ranged(DMPSettings.n_basis, ge=2, why="a basis needs two Gaussians")
    alpha_y: float = ranged(DMPSettings.alpha_y, gt=0.0)
    alpha_z: float = ranged(DMPSettings.alpha_z, gt=0.0)


@dataclass
class ControllerConfig:
    """Tracking controller of eq. 19; ``beta = alpha / 4``."""

    alpha: float = ranged(ControllerSettings.alpha, gt=0.0, why="the controller's gain, 1/s")


@dataclass
class PrimitiveConfig:
    dt: float = ranged(PrimitiveSettings.dt, gt=0.0, le=0.1, why="s, the sample step")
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

    name: str = MISSING  # a str, not an Enum: the registry is open (checked by robot_spec at start-up)
    dofs: int | None = ranged(None, ge=1)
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

    name: LearnerName = LearnerName.crkr
    lam: float = ranged(0.01, gt=0.0, why="λ = 0 drops the costs from CrKR")
    budget: int = ranged(500, ge=1, why="samples regressed on")
    sparsification: Sparsification = Sparsification.anms
    variance: Variance = Variance.thesis


@dataclass
class TrackerConfig:
    """The ball EKF of Section VIII (docs/reference-values.md §1); the gate and R are chosen per experiment."""

    name: TrackerName = TrackerName.ekf
    rate_hz: float = ranged(TrackerSettings.rate_hz, gt=0.0, why="Hz, the model's step rate")
    # The defaults are the library's (rskills.skill.state.TrackerSettings), as conf/tracker/ekf.yaml sets them.
    process_noise: float = ranged(TrackerSettings.process_noise, ge=0.0, why="m and m/s per step")
    max_rejections: int = ranged(TrackerSettings.max_rejections, ge=0)
    # Ball–table velocity factors, measured on the simulator (the thesis's code: [0.73, 0.73, -0.92]).
    restitution: list[float] = ranged(list(TrackerSettings.restitution), ge=-1.0, le=1.0, length=3,
                                      why="ball-table velocity factors x, y, z")
    # extra velocity noise at a bounce; 0 = the thesis's model
    bounce_std: float = ranged(TrackerSettings.bounce_std, ge=0.0, why="m/s")
    # The bounce's spin (Magnus lift per m/s at the contact) and duration, fitted with the restitution on the
    # simulator (rskills.sim.calibration.fit_table_bounce); 0 and 0 = the thesis's instantaneous, spinless bounce.
    spin_lift: float = ranged(TrackerSettings.spin_lift, why="1/m")
    contact_time: float = ranged(TrackerSettings.contact_time, ge=0.0, why="s")


@dataclass
class LoggingConfig:
    """What a run writes besides its MCAP log, and how.

    ``rerun_addr`` is where the live viewer (``rerun: live``, started from the venv's ``rerun``) listens, as
    ``host:port``; the default is this machine only (127.0.0.1).
    """

    rerun: RerunMode = RerunMode.off
    rerun_addr: str = DEFAULT_ADDRESS
    progress: bool = True
    chunk_size: int = ranged(1024 * 1024, ge=1024, why="bytes of an MCAP chunk")
    compression: Compression = Compression.lz4  # MCAP chunk compression (rskills.logs.Recorder)


@dataclass
class ViaConfig:
    time: float = ranged(MISSING, gt=0.0, why="s, inside the movement")
    position: float | None = ranged(None)
    velocity: float | None = ranged(None)


@dataclass
class DisturbanceConfig:
    start: float = ranged(MISSING, ge=0.0, why="s")
    end: float = ranged(MISSING, gt=0.0, why="s")
    acceleration: float = ranged(MISSING, why="rad/s²")


@dataclass
class ImitationExperiment:
    """A 1-DOF imitation experiment on the thesis's test demonstration (Figs. 3–8).

    Start and goal values left ``null`` are the demonstration's own.
    """

    name: str = MISSING
    kind: str = "imitation"
    description: str = ""
    demo_noise: float = ranged(ImitationStudy.demo_noise, ge=0.0, why="rad")
    compare_raw: bool = ImitationStudy.compare_raw
    n_basis: int | None = ranged(None, ge=2, why="overrides primitive.qpmp.n_basis (Fig. 3 uses 30)")
    p0: float | None = ranged(None)
    v0: float | None = ranged(None)
    pf: float | None = ranged(None)
    vf: float | None = ranged(None)
    tf: float = ranged(ImitationStudy.tf, gt=0.0, why="s, the new duration")
    t_end: float | None = ranged(None, gt=0.0, why="s")
    position_limit: float | None = ranged(None, gt=0.0, why="rad, symmetric")
    via: ViaConfig | None = None
    sensor_noise: float = ranged(ImitationStudy.sensor_noise, ge=0.0, why="relative")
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
    frequency: float = ranged(ToyStudy.frequency, gt=0.0, why="ω, rad per unit of s")
    cost_scale: float = ranged(ToyStudy.cost_scale, gt=0.0)
    signal_variance: float = ranged(ToyStudy.signal_variance, gt=0.0)
    squared_lengthscale: float = ranged(ToyStudy.squared_lengthscale, gt=0.0)
    demo_state: float = ranged(ToyStudy.demo_state, ge=0.0, le=1.0, why="s of the demonstration")
    iterations: int = ranged(ToyStudy.iterations, ge=0)
    grid: int = ranged(ToyStudy.grid, ge=2, why="points the posterior is drawn at")


@dataclass
class SparsificationExperiment:
    """Learning curves and time per iteration of CrKR under sparsification schemes (Section II.E–F)."""

    name: str = MISSING
    kind: str = "sparsification"
    description: str = ""
    tasks: list[StudyTask] = ranged([StudyTask(t) for t in SparsificationStudy.tasks], min_length=1)
    schemes: list[StudyScheme] = ranged([StudyScheme(s) for s in SparsificationStudy.schemes], min_length=1)
    samples: int = ranged(SparsificationStudy.samples, ge=2)
    demonstrations: int = ranged(SparsificationStudy.demonstrations, ge=1)
    full_limit: int = ranged(SparsificationStudy.full_limit, ge=2, why="samples at which full CrKR stops")
    evaluate_every: int = ranged(SparsificationStudy.evaluate_every, ge=1)
    test_states: int = ranged(SparsificationStudy.test_states, ge=1)
    outputs: int = ranged(SparsificationStudy.outputs, ge=1)
    cost_width: float = ranged(SparsificationStudy.cost_width, gt=0.0)
    # the 6-D task's target function and test states; `seed` drives the learning
    task_seed: int = ranged(SparsificationStudy.task_seed, ge=0)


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
    throws: int = ranged(TrackingStudy.throws, ge=1)
    duration: float = ranged(TrackingStudy.duration, gt=0.0, why="s of flight")
    horizon: float = ranged(TrackingStudy.horizon, gt=0.0, why="s predicted ahead")
    noise_stds: list[float] = ranged(list(TrackingStudy.noise_stds), gt=0.0, min_length=1, why="m, the EKF inverts R")
    outlier_rates: list[float] = ranged(list(TrackingStudy.outlier_rates), ge=0.0, lt=1.0, min_length=1)
    gates: list[Gate] = ranged([Gate(g) for g in TrackingStudy.gates], min_length=1)
    dropout_rate: float = ranged(TrackingStudy.dropout_rate, ge=0.0, lt=1.0)
    record_paths: bool = TrackingStudy.record_paths  # log every look-ahead path (Fig. 11); off for the study
    # predict ahead after every n-th frame (the study uses 3 for speed)
    predict_every: int = ranged(TrackingStudy.predict_every, ge=1)


@dataclass
class StrikerExperiment:
    """The table-tennis learning loop (Section VII, Fig. 9): CrKR maps the ball's state to the 13-D hitting goal.

    ``demonstrations`` successful scripted strikes start CrKR (``demo_selection`` "spread": the first throws of a
    farthest-point order over ``demo_pool`` drawn throws, :func:`rskills.skill.strike.spread_order`; "random": the
    throws as drawn); each epoch has ``train_throws`` exploration throws (``learn_from``: only successful ones are
    added, or every executed one with its cost, a failure's at least ``failure_cost``) and then the first
    ``test_throws`` of the fixed ``evaluation`` set (mean policy): the thesis's test set, or the validation set on
    which methods and parameters are chosen. After the last epoch the final policy plays the first ``final_throws``
    of the final set once; a validation run never does (:data:`rskills.sim.thrower.THROW_SETS`). ``arrival_window``
    > 0 keeps ``t_hit`` within that many seconds of the ball's predicted arrival at the hitting plane
    (:mod:`rskills.skill.arrival`). ``landing_weight`` > 0 adds that many times a landing term (its width
    ``landing_width``) to a success's cost (:mod:`rskills.skill.landing`). ``lam_decay`` schedules λ from
    ``learner.lam`` in the first training epoch to ``learner.lam`` × it in the last, geometrically
    (:func:`rskills.skill.schedule.lam_at`). ``lengthscale_every`` > 0 refits the kernels' length-scales by marginal
    likelihood (eq. 6–7) every that many epochs on at most ``lengthscale_samples`` samples. None of the three is on in
    any experiment: each was measured on validation and not adopted (README, "The protocol"). ``kernel``: "thesis"
    (one SE-ARD kernel per output, the thesis code's hyper-parameters) or "launch" (one shared kernel, unit
    variance, length-scales = the launch distribution's ranges). ``features`` "state": CrKR regresses on the decided
    state ``[p, v]`` (the thesis); "arrival": on the ball model's prediction of where, when and how fast the ball
    reaches the hitting plane, the kernels rescaled to it (:mod:`rskills.skill.features`). ``prior_mean`` "zero":
    CrKR's mean falls to zero away from its samples (the thesis); "arrival": CrKR learns the residual from the
    scripted striker's goal for the predicted arrival (:mod:`rskills.skill.prior`). ``t_hit_max`` bounds ``t_hit``
    [s] from above; the lower bound is ``swing_duration``. ``state_source`` "ekf" decides on the tracker's estimate
    after the ball's first ``decision_time`` s, seen by the motion capture with the ``mocap_*`` settings and tracked
    by the EKF (``tracker`` group, gate ``tracker_gate``): see :mod:`rskills.skill.state`.
    """

    name: str = MISSING
    kind: str = "striker"
    description: str = ""
    epochs: int = ranged(25, ge=0, why="epoch 0 tests the demonstrations' policy")
    train_throws: int = ranged(50, ge=0)
    test_throws: int = ranged(50, ge=1, why="every epoch, 0 included, plays the evaluation set")
    evaluation: Evaluation = Evaluation.test  # the set played after every epoch: test, or validation for choices
    final_throws: int = ranged(0, ge=0, le=200, why="the final set's 200 throws at most; 0: none")
    learn_from: LearnFrom = LearnFrom.successes  # the training trials CrKR learns from
    failure_cost: float = ranged(1.0, ge=0.0, le=1.0, why="eq. 8's range")
    arrival_window: float = ranged(0.0, ge=0.0, why="s around the predicted arrival t_hit is kept in; 0: none")
    # a success's cost: eq. 8's plus landing_weight x the landing term (rskills.skill.landing); 0: eq. 8's alone
    landing_weight: float = ranged(0.0, ge=0.0, why="0: eq. 8's cost alone")
    landing_width: float = ranged(0.4, gt=0.0, why="m, the landing term's width")
    # CrKR's lambda in the last training epoch = learner.lam x lam_decay, geometric from learner.lam in the first
    lam_decay: float | None = ranged(None, gt=0.0, why="a factor on learner.lam; unset keeps it in every epoch")
    lengthscale_every: int = ranged(0, ge=0, why="epochs between marginal-likelihood length-scale fits; 0: never")
    lengthscale_samples: int = ranged(200, ge=2, why="regressed-on samples a length-scale fit uses at most")
    demonstrations: int = ranged(5, ge=1)
    demo_selection: DemoSelection = DemoSelection.spread  # farthest-point order over a pool, or as drawn
    demo_pool: int = ranged(200, ge=1)  # candidate throws drawn for "spread"
    swing_duration: float = ranged(0.5, gt=0.0, why="s")
    t_hit_max: float = ranged(1.0, gt=0.0, why="s")
    state_source: StateSource = StateSource.launch  # exact launch state, or the tracker's at decision_time
    decision_time: float = ranged(0.075, ge=0.0, why="s after the launch")  # for "ekf"; no swing starts before it
    mocap_noise: float = ranged(0.002, gt=0.0, why="m per axis, the EKF inverts R")
    mocap_outlier_rate: float = ranged(0.03, ge=0.0, lt=1.0)
    mocap_dropout_rate: float = ranged(0.0, ge=0.0, lt=1.0)
    tracker_gate: Gate = Gate.chi2
    kernel: Kernel = Kernel.thesis
    features: Features = Features.state  # CrKR's inputs: the state [p, v], or its predicted arrival at the hit
    prior_mean: PriorMean = PriorMean.zero  # CrKR's prior mean: zero, or the scripted goal for the predicted arrival
    record_last_epoch: bool = True  # record the executed trials of the last epoch's test set
    record_trials: int = ranged(0, ge=0, why="record every n-th trial; 0: none")
    record_every: int = ranged(1, ge=1, why="keep every k-th sample of a recorded trajectory")
    resume: bool = True  # continue an interrupted run from its last completed epoch; skip a finished one
    backend: Backend = Backend.fast  # trials on the raw-MuJoCo simulator or through dm_env ("composer"): same records


@dataclass
class Config:
    experiment: Any = MISSING
    robot: RobotConfig = MISSING
    primitive: PrimitiveConfig = MISSING
    learner: LearnerConfig = MISSING
    tracker: TrackerConfig = MISSING
    logging: LoggingConfig = MISSING
    seed: int = ranged(0, ge=0, why="numpy seeds are non-negative")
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
