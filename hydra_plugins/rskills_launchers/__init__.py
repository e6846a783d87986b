"""Hydra launchers of this project: Ray and submitit with the behaviour a long sweep needs.

They build on the maintained plugins (hydra-ray-launcher's configs and pinned Ray, hydra-submitit-launcher's
executors) rather than replace them: each job still runs through ``hydra.core.utils.run_job``. What they add:

- a job that dies (its process killed, its node lost) is reported as that job's failure after the other jobs have
  run, instead of stopping the sweep (:func:`._jobs.died`);
- Ray: a local instance whose every port binds to 127.0.0.1, or a cluster joined by address; each job's config
  composed on its worker and a local instance's workers started in the jobs' environment, so that a sweep starts
  sooner (:mod:`.ray_launcher`);
- submitit's local executor: at most ``array_parallelism`` jobs at once, like Slurm's job arrays
  (:mod:`.submitit_launcher`).

Hydra imports every module here when it scans for plugins, so Ray and submitit are imported only when a sweep
launches.
"""
