"""What the launchers share: a job whose process died, as a failed Hydra job; a sweep's directory made absolute."""

from __future__ import annotations

import logging
import os
from collections.abc import Sequence

from hydra.core.utils import JobReturn, JobStatus, filter_overrides
from omegaconf import DictConfig, open_dict

log = logging.getLogger(__name__)


def died(overrides: Sequence[str], error: BaseException) -> JobReturn:
    """A failed job for one whose process died before returning (killed, out of memory, node lost).

    Hydra raises ``error`` when it reads the job's return value, after every other job of the batch has run, the
    way it does for a job that raised: the sweep exits non-zero and a rerun resumes the job
    (``experiment.resume``).
    """
    log.error("job %s died: %s: %s", " ".join(filter_overrides(list(overrides))), type(error).__name__, error)
    job = JobReturn(overrides=list(overrides), status=JobStatus.FAILED)
    job.return_value = error
    return job


def absolute_sweep_dir(sweep_config: DictConfig, cwd: str | None = None) -> None:
    """Make ``hydra.sweep.dir`` absolute against ``cwd``, the launching process's working directory (None: this
    process's), so that a job started elsewhere (a cluster node, another working directory) writes where the joblib
    sweep writes; needs a shared file system."""
    with open_dict(sweep_config):
        sweep_config.hydra.sweep.dir = os.path.abspath(os.path.join(cwd or os.getcwd(),
                                                                    str(sweep_config.hydra.sweep.dir)))
