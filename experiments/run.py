"""Run one experiment: ``python -m experiments.run experiment=fig4 [overrides...]`` (``-m`` for a sweep).

The config is composed and checked against the schemas in ``experiments/schema.py`` before anything runs. The
run writes ``log.mcap`` (and ``config.yaml``, the resolved config) to
``results/runs/<experiment>/<run_name>/``, or one sub-directory per job of a sweep.

Runs of the kinds in :data:`RESUMABLE` with ``experiment.resume`` (the default) resume: a finished run (``done``)
is skipped, an interrupted one continues from its last completed epoch (:mod:`experiments.checkpoint`).
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from pathlib import Path

import hydra
import numpy as np
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from experiments import checkpoint, decision, imitation, learning, schema, striker, tracking
from hydra_plugins.rskills_launchers import config as launchers
from rskills.learning.crkr import VARIANCES
from rskills.learning.sparsification import SCHEMES
from rskills.logs import Recorder
from rskills.sim import robots
from rskills.sim.robots import RobotSpec

log = logging.getLogger(__name__)

RUNNERS: dict[str, Callable[[DictConfig, Recorder, np.random.Generator], None]] = {
    "imitation": imitation.run,
    "crkr_toy": learning.run_crkr_toy,
    "sparsification": learning.run_sparsification,
    "tracking": tracking.run,
    "striker": striker.run,
}
RESUMABLE = frozenset({"striker"})
"""Kinds whose runner checkpoints every epoch: it takes a ``checkpoint.RunDirectory`` as a fourth argument."""

SIMULATED_KINDS = frozenset({"tracking", "striker"})
"""Kinds whose runner simulates the arm: they build ``Simulator(robot=...)`` from the config's robot, which must
have a simulated body and six joints (the simulator's arms, and the striker's 13-D output)."""
ONE_JOINT_KINDS = frozenset({"imitation"})
"""Kinds that plan a single joint."""

schema.register()
launchers.register()


def check_config(cfg: DictConfig) -> RobotSpec:
    """Start-up checks beyond the schema's types; returns the run's robot (:func:`schema.robot_spec`).

    Raises
    ------
    ValueError
        For an unknown experiment kind, a bad robot config (see :func:`schema.robot_spec`), a robot the kind
        cannot use (a simulated kind needs a robot with a simulated body and six joints; an imitation a 1-joint
        robot), or a choice its runner looks up by name that does not exist (a gate, a scheme, a variance).
    """
    exp, kind = cfg.experiment, cfg.experiment.kind
    where = f"experiment {exp.name} (kind {kind})"
    if kind not in RUNNERS:
        raise ValueError(f"experiment {exp.name}: unknown kind {kind!r}; known: {sorted(RUNNERS)}")
    robot = schema.robot_spec(cfg.robot)
    if kind in SIMULATED_KINDS:
        simulated = sorted(name for name, spec in robots.ROBOTS.items() if spec.simulated)
        if not robot.simulated:
            raise ValueError(f"{where} simulates the arm, but robot {robot.name} has no simulated body; use one of "
                             f"{simulated}")
        if robot.dofs != 6:
            raise ValueError(f"{where} needs a 6-joint arm (the simulator's arms; the striker's 13-D output), but "
                             f"robot {robot.name} has {robot.dofs}; use one of {simulated}")
    if kind in ONE_JOINT_KINDS and robot.dofs != 1:
        raise ValueError(f"{where} plans a single joint; robot {robot.name} has {robot.dofs} (use robot=one_dof)")
    choices = {"learner.variance": ([cfg.learner.variance], VARIANCES)}
    if kind == "tracking":
        choices["experiment.gates"] = (exp.gates, tuple(tracking.GATES))
    if kind == "sparsification":
        choices["experiment.schemes"] = (exp.schemes, ("full", *SCHEMES))
    if kind == "striker":
        choices["learner.sparsification"] = ([cfg.learner.sparsification], ("none", *SCHEMES))
        choices["experiment.state_source"] = ([exp.state_source], tuple(decision.SOURCES))
        choices["experiment.demo_selection"] = ([exp.demo_selection], striker.DEMO_SELECTIONS)
        choices["experiment.kernel"] = ([exp.kernel], striker.KERNELS)
    for key, (values, known) in choices.items():
        unknown = [v for v in values if v not in known]
        if unknown:
            raise ValueError(f"{where}: unknown {key} {unknown}; known: {list(known)}")
    return robot


def run_experiment(cfg: DictConfig, out_dir: Path) -> Path:
    """Run ``cfg.experiment`` and write its log and resolved config to ``out_dir``; returns the log's path.

    The config is checked first (:func:`check_config`): a bad one raises before anything is written.
    """
    kind = cfg.experiment.kind
    check_config(cfg)
    path = out_dir / "log.mcap"
    run_dir = checkpoint.RunDirectory(out_dir, cfg) if kind in RESUMABLE else None
    if run_dir is not None:
        if not cfg.experiment.resume:
            run_dir.clear()
        elif run_dir.finished():
            log.info("%s: finished already with this config, skipped (experiment.resume=false reruns it)", out_dir)
            return path
        else:
            run_dir.prepare()
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "config.yaml").write_text(OmegaConf.to_yaml(cfg, resolve=True))
    resolved = OmegaConf.to_container(cfg, resolve=True, enum_to_str=True)
    recorder = Recorder if run_dir is None else checkpoint.CountingRecorder
    with recorder(path, experiment=cfg.experiment.name, config=resolved, seed=cfg.seed,
                  rerun=cfg.logging.rerun.value, chunk_size=cfg.logging.chunk_size,
                  compression=cfg.logging.compression) as rec:
        if run_dir is None:
            RUNNERS[kind](cfg, rec, np.random.default_rng(cfg.seed))
        else:
            run_dir.start(rec)
            RUNNERS[kind](cfg, rec, np.random.default_rng(cfg.seed), run_dir)
    if run_dir is not None:
        run_dir.finish()
    log.info("wrote %s", path)
    return path


@hydra.main(config_path="../conf", config_name="config", version_base="1.3")
def main(cfg: DictConfig) -> None:
    run_experiment(cfg, Path(HydraConfig.get().runtime.output_dir))


if __name__ == "__main__":
    main()
