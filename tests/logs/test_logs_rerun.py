"""Rerun replay and file streaming."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from rerun.chunk import RrdReader

from rskills.logs import LogReader, Recorder
from rskills.logs.replay import main, replay
from rskills.logs.rerun_view import covariance_ellipsoid, rotation_to_quaternion

EXPECTED = {
    "/trajectories/swing/planned/QP/angle", "/trajectories/swing/planned/QP/velocity",
    "/trajectories/swing/planned/QP/acceleration", "/trajectories/swing/demo/demo/angle",
    "/trajectories/swing/planned_1d/DMP/angle", "/world/ball/truth", "/world/ball/measurement",
    "/world/ball/estimate", "/world/ball/estimate/covariance", "/world/ball/estimate/prediction",
    "/metrics/eval/success_rate", "/trials/cost", "/learner/sample/cost", "/learner/query/mean/g0",
}


def _entity_paths(rrd) -> set[str]:
    return {chunk.entity_path for chunk in RrdReader(rrd).stream()}


def test_replay_writes_rrd_with_expected_entities(make_run, tmp_path):
    run = make_run()
    out = replay(run.parent, tmp_path / "out.rrd")  # a run directory works as well as the .mcap
    assert out == tmp_path / "out.rrd"
    reader = RrdReader(out)
    assert reader.recordings() and reader.blueprints()
    paths = _entity_paths(out)
    assert EXPECTED <= paths, EXPECTED - paths
    assert not any(p.startswith("/trajectories/swing/planned_1d/DMP/velocity") for p in paths)


def test_replay_cli(make_run, tmp_path, capsys):
    assert main([str(make_run()), "--save", str(tmp_path / "cli.rrd")]) == 0
    assert "cli.rrd" in capsys.readouterr().out
    assert "/world/ball/truth" in _entity_paths(tmp_path / "cli.rrd")


def test_replay_missing_run(tmp_path):
    with pytest.raises(FileNotFoundError, match="log.mcap"):
        replay(tmp_path, tmp_path / "x.rrd")


def test_recorder_streams_to_rrd_file(tmp_path):
    path = tmp_path / "log.mcap"
    with Recorder(path, experiment="unit", config={}, seed=0, rerun="file") as rec:
        rec.trajectory("/swing", np.linspace(0, 1, 5), np.zeros((5, 2)), kind="planned", label="QP")
        rec.ball_truth(0.0, np.zeros(3), np.ones(3))
    assert rec.rrd_path == path.with_suffix(".rrd")
    assert {"/trajectories/swing/QP/angle", "/world/ball/truth"} <= _entity_paths(rec.rrd_path)


def test_covariance_ellipsoid_matches_eigen_decomposition():
    rng = np.random.default_rng(3)
    a = rng.standard_normal((3, 3))
    cov = a @ a.T
    half, quat = covariance_ellipsoid(cov, n_sigma=1.0)
    x, y, z, w = quat
    R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                  [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                  [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    assert np.allclose(R @ np.diag(half**2) @ R.T, cov)
    assert np.allclose(rotation_to_quaternion(np.eye(3)), [0, 0, 0, 1])


def test_live_falls_back_to_off_when_viewer_cannot_spawn(tmp_path, monkeypatch):
    import rerun as rr

    def fail(self, **kwargs):
        raise RuntimeError("no display")

    monkeypatch.setattr(rr.RecordingStream, "spawn", fail)
    with pytest.warns(RuntimeWarning, match="no display"):
        rec = Recorder(tmp_path / "log.mcap", experiment="unit", config={}, seed=0, rerun="live")
    with rec:
        rec.metrics("/eval", rmse=1.0)
    assert rec.rrd_path is None and not list(tmp_path.glob("*.rrd"))  # no Rerun output, the MCAP log whole
    assert [r.values["rmse"] for r in LogReader(tmp_path / "log.mcap").read("/eval")] == [1.0]


def test_a_log_written_and_read_without_rerun_does_not_import_it(tmp_path):
    """Rerun is imported when a view logs (about half a second), not by ``rskills.logs`` or a replay's options."""
    code = ("import sys; import rskills.logs, rskills.logs.replay, rskills.figures.replay; "
            "from rskills.logs import LogReader, Recorder; from rskills.logs.rerun_view import child; "
            f"path = {str(tmp_path / 'log.mcap')!r}; "
            "rec = Recorder(path, experiment='unit', config={}, seed=0); rec.metrics('/eval', rmse=1.0); rec.close(); "
            "assert LogReader(path).metrics('/eval'); print('rerun' in sys.modules); "
            "child('world', 'a b'); print('rerun' in sys.modules)")
    root = Path(__file__).resolve().parents[2]
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=root, timeout=120,
                            env={**os.environ, "PYTHONPATH": str(root), "MUJOCO_GL": "egl"})
    assert result.returncode == 0, result.stderr
    assert result.stdout.split() == ["False", "True"]
