"""Run one experiment: ``python -m experiments.run experiment=fig4 [overrides...]`` (``-m`` for a sweep).

The config is composed and checked against the schemas in ``experiments/schema.py`` (types, unknown keys, choices),
then validated (:func:`experiments.validate.validate`: ranges and cross-field rules) by a Hydra callback before
Hydra creates the run directory: a bad config prints one line naming the key, the value and the rule and exits
with code 1, having written nothing. The run writes ``log.mcap`` (and ``config.yaml``, the resolved config, and
``status``) to ``results/runs/<experiment>/<run_name>/``, or one sub-directory per job of a sweep.

``status`` (:mod:`rskills.logs.status`) holds ``running`` while the run goes, then ``complete``,
``interrupted: <signal>`` (Ctrl-C or SIGTERM: the log is finished and readable) or ``failed: <error>``. A rerun in
a directory whose run did not complete says what it does: runs of the kinds in :data:`RESUMABLE` with
``experiment.resume`` (the default) resume (a finished run, ``done``, is skipped; an interrupted one continues from
its last completed epoch, :mod:`rskills.logs.resume`); the others are redone from the start.
"""

from __future__ import annotations

import contextlib
import logging
import signal
import sys
import threading
from collections.abc import Callable, Iterator
from pathlib import Path

import hydra
import numpy as np
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from experiments import imitation, learning, schema, striker, tracking, validate
from hydra_plugins.rskills_launchers import config as launchers
from rskills.figures.replay import view_options
from rskills.logs import Recorder
from rskills.logs import status as run_status
from rskills.logs.resume import CountingRecorder, RunDirectory
from rskills.sim.spec import RobotSpec
from rskills.sim.world import scene_boxes

log = logging.getLogger(__name__)

RUNNERS: dict[str, Callable[[DictConfig, Recorder, np.random.Generator], None]] = {
    "imitation": imitation.run,
    "crkr_toy": learning.run_crkr_toy,
    "sparsification": learning.run_sparsification,
    "tracking": tracking.run,
    "striker": striker.run,
}
assert set(RUNNERS) == set(validate.KINDS), "every experiment kind has a runner and a schema"
RESUMABLE = frozenset({"striker"})
"""Kinds whose runner checkpoints every epoch: it takes a ``rskills.logs.resume.RunDirectory`` as a fourth
argument."""

schema.register()
launchers.register()


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised like Ctrl-C's KeyboardInterrupt so that the run stops the same way: its log is finished."""


@contextlib.contextmanager
def interrupts_stop_the_run() -> Iterator[None]:
    """While inside, SIGTERM raises :class:`Terminated` (SIGINT raises KeyboardInterrupt as always).

    Only the main thread can take signals; elsewhere (a launcher's worker thread) this does nothing.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def terminate(signum, frame):
        raise Terminated(f"signal {signal.Signals(signum).name}")

    previous = signal.signal(signal.SIGTERM, terminate)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def live_view(rerun: str, resolved: dict) -> dict | None:
    """The Rerun view's options of a run that streams to Rerun: the arm's solids and (``rerun=live``) the camera of
    the replay (:func:`rskills.figures.replay.view_options`), as the run goes. A ``rerun=file`` recording leaves
    the camera to ``make replay``, which renders a few trials rather than each recorded one during the run."""
    if rerun == "off":
        return None
    options = view_options(resolved)
    if rerun != "live":
        options.pop("on_trial", None)
        options.pop("on_close", None)
    return options


def check_config(cfg: DictConfig) -> RobotSpec:
    """:func:`experiments.validate.validate` (kept under this name for callers); returns the run's robot.

    Raises
    ------
    experiments.validate.ConfigError
        A ValueError naming the key, the value and the rule.
    """
    return validate.validate(cfg)


def _stopped(error: BaseException) -> str:
    """The status of a run stopped by ``error``."""
    if isinstance(error, Terminated):
        return f"{run_status.INTERRUPTED}: SIGTERM"
    if isinstance(error, KeyboardInterrupt):
        return f"{run_status.INTERRUPTED}: SIGINT"
    return f"{run_status.FAILED}: {type(error).__name__}: {error}".splitlines()[0]


def run_experiment(cfg: DictConfig, out_dir: Path) -> Path:
    """Run ``cfg.experiment`` and write its log, resolved config and status to ``out_dir``; returns the log's path.

    The config is validated first (:func:`check_config`): a bad one raises before anything is written. SIGTERM
    stops the run like Ctrl-C (:func:`interrupts_stop_the_run`); either leaves a finished log and the status
    ``interrupted: SIG...`` and propagates.
    """
    kind = cfg.experiment.kind
    check_config(cfg)
    path = out_dir / "log.mcap"
    previous = run_status.read(out_dir)
    resolved = OmegaConf.to_container(cfg, resolve=True, enum_to_str=True)
    run_dir = RunDirectory(out_dir, resolved) if kind in RESUMABLE else None
    if run_dir is not None:
        if not cfg.experiment.resume:
            run_dir.clear()
        elif run_dir.finished():
            log.info("%s: finished already with this config, skipped (experiment.resume=false reruns it)", out_dir)
            return path
        else:
            run_dir.prepare()
    if previous is not None and previous != run_status.COMPLETE:
        if run_dir is not None and run_dir.resumed is not None:
            how = f"resuming it after epoch {run_dir.resumed.state.get('epoch')}"
        elif run_dir is not None and cfg.experiment.resume:
            how = "redoing it from the start (no completed epoch to resume from)"
        elif run_dir is not None:
            how = "redoing it from the start (experiment.resume=false)"
        else:
            how = f"redoing it from the start ({kind} runs do not resume)"
        what = previous if previous != run_status.RUNNING else "its status still said 'running': it was killed"
        log.warning("%s: the previous run here did not complete (%s); %s", out_dir, what, how)
    out_dir.mkdir(parents=True, exist_ok=True)
    run_status.write(out_dir, run_status.RUNNING)
    (out_dir / "config.yaml").write_text(OmegaConf.to_yaml(cfg, resolve=True))
    recorder = Recorder if run_dir is None else CountingRecorder
    try:
        with interrupts_stop_the_run(), \
                recorder(path, experiment=cfg.experiment.name, config=resolved, seed=cfg.seed,
                         rerun=cfg.logging.rerun.value, rerun_addr=cfg.logging.rerun_addr,
                         chunk_size=cfg.logging.chunk_size, compression=str(cfg.logging.compression),
                         scene=scene_boxes(), view=live_view(cfg.logging.rerun.value, resolved)) as rec:
            if run_dir is None:
                RUNNERS[kind](cfg, rec, np.random.default_rng(cfg.seed))
            else:
                run_dir.start(rec)
                RUNNERS[kind](cfg, rec, np.random.default_rng(cfg.seed), run_dir)
    except BaseException as error:
        run_status.write(out_dir, _stopped(error))
        if isinstance(error, KeyboardInterrupt):
            log.warning("%s: %s; the log is finished and readable (%s); rerun the same command to %s", out_dir,
                        _stopped(error), path, "resume it" if run_dir is not None and cfg.experiment.resume
                        else "redo it")
        raise
    if run_dir is not None:
        run_dir.finish()
    run_status.write(out_dir, run_status.COMPLETE)
    log.info("wrote %s", path)
    return path


@hydra.main(config_path="../conf", config_name="config", version_base="1.3")
def main(cfg: DictConfig) -> None:
    run_experiment(cfg, Path(HydraConfig.get().runtime.output_dir))


def cli() -> int:
    """The command line: :func:`main`, with an interrupt ending in one line and the shell's exit code for it."""
    try:
        main()
    except KeyboardInterrupt as interrupt:
        signum = signal.SIGTERM if isinstance(interrupt, Terminated) else signal.SIGINT
        print(f"experiments.run: stopped by {signum.name}; the run's log is finished and its status says "
              f"'interrupted' (rerun the command to resume or redo it)", file=sys.stderr)
        return 128 + signum
    return 0


if __name__ == "__main__":
    sys.exit(cli())
