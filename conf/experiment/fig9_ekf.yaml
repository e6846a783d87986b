# @package _global_
# Fig. 9's learning loop deciding on the ball tracker's estimate alone (`make fig9` sweeps it beside the launch
# state, as experiment=fig9 experiment.state_source=ekf: the same settings): the ball flies 0.075 s
# (10 camera frames), the simulated 120 FPS motion capture (2 mm noise, 3 % false detections) sees it, the EKF
# tracks it, and CrKR maps the estimate [p, v] (world frame) at that frame to the hitting goal; a swing that would
# start before the decision is infeasible. Sweep it like fig9:
#   python -m experiments.run -m experiment=fig9_ekf learner.lam=0.1,1.0 seed=0,1,2,3,4 hydra/launcher=joblib
defaults:
  - fig9
  - _self_
experiment:
  name: fig9_ekf
  description: Test success rate per epoch of CrKR learning to return thrown balls from the EKF's estimate.
  state_source: ekf
  decision_time: 0.075
