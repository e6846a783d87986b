"""Resuming an interrupted striker run gives the log of an uninterrupted one; finished runs are skipped."""

import json

import numpy as np
import pytest
from omegaconf import OmegaConf
from paths import compose, run

from experiments.run import run_experiment
from rskills.logs import resume
from rskills.logs.resume import CheckpointError, RunDirectory

# ANMS's subset is exercised: a budget of 3 samples is exceeded after the first training throws (every executed one
# is learned from, failures with their cost); the final set is played after the last epoch.
TINY = ("experiment=fig9", "experiment.final_throws=2", "experiment.learn_from=all", "experiment.epochs=3",
        "experiment.train_throws=3", "experiment.test_throws=3", "experiment.demonstrations=2",
        "learner.budget=3", "logging.progress=false", "logging.chunk_size=2048")
WALL_CLOCK = {"seconds_per_trial"}


class Interrupted(Exception):
    pass


def interrupt_after(monkeypatch, epoch: int) -> None:
    """Make the run stop (raise) right after it has checkpointed ``epoch``."""
    save = RunDirectory.save

    def save_then_stop(self, state, arrays):
        save(self, state, arrays)
        if state["epoch"] == epoch:
            raise Interrupted(f"stopped after epoch {epoch}")

    monkeypatch.setattr(RunDirectory, "save", save_then_stop)


def content(reader) -> dict:
    """Every record of every topic as exact, comparable text (NaN equal to NaN), wall-clock values left out."""
    def exact(value):
        return repr(np.asarray(value).tolist())  # repr of a float round-trips exactly

    def plain(record):
        fields = {k: v for k, v in vars(record).items() if k not in WALL_CLOCK}
        for name in ("values", "outcome", "arrays"):
            if name in fields:
                fields[name] = {k: exact(v) for k, v in fields[name].items() if k not in WALL_CLOCK}
        return {k: exact(v) if isinstance(v, np.ndarray) else v for k, v in fields.items()}

    return {topic: [plain(r) for r in reader.read(topic)] for topic in reader.topics()}


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    return content(run(tmp_path_factory.mktemp("whole"), *TINY))


@pytest.mark.slow
def test_a_run_interrupted_after_an_epoch_resumes_to_the_same_log(tmp_path, monkeypatch, uninterrupted):
    with monkeypatch.context() as m:
        interrupt_after(m, 1)
        with pytest.raises(Interrupted):
            run(tmp_path, *TINY)
    assert (tmp_path / "checkpoint.npz").exists() and not (tmp_path / "done").exists()
    resumed = run(tmp_path, *TINY)
    assert content(resumed) == uninterrupted
    assert (tmp_path / "done").exists()
    assert not (tmp_path / "checkpoint.npz").exists() and not (tmp_path / "log.previous.mcap").exists()


@pytest.mark.slow
def test_a_run_with_a_lam_schedule_and_fitted_lengthscales_resumes_to_the_same_log(tmp_path, monkeypatch,
                                                                                   uninterrupted):
    options = (*TINY, "experiment.lam_decay=0.3", "experiment.lengthscale_every=1")
    whole = content(run(tmp_path / "whole", *options))
    with monkeypatch.context() as m:
        interrupt_after(m, 1)
        with pytest.raises(Interrupted):
            run(tmp_path / "cut", *options)
    assert content(run(tmp_path / "cut", *options)) == whole
    assert whole != uninterrupted  # the options change the run


@pytest.mark.slow
def test_a_killed_run_with_a_truncated_log_resumes_from_the_last_epoch_in_the_log(tmp_path, monkeypatch,
                                                                                  uninterrupted, caplog):
    with monkeypatch.context() as m:
        interrupt_after(m, 2)
        with pytest.raises(Interrupted):
            run(tmp_path, *TINY)
    log = tmp_path / "log.mcap"
    data = log.read_bytes()
    log.write_bytes(data[: 7 * len(data) // 10])  # as if killed: no summary or footer, the last chunks lost
    with caplog.at_level("INFO", logger=resume.__name__):
        resumed = run(tmp_path, *TINY)
    assert content(resumed) == uninterrupted
    (note,) = [r.getMessage() for r in caplog.records if "resumed after epoch" in r.getMessage()]
    assert "resumed after epoch 0" in note or "resumed after epoch 1" in note  # epoch 2's records were cut off


def test_a_finished_run_is_skipped(tmp_path, caplog):
    first = run(tmp_path, *TINY)
    before = (tmp_path / "log.mcap").read_bytes()
    with caplog.at_level("INFO"):
        again = run(tmp_path, *TINY)
    assert (tmp_path / "log.mcap").read_bytes() == before
    assert content(again) == content(first)
    assert any("finished already" in r.getMessage() for r in caplog.records)


@pytest.mark.slow
def test_a_finished_run_with_another_config_is_refused(tmp_path):
    run(tmp_path, *TINY)
    with pytest.raises(CheckpointError, match=r"another config.*learner\.lam"):
        run(tmp_path, *TINY, "learner.lam=1.0")
    run(tmp_path, *TINY, "learner.lam=1.0", "experiment.resume=false")  # starting over is allowed
    assert json.loads((tmp_path / "done").read_text())["config"]["learner"]["lam"] == 1.0


def test_a_checkpoint_of_another_config_is_refused(tmp_path, monkeypatch):
    with monkeypatch.context() as m:
        interrupt_after(m, 0)
        with pytest.raises(Interrupted):
            run(tmp_path, *TINY)
    with pytest.raises(CheckpointError, match=r"checkpoint\.npz belongs to a run with another config.*seed"):
        run(tmp_path, *TINY, "seed=3")


def test_a_corrupt_checkpoint_is_refused(tmp_path, monkeypatch):
    with monkeypatch.context() as m:
        interrupt_after(m, 0)
        with pytest.raises(Interrupted):
            run(tmp_path, *TINY)
    (tmp_path / "checkpoint.npz").write_bytes(b"not a checkpoint")
    with pytest.raises(CheckpointError, match="unreadable"):
        run(tmp_path, *TINY)


def test_logging_options_do_not_change_a_runs_identity():
    def identity(*overrides):
        return resume.identity(OmegaConf.to_container(compose(*overrides), resolve=True, enum_to_str=True))

    a = identity(*TINY)
    b = identity(*TINY, "logging.chunk_size=4096", "experiment.resume=false", "experiment.backend=composer")
    assert a == b and a != identity(*TINY, "seed=1")


    assert run_experiment  # the CLI entry point is what paths.run calls
