"""Records → Rerun: the one mapping used both live (by the Recorder) and by replay, plus the blueprint.

Entity paths (``<topic>`` is the MCAP topic without its leading ``/``, and without
its first component if that equals the root, so ``/trials`` logs under ``trials/``):

- trajectory: ``trajectories/<topic>/<label>/{angle,velocity,acceleration}/j<k>`` — ``rr.Scalars`` sent
  with ``rr.send_columns`` on timeline ``time`` = record time + ``t`` (s)
- ball_truth, measurement: ``world/<topic>`` — ``rr.Points3D``
- estimate: ``world/<topic>`` (mean position, Points3D), ``world/<topic>/covariance`` (2σ position
  ellipsoid, Ellipsoids3D), ``world/<topic>/prediction`` (predicted path, LineStrips3D)
- metrics: ``metrics/<topic>/<name>`` — Scalars on timeline ``epoch`` (or ``trial``) if the metrics
  hold such a key, else ``time``
- trial: ``trials/<topic>/<name>`` — Scalars on timeline ``trial`` (the trial index)
- learner_sample: ``learner/<topic>/cost``; learner_query: ``learner/<topic>/{mean,variance}/g<k>``
- arrays: ``arrays/<topic>/<name>`` — ``rr.Tensor`` (int and float arrays only); arrays records holding
  ``t`` (K,) and ``position`` (K, 3) (e.g. the paddle centre of ``rskills.sim.trial``) are also a 3D track:
  ``world/<topic>`` — ``rr.Points3D`` per sample on timeline ``time`` = record time + ``t``, and
  ``world/<topic>/path`` — ``rr.LineStrips3D`` of the whole track at the record time
- scene: once the records include ball data (truth, or a 3D track) and an executed trajectory of a 6-DOF arm
  (a table-tennis trial), the table and the net of ``rskills.sim.world`` as static ``rr.Boxes3D`` at
  ``world/scene/{table,net}``

Timeline ``time`` is a duration in seconds of simulated time.
"""

from __future__ import annotations

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from .messages import (
    Arrays,
    BallTruth,
    Estimate,
    LearnerQuery,
    LearnerSample,
    Measurement,
    Metrics,
    Record,
    Trajectory,
    Trial,
)

DERIVATIVES = (("angle", "q", "rad"), ("velocity", "qd", "rad/s"), ("acceleration", "qdd", "rad/s²"))
COLORS = {"arm": (120, 120, 140), "ball_truth": (40, 200, 40), "measurement": (230, 150, 30),
          "estimate": (50, 100, 255), "track": (220, 30, 30), "table": (25, 50, 130), "net": (240, 240, 240)}
BALL_RADIUS = 0.02  # m
TRACK_RADIUS = 0.01  # m, points of a 3D track (e.g. the paddle centre)
ARM_DOFS = 6  # an executed trajectory with this many joints is the table-tennis arm's


def child(path: str, *names: str) -> str:
    """``path/name/...`` with each new name escaped as one entity-path component."""
    return "/".join([path, *(rr.escape_entity_path_part(str(n)) for n in names)]).lstrip("/")


def rotation_to_quaternion(R: np.ndarray) -> np.ndarray:
    """Unit quaternion (x, y, z, w) of a proper rotation matrix ``R`` (3, 3)."""
    w = np.sqrt(max(0.0, 1.0 + R[0, 0] + R[1, 1] + R[2, 2])) / 2
    x = np.copysign(np.sqrt(max(0.0, 1.0 + R[0, 0] - R[1, 1] - R[2, 2])) / 2, R[2, 1] - R[1, 2])
    y = np.copysign(np.sqrt(max(0.0, 1.0 - R[0, 0] + R[1, 1] - R[2, 2])) / 2, R[0, 2] - R[2, 0])
    z = np.copysign(np.sqrt(max(0.0, 1.0 - R[0, 0] - R[1, 1] + R[2, 2])) / 2, R[1, 0] - R[0, 1])
    q = np.array([x, y, z, w])
    return q / np.linalg.norm(q)


def covariance_ellipsoid(cov: np.ndarray, n_sigma: float = 2.0) -> tuple[np.ndarray, np.ndarray]:
    """Half-sizes (3,) m and orientation quaternion (x, y, z, w) of the ``n_sigma`` ellipsoid of ``cov``
    (3, 3) m², from its eigen-decomposition."""
    vals, vecs = np.linalg.eigh(0.5 * (cov + cov.T))
    if np.linalg.det(vecs) < 0:
        vecs[:, 0] = -vecs[:, 0]
    return n_sigma * np.sqrt(np.clip(vals, 0.0, None)), rotation_to_quaternion(vecs)


def under(root: str, topic: str, *rest: str) -> str:
    """Entity path ``root/<topic>/rest...``, without repeating ``root`` if the topic starts with it."""
    parts = [c for c in topic.split("/") if c]
    if parts and parts[0] == root:
        parts = parts[1:]
    return child(root, *parts, *rest)


class RerunView:
    """Logs records to a Rerun recording and builds a blueprint for what was logged.

    Parameters
    ----------
    recording : rr.RecordingStream
        Where to log.
    scene : dict of str → (centre (3,), half-size (3,)), optional
        Static boxes [m] drawn with a table-tennis log (the table and the net: ``rskills.sim.world.scene_boxes()``,
        given by the caller, as the logs do not depend on the simulator); none by default.
    """

    def __init__(self, recording: rr.RecordingStream, scene: dict | None = None) -> None:
        self.recording = recording
        self.scene = dict(scene or {})
        self.trajectory_bases: list[str] = []
        self.types: set[str] = set()
        self.arm_executed = False  # an executed 6-DOF trajectory was seen
        self.scene_logged = False

    def log(self, record: Record) -> bool:
        """Log one record. Returns True if the blueprint should be re-sent (new kind of content)."""
        changed = record.TYPE not in self.types
        self.types.add(record.TYPE)
        topic = record.topic
        if isinstance(record, Trajectory):
            base = under("trajectories", topic, record.label)
            if base not in self.trajectory_bases:
                self.trajectory_bases.append(base)
                changed = True
            self._trajectory(base, record)
            if record.kind == "executed" and record.q.ndim == 2 and record.q.shape[1] == ARM_DOFS:
                self.arm_executed = True
                self._scene()
            return changed
        rec = self.recording
        rec.set_time("time", duration=record.time)
        if isinstance(record, BallTruth | Measurement):
            rec.log(under("world", topic), rr.Points3D([record.position], radii=BALL_RADIUS,
                                                        colors=[COLORS[record.TYPE]]))
            if isinstance(record, BallTruth):
                self._scene()
        elif isinstance(record, Estimate):
            self._estimate(under("world", topic), record)
        elif isinstance(record, Metrics):
            self._scalars(under("metrics", topic), record.values, record.time)
        elif isinstance(record, Trial):
            rec.set_time("trial", sequence=record.index)
            self._scalars(under("trials", topic), record.outcome, None)
        elif isinstance(record, LearnerSample):
            rec.log(under("learner", topic, "cost"), rr.Scalars(record.cost))
        elif isinstance(record, LearnerQuery):
            for name, values in (("mean", record.mean), ("variance", record.variance)):
                for k, v in enumerate(np.ravel(values)):
                    rec.log(under("learner", topic, name, f"g{k}"), rr.Scalars(float(v)))
        elif isinstance(record, Arrays):
            for name, a in record.arrays.items():
                if a.ndim >= 1 and a.dtype.kind in "iuf":
                    rec.log(under("arrays", topic, name), rr.Tensor(a))
            if self._polylines(under("world", topic), record):
                self._scene()
            elif self._track(under("world", topic), record):
                changed = changed or "track" not in self.types
                self.types.add("track")
                self._scene()
        return changed

    def _scene(self) -> None:
        """Log the table and the net (static) once ball data and an executed 6-DOF trajectory were seen."""
        if self.scene_logged or not (self.arm_executed and self.types & {"ball_truth", "track"}):
            return
        self.scene_logged = True
        for name, (centre, half) in self.scene.items():
            self.recording.log(child("world", "scene", name), rr.Boxes3D(
                centers=[centre], half_sizes=[half], colors=[COLORS[name]], fill_mode="solid"), static=True)

    def _polylines(self, path: str, record: Arrays) -> bool:
        """A moving polyline (``t`` (K,), ``points`` (K, P, 3)), e.g. the arm: a line strip per time; True if logged."""
        t, points = record.arrays.get("t"), record.arrays.get("points")
        if t is None or points is None or points.ndim != 3 or points.shape[0] != len(t) or points.shape[2] != 3:
            return False
        for tk, strip in zip(t, points):
            self.recording.set_time("time", duration=record.time + float(tk))
            self.recording.log(path, rr.LineStrips3D([strip], colors=[COLORS["arm"]], radii=0.01))
        self.types.add("track")
        return True

    def _track(self, path: str, record: Arrays) -> bool:
        """A 3D track (``t`` (K,), ``position`` (K, 3)): points over time and the whole path. True if logged."""
        t, position = record.arrays.get("t"), record.arrays.get("position")
        if t is None or position is None or t.ndim != 1 or position.shape != (len(t), 3) or not len(t) \
                or t.dtype.kind not in "iuf" or position.dtype.kind not in "iuf":
            return False
        times = rr.TimeColumn("time", duration=record.time + t.astype(np.float64))
        rr.send_columns(path, indexes=[times],
                        columns=rr.Points3D.columns(
                            positions=position.astype(np.float64), radii=np.full(len(t), TRACK_RADIUS),
                            colors=np.tile(COLORS["track"], (len(t), 1))).partition(np.ones(len(t), dtype=np.int32)),
                        recording=self.recording)
        self.recording.log(child(path, "path"), rr.LineStrips3D([position], colors=[COLORS["track"]]))
        return True

    def _trajectory(self, base: str, traj: Trajectory) -> None:
        times = rr.TimeColumn("time", duration=traj.time + np.asarray(traj.t, dtype=np.float64))
        for name, attr, _unit in DERIVATIVES:
            values = getattr(traj, attr)
            if values is None:
                continue
            for k in range(values.shape[1]):
                rr.send_columns(child(base, name, f"j{k}"), indexes=[times],
                                columns=rr.Scalars.columns(scalars=values[:, k].astype(np.float64)),
                                recording=self.recording)

    def _estimate(self, path: str, est: Estimate) -> None:
        rec = self.recording
        rec.log(path, rr.Points3D([est.mean[:3]], radii=BALL_RADIUS, colors=[COLORS["estimate"]]))
        half, quat = covariance_ellipsoid(est.covariance[:3, :3])
        rec.log(child(path, "covariance"), rr.Ellipsoids3D(
            centers=[est.mean[:3]], half_sizes=[half], quaternions=[rr.Quaternion(xyzw=quat)],
            colors=[COLORS["estimate"]]))
        if est.predictions is not None and len(est.predictions) > 1:
            rec.log(child(path, "prediction"), rr.LineStrips3D([est.predictions], colors=[COLORS["estimate"]]))

    def _scalars(self, root: str, values: dict, time: float | None) -> None:
        if time is not None:
            for key in ("epoch", "trial"):
                if isinstance(values.get(key), int | np.integer) and not isinstance(values[key], bool):
                    self.recording.set_time(key, sequence=int(values[key]))
        for name, v in values.items():
            if np.ndim(v) == 0 and name not in ("epoch", "trial"):
                self.recording.log(child(root, name), rr.Scalars(float(v)))

    def blueprint(self) -> rrb.Blueprint:
        """Three time-series views (angle, velocity, acceleration) for trajectories, a 3D view if ball data
        were logged, and a learning-curve view if metrics or trials were logged."""
        views: list = []
        if self.trajectory_bases:
            views.append(rrb.Vertical(*[
                rrb.TimeSeriesView(name=f"{name} [{unit}]", origin="trajectories",
                                   contents=[f"+ {b}/{name}/**" for b in self.trajectory_bases])
                for name, _attr, unit in DERIVATIVES]))
        side: list = []
        if self.types & {"ball_truth", "measurement", "estimate", "track"}:
            side.append(rrb.Spatial3DView(name="ball", origin="world"))
        if self.types & {"metrics", "trial"}:
            side.append(rrb.TimeSeriesView(name="learning curve", origin="/",
                                           contents=["+ metrics/**", "+ trials/**"]))
        if "learner_sample" in self.types or "learner_query" in self.types:
            side.append(rrb.TimeSeriesView(name="learner", origin="learner"))
        if side:
            views.append(rrb.Vertical(*side))
        if not views:
            return rrb.Blueprint(auto_views=True)
        return rrb.Blueprint(rrb.Horizontal(*views), collapse_panels=False)

    def send_blueprint(self) -> None:
        """Send the current blueprint to the recording."""
        self.recording.send_blueprint(self.blueprint())
