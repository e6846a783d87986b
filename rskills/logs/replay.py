"""Replay a run's MCAP log in Rerun: ``python -m rskills.logs.replay RUN [--save out.rrd]``.

``RUN`` is a run directory holding ``log.mcap``, or an ``.mcap`` file. With ``--save`` the recording is
written to a ``.rrd`` file (headless); otherwise a Rerun viewer is spawned.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import rerun as rr

from .reader import LogReader
from .rerun_view import RerunView

LOG_NAME = "log.mcap"


def resolve_log(run: str | Path) -> Path:
    """The MCAP file of ``run`` (a run directory or an ``.mcap`` path).

    Raises
    ------
    FileNotFoundError
        If there is no such file or directory, or the directory holds no ``log.mcap``.
    """
    run = Path(run)
    if run.is_dir():
        run = run / LOG_NAME
    if not run.is_file():
        raise FileNotFoundError(f"no run log at {run}")
    return run


def replay(mcap_path: str | Path, save: Path | None = None, scene: dict | None = None) -> Path | None:
    """Send every record of a log to Rerun, with the run's blueprint.

    Parameters
    ----------
    mcap_path : str or Path
        Run directory or ``.mcap`` file.
    save : Path, optional
        Write a ``.rrd`` file here instead of spawning a viewer.
    scene : dict, optional
        Static boxes of the scene (:class:`~rskills.logs.rerun_view.RerunView`); ``python -m experiments.replay``
        gives the table's and the net's.

    Returns
    -------
    Path or None
        ``save`` (None when a viewer was spawned).
    """
    log = LogReader(resolve_log(mcap_path))
    rec = rr.RecordingStream("rskills", recording_id=f"{log.experiment}-seed{log.seed}")
    if save is not None:
        save = Path(save)
        save.parent.mkdir(parents=True, exist_ok=True)
        rec.save(save)
    else:
        rec.spawn()
    view = RerunView(rec, scene)
    records = [r for topic in log.topics() for r in log.read(topic)]
    for record in sorted(records, key=lambda r: r.time):
        view.log(record)
    view.send_blueprint()
    rec.flush()
    rec.disconnect()
    return save


def main(argv: list[str] | None = None, scene: dict | None = None) -> int:
    """Command-line entry point (``scene``: see :func:`replay`)."""
    parser = argparse.ArgumentParser(prog="python -m rskills.logs.replay", description=__doc__.splitlines()[0])
    parser.add_argument("run", help="run directory (holding log.mcap) or .mcap file")
    parser.add_argument("--save", type=Path, default=None, help="write this .rrd file instead of a viewer")
    args = parser.parse_args(argv)
    out = replay(args.run, args.save, scene)
    if out is not None:
        print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
