# @package _global_
# The table-tennis learning loop (Section VII): CrKR from the exact launch state to the 13-D hitting goal,
# started from 5 scripted demonstrations; epochs of 50 exploration throws, then the fixed 50-throw test set.
# One learning run, short by default (`experiment.epochs=25` for the thesis's length; Fig. 9 sweeps learner.lam).
defaults:
  - /schema/striker@experiment
  - override /robot: biorob
  - _self_
experiment:
  name: play
  description: CrKR learning to return thrown balls, test hit and success rates per epoch.
  epochs: 3
  train_throws: 50
  test_throws: 50
  # Recorded for the viewer: every 10th trial and the last epoch's test set (80 of 350 trials), thinned to every
  # 5th sample (the executed joints at 120 Hz during the swing, the planned swing at 200 Hz; the ball at its 120 Hz):
  # a recording a viewer scrubs smoothly. `experiment.record_trials=1 experiment.record_every=1` records every
  # trial at the full rate, in the MCAP log and in the Rerun recording alike (about 0.4 MB of .rrd per trial).
  record_trials: 10
  record_last_epoch: true
  record_every: 5
  resume: false  # `make play` plays anew each time
