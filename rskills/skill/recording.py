"""Recorders for the loop: :class:`Thinned`, which keeps every ``every``-th sample of a planned swing.

A recorder is anything with :class:`rskills.logs.Recorder`'s methods (``trajectory``, ``arrays``, ``trial``,
``begin_trial``, ``metrics``, ``learner_sample``); the skill layer only calls them.
"""

from __future__ import annotations

import numpy as np


class Thinned:
    """A recorder for one trial that also keeps only every ``every``-th sample (and the last) of the planned swing.

    The planned swing (1 kHz, recomputable from the trial's goal) is most of a recorded trial's bytes; every other
    record goes to ``rec`` unchanged (``run_trial`` thins the executed trajectory itself).
    """

    def __init__(self, rec, every: int) -> None:
        self.rec, self.every = rec, every

    def trajectory(self, topic: str, t, q, qd=None, qdd=None, **options) -> None:
        t = np.asarray(t)
        if options.get("kind") != "planned" or len(t) == 0:
            self.rec.trajectory(topic, t, q, qd, qdd, **options)
            return
        keep = np.unique(np.r_[np.arange(0, len(t), self.every), len(t) - 1])
        self.rec.trajectory(topic, t[keep], np.asarray(q)[keep], None if qd is None else np.asarray(qd)[keep],
                            None if qdd is None else np.asarray(qdd)[keep], **options)

    def __getattr__(self, name: str):
        return getattr(self.rec, name)
