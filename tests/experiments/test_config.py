"""The Hydra configs compose, and bad ones fail at start-up with a message naming what is wrong."""

import subprocess
import sys

import pytest
from hydra.errors import ConfigCompositionException
from omegaconf.errors import ValidationError
from paths import CONF, EXPERIMENTS


def test_there_are_experiments():
    assert {"fig3", "fig4", "fig5", "fig6", "fig7", "fig8"} <= set(EXPERIMENTS)


@pytest.mark.parametrize("experiment", EXPERIMENTS)
def test_every_experiment_config_composes(compose_config, experiment):
    cfg = compose_config(f"experiment={experiment}")
    assert cfg.experiment.name == experiment


@pytest.mark.parametrize("launcher", ["basic", "joblib", "submitit_local", "submitit_slurm", "ray"])
def test_launchers_compose_without_a_cluster(compose_config, launcher):
    cfg = compose_config("experiment=fig4", f"hydra/launcher={launcher}", hydra=True)
    assert "_target_" in cfg.hydra.launcher


def test_the_cluster_launchers_take_one_cpu_and_one_thread_per_job(compose_config):
    slurm = compose_config("hydra/launcher=submitit_slurm", "hydra.launcher.partition=short",
                           "hydra.launcher.timeout_min=30", "hydra.launcher.mem_gb=8", hydra=True).hydra.launcher
    assert slurm._target_.startswith("hydra_plugins.rskills_launchers.")
    assert (slurm.partition, slurm.timeout_min, slurm.cpus_per_task, slurm.mem_gb) == ("short", 30, 1, 8)
    assert "export OMP_NUM_THREADS=1" in slurm.setup and slurm.max_num_timeout > 0
    ray = compose_config("hydra/launcher=ray", hydra=True).hydra.launcher
    assert ray.address is None and ray.remote.num_cpus == 1 and ray.env.OMP_NUM_THREADS == "1"
    with pytest.raises(ConfigCompositionException):
        compose_config("hydra/launcher=ray", "hydra.launcher.adress=x", hydra=True)  # a typo is refused


def test_runs_go_under_results_runs(compose_config):
    cfg = compose_config("experiment=fig5", hydra=True)
    assert cfg.hydra.run.dir == "results/runs/fig5/default"
    assert cfg.hydra.sweep.dir == "results/runs/fig5/sweep"


def test_a_wrong_type_names_the_key(compose_config):
    with pytest.raises((ValidationError, ConfigCompositionException)) as error:
        compose_config("learner.lam=abc")
    assert "lam" in str(error.value) + str(error.value.__cause__)


def test_an_unknown_key_names_the_key(compose_config):
    with pytest.raises(ConfigCompositionException) as error:
        compose_config("primitive.foo=1")
    assert "foo" in str(error.value) + str(error.value.__cause__)


def test_a_wrong_type_in_an_experiment_names_the_key(compose_config):
    with pytest.raises((ValidationError, ConfigCompositionException)) as error:
        compose_config("experiment=fig4", "experiment.tf=soon")
    assert "tf" in str(error.value) + str(error.value.__cause__)


@pytest.mark.slow
def test_a_bad_override_fails_before_any_work(tmp_path):
    run_dir = tmp_path / "run"
    result = subprocess.run(
        [sys.executable, "-m", "experiments.run", "experiment=fig4", "learner.lam=abc", f"hydra.run.dir={run_dir}"],
        cwd=CONF.parent, capture_output=True, text=True, timeout=120)
    assert result.returncode != 0
    assert "learner.lam" in result.stderr
    assert not (run_dir / "log.mcap").exists()


def test_the_biorob_config_is_the_simulated_arm(compose_config):
    """conf/robot/biorob.yaml names the library's robot; its values are the simulator's (one source of truth)."""
    from experiments.schema import robot_spec
    from rskills.sim.robots import BIOROB

    assert robot_spec(compose_config("robot=biorob").robot) == BIOROB


def test_the_trackers_bounce_model_predicts_held_out_simulated_throws(compose_config):
    """conf/tracker's bounce (fitted by fit_table_bounce on throws of BOUNCE_FIT_SEED) on 20 other throws (the
    fixed test set): predictions through the bounce from exact states, against the spinless, instantaneous bounce
    with the contact's velocity factors (0.92, -0.905) that the tracker used before."""
    import numpy as np

    from rskills.sim import Simulator, test_set
    from rskills.sim.calibration import bounce_flights, bounce_prediction_errors, world_table

    tracker = compose_config("experiment=tracking").tracker
    flights = bounce_flights(Simulator(), list(zip(*test_set(20))))
    fitted = bounce_prediction_errors(flights, world_table(tracker.restitution, tracker.spin_lift,
                                                           tracker.contact_time))
    before = bounce_prediction_errors(flights, world_table((0.92, 0.92, -0.905)))
    rms = lambda e: float(np.sqrt(np.mean(e**2)))
    # measured: 1.8 mm against 11.2 mm (median 1.4 against 17.5 mm); on the stiffer table contact before
    # contacts.TABLE_STIFFNESS, whose restitution scattered over where in a step the contact began, 6.0 mm
    assert rms(fitted) < 0.004 and rms(fitted) < 0.7 * rms(before)
    assert np.median(np.linalg.norm(fitted, axis=1)) < 0.5 * np.median(np.linalg.norm(before, axis=1))


def test_the_ray_launcher_gives_a_cluster_its_environment_as_the_jobs_runtime_env():
    from omegaconf import OmegaConf

    from hydra_plugins.rskills_launchers.ray_launcher import RayLauncher

    launcher = RayLauncher(init=OmegaConf.create({"runtime_env": {"env_vars": {"A": "x"}, "pip": ["y"]}}),
                           env=OmegaConf.create({"OMP_NUM_THREADS": "1"}))
    options = launcher.init_options("10.0.0.1:6379")
    assert options["address"] == "10.0.0.1:6379"
    assert options["runtime_env"] == {"env_vars": {"A": "x", "OMP_NUM_THREADS": "1"}, "pip": ["y"]}
    local = launcher.init_options(None)  # a local instance's jobs inherit env instead; the user's own is kept
    assert local["address"] == "local" and local["runtime_env"] == {"env_vars": {"A": "x"}, "pip": ["y"]}


def test_the_ray_launcher_gives_only_a_local_instance_its_ray_settings():
    """``local.system_config`` (worker niceness 0, Ray's quieter timers) is ``ray.init``'s ``_system_config`` for a
    local instance only: Ray refuses ``_system_config`` when joining a cluster. ``local.env`` is not a ``ray.init``
    option (``test_ray_launcher.py`` shows it reaching Ray's processes)."""
    from hydra.utils import instantiate
    from omegaconf import OmegaConf

    from hydra_plugins.rskills_launchers.config import RayConf

    launcher = instantiate(OmegaConf.structured(RayConf))
    local = launcher.init_options(None)
    assert local["_system_config"] == {"worker_niceness": 0, "raylet_report_resources_period_milliseconds": 1000,
                                       "raylet_check_gc_period_milliseconds": 1000, "memory_monitor_refresh_ms": 1000,
                                       "event_stats": False, "enable_metrics_collection": False}
    assert "system_config" not in local and "env" not in local
    assert launcher.local["env"] == {"RAY_LOG_MONITOR_MANY_FILES_THRESHOLD": "0", "LOG_NAME_UPDATE_INTERVAL_S": "5",
                                     "RAY_DASHBOARD_AGENT_CHECK_PARENT_INTERVAL_S": "2",
                                     "REPORTER_UPDATE_INTERVAL_MS": "60000"}
    joining = launcher.init_options("10.0.0.1:6379")
    assert "_system_config" not in joining and "env" not in joining
    assert not set(launcher.local["env"]) & set(joining["runtime_env"]["env_vars"])  # a cluster's nodes set theirs
    config = OmegaConf.structured(RayConf)
    config.local.system_config = {}
    off = instantiate(config).init_options(None)
    assert "_system_config" not in off and "system_config" not in off  # Ray's own defaults
