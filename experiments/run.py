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

from experiments import checkpoint, imitation, learning, schema, striker, tracking
from rskills.logs import Recorder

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

schema.register()


def run_experiment(cfg: DictConfig, out_dir: Path) -> Path:
    """Run ``cfg.experiment`` and write its log and resolved config to ``out_dir``; returns the log's path."""
    kind = cfg.experiment.kind
    if kind not in RUNNERS:
        raise ValueError(f"experiment {cfg.experiment.name}: unknown kind {kind!r}; known: {sorted(RUNNERS)}")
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
                  rerun=cfg.logging.rerun.value, chunk_size=cfg.logging.chunk_size) as rec:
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
