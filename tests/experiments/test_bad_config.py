"""Every bad config fails at start-up: exit code 1, a message naming the key, and no run directory.

Most rows run the real entry point, ``experiments.run.main`` (Hydra's CLI, the validation callback), in this process
with ``sys.argv`` set, which costs a compose rather than a Python start-up; a few run it as a subprocess, to see the
one-line message, the exit code and the traceback switch of a real command line.
"""

import os
import subprocess
import sys

import pytest
from paths import CONF, EXPERIMENTS

from experiments import schema, striker
from experiments.validate import ConfigError, validate
from rskills.learning.crkr import VARIANCES
from rskills.learning.sparsification import SCHEMES
from rskills.logs.recorder import COMPRESSIONS
from rskills.skill.demonstrations import SELECTIONS
from rskills.skill.loop import EVALUATIONS, LEARN_FROM
from rskills.skill.policy import KERNELS
from rskills.skill.state import GATES

BAD = [  # (overrides, the key the message must name)
    (["experiment=fig4", "learner.lam=-1"], "learner.lam"),  # unused by fig4, still checked
    (["experiment=fig4", "learner.lam=nan"], "learner.lam"),
    (["experiment=fig9", "learner.lam=0"], "learner.lam"),
    (["experiment=fig9", "experiment.epochs=-1"], "experiment.epochs"),
    (["experiment=play", "experiment.test_throws=0", "experiment.epochs=1"], "experiment.test_throws"),
    (["experiment=fig9", "experiment.record_every=0"], "experiment.record_every"),
    (["experiment=fig9", "experiment.t_hit_max=0.4"], "experiment.t_hit_max"),
    (["experiment=fig9", "experiment.state_source=camera"], "experiment.state_source"),
    (["experiment=fig9", "experiment.kernel=rbf"], "experiment.kernel"),
    (["experiment=fig9", "experiment.features=landing"], "experiment.features"),
    (["experiment=fig9", "experiment.prior_mean=demonstrations"], "experiment.prior_mean"),
    (["experiment=beyond", "experiment.features=launch"], "experiment.features"),
    (["experiment=fig9", "experiment.evaluation=validation", "experiment.test_throws=101"], "experiment.test_throws"),
    (["experiment=fig9", "experiment.test_throws=51"], "experiment.test_throws"),  # the test set has 50
    (["experiment=fig9", "experiment.final_throws=201"], "experiment.final_throws"),
    (["experiment=fig9", "experiment.evaluation=training"], "experiment.evaluation"),
    (["experiment=fig9", "experiment.learn_from=failures"], "experiment.learn_from"),
    (["experiment=fig9", "experiment.failure_cost=2"], "experiment.failure_cost"),
    (["experiment=fig9", "experiment.arrival_window=-0.1"], "experiment.arrival_window"),
    (["experiment=fig9", "experiment.landing_weight=-1"], "experiment.landing_weight"),
    (["experiment=fig9", "experiment.landing_width=0"], "experiment.landing_width"),
    (["experiment=fig9", "experiment.lam_decay=0"], "experiment.lam_decay"),
    (["experiment=fig9", "experiment.lam_decay=inf"], "experiment.lam_decay"),
    (["experiment=fig9", "experiment.lengthscale_every=-1"], "experiment.lengthscale_every"),
    (["experiment=fig9", "experiment.lengthscale_samples=1"], "experiment.lengthscale_samples"),
    (["experiment=fig9", "robot=one_dof"], "robot.name"),
    (["experiment=play", "experiment.demo_selection=best"], "experiment.demo_selection"),
    (["experiment=play", "experiment.demo_pool=3"], "experiment.demo_pool"),
    (["experiment=fig9_ekf", "experiment.decision_time=0.01"], "experiment.decision_time"),
    (["experiment=fig9_ekf", "experiment.decision_time=0.6"], "experiment.decision_time"),
    (["experiment=fig9_ekf", "experiment.mocap_noise=0"], "experiment.mocap_noise"),
    (["experiment=fig9_ekf", "experiment.tracker_gate=tight"], "experiment.tracker_gate"),
    (["experiment=fig4", "logging.chunk_size=-5"], "logging.chunk_size"),
    (["experiment=fig4", "logging.compression=foo"], "logging.compression"),
    (["experiment=fig4", "logging.rerun_addr=localhost"], "logging.rerun_addr"),
    (["experiment=fig4", "experiment.t_end=0.5"], "experiment.t_end"),
    (["experiment=fig4", "seed=-1"], "seed"),
    (["experiment=fig4", "run_name=a/b"], "run_name"),
    (["experiment=fig4", "robot.name=kuka"], "robot.name"),
    (["experiment=fig4", "primitive.dt=0"], "primitive.dt"),
    (["experiment=fig2", "experiment.iterations=-1"], "experiment.iterations"),
    (["experiment=fig2", "experiment.demo_state=1.5"], "experiment.demo_state"),
    (["experiment=fig2", "learner.variance=wide"], "learner.variance"),
    (["experiment=fig3", "experiment.n_basis=1"], "experiment.n_basis"),
    (["experiment=fig5", "experiment.position_limit=0"], "experiment.position_limit"),
    (["experiment=fig6", "experiment.via.time=1.5"], "experiment.via.time"),
    (["experiment=fig7", "experiment.disturbance.end=0.05"], "experiment.disturbance.end"),
    (["experiment=fig8", "primitive.smoothing.window=200"], "primitive.smoothing.window"),
    (["experiment=fig8", "experiment.demo_noise=-0.01"], "experiment.demo_noise"),
    (["experiment=fig11", "experiment.horizon=2.0"], "experiment.horizon"),
    (["experiment=fig11", "tracker.restitution=[0.9,0.9]"], "tracker.restitution"),
    (["experiment=tracking", "experiment.outlier_rates=[0.0,1.5]"], "experiment.outlier_rates"),
    (["experiment=tracking", "experiment.noise_stds=[0]"], "experiment.noise_stds"),
    (["experiment=tracking", "experiment.gates=[chi3]"], "experiment.gates"),
    (["experiment=tracking", "experiment.throws=0"], "experiment.throws"),
    (["experiment=sparsification", "experiment.samples=3"], "experiment.samples"),
    (["experiment=sparsification", "experiment.schemes=[anms,best]"], "experiment.schemes"),
    (["experiment=lambda_sweep", "learner.budget=0"], "learner.budget"),
    (["experiment=lambda_sweep", "learner.sparsification=greedy"], "learner.sparsification"),
    (["-m", "experiment=fig4", "learner.lam=0.1,-1"], "learner.lam"),  # a sweep: every job checked first
    (["-m", "experiment=fig9", "seed=0,1", "experiment.epochs=3,-3"], "experiment.epochs"),
]


def test_every_experiment_has_a_bad_row():
    assert {o.split("=")[1] for overrides, _ in BAD for o in overrides if o.startswith("experiment=")} \
        == set(EXPERIMENTS)


@pytest.fixture
def hydra_main(monkeypatch, capsys, tmp_path):
    """``hydra_main(*argv)`` runs ``python -m experiments.run ARGV`` in this process: (exit code, stderr)."""
    from hydra.core.global_hydra import GlobalHydra

    from experiments.run import main

    def call(*argv: str) -> tuple[int, str]:
        # Hydra's logging setup (logging.config.dictConfig) would close every existing handler, pytest's included
        argv = (*argv, f"hydra.run.dir={tmp_path / 'run'}", f"hydra.sweep.dir={tmp_path / 'sweep'}",
                "hydra/hydra_logging=none", "hydra/job_logging=none")
        # imported (not run as __main__), Hydra would look for conf/ as a package: point it at the directory
        monkeypatch.setattr(sys, "argv", ["experiments/run.py", f"--config-path={CONF}", *argv])
        GlobalHydra.instance().clear()
        try:
            with pytest.raises(SystemExit) as stop:
                main()
        finally:
            GlobalHydra.instance().clear()
        return stop.value.code, capsys.readouterr().err

    return call


@pytest.mark.parametrize(("overrides", "key"), BAD, ids=[" ".join(o) for o, _ in BAD])
def test_a_bad_override_fails_before_anything_is_written(hydra_main, tmp_path, overrides, key):
    code, err = hydra_main(*overrides)
    assert code == 1
    assert key in err
    assert "Traceback" not in err
    assert not (tmp_path / "run").exists() and not (tmp_path / "sweep").exists()


@pytest.mark.parametrize(("overrides", "key", "value"), [
    (["experiment=fig9", "experiment.epochs=-1"], "experiment.epochs", "-1"),
    (["experiment=tracking", "experiment.noise_stds=[0.002,-1]"], "experiment.noise_stds", "[0.002,-1.0]"),
    (["experiment=fig9_ekf", "experiment.decision_time=0.6"], "experiment.decision_time", "0.6"),
])
def test_a_range_or_rule_failure_is_one_line_with_key_value_and_rule(compose_config, overrides, key, value):
    with pytest.raises(ConfigError) as error:
        validate(compose_config(*overrides))
    message = str(error.value)
    assert "\n" not in message and message.startswith(f"bad config: {key}={value}: must ")
    assert (error.value.key, error.value.rule) == (key, message.split(": ", 2)[2])


def cli(*overrides: str, env: dict | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "experiments.run", *overrides], cwd=CONF.parent,
                          capture_output=True, text=True, timeout=120, env={**os.environ, **(env or {})})


def test_the_command_line_prints_one_line_and_no_traceback(tmp_path):
    result = cli("experiment=fig9", "experiment.test_throws=0", f"hydra.run.dir={tmp_path / 'run'}")
    assert result.returncode == 1
    assert result.stderr.strip().splitlines() == [
        "bad config: experiment.test_throws=0: must be >= 1 (every epoch, 0 included, plays the evaluation set)"]
    assert not (tmp_path / "run").exists()


def test_hydra_full_error_shows_the_traceback(tmp_path):
    result = cli("experiment=fig4", "learner.lam=-1", f"hydra.run.dir={tmp_path / 'run'}",
                 env={"HYDRA_FULL_ERROR": "1"})
    assert result.returncode == 1
    assert "Traceback" in result.stderr and "ConfigError: bad config: learner.lam=-1.0" in result.stderr
    assert not (tmp_path / "run").exists()


@pytest.mark.parametrize("experiment", EXPERIMENTS)
def test_every_shipped_experiment_is_valid(compose_config, experiment):
    validate(compose_config(f"experiment={experiment}"))


def test_the_choices_are_the_runners_and_the_librarys():
    assert tuple(schema.Kernel) == KERNELS
    assert tuple(schema.DemoSelection) == SELECTIONS
    assert tuple(schema.StateSource) == striker.SOURCES
    assert tuple(schema.Gate) == tuple(GATES)
    assert tuple(schema.Backend) == ("fast", "composer")
    assert tuple(schema.Variance) == VARIANCES
    assert tuple(schema.Sparsification) == ("none", *SCHEMES)
    assert tuple(schema.StudyScheme) == ("full", *SCHEMES)
    assert tuple(schema.Compression) == tuple(COMPRESSIONS)
    assert tuple(schema.Evaluation) == EVALUATIONS and tuple(schema.LearnFrom) == LEARN_FROM


def test_every_number_of_every_schema_has_a_range():
    """A field holding a number (or numbers) says its range; booleans, names, choices and sub-configs need none."""
    import dataclasses
    import typing

    schemas = [schema.Config, schema.RobotConfig, schema.PrimitiveConfig, schema.SmoothingConfig,
               schema.QPMPConfig, schema.DMPConfig, schema.ControllerConfig, schema.LearnerConfig,
               schema.TrackerConfig, schema.LoggingConfig, schema.ViaConfig, schema.DisturbanceConfig,
               schema.ImitationExperiment, schema.CrKRToyExperiment, schema.SparsificationExperiment,
               schema.TrackingExperiment, schema.StrikerExperiment]
    def numeric(hint) -> bool:
        if typing.get_origin(hint) is list:
            return numeric(typing.get_args(hint)[0])
        if typing.get_args(hint):  # X | None
            return any(numeric(h) for h in typing.get_args(hint) if h is not type(None))
        return hint in (int, float)

    unranged = []
    for config in schemas:
        hints = typing.get_type_hints(config)
        for spec in dataclasses.fields(config):
            if numeric(hints[spec.name]) and "range" not in spec.metadata:
                unranged.append(f"{config.__name__}.{spec.name}")
    # the robot's limits are checked against the robot by robot_spec (lengths, q_min < q_max, qd_max > 0)
    assert unranged == ["RobotConfig.q_min", "RobotConfig.q_max", "RobotConfig.qd_max"]
