"""The Ray launcher (a local instance) gives the basic launcher's logs, a killed job resumes, and the instance
listens on 127.0.0.1 only. Needs the ray extra: ``make test-ray`` (``make test`` leaves these out)."""

import json
import os
import subprocess
import sys

import pytest
from paths import ROOT
from test_launchers import check_resume, check_same_results, reference  # noqa: F401  (a fixture)

pytestmark = [pytest.mark.ray, pytest.mark.slow]


def test_ray_gives_the_basic_launchers_logs(tmp_path, reference):  # noqa: F811
    check_same_results(tmp_path, "ray", reference)


def test_a_job_killed_on_ray_resumes_when_the_sweep_is_rerun(tmp_path, reference):  # noqa: F811
    check_resume(tmp_path, "ray", reference, others_finish=True)


LISTENING = """
import json, os, subprocess
from omegaconf import OmegaConf
from sweeps import _descendants
from hydra_plugins.rskills_launchers.ray_launcher import RayLauncher
launcher = RayLauncher(local=OmegaConf.create({"num_cpus": 1}))
assert launcher.start()
import ray
try:
    ours = _descendants(os.getpid())
    lines = subprocess.run(["ss", "-ltnpH"], capture_output=True, text=True, check=True).stdout.splitlines()
    print(json.dumps([line.split()[3] for line in lines if any(f"pid={pid}," in line for pid in ours)]))
finally:
    ray.shutdown()
"""


def test_a_local_ray_instance_listens_on_127_0_0_1_only():
    result = subprocess.run([sys.executable, "-c", LISTENING], cwd=ROOT, capture_output=True, text=True,
                            timeout=300, env={**os.environ, "PYTHONPATH": str(ROOT / "tests" / "experiments")},
                            check=False)
    assert result.returncode == 0, result.stderr[-3000:]
    addresses = json.loads(result.stdout.strip().splitlines()[-1])
    assert len(addresses) >= 3, addresses  # at least the GCS's, the raylet's and a worker's ports
    assert all(a.startswith(("127.0.0.1:", "[::ffff:127.0.0.1]:")) for a in addresses), addresses


ENVIRONMENT = """
import json, os
os.environ["OMP_NUM_THREADS"] = "4"  # the driver's own; each job gets the launcher's one thread
from hydra.utils import instantiate
from omegaconf import OmegaConf
from hydra_plugins.rskills_launchers.config import RayConf
launcher = instantiate(OmegaConf.structured(RayConf), local={"num_cpus": 1})  # hydra/launcher=ray's defaults
assert launcher.start()
import ray
try:
    @ray.remote(num_cpus=1)
    def job():
        return os.environ.get("OMP_NUM_THREADS"), os.nice(0)
    print(json.dumps([*ray.get(job.remote()), os.environ["OMP_NUM_THREADS"]]))
finally:
    ray.shutdown()
"""


def test_a_local_instances_jobs_inherit_the_launchers_environment_and_niceness():
    """No task runtime_env (it would bar the instance's first workers): the local raylet starts with ``env``; and
    the jobs run at niceness 0 (Ray's default is 15), as joblib's do."""
    result = subprocess.run([sys.executable, "-c", ENVIRONMENT], cwd=ROOT, capture_output=True, text=True,
                            timeout=300, check=False)
    assert result.returncode == 0, result.stderr[-3000:]
    threads, niceness, driver = json.loads(result.stdout.strip().splitlines()[-1])
    assert threads == "1" and driver == "4"  # and the driver's own environment is given back
    assert niceness == os.nice(0)  # the driver's (this test's) niceness, 0 unless the test itself runs niced


SETTINGS = """
import json, os
from hydra.utils import instantiate
from omegaconf import OmegaConf
from sweeps import _descendants
from hydra_plugins.rskills_launchers.config import RayConf
launcher = instantiate(OmegaConf.structured(RayConf), local={"num_cpus": 1})  # hydra/launcher=ray's defaults
assert launcher.start()
import ray
try:
    environments = {}
    for pid in _descendants(os.getpid()):
        try:
            command = open(f"/proc/{pid}/cmdline").read()
            pairs = open(f"/proc/{pid}/environ").read().split("\\0")
        except OSError:
            continue
        for name in ("log_monitor.py", "dashboard/agent.py"):
            if name in command:
                environments[name] = dict(pair.split("=", 1) for pair in pairs if "=" in pair)
    print(json.dumps({"system_config": ray._private.state.state.get_system_config(), "environments": environments}))
finally:
    ray.shutdown()
"""


def test_a_local_instance_runs_with_the_launchers_ray_settings():
    """Every ``local.system_config`` setting is in the running instance's config (the GCS's; Ray stops at start-up
    on a name it does not know), and ``local.env`` is in the environment of the processes that read it."""
    from hydra_plugins.rskills_launchers.config import RAY_ENV, RAY_SYSTEM_CONFIG

    result = subprocess.run([sys.executable, "-c", SETTINGS], cwd=ROOT, capture_output=True, text=True,
                            timeout=300, env={**os.environ, "PYTHONPATH": str(ROOT / "tests" / "experiments")},
                            check=False)
    assert result.returncode == 0, result.stderr[-3000:]
    found = json.loads(result.stdout.strip().splitlines()[-1])
    assert {name: found["system_config"].get(name) for name in RAY_SYSTEM_CONFIG} == RAY_SYSTEM_CONFIG
    assert sorted(found["environments"]) == ["dashboard/agent.py", "log_monitor.py"]
    for environment in found["environments"].values():
        assert {name: environment.get(name) for name in RAY_ENV} == RAY_ENV
