"""A landing term for the cost CrKR learns a successful strike with: how far from the far half's centre it bounced.

Eq. 8's cost measures the ball against the paddle at ``t_hit`` only; every success (a bounce on the table) is then
learned from whatever its return. :func:`landing_cost` is eq. 8's saturating form
(:func:`rskills.learning.saturating_cost`) applied to the bounce on the table against :data:`LANDING_TARGET`, the
far half's centre (a choice of our own, no equation of the thesis): a return that only just made the table costs
more and pulls CrKR's mean less.
"""

from __future__ import annotations

import numpy as np

from rskills.learning import saturating_cost
from rskills.sim.world import NET_Y, TABLE_CENTRE_X, TABLE_END_Y, TABLE_LENGTH

LANDING_TARGET = np.array([TABLE_CENTRE_X, (NET_Y + TABLE_END_Y - TABLE_LENGTH) / 2])
"""The far half's centre (x, y) [m], world frame."""


def landing_cost(bounce_position, width: float) -> float:
    """``1 − exp(−‖b − target‖² / (2 width²))`` for the bounce ``b`` (x, y, z) [m] against :data:`LANDING_TARGET`
    in the table's plane (eq. 8's form); 1 (the saturation) if there was no bounce (NaN).

    Parameters
    ----------
    bounce_position : (3,) array
        Where the ball first bounced after the hit [m], world frame.
    width : float
        The cost's width [m], > 0.
    """
    bounce = np.asarray(bounce_position, dtype=float)
    if bounce.shape != (3,):
        raise ValueError(f"bounce_position must have shape (3,), got {bounce.shape}")
    if not np.all(np.isfinite(bounce[:2])):
        return 1.0
    return float(saturating_cost(bounce[:2], LANDING_TARGET, a=width))
