# Ball EKF of Section VIII (reference-values.md §1). R is the motion capture's noise and the gate is chosen per
# experiment (experiment.gates). The bounce model is fitted by least squares on 100 simulated throws (seed
# rskills.sim.calibration.BOUNCE_FIT_SEED = 20261213, disjoint from the tracking study's and the tests'):
#   fit_table_bounce(Simulator(), zip(*Thrower().sample_many(default_rng(BOUNCE_FIT_SEED), 100)))
# gave e_t 0.9185, e_n -0.9267, spin_lift 0.0416 1/m, contact_time 7.00 ms (rms 2.1 mm of the predictions through
# the bounce against 8.2 mm for the best spinless, instantaneous bounce), on the softer table contact of
# rskills.sim.contacts.TABLE_STIFFNESS (before it: 0.9203, -0.9184, 0.0509, 4.04 ms, rms 7.0 mm, most of it the
# scatter of the normal restitution over where in a step the contact begins). tests/experiments/test_config.py checks
# these values on 20 held-out throws (the fixed test set); tests/sim/test_bounce_fit.py the fit itself. bounce_std
# is extra velocity noise at a bounce (0 = the thesis's model); process_noise 3e-4 and bounce_std 0.05 were chosen
# on validation runs of seed 101 (docs/results.md, "Choices, judged on validation throws").
defaults:
  - tracker_schema
  - _self_
name: ekf
rate_hz: 120.0
process_noise: 0.0003
max_rejections: 4
restitution: [0.9185, 0.9185, -0.9267]
spin_lift: 0.0416
contact_time: 0.00700
bounce_std: 0.05
