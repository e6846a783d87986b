"""Replay a run's MCAP log in Rerun: ``python -m rskills.logs.replay RUN [--save [OUT.rrd]] [--addr HOST:PORT]
[--trial N]``.

``RUN`` is a run directory holding ``log.mcap``, or an ``.mcap`` file. Without ``--save`` the recording goes to a
viewer at ``--addr`` (default 127.0.0.1:9876: one listening there, or the venv's viewer started there,
:mod:`rskills.logs.viewer`); where no viewer window can open (no display) it is written to the run's
``replay.rrd`` instead, and the command says how to open it. With ``--save`` it is written to a ``.rrd`` file: the
run's ``replay.rrd`` by default, a bare file name goes into the run's directory, a path is taken as it is. With
``--trial N`` the viewer opens on recorded trial N's own timeline (its swing, scene and camera against the time since
its throw, :meth:`~rskills.logs.rerun_view.RerunView.blueprint`) rather than on the whole run's ``time``.
"""

from __future__ import annotations

import argparse
import os
import sys
import warnings
from collections.abc import Callable, Sequence
from pathlib import Path

from . import viewer
from .reader import LogReader
from .rerun_view import ArmSolids, RerunView, TrialClock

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
           scene: dict | None = None, arm: ArmSolids | None = None,
           extra: Callable[[RerunView, LogReader], None] | None = None, trial: int | None = None) -> Path | None:
    """Send every record of a log to Rerun, with the run's blueprint.

    A run with ``/trials`` gets the trial timelines (:class:`~rskills.logs.rerun_view.TrialClock`). A striker run's
    whole replay opens paused at its last recorded swing's hit (:attr:`~rskills.logs.rerun_view.RerunView.opening_time`,
    the time panel's selection; a viewer's cursor is set there by :func:`rskills.logs.viewer.seek`), not at the end
    of ``time``, where the unrecorded last trials (a final set) leave the joint panels empty.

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
    arm : ArmSolids, optional
        Draws the arm from its executed joints (the caller knows its geometry; e.g. :mod:`rskills.figures.replay`).
    extra : callable, optional
        ``extra(view, log)`` logs more (e.g. rendered camera frames) after the records, before the blueprint.
    trial : int, optional
        Open on this recorded trial's own timeline (default: the whole run's ``time``).

    Returns
    -------
    Path or None
        ``save`` (None when the recording went to a viewer).

    Raises
    ------
    rskills.logs.viewer.ViewerUnavailable
        Without ``save``, if no viewer listens at ``address`` and none can start.
    ValueError
        If ``trial`` was not recorded.
    """
    log = LogReader(resolve_log(mcap_path))
    if trial is not None and trial not in {r.index for r in log.trials()}:
        raise ValueError(f"{log.path}: no trial {trial} in /trials")
    import rerun as rr  # here, not at the top: importing this module (a run's live view does) does not import it

    rec = rr.RecordingStream("rskills", recording_id=f"{log.experiment}-seed{log.seed}")
    if save is not None:
        save = Path(save)
        save.parent.mkdir(parents=True, exist_ok=True)
        rec.save(save)
    else:
        viewer.spawn(rec, address)
    clock = TrialClock.from_trials(log.trials()) if "/trials" in log.topics() else None
    view = RerunView(rec, scene, clock=clock, arm=arm)
    records = [r for topic in log.topics() for r in log.read(topic)]
    for record in sorted(records, key=lambda r: r.time):
        view.log(record)
    if extra is not None:
        extra(view, log)
    try:
        view.send_blueprint(trial, opening=True)
    finally:
        rec.flush()
        rec.disconnect()
    if save is None and trial is None and view.opening_time is not None \
            and not viewer.seek(address, "time", view.opening_time):
        warnings.warn(f"the viewer at {address} did not take the time cursor: the last recorded swing is at "
                      f"{view.opening_time:.2f} s on `time` (the time panel's selection)", RuntimeWarning, stacklevel=2)
    return save


def main(argv: list[str] | None = None, scene: dict | None = None,
         options: Callable[[argparse.Namespace], dict] | None = None, prog: str = "python -m rskills.logs.replay",
         parents: Sequence[argparse.ArgumentParser] = ()) -> int:
    """Command-line entry point (``scene``: see :func:`replay`); ``options(args)`` gives :func:`replay` its ``arm``
    and ``extra`` from the parsed arguments, among them those of ``parents`` (a caller that knows the run's MJCF:
    ``python -m rskills.figures replay``)."""
    parser = argparse.ArgumentParser(prog=prog, description=__doc__.splitlines()[0], parents=list(parents))
    parser.add_argument("run", help="run directory (holding log.mcap) or .mcap file")
    parser.add_argument("--save", nargs="?", const="", default=None, metavar="OUT.rrd",
                        help=f"write a .rrd file instead of sending to a viewer (default: the run's {REPLAY_NAME}; "
                             "a bare name goes into the run's directory)")
    parser.add_argument("--addr", default=viewer.DEFAULT_ADDRESS, help="the viewer's host:port (default %(default)s)")
    parser.add_argument("--trial", type=int, default=None, metavar="N",
                        help="open on recorded trial N's own timeline (time since its throw)")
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
    more = options(args) if options is not None else {}
    try:
        out = replay(args.run, save, args.addr, scene, trial=args.trial, **more)
    except viewer.ViewerUnavailable as error:
        save = save_path(args.run)
        print(f"no viewer ({error}): writing {save} instead")
        out = replay(args.run, save, scene=scene, trial=args.trial, **more)
    except ValueError as error:  # a trial that was not recorded
        parser.error(str(error))
    if out is not None:
        print(f"wrote {out}; open it with `{viewer.executable_hint()} {out}` on a machine with a display")
    else:
        print(f"sent to the viewer at {args.addr}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
