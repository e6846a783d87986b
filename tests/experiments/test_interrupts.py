"""SIGTERM or Ctrl-C during any experiment leaves a finished, readable log and a status that says so; a rerun says
whether it resumes or redoes the run."""

import signal
import subprocess
import sys
import time

import pytest
from paths import ROOT, compose

import experiments.run
from experiments.run import run_experiment
from rskills.logs import LogReader
from rskills.logs.resume import RunDirectory

LONG = ("experiment=lambda_sweep", "experiment.samples=100000", "logging.progress=false")
"""A run of minutes (killed after seconds)."""


def wait_for(condition, timeout: float = 120.0) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < deadline, "timed out"
        time.sleep(0.05)


def test_sigterm_leaves_a_readable_log_and_the_status_interrupted(tmp_path, caplog):
    run_dir = tmp_path / "run"
    process = subprocess.Popen([sys.executable, "-m", "experiments.run", *LONG, f"hydra.run.dir={run_dir}"],
                               cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        wait_for(lambda: (run_dir / "status").is_file() and (run_dir / "status").read_text() == "running\n")
        time.sleep(1.0)  # into the learning loop
        assert process.poll() is None, process.stderr.read()
        process.send_signal(signal.SIGTERM)
        _, err = process.communicate(timeout=60)
    finally:
        if process.poll() is None:
            process.kill()
    assert process.returncode == 128 + signal.SIGTERM
    assert "stopped by SIGTERM" in err.strip().splitlines()[-1]
    assert (run_dir / "status").read_text() == "interrupted: SIGTERM\n"
    log = LogReader(run_dir / "log.mcap")
    assert not log.truncated  # finished: summary and footer written, nothing lost
    assert log.metadata()["run_end"]["status"] == "interrupted: Terminated"

    with caplog.at_level("WARNING", logger="experiments.run"):
        run_experiment(compose("experiment=lambda_sweep", "experiment.samples=20", "experiment.evaluate_every=10",
                               "logging.progress=false"), run_dir)
    assert "did not complete (interrupted: SIGTERM); redoing it from the start (sparsification runs do not " \
           "resume)" in caplog.text
    assert (run_dir / "status").read_text() == "complete\n"


TINY = ("experiment=fig9", "experiment.final_throws=0",
        "experiment.epochs=2", "experiment.train_throws=2", "experiment.test_throws=2",
        "experiment.demonstrations=2", "logging.progress=false", "logging.chunk_size=2048")


def test_ctrl_c_in_the_striker_resumes_and_says_so(tmp_path, monkeypatch, caplog):
    save = RunDirectory.save

    def save_then_ctrl_c(self, state, arrays):
        save(self, state, arrays)
        if state["epoch"] == 1:
            raise KeyboardInterrupt

    with monkeypatch.context() as m:
        m.setattr(RunDirectory, "save", save_then_ctrl_c)
        with pytest.raises(KeyboardInterrupt):
            run_experiment(compose(*TINY), tmp_path)
    assert (tmp_path / "status").read_text() == "interrupted: SIGINT\n"
    assert LogReader(tmp_path / "log.mcap").metadata()["run_end"]["status"] == "interrupted: KeyboardInterrupt"
    with caplog.at_level("WARNING", logger="experiments.run"):
        run_experiment(compose(*TINY), tmp_path)
    assert "did not complete (interrupted: SIGINT); resuming it after epoch 1" in caplog.text
    assert (tmp_path / "status").read_text() == "complete\n" and (tmp_path / "done").exists()


def test_a_failed_run_says_failed(tmp_path, monkeypatch):
    def boom(*args):
        raise RuntimeError("simulated failure")

    monkeypatch.setitem(experiments.run.RUNNERS, "imitation", boom)
    with pytest.raises(RuntimeError):
        run_experiment(compose("experiment=fig4"), tmp_path)
    assert (tmp_path / "status").read_text() == "failed: RuntimeError: simulated failure\n"
    assert LogReader(tmp_path / "log.mcap").metadata()["run_end"]["status"] == "failed: RuntimeError"
