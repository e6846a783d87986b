# Ball EKF of Section VIII (reference-values.md §1). R is the motion capture's noise and the gate is chosen per
# experiment (experiment.gates); restitution is measured on the simulator (0.921, 0.920, -0.905 +- 0.004/0.013
# over the 50 test throws, rskills.sim.calibration.table_velocity_factors; tests/experiments/test_config.py checks
# it); bounce_std models the spin and friction the reflection ignores (0 = the thesis's model).
defaults:
  - tracker_schema
  - _self_
name: ekf
rate_hz: 120.0
process_noise: 0.001
max_rejections: 4
restitution: [0.92, 0.92, -0.905]
bounce_std: 0.1
