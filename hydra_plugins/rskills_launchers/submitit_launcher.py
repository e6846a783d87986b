"""``hydra/launcher=submitit_local`` and ``submitit_slurm``: hydra-submitit-launcher's launchers, with a job that
dies reported as that job's failure after the others have run (:func:`._jobs.died`).

The local one runs at most ``array_parallelism`` jobs at once (None: one per core) and starts the next job as soon
as one ends, the way a Slurm job array limits its running tasks (``--array=…%N``); submitit's local executor alone
starts every job at once. It checks its running jobs every :data:`POLL_S` (submitit's own ``Job.wait`` sleeps 1 s
between checks, which a job that takes a few seconds would spend idle). The Slurm
one keeps the plugin's behaviour, requeueing a job that reaches its time limit up to ``max_num_timeout`` times;
the requeued job resumes from its last epoch's checkpoint (``experiment.resume``). Jobs write where the joblib
sweep writes: on Slurm, the checkout and ``results/`` must be on a file system every node shares.
"""

from __future__ import annotations

import logging
import os
import time
from collections import deque
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from hydra.core.singleton import Singleton
from hydra.core.utils import JobReturn, filter_overrides
from hydra_plugins.hydra_submitit_launcher import submitit_launcher as plugin
from hydra_plugins.hydra_submitit_launcher.config import BaseQueueConf
from omegaconf import OmegaConf

from ._jobs import absolute_sweep_dir, died

log = logging.getLogger(__name__)

POLL_S = 0.1
"""How often the local launcher checks whether a running job has ended [s]."""


class _Launcher(plugin.BaseSubmititLauncher):
    INIT_KEYS = ("max_num_timeout",)
    """Parameters of the executor's constructor (the others go to ``update_parameters``)."""

    def _executor(self, params: dict[str, Any]) -> Any:
        """The plugin's executor for ``params`` (its ``launch`` builds the same one)."""
        import submitit

        params = dict(params)
        init = {f"{self._EXECUTOR}_{key}": params.pop(key) for key in self.INIT_KEYS if key in params}
        executor = submitit.AutoExecutor(cluster=self._EXECUTOR, folder=params.pop("submitit_folder"), **init)
        common = set(OmegaConf.structured(BaseQueueConf).keys())
        executor.update_parameters(**{k if k in common else f"{self._EXECUTOR}_{k}": v for k, v in params.items()})
        return executor

    def _prepare(self, jobs: int) -> None:
        """Log the sweep and make its directory, absolute: the jobs run from the submitting directory, or a node's."""
        assert self.config is not None
        log.info("submitit %s: %d jobs, sweep output dir %s", self._EXECUTOR, jobs, self.config.hydra.sweep.dir)
        absolute_sweep_dir(self.config)
        Path(str(self.config.hydra.sweep.dir)).mkdir(parents=True, exist_ok=True)

    @staticmethod
    def _arguments(overrides: Sequence[str], idx: int) -> tuple[Any, ...]:
        """The arguments of job ``idx`` for the plugin's ``__call__``."""
        log.info("\t#%d : %s", idx, " ".join(filter_overrides(overrides)))
        return list(overrides), "hydra.sweep.dir", idx, f"job_id_for_{idx}", Singleton.get_state()

    @staticmethod
    def _result(overrides: Sequence[str], job: Any) -> JobReturn:
        """A submitted job's result, or a failure if it died."""
        import submitit

        try:
            return job.results()[0]
        except submitit.core.utils.UncompletedJobError as error:  # also FailedJobError
            return died(overrides, error)

    def _run(self, params: dict[str, Any], job_overrides: Sequence[Sequence[str]],
             initial_job_idx: int) -> list[JobReturn]:
        """Submit the jobs as one array; each job's result, or a failure for a job that died."""
        self._prepare(len(job_overrides))
        arguments = [self._arguments(overrides, idx) for idx, overrides in enumerate(job_overrides, initial_job_idx)]
        jobs = self._executor(params).map_array(self, *zip(*arguments, strict=True))
        return [self._result(overrides, job) for overrides, job in zip(job_overrides, jobs, strict=True)]

    def launch(self, job_overrides: Sequence[Sequence[str]], initial_job_idx: int) -> Sequence[JobReturn]:
        return self._run(self.params, job_overrides, initial_job_idx)


class LocalLauncher(_Launcher):
    """Each job a process of submitit's local executor, at most ``array_parallelism`` at once; the next job starts
    as soon as one ends."""

    _EXECUTOR = "local"

    def launch(self, job_overrides: Sequence[Sequence[str]], initial_job_idx: int) -> Sequence[JobReturn]:
        params = dict(self.params)
        slots = params.pop("array_parallelism", None) or os.cpu_count() or 1
        self._prepare(len(job_overrides))
        executor = self._executor(params)
        waiting = deque(enumerate(job_overrides))
        running: dict[int, Any] = {}
        results: dict[int, JobReturn] = {}
        while waiting or running:
            while waiting and len(running) < slots:
                i, overrides = waiting.popleft()
                running[i] = executor.submit(self, *self._arguments(overrides, initial_job_idx + i))
            ended = [i for i, job in running.items() if job.done()]
            for i in ended:
                results[i] = self._result(job_overrides[i], running.pop(i))
            if not ended:
                time.sleep(POLL_S)
        return [results[i] for i in range(len(job_overrides))]


class SlurmLauncher(_Launcher):
    """Each job a task of a Slurm job array (``sbatch``)."""

    _EXECUTOR = "slurm"
