# The single joint of the thesis's imitation experiments (Figs. 3-8); not simulated. Its values are the
# library's (rskills.sim.robots.ONE_DOF); each figure states the limits its QP enforces (Fig. 5: +-2 rad).
defaults:
  - robot_schema
  - _self_
name: one_dof
