# @package _global_
# The accuracy study (`make tracking`): 0.5 s-ahead error against noise and outlier rate, with and without the gate.
defaults:
  - /schema/tracking@experiment
  - override /robot: biorob
  - _self_
experiment:
  name: tracking
  description: 0.5 s-ahead prediction error before and after the bounce, against noise level and outlier rate, with and without the validation gate.
  throws: 200
  noise_stds: [0.001, 0.002, 0.005]
  outlier_rates: [0.0, 0.03, 0.1]
  gates: [chi2, none]
  predict_every: 3
