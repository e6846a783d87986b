"""The resume bookkeeping of a run directory (rskills.logs.resume) on its own: identities, append-only arrays,
records in time order. The end-to-end guarantees (a resumed striker run writes the log of an uninterrupted one)
are tests/experiments/test_striker_resume.py's."""

import numpy as np
import pytest

from rskills.logs import LogReader
from rskills.logs.resume import CheckpointError, CountingRecorder, RunDirectory, identity

CONFIG = {"experiment": {"name": "x", "resume": True, "epochs": 3}, "logging": {"chunk_size": 1024}, "seed": 0}


def test_the_identity_ignores_logging_and_resume_but_not_results():
    same = {**CONFIG, "logging": {"chunk_size": 4096}, "experiment": {**CONFIG["experiment"], "resume": False}}
    assert identity(CONFIG) == identity(same) == {"experiment": {"name": "x", "epochs": 3}, "seed": 0}
    assert identity(CONFIG) != identity({**CONFIG, "seed": 1})
    assert identity(CONFIG, ignored=()) != identity(same, ignored=())


def test_a_checkpoint_array_may_only_grow_and_records_come_in_time_order(tmp_path):
    directory = RunDirectory(tmp_path, CONFIG)
    with CountingRecorder(tmp_path / "log.mcap", experiment="x", config={}, seed=0) as rec:
        directory.start(rec)
        directory.save({"epoch": 0}, {"a": np.arange(3)})
        with pytest.raises(ValueError, match="only grow"):
            directory.save({"epoch": 1}, {"a": np.arange(2)})
        rec.metrics("/m", time=2.0, x=1)
        with pytest.raises(ValueError, match="time order"):
            rec.metrics("/m", time=1.0, x=2)
    assert len(LogReader(tmp_path / "log.mcap").read("/m")) == 1


def test_a_directory_of_another_config_is_refused_and_a_finished_one_is_recognised(tmp_path):
    first = RunDirectory(tmp_path, CONFIG)
    first.finish()
    assert RunDirectory(tmp_path, CONFIG).finished()
    with pytest.raises(CheckpointError, match=r"another config.*seed"):
        RunDirectory(tmp_path, {**CONFIG, "seed": 1}).finished()
    RunDirectory(tmp_path, CONFIG).clear()
    assert not RunDirectory(tmp_path, CONFIG).finished()
