"""Hydra launchers of this project: Ray and submitit with the behaviour a long sweep needs.

They wrap the maintained plugins (hydra-ray-launcher, hydra-submitit-launcher) rather than replace them: each job
still runs through ``hydra.core.utils.run_job``. What they add:

- a job that dies (its process killed, its node lost) is reported as that job's failure after the other jobs have
  run, instead of stopping the sweep (:func:`results.collect`);
- Ray: a local instance whose every port binds to 127.0.0.1, or a cluster joined by address
  (:mod:`.ray_launcher`);
- submitit's local executor: at most ``array_parallelism`` jobs at once, like Slurm's job arrays
  (:mod:`.submitit_launcher`).

Hydra imports every module here when it scans for plugins, so Ray and submitit are imported only when a sweep
launches.
"""
