"""The submitit_local launcher keeps ``array_parallelism`` jobs running: the next starts as soon as one ends."""

import pytest
from omegaconf import OmegaConf

pytest.importorskip("hydra_plugins.hydra_submitit_launcher")
from hydra_plugins.rskills_launchers import submitit_launcher  # noqa: E402


class FakeJob:
    """A job that ends after ``checks`` calls of ``done``."""

    def __init__(self, events, idx, checks):
        self.events, self.idx, self.checks = events, idx, checks

    def done(self):
        self.checks -= 1
        if self.checks == 0:
            self.events.append(("end", self.idx))
        return self.checks <= 0

    def results(self):
        return [f"result {self.idx}"]


class FakeExecutor:
    def __init__(self, events, checks):
        self.events, self.checks = events, checks

    def submit(self, function, overrides, key, idx, job_id, state):
        self.events.append(("start", idx))
        return FakeJob(self.events, idx, self.checks[idx])


def test_the_local_launcher_starts_a_job_when_one_ends_not_in_waves(tmp_path, monkeypatch):
    events = []
    launcher = submitit_launcher.LocalLauncher(array_parallelism=2, submitit_folder=str(tmp_path / "s"))
    launcher.config = OmegaConf.create({"hydra": {"sweep": {"dir": str(tmp_path / "sweep")}}})
    checks = {10: 6, 11: 1, 12: 1, 13: 2}  # job 10 runs long; 11 ends first
    monkeypatch.setattr(launcher, "_executor", lambda params: FakeExecutor(events, checks))
    monkeypatch.setattr(submitit_launcher, "POLL_S", 0.0)

    results = launcher.launch([[f"seed={i}"] for i in range(4)], initial_job_idx=10)

    assert results == [f"result {i}" for i in range(10, 14)]  # in the sweep's order, whatever ended first
    assert events.index(("start", 12)) < events.index(("end", 10))  # waves of 2 would wait for job 10
    running = peak = 0
    for kind, _ in events:
        running += 1 if kind == "start" else -1
        peak = max(peak, running)
    assert peak == 2
