# rskills: one run = one experiment. `python -m experiments.run experiment=fig4` (or `make fig4`).
defaults:
  - config_schema
  - robot: one_dof
  - primitive: thesis
  - learner: crkr
  - tracker: ekf
  - logging: default
  # last, so that an experiment can choose other groups for itself (`override /learner: toy`)
  - experiment: fig4
  - _self_

seed: 0
run_name: default

hydra:
  callbacks:
    # every value's range and each schema's cross-field rules, before the run directory exists (experiments/validate.py)
    validate:
      _target_: experiments.validate.ValidateAtStart
  run:
    dir: results/runs/${experiment.name}/${run_name}
  sweep:
    dir: results/runs/${experiment.name}/sweep
    subdir: ${hydra:job.override_dirname}
  job:
    chdir: false
    config:
      override_dirname:
        exclude_keys: [experiment, hydra/launcher, hydra.launcher.n_jobs, hydra.sweep.dir, logging.rerun, logging.rerun_addr, logging.progress, run_name]
