"""A replay made for looking: :func:`rskills.logs.replay.replay` with what only the run's MJCF can draw.

``python -m rskills.figures replay RUN [--save [OUT.rrd]] [--addr HOST:PORT] [--trial N] [--camera-trials N]``
(``make replay``; the viewer, the address, where ``--save`` writes and ``--trial`` are :mod:`rskills.logs.replay`'s).
On top of the log's records (:mod:`rskills.logs.rerun_view`: trial timelines, joint panels one swing at a time,
learning curves), a striker run's replay gets

- the arm as solids: the capsules and cylinders of its MJCF (rebuilt from the log's config,
  :mod:`rskills.figures.scene`), posed by the logged executed joints (forward kinematics, nothing simulated);
- a camera stream ``camera/mujoco``: MuJoCo's rendering of the last ``N`` recorded trials (and the one Fig. 1
  shows, and ``--trial``'s), frame by frame at :data:`CAMERA_FPS` of simulated time, beside the 3D view.

The live view of a striker run (``logging.rerun=live``) gets the same, as the run goes (:func:`view_options`: the
arm's solids, and every recorded trial's camera frames rendered when the trial ends), through the same
:class:`~rskills.logs.rerun_view.RerunView`.
"""

from __future__ import annotations

import argparse
import sys
import warnings
from pathlib import Path

import mujoco
import numpy as np

import rskills.logs.replay as log_replay
from rskills.figures.scene import Camera, RenderError, Scene, trial_frames
from rskills.figures.trials import RecordedTrial, from_records, pick_trial, recorded_indices, recorded_trial
from rskills.logs import LogReader, Record, Trial
from rskills.logs.rerun_view import RerunView, Solids
from rskills.sim import world

CAMERA_FPS = 30.0
"""Camera frames per second of simulated time."""
CAMERA_SIZE = (240, 320)
"""Height and width [px] of a camera frame."""
CAMERA_TRIALS = 6
"""Recorded trials rendered into the camera stream by default (the last ones, and the one Fig. 1 shows)."""


def arm_solids(scene: Scene):
    """``arm(q)``: the capsules and cylinders of the arm's MJCF geoms (its chain of bodies, ``robot.names.bodies``,
    and their descendants) at joints ``q`` (K, 6) [rad]. Other geom types (the Jaco's meshes) are not drawn."""
    model = scene.model
    chain = {int(b) for b in scene.index.chain}
    bodies = set(chain)
    for b in range(model.nbody):  # the chain's descendants too (the hand, the paddle)
        parent = b
        while parent != 0 and parent not in chain:
            parent = int(model.body_parentid[parent])
        if parent in chain:
            bodies.add(b)
    kinds = {int(mujoco.mjtGeom.mjGEOM_CAPSULE): "capsule", int(mujoco.mjtGeom.mjGEOM_CYLINDER): "cylinder"}
    geoms = {kind: [g for g in range(model.ngeom) if int(model.geom_type[g]) == code
                    and int(model.geom_bodyid[g]) in bodies] for code, kind in kinds.items()}

    def solids(q: np.ndarray) -> list[Solids]:
        out = []
        for kind, ids in geoms.items():
            if not ids:
                continue
            half = model.geom_size[ids, 1]
            poses = np.empty((len(q), len(ids), 3))
            quats = np.empty((len(q), len(ids), 4))
            for k, qk in enumerate(q):
                scene.pose(qk)
                for j, g in enumerate(ids):
                    xmat = scene.data.geom_xmat[g].reshape(3, 3)
                    quat = np.empty(4)
                    mujoco.mju_mat2Quat(quat, scene.data.geom_xmat[g])
                    quats[k, j] = (*quat[1:], quat[0])
                    # a Rerun capsule starts at its translation; MuJoCo's is centred on the geom
                    poses[k, j] = scene.data.geom_xpos[g] - (xmat[:, 2] * half[j] if kind == "capsule" else 0.0)
            out.append(Solids(kind, 2 * half, model.geom_size[ids, 0],
                              np.round(255 * model.geom_rgba[ids, :3]).astype(np.uint8), poses, quats))
        return out

    return solids


def camera_trials(reader: LogReader, n: int = CAMERA_TRIALS) -> list[int]:
    """The last ``n`` recorded trials and the one Fig. 1 shows, in order."""
    recorded = recorded_indices(reader)
    chosen = set(recorded[-n:]) if n > 0 else set()
    try:
        chosen.add(pick_trial(reader))
    except LookupError:
        pass
    return sorted(chosen)


def log_camera(view: RerunView, scene: Scene, camera: Camera, trial: RecordedTrial, fps: float = CAMERA_FPS) -> None:
    """Render ``trial`` at ``fps`` frames per second of simulated time into the view's ``camera/mujoco``."""
    times = np.arange(0.0, trial.duration + 1e-9, 1.0 / fps)
    view.log_images("camera/mujoco", trial.time + times, trial_frames(scene, camera, trial, times),
                    name="camera (MuJoCo)")


def camera_stream(scene: Scene, trials: list[int], size: tuple[int, int] = CAMERA_SIZE, fps: float = CAMERA_FPS):
    """``extra(view, log)`` for :func:`rskills.logs.replay.replay`: renders ``trials`` into ``camera/mujoco``."""

    def extra(view: RerunView, log: LogReader) -> None:
        with Camera(scene, *size, shadows=False) as camera:
            for index in trials:
                log_camera(view, scene, camera, recorded_trial(log, index), fps)

    return extra


class LiveCamera:
    """``on_trial`` for a live :class:`~rskills.logs.rerun_view.RerunView`: renders each recorded trial (one with
    an executed swing) into ``camera/mujoco`` when it ends, all with one :class:`Camera` (a MuJoCo GL renderer),
    made at the first recorded trial and freed by :meth:`close` (the view's ``on_close``, at the run's end). Where
    MuJoCo cannot render (no EGL), it warns once and the run goes on without the camera: the view is optional, the
    log is what matters."""

    def __init__(self, scene: Scene, size: tuple[int, int] = CAMERA_SIZE, fps: float = CAMERA_FPS) -> None:
        self.scene, self.size, self.fps = scene, size, fps
        self.camera: Camera | None = None
        self.failed = False

    def __call__(self, view: RerunView, trial: Trial, records: dict[str, Record]) -> None:
        try:
            recorded = from_records(trial, records)
        except LookupError:  # not recorded, or no swing executed
            return
        if self.failed:
            return
        try:
            if self.camera is None:
                self.camera = Camera(self.scene, *self.size, shadows=False)
            log_camera(view, self.scene, self.camera, recorded, self.fps)
        except RenderError as error:
            self.failed = True
            self.close()
            warnings.warn(f"the live view goes on without its camera: {error}", RuntimeWarning, stacklevel=2)

    def close(self) -> None:
        """Free the renderer, if one was made."""
        camera, self.camera = self.camera, None
        if camera is not None:
            camera.close()


def view_options(config: dict) -> dict:
    """``arm``, ``on_trial`` and ``on_close`` of a live view of the run with the resolved ``config`` (its robot's
    MJCF): the arm's solids and a :class:`LiveCamera`; none if the run is not of the simulated arm."""
    try:
        scene = Scene.from_config(config)
    except ValueError:
        return {}
    camera = LiveCamera(scene)
    return {"arm": arm_solids(scene), "on_trial": camera, "on_close": camera.close}


def options(run: str | Path, camera_trials_n: int = CAMERA_TRIALS, trial: int | None = None) -> dict:
    """``arm`` and ``extra`` for :func:`rskills.logs.replay.replay` when ``run`` is a striker run (its config names a
    simulated robot and it recorded trials; ``extra`` only then); none for the others (an imitation figure).
    ``trial``, if recorded, is among the camera's trials."""
    log = LogReader(log_replay.resolve_log(run))
    try:
        scene = Scene.from_config(log.config())
    except ValueError:  # not a run of the simulated arm
        return {}
    trials = camera_trials(log, camera_trials_n)
    if trial is not None and trial in recorded_indices(log):
        trials = sorted({*trials, trial})
    return {"arm": arm_solids(scene), "extra": camera_stream(scene, trials) if trials else None}


def replay(run: str | Path, save: Path | None = None, camera_trials_n: int = CAMERA_TRIALS,
           trial: int | None = None) -> Path | None:
    """Replay ``run`` (directory or ``.mcap``) into the ``.rrd`` file ``save`` (a viewer if None) with the arm's
    solids and the camera stream when it is a striker run; opening on ``trial``'s own timeline if given."""
    return log_replay.replay(run, save, scene=world.scene_boxes(), trial=trial, **options(run, camera_trials_n, trial))


def _count(text: str) -> int:
    """An argparse type: an integer ≥ 0."""
    value = int(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {value}")
    return value


def main(argv: list[str] | None = None) -> int:
    extra = argparse.ArgumentParser(add_help=False)
    extra.add_argument("--camera-trials", type=_count, default=CAMERA_TRIALS, metavar="N",
                       help="the last N recorded trials get the camera stream (default %(default)s)")
    try:
        return log_replay.main(argv, world.scene_boxes(),
                               lambda args: options(args.run, args.camera_trials, args.trial),
                               prog="python -m rskills.figures replay", parents=[extra])
    except RenderError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
