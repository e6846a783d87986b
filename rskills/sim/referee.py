"""The referee: the thesis's game-state tracker (Section VII.A), and a trial's outcome.

During a trial it stores
* the ball's state at ``t_hit``, and the paddle position from the forward kinematics of the *measured* joints at
  ``t_hit`` (``mj_kinematics`` on a scratch ``MjData``; docs/reference-values.md §3);
* whether the paddle touched the ball (a ball–paddle contact seen at any time before the next bounce);
* the next bounce after ``t_hit``: the first contact of the ball with the table, the net or the floor that
  *begins* after ``t_hit`` (contacts with the arm are not bounces), where it was and the ball's velocity then.

Success (the thesis, Section VII, and issue #5): the paddle touched the ball, and its next bounce after ``t_hit`` is on
the table with the ball moving away from the robot (``ẏ`` < 0), on either half. *Returned* is the stricter rule of
a legal return: a success whose bounce is on the far half (``y`` < :data:`world.NET_Y`); both are reported. Cost:
eq. 8, ``saturating_cost(ball at t_hit, paddle at t_hit, a = 0.2)``. The thesis's code only checked that the
bounce is ≥ 5 cm back toward the thrower.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np

from rskills.learning import saturating_cost
from rskills.sim import world
from rskills.sim.index import WorldIndex
from rskills.sim.robots import BIOROB
from rskills.sim.spec import RobotSpec

COST_WIDTH = 0.2
"""``a`` of eq. 8 [m] (thesis code)."""
BOUNCE_CODES = {None: 0, "table_far": 1, "table_near": 2, "net": 3, "floor": 4}
"""Numeric codes of :attr:`TrialOutcome.bounce_surface` (for logs, which hold numbers only)."""
NOT_EXECUTED_COST = 1.0
"""Cost of a swing that was not executed: the saturating cost's upper bound (the trial is discarded anyway)."""


@dataclass(frozen=True)
class TrialOutcome:
    """What the referee saw in one trial.

    Attributes
    ----------
    executed : bool
        Whether the swing was executed (False: refused or colliding; see ``infeasible``).
    hit : bool
        The paddle touched the ball.
    success : bool
        Hit, and the next bounce after ``t_hit`` on the table (either half) with the ball moving away (−y).
    cost : float
        Eq. 8 between the ball and the paddle at ``t_hit`` (:data:`NOT_EXECUTED_COST` if not executed).
    t_hit : float
        Hit time [s] since the launch.
    ball_position, ball_velocity : (3,) arrays
        Ball state at ``t_hit`` [m], [m/s] (NaN if not executed).
    paddle_position : (3,) array
        Paddle centre at ``t_hit`` from the forward kinematics of the measured joints [m] (NaN if not executed).
    bounce_surface : str or None
        ``"table_far"``, ``"table_near"``, ``"net"``, ``"floor"``, or None (no bounce within the time limit).
    bounce_position, bounce_velocity : (3,) arrays
        Ball state when the bounce was first seen [m], [m/s] (NaN if none).
    t_bounce : float
        Time of the bounce [s] since the launch (NaN if none).
    t_touch : float
        Time of the first ball–paddle contact [s] (NaN if none).
    rms_error, max_error : (6,) arrays
        Joint tracking error of the swing [rad] (NaN if not executed).
    clipped_fraction : float
        Fraction of control blocks of the swing with a clipped torque (NaN if not executed).
    collided : bool
        The planned swing collides (not executed), or the arm touched the table, net, floor or itself while
        executing.
    collisions : tuple of str
        The colliding geom pairs, ``"geom1 + geom2"`` (e.g. ``"arm/link1 + arm/paddle"``).
    infeasible : str or None
        Why the swing was not executed, or None.
    returned : bool
        A success whose bounce is on the far half of the table (a legal return).
    """

    executed: bool
    hit: bool
    success: bool
    cost: float
    t_hit: float
    ball_position: np.ndarray
    ball_velocity: np.ndarray
    paddle_position: np.ndarray
    bounce_surface: str | None = None
    bounce_position: np.ndarray = field(default_factory=lambda: np.full(3, np.nan))
    bounce_velocity: np.ndarray = field(default_factory=lambda: np.full(3, np.nan))
    t_bounce: float = float("nan")
    t_touch: float = float("nan")
    rms_error: np.ndarray = field(default_factory=lambda: np.full(6, np.nan))
    max_error: np.ndarray = field(default_factory=lambda: np.full(6, np.nan))
    clipped_fraction: float = float("nan")
    collided: bool = False
    collisions: tuple[str, ...] = ()
    infeasible: str | None = None
    returned: bool = False

    def record(self) -> dict:
        """The outcome as numbers and numeric arrays, for :meth:`rskills.logs.Recorder.trial`.

        Non-finite scalars (NaN times, clipping of an unexecuted swing) become arrays of shape (1,), which the
        log accepts; ``bounce_surface`` becomes its :data:`BOUNCE_CODES` number.
        """
        out = {"executed": self.executed, "hit": self.hit, "success": self.success, "returned": self.returned,
               "cost": float(self.cost),
               "t_hit": float(self.t_hit), "bounce": BOUNCE_CODES[self.bounce_surface],
               "collided": self.collided}
        for name in ("t_bounce", "t_touch", "clipped_fraction"):
            value = float(getattr(self, name))
            out[name] = value if np.isfinite(value) else np.array([value])
        for name in ("ball_position", "ball_velocity", "paddle_position", "bounce_position", "bounce_velocity",
                     "rms_error", "max_error"):
            out[name] = np.asarray(getattr(self, name), dtype=float)
        return out


def not_executed(t_hit: float, reason: str, collisions: tuple[str, ...] = ()) -> TrialOutcome:
    """The outcome of a swing refused before execution (``reason``), colliding if ``collisions``."""
    nan3 = np.full(3, np.nan)
    return TrialOutcome(False, False, False, NOT_EXECUTED_COST, float(t_hit), nan3, nan3.copy(), nan3.copy(),
                        collided=bool(collisions), collisions=tuple(collisions), infeasible=reason)


class Referee:
    """Watches a trial's contacts and judges it (see the module docstring).

    Parameters
    ----------
    model : mujoco.MjModel
        The world; a scratch ``MjData`` of it is used for the paddle's forward kinematics.
    robot : RobotSpec
        The robot the world was built with (its joint, body and geom names); default the BioRob.
    """

    def __init__(self, model: mujoco.MjModel, robot: RobotSpec = BIOROB):
        self.model = model
        self._data = mujoco.MjData(model)
        ix = WorldIndex.of(model, robot)
        self._qadr = ix.qadr
        self._ball_q, self._ball_v = ix.ball_qadr, ix.ball_vadr
        ix.park_ball(self._data)
        self._site = ix.paddle_site
        self._chain = ix.chain.tolist()
        self._ball = ix.ball_geom
        self._paddle = ix.paddle_geom
        self._surfaces = dict(ix.surfaces)
        self._arm = np.zeros(model.ngeom, dtype=bool)
        self._arm[ix.arm_geoms] = True
        self.start(np.inf)

    def arm_points(self, qs) -> np.ndarray:
        """The arm as polylines for viewers: the chain's body origins, then the paddle centre; (K, B + 1, 3) [m] for
        qs (K, 6) (B = len(robot.names.bodies): 7 for the BioRob, base and six links)."""
        qs = np.asarray(qs, dtype=float)
        points = np.empty((len(qs), len(self._chain) + 1, 3))
        data, qadr = self._data, self._qadr
        for k, q in enumerate(qs):
            data.qpos[qadr] = q
            mujoco.mj_kinematics(self.model, data)
            points[k, :-1] = data.xpos[self._chain]
            points[k, -1] = data.site_xpos[self._site]
        return points

    def paddle_position(self, q) -> np.ndarray:
        """Paddle centre [m] (3,) by forward kinematics (``mj_kinematics``) of joint positions ``q`` (6,) [rad]."""
        self._data.qpos[self._qadr] = q
        mujoco.mj_kinematics(self.model, self._data)
        return self._data.site_xpos[self._site].copy()

    def start(self, hit_step: float) -> None:
        """Forget the last trial; the hit happens at physics step ``hit_step`` (bounces count after it)."""
        self.hit_step = hit_step
        self.t_touch = float("nan")
        self.bounce: tuple[str, float, np.ndarray, np.ndarray] | None = None
        self.collisions: set[str] = set()
        self._active: set[int] = set()

    def watch(self, data: mujoco.MjData, step: int) -> bool:
        """Look at the current contacts (``step`` = physics steps since the reset). True once the bounce is seen."""
        n = data.ncon
        if not n:  # no contact: none new, none active
            self._active = set()
            return False
        c = data.contact
        g1s, g2s = c.geom1[:n], c.geom2[:n]
        active: set[int] = set()
        for g1, g2 in zip(g1s.tolist(), g2s.tolist()):
            if g1 == self._ball or g2 == self._ball:
                other = g2 if g1 == self._ball else g1
                if other == self._paddle and not np.isfinite(self.t_touch):
                    self.t_touch = step * self.model.opt.timestep
                elif other in self._surfaces:
                    active.add(other)
            elif self._arm[g1] or self._arm[g2]:
                names = sorted((self.model.geom(g1).name, self.model.geom(g2).name))
                self.collisions.add(" + ".join(names))
        new = active - self._active
        self._active = active
        if new and self.bounce is None and step > self.hit_step:
            surface = self._surfaces[min(new)]
            p = data.qpos[self._ball_q:self._ball_q + 3].copy()
            v = data.qvel[self._ball_v:self._ball_v + 3].copy()
            if surface == "table":
                surface = "table_far" if p[1] < world.NET_Y else "table_near"
            self.bounce = (surface, step * self.model.opt.timestep, p, v)
            return True
        return False

    def outcome(self, t_hit: float, ball_position, ball_velocity, q_at_hit, rms_error, max_error,
                clipped_fraction: float) -> TrialOutcome:
        """Judge the trial watched since :meth:`start`.

        Parameters
        ----------
        t_hit : float
            [s] since the launch.
        ball_position, ball_velocity : (3,) arrays
            Ball state at ``t_hit``.
        q_at_hit : (6,) array
            Measured joint positions at ``t_hit`` [rad].
        rms_error, max_error : (6,) arrays
            Tracking error of the swing [rad].
        clipped_fraction : float
            Torque clipping of the swing.
        """
        paddle = self.paddle_position(q_at_hit)
        ball_position = np.asarray(ball_position, dtype=float).copy()
        cost = saturating_cost(ball_position, paddle, a=COST_WIDTH)
        hit = bool(np.isfinite(self.t_touch))
        kwargs = {}
        if self.bounce is not None:
            surface, t_bounce, p, v = self.bounce
            kwargs = {"bounce_surface": surface, "t_bounce": t_bounce, "bounce_position": p, "bounce_velocity": v}
        on_table = self.bounce is not None and self.bounce[0] in ("table_far", "table_near")
        success = hit and on_table and self.bounce[3][1] < 0
        returned = success and self.bounce[0] == "table_far"
        return TrialOutcome(True, hit, bool(success), float(cost), float(t_hit), ball_position,
                            np.asarray(ball_velocity, dtype=float).copy(), paddle, t_touch=self.t_touch,
                            rms_error=np.asarray(rms_error, float), max_error=np.asarray(max_error, float),
                            clipped_fraction=float(clipped_fraction), collided=bool(self.collisions),
                            collisions=tuple(sorted(self.collisions)), returned=bool(returned), **kwargs)
