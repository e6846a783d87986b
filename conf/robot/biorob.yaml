# BioRob V3 X6, the thesis's 6-DOF arm (reference-values.md §1), simulated by rskills.sim.
# Its values are the library's (rskills.sim.robots.BIOROB, from rskills/sim/arm.py). To change a limit for a
# run, override it here or on the command line (robot.qd_max=[...]): one value per joint, checked at start-up.
defaults:
  - robot_schema
  - _self_
name: biorob
