"""A run directory's ``status`` file: one line that ``experiments.run`` rewrites as the run goes.

Its values: ``running`` while the run goes; then ``complete``, ``interrupted: SIGINT`` or ``interrupted: SIGTERM``
(the log is finished and readable), or ``failed: <error type>: <message>``. A run killed without a chance to
write (SIGKILL, out of memory, a lost node) leaves ``running``.
"""

from __future__ import annotations

from pathlib import Path

FILENAME = "status"
COMPLETE, RUNNING = "complete", "running"
INTERRUPTED, FAILED = "interrupted", "failed"
"""The prefixes of a stopped run's status (``interrupted: SIGTERM``, ``failed: ValueError: ...``)."""


def read(run_dir: Path) -> str | None:
    """The status line of the run in ``run_dir`` (None if it has no status file)."""
    path = Path(run_dir) / FILENAME
    return path.read_text().strip() if path.is_file() else None


def write(run_dir: Path, status: str) -> None:
    """Set the status of the run in ``run_dir``."""
    (Path(run_dir) / FILENAME).write_text(status + "\n")
