"""Collision check of a planned swing before it is executed (thesis Section VII.B).

The thesis sampled the swing's forward kinematics in OpenRAVE with the table in the robot model, so that arm–table
contact counted as self-collision. Here the swing is sampled every ``interval`` (5 ms by default, plus its last
sample) and each pose goes through MuJoCo's ``mj_kinematics`` + ``mj_collision`` on a scratch ``MjData`` of the
same model, the ball moved far away. Reported: contacts of an arm geom (links, handle, paddle) with the table,
the net, the floor or another arm geom. Geoms of adjacent links (parent and child bodies) are excluded by MuJoCo
(``filterparent``), geoms of one body never collide, and the base plate has no collision. With ``margin`` > 0 the
check runs on a copy of the model whose arm geoms carry that margin [m], so near misses count too.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from functools import partial

import mujoco
import numpy as np

from rskills.primitives.trajectory import Trajectory
from rskills.sim import native
from rskills.sim.blocks import swing_position_at
from rskills.sim.index import WorldIndex
from rskills.sim.robots import BIOROB
from rskills.sim.simulator import as_slice
from rskills.sim.spec import RobotSpec

INTERVAL = 0.005
"""Default sampling interval of the check [s]."""


@dataclass(frozen=True)
class SwingCollision:
    """A contact found in a planned swing.

    Attributes
    ----------
    time : float
        Time from the swing's start [s].
    geom1, geom2 : str
        The geoms in contact (an arm geom and the table, net, floor or another arm geom).
    distance : float
        Signed distance [m] (negative: penetration).
    """

    time: float
    geom1: str
    geom2: str
    distance: float

    @property
    def pair(self) -> str:
        """``"geom1 + geom2"``, names sorted (names hold slashes: ``arm/paddle``)."""
        return " + ".join(sorted((self.geom1, self.geom2)))


class CollisionChecker:
    """Forward-kinematics collision check of joint trajectories on a scratch copy of the world.

    Parameters
    ----------
    model : mujoco.MjModel
        The world (e.g. ``Simulator.model``); not modified.
    margin : float
        Extra distance [m] at which an arm geom already counts as colliding (0: penetration only).
    robot : RobotSpec
        The robot the world was built with (its joint and geom names); default the BioRob.
    native : bool
        Search the poses with :mod:`rskills.sim.native`'s compiled loop when it is built (the same MuJoCo calls as
        the Python loop, which runs otherwise).
    """

    def __init__(self, model: mujoco.MjModel, margin: float = 0.0, robot: RobotSpec = BIOROB, native: bool = True):
        if not np.isfinite(margin) or margin < 0:
            raise ValueError(f"margin must be finite and non-negative, got {margin}")
        ix = WorldIndex.of(model, robot)
        arm_ids = ix.arm_geoms
        if margin > 0:
            model = copy.copy(model)
            model.geom_margin[arm_ids] = margin
        self.model = model
        self.margin = float(margin)
        self.native = native
        self._data = mujoco.MjData(model)
        self._qadr = ix.qadr
        self._qsl = as_slice(ix.qadr)
        ix.park_ball(self._data)
        self._arm = np.zeros(model.ngeom, dtype=bool)
        self._arm[arm_ids] = True
        self._ball = ix.ball_geom

    def pose(self, q) -> list[tuple[str, str, float]]:
        """Arm contacts ``(geom1, geom2, distance)`` at joint positions ``q`` (6,) [rad]."""
        m, d = self.model, self._data
        d.qpos[self._qadr] = q
        mujoco.mj_kinematics(m, d)
        mujoco.mj_collision(m, d)
        return self._arm_contacts()

    def _arm_contacts(self) -> list[tuple[str, str, float]]:
        """Arm contacts ``(geom1, geom2, distance)`` among the scratch data's current contacts."""
        m, d = self.model, self._data
        n = d.ncon
        if not n:  # (iterating over even an empty d.contact costs ~60 µs: use its arrays)
            return []
        c = d.contact
        found = []
        for g1, g2, dist in zip(c.geom1[:n].tolist(), c.geom2[:n].tolist(), c.dist[:n].tolist()):
            if self._ball in (g1, g2) or not (self._arm[g1] or self._arm[g2]):
                continue
            if dist <= self.margin:
                found.append((m.geom(g1).name, m.geom(g2).name, dist))
        return found

    def _first_pose_in_contact(self, q: np.ndarray, start: int) -> int:
        """The first row ``k >= start`` of the poses ``q`` (K, 6) at which MuJoCo finds contacts (the scratch data
        left at that pose), or K: the Python loop of :func:`rskills.sim.native.first_pose_in_contact`."""
        # pose() inlined: this loop runs ~100 poses before every trial, and a pose costs ~2 µs in MuJoCo
        m, d, qpos = self.model, self._data, self._data.qpos[self._qsl]
        kinematics, collision = mujoco.mj_kinematics, mujoco.mj_collision
        for k in range(start, len(q)):
            qpos[:] = q[k]
            kinematics(m, d)
            collision(m, d)
            if d.ncon:
                return k
        return len(q)

    def check(self, swing: Trajectory, interval: float = INTERVAL, first_only: bool = True
              ) -> list[SwingCollision]:
        """Contacts along ``swing``, sampled every ``interval`` [s] from its start, and at its end.

        Parameters
        ----------
        swing : Trajectory
            Planned joint trajectory, q (T, 6) [rad].
        interval : float
            Sampling interval [s] (> 0).
        first_only : bool
            Stop at the first colliding sample (enough to refuse the swing).

        Returns
        -------
        list of SwingCollision
            Empty when the swing is free of collisions.
        """
        if not interval > 0:
            raise ValueError(f"interval must be positive, got {interval}")
        s = np.unique(np.concatenate([np.arange(0.0, swing.duration, interval), [swing.duration]]))
        q = np.ascontiguousarray(swing_position_at(swing, s), dtype=float)
        lib = native.library() if self.native and isinstance(self._qsl, slice) else None
        search = partial(native.first_pose_in_contact, lib, self.model, self._data, q, qadr=self._qsl.start) \
            if lib is not None else partial(self._first_pose_in_contact, q)
        out: list[SwingCollision] = []
        k = 0
        while (k := search(k)) < len(s):
            hits = self._arm_contacts()
            out += [SwingCollision(float(s[k]), g1, g2, dist) for g1, g2, dist in hits]
            if hits and first_only:
                break
            k += 1
        return out
