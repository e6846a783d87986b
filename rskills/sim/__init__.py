"""The table-tennis simulator: one composed MJCF world, a fast raw-MuJoCo path, the dm_control task, a thrower.

Importing ``rskills.sim`` imports nothing else: each name below is imported from its module on first use.

* :func:`compile_world` (:mod:`~rskills.sim.entities`, the one model builder; frame and constants in
  :mod:`~rskills.sim.world`, each robot's spec beside its MJCF in :mod:`~rskills.sim.arm` and
  :mod:`~rskills.sim.jaco`, the registry in :mod:`~rskills.sim.robots`).
* :class:`Simulator` — raw ``MjModel``/``MjData`` for learning loops (:mod:`~rskills.sim.simulator`).
* :func:`make_env`, :class:`TableTennisTask`, :class:`TableTennisArena` — the composer environment (same model).
* :class:`Thrower`, :func:`test_set`, :func:`throw_set` — launch states and the fixed evaluation sets;
  :func:`fly_ball` — ball-only flights at 120 Hz.
* :func:`run_trial`, :class:`TrialRunner` — one trial: throw, swing, referee (:mod:`~rskills.sim.trial`);
  :class:`ArmController` (:mod:`~rskills.sim.control`), :func:`check_swing`, :class:`SwingRefused`
  (:mod:`~rskills.sim.swing_check`), :class:`CollisionChecker`, :class:`Referee`, :class:`TrialOutcome`;
  :func:`scripted_swing` — a scripted striker (:mod:`~rskills.sim.scripted`).
"""

from __future__ import annotations

import importlib

_NAMES = {
    "ACTUATOR_NAMES": "arm", "EFFORT_LIMIT": "arm", "HOME": "arm", "JOINT_NAMES": "arm", "PARK": "arm",
    "Q_MAX": "arm", "Q_MIN": "arm", "VELOCITY_LIMIT": "arm",
    "drop_bounce_height": "calibration", "hold_torques": "calibration", "paddle_restitution": "calibration",
    "fly_ball": "flight", "Contact": "simulator", "Simulator": "simulator",
    "LAUNCH_HIGH": "thrower", "LAUNCH_LOW": "thrower", "Thrower": "thrower", "test_set": "thrower",
    "THROW_SETS": "thrower", "throw_set": "thrower",
    "BASE_POSITION": "world", "STEPS_PER_FRAME": "world", "TABLE_HEIGHT": "world", "TIMESTEP": "world",
    "compile_world": "entities", "RobotSpec": "spec", "get_robot": "robots",
    "make_env": "environment", "TableTennisTask": "environment", "TableTennisArena": "entities",
    "ArmController": "control", "SwingRefused": "swing_check", "check_swing": "swing_check",
    "CollisionChecker": "collision", "Referee": "referee", "TrialOutcome": "referee",
    "TrialRunner": "trial", "run_trial": "trial", "scripted_swing": "scripted",
}

__all__ = sorted(_NAMES)


def __getattr__(name: str):
    if name in _NAMES:
        return getattr(importlib.import_module(f"rskills.sim.{_NAMES[name]}"), name)
    raise AttributeError(f"module 'rskills.sim' has no attribute {name!r}")


def __dir__() -> list[str]:
    return __all__
