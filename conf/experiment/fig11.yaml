# @package _global_
defaults:
  - /schema/tracking@experiment
  - override /robot: biorob
  - _self_
experiment:
  name: fig11
  description: A bouncing throw - measurements, rejected samples and the 0.5 s-ahead predictions.
  throws: 1
  record_paths: true
