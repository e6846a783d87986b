# @package _global_
# Fig. 9: the table-tennis learning loop for lambda in {0.01, 0.1, 1.0, 2.0} x 5 seeds (`make fig9` runs the
# sweep with the joblib launcher): 25 epochs of 50 exploration throws, each followed by the fixed 50-throw test set;
# both state sources (experiment.state_source=launch,ekf: the launch state and the EKF's estimate).
defaults:
  - /schema/striker@experiment
  - override /robot: biorob
  - _self_
experiment:
  name: fig9
  description: Test success rate per epoch of CrKR learning to return thrown balls, for four values of lambda.
  epochs: 25
  train_throws: 50
  test_throws: 50
  # The final policy plays the 200-throw final set once (/final); a validation run (experiment.evaluation=validation
  # experiment.test_throws=100, `make validate`) plays the validation set every epoch instead, and no final set.
  final_throws: 200
  # Executed trials logged in the sweep: every 10th trial and the last epoch's test set, their trajectories thinned
  # to every 5th sample (the executed joints at 120 Hz during the swing, the planned swing at 200 Hz).
  record_trials: 10
  record_last_epoch: true
  record_every: 5
logging:
  chunk_size: 65536  # bytes: a killed job loses at most about an epoch of its log (it resumes before it)
