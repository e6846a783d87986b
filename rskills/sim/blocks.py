"""The control blocks of a trial and the arm's reference on them: block ends, the swing sampled at the blocks'
midpoints, and the follow-through after the swing.

A trial's physics steps are grouped into control blocks (:class:`rskills.sim.control.ArmController` holds a
reference over each). The swing's reference is :func:`rskills.primitives.reference_at` with the time clipped to
the swing (before its start its first sample, after its end its last: the follow-through takes over there).
"""

from __future__ import annotations

import numpy as np

from rskills.primitives.tracking import position_at, reference_at
from rskills.primitives.trajectory import Trajectory
from rskills.sim.robots import BIOROB
from rskills.sim.spec import RobotSpec

FOLLOW_THROUGH_TAU = 0.1
"""Time constant [s] of the braking after a swing (:func:`follow_through`)."""


def block_ends(start: int, stop: int, substeps: int) -> np.ndarray:
    """Ends (global physics-step indices) of control blocks covering steps ``[start, stop)``.

    Blocks are aligned to multiples of ``substeps`` (so every multiple of :data:`world.STEPS_PER_FRAME` is a block
    end); the first and last may be shorter.
    """
    if stop <= start:
        return np.empty(0, dtype=int)
    first = (start // substeps + 1) * substeps
    return np.concatenate((np.arange(first, stop, substeps, dtype=int), (stop,)))  # all < stop: sorted, no repeats


def swing_at(swing: Trajectory, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The swing's reference at times ``s`` [s] from its start, clipped to ``[0, swing.duration]``: q, q̇, q̈ each
    (len(s), dofs). Linear interpolation (:func:`rskills.primitives.reference_at`, never past the end)."""
    return reference_at(swing, _swing_times(swing, s))


def swing_position_at(swing: Trajectory, s: np.ndarray) -> np.ndarray:
    """:func:`swing_at`'s q alone, (len(s), dofs) (:func:`rskills.primitives.tracking.position_at`)."""
    return position_at(swing, _swing_times(swing, s))


def _swing_times(swing: Trajectory, s: np.ndarray) -> np.ndarray:
    """The swing's own times of ``s`` [s] from its start, clipped to its samples (nothing extrapolated)."""
    clipped = np.minimum(np.maximum(s, 0.0), swing.duration)  # np.clip's rule, without its Python wrapper
    return np.minimum(clipped + swing.t[0], swing.t[-1])


def follow_through(q_end, qd_end, s: np.ndarray, tau: float, robot: RobotSpec = BIOROB
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Smooth braking after a swing: velocity decays as ``q̇_f exp(−s/τ)``, position clipped to the limits.

    Parameters
    ----------
    q_end, qd_end : (6,) arrays
        The swing's final position [rad] and velocity [rad/s].
    s : (K,) array
        Time since the swing's end [s], ≥ 0.
    tau : float
        Braking time constant [s]; the arm stops ``q̇_f τ`` further on.
    robot : RobotSpec
        Whose joint limits clip the position (default the BioRob).

    Returns
    -------
    q, qd, qdd : (K, 6) arrays
    """
    decay = np.exp(-s / tau)[:, None]
    q = q_end + qd_end * tau * (1.0 - decay)
    qd = qd_end * decay
    qdd = -qd_end / tau * decay
    q_min, q_max = robot.lower, robot.upper
    inside = (q >= q_min) & (q <= q_max)
    if inside.all():  # the clipping below changes nothing
        return q, qd, qdd
    q = np.minimum(np.maximum(q, q_min), q_max)  # np.clip's rule
    return q, np.where(inside, qd, 0.0), np.where(inside, qdd, 0.0)


def swing_reference(swing: Trajectory, start_step: int, ends: np.ndarray, timestep: float, robot: RobotSpec,
                    first_start: int | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The reference at the midpoints of the blocks ending at ``ends`` (K,), the swing starting at ``start_step``:
    the swing (:func:`swing_at`), then after its end :func:`follow_through` (τ = :data:`FOLLOW_THROUGH_TAU`);
    q, q̇, q̈ each (K, dofs). The first block starts at step ``first_start`` (default ``start_step``: blocks
    from the swing's start; the follow-through's blocks start at the swing's end)."""
    first = start_step if first_start is None else first_start
    starts = np.concatenate([[first], ends[:-1]])
    s = ((starts + ends) / 2 - start_step) * timestep
    after = s > swing.duration
    if not after.any():
        return swing_at(swing, s)
    if after.all():
        return follow_through(swing.q[-1], swing.qd[-1], s - swing.duration, FOLLOW_THROUGH_TAU, robot)
    q, qd, qdd = (np.empty((len(s), swing.dofs)) for _ in range(3))
    during = ~after  # each sample is interpolated on its own: only the swing's blocks need it
    q[during], qd[during], qdd[during] = swing_at(swing, s[during])
    q[after], qd[after], qdd[after] = follow_through(swing.q[-1], swing.qd[-1], s[after] - swing.duration,
                                                     FOLLOW_THROUGH_TAU, robot)
    return q, qd, qdd
