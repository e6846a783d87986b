"""Refusing a planned swing the arm must not execute: :func:`check_swing`, :class:`SwingRefused`.

:func:`check_swing` refuses (:class:`SwingRefused`, a ``ValueError`` with ``reason``) a trajectory that
does not have one column per joint of the robot, is not finite, leaves the joint limits by more than
``position_tolerance`` (1e-6 rad: QPMP enforces its limits to 1e-7) or exceeds the robot's velocity limits by more
than ``velocity_tolerance`` (1e-3 rad/s). The limits are a :class:`~rskills.sim.spec.RobotSpec`'s (the simulator's,
``sim.robot``). Torques are not refused: MuJoCo clips them (``forcerange``) and the clipping is reported.
"""

from __future__ import annotations

import numpy as np

from rskills.primitives.trajectory import Trajectory
from rskills.sim.robots import BIOROB
from rskills.sim.spec import RobotSpec

POSITION_TOLERANCE = 1e-6
"""[rad] beyond the joint limits still accepted (QPMP meets its limits to 1e-7)."""
VELOCITY_TOLERANCE = 1e-3
"""[rad/s] beyond the velocity limits still accepted."""


class SwingRefused(ValueError):
    """A trajectory the controller will not execute; ``reason`` says why (also the message)."""

    def __init__(self, reason: str):
        self.reason = reason
        super().__init__(reason)


def check_swing(swing: Trajectory, *, robot: RobotSpec = BIOROB, position_tolerance: float = POSITION_TOLERANCE,
                velocity_tolerance: float = VELOCITY_TOLERANCE) -> None:
    """Refuse a swing without one column per joint of ``robot``, not finite, outside the joint limits or over the
    velocity limit.

    Parameters
    ----------
    swing : Trajectory
        Planned joint trajectory, q (T, dofs) [rad], qd (T, dofs) [rad/s], qdd (T, dofs) [rad/s²], t (T,) [s].
    robot : RobotSpec
        Whose joint limits ``q_min``, ``q_max`` and velocity limits ``qd_max`` apply (default the BioRob).
    position_tolerance : float
        [rad] beyond the joint limits still accepted.
    velocity_tolerance : float
        [rad/s] beyond the velocity limits still accepted.

    Raises
    ------
    SwingRefused
        Naming the first offending sample, joint and value.
    """
    t = np.asarray(swing.t, dtype=float)
    arrays = {"q": np.asarray(swing.q, dtype=float), "qd": np.asarray(swing.qd, dtype=float),
              "qdd": np.asarray(swing.qdd, dtype=float)}
    if t.ndim != 1 or t.size < 2:
        raise SwingRefused(f"swing times must have shape (T,), T >= 2, got {t.shape}")
    for name, a in arrays.items():
        if a.shape != (t.size, robot.dofs):
            raise SwingRefused(f"swing {name} must have shape ({t.size}, {robot.dofs}) (robot {robot.name}), got "
                               f"{a.shape}")
    # strictly increasing between finite ends: all finite (a NaN fails a comparison)
    if not (np.isfinite(t[0]) and np.isfinite(t[-1]) and (t[1:] > t[:-1]).all()):
        raise SwingRefused("swing times must be finite and strictly increasing")
    for name, a in arrays.items():
        if not np.isfinite(a).all():
            k, j = np.argwhere(~np.isfinite(a))[0]
            raise SwingRefused(f"swing {name} is not finite at sample {k} (t = {t[k]:.4f} s), joint j{j + 1}")
    q, qd = arrays["q"], arrays["qd"]
    q_min, q_max, qd_max = robot.lower, robot.upper, robot.velocity_limit
    over = (q > q_max + position_tolerance) | (q < q_min - position_tolerance)
    if over.any():
        k, j = np.argwhere(over)[0]
        raise SwingRefused(f"swing leaves the joint limits of robot {robot.name} at sample {k} (t = {t[k]:.4f} s): "
                           f"j{j + 1} = {q[k, j]:.4f} rad outside [{q_min[j]}, {q_max[j]}]")
    fast = np.abs(qd) > qd_max + velocity_tolerance
    if fast.any():
        k, j = np.argwhere(fast)[0]
        raise SwingRefused(f"swing exceeds the velocity limit {qd_max[j]} rad/s of robot {robot.name} at sample {k} "
                           f"(t = {t[k]:.4f} s): j{j + 1} = {qd[k, j]:.4f} rad/s")
