"""Start-up validation: every field of a composed config against its schema's range, then each schema's cross-field
rules, before anything is written.

Hydra has already checked types, unknown keys and Enum choices when it composed the config. :func:`validate` checks
the rest: every number against the :class:`~experiments.schema.Range` in its field's metadata (every field of every
schema, whether the experiment uses it or not), then one validator per schema for the rules that join fields (the
striker's decision time within the flight, a via-point inside the movement, ...), and last the robot and whether the
experiment's kind can use it. A failure is a :class:`ConfigError` naming the key, the value and the rule.

:class:`ValidateAtStart` is the Hydra callback (``conf/config.yaml``, ``hydra.callbacks``) that runs :func:`validate`
before Hydra creates the run directory, and for a sweep on every job's config before the first job starts. On a
:class:`ConfigError` it prints the one line (the traceback too with ``HYDRA_FULL_ERROR=1``) and exits with code 1:
by ``SystemExit``, since Hydra turns a callback's ordinary exception into a warning and runs the job anyway.
"""

from __future__ import annotations

import dataclasses
import os
import sys
import traceback
from collections.abc import Callable
from enum import Enum
from typing import Any, NoReturn

from hydra import compose
from hydra._internal.core_plugins.basic_sweeper import BasicSweeper
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.errors import CompactHydraException
from hydra.experimental.callback import Callback
from omegaconf import DictConfig, ListConfig, OmegaConf

from experiments import schema
from rskills.logs import viewer
from rskills.sim import robots
from rskills.sim.robots import RobotSpec
from rskills.sim.thrower import THROW_SETS
from rskills.sim.world import CAMERA_RATE
from rskills.skill.state import DECISION_SLACK, EARLIEST_DECISION, MIN_FRAMES

KINDS: dict[str, type] = {
    "imitation": schema.ImitationExperiment,
    "crkr_toy": schema.CrKRToyExperiment,
    "sparsification": schema.SparsificationExperiment,
    "tracking": schema.TrackingExperiment,
    "striker": schema.StrikerExperiment,
}
"""Each experiment kind's schema (``experiment.kind`` must be its schema's)."""
SIMULATED_KINDS = frozenset({"tracking", "striker"})
"""Kinds whose runner simulates the arm: they build ``Simulator(robot=...)`` from the config's robot, which must
have a simulated body and six joints (the simulator's arms, and the striker's 13-D output)."""
ONE_JOINT_KINDS = frozenset({"imitation"})
"""Kinds that plan a single joint."""


class ConfigError(CompactHydraException, ValueError):
    """A config value that breaks a rule; its message is one line: ``key=value: rule``.

    Attributes
    ----------
    key : str
        The dotted key (``experiment.epochs``).
    value
        The value found there.
    rule : str
        The rule it breaks.
    """

    def __init__(self, key: str, value: Any, rule: str) -> None:
        self.key, self.value, self.rule = key, value, rule
        super().__init__(f"bad config: {key}={shown(value)}: {rule}")

    def __reduce__(self):  # picklable (a launcher's worker sends its errors back)
        return type(self), (self.key, self.value, self.rule)


def shown(value: Any) -> str:
    """A config value as a user would type it (``chi2``, ``[0.002, 0.0]``, ``-1``)."""
    if isinstance(value, DictConfig | ListConfig):
        value = OmegaConf.to_container(value, resolve=True, enum_to_str=True)
    if isinstance(value, Enum):
        return str(value.value)
    if isinstance(value, list):
        return "[" + ",".join(shown(v) for v in value) + "]"
    return "null" if value is None else str(value)


# ---------------------------------------------------------------------------------------------------- fields

def check_fields(node: DictConfig, prefix: str) -> None:
    """Every field of the structured config ``node`` (at dotted key ``prefix``) against its Range, recursively."""
    config_type = OmegaConf.get_type(node)
    if not dataclasses.is_dataclass(config_type):
        return
    for spec in dataclasses.fields(config_type):
        key = f"{prefix}.{spec.name}" if prefix else spec.name
        if OmegaConf.is_missing(node, spec.name):
            raise ConfigError(key, "???", "must be set")
        value = node[spec.name]
        if isinstance(value, DictConfig):
            check_fields(value, key)
            continue
        rule = spec.metadata.get("range")
        plain = OmegaConf.to_container(value, resolve=True) if isinstance(value, ListConfig) else value
        problem = rule.problem(plain) if rule is not None else None
        if problem is not None:
            raise ConfigError(key, value, problem)


# ------------------------------------------------------------------------------------ cross-field, per schema

def check_primitive(primitive: DictConfig) -> None:
    smoothing = primitive.smoothing
    if smoothing.window is not None and (smoothing.window % 2 == 0 or smoothing.window <= smoothing.order):
        raise ConfigError("primitive.smoothing.window", smoothing.window,
                          f"must be odd and above primitive.smoothing.order={smoothing.order} (Savitzky-Golay)")


def check_logging(logging: DictConfig) -> None:
    try:
        viewer.parse_address(logging.rerun_addr)
    except ValueError as error:
        raise ConfigError("logging.rerun_addr", logging.rerun_addr, str(error)) from None


def check_imitation(cfg: DictConfig) -> None:
    exp = cfg.experiment
    samples = round(1.0 / cfg.primitive.dt)  # the test demonstration covers [0, 1) s
    window = cfg.primitive.smoothing.window
    if window is not None and window > samples:
        raise ConfigError("primitive.smoothing.window", window,
                          f"must be at most the demonstration's {samples} samples (primitive.dt={cfg.primitive.dt})")
    if exp.via is not None:
        if not exp.via.time < exp.tf:
            raise ConfigError("experiment.via.time", exp.via.time,
                              f"must be inside the movement (0, experiment.tf={exp.tf}) s")
        if exp.via.position is None and exp.via.velocity is None:
            raise ConfigError("experiment.via", exp.via, "needs a position, a velocity or both")
    if exp.t_end is not None and exp.t_end < exp.tf:
        raise ConfigError("experiment.t_end", exp.t_end, f"must be at least experiment.tf={exp.tf} s")
    if exp.disturbance is not None and not exp.disturbance.end > exp.disturbance.start:
        raise ConfigError("experiment.disturbance.end", exp.disturbance.end,
                          f"must be after experiment.disturbance.start={exp.disturbance.start} s")


def check_sparsification(cfg: DictConfig) -> None:
    exp = cfg.experiment
    if exp.samples <= exp.demonstrations:
        raise ConfigError("experiment.samples", exp.samples,
                          f"must exceed experiment.demonstrations={exp.demonstrations} (the samples include them)")
    if "full" in exp.schemes and exp.full_limit <= exp.demonstrations:
        raise ConfigError("experiment.full_limit", exp.full_limit,
                          f"must exceed experiment.demonstrations={exp.demonstrations} when full CrKR is studied")


def check_tracking(cfg: DictConfig) -> None:
    exp = cfg.experiment
    step = 1.0 / cfg.tracker.rate_hz
    if not step <= exp.horizon < exp.duration:
        raise ConfigError("experiment.horizon", exp.horizon,
                          f"must be in [one tracker step 1/tracker.rate_hz={step:.4g}, experiment.duration="
                          f"{exp.duration}) s")


def check_striker(cfg: DictConfig) -> None:
    exp = cfg.experiment
    if not exp.t_hit_max > exp.swing_duration:
        raise ConfigError("experiment.t_hit_max", exp.t_hit_max,
                          f"must exceed experiment.swing_duration={exp.swing_duration} s (t_hit is bounded to "
                          f"[swing_duration, t_hit_max])")
    if exp.state_source == "ekf":
        earliest, latest = EARLIEST_DECISION, exp.t_hit_max - exp.swing_duration
        if not earliest - DECISION_SLACK <= exp.decision_time < latest:
            raise ConfigError("experiment.decision_time", exp.decision_time,
                              f"must be in [{earliest:.4f}, t_hit_max - swing_duration = {latest:g}) s with "
                              f"state_source=ekf: the tracker needs {MIN_FRAMES} frames at {CAMERA_RATE:g} Hz, and "
                              f"a swing must still end by t_hit_max")
    size = THROW_SETS[exp.evaluation].size
    if exp.test_throws > size:
        raise ConfigError("experiment.test_throws", exp.test_throws,
                          f"must be at most the {exp.evaluation} set's {size} throws (experiment.evaluation)")
    if exp.demo_selection == "spread" and exp.demo_pool < exp.demonstrations:
        raise ConfigError("experiment.demo_pool", exp.demo_pool,
                          f"must be at least experiment.demonstrations={exp.demonstrations} with "
                          f"demo_selection=spread")


EXPERIMENT_RULES: dict[type, Callable[[DictConfig], None]] = {
    schema.ImitationExperiment: check_imitation,
    schema.SparsificationExperiment: check_sparsification,
    schema.TrackingExperiment: check_tracking,
    schema.StrikerExperiment: check_striker,
}
"""The cross-field validator of each experiment schema (the CrKR toy has none: its fields are independent)."""


# ------------------------------------------------------------------------------------------------ the robot

def check_robot(cfg: DictConfig) -> RobotSpec:
    """The run's robot (:func:`schema.robot_spec`), and whether the experiment's kind can use it."""
    robot, exp = cfg.robot, cfg.experiment
    try:
        spec = schema.robot_spec(robot)
    except ValueError as error:
        text = str(error)
        named = [k for k in ("dofs", "q_min", "q_max", "qd_max") if robot[k] is not None and k in text]
        key = f"robot.{named[0]}" if named else "robot.name"
        raise ConfigError(key, robot[key.split(".")[1]], text) from None
    where = f"experiment {exp.name} (kind {exp.kind})"
    if exp.kind in SIMULATED_KINDS:
        simulated = sorted(name for name, s in robots.ROBOTS.items() if s.simulated)
        if not spec.simulated:
            raise ConfigError("robot.name", robot.name, f"{where} simulates the arm, but robot {spec.name} has no "
                                                        f"simulated body; use one of {simulated}")
        if spec.dofs != 6:
            raise ConfigError("robot.name", robot.name, f"{where} needs a 6-joint arm (the simulator's arms; the "
                                                        f"striker's 13-D output), but robot {spec.name} has "
                                                        f"{spec.dofs}; use one of {simulated}")
    if exp.kind in ONE_JOINT_KINDS and spec.dofs != 1:
        raise ConfigError("robot.name", robot.name, f"{where} plans a single joint; robot {spec.name} has "
                                                    f"{spec.dofs} (use robot=one_dof)")
    return spec


# ---------------------------------------------------------------------------------------------- the whole

def validate(cfg: DictConfig) -> RobotSpec:
    """Check a composed config (its ``hydra`` node, if any, is ignored); return the run's robot.

    Raises
    ------
    ConfigError
        For the first value that breaks a range or a rule (module docstring).
    """
    exp = cfg.experiment
    schema_of_kind = KINDS.get(exp.kind)
    if schema_of_kind is None:
        raise ConfigError("experiment.kind", exp.kind, f"must be one of {sorted(KINDS)}")
    if OmegaConf.get_type(exp) is not schema_of_kind:
        raise ConfigError("experiment.kind", exp.kind, f"is not the kind of experiment {exp.name}'s schema "
                                                       f"({OmegaConf.get_type(exp).__name__})")
    for key in ("experiment", "robot", "primitive", "learner", "tracker", "logging"):
        check_fields(cfg[key], key)
    for key in ("seed",):
        problem = schema.range_of(schema.Config, key).problem(cfg[key])
        if problem is not None:
            raise ConfigError(key, cfg[key], problem)
    name = cfg.run_name
    if not name or name in (".", "..") or "/" in name or "\\" in name:
        raise ConfigError("run_name", name, "must be a non-empty directory name (no '/', not '.' or '..')")
    check_primitive(cfg.primitive)
    check_logging(cfg.logging)
    rules = EXPERIMENT_RULES.get(schema_of_kind)
    if rules is not None:
        rules(cfg)
    return check_robot(cfg)


def sweep_jobs(task_overrides: list[str]) -> list[list[str]]:
    """The override list of every job of a sweep, as Hydra's basic sweeper expands ``task_overrides``."""
    parsed = OverridesParser.create().parse_overrides(list(task_overrides))
    return [job for batch in BasicSweeper.split_arguments(parsed, None) for job in batch]


def exit_on(error: ConfigError) -> NoReturn:
    """Print ``error`` as one line on stderr (with its traceback if ``HYDRA_FULL_ERROR=1``) and exit with code 1."""
    if os.environ.get("HYDRA_FULL_ERROR") == "1":
        traceback.print_exception(error)
    else:
        print(error, file=sys.stderr)
    raise SystemExit(1)


class ValidateAtStart(Callback):
    """Hydra callback: :func:`validate` before the run directory exists (every job's config, for a sweep)."""

    def on_run_start(self, config: DictConfig, **kwargs: Any) -> None:
        try:
            validate(config)
        except ConfigError as error:
            exit_on(error)

    def on_multirun_start(self, config: DictConfig, config_name: str | None = None, **kwargs: Any) -> None:
        try:
            for job in sweep_jobs(OmegaConf.to_container(config.hydra.overrides.task)):
                validate(compose(config_name=config_name, overrides=job))
        except ConfigError as error:
            exit_on(error)
