"""``hydra/launcher=ray``: a sweep's jobs as Ray tasks, on a local instance bound to 127.0.0.1 or on a cluster.

Without an address (``address: null`` and no ``RAY_ADDRESS`` in the environment) the launcher starts a local Ray
instance for the sweep and shuts it down at its end. Its dashboard is off and every port it opens listens on
127.0.0.1 only: Ray binds its gRPC servers to all interfaces unless its node address is the loopback one, and it
turns the address 127.0.0.1 given to ``ray.init`` into the machine's reachable address unless
``RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER=0`` is set before Ray is imported (Ray 2.61, ``services.get_node_ip_address``),
so the launcher sets it. With an address (``ray start --head`` printed it) it joins that cluster and passes no
resources of its own (Ray refuses them when joining).

Each job is one task of ``remote.num_cpus`` CPUs (1) with one BLAS/OpenMP thread (``env``). The driver's working
directory is on every worker's ``sys.path`` (Ray does this), and the sweep directory is made absolute: a cluster
must share the checkout and ``results/`` at the same path on every node. Ray's usage statistics are switched off
(``RAY_USAGE_STATS_ENABLED=0``): nothing leaves the machine or the configured cluster.

What makes a local sweep start sooner (``make bench-sweep`` measured each):

- a local instance's workers inherit ``env`` from the environment that ``ray.init`` starts the raylet in, rather
  than from a task ``runtime_env``: a task with a runtime environment cannot run on the workers that Ray starts
  with the instance, and waits for new ones (on a cluster, whose nodes have their own environments, ``env`` is
  the job's ``runtime_env``);
- each job's config is composed on its worker, as joblib's workers do, instead of one after the other in the
  driver before the job can be submitted.

And what makes a local instance's own processes wake less on the jobs' cores: its workers at niceness 0 and
quieter timers (``local.system_config``, ``ray.init``'s ``_system_config``), and the log monitor's and dashboard
agent's intervals (``local.env``, set while the instance starts); :mod:`.config` says what each one does.

A job whose worker dies is retried by Ray up to ``remote.max_retries`` times (it resumes from its last epoch's
checkpoint); after that it is a failed job, reported after the others have run (:func:`._jobs.died`).
"""

from __future__ import annotations

import contextlib
import logging
import os
from collections.abc import Iterator, Mapping, Sequence
from typing import Any

from hydra.core.hydra_config import HydraConfig
from hydra.core.singleton import Singleton
from hydra.core.utils import JobReturn, filter_overrides, run_job, setup_globals
from hydra.plugins.launcher import Launcher
from hydra.types import HydraContext, TaskFunction
from omegaconf import DictConfig, OmegaConf, open_dict

from ._jobs import absolute_sweep_dir, died

log = logging.getLogger(__name__)

LOOPBACK = "127.0.0.1"
LOOPBACK_SWITCH = "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"
"""Ray's switch that, set to 0 before ``import ray``, makes a node's address the loopback one."""


def _plain(node: Any) -> dict[str, Any]:
    return dict(OmegaConf.to_container(node, resolve=True)) if node is not None else {}


@contextlib.contextmanager
def _environment(env: Mapping[str, str]) -> Iterator[None]:
    """``env`` in this process's environment while inside (the processes started meanwhile inherit it)."""
    saved = {name: os.environ.get(name) for name in env}
    os.environ.update(env)
    try:
        yield
    finally:
        for name, value in saved.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value


def run_one(hydra_context: HydraContext, config: DictConfig, overrides: Sequence[str], idx: int, cwd: str,
            task_function: TaskFunction, singleton_state: dict[Any, Any]) -> JobReturn:
    """Job ``idx`` of the sweep, on a Ray worker: its config composed from the sweep's ``config`` and the job's
    ``overrides`` (as joblib's workers do), its sweep directory made absolute against the driver's ``cwd``."""
    setup_globals()
    Singleton.set_state(singleton_state)
    sweep_config = hydra_context.config_loader.load_sweep_config(config, list(overrides))
    absolute_sweep_dir(sweep_config, cwd)
    with open_dict(sweep_config):
        sweep_config.hydra.job.id = f"job_id_for_{idx}"
        sweep_config.hydra.job.num = idx
    HydraConfig.instance().set_config(sweep_config)
    return run_job(hydra_context=hydra_context, task_function=task_function, config=sweep_config,
                   job_dir_key="hydra.sweep.dir", job_subdir_key="hydra.sweep.subdir")


class RayLauncher(Launcher):
    """Run each job of a sweep as a Ray task (module docstring).

    Parameters
    ----------
    address : str or None
        The cluster to join (``host:port``, ``auto``); None: ``RAY_ADDRESS`` if set, else a local instance.
    local : mapping
        ``ray.init`` options of a local instance only (``num_cpus``: None = all cores; ``object_store_memory``;
        ``system_config``: Ray's settings, ``ray.init``'s ``_system_config``, e.g. ``worker_niceness``; ``env``:
        environment variables that Ray's own processes read, set while the instance starts).
    init : mapping
        Further ``ray.init`` options, local or not (``namespace``, ``log_to_driver``, ...).
    remote : mapping
        ``ray.remote`` options of every job (``num_cpus``, ``max_retries``, ...).
    env : mapping
        Environment variables of every job: one thread per job (a local instance inherits them, a cluster's
        jobs get them as the ``runtime_env``'s ``env_vars``).
    """

    def __init__(self, address: str | None = None, local: DictConfig | None = None, init: DictConfig | None = None,
                 remote: DictConfig | None = None, env: DictConfig | None = None) -> None:
        self.address = address
        self.local, self.init, self.remote = _plain(local), _plain(init), _plain(remote)
        self.env = {str(k): str(v) for k, v in _plain(env).items()}
        self.config: DictConfig | None = None
        self.hydra_context: HydraContext | None = None
        self.task_function: TaskFunction | None = None

    def setup(self, *, hydra_context: HydraContext, task_function: TaskFunction, config: DictConfig) -> None:
        self.config, self.hydra_context, self.task_function = config, hydra_context, task_function

    def init_options(self, address: str | None) -> dict[str, Any]:
        """The ``ray.init`` options: joining ``address``, or (None) a local instance on 127.0.0.1."""
        if address is not None:
            runtime_env = dict(self.init.get("runtime_env") or {})
            runtime_env["env_vars"] = {**runtime_env.get("env_vars", {}), **self.env}
            return {**self.init, "address": address, "runtime_env": runtime_env}
        local = dict(self.local)
        local.pop("env", None)  # not a ray.init option: the environment the instance starts in (start)
        system_config = local.pop("system_config", None)
        if system_config:
            local["_system_config"] = system_config
        # "local": a new instance even if `ray start` runs on this machine (None would join it).
        return {**self.init, **local, "address": "local", "include_dashboard": False,
                "dashboard_host": LOOPBACK, "_node_ip_address": LOOPBACK}

    def start(self) -> bool:
        """Start a local instance, or join the configured cluster, unless Ray runs in this process already.

        Returns True if this call started or joined Ray (the caller then shuts it down). Raises RuntimeError if a
        local instance would listen on more than 127.0.0.1 (Ray was imported before the switch could be set).
        """
        address = self.address or os.environ.get("RAY_ADDRESS") or None
        os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
        if address is None:
            os.environ[LOOPBACK_SWITCH] = "0"
        import ray

        if ray.is_initialized():
            return False
        log.info("Ray: %s", f"joining the cluster at {address}" if address else "starting a local instance")
        if address is None:
            ray_env = {str(k): str(v) for k, v in (self.local.get("env") or {}).items()}
            with _environment({**ray_env, **self.env}):  # the raylet, and so every worker, inherits it
                ray.init(**self.init_options(address))
        else:
            ray.init(**self.init_options(address))
        if address is None:
            addresses = {node["NodeManagerAddress"] for node in ray.nodes() if node.get("Alive")}
            if addresses != {LOOPBACK}:
                ray.shutdown()
                raise RuntimeError(f"the local Ray instance listens on {sorted(addresses)}, not only on {LOOPBACK}: "
                                   f"Ray was imported before the launcher could set {LOOPBACK_SWITCH}=0")
        return True

    def launch(self, job_overrides: Sequence[Sequence[str]], initial_job_idx: int) -> Sequence[JobReturn]:
        assert self.config is not None and self.hydra_context is not None and self.task_function is not None
        setup_globals()
        started = self.start()
        import ray

        try:
            job = ray.remote(**self.remote)(run_one)
            state, cwd = Singleton.get_state(), os.getcwd()
            refs = []
            for idx, overrides in enumerate(job_overrides, start=initial_job_idx):
                log.info("\t#%d : %s", idx, " ".join(filter_overrides(overrides)))
                refs.append(job.remote(self.hydra_context, self.config, list(overrides), idx, cwd,
                                       self.task_function, state))
            results = []
            for overrides, ref in zip(job_overrides, refs, strict=True):
                try:
                    results.append(ray.get(ref))
                except ray.exceptions.RayError as error:  # the worker died: report, and wait for the others
                    results.append(died(overrides, error))
            return results
        finally:
            if started:
                ray.shutdown()
