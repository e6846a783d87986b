"""``hydra/launcher=submitit_local`` and ``submitit_slurm``: hydra-submitit-launcher's launchers, with a job that
dies reported as that job's failure after the others have run (:func:`._jobs.died`).

The local one runs at most ``array_parallelism`` jobs at once (None: one per core), in waves of that many, the way
a Slurm job array limits its running tasks; submitit's local executor alone starts every job at once. The Slurm
one keeps the plugin's behaviour, requeueing a job that reaches its time limit up to ``max_num_timeout`` times;
the requeued job resumes from its last epoch's checkpoint (``experiment.resume``). Jobs write where the joblib
sweep writes: on Slurm, the checkout and ``results/`` must be on a file system every node shares.
"""

from __future__ import annotations

import logging
import os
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

    def _run(self, params: dict[str, Any], job_overrides: Sequence[Sequence[str]],
             initial_job_idx: int) -> list[JobReturn]:
        """Submit the jobs as one array; each job's result, or a failure for a job that died."""
        import submitit

        assert self.config is not None
        log.info("submitit %s: %d jobs, sweep output dir %s", self._EXECUTOR, len(job_overrides),
                 self.config.hydra.sweep.dir)
        absolute_sweep_dir(self.config)  # the jobs run from the submitting directory, or a node's
        Path(str(self.config.hydra.sweep.dir)).mkdir(parents=True, exist_ok=True)
        arguments = []
        for idx, overrides in enumerate(job_overrides, start=initial_job_idx):
            log.info("\t#%d : %s", idx, " ".join(filter_overrides(overrides)))
            arguments.append((list(overrides), "hydra.sweep.dir", idx, f"job_id_for_{idx}", Singleton.get_state()))
        jobs = self._executor(params).map_array(self, *zip(*arguments, strict=True))
        results = []
        for overrides, job in zip(job_overrides, jobs, strict=True):
            try:
                results.append(job.results()[0])
            except submitit.core.utils.UncompletedJobError as error:  # also FailedJobError
                results.append(died(overrides, error))
        return results

    def launch(self, job_overrides: Sequence[Sequence[str]], initial_job_idx: int) -> Sequence[JobReturn]:
        return self._run(self.params, job_overrides, initial_job_idx)


class LocalLauncher(_Launcher):
    """Each job a process of submitit's local executor, at most ``array_parallelism`` at once."""

    _EXECUTOR = "local"

    def launch(self, job_overrides: Sequence[Sequence[str]], initial_job_idx: int) -> Sequence[JobReturn]:
        params = dict(self.params)
        wave = params.pop("array_parallelism", None) or os.cpu_count() or 1
        results: list[JobReturn] = []
        for start in range(0, len(job_overrides), wave):
            results += self._run(params, job_overrides[start:start + wave], initial_job_idx + start)
        return results


class SlurmLauncher(_Launcher):
    """Each job a task of a Slurm job array (``sbatch``)."""

    _EXECUTOR = "slurm"
