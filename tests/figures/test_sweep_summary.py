"""The sweep summary: the status column from each run's status file (finished, interrupted, failed), a job the
sweep asked for without a run is missing; and the lines per state source and λ, last epoch against the final set
with the binomial noise."""

import csv
import math

import yaml

from rskills.figures import sweep_summary
from rskills.figures.sweep_summary import FAILED, FINISHED, INTERRUPTED, MISSING, RunSummary, grouped, summarize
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


def summary(seed, source, test, final, status=FINISHED):
    return RunSummary(job=f"s{seed}", lam=1.0, seed=seed, status=status, state_source=source, evaluation="test",
                      epochs=25, test_success_rate=test, final_success_rate=final, test_throws=50, final_throws=200)


def test_the_final_set_is_set_beside_the_last_epoch_with_its_binomial_standard_error():
    rows = [summary(0, "ekf", 0.8, 0.9), summary(1, "ekf", 0.9, 0.9), summary(2, "ekf", 0.1, 0.1, INTERRUPTED),
            summary(0, "launch", 0.5, 0.5)]
    ekf, launch = grouped(rows)
    assert ekf.startswith("ekf λ=1.0: test success at epoch 25 0.850 ± 0.050") and "seeds [0, 1]" in ekf
    noise = math.sqrt(0.8 * 0.2 / 50 + 0.9 * 0.1 / 200 + 0.9 * 0.1 / 50 + 0.9 * 0.1 / 200) / 2
    assert f"final − last epoch +0.050 (binomial s.e. {noise:.3f})" in ekf
    assert launch.startswith("launch λ=1.0") and "final set 0.500 ± 0.000" in launch
    no_final = summary(0, "ekf", 0.8, math.nan)
    assert "final" not in grouped([no_final])[0]
    assert grouped([]) == []


def test_the_success_per_epoch_is_read_from_the_finished_runs_logs(tmp_path):
    make_run(tmp_path, 0.1, 0, run_status.COMPLETE)
    make_run(tmp_path, 0.1, 1, run_status.COMPLETE)
    make_run(tmp_path, 0.1, 2, "interrupted: SIGTERM")  # not among the runs of the table
    head, rule, row = sweep_summary.per_epoch(tmp_path, [0, 1])
    assert head == "| state | λ | runs | epoch 0 | epoch 1 |" and rule == "|---|---|---|---|---|"
    assert row == "| None | 0.1 | 2 | – | 0.500 ± 0.000 |"  # no run logged epoch 0
