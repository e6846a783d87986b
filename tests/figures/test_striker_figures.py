"""Fig. 1, trial videos, the policy figure and the replay's extras, from a real short striker run."""

from __future__ import annotations

import numpy as np
import pytest

from rskills.figures import fig1, policy, video
from rskills.figures.registry import FIGURES
from rskills.figures.scene import Camera, Scene, trial_frames
from rskills.figures.trials import last_test_trial, pick_trial, recorded_indices, recorded_trial
from rskills.skill.schedule import lam_at


def test_a_recorded_trial_is_read_back_from_its_records(play_run):
    trials = play_run.trials()
    recorded = [r.index for r in play_run.read("/trial/outcome") if r.outcome["executed"]]
    assert recorded_indices(play_run) == recorded and len(recorded) < len(trials)  # play records some trials
    index = pick_trial(play_run)
    chosen = next(r for r in trials if r.index == index)
    assert chosen.outcome["test"] and chosen.outcome["success"] and chosen.outcome["epoch"] == 1
    trial = recorded_trial(play_run, index)
    assert trial.q.shape == (len(trial.t), 6) and trial.ball.shape == (len(trial.ball_t), 3)
    assert trial.ball_t[0] == 0.0 and 0.0 < trial.t_start < trial.t_hit < trial.duration
    np.testing.assert_allclose(trial.ball[0], chosen.outcome["state"][:3])  # the throw starts at the launch state
    np.testing.assert_allclose(trial.joints_at(trial.t[3:5]), trial.q[3:5])
    with pytest.raises(LookupError, match="no trial"):
        recorded_trial(play_run, 10_000)
    assert last_test_trial(play_run) == max(r.index for r in trials if r.outcome["test"] and r.outcome["executed"])


def test_fig1_is_a_filmstrip_of_the_logged_swing(play_run):
    figure = FIGURES["fig1"].draw([play_run])
    images = [ax.images[0].get_array() for ax in figure.axes]
    assert len(images) == fig1.FRAMES
    assert all(image.shape == (*fig1.SIZE, 3) for image in images)
    assert not np.array_equal(images[0], images[-1])  # the arm swung, the ball flew
    assert "hit" in figure.axes[-1].get_title()


def test_frames_follow_the_logged_joints_not_a_simulation(play_run):
    trial = recorded_trial(play_run, pick_trial(play_run))
    scene = Scene.from_config(play_run.config())
    with Camera(scene, 48, 64, shadows=False) as camera:
        a = trial_frames(scene, camera, trial, np.array([trial.t_hit]))[0]
        scene.pose(trial.joints_at(trial.t_hit)[0], trial.ball_at(trial.t_hit)[0])
        upto = int(np.sum(trial.ball_t <= trial.t_hit))
        path = np.vstack([trial.ball[:upto], trial.ball_at(trial.t_hit), trial.ball[upto:]])
        b = camera.render(path, upto + 1, mark=trial.ball_at(trial.t_hit)[0])
    assert np.array_equal(a, b)
    scene.pose(trial.joints_at(trial.t_hit)[0])
    hit = next(r for r in play_run.read("/trial/outcome") if r.index == trial.index).outcome
    assert np.linalg.norm(scene.site("paddle_centre") - hit["paddle_position"]) < 0.01


def test_a_trial_video_is_an_mp4_of_the_rendered_frames(play_run, tmp_path):
    import imageio.v2 as imageio

    out = video.trial_video(play_run.path, out=tmp_path / "t.mp4", fps=10, speed=1.0)
    reader = imageio.get_reader(out)
    frames = reader.count_frames()
    trial = recorded_trial(play_run, pick_trial(play_run))
    assert frames == len(video.frame_times(trial, 10, 1.0))
    assert reader.get_data(0).shape == (*video.SIZE, 3)
    assert video.main([str(play_run.path), "--trial", "100000"]) == 2  # no such trial: an error, not a traceback


def test_the_rebuilt_policy_is_the_one_the_last_test_set_played(play_run, monkeypatch):
    final, bounds = policy.final_policy(play_run)
    last = [r for r in play_run.trials() if r.outcome["test"] and r.outcome["epoch"] == 1]
    for record in last:
        np.testing.assert_allclose(final.act(record.outcome["state"]), record.outcome["goal"], rtol=0, atol=1e-9)
    assert final.samples == len(play_run.read("/learner/sample"))  # the count the figure's title gives
    parsed = []
    config = play_run.config
    monkeypatch.setattr(play_run, "config", lambda: parsed.append(1) or config())
    figure = FIGURES["policy"].draw([play_run])
    assert len(parsed) == 1  # the log's config is parsed once for the whole figure
    assert len(figure.axes) == 3 * len(policy.SWEPT)
    sweep = policy.policy_sweep(final, bounds, Scene.from_config(play_run.config()), 0, n=5)
    assert np.all(sweep["paddle_std"] >= 0) and np.all(np.diff(sweep["value"]) > 0)


def test_the_replay_has_trial_timelines_the_arm_and_the_camera(play_run, tmp_path):
    from rerun.chunk import RrdReader

    from rskills.figures.replay import replay

    out = replay(play_run.path, tmp_path / "r.rrd", camera_trials_n=1)
    chunks = list(RrdReader(out).stream())
    paths = {c.entity_path for c in chunks}
    assert {"/world/trial/executed/solids/capsule", "/world/trial/executed/solids/cylinder", "/camera/mujoco",
            "/trajectories/trial/planned/hit/angle", "/metrics/epoch/test_success_rate",
            "/metrics/epoch/samples"} <= paths
    solids = next(c for c in chunks if c.entity_path.endswith("solids/capsule") and not c.is_static)
    assert {"time", "trial"} <= set(solids.timeline_names)
    assert len([name for name in solids.timeline_names if name.startswith("trial ")]) == 1  # its trial's own


def own_timelines(chunks, path: str) -> dict[str, int]:
    """Rows of entity ``path`` on each trial's own timeline (``trial NNNNN``)."""
    rows: dict[str, int] = {}
    for chunk in chunks:
        if chunk.entity_path == path and not chunk.is_static:
            for name in chunk.timeline_names:
                if name.startswith("trial "):
                    rows[name] = rows.get(name, 0) + chunk.num_rows
    return rows


def test_each_recorded_trial_has_its_own_timeline_with_its_swing_and_hit(play_run, tmp_path):
    from rerun.chunk import RrdReader

    from rskills.figures.replay import replay
    from rskills.figures.trials import recorded_indices
    from rskills.logs.rerun_view import trial_timeline

    chosen = recorded_indices(play_run)[-1]
    chunks = list(RrdReader(replay(play_run.path, tmp_path / "r.rrd", camera_trials_n=0, trial=chosen)).stream())
    recorded = {trial_timeline(i) for i in recorded_indices(play_run)}
    for kind in ("planned", "executed"):  # each trial's timeline has its swing, planned and executed
        (path,) = {c.entity_path for c in chunks if c.entity_path.startswith(f"/trajectories/trial/{kind}/")
                   and c.entity_path.endswith("/angle") and "/hit/" not in c.entity_path}
        assert set(own_timelines(chunks, path)) == recorded
    hits = own_timelines(chunks, "/trajectories/trial/planned/hit/angle")
    assert set(hits) == recorded and set(hits.values()) == {1}  # one hit marker in each trial's swing
    assert trial_timeline(chosen) in own_timelines(chunks, "/camera/mujoco")  # the trial it opens on is filmed
    with pytest.raises(ValueError, match="no trial"):
        replay(play_run.path, tmp_path / "bad.rrd", camera_trials_n=0, trial=10**6)


def test_the_live_view_has_the_replays_timelines_arm_and_camera(tmp_path, monkeypatch):
    """``logging.rerun=live`` through the Recorder's own view, its stream saved where a viewer would get it."""
    from paths import run
    from rerun.chunk import RrdReader

    import rskills.figures.replay as figure_replay
    from rskills.figures.trials import recorded_indices
    from rskills.logs import viewer
    from rskills.logs.rerun_view import trial_timeline

    made, closed = [], []

    class CountedCamera(Camera):  # the live view's renderer: one per run, freed at its end
        def __init__(self, *args, **kwargs):
            super().__init__(*args, **kwargs)
            made.append(self)

        def close(self):
            closed.append(self)
            super().close()

    streamed = tmp_path / "live.rrd"
    monkeypatch.setattr(viewer, "spawn", lambda rec, address: rec.save(streamed))
    monkeypatch.setattr(figure_replay, "Camera", CountedCamera)
    reader = run(tmp_path / "run", "experiment=play", "experiment.epochs=0", "experiment.test_throws=3",
                 "logging.progress=false", "logging.rerun=live")
    chunks = list(RrdReader(streamed).stream())
    recorded = {trial_timeline(i) for i in recorded_indices(reader)}
    assert recorded
    assert set(own_timelines(chunks, "/world/trial/executed/solids/capsule")) == recorded
    assert set(own_timelines(chunks, "/camera/mujoco")) == recorded  # each recorded trial's camera, live
    assert len(recorded) > 1 and len(made) == 1 and closed == made
    assert set(own_timelines(chunks, "/trajectories/trial/planned/hit/angle")) == recorded
    from rskills.figures.shots import opening_time

    assert opening_time(streamed) is None  # the live view follows the run: no paused opening


def test_the_rebuilt_policy_of_a_lam_schedule_has_the_last_epochs_lam(tmp_path):
    from paths import run

    reader = run(tmp_path / "run", "experiment=play", "experiment.epochs=2", "experiment.train_throws=3",
                 "experiment.test_throws=3", "experiment.demonstrations=2", "experiment.lam_decay=0.1",
                 "learner.lam=1.0", "experiment.record_trials=0", "logging.rerun=off")
    final, bounds = policy.final_policy(reader)
    assert final.regressor.lam == pytest.approx(0.1)
    logged = [r.values["lam"] for r in reader.read("/epoch")]  # each epoch's λ, the figure's source
    np.testing.assert_allclose(logged, [lam_at(epoch, 2, 1.0, 0.1) for epoch in range(3)], rtol=1e-12)
    assert logged[0] == pytest.approx(1.0) and logged[-1] == pytest.approx(0.1)
    last = [r for r in reader.trials() if r.outcome["test"] and r.outcome["epoch"] == 2]
    for record in last:  # the goals the last test set played (with the first epoch's λ they would differ)
        np.testing.assert_allclose(final.act(record.outcome["state"]), record.outcome["goal"], rtol=0, atol=1e-9)


def test_the_last_epochs_lam_is_the_logged_one_else_the_schedules_else_none():
    from rskills.logs import Metrics

    config = {"experiment": {"epochs": 4, "lam_decay": None}, "learner": {"lam": 1.0}}
    epochs = [Metrics("/epoch", float(k), {"epoch": k, "lam": 1.0 / (k + 1)}) for k in range(3)]
    assert policy.last_epoch_lam(config, epochs) == pytest.approx(1 / 3)  # the last logged epoch's, as logged
    unlogged = [Metrics("/epoch", 0.0, {"epoch": 0})]  # a log from before /epoch held lam
    assert policy.last_epoch_lam(config, unlogged) is None  # no schedule: the config's learner.lam holds
    assert policy.last_epoch_lam(config, []) is None
    scheduled = {"experiment": {"epochs": 4, "lam_decay": 0.1}, "learner": {"lam": 1.0}}
    assert policy.last_epoch_lam(scheduled, unlogged) == pytest.approx(lam_at(4, 4, 1.0, 0.1))
    assert policy.last_epoch_lam(scheduled, epochs) == pytest.approx(1 / 3)  # the logged λ wins


def test_the_whole_runs_replay_opens_paused_at_the_last_recorded_swing_not_the_unrecorded_end(tmp_path,
                                                                                                monkeypatch):
    """The final set's trials are not recorded whole: at the end of ``time`` the joint panels would be empty."""
    import rerun.blueprint as rrb
    from paths import run
    from rerun.chunk import RrdReader

    from rskills.figures import shots
    from rskills.figures.replay import replay
    from rskills.logs import viewer
    from rskills.logs.rerun_view import SWING_WINDOW

    reader = run(tmp_path / "run", "experiment=play", "experiment.epochs=1", "experiment.train_throws=2",
                 "experiment.test_throws=2", "experiment.final_throws=3", "experiment.demonstrations=2",
                 "logging.progress=false", "logging.rerun=off")
    last = recorded_indices(reader)[-1]
    start = next(r.time for r in reader.trials() if r.index == last)
    (swing,) = [r for r in reader.read("/trial/planned") if abs(r.time - start) < 1e-9]
    hit = swing.time + float(swing.t[-1])
    assert hit < max(r.time for r in reader.trials())  # the final set's throws come after it, unrecorded

    out = replay(reader.path, tmp_path / "r.rrd", camera_trials_n=0)
    assert shots.opening_time(out) == pytest.approx(hit, abs=1e-6)
    rrd = RrdReader(out)
    panel = [c.to_record_batch() for store in rrd.blueprints() for c in rrd.stream(store=store)
             if str(c.entity_path) == "/time_panel"]
    states = [row for b in panel if "TimePanelBlueprint:play_state" in b.schema.names
              for row in b.column("TimePanelBlueprint:play_state").to_pylist()]
    assert states == [[rrb.components.PlayState.Paused.value]]
    selection = [row for b in panel if shots.SELECTION in b.schema.names
                 for row in b.column(shots.SELECTION).to_pylist()]
    (window,) = selection[-1]
    assert (window["max"] - window["min"]) / 1e9 == pytest.approx(2 * SWING_WINDOW)
    assert shots.opening_time(replay(reader.path, tmp_path / "t.rrd", camera_trials_n=0, trial=last)) is None

    seeks, streamed = [], tmp_path / "live.rrd"  # sent to a viewer: its cursor is set there
    monkeypatch.setattr(viewer, "spawn", lambda rec, address: rec.save(streamed))
    monkeypatch.setattr(viewer, "seek", lambda address, timeline, seconds: seeks.append((timeline, seconds)) or True)
    assert replay(reader.path, None, camera_trials_n=0) is None and seeks == [("time", pytest.approx(hit))]
    monkeypatch.setattr(viewer, "seek", lambda address, timeline, seconds: False)  # a viewer that cannot be driven
    with pytest.warns(RuntimeWarning, match="did not take the time cursor"):
        replay(reader.path, None, camera_trials_n=0)


def test_seek_drives_the_viewer_through_its_control_and_says_when_it_cannot(monkeypatch):
    from rerun.experimental import ViewerClient

    from rskills.logs import viewer

    calls = []

    class Client:
        def set_time(self, timeline, **kwargs):
            calls.append((timeline, kwargs))

    monkeypatch.setattr(ViewerClient, "connect", classmethod(lambda cls, url: calls.append(url) or Client()))
    assert viewer.seek("127.0.0.1:9876", "time", 12.5)
    assert calls == ["rerun+http://127.0.0.1:9876/proxy", ("time", {"duration": 12.5, "play_state": "paused"})]

    def refused(cls, url):
        raise ConnectionError("gRPC error (Unimplemented)")

    monkeypatch.setattr(ViewerClient, "connect", classmethod(refused))
    assert not viewer.seek("127.0.0.1:9876", "time", 12.5)
