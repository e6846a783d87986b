"""The robot config turns into the library's robot at start-up; a bad robot or choice fails before any work."""

import dataclasses

import numpy as np
import pytest
from paths import run

from experiments.run import check_config, run_experiment
from experiments.schema import robot_spec
from rskills.sim import robots
from rskills.sim.robots import BIOROB, JACO, ONE_DOF

FAST = ("robot=biorob", "robot.qd_max=[3,3,3,3,3,3]")
"""The BioRob with the thesis's ±3 rad/s instead of its own 2.617 rad/s."""


@pytest.mark.parametrize(("experiment", "robot"), [("fig4", ONE_DOF), ("fig2", ONE_DOF), ("tracking", BIOROB),
                                                   ("fig11", BIOROB), ("fig9", BIOROB), ("play", BIOROB)])
def test_each_experiment_runs_with_the_robot_it_needs(compose_config, experiment, robot):
    assert check_config(compose_config(f"experiment={experiment}")) == robot


def test_overrides_replace_the_librarys_limits(compose_config):
    spec = robot_spec(compose_config("robot=biorob", "robot.qd_max=[6,6,6,6,6,6]", "robot.dofs=6").robot)
    assert spec.qd_max == (6.0,) * 6 and spec.q_min == BIOROB.q_min


@pytest.mark.parametrize(("overrides", "message"), [
    (["robot.name=kuka"], "unknown robot 'kuka'"),
    (["robot.dofs=6"], "robot.dofs is 6 but robot one_dof has 1"),
    (["robot.q_min=[-1,-1]"], "robot.q_min has 2 values; robot one_dof has 1"),
    (["robot.q_min=[2.5]"], "q_min must be below q_max"),
    (["robot.qd_max=[0]"], "qd_max must be positive"),
    (["robot.qd_max=[-3]"], "qd_max must be positive"),
    (["robot=biorob"], "plans a single joint; robot biorob has 6"),
    (["experiment=tracking", "robot=one_dof"], "simulates the arm, but robot one_dof has no simulated body"),
    (["experiment=fig9", "robot=one_dof"], "simulates the arm, but robot one_dof has no simulated body"),
    (["experiment=fig9", "robot=biorob", "robot.q_max=[0.1,0.1,0.1,0.1,0.1,0.1]"],
     r"robot biorob: home \[.*\] is outside the joint limits"),
    (["experiment=tracking", "robot=biorob", "robot.q_min=[-1,-1,-1,-1,-1,-1]"],
     r"robot biorob: park \[.*\] is outside the joint limits"),
])
def test_a_bad_robot_fails_at_start_up(compose_config, overrides, message):
    cfg = compose_config(*overrides)
    with pytest.raises(ValueError, match=message):
        check_config(cfg)


def test_run_experiment_checks_before_any_work(compose_config, tmp_path):
    with pytest.raises(ValueError, match="unknown robot 'kuka'"):
        run_experiment(compose_config("experiment=fig4", "robot.name=kuka"), tmp_path / "run")
    assert not (tmp_path / "run").exists()


def test_the_imitation_robot_is_the_single_joint(compose_config):
    spec = check_config(compose_config("experiment=fig5"))
    assert spec.dofs == 1 and not spec.simulated
    np.testing.assert_array_equal(spec.q_max, [2.0])


def test_a_simulated_robot_with_its_limits_overridden_is_accepted(compose_config):
    spec = check_config(compose_config("experiment=fig9", *FAST))
    assert spec == BIOROB.with_limits(qd_max=[3.0] * 6)


def test_a_simulated_robot_without_six_joints_fails_at_start_up(compose_config, monkeypatch):
    five = dataclasses.replace(BIOROB, name="five", **{f: getattr(BIOROB, f)[:5] for f in
                                                         ("q_min", "q_max", "qd_max", "effort_limit", "home", "park")})
    monkeypatch.setitem(robots.ROBOTS, "five", five)
    with pytest.raises(ValueError, match="needs a 6-joint arm .* robot five has 5"):
        check_config(compose_config("experiment=fig9", "robot.name=five"))


def test_the_striker_plans_and_executes_with_the_overridden_velocity_limit(tmp_path):
    # the thesis's zero-mean CrKR, on which the counts below were measured (fig9's prior mean asks for other goals)
    reader = run(tmp_path, "experiment=fig9", "experiment.final_throws=0", "experiment.prior_mean=zero",
                 "experiment.epochs=1", "experiment.train_throws=6",
                 "experiment.test_throws=4", "logging.progress=false", *FAST)
    trials = reader.read("/trials")
    peaks = np.array([np.max(np.abs(r.outcome["goal"][6:12])) for r in trials])
    assert len(trials) == 14 and all(r.outcome["executed"] for r in trials)
    assert np.all(peaks <= 3.0)
    # measured: 11 of the 14 goals ask for more than the BioRob's 2.617 rad/s, which it would refuse
    assert np.sum(peaks > BIOROB.qd_max[0]) >= 5
    demonstrated = np.array([np.max(np.abs(s.goal[6:12])) for s in reader.read("/learner/sample")[:5]])
    assert np.max(demonstrated) > BIOROB.qd_max[0]  # the scripted striker scales into 0.9 x 3 rad/s


def test_the_tracking_study_runs_with_an_overridden_robot(tmp_path):
    reader = run(tmp_path, "experiment=tracking", "experiment.throws=2", "experiment.noise_stds=[0.002]",
                 "experiment.outlier_rates=[0.0]", "experiment.gates=[chi2]", "logging.progress=false", *FAST)
    summary = reader.read("/tracking/2mm/0pct/chi2/summary")[0].values
    assert summary["throws"] == 2 and summary["median_before"] < 0.03
    assert reader.config()["robot"]["qd_max"] == [3.0] * 6


def test_the_striker_runs_on_the_jaco(compose_config, tmp_path):
    assert check_config(compose_config("experiment=fig9", "robot=jaco")) == JACO
    reader = run(tmp_path, "experiment=fig9", "experiment.final_throws=0",
                 "experiment.epochs=1", "experiment.train_throws=4",
                 "experiment.test_throws=4", "logging.progress=false", "robot=jaco")
    trials = reader.read("/trials")
    assert len(trials) == 12 and all(r.outcome["executed"] for r in trials)
    goals = np.array([r.outcome["goal"] for r in trials])
    assert np.all(np.abs(goals[:, 6:12]) <= np.array(JACO.qd_max))  # the Jaco's 0.63 / 0.84 rad/s
    assert any(r.outcome["success"] for r in trials)  # measured: 6 of the 12
