"""Trial videos: a logged trial rendered by MuJoCo (:mod:`rskills.figures.scene`) and written as an MP4.

``python -m rskills.figures video RUN [--trial N|last] [--out PATH]`` (default: the trial Fig. 1 shows; ``last``: the
last recorded test trial; written to ``RUN/trial-N.mp4``). Frames are the logged executed joints and ball at
:data:`FPS` frames per second of video, :data:`SPEED` × real time, from the throw to the end of the recording; the
ball's logged path is drawn. The MP4 is H.264 through the ffmpeg binary that ``imageio-ffmpeg`` ships in its wheel.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from rskills.figures.scene import Camera, RenderError, Scene, trial_frames
from rskills.figures.trials import RecordedTrial, last_test_trial, pick_trial, recorded_trial
from rskills.logs import LogReader

FPS = 30
"""Frames per second of the video."""
SPEED = 0.25
"""Playback speed (slow motion: a 1 s trial plays in 4 s)."""
SIZE = (480, 640)
"""Height and width [px] of a frame (multiples of 16, as H.264's macroblocks want)."""


def frame_times(trial: RecordedTrial, fps: float = FPS, speed: float = SPEED) -> np.ndarray:
    """Simulated instants [s since the throw] of the video's frames, from 0 to the trial's last sample."""
    if not (fps > 0 and speed > 0):
        raise ValueError(f"fps and speed must be positive, got {fps} and {speed}")
    step = speed / fps
    return np.arange(0.0, trial.duration + 1e-9, step)


def render_trial(reader: LogReader, trial: RecordedTrial, times: np.ndarray, size: tuple[int, int] = SIZE
                 ) -> list[np.ndarray]:
    """RGB frames (height, width, 3) uint8 of ``trial`` at ``times`` (N,) [s], in the run's world."""
    scene = Scene.from_config(reader.config())
    with Camera(scene, *size) as camera:
        return trial_frames(scene, camera, trial, times)


def write_mp4(frames: list[np.ndarray], path: Path, fps: float = FPS) -> Path:
    """Write ``frames`` to an H.264 MP4 at ``path``."""
    import imageio.v2 as imageio  # imported here: only videos need it

    path.parent.mkdir(parents=True, exist_ok=True)
    with imageio.get_writer(path, fps=fps, codec="libx264", quality=8, macro_block_size=16,
                            ffmpeg_log_level="error") as writer:
        for frame in frames:
            writer.append_data(frame)
    return path


def trial_video(run: Path, index: int | str | None = None, out: Path | None = None, fps: float = FPS,
                speed: float = SPEED) -> Path:
    """Render trial ``index`` of the run at ``run`` (directory or ``.mcap``; default trial: :func:`pick_trial`,
    ``"last"``: :func:`last_test_trial`) to an MP4; returns its path (default ``<run dir>/trial-<index>.mp4``)."""
    path = run / "log.mcap" if run.suffix != ".mcap" else run
    reader = LogReader(path)
    if index == "last":
        index = last_test_trial(reader)
    elif index is None:
        index = pick_trial(reader)
    elif not isinstance(index, int):
        raise ValueError(f"--trial must be a trial index or 'last', got {index!r}")
    trial = recorded_trial(reader, index)
    frames = render_trial(reader, trial, frame_times(trial, fps, speed))
    return write_mp4(frames, out if out is not None else path.parent / f"trial-{index}.mp4", fps)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m rskills.figures video",
                                     description="Write an MP4 of a logged trial, rendered by MuJoCo.")
    parser.add_argument("run", type=Path, help="run directory (holding log.mcap) or .mcap file")
    parser.add_argument("--trial", type=lambda v: v if v == "last" else int(v), default=None,
                        help="trial index, or 'last' (the last recorded test trial); default: the best successful "
                        "test trial of the last epoch")
    parser.add_argument("--out", type=Path, default=None, help="MP4 path (default RUN/trial-N.mp4)")
    parser.add_argument("--fps", type=float, default=FPS)
    parser.add_argument("--speed", type=float, default=SPEED, help="playback speed (0.25: 4x slow motion)")
    args = parser.parse_args(argv)
    try:
        out = trial_video(args.run, args.trial, args.out, args.fps, args.speed)
    except (FileNotFoundError, LookupError, ValueError, RenderError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    print(f"wrote {out}")
    return 0
