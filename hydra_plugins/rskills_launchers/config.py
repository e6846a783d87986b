"""The launcher configs ``hydra/launcher=ray``, ``submitit_local`` and ``submitit_slurm``, with this project's
defaults: one CPU and one BLAS/OpenMP thread per job.

:func:`register` stores them in Hydra's ConfigStore in place of the plugins' configs of the same names; it runs
Hydra's plugin scan first, because the scan stores the plugins' configs again, in an order that depends on
``sys.path``. ``experiments.run`` calls it before Hydra composes a config. Composing needs neither Ray nor
submitit nor a cluster.
"""

# No `from __future__ import annotations`: Hydra's plugin scan runs this module outside sys.modules, where
# dataclasses cannot resolve string annotations.
from dataclasses import dataclass, field
from typing import Any

from hydra.core.config_store import ConfigStore

ONE_THREAD = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
              "MUJOCO_GL": "${oc.env:MUJOCO_GL,egl}"}
"""Every job's environment: a sweep runs one single-threaded process per core."""
EXPORTS = [f"export {name}={value}" for name, value in ONE_THREAD.items()]
"""The same, as the shell commands a submitit job runs before Python starts (its ``setup``)."""


RAY_SYSTEM_CONFIG = {
    "worker_niceness": 0,
    "raylet_report_resources_period_milliseconds": 1000,
    "raylet_check_gc_period_milliseconds": 1000,
    "memory_monitor_refresh_ms": 1000,
    "event_stats": False,
    "enable_metrics_collection": False,
}
"""A local instance's Ray settings (``ray.init``'s ``_system_config``; names from Ray's ``ray_config_def.h``, found
in the installed raylet's and GCS server's binaries; Ray refuses a name it does not know).

- ``worker_niceness`` 0: Ray starts its workers at niceness 15 (its default, to keep its own processes responsive),
  so that any other process at niceness 0 in the same scheduling group, the sweep's driver and Ray's own servers
  included, takes the core from a job as soon as it wakes; joblib's and submitit's jobs run at 0.
- The rest make Ray's own processes wake less while the jobs run, on the jobs' cores (README, "Sweeps"): the
  raylet reports its resources to the GCS and checks for memory pressure every 1 s (Ray: every 100 ms; one node
  schedules its tasks itself), its out-of-memory monitor looks every 1 s (250 ms); no event-loop statistics, no
  metrics (the dashboard that shows them is off)."""

RAY_ENV = {
    "RAY_LOG_MONITOR_MANY_FILES_THRESHOLD": "0",
    "LOG_NAME_UPDATE_INTERVAL_S": "5",
    "RAY_DASHBOARD_AGENT_CHECK_PARENT_INTERVAL_S": "2",
    "REPORTER_UPDATE_INTERVAL_MS": "60000",
}
"""A local instance's Ray processes' environment variables (names from the installed Ray's Python sources).

- The log monitor looks for new log files every 5 s instead of on every 0.1-s pass (it does so on every pass while
  there are fewer than ``RAY_LOG_MONITOR_MANY_FILES_THRESHOLD`` files, 1000); it still reads the open ones every
  0.1 s, and the logs stay in their files.
- The dashboard agent checks that its raylet lives every 2 s (0.4 s) and collects the node's statistics for the
  (switched-off) dashboard every 60 s (5 s)."""


@dataclass
class RayLocalConf:
    """``ray.init`` options of a local instance (a cluster's nodes set theirs with ``ray start``)."""

    num_cpus: int | None = None  # None: every core; each job takes remote.num_cpus of them
    object_store_memory: int = 78_643_200  # bytes; the jobs pass configs and return small results
    system_config: dict[str, Any] = field(default_factory=lambda: dict(RAY_SYSTEM_CONFIG))  # ray.init's _system_config
    env: dict[str, str] = field(default_factory=lambda: dict(RAY_ENV))  # Ray's own processes' environment


@dataclass
class RayConf:
    """``hydra/launcher=ray`` (:class:`~hydra_plugins.rskills_launchers.ray_launcher.RayLauncher`)."""

    _target_: str = "hydra_plugins.rskills_launchers.ray_launcher.RayLauncher"
    address: str | None = None  # a cluster (host:port printed by `ray start --head`, or "auto"); None: RAY_ADDRESS
    local: RayLocalConf = field(default_factory=RayLocalConf)
    init: dict[str, Any] = field(default_factory=dict)  # further ray.init options
    remote: dict[str, Any] = field(default_factory=lambda: {"num_cpus": 1, "max_retries": 3})
    env: dict[str, str] = field(default_factory=lambda: dict(ONE_THREAD))


def _store_ray() -> None:
    ConfigStore.instance().store(group="hydra/launcher", name="ray", node=RayConf, provider="rskills")


def _store_submitit() -> None:
    try:
        from hydra_plugins.hydra_submitit_launcher.config import LocalQueueConf, SlurmQueueConf
    except ImportError:
        return  # hydra-submitit-launcher is not installed: its launchers are unknown

    @dataclass
    class SubmititLocalConf(LocalQueueConf):
        """``hydra/launcher=submitit_local``: each job a separate process on this machine, at most
        ``array_parallelism`` at once (None: one per core)."""

        _target_: str = "hydra_plugins.rskills_launchers.submitit_launcher.LocalLauncher"
        timeout_min: int = 24 * 60
        cpus_per_task: int | None = 1
        array_parallelism: int | None = None
        setup: list[str] = field(default_factory=lambda: list(EXPORTS))

    @dataclass
    class SubmititSlurmConf(SlurmQueueConf):
        """``hydra/launcher=submitit_slurm``: one Slurm job (array task) per sweep job."""

        _target_: str = "hydra_plugins.rskills_launchers.submitit_launcher.SlurmLauncher"
        partition: str | None = None  # None: the cluster's default partition
        timeout_min: int = 60  # per job; a Fig. 9 job took about 1 min of one core here
        max_num_timeout: int = 3  # a job that reaches timeout_min is requeued and resumes from its checkpoint
        cpus_per_task: int | None = 1
        mem_gb: int | None = 2
        setup: list[str] | None = field(default_factory=lambda: list(EXPORTS))

    store = ConfigStore.instance().store
    store(group="hydra/launcher", name="submitit_local", node=SubmititLocalConf, provider="rskills")
    store(group="hydra/launcher", name="submitit_slurm", node=SubmititSlurmConf, provider="rskills")


def register() -> None:
    """Store ``hydra/launcher`` ``ray``, ``submitit_local`` and ``submitit_slurm`` (the latter two only if
    hydra-submitit-launcher is installed), replacing the plugins' configs of these names."""
    from hydra.core.plugins import Plugins

    Plugins.instance()  # the plugin scan, once per process: it would store the plugins' configs after ours
    _store_ray()
    _store_submitit()
