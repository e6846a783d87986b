"""The Kinova Jaco arm (dm_control's ``JacoArm``, its meshes and masses) holding the BioRob's paddle.

dm_control ships the 6-DOF Jaco (``dm_control.entities.manipulators.kinova.JacoArm``: ``jaco_arm.xml`` and its
decimated STL meshes, all in the installed package) with velocity servos at the real firmware limits. This module
turns it into an arm of this simulator (:func:`jaco_model`): torque motors instead of the velocity servos, the
BioRob's disc paddle (:data:`rskills.sim.arm.PADDLE_RADIUS`, 1 cm thick) on a handle at the tool frame, the
collision bits of the BioRob's arm geoms, and the base turned so that at ``joint_1 = 0`` the arm leans toward
``-y`` (the thrower). The world mounts it where it mounts the BioRob (:data:`rskills.sim.world.BASE_POSITION`).

The registered Jaco keeps the real velocity and torque limits: they are enough to strike a ball. The scripted
striker (:mod:`rskills.sim.scripted`) on the first 50 throws of the test set (the paddle moves at a median
0.31 m/s at the hit, the BioRob's at 1.07 m/s, yet the ball rebounds off the tilted paddle):

================================================  ====  =========  =======  ===============  ==============
arm: velocity limits [rad/s], armature [kg·m²]    hits  successes  returns  max error [rad]  clipped blocks
================================================  ====  =========  =======  ===============  ==============
BioRob: 2.617, 0.005                              49    47         47       0.0012           0
Jaco as registered: 0.628 / 0.838 (real), 0.01    49    46         44       0.0007           0
Jaco with the BioRob's 2.617 rad/s, 0.01          49    42         42       0.0012           0
Jaco as dm_control has it: real, 4 / 2 + friction 49    45         44       0.16             median 65 %
================================================  ====  =========  =======  ===============  ==============

(One throw of the 50 is not executed on either arm; on the Jaco its planned swing starts with the paddle in the
table.) What differs from dm_control's arm is the joints' dynamics, for the controller's sake:

* rotor inertia (``armature``): dm_control's 4 and 2 kg·m² are ten times the links' own inertia; with the
  datasheet peak torques the computed-torque controller saturates in most control blocks and misses the
  reference by up to 0.16 rad. It is :data:`ARMATURE` here (the BioRob's order of magnitude);
* joint friction (``frictionloss`` 2 and 1 N·m) is dropped, as on the BioRob (the controller's inverse dynamics
  does not model dry friction);
* the continuous joints 1, 4, 5 and 6 get finite limits (:data:`Q_MIN`, :data:`Q_MAX`; the planner needs bounds),
  joints 2 and 3 keep their real ranges;
* the velocity servos are replaced by torque motors (the simulator's controller computes torques), limited to the
  datasheet peak torques (30.5 and 6.8 N·m) as dm_control's servos are.
"""

from __future__ import annotations

import numpy as np
from dm_control import mjcf
from dm_control.entities.manipulators.kinova import jaco_arm

from rskills.sim import arm
from rskills.sim.spec import ArmModel, ArmNames, RobotSpec

REAL_VELOCITY_LIMIT = (np.deg2rad(36.0),) * 3 + (np.deg2rad(48.0),) * 3
"""The Jaco's firmware velocity limits [rad/s] (dm_control's ``jaco_arm``: 36 °/s and 48 °/s)."""
REAL_ARMATURE = (4.0, 4.0, 4.0, 2.0, 2.0, 2.0)
"""dm_control's rotor inertia per joint [kg·m²]."""
REAL_FRICTIONLOSS = (2.0, 2.0, 2.0, 1.0, 1.0, 1.0)
"""dm_control's joint friction per joint [N·m]."""
EFFORT_LIMIT = (30.5, 30.5, 30.5, 6.8, 6.8, 6.8)
"""Peak torques [N·m] of the KA-75+ (joints 1–3) and KA-58 (joints 4–6) actuators (Kinova's datasheet, as in
dm_control); the motors' ``ctrlrange`` and ``forcerange``."""
VELOCITY_LIMIT = REAL_VELOCITY_LIMIT
"""The simulated Jaco's joint velocity limits [rad/s]: the real ones (see the module docstring)."""
ARMATURE = (0.01,) * 6
"""Rotor inertia [kg·m²] per joint of the simulated Jaco (ours; keeps the light wrist stable under PD)."""
FRICTIONLOSS = (0.0,) * 6
"""Joint friction [N·m] per joint of the simulated Jaco (none, as on the BioRob)."""
JOINT_DAMPING = 0.01
"""Viscous joint damping [N·m·s/rad] (dm_control's)."""

Q_MIN = (-2.5, 0.820305, 0.331613, -2.5, -2.5, -2.5)
"""Lower joint limits [rad]: joints 2 and 3 as on the real arm (``jaco_arm.xml``), the continuous ones bounded."""
Q_MAX = (2.5, 5.462881, 5.951573, 2.5, 2.5, 2.5)
"""Upper joint limits [rad] (see :data:`Q_MIN`)."""
HOME = (0.0, 3.9, 1.6, 0.0, 0.0, 0.0)
"""Rest pose [rad]: upper arm leaning forward, forearm bent up (paddle in front of the robot)."""
PARK = (-1.5, 3.9, 1.6, 0.0, 0.0, 0.0)
"""The home pose turned toward ``+x`` [rad], away from the balls (which come in at ``x < 0``), for ball-only flights."""

TOOL_OFFSET = 0.16
"""Paddle centre beyond the wrist site [m], along the wrist's outward axis (where the Jaco hand grips: its
``gripsite`` is 0.159 m out)."""
BASE_YAW = np.pi / 2
"""Turn [rad] of the base about ``+z`` so that the arm leans toward ``-y`` at ``joint_1 = 0``."""

JOINT_NAMES = tuple(f"joint_{i}" for i in range(1, 7))
ACTUATOR_NAMES = tuple(f"motor_{i}" for i in range(1, 7))
BODY_NAMES = ("b_base", *(f"b_{i}" for i in range(1, 7)))
GEOM_NAMES = (*(f"link_{i}" for i in range(1, 6)), *(f"ring_{i}" for i in range(1, 7)), "handle", "paddle")
"""The arm geoms that collide (the base mesh, on its mount, does not)."""


def jaco_model(robot: RobotSpec) -> mjcf.RootElement:
    """The Jaco's MJCF (model ``arm``) for ``robot``: dm_control's arm, torque motors, the paddle (module docstring).

    Parameters
    ----------
    robot : RobotSpec
        A robot with ``model == "jaco"`` (six joints): its joint and effort limits go into the model.

    Returns
    -------
    mjcf.RootElement
        The arm entity's model; the paddle's geoms ``handle``, ``paddle`` and site ``paddle_centre`` are on ``b_6``.
    """
    if robot.model is None or robot.model.name != "jaco" or robot.dofs != 6:
        raise ValueError(f"robot {robot.name}: the Jaco arm needs model 'jaco' and 6 joints, got model "
                         f"{robot.model!r} with {robot.dofs}")
    root = jaco_arm.JacoArm(name="arm").mjcf_model
    root.option.remove()  # the world's options are the arena's (the Jaco's sets nativeccd="disable")
    for element in (*root.actuator.all_children(), *root.sensor.all_children()):
        element.remove()
    for name, low, high, armature, friction in zip(JOINT_NAMES, robot.q_min, robot.q_max, ARMATURE, FRICTIONLOSS):
        root.find("joint", name).set_attributes(limited=True, range=(low, high), armature=armature,
                                                frictionloss=friction, damping=JOINT_DAMPING)
    root.find("body", "b_base").quat = (np.cos(BASE_YAW / 2), 0.0, 0.0, np.sin(BASE_YAW / 2))
    for geom in root.find_all("geom"):
        geom.set_attributes(contype=arm.ARM_CONTYPE, conaffinity=arm.ARM_CONAFFINITY)
    root.find("geom", "base").set_attributes(contype=0, conaffinity=0)
    wrist = root.find("site", "wristsite")
    tool = wrist.parent.add("body", name="tool", pos=wrist.pos, quat=wrist.quat)
    collide = {"contype": arm.ARM_CONTYPE, "conaffinity": arm.ARM_CONAFFINITY}
    tool.add("geom", name="handle", type="capsule", fromto=(0, 0, 0, 0, 0, TOOL_OFFSET - arm.PADDLE_RADIUS),
             size=(0.012,), mass=0.02, rgba=(0.55, 0.35, 0.2, 1), **collide)
    tool.add("geom", name="paddle", type="cylinder", size=(arm.PADDLE_RADIUS, arm.PADDLE_THICKNESS / 2),
             pos=(0, 0, TOOL_OFFSET), euler=(-np.pi / 2, 0, 0), mass=arm.PADDLE_MASS, rgba=(0.8, 0.1, 0.1, 1),
             **collide)
    tool.add("site", name="paddle_centre", pos=(0, 0, TOOL_OFFSET), euler=(-np.pi / 2, 0, 0), size=(0.005,))
    for motor, joint, effort in zip(ACTUATOR_NAMES, JOINT_NAMES, robot.effort_limit):
        root.actuator.add("motor", name=motor, joint=joint, gear=(1,), ctrllimited=True, ctrlrange=(-effort, effort),
                          forcelimited=True, forcerange=(-effort, effort))
    return root


MODEL = ArmModel("jaco", ArmNames(JOINT_NAMES, ACTUATOR_NAMES, BODY_NAMES, GEOM_NAMES), jaco_model)
"""The Jaco's MJCF arm."""

JACO = RobotSpec(name="jaco", q_min=Q_MIN, q_max=Q_MAX, qd_max=VELOCITY_LIMIT, effort_limit=EFFORT_LIMIT, home=HOME,
                 model=MODEL, park=PARK)
"""The Kinova Jaco (dm_control's arm) with the paddle, at its real velocity and torque limits."""
