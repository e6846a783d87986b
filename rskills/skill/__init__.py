"""The closed loop above ``sim``, ``learning`` and ``perception``: the striker's skill, without Hydra.

* :class:`LaunchState`, :class:`TrackedState` — the state a policy decides on (:mod:`~rskills.skill.state`);
* :class:`Policy` — CrKR within the output bounds (:mod:`~rskills.skill.policy`);
* :class:`Striker`, :func:`output_bounds` — plan → execute → referee (:mod:`~rskills.skill.strike`);
* :class:`LearningLoop` — demonstrations, epochs, training and test trials (:mod:`~rskills.skill.loop`);
* :class:`TrackingStudy` — the ball tracker's accuracy study (:mod:`~rskills.skill.tracking`).

Each name is imported from its module on first use.
"""

from __future__ import annotations

import importlib

_NAMES = {"LaunchState": "state", "TrackedState": "state", "Decision": "state", "Policy": "policy",
          "Striker": "strike", "output_bounds": "strike", "LearningLoop": "loop", "TrackingStudy": "tracking"}

__all__ = sorted(_NAMES)


def __getattr__(name: str):
    if name in _NAMES:
        return getattr(importlib.import_module(f"rskills.skill.{_NAMES[name]}"), name)
    raise AttributeError(f"module 'rskills.skill' has no attribute {name!r}")


def __dir__() -> list[str]:
    return __all__
