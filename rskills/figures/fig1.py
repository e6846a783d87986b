"""Fig. 1: a table-tennis swing in the simulation environment, rendered by MuJoCo from a logged trial.

A filmstrip of :data:`FRAMES` frames from the swing's start to the hit of the trial :func:`~rskills.figures.trials.
pick_trial` chooses (the best successful test trial of the run's last epoch): the world the run used, posed by the
logged executed joints and ball (nothing is simulated), the ball ringed by a translucent halo, with its logged path
drawn, solid up to each frame's time.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from rskills.figures.scene import Camera, Scene, trial_frames
from rskills.figures.trials import pick_trial, recorded_trial
from rskills.logs import LogReader

FRAMES = 5
"""Frames of the filmstrip, evenly spaced from the swing's start to the hit."""
SIZE = (360, 480)
"""Height and width [px] of one frame."""


def frame_times(t_start: float, t_hit: float, n: int = FRAMES) -> np.ndarray:
    """``n`` instants [s] from the swing's start to the hit, both included."""
    return np.linspace(t_start, t_hit, n)


def draw(readers: list[LogReader]) -> Figure:
    reader = readers[0]
    trial = recorded_trial(reader, pick_trial(reader))
    scene = Scene.from_config(reader.config())
    times = frame_times(trial.t_start, trial.t_hit)
    with Camera(scene, *SIZE) as camera:
        frames = trial_frames(scene, camera, trial, times)
    fig, axes = plt.subplots(1, len(frames), figsize=(3.0 * len(frames), 2.7))
    for k, (ax, frame, t) in enumerate(zip(axes, frames, times)):
        ax.imshow(frame)
        ax.set_axis_off()
        what = "swing starts" if k == 0 else "hit" if k == len(frames) - 1 else ""
        ax.set_title(f"t = {t:.2f} s" + (f" ({what})" if what else ""), fontsize=9)
    o = trial.outcome
    fig.suptitle(f"Fig. 1 — a logged swing ({reader.experiment} run, seed {reader.seed}, trial {trial.index}: "
                 f"test throw of epoch {o['epoch']}, {'success' if o['success'] else 'miss'}, cost "
                 f"{o['cost']:.3f}); the ball ringed, its logged path in orange", fontsize=10)
    fig.tight_layout()
    return fig
