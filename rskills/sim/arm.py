"""The BioRob X6 arm and its paddle: its constants (the one source of the BioRob's values) and its MJCF model.

The constants below make :data:`BIOROB`, the robot's spec; :func:`arm_model` builds the arm's MJCF from a
:class:`~rskills.sim.spec.RobotSpec` (its limits), and :class:`rskills.sim.entities.Arm` makes it a composer entity.

Geometry follows the thesis code's BioRob V3 X6 model: link offsets 0.276, 0.307, 0.130, 0.181, 0.126 (with a
0.018 m lateral offset) and 0.012 m, then a tool frame 0.11 m further out, where the paddle's centre sits.
The masses and capsule radii are ours (light links, a few hundred grams each; primitive shapes only).

Joints, in the base frame (base at the origin of the arm, ``+z`` up, the arm facing ``-y``):

====  =====================  ====================  ======================================================
name  role                   axis (parent frame)   positive rotation
====  =====================  ====================  ======================================================
j1    base yaw               ``+z``                turns the arm from ``-y`` toward ``+x``
j2    shoulder pitch         ``+x``                leans the upper arm forward (toward ``-y`` at j1 = 0)
j3    elbow pitch            ``+x``                bends the forearm further forward
j4    wrist roll             ``+z`` (forearm)      rolls about the forearm
j5    wrist pitch            ``+x``                tilts the hand (and paddle face)
j6    wrist yaw (hand roll)  ``+z`` (hand)         rotates the paddle about its handle
====  =====================  ====================  ======================================================

At ``q = 0`` the arm points straight up. The paddle is a disc in the hand's ``x``–``z`` plane, centred on the
tool frame; its face normal is the hand's ``+y`` axis (the cylinder's own ``z``) and the handle runs along the
hand's ``z`` axis, as on a racket.

Collision groups: every arm geom (paddle included) has ``contype = 2, conaffinity = 3`` so that the arm collides
with itself (non-adjacent links) and with the table, net and floor (``contype = 1``); the ball
(``contype = conaffinity = 0``) touches things only through the explicit ``<pair>`` elements of the world.
Attached to the world, the arm's names get the prefix ``arm/`` (``arm/j1``); the fast path and the composer task
compile the same world, names included (:func:`rskills.sim.entities.compile_world`).
"""

from __future__ import annotations

import numpy as np
from dm_control import mjcf

from rskills.sim.spec import ArmModel, ArmNames, RobotSpec

LINK_OFFSETS = (0.276, 0.307, 0.130, 0.181, 0.126, 0.012)
"""Distances [m] along the chain from the base to joints j2…j6 and then to the flange (thesis code)."""
WRIST_LATERAL_OFFSET = 0.018
"""Sideways (hand ``+x``) offset [m] of the j6 axis from the j5 link (the thesis code's "+0.018")."""
TOOL_OFFSET = 0.11
"""Tool frame (paddle centre) beyond the flange [m], along the hand's ``z`` axis."""

Q_MAX = np.array([2.53, 2.0071, 2.007, 1.83, 1.57, 1.57])
"""Upper joint limits [rad] (thesis code)."""
Q_MIN = np.array([-2.53, -2.181, -2.007, -1.83, -1.57, -1.57])
"""Lower joint limits [rad] (thesis code)."""
VELOCITY_LIMIT = 2.617
"""Joint velocity limit [rad/s] of the BioRob (thesis code). MuJoCo does not enforce it; controllers must."""
EFFORT_LIMIT = np.array([50.0, 50.0, 30.0, 30.0, 30.0, 10.0])
"""Torque limits [N·m] of the joint motors a1…a6 (thesis code); actuator ``ctrlrange`` and ``forcerange``."""

LINK_MASSES = (0.40, 0.35, 0.25, 0.25, 0.15, 0.10)
"""Masses [kg] of links 1…6 (ours: light carbon/aluminium links of a few hundred grams)."""
LINK_RADII = (0.045, 0.035, 0.032, 0.030, 0.027, 0.022)
"""Capsule radii [m] of links 1…6 (ours)."""
PADDLE_RADIUS = 0.08
"""Paddle disc radius [m] (thesis code)."""
PADDLE_THICKNESS = 0.01
"""Paddle disc thickness [m] (thesis code)."""
PADDLE_MASS = 0.08
"""Paddle mass [kg] (ours; a table-tennis bat is 80–100 g)."""
JOINT_DAMPING = 0.05
"""Viscous joint damping [N·m·s/rad] (ours; small)."""
JOINT_ARMATURE = 0.005
"""Rotor inertia added to every joint [kg·m²] (ours; keeps the light wrist stable under stiff PD control)."""

JOINT_NAMES = tuple(f"j{i}" for i in range(1, 7))
ACTUATOR_NAMES = tuple(f"a{i}" for i in range(1, 7))
ARM_BODY_NAMES = tuple(f"link{i}" for i in range(1, 7))
ARM_GEOM_NAMES = tuple(f"link{i}" for i in range(1, 7)) + ("handle", "paddle")
"""Arm geoms that can touch the ball (each gets a ball ``<pair>`` in the world)."""
ARM_CONTYPE = 2
ARM_CONAFFINITY = 3

HOME = np.array([0.0, 0.52, 0.82, -0.2, 0.0, 0.09])
"""The thesis code's home pose [rad]."""
PARK = np.array([-1.57, -1.2, 0.0, 0.0, 0.0, 0.0])
"""A pose [rad] leaning toward ``+x`` (away from the balls, which come in at ``x < 0``), for ball-only runs."""

_AXES = ("0 0 1", "1 0 0", "1 0 0", "0 0 1", "1 0 0", "0 0 1")


def _f(value: float) -> str:
    return repr(float(value))


def _capsule(name: str, length: float, radius: float, mass: float, start: float = 0.0) -> str:
    """A capsule along the body's ``z`` from ``start`` to ``length``, ends shrunk so neighbours' do not meet."""
    top = length - radius
    low = start + radius if start > 0 else 0.0
    return (f'<geom name="{name}" type="capsule" fromto="0 0 {_f(low)} 0 0 {_f(max(top, low + 1e-3))}" '
            f'size="{_f(radius)}" mass="{_f(mass)}" contype="{ARM_CONTYPE}" conaffinity="{ARM_CONAFFINITY}" '
            f'rgba="0.7 0.7 0.75 1"/>')


def arm_xml(robot: RobotSpec) -> str:
    """The arm's MJCF model (``<mujoco model="arm">``): the ``<body>`` tree and its torque motors.

    Bodies ``base``, ``link1``…``link6``; joints ``j1``…``j6`` with the robot's position limits; the paddle and
    the site ``paddle_centre``; motors ``a1``…``a6`` limited to the robot's effort limits [N·m]. The base frame is
    the model's origin: the world attaches the model at :data:`rskills.sim.world.BASE_POSITION`.

    Parameters
    ----------
    robot : RobotSpec
        A robot with ``model == "biorob"`` (six joints): its limits replace this module's defaults.

    Returns
    -------
    str
        A complete MJCF document (the arm entity's model).
    """
    if robot.model is None or robot.model.name != "biorob" or robot.dofs != 6:
        raise ValueError(f"robot {robot.name}: the BioRob arm needs model 'biorob' and 6 joints, got model "
                         f"{robot.model!r} with {robot.dofs}")
    offsets = list(LINK_OFFSETS)
    parts = ['<mujoco model="arm">', '<compiler angle="radian"/>', "<worldbody>", '<body name="base">',
             '<geom name="base" type="cylinder" size="0.06 0.01" pos="0 0 0.01" contype="0" conaffinity="0" '
             'mass="1" rgba="0.3 0.3 0.3 1"/>']
    # link1: base to shoulder (j2), lifted a little off the mount so that it never touches the table
    body_pos = ["0 0 0", f"0 0 {_f(offsets[0])}", f"0 0 {_f(offsets[1])}", f"0 0 {_f(offsets[2])}",
                f"0 0 {_f(offsets[3])}", f"{_f(WRIST_LATERAL_OFFSET)} 0 {_f(offsets[4])}"]
    lengths = [offsets[0], offsets[1], offsets[2], offsets[3], offsets[4], offsets[5]]
    for i in range(6):
        name = f"link{i + 1}"
        jname = JOINT_NAMES[i]
        parts.append(f'<body name="{name}" pos="{body_pos[i]}">')
        parts.append(f'<joint name="{jname}" type="hinge" axis="{_AXES[i]}" '
                     f'range="{_f(robot.q_min[i])} {_f(robot.q_max[i])}" '
                     f'limited="true" damping="{_f(JOINT_DAMPING)}" armature="{_f(JOINT_ARMATURE)}"/>')
        if i == 0:
            parts.append(_capsule(name, lengths[0], LINK_RADII[0], LINK_MASSES[0], start=0.02))
        elif i == 5:
            parts.append(f'<geom name="{name}" type="cylinder" size="{_f(LINK_RADII[5])} {_f(lengths[5] / 2)}" '
                         f'pos="0 0 {_f(lengths[5] / 2)}" mass="{_f(LINK_MASSES[5])}" contype="{ARM_CONTYPE}" '
                         f'conaffinity="{ARM_CONAFFINITY}" rgba="0.7 0.7 0.75 1"/>')
        else:
            parts.append(_capsule(name, lengths[i], LINK_RADII[i], LINK_MASSES[i]))
    tool = lengths[5] + TOOL_OFFSET
    handle_end = tool - PADDLE_RADIUS
    parts.append(f'<geom name="handle" type="capsule" fromto="0 0 {_f(lengths[5])} 0 0 {_f(handle_end)}" '
                 f'size="0.012" mass="0.02" contype="{ARM_CONTYPE}" conaffinity="{ARM_CONAFFINITY}" '
                 'rgba="0.55 0.35 0.2 1"/>')
    parts.append(f'<geom name="paddle" type="cylinder" size="{_f(PADDLE_RADIUS)} {_f(PADDLE_THICKNESS / 2)}" '
                 f'pos="0 0 {_f(tool)}" euler="-1.5707963267948966 0 0" mass="{_f(PADDLE_MASS)}" '
                 f'contype="{ARM_CONTYPE}" conaffinity="{ARM_CONAFFINITY}" rgba="0.8 0.1 0.1 1"/>')
    parts.append(f'<site name="paddle_centre" pos="0 0 {_f(tool)}" euler="-1.5707963267948966 0 0" '
                 'size="0.005"/>')
    parts += ["</body>"] * 7  # six links and the base
    parts += ["</worldbody>", "<actuator>"]
    parts += [f'<motor name="{a}" joint="{j}" gear="1" ctrllimited="true" ctrlrange="{_f(-e)} {_f(e)}" '
              f'forcelimited="true" forcerange="{_f(-e)} {_f(e)}"/>'
              for a, j, e in zip(ACTUATOR_NAMES, JOINT_NAMES, robot.effort_limit)]
    parts += ["</actuator>", "</mujoco>"]
    return "\n".join(parts)


def arm_model(robot: RobotSpec) -> mjcf.RootElement:
    """:func:`arm_xml` parsed by ``dm_control.mjcf`` (the arm entity's model)."""
    return mjcf.from_xml_string(arm_xml(robot))


MODEL = ArmModel("biorob", ArmNames(JOINT_NAMES, ACTUATOR_NAMES, ("base", *ARM_BODY_NAMES), ARM_GEOM_NAMES), arm_model)
"""The BioRob's MJCF arm."""

BIOROB = RobotSpec(name="biorob", q_min=Q_MIN, q_max=Q_MAX, qd_max=(VELOCITY_LIMIT,) * 6, effort_limit=EFFORT_LIMIT,
                   home=HOME, model=MODEL, park=PARK)
"""The BioRob X6 of the thesis."""
