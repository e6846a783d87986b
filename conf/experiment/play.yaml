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
  epochs: 5
  train_throws: 50
  test_throws: 50
  record_trials: 1  # every trial's trajectories, ball and arm, at the full rate
  resume: false  # `make play` plays anew each time
