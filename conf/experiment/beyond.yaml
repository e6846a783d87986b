# @package _global_
# Beyond the thesis (issue 13, `make beyond`): Fig. 9's loop, protocol and throw sets, with one change chosen on the
# validation set (README, "The protocol"): CrKR learns the residual from a prior mean, the scripted striker's goal
# for the flight the ball model predicts from the decided state (rskills/skill/prior.py; the thesis's CrKR has a zero
# prior mean). lambda = 1, the lambda chosen on validation, on both state sources x 5 seeds:
#   python -m experiments.run -m experiment=beyond learner.lam=1.0 seed=0,1,2,3,4 experiment.state_source=launch,ekf
defaults:
  - fig9
  - _self_
experiment:
  name: beyond
  description: Test success rate per epoch of CrKR with a prior mean from the ball model, beyond the thesis.
  prior_mean: arrival
