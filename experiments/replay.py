"""Replay a run's log in Rerun with the table and the net drawn: ``python -m experiments.replay RUN [--save out.rrd]``
(:mod:`rskills.logs.replay` with the simulator's scene, :func:`rskills.sim.world.scene_boxes`)."""

from __future__ import annotations

import sys

from rskills.logs.replay import main
from rskills.sim.world import scene_boxes

if __name__ == "__main__":
    sys.exit(main(scene=scene_boxes()))
