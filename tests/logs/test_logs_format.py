"""MCAP format: schemas, encodings, determinism, provenance."""

from __future__ import annotations

import json

from log_fixtures import CONFIG
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory

from rskills.logs import LogReader
from rskills.logs.provenance import PACKAGES


def _raw_messages(path):
    with open(path, "rb") as f:
        return [(c.topic, m.log_time, m.publish_time, m.sequence, m.data)
                for _s, c, m in make_reader(f).iter_messages(log_time_order=False)]


def test_every_channel_has_a_protobuf_schema_and_decodes_generically(make_run):
    path = make_run()
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        assert summary.chunk_indexes and all(ci.compression == "lz4" for ci in summary.chunk_indexes)  # the default
        for ch in summary.channels.values():
            assert ch.schema_id != 0, ch.topic
            assert ch.message_encoding == "protobuf", ch.topic
            assert summary.schemas[ch.schema_id].encoding == "protobuf"
        names = {s.name for s in summary.schemas.values()}
        assert names == {"rskills.NamedArrays", "foxglove.SceneUpdate"}
        n = 0
        for _s, ch, _m, decoded in reader.iter_decoded_messages():  # self-described: no rskills code needed
            n += 1
            if ch.topic == "/ball/truth/foxglove":
                assert decoded.entities[0].spheres
            elif ch.topic == "/swing/planned":
                assert {a.name for a in decoded.arrays} == {"t", "q", "qd", "qdd"}
                assert all(isinstance(a.data, bytes) for a in decoded.arrays)
    assert n == summary.statistics.message_count


def test_no_json_arrays(make_run):
    """Numbers travel as raw bytes: no payload is JSON, and attrs values are short scalars only."""
    reader = LogReader(make_run())
    for _topic, _t, _p, _seq, data in _raw_messages(reader.path):
        assert not data.lstrip().startswith((b"{", b"["))
    for tr in reader.trajectories("/swing"):
        assert all(not isinstance(v, list | dict) for v in tr.attrs.values())


def test_trajectory_is_one_message(make_run):
    msgs = [m for m in _raw_messages(make_run(n_trials=2)) if m[0] == "/swing/planned"]
    assert len(msgs) == 2


def test_same_inputs_give_identical_messages(make_run):
    a = _raw_messages(make_run("a"))
    b = _raw_messages(make_run("b"))
    assert a == b
    assert {m[1] for m in a} >= {0, 1_000_000_000, 2_000_000_000}  # times from the `time` arguments
    assert all(m[1] == m[2] for m in a)


def test_metadata_holds_provenance(make_run):
    log = LogReader(make_run())
    meta = log.metadata()
    assert log.config() == CONFIG
    assert json.loads(meta["config"]["json"]) == CONFIG
    assert meta["rskills"]["experiment"] == "unit" and log.seed == 7
    assert meta["rskills"]["wall_clock_start"]
    assert set(PACKAGES) <= set(meta["versions"])
    assert meta["versions"]["numpy"] != "not installed"
    assert {"git_commit", "git_dirty"} <= set(meta["git"])
    assert {"platform", "python"} <= set(meta["platform"])
    assert meta["run_end"]["status"] == "complete"


def test_git_state_outside_a_repo_is_unknown(tmp_path):
    from rskills.logs.provenance import git_state

    assert git_state(tmp_path) == {"git_commit": "unknown", "git_dirty": "unknown"}
