"""The striker deciding on the ball tracker's estimate at a decision time (experiment.state_source=ekf)."""

import numpy as np
import pytest
from paths import run

from rskills.sim import Simulator, fly_ball

EKF = ("experiment=fig9", "experiment.final_throws=0",
       "experiment.epochs=1", "experiment.train_throws=6", "experiment.test_throws=4",
       "experiment.demonstrations=3", "experiment.state_source=ekf", "experiment.decision_time=0.1",
       "experiment.record_trials=1", "logging.progress=false")


@pytest.fixture(scope="module")
def ekf_run(tmp_path_factory):
    return run(tmp_path_factory.mktemp("ekf"), *EKF)


def exact(reader, topic="/trials"):
    return [(r.index, {k: repr(np.asarray(v).tolist()) for k, v in r.outcome.items()}) for r in reader.read(topic)]


def test_the_state_is_the_trackers_estimate_of_the_trials_own_ball_at_the_decision(ekf_run):
    trials = ekf_run.read("/trials")
    balls = {int(round(r.time / 5.0)): r.arrays for r in ekf_run.read("/trial/ball")}
    assert len(trials) == 4 + 6 + 4 and balls
    sim = Simulator()
    for record in trials:
        o = record.outcome
        assert o["decision_time"] == pytest.approx(12 / 120)  # the last camera frame at or before 0.1 s
        np.testing.assert_array_equal(o["state_error"], o["state"] - o["state_true"])
        assert np.linalg.norm(o["state_error"][:3]) < 0.03  # m
        assert np.linalg.norm(o["state_error"][3:]) < 0.3  # m/s
        if record.index in balls:  # the trial replays the flight the tracker saw: same MuJoCo ball
            ball = balls[record.index]
            k = int(np.flatnonzero(np.isclose(ball["t"], o["decision_time"]))[0])
            np.testing.assert_array_equal(ball["position"][k], o["state_true"][:3])
            np.testing.assert_array_equal(ball["velocity"][k], o["state_true"][3:])
        if record.index == 0:  # the first test throw of the fixed test set, flown on its own
            from rskills.sim import test_set

            p, v = (x[0] for x in test_set(4))
            _, positions, velocities = fly_ball(sim, p, v, o["decision_time"])
            np.testing.assert_array_equal(o["state_true"], np.r_[positions[-1], velocities[-1]])
    epochs = ekf_run.read("/epoch")
    assert all(0 < e.values["state_error_position"] < 0.03 for e in epochs)


def test_no_swing_starts_before_the_decision(ekf_run):
    duration = 0.5
    goals = 0
    for record in ekf_run.read("/trials"):
        o = record.outcome
        if o["executed"]:
            assert o["t_hit"] - duration >= o["decision_time"] - 1e-9
        if np.isfinite(o["goal"][12]):  # CrKR's t_hit is bounded below by the decision time + the swing
            goals += 1
            assert o["goal"][12] - duration >= o["decision_time"] - 1e-12
    assert goals


def test_the_same_seed_gives_the_same_ekf_records(ekf_run, tmp_path):
    again = run(tmp_path, *EKF)
    assert exact(again) == exact(ekf_run)
    assert exact(again, "/trial/outcome") == exact(ekf_run, "/trial/outcome")


def test_the_ekf_state_is_the_launch_runs_test_throw_a_decision_time_later(ekf_run, tmp_path):
    launch = run(tmp_path, *EKF, "experiment.state_source=launch")
    tests = [[r for r in reader.read("/trials") if r.outcome["test"]] for reader in (launch, ekf_run)]
    for a, b in zip(*tests, strict=True):  # the fixed test set (training throws differ: other demonstrations)
        assert a.outcome["decision_time"] == 0.0
        np.testing.assert_array_equal(a.outcome["state"], a.outcome["state_true"])
        launch_position, launch_velocity = a.outcome["state"][:3], a.outcome["state"][3:]
        moved = b.outcome["state_true"][:3] - launch_position
        assert np.linalg.norm(moved - launch_velocity * b.outcome["decision_time"]) < 0.06  # gravity, drag


@pytest.mark.slow
def test_an_interrupted_ekf_run_resumes_to_the_same_records(ekf_run, tmp_path, monkeypatch):
    from test_striker_resume import Interrupted, content, interrupt_after

    with monkeypatch.context() as m:
        interrupt_after(m, 0)
        with pytest.raises(Interrupted):
            run(tmp_path, *EKF)
    assert content(run(tmp_path, *EKF)) == content(ekf_run)
