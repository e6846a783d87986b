"""A real (short) run of the table-tennis learning loop, and the striker's planning from a CrKR goal."""

import numpy as np
import pytest
from paths import run
from rerun.chunk import RrdReader

from rskills.sim import Simulator
from rskills.sim import test_set as fixed_test_set
from rskills.skill import strike

SHORT = ("experiment=play", "experiment.epochs=2", "experiment.train_throws=10", "experiment.test_throws=10",
         "experiment.record_trials=1", "experiment.record_every=1", "logging.progress=false")


@pytest.fixture(scope="module")
def sim():
    return Simulator()


def test_a_demonstration_goal_replans_to_the_same_strike(sim):
    planner = strike.default_planner()
    throw = tuple(x[0] for x in fixed_test_set(1))
    state, goal, outcome = strike.demonstrate(sim, throw, planner=planner)
    assert state.shape == (6,) and goal.shape == (13,)
    assert np.all((goal >= strike.OUTPUT_LOW) & (goal <= strike.OUTPUT_HIGH))
    replayed = strike.execute(sim, throw, strike.plan_swing(goal, planner=planner))
    assert replayed.cost == outcome.cost and replayed.success == outcome.success


@pytest.mark.parametrize(("change", "reason"), [(lambda g: g.__setitem__(12, 0.3), "before the end"),
                                                (lambda g: g.__setitem__(0, 3.0), "joint limits"),
                                                (lambda g: g.__setitem__(7, -3.0), "velocity limit")])
def test_an_unplannable_goal_is_an_infeasible_outcome_not_a_crash(sim, change, reason):
    goal = strike.make_goal(np.array([0.0, 0.52, 0.82, -0.2, 0.0, 0.09]), np.zeros(6), 0.6)
    change(goal)
    plan = strike.plan_swing(goal)
    assert plan.swing is None and reason in plan.infeasible
    outcome = strike.execute(sim, tuple(x[0] for x in fixed_test_set(1)), plan)
    assert not outcome.executed and not outcome.hit and outcome.infeasible == plan.infeasible


@pytest.mark.slow
def test_a_short_learning_run_logs_epochs_and_is_reproducible(tmp_path):
    first = run(tmp_path / "a", *SHORT, "logging.rerun=file")
    epochs = [m.values for m in first.read("/epoch")]
    assert [e["epoch"] for e in epochs] == [0, 1, 2]
    assert "train_success_rate" not in epochs[0] and "train_success_rate" in epochs[1]
    trials = first.read("/trials")
    for e in epochs:  # every rate is the fraction of the epoch's trials the /trials records count
        for phase, test in (("test", 1), ("train", 0)):
            these = [r.outcome for r in trials if r.outcome["epoch"] == e["epoch"] and r.outcome["test"] == test]
            for name in ("hit", "success"):
                if these:
                    assert e[f"{phase}_{name}_rate"] == np.mean([o[name] for o in these])
    assert len(trials) == 3 * 10 + 2 * 10
    for record in trials:
        goal = record.outcome["goal"]
        assert goal.shape == (13,)
        assert np.all((goal >= strike.OUTPUT_LOW) & (goal <= strike.OUTPUT_HIGH))
    # samples = the demonstrations + the successful training trials
    assert all(r.outcome["success"] or not r.outcome["returned"] for r in trials)  # a return is a success
    assert epochs[-1]["test_return_rate"] <= epochs[-1]["test_success_rate"]
    train_successes = sum(int(r.outcome["success"]) for r in trials if not r.outcome["test"])
    assert len(first.read("/learner/sample")) == 5 + train_successes == epochs[-1]["samples"]
    # asked to (record_trials=1), play records every trial's trajectories, in the log and in the Rerun recording
    assert [r.index for r in first.read("/trial/outcome")] == [r.index for r in trials]
    executed = first.read("/trial/executed")
    assert len(executed) == sum(int(r.outcome["executed"]) for r in trials)
    rows = sum(chunk.num_rows for chunk in RrdReader(tmp_path / "a" / "log.rrd").stream()  # one row: all 6 joints
               if chunk.entity_path == "/trajectories/trial/executed/sim/angle" and not chunk.is_static)
    assert rows == sum(len(r.t) + 1 for r in executed)  # and the NaN that ends each swing (rerun_view.GAP)
    second = run(tmp_path / "b", *SHORT)

    def outcomes(reader):
        return [(r.index, {k: np.asarray(v).tolist() for k, v in r.outcome.items()}) for r in reader.read("/trials")]

    assert outcomes(second) == outcomes(first)


def test_fig9_is_drawn_per_state_source_and_lambda_with_the_final_set(tmp_path):
    from rskills.figures.registry import FIGURES
    from rskills.sim.thrower import throw_set

    tiny = ("experiment=fig9", "experiment.epochs=1", "experiment.train_throws=4", "experiment.test_throws=4",
            "experiment.final_throws=3", "experiment.demonstrations=3")
    readers = [run(tmp_path / f"lam{lam}", *tiny, f"learner.lam={lam}") for lam in (0.01, 0.1)]
    readers.append(run(tmp_path / "ekf", *tiny, "learner.lam=0.1", "experiment.state_source=ekf"))
    assert [len(r.read("/epoch")) for r in readers] == [2, 2, 2]  # epoch 0 (demonstrations only) and epoch 1
    for reader in readers:  # the final policy played the final set's first 3 throws once, after the last epoch
        final_trials = [r.outcome for r in reader.read("/trials") if r.outcome["test"] == 2]
        if reader is not readers[-1]:  # the launch state is the throw's (the EKF's is a later one)
            np.testing.assert_allclose([o["state_true"] for o in final_trials], np.hstack(throw_set("final", 3)))
        assert [o["epoch"] for o in final_trials] == [1, 1, 1]
        (final,) = [m.values for m in reader.read("/final")]
        assert final["final_throws"] == 3
        assert final["final_success_rate"] == np.mean([o["success"] for o in final_trials])
    figure = FIGURES["fig9"].draw(readers)
    assert len(figure.axes) == 6  # a row of three panels per state source
    assert "launch state" in figure.axes[0].get_title() and "EKF" in figure.axes[3].get_title()
    assert len([line for line in figure.axes[1].lines if line.get_marker() == "o"]) == 2  # a curve per λ
    assert [t.get_text() for t in figure.axes[0].get_xticklabels()][-1] == "F"  # the final set beside the last epoch


def test_a_validation_run_plays_the_validation_set_and_never_the_final_set(tmp_path):
    from rskills.sim.thrower import throw_set

    reader = run(tmp_path, "experiment=fig9", "experiment.epochs=0", "experiment.evaluation=validation",
                 "experiment.test_throws=3", "experiment.demonstrations=2")  # fig9's final_throws=200 is ignored
    trials = [r.outcome for r in reader.read("/trials")]
    np.testing.assert_allclose([o["state_true"] for o in trials], np.hstack(throw_set("validation", 3)))
    assert "/final" not in reader.topics() and all(o["test"] == 1 for o in trials)


@pytest.mark.slow
def test_the_launcher_and_the_number_of_workers_do_not_change_results(tmp_path):
    """The same sweep with the basic launcher and with joblib on 2 workers gives identical trials."""
    import subprocess
    import sys

    from paths import ROOT

    from rskills.logs import LogReader

    def sweep(out, *launcher):
        result = subprocess.run(
            [sys.executable, "-m", "experiments.run", "-m", "experiment=play", "experiment.epochs=1",
             "experiment.train_throws=3", "experiment.test_throws=3", "experiment.record_last_epoch=false",
             "seed=0,1", "logging.progress=false", f"hydra.sweep.dir={out}", *launcher],
            cwd=ROOT, capture_output=True, text=True, timeout=300, check=False)
        assert result.returncode == 0, result.stderr[-2000:]
        return {p.parent.name: [(r.index, r.outcome) for r in LogReader(p).read("/trials")]
                for p in sorted(out.glob("*/log.mcap"))}

    basic = sweep(tmp_path / "basic")
    parallel = sweep(tmp_path / "joblib", "hydra/launcher=joblib", "hydra.launcher.n_jobs=2")
    assert len(basic) == 2 and basic.keys() == parallel.keys()
    for job in basic:
        assert len(basic[job]) == len(parallel[job])
        for (i, a), (j, b) in zip(basic[job], parallel[job]):
            assert i == j and a.keys() == b.keys()
            for key in a:
                np.testing.assert_array_equal(a[key], b[key])


@pytest.mark.slow
def test_a_sweep_records_every_nth_trial_and_the_last_test_set_decimated(tmp_path, sim):
    every, nth = 5, 4
    config = ("experiment=fig9", "experiment.final_throws=0",
              "experiment.epochs=2", "experiment.train_throws=3", "experiment.test_throws=3",
              "experiment.demonstrations=2", f"experiment.record_trials={nth}", "logging.progress=false")
    reader = run(tmp_path / "thinned", *config, f"experiment.record_every={every}")
    full = run(tmp_path / "full", *config, "experiment.record_every=1")
    trials = {r.index: r.outcome for r in reader.read("/trials")}
    for a, b in zip(reader.read("/trials"), full.read("/trials"), strict=True):  # recording changes no result
        assert a.index == b.index and all(np.array_equal(a.outcome[k], b.outcome[k]) for k in a.outcome)
    last_tests = {i for i, o in trials.items() if o["test"] and o["epoch"] == 2}
    recorded = [r.index for r in reader.read("/trial/outcome")]
    assert recorded == sorted({i for i in trials if i % nth == 0} | last_tests)
    planned = {int(round(r.time / 5.0)): r for r in reader.read("/trial/planned")}
    executed = {int(round(r.time / 5.0)): r for r in reader.read("/trial/executed")}
    assert executed and set(executed) <= set(planned) <= set(recorded)
    for index, record in planned.items():
        swing = strike.plan_swing(trials[index]["goal"]).swing
        keep = sorted(set(range(0, len(swing.t), every)) | {len(swing.t) - 1})
        np.testing.assert_array_equal(record.q, swing.q[keep])  # every 5th sample and the hit
        np.testing.assert_allclose(record.t, swing.t[keep] - swing.t[0] + record.t[0])
    full_executed = {int(round(r.time / 5.0)): r for r in full.read("/trial/executed")}
    assert executed.keys() == full_executed.keys()
    for index, record in executed.items():  # the start, then every 5th control block
        whole = full_executed[index]
        np.testing.assert_array_equal(record.t, np.r_[whole.t[0], whole.t[1::every]])
        np.testing.assert_array_equal(record.q, np.vstack([whole.q[0], whole.q[1::every]]))


def test_recording_can_be_switched_off_and_bad_recording_options_fail(tmp_path):
    reader = run(tmp_path / "off", "experiment=fig9", "experiment.final_throws=0",
                 "experiment.epochs=1", "experiment.train_throws=2",
                 "experiment.test_throws=2", "experiment.demonstrations=2", "experiment.record_trials=0",
                 "experiment.record_last_epoch=false", "logging.progress=false")
    assert not [t for t in reader.topics() if t.startswith("/trial/")]
    for bad in ("experiment.record_every=0", "experiment.record_trials=-1"):
        with pytest.raises(ValueError, match=bad.split("=")[0].split(".")[1]):  # the loop's parameter
            run(tmp_path / "bad", "experiment=fig9", "experiment.epochs=1", bad)


def test_spread_order_puts_the_centre_first_and_then_always_the_farthest_throw():
    from rskills.sim import Thrower
    from rskills.sim.thrower import LAUNCH_HIGH, LAUNCH_LOW

    rng = np.random.default_rng(3)
    throws = [Thrower().sample(rng) for _ in range(60)]
    order = strike.spread_order(throws)
    assert sorted(order.tolist()) == list(range(60))
    varying = LAUNCH_HIGH > LAUNCH_LOW
    z = np.array([strike.launch_state(t) for t in throws])[:, varying]
    z = (z - (LAUNCH_LOW + LAUNCH_HIGH)[varying] / 2) / (LAUNCH_HIGH - LAUNCH_LOW)[varying]
    assert order[0] == np.argmin(np.sum(z**2, axis=1))
    for k in range(1, 10):  # each next throw maximises the distance to the nearest one chosen before it
        nearest = np.min(np.linalg.norm(z[:, None] - z[order[:k]][None], axis=2), axis=1)
        nearest[order[:k]] = -1.0
        assert nearest[order[k]] == pytest.approx(nearest.max())
    spread, drawn = (np.min([np.linalg.norm(z[a] - z[b]) for a in idx for b in idx if a < b])
                     for idx in (order[:5], np.arange(5)))
    assert spread > drawn  # the five demonstrated throws lie farther apart than five as drawn


def test_the_loop_settings_are_the_schemas_keys_and_the_loops_keywords():
    import dataclasses
    import inspect

    from experiments.schema import StrikerExperiment
    from experiments.striker import LOOP_SETTINGS
    from rskills.skill import LearningLoop

    keywords = inspect.signature(LearningLoop).parameters
    fields = {field.name for field in dataclasses.fields(StrikerExperiment)}
    assert set(LOOP_SETTINGS) <= set(keywords) & fields
    # every loop keyword the schema also has is passed: final_throws and name by hand, the state source and the
    # striker (with its swing duration) built from theirs
    assert set(keywords) & fields - set(LOOP_SETTINGS) == {"final_throws", "name", "state_source", "swing_duration"}
