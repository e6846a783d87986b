"""Replay a run's MCAP log in Rerun: ``python -m rskills.logs.replay RUN [--save [OUT.rrd]] [--addr HOST:PORT]``.

``RUN`` is a run directory holding ``log.mcap``, or an ``.mcap`` file. Without ``--save`` the recording goes to a
viewer at ``--addr`` (default 127.0.0.1:9876: one listening there, or the venv's viewer started there,
:mod:`rskills.logs.viewer`); where no viewer window can open (no display) it is written to the run's
``replay.rrd`` instead, and the command says how to open it. With ``--save`` it is written to a ``.rrd`` file: the
run's ``replay.rrd`` by default, a bare file name goes into the run's directory, a path is taken as it is.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

import rerun as rr

from . import viewer
from .reader import LogReader
from .rerun_view import RerunView

LOG_NAME = "log.mcap"
REPLAY_NAME = "replay.rrd"
"""The default ``.rrd`` file of a replay, in the run's directory."""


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


def save_path(run: str | Path, save: str | Path | None = None) -> Path:
    """Where ``--save`` writes for ``run``: the run's :data:`REPLAY_NAME`, ``save`` in the run's directory if it is a
    bare file name, else ``save`` itself."""
    directory = resolve_log(run).parent
    if save is None:
        return directory / REPLAY_NAME
    return Path(save) if "/" in str(save) or os.sep in str(save) else directory / save


def replay(mcap_path: str | Path, save: Path | None = None, address: str = viewer.DEFAULT_ADDRESS,
           scene: dict | None = None) -> Path | None:
    """Send every record of a log to Rerun, with the run's blueprint.

    Parameters
    ----------
    mcap_path : str or Path
        Run directory or ``.mcap`` file.
    save : Path, optional
        Write a ``.rrd`` file here instead of sending to a viewer.
    address : str
        ``"host:port"`` of the viewer (used without ``save``).
    scene : dict, optional
        Static boxes of the scene (:class:`~rskills.logs.rerun_view.RerunView`); ``python -m experiments.replay``
        gives the table's and the net's.

    Returns
    -------
    Path or None
        ``save`` (None when the recording went to a viewer).

    Raises
    ------
    rskills.logs.viewer.ViewerUnavailable
        Without ``save``, if no viewer listens at ``address`` and none can start.
    """
    log = LogReader(resolve_log(mcap_path))
    rec = rr.RecordingStream("rskills", recording_id=f"{log.experiment}-seed{log.seed}")
    if save is not None:
        save = Path(save)
        save.parent.mkdir(parents=True, exist_ok=True)
        rec.save(save)
    else:
        viewer.spawn(rec, address)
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
    parser.add_argument("--save", nargs="?", const="", default=None, metavar="OUT.rrd",
                        help=f"write a .rrd file instead of sending to a viewer (default: the run's {REPLAY_NAME}; "
                             "a bare name goes into the run's directory)")
    parser.add_argument("--addr", default=viewer.DEFAULT_ADDRESS, help="the viewer's host:port (default %(default)s)")
    args = parser.parse_args(argv)
    try:
        resolve_log(args.run)
        viewer.parse_address(args.addr)
    except (FileNotFoundError, ValueError) as error:
        parser.error(str(error))
    save = None if args.save is None else save_path(args.run, args.save or None)
    if save is None and not viewer.has_display() and not viewer.listening(args.addr):
        save = save_path(args.run)
        print(f"no display here (DISPLAY and WAYLAND_DISPLAY are unset), so no viewer window: writing {save} instead")
    try:
        out = replay(args.run, save, args.addr, scene)
    except viewer.ViewerUnavailable as error:
        save = save_path(args.run)
        print(f"no viewer ({error}): writing {save} instead")
        out = replay(args.run, save, scene=scene)
    if out is not None:
        print(f"wrote {out}; open it with `{viewer.executable_hint()} {out}` on a machine with a display")
    else:
        print(f"sent to the viewer at {args.addr}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
