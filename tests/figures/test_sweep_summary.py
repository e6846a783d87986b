"""The sweep summary's status column comes from each run's status file (finished, interrupted, failed), and a job
the sweep asked for without a run is missing."""

import csv
import math

import yaml

from rskills.figures import sweep_summary
from rskills.figures.sweep_summary import FAILED, FINISHED, INTERRUPTED, MISSING, summarize
from rskills.logs import Recorder, Trial
from rskills.logs import status as run_status


def make_run(sweep_dir, lam, seed, status, *, log=True, close=True):
    """A job directory of ``sweep_dir``: a real log of 2 trials and one epoch (not ``close``: cut before its end
    record, as a killed run leaves it), config.yaml, and the status file's line ``status`` (None: no status file)."""
    run_dir = sweep_dir / f"learner.lam={lam},seed={seed}"
    run_dir.mkdir(parents=True)
    config = {"learner": {"lam": lam}, "seed": seed}
    (run_dir / "config.yaml").write_text(yaml.safe_dump(config))
    if log:
        rec = Recorder(run_dir / "log.mcap", experiment="fig9", config=config, seed=seed)
        for index in range(2):
            rec.write(Trial("/trials", float(index), index, {"hit": 1.0, "success": 0.0}))
        rec.metrics("/epoch", time=2.0, epoch=1, test_success_rate=0.5, test_return_rate=0.75, test_hit_rate=1.0)
        rec.close()
        if not close:
            path = run_dir / "log.mcap"
            data = path.read_bytes()
            path.write_bytes(data[: data.index(b"run_end") - 16])
    if status is not None:
        run_status.write(run_dir, status)
    return run_dir


def test_the_status_column_comes_from_each_runs_status_file(tmp_path):
    make_run(tmp_path, 0.1, 0, run_status.COMPLETE)
    make_run(tmp_path, 0.1, 1, "interrupted: SIGTERM")  # stopped: its log is closed, not as complete
    make_run(tmp_path, 1.0, 0, "failed: ValueError: a bad thing", log=False)  # failed before its log
    make_run(tmp_path, 1.0, 1, run_status.RUNNING, close=False)  # killed: its status still says running
    make_run(tmp_path, 2.0, 1, "failed: RuntimeError: later")  # its log closed as complete, but it failed after
    (tmp_path / "multirun.yaml").write_text(yaml.safe_dump(
        {"hydra": {"overrides": {"task": ["experiment=fig9", "learner.lam=0.1,1.0,2.0", "seed=0,1"]}}}))
    rows = {(row.lam, row.seed): row for row in summarize(tmp_path)}
    assert {key: row.status for key, row in rows.items()} == {
        (0.1, 0): FINISHED, (0.1, 1): INTERRUPTED, (1.0, 0): FAILED, (1.0, 1): INTERRUPTED, (2.0, 1): FAILED,
        (2.0, 0): MISSING}
    assert rows[(0.1, 0)].reason == "" and rows[(0.1, 0)].wall_time_s >= 0 and rows[(0.1, 0)].trials == 2
    assert rows[(0.1, 0)].test_return_rate == 0.75
    assert rows[(0.1, 1)].reason == "interrupted: SIGTERM" and math.isnan(rows[(0.1, 1)].wall_time_s)
    assert rows[(1.0, 0)].reason == "failed: ValueError: a bad thing" and rows[(1.0, 0)].trials == 0
    assert rows[(1.0, 1)].reason == "running"
    assert sweep_summary.main([str(tmp_path)]) == 0
    with open(tmp_path / "summary.csv") as f:
        written = {(float(row["lam"]), int(row["seed"])): row["status"] for row in csv.DictReader(f)}
    assert written == {key: row.status for key, row in rows.items()}


def test_a_run_without_a_status_file_is_judged_by_its_log(tmp_path):
    make_run(tmp_path, 0.1, 0, None)  # closed as complete, no checkpoint
    make_run(tmp_path, 0.1, 1, None, close=False)
    assert {row.seed: row.status for row in summarize(tmp_path)} == {0: FINISHED, 1: INTERRUPTED}
