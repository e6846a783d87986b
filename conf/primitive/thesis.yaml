# DMP, QPMP and the tracking controller with the values of the thesis's code (reference-values.md §1).
defaults:
  - primitive_schema
  - _self_
dt: 0.001
smoothing: {window: 201, order: 5}
qpmp: {n_basis: 100, lazy: true, neighbourhood: 0, accel_off_fraction: 0.0}
dmp: {n_basis: 100, alpha_y: 15.0, alpha_z: 4.0}
controller: {alpha: 15.0}
