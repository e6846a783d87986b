"""The table-tennis world as MJCF, generated from named constants: floor, ITTF table and net, arm, ball.

World frame
-----------
Origin on the floor directly below the robot's base; ``+z`` up; the robot faces ``-y``, toward the thrower.
This is the thesis code's frame (robot base at the origin in ``x``, ``y``), with the base mounted on the table
top at ``z`` = :data:`BASE_HEIGHT` = 0.762 m.

* Table: top at :data:`TABLE_HEIGHT` = 0.76 m, 2.74 m long along ``y`` and 1.525 m wide along ``x``, spanning
  ``x ∈ [-1.1625, 0.3625]``, ``y ∈ [-2.44, 0.30]``; net across ``y`` = :data:`NET_Y` = -1.07 m. The robot stands
  0.30 m in from the table's end at ``y`` = +0.30 m; the thrower's end is at ``y`` = -2.44 m.
* Why there: throws from the thesis launch distribution (``y = -2``, ``ẏ ≈ 3`` m/s, ``x ∈ [-0.75, -0.25]``)
  enter the arm's reach (0.85 m from the shoulder) after 0.50–0.69 s, 0.55–1.0 m above the table top, and if not
  struck land at ``y ∈ [-0.33, 0.17]``, ``x ∈ [-0.79, -0.16]`` after 0.70–0.84 s — on the robot's half, near
  the robot, as the thesis describes ("struck in the air … before it bounces on the robot's side"). With the
  robot at the table's very end (``y`` = 0) half of them would land past the end; with the table centred on
  ``x`` = 0 some would land off its side. Numbers: ``tests/sim/test_thrower.py``.

Physics options: timestep 1/1800 s (divides the cameras' 1/120 s: 15 steps a frame), Euler integration (explicit
joint damping: ``eulerdamp`` off, stable for the small damping used), pyramidal
cones, Newton solver, ``noslip_iterations = 0`` (dm_control composer's default arena sets 5, ten times slower),
air with density 1.293 kg/m³ and viscosity 1.81e-5 Pa·s acting on the ball through MuJoCo's ellipsoid fluid model
(``fluidcoef`` below gives C_d = 0.47). Arm links get MuJoCo's inertia-box air drag (negligible).
"""

from __future__ import annotations

import numpy as np

from rskills.perception.ball_model import (  # one ball, one air
    AIR_DENSITY,
    BALL_MASS,
    BALL_RADIUS,
    DRAG_COEFFICIENT,
    GRAVITY,
)
from rskills.perception.transform import RigidTransform
from rskills.sim import contacts

TIMESTEP = 1.0 / 1800.0
"""Physics timestep [s]; 15 steps make one 1/120 s camera frame, 3 one 1/600 s composer control step. A contact's
restitution depends on where in a step it begins (the explicit spring): the ball contacts' stiffness is chosen for
ω·h ≈ 0.42 (:data:`contacts.CONTACT_STIFFNESS`), which keeps that scatter at ±0.03; the table's, which the tracker
predicts through, ω·h ≈ 0.24 (:data:`contacts.TABLE_STIFFNESS`: σ 0.003). 1/2400 s with the same ω·h
gives the same contacts at 1.33× the cost; 1/1200 s would need contacts soft enough for a fast ball to tunnel
through the paddle."""
CAMERA_RATE = 120.0
"""Motion-capture rate [Hz]."""
STEPS_PER_FRAME = 15
"""``round(1 / (CAMERA_RATE * TIMESTEP))``."""
AIR_VISCOSITY = 1.81e-5
"""[Pa·s]."""

TABLE_LENGTH = 2.74
"""Along ``y`` [m] (ITTF)."""
TABLE_WIDTH = 1.525
"""Along ``x`` [m] (ITTF)."""
TABLE_HEIGHT = 0.76
"""Top surface above the floor [m] (ITTF)."""
TABLE_THICKNESS = 0.03
"""Table-top slab thickness [m] (ours)."""
TABLE_CENTRE_X = -0.40
"""``x`` [m] of the table's centre line (so that every unhit throw lands on it)."""
TABLE_END_Y = 0.30
"""``y`` [m] of the table's end behind the robot."""
TABLE_CENTRE_Y = TABLE_END_Y - TABLE_LENGTH / 2
"""``y`` [m] of the table's centre (the net's line)."""
NET_Y = TABLE_CENTRE_Y
NET_HEIGHT = 0.1525
"""Above the table top [m] (ITTF)."""
NET_OVERHANG = 0.1525
"""Beyond each side of the table [m] (ITTF)."""
NET_THICKNESS = 0.004
"""[m] (ours)."""
BASE_HEIGHT = 0.762
"""``z`` [m] of the robot base frame: on the table top, on a 2 mm plate (thesis code)."""
BASE_POSITION = np.array([0.0, 0.0, BASE_HEIGHT])
"""Robot base frame in the world [m]."""
ROBOT_TO_WORLD = RigidTransform.from_rotvec([0.0, 0.0, 0.0], BASE_POSITION)
"""The robot frame (the motion capture's and the ball tracker's) in the world: the arm's base, unrotated."""

BALL_INERTIA = 2.0 / 3.0 * BALL_MASS * BALL_RADIUS**2
"""Hollow thin shell, (2/3) m r² [kg·m²]."""
FLUIDCOEF = (DRAG_COEFFICIENT / 2, 0.25, 0.015, 1.0, 1.051)
"""MuJoCo ellipsoid-model coefficients: blunt drag (= C_d / 2 in MuJoCo's convention), slender drag, angular drag,
Kutta lift, Magnus lift (docs/reference-values.md §2; Magnus ≈ 1.47 with the added-mass term)."""
BALL_PARK = np.array([3.0, 3.0, BALL_RADIUS])
"""Where an unused ball rests [m]: on the floor, far from everything."""
FAR_AWAY = np.array([50.0, 50.0, 50.0])
"""Where scratch computations (kinematics, collision checks, inverse dynamics) put the ball [m]: no contacts."""



def ball_pairs(arm_geoms: tuple[str, ...]) -> dict[str, tuple[str, contacts.PairParameters]]:
    """Name of each ball ``<pair>`` → (the other geom, its parameters), for an arm whose colliding geoms are
    ``arm_geoms`` (``robot.names.geoms``; one of them ``"paddle"``)."""
    if "paddle" not in arm_geoms:
        raise ValueError(f"the arm's geoms must include 'paddle', got {list(arm_geoms)}")
    return {"ball_table": ("table", contacts.TABLE), "ball_net": ("net", contacts.NET),
            "ball_floor": ("floor", contacts.FLOOR), "ball_paddle": ("paddle", contacts.PADDLE),
            **{f"ball_{g}": (g, contacts.ARM) for g in arm_geoms if g != "paddle"}}




def _f(value: float) -> str:
    return repr(float(value))


def _v(values) -> str:
    return " ".join(_f(v) for v in values)


def scene_boxes() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Centres and half-sizes [m] of the table top and the net, for viewers (``rskills.logs.rerun_view.RerunView``'s
    ``scene``)."""
    top = TABLE_HEIGHT
    return {
        "table": (np.array([TABLE_CENTRE_X, TABLE_CENTRE_Y, top - TABLE_THICKNESS / 2]),
                  np.array([TABLE_WIDTH / 2, TABLE_LENGTH / 2, TABLE_THICKNESS / 2])),
        "net": (np.array([TABLE_CENTRE_X, NET_Y, top + NET_HEIGHT / 2]),
                np.array([TABLE_WIDTH / 2 + NET_OVERHANG, NET_THICKNESS / 2,
                          NET_HEIGHT / 2])),
    }


def pair_attributes(p: contacts.PairParameters) -> dict[str, object]:
    """The attributes of a ball ``<pair>`` with parameters ``p`` (for ``mjcf`` ``contact.add("pair", ...)``)."""
    return {"condim": p.condim, "friction": p.friction, "solref": p.solref, "solimp": contacts.SOLIMP}


def arena_xml() -> str:
    """The arena's MJCF: the world's options, lights and camera, floor, table and net, and the arm's mount.

    Named elements: geoms ``floor``, ``table``, ``net``; site ``arm_mount`` at :data:`BASE_POSITION` (where
    :class:`rskills.sim.entities.TableTennisArena` attaches the arm); light ``top``; camera ``side``.
    """
    top = TABLE_HEIGHT
    table_pos = (TABLE_CENTRE_X, TABLE_CENTRE_Y, top - TABLE_THICKNESS / 2)
    table_size = (TABLE_WIDTH / 2, TABLE_LENGTH / 2, TABLE_THICKNESS / 2)
    net_pos = (TABLE_CENTRE_X, NET_Y, top + NET_HEIGHT / 2)
    net_size = (TABLE_WIDTH / 2 + NET_OVERHANG, NET_THICKNESS / 2, NET_HEIGHT / 2)
    static = 'contype="1" conaffinity="0"'
    return f"""<mujoco model="rskills_table_tennis">
<compiler angle="radian" autolimits="true"/>
<option timestep="{_f(TIMESTEP)}" gravity="0 0 {_f(-GRAVITY)}" density="{_f(AIR_DENSITY)}"
        viscosity="{_f(AIR_VISCOSITY)}" integrator="Euler" cone="pyramidal" solver="Newton"
        noslip_iterations="0">
<flag eulerdamp="disable"/>
</option>
<visual><global offwidth="640" offheight="480"/></visual>
<worldbody>
<light name="top" pos="0 -1 4" dir="0 0 -1" directional="true"/>
<camera name="side" pos="2.5 -1.2 1.6" xyaxes="0 1 0 -0.35 0 0.94"/>
<geom name="floor" type="plane" size="5 5 0.1" {static} rgba="0.5 0.55 0.5 1"/>
<geom name="table" type="box" pos="{_v(table_pos)}" size="{_v(table_size)}" {static} rgba="0.1 0.2 0.5 1"/>
<geom name="net" type="box" pos="{_v(net_pos)}" size="{_v(net_size)}" {static} rgba="1 1 1 0.6"/>
<site name="arm_mount" pos="{_v(BASE_POSITION)}"/>
</worldbody>
</mujoco>
"""


def ball_xml() -> str:
    """The ball's MJCF (``<mujoco model="ball">``): geom ``ball``, a hollow shell of :data:`BALL_MASS` with drag.

    The geom sits in the model's worldbody: the arena attaches it as a free entity (the attachment frame carries
    the free joint), dm_control's idiom for props. ``shellinertia`` gives the thin shell's (2/3) m r².
    """
    return f"""<mujoco model="ball">
<compiler angle="radian"/>
<worldbody>
<geom name="ball" type="sphere" size="{_f(BALL_RADIUS)}" mass="{_f(BALL_MASS)}" shellinertia="true"
      contype="0" conaffinity="0" fluidshape="ellipsoid" fluidcoef="{_v(FLUIDCOEF)}" rgba="1 0.6 0.1 1"/>
</worldbody>
</mujoco>
"""
