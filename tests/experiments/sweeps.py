"""A small Fig. 9 sweep run through the CLI with each launcher, optionally with one of its jobs killed."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from paths import ROOT

from rskills.logs import LogReader

SMALL = ("experiment=fig9", "experiment.final_throws=0",
         "experiment.epochs=2", "experiment.train_throws=5", "experiment.test_throws=5",
         "experiment.demonstrations=2", "learner.lam=0.1,1.0", "seed=0,1", "logging.progress=false",
         "logging.chunk_size=2048")
"""2 λ × 2 seeds × 2 epochs of 5 exploration and 5 test throws (plus epoch 0), 2 demonstrations."""
JOBS = 4
LAUNCHERS = {
    "basic": (),
    "joblib": ("hydra/launcher=joblib", "hydra.launcher.n_jobs=2"),
    "submitit_local": ("hydra/launcher=submitit_local", "hydra.launcher.array_parallelism=2"),
    # no retry: a killed job is then left for the rerun, as on the other launchers
    "ray": ("hydra/launcher=ray", "hydra.launcher.local.num_cpus=2", "hydra.launcher.remote.max_retries=0"),
}


@dataclass
class Sweep:
    """A finished sweep process: its exit code, output, and the job killed in it (a directory name, or None)."""

    returncode: int
    output: str
    killed: str | None


def _children() -> dict[int, list[int]]:
    children: dict[int, list[int]] = {}
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        children.setdefault(int(fields[1]), []).append(int(stat.parent.name))
    return children


def _descendants(pid: int) -> list[int]:
    children, found, todo = _children(), [], [pid]
    while todo:
        found.append(todo.pop())
        todo += children.get(found[-1], [])
    return found


def _writer_of(path: Path, root: int) -> int | None:
    """The process under ``root`` (itself included) that has ``path`` open."""
    for pid in _descendants(root):
        try:
            if any(os.readlink(fd) == str(path) for fd in Path(f"/proc/{pid}/fd").iterdir()):
                return pid
        except OSError:  # gone, or not ours
            continue
    return None


def _kill_a_job(proc: subprocess.Popen, out: Path, deadline: float) -> str | None:
    """SIGKILL the process of the first job seen with a checkpoint (an epoch done) but no ``done``."""
    while proc.poll() is None and time.monotonic() < deadline:
        for job in sorted(out.glob("*/checkpoint.npz")):
            pid = None if (job.parent / "done").exists() else _writer_of(job.parent / "log.mcap", proc.pid)
            if pid is not None:
                os.kill(pid, signal.SIGKILL)
                return job.parent.name
        time.sleep(0.01)
    return None


def sweep(out: Path, launcher: str, *extra: str, kill: bool = False, timeout: float = 600) -> Sweep:
    """Run the small sweep into ``out`` with ``launcher`` (a key of :data:`LAUNCHERS`); ``kill``: kill one job."""
    out.mkdir(parents=True, exist_ok=True)
    command = [sys.executable, "-m", "experiments.run", "-m", *SMALL, f"hydra.sweep.dir={out}",
               *LAUNCHERS[launcher], *extra]
    with open(out / "sweep.out", "w") as log:
        proc = subprocess.Popen(command, cwd=ROOT, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        try:
            killed = _kill_a_job(proc, out, time.monotonic() + timeout) if kill else None
            proc.wait(timeout=timeout)
        finally:
            if proc.poll() is None:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait()
    return Sweep(proc.returncode, (out / "sweep.out").read_text(), killed)


def logs(out: Path) -> dict[str, LogReader]:
    """Each job's log, by job directory name."""
    return {path.parent.name: LogReader(path) for path in sorted(out.glob("*/log.mcap"))}
