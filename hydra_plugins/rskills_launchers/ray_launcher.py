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

A job whose worker dies is retried by Ray up to ``remote.max_retries`` times (it resumes from its last epoch's
checkpoint); after that it is a failed job, reported after the others have run (:func:`._jobs.died`).
"""

from __future__ import annotations

import logging
import os
from collections.abc import Sequence
from typing import Any

from hydra.core.singleton import Singleton
from hydra.core.utils import JobReturn, filter_overrides, setup_globals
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


class RayLauncher(Launcher):
    """Run each job of a sweep as a Ray task (module docstring).

    Parameters
    ----------
    address : str or None
        The cluster to join (``host:port``, ``auto``); None: ``RAY_ADDRESS`` if set, else a local instance.
    local : mapping
        ``ray.init`` options of a local instance only (``num_cpus``: None = all cores; ``object_store_memory``).
    init : mapping
        Further ``ray.init`` options, local or not (``namespace``, ``log_to_driver``, ...).
    remote : mapping
        ``ray.remote`` options of every job (``num_cpus``, ``max_retries``, ...).
    env : mapping
        Environment variables of every job (``runtime_env.env_vars``): one thread per job.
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
            return {**self.init, "address": address}
        # "local": a new instance even if `ray start` runs on this machine (None would join it).
        return {**self.init, **self.local, "address": "local", "include_dashboard": False,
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
        from hydra_plugins.hydra_ray_launcher._launcher_util import launch_job_on_ray

        try:
            remote = OmegaConf.create({**self.remote, "runtime_env": {"env_vars": self.env}})
            refs = []
            for idx, overrides in enumerate(job_overrides, start=initial_job_idx):
                log.info("\t#%d : %s", idx, " ".join(filter_overrides(overrides)))
                sweep_config = self.hydra_context.config_loader.load_sweep_config(self.config, list(overrides))
                absolute_sweep_dir(sweep_config)
                with open_dict(sweep_config):
                    sweep_config.hydra.job.id = f"job_id_for_{idx}"
                    sweep_config.hydra.job.num = idx
                refs.append(launch_job_on_ray(self.hydra_context, remote, sweep_config, self.task_function,
                                              Singleton.get_state()))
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
