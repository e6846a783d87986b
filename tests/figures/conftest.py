"""Fixtures of the figure tests: one short striker run (recorded at the full rate) shared by the module's tests."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

os.environ.setdefault("MUJOCO_GL", "egl")  # before mujoco is imported: offscreen rendering
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "experiments"))  # `paths`: runs as the CLI does

SHORT_PLAY = ("experiment=play", "experiment.epochs=1", "experiment.train_throws=4", "experiment.test_throws=6",
              "logging.progress=false")


@pytest.fixture(scope="session")
def play_run(tmp_path_factory):
    """A LogReader of a short ``play`` run: demonstrations, one epoch of 4 exploration and 6 test throws."""
    from paths import run

    return run(tmp_path_factory.mktemp("play") / "run", *SHORT_PLAY)
