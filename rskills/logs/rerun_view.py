"""Records → Rerun: the one mapping used both live (by the Recorder) and by replay, plus the blueprint.

Entity paths (``<topic>`` is the MCAP topic without its leading ``/``, and without
its first component if that equals the root, so ``/trials`` logs under ``trials/``):

- trajectory: ``trajectories/<topic>/<label>/{angle,velocity,acceleration}`` — ``rr.Scalars`` of D series (one
  per joint, named ``j<k> <kind>`` in the legend; a single joint's is named ``<label> (<kind>)``), sent with
  ``rr.send_columns`` on timeline ``time`` = record time + ``t`` (s)
- ball_truth, measurement: ``world/<topic>`` — ``rr.Points3D``
- estimate: ``world/<topic>`` (mean position, Points3D), ``world/<topic>/covariance`` (2σ position
  ellipsoid, Ellipsoids3D), ``world/<topic>/prediction`` (predicted path, LineStrips3D)
- metrics: ``metrics/<topic>/<name>`` — Scalars on timeline ``epoch`` (or ``trial``) if the metrics
  hold such a key, else ``time``
- trial: ``trials/<topic>/<name>`` — Scalars on timeline ``trial`` (the trial index)
- learner_sample: ``learner/<topic>/cost``; learner_query: ``learner/<topic>/{mean,variance}/g<k>``
- arrays: ``arrays/<topic>/<name>`` — ``rr.Tensor`` (int and float arrays only) unless the record is drawn in
  3D instead: arrays records holding ``t`` (K,) and ``position`` (K, 3) (e.g. the paddle centre of
  ``rskills.sim.trial``; the ball's, green, if ``attrs["kind"]`` is ``ball_truth``) are a 3D track:
  ``world/<topic>`` — ``rr.Points3D`` per sample on timeline ``time`` = record time + ``t``, and
  ``world/<topic>/path`` — ``rr.LineStrips3D`` of the whole track at the record time
- scene: once the records include ball data (truth, or a 3D track) and an executed trajectory of a 6-DOF arm
  (a table-tennis trial) or motion-capture measurements (a tracked throw), the caller's scene boxes (the table and
  the net of ``rskills.sim.world.scene_boxes()``) as static ``rr.Boxes3D`` at ``world/scene/<name>``

Timeline ``time`` is a duration in seconds of simulated time. Given a :class:`TrialClock` (the replay builds one
from ``/trials``; the live view grows one as the run announces its trials, :meth:`RerunView.begin_trial`), every
record of a trial also gets timelines ``trial`` (sequence: its index) and the trial's own, ``trial NNNNN``
(:func:`trial_timeline`: the duration since that trial's throw, on which no other trial has data), and per-epoch
metrics are placed at the end of their epoch's last trial on ``time`` (and at its index on ``trial``). The joint
panels of a striker run show one swing at a time, planned against executed, with the planned swing's end (the hit)
marked (``trajectories/<planned topic>/hit/{angle,velocity,acceleration}``): on ``time``, a window of
:data:`SWING_WINDOW` around the time cursor; on a trial's own timeline, that swing alone against the time since
its throw, beside the 3D view and the camera of that trial (:meth:`RerunView.blueprint` with ``trial``).

What the logs cannot draw by themselves is given by the caller (this layer knows no MJCF): ``arm`` turns executed
joints into solids (:class:`Solids`, logged at ``world/<topic>/solids/<kind>``), :meth:`RerunView.log_images`
adds an image stream (e.g. a rendered camera) beside the 3D view, ``on_trial`` is called live with each trial's
records when the trial ends (e.g. to render its camera frames), and ``on_close`` when the run ends
(:meth:`RerunView.close`).
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from types import ModuleType
from typing import TYPE_CHECKING

import numpy as np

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


class _Deferred:
    """Module ``name``, imported at its first attribute access.

    Importing ``rerun`` takes about half a second, and reading or writing a log without Rerun (every ``LogReader``,
    a ``Recorder`` with ``rerun="off"``) needs none of it, so this module imports it only when it logs or builds a
    blueprint."""

    def __init__(self, name: str):
        self._name = name

    def __getattr__(self, attr: str):
        module: ModuleType = importlib.import_module(self._name)
        return getattr(module, attr)


if TYPE_CHECKING:
    import rerun as rr
    import rerun.blueprint as rrb
else:
    rr, rrb = _Deferred("rerun"), _Deferred("rerun.blueprint")

DERIVATIVES = (("angle", "q", "rad"), ("velocity", "qd", "rad/s"), ("acceleration", "qdd", "rad/s²"))
COLORS = {"arm": (120, 120, 140), "ball_truth": (40, 200, 40), "measurement": (230, 150, 30),
          "estimate": (50, 100, 255), "track": (220, 30, 30), "table": (25, 50, 130), "net": (240, 240, 240)}
BALL_RADIUS = 0.02  # m
TRACK_RADIUS = 0.01  # m, points of a 3D track (e.g. the paddle centre)
ARM_DOFS = 6  # an executed trajectory with this many joints is the table-tennis arm's
SWING_WINDOW = 2.0
"""Half-width [s] of the joint panels' window around the time cursor when the run has trials."""
SOLID_RATE = 30.0
"""Poses per second [Hz] of the arm's solids (thinned from the executed trajectory)."""
HIT_COLOR = (230, 30, 30)
JOINT_COLORS = ((31, 119, 180), (255, 127, 14), (44, 160, 44), (214, 39, 40), (148, 103, 189), (140, 86, 75))
"""One colour per joint of an arm (matplotlib's tab10), lighter when planned; per trajectory for a single joint."""
MATCH = 1e-6
"""Tolerance [s] when placing a record in its trial by record time."""
EYE = ((1.2, 1.4, 1.9), (-0.4, -0.9, 1.0))
"""Where the 3D view of a table-tennis scene looks from and at [m] (behind the robot's right, over the table)."""
GAP = 1e-3
"""A trial's trajectory ends with a NaN sample this long [s] after its last: the plots break the line there."""


@dataclass(frozen=True)
class TrialClock:
    """Where each trial starts in record time, to give its records the ``trial`` timeline and their own.

    Attributes
    ----------
    starts : (N,) array
        Record times [s] of the trials' throws, increasing.
    indices : (N,) int array
        Their trial indices.
    epochs : (N,) int array or None
        Their epochs (``outcome["epoch"]``), if the trials have one.
    """

    starts: np.ndarray
    indices: np.ndarray
    epochs: np.ndarray | None = None

    def with_trial(self, start: float, index: int, epoch: int | None = None) -> TrialClock:
        """This clock and trial ``index`` thrown at record time ``start`` [s] (after the others)."""
        epochs = None if self.epochs is None or epoch is None else np.append(self.epochs, int(epoch))
        return TrialClock(np.append(self.starts, float(start)), np.append(self.indices, int(index)), epochs)

    @classmethod
    def from_trials(cls, trials: Sequence[Trial]) -> TrialClock | None:
        """The clock of ``trials`` (``/trials`` records, one per trial at its start); None if there are none."""
        if not trials:
            return None
        order = sorted(trials, key=lambda r: r.time)
        epochs = [r.outcome.get("epoch") for r in order]
        return cls(np.array([r.time for r in order], dtype=float), np.array([r.index for r in order], dtype=int),
                   np.array(epochs, dtype=int) if all(isinstance(e, int) for e in epochs) else None)

    def locate(self, time: float) -> tuple[int, float] | None:
        """``(index, start)`` of the trial a record at ``time`` [s] belongs to (the last throw at or before it)."""
        k = int(np.searchsorted(self.starts, time + MATCH, side="right")) - 1
        return None if k < 0 else (int(self.indices[k]), float(self.starts[k]))

    def epoch_end(self, epoch: int) -> tuple[int, float] | None:
        """``(index, start)`` of the last trial of ``epoch``; None if unknown."""
        if self.epochs is None or not np.any(self.epochs == epoch):
            return None
        k = int(np.flatnonzero(self.epochs == epoch)[-1])
        return int(self.indices[k]), float(self.starts[k])


@dataclass(frozen=True)
class Solids:
    """G solids of one kind posed at K instants (e.g. an arm's links from its MJCF, posed by logged joints).

    Attributes
    ----------
    kind : {"capsule", "cylinder"}
        Capsules start at their translation and extend ``length`` along their local ``+z``; cylinders are centred.
    lengths, radii : (G,) arrays [m]
    colors : (G, 3) uint8 array
    translations : (K, G, 3) array [m]
    quaternions : (K, G, 4) array (x, y, z, w)
    """

    kind: str
    lengths: np.ndarray
    radii: np.ndarray
    colors: np.ndarray
    translations: np.ndarray
    quaternions: np.ndarray


ArmSolids = Callable[[np.ndarray], list[Solids]]
"""``arm(q)``: the arm's solids at joints ``q`` (K, D) [rad]."""
TrialHook = Callable[["RerunView", Trial, dict[str, Record]], None]
"""``on_trial(view, trial, records)``: a live trial has ended (its ``/trials`` record), with its other records by
topic (those at the trial's record time)."""


def trial_timeline(index: int) -> str:
    """The name of trial ``index``'s own timeline (the duration since its throw), sorting in trial order."""
    return f"trial {index:05d}"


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
    clock : TrialClock, optional
        The run's trials (module docstring); without it every record is on ``time`` only, unless the run announces
        its trials as it goes (:meth:`begin_trial`, the live view).
    arm : ArmSolids, optional
        Draws the arm as solids from each executed 6-DOF trajectory (thinned to :data:`SOLID_RATE`).
    on_trial : TrialHook, optional
        Called when a trial announced by :meth:`begin_trial` ends (live).
    on_close : callable, optional
        ``on_close()``, called by :meth:`close` when the run ends (e.g. to free the renderer ``on_trial`` keeps).
    """

    def __init__(self, recording: rr.RecordingStream, scene: dict | None = None, clock: TrialClock | None = None,
                 arm: ArmSolids | None = None, on_trial: TrialHook | None = None,
                 on_close: Callable[[], None] | None = None) -> None:
        self.recording = recording
        self.scene = dict(scene or {})
        self.clock = clock
        self.arm = arm
        self.on_trial = on_trial
        self.on_close = on_close
        self.current: dict[str, Record] = {}  # the live trial's records, by topic
        self.trial_timelines: set[int] = set()  # trials with records on their own timeline
        self.trajectory_bases: list[str] = []
        self.hit_bases: list[str] = []
        self.styled: set[str] = set()  # entities whose series style was logged
        self.types: set[str] = set()
        self.metric_paths: dict[str, list[str]] = {"rates": [], "counts": [], "other": []}
        self.learner_records = 0
        self.points: dict[str, int] = {}  # values logged per metric entity (a single claim draws no curve)
        self.images: list[tuple[str, str]] = []  # (entity path, view name)
        self.trails: list[str] = []  # per-sample ball points, drawn with their past in the 3D view
        self.arm_executed = False  # an executed 6-DOF trajectory was seen
        self.scene_logged = False
        self.last_hit: float | None = None  # record time [s] of the latest swing's hit logged in a trial

    # ----------------------------------------------------------------- timelines
    def begin_trial(self, start: float, index: int, epoch: int | None = None) -> None:
        """Trial ``index`` (of ``epoch``) is thrown at record time ``start`` [s]: the live view's clock grows, so
        that the trial's records get its timelines as they come (a replay has its clock from ``/trials``)."""
        if self.clock is None:
            self.clock = TrialClock(np.array([float(start)]), np.array([int(index)]),
                                    None if epoch is None else np.array([int(epoch)]))
        else:
            self.clock = self.clock.with_trial(start, index, epoch)
        self.current = {}

    def _trial_of(self, record: Record) -> tuple[int, float] | None:
        if self.clock is None or isinstance(record, Metrics) or (isinstance(record, Trial) and
                                                                 record.topic == "/trials"):
            return None
        return self.clock.locate(record.time)

    def _set_times(self, time: float, trial: tuple[int, float] | None) -> None:
        """Set ``time`` (and, for a record of a trial, ``trial`` and its own) for the next rr.log calls."""
        rec = self.recording
        rec.reset_time()
        rec.set_time("time", duration=time)
        if trial is not None:
            rec.set_time("trial", sequence=trial[0])
            rec.set_time(self._own(trial[0]), duration=time - trial[1])

    def _own(self, index: int) -> str:
        """Trial ``index``'s own timeline, noted for the blueprint."""
        self.trial_timelines.add(index)
        return trial_timeline(index)

    def _columns(self, time: float, t: np.ndarray, trial: tuple[int, float] | None) -> list[rr.TimeColumn]:
        """Time columns for samples at ``time + t`` (K,) [s]."""
        t = np.asarray(t, dtype=np.float64)
        columns = [rr.TimeColumn("time", duration=time + t)]
        if trial is not None:
            columns += [rr.TimeColumn("trial", sequence=np.full(len(t), trial[0], dtype=np.int64)),
                        rr.TimeColumn(self._own(trial[0]), duration=time - trial[1] + t)]
        return columns

    def close(self) -> None:
        """The run has ended: call ``on_close`` (once; nothing is logged after)."""
        on_close, self.on_close = self.on_close, None
        if on_close is not None:
            on_close()

    # ----------------------------------------------------------------- records
    def log(self, record: Record) -> bool:
        """Log one record. Returns True if the blueprint should be re-sent (new kind of content)."""
        changed = record.TYPE not in self.types
        self.types.add(record.TYPE)
        topic = record.topic
        trial = self._trial_of(record)
        if self.on_trial is not None and self.clock is not None:
            if isinstance(record, Trial) and topic == "/trials":
                records, self.current, streams = self.current, {}, len(self.images)
                self.on_trial(self, record, records)
                changed = changed or len(self.images) > streams  # e.g. the camera's first frames
            elif trial is not None and abs(record.time - trial[1]) < MATCH:
                self.current[topic] = record
        if isinstance(record, Trajectory):
            base = under("trajectories", topic, record.label)
            if base not in self.trajectory_bases:
                self.trajectory_bases.append(base)
                changed = True
            self._trajectory(base, record, trial)
            arm = record.q.ndim == 2 and record.q.shape[1] == ARM_DOFS
            if arm and record.kind == "planned" and len(record.t):
                changed = self._hit(under("trajectories", topic, "hit"), record, trial) or changed
            if record.kind == "executed" and arm:
                self.arm_executed = True
                self._scene()
                if self.arm is not None:
                    self._solids(under("world", topic, "solids"), record, trial)
            return changed
        rec = self.recording
        self._set_times(record.time, trial)
        if isinstance(record, BallTruth | Measurement):
            path = under("world", topic)
            rec.log(path, rr.Points3D([record.position], radii=BALL_RADIUS, colors=[COLORS[record.TYPE]]))
            self._trail(path)
            self._scene()
        elif isinstance(record, Estimate):
            path = under("world", topic)
            self._estimate(path, record)
            self._trail(path)
        elif isinstance(record, Metrics):
            changed = self._metrics(under("metrics", topic), record) or changed
        elif isinstance(record, Trial):
            rec.set_time("trial", sequence=record.index)
            self._scalars(under("trials", topic), record.outcome, None)
        elif isinstance(record, LearnerSample):
            self.learner_records += 1
            changed = changed or self.learner_records == 2
            rec.log(under("learner", topic, "cost"), rr.Scalars(record.cost))
        elif isinstance(record, LearnerQuery):
            self.learner_records += 1
            changed = changed or self.learner_records == 2
            for name, values in (("mean", record.mean), ("variance", record.variance)):
                for k, v in enumerate(np.ravel(values)):
                    rec.log(under("learner", topic, name, f"g{k}"), rr.Scalars(float(v)))
        elif isinstance(record, Arrays):
            if self._polylines(under("world", topic), record, trial):
                self._scene()
            elif self._track(under("world", topic), record, trial):
                changed = changed or "track" not in self.types
                self.types.add("track")
                self._scene()
            else:  # arrays the 3D view does not draw
                self._set_times(record.time, trial)
                for name, a in record.arrays.items():
                    if a.ndim >= 1 and a.dtype.kind in "iuf":
                        rec.log(under("arrays", topic, name), rr.Tensor(a))
        return changed

    def log_images(self, path: str, times: np.ndarray, frames: Sequence[np.ndarray], name: str = "camera",
                   jpeg_quality: int = 85) -> None:
        """An image stream at ``path``: RGB ``frames`` (H, W, 3) uint8 at record times ``times`` (N,) [s] (with
        the trial timelines if a clock is known), JPEG-compressed; shown in a 2D view called ``name``."""
        for t, frame in zip(times, frames):
            self._set_times(float(t), None if self.clock is None else self.clock.locate(float(t)))
            self.recording.log(path, rr.Image(frame).compress(jpeg_quality=jpeg_quality))
        if (path, name) not in self.images:
            self.images.append((path, name))

    def _trail(self, path: str) -> None:
        """Draw ``path``'s points with their past in the 3D view (:meth:`blueprint`)."""
        if path not in self.trails:
            self.trails.append(path)

    def _scene(self) -> None:
        """Log the table and the net (static) once ball data and an executed 6-DOF trajectory (a table-tennis trial)
        or the motion capture's measurements (a tracked throw) were seen."""
        table_tennis = self.arm_executed or "measurement" in self.types
        if self.scene_logged or not (table_tennis and self.types & {"ball_truth", "track"}):
            return
        self.scene_logged = True
        for name, (centre, half) in self.scene.items():
            self.recording.log(child("world", "scene", name), rr.Boxes3D(
                centers=[centre], half_sizes=[half], colors=[COLORS[name]], fill_mode="solid"), static=True)

    def _polylines(self, path: str, record: Arrays, trial) -> bool:
        """A moving polyline (``t`` (K,), ``points`` (K, P, 3)), e.g. the arm: a line strip per time; True if logged."""
        t, points = record.arrays.get("t"), record.arrays.get("points")
        if t is None or points is None or points.ndim != 3 or points.shape[0] != len(t) or points.shape[2] != 3:
            return False
        for tk, strip in zip(t, points):
            self._set_times(record.time + float(tk), trial)
            self.recording.log(path, rr.LineStrips3D([strip], colors=[COLORS["arm"]], radii=0.01))
        self.types.add("track")
        return True

    def _track(self, path: str, record: Arrays, trial) -> bool:
        """A 3D track (``t`` (K,), ``position`` (K, 3)): points over time and the whole path. True if logged."""
        t, position = record.arrays.get("t"), record.arrays.get("position")
        if t is None or position is None or t.ndim != 1 or position.shape != (len(t), 3) or not len(t) \
                or t.dtype.kind not in "iuf" or position.dtype.kind not in "iuf":
            return False
        colour = COLORS["ball_truth"] if record.attrs.get("kind") == "ball_truth" else COLORS["track"]
        radius = BALL_RADIUS if record.attrs.get("kind") == "ball_truth" else TRACK_RADIUS
        rr.send_columns(path, indexes=self._columns(record.time, t, trial),
                        columns=rr.Points3D.columns(
                            positions=position.astype(np.float64), radii=np.full(len(t), radius),
                            colors=np.tile(colour, (len(t), 1))).partition(np.ones(len(t), dtype=np.int32)),
                        recording=self.recording)
        self._set_times(record.time, trial)
        self.recording.log(child(path, "path"), rr.LineStrips3D([position], colors=[colour]))
        return True

    def _trajectory(self, base: str, traj: Trajectory, trial) -> None:
        """Each derivative as one entity of D series (``j0`` … named in the legend), one row per sample."""
        times = self._columns(traj.time, traj.t, trial)
        for name, attr, _unit in DERIVATIVES:
            values = getattr(traj, attr)
            if values is None:
                continue
            path = child(base, name)
            if path not in self.styled:
                self.styled.add(path)
                self.recording.log(path, self._style(base, traj, values.shape[1]), static=True)
            rr.send_columns(path, indexes=times,
                            columns=rr.Scalars.columns(scalars=values.astype(np.float64)),
                            recording=self.recording)
            if trial is not None:  # a gap after the swing, so that no line joins it to the next trial's
                self._set_times(traj.time + float(traj.t[-1]) + GAP, trial)
                self.recording.log(path, rr.Scalars(np.full(values.shape[1], np.nan)))

    def _style(self, base: str, traj: Trajectory, dofs: int) -> rr.SeriesLines:
        """One joint's trajectories (an imitation figure) get a colour each and their label as name; an arm's, a
        colour per joint, lighter and thinner when planned, named ``j<k> <kind>``."""
        executed = traj.kind == "executed"
        if dofs == 1:
            colour = JOINT_COLORS[self.trajectory_bases.index(base) % len(JOINT_COLORS)]
            return rr.SeriesLines(colors=[colour], widths=[2.0 if executed else 1.5],
                                  names=[f"{traj.label} ({traj.kind})"])
        colours = [JOINT_COLORS[k % len(JOINT_COLORS)] for k in range(dofs)]
        if not executed:
            colours = [tuple(int(c + (255 - c) * 0.45) for c in rgb) for rgb in colours]
        return rr.SeriesLines(colors=colours, widths=[2.0 if executed else 1.0] * dofs,
                              names=[f"j{k} {traj.kind}" for k in range(dofs)])

    def _hit(self, base: str, traj: Trajectory, trial) -> bool:
        """Mark the planned swing's end (the hit) on every joint panel; True if the marker entities are new."""
        hit = traj.time + float(traj.t[-1])
        self._set_times(hit, trial)
        if trial is not None and (self.last_hit is None or hit > self.last_hit):
            self.last_hit = hit
        new = base not in self.hit_bases
        for name, attr, _unit in DERIVATIVES:
            values = getattr(traj, attr)
            if values is None:
                continue
            path = child(base, name)
            if new:
                self.recording.log(path, rr.SeriesPoints(
                    markers=["cross"] * values.shape[1], marker_sizes=[6.0] * values.shape[1],
                    colors=[HIT_COLOR] * values.shape[1], names=[f"j{k} hit" for k in range(values.shape[1])]),
                    static=True)
            self.recording.log(path, rr.Scalars(values[-1].astype(np.float64)))
        if new:
            self.hit_bases.append(base)
        return new

    def _solids(self, root: str, traj: Trajectory, trial) -> None:
        """The arm's solids from its executed joints, at most :data:`SOLID_RATE` poses a second."""
        t = np.asarray(traj.t, dtype=np.float64)
        keep = np.flatnonzero(np.diff(np.floor(t * SOLID_RATE), prepend=-1.0) > 0)
        for solids in self.arm(np.asarray(traj.q, dtype=np.float64)[keep]):
            k, g = solids.translations.shape[:2]
            archetype = rr.Capsules3D if solids.kind == "capsule" else rr.Cylinders3D
            where = {"translations" if solids.kind == "capsule" else "centers": solids.translations.reshape(-1, 3)}
            columns = archetype.columns(lengths=np.tile(solids.lengths, k), radii=np.tile(solids.radii, k),
                                        quaternions=solids.quaternions.reshape(-1, 4),
                                        colors=np.tile(solids.colors, (k, 1)), **where)
            rr.send_columns(child(root, solids.kind), indexes=self._columns(traj.time, t[keep], trial),
                            columns=columns.partition(np.full(k, g, dtype=np.int32)), recording=self.recording)
        self.types.add("solids")

    def _estimate(self, path: str, est: Estimate) -> None:
        rec = self.recording
        rec.log(path, rr.Points3D([est.mean[:3]], radii=BALL_RADIUS, colors=[COLORS["estimate"]]))
        half, quat = covariance_ellipsoid(est.covariance[:3, :3])
        rec.log(child(path, "covariance"), rr.Ellipsoids3D(
            centers=[est.mean[:3]], half_sizes=[half], quaternions=[rr.Quaternion(xyzw=quat)],
            colors=[COLORS["estimate"]]))
        if est.predictions is not None and len(est.predictions) > 1:
            rec.log(child(path, "prediction"), rr.LineStrips3D([est.predictions], colors=[COLORS["estimate"]]))

    def _metrics(self, root: str, record: Metrics) -> bool:
        """Per-epoch metrics at their epoch's last trial (if known); each name sorted into rates (names ending in
        ``_rate``, 0–1), counts (integers) or other. True if a metric got its second value (its panel appears)."""
        values = record.values
        epoch = values.get("epoch")
        end = None
        if self.clock is not None and isinstance(epoch, int) and not isinstance(epoch, bool):
            end = self.clock.epoch_end(epoch)
        if end is not None:
            self._set_times(end[1], end)
        self._scalars(root, values, record.time)
        changed = False
        for name, v in values.items():
            if np.ndim(v) or name in ("epoch", "trial"):
                continue
            group = "rates" if name.endswith("_rate") else "counts" if isinstance(v, int) else "other"
            path = child(root, name)
            self.points[path] = self.points.get(path, 0) + 1
            changed = changed or self.points[path] == 2  # its curve (and panel) appears with its second value
            if path not in self.metric_paths[group]:
                self.metric_paths[group].append(path)
        return changed

    def _scalars(self, root: str, values: dict, time: float | None) -> None:
        if time is not None:
            for key in ("epoch", "trial"):
                if isinstance(values.get(key), int | np.integer) and not isinstance(values[key], bool):
                    self.recording.set_time(key, sequence=int(values[key]))
        for name, v in values.items():
            if np.ndim(v) == 0 and name not in ("epoch", "trial"):
                self.recording.log(child(root, name), rr.Scalars(float(v)))

    # ----------------------------------------------------------------- blueprint
    def _joint_views(self, trial: int | None = None) -> list:
        """Angle, velocity and acceleration panels: every trajectory and hit marker, one swing at a time when the
        run has trials (a window of ±:data:`SWING_WINDOW` around the time cursor on ``time``; on a trial's own
        timeline, ``trial``'s, there is only that swing)."""
        window = axis = None
        if self.clock is not None and trial is None:
            start = rrb.TimeRangeBoundary.cursor_relative(seconds=-SWING_WINDOW)
            end = rrb.TimeRangeBoundary.cursor_relative(seconds=SWING_WINDOW)
            window = rrb.VisibleTimeRange("time", start=start, end=end)
            axis = rrb.TimeAxis(view_range=rrb.TimeRange(start=start, end=end))
        return [rrb.TimeSeriesView(name=f"{name} [{unit}]", origin="trajectories",
                                   contents=[f"+ {b}/{name}" for b in self.trajectory_bases + self.hit_bases],
                                   time_ranges=window, axis_x=axis)
                for name, _attr, unit in DERIVATIVES]

    def blueprint(self, trial: int | None = None, opening: bool = False) -> rrb.Blueprint:
        """Joint panels for trajectories; a 3D view if ball data were logged, beside any image stream; per-epoch
        rates on 0–1; counts, other metrics and learner samples' costs in tabs of their own. A metric logged once
        (a claim) draws no curve, so it gets no panel.

        With ``trial`` (one of :attr:`trial_timelines`), the viewer opens on that trial's own timeline: its swing,
        its 3D scene and its camera only, against the time since its throw; the run's panels (learning curve,
        counts, learner), which have no data there, are left out. With ``opening`` (a replay's, not the live view's,
        which follows the run), the whole run's time panel is paused on :attr:`opening_time`'s window.

        Raises
        ------
        ValueError
            If ``trial`` has no records of its own (it was not recorded).
        """
        if trial is not None and trial not in self.trial_timelines:
            shown = sorted(self.trial_timelines)
            raise ValueError(f"trial {trial} has no recorded records to show on a timeline of its own (recorded: "
                             f"{shown[:10]}{' ...' if len(shown) > 10 else ''})")
        views: list = []
        if self.trajectory_bases:
            views.append(rrb.Vertical(*self._joint_views(trial)))
        side: list = []
        shares: list[float] = []
        spatial: list = []
        if self.types & {"ball_truth", "measurement", "estimate", "track", "solids"}:
            eye = rrb.EyeControls3D(position=EYE[0], look_target=EYE[1], eye_up=(0.0, 0.0, 1.0)) \
                if self.scene_logged and self.scene else None
            # the ball's points up to the cursor (a trial's, when the run has trials), not only the latest
            start = rrb.TimeRangeBoundary.infinite() if self.clock is None \
                else rrb.TimeRangeBoundary.cursor_relative(seconds=-SWING_WINDOW)
            now = rrb.TimeRangeBoundary.cursor_relative(seconds=0.0)
            ranges = [rrb.VisibleTimeRange("time", start=start, end=now)]
            if trial is not None:  # on the trial's own timeline: everything of it since the throw
                ranges.append(rrb.VisibleTimeRange(trial_timeline(trial), start=rrb.TimeRangeBoundary.infinite(),
                                                   end=now))
            trail = rrb.VisibleTimeRanges(ranges)
            spatial.append(rrb.Spatial3DView(name="world", origin="world", eye_controls=eye,
                                             overrides={path: [trail] for path in self.trails}))
        spatial += [rrb.Spatial2DView(name=name, origin=path) for path, name in self.images]
        if spatial:
            side.append(rrb.Horizontal(*spatial, column_shares=[3] + [2] * (len(spatial) - 1))
                        if len(spatial) > 1 else spatial[0])
            shares.append(3.0)
        paths = {group: [p for p in listed if self.points.get(p, 0) > 1 and trial is None]
                 for group, listed in self.metric_paths.items()}
        whole = rrb.TimeAxis(view_range=rrb.TimeRange(start=rrb.TimeRangeBoundary.infinite(),
                                                      end=rrb.TimeRangeBoundary.infinite()))
        legend = rrb.PlotLegend(corner=rrb.components.Corner2D.RightBottom)
        if paths["rates"]:
            side.append(rrb.TimeSeriesView(name="learning curve (rates per epoch)", origin="/",
                                           contents=[f"+ {p}" for p in paths["rates"]], axis_x=whole,
                                           axis_y=rrb.ScalarAxis(range=(0.0, 1.0), zoom_lock=True),
                                           plot_legend=legend))
            shares.append(2.0)
        tabs = [rrb.TimeSeriesView(name=title, origin="/", contents=[f"+ {p}" for p in paths[group]], axis_x=whole,
                                   plot_legend=legend)
                for group, title in (("counts", "counts"), ("other", "metrics")) if paths[group]]
        if self.learner_records > 1 and trial is None:
            tabs.append(rrb.TimeSeriesView(name="learner", origin="learner", axis_x=whole))
        if tabs:
            side.append(rrb.Tabs(*tabs) if len(tabs) > 1 else tabs[0])
            shares.append(1.5)
        if side:
            views.append(rrb.Vertical(*side, row_shares=shares) if len(side) > 1 else side[0])
        if not views:
            return rrb.Blueprint(auto_views=True)
        layout = rrb.Horizontal(*views, column_shares=[2, 3] if len(views) == 2 else None)
        timeline = "time" if trial is None else trial_timeline(trial)
        panels = [rrb.BlueprintPanel(state="collapsed"), rrb.SelectionPanel(state="collapsed"),
                  rrb.TimePanel(state="collapsed", timeline=timeline,
                                **(self._opening() if opening and trial is None else {}))]
        return rrb.Blueprint(layout, *panels)

    @property
    def opening_time(self) -> float | None:
        """Where the whole run's replay opens on ``time`` [s]: the last recorded swing's hit (the run's last trials,
        e.g. a final set, may be unrecorded, and at the end of ``time`` the joint panels would be empty); None for a
        run without recorded swings in trials."""
        return self.last_hit

    def _opening(self) -> dict:
        """The time panel's selection for the whole run: the joint panels' window around :attr:`opening_time`,
        paused. Rerun 0.41's blueprint has no time cursor, so the viewer's cursor is set by whoever drives it
        (:func:`rskills.logs.viewer.seek`, the screenshots); the selection marks where to look, and says so in the
        recording."""
        if self.opening_time is None:
            return {}
        t = self.opening_time
        selection = rrb.components.AbsoluteTimeRange(rr.TimeInt(seconds=t - SWING_WINDOW),
                                                      rr.TimeInt(seconds=t + SWING_WINDOW))
        return {"play_state": "paused", "time_selection": selection}

    def send_blueprint(self, trial: int | None = None, opening: bool = False) -> None:
        """Send the current blueprint (:meth:`blueprint`) to the recording."""
        self.recording.send_blueprint(self.blueprint(trial, opening))
