"""`Recorder`: the one way experiments write a run's log (MCAP, optionally streamed to Rerun)."""

from __future__ import annotations

import contextlib
import datetime as _dt
import io
import math
import warnings
from collections.abc import Mapping
from pathlib import Path
from typing import Any, Literal, Self

import numpy as np
from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate
from mcap.well_known import MessageEncoding, SchemaEncoding
from mcap.writer import CompressionType, Writer
from mcap_protobuf.schema import register_schema

from . import messages as m
from . import viewer
from .errors import LogError
from .foxglove import scene_update
from .provenance import provenance
from .rerun_view import RerunView
from .schema import SCHEMA_NAME, schema_bytes

TYPE_KEY = "rskills.type"  # channel metadata key naming the record type
FOXGLOVE_SUFFIX = "/foxglove"
DEFAULT_CHUNK_SIZE = 1024 * 1024  # bytes
COMPRESSIONS = {"lz4": CompressionType.LZ4, "zstd": CompressionType.ZSTD, "none": CompressionType.NONE}
"""Chunk compressions a Recorder can write (the reader reads all three)."""


class _FlushingFile(io.BufferedWriter):
    """A file that flushes after every write, so each finished MCAP chunk reaches the disk at once."""

    def write(self, data) -> int:  # type: ignore[override]
        n = super().write(data)
        self.flush()
        return n


def _plain(obj: Any) -> Any:
    """Nested mappings/sequences (e.g. an OmegaConf ``DictConfig``) as plain dicts and lists."""
    if isinstance(obj, Mapping):
        return {str(k): _plain(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_plain(v) for v in obj]
    if isinstance(obj, np.generic):
        return obj.item()
    return obj


def _time_ns(topic: str, time: float) -> int:
    if not isinstance(time, int | float | np.number) or not math.isfinite(time) or time < 0:
        raise ValueError(f"{topic}: time must be a finite number of seconds >= 0, got {time!r}")
    return round(float(time) * 1e9)


class Recorder:
    """Record one run to an MCAP file (compressed chunks, protobuf, provenance metadata), optionally to Rerun.

    Message log and publish times are the ``time`` arguments (simulated s → ns), never the wall clock, so
    the same inputs give byte-identical messages. Use as a context manager; on an exception inside the
    ``with`` block the file is still finished, its ``run_end`` status ``interrupted: KeyboardInterrupt`` (or
    another ``KeyboardInterrupt`` subclass: Ctrl-C, a signal) or ``failed: <error type>``.

    Parameters
    ----------
    path : str or Path
        The ``.mcap`` file to write; parent directories are created.
    experiment : str
        Experiment name.
    config : mapping
        The resolved config (stored as JSON metadata).
    seed : int
        The run's seed.
    rerun : {"off", "live", "file"}
        Also stream to a Rerun viewer at ``rerun_addr`` ("live": one already listening there, or the venv's
        viewer started there, :mod:`rskills.logs.viewer`; falls back to "off" with a warning if there is none
        and none can start, e.g. without a display), or to ``rrd_path`` ("file").
    rerun_addr : str
        ``"host:port"`` of the live viewer; the default listens on this machine only (127.0.0.1).
    rrd_path : str or Path, optional
        Rerun file for ``rerun="file"``; default ``path`` with suffix ``.rrd``.
    scene : dict, optional
        Static boxes the Rerun view draws (:class:`~rskills.logs.rerun_view.RerunView`).
    view : dict, optional
        Further options of the Rerun view (``arm``, ``on_trial``, ``on_close``: what the caller can draw that the logs
        cannot, e.g. :func:`rskills.figures.replay.view_options`).
    chunk_size : int
        MCAP chunk size in bytes (smaller: less lost if the run is killed).
    compression : {"lz4", "zstd", "none"}
        Chunk compression. LZ4 (the default) costs about as little as none and keeps most of what zstd saves on
        float64 samples (measured on a table-tennis trial: 144 kB against zstd's 125 kB and none's 152 kB, at
        ~0.9 ms of logging against ~1.5 ms for zstd).
    """

    def __init__(self, path: str | Path, *, experiment: str, config: Mapping[str, Any], seed: int,
                 rerun: Literal["off", "live", "file"] = "off", rrd_path: str | Path | None = None,
                 chunk_size: int = DEFAULT_CHUNK_SIZE, compression: str = "lz4",
                 rerun_addr: str = viewer.DEFAULT_ADDRESS, scene: dict | None = None,
                 view: dict | None = None) -> None:
        if rerun not in ("off", "live", "file"):
            raise ValueError(f"Recorder: rerun must be 'off', 'live' or 'file', got {rerun!r}")
        if compression not in COMPRESSIONS:
            raise ValueError(f"Recorder: compression must be one of {list(COMPRESSIONS)}, got {compression!r}")
        viewer.parse_address(rerun_addr)
        if not isinstance(config, Mapping):
            raise TypeError(f"Recorder: config must be a mapping, got {type(config).__name__}")
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._file = _FlushingFile(io.FileIO(self.path, "wb"))
        self._writer = Writer(self._file, chunk_size=chunk_size, compression=COMPRESSIONS[compression])
        self._writer.start(profile="rskills", library="rskills.logs")
        for name, data in provenance(experiment, _plain(config), int(seed)).items():
            self._writer.add_metadata(name, data)
        self._schema_id = self._writer.register_schema(SCHEMA_NAME, SchemaEncoding.Protobuf, schema_bytes())
        self._scene_schema_id: int | None = None
        self._channels: dict[str, tuple[int, str]] = {}
        self._sequence = 0
        self._closed = False
        self._view = self._rr = None
        self.rrd_path: Path | None = None
        if rerun != "off":
            self._start_rerun(rerun, experiment, int(seed), rrd_path, rerun_addr, scene, view or {})

    # ----------------------------------------------------------------- rerun
    def _start_rerun(self, mode: str, experiment: str, seed: int, rrd_path: str | Path | None,
                     address: str, scene: dict | None, view: dict) -> None:
        import rerun as rr  # here, not at the top: a run without Rerun does not pay its import

        rec = rr.RecordingStream("rskills", recording_id=f"{experiment}-seed{seed}")
        try:
            if mode == "live":
                viewer.spawn(rec, address)
            else:
                self.rrd_path = Path(rrd_path) if rrd_path is not None else self.path.with_suffix(".rrd")
                self.rrd_path.parent.mkdir(parents=True, exist_ok=True)
                rec.save(self.rrd_path)
        except Exception as e:  # the viewer is optional; the MCAP log is what matters
            if mode == "file":
                raise
            warnings.warn(f"Recorder: no Rerun viewer at {address} ({e}); continuing without Rerun (the MCAP log "
                          f"replays later: python -m rskills.logs.replay {self.path.parent})", RuntimeWarning,
                          stacklevel=3)
            return
        self._rr, self._view = rec, RerunView(rec, scene, **view)

    # ----------------------------------------------------------------- core
    def _channel(self, topic: str, rtype: str) -> int:
        if topic in self._channels:
            cid, known = self._channels[topic]
            if known != rtype:
                raise ValueError(f"{topic}: topic already holds '{known}' records, cannot write '{rtype}'")
            return cid
        cid = self._writer.register_channel(topic, MessageEncoding.Protobuf, self._schema_id,
                                            {TYPE_KEY: rtype})
        self._channels[topic] = (cid, rtype)
        return cid

    def _foxglove_channel(self, topic: str) -> int:
        if self._scene_schema_id is None:
            self._scene_schema_id = register_schema(self._writer, SceneUpdate)
        key = topic + FOXGLOVE_SUFFIX
        if key not in self._channels:
            cid = self._writer.register_channel(key, MessageEncoding.Protobuf, self._scene_schema_id,
                                                {TYPE_KEY: "foxglove.SceneUpdate"})
            self._channels[key] = (cid, "foxglove.SceneUpdate")
        return self._channels[key][0]

    def _add(self, channel_id: int, t_ns: int, data: bytes) -> None:
        self._writer.add_message(channel_id, log_time=t_ns, data=data, publish_time=t_ns,
                                 sequence=self._sequence)
        self._sequence += 1

    def write(self, record: m.Record) -> None:
        """Write an already-validated record (the typed methods below validate and call this)."""
        if self._closed:
            raise LogError(f"{self.path}: recorder is closed; cannot write to {record.topic}")
        if not isinstance(record.topic, str) or not record.topic:
            raise ValueError(f"topic must be a non-empty string, got {record.topic!r}")
        t_ns = _time_ns(record.topic, record.time)
        self._add(self._channel(record.topic, record.TYPE), t_ns, record.to_bytes())
        scene = scene_update(record, t_ns)
        if scene is not None:
            self._add(self._foxglove_channel(record.topic), t_ns, scene.SerializeToString(deterministic=True))
        if self._view is not None and self._view.log(record):
            self._view.send_blueprint()

    # ----------------------------------------------------------------- typed API
    def trajectory(self, topic: str, t: Any, q: Any, qd: Any = None, qdd: Any = None, *, kind: str,
                   label: str, time: float = 0.0, attrs: Mapping[str, Any] | None = None) -> None:
        """Record a joint trajectory as one message.

        Parameters
        ----------
        topic : str
            e.g. ``"/swing/planned"``.
        t : array_like, shape (T,)
            Sample times, s, non-decreasing.
        q, qd, qdd : array_like, shape (T, D) or (T,)
            Joint angles (rad), velocities (rad/s), accelerations (rad/s²); (T,) means D = 1.
        kind : {"demo", "planned", "executed", "reference"}
        label : str
            Method or source, e.g. ``"QP"``, ``"DMP"``, ``"demo"``.
        time : float
            Record time, s (e.g. the trial's start).
        attrs : mapping, optional
            Small str/number attributes.
        """
        t_arr = m.check_array(topic, "t", t, (None,))
        if np.any(np.diff(t_arr) < 0):
            raise ValueError(f"{topic}: field 't' must be non-decreasing")
        q_arr = m.check_array(topic, "q", q)
        q_arr = q_arr[:, None] if q_arr.ndim == 1 else q_arr
        shape = (len(t_arr), q_arr.shape[1] if q_arr.ndim == 2 else None)
        q_arr = m.check_array(topic, "q", q_arr, shape)
        derivs = []
        for name, v in (("qd", qd), ("qdd", qdd)):
            if v is not None:
                a = m.check_array(topic, name, v)
                derivs.append(m.check_array(topic, name, a[:, None] if a.ndim == 1 else a, q_arr.shape))
            else:
                derivs.append(None)
        if kind not in m.TRAJECTORY_KINDS:
            raise ValueError(f"{topic}: kind must be one of {m.TRAJECTORY_KINDS}, got {kind!r}")
        if not isinstance(label, str) or not label:
            raise ValueError(f"{topic}: label must be a non-empty string, got {label!r}")
        self.write(m.Trajectory(topic, float(time), kind, label, t_arr, q_arr, *derivs,
                                attrs=m.check_attrs(topic, attrs, reserved=("kind", "label"))))

    def arrays(self, topic: str, *, time: float = 0.0, attrs: Mapping[str, Any] | None = None,
               **arrays: Any) -> None:
        """Record named numpy arrays of any dtype and shape (exact round-trip), e.g. basis weights."""
        if not arrays:
            raise ValueError(f"{topic}: arrays() needs at least one named array")
        out = {}
        for name, v in arrays.items():
            a = np.asarray(v)
            if a.dtype.hasobject:
                raise ValueError(f"{topic}: array '{name}' has object dtype; use a numeric, bool or string array")
            out[name] = a
        self.write(m.Arrays(topic, float(time), out, m.check_attrs(topic, attrs)))

    def metrics(self, topic: str, *, time: float = 0.0, **scalars: Any) -> None:
        """Record named scalars (float, int or bool), e.g. a claim number or per-epoch metrics."""
        if not scalars:
            raise ValueError(f"{topic}: metrics() needs at least one named value")
        self.write(m.Metrics(topic, float(time), {k: m.check_scalar(topic, k, v) for k, v in scalars.items()}))

    def ball_truth(self, time: float, position: Any, velocity: Any, *, topic: str = "/ball/truth") -> None:
        """Record the simulated ball state: ``position`` (3,) m, ``velocity`` (3,) m/s."""
        self.write(m.BallTruth(topic, float(time), m.check_array(topic, "position", position, (3,)),
                               m.check_array(topic, "velocity", velocity, (3,))))

    def measurement(self, time: float, position: Any, *, topic: str = "/ball/measurement") -> None:
        """Record a motion-capture ball measurement: ``position`` (3,) m."""
        self.write(m.Measurement(topic, float(time), m.check_array(topic, "position", position, (3,))))

    def estimate(self, time: float, mean: Any, covariance: Any, prediction_times: Any = None,
                 predictions: Any = None, *, topic: str = "/ball/estimate") -> None:
        """Record an EKF estimate.

        Parameters
        ----------
        time : float
            s.
        mean : array_like, shape (N,)
            State mean, usually (9,) = position (m), velocity (m/s), acceleration or spin; first 3 are
            the position.
        covariance : array_like, shape (N, N)
        prediction_times : array_like, shape (K,), optional
            s.
        predictions : array_like, shape (K, 3), optional
            Predicted positions, m. Give both or neither of the prediction arguments.
        """
        mu = m.check_array(topic, "mean", mean, (None,))
        if mu.shape[0] < 3:
            raise ValueError(f"{topic}: field 'mean' has shape {mu.shape}, expected (N,) with N >= 3")
        cov = m.check_array(topic, "covariance", covariance, (mu.shape[0], mu.shape[0]))
        if (prediction_times is None) != (predictions is None):
            raise ValueError(f"{topic}: give both prediction_times and predictions, or neither")
        pt = pp = None
        if predictions is not None:
            pt = m.check_array(topic, "prediction_times", prediction_times, (None,))
            pp = m.check_array(topic, "predictions", predictions, (len(pt), 3))
        self.write(m.Estimate(topic, float(time), mu, cov, pt, pp))

    def learner_sample(self, time: float, state: Any, goal: Any, cost: float, *,
                       topic: str = "/learner/sample") -> None:
        """Record a sample given to the learner: ``state`` (S,), ``goal`` (G,), ``cost``."""
        c = m.check_scalar(topic, "cost", cost)
        self.write(m.LearnerSample(topic, float(time), m.check_array(topic, "state", state, (None,)),
                                   m.check_array(topic, "goal", goal, (None,)), float(c)))

    def learner_query(self, time: float, state: Any, mean: Any, variance: Any, *,
                      topic: str = "/learner/query") -> None:
        """Record a learner prediction: ``state`` (S,), ``mean`` (G,), ``variance`` (G,)."""
        mu = m.check_array(topic, "mean", mean, (None,))
        self.write(m.LearnerQuery(topic, float(time), m.check_array(topic, "state", state, (None,)), mu,
                                  m.check_array(topic, "variance", variance, mu.shape)))

    def trial(self, time: float, index: int, *, topic: str = "/trials", **outcome: Any) -> None:
        """Record the outcome of trial ``index`` (hit, success, cost, ...: scalars or small arrays)."""
        if isinstance(index, bool) or not isinstance(index, int | np.integer) or index < 0:
            raise ValueError(f"{topic}: index must be an int >= 0, got {index!r}")
        out = {}
        for k, v in outcome.items():
            if np.ndim(v) == 0:
                out[k] = m.check_scalar(topic, k, v)
            else:
                out[k] = m.check_array(topic, k, v, dtype=None, finite=False)
                if out[k].dtype.kind not in "biuf":
                    raise ValueError(f"{topic}: outcome '{k}' must be numeric or bool, got {out[k].dtype}")
        self.write(m.Trial(topic, float(time), int(index), out))

    def begin_trial(self, time: float, index: int, epoch: int | None = None) -> None:
        """Trial ``index`` (of ``epoch``) starts at record time ``time`` [s]: the Rerun view, if any, gives the
        trial's records its timelines as they come (:meth:`~rskills.logs.rerun_view.RerunView.begin_trial`). Writes
        nothing to the log: its ``/trials`` record, written when the trial ends, says the same."""
        if self._view is not None:
            self._view.begin_trial(float(time), int(index), epoch)

    # ----------------------------------------------------------------- lifetime
    def close(self, status: str = "complete") -> None:
        """Finish the MCAP file (summary, footer) and the Rerun stream. Safe to call twice."""
        if self._closed:
            return
        self._closed = True
        try:
            self._writer.add_metadata("run_end", {
                "status": status, "messages": str(self._sequence),
                "wall_clock_end": _dt.datetime.now(_dt.UTC).isoformat()})
            self._writer.finish()
        finally:
            self._file.close()
            if self._rr is not None:
                try:
                    self._view.send_blueprint()
                    self._rr.flush()
                    self._rr.disconnect()
                finally:
                    self._view.close()

    def __enter__(self) -> Self:
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.close("complete")
        else:
            stopped = "interrupted" if issubclass(exc_type, KeyboardInterrupt) else "failed"
            self.close(f"{stopped}: {exc_type.__name__}")

    def __del__(self) -> None:  # last resort: finish the file if the user forgot close()
        if getattr(self, "_closed", True) is False:
            with contextlib.suppress(Exception):
                self.close("not closed")
