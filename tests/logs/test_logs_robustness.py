"""Truncated, interrupted and foreign files."""

from __future__ import annotations

import numpy as np
import pytest
from log_fixtures import CONFIG, record_everything
from mcap.writer import Writer

from rskills.logs import LogError, LogReader, Recorder


def _all_records(log: LogReader) -> dict:
    return {topic: log.read(topic) for topic in log.topics()}


def test_truncated_file_recovers_complete_chunks(make_run):
    path = make_run(n_trials=6, chunk_size=4096)
    full = _all_records(LogReader(path))
    n_full = sum(len(v) for v in full.values())
    data = path.read_bytes()
    cut = path.with_name("cut.mcap")
    cut.write_bytes(data[: int(0.6 * len(data))])
    with pytest.warns(UserWarning, match=r"truncated.*recovered \d+ messages"):
        log = LogReader(cut)
    assert log.truncated
    part = _all_records(log)
    n_part = sum(len(v) for v in part.values())
    assert 0 < n_part < n_full
    for topic, records in part.items():  # what was recovered is exactly a prefix of what was written
        for got, want in zip(records, full[topic], strict=False):
            assert got.time == want.time and got.TYPE == want.TYPE
        assert len(records) <= len(full[topic])
    assert log.config() == CONFIG and log.seed == 7


@pytest.mark.parametrize("fraction", [0.05, 0.3, 0.95, 0.999])
def test_any_cut_point_is_readable(make_run, fraction):
    path = make_run(n_trials=2, chunk_size=2048)
    data = path.read_bytes()
    path.write_bytes(data[: int(fraction * len(data))])
    with pytest.warns(UserWarning, match="truncated"):
        log = LogReader(path)
    assert log.metadata()["rskills"]["experiment"] == "unit"


def test_killed_run_leaves_finished_chunks_on_disk(tmp_path):
    """A run still writing (as if killed now) already has its completed chunks readable on disk."""
    path = tmp_path / "log.mcap"
    rec = Recorder(path, experiment="unit", config=CONFIG, seed=7, chunk_size=2048)
    record_everything(rec, n_trials=4)
    with pytest.warns(UserWarning, match="truncated"):
        log = LogReader(path)
    assert len(log.trials()) >= 1
    rec.close()
    assert len(LogReader(path).trials()) == 4


def test_exception_inside_with_still_finishes_file(tmp_path):
    path = tmp_path / "log.mcap"
    with pytest.raises(RuntimeError, match="boom"), \
            Recorder(path, experiment="unit", config=CONFIG, seed=7) as rec:
        rec.metrics("/eval", time=0.0, rmse=1.0)
        rec.trial(0.0, 0, hit=True)
        raise RuntimeError("boom")
    log = LogReader(path)  # complete file: no warning
    assert not log.truncated
    assert log.metadata()["run_end"]["status"] == "failed: RuntimeError"  # an error, not an interrupt
    assert log.read("/eval")[0].values == {"rmse": 1.0}
    with pytest.raises(LogError, match="closed"):
        rec.metrics("/eval", rmse=2.0)


def test_keyboard_interrupt_inside_with_still_finishes_file(tmp_path):
    path = tmp_path / "log.mcap"
    with pytest.raises(KeyboardInterrupt), Recorder(path, experiment="unit", config=CONFIG, seed=7) as rec:
        rec.ball_truth(0.1, np.zeros(3), np.ones(3))
        raise KeyboardInterrupt
    log = LogReader(path)
    assert log.metadata()["run_end"]["status"] == "interrupted: KeyboardInterrupt"
    assert len(log.read("/ball/truth")) == 1


@pytest.mark.parametrize("content", [np.random.default_rng(0).bytes(4096), b"time,q\n0,1\n", b""],
                         ids=["random", "text", "empty"])
def test_foreign_file_raises_log_error_naming_it(tmp_path, content):
    path = tmp_path / "not_a_log.mcap"
    path.write_bytes(content)
    with pytest.raises(LogError, match="not_a_log.mcap.*not an MCAP"):
        LogReader(path)


def test_foreign_mcap_raises_log_error(tmp_path):
    path = tmp_path / "foreign.mcap"
    with open(path, "wb") as f:
        w = Writer(f)
        w.start()
        sid = w.register_schema("other.Msg", "jsonschema", b"{}")
        cid = w.register_channel("/x", "json", sid)
        w.add_message(cid, log_time=0, data=b"{}", publish_time=0)
        w.finish()
    with pytest.raises(LogError, match="foreign.mcap.*not an rskills log"):
        LogReader(path)


def test_missing_file_raises_file_not_found(tmp_path):
    with pytest.raises(FileNotFoundError, match="missing.mcap"):
        LogReader(tmp_path / "missing.mcap")


@pytest.mark.parametrize("compression", ["lz4", "zstd", "none"])
def test_every_compression_reads_back_whole_and_truncated(tmp_path, compression):
    path = tmp_path / f"{compression}.mcap"
    with Recorder(path, experiment="unit", config=CONFIG, seed=7, chunk_size=4096, compression=compression) as rec:
        record_everything(rec, n_trials=4)
    reference = tmp_path / "reference.mcap"
    with Recorder(reference, experiment="unit", config=CONFIG, seed=7, chunk_size=4096, compression="none") as rec:
        record_everything(rec, n_trials=4)
    assert _all_records(LogReader(path)).keys() == _all_records(LogReader(reference)).keys()
    for topic, records in _all_records(LogReader(path)).items():
        want = _all_records(LogReader(reference))[topic]
        assert [r.to_bytes() for r in records] == [r.to_bytes() for r in want], topic
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    with pytest.warns(UserWarning, match="truncated"):
        assert sum(len(v) for v in _all_records(LogReader(path)).values()) > 0


def test_an_unknown_compression_is_refused(tmp_path):
    with pytest.raises(ValueError, match="compression must be one of"):
        Recorder(tmp_path / "x.mcap", experiment="unit", config=CONFIG, seed=7, compression="gzip")
    assert not (tmp_path / "x.mcap").exists()
