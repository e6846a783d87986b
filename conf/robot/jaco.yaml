# Kinova Jaco (dm_control's 6-DOF arm and meshes) holding the BioRob's paddle, simulated by rskills.sim. Its
# values are the library's (rskills.sim.robots.JACO, from rskills/sim/jaco.py): the real velocity limits
# (36 and 48 deg/s) and peak torques; override a limit here or on the command line (robot.qd_max=[...]).
defaults:
  - robot_schema
  - _self_
name: jaco
