"""The robot config turns into the library's robot at start-up; a bad robot or choice fails before any work."""

import numpy as np
import pytest

from experiments.run import check_config, run_experiment
from experiments.schema import robot_spec
from rskills.sim.robots import BIOROB, ONE_DOF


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
    (["experiment=tracking", "robot=one_dof"], "simulates the BioRob arm.*robot one_dof is refused"),
    (["experiment=fig9", "robot=biorob", "robot.qd_max=[9,9,9,9,9,9]"], "robot biorob with limits other than"),
    (["experiment=tracking", "robot=biorob", "experiment.gates=[chi3]"], r"unknown experiment.gates \['chi3'\]"),
    (["experiment=sparsification", "experiment.schemes=[anms,best]"], r"unknown experiment.schemes \['best'\]"),
    (["learner.variance=wide"], r"unknown learner.variance \['wide'\]"),
])
def test_a_bad_robot_or_choice_fails_at_start_up(compose_config, overrides, message):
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
