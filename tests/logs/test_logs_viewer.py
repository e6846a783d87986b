"""The Rerun viewer: the venv's executable, listening on 127.0.0.1 unless told otherwise; replay without a display."""

import socket
import sys
import warnings
from pathlib import Path

import numpy as np
import psutil  # a dependency of rerun-sdk
import pytest

from rskills.logs import Recorder, replay, viewer


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def server():
    """A headless Rerun gRPC server started by :func:`viewer.start` at 127.0.0.1:<free port>; stopped after."""
    address = f"127.0.0.1:{free_port()}"
    process = viewer.start(address, window=False)
    yield address, process
    viewer.stop(process)
    assert not viewer.listening(address)


@pytest.fixture
def no_display(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setattr(sys, "platform", "linux")


def test_the_default_address_is_this_machine_only():
    assert viewer.DEFAULT_ADDRESS.startswith("127.0.0.1:")
    assert viewer.parse_address("127.0.0.1:9876") == ("127.0.0.1", 9876)
    assert viewer.parse_address("[::1]:9000") == ("::1", 9000)
    assert viewer.grpc_url("[::1]:9000") == "rerun+http://[::1]:9000/proxy"
    for bad in ("localhost", "127.0.0.1:", ":9876", "127.0.0.1:0", "127.0.0.1:70000", "host:port"):
        with pytest.raises(ValueError, match="host:port"):
            viewer.parse_address(bad)


def test_only_loopback_addresses_are_private():
    assert viewer.is_private("127.0.0.1:9876") and viewer.is_private("[::1]:9876") and viewer.is_private("localhost:1")
    assert not viewer.is_private("0.0.0.0:9876") and not viewer.is_private("192.168.1.5:9876")


def test_the_viewer_is_the_venvs_and_binds_the_address():
    assert viewer.executable() == Path(sys.executable).parent / "rerun"
    args = viewer.command(viewer.DEFAULT_ADDRESS)
    assert args[0] == str(Path(sys.executable).parent / "rerun")
    assert args[args.index("--bind") + 1] == "127.0.0.1" and args[args.index("--port") + 1] == "9876"


def test_a_started_server_listens_on_the_loopback_address_only(server):
    address, process = server
    host, port = viewer.parse_address(address)
    wrapper = psutil.Process(process.pid)  # .venv/bin/rerun runs the binary as its child
    bound = {(c.laddr.ip, c.laddr.port) for p in (wrapper, *wrapper.children(recursive=True))
             for c in p.net_connections(kind="tcp") if c.status == psutil.CONN_LISTEN}
    assert bound == {(host, port)}
    assert viewer.listening(address)


def test_a_live_recorder_streams_to_the_viewer_at_its_address(server, tmp_path, no_display):
    address, process = server  # already listening: the recorder connects, needing no display
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        with Recorder(tmp_path / "log.mcap", experiment="unit", config={}, seed=0, rerun="live",
                      rerun_addr=address) as rec:
            rec.ball_truth(0.0, np.zeros(3), np.ones(3))
    assert not [w for w in caught if "continuing without Rerun" in str(w.message)]
    assert rec._rr is not None
    assert process.poll() is None


def test_a_live_recorder_without_a_display_or_viewer_falls_back_with_a_warning(tmp_path, no_display):
    address = f"127.0.0.1:{free_port()}"
    with pytest.warns(RuntimeWarning, match=f"no Rerun viewer at {address} .*no display"):
        with Recorder(tmp_path / "log.mcap", experiment="unit", config={}, seed=0, rerun="live",
                      rerun_addr=address) as rec:
            rec.ball_truth(0.0, np.zeros(3), np.ones(3))
    assert not viewer.listening(address)


def test_a_bad_address_is_refused(tmp_path):
    with pytest.raises(ValueError, match="host:port"):
        Recorder(tmp_path / "log.mcap", experiment="unit", config={}, seed=0, rerun_addr="everywhere")


@pytest.fixture
def run_dir(tmp_path):
    with Recorder(tmp_path / "run" / "log.mcap", experiment="unit", config={}, seed=0) as rec:
        rec.ball_truth(0.0, np.zeros(3), np.ones(3))
    return tmp_path / "run"


def test_replay_without_a_display_writes_the_runs_rrd_and_says_how_to_open_it(run_dir, no_display, capsys):
    assert replay.main([str(run_dir), "--addr", f"127.0.0.1:{free_port()}"]) == 0
    out = capsys.readouterr().out
    assert (run_dir / "replay.rrd").stat().st_size > 0
    assert "no display" in out and f"rerun {run_dir / 'replay.rrd'}" in out


def test_save_goes_to_the_runs_directory_unless_given_a_path(run_dir, tmp_path):
    assert replay.save_path(run_dir) == run_dir / "replay.rrd"
    assert replay.save_path(run_dir, "fig5.rrd") == run_dir / "fig5.rrd"
    assert replay.save_path(run_dir, tmp_path / "out" / "a.rrd") == tmp_path / "out" / "a.rrd"
    assert replay.main([str(run_dir), "--save"]) == 0
    assert (run_dir / "replay.rrd").is_file()
